//! The FMI 3.0 archives under a Rust importer we did not write, the `fmi` crate (0.8,
//! `fmi::fmi3`): the closed loop in Co-Simulation equals, bit for bit, the same loop through the
//! FMI 2.0 archives and `fmi::fmi2` (the arrays and the enumeration read through their FMI 3.0
//! functions); the plant's runaway ends a step with fmi3Discard, `terminateSimulation` and
//! `lastSuccessfulTime`; in Model Exchange an RK4 of the plant equals the FMI 2.0 one bit for bit,
//! and leaving the admissible region sets `terminateSimulation`.

use crate::{
    common,
    fmi_crate_master::{accumulated, cosimulate_from, Ordering, Point},
    fmi_crate_model_exchange::{rk4, Me},
};

use fmi::{
    fmi3::{
        import::Fmi3Import,
        instance::{InstanceCS, InstanceME},
        CoSimulation, Common, Fmi3Error, Fmi3Model, Fmi3Res, GetSet, ModelExchange,
    },
    EventFlags,
};
use wingrock::plant::RUNAWAY_LIMIT;
use wingrock_fmus::ControllerFmu;

/// The large initial roll of the comparison, at the default α = 25 deg.
const PHI0: f64 = 0.4;
const H: f64 = 1e-3;
const STEPS: usize = 2000;

/// The FMI 3.0 archive `id` as the `fmi` crate 0.8 can read it: a copy whose model description
/// has no `unit` and `displayUnit` on its variables. fmi-schema 0.8.0 declares FMI 3.0 `Float64`
/// variables without the schema's `fmi3RealBaseAttributes` (`quantity`, `unit`, `displayUnit`,
/// `relativeQuantity`, `unbounded`) and `nominal`, and refuses unknown attributes
/// (`src/fmi3/variable/mod.rs`, `impl_float_type!`, `strict(unknown_attribute)`): it fails on
/// every `<Float64 unit=…>`, valid in FMI 3.0 (fmi3Variable.xsd, type `fmi3Float64`). Units are
/// presentation only; the binary, the instantiation token and every other attribute are the
/// archive's.
fn importable(id: &str) -> std::path::PathBuf {
    use std::io::{Read, Write};
    let path = common::fmu3_path(id);
    let mut archive = zip::ZipArchive::new(std::fs::File::open(&path).unwrap()).unwrap();
    let out = common::scratch_dir("fmi-crate-fmi3").join(format!("{id}.fmu"));
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&out).unwrap());
    for k in 0..archive.len() {
        let mut entry = archive.by_index(k).unwrap();
        let name = entry.name().to_string();
        let mut bytes = Vec::new();
        entry.read_to_end(&mut bytes).unwrap();
        if name == "modelDescription.xml" {
            let xml = String::from_utf8(bytes).unwrap();
            assert!(xml.contains(" unit=\""), "{id}: the model description has no unit attribute to strip");
            bytes = strip_attributes(&xml, &["unit", "displayUnit"]).into_bytes();
        }
        zip.start_file(name, zip::write::SimpleFileOptions::default()).unwrap();
        zip.write_all(&bytes).unwrap();
    }
    zip.finish().unwrap();
    out
}

/// `xml` without the attributes `names` on the elements inside `<ModelVariables>`.
fn strip_attributes(xml: &str, names: &[&str]) -> String {
    let (from, to) = (xml.find("<ModelVariables>").unwrap(), xml.find("</ModelVariables>").unwrap());
    let mut body = xml[from..to].to_string();
    for name in names {
        let key = format!(" {name}=\"");
        while let Some(at) = body.find(&key) {
            let end = at + key.len() + body[at + key.len()..].find('"').unwrap() + 1;
            body.replace_range(at..end, "");
        }
    }
    format!("{}{body}{}", &xml[..from], &xml[to..])
}

fn import(id: &str) -> Fmi3Import {
    let path = importable(id);
    fmi::import::from_path(&path).unwrap_or_else(|e| panic!("fmi crate cannot import {}: {e}", path.display()))
}

fn vr(import: &Fmi3Import, name: &str) -> u32 {
    let md = fmi::traits::FmiImport::model_description(import);
    md.model_variables.find_by_name(name).unwrap_or_else(|| panic!("no FMI 3.0 variable {name}")).value_reference()
}

