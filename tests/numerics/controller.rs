//! The controller's laws through the public API: the sign of the adaptive PI law (by behaviour,
//! and by a flipped test double that must diverge), and the supported numbers of sets.

use wingrock::{
    cases::paper_cases,
    controller::SampledController,
    fuzzy::SETS,
    metrics::RunMetrics,
    sim::{run_closed_loop, simulate, Grid, Sample},
    Algorithm, Controller, ControllerError, ControllerOutput, ControllerParams, Plant, PlantParams, Reference,
};

/// One step with s ≠ 0 moves the PI gains as k̇p = γPI·k1·s², k̇i = γPI·k1·s·∫s dt say.
#[test]
fn one_step_moves_the_pi_gains_the_way_of_the_law() {
    let prm = ControllerParams { kp0: 0.5, ki0: -0.2, ..ControllerParams::default() };
    let (h, rate) = (1e-3, prm.gamma_pi * prm.k1);
    let mut c = Controller::new(prm.clone()).unwrap();
    // s = k1·(p − φ̇d) + k2·(φ − φd) at t = 0, where φd = 0, φ̇d = 1.
    let s1 = c.sample(0.0, 0.2, 0.05, Reference::default()).s;
    assert_eq!(s1, prm.k1 * (0.05 - 1.0) + prm.k2 * 0.2);
    c.advance(0.0, h).unwrap();
    assert!(c.kp() > prm.kp0, "s ≠ 0 must raise kp: {}", c.kp());
    assert!((c.kp() - (prm.kp0 + h * rate * s1 * s1)).abs() < 1e-15);
    assert_eq!(c.ki(), prm.ki0, "∫s = 0 over the first step");
    // Now ∫s = h·s1 > 0; a negative s raises kp again and lowers ki.
    let s2 = c.sample(h, -0.3, 0.0, Reference::default()).s;
    assert!(s2 < 0.0);
    let kp1 = c.kp();
    c.advance(h, h).unwrap();
    assert!(c.kp() > kp1 && (c.kp() - (kp1 + h * rate * s2 * s2)).abs() < 1e-15, "{}", c.kp());
    assert!(c.ki() < prm.ki0 && (c.ki() - (prm.ki0 + h * rate * s2 * (h * s1))).abs() < 1e-15, "{}", c.ki());
}

/// Test double: MF-SMC whose adaptive PI term follows the law with `sign` (+1: docs/model.md §2.4's law,
/// −1: flipped). It wraps the product with γPI = kp0 = ki0 = 0 (whose own PI term then stays 0)
/// and adds its own term to u.
struct PiLawDouble {
    inner: Controller,
    sign: f64,
    gamma_pi: f64,
    k1: f64,
    kp: f64,
    ki: f64,
    int_s: f64,
    s: f64,
}

impl PiLawDouble {
    fn new(prm: &ControllerParams, sign: f64) -> Self {
        assert!(prm.algorithm == Algorithm::Mfsmc && prm.u_max == 0.0, "the double adds to an unlimited u");
        let inner = Controller::new(ControllerParams { gamma_pi: 0.0, kp0: 0.0, ki0: 0.0, ..prm.clone() }).unwrap();
        let (gamma_pi, k1, kp, ki) = (prm.gamma_pi, prm.k1, prm.kp0, prm.ki0);
        Self { inner, sign, gamma_pi, k1, kp, ki, int_s: 0.0, s: 0.0 }
    }
}

impl SampledController for PiLawDouble {
    fn checked_sample(
        &mut self,
        t: f64,
        phi: f64,
        p: f64,
        ext: Reference,
    ) -> Result<ControllerOutput, ControllerError> {
        let mut out = self.inner.checked_sample(t, phi, p, ext)?;
        out.u -= self.kp * out.s + self.ki * self.int_s;
        self.s = out.s;
        Ok(out)
    }

    fn advance(&mut self, t: f64, h: f64) -> Result<(), ControllerError> {
        self.inner.advance(t, h)?;
        let rate = self.sign * self.gamma_pi * self.k1 * self.s;
        (self.kp, self.ki, self.int_s) =
            (self.kp + h * rate * self.s, self.ki + h * rate * self.int_s, self.int_s + h * self.s);
        Ok(())
    }
}

/// The large case over 0.25 s: every sample, or where it stopped, and the peak |e1|.
fn quarter_second(controller: &mut impl SampledController) -> (Vec<Sample>, bool, f64) {
    let mut p = Plant::new(&PlantParams { phi0: 1.8, p0: 1.0, ..PlantParams::default() }).unwrap();
    let mut rows = Vec::new();
    let r = run_closed_loop(
        &mut p,
        controller,
        Grid { step: 1e-3, stop: 0.25 }.points(),
        Reference::default(),
        |s, _, _| rows.push(*s),
    );
    let peak = rows.iter().fold(0.0_f64, |m, s| m.max(s.e1.abs()));
    (rows, r.is_err(), peak)
}

#[test]
fn the_pi_law_double_with_the_spec_sign_is_the_product() {
    let prm = ControllerParams { kp0: 0.7, ki0: 0.1, ..ControllerParams::default() };
    let (product, ..) = quarter_second(&mut Controller::new(prm.clone()).unwrap());
    let (double, ..) = quarter_second(&mut PiLawDouble::new(&prm, 1.0));
    assert_eq!(product.len(), 251);
    assert_eq!(product, double, "the double must be the product's law exactly");
}

#[test]
fn flipping_the_pi_law_sign_diverges_within_a_quarter_second() {
    // Guards the sign of k̇p = γPI·k1·s²: with it flipped, the loop must blow up within 0.25 s.
    let (_, failed, peak) = quarter_second(&mut PiLawDouble::new(&ControllerParams::default(), -1.0));
    assert!(failed || peak > 100.0, "flipped PI law did not diverge: peak |e1| = {peak}");
    let (_, failed, peak) = quarter_second(&mut Controller::new(ControllerParams::default()).unwrap());
    assert!(!failed && peak < 1.81, "correct law: failed {failed}, peak |e1| {peak}");
}

#[test]
fn every_supported_number_of_sets_runs_and_others_are_refused() {
    let plant = &paper_cases()[5].plant; // alpha 25, large
    for m in SETS {
        let c = ControllerParams::with_sets(m);
        let samples = simulate(plant, &c, Grid { step: 1e-3, stop: 2.0 }).unwrap();
        let fz = Controller::new(c).unwrap();
        assert_eq!((fz.fuzzy().theta.len(), fz.fuzzy().c.len()), (m * m, 2 * m));
        assert!(RunMetrics::of(&samples).settling_position.is_some(), "m = {m}");
    }
    for m in [1, SETS.end() + 1] {
        let e = ControllerParams::with_sets(m).validate().unwrap_err();
        assert!(e.name == "sets" && e.to_string().contains("supported are 2 to 7"), "m = {m}: {e}");
        assert_eq!(Controller::new(ControllerParams::with_sets(m)).unwrap_err(), e);
    }
}
