//! modelDescription.xml generation (FMI 2.0 Co-Simulation, and Model Exchange for models with
//! [`Model::MODEL_EXCHANGE`]), written with quick-xml.

use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use quick_xml::Writer;

use std::any::TypeId;

use crate::guid::{derived, fingerprint, Guid};
use crate::logging::LOG_CATEGORIES;
use crate::model::{known_index, validate_table, value_of, Model, Value};
use crate::structure::model_structure;
use crate::variables::{Access, BaseType};

pub use crate::text::{format_real, About};

/// The GUID of `M`: checked by fmi2Instantiate, written to the XML and to serialized FMU states.
///
/// A fingerprinted GUID of a model whose table is invalid hashes the validation error instead
/// (such a model can be neither described nor instantiated, so the value only has to be stable).
pub fn guid<M: Model>() -> &'static str {
    match M::GUID {
        Guid::Fixed(s) => s,
        Guid::Fingerprinted(prefix) => derived(TypeId::of::<M>(), || {
            let description = describe::<M>("", "").unwrap_or_else(|e| e);
            format!("{{{prefix}-{}}}", fingerprint(&description))
        }),
    }
}

fn b(v: bool) -> String {
    if v { "true" } else { "false" }.to_string()
}

struct Xml(Writer<Vec<u8>>);

