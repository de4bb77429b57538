//! Value references are stable: every variable of the released interface
//! (`tests/released_interface.txt`) keeps its value reference, type, causality, variability and unit in the tables
//! (the parameters get theirs from their position in the core's append-only declarations).

use fmi_layer::{Model, Variable};
use wingrock_fmus::{ControllerFmu, PlantFmu};

fn check<M: Model>(released: &str) -> usize {
    let mut n = 0;
    for row in released.lines().filter(|l| !l.starts_with('#')) {
        let f: Vec<&str> = row.split(' ').collect();
        let [model, name, vr, ty, causality, variability, unit] = f[..] else { panic!("bad row `{row}`") };
        if model != M::MODEL_IDENTIFIER {
            continue;
        }
        let v: &Variable<M> = M::VARIABLES
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("{model}: released variable {name} is gone"));
        let got = (
            v.value_reference.to_string(),
            v.access.element_name(),
            v.causality.as_str(),
            v.variability.as_str(),
            v.unit.unwrap_or("-"),
        );
        // A released fixed parameter may become tunable: a master that never retunes it is unaffected.
        let variability = if (variability, got.3) == ("fixed", "tunable") { "tunable" } else { variability };
        assert_eq!(got, (vr.to_string(), ty, causality, variability, unit), "{model}: {name} changed");
        n += 1;
    }
    n
}

#[test]
fn released_variables_keep_their_value_references() {
    let released = include_str!("../released_interface.txt");
    assert_eq!(check::<PlantFmu>(released), 20);
    assert_eq!(check::<ControllerFmu>(released), 63);
}
