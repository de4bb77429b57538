//! `WingRockController`: MF-SMC and the baselines of SPEC §2 as an FMU model (m = 2 sets per input).

use fmi2_export::{EnumerationItem, EnumerationType, Model, Variable};
use serde::{Deserialize, Serialize};
use wingrock::fuzzy::INPUTS;
use wingrock::{Algorithm, Controller, ControllerOutput, ControllerParams, Reference};

/// Gaussian sets per input: the variable table has `c[i,j]`, `sigma[i,j]` for j = 1, 2.
const SETS: usize = 2;

/// Parameters and inputs as set by the master; the controller exists from initialization on.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct ControllerFmu {
    params: ControllerParams,
    phi: f64,
    p: f64,
    reference: Reference,
    ctrl: Option<Controller>,
    out: ControllerOutput,
    /// `out` was computed from the current inputs at the current time.
    sampled: bool,
}

impl ControllerFmu {
    fn set_input(&mut self, set: impl FnOnce(&mut Self)) {
        set(self);
        self.sampled = false;
    }
    fn theta(&self, k: usize) -> f64 {
        self.ctrl.as_ref().map_or(0.0, |c| c.fuzzy().theta[k])
    }
    fn centre(&self, k: usize) -> f64 {
        self.ctrl.as_ref().map_or(self.params.c0[k], |c| c.fuzzy().c[k])
    }
    fn width(&self, k: usize) -> f64 {
        self.ctrl.as_ref().map_or(self.params.sigma0[k], |c| c.fuzzy().sigma[k])
    }
    fn kp(&self) -> f64 {
        self.ctrl.as_ref().map_or(self.params.kp0, Controller::kp)
    }
    fn ki(&self) -> f64 {
        self.ctrl.as_ref().map_or(self.params.ki0, Controller::ki)
    }
}

type V = Variable<ControllerFmu>;

/// Value references of the inputs, for the outputs' dependencies.
const PHI: u32 = 0;
const P: u32 = 1;
const PHI_REF: u32 = 2;
const P_REF: u32 = 3;
const PDOT_REF: u32 = 4;

/// A real parameter bound to a field of `ControllerParams`.
macro_rules! param {
    ($name:literal, $vr:literal, $desc:literal, $($field:tt)+) => {
        V::real($name, $vr, $desc, |m| m.params.$($field)+).set_real(|m, v| m.params.$($field)+ = v).parameter()
    };
}

/// The four entries `name[i,j]` (set j of input i; input 1 is phi in rad, input 2 is p in rad/s).
macro_rules! grid4 {
    ($name:literal, $vr:literal, $desc:literal, $get:ident) => {
        [
            grid4!(@one $name, "[1,1]", $vr, 0, $desc, " of set 1 of phi", "rad", $get),
            grid4!(@one $name, "[1,2]", $vr + 1, 1, $desc, " of set 2 of phi", "rad", $get),
            grid4!(@one $name, "[2,1]", $vr + 2, 2, $desc, " of set 1 of p", "rad/s", $get),
            grid4!(@one $name, "[2,2]", $vr + 3, 3, $desc, " of set 2 of p", "rad/s", $get),
        ]
    };
    (@one $name:literal, $idx:literal, $vr:expr, $k:literal, $desc:literal, $set:literal, $unit:literal, $get:ident) => {
        V::real(concat!($name, $idx), $vr, concat!($desc, $set), |m| m.$get($k)).output().unit($unit)
    };
}

const fn cat<const A: usize, const B: usize, const N: usize>(a: [V; A], b: [V; B]) -> [V; N] {
    assert!(A + B == N);
    let mut out = [a[0]; N];
    let mut i = 0;
    while i < A {
        out[i] = a[i];
        i += 1;
    }
    while i < N {
        out[i] = b[i - A];
        i += 1;
    }
    out
}