/// The value reference of the controller's `algorithm` from our FMI 3.0 view: fmi-schema 0.8.0
/// has no `Enumeration` variables (its `ModelVariables` knows Int8 … Clock) and skips it.
fn algorithm_vr() -> u32 {
    let views = fmi_layer::fmi3::view::variables::<ControllerFmu>().unwrap();
    views.iter().find(|v| v.name == "algorithm").expect("an FMI 3.0 variable algorithm").value_reference
}

/// A co-simulation instance with the Float64 `start` values set, initialized, in Step Mode.
struct Slave {
    import: Fmi3Import,
    inst: InstanceCS,
}

impl Slave {
    fn load(id: &str, start: &[(&str, f64)]) -> Self {
        let import = import(id);
        let mut inst = import
            .instantiate_cs(id, false, false, false, false, &[])
            .unwrap_or_else(|e| panic!("{id}: fmi3InstantiateCoSimulation failed: {e}"));
        for &(name, value) in start {
            inst.set_float64(&[vr(&import, name)], &[value]).unwrap_or_else(|e| panic!("{id}: setting {name}: {e}"));
        }
        Common::enter_initialization_mode(&mut inst, None, 0.0, None).expect("fmi3EnterInitializationMode");
        Common::exit_initialization_mode(&mut inst).expect("fmi3ExitInitializationMode");
        Slave { import, inst }
    }

    fn vrs(&self, names: &[&str]) -> Vec<u32> {
        names.iter().map(|n| vr(&self.import, n)).collect()
    }

    /// fmi3DoStep from `t` over `h`: the status and (terminateSimulation, lastSuccessfulTime),
    /// which are defined unless the status is fmi3Error or fmi3Fatal.
    fn step(&mut self, t: f64, h: f64) -> (Result<Fmi3Res, Fmi3Error>, bool, f64) {
        let (mut events, mut terminate, mut early, mut last) = (true, true, true, f64::NAN);
        let r = self.inst.do_step(t, h, true, &mut events, &mut terminate, &mut early, &mut last);
        if matches!(r, Ok(_) | Err(Fmi3Error::Discard)) {
            assert!(!events && !early, "fmi3DoStep({t}, {h}): eventHandlingNeeded or earlyReturn set");
        }
        (r, terminate, last)
    }
}

/// The Gauss–Seidel loop of `fmi_crate_master` through the FMI 3.0 archives; also `theta` at the
/// end, read as one 2×2 array.
fn cosimulate3(plant_start: &[(&str, f64)], grid: &[(f64, Option<f64>)]) -> (Vec<Point>, [f64; 4]) {
    let mut plant = Slave::load("WingRockPlant", plant_start);
    let mut ctrl = Slave::load("WingRockController", &[]);
    let mut algorithm = [0i64];
    ctrl.inst.get_int64(&[algorithm_vr()], &mut algorithm).expect("fmi3GetInt64(algorithm)");
    assert_eq!(algorithm, [1], "the Enumeration algorithm starts at mfsmc = 1");
    let (p_out, p_u) = (plant.vrs(&["phi", "p"]), plant.vrs(&["u"]));
    let (c_in, c_out) = (ctrl.vrs(&["phi", "p"]), ctrl.vrs(&["u", "e1"]));
    let (mut y, mut cu, mut points) = ([0.0; 2], [0.0; 2], Vec::with_capacity(grid.len()));
    for &(t, h) in grid {
        plant.inst.get_float64(&p_out, &mut y).expect("plant fmi3GetFloat64");
        ctrl.inst.set_float64(&c_in, &y).expect("controller fmi3SetFloat64");
        ctrl.inst.get_float64(&c_out, &mut cu).expect("controller fmi3GetFloat64");
        plant.inst.set_float64(&p_u, &cu[..1]).expect("plant fmi3SetFloat64");
        points.push(Point { t, phi: y[0], p: y[1], u: cu[0], e1: cu[1] });
        if let Some(h) = h {
            for s in [&mut ctrl, &mut plant] {
                let (r, terminate, last) = s.step(t, h);
                assert!(r.is_ok() && !terminate && last == t + h, "fmi3DoStep({t}, {h}): {r:?}, {terminate}, {last}");
            }
        }
    }
    let mut theta = [f64::NAN; 4];
    ctrl.inst.get_float64(&ctrl.vrs(&["theta"]), &mut theta).expect("fmi3GetFloat64(theta), 4 values");
    Common::terminate(&mut ctrl.inst).expect("controller fmi3Terminate");
    Common::terminate(&mut plant.inst).expect("plant fmi3Terminate");
    (points, theta)
}

