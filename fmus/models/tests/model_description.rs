//! The variable tables are consistent, the committed `modelDescription/*.xml` is what they
//! generate, and each GUID changes with its model description (an importer pairs an XML with a
//! binary by GUID, so an interface change under an old GUID would pass unnoticed).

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
        "{path} is out of date with the variable table: regenerate with `cargo run --release -p fmu-build`"
    );
}

/// 48-bit FNV-1a fingerprint of the model description without its GUID.
fn fingerprint<M: Model>() -> String {
    let xml = model_description::<M>(GENERATION_DATE).replace(M::GUID, "");
    let hash = xml.bytes().fold(0xcbf2_9ce4_8422_2325_u64, |h, b| (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3));
    format!("{:012x}", hash & 0xffff_ffff_ffff)
}

fn check_guid<M: Model>() {
    let want = fingerprint::<M>();
    assert!(
        M::GUID.trim_end_matches('}').ends_with(&want),
        "{}: the model description changed; end its GUID with {want} (now {})",
        M::MODEL_IDENTIFIER,
        M::GUID
    );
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
