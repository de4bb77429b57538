//! The derivative functions through the C ABI with every known the `ModelStructure` lists: FMI
//! 3.0 lists `time` and parameters among the dependencies of outputs and state derivatives, and
//! fmi3GetDirectionalDerivative and fmi3GetAdjointDerivative answer for them exactly where the
//! standard counts them as knowns (§2.2.12: what the master can change in the current state):
//! `time` always, every parameter in Initialization Mode, the tunable ones in Step Mode and Event
//! Mode, none in Continuous-Time Mode; elsewhere they refuse with fmi3Error and say why. FMI 2.0
//! (fmi2GetDirectionalDerivative): `time` (declared `independent`, §2.1.9) always, parameters in
//! Initialization Mode only (§2.2.8).

use fmi_layer::ffi::fmi2Type_fmi2CoSimulation;
use fmi_layer::fmi3::abi as abi3;
use fmi_layer::{Interface, Model};
use fmi_layer_testing::{vr, vr3, Fmu, Fmu3, ERROR, OK};
use wingrock_fmus::{ActuatorFmu, ControllerFmu, PlantFmu};

/// Which of the two functions.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Derivative {
    Directional,
    Adjoint,
}

const BOTH: [Derivative; 2] = [Derivative::Directional, Derivative::Adjoint];

/// The function `d` of `unknowns` against `knowns` with `seed`: status and sensitivity (of
/// `n_out` values).
fn call<M: Model>(
    f: &Fmu3<M>,
    d: Derivative,
    unknowns: &[u32],
    knowns: &[u32],
    seed: &[f64],
    n_out: usize,
) -> (u32, Vec<f64>) {
    let fun = match d {
        Derivative::Directional => abi3::get_directional_derivative::<M>,
        Derivative::Adjoint => abi3::get_adjoint_derivative::<M>,
    };
    let mut out = vec![f64::NAN; n_out];
    let s = unsafe {
        fun(
            f.c,
            unknowns.as_ptr(),
            unknowns.len(),
            knowns.as_ptr(),
            knowns.len(),
            seed.as_ptr(),
            seed.len(),
            out.as_mut_ptr(),
            out.len(),
        )
    };
    (s, out)
}

/// ∂unknown/∂known (scalars) through `d` with seed 1.
fn partial<M: Model>(f: &Fmu3<M>, d: Derivative, unknown: &str, known: &str) -> (u32, f64) {
    let (s, out) = call(f, d, &[vr3::<M>(unknown)], &[vr3::<M>(known)], &[1.0], 1);
    (s, out[0])
}

/// A co-simulation instance of `M` in Initialization Mode at t0 with the Float64 values `reals`.
fn initializing<M: Model>(interface: Interface, t0: f64, reals: &[(&str, f64)]) -> Fmu3<M> {
    let f = Fmu3::<M>::instantiate(interface, false);
    for (name, v) in reals {
        f.ok(f.set_f64(&[vr3::<M>(name)], &[*v]));
    }
    f.ok(f.enter(t0, None));
    f
}

/// Both functions refuse ∂unknown/∂known with a message containing `needle`; the instance answers
/// on afterwards (∂unknown/∂`allowed`).
fn refused<M: Model>(f: &Fmu3<M>, unknown: &str, known: &str, n_known: usize, needle: &str, allowed: &str) {
    for d in BOTH {
        let (u, k) = ([vr3::<M>(unknown)], [vr3::<M>(known)]);
        let (seed, n_out) = match d {
            Derivative::Directional => (vec![1.0; n_known], 1),
            Derivative::Adjoint => (vec![1.0], n_known),
        };
        let (s, out) = call(f, d, &u, &k, &seed, n_out);
        assert_eq!(s, ERROR, "{d:?} of {unknown} against {known}");
        assert!(out.iter().all(|v| v.is_nan()), "a refused call wrote {out:?}");
        assert!(f.log.contains(needle), "{d:?}: no '{needle}' in {}", f.log.dump());
        let (s, v) = partial(f, d, unknown, allowed);
        f.ok(s);
        assert!(v.is_finite());
    }
}

