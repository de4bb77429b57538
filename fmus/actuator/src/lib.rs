//! The WingRockActuator shared library: every FMI 2.0 and FMI 3.0 function, for [`wingrock_fmus::ActuatorFmu`].

fmi_layer::export_fmi2!(wingrock_fmus::ActuatorFmu);
fmi_layer::export_fmi3!(wingrock_fmus::ActuatorFmu);
