//! The variable tables are consistent and the committed `modelDescription/*.xml` is what they generate.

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

#[test]
fn plant_description_matches_the_table() {
    check::<PlantFmu>();
}

#[test]
fn controller_description_matches_the_table() {
    check::<ControllerFmu>();
}
