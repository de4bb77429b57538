//! The parameter tables of docs/parameters.md and docs/model.md §6, §9.6 are the ones the
//! declarations generate ([`crate::REGENERATE`] rewrites them).

use wingrock::params::markdown_table;
use wingrock::{ActuatorParams, ControllerParams, PlantParams};

/// `text` with the block between the `what` markers replaced by `table`.
fn with_table(text: &str, what: &str, table: &str) -> String {
    let (begin, end) = (format!("<!-- BEGIN generated: {what} -->\n"), format!("<!-- END generated: {what} -->"));
    let i = text.find(&begin).unwrap_or_else(|| panic!("no `{begin}`")) + begin.len();
    let j = i + text[i..].find(&end).unwrap_or_else(|| panic!("no `{end}`"));
    format!("{}{table}{}", &text[..i], &text[j..])
}

/// Checks (or, with `WINGROCK_BLESS`, rewrites) the three generated tables of `file`.
fn check_parameter_tables(file: &str) {
    let path = format!("{}/{file}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap();
    let plant = markdown_table(PlantParams::declarations(), &PlantParams::default());
    let ctrl = markdown_table(ControllerParams::declarations(), &ControllerParams::default());
    let actuator = markdown_table(ActuatorParams::declarations(), &ActuatorParams::default());
    let want = with_table(&with_table(&text, "plant parameters", &plant), "controller parameters", &ctrl);
    let want = with_table(&want, "actuator parameters", &actuator);
    if std::env::var_os("WINGROCK_BLESS").is_some() {
        std::fs::write(&path, &want).unwrap();
        return;
    }
    assert!(
        text == want,
        "{file}'s parameter tables drifted from the declarations: regenerate with `{}`",
        crate::REGENERATE
    );
}

#[test]
fn parameters_page_tables_match_the_declarations() {
    check_parameter_tables("docs/parameters.md");
}

#[test]
fn model_doc_parameter_tables_match_the_declarations() {
    check_parameter_tables("docs/model.md");
}

/// C is a factor in 1/s² (docs/model.md §1.1): its description's formula has U∞ squared, not the
/// literature's ρU∞Sb/(2Ixx), and so has the unit the declaration gives.
#[test]
fn scale_c_is_described_with_u_squared() {
    let rows = wingrock::params::rows(PlantParams::declarations(), &PlantParams::default());
    let c = rows.iter().find(|r| r.name == "C").expect("the plant declares C");
    assert!(c.description.contains("C = rho*U^2*S*b/(2*Ixx)"), "C: {}", c.description);
    assert_eq!(c.unit, "1/s2");
}
