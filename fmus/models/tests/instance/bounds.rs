//! Each parameter's `min`/`max` in the model description admits exactly the values its rule
//! admits (FMI bounds are inclusive; "> 0" is min = the smallest positive double), and a rule
//! that depends on another parameter (`unless`) has no static bound.

use fmi_layer::{Model, Variable};
use wingrock::params::{each, Declarations, SMALLEST_POSITIVE};
use wingrock_fmus::{ActuatorFmu, ControllerFmu, PlantFmu};

/// Values around every bound a rule can have, and a few ordinary ones.
fn probes(v: &Variable<impl Sized>) -> Vec<f64> {
    let mut out = vec![0.0, -0.0, SMALLEST_POSITIVE, -SMALLEST_POSITIVE, 1.0, -1.0, 1e300, -1e300];
    for b in [v.min, v.max].into_iter().flatten() {
        out.extend([b, b.next_down(), b.next_up()]);
    }
    out
}

fn check<M: Model>(declarations: Declarations<M>) -> usize {
    let mut n = 0;
    for d in each(declarations) {
        let v = M::VARIABLES.iter().find(|v| v.name == d.name).unwrap_or_else(|| panic!("no variable {}", d.name));
        if let Some(u) = &d.unless {
            assert_eq!((v.min, v.max), (None, None), "{}: its rule depends on {}", d.name, u.name);
            continue;
        }
        for x in probes(v) {
            let bounds = v.min.is_none_or(|lo| x >= lo) && v.max.is_none_or(|hi| x <= hi);
            assert_eq!(bounds, d.rule.check(d.name, x).is_ok(), "{}: min/max and the rule differ at {x:e}", d.name);
        }
        n += 1;
    }
    n
}

#[test]
fn parameter_bounds_are_the_rules() {
    assert_eq!(check::<PlantFmu>(<wingrock::PlantParams as wingrock::params::Declared<PlantFmu>>::DECLARATIONS), 12);
    assert!(
        check::<ControllerFmu>(<wingrock::ControllerParams as wingrock::params::Declared<ControllerFmu>>::DECLARATIONS)
            > 30
    );
    assert_eq!(
        check::<ActuatorFmu>(<wingrock::ActuatorParams as wingrock::params::Declared<ActuatorFmu>>::DECLARATIONS),
        4
    );
}

#[test]
fn sample_period_admits_every_positive_period() {
    let v = ControllerFmu::VARIABLES.iter().find(|v| v.name == "sample_period").unwrap();
    assert_eq!((v.min, v.max), (Some(SMALLEST_POSITIVE), None));
    assert!(SMALLEST_POSITIVE > 0.0 && SMALLEST_POSITIVE.next_down() == 0.0);
}
