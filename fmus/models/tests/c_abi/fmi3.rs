//! Both models through their FMI 3.0 C ABI: the closed loop equals the FMI 2.0 one bit for bit,
//! arrays and enumerations read and write as FMI 3.0 says, the step and event functions report
//! the end of the simulation the FMI 3.0 way, and misuse is refused with a reason.

use fmi_layer::fmi3::abi as abi3;
use fmi_layer::{Function, Interface};
use fmi_layer_testing::{vr, vr3, Fmu, Fmu3, CS, DISCARD, ERROR, OK};
use wingrock_fmus::{ControllerFmu, PlantFmu};

type P = PlantFmu;
type C = ControllerFmu;

/// `steps` steps of h of the closed loop (plant first, Gauss–Seidel) in FMI 2.0 and in FMI 3.0
/// from the same start values: (phi, p, u) after each step, per version.
fn closed_loops(start: &[(&str, f64)], steps: usize, h: f64) -> (Vec<[f64; 3]>, Vec<[f64; 3]>) {
    let (p2, c2) = (Fmu::<P>::instantiate(CS, false), Fmu::<C>::instantiate(CS, false));
    let (p3, c3) = (
        Fmu3::<P>::instantiate(Interface::CoSimulation, false),
        Fmu3::<C>::instantiate(Interface::CoSimulation, false),
    );
    for (name, v) in start {
        p2.ok(p2.set_real(vr::<P>(name), *v));
        p3.ok(p3.set_f64(&[vr3::<P>(name)], &[*v]));
    }
    for f in [&p2.setup(0.0, Some(20.0)), &c2.setup(0.0, Some(20.0))] {
        assert_eq!(*f, OK);
    }
    p2.ok(p2.enter());
    c2.ok(c2.enter());
    p3.ok(p3.enter(0.0, Some(20.0)));
    c3.ok(c3.enter(0.0, Some(20.0)));
    p2.ok(p2.exit());
    c2.ok(c2.exit());
    p3.ok(p3.exit());
    c3.ok(c3.exit());
    let (phi, p, u_in, u_out) = (vr::<P>("phi"), vr::<P>("p"), vr::<P>("u"), vr::<C>("u"));
    let (cphi, cp) = (vr::<C>("phi"), vr::<C>("p"));
    let mut out = (Vec::new(), Vec::new());
    for k in 0..steps {
        let t = k as f64 * h;
        // FMI 2.0
        let x = p2.value(p2.reals(&[phi, p]));
        c2.ok(c2.set_reals(&[cphi, cp], &x));
        let u = c2.real(u_out);
        p2.ok(p2.set_real(u_in, u));
        p2.ok(p2.step(t, h));
        c2.ok(c2.step(t, h));
        out.0.push([x[0], x[1], u]);
        // FMI 3.0 (the scalars keep their value references)
        let x = p3.f64s(&[phi, p], 2);
        c3.ok(c3.set_f64(&[cphi, cp], &x));
        let u = c3.f64s(&[u_out], 1)[0];
        p3.ok(p3.set_f64(&[u_in], &[u]));
        p3.ok(p3.step(t, h).0);
        c3.ok(c3.step(t, h).0);
        out.1.push([x[0], x[1], u]);
    }
    out
}

#[test]
fn the_fmi3_closed_loop_equals_the_fmi2_closed_loop_bit_for_bit() {
    let (v2, v3) = closed_loops(&[("phi0", 0.4), ("p0", 0.0)], 3000, 1e-3);
    assert!(v2.iter().zip(&v3).all(|(a, b)| a.map(f64::to_bits) == b.map(f64::to_bits)));
    // and it is a closed loop that acts: the roll angle comes down from 0.4 rad
    assert!(v3.last().unwrap()[0].abs() < 0.2, "{:?}", v3.last());
}

#[test]
fn arrays_read_as_one_variable_in_row_major_order() {
    let c2 = Fmu::<C>::initialized_as(CS);
    let c3 = Fmu3::<C>::instantiate(Interface::CoSimulation, false);
    c3.ok(c3.enter(0.0, Some(10.0)));
    c3.ok(c3.exit());
    for (array, first) in [("c", "c[1,1]"), ("sigma", "sigma[1,1]"), ("c0", "c0[1,1]"), ("theta", "theta[1]")] {
        let a = vr3::<C>(array);
        assert_eq!(a, vr::<C>(first), "{array} takes its first element's value reference");
        let whole = c3.f64s(&[a], 4);
        let elements = c2.value(c2.reals(&[a, a + 1, a + 2, a + 3]));
        assert_eq!(whole, elements, "{array}");
        // The other elements' value references are FMI 2.0's only.
        let (s, _) = c3.get_f64(&[a + 1], 1);
        assert_eq!(s, ERROR, "{array}: vr {} is inside the array", a + 1);
        assert!(c3.log.contains("unknown Float64 value reference"), "{}", c3.log.dump());
    }
    // Two arrays and a scalar in one call: nValues is the sum of their sizes.
    let (c, sigma, u) = (vr3::<C>("c"), vr3::<C>("sigma"), vr3::<C>("u"));
    c3.ok(c3.get_f64(&[c, u, sigma], 9).0);
    let (s, _) = c3.get_f64(&[c, u, sigma], 8);
    assert_eq!(s, ERROR);
    assert!(c3.log.contains("nValues = 8, but value references [24, 10, 28] hold 9 values"), "{}", c3.log.dump());
}

