//! The GUID of a model: fixed, or derived from its model description so that any change of the
//! interface (a variable, a unit, a start value, a capability) changes the GUID by itself, and an
//! importer never pairs a new binary with an old `modelDescription.xml`.

use std::any::TypeId;
use std::sync::OnceLock;

use crate::model::Model;
use crate::xml::describe;

/// How [`Model::GUID`] is made.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Guid {
    /// This GUID, verbatim (braces included if wanted).
    Fixed(&'static str),
    /// `{<prefix>-<12 hex digits>}`: the prefix is the first four groups of a UUID, the last group
    /// the 48-bit FNV-1a hash of the model description written without GUID and generation date.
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

/// The GUID of `M`: checked by fmi2Instantiate, written to the XML and to serialized FMU states.
///
/// A fingerprinted GUID of a model whose table is invalid hashes the validation error instead
/// (such a model can be neither described nor instantiated, so the value only has to be stable).
/// Computed once per model type (writing the description takes a while); beyond 16 model types
/// in one binary, or a prefix longer than 49 bytes, it is computed anew and leaked per call.
pub fn guid<M: Model>() -> &'static str {
    let prefix = match M::GUID {
        Guid::Fixed(s) => return s,
        Guid::Fingerprinted(prefix) => prefix,
    };
    let id = TypeId::of::<M>();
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
                let g = derive::<M>(prefix);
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
    Box::leak(derive::<M>(prefix).into_boxed_str())
}

fn derive<M: Model>(prefix: &str) -> String {
    let description = describe::<M>("", "").unwrap_or_else(|e| e);
    format!("{{{prefix}-{}}}", fingerprint(&description))
}