/// ∂der(p)/∂t = −Ad·ωd·sin(ωd·t) (the disturbance Ad·cos(ωd·t)), in every state the function is
/// called in, and the controller's u and s against time through the internal reference.
#[test]
fn time_is_a_known_with_its_exact_partial() {
    let (ad, omega_d) = (1.5, 7.0);
    let expected = |t: f64| -ad * omega_d * (omega_d * t).sin();
    let f = initializing::<PlantFmu>(Interface::CoSimulation, 0.3, &[("Ad", ad), ("omega_d", omega_d)]);
    for d in BOTH {
        let (s, v) = partial(&f, d, "der(p)", "time");
        f.ok(s);
        assert!((v - expected(0.3)).abs() <= 1e-14 * expected(0.3).abs(), "{d:?} in Initialization Mode: {v}");
        assert_eq!(partial(&f, d, "der(phi)", "time"), (OK, 0.0), "not listed: 0");
        assert_eq!(partial(&f, d, "f", "time"), (OK, 0.0));
    }
    f.ok(f.exit());
    for k in 0..200 {
        f.ok(f.step(0.3 + k as f64 * 1e-3, 1e-3).0);
    }
    let t = 0.3 + 200.0 * 1e-3;
    for d in BOTH {
        let (s, v) = partial(&f, d, "der(p)", "time");
        f.ok(s);
        assert!(
            (v - expected(t)).abs() <= 1e-12 * expected(t).abs(),
            "{d:?} in Step Mode at t = {t}: {v} vs {}",
            expected(t)
        );
    }
    // The controller's internal reference phi_d = A*sin(Omega*t): e1 = phi - phi_d.
    let c = initializing::<ControllerFmu>(Interface::CoSimulation, 0.4, &[("ref_amplitude", 0.5), ("ref_omega", 2.0)]);
    c.ok(c.exit());
    for d in BOTH {
        let (s, v) = partial(&c, d, "e1", "time");
        c.ok(s);
        assert!((v + 0.5 * 2.0 * (0.8f64).cos()).abs() < 1e-15, "{d:?}: {v}");
        let (s, v) = partial(&c, d, "u", "time");
        c.ok(s);
        assert!(v.is_finite() && v != 0.0);
        assert_eq!(partial(&c, d, "f_hat", "time"), (OK, 0.0), "f_hat does not depend on time");
    }
}

/// Every parameter is a known in Initialization Mode, exactly: the plant's f against its
/// coefficients' scale C, der(p) against the start values (the states then) and the disturbance,
/// the actuator's der(u) against u0; an array parameter (the controller's c0 of c) element by
/// element, in both functions.
#[test]
fn parameters_are_knowns_in_initialization_mode() {
    let f = initializing::<PlantFmu>(Interface::CoSimulation, 0.0, &[("phi0", 0.4), ("p0", -0.7), ("C", 0.3)]);
    let x = f.f64s(&[vr3::<PlantFmu>("f")], 1)[0];
    for d in BOTH {
        // f = C*(a1*phi + ... ) - D*p is C times the bracket, minus D*p: df/dC = (f + D*p)/C.
        let (s, v) = partial(&f, d, "f", "C");
        f.ok(s);
        assert!((v - (x + 0.001 * -0.7) / 0.3).abs() < 1e-12 * (1.0 + v.abs()), "{d:?}: {v}");
        assert_eq!(partial(&f, d, "f", "D"), (OK, 0.7));
        assert_eq!(partial(&f, d, "phi", "phi0"), (OK, 1.0));
        assert_eq!(partial(&f, d, "der(phi)", "p0"), (OK, 1.0));
        assert_eq!(partial(&f, d, "der(p)", "Ad"), (OK, 1.0), "cos(0)");
        assert_eq!(partial(&f, d, "der(p)", "omega_d"), (OK, 0.0), "-Ad*t*sin(0)");
        // der(p) against phi0 is its derivative against phi: the start value is the state.
        let (s, by_state) = partial(&f, d, "der(p)", "phi");
        f.ok(s);
        assert_eq!(partial(&f, d, "der(p)", "phi0"), (OK, by_state));
        assert_eq!(partial(&f, d, "f", "Ad"), (OK, 0.0), "not listed");
    }
    let a = initializing::<ActuatorFmu>(Interface::ModelExchange, 0.0, &[("u0", 0.5), ("u_cmd", 1.0)]);
    for d in BOTH {
        assert_eq!(partial(&a, d, "der(u)", "u0"), (OK, -1.0 / 0.02));
        assert_eq!(partial(&a, d, "der(u)", "tau"), (OK, -((1.0 - 0.5) / 0.02) / 0.02));
        assert_eq!(partial(&a, d, "u", "u0"), (OK, 1.0));
    }
    let c = initializing::<ControllerFmu>(Interface::CoSimulation, 0.0, &[]);
    let (array, start) = ([vr3::<ControllerFmu>("c")], [vr3::<ControllerFmu>("c0")]);
    let (s, out) = call(&c, Derivative::Directional, &array, &start, &[1.0, 2.0, 3.0, 4.0], 4);
    c.ok(s);
    assert_eq!(out, [1.0, 2.0, 3.0, 4.0], "c = c0 element by element before initialization");
    let (s, out) = call(&c, Derivative::Adjoint, &array, &start, &[1.0, -2.0, 3.0, -4.0], 4);
    c.ok(s);
    assert_eq!(out, [1.0, -2.0, 3.0, -4.0]);
    let (s, out) = call(&c, Derivative::Directional, &array, &[vr3::<ControllerFmu>("sigma0")], &[1.0; 4], 4);
    c.ok(s);
    assert_eq!(out, [0.0; 4], "c does not depend on sigma0");
}