const SIGNALS: [V; 12] = [
    V::real("phi", PHI, "Measured roll angle (from the plant)", |m| m.phi)
        .set_real(|m, v| m.set_input(|m| m.phi = v))
        .input()
        .unit("rad"),
    V::real("p", P, "Measured roll rate (from the plant)", |m| m.p)
        .set_real(|m, v| m.set_input(|m| m.p = v))
        .input()
        .unit("rad/s"),
    V::real("phi_ref", PHI_REF, "External reference roll angle (if external_reference)", |m| m.reference.phi)
        .set_real(|m, v| m.set_input(|m| m.reference.phi = v))
        .input()
        .unit("rad"),
    V::real("p_ref", P_REF, "External reference roll rate (if external_reference)", |m| m.reference.p)
        .set_real(|m, v| m.set_input(|m| m.reference.p = v))
        .input()
        .unit("rad/s"),
    V::real("pdot_ref", PDOT_REF, "External reference roll acceleration (if external_reference)", |m| m.reference.pdot)
        .set_real(|m, v| m.set_input(|m| m.reference.pdot = v))
        .input()
        .unit("rad/s2"),
    V::real("u", 10, "Control input to the plant", |m| m.out.u)
        .output()
        .unit("rad/s2")
        .depends_on(&[PHI, P, PHI_REF, P_REF, PDOT_REF]),
    V::real("s", 11, "Sliding surface s = k1*e2 + k2*e1", |m| m.out.s)
        .output()
        .unit("rad/s")
        .depends_on(&[PHI, P, PHI_REF, P_REF]),
    V::real("e1", 12, "Position error phi - phi_d", |m| m.out.e1).output().unit("rad").depends_on(&[PHI, PHI_REF]),
    V::real("e2", 13, "Velocity error p - p_d", |m| m.out.e2).output().unit("rad/s").depends_on(&[P, P_REF]),
    V::real("f_hat", 14, "Estimate of f(phi, p): fuzzy output, or the model for smc", |m| m.out.f_hat)
        .output()
        .unit("rad/s2")
        .depends_on(&[PHI, P]),
    V::real("kp", 15, "Adaptive proportional gain of u_PI", |m| m.kp()).output().unit("1/s"),
    V::real("ki", 16, "Adaptive integral gain of u_PI", |m| m.ki()).output().unit("1/s2"),
];

const ADAPTED: [V; 12] = {
    let theta = [
        V::real("theta[1]", 20, "Fuzzy consequent of rule (1,1) (set j1 of phi, set j2 of p)", |m| m.theta(0))
            .output()
            .unit("rad/s2"),
        V::real("theta[2]", 21, "Fuzzy consequent of rule (1,2) (set j1 of phi, set j2 of p)", |m| m.theta(1))
            .output()
            .unit("rad/s2"),
        V::real("theta[3]", 22, "Fuzzy consequent of rule (2,1) (set j1 of phi, set j2 of p)", |m| m.theta(2))
            .output()
            .unit("rad/s2"),
        V::real("theta[4]", 23, "Fuzzy consequent of rule (2,2) (set j1 of phi, set j2 of p)", |m| m.theta(3))
            .output()
            .unit("rad/s2"),
    ];
    let c = grid4!("c", 24, "Adapted centre", centre);
    let sigma = grid4!("sigma", 28, "Adapted width", width);
    cat::<8, 4, 12>(cat::<4, 4, 8>(theta, c), sigma)
};

