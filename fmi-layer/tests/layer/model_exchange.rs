//! The generic layer's Model Exchange side on the toy `Decay` (x' = -k x + u, one event indicator
//! x - level): the mode transitions, values and lengths, the model's request to end the
//! simulation, and the directional derivative.

use crate::common;
use common::*;

use fmi_layer::ffi::*;
use fmi_layer::{abi, MachineState};

const ME: fmi2Type = fmi2Type_fmi2ModelExchange;

#[test]
fn event_and_continuous_time_modes() {
    let f = Fmu::<Decay>::initialized_as(ME);
    assert_eq!(f.instance().state(), MachineState::EventMode);
    assert_eq!(f.nominals(1), (OK, vec![2.0]));
    let (s, info) = f.new_discrete_states();
    assert_eq!(s, OK, "{}", f.log.dump());
    assert_eq!(
        (info.newDiscreteStatesNeeded, info.terminateSimulation, info.nextEventTimeDefined),
        (fmi2False, fmi2False, fmi2False)
    );
    assert_eq!(f.enter_continuous_time_mode(), OK);
    assert_eq!(f.set_real(DVR_U, 0.25), OK);
    assert_eq!(f.set_time(0.5), OK);
    assert_eq!(f.set_states(&[0.8]), OK);
    assert_eq!(f.states(1), (OK, vec![0.8]));
    assert_eq!(f.derivatives(1), (OK, vec![-0.8 + 0.25]));
    assert_eq!(f.real(DVR_DER_X), -0.8 + 0.25);
    assert_eq!(f.indicators(1), (OK, vec![0.8 - 0.5]));
    assert_eq!(f.completed_integrator_step(), (OK, 0, 0));
    assert_eq!(f.instance().time(), 0.5);
    // Back to event mode (twice is fine), one update, and on.
    assert_eq!(f.enter_event_mode(), OK);
    assert_eq!(f.enter_event_mode(), OK);
    assert_eq!(f.new_discrete_states().0, OK);
    assert_eq!(f.get_int(DVR_EVENTS), (OK, 2));
    assert_eq!(f.enter_continuous_time_mode(), OK);
    // Wrong lengths and values.
    assert_eq!(f.derivatives(2).0, ERROR);
    assert!(f.log.contains("fmi2GetDerivatives: nx = 2, but the model has 1"), "{}", f.log.dump());
    assert_eq!(f.indicators(0).0, ERROR);
    assert!(f.log.contains("fmi2GetEventIndicators: ni = 0, but the model has 1"));
    assert_eq!(f.set_states(&[f64::INFINITY]), ERROR);
    assert!(f.log.contains("state x[0] ('x') = inf is not finite"));
    assert_eq!(f.set_states(&[2e6]), ERROR);
    assert!(f.log.contains("states refused at t = 0.5: x = 2000000 is beyond 1e6"));
    assert_eq!(f.states(1), (OK, vec![0.8]));
    assert_eq!(f.set_time(f64::NAN), ERROR);
    assert_eq!(f.set_time(-1.0), ERROR);
    assert!(f.log.contains("time -1 is before the start time 0"));
    assert_eq!(f.instance().time(), 0.5);
    // Past the stop time is fine: integrators evaluate beyond their output point.
    assert_eq!(f.set_time(10.5), OK);
    assert_eq!(f.set_time(0.5), OK);
    // Fixed parameters and discrete variables are not settable between events.
    assert_eq!(f.set_int(VR_METHOD, 2), ERROR);
    assert_eq!(f.set_real(DVR_K, 2.0), ERROR);
}

