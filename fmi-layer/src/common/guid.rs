//! The GUID of a model (FMI 2.0's `guid`, FMI 3.0's `instantiationToken`: the same value): fixed,
//! or derived from everything either model description states of the interface, so that any
//! change of it (a variable, a unit, a start value, a capability) changes the GUID by itself, and
//! an importer never pairs a new binary with an old model description.

use std::any::TypeId;
use std::sync::OnceLock;

/// How [`crate::Model::GUID`] is made ([`crate::common::guid()`] gives the GUID itself).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Guid {
    /// This GUID, verbatim (braces included if wanted).
    Fixed(&'static str),
    /// `{<prefix>-<12 hex digits>}`: the prefix is the first four groups of a UUID, the last group
    /// the 48-bit FNV-1a hash of the interface
    /// ([`crate::common::description::guid`]).
    Fingerprinted(&'static str),
}

impl Guid {
    /// The fixed text, or the prefix.
    pub const fn text(self) -> &'static str {
        match self {
            Guid::Fixed(s) | Guid::Fingerprinted(s) => s,
        }
    }
}

/// 48-bit FNV-1a hash, as 12 lowercase hex digits.
pub fn fingerprint(text: &str) -> String {
    let hash = text.bytes().fold(0xcbf2_9ce4_8422_2325_u64, |h, b| (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3));
    format!("{:012x}", hash & 0xffff_ffff_ffff)
}

/// Longest derived GUID kept in static storage (a UUID-shaped one takes 38 bytes).
const MAX_LEN: usize = 64;

/// Derived GUIDs, one slot per model type, in static memory: nothing on the heap, so a host that
/// unloads the library (dlclose, FreeLibrary) leaves no orphaned allocation behind.
static DERIVED: [OnceLock<(TypeId, [u8; MAX_LEN], usize)>; 16] = [const { OnceLock::new() }; 16];

/// The derived GUID of the model type `id`, made by `make` the first time (writing the
/// description takes a while) and kept in static storage; beyond 16 model types in one binary,
/// or a GUID longer than 64 bytes, made anew and leaked per call.
pub(crate) fn derived(id: TypeId, make: impl Fn() -> String) -> &'static str {
    let text = |slot: &'static (TypeId, [u8; MAX_LEN], usize)| std::str::from_utf8(&slot.1[..slot.2]).ok();
    for slot in &DERIVED {
        match slot.get() {
            Some(entry) if entry.0 == id => {
                if let Some(g) = text(entry) {
                    return g;
                }
            }
            Some(_) => continue,
            None => {
                let g = make();
                if g.len() > MAX_LEN {
                    return Box::leak(g.into_boxed_str());
                }
                let mut bytes = [0; MAX_LEN];
                bytes[..g.len()].copy_from_slice(g.as_bytes());
                // Another thread may fill this slot first (with this or another model): then
                // look on from it.
                if slot.set((id, bytes, g.len())).is_ok() {
                    if let Some(g) = slot.get().and_then(text) {
                        return g;
                    }
                }
                if let Some(entry) = slot.get().filter(|e| e.0 == id) {
                    if let Some(g) = text(entry) {
                        return g;
                    }
                }
            }
        }
    }
    Box::leak(make().into_boxed_str())
}
