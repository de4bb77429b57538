//! The live instances of this library: a component pointer is dereferenced only once it is
//! known here as a live instance of the model the entry point was made for, so a freed pointer,
//! an instance of another model (or of another FMU's copy of this layer) and garbage are refused
//! without their memory being touched.
//!
//! One set per library (each cdylib links its own copy of this static), keyed by address and
//! model type, so several models in one Rust binary keep their instances apart. The set's heap
//! is released when its last instance is freed (a master may `dlclose` the library afterwards).
//!
//! Per-call cost: the library remembers the last instance validated (by any thread) until an
//! instance is freed; a call on it compares one address and the model type the instance holds
//! at its start ([`crate::Instance`] is `#[repr(C)]` with its model's `TypeId` first), with no
//! thread-local access (which costs a call into the dynamic loader in a shared library). Each
//! thread also remembers the last instance it validated together with the number of frees at
//! that time; while no instance of this library has been freed since, that check is a
//! thread-local compare and one atomic load. Otherwise the locked set is consulted.
//!
//! This cannot help a master that frees an instance while another thread is still calling it:
//! FMI 2.0 §2.1.5 forbids concurrent calls on one instance, fmi2FreeInstance included.

use std::any::TypeId;
use std::cell::Cell;
use std::collections::HashMap;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::{Mutex, MutexGuard, PoisonError};

/// Live instance address → its model type. `None` when empty, so no heap is held then.
static LIVE: Mutex<Option<HashMap<usize, TypeId>>> = Mutex::new(None);

/// Instances freed so far; changed only with [`LIVE`] locked.
static FREES: AtomicU64 = AtomicU64::new(0);

/// The last instance validated: 0, or the address of a live instance (set and cleared with
/// [`LIVE`] locked; every removal clears it).
static LAST_ANY: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// The last instance this thread validated: (address, model, [`FREES`] at that time).
    static LAST: Cell<Option<(usize, TypeId, u64)>> = const { Cell::new(None) };
}

fn live() -> MutexGuard<'static, Option<HashMap<usize, TypeId>>> {
    LIVE.lock().unwrap_or_else(PoisonError::into_inner)
}

/// Record `p`, a new instance of `M`: a value that begins with `TypeId::of::<M>()` (laid out
/// `#[repr(C)]`) for as long as it is registered.
pub(crate) fn insert<M: 'static>(p: *const ()) {
    live().get_or_insert_with(HashMap::new).insert(p as usize, TypeId::of::<M>());
}

/// Whether `p` is a live instance of `M` (NULL never is). Dereferences nothing.
#[inline]
pub(crate) fn is_live<M: 'static>(p: *const ()) -> bool {
    // SAFETY: `LAST_ANY` holds only the address of a live registered value, which begins with
    // its model's TypeId (`insert`'s contract); null never matches.
    if !p.is_null()
        && LAST_ANY.load(Ordering::Acquire) == p as usize
        && unsafe { *(p as *const TypeId) } == TypeId::of::<M>()
    {
        return true;
    }
    is_live_here::<M>(p)
}

/// [`is_live`] for another instance than the last one validated: this thread's last, else the set.
#[cold]
#[inline(never)]
fn is_live_here<M: 'static>(p: *const ()) -> bool {
    let key = (p as usize, TypeId::of::<M>(), FREES.load(Ordering::Acquire));
    LAST.try_with(Cell::get).ok().flatten() == Some(key) || is_live_locked::<M>(p)
}

#[cold]
#[inline(never)]
fn is_live_locked<M: 'static>(p: *const ()) -> bool {
    let set = live();
    let ok = set.as_ref().and_then(|s| s.get(&(p as usize))) == Some(&TypeId::of::<M>());
    if ok {
        LAST_ANY.store(p as usize, Ordering::Release);
        // FREES cannot change while the set is locked.
        let _ = LAST.try_with(|l| l.set(Some((p as usize, TypeId::of::<M>(), FREES.load(Ordering::Relaxed)))));
    }
    ok
}

/// Forget `p` before its memory is released: true if it was a live instance of `M` (which every
/// thread's remembered instance then no longer vouches for), false (nothing changed) otherwise.
pub(crate) fn remove<M: 'static>(p: *const ()) -> bool {
    let mut set = live();
    let Some(s) = set.as_mut().filter(|s| s.get(&(p as usize)) == Some(&TypeId::of::<M>())) else {
        return false;
    };
    s.remove(&(p as usize));
    LAST_ANY.store(0, Ordering::Release);
    if s.is_empty() {
        *set = None;
    }
    FREES.fetch_add(1, Ordering::Release);
    true
}

/// Number of live instances of all models of this library.
pub fn live_instances() -> usize {
    live().as_ref().map_or(0, HashMap::len)
}
