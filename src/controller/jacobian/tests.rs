use super::*;
use crate::controller::{ControllerOutput, ControllerParams};
use crate::fuzzy::tests::rng;
use crate::fuzzy::SETS;

/// The arguments of [`Controller::sample`] after t, in [`SampleInput`]'s order.
type Args = [f64; INPUTS];

fn sample(c: &Controller, t: f64, x: Args) -> ControllerOutput {
    c.clone().sample(t, x[0], x[1], Reference { phi: x[2], p: x[3], pdot: x[4] })
}

fn jacobian(c: &Controller, t: f64, x: Args) -> OutputJacobian {
    c.output_jacobian(t, x[0], x[1], Reference { phi: x[2], p: x[3], pdot: x[4] })
}

fn value(out: &ControllerOutput, o: SampleOutput) -> f64 {
    match o {
        SampleOutput::U => out.u,
        SampleOutput::S => out.s,
        SampleOutput::E1 => out.e1,
        SampleOutput::E2 => out.e2,
        SampleOutput::FHat => out.f_hat,
    }
}

/// A controller of `algorithm` with `m` sets and random gains, adapted over 1 s of a wandering
/// trajectory (so θ, c, σ, kp, ki and ∫s are all away from their initial values where the
/// algorithm adapts them). Φ = 0 (the sign) a quarter of the time.
fn adapted(algorithm: Algorithm, m: usize, external_reference: bool, seed: &mut u64) -> Controller {
    let mut r = || rng(seed);
    let prm = ControllerParams {
        algorithm,
        external_reference,
        k1: 0.5 + r(),
        k2: 5.0 + 50.0 * r(),
        gamma_f: 2.0 + 3.0 * r(),
        gamma_c: 5.0 + 10.0 * r(),
        gamma_sigma: 5.0 + 10.0 * r(),
        gamma_pi: 0.5 + r(),
        kp0: r(),
        ki0: r(),
        k_gain: 5.0 + 20.0 * r(),
        eta: 0.5 + 2.0 * r(),
        phi_boundary: if r() < 0.25 { 0.0 } else { 0.05 + 2.0 * r() },
        ref_amplitude: 0.5 + r(),
        ref_omega: 0.5 + 2.0 * r(),
        ..ControllerParams::with_sets(m)
    };
    let mut c = Controller::new(prm.clone()).unwrap();
    let (a, b, w) = (3.0 * r(), 3.0 * r(), 20.0 + 20.0 * r());
    let h = 1e-3;
    for k in 0..1000 {
        let t = k as f64 * h;
        let ext =
            Reference { phi: 0.3 * (w * t).sin(), p: 0.3 * w * (w * t).cos(), pdot: -0.3 * w * w * (w * t).sin() };
        c.sample(t, 1.2 * (w * t + a).sin(), 1.2 * (1.5 * w * t + b).sin(), ext);
        c.advance(t, h).unwrap();
    }
    let fuzzy = c.fuzzy();
    // Every entry changed, the largest change by at least 0.02.
    let moved = |now: &[f64], then: &[f64]| {
        let change: Vec<f64> = now.iter().zip(then).map(|(a, b)| (a - b).abs()).collect();
        change.iter().all(|d| *d > 0.0) && change.iter().any(|d| *d > 0.02)
    };
    if algorithm != Algorithm::Smc {
        assert!(moved(fuzzy.theta, &vec![0.0; m * m]), "{algorithm}: theta did not move: {:?}", fuzzy.theta);
    }
    if algorithm == Algorithm::Mfsmc {
        assert!(moved(fuzzy.c, &prm.c0) && moved(fuzzy.sigma, &prm.sigma0), "c or sigma did not move: {fuzzy:?}");
        assert!(moved(&[c.kp, c.ki, c.int_s], &[prm.kp0, prm.ki0, 0.0]), "kp {} ki {} int {}", c.kp, c.ki, c.int_s);
    }
    c
}

/// Where a point lies relative to the law's kinks.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Case {
    inside_layer: bool,
    clamped: bool,
}

