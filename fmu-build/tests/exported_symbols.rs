//! `nm -D` on the shipped libraries (`binaries/linux64/<id>.so` inside each `.fmu`): every FMI 2.0
//! common and co-simulation function is a defined, exported text symbol.

mod common;

use std::{collections::BTreeMap, process::Command};

/// Defined dynamic symbols of a shared library: name → nm type letter.
fn dynamic_symbols(library: &std::path::Path) -> BTreeMap<String, char> {
    let out = common::run_ok(Command::new("nm").args(["-D", "--defined-only"]).arg(library));
    out.lines()
        .filter_map(|line| {
            let mut cols = line.split_whitespace().rev();
            let name = cols.next()?;
            let kind = cols.next()?.chars().next()?;
            Some((name.split('@').next().unwrap().to_string(), kind))
        })
        .collect()
}

#[test]
fn every_fmi2_cs_function_is_exported() {
    for id in common::MODELS {
        let fmu = common::unpack(id, "nm");
        let symbols = dynamic_symbols(&fmu.library);
        let missing: Vec<_> = common::FMI2_CS_FUNCTIONS.iter().filter(|f| symbols.get(**f) != Some(&'T')).collect();
        assert!(missing.is_empty(), "{id}.so does not export as text symbols: {missing:?}");
        let extra: Vec<_> = symbols
            .keys()
            .filter(|s| s.starts_with("fmi2") && !common::FMI2_CS_FUNCTIONS.contains(&s.as_str()))
            .collect();
        println!(
            "{id}.so: all {} FMI 2.0 CS functions exported; other fmi2* symbols: {extra:?}",
            common::FMI2_CS_FUNCTIONS.len()
        );
    }
}
