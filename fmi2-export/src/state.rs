//! FMU states: in-memory snapshots and their self-checking serialized form.
//!
//! Serialized layout (little endian):
//! `b"FMI2EXP\0"` | format version `u32` | GUID length `u32` | GUID bytes |
//! payload length `u64` | bincode payload of [`Snapshot`] | CRC-32 of all preceding bytes `u32`.

use bincode::Options;
use serde::{Deserialize, Serialize};

use crate::instance::MachineState;
use crate::model::Model;

/// Magic tag opening every serialized FMU state.
pub const STATE_MAGIC: &[u8; 8] = b"FMI2EXP\0";
/// Version of the serialized layout.
pub const STATE_FORMAT_VERSION: u32 = 1;

/// Everything that evolves during a simulation, as a value.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Snapshot<M> {
    pub model: M,
    pub time: f64,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    pub tolerance: Option<f64>,
    pub state: MachineState,
    pub stale: bool,
}

const BOX_MAGIC: u64 = 0x464d_4932_5354_4154; // "FMI2STAT"

/// What an `fmi2FMUstate` points to: a tagged snapshot.
pub(crate) struct StateBox<M> {
    magic: u64,
    guid: &'static str,
    pub(crate) snap: Snapshot<M>,
}

impl<M: Model> StateBox<M> {
    pub(crate) fn new(snap: Snapshot<M>) -> Self {
        StateBox {
            magic: BOX_MAGIC,
            guid: M::GUID,
            snap,
        }
    }

    /// Best-effort check that a pointer handed back by the importer is one of ours.
    pub(crate) fn is_valid(&self) -> bool {
        self.magic == BOX_MAGIC && self.guid == M::GUID
    }

    pub(crate) fn invalidate(&mut self) {
        self.magic = 0;
    }
}

fn options() -> impl Options {
    bincode::DefaultOptions::new()
        .with_fixint_encoding()
        .with_little_endian()
}

fn header_len<M: Model>() -> usize {
    8 + 4 + 4 + M::GUID.len() + 8
}

/// Exact size of the serialized form of `snap`.
pub fn serialized_size<M: Model>(snap: &Snapshot<M>) -> Result<usize, String> {
    let payload = options()
        .serialized_size(snap)
        .map_err(|e| format!("cannot size FMU state: {e}"))?;
    Ok(header_len::<M>() + payload as usize + 4)
}

/// Serialize `snap` into a fresh byte vector.
pub fn serialize<M: Model>(snap: &Snapshot<M>) -> Result<Vec<u8>, String> {
    let payload = options()
        .serialize(snap)
        .map_err(|e| format!("cannot serialize FMU state: {e}"))?;
    let mut out = Vec::with_capacity(header_len::<M>() + payload.len() + 4);
    out.extend_from_slice(STATE_MAGIC);
    out.extend_from_slice(&STATE_FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(M::GUID.len() as u32).to_le_bytes());
    out.extend_from_slice(M::GUID.as_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&payload);
    let crc = crc32fast::hash(&out);
    out.extend_from_slice(&crc.to_le_bytes());
    Ok(out)
}

fn take<'a>(bytes: &mut &'a [u8], n: usize, what: &str) -> Result<&'a [u8], String> {
    if bytes.len() < n {
        return Err(format!("serialized FMU state is truncated (in {what})"));
    }
    let (head, rest) = bytes.split_at(n);
    *bytes = rest;
    Ok(head)
}

/// Parse and check a serialized FMU state: magic, version, GUID, lengths, CRC, payload.
pub fn deserialize<M: Model>(bytes: &[u8]) -> Result<Snapshot<M>, String> {
    let all = bytes;
    let mut b = bytes;
    if take(&mut b, 8, "magic")? != STATE_MAGIC {
        return Err("not a serialized FMU state of this layer (bad magic)".into());
    }
    let version = u32::from_le_bytes(take(&mut b, 4, "version")?.try_into().unwrap_or_default());
    if version != STATE_FORMAT_VERSION {
        return Err(format!(
            "unsupported FMU state format version {version} (expected {STATE_FORMAT_VERSION})"
        ));
    }
    let guid_len =
        u32::from_le_bytes(take(&mut b, 4, "GUID length")?.try_into().unwrap_or_default()) as usize;
    let guid = take(&mut b, guid_len, "GUID")?;
    if guid != M::GUID.as_bytes() {
        return Err(format!(
            "FMU state belongs to another model (GUID '{}', expected '{}')",
            String::from_utf8_lossy(guid),
            M::GUID
        ));
    }
    let len = u64::from_le_bytes(take(&mut b, 8, "payload length")?.try_into().unwrap_or_default());
    if len > b.len() as u64 {
        return Err("serialized FMU state is truncated (in payload)".into());
    }
    let payload = take(&mut b, len as usize, "payload")?;
    let crc = u32::from_le_bytes(take(&mut b, 4, "checksum")?.try_into().unwrap_or_default());
    if !b.is_empty() {
        return Err(format!("serialized FMU state has {} trailing bytes", b.len()));
    }
    if crc32fast::hash(&all[..all.len() - 4]) != crc {
        return Err("serialized FMU state is corrupted (CRC mismatch)".into());
    }
    let snap: Snapshot<M> = options()
        .with_limit(len)
        .reject_trailing_bytes()
        .deserialize(payload)
        .map_err(|e| format!("serialized FMU state payload is invalid: {e}"))?;
    if snap.state == MachineState::Fatal || !snap.time.is_finite() || !snap.start_time.is_finite() {
        return Err("serialized FMU state is inconsistent".into());
    }
    Ok(snap)
}
