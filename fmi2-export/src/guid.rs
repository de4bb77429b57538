//! The GUID of a model: fixed, or derived from its model description so that any change of the
//! interface (a variable, a unit, a start value, a capability) changes the GUID by itself, and an
//! importer never pairs a new binary with an old `modelDescription.xml`.

use std::any::TypeId;
use std::sync::Mutex;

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

/// Derived GUIDs, computed once per model type (writing the description takes a while).
static DERIVED: Mutex<Vec<(TypeId, &'static str)>> = Mutex::new(Vec::new());

/// The GUID of `M`: checked by fmi2Instantiate, written to the XML and to serialized FMU states.
///
/// A fingerprinted GUID of a model whose table is invalid hashes the validation error instead
/// (such a model can be neither described nor instantiated, so the value only has to be stable).
pub fn guid<M: Model>() -> &'static str {
    let prefix = match M::GUID {
        Guid::Fixed(s) => return s,
        Guid::Fingerprinted(prefix) => prefix,
    };
    let mut derived = DERIVED.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    if let Some((_, g)) = derived.iter().find(|(t, _)| *t == TypeId::of::<M>()) {
        return g;
    }
    let description = describe::<M>("", "").unwrap_or_else(|e| e);
    let g: &'static str = Box::leak(format!("{{{prefix}-{}}}", fingerprint(&description)).into_boxed_str());
    derived.push((TypeId::of::<M>(), g));
    g
}
