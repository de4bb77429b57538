//! The controller as a sampled Model Exchange unit, driven through the C ABI as a master drives
//! the cdylib: time events every `sample_period` on the grid `t0 + k·sample_period`, the outputs
//! held between events, the same numbers as the co-simulation controller under a Gauss–Seidel
//! master (bit for bit for the same inputs), a whole-ME closed loop with the ME plant agreeing
//! with the co-simulation loop, FMU states between events, and `sample_period` validation.

use crate::common;

use fmi_layer::ffi::*;
use fmi_layer::{abi, status_of, Model, Status};
use fmi_layer_testing::{pick, Fmu};
use wingrock_fmus::{ControllerFmu, PlantFmu};

const OK: u32 = fmi2Status_fmi2OK;
const ERROR: u32 = fmi2Status_fmi2Error;
const ME: fmi2Type = fmi2Type_fmi2ModelExchange;
const CS: fmi2Type = fmi2Type_fmi2CoSimulation;

type C = ControllerFmu;

fn vr<M: Model>(name: &str) -> u32 {
    common::vr::<M>(name)
}

/// One event: fmi2NewDiscreteStates must succeed and ask for nothing but a time event.
fn event<M: Model>(f: &Fmu<M>) -> Option<f64> {
    let (s, info) = f.new_discrete_states();
    assert_eq!(s, OK, "{}", f.log.dump());
    assert_eq!((info.newDiscreteStatesNeeded, info.terminateSimulation), (0, 0));
    (info.nextEventTimeDefined != 0).then_some(info.nextEventTime)
}

/// The inputs (phi, p) of a plausible closed loop: a decaying oscillation.
fn inputs(t: f64) -> [f64; 2] {
    let e = (-0.4 * t).exp();
    [1.2 * e * (3.0 * t).cos(), e * (-0.48 * (3.0 * t).cos() - 3.6 * (3.0 * t).sin())]
}

#[test]
fn same_inputs_give_the_co_simulation_outputs_bit_for_bit_and_events_on_the_grid() {
    // The external reference (inputs too), so the sample times' last bits (the CS clock
    // accumulates t += h, the ME events are t0 + k·h) do not enter the comparison.
    for (t0, h) in [(0.0, 1e-3), (0.5, 2e-3)] {
        let external = |ty| {
            let f = Fmu::<C>::instantiate(ty, true);
            f.ok(f.set_reals(&[vr::<C>("sample_period")], &[h]));
            // SAFETY: live instance, one element each.
            unsafe {
                assert_eq!(abi::set_boolean::<C>(f.c, &vr::<C>("external_reference"), 1, &1), OK);
                assert_eq!(abi::setup_experiment::<C>(f.c, 0, 0.0, t0, 0, 0.0), OK);
                assert_eq!(abi::enter_initialization_mode::<C>(f.c), OK);
                assert_eq!(abi::exit_initialization_mode::<C>(f.c), OK, "{}", f.log.dump());
            }
            f
        };
        let (cs, me) = (external(CS), external(ME));
        let (ins, outs) = (
            ["phi", "p", "phi_ref", "p_ref", "pdot_ref"].map(vr::<C>),
            ["u", "s", "e1", "e2", "f_hat", "kp", "ki", "theta[1]", "c[2,1]", "sigma[1,2]"].map(vr::<C>),
        );
        let mut t = t0;
        for k in 0..2000u32 {
            let tk = t0 + f64::from(k) * h;
            // The master's own clock: t accumulated, the event times from the FMU.
            let [phi, p] = inputs(tk);
            let x = [phi, p, 0.1 * tk.sin(), 0.1 * tk.cos(), -0.1 * tk.sin()];
            cs.ok(cs.set_reals(&ins, &x));
            let want = outs.map(|v| cs.real(v));
            // SAFETY: live instance.
            assert_eq!(unsafe { abi::do_step::<C>(cs.c, t, h, 1) }, OK, "{}", cs.log.dump());
            me.ok(me.set_reals(&ins, &x));
            let next = event(&me).expect("a time event");
            assert_eq!(next, t0 + f64::from(k + 1) * h, "sample {k}");
            let got = outs.map(|v| me.real(v));
            assert_eq!(got, want, "t = {tk}: ME outputs differ from CS");
            me.ok(me.enter_continuous_time_mode());
            // Between events: inputs change, time advances, the outputs stay held.
            for frac in [0.25, 0.5, 0.999] {
                me.ok(me.set_time(tk + frac * h));
                me.ok(me.set_reals(&ins[..2], &inputs(tk + frac * h)));
                assert_eq!(me.real(outs[0]), want[0], "u not held at t = {}", tk + frac * h);
                assert_eq!(me.completed_integrator_step(), (OK, 0, 0), "{}", me.log.dump());
            }
            me.ok(me.set_time(next));
            me.ok(me.enter_event_mode());
            t += h;
        }
    }
}

