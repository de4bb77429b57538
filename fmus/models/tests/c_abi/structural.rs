//! The FMI 3.0 controller's structural parameter `m` through the C ABI: the closed loop at m = 3,
//! 5 and 7 equals the Rust core's monolithic loop at the same m bit for bit (and m = 2 today's),
//! the arrays have m's sizes, the derivatives of the adapted grids against their start grids
//! are exact at m = 3, and FMU states carry m.

use fmi_layer::fmi3::abi as abi3;
use fmi_layer::Interface;
use fmi_layer_testing::{vr3, Fmu, Fmu3, CS, ERROR, OK};
use wingrock::sim::{simulate, Grid};
use wingrock::{ControllerParams, PlantParams};
use wingrock_fmus::{ControllerFmu, PlantFmu};

type P = PlantFmu;
type C = ControllerFmu;

const M: u32 = wingrock_fmus::controller::VR_SETS;
const CS3: Interface = Interface::CoSimulation;

/// A controller in FMI 3.0 with `m` set in Configuration Mode, not yet initialized.
fn controller(m: u64) -> Fmu3<C> {
    let c = Fmu3::<C>::instantiate(CS3, false);
    c.ok(c.configure());
    c.ok(c.set_u64(&[M], &[m]));
    c.ok(c.configured());
    c
}

/// `steps` steps of 1 ms of the FMI 3.0 closed loop (Gauss–Seidel) with the controller at `m`
/// from φ0 = 1.8, p0 = 1 at α = 25 deg: (phi, p, u) at each point.
fn closed_loop(m: u64, steps: usize) -> Vec<[f64; 3]> {
    let h = 1e-3;
    let plant = Fmu3::<P>::instantiate(CS3, false);
    plant.ok(plant.set_f64(&[vr3::<P>("phi0"), vr3::<P>("p0")], &[1.8, 1.0]));
    let ctrl = controller(m);
    for f in [plant.enter(0.0, Some(20.0)), ctrl.enter(0.0, Some(20.0)), plant.exit(), ctrl.exit()] {
        assert_eq!(f, OK);
    }
    let (plant_out, u_in, u_out) = ([vr3::<P>("phi"), vr3::<P>("p")], vr3::<P>("u"), vr3::<C>("u"));
    let ctrl_in = [vr3::<C>("phi"), vr3::<C>("p")];
    // The core's clock: t += h (wingrock::sim::Grid::points).
    let mut t = 0.0;
    (0..=steps)
        .map(|k| {
            let x = plant.f64s(&plant_out, 2);
            ctrl.ok(ctrl.set_f64(&ctrl_in, &x));
            let u = ctrl.f64s(&[u_out], 1)[0];
            if k < steps {
                plant.ok(plant.set_f64(&[u_in], &[u]));
                plant.ok(plant.step(t, h).0);
                ctrl.ok(ctrl.step(t, h).0);
                t += h;
            }
            [x[0], x[1], u]
        })
        .collect()
}

/// The Rust core's monolithic loop of [`closed_loop`].
fn core_loop(m: usize, steps: usize) -> Vec<[f64; 3]> {
    let plant = PlantParams { phi0: 1.8, p0: 1.0, ..PlantParams::default() };
    let grid = Grid { step: 1e-3, stop: steps as f64 * 1e-3 };
    let samples = simulate(&plant, &ControllerParams::with_sets(m), grid).unwrap();
    samples.iter().map(|s| [s.phi, s.p, s.u]).collect()
}

#[test]
fn the_closed_loop_at_m_equals_the_rust_core() {
    let steps = 2000;
    for m in [2, 3, 5, 7] {
        let (fmu, core) = (closed_loop(m, steps), core_loop(m as usize, steps));
        assert_eq!(fmu.len(), core.len(), "m = {m}");
        for (k, (a, b)) in fmu.iter().zip(&core).enumerate() {
            assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits), "m = {m}, point {k}: {a:?} vs {b:?}");
        }
    }
    // m = 2 is the loop without Configuration Mode (today's).
    assert_eq!(closed_loop(2, steps), core_loop(2, steps));
    assert_ne!(closed_loop(3, 200), closed_loop(2, 200));
}

