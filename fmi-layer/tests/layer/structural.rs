//! FMI 3.0 structural parameters on a toy model: `n` (1 to 4, start 2) sizes the 2 × n gains `g`
//! in FMI 3.0, while FMI 2.0 sees `g[1,1]` … `g[2,2]` only. Configuration Mode, the arrays'
//! sizes following `n`, the bounds, the FMI 2.0 view, FMU states across sizes and versions.

use serde::{Deserialize, Serialize};

use crate::common::{ERROR, OK};
use crate::state_rules::check_interface;

use fmi_layer::ffi::fmi2Type_fmi2CoSimulation;
use fmi_layer::fmi3::view::{variables, Shape};
use fmi_layer::{Api, Dim, Element, MachineState, Model, Variable, Verdict};
use fmi_layer_testing::{Fmu, Fmu3};

/// y = (Σ g) · u over the current 2 × n gains.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Gains {
    n: usize,
    g: Vec<f64>,
    u: f64,
    y: f64,
}

impl Default for Gains {
    fn default() -> Self {
        Gains { n: 2, g: (1..=4).map(f64::from).collect(), u: 0.0, y: 0.0 }
    }
}

impl Gains {
    fn gain(&self, k: usize) -> f64 {
        self.g.get(k).copied().unwrap_or(0.0)
    }
    fn set_gain(&mut self, k: usize, v: f64) {
        if let Some(g) = self.g.get_mut(k) {
            *g = v;
        }
    }
    /// A new n starts the gains over at 1, 2, …, 2n.
    fn set_n(&mut self, n: i32) {
        let n = n as usize;
        if n != self.n {
            (self.n, self.g) = (n, (1..=2 * n).map(|k| k as f64).collect());
        }
    }
}

const VR_N: u32 = 20;
const VR_G: u32 = 10;
const DIMS: Option<[Dim; 2]> = Some([Dim::Fixed(2), Dim::Parameter(VR_N)]);

macro_rules! gain {
    ($name:literal, $vr:expr, $k:literal) => {
        Variable::real($name, $vr, "A gain", |m: &Gains| m.gain($k))
            .set_real(|m, v| m.set_gain($k, v))
            .parameter()
            .element_of(Element { array: "g", description: "Gains (2 x n)", rows: Some(2), index: $k, dims: DIMS })
    };
}

impl Model for Gains {
    const MODEL_IDENTIFIER: &'static str = "Gains";
    const MODEL_NAME: &'static str = "Gains";
    const GUID: fmi_layer::Guid = fmi_layer::Guid::Fingerprinted("{0c9d5a1e-gains-test");
    const DESCRIPTION: &'static str = "Gains sized by a structural parameter";
    const VARIABLES: &'static [Variable<Self>] = &[
        Variable::time("time", 0, "Simulation time"),
        Variable::real("u", 1, "Input", |m: &Gains| m.u).set_real(|m, v| m.u = v).input(),
        Variable::real("y", 2, "Sum of the gains times u", |m: &Gains| m.y).output().depends_on(&[1]),
        gain!("g[1,1]", VR_G, 0),
        gain!("g[1,2]", VR_G + 1, 1),
        gain!("g[2,1]", VR_G + 2, 2),
        gain!("g[2,2]", VR_G + 3, 3),
        Variable::integer("n", VR_N, "Columns of g", |m: &Gains| m.n as i32)
            .set_integer(|m, v| m.set_n(v))
            .structural_parameter()
            .min(1.0)
            .max(4.0),
        gain!("g[5]", 104, 4).fmi3_only(),
        gain!("g[6]", 105, 5).fmi3_only(),
        gain!("g[7]", 106, 6).fmi3_only(),
        gain!("g[8]", 107, 7).fmi3_only(),
    ];
    const UNITS: &'static [fmi_layer::Unit] = &[fmi_layer::Unit::new("s").s(1)];
    const ENUMERATIONS: &'static [fmi_layer::EnumerationType] = &[];
    const DEFAULT_EXPERIMENT: fmi_layer::DefaultExperiment =
        fmi_layer::DefaultExperiment { start_time: 0.0, stop_time: 1.0, step_size: 0.1, tolerance: None };

    fn initialize(&mut self, _start_time: f64) -> fmi_layer::ModelResult {
        Ok(())
    }
    fn restored(&mut self, _initialized: bool) -> fmi_layer::ModelResult {
        if self.g.len() != 2 * self.n {
            return Err(format!("{} gains for n = {}", self.g.len(), self.n).into());
        }
        Ok(())
    }
    fn update_outputs(&mut self, _time: f64) -> fmi_layer::ModelResult {
        self.y = self.g.iter().sum::<f64>() * self.u;
        Ok(())
    }
    fn do_step(&mut self, _time: f64, _h: f64) -> Verdict {
        Verdict::Continue
    }
}

