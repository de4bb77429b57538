//! Time events of the generic layer on a toy without states (`Ticker`: a time event every
//! `period`, or a bad next event time on request): fmi2NewDiscreteStates reports
//! `nextEventTimeDefined`/`nextEventTime` from `Model::next_event_time`, a model without time
//! events (`Decay`) reports none, and a next event time that is not finite or not in the future
//! is refused with a log instead of stalling the master.

use crate::common;
use common::*;

use fmi_layer::ffi::*;
use fmi_layer::{DefaultExperiment, EnumerationType, Model, Unit, Variable};
use serde::{Deserialize, Serialize};

const ME: fmi2Type = fmi2Type_fmi2ModelExchange;

#[derive(Clone, Debug, Serialize, Deserialize)]
struct Ticker {
    period: f64,
    /// 0: on the grid; 1: the next event time is NaN; 2: it is the current time.
    bad: f64,
    next: Option<f64>,
}

impl Default for Ticker {
    fn default() -> Self {
        Ticker { period: 0.25, bad: 0.0, next: None }
    }
}

impl Model for Ticker {
    const MODEL_IDENTIFIER: &'static str = "Ticker";
    const MODEL_NAME: &'static str = "Ticker";
    const GUID: fmi_layer::Guid = fmi_layer::Guid::Fixed("{ticker-time-events}");
    const DESCRIPTION: &'static str = "A time event every period";
    const VARIABLES: &'static [Variable<Self>] = &[
        Variable::real("period", 0, "Period", |m: &Ticker| m.period).set_real(|m, v| m.period = v).parameter(),
        Variable::real("bad", 1, "Bad next event time", |m: &Ticker| m.bad).set_real(|m, v| m.bad = v).parameter(),
    ];
    const UNITS: &'static [Unit] = &[];
    const ENUMERATIONS: &'static [EnumerationType] = &[];
    const DEFAULT_EXPERIMENT: DefaultExperiment =
        DefaultExperiment { start_time: 0.0, stop_time: 1.0, step_size: 0.25, tolerance: None };
    const MODEL_EXCHANGE: Option<fmi_layer::ModelExchangeFns<Self>> = Some(fmi_layer::ModelExchangeFns::of());

    fn initialize(&mut self, _start_time: f64) -> fmi_layer::ModelResult {
        Ok(())
    }
    fn update_outputs(&mut self, _time: f64) -> fmi_layer::ModelResult {
        Ok(())
    }
    fn do_step(&mut self, _time: f64, _h: f64) -> fmi_layer::Verdict {
        fmi_layer::Verdict::Continue
    }
}

impl fmi_layer::ModelExchange for Ticker {
    const NUMBER_OF_EVENT_INDICATORS: usize = 0;
    fn initialize_model_exchange(&mut self) -> fmi_layer::ModelResult {
        Ok(())
    }
    fn get_event_indicators(&mut self, _time: f64, _z: &mut [f64]) -> fmi_layer::ModelResult {
        Ok(())
    }
    fn completed_integrator_step(&mut self, _time: f64) -> fmi_layer::Verdict {
        fmi_layer::Verdict::Continue
    }
    fn check_states(&self, _x: &[f64]) -> fmi_layer::ModelResult {
        Ok(())
    }
    fn event_update(&mut self, time: f64) -> fmi_layer::Verdict {
        self.next = Some(if self.bad == 1.0 {
            f64::NAN
        } else if self.bad == 2.0 {
            time
        } else {
            time + self.period
        });
        fmi_layer::Verdict::Continue
    }
    fn next_event_time(&self) -> Option<f64> {
        self.next
    }
}

#[test]
fn next_event_time_is_reported() {
    let f = Fmu::<Ticker>::initialized_as(ME);
    let mut t = 0.0;
    for k in 1..=4 {
        let (s, info) = f.new_discrete_states();
        assert_eq!(s, OK, "{}", f.log.dump());
        assert_eq!((info.nextEventTimeDefined, info.nextEventTime), (1, f64::from(k) * 0.25));
        assert_eq!(f.enter_continuous_time_mode(), OK);
        t = info.nextEventTime;
        assert_eq!(f.set_time(t), OK);
        assert_eq!(f.enter_event_mode(), OK);
    }
    assert_eq!(t, 1.0);
    // No time events: nothing defined.
    let d = Fmu::<Decay>::initialized_as(ME);
    let (s, info) = d.new_discrete_states();
    assert_eq!((s, info.nextEventTimeDefined), (OK, 0), "{}", d.log.dump());
}

#[test]
fn a_next_event_time_not_in_the_future_is_refused() {
    for bad in [1.0, 2.0] {
        let f = Fmu::<Ticker>::instantiate(ME, false);
        assert_eq!(f.set_real(1, bad), OK);
        assert_eq!(f.setup(0.0, None), OK);
        assert_eq!(f.enter(), OK);
        assert_eq!(f.exit(), OK);
        let (s, info) = f.new_discrete_states();
        assert_eq!((s, info.nextEventTimeDefined), (ERROR, 0), "{}", f.log.dump());
        assert!(f.log.contains("is not finite and after t = 0"), "{}", f.log.dump());
    }
}