#[test]
fn the_model_ends_the_simulation_at_an_event_or_after_a_step() {
    let f = Fmu::<Decay>::initialized_as(ME);
    assert_eq!(f.new_discrete_states().0, OK);
    assert_eq!(f.enter_continuous_time_mode(), OK);
    assert_eq!(f.set_states(&[0.4]), OK); // below level 0.5
    f.log.take();
    assert_eq!(f.enter_event_mode(), OK);
    let (s, info) = f.new_discrete_states();
    assert_eq!((s, info.terminateSimulation), (WARNING, fmi2True));
    let log = f.log.take();
    assert_eq!(log.len(), 1, "{log:?}");
    assert!(
        log[0].0 == WARNING
            && log[0].2 == "fmi2NewDiscreteStates: terminateSimulation: x = 0.4 reached level 0.5 at t = 0"
    );
    // Asked again (a master that ignores terminateSimulation): the same answer, without a log line.
    assert_eq!(f.enter_continuous_time_mode(), OK);
    assert_eq!(f.completed_integrator_step(), (WARNING, 0, 1));
    assert_eq!(f.enter_event_mode(), OK);
    assert_eq!(f.new_discrete_states().1.terminateSimulation, fmi2True);
    assert!(f.log.take().iter().all(|(st, _, _)| *st != WARNING));
    assert_eq!(unsafe { abi::terminate::<Decay>(f.c) }, OK);
    // The final values are readable after fmi2Terminate.
    assert_eq!(f.states(1), (OK, vec![0.4]));
    assert_eq!(f.derivatives(1), (OK, vec![-0.4]));
}

#[test]
fn directional_derivative_in_both_interfaces() {
    for fmu_type in [ME, fmi2Type_fmi2CoSimulation] {
        let f = Fmu::<Decay>::initialized_as(fmu_type);
        assert_eq!(f.directional(&[DVR_DER_X], &[DVR_X, DVR_U], &[2.0, 3.0]), (OK, vec![-2.0 + 3.0]));
        assert_eq!(f.directional(&[DVR_X, DVR_DER_X], &[DVR_X], &[1.0]), (OK, vec![1.0, -1.0]));
        let (s, out) = f.directional(&[DVR_K], &[DVR_X], &[1.0]);
        assert!(s == ERROR && out[0].is_nan());
        assert!(f
            .log
            .contains("vUnknown_ref: 'k' (vr 0, causality parameter) is neither an output nor a state derivative"));
        // FMI 2.0: parameters are knowns in Initialization Mode only (§2.1.9, §2.2.8).
        assert_eq!(f.directional(&[DVR_DER_X], &[DVR_X0], &[1.0]).0, ERROR);
        assert!(f.log.contains("vKnown_ref: 'x0' (vr 5) is a parameter, not a known in "), "{}", f.log.dump());
        assert!(f.log.contains("FMI 2.0 counts parameters among the knowns in Initialization Mode only"));
        assert_eq!(f.directional(&[DVR_DER_X], &[DVR_LEVEL], &[1.0]).0, ERROR);
        assert_eq!(f.directional(&[DVR_DER_X], &[DVR_X], &[f64::INFINITY]).0, ERROR);
        assert!(f.log.contains("dvKnown for 'x' (vr 3) is inf, not finite"));
    }
    // In Initialization Mode the parameters are knowns (of the InitialUnknowns): der(x) against
    // k is -x, against x0 zero (x0 sets x only at fmi2ExitInitializationMode), against level
    // (not listed) zero.
    for fmu_type in [ME, fmi2Type_fmi2CoSimulation] {
        let f = Fmu::<Decay>::instantiate(fmu_type, false);
        assert_eq!(f.setup(0.0, None), OK);
        assert_eq!(f.enter(), OK);
        let knowns = [DVR_K, DVR_X0, DVR_LEVEL, DVR_U];
        assert_eq!(f.directional(&[DVR_DER_X], &knowns, &[2.0, 1.0, 1.0, 3.0]), (OK, vec![-2.0 * 1.0 + 3.0]));
        assert_eq!(f.directional(&[DVR_X], &[DVR_X0], &[1.0]), (OK, vec![0.0]));
        assert_eq!(f.exit(), OK);
        assert_eq!(f.directional(&[DVR_DER_X], &[DVR_K], &[1.0]).0, ERROR);
    }
    // Lag does not provide it.
    let lag = Fmu::initialized();
    assert_eq!(lag.directional(&[VR_Y], &[VR_U], &[1.0]).0, ERROR);
    assert!(lag.log.contains("not supported: providesDirectionalDerivative=false"));
}
