//! Component pointers that are not a live instance of the model (issue 16, defect 1): an instance
//! of another model, a freed instance and made-up pointers get fmi2Error from every entry point
//! (fmi2FreeInstance ignores them) without their memory being read.
//!
//! Every instance in this binary sits at the very end of its own mapping, with an inaccessible
//! page after it, and a freed instance's pages become inaccessible (and stay reserved): a read at
//! another model's offset, or any read of a freed instance, faults and ends the test binary.
#![cfg(target_os = "linux")]
mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::ffi::{c_char, c_int, c_void};
use std::ptr::null_mut;

use common::*;
use fmi_layer::ffi::*;
use fmi_layer::{abi, DefaultExperiment, EnumerationType, Instance, Model, Unit, Variable};
use serde::{Deserialize, Serialize};

/// A model whose instance is several kB: its fields lie far past the end of a `Lag` instance.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Big {
    table: [[f64; 32]; 20],
    u: f64,
    y: f64,
}

impl Default for Big {
    fn default() -> Self {
        Big { table: [[1.0; 32]; 20], u: 0.0, y: 0.0 }
    }
}

impl Model for Big {
    const MODEL_IDENTIFIER: &'static str = "Big";
    const MODEL_NAME: &'static str = "Big";
    const GUID: fmi_layer::Guid = fmi_layer::Guid::Fixed("{big-test}");
    const DESCRIPTION: &'static str = "y = u * table[19][31]";
    const VARIABLES: &'static [Variable<Self>] = &[
        Variable::real("u", 0, "Input", |m: &Big| m.u).set_real(|m, v| m.u = v).input(),
        Variable::real("y", 1, "Output", |m: &Big| m.y).output(),
    ];
    const UNITS: &'static [Unit] = &[];
    const ENUMERATIONS: &'static [EnumerationType] = &[];
    const DEFAULT_EXPERIMENT: DefaultExperiment =
        DefaultExperiment { start_time: 0.0, stop_time: 1.0, step_size: 0.1, tolerance: None };
    fn initialize(&mut self, _t0: f64) -> fmi_layer::ModelResult {
        Ok(())
    }
    fn update_outputs(&mut self, _t: f64) -> fmi_layer::ModelResult {
        self.y = self.u * self.table[19][31];
        Ok(())
    }
    fn do_step(&mut self, _t: f64, _h: f64) -> fmi_layer::Verdict {
        fmi_layer::Verdict::Continue
    }
}

// ---- the allocator: instances at the end of their own mapping ----------------------------------

extern "C" {
    fn mmap(addr: *mut c_void, len: usize, prot: c_int, flags: c_int, fd: c_int, off: i64) -> *mut c_void;
    fn mprotect(addr: *mut c_void, len: usize, prot: c_int) -> c_int;
}
const PROT_NONE: c_int = 0;
const PROT_RW: c_int = 3;
const MAP_PRIVATE_ANON: c_int = 0x02 | 0x20;
const MAP_FIXED: c_int = 0x10;
const MAP_NORESERVE: c_int = 0x4000;
const PAGE: usize = 4096;

/// `n` bytes ending exactly where an inaccessible page begins.
fn guarded(n: usize) -> *mut u8 {
    let rw = n.div_ceil(PAGE) * PAGE;
    // SAFETY: a fresh anonymous mapping; the last page is made inaccessible.
    unsafe {
        let base = mmap(null_mut(), rw + PAGE, PROT_RW, MAP_PRIVATE_ANON, -1, 0);
        assert_ne!(base as isize, -1, "mmap failed");
        assert_eq!(mprotect(base.add(rw), PAGE, PROT_NONE), 0);
        (base as *mut u8).add(rw - n)
    }
}