#[test]
fn closed_loop_equals_the_fmi2_run_bit_for_bit() {
    let start = [("phi0", PHI0)];
    let grid = accumulated(std::iter::repeat_n(H, STEPS));
    let (three, theta3) = cosimulate3(&start, &grid);
    let (two, theta2) = cosimulate_from(&start, &grid, Ordering::GaussSeidel);
    assert_eq!(three.len(), STEPS + 1);
    let bits = |p: &Point| [p.t, p.phi, p.p, p.u, p.e1].map(f64::to_bits);
    for (a, b) in three.iter().zip(&two) {
        assert_eq!(bits(a), bits(b), "FMI 3.0 {a:?} vs FMI 2.0 {b:?}");
    }
    assert_eq!(theta3.map(f64::to_bits), theta2.map(f64::to_bits), "theta: {theta3:?} vs {theta2:?}");
    // The loop did something: the roll is driven from 0.4 rad towards sin t (|e1| falls).
    let (first, last) = (three[0].e1.abs(), three[STEPS].e1.abs());
    assert!(last < 0.1 * first, "|e1| from {first} to {last}");
    assert!(theta3.iter().any(|v| *v != 0.0), "theta did not adapt: {theta3:?}");
    println!("FMI 3.0 = FMI 2.0 bit for bit over {} points; e1 {first:.3} -> {last:.2e} rad", three.len());
}

#[test]
fn runaway_ends_a_step_with_discard_terminate_and_last_successful_time() {
    // The paper's large start, open loop: finite-time escape (docs/model.md §1.3).
    let mut plant = Slave::load("WingRockPlant", &[("phi0", 1.8), ("p0", 1.0)]);
    let mut t = 0.0;
    let (r, last) = loop {
        let (r, terminate, last) = plant.step(t, H);
        if r.is_err() {
            assert!(terminate, "fmi3DoStep({t}) failed without terminateSimulation: {r:?}");
            break (r, last);
        }
        assert!(!terminate && t < 10.0, "t = {t}: terminate {terminate}");
        t += H;
    };
    assert_eq!(r, Err(Fmi3Error::Discard));
    assert_eq!(last, t, "lastSuccessfulTime is the start of the discarded step");
    let mut phi = [f64::NAN];
    plant.inst.get_float64(&plant.vrs(&["phi"]), &mut phi).expect("the state at lastSuccessfulTime is readable");
    assert!(phi[0].is_finite() && phi[0].abs() < RUNAWAY_LIMIT, "phi = {}", phi[0]);
    assert!(plant.step(t, H).0.is_err(), "a further fmi3DoStep is refused");
    Common::terminate(&mut plant.inst).expect("fmi3Terminate after the runaway");
    println!("runaway: fmi3Discard at t = {t} s, phi = {} rad", phi[0]);
}

/// A Model Exchange instance of the FMI 3.0 plant with the Float64 `start` values set, after the
/// first event update, in Continuous-Time Mode.
fn me3(start: &[(&str, f64)]) -> (Fmi3Import, InstanceME) {
    let import = import("WingRockPlant");
    let mut inst = import.instantiate_me("plant", false, false).expect("fmi3InstantiateModelExchange");
    for &(name, value) in start {
        inst.set_float64(&[vr(&import, name)], &[value]).unwrap_or_else(|e| panic!("setting {name}: {e}"));
    }
    Common::enter_initialization_mode(&mut inst, None, 0.0, None).expect("fmi3EnterInitializationMode");
    Common::exit_initialization_mode(&mut inst).expect("fmi3ExitInitializationMode");
    let mut flags = EventFlags::default();
    Common::update_discrete_states(&mut inst, &mut flags).expect("first fmi3UpdateDiscreteStates");
    assert!(!flags.terminate_simulation && !flags.discrete_states_need_update);
    ModelExchange::enter_continuous_time_mode(&mut inst).expect("fmi3EnterContinuousTimeMode");
    (import, inst)
}