#[test]
fn events_between_samples_keep_the_outputs_and_a_skipped_event_is_refused() {
    let me = Fmu::<C>::started(ME, true, 0.0, &[]);
    // e1 = phi - phi_d: u may sit at its bound u_max.
    let (phi, u) = (vr::<C>("phi"), vr::<C>("e1"));
    assert_eq!(me.set_real(phi, 0.3), OK);
    assert_eq!(event(&me), Some(1e-3));
    let u0 = me.real(u);
    // Event iteration at the same time: the inputs set since are sampled, no second adaptation.
    assert_eq!(me.set_real(phi, 0.4), OK);
    assert_eq!(event(&me), Some(1e-3));
    let u1 = me.real(u);
    assert_ne!(u0, u1);
    me.ok(me.enter_continuous_time_mode());
    // Another unit's event at 0.4 ms: nothing changes, the next time event stays.
    me.ok(me.set_time(4e-4));
    me.ok(me.enter_event_mode());
    assert_eq!(me.set_real(phi, 0.9), OK);
    assert_eq!(event(&me), Some(1e-3));
    assert_eq!(me.real(u), u1);
    me.ok(me.enter_continuous_time_mode());
    // Past the next sample time without stopping there: refused, named.
    me.ok(me.set_time(2.5e-3));
    me.ok(me.enter_event_mode());
    let (s, info) = me.new_discrete_states();
    assert_eq!((s, info.nextEventTimeDefined), (ERROR, 0), "{}", me.log.dump());
    assert!(me.log.contains("the time event at t = 0.001 (sample 1) was skipped"), "{}", me.log.dump());
    assert_eq!(me.real(u), u1, "a refused event changed the outputs");
}

/// Model Exchange checks `sample_period` at fmi2ExitInitializationMode; co-simulation, which
/// never uses it, does not (issue 16, defect 3).
#[test]
fn invalid_sample_period_is_refused_at_exit_initialization_mode() {
    // 1e-6 s lies below the time resolution at a Unix start time (2.4e-7 s between doubles).
    for (t0, bad) in [(0.0, 0.0), (0.0, -1e-3), (1.7e9, 1e-6)] {
        let (f, s) = Fmu::<C>::start(ME, true, t0, &[("sample_period", bad)]);
        assert_eq!(s, ERROR, "sample_period = {bad}");
        assert!(
            f.log.contains("fmi2ExitInitializationMode: initialization failed: sample_period = "),
            "{}",
            f.log.dump()
        );
        let (f, s) = Fmu::<C>::start(CS, true, t0, &[("sample_period", bad)]);
        assert_eq!(s, OK, "co-simulation, sample_period = {bad}: {}", f.log.dump());
    }
    // Not finite: refused already when set.
    let f = Fmu::<C>::instantiate(ME, true);
    assert_eq!(f.set_real(vr::<C>("sample_period"), f64::INFINITY), ERROR);
    // The default, 1 ms, also from a Unix start time.
    for t0 in [0.0, 1.7e9] {
        let f = Fmu::<C>::started(ME, true, t0, &[]);
        assert_eq!(f.real(vr::<C>("sample_period")), 1e-3);
    }
}

#[test]
fn an_fmu_state_between_events_replays_the_same_samples() {
    let me = Fmu::<C>::started(ME, true, 0.0, &[]);
    let (ins, u) = ([vr::<C>("phi"), vr::<C>("p")], vr::<C>("u"));
    let run = |from: u32, n: u32| -> Vec<f64> {
        (from..from + n)
            .map(|k| {
                let t = f64::from(k) * 1e-3;
                if k > 0 {
                    me.ok(me.set_time(t));
                    me.ok(me.enter_event_mode());
                }
                me.ok(me.set_reals(&ins, &inputs(t)));
                assert_eq!(event(&me), Some(f64::from(k + 1) * 1e-3));
                me.ok(me.enter_continuous_time_mode());
                me.real(u)
            })
            .collect()
    };
    run(0, 50);
    me.ok(me.set_time(0.0495));
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: live instance and slot.
    assert_eq!(unsafe { abi::get_fmu_state::<C>(me.c, &mut state) }, OK, "{}", me.log.dump());
    let held = me.real(u);
    let first = run(50, 30);
    // SAFETY: the state handed out above.
    assert_eq!(unsafe { abi::set_fmu_state::<C>(me.c, state) }, OK, "{}", me.log.dump());
    assert_eq!(me.real(u), held, "the held output after fmi2SetFMUstate");
    assert_eq!(run(50, 30), first);
    // SAFETY: the state handed out above, freed once.
    assert_eq!(unsafe { abi::free_fmu_state::<C>(me.c, &mut state) }, OK);
}

