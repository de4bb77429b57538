//! The layer's directional-derivative check ([`fmi_layer::jacobian::check`]) for every model, in
//! both interfaces, at operating points away from the kinks (the controller's boundary layer and
//! actuator limit, each control law; the actuator's rate and position limits, on either side).

use crate::common;

use std::ptr::null_mut;

use common::vr;
use fmi_layer::{jacobian, status_of, Instance, Interface, Model, Status};
use wingrock_fmus::{ActuatorFmu, ControllerFmu, PlantFmu};

const H: f64 = 1e-3;

/// An instance of `interface` with the Real values `reals` (parameters, then inputs) and the
/// Integer values `ints`, initialized at t = 0.
fn instance<M: Model>(interface: Interface, ints: &[(&str, i32)], reals: &[(&str, f64)]) -> Instance<M> {
    let mut i = Instance::<M>::new_for(interface, c"jacobian".into(), None, null_mut(), false, None);
    assert_eq!(status_of(&i.setup_experiment(None, 0.0, None)), Status::Ok);
    for (name, v) in ints {
        assert_eq!(status_of(&i.set_integer(&[vr::<M>(name)], &[*v])), Status::Ok, "{name}");
    }
    for (name, v) in reals {
        assert_eq!(status_of(&i.set_real(&[vr::<M>(name)], &[*v])), Status::Ok, "{name}");
    }
    assert_eq!(status_of(&i.enter_initialization_mode()), Status::Ok);
    assert_eq!(status_of(&i.exit_initialization_mode()), Status::Ok);
    i
}

fn checked<M: Model>(fmu: &mut Instance<M>, what: &str) {
    let pairs = jacobian::check(fmu).unwrap_or_else(|e| panic!("{} {what}: {e}", M::MODEL_IDENTIFIER));
    assert!(pairs > 0, "{what}: nothing checked");
}

#[test]
fn the_plant_passes_in_co_simulation_and_model_exchange() {
    let inputs = [("u", 0.3), ("d_ext", -0.2)];
    let mut cs = instance::<PlantFmu>(Interface::CoSimulation, &[], &inputs);
    for k in 0..500 {
        assert_eq!(status_of(&cs.do_step(k as f64 * H, H)), Status::Ok);
    }
    checked(&mut cs, "CS at t = 0.5");

    let mut me = instance::<PlantFmu>(Interface::ModelExchange, &[], &inputs);
    let mut info = Default::default();
    assert_eq!(status_of(&me.new_discrete_states(&mut info)), Status::Ok);
    assert_eq!(status_of(&me.enter_continuous_time_mode()), Status::Ok);
    assert_eq!(status_of(&me.set_time(0.25)), Status::Ok);
    // The state vector by name (in the table's order), whatever other states the plant has.
    let mut x = vec![0.0; fmi_layer::number_of_states::<PlantFmu>()];
    assert_eq!(status_of(&me.get_continuous_states(&mut x)), Status::Ok);
    for (k, (_, s)) in fmi_layer::continuous_states::<PlantFmu>().enumerate() {
        match PlantFmu::VARIABLES[s].name {
            "phi" => x[k] = 0.4,
            "p" => x[k] = -0.7,
            _ => {}
        }
    }
    assert_eq!(status_of(&me.set_continuous_states(&x)), Status::Ok);
    checked(&mut me, "ME at (phi, p) = (0.4, -0.7)");
}

