//! The packaged plant as Model Exchange under a Rust importer we did not write, the `fmi` crate
//! (0.8, FMI 2): its ME instance of `WingRockPlant.fmu` integrated by a master-side RK4 agrees
//! with the core's Dormand–Prince plant, the runaway crossing found through the event indicators
//! ends the simulation with terminateSimulation, and the directional derivative is the exact
//! Jacobian (against finite differences of the FMU's own derivatives).

use crate::common;

use fmi::{
    fmi2::{
        import::Fmi2Import,
        instance::{Common, InstanceME, ModelExchange},
        schema::{Fmi2ModelDescription, ScalarVariableElement},
    },
    traits::{FmiImport, FmiInstance},
    EventFlags,
};
use wingrock::{plant::RUNAWAY_LIMIT, Input};

pub(crate) struct Me {
    import: Fmi2Import,
    inst: InstanceME,
    /// The length of the state vectors and the positions of phi and p in them.
    nx: usize,
    phi_p: [usize; 2],
}

/// The continuous states' names in the order of the state vectors (ModelStructure/Derivatives,
/// each derivative's `derivative` attribute naming its state), as an importer reads them.
fn state_names(md: &Fmi2ModelDescription) -> Vec<String> {
    let vars = &md.model_variables.variables;
    let derivatives = &md.model_structure.derivatives.unknowns;
    derivatives
        .iter()
        .map(|u| match &vars[u.index as usize - 1].elem {
            ScalarVariableElement::Real(r) => vars[r.derivative.expect("a derivative") as usize - 1].name.clone(),
            _ => panic!("derivative {} is not Real", u.index),
        })
        .collect()
}

impl Me {
    /// An ME instance with `start` set, initialized, after the first event update, in
    /// continuous-time mode.
    pub(crate) fn load(start: &[(&str, f64)]) -> Self {
        let path = common::fmu_path("WingRockPlant");
        let import: Fmi2Import = fmi::import::from_path(&path).unwrap_or_else(|e| panic!("cannot import: {e}"));
        let md = import.model_description();
        assert!(md.model_exchange.is_some() && md.co_simulation.is_some(), "both interfaces are declared");
        let states = state_names(md);
        assert_eq!((md.num_states(), md.num_event_indicators()), (states.len(), 2));
        let phi_p = ["phi", "p"].map(|n| states.iter().position(|s| s == n).unwrap_or_else(|| panic!("no state {n}")));
        let mut inst = import.instantiate_me("plant", false, false).unwrap_or_else(|e| panic!("ME instantiate: {e}"));
        let vrs: Vec<u32> = start.iter().map(|(n, _)| vr(&import, n)).collect();
        let values: Vec<f64> = start.iter().map(|(_, v)| *v).collect();
        inst.set_real(&vrs, &values).unwrap_or_else(|e| panic!("setting {start:?}: {e}"));
        FmiInstance::enter_initialization_mode(&mut inst, None, 0.0, None).expect("enter init");
        FmiInstance::exit_initialization_mode(&mut inst).expect("exit init");
        let mut flags = EventFlags::default();
        ModelExchange::new_discrete_states(&mut inst, &mut flags).expect("first event update");
        assert!(!flags.terminate_simulation && !flags.discrete_states_need_update);
        ModelExchange::enter_continuous_time_mode(&mut inst).expect("continuous-time mode");
        Me { import, inst, nx: states.len(), phi_p }
    }

    /// (phi, p) of the state (or derivative) vector `x`.
    pub(crate) fn phi_p(&self, x: &[f64]) -> [f64; 2] {
        self.phi_p.map(|i| x[i])
    }

    /// Every state, read from the instance.
    pub(crate) fn states(&mut self) -> Vec<f64> {
        let mut x = vec![f64::NAN; self.nx];
        ModelExchange::get_continuous_states(&mut self.inst, &mut x).expect("states");
        x
    }

    fn vr(&self, name: &str) -> u32 {
        vr(&self.import, name)
    }

    fn derivatives(&mut self, t: f64, x: &[f64]) -> Vec<f64> {
        ModelExchange::set_time(&mut self.inst, t).expect("set time");
        ModelExchange::set_continuous_states(&mut self.inst, x).expect("set states");
        let mut dx = vec![f64::NAN; self.nx];
        ModelExchange::get_derivatives(&mut self.inst, &mut dx).expect("derivatives");
        dx
    }

    /// RK4 of the whole state vector over `[t, t + h]`.
    pub(crate) fn rk4(&mut self, t: f64, x: &[f64], h: f64) -> Vec<f64> {
        rk4(|t, x| self.derivatives(t, x), t, x, h)
    }

    /// Accept the state (t, x): set it, complete the step; terminateSimulation.
    pub(crate) fn accept(&mut self, t: f64, x: &[f64]) -> bool {
        ModelExchange::set_time(&mut self.inst, t).expect("set time");
        ModelExchange::set_continuous_states(&mut self.inst, x).expect("set states");
        let (mut enter, mut terminate) = (false, false);
        ModelExchange::completed_integrator_step(&mut self.inst, true, &mut enter, &mut terminate)
            .expect("completed integrator step");
        assert!(!enter);
        terminate
    }

    fn indicators(&mut self) -> [f64; 2] {
        let mut z = [0.0; 2];
        assert!(ModelExchange::get_event_indicators(&mut self.inst, &mut z).expect("event indicators"));
        z
    }
}