type Attrs<'a> = &'a [(&'a str, String)];

impl Xml {
    fn tag<'a>(name: &'a str, attrs: Attrs<'_>) -> BytesStart<'a> {
        let mut e = BytesStart::new(name);
        for (k, v) in attrs {
            e.push_attribute((*k, v.as_str()));
        }
        e
    }
    fn start(&mut self, name: &str, attrs: Attrs<'_>) -> Result<(), String> {
        self.0.write_event(Event::Start(Self::tag(name, attrs))).map_err(|e| e.to_string())
    }
    fn empty(&mut self, name: &str, attrs: Attrs<'_>) -> Result<(), String> {
        self.0.write_event(Event::Empty(Self::tag(name, attrs))).map_err(|e| e.to_string())
    }
    fn end(&mut self, name: &str) -> Result<(), String> {
        self.0.write_event(Event::End(BytesEnd::new(name))).map_err(|e| e.to_string())
    }
}

/// The model description of `M`; panics if the variable table is invalid (see
/// [`try_model_description`]).
pub fn model_description<M: Model>(generation_date_and_time: &str) -> String {
    try_model_description::<M>(generation_date_and_time).unwrap_or_else(|e| panic!("{e}"))
}

/// The attributes of `<ModelExchange>` or `<CoSimulation>`: the common ones around the
/// interface's `specific` ones, in the schema's order.
fn interface_attributes<M: Model>(specific: &[(&'static str, String)]) -> Vec<(&'static str, String)> {
    let mut attrs = vec![("modelIdentifier", M::MODEL_IDENTIFIER.to_string()), ("needsExecutionTool", b(false))];
    attrs.extend_from_slice(specific);
    attrs.extend([
        ("canBeInstantiatedOnlyOncePerProcess", b(false)),
        ("canNotUseMemoryManagementFunctions", b(true)),
        ("canGetAndSetFMUstate", b(true)),
        ("canSerializeFMUstate", b(true)),
        ("providesDirectionalDerivative", b(M::PROVIDES_DIRECTIONAL_DERIVATIVE)),
    ]);
    attrs
}

/// The model description of `M`, after [`validate_table`].
pub fn try_model_description<M: Model>(generation_date_and_time: &str) -> Result<String, String> {
    describe::<M>(guid::<M>(), generation_date_and_time)
}

/// The model description of `M` with the given `guid` attribute (also what a fingerprinted GUID
/// hashes, with both strings empty).
pub(crate) fn describe<M: Model>(guid: &str, generation_date_and_time: &str) -> Result<String, String> {
    validate_table::<M>()?;
    let mut x = Xml(Writer::new_with_indent(Vec::new(), b' ', 2));
    x.0.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None))).map_err(|e| e.to_string())?;
    let mut root =
        vec![("fmiVersion", "2.0".to_string()), ("modelName", M::MODEL_NAME.to_string()), ("guid", guid.to_string())];
    if !M::DESCRIPTION.is_empty() {
        root.push(("description", M::DESCRIPTION.to_string()));
    }
    root.extend(M::ABOUT.attributes());
    root.extend([
        ("generationTool", M::GENERATION_TOOL.to_string()),
        ("generationDateAndTime", generation_date_and_time.to_string()),
        ("variableNamingConvention", "structured".to_string()),
        ("numberOfEventIndicators", crate::model::number_of_event_indicators::<M>().to_string()),
    ]);
    x.start("fmiModelDescription", &root)?;

    if crate::model::has_model_exchange::<M>() {
        let specific = [("completedIntegratorStepNotNeeded", b(false))];
        x.empty("ModelExchange", &interface_attributes::<M>(&specific))?;
    }
    let specific = [
        ("canHandleVariableCommunicationStepSize", b(true)),
        ("canInterpolateInputs", b(M::CAN_INTERPOLATE_INPUTS)),
        ("maxOutputDerivativeOrder", "0".to_string()),
        ("canRunAsynchronuously", b(false)),
    ];
    x.empty("CoSimulation", &interface_attributes::<M>(&specific))?;

    if !M::UNITS.is_empty() {
        x.start("UnitDefinitions", &[])?;
        for u in M::UNITS {
            x.start("Unit", &[("name", u.name.to_string())])?;
            x.empty("BaseUnit", &u.base_unit_attributes())?;
            if let Some(d) = u.display {
                x.empty("DisplayUnit", &[("name", d.name.to_string()), ("factor", format_real(d.factor))])?;
            }
            x.end("Unit")?;
        }
        x.end("UnitDefinitions")?;
    }

    if !M::ENUMERATIONS.is_empty() {
        x.start("TypeDefinitions", &[])?;
        for e in M::ENUMERATIONS {
            let mut attrs = vec![("name", e.name.to_string())];
            if !e.description.is_empty() {
                attrs.push(("description", e.description.to_string()));
            }
            x.start("SimpleType", &attrs)?;
            x.start("Enumeration", &[])?;
            for it in e.items {
                let mut attrs = vec![("name", it.name.to_string()), ("value", it.value.to_string())];
                if !it.description.is_empty() {
                    attrs.push(("description", it.description.to_string()));
                }
                x.empty("Item", &attrs)?;
            }
            x.end("Enumeration")?;
            x.end("SimpleType")?;
        }
        x.end("TypeDefinitions")?;
    }

    x.start("LogCategories", &[])?;
    for (name, description) in LOG_CATEGORIES {
        x.empty("Category", &[("name", name.to_string()), ("description", description.to_string())])?;
    }
    x.end("LogCategories")?;

    let de = M::DEFAULT_EXPERIMENT;
    let mut attrs = vec![("startTime", format_real(de.start_time)), ("stopTime", format_real(de.stop_time))];
    if let Some(tol) = de.tolerance {
        attrs.push(("tolerance", format_real(tol)));
    }
    attrs.push(("stepSize", format_real(de.step_size)));
    x.empty("DefaultExperiment", &attrs)?;

    let default = M::default();
    x.start("ModelVariables", &[])?;
    for (i, v) in M::VARIABLES.iter().enumerate() {
        let mut attrs = vec![("name", v.name.to_string()), ("valueReference", v.value_reference.to_string())];
        if !v.description.is_empty() {
            attrs.push(("description", v.description.to_string()));
        }
        attrs.push(("causality", v.causality.as_str().to_string()));
        attrs.push(("variability", v.variability.as_str().to_string()));
        if let Some(init) = v.initial {
            attrs.push(("initial", init.as_str().to_string()));
        }
        x.0.write_event(Event::Comment(quick_xml::events::BytesText::new(&format!(" index {} ", i + 1))))
            .map_err(|e| e.to_string())?;
        x.start("ScalarVariable", &attrs)?;
        let mut t = Vec::new();
        if let Access::Enumeration { type_name, .. } = v.access {
            t.push(("declaredType", type_name.to_string()));
        }
        if let Some(u) = v.unit {
            t.push(("unit", u.to_string()));
            if let Some(d) = M::UNITS.iter().find(|d| d.name == u).and_then(|d| d.display) {
                t.push(("displayUnit", d.name.to_string()));
            }
        }
        if let Some(state) = v.derivative_of {
            let k = known_index::<M>(state)?;
            t.push(("derivative", (k + 1).to_string()));
        }
        let int = v.base_type() == BaseType::Integer;
        let bound = |y: f64| {
            if int {
                (y as i32).to_string()
            } else {
                format_real(y)
            }
        };
        if let Some(lo) = v.min {
            t.push(("min", bound(lo)));
        }
        if let Some(hi) = v.max {
            t.push(("max", bound(hi)));
        }
        if let Some(nominal) = v.nominal {
            t.push(("nominal", format_real(nominal)));
        }
        if v.has_start() {
            t.push((
                "start",
                match value_of(v, &default) {
                    Value::Real(y) => format_real(y),
                    Value::Integer(k) => k.to_string(),
                    Value::Boolean(z) => b(z),
                },
            ));
        }
        x.empty(v.access.element_name(), &t)?;
        x.end("ScalarVariable")?;
    }
    x.end("ModelVariables")?;

    let structure = model_structure::<M>()?;
    let lists = [
        ("Outputs", &structure.outputs),
        ("Derivatives", &structure.derivatives),
        ("InitialUnknowns", &structure.initial_unknowns),
    ];
    if lists.iter().all(|(_, l)| l.is_empty()) {
        x.empty("ModelStructure", &[])?;
    } else {
        x.start("ModelStructure", &[])?;
        for (element, unknowns) in lists.into_iter().filter(|(_, l)| !l.is_empty()) {
            x.start(element, &[])?;
            for u in unknowns {
                // 1-based indices; an empty list says "depends on no known" (without the
                // attribute an importer would have to assume every known).
                let deps: Vec<String> = u.dependencies.iter().map(|d| (d + 1).to_string()).collect();
                x.empty("Unknown", &[("index", (u.index + 1).to_string()), ("dependencies", deps.join(" "))])?;
            }
            x.end(element)?;
        }
        x.end("ModelStructure")?;
    }
    x.end("fmiModelDescription")?;
    let mut out = String::from_utf8(x.0.into_inner()).map_err(|e| e.to_string())?;
    out.push('\n');
    Ok(out)
}