/// A random point at `t` whose surface is inside the boundary layer or outside it (at least 20 %
/// of Φ from its edge; for the sign at least 0.05 from 0), and a u_max that cuts u there (to 20–80 %
/// of its unlimited value) or does not (0, or 25–125 % above it): far enough from every kink that
/// central differences do not cross one.
fn point(c: &mut Controller, t: f64, case: Case, seed: &mut u64) -> Args {
    let mut r = || rng(seed);
    let prm = c.params.clone();
    let mut x = [4.0 * r() - 2.0, 0.0, 2.0 * r() - 1.0, 2.0 * r() - 1.0, 4.0 * r() - 2.0];
    let reference = c.reference(t, Reference { phi: x[2], p: x[3], pdot: x[4] });
    let layer = prm.phi_boundary.max(0.05);
    let s = if case.inside_layer {
        layer * (1.6 * r() - 0.8)
    } else {
        layer * (1.2 + 3.0 * r()) * if r() < 0.5 { -1.0 } else { 1.0 }
    };
    x[1] = reference.p + (s - prm.k2 * (x[0] - reference.phi)) / prm.k1;
    c.params.u_max = 0.0;
    let unlimited = sample(c, t, x).u.abs();
    c.params.u_max = match (case.clamped, r() < 0.3) {
        (true, _) => unlimited * (0.2 + 0.6 * r()),
        (false, true) => 0.0,
        (false, false) => unlimited * (1.25 + r()),
    };
    x
}

/// Central differences of every output in every input.
fn central_differences(c: &Controller, t: f64, x: Args) -> OutputJacobian {
    let mut fd = OutputJacobian(SMatrix::zeros());
    for i in SampleInput::ALL {
        let h = 1e-6 * x[i as usize].abs().max(1.0);
        let (mut plus, mut minus) = (x, x);
        plus[i as usize] += h;
        minus[i as usize] -= h;
        let (hi, lo) = (sample(c, t, plus), sample(c, t, minus));
        for o in SampleOutput::ALL {
            fd.0[(o as usize, i as usize)] = (value(&hi, o) - value(&lo, o)) / (2.0 * h);
        }
    }
    fd
}

fn check(c: &Controller, t: f64, x: Args, what: &str) {
    let (exact, fd) = (jacobian(c, t, x), central_differences(c, t, x));
    for o in SampleOutput::ALL {
        for i in SampleInput::ALL {
            let (e, d) = (exact.get(o, i), fd.get(o, i));
            assert!(
                (e - d).abs() <= 1e-6 * (1.0 + d.abs()),
                "d{}/d{} = {e}, central differences {d} ({what}, t = {t}, x = {x:?})",
                o.name(),
                i.name()
            );
        }
    }
}

#[test]
fn matches_central_differences_for_every_algorithm_case_and_number_of_sets() {
    let mut seed = 0x2545_f491_4f6c_dd1d;
    let mut covered = Vec::new();
    for algorithm in Algorithm::ALL {
        for m in SETS {
            for external in [false, true] {
                for _ in 0..4 {
                    let mut c = adapted(algorithm, m, external, &mut seed);
                    // The layer matters only to the switching term, and the sign has no inside.
                    let sign = c.params.phi_boundary == 0.0;
                    let layers: &[bool] = if algorithm == Algorithm::Mfsmc || sign { &[false] } else { &[true, false] };
                    for &inside_layer in layers {
                        for clamped in [false, true] {
                            let case = Case { inside_layer, clamped };
                            for _ in 0..3 {
                                let t = 5.0 * rng(&mut seed);
                                let x = point(&mut c, t, case, &mut seed);
                                let what = format!("{algorithm} m = {m} external {external} {case:?} sign {sign}");
                                check(&c, t, x, &what);
                                covered.push((algorithm, case, sign));
                            }
                        }
                    }
                }
            }
        }
    }
    // Every algorithm met both sides of the limit, and the switching ones both sides of the layer
    // and the sign.
    for algorithm in [Algorithm::Afsmc, Algorithm::Smc] {
        for (inside_layer, sign) in [(true, false), (false, false), (false, true)] {
            for clamped in [false, true] {
                let key = (algorithm, Case { inside_layer, clamped }, sign);
                assert!(covered.contains(&key), "{key:?} not met");
            }
        }
    }
    for clamped in [false, true] {
        assert!(covered.iter().any(|(a, c, _)| *a == Algorithm::Mfsmc && c.clamped == clamped));
    }
}