const PARAMETERS: [V; 38] = [
    V::enumeration("algorithm", 100, "Control law", "Algorithm", |m| m.params.algorithm as i32)
        .set_integer(|m, v| {
            if let Some(a) = Algorithm::from_value(v) {
                m.params.algorithm = a
            }
        })
        .parameter(),
    param!("k1", 101, "Surface gain on e2 (k1 > 0)", k1),
    param!("k2", 102, "Surface gain on e1 (k2 > 0)", k2).unit("1/s"),
    param!("gamma_f", 103, "Adaptation gain of theta", gamma_f),
    param!("gamma_c", 104, "Adaptation gain of the centres", gamma_c),
    param!("gamma_sigma", 105, "Adaptation gain of the widths", gamma_sigma),
    param!("gamma_pi", 106, "Adaptation gain of kp and ki", gamma_pi),
    param!("M_f", 107, "Projection bound on the norm of theta", m_f),
    param!("M_c", 108, "Projection bound on the centres", m_c),
    param!("sigma_min", 109, "Lower bound of the widths", sigma_min),
    param!("sigma_max", 110, "Upper bound of the widths", sigma_max),
    param!("c0[1,1]", 111, "Initial centre of set 1 of phi", c0[0]).unit("rad"),
    param!("c0[1,2]", 112, "Initial centre of set 2 of phi", c0[1]).unit("rad"),
    param!("c0[2,1]", 113, "Initial centre of set 1 of p", c0[2]).unit("rad/s"),
    param!("c0[2,2]", 114, "Initial centre of set 2 of p", c0[3]).unit("rad/s"),
    param!("sigma0[1,1]", 115, "Initial width of set 1 of phi", sigma0[0]).unit("rad"),
    param!("sigma0[1,2]", 116, "Initial width of set 2 of phi", sigma0[1]).unit("rad"),
    param!("sigma0[2,1]", 117, "Initial width of set 1 of p", sigma0[2]).unit("rad/s"),
    param!("sigma0[2,2]", 118, "Initial width of set 2 of p", sigma0[3]).unit("rad/s"),
    param!("kp0", 119, "Initial kp", kp0).unit("1/s"),
    param!("ki0", 120, "Initial ki", ki0).unit("1/s2"),
    param!("K", 121, "Linear reaching gain of smc and afsmc", k_gain).unit("1/s"),
    param!("eta", 122, "Switching gain of smc and afsmc", eta).unit("rad/s2"),
    param!("Phi", 123, "Boundary layer of sat(s/Phi); 0 = sign(s)", phi_boundary).unit("rad/s"),
    param!("u_max", 124, "Actuator limit on |u|; 0 = none", u_max).unit("rad/s2").min(0.0),
    V::boolean("external_reference", 125, "Track phi_ref, p_ref, pdot_ref instead of the internal sine", |m| {
        m.params.external_reference
    })
    .set_boolean(|m, v| m.params.external_reference = v)
    .parameter(),
    param!("ref_amplitude", 126, "Internal reference amplitude A of A*sin(Omega*t + psi)", ref_amplitude).unit("rad"),
    param!("ref_omega", 127, "Internal reference frequency Omega", ref_omega).unit("rad/s"),
    param!("ref_phase", 128, "Internal reference phase psi", ref_phase).unit("rad"),
    param!("model_alpha", 129, "Angle of attack of the model smc cancels", model.alpha).unit("deg").min(15.0).max(25.0),
    V::boolean("model_custom_coefficients", 130, "smc model uses model_a1..a5 instead of the table", |m| {
        m.params.model.custom_coefficients
    })
    .set_boolean(|m, v| m.params.model.custom_coefficients = v)
    .parameter(),
    param!("model_a1", 131, "smc model coefficient a1 (if model_custom_coefficients)", model.a[0]),
    param!("model_a2", 132, "smc model coefficient a2 (if model_custom_coefficients)", model.a[1]),
    param!("model_a3", 133, "smc model coefficient a3 (if model_custom_coefficients)", model.a[2]),
    param!("model_a4", 134, "smc model coefficient a4 (if model_custom_coefficients)", model.a[3]),
    param!("model_a5", 135, "smc model coefficient a5 (if model_custom_coefficients)", model.a[4]),
    param!("model_C", 136, "smc model C", model.c),
    param!("model_D", 137, "smc model D", model.d),
];

const TABLE: [V; 62] = cat::<24, 38, 62>(cat::<12, 12, 24>(SIGNALS, ADAPTED), PARAMETERS);