/// After initialization the tunable parameters are knowns in Step Mode and Event Mode, the
/// fixed ones are not; in Continuous-Time Mode none is. Not Float64: refused by type.
#[test]
fn after_initialization_only_the_tunable_parameters_are_knowns_and_not_in_continuous_time_mode() {
    let f = initializing::<PlantFmu>(Interface::CoSimulation, 0.3, &[("Ad", 1.5), ("omega_d", 7.0)]);
    f.ok(f.exit());
    for d in BOTH {
        let (s, v) = partial(&f, d, "der(p)", "Ad");
        f.ok(s);
        assert!((v - (7.0f64 * 0.3).cos()).abs() < 1e-15, "{d:?}: {v}");
    }
    refused(
        &f,
        "der(p)",
        "alpha",
        1,
        "knowns: 'alpha' (vr 20) is a parameter, not a known in Step Mode: it is fixed and after Initialization \
         Mode only tunable parameters can be set (§2.3.5, §4.2.1)",
        "Ad",
    );
    refused(&f, "der(p)", "phi0", 1, "knowns: 'phi0' (vr 31) is a parameter, not a known in Step Mode", "u");
    refused(&f, "der(p)", "custom_coefficients", 1, "has type Boolean, not Float64", "time");

    let me = initializing::<PlantFmu>(Interface::ModelExchange, 0.0, &[]);
    me.ok(me.exit());
    assert_eq!(partial(&me, Derivative::Directional, "der(p)", "Ad"), (OK, 1.0), "Event Mode: tunable");
    me.ok(unsafe { abi3::enter_continuous_time_mode::<PlantFmu>(me.c) });
    refused(
        &me,
        "der(p)",
        "Ad",
        1,
        "knowns: 'Ad' (vr 29) is a parameter, not a known in Continuous-Time Mode: in Continuous-Time Mode no \
         parameter can be set (§3.2.1)",
        "time",
    );

    let c = initializing::<ControllerFmu>(Interface::CoSimulation, 0.0, &[]);
    c.ok(c.exit());
    let (array, start) = ([vr3::<ControllerFmu>("c")], [vr3::<ControllerFmu>("c0")]);
    for d in BOTH {
        assert_eq!(call(&c, d, &array, &start, &[1.0; 4], 4).0, ERROR, "{d:?}: c0 is fixed");
        assert!(
            c.log.contains("knowns: 'c0[1,1]' (vr 111) is a parameter, not a known in Step Mode"),
            "{}",
            c.log.dump()
        );
    }
    refused(&c, "u", "external_reference", 1, "has type Boolean, not Float64", "k1");
    for d in BOTH {
        let (s, v) = partial(&c, d, "s", "k2");
        c.ok(s);
        let e1 = c.f64s(&[vr3::<ControllerFmu>("e1")], 1)[0];
        assert_eq!(v, e1, "{d:?}: s = k1*e2 + k2*e1");
    }
}