#[test]
fn array_parameters_are_set_whole_and_checked_whole() {
    let c3 = Fmu3::<C>::instantiate(Interface::CoSimulation, false);
    let sigma0 = vr3::<C>("sigma0");
    c3.ok(c3.set_f64(&[sigma0], &[0.5, 0.6, 0.7, 0.8]));
    assert_eq!(c3.f64s(&[sigma0], 4), [0.5, 0.6, 0.7, 0.8]);
    // A non-finite element refuses the whole call.
    assert_eq!(c3.set_f64(&[sigma0], &[0.1, f64::NAN, 0.3, 0.4]), ERROR);
    assert_eq!(c3.f64s(&[sigma0], 4), [0.5, 0.6, 0.7, 0.8]);
    // An invalid width is refused at initialization, as in FMI 2.0.
    c3.ok(c3.set_f64(&[sigma0], &[0.5, -0.6, 0.7, 0.8]));
    c3.ok(c3.enter(0.0, None));
    assert_eq!(c3.exit(), ERROR);
    assert!(c3.log.contains("sigma0"), "{}", c3.log.dump());
}

#[test]
fn enumerations_are_int64_and_booleans_are_bool() {
    assert_eq!(Fmu3::<C>::type_of("algorithm"), fmi_layer::fmi3::view::Type::Enumeration);
    let c3 = Fmu3::<C>::instantiate(Interface::CoSimulation, false);
    let (algorithm, external) = (vr3::<C>("algorithm"), vr3::<C>("external_reference"));
    let (s, v) = c3.get_i64(&[algorithm]);
    c3.ok(s);
    c3.ok(c3.set_i64(&[algorithm], &[v[0]]));
    assert_eq!(c3.set_i64(&[algorithm], &[99]), ERROR, "not an item");
    assert_eq!(c3.set_i64(&[algorithm], &[1 << 40]), ERROR, "beyond Int32");
    // Through the wrong function, the message names the right one.
    assert_eq!(c3.get_f64(&[algorithm], 1).0, ERROR);
    assert!(c3.log.contains("has type Enumeration, not Float64 (use fmi3Get/SetInt64)"), "{}", c3.log.dump());
    c3.ok(c3.set_bool(&[external], &[true]));
    assert_eq!(c3.get_bool(&[external]).1, [true]);
}

#[test]
fn the_runaway_ends_a_step_with_discard_and_terminate_simulation() {
    // A = 1 s^-1 ... an open-loop plant with a growing roll angle: the spec's runaway.
    let p3 = Fmu3::<P>::instantiate(Interface::CoSimulation, false);
    p3.ok(p3.set_f64(&[vr3::<P>("phi0")], &[3.0]));
    p3.ok(p3.set_f64(&[vr3::<P>("p0")], &[50.0]));
    p3.ok(p3.enter(0.0, None));
    p3.ok(p3.exit());
    let u = vr3::<P>("u");
    let mut t = 0.0;
    let (status, terminate, last) = loop {
        p3.ok(p3.set_f64(&[u], &[1e4]));
        let r = p3.step(t, 0.01);
        if r.0 != OK || t > 100.0 {
            break r;
        }
        assert!(!r.1);
        t += 0.01;
    };
    assert_eq!(status, DISCARD, "{}", p3.log.dump());
    assert!(terminate, "terminateSimulation");
    assert_eq!(last, t, "lastSuccessfulTime is the start of the refused step");
    assert!(p3.log.contains("terminateSimulation = fmi3True"), "{}", p3.log.dump());
    // Only the end remains: no further step, then fmi3Terminate.
    assert_eq!(p3.step(t, 0.01).0, ERROR);
    p3.ok(p3.terminate());
}

