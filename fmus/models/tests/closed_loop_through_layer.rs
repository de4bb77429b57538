//! Both models wired through the generic layer's `Instance` (no C, no packaging): the loop equals
//! the core's monolithic loop bit for bit, and the per-step path allocates nothing.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::ffi::CString;

use fmi2_export::{Instance, Model, Status};
use wingrock::{sim::simulate, sim::Grid, ControllerParams, PlantParams};
use wingrock_fmus::{ControllerFmu, PlantFmu};

struct Counting;
thread_local! {
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
}
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCS.with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}
#[global_allocator]
static GLOBAL: Counting = Counting;

fn vr<M: Model>(name: &str) -> u32 {
    M::VARIABLES.iter().find(|v| v.name == name).unwrap_or_else(|| panic!("no variable {name}")).value_reference
}

fn instance<M: Model>(reals: &[(&str, f64)]) -> Instance<M> {
    let mut i = Instance::<M>::new(CString::new(M::MODEL_IDENTIFIER).unwrap(), None, std::ptr::null_mut(), false, None);
    assert_eq!(i.setup_experiment(None, 0.0, None), Status::Ok);
    for (name, v) in reals {
        assert_eq!(i.set_real(&[vr::<M>(name)], &[*v]), Status::Ok, "{name}");
    }
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    i
}

#[test]
fn gauss_seidel_loop_matches_the_core_loop_and_does_not_allocate() {
    let (h, n) = (1e-3, 20_000);
    let mut plant = instance::<PlantFmu>(&[("phi0", 1.8), ("p0", 1.0)]);
    let mut ctrl = instance::<ControllerFmu>(&[]);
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
    let before = ALLOCS.with(|c| c.get());
    let mut t = 0.0;
    for k in 0..=n {
        assert_eq!(plant.get_real(&p_out, &mut x), Status::Ok);
        assert_eq!(ctrl.set_real(&c_in, &x), Status::Ok);
        assert_eq!(ctrl.get_real(&c_out, &mut y), Status::Ok);
        assert_eq!(plant.set_real(&p_in, &y[..1]), Status::Ok);
        got.push((x[0], y[0]));
        if k < n {
            assert_eq!(ctrl.do_step(t, h), Status::Ok);
            assert_eq!(plant.do_step(t, h), Status::Ok);
            t += h;
        }
    }
    assert_eq!(ALLOCS.with(|c| c.get()) - before, 0, "allocations on the per-step path");
    // Same semantics and the same clock (t += h): the same numbers, bit for bit.
    for (k, ((phi, u), r)) in got.iter().zip(&reference).enumerate() {
        assert!(*phi == r.phi && *u == r.u, "step {k}: FMU ({phi}, {u}) vs core ({}, {})", r.phi, r.u);
    }
}
