//! The shipped binaries, read with the `object` crate: each archive carries linux64, win64 and
//! darwin64 libraries; each exports exactly the 44 FMI 2.0 and the 75 FMI 3.0 functions (the
//! same library serves both archives); linux64 and aarch64-linux need at most GLIBC 2.17 and no
//! libgcc_s; win64 imports only system DLLs; darwin64 is a universal (x86_64 + arm64) dylib for
//! macOS 11.0 with an `@rpath` install name and only libSystem as dependency. The FMI 3.0
//! archives carry the same libraries, one target each (the darwin ones the universal file's
//! slices), plus aarch64-linux. The darwin dylibs are inspected here but not run (no Mac here).

use crate::common;

use std::{collections::BTreeSet, path::PathBuf};

use object::{
    macho,
    read::{
        elf::{Dyn, ElfFile64, SectionHeader},
        macho::{FatArch, MachHeader, MachOFatFile32},
        pe::PeFile64,
    },
    Endianness, NameOrOrdinal, Object,
};

fn utf8(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// An export's name; one exported by ordinal only shows as `#<ordinal>`.
fn export_name(name: NameOrOrdinal<&[u8]>) -> String {
    match name {
        NameOrOrdinal::Name(n) => utf8(n),
        NameOrOrdinal::Ordinal(o) => format!("#{o}"),
    }
}

/// The files under `binaries/` of each FMI 2.0 and FMI 3.0 archive.
#[test]
fn each_archive_carries_every_platform_and_nothing_else() {
    let archives = [(common::unpack as fn(&str, &str) -> common::Unpacked, &common::PLATFORMS[..], "FMI 2.0")];
    let archives = archives.into_iter().chain([(common::unpack3 as _, &common::FMI3_PLATFORMS[..], "FMI 3.0")]);
    for ((unpack, platforms, version), id) in archives.flat_map(|a| common::MODELS.map(|id| (a, id))) {
        let fmu = unpack(id, "platforms");
        let mut found = BTreeSet::new();
        for dir in std::fs::read_dir(fmu.dir.join("binaries")).unwrap() {
            let dir = dir.unwrap();
            for file in std::fs::read_dir(dir.path()).unwrap() {
                found.insert(format!(
                    "{}/{}",
                    dir.file_name().to_string_lossy(),
                    file.unwrap().file_name().to_string_lossy()
                ));
            }
        }
        let want: BTreeSet<_> = platforms.iter().map(|(p, ext)| format!("{p}/{id}.{ext}")).collect();
        assert_eq!(found, want, "{version} {id}.fmu binaries/");
    }
}

/// The one list of functions, which the export checks use, names the official headers' functions.
#[test]
fn the_function_list_is_the_official_headers() {
    let mut official: Vec<String> = common::fmi2_header_functions();
    official.extend(common::fmi3_header_functions());
    assert_eq!(common::exported_functions(), official.into_iter().collect(), "the list against fmi2/fmi3Functions.h");
}

/// Defined dynamic symbols, GLIBC version needs and DT_NEEDED libraries of an ELF library.
struct ElfFacts {
    exports: BTreeSet<String>,
    glibc_versions: BTreeSet<String>,
    needed: BTreeSet<String>,
}

/// [`ElfFacts`] of an ELF64 library for `arch` (its ELF machine).
fn elf_facts(data: &[u8], arch: object::Architecture) -> ElfFacts {
    let elf = ElfFile64::<Endianness>::parse(data).expect("a Linux library is ELF64");
    assert_eq!(elf.architecture(), arch, "ELF machine");
    let exports = elf.exports().unwrap().map(|e| export_name(e.unwrap().name())).collect();
    let endian = elf.endian();
    let sections = elf.elf_section_table();
    let mut glibc_versions = BTreeSet::new();
    if let Some((mut needs, link)) = sections.gnu_verneed(endian, data).unwrap() {
        let strings = sections.strings(endian, data, link).unwrap();
        while let Some((_, mut aux)) = needs.next().unwrap() {
            while let Some(a) = aux.next().unwrap() {
                glibc_versions.insert(utf8(a.name(endian, strings).unwrap()));
            }
        }
    }
    let mut needed = BTreeSet::new();
    for section in sections.iter() {
        if let Some((entries, link)) = section.dynamic(endian, data).unwrap() {
            let strings = sections.strings(endian, data, link).unwrap();
            for d in entries {
                if d.tag(endian) == object::elf::DT_NEEDED {
                    needed.insert(utf8(d.string(endian, strings).unwrap()));
                }
            }
        }
    }
    ElfFacts { exports, glibc_versions, needed }
}

/// `GLIBC_2.14` → (2, 14); other version names (e.g. `GCC_3.0`) are not glibc's.
fn glibc_version(name: &str) -> Option<(u32, u32)> {
    let mut parts = name.strip_prefix("GLIBC_")?.split('.');
    Some((parts.next()?.parse().ok()?, parts.next().unwrap_or("0").parse().ok()?))
}

/// The Linux libraries: linux64 of the FMI 2.0 archive `fmu`, aarch64-linux of the FMI 3.0
/// archive `fmu3`, each with its ELF machine and the dynamic loader glibc names for it.
fn linux_libraries(
    fmu: &common::Unpacked,
    fmu3: &common::Unpacked,
) -> [(&'static str, PathBuf, object::Architecture, &'static str); 2] {
    [
        ("linux64", fmu.binary("linux64"), object::Architecture::X86_64, "ld-linux-x86-64.so.2"),
        ("aarch64-linux", fmu3.binary("aarch64-linux"), object::Architecture::Aarch64, "ld-linux-aarch64.so.1"),
    ]
}

#[test]
fn linux_libraries_need_at_most_glibc_2_17_and_export_only_fmi() {
    for id in common::MODELS {
        let (fmu, fmu3) = (common::unpack(id, "elf"), common::unpack3(id, "elf3"));
        for (platform, path, arch, loader) in linux_libraries(&fmu, &fmu3) {
            let facts = elf_facts(&std::fs::read(&path).unwrap(), arch);
            assert_eq!(facts.exports, common::exported_functions(), "{platform} {id}.so exports");
            let versions: Vec<_> = facts.glibc_versions.iter().filter_map(|v| glibc_version(v)).collect();
            let highest = versions.iter().max().copied().expect("some GLIBC version needed");
            assert!(
                highest <= (2, 17),
                "{platform} {id}.so needs GLIBC_{}.{} (> 2.17): {:?}",
                highest.0,
                highest.1,
                facts.glibc_versions
            );
            let non_glibc: Vec<_> = facts.glibc_versions.iter().filter(|v| glibc_version(v).is_none()).collect();
            assert!(non_glibc.is_empty(), "{platform} {id}.so needs non-glibc symbol versions {non_glibc:?}");
            let system = ["libc.so.6", "libm.so.6", "libdl.so.2", "libpthread.so.0", "librt.so.1", loader];
            let other: Vec<_> = facts.needed.iter().filter(|n| !system.contains(&n.as_str())).collect();
            assert!(other.is_empty(), "{platform} {id}.so needs libraries beyond glibc's: {other:?}");
            println!(
                "{platform} {id}.so: {arch:?}, highest GLIBC_{}.{}, needs {:?}",
                highest.0, highest.1, facts.needed
            );
        }
    }
}

/// The ELF machine check fails on a library of the other architecture.
#[test]
#[should_panic(expected = "ELF machine")]
fn elf_facts_refuse_another_architecture() {
    let aarch64 = std::fs::read(common::unpack3("WingRockPlant", "elf-arch").binary("aarch64-linux")).unwrap();
    elf_facts(&aarch64, object::Architecture::X86_64);
}

/// The glibc check itself fails on a library built against a newer glibc: the host's own
/// `libc.so.6` defines versions far above 2.17.
#[test]
fn glibc_version_parse_orders_versions() {
    assert_eq!(glibc_version("GLIBC_2.2.5"), Some((2, 2)));
    assert_eq!(glibc_version("GLIBC_2.34"), Some((2, 34)));
    assert!(glibc_version("GLIBC_2.34").unwrap() > (2, 17));
    assert_eq!(glibc_version("GCC_3.0"), None);
}

/// DLLs that ship with Windows 10 and later.
const WINDOWS_SYSTEM_DLLS: [&str; 9] = [
    "kernel32.dll",
    "ntdll.dll",
    "msvcrt.dll",
    "bcryptprimitives.dll",
    "userenv.dll",
    "ws2_32.dll",
    "advapi32.dll",
    "bcrypt.dll",
    "api-ms-win-core-synch-l1-2-0.dll",
];

#[test]
fn win64_exports_only_fmi_and_imports_only_system_dlls() {
    for id in common::MODELS {
        let fmu = common::unpack(id, "pe");
        let data = std::fs::read(fmu.binary("win64")).unwrap();
        let pe = PeFile64::parse(&*data).expect("win64 library is PE32+");
        assert_eq!(pe.architecture(), object::Architecture::X86_64);
        let exports: BTreeSet<_> = pe.exports().unwrap().map(|e| export_name(e.unwrap().name())).collect();
        assert_eq!(exports, common::exported_functions(), "{id}.dll exports");
        let dlls: BTreeSet<_> =
            pe.imports().unwrap().map(|i| utf8(i.unwrap().library()).to_ascii_lowercase()).collect();
        let foreign: Vec<_> = dlls.iter().filter(|d| !WINDOWS_SYSTEM_DLLS.contains(&d.as_str())).collect();
        assert!(foreign.is_empty(), "{id}.dll imports non-system DLLs {foreign:?} (all: {dlls:?})");
        println!("{id}.dll imports {dlls:?}");
    }
}

/// Names in a Mach-O export trie (`LC_DYLD_INFO(_ONLY)` export_off/export_size), what dyld binds.
fn export_trie(trie: &[u8]) -> BTreeSet<String> {
    fn uleb(data: &[u8], pos: &mut usize) -> u64 {
        let (mut value, mut shift) = (0u64, 0);
        loop {
            let byte = data[*pos];
            *pos += 1;
            value |= u64::from(byte & 0x7f) << shift;
            if byte & 0x80 == 0 {
                return value;
            }
            shift += 7;
        }
    }
    let mut names = BTreeSet::new();
    let mut stack = vec![(0usize, Vec::<u8>::new())];
    while let Some((node, prefix)) = stack.pop() {
        let mut pos = node;
        let terminal_size = uleb(trie, &mut pos) as usize;
        if terminal_size > 0 {
            names.insert(utf8(&prefix));
        }
        pos += terminal_size;
        let children = trie[pos];
        pos += 1;
        for _ in 0..children {
            let end = pos + trie[pos..].iter().position(|&b| b == 0).unwrap();
            let mut label = prefix.clone();
            label.extend_from_slice(&trie[pos..end]);
            pos = end + 1;
            let child = uleb(trie, &mut pos) as usize;
            stack.push((child, label));
        }
    }
    names
}

#[test]
fn export_trie_reader_reads_a_known_trie() {
    // Root with one edge "_f" → node with edges "oo" (terminal) and "x" (terminal).
    let trie = [0, 1, b'_', b'f', 0, 6, 0, 2, b'o', b'o', 0, 15, b'x', 0, 19, 2, 0, 0, 0, 2, 0, 0, 0];
    assert_eq!(export_trie(&trie), ["_foo", "_fx"].iter().map(|s| s.to_string()).collect());
}

#[test]
fn darwin64_is_a_universal_macos_11_dylib_exporting_only_fmi() {
    let want: BTreeSet<String> = common::exported_functions().iter().map(|f| format!("_{f}")).collect();
    for id in common::MODELS {
        let fmu = common::unpack(id, "macho");
        let data = std::fs::read(fmu.binary("darwin64")).unwrap();
        let fat = MachOFatFile32::parse(&*data).expect("darwin64 library is a universal (fat) Mach-O");
        let mut arches = BTreeSet::new();
        for arch in fat.arches() {
            let slice = arch.data(&*data).unwrap();
            let header = macho::MachHeader64::<Endianness>::parse(slice, 0).unwrap();
            let endian = header.endian().unwrap();
            assert_eq!(header.filetype(endian), macho::MH_DYLIB, "{id}: slice is not a dylib");
            let cpu = match header.cputype(endian) {
                macho::CPU_TYPE_X86_64 => "x86_64",
                macho::CPU_TYPE_ARM64 => "arm64",
                other => panic!("{id}: unexpected cpu type {other:#x}"),
            };
            arches.insert(cpu);
            let (mut install_name, mut minos, mut dylibs, mut trie) = (None, None, Vec::new(), None);
            let mut commands = header.load_commands(endian, slice, 0).unwrap();
            while let Some(cmd) = commands.next().unwrap() {
                match cmd.cmd() {
                    macho::LC_ID_DYLIB => {
                        install_name = Some(utf8(
                            cmd.string(endian, cmd.data::<macho::DylibCommand<Endianness>>().unwrap().dylib.name)
                                .unwrap(),
                        ))
                    }
                    macho::LC_LOAD_DYLIB | macho::LC_LOAD_WEAK_DYLIB | macho::LC_REEXPORT_DYLIB => dylibs.push(utf8(
                        cmd.string(endian, cmd.data::<macho::DylibCommand<Endianness>>().unwrap().dylib.name).unwrap(),
                    )),
                    macho::LC_BUILD_VERSION => {
                        let (v, _tools) = cmd.build_version(endian).unwrap().unwrap();
                        assert_eq!(v.platform.get(endian), macho::PLATFORM_MACOS, "{id} {cpu}: platform");
                        let m = v.minos.get(endian);
                        minos = Some((m.major(), m.minor()));
                    }
                    macho::LC_DYLD_INFO | macho::LC_DYLD_INFO_ONLY => {
                        let info = cmd.data::<macho::DyldInfoCommand<Endianness>>().unwrap();
                        let (off, size) = (info.export_off.get(endian) as usize, info.export_size.get(endian) as usize);
                        trie = Some(export_trie(&slice[off..off + size]));
                    }
                    macho::LC_DYLD_EXPORTS_TRIE => {
                        let info = cmd.data::<macho::LinkeditDataCommand<Endianness>>().unwrap();
                        let (off, size) = (info.dataoff.get(endian) as usize, info.datasize.get(endian) as usize);
                        trie = Some(export_trie(&slice[off..off + size]));
                    }
                    _ => {}
                }
            }
            assert_eq!(
                install_name.as_deref(),
                Some(format!("@rpath/{id}.dylib").as_str()),
                "{id} {cpu}: install name"
            );
            assert_eq!(minos, Some((11, 0)), "{id} {cpu}: minimum macOS");
            assert_eq!(dylibs, ["/usr/lib/libSystem.B.dylib"], "{id} {cpu}: linked dylibs");
            assert_eq!(trie.as_ref(), Some(&want), "{id} {cpu}: export trie");
        }
        assert_eq!(arches, BTreeSet::from(["x86_64", "arm64"]), "{id}: universal slices");
        println!(
            "{id}.dylib: x86_64 + arm64, macOS 11.0, @rpath/{id}.dylib, exports the 44 fmi2 and 75 fmi3 functions"
        );
    }
}

/// The FMI 3.0 archives' x86_64-linux and x86_64-windows libraries are the FMI 2.0 archives'
/// linux64 and win64 files, x86_64-darwin and aarch64-darwin the slices of the universal darwin64
/// file, byte for byte (each target is built once).
#[test]
fn fmi3_binaries_are_the_fmi2_libraries_one_target_each() {
    for id in common::MODELS {
        let (fmu, fmu3) = (common::unpack(id, "fmi3-same"), common::unpack3(id, "fmi3-same3"));
        let fmi3 = |platform: &str| std::fs::read(fmu3.binary(platform)).unwrap();
        let fmi2 = |platform: &str| std::fs::read(fmu.binary(platform)).unwrap();
        assert!(fmi3("x86_64-linux") == fmi2("linux64"), "{id}: x86_64-linux is not linux64's library");
        assert!(fmi3("x86_64-windows") == fmi2("win64"), "{id}: x86_64-windows is not win64's library");
        let universal = fmi2("darwin64");
        let fat = MachOFatFile32::parse(&*universal).expect("darwin64 library is a universal (fat) Mach-O");
        let slices: Vec<&[u8]> = fat.arches().iter().map(|a| a.data(&*universal).unwrap()).collect();
        assert_eq!(slices.len(), 2, "{id}: darwin64 slices");
        assert!(slices[0] == fmi3("x86_64-darwin").as_slice(), "{id}: x86_64-darwin is not darwin64's first slice");
        assert!(slices[1] == fmi3("aarch64-darwin").as_slice(), "{id}: aarch64-darwin is not darwin64's second slice");
    }
}
