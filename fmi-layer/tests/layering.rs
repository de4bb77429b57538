//! The layer's structure, read from its own `crate::…` paths (comments left out): the core
//! (`common/`) and the C types (`ffi/`) name neither version, the two versions do not name each
//! other, and no chain of references between the source files comes back to where it started.
//! `cargo test -p fmi-layer --test layering` shows the same as a drawing of the imports.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Every source file, by module path (`common::instance`, `fmi3::abi`), with its text.
fn sources() -> BTreeMap<String, String> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(dir).expect("src is readable") {
            let p = e.expect("a directory entry").path();
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|x| x == "rs") {
                out.push(p);
            }
        }
    }
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    walk(&src, &mut files);
    files
        .into_iter()
        .map(|p| {
            let rel = p.strip_prefix(&src).expect("under src").with_extension("");
            let module = rel.to_string_lossy().replace('/', "::").trim_end_matches("::mod").to_string();
            let code: String = std::fs::read_to_string(&p)
                .expect("readable")
                .lines()
                .filter(|l| !l.trim_start().starts_with("//"))
                .collect::<Vec<_>>()
                .join("\n");
            (if module == "lib" { String::new() } else { module }, code)
        })
        .collect()
}

/// The modules `code` names through `crate::a::b…` (the longest prefix that is a module).
fn references(code: &str, modules: &BTreeSet<String>) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    for (k, _) in code.match_indices("crate::") {
        let path: String =
            code[k + 7..].chars().take_while(|c| c.is_alphanumeric() || *c == '_' || *c == ':').collect();
        let parts: Vec<&str> = path.split("::").filter(|s| !s.is_empty()).collect();
        if let Some(m) = (1..=parts.len()).rev().map(|n| parts[..n].join("::")).find(|m| modules.contains(m)) {
            out.insert(m);
        }
    }
    out
}

fn graph() -> BTreeMap<String, BTreeSet<String>> {
    let files = sources();
    let modules: BTreeSet<String> = files.keys().cloned().collect();
    files
        .iter()
        .map(|(m, code)| {
            let refs = references(code, &modules).into_iter().filter(|r| r != m).collect();
            (m.clone(), refs)
        })
        .collect()
}

fn top(module: &str) -> &str {
    module.split("::").next().unwrap_or("")
}

#[test]
fn the_core_and_the_c_types_name_neither_version() {
    for (m, refs) in graph() {
        if matches!(top(&m), "common" | "ffi") {
            let versions: Vec<_> = refs.iter().filter(|r| matches!(top(r), "fmi2" | "fmi3")).collect();
            assert!(versions.is_empty(), "{m} names {versions:?}");
        }
    }
}

#[test]
fn the_two_versions_do_not_name_each_other() {
    for (m, refs) in graph() {
        let other = match top(&m) {
            "fmi2" => "fmi3",
            "fmi3" => "fmi2",
            _ => continue,
        };
        let crossing: Vec<_> = refs.iter().filter(|r| top(r) == other).collect();
        assert!(crossing.is_empty(), "{m} names {crossing:?}");
    }
}

#[test]
fn no_source_file_reaches_itself_through_its_references() {
    let g = graph();
    // Depth-first search with colours; a grey node met again closes a circle.
    fn visit<'a>(
        m: &'a str,
        g: &'a BTreeMap<String, BTreeSet<String>>,
        colour: &mut BTreeMap<&'a str, u8>,
        path: &mut Vec<&'a str>,
    ) {
        colour.insert(m, 1);
        path.push(m);
        for r in g.get(m).into_iter().flatten().filter(|r| !r.is_empty()) {
            match colour.get(r.as_str()) {
                Some(1) => panic!("import circle: {} -> {r}", path.join(" -> ")),
                Some(_) => {}
                None => visit(r, g, colour, path),
            }
        }
        path.pop();
        colour.insert(m, 2);
    }
    let mut colour = BTreeMap::new();
    for m in g.keys().filter(|m| !m.is_empty()) {
        if !colour.contains_key(m.as_str()) {
            visit(m, &g, &mut colour, &mut Vec::new());
        }
    }
    assert!(g.len() > 20, "the walk found {} source files", g.len());
}
