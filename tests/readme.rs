//! The README's parameter tables are the ones the declarations generate
//! (`WINGROCK_BLESS=1` rewrites them).

use wingrock::params::markdown_table;
use wingrock::{ControllerParams, PlantParams};

/// `text` with the block between the `what` markers replaced by `table`.
fn with_table(text: &str, what: &str, table: &str) -> String {
    let (begin, end) = (format!("<!-- BEGIN generated: {what} -->\n"), format!("<!-- END generated: {what} -->"));
    let i = text.find(&begin).unwrap_or_else(|| panic!("README has no `{begin}`")) + begin.len();
    let j = i + text[i..].find(&end).unwrap_or_else(|| panic!("README has no `{end}`"));
    format!("{}{table}{}", &text[..i], &text[j..])
}

#[test]
fn readme_parameter_tables_match_the_declarations() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/README.md");
    let readme = std::fs::read_to_string(path).unwrap();
    let plant = markdown_table(PlantParams::declarations(), &PlantParams::default());
    let ctrl = markdown_table(ControllerParams::declarations(), &ControllerParams::default());
    let want = with_table(&with_table(&readme, "plant parameters", &plant), "controller parameters", &ctrl);
    if std::env::var_os("WINGROCK_BLESS").is_some() {
        std::fs::write(path, &want).unwrap();
        return;
    }
    assert!(
        readme == want,
        "README.md's parameter tables drifted from the declarations: WINGROCK_BLESS=1 cargo test --test readme"
    );
}