#[test]
fn the_arrays_have_the_sizes_of_m() {
    let c = controller(3);
    let (theta, c0) = (vr3::<C>("theta"), vr3::<C>("c0"));
    assert_eq!(c.f64s(&[c0], 6), [-1.0, 0.0, 1.0, -1.0, 0.0, 1.0]);
    assert_eq!(c.f64s(&[vr3::<C>("sigma0")], 6), [1.0; 6]);
    assert_eq!(c.get_f64(&[c0], 4).0, ERROR);
    c.ok(c.set_f64(&[c0], &[-2.0, 0.0, 2.0, -1.0, 0.0, 1.0]));
    c.ok(c.enter(0.0, None));
    c.ok(c.exit());
    assert_eq!(c.f64s(&[theta], 9), [0.0; 9]);
    assert_eq!(c.f64s(&[vr3::<C>("c")], 6), [-2.0, 0.0, 2.0, -1.0, 0.0, 1.0]);
    // m outside 2..7 is refused in Configuration Mode, with the bounds.
    let d = Fmu3::<C>::instantiate(CS3, true);
    d.ok(d.configure());
    assert_eq!(d.set_u64(&[M], &[8]), ERROR);
    assert!(d.log.dump().contains("outside [2, 7]"), "{}", d.log.dump());
    assert_eq!(d.set_u64(&[M], &[1]), ERROR);
}

#[test]
fn the_adapted_grids_against_their_start_grids_at_m_3() {
    let c = controller(3);
    c.ok(c.enter(0.0, None));
    let (centres, starts) = ([vr3::<C>("c")], [vr3::<C>("c0")]);
    for j in 0..6 {
        let mut seed = [0.0; 6];
        seed[j] = 1.0;
        let mut d = [f64::NAN; 6];
        let s = unsafe {
            abi3::get_directional_derivative::<C>(
                c.c,
                centres.as_ptr(),
                1,
                starts.as_ptr(),
                1,
                seed.as_ptr(),
                6,
                d.as_mut_ptr(),
                6,
            )
        };
        c.ok(s);
        let unit: Vec<f64> = (0..6).map(|i| if i == j { 1.0 } else { 0.0 }).collect();
        assert_eq!(d.to_vec(), unit, "column {j}");
    }
}

#[test]
fn fmu_states_carry_m() {
    let f = controller(3);
    f.ok(f.enter(0.0, None));
    f.ok(f.exit());
    f.ok(f.set_f64(&[vr3::<C>("phi")], &[0.3]));
    f.ok(f.step(0.0, 1e-3).0);
    let bytes = f.serialized_state();
    let theta = f.f64s(&[vr3::<C>("theta")], 9);
    // Into an instance configured to m = 3: the same adapted state.
    let g = controller(3);
    g.ok(g.restore_serialized(&bytes));
    assert_eq!(g.f64s(&[vr3::<C>("theta")], 9), theta);
    // Not into one at m = 2, and not into FMI 2.0, which has m = 2 only.
    let h = Fmu3::<C>::instantiate(CS3, true);
    assert_eq!(h.restore_serialized(&bytes), ERROR);
    assert!(h.log.dump().contains("'m' = 3, this instance 2"), "{}", h.log.dump());
    let two = Fmu::<C>::instantiate(CS, true);
    assert_eq!(two.restore_serialized(&bytes), ERROR);
    assert!(two.log.dump().contains("FMI 2.0 instance has its start value only"), "{}", two.log.dump());
}

/// At m = 3 a refused element of `c0` or `theta` is named as the FMI 3.0 description has it:
/// the array's value reference and the element's indices at m = 3 (docs/fmi-versions.md quotes
/// one).
#[test]
fn refusals_name_the_elements_at_m() {
    let c = controller(3);
    let (c0, theta) = (vr3::<C>("c0"), vr3::<C>("theta"));
    for (k, name) in [(2, "c0[1,3]"), (4, "c0[2,2]")] {
        let mut v = [0.0; 6];
        v[k] = f64::NAN;
        assert_eq!(c.set_f64(&[c0], &v), ERROR);
        let log = c.log.dump();
        let message = format!("variable '{name}' (vr {c0}): value NaN is not finite");
        assert!(log.contains(&message), "{log}");
        if k == 2 {
            let page = include_str!("../../../../docs/fmi-versions.md");
            assert!(page.contains(&format!("`{message}` at `m = 3`")), "docs/fmi-versions.md quotes another message");
        }
    }
    c.ok(c.enter(0.0, None));
    c.ok(c.exit());
    assert_eq!(c.set_f64(&[theta], &[0.0; 9]), ERROR, "theta is an output");
    let log = c.log.dump();
    assert!(log.contains(&format!("variable 'theta[1,1]' (vr {theta}, causality output")), "{log}");
}