/// The adjoint derivative is the transposed directional one over inputs, states, time and a
/// tunable parameter together.
#[test]
fn the_adjoint_over_mixed_knowns_is_the_transposed_directional_derivative() {
    let f = initializing::<PlantFmu>(Interface::ModelExchange, 0.0, &[("Ad", 1.5), ("omega_d", 7.0), ("u", 0.2)]);
    f.ok(f.exit());
    let unknowns = [vr3::<PlantFmu>("der(phi)"), vr3::<PlantFmu>("der(p)"), vr3::<PlantFmu>("f")];
    let knowns: Vec<u32> = ["phi", "p", "u", "time", "Ad", "omega_d"].iter().map(|n| vr3::<PlantFmu>(n)).collect();
    let mut j = vec![[0.0; 3]; knowns.len()];
    for (k, column) in j.iter_mut().enumerate() {
        let mut seed = vec![0.0; knowns.len()];
        seed[k] = 1.0;
        let (s, out) = call(&f, Derivative::Directional, &unknowns, &knowns, &seed, 3);
        f.ok(s);
        column.copy_from_slice(&out);
    }
    let w = [0.7, -1.3, 0.4];
    let (s, adjoint) = call(&f, Derivative::Adjoint, &unknowns, &knowns, &w, knowns.len());
    f.ok(s);
    for (k, column) in j.iter().enumerate() {
        let expected: f64 = column.iter().zip(w).map(|(d, w)| d * w).sum();
        assert_eq!(adjoint[k], expected, "known {k}");
    }
    assert_eq!(j[4][1], 1.0, "d der(p)/d Ad = cos(0)");
}

/// FMI 2.0: `time` is a known everywhere (it is declared `independent`, §2.1.9), parameters in
/// Initialization Mode only (§2.2.8), with the numbers FMI 3.0 gives.
#[test]
fn fmi2_takes_time_always_and_parameters_in_initialization_mode() {
    let f2 = Fmu::<PlantFmu>::instantiate(fmi2Type_fmi2CoSimulation, false);
    f2.ok(f2.set_real(vr::<PlantFmu>("Ad"), 1.5));
    f2.ok(f2.setup(0.3, None));
    f2.ok(f2.enter());
    let f3 = initializing::<PlantFmu>(Interface::CoSimulation, 0.3, &[("Ad", 1.5)]);
    let (der_p, time, ad, phi0) =
        (vr::<PlantFmu>("der(p)"), vr::<PlantFmu>("time"), vr::<PlantFmu>("Ad"), vr::<PlantFmu>("phi0"));
    for (known, name) in [(time, "time"), (ad, "Ad"), (phi0, "phi0")] {
        let (s, out) = f2.directional(&[der_p], &[known], &[1.0]);
        f2.ok(s);
        assert_eq!((OK, out[0]), partial(&f3, Derivative::Directional, "der(p)", name), "{name}");
    }
    f2.ok(f2.exit());
    f3.ok(f3.exit());
    let (s, out) = f2.directional(&[der_p], &[time], &[1.0]);
    f2.ok(s);
    assert_eq!((OK, out[0]), partial(&f3, Derivative::Directional, "der(p)", "time"));
    let (s, _) = f2.directional(&[der_p], &[ad], &[1.0]);
    assert_eq!(s, ERROR);
    assert!(
        f2.log.contains(
            "vKnown_ref: 'Ad' (vr 29) is a parameter, not a known in Step Complete: FMI 2.0 counts parameters among \
             the knowns in Initialization Mode only"
        ),
        "{}",
        f2.log.dump()
    );
}
