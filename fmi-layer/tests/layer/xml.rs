//! modelDescription.xml: well-formed, schema-ordered, with the expected attributes.
use crate::common;

use std::collections::HashMap;

use common::{Lag, VR_METHOD};
use fmi_layer::xml::format_real;
use fmi_layer::{guid, model_description, try_model_description, validate_table, Causality, Model, Variable};
use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;

pub type Attrs = HashMap<String, String>;

/// (depth, element name, attributes) of every element, in document order.
pub fn elements(xml: &str) -> Vec<(usize, String, Attrs)> {
    fn attrs(e: &BytesStart) -> Attrs {
        e.attributes()
            .map(|a| {
                let a = a.expect("valid attribute");
                (String::from_utf8(a.key.as_ref().to_vec()).unwrap(), a.unescape_value().unwrap().into_owned())
            })
            .collect()
    }
    let mut r = Reader::from_str(xml);
    r.config_mut().check_end_names = true;
    let mut out = Vec::new();
    let mut depth = 0;
    loop {
        match r.read_event().expect("well-formed XML") {
            Event::Start(e) => {
                out.push((depth, String::from_utf8(e.name().as_ref().to_vec()).unwrap(), attrs(&e)));
                depth += 1;
            }
            Event::Empty(e) => out.push((depth, String::from_utf8(e.name().as_ref().to_vec()).unwrap(), attrs(&e))),
            Event::End(_) => depth -= 1,
            Event::Eof => break,
            _ => {}
        }
    }
    assert_eq!(depth, 0);
    out
}

fn xml() -> (String, Vec<(usize, String, Attrs)>) {
    let x = model_description::<Lag>("2024-01-01T00:00:00Z");
    let e = elements(&x);
    (x, e)
}