/// The co-simulation closed loop of `closed_loop_through_layer.rs` (Gauss–Seidel, h = 1 ms): (phi, u)
/// at every communication point.
fn cs_loop(h: f64, n: u32, phi0: f64, p0: f64) -> Vec<(f64, f64)> {
    let mut plant = common::initialized::<PlantFmu>(&[("phi0", phi0), ("p0", p0)]);
    let mut ctrl = common::initialized::<C>(&[("sample_period", h)]);
    let (mut x, mut y) = ([0.0; 2], [0.0]);
    let mut out = Vec::new();
    let mut t = 0.0;
    for k in 0..=n {
        assert_eq!(status_of(&plant.get_real(&[vr::<PlantFmu>("phi"), vr::<PlantFmu>("p")], &mut x)), Status::Ok);
        assert_eq!(status_of(&ctrl.set_real(&[vr::<C>("phi"), vr::<C>("p")], &x)), Status::Ok);
        assert_eq!(status_of(&ctrl.get_real(&[vr::<C>("u")], &mut y)), Status::Ok);
        assert_eq!(status_of(&plant.set_real(&[vr::<PlantFmu>("u")], &y)), Status::Ok);
        out.push((x[0], y[0]));
        if k < n {
            assert_eq!(status_of(&ctrl.do_step(t, h)), Status::Ok);
            assert_eq!(status_of(&plant.do_step(t, h)), Status::Ok);
            t += h;
        }
    }
    out
}

/// A whole-ME master: the ME controller's time events, the ME plant integrated between them by
/// fixed-step RK4 (`sub` steps per sample period) with u held; (phi, u) at every event.
fn me_loop(h: f64, n: u32, sub: u32, phi0: f64, p0: f64) -> Vec<(f64, f64)> {
    let plant = Fmu::<PlantFmu>::started(ME, true, 0.0, &[("phi0", phi0), ("p0", p0)]);
    let ctrl = Fmu::<C>::started(ME, true, 0.0, &[("sample_period", h)]);
    assert_eq!(event(&plant), None);
    plant.ok(plant.enter_continuous_time_mode());
    let (c_in, u_vr) = ([vr::<C>("phi"), vr::<C>("p")], vr::<C>("u"));
    // The plant's whole state vector; the controller samples (phi, p) from it.
    let mut x = plant.value(plant.states(fmi_layer::number_of_states::<PlantFmu>()));
    let phi_p = |x: &[f64]| pick::<PlantFmu, 2>(x, ["phi", "p"]);
    assert_eq!(phi_p(&x), [vr::<PlantFmu>("phi"), vr::<PlantFmu>("p")].map(|v| plant.real(v)));
    let mut out = Vec::new();
    let mut t = 0.0;
    for k in 0..=n {
        // Event at t_k: the controller samples the plant's states, u goes to the plant.
        ctrl.ok(ctrl.set_reals(&c_in, &phi_p(&x)));
        let next = event(&ctrl).expect("a time event");
        assert_eq!(next, f64::from(k + 1) * h);
        let u = ctrl.real(u_vr);
        plant.ok(plant.set_reals(&[vr::<PlantFmu>("u")], &[u]));
        out.push((phi_p(&x)[0], u));
        if k == n {
            break;
        }
        ctrl.ok(ctrl.enter_continuous_time_mode());
        // RK4 of the plant over [t_k, t_{k+1}], u held.
        let dt = (next - t) / f64::from(sub);
        for j in 0..sub {
            let s = t + f64::from(j) * dt;
            x = plant.rk4(s, &x, dt);
            plant.ok(plant.set_time(s + dt));
            plant.ok(plant.set_states(&x));
            assert_eq!(plant.completed_integrator_step(), (OK, 0, 0), "{}", plant.log.dump());
        }
        t = next;
        ctrl.ok(ctrl.set_time(t));
        ctrl.ok(ctrl.enter_event_mode());
    }
    out
}

#[test]
fn whole_me_loop_with_the_me_plant_reproduces_the_co_simulation_loop() {
    let (h, n) = (1e-3, 10_000);
    let cs = cs_loop(h, n, 1.8, 1.0);
    let mut err = Vec::new();
    for sub in [1, 4] {
        let me = me_loop(h, n, sub, 1.8, 1.0);
        assert_eq!(me.len(), cs.len());
        let (mut dphi, mut du) = (0.0f64, 0.0f64);
        for ((phi_m, u_m), (phi_c, u_c)) in me.iter().zip(&cs) {
            dphi = dphi.max((phi_m - phi_c).abs());
            du = du.max((u_m - u_c).abs());
        }
        eprintln!(
            "RK4 with {sub} substeps per sample over {} s: max |dphi| = {dphi:e} rad, max |du| = {du:e}",
            n as f64 * h
        );
        err.push((dphi, du));
    }
    // The controllers agree bit for bit for the same inputs (test above); what is left is the
    // master's RK4 of the plant. Measured (10 s, 10 001 events): 1 substep 3.8e-8 rad / 2.3e-4 in
    // u, 4 substeps 1.5e-10 rad / 9.3e-7 (u amplifies phi errors through the sliding gains).
    // A quarter of the RK4 step shrinks both by ~4^4 = 256: the difference is RK4's own error,
    // not a difference of semantics (which would not shrink with the step).
    let [(phi1, u1), (phi4, u4)] = err[..] else { unreachable!() };
    assert!(phi4 < 1e-9 && u4 < 1e-5, "ME loop (RK4, h/4) vs CS loop: |dphi| {phi4:e}, |du| {u4:e}");
    assert!(phi1 / phi4 > 100.0 && u1 / u4 > 100.0, "no 4th-order convergence: {err:?}");
}