/// The actuator on its lag, at the rate limit, with the command clipped (on the lag and at the
/// rate limit) and beyond a position limit (docs/model.md §9.3): co-simulated towards the point,
/// and in Model Exchange with the state set there. Defaults: tau 0.02 s, rate_max 80 rad/s3, so the
/// lag holds within 1.6 rad/s2 of the clipped command; u_max 20 rad/s2.
#[test]
fn the_actuator_passes_in_co_simulation_and_model_exchange_on_either_side_of_its_limits() {
    for (u_cmd, steps) in [(1.0, 30), (5.0, 10), (30.0, 300), (-30.0, 10)] {
        let mut cs = instance::<ActuatorFmu>(Interface::CoSimulation, &[], &[("u_cmd", u_cmd)]);
        for k in 0..steps {
            assert_eq!(status_of(&cs.do_step(k as f64 * H, H)), Status::Ok);
        }
        checked(&mut cs, &format!("CS, u_cmd = {u_cmd} after {steps} steps"));
    }
    // (u, u_cmd): lag, rate limit up and down, clipped on the lag, clipped at the rate limit,
    // beyond a position limit (a state an integrator may set) at the rate limit.
    for (u, u_cmd) in [(0.5, 1.0), (0.0, 5.0), (3.0, -3.0), (19.5, 30.0), (-10.0, -40.0), (25.0, 0.0)] {
        let mut me = instance::<ActuatorFmu>(Interface::ModelExchange, &[], &[("u_cmd", u_cmd)]);
        let mut info = Default::default();
        assert_eq!(status_of(&me.new_discrete_states(&mut info)), Status::Ok);
        assert_eq!(status_of(&me.enter_continuous_time_mode()), Status::Ok);
        assert_eq!(status_of(&me.set_time(0.25)), Status::Ok);
        let x = fmi_layer_testing::state_vector::<ActuatorFmu>(&[("u", u)], 0.0);
        assert_eq!(status_of(&me.set_continuous_states(&x)), Status::Ok);
        checked(&mut me, &format!("ME at (u, u_cmd) = ({u}, {u_cmd})"));
    }
}

/// The control laws by their enumeration value (mfsmc, afsmc, smc).
fn algorithms() -> impl Iterator<Item = i32> {
    let e = ControllerFmu::ENUMERATIONS.iter().find(|e| e.name == "Algorithm").unwrap();
    e.items.iter().map(|i| i.value)
}

#[test]
fn the_controller_passes_for_every_control_law_after_adapting() {
    for algorithm in algorithms() {
        {
            // A boundary layer wide enough that s stays inside it, so sat(s/Phi) is smooth.
            let mut cs = instance::<ControllerFmu>(
                Interface::CoSimulation,
                &[("algorithm", algorithm)],
                &[("Phi", 50.0), ("phi", 0.3), ("p", -0.1), ("phi_ref", 0.1), ("p_ref", 0.05), ("pdot_ref", -0.2)],
            );
            for k in 0..300 {
                let t = k as f64 * H;
                let x = [0.3 * (3.0 * t).cos(), -0.1 + 0.2 * t];
                assert_eq!(
                    status_of(&cs.set_real(&[vr::<ControllerFmu>("phi"), vr::<ControllerFmu>("p")], &x)),
                    Status::Ok
                );
                assert_eq!(status_of(&cs.do_step(t, H)), Status::Ok);
            }
            checked(&mut cs, &format!("CS, algorithm {algorithm}, after 0.3 s"));
        }
    }
}

#[test]
fn the_controller_passes_with_the_external_reference() {
    let reals = [("phi", 0.3), ("p", -0.1), ("phi_ref", 0.1), ("p_ref", 0.05), ("pdot_ref", -0.2)];
    let mut i =
        Instance::<ControllerFmu>::new_for(Interface::CoSimulation, c"ext".into(), None, null_mut(), false, None);
    assert_eq!(status_of(&i.setup_experiment(None, 0.0, None)), Status::Ok);
    assert_eq!(status_of(&i.set_boolean(&[vr::<ControllerFmu>("external_reference")], &[1])), Status::Ok);
    for (name, v) in reals {
        assert_eq!(status_of(&i.set_real(&[vr::<ControllerFmu>(name)], &[v])), Status::Ok);
    }
    assert_eq!(status_of(&i.enter_initialization_mode()), Status::Ok);
    checked(&mut i, "in Initialization Mode, external reference");
    assert_eq!(status_of(&i.exit_initialization_mode()), Status::Ok);
    for k in 0..200 {
        assert_eq!(status_of(&i.do_step(k as f64 * H, H)), Status::Ok);
    }
    checked(&mut i, "CS, external reference, after 0.2 s");
}

#[test]
fn the_model_exchange_controller_holds_its_outputs_between_events() {
    let mut me = instance::<ControllerFmu>(Interface::ModelExchange, &[], &[("phi", 0.3), ("p", -0.1)]);
    let mut info = Default::default();
    assert_eq!(status_of(&me.new_discrete_states(&mut info)), Status::Ok);
    assert_eq!(status_of(&me.enter_continuous_time_mode()), Status::Ok);
    // Held: no output follows the inputs, and the check finds every derivative 0.
    checked(&mut me, "ME between events");
}