#[test]
fn root_and_capabilities() {
    let (x, e) = xml();
    assert!(x.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>"));
    let (d, name, root) = &e[0];
    assert_eq!((*d, name.as_str()), (0, "fmiModelDescription"));
    assert_eq!(root["fmiVersion"], "2.0");
    assert_eq!(root["guid"], fmi_layer::guid::<Lag>());
    assert_eq!(root["modelName"], "Lag");
    assert_eq!(root["description"], "First-order lag <test> & \"quotes\"");
    assert_eq!(root["generationDateAndTime"], "2024-01-01T00:00:00Z");
    assert!(root["generationTool"].starts_with("fmi-layer "), "the model did not set one: the layer's own");
    assert_eq!(root["variableNamingConvention"], "structured");
    assert_eq!(root["numberOfEventIndicators"], "0");
    let cs = &e.iter().find(|x| x.1 == "CoSimulation").unwrap().2;
    for (k, v) in [
        ("modelIdentifier", "Lag"),
        ("canHandleVariableCommunicationStepSize", "true"),
        ("canGetAndSetFMUstate", "true"),
        ("canSerializeFMUstate", "true"),
        ("canNotUseMemoryManagementFunctions", "true"),
        ("canInterpolateInputs", "false"),
        ("providesDirectionalDerivative", "false"),
        ("needsExecutionTool", "false"),
        ("canBeInstantiatedOnlyOncePerProcess", "false"),
        ("canRunAsynchronuously", "false"),
    ] {
        assert_eq!(cs[k], v, "{k}");
    }
    // reproducible
    assert_eq!(x, model_description::<Lag>("2024-01-01T00:00:00Z"));
}

#[test]
fn schema_element_order() {
    let (_, e) = xml();
    let top: Vec<&str> = e.iter().filter(|x| x.0 == 1).map(|x| x.1.as_str()).collect();
    assert_eq!(
        top,
        [
            "CoSimulation",
            "UnitDefinitions",
            "TypeDefinitions",
            "LogCategories",
            "DefaultExperiment",
            "ModelVariables",
            "ModelStructure"
        ]
    );
    let ms: Vec<&str> = e
        .iter()
        .filter(|x| x.0 == 2 && (x.1 == "Outputs" || x.1 == "InitialUnknowns" || x.1 == "Derivatives"))
        .map(|x| x.1.as_str())
        .collect();
    assert_eq!(ms, ["Outputs", "InitialUnknowns"]);
}

#[test]
fn units_types_categories_experiment() {
    let (_, e) = xml();
    let base: Vec<&Attrs> = e.iter().filter(|x| x.1 == "BaseUnit").map(|x| &x.2).collect();
    assert_eq!(base.len(), 3);
    assert_eq!(base[0].get("s").map(String::as_str), Some("1"));
    assert!(!base[0].contains_key("rad") && !base[0].contains_key("factor"));
    assert_eq!(base[1]["s"], "-1");
    assert_eq!(base[2]["rad"], "1");
    assert_eq!(base[2]["factor"].parse::<f64>().unwrap(), std::f64::consts::PI / 180.0);
    // A unit's display unit follows its BaseUnit, and every variable in that unit names it.
    let at = e.iter().position(|x| x.1 == "DisplayUnit").expect("a DisplayUnit");
    assert_eq!(
        (e[at - 1].1.as_str(), e[at].2["name"].as_str(), e[at].2["factor"].as_str()),
        ("BaseUnit", "ms", "1000")
    );
    assert_eq!(e.iter().filter(|x| x.1 == "DisplayUnit").count(), 1);
    let reals: Vec<&Attrs> = e.iter().filter(|x| x.1 == "Real").map(|x| &x.2).collect();
    for r in &reals {
        let in_s = r.get("unit").map(String::as_str) == Some("s");
        assert_eq!(r.get("displayUnit").map(String::as_str), in_s.then_some("ms"), "{r:?}");
    }
    assert!(reals.iter().any(|r| r.contains_key("displayUnit")));
    let st = &e.iter().find(|x| x.1 == "SimpleType").unwrap().2;
    assert_eq!(st["name"], "Lag.Method");
    let items: Vec<(&str, &str)> =
        e.iter().filter(|x| x.1 == "Item").map(|x| (x.2["name"].as_str(), x.2["value"].as_str())).collect();
    assert_eq!(items, [("euler", "1"), ("exact", "2")]);
    let cats: Vec<&str> = e.iter().filter(|x| x.1 == "Category").map(|x| x.2["name"].as_str()).collect();
    assert_eq!(
        cats,
        ["logStatusWarning", "logStatusError", "logStatusFatal", "logAll", "logEvents", "logStatusDiscard"]
    );
    assert!(e.iter().filter(|x| x.1 == "Category").all(|x| !x.2["description"].is_empty()));
    let de = &e.iter().find(|x| x.1 == "DefaultExperiment").unwrap().2;
    assert_eq!((de["startTime"].as_str(), de["stopTime"].as_str()), ("0", "10"));
    assert_eq!((de["stepSize"].as_str(), de["tolerance"].as_str()), ("0.01", "1e-6"));
}

#[test]
fn scalar_variables_and_start_values() {
    let (_, e) = xml();
    let mut vars = Vec::new();
    for (k, x) in e.iter().enumerate() {
        if x.1 == "ScalarVariable" {
            vars.push((&x.2, &e[k + 1].1, &e[k + 1].2));
        }
    }
    assert_eq!(vars.len(), Lag::VARIABLES.len());
    let by_name: HashMap<&str, _> = vars.iter().map(|v| (v.0["name"].as_str(), *v)).collect();
    let (sv, ty, t) = by_name["T"];
    assert_eq!(
        (sv["valueReference"].as_str(), sv["causality"].as_str(), sv["variability"].as_str()),
        ("0", "parameter", "fixed")
    );
    assert!(!sv.contains_key("initial"));
    assert_eq!((ty.as_str(), t["start"].as_str(), t["unit"].as_str(), t["min"].as_str()), ("Real", "1", "s", "0"));
    let (sv, _, t) = by_name["u"];
    assert_eq!(
        (sv["causality"].as_str(), sv["variability"].as_str(), t["start"].as_str()),
        ("input", "continuous", "0")
    );
    let (sv, _, t) = by_name["y"];
    assert_eq!(sv["causality"], "output");
    assert!(!t.contains_key("start"), "calculated output has no start");
    let (_, _, t) = by_name["rate"];
    assert!(!t.contains_key("start"));
    assert_eq!(t["unit"], "1/s");
    let (sv, ty, t) = by_name["method"];
    assert_eq!((ty.as_str(), t["declaredType"].as_str(), t["start"].as_str()), ("Enumeration", "Lag.Method", "2"));
    assert_eq!(sv["valueReference"], VR_METHOD.to_string());
    let (_, ty, t) = by_name["enabled"];
    assert_eq!((ty.as_str(), t["start"].as_str()), ("Boolean", "true"));
    let (sv, ty, t) = by_name["steps"];
    assert_eq!((ty.as_str(), sv["variability"].as_str()), ("Integer", "discrete"));
    assert!(!t.contains_key("start"));
    assert_eq!(by_name["z[1]"].0["description"], "K*u + y");
    let (_, _, t) = by_name["fail_above"];
    assert_eq!(t["start"], "1000000");
}

#[test]
fn model_structure_dependencies() {
    let (x, e) = xml();
    let pos = |name: &str| Lag::VARIABLES.iter().position(|v| v.name == name).unwrap() + 1;
    let outputs_at = e.iter().position(|x| x.1 == "Outputs").unwrap();
    let init_at = e.iter().position(|x| x.1 == "InitialUnknowns").unwrap();
    let outs: Vec<&Attrs> = e[outputs_at + 1..init_at].iter().map(|x| &x.2).collect();
    assert_eq!(outs.len(), 3);
    assert_eq!(outs[0]["index"], pos("y").to_string());
    assert_eq!(outs[0]["dependencies"], "", "no direct feedthrough must be explicit");
    assert_eq!(outs[1]["index"], pos("z[1]").to_string());
    assert_eq!(outs[1]["dependencies"], pos("u").to_string());
    assert_eq!(outs[2]["index"], pos("steps").to_string());
    assert!(x.contains("dependencies=\"\""));
    let inits: Vec<&Attrs> = e[init_at + 1..].iter().map(|x| &x.2).collect();
    let idx: Vec<String> = inits.iter().map(|a| a["index"].clone()).collect();
    let mut expected = [pos("y"), pos("z[1]"), pos("rate"), pos("steps")];
    expected.sort();
    assert_eq!(idx, expected.iter().map(|i| i.to_string()).collect::<Vec<_>>());
    // Initial unknowns depend on the exact parameters and on their direct inputs, never on all
    // inputs implicitly (which would close false algebraic loops in the importer).
    let mut params: Vec<usize> = (0..Lag::VARIABLES.len())
        .filter(|&k| Lag::VARIABLES[k].causality == fmi_layer::Causality::Parameter)
        .map(|k| k + 1)
        .collect();
    let join = |v: &[usize]| v.iter().map(|d| d.to_string()).collect::<Vec<_>>().join(" ");
    let deps_of =
        |name: &str| inits.iter().find(|a| a["index"] == pos(name).to_string()).unwrap()["dependencies"].clone();
    assert_eq!(deps_of("y"), join(&params));
    params.push(pos("u"));
    params.sort();
    assert_eq!(deps_of("z[1]"), join(&params));
}

#[test]
fn real_formatting_round_trips() {
    for x in [0.0, 1.0, -2.5, 0.1, 1e-7, 6.02214076e23, std::f64::consts::PI, f64::MIN_POSITIVE, f64::MAX, 123456.789] {
        let s = format_real(x);
        assert_eq!(s.parse::<f64>().unwrap().to_bits(), x.to_bits(), "{s}");
    }
    assert_eq!(format_real(0.25), "0.25");
    assert_eq!(format_real(f64::INFINITY), "INF");
}

/// A fingerprinted GUID follows the description: one more variable, another start value, another
/// description text each give another GUID under the same prefix; the XML carries it.
#[test]
fn fingerprinted_guids_follow_the_description() {
    const G: fmi_layer::Guid = fmi_layer::Guid::Fingerprinted("0b4e6c2a-0000-4000-8000");
    bad_model!(One, &[Variable::real("a", 1, "", |m: &One| m.a).output()], G);
    bad_model!(
        Two,
        &[Variable::real("a", 1, "", |m: &Two| m.a).output(), Variable::real("b", 2, "", |m: &Two| m.b).output()],
        G
    );
    bad_model!(Described, &[Variable::real("a", 1, "the a", |m: &Described| m.a).output()], G);
    bad_model!(Again, &[Variable::real("a", 1, "", |m: &Again| m.a).output()], G);
    let guids = [guid::<One>(), guid::<Two>(), guid::<Described>()];
    for (k, g) in guids.iter().enumerate() {
        assert!(g.starts_with("{0b4e6c2a-0000-4000-8000-") && g.len() == 38, "{g}");
        assert!(!guids[..k].contains(g), "{g} repeats");
    }
    assert_eq!(guid::<Again>(), guid::<One>(), "the same description must give the same GUID");
    assert!(model_description::<Two>("2024-01-01T00:00:00Z").contains(&format!("guid=\"{}\"", guid::<Two>())));
    assert_eq!(guid::<One>(), guid::<One>());
}

#[test]
fn invalid_tables_are_rejected() {
    bad_model!(
        DupVr,
        &[Variable::real("a", 1, "", |m: &DupVr| m.a).output(), Variable::real("b", 1, "", |m: &DupVr| m.b).output(),]
    );
    bad_model!(
        DupName,
        &[
            Variable::real("a", 1, "", |m: &DupName| m.a).output(),
            Variable::real("a", 2, "", |m: &DupName| m.b).output(),
        ]
    );
    bad_model!(NoUnit, &[Variable::real("a", 1, "", |m: &NoUnit| m.a).output().unit("m")]);
    bad_model!(NoEnum, &[Variable::enumeration("i", 1, "", "E", |m: &NoEnum| m.i).output()]);
    bad_model!(
        DepNotInput,
        &[
            Variable::real("a", 1, "", |m: &DepNotInput| m.a).output().depends_on(&[2]),
            Variable::real("b", 2, "", |m: &DepNotInput| m.b).output(),
        ]
    );
    bad_model!(NoSetter, &[Variable::real("a", 1, "", |m: &NoSetter| m.a).input()]);
    bad_model!(
        ContInt,
        &[Variable::integer("i", 1, "", |m: &ContInt| m.i).output().variability(fmi_layer::Variability::Continuous)]
    );
    bad_model!(
        BadInitial,
        &[Variable::real("a", 1, "", |m: &BadInitial| m.a)
            .set_real(|m, v| m.a = v)
            .parameter()
            .initial(fmi_layer::Initial::Calculated)]
    );
    bad_model!(
        StartOutOfRange,
        &[Variable::real("a", 1, "", |m: &StartOutOfRange| m.a).set_real(|m, v| m.a = v).parameter().min(1.0)]
    );
    // same vr for different base types is fine
    bad_model!(
        Fine,
        &[
            Variable::real("a", 1, "", |m: &Fine| m.a).set_real(|m, v| m.a = v).input().unit("s"),
            Variable::integer("i", 1, "", |m: &Fine| m.i).output(),
            Variable::real("b", 2, "", |m: &Fine| m.b).output().depends_on(&[1]),
        ]
    );
    // State derivatives (Model Exchange).
    bad_model!(
        DerOfNothing,
        &[Variable::real("der(a)", 1, "", |m: &DerOfNothing| m.a).derivative_of(9)],
        model_exchange: true
    );
    bad_model!(
        DerOutput,
        &[
            Variable::real("a", 1, "", |m: &DerOutput| m.a).output(),
            Variable::real("der(a)", 2, "", |m: &DerOutput| m.b).output().derivative_of(1),
        ],
        model_exchange: true
    );
    bad_model!(
        TwoDers,
        &[
            Variable::real("a", 1, "", |m: &TwoDers| m.a).output(),
            Variable::real("der(a)", 2, "", |m: &TwoDers| m.b).derivative_of(1),
            Variable::real("der2(a)", 3, "", |m: &TwoDers| m.b).derivative_of(1),
        ],
        model_exchange: true
    );
    bad_model!(
        StateIsInput,
        &[
            Variable::real("a", 1, "", |m: &StateIsInput| m.a).set_real(|m, v| m.a = v).input(),
            Variable::real("der(a)", 2, "", |m: &StateIsInput| m.b).derivative_of(1),
        ],
        model_exchange: true
    );
    bad_model!(
        StatesWithoutMe,
        &[
            Variable::real("a", 1, "", |m: &StatesWithoutMe| m.a).output(),
            Variable::real("der(a)", 2, "", |m: &StatesWithoutMe| m.b).derivative_of(1),
        ]
    );
    bad_model!(
        DependsOnOutput,
        &[
            Variable::real("a", 1, "", |m: &DependsOnOutput| m.a).output(),
            Variable::real("der(a)", 2, "", |m: &DependsOnOutput| m.b).derivative_of(1).depends_on(&[3]),
            Variable::real("c", 3, "", |m: &DependsOnOutput| m.b).output(),
        ],
        model_exchange: true
    );
    // Event indicators: continuous Reals, as many as the model has (here none).
    bad_model!(
        IntIndicator,
        &[Variable::integer("i", 1, "", |m: &IntIndicator| m.i).output().event_indicator()],
        model_exchange: true
    );
    bad_model!(
        ExtraIndicator,
        &[Variable::real("a", 1, "", |m: &ExtraIndicator| m.a).event_indicator()],
        model_exchange: true
    );
    let cases = [
        (validate_table::<IntIndicator>(), "an event indicator must be a continuous Real local or output"),
        (validate_table::<ExtraIndicator>(), "1 variables are declared event indicators, but the model has 0"),
        (validate_table::<DerOfNothing>(), "derivative_of vr 9: no Real variable has it"),
        (validate_table::<DerOutput>(), "a state derivative must be a continuous Real local"),
        (validate_table::<TwoDers>(), "a second derivative of the state vr 1"),
        (validate_table::<StateIsInput>(), "a continuous state must be a continuous Real output or local"),
        (validate_table::<StatesWithoutMe>(), "continuous states need Model Exchange"),
        (validate_table::<DependsOnOutput>(), "depends_on vr 3 is not an input or a continuous state"),
        (validate_table::<DupVr>(), "duplicate value reference"),
        (validate_table::<DupName>(), "duplicate name"),
        (validate_table::<NoUnit>(), "unknown unit 'm'"),
        (validate_table::<NoEnum>(), "unknown enumeration type 'E'"),
        (validate_table::<DepNotInput>(), "vr 2 is not an input"),
        (validate_table::<NoSetter>(), "need a setter"),
        (validate_table::<ContInt>(), "continuous"),
        (validate_table::<BadInitial>(), "initial attribute not allowed"),
        (validate_table::<StartOutOfRange>(), "outside [min, max]"),
    ];
    for (r, needle) in cases {
        let e = r.expect_err(needle);
        assert!(e.contains(needle), "{e} / {needle}");
    }
    validate_table::<Fine>().unwrap();
    validate_table::<Lag>().unwrap();
    assert!(try_model_description::<DupVr>("x").is_err());
    // an invalid table cannot be instantiated either
    let c = unsafe {
        fmi_layer::abi::instantiate::<DupVr>(
            c"x".as_ptr(),
            fmi_layer::ffi::fmi2Type_fmi2CoSimulation,
            c"{bad}".as_ptr(),
            std::ptr::null(),
            std::ptr::null(),
            0,
            0,
        )
    };
    assert!(c.is_null());
}

#[test]
#[ignore]
fn print_xml() {
    print!("{}", model_description::<Lag>("2024-01-01T00:00:00Z"));
}

#[test]
fn base_units_cover_every_fmi_exponent_factor_and_offset() {
    use fmi_layer::Unit;
    let celsius = Unit::new("degC").kelvin(1).offset(273.15);
    assert_eq!(celsius.base_unit_attributes(), [("K", "1".to_string()), ("offset", "273.15".to_string())]);
    let all = Unit::new("x").kg(1).m(2).s(-3).ampere(-1).kelvin(4).mol(5).cd(6).rad(7).factor(0.5);
    let names: Vec<_> = all.base_unit_attributes().into_iter().map(|(n, _)| n).collect();
    assert_eq!(names, ["kg", "m", "s", "A", "K", "mol", "cd", "rad", "factor"]);
    assert!(Unit::new("1").base_unit_attributes().is_empty());
}

/// A Model Exchange model: `<ModelExchange>` before `<CoSimulation>`, the `derivative`
/// attribute, `ModelStructure/Derivatives` with dependencies on states and inputs, the state
/// derivative among the initial unknowns, the event indicators and directional derivatives.
#[test]
fn model_exchange_description() {
    use common::Decay;
    validate_table::<Decay>().unwrap();
    let x = model_description::<Decay>("2024-01-01T00:00:00Z");
    let e = elements(&x);
    assert_eq!(e[0].2["numberOfEventIndicators"], "1");
    assert_eq!((e[1].1.as_str(), e[2].1.as_str()), ("ModelExchange", "CoSimulation"));
    assert_eq!(e[1].2["modelIdentifier"], "Decay");
    assert_eq!(e[1].2["providesDirectionalDerivative"], "true");
    assert_eq!(e[2].2["providesDirectionalDerivative"], "true");
    assert!(!e[1].2.contains_key("canHandleVariableCommunicationStepSize"));
    let index = |name: &str| Decay::VARIABLES.iter().position(|v| v.name == name).unwrap() + 1;
    let (x_i, der_i, u_i) = (index("x"), index("der(x)"), index("u"));
    let reals: Vec<&Attrs> = e.iter().filter(|(_, n, _)| n == "Real").map(|(_, _, a)| a).collect();
    assert_eq!(reals[der_i - 1]["derivative"], x_i.to_string());
    assert_eq!(reals.iter().filter(|a| a.contains_key("derivative")).count(), 1);
    let section = |name: &str| -> Vec<Attrs> {
        let start = e.iter().position(|(_, n, _)| n == name).unwrap_or_else(|| panic!("no {name}"));
        e[start + 1..].iter().take_while(|(d, n, _)| *d == 3 && n == "Unknown").map(|(_, _, a)| a.clone()).collect()
    };
    let derivatives = section("Derivatives");
    assert_eq!(derivatives.len(), 1);
    assert_eq!(derivatives[0]["index"], der_i.to_string());
    assert_eq!(derivatives[0]["dependencies"], format!("{} {}", x_i.min(u_i), x_i.max(u_i)));
    let outputs = section("Outputs");
    assert_eq!(outputs[0]["index"], x_i.to_string());
    assert_eq!(outputs[0]["dependencies"], x_i.to_string());
    let initial = section("InitialUnknowns");
    let indices: Vec<&str> = initial.iter().map(|a| a["index"].as_str()).collect();
    assert!(indices.contains(&der_i.to_string().as_str()), "{indices:?}");
    // At initialization the state is itself unknown: der(x) depends on u and the parameters it
    // declares only, x on x0; an unknown without a declaration on every exact parameter.
    let deps_of = |i: usize| initial.iter().find(|a| a["index"] == i.to_string()).unwrap()["dependencies"].clone();
    let mut der_expected = [u_i, index("k"), index("x0")];
    der_expected.sort();
    let joined = |v: &[usize]| v.iter().map(|d| d.to_string()).collect::<Vec<_>>().join(" ");
    assert_eq!(deps_of(der_i), joined(&der_expected));
    assert_eq!(deps_of(x_i), index("x0").to_string());
    let parameters: Vec<usize> =
        (1..=Decay::VARIABLES.len()).filter(|&k| Decay::VARIABLES[k - 1].causality == Causality::Parameter).collect();
    assert_eq!(deps_of(index("events")), joined(&parameters));
    // Schema order in ModelStructure: Outputs, Derivatives, InitialUnknowns.
    let order: Vec<&str> = e.iter().filter(|(d, _, _)| *d == 2).map(|(_, n, _)| n.as_str()).collect();
    let pos = |n: &str| order.iter().position(|o| *o == n).unwrap();
    assert!(pos("Outputs") < pos("Derivatives") && pos("Derivatives") < pos("InitialUnknowns"));
    // A co-simulation-only model has no ModelExchange element and no Derivatives.
    let (lag, _) = xml();
    assert!(!lag.contains("<ModelExchange") && !lag.contains("<Derivatives"));
}