/// RK4 of `x` over `[t, t + h]` with the derivatives `f(t, x)`.
pub(crate) fn rk4(mut f: impl FnMut(f64, &[f64]) -> Vec<f64>, t: f64, x: &[f64], h: f64) -> Vec<f64> {
    let ahead = |a: f64, k: &[f64]| x.iter().zip(k).map(|(x, k)| x + a * k).collect::<Vec<_>>();
    let k1 = f(t, x);
    let k2 = f(t + h / 2.0, &ahead(h / 2.0, &k1));
    let k3 = f(t + h / 2.0, &ahead(h / 2.0, &k2));
    let k4 = f(t + h, &ahead(h, &k3));
    (0..x.len()).map(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])).collect()
}

fn vr(import: &Fmi2Import, name: &str) -> u32 {
    import.model_description().model_variable_by_name(name).unwrap_or_else(|e| panic!("{name}: {e}")).value_reference
}

#[test]
fn rk4_through_model_exchange_matches_the_core_plant() {
    let start = [("alpha", 25.0), ("phi0", 0.2), ("p0", 0.05), ("u", 0.1), ("d_ext", -0.2)];
    let mut me = Me::load(&start);
    let mut core = common::core_plant(25.0, 0.2, 0.05);
    let (mut t, mut x, h) = (0.0, me.states(), 1e-3);
    assert_eq!(me.phi_p(&x), [0.2, 0.05]);
    let mut worst: f64 = 0.0;
    for k in 1..=5000 {
        x = me.rk4(t, &x, h);
        core.step(t, h, Input::held(0.1), Input::held(-0.2)).unwrap();
        t = k as f64 * h;
        assert!(!me.accept(t, &x));
        let [phi, p] = me.phi_p(&x);
        worst = worst.max((phi - core.phi).abs()).max((p - core.p).abs());
    }
    assert!(worst < 1e-8, "ME + RK4 departs from the core by {worst:e}");
    let mut out = [0.0; 2];
    me.inst.get_real(&[me.vr("phi"), me.vr("p")], &mut out).unwrap();
    assert_eq!(out, me.phi_p(&x));
    FmiInstance::terminate(&mut me.inst).unwrap();
}

#[test]
fn the_runaway_crossing_ends_the_simulation() {
    // The paper's large start, open loop: finite-time escape.
    let mut me = Me::load(&[("alpha", 25.0), ("phi0", 1.8), ("p0", 1.0)]);
    let (mut t, mut x, mut h) = (0.0, me.states(), 1e-3);
    assert_eq!(me.phi_p(&x), [1.8, 1.0]);
    let mut z = me.indicators();
    assert!(z.iter().all(|z| *z > 0.0));
    loop {
        let y = me.rk4(t, &x, h);
        let finite = me.phi_p(&y).iter().all(|v| v.is_finite());
        // The master's zero-crossing search: halve the step across a sign change.
        if finite {
            ModelExchange::set_continuous_states(&mut me.inst, &y).unwrap();
            let zy = me.indicators();
            if zy.iter().all(|v| *v > 0.0) {
                t += h;
                x = y;
                z = zy;
                assert!(!me.accept(t, &x), "terminated inside the admissible region at t = {t}");
                if h < 1e-14 {
                    break;
                }
                continue;
            }
        }
        h /= 2.0;
        assert!(t < 10.0, "no escape");
    }
    assert!(z.iter().any(|z| *z < 1e-3 * RUNAWAY_LIMIT), "located at {x:?}");
    ModelExchange::enter_event_mode(&mut me.inst).unwrap();
    let mut flags = EventFlags::default();
    let status = ModelExchange::new_discrete_states(&mut me.inst, &mut flags).unwrap();
    assert!(flags.terminate_simulation, "no terminateSimulation at the crossing t = {t}, x = {x:?}");
    assert_eq!(format!("{status:?}"), "Warning");
    FmiInstance::terminate(&mut me.inst).unwrap();
}

#[test]
fn directional_derivative_matches_finite_differences() {
    let mut me = Me::load(&[("alpha", 21.5)]);
    let (unknowns, knowns) = ([me.vr("der(phi)"), me.vr("der(p)")], [me.vr("phi"), me.vr("p")]);
    // (phi, p) = (0.6, -1.4), any other state as it is.
    let (t, mut x) = (0.9, me.states());
    for (i, v) in me.phi_p.into_iter().zip([0.6, -1.4]) {
        x[i] = v;
    }
    let _ = me.derivatives(t, &x);
    // fmi 0.8 asserts as many knowns as unknowns, so each column is asked with a unit seed over
    // both knowns.
    for k in 0..2 {
        let mut column = [0.0; 2];
        let seed = [(k == 0) as u8 as f64, (k == 1) as u8 as f64];
        me.inst.get_directional_derivative(&unknowns, &knowns, &seed, &mut column).unwrap();
        let eps = 1e-6;
        let (mut hi, mut lo) = (x.clone(), x.clone());
        hi[me.phi_p[k]] += eps;
        lo[me.phi_p[k]] -= eps;
        let (a, b) = (me.derivatives(t, &hi), me.derivatives(t, &lo));
        let (a, b) = (me.phi_p(&a), me.phi_p(&b));
        for i in 0..2 {
            let fd = (a[i] - b[i]) / (2.0 * eps);
            assert!((column[i] - fd).abs() < 1e-7 * fd.abs().max(1.0), "J[{i}][{k}] = {} vs {fd}", column[i]);
        }
        let _ = me.derivatives(t, &x);
    }
    // Inputs: d der(p) / d u = d der(p) / d d_ext = 1.
    let inputs = [me.vr("u"), me.vr("d_ext")];
    let mut column = [0.0; 2];
    me.inst.get_directional_derivative(&unknowns, &inputs, &[1.0, 0.0], &mut column).unwrap();
    assert_eq!(column, [0.0, 1.0]);
    me.inst.get_directional_derivative(&unknowns, &inputs, &[0.0, 2.0], &mut column).unwrap();
    assert_eq!(column, [0.0, 2.0]);
}
