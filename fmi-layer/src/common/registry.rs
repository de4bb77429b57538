//! The live instances of this library and the handles the master holds for them. A handle is
//! not the instance's address but a slot of a fixed table and the slot's generation, so a freed
//! handle is refused without any memory being touched, even when the allocator hands the freed
//! instance's address to a new one: the new instance gets another generation, or another slot.
//! A slot whose generation would wrap is retired, never reused.
//!
//! One table per library (each cdylib links its own copy of this static, zeroed: no heap, so a
//! master may `dlclose` the library after freeing its instances). A model type check follows the
//! handle check ([`crate::Instance`] is `#[repr(C)]` with its model's `TypeId` first), so several
//! models in one Rust binary keep their instances apart.
//!
//! Each slot also holds the call in progress on its instance ([`enter`]): a second thread's call
//! is refused ([`Entry::Busy`]), a call the logger makes from inside the first one is nested, and
//! fmi2FreeInstance during a call (from the logger or another thread) is carried out when that
//! call returns. Per call: a few atomic loads and two compare-exchanges; no lock, no
//! thread-local access (which costs a call into the dynamic loader in a shared library) except
//! while the logger runs.

use std::sync::atomic::{AtomicPtr, AtomicU32, AtomicU8, AtomicUsize, Ordering};
use std::sync::{Mutex, PoisonError};

use crate::common::logging::Callback;
use crate::common::machine::Api;

#[cfg(not(target_pointer_width = "64"))]
compile_error!("handles encode a 32-bit generation beside the slot: 64-bit targets only");

/// Number of slots: at most this many instances of this library are live at once.
pub const SLOTS: usize = 1 << 15;

/// `busy`: a call is in progress.
const BUSY: u32 = 1;
/// `busy`: fmi2FreeInstance came during the call; the call frees the instance when it returns.
const FREE: u32 = 2;

/// One slot: the handle of the instance in it (0: empty), the instance, the generations used.
/// All zero when empty and unused (the table lies in zeroed memory).
pub(crate) struct Slot {
    handle: AtomicUsize,
    ptr: AtomicUsize,
    used: AtomicU32,
    busy: AtomicU32,
    /// The thread delivering log messages in the call in progress (0: none): its calls on this
    /// instance from the logger are nested, not concurrent.
    owner: AtomicUsize,
    api: AtomicU8,
    /// The logger, for refusing a concurrent caller (owned by the slot while it is occupied).
    shared: AtomicPtr<Shared>,
}

/// What a concurrent caller may read: the logger and the instance name, never changed.
struct Shared {
    callback: Callback,
    env: usize,
    name: std::ffi::CString,
}

#[allow(clippy::declare_interior_mutable_const)]
const EMPTY: Slot = Slot {
    handle: AtomicUsize::new(0),
    ptr: AtomicUsize::new(0),
    used: AtomicU32::new(0),
    busy: AtomicU32::new(0),
    owner: AtomicUsize::new(0),
    api: AtomicU8::new(0),
    shared: AtomicPtr::new(std::ptr::null_mut()),
};

static TABLE: [Slot; SLOTS] = [EMPTY; SLOTS];

/// The allocation cursor and the number of live instances; inserts and removals lock it.
static ALLOC: Mutex<(usize, usize)> = Mutex::new((0, 0));

fn handle_of(index: usize, gen: u32) -> usize {
    ((gen as usize) << 15 | index) << 4
}

fn slot_of(handle: usize) -> Option<&'static Slot> {
    (handle != 0 && handle & 0xF == 0 && handle >> 51 == 0).then(|| &TABLE[(handle >> 4) & (SLOTS - 1)])
}

/// This thread's tag (the address of a thread-local): only read on the logger's path.
fn thread_tag() -> usize {
    thread_local!(static TAG: u8 = const { 0 });
    TAG.with(|t| t as *const u8 as usize)
}

