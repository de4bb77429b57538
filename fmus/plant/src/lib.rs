//! The WingRockPlant shared library: every FMI 2.0 co-simulation function, for [`wingrock_fmus::PlantFmu`].

fmi2_export::export_fmi2!(wingrock_fmus::PlantFmu);
