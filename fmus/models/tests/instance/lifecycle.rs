//! Values read after the last step: FMI 2.0 lets a master read the final values after
//! fmi2Terminate (and after a refused step), so outputs left stale by the step must be refreshed.

use crate::common;

use common::{initialized, vr};
use fmi_layer::{status_of, Status};
use wingrock::{Actuator, ActuatorParams, Input, Plant, PlantParams};
use wingrock_fmus::{ActuatorFmu, ControllerFmu, PlantFmu};

#[test]
fn outputs_after_terminate_are_the_final_values() {
    let mut plant = initialized::<PlantFmu>(&[]);
    let mut core = Plant::new(&PlantParams::default()).unwrap();
    let mut t = 0.0;
    for _ in 0..100 {
        assert_eq!(status_of(&plant.do_step(t, 0.01)), Status::Ok);
        core.step(t, 0.01, Input::held(0.0), Input::held(0.0)).unwrap();
        t += 0.01;
    }
    assert_eq!(status_of(&plant.terminate()), Status::Ok);
    let mut f = [0.0];
    assert_eq!(status_of(&plant.get_real(&[vr::<PlantFmu>("f")], &mut f)), Status::Ok);
    assert_eq!(f[0], core.f());

    let mut ctrl = initialized::<ControllerFmu>(&[]);
    assert_eq!(status_of(&ctrl.do_step(0.0, 0.5)), Status::Ok);
    assert_eq!(status_of(&ctrl.terminate()), Status::Ok);
    let mut e1 = [0.0];
    assert_eq!(status_of(&ctrl.get_real(&[vr::<ControllerFmu>("e1")], &mut e1)), Status::Ok);
    assert_eq!(e1[0], -(0.5f64.sin()), "e1 = phi - sin t at the final time with phi = 0");

    let mut actuator = initialized::<ActuatorFmu>(&[("u_cmd", 30.0)]);
    let mut core = Actuator::new(&ActuatorParams::default()).unwrap();
    for k in 0..100 {
        assert_eq!(status_of(&actuator.do_step(k as f64 * 0.01, 0.01)), Status::Ok);
        core.step(0.01, 30.0);
    }
    assert_eq!(status_of(&actuator.terminate()), Status::Ok);
    let mut u = [0.0; 2];
    assert_eq!(
        status_of(&actuator.get_real(&[vr::<ActuatorFmu>("u"), vr::<ActuatorFmu>("der(u)")], &mut u)),
        Status::Ok
    );
    assert_eq!(u, [core.u, core.derivative(core.u, 30.0)]);
    assert!(u[0] < 20.0 && u[0] > 19.9, "close below the position limit after 1 s: {u:?}");
}

#[test]
fn outputs_after_a_refused_step_describe_the_kept_state() {
    let mut plant = initialized::<PlantFmu>(&[("phi0", 1.8), ("p0", 1.0)]);
    let (mut t, h) = (0.0, 0.01);
    while plant.do_step(t, h).is_ok() {
        t += h;
        assert!(t < 20.0, "the large case open loop must run away");
    }
    let mut y = [0.0; 3];
    assert_eq!(
        status_of(&plant.get_real(&[vr::<PlantFmu>("phi"), vr::<PlantFmu>("p"), vr::<PlantFmu>("f")], &mut y)),
        Status::Ok
    );
    let params = PlantParams::default();
    let k = params.aero.coefficients().unwrap();
    assert!(y.iter().all(|v| v.is_finite()));
    assert_eq!(y[2], k.f(y[0], y[1]), "f matches the state kept at the start of the refused step");
}