/// Replace the pages of a [`guarded`] block with inaccessible ones (the addresses stay reserved,
/// so no later allocation lands there).
fn poison(p: *mut u8, n: usize) {
    let end = (p as usize + n).next_multiple_of(PAGE);
    let rw = n.div_ceil(PAGE) * PAGE;
    // SAFETY: the block's own mapping, replaced in place.
    let r =
        unsafe { mmap((end - rw) as *mut c_void, rw, PROT_NONE, MAP_PRIVATE_ANON | MAP_FIXED | MAP_NORESERVE, -1, 0) };
    assert_ne!(r as isize, -1, "mmap(MAP_FIXED) failed");
}

fn is_instance(layout: Layout) -> bool {
    [size_of::<Instance<Lag>>(), size_of::<Instance<Decay>>(), size_of::<Instance<Big>>()].contains(&layout.size())
        && layout.align() <= 16
}

/// Instances (and anything of an instance's size) are [`guarded`].
struct Guarding;

unsafe impl GlobalAlloc for Guarding {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if is_instance(layout) {
            return guarded(layout.size());
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        if is_instance(layout) {
            return poison(ptr, layout.size());
        }
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Guarding = Guarding;

// ---- every entry point ------------------------------------------------------------------------

/// The status of each of the 40 status-returning entry points of `M` called on `c`, with
/// arguments that would be valid for a live instance.
fn every_entry_point<M: Model>(c: fmi2Component) -> Vec<(&'static str, fmi2Status)> {
    let vr = [0u32];
    let (mut r, mut i, mut b, mut s) = ([0.0f64], [0i32], [0i32], [std::ptr::null::<c_char>()]);
    let mut st: fmi2FMUstate = null_mut();
    let mut size = 0usize;
    let mut buf = [0 as c_char; 64];
    let (mut status, mut flag1, mut flag2) = (0u32, 0i32, 0i32);
    let mut info = fmi2EventInfo::default();
    let cats = [c"logAll".as_ptr()];
    let order = [1i32];
    // SAFETY: every array argument holds what its length says; `c` is what the test is about.
    unsafe {
        vec![
            ("fmi2SetDebugLogging", abi::set_debug_logging::<M>(c, 1, 1, cats.as_ptr())),
            ("fmi2SetupExperiment", abi::setup_experiment::<M>(c, 0, 0.0, 0.0, 1, 1.0)),
            ("fmi2EnterInitializationMode", abi::enter_initialization_mode::<M>(c)),
            ("fmi2ExitInitializationMode", abi::exit_initialization_mode::<M>(c)),
            ("fmi2Terminate", abi::terminate::<M>(c)),
            ("fmi2Reset", abi::reset::<M>(c)),
            ("fmi2GetReal", abi::get_real::<M>(c, vr.as_ptr(), 1, r.as_mut_ptr())),
            ("fmi2GetInteger", abi::get_integer::<M>(c, vr.as_ptr(), 1, i.as_mut_ptr())),
            ("fmi2GetBoolean", abi::get_boolean::<M>(c, vr.as_ptr(), 1, b.as_mut_ptr())),
            ("fmi2GetString", abi::get_string::<M>(c, vr.as_ptr(), 1, s.as_mut_ptr())),
            ("fmi2SetReal", abi::set_real::<M>(c, vr.as_ptr(), 1, r.as_ptr())),
            ("fmi2SetInteger", abi::set_integer::<M>(c, vr.as_ptr(), 1, i.as_ptr())),
            ("fmi2SetBoolean", abi::set_boolean::<M>(c, vr.as_ptr(), 1, b.as_ptr())),
            ("fmi2SetString", abi::set_string::<M>(c, vr.as_ptr(), 1, s.as_ptr())),
            ("fmi2GetFMUstate", abi::get_fmu_state::<M>(c, &mut st)),
            ("fmi2SetFMUstate", abi::set_fmu_state::<M>(c, st)),
            ("fmi2FreeFMUstate", abi::free_fmu_state::<M>(c, &mut st)),
            ("fmi2SerializedFMUstateSize", abi::serialized_fmu_state_size::<M>(c, st, &mut size)),
            ("fmi2SerializeFMUstate", abi::serialize_fmu_state::<M>(c, st, buf.as_mut_ptr(), buf.len())),
            ("fmi2DeSerializeFMUstate", abi::de_serialize_fmu_state::<M>(c, buf.as_ptr(), buf.len(), &mut st)),
            (
                "fmi2GetDirectionalDerivative",
                abi::get_directional_derivative::<M>(c, vr.as_ptr(), 1, vr.as_ptr(), 1, [1.0].as_ptr(), r.as_mut_ptr()),
            ),
            (
                "fmi2SetRealInputDerivatives",
                abi::set_real_input_derivatives::<M>(c, vr.as_ptr(), 1, order.as_ptr(), r.as_ptr()),
            ),
            (
                "fmi2GetRealOutputDerivatives",
                abi::get_real_output_derivatives::<M>(c, vr.as_ptr(), 1, order.as_ptr(), r.as_mut_ptr()),
            ),
            ("fmi2DoStep", abi::do_step::<M>(c, 0.0, 0.1, 1)),
            ("fmi2CancelStep", abi::cancel_step::<M>(c)),
            ("fmi2GetStatus", abi::get_status::<M>(c, fmi2StatusKind_fmi2DoStepStatus, &mut status)),
            ("fmi2GetRealStatus", abi::get_real_status::<M>(c, fmi2StatusKind_fmi2LastSuccessfulTime, r.as_mut_ptr())),
            ("fmi2GetIntegerStatus", abi::get_integer_status::<M>(c, fmi2StatusKind_fmi2DoStepStatus, i.as_mut_ptr())),
            ("fmi2GetBooleanStatus", abi::get_boolean_status::<M>(c, fmi2StatusKind_fmi2Terminated, b.as_mut_ptr())),
            ("fmi2GetStringStatus", abi::get_string_status::<M>(c, fmi2StatusKind_fmi2PendingStatus, s.as_mut_ptr())),
            ("fmi2EnterEventMode", abi::enter_event_mode::<M>(c)),
            ("fmi2NewDiscreteStates", abi::new_discrete_states::<M>(c, &mut info)),
            ("fmi2EnterContinuousTimeMode", abi::enter_continuous_time_mode::<M>(c)),
            ("fmi2CompletedIntegratorStep", abi::completed_integrator_step::<M>(c, 1, &mut flag1, &mut flag2)),
            ("fmi2SetTime", abi::set_time::<M>(c, 0.0)),
            ("fmi2SetContinuousStates", abi::set_continuous_states::<M>(c, r.as_ptr(), 1)),
            ("fmi2GetDerivatives", abi::get_derivatives::<M>(c, r.as_mut_ptr(), 1)),
            ("fmi2GetEventIndicators", abi::get_event_indicators::<M>(c, r.as_mut_ptr(), 1)),
            ("fmi2GetContinuousStates", abi::get_continuous_states::<M>(c, r.as_mut_ptr(), 1)),
            ("fmi2GetNominalsOfContinuousStates", abi::get_nominals_of_continuous_states::<M>(c, r.as_mut_ptr(), 1)),
        ]
    }
}

/// Every entry point of `M` answers fmi2Error for `c`, and fmi2FreeInstance ignores it.
fn refused_everywhere<M: Model>(c: fmi2Component, what: &str) {
    let calls = every_entry_point::<M>(c);
    assert_eq!(calls.len(), 40, "every entry point that takes a component, but fmi2FreeInstance");
    let accepted: Vec<_> = calls.iter().filter(|(_, s)| *s != ERROR).collect();
    assert!(accepted.is_empty(), "{what} given to {}: not refused by {accepted:?}", M::MODEL_IDENTIFIER);
    // SAFETY: the pointer under test.
    unsafe { abi::free_instance::<M>(c) };
}

/// The other model's functions refuse an instance in both interfaces, touch nothing (its logger
/// hears nothing, it still steps) and cannot free it.
#[test]
fn an_instance_of_another_model_is_refused_by_every_entry_point() {
    let lag = Fmu::initialized();
    let big = Fmu::<Big>::initialized_as(fmi2Type_fmi2CoSimulation);
    let decay = Fmu::<Decay>::initialized_as(fmi2Type_fmi2ModelExchange);
    refused_everywhere::<Big>(lag.c, "a Lag instance");
    refused_everywhere::<Decay>(lag.c, "a Lag instance");
    refused_everywhere::<Lag>(big.c, "a Big instance");
    refused_everywhere::<Lag>(decay.c, "a Decay instance");
    refused_everywhere::<Big>(decay.c, "a Decay instance");
    for (log, name) in [(&lag.log, "Lag"), (&big.log, "Big"), (&decay.log, "Decay")] {
        assert!(log.take().is_empty(), "the {name} instance's logger was reached");
    }
    assert_eq!(lag.step(0.0, 0.1), OK, "{}", lag.log.dump());
    assert_eq!(big.step(0.0, 0.1), OK, "{}", big.log.dump());
    assert_eq!(decay.set_time(0.1), OK, "{}", decay.log.dump());
}

/// A freed instance (its pages are inaccessible now) is refused by its own model's functions.
#[test]
fn a_freed_instance_is_refused_by_every_entry_point() {
    for fmu_type in [fmi2Type_fmi2CoSimulation, fmi2Type_fmi2ModelExchange] {
        let decay = Fmu::<Decay>::initialized_as(fmu_type);
        let c = decay.c;
        drop(decay); // fmi2FreeInstance
        refused_everywhere::<Decay>(c, "a freed Decay instance");
    }
    let lag = Fmu::initialized();
    let c = lag.c;
    drop(lag);
    refused_everywhere::<Lag>(c, "a freed Lag instance");
}

/// Made-up pointers: small blocks ending at an inaccessible page, an inaccessible page itself,
/// a stack address, misaligned and tiny values.
#[test]
fn made_up_pointers_are_refused_by_every_entry_point() {
    let tail = guarded(16);
    let beyond = tail.wrapping_add(16); // the first byte of the inaccessible page
    let mut local = [0u64; 4];
    let pointers: [(*mut c_void, &str); 5] = [
        (tail as _, "16 bytes before an inaccessible page"),
        (beyond as _, "an inaccessible page"),
        (local.as_mut_ptr() as _, "a stack array"),
        (tail.wrapping_add(3) as _, "a misaligned pointer"),
        (8 as _, "the address 8"),
    ];
    for (p, what) in pointers {
        refused_everywhere::<Lag>(p, what);
        refused_everywhere::<Big>(p, what);
        refused_everywhere::<Decay>(p, what);
    }
    assert_eq!(local, [0; 4], "the stack array was written to");
}

/// A thread that validated an instance before another thread freed it sees the free.
#[test]
fn a_free_on_another_thread_is_seen() {
    let lag = Fmu::initialized();
    assert_eq!(lag.step(0.0, 0.1), OK); // this thread now remembers the instance
    let c = lag.c as usize;
    std::thread::spawn(move || drop(lag)).join().unwrap();
    refused_everywhere::<Lag>(c as fmi2Component, "an instance freed on another thread");
}

/// Threads create, use and free their own instances at the same time, and check the instances
/// the others freed.
#[test]
fn instances_from_many_threads() {
    let threads: Vec<_> = (0..8)
        .map(|k| {
            std::thread::spawn(move || {
                let mut freed = Vec::new();
                for n in 0..300 {
                    let f = Fmu::initialized();
                    for j in 0..3 {
                        assert_eq!(f.step(j as f64 * 0.1, 0.1), OK, "thread {k}, instance {n}");
                    }
                    freed.push(f.c as usize);
                }
                freed
            })
        })
        .collect();
    let freed: Vec<usize> = threads.into_iter().flat_map(|t| t.join().unwrap()).collect();
    for c in freed.iter().step_by(97) {
        refused_everywhere::<Lag>(*c as fmi2Component, "an instance freed by another thread");
    }
}