fn derivatives3(inst: &mut InstanceME, t: f64, x: &[f64]) -> Vec<f64> {
    ModelExchange::set_time(inst, t).expect("fmi3SetTime");
    ModelExchange::set_continuous_states(inst, x).expect("fmi3SetContinuousStates");
    let mut dx = vec![f64::NAN; x.len()];
    ModelExchange::get_continuous_state_derivatives(inst, &mut dx).expect("fmi3GetContinuousStateDerivatives");
    dx
}

/// fmi3CompletedIntegratorStep at (t, x): (enterEventMode, terminateSimulation) and the status.
fn complete3(inst: &mut InstanceME, t: f64, x: &[f64]) -> (Result<Fmi3Res, Fmi3Error>, bool, bool) {
    ModelExchange::set_time(inst, t).expect("fmi3SetTime");
    ModelExchange::set_continuous_states(inst, x).expect("fmi3SetContinuousStates");
    let (mut enter, mut terminate) = (true, true);
    let r = ModelExchange::completed_integrator_step(inst, true, &mut enter, &mut terminate);
    (r, enter, terminate)
}

#[test]
fn model_exchange_rk4_equals_the_fmi2_run_bit_for_bit() {
    let start = [("phi0", PHI0), ("p0", 0.05), ("u", 0.1), ("d_ext", -0.2)];
    let mut two = Me::load(&start);
    let (_import, mut inst) = me3(&start);
    let n = ModelExchange::get_number_of_continuous_states(&mut inst).expect("fmi3GetNumberOfContinuousStates");
    let (mut x2, mut x3) = (two.states(), vec![f64::NAN; n]);
    ModelExchange::get_continuous_states(&mut inst, &mut x3).expect("fmi3GetContinuousStates");
    assert_eq!(x3.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), x2.iter().map(|v| v.to_bits()).collect::<Vec<_>>());
    let mut t = 0.0;
    for k in 1..=STEPS {
        x2 = two.rk4(t, &x2, H);
        x3 = rk4(|t, x| derivatives3(&mut inst, t, x), t, &x3, H);
        t = k as f64 * H;
        assert!(!two.accept(t, &x2));
        let (r, enter, terminate) = complete3(&mut inst, t, &x3);
        assert!(r.is_ok() && !enter && !terminate, "fmi3CompletedIntegratorStep at t = {t}: {r:?}");
        assert!(x2.iter().zip(&x3).all(|(a, b)| a.to_bits() == b.to_bits()), "t = {t}: {x3:?} vs {x2:?}");
    }
    let moved = two.phi_p(&x2);
    assert!(moved[0] != PHI0, "phi did not move: {moved:?}");
    println!("ME RK4, FMI 3.0 = FMI 2.0 bit for bit over {STEPS} steps; (phi, p)(2 s) = {moved:?}");

    // A step that ends outside the admissible region: terminateSimulation with fmi3Warning,
    // from fmi3CompletedIntegratorStep and from the event update.
    let mut outside = x3.clone();
    let at = x3.iter().position(|v| v.to_bits() == moved[0].to_bits()).expect("phi in the state vector");
    outside[at] = 2.0 * RUNAWAY_LIMIT;
    let (r, enter, terminate) = complete3(&mut inst, t + H, &outside);
    assert_eq!((r, enter, terminate), (Ok(Fmi3Res::Warning), false, true));
    let (_import, mut inst) = me3(&start);
    ModelExchange::set_continuous_states(&mut inst, &outside).expect("fmi3SetContinuousStates");
    Common::enter_event_mode(&mut inst).expect("fmi3EnterEventMode");
    let mut flags = EventFlags::default();
    let r = Common::update_discrete_states(&mut inst, &mut flags);
    assert_eq!(r, Ok(Fmi3Res::Warning));
    assert!(flags.terminate_simulation, "fmi3UpdateDiscreteStates outside the region: no terminateSimulation");
    Common::terminate(&mut inst).expect("fmi3Terminate");
}
