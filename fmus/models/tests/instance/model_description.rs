//! The variable tables are consistent, the committed `modelDescription/*.xml` is what they
//! generate, and each GUID is derived from its model description (an importer pairs an XML with a
//! binary by GUID, so an interface change under an old GUID would pass unnoticed).

use fmi2_export::guid;
use fmi2_export::guid::{fingerprint, Guid};
use fmi2_export::{model_description, validate_table, Model};
use wingrock_fmus::{ControllerFmu, PlantFmu, GENERATION_DATE};

fn check<M: Model>() {
    validate_table::<M>().unwrap_or_else(|e| panic!("{}: {e}", M::MODEL_IDENTIFIER));
    let generated = model_description::<M>(GENERATION_DATE);
    let path = format!("{}/../../modelDescription/{}.xml", env!("CARGO_MANIFEST_DIR"), M::MODEL_IDENTIFIER);
    if std::env::var_os("WINGROCK_BLESS").is_some() {
        std::fs::write(&path, &generated).unwrap();
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == generated,
        "{path} is out of date with the variable table: regenerate with `{}`",
        crate::common::REGENERATE
    );
}

/// The GUID is the model's prefix plus the fingerprint of its description without GUID and
/// date, so a change of the description (a parameter added, a unit, a start value) changes it.
fn check_guid<M: Model>() {
    let guid = guid::<M>();
    let Guid::Fingerprinted(prefix) = M::GUID else { panic!("{}: GUID is not derived", M::MODEL_IDENTIFIER) };
    let xml = model_description::<M>(GENERATION_DATE).replace(guid, "").replace(GENERATION_DATE, "");
    assert_eq!(guid, format!("{{{prefix}-{}}}", fingerprint(&xml)));
    let groups: Vec<usize> = guid.trim_matches(['{', '}']).split('-').map(str::len).collect();
    assert_eq!(groups, [8, 4, 4, 4, 12], "{guid} is not in UUID form");
}

#[test]
fn plant_description_matches_the_table() {
    check::<PlantFmu>();
    check_guid::<PlantFmu>();
}

#[test]
fn controller_description_matches_the_table() {
    check::<ControllerFmu>();
    check_guid::<ControllerFmu>();
}

#[test]
fn the_two_models_have_different_guids() {
    assert_ne!(guid::<PlantFmu>(), guid::<ControllerFmu>());
}

/// `author`, `version`, `copyright`, `license` come right after `description` (the schema's
/// order), name the crate's version and Cargo.toml's licence, whose texts are at the root.
#[test]
fn both_descriptions_carry_version_and_licence() {
    let root = format!("{}/../..", env!("CARGO_MANIFEST_DIR"));
    for xml in [model_description::<PlantFmu>(GENERATION_DATE), model_description::<ControllerFmu>(GENERATION_DATE)] {
        let head = &xml[xml.find("<fmiModelDescription").unwrap()..];
        let head = &head[..head.find('>').unwrap()];
        let names: Vec<&str> = head.split_whitespace().filter_map(|a| a.split_once("=\"").map(|(k, _)| k)).collect();
        let at = |name: &str| names.iter().position(|n| *n == name).unwrap_or_else(|| panic!("no {name}: {head}"));
        assert!(at("description") < at("author") && at("author") < at("version"), "{head}");
        assert!(
            at("version") < at("copyright") && at("copyright") < at("license") && at("license") < at("generationTool")
        );
        assert!(head.contains(&format!(" version=\"{}\"", env!("CARGO_PKG_VERSION"))), "{head}");
        assert!(head.contains(" license=\"MIT OR Apache-2.0\""), "{head}");
        assert!(head.contains(" author=\"the wingrock-fmu developers\""), "{head}");
    }
    assert_eq!(env!("CARGO_PKG_LICENSE"), "MIT OR Apache-2.0", "Cargo.toml's licence changed: update the files");
    for (file, first_line) in [("LICENSE-MIT", "MIT License"), ("LICENSE-APACHE", "Apache License")] {
        let text = std::fs::read_to_string(format!("{root}/{file}")).unwrap_or_else(|e| panic!("{file}: {e}"));
        assert_eq!(text.lines().find(|l| !l.trim().is_empty()).map(str::trim), Some(first_line), "{file}");
    }
}