const ALGORITHM: EnumerationType = EnumerationType {
    name: "Algorithm",
    description: "Control law of WingRockController",
    items: &[
        EnumerationItem {
            name: "mfsmc",
            value: 1,
            description: "Moving-fuzzy SMC (adapted theta, centres, widths; adaptive PI)",
        },
        EnumerationItem { name: "afsmc", value: 2, description: "Adaptive fuzzy SMC with fixed membership functions" },
        EnumerationItem { name: "smc", value: 3, description: "Classical SMC with the true model" },
    ],
};

impl ControllerFmu {
    /// Samples the inputs at `time` (u is direct feedthrough); Err if the outputs are not finite,
    /// so no NaN reaches the master.
    fn sample(&mut self, time: f64) -> Result<(), String> {
        let (phi, p, r) = (self.phi, self.p, self.reference);
        self.sampled = false;
        let out = match &mut self.ctrl {
            Some(c) => c.checked_sample(time, phi, p, r),
            // Before initialization: what the controller would answer with the current parameters.
            None => Controller::new(self.params.clone())
                .map_or(Ok(ControllerOutput::default()), |mut c| c.checked_sample(time, phi, p, r)),
        };
        self.out = out.map_err(|e| format!("{e}; inputs phi = {phi}, p = {p}"))?;
        self.sampled = self.ctrl.is_some();
        Ok(())
    }
}

impl Model for ControllerFmu {
    const MODEL_IDENTIFIER: &'static str = "WingRockController";
    const MODEL_NAME: &'static str = "WingRockController";
    /// Ends with the fingerprint of the model description (checked by a test).
    const GUID: &'static str = "{6f1c2a4e-9b3d-4e57-8a22-f79a49744e7f}";
    const DESCRIPTION: &'static str =
        "Moving-fuzzy sliding-mode controller for wing rock (SMC and adaptive fuzzy SMC baselines)";
    const VARIABLES: &'static [Variable<Self>] = &TABLE;
    const UNITS: &'static [fmi2_export::Unit] = crate::units::UNITS;
    const ENUMERATIONS: &'static [EnumerationType] = &[ALGORITHM];
    const DEFAULT_EXPERIMENT: fmi2_export::DefaultExperiment = crate::DEFAULT_EXPERIMENT;
    const GENERATION_TOOL: &'static str = crate::GENERATION_TOOL;

    fn initialize(&mut self, _start_time: f64) -> Result<(), String> {
        self.ctrl = Some(Controller::new(self.params.clone()).map_err(|e| e.to_string())?);
        self.sampled = false;
        Ok(())
    }

    fn restored(&mut self, initialized: bool) -> Result<(), String> {
        let p = &self.params;
        if p.sets != SETS || p.c0.len() != INPUTS * SETS || p.sigma0.len() != INPUTS * SETS {
            return Err(format!(
                "{} sets per input with {} initial centres and {} widths; this FMU has {SETS} sets per input",
                p.sets,
                p.c0.len(),
                p.sigma0.len()
            ));
        }
        self.ctrl = match (&self.ctrl, initialized) {
            (Some(c), true) if c.params() == &self.params => Some(c.rebuilt()?),
            (Some(_), true) => return Err("the controller's parameters differ from the parameter variables".into()),
            (None, false) => None,
            (c, _) => {
                return Err(format!(
                    "the controller is {} but the state was taken {} initialization",
                    if c.is_some() { "built" } else { "missing" },
                    if initialized { "after" } else { "before" }
                ))
            }
        };
        self.sampled = false; // sample again from the restored inputs and states
        Ok(())
    }

    fn update_outputs(&mut self, time: f64) -> Result<(), String> {
        self.sample(time)
    }

    fn do_step(&mut self, time: f64, step: f64) -> Result<(), String> {
        if !self.sampled {
            self.sample(time)?;
        }
        let ctrl = self.ctrl.as_mut().ok_or("controller not initialized")?;
        ctrl.advance(time, step).map_err(|e| format!("{e}; step refused, states kept"))?;
        self.sampled = false;
        Ok(())
    }
}