/// The log's text so far, emptied.
fn taken(log: &fmi_layer_testing::Log) -> String {
    let text = log.dump();
    log.take();
    text
}

const CS: fmi_layer::Interface = fmi_layer::Interface::CoSimulation;

/// A fresh FMI 3.0 co-simulation instance with `n` set in Configuration Mode.
fn configured(n: u64) -> Fmu3<Gains> {
    let f = Fmu3::<Gains>::instantiate(CS, true);
    f.ok(f.configure());
    f.ok(f.set_u64(&[VR_N], &[n]));
    f.ok(f.configured());
    f
}

#[test]
fn the_descriptions_size_g_by_n_in_fmi3_only() {
    let three = fmi_layer::fmi3::xml::model_description::<Gains>("");
    assert!(three.contains(
        r#"<UInt64 name="n" valueReference="20" description="Columns of g" causality="structuralParameter" variability="fixed" min="1" max="4" start="2"/>"#
    ), "{three}");
    assert!(three.contains(r#"start="1 2 3 4">"#) && three.contains(r#"<Dimension start="2"/>"#), "{three}");
    assert!(three.contains(r#"<Dimension valueReference="20"/>"#), "{three}");
    assert!(!three.contains("g[5]"), "{three}");
    let two = fmi_layer::model_description::<Gains>("");
    assert!(two.contains(r#"name="g[2,2]""#) && !two.contains(r#"name="n""#) && !two.contains("g[5]"), "{two}");
    let g = variables::<Gains>().unwrap().into_iter().find(|v| v.name == "g").unwrap();
    assert!(matches!(g.shape, Shape::Sized(_)) && g.len() == 8 && g.len_in(&Gains::default()) == 4);
    // The tokens: FMI 3.0's fingerprints n and the elements beyond FMI 2.0's as well.
    assert_ne!(fmi_layer::fmi3::xml::instantiation_token::<Gains>(), fmi_layer::guid::<Gains>());
}

#[test]
fn n_is_set_in_configuration_mode_only_and_within_its_bounds() {
    let f = Fmu3::<Gains>::instantiate(CS, true);
    assert_eq!(f.set_u64(&[VR_N], &[3]), ERROR, "not in Instantiated");
    assert!(taken(&f.log).contains("'n'"));
    f.ok(f.configure());
    assert_eq!(f.set_u64(&[VR_N], &[5]), ERROR);
    assert!(taken(&f.log).contains("outside [1, 4]"));
    assert_eq!(f.set_u64(&[VR_N], &[0]), ERROR);
    assert_eq!(f.set_f64(&[1], &[1.0]), ERROR, "only structural parameters in Configuration Mode");
    assert_eq!(f.enter(0.0, None), ERROR, "no initialization from Configuration Mode");
    f.ok(f.set_u64(&[VR_N], &[3]));
    assert_eq!(f.get_u64(&[VR_N], 1), (OK, vec![3]));
    f.ok(f.configured());
    assert_eq!(f.set_u64(&[VR_N], &[2]), ERROR, "not after Configuration Mode");
    // g has 2 × 3 values now, started over at 1 … 6.
    assert_eq!(f.f64s(&[VR_G], 6), [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
    assert_eq!(f.get_f64(&[VR_G], 4).0, ERROR);
    assert!(taken(&f.log).contains("hold 6 values"));
    f.ok(f.set_f64(&[VR_G], &[1.0; 6]));
    f.ok(f.enter(0.0, None));
    f.ok(f.exit());
    assert_eq!(f.configure(), ERROR, "n is fixed: no Reconfiguration Mode");
    assert!(taken(&f.log).contains("no Reconfiguration Mode"));
    f.ok(f.set_f64(&[1], &[2.0]));
    f.ok(f.step(0.0, 0.1).0);
    assert_eq!(f.f64s(&[2], 1), [12.0]);
    // Reset: back to n = 2 and its start values.
    f.ok(unsafe { fmi_layer::fmi3::abi::reset::<Gains>(f.c) });
    assert_eq!(f.get_u64(&[VR_N], 1), (OK, vec![2]));
    assert_eq!(f.f64s(&[VR_G], 4), [1.0, 2.0, 3.0, 4.0]);
}

/// A message names an element of g as the FMI 3.0 description does: by the array's value
/// reference and the element's indices at the current n (not by the table row behind it, whose
/// value reference FMI 3.0 does not have). FMI 2.0 names its own variables.
#[test]
fn messages_name_elements_by_the_array_and_their_indices_at_n() {
    let f = configured(3);
    let mut g = [1.0; 6];
    for (k, name) in [(2, "g[1,3]"), (3, "g[2,1]"), (5, "g[2,3]")] {
        g[k] = f64::NAN;
        assert_eq!(f.set_f64(&[VR_G], &g), ERROR);
        let log = taken(&f.log);
        assert!(log.contains(&format!("variable '{name}' (vr {VR_G}): value NaN is not finite")), "{log}");
        g[k] = 1.0;
    }
    let two = configured(2);
    assert_eq!(two.set_f64(&[VR_G], &[1.0, 1.0, 1.0, f64::INFINITY]), ERROR);
    let log = taken(&two.log);
    assert!(log.contains(&format!("variable 'g[2,2]' (vr {VR_G}): value inf is not finite")), "{log}");
    let f2 = Fmu::<Gains>::instantiate(fmi2Type_fmi2CoSimulation, true);
    assert_eq!(f2.set_real(VR_G + 3, f64::NAN), ERROR);
    let log = f2.log.dump();
    assert!(log.contains(&format!("variable 'g[2,2]' (vr {}): value NaN is not finite", VR_G + 3)), "{log}");
}

#[test]
fn fmi2_neither_lists_nor_serves_n_and_the_elements_beyond() {
    let f = Fmu::<Gains>::instantiate(fmi2Type_fmi2CoSimulation, true);
    f.ok(f.setup(0.0, None));
    f.ok(f.enter());
    let mut i = [0];
    assert_eq!(unsafe { fmi_layer::abi::get_integer::<Gains>(f.c, [VR_N].as_ptr(), 1, i.as_mut_ptr()) }, ERROR);
    let mut x = [0.0];
    assert_eq!(unsafe { fmi_layer::abi::get_real::<Gains>(f.c, [104].as_ptr(), 1, x.as_mut_ptr()) }, ERROR);
    assert_eq!(f.real(VR_G + 3), 4.0);
    // FMI 3.0 serves n, and g through its first value reference only.
    let f3 = Fmu3::<Gains>::instantiate(CS, true);
    assert_eq!(f3.get_f64(&[104], 1).0, ERROR);
}

#[test]
fn states_restore_only_at_their_n() {
    let f = configured(3);
    f.ok(f.set_f64(&[VR_G], &[0.5; 6]));
    let bytes = f.serialized_state();
    // An FMI 3.0 instance at n = 2 refuses it, one configured to n = 3 takes it.
    let fresh = Fmu3::<Gains>::instantiate(CS, true);
    assert_eq!(fresh.restore_serialized(&bytes), ERROR);
    let log = taken(&fresh.log);
    assert!(log.contains("'n' = 3, this instance 2") && log.contains("Configuration Mode"), "{log}");
    let same = configured(3);
    same.ok(same.restore_serialized(&bytes));
    assert_eq!(same.f64s(&[VR_G], 6), [0.5; 6]);
    // An FMI 2.0 instance has n = 2 only.
    let two = Fmu::<Gains>::instantiate(fmi2Type_fmi2CoSimulation, true);
    assert_eq!(two.restore_serialized(&bytes), ERROR);
    let log = taken(&two.log);
    assert!(log.contains("'n' = 3") && log.contains("FMI 2.0 instance has its start value only"), "{log}");
    // At n = 2 states pass between the versions as before.
    let f = configured(2);
    let bytes = f.serialized_state();
    assert_eq!(two.restore_serialized(&bytes), OK, "{}", two.log.dump());
}

#[test]
fn models_without_structural_parameters_have_no_configuration_mode() {
    let f = Fmu3::<crate::common::Lag>::instantiate(CS, true);
    assert_eq!(f.configure(), ERROR);
    assert!(taken(&f.log).contains("the FMU has no structural parameters"));
}

/// A co-simulation instance in Configuration Mode (the only state `check_interface` asks for).
fn reach(state: MachineState) -> Fmu3<Gains> {
    assert_eq!(state, MachineState::ConfigurationMode);
    let f = Fmu3::<Gains>::instantiate(CS, true);
    f.ok(f.configure());
    f.log.take();
    f
}

#[test]
fn every_function_in_configuration_mode_follows_the_table() {
    let checked = check_interface::<Gains, _>(Api::Fmi3, CS, &[MachineState::ConfigurationMode], reach);
    assert_eq!(checked, 41 + 71);
}
