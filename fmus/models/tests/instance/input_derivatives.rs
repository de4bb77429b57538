//! `fmi2SetRealInputDerivatives`: the plant extrapolates u and d_ext linearly over the next step
//! only; the controller (which samples its inputs) refuses them.

use crate::common;

use common::{initialized, vr};
use fmi_layer::{status_of, Status};
use wingrock::{Input, Plant, PlantParams};
use wingrock_fmus::{ControllerFmu, PlantFmu};

#[test]
fn plant_extrapolates_inputs_for_one_step() {
    let mut fmu = initialized::<PlantFmu>(&[]);
    let (u, d, state) = (vr::<PlantFmu>("u"), vr::<PlantFmu>("d_ext"), [vr::<PlantFmu>("phi"), vr::<PlantFmu>("p")]);
    let mut core = Plant::new(&PlantParams::default()).unwrap();
    assert_eq!(status_of(&fmu.set_real(&[u, d], &[2.0, 0.5])), Status::Ok);
    assert_eq!(status_of(&fmu.set_real_input_derivatives(&[u, d], &[1, 1], &[-30.0, 4.0])), Status::Ok);
    assert_eq!(status_of(&fmu.do_step(0.0, 0.1)), Status::Ok);
    core.step(0.0, 0.1, Input { value: 2.0, rate: -30.0 }, Input { value: 0.5, rate: 4.0 }).unwrap();
    // The next step holds the inputs again unless the master sends new derivatives.
    assert_eq!(status_of(&fmu.do_step(0.1, 0.1)), Status::Ok);
    core.step(0.1, 0.1, Input::held(2.0), Input::held(0.5)).unwrap();
    let mut x = [0.0; 2];
    assert_eq!(status_of(&fmu.get_real(&state, &mut x)), Status::Ok);
    assert_eq!(x, [core.phi, core.p]);
}

#[test]
fn bad_input_derivatives_are_refused() {
    let mut fmu = initialized::<PlantFmu>(&[]);
    let (u, phi) = (vr::<PlantFmu>("u"), vr::<PlantFmu>("phi"));
    assert_eq!(status_of(&fmu.set_real_input_derivatives(&[u], &[2], &[1.0])), Status::Error, "order 2");
    assert_eq!(status_of(&fmu.set_real_input_derivatives(&[u], &[0], &[1.0])), Status::Error, "order 0");
    assert_eq!(status_of(&fmu.set_real_input_derivatives(&[phi], &[1], &[1.0])), Status::Error, "an output");
    assert_eq!(status_of(&fmu.set_real_input_derivatives(&[u], &[1], &[f64::NAN])), Status::Error, "NaN");
    assert_eq!(status_of(&fmu.set_real_input_derivatives(&[999], &[1], &[1.0])), Status::Error, "unknown vr");
    let mut ctrl = initialized::<ControllerFmu>(&[]);
    assert_eq!(status_of(&ctrl.set_real_input_derivatives(&[vr::<ControllerFmu>("phi")], &[1], &[1.0])), Status::Error);
}