#[test]
fn a_function_of_the_other_version_is_refused() {
    let p3 = Fmu3::<P>::instantiate(Interface::CoSimulation, false);
    let mut v = 0.0;
    let s = unsafe { fmi_layer::abi::get_real::<P>(p3.c, &vr::<P>("Ad"), 1, &mut v) };
    assert_eq!(s, ERROR);
    assert!(p3.log.contains("an FMI 2.0 function on an instance instantiated through FMI 3.0"), "{}", p3.log.dump());
    let p2 = Fmu::<P>::instantiate(CS, false);
    let s = unsafe { abi3::get_float64::<P>(p2.c, &vr::<P>("Ad"), 1, &mut v, 1) };
    assert_eq!(s, ERROR);
    assert!(p2.log.contains("an FMI 3.0 function on an instance instantiated through FMI 2.0"), "{}", p2.log.dump());
}

#[test]
fn instantiation_checks_the_token_and_the_event_mode() {
    let (f, c) = Fmu3::<P>::try_instantiate(Interface::CoSimulation, "{not-the-token}", false, false);
    assert!(c.is_null());
    assert!(f.log.contains("instantiationToken '{not-the-token}' does not match"), "{}", f.log.dump());
    let (f, c) = Fmu3::<P>::try_instantiate(Interface::CoSimulation, fmi_layer::guid::<P>(), true, false);
    assert!(c.is_null());
    assert!(f.log.contains("eventModeUsed = true"), "{}", f.log.dump());
    let (_, c) = Fmu3::<P>::try_instantiate(Interface::ModelExchange, fmi_layer::guid::<P>(), false, false);
    assert!(!c.is_null());
}

#[test]
fn what_the_fmu_does_not_have_is_refused_with_the_reason() {
    let p3 = Fmu3::<P>::instantiate(Interface::CoSimulation, false);
    for (func, why) in [
        (Function::Fmi3EnterConfigurationMode, "no structural parameters"),
        (Function::Fmi3GetIntervalDecimal, "no clocks"),
        (Function::Fmi3GetVariableDependencies, "providesPerElementDependencies=false"),
    ] {
        assert_eq!(unsafe { abi3::unsupported::<P>(p3.c, func, why) }, ERROR);
        assert!(p3.log.contains(why), "{}", p3.log.dump());
    }
    let mut x = [0.0f32];
    let s = unsafe { abi3::no_variables_of::<P>(p3.c, Function::Fmi3GetFloat32, "Float32", &vr3::<P>("phi"), 1) };
    assert_eq!(s, ERROR);
    assert!(p3.log.contains("has type Float64, not Float32"), "{}", p3.log.dump());
    let _ = &mut x;
    assert_eq!(
        unsafe { abi3::no_variables_of::<P>(p3.c, Function::Fmi3GetFloat32, "Float32", std::ptr::null(), 0) },
        OK
    );
}

#[test]
fn the_adjoint_derivative_is_the_transposed_directional_derivative() {
    let p3 = Fmu3::<P>::instantiate(Interface::ModelExchange, false);
    p3.ok(p3.set_f64(&[vr3::<P>("phi0")], &[0.3]));
    p3.ok(p3.enter(0.0, None));
    p3.ok(p3.exit());
    let unknowns = [vr3::<P>("der(phi)"), vr3::<P>("der(p)")];
    let knowns = [vr3::<P>("phi"), vr3::<P>("p"), vr3::<P>("u")];
    let mut j = [[0.0; 3]; 2];
    for (k, col) in (0..3).map(|k| (k, k)) {
        let mut seed = [0.0; 3];
        seed[col] = 1.0;
        let mut out = [0.0; 2];
        let s = unsafe {
            abi3::get_directional_derivative::<P>(
                p3.c,
                unknowns.as_ptr(),
                2,
                knowns.as_ptr(),
                3,
                seed.as_ptr(),
                3,
                out.as_mut_ptr(),
                2,
            )
        };
        p3.ok(s);
        j[0][k] = out[0];
        j[1][k] = out[1];
    }
    assert_eq!(j[0], [0.0, 1.0, 0.0], "der(phi) = p");
    assert_eq!(j[1][2], 1.0, "der(p) has u added");
    let w = [0.7, -1.3];
    let mut adj = [f64::NAN; 3];
    let s = unsafe {
        abi3::get_adjoint_derivative::<P>(
            p3.c,
            unknowns.as_ptr(),
            2,
            knowns.as_ptr(),
            3,
            w.as_ptr(),
            2,
            adj.as_mut_ptr(),
            3,
        )
    };
    p3.ok(s);
    for k in 0..3 {
        assert_eq!(adj[k], w[0] * j[0][k] + w[1] * j[1][k], "column {k}");
    }
    // Sizes must match: the seed has one value per unknown.
    let s = unsafe {
        abi3::get_adjoint_derivative::<P>(
            p3.c,
            unknowns.as_ptr(),
            2,
            knowns.as_ptr(),
            3,
            w.as_ptr(),
            1,
            adj.as_mut_ptr(),
            3,
        )
    };
    assert_eq!(s, ERROR);
}