/// `c` with `known` moved by `dx` (the model's coefficients rebuilt from its parameters).
fn moved(c: &Controller, known: ControllerKnown, dx: f64) -> Controller {
    use ControllerKnown as K;
    let mut c = c.clone();
    let prm = &mut c.params;
    match known {
        K::Time => unreachable!("time is an argument"),
        K::K1 => prm.k1 += dx,
        K::K2 => prm.k2 += dx,
        K::KGain => prm.k_gain += dx,
        K::Eta => prm.eta += dx,
        K::PhiBoundary => prm.phi_boundary += dx,
        K::UMax => prm.u_max += dx,
        K::RefAmplitude => prm.ref_amplitude += dx,
        K::RefOmega => prm.ref_omega += dx,
        K::RefPhase => prm.ref_phase += dx,
        K::Kp => c.kp += dx,
        K::Model(a) => {
            match a {
                AeroParameter::Alpha => prm.model.alpha += dx,
                AeroParameter::C => prm.model.c += dx,
                AeroParameter::D => prm.model.d += dx,
                _ => prm.model.a[a as usize - 1] += dx,
            }
            c.model = c.params.model.coefficients_named("model_").unwrap();
        }
    }
    c
}

/// Every known of [`ControllerKnown`]: the scalars, kp and the model's parameters.
fn knowns() -> Vec<ControllerKnown> {
    let mut all = ControllerKnown::SCALARS.to_vec();
    all.push(ControllerKnown::Kp);
    all.extend(AeroParameter::ALL.map(ControllerKnown::Model));
    all
}

