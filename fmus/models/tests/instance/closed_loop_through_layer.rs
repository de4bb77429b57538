//! The models wired through the generic layer's `Instance` (no C, no packaging): the loops equal
//! the core's monolithic loops bit for bit (two blocks, and three with the actuator), and the
//! per-step path allocates nothing.

use crate::common;

use common::{initialized, vr};
use fmi_layer::{status_of, Status};
use fmi_layer_testing::allocations; // this thread's, counted by the binary's allocator
use wingrock::{
    sim::{simulate, simulate_actuated, simulate_ordered, Grid, Ordering},
    ActuatorParams, ControllerParams, PlantParams,
};
use wingrock_fmus::{ActuatorFmu, ControllerFmu, PlantFmu};

#[test]
fn gauss_seidel_loop_matches_the_core_loop_and_does_not_allocate() {
    let (h, n) = (1e-3, 20_000);
    let mut plant = initialized::<PlantFmu>(&[("phi0", 1.8), ("p0", 1.0)]);
    let mut ctrl = initialized::<ControllerFmu>(&[]);
    let (p_out, c_in, c_out, p_in) = (
        [vr::<PlantFmu>("phi"), vr::<PlantFmu>("p")],
        [vr::<ControllerFmu>("phi"), vr::<ControllerFmu>("p")],
        [vr::<ControllerFmu>("u"), vr::<ControllerFmu>("theta[1]")],
        [vr::<PlantFmu>("u")],
    );
    let reference = simulate(
        &PlantParams { phi0: 1.8, p0: 1.0, ..PlantParams::default() },
        &ControllerParams::default(),
        Grid { step: h, stop: 20.0 },
    )
    .unwrap();
    let (mut x, mut y) = ([0.0; 2], [0.0; 2]);
    let mut got = Vec::with_capacity(n + 1);
    let before = allocations();
    let mut t = 0.0;
    for k in 0..=n {
        assert_eq!(status_of(&plant.get_real(&p_out, &mut x)), Status::Ok);
        assert_eq!(status_of(&ctrl.set_real(&c_in, &x)), Status::Ok);
        assert_eq!(status_of(&ctrl.get_real(&c_out, &mut y)), Status::Ok);
        assert_eq!(status_of(&plant.set_real(&p_in, &y[..1])), Status::Ok);
        got.push((x[0], y[0]));
        if k < n {
            assert_eq!(status_of(&ctrl.do_step(t, h)), Status::Ok);
            assert_eq!(status_of(&plant.do_step(t, h)), Status::Ok);
            t += h;
        }
    }
    assert_eq!(allocations() - before, 0, "allocations on the per-step path");
    // Same semantics and the same clock (t += h): the same numbers, bit for bit.
    for (k, ((phi, u), r)) in got.iter().zip(&reference).enumerate() {
        assert!(*phi == r.phi && *u == r.u, "step {k}: FMU ({phi}, {u}) vs core ({}, {})", r.phi, r.u);
    }
}

#[test]
fn jacobi_loop_matches_the_core_loop_in_jacobi_order() {
    // A Jacobi master: all outputs read (the controller's from the inputs of the previous point),
    // then all inputs set, then both step; on the core's clock, every column but t bit for bit.
    let grid = Grid { step: 3e-3, stop: 5.0 };
    let start = [("phi0", 1.8), ("p0", 1.0)];
    let (mut plant, mut ctrl) = (initialized::<PlantFmu>(&start), initialized::<ControllerFmu>(&[]));
    let (p_out, c_in, p_in) =
        (["phi", "p", "f"].map(vr::<PlantFmu>), ["phi", "p"].map(vr::<ControllerFmu>), [vr::<PlantFmu>("u")]);
    let c_out = ["u", "e1", "e2", "s", "f_hat"].map(vr::<ControllerFmu>);
    let (mut x, mut y) = ([0.0; 3], [0.0; 5]);
    let mut got = Vec::new();
    for (t, h) in grid.points() {
        assert_eq!(status_of(&plant.get_real(&p_out, &mut x)), Status::Ok);
        assert_eq!(status_of(&ctrl.get_real(&c_out, &mut y)), Status::Ok);
        assert_eq!(status_of(&ctrl.set_real(&c_in, &x[..2])), Status::Ok);
        assert_eq!(status_of(&plant.set_real(&p_in, &y[..1])), Status::Ok);
        got.push([x[0], x[1], y[0], y[1], y[2], y[3], x[2], y[4]]);
        if let Some(h) = h {
            assert_eq!(status_of(&ctrl.do_step(t, h)), Status::Ok);
            assert_eq!(status_of(&plant.do_step(t, h)), Status::Ok);
        }
    }
    let params = PlantParams { phi0: 1.8, p0: 1.0, ..PlantParams::default() };
    let core = simulate_ordered(&params, &ControllerParams::default(), grid, Ordering::Jacobi).unwrap();
    assert_eq!(got.len(), core.len());
    for (k, (fmu, r)) in got.iter().zip(&core).enumerate() {
        assert_eq!(*fmu, [r.phi, r.p, r.u, r.e1, r.e2, r.s, r.f, r.f_hat], "point {k}");
    }
}