/// A call's hold on an instance, from [`enter`].
pub(crate) enum Entry {
    /// The outermost call: the instance is this call's until [`release`].
    Outer(&'static Slot, *mut ()),
    /// A call from the logger during a call on the same instance (same thread).
    Nested(&'static Slot, *mut ()),
    /// Another thread is in a call on the instance.
    Busy(&'static Slot),
    /// The instance was instantiated through the other FMI version (not held, not touched).
    OtherApi(&'static Slot),
}

/// Register `p`, a new instance of `M` (a value that begins with `TypeId::of::<M>()`, laid out
/// `#[repr(C)]`), as held by the calling thread ([`Entry::Outer`] until [`release`]). `None`
/// when every slot is taken.
pub(crate) fn insert(
    p: *mut (),
    api: Api,
    callback: Callback,
    env: usize,
    name: &std::ffi::CStr,
) -> Option<(usize, &'static Slot)> {
    let mut alloc = ALLOC.lock().unwrap_or_else(PoisonError::into_inner);
    for k in 0..SLOTS {
        let index = (alloc.0 + k) % SLOTS;
        let s = &TABLE[index];
        let used = s.used.load(Ordering::Relaxed);
        if s.handle.load(Ordering::Relaxed) != 0 || used == u32::MAX {
            continue; // taken, or retired (its generations are used up)
        }
        let gen = used + 1;
        s.used.store(gen, Ordering::Relaxed);
        s.busy.store(BUSY, Ordering::Relaxed);
        s.owner.store(0, Ordering::Relaxed);
        s.api.store(api as u8, Ordering::Relaxed);
        let shared = Box::new(Shared { callback, env, name: name.to_owned() });
        s.shared.store(Box::into_raw(shared), Ordering::Relaxed);
        s.ptr.store(p as usize, Ordering::Relaxed);
        let h = handle_of(index, gen);
        s.handle.store(h, Ordering::Release);
        *alloc = ((index + 1) % SLOTS, alloc.1 + 1);
        return Some((h, s));
    }
    None
}

/// The instance behind `handle` if it is a live instance of `M`, without a hold on it.
/// Dereferences nothing but the instance's model type.
#[inline]
fn resolve<M: 'static>(handle: usize) -> Option<(&'static Slot, *mut ())> {
    let s = slot_of(handle)?;
    if s.handle.load(Ordering::Acquire) != handle {
        return None;
    }
    let p = s.ptr.load(Ordering::Relaxed);
    std::sync::atomic::fence(Ordering::Acquire);
    if s.handle.load(Ordering::Relaxed) != handle {
        return None; // freed and the slot taken again meanwhile
    }
    // SAFETY: `p` is a live registered value, which begins with its model's TypeId (`insert`'s
    // contract); a master that frees it concurrently breaks FMI's rule of one call at a time.
    (unsafe { *(p as *const std::any::TypeId) } == std::any::TypeId::of::<M>()).then_some((s, p as *mut ()))
}

/// The instance behind `handle` if it is a live instance of `M` (for tests and embedders that
/// inspect an instance between calls; nothing is held).
pub fn instance_ptr<M: 'static>(handle: *mut std::ffi::c_void) -> Option<*mut ()> {
    resolve::<M>(handle as usize).map(|(_, p)| p)
}

/// Take hold of the instance behind `handle` for a call of FMI version `api` (`None`: not a
/// live instance of `M`).
#[inline]
pub(crate) fn enter<M: 'static>(handle: usize, api: Api) -> Option<Entry> {
    let (s, p) = resolve::<M>(handle)?;
    if s.api.load(Ordering::Relaxed) != api as u8 {
        return Some(Entry::OtherApi(s));
    }
    if s.busy.compare_exchange(0, BUSY, Ordering::Acquire, Ordering::Relaxed).is_err() {
        return Some(contended(s, p));
    }
    if s.handle.load(Ordering::Relaxed) != handle {
        // Freed between the check and the hold (a master's race): let go untouched.
        s.busy.store(0, Ordering::Release);
        return None;
    }
    Some(Entry::Outer(s, p))
}

#[cold]
#[inline(never)]
fn contended(s: &'static Slot, p: *mut ()) -> Entry {
    if s.owner.load(Ordering::Acquire) == thread_tag() {
        Entry::Nested(s, p)
    } else {
        Entry::Busy(s)
    }
}

impl Slot {
    /// The calling thread is about to call the logger (its calls back are nested).
    pub(crate) fn delivering(&self, on: bool) {
        self.owner.store(if on { thread_tag() } else { 0 }, Ordering::Release);
    }

    /// Whether fmi2FreeInstance came during the call in progress.
    pub(crate) fn free_pending(&self) -> bool {
        self.busy.load(Ordering::Acquire) & FREE != 0
    }

    /// Ask for the instance to be freed when the call in progress returns.
    pub(crate) fn request_free(&self) {
        self.busy.fetch_or(FREE, Ordering::AcqRel);
    }

    /// End the outermost call: true if the instance is to be freed now (its caller then frees it
    /// with [`remove`]), false if it stays live (and is no longer held).
    pub(crate) fn release(&self) -> bool {
        self.busy.compare_exchange(BUSY, 0, Ordering::Release, Ordering::Relaxed).is_err()
    }

    /// The FMI version the instance in the slot was instantiated through.
    pub(crate) fn api(&self) -> Api {
        if self.api.load(Ordering::Relaxed) == Api::Fmi3 as u8 {
            Api::Fmi3
        } else {
            Api::Fmi2
        }
    }

    /// Tell the logger of the instance that `func` was refused because another thread is in a
    /// call on it.
    #[cold]
    #[inline(never)]
    pub(crate) fn refuse_concurrent(&self, func: &str) {
        self.refuse(
            func,
            format_args!(
                "refused: another thread is in a call on this instance (an instance may be called from one thread \
                 at a time)"
            ),
        );
    }

    /// Log `"<func>: <why>"` as an error to the instance's logger, without touching the instance:
    /// reads only what never changes while the instance is live.
    #[cold]
    #[inline(never)]
    pub(crate) fn refuse(&self, func: &str, why: std::fmt::Arguments<'_>) {
        // SAFETY: `shared` lives as long as the slot holds the instance (a master freeing the
        // instance during this concurrent call breaks FMI's rule of one call at a time).
        let Some(sh) = (unsafe { self.shared.load(Ordering::Acquire).as_ref() }) else { return };
        crate::common::logging::emit(
            sh.callback,
            sh.env as crate::ffi::fmi2ComponentEnvironment,
            &sh.name,
            crate::ffi::Status::Error,
            crate::common::logging::Category::StatusError,
            format_args!("{func}: {why}"),
        );
    }
}

/// Empty the slot of an instance held by the calling thread, before its memory is released; its
/// handle is refused from now on.
pub(crate) fn remove(s: &'static Slot) {
    let mut alloc = ALLOC.lock().unwrap_or_else(PoisonError::into_inner);
    s.handle.store(0, Ordering::Release);
    s.ptr.store(0, Ordering::Relaxed);
    s.owner.store(0, Ordering::Relaxed);
    let shared = s.shared.swap(std::ptr::null_mut(), Ordering::AcqRel);
    s.busy.store(0, Ordering::Release);
    alloc.1 -= 1;
    drop(alloc);
    if !shared.is_null() {
        // SAFETY: made by `insert` with Box::into_raw and no longer reachable from the slot.
        drop(unsafe { Box::from_raw(shared) });
    }
}

/// Number of live instances of all models of this library.
pub fn live_instances() -> usize {
    ALLOC.lock().unwrap_or_else(PoisonError::into_inner).1
}