/// [`Controller::known_partials`] against central differences at the points of
/// [`matches_central_differences_for_every_algorithm_case_and_number_of_sets`], the model's α off
/// the table rows (and custom coefficients half of the time); u_max = 0 (no limit) is a
/// discontinuity in u_max, where only the convention (slope 0) is checked.
#[test]
fn known_partials_match_central_differences() {
    let mut seed = 0x9e37_79b9_7f4a_7c15;
    for algorithm in Algorithm::ALL {
        for m in [2, 3] {
            for external in [false, true] {
                let mut c = adapted(algorithm, m, external, &mut seed);
                if rng(&mut seed) < 0.5 {
                    c.params.model.alpha = 16.0 + 8.0 * rng(&mut seed);
                    if (c.params.model.alpha - 21.5).abs() < 0.1 {
                        c.params.model.alpha = 20.0;
                    }
                } else {
                    c.params.model.custom_coefficients = true;
                    c.params.model.a = [-0.05, 0.02, 0.06, -0.3, 1.2];
                }
                c.model = c.params.model.coefficients_named("model_").unwrap();
                let sign = c.params.phi_boundary == 0.0;
                let layers: &[bool] = if algorithm == Algorithm::Mfsmc || sign { &[false] } else { &[true, false] };
                for &inside_layer in layers {
                    for clamped in [false, true] {
                        let t = 5.0 * rng(&mut seed);
                        let x = point(&mut c, t, Case { inside_layer, clamped }, &mut seed);
                        let r = Reference { phi: x[2], p: x[3], pdot: x[4] };
                        for known in knowns() {
                            let exact = c.known_partials(t, x[0], x[1], r, known).unwrap();
                            let what = format!("{algorithm} m = {m} external {external} {known:?} clamped {clamped}");
                            if known == ControllerKnown::UMax && c.params.u_max == 0.0 {
                                assert_eq!(exact, KnownColumn::zeros(), "{what}");
                                continue;
                            }
                            let at = |dx: f64| match known {
                                ControllerKnown::Time => sample(&c, t + dx, x),
                                _ => sample(&moved(&c, known, dx), t, x),
                            };
                            let base = match known {
                                ControllerKnown::Time => t,
                                _ => 1.0,
                            };
                            let h = 1e-6 * base.abs().max(1.0);
                            let (hi, lo) = (at(h), at(-h));
                            for o in SampleOutput::ALL {
                                let d = (value(&hi, o) - value(&lo, o)) / (2.0 * h);
                                let e = exact[o as usize];
                                // The rounding of the output itself, over 2h, counts too.
                                let y = value(&hi, o).abs();
                                assert!(
                                    (e - d).abs() <= 1e-6 * (1.0 + d.abs() + y),
                                    "d{}/d{known:?} = {e}, central differences {d} ({what}, t = {t}, x = {x:?})",
                                    o.name()
                                );
                            }
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn knowns_by_their_fmu_names() {
    use ControllerKnown as K;
    assert_eq!(K::named("K"), Some(K::KGain));
    assert_eq!(K::named("Phi"), Some(K::PhiBoundary));
    assert_eq!(K::named("kp0"), Some(K::Kp));
    assert_eq!(K::named("time"), Some(K::Time));
    assert_eq!(K::named("model_a3"), Some(K::Model(AeroParameter::A3)));
    assert_eq!(K::named("model_C"), Some(K::Model(AeroParameter::C)));
    assert_eq!(K::named("a3"), None, "the plant's name, not the model's");
    assert_eq!(K::named("gamma_f"), None);
}

/// Before any sample (the FMU before initialisation) and at adapted states with the external
/// reference. (That it changes nothing is its `&self`: the controller has no interior mutability.)
#[test]
fn answers_before_any_sample_and_for_the_external_reference() {
    let prm = ControllerParams::default();
    let fresh = Controller::new(prm.clone()).unwrap();
    let j = fresh.output_jacobian(0.3, 0.2, -0.1, Reference::default());
    // θ = 0 and kp = 0 at the start: u = −(k2/k1)·e2 + φ̈d − ki·∫s depends on p only.
    assert_eq!(j.get(SampleOutput::U, SampleInput::Phi), 0.0);
    assert_eq!(j.get(SampleOutput::U, SampleInput::P), -prm.k2 / prm.k1);
    assert_eq!(j.get(SampleOutput::S, SampleInput::Phi), prm.k2);
    assert_eq!(j.get(SampleOutput::S, SampleInput::P), prm.k1);
    assert_eq!(j.get(SampleOutput::E1, SampleInput::PhiRef), 0.0, "internal reference");
    check(&fresh, 0.3, [0.2, -0.1, 0.0, 0.0, 0.0], "before any sample");

    let mut seed = 11;
    for algorithm in Algorithm::ALL {
        let c = adapted(algorithm, 3, true, &mut seed);
        let j = c.output_jacobian(0.7, 0.4, -0.3, Reference { phi: 0.1, p: 0.2, pdot: -0.5 });
        assert!(j.is_finite());
        assert_eq!(j.get(SampleOutput::E1, SampleInput::PhiRef), -1.0);
        assert_eq!(j.get(SampleOutput::E2, SampleInput::PRef), -1.0);
        assert_eq!(j.get(SampleOutput::FHat, SampleInput::PdotRef), 0.0);
        assert_eq!(j.get(SampleOutput::S, SampleInput::PdotRef), 0.0);
    }
}

/// Cost of one `output_jacobian` against one `sample` (release: `cargo test --release -p wingrock
/// --lib -- --ignored --nocapture jacobian_cost`), side by side in one run.
#[test]
#[ignore = "timing print"]
fn jacobian_cost() {
    use std::hint::black_box;
    use std::time::Instant;
    let mut seed = 5;
    for algorithm in Algorithm::ALL {
        for m in [2, 3, 7] {
            let mut c = adapted(algorithm, m, false, &mut seed);
            let n = 200_000;
            let (mut best_sample, mut best_jacobian) = (f64::INFINITY, f64::INFINITY);
            for _ in 0..5 {
                let start = Instant::now();
                for k in 0..n {
                    let phi = 0.3 + 1e-7 * k as f64;
                    black_box(c.sample(black_box(0.5), black_box(phi), black_box(-0.2), Reference::default()));
                }
                best_sample = best_sample.min(start.elapsed().as_secs_f64() * 1e9 / n as f64);
                let start = Instant::now();
                for k in 0..n {
                    let phi = 0.3 + 1e-7 * k as f64;
                    black_box(c.output_jacobian(black_box(0.5), black_box(phi), black_box(-0.2), Reference::default()));
                }
                best_jacobian = best_jacobian.min(start.elapsed().as_secs_f64() * 1e9 / n as f64);
            }
            println!(
                "{algorithm} m = {m}: sample {best_sample:.1} ns, output_jacobian {best_jacobian:.1} ns ({:.2}x)",
                best_jacobian / best_sample
            );
        }
    }
}
