//! Every Mach-O slice of `binaries/darwin64/<id>.dylib` carries an ad-hoc code signature that
//! macOS on arm64 accepts: `LC_CODE_SIGNATURE` points at a SuperBlob at the end of the slice
//! whose CodeDirectory (SHA-256, ad hoc) hashes every page of the slice before the signature.
//! The hashes are recomputed here from the slice's bytes (an independent check of what the
//! linker and `rust-objcopy` wrote), following Apple's `cs_blobs.h` layout (big-endian).

use crate::common;

use object::{
    macho,
    read::macho::{FatArch, MachHeader, MachOFatFile32},
    Endianness,
};
use sha2::{Digest, Sha256};

const CSMAGIC_EMBEDDED_SIGNATURE: u32 = 0xfade_0cc0;
const CSMAGIC_CODEDIRECTORY: u32 = 0xfade_0c02;
const CSSLOT_CODEDIRECTORY: u32 = 0;
const CS_HASHTYPE_SHA256: u8 = 2;
const CS_ADHOC: u32 = 0x2;

fn be32(data: &[u8], at: usize) -> Result<u32, String> {
    data.get(at..at + 4).map(|b| u32::from_be_bytes(b.try_into().unwrap())).ok_or(format!("truncated at {at}"))
}

/// What a valid signature says, for the test's printout.
#[derive(Debug)]
struct Signature {
    identifier: String,
    pages: usize,
    page_size: usize,
}

/// Checks the code signature of one thin Mach-O (64-bit) `slice`.
fn verify_slice(slice: &[u8]) -> Result<Signature, String> {
    let header = macho::MachHeader64::<Endianness>::parse(slice, 0).map_err(|e| e.to_string())?;
    let endian = header.endian().map_err(|e| e.to_string())?;
    let mut commands = header.load_commands(endian, slice, 0).map_err(|e| e.to_string())?;
    let mut signature = None;
    while let Some(cmd) = commands.next().map_err(|e| e.to_string())? {
        if cmd.cmd() == macho::LC_CODE_SIGNATURE {
            let data = cmd.data::<macho::LinkeditDataCommand<Endianness>>().map_err(|e| e.to_string())?;
            signature = Some((data.dataoff.get(endian) as usize, data.datasize.get(endian) as usize));
        }
    }
    let (offset, size) = signature.ok_or("no LC_CODE_SIGNATURE")?;
    let blob = slice.get(offset..offset + size).ok_or("LC_CODE_SIGNATURE points past the slice")?;
    if be32(blob, 0)? != CSMAGIC_EMBEDDED_SIGNATURE {
        return Err(format!("signature magic {:#x}, not an embedded-signature SuperBlob", be32(blob, 0)?));
    }
    let count = be32(blob, 8)? as usize;
    let directory = (0..count)
        .map(|i| Ok((be32(blob, 12 + 8 * i)?, be32(blob, 16 + 8 * i)? as usize)))
        .collect::<Result<Vec<_>, String>>()?
        .into_iter()
        .find(|&(slot, _)| slot == CSSLOT_CODEDIRECTORY)
        .ok_or("SuperBlob has no CodeDirectory")?
        .1;
    let cd = blob.get(directory..).ok_or("CodeDirectory offset past the SuperBlob")?;
    if be32(cd, 0)? != CSMAGIC_CODEDIRECTORY {
        return Err(format!("CodeDirectory magic {:#x}", be32(cd, 0)?));
    }
    let cd = cd.get(..be32(cd, 4)? as usize).ok_or("CodeDirectory longer than the SuperBlob")?;
    let (flags, hash_offset, ident_offset) = (be32(cd, 12)?, be32(cd, 16)? as usize, be32(cd, 20)? as usize);
    let (code_slots, code_limit) = (be32(cd, 28)? as usize, be32(cd, 32)? as usize);
    let (hash_size, hash_type, page_shift) = (cd[36] as usize, cd[37], cd[39]);
    if flags & CS_ADHOC == 0 {
        return Err(format!("CodeDirectory flags {flags:#x} lack CS_ADHOC"));
    }
    if hash_type != CS_HASHTYPE_SHA256 || hash_size != 32 {
        return Err(format!("hash type {hash_type} of size {hash_size}, not SHA-256"));
    }
    if code_limit != offset {
        return Err(format!(
            "code limit {code_limit} is not the signature's offset {offset}: not every byte is hashed"
        ));
    }
    let page_size = 1usize << page_shift;
    if code_slots != code_limit.div_ceil(page_size) {
        return Err(format!("{code_slots} page hashes for {code_limit} bytes in pages of {page_size}"));
    }
    for (page, chunk) in slice[..code_limit].chunks(page_size).enumerate() {
        let at = hash_offset + page * hash_size;
        let stored = cd.get(at..at + hash_size).ok_or("page hashes past the CodeDirectory")?;
        if Sha256::digest(chunk).as_slice() != stored {
            return Err(format!("page {page} (bytes {}..) does not match its hash", page * page_size));
        }
    }
    let ident = cd.get(ident_offset..).and_then(|s| s.split(|&b| b == 0).next()).unwrap_or_default();
    Ok(Signature { identifier: String::from_utf8_lossy(ident).into_owned(), pages: code_slots, page_size })
}