#[test]
fn three_block_loop_matches_the_core_loop_and_does_not_allocate() {
    // Controller -> actuator -> plant (docs/model.md §9.7), Gauss-Seidel: each FMU's outputs are
    // read after its inputs were set at the same point; the actuator's u has no direct
    // feedthrough. A rate limit the loop tracks with (docs/model.md §9.7), tau 50 ms.
    let (h, n) = (1e-3, 20_000);
    let params = ActuatorParams { tau: 0.05, rate_max: 500.0, ..ActuatorParams::default() };
    let mut plant = initialized::<PlantFmu>(&[]);
    let mut ctrl = initialized::<ControllerFmu>(&[]);
    let mut actuator = initialized::<ActuatorFmu>(&[("tau", params.tau), ("rate_max", params.rate_max)]);
    let (p_out, c_in, c_out, a_in, a_out, p_in) = (
        [vr::<PlantFmu>("phi"), vr::<PlantFmu>("p")],
        [vr::<ControllerFmu>("phi"), vr::<ControllerFmu>("p")],
        [vr::<ControllerFmu>("u")],
        [vr::<ActuatorFmu>("u_cmd")],
        [vr::<ActuatorFmu>("u")],
        [vr::<PlantFmu>("u")],
    );
    let reference = simulate_actuated(
        &PlantParams::default(),
        &params,
        &ControllerParams::default(),
        Grid { step: h, stop: 20.0 },
        Ordering::GaussSeidel,
    )
    .unwrap();
    let (mut x, mut u_cmd, mut u) = ([0.0; 2], [0.0], [0.0]);
    let mut got = Vec::with_capacity(n + 1);
    let before = allocations();
    let mut t = 0.0;
    for k in 0..=n {
        assert_eq!(status_of(&plant.get_real(&p_out, &mut x)), Status::Ok);
        assert_eq!(status_of(&ctrl.set_real(&c_in, &x)), Status::Ok);
        assert_eq!(status_of(&ctrl.get_real(&c_out, &mut u_cmd)), Status::Ok);
        assert_eq!(status_of(&actuator.set_real(&a_in, &u_cmd)), Status::Ok);
        assert_eq!(status_of(&actuator.get_real(&a_out, &mut u)), Status::Ok);
        assert_eq!(status_of(&plant.set_real(&p_in, &u)), Status::Ok);
        got.push((x[0], u_cmd[0], u[0]));
        if k < n {
            assert_eq!(status_of(&ctrl.do_step(t, h)), Status::Ok);
            assert_eq!(status_of(&actuator.do_step(t, h)), Status::Ok);
            assert_eq!(status_of(&plant.do_step(t, h)), Status::Ok);
            t += h;
        }
    }
    assert_eq!(allocations() - before, 0, "allocations on the per-step path");
    assert_eq!(got.len(), reference.len());
    for (k, ((phi, u_cmd, u), r)) in got.iter().zip(&reference).enumerate() {
        assert!(
            *phi == r.phi && *u_cmd == r.u && *u == r.u_applied,
            "step {k}: FMUs ({phi}, {u_cmd}, {u}) vs core ({}, {}, {})",
            r.phi,
            r.u,
            r.u_applied
        );
    }
}