/// The thin slices of a universal Mach-O, named by cpu.
fn slices(data: &[u8]) -> Vec<(&'static str, &[u8])> {
    let fat = MachOFatFile32::parse(data).expect("darwin64 library is a universal (fat) Mach-O");
    fat.arches()
        .iter()
        .map(|arch| {
            let cpu = match arch.cputype() {
                macho::CPU_TYPE_X86_64 => "x86_64",
                macho::CPU_TYPE_ARM64 => "arm64",
                other => panic!("unexpected cpu type {other:#x}"),
            };
            (cpu, arch.data(data).unwrap())
        })
        .collect()
}

#[test]
fn every_darwin64_slice_is_signed_ad_hoc_over_its_bytes() {
    for id in common::MODELS {
        let fmu = common::unpack(id, "codesign");
        let data = std::fs::read(fmu.binary("darwin64")).unwrap();
        let slices = slices(&data);
        assert_eq!(slices.len(), 2, "{id}: universal slices");
        for (cpu, slice) in slices {
            let sig = verify_slice(slice).unwrap_or_else(|e| panic!("{id}.dylib {cpu} slice: {e}"));
            println!(
                "{id}.dylib {cpu}: ad hoc, {} pages of {} B, identifier {}",
                sig.pages, sig.page_size, sig.identifier
            );
        }
    }
}

/// The check itself rejects a slice whose bytes changed after signing (one byte of the code
/// flipped, as an install-name rewrite would) and one with no signature command.
#[test]
fn verify_slice_rejects_a_modified_or_unsigned_slice() {
    let fmu = common::unpack("WingRockPlant", "codesign-tamper");
    let data = std::fs::read(fmu.binary("darwin64")).unwrap();
    for (cpu, slice) in slices(&data) {
        let Ok(sig) = verify_slice(slice) else { continue };
        let mut tampered = slice.to_vec();
        tampered[sig.page_size + 7] ^= 1;
        let err = verify_slice(&tampered).unwrap_err();
        assert!(err.contains("page 1 "), "{cpu}: {err}");
        let mut unsigned = slice.to_vec();
        let header = macho::MachHeader64::<Endianness>::parse(slice, 0).unwrap();
        let endian = header.endian().unwrap();
        let mut commands = header.load_commands(endian, slice, 0).unwrap();
        let mut at = 32;
        while let Some(cmd) = commands.next().unwrap() {
            if cmd.cmd() == macho::LC_CODE_SIGNATURE {
                unsigned[at..at + 4].copy_from_slice(&0x7fff_fffeu32.to_le_bytes());
            }
            at += cmd.cmdsize() as usize;
        }
        assert_eq!(verify_slice(&unsigned).unwrap_err(), "no LC_CODE_SIGNATURE", "{cpu}");
        return;
    }
    panic!("no signed slice to tamper with");
}
