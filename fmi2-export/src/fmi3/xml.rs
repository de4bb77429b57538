//! The FMI 3.0 modelDescription.xml of a model, from the same table as the FMI 2.0 one
//! ([`crate::xml`]): its variables as the FMI 3.0 [`view`](super::view) sees them (arrays with
//! `<Dimension>`s), `<EnumerationType>`s, and the FMI 2.0 model structure in FMI 3.0 form (value
//! references instead of indices).

use crate::description::{self as d, b, Xml};
use crate::model::{has_model_exchange, number_of_event_indicators, validate_table, Model};
use crate::structure::{model_structure, Unknown};

use super::view::{variables, View};

/// The `instantiationToken` of `M`: its FMI 2.0 GUID ([`crate::guid()`]), made from the same
/// table and checked by `fmi3Instantiate*` the same way.
pub fn instantiation_token<M: Model>() -> &'static str {
    crate::xml::guid::<M>()
}

/// The FMI 3.0 model description of `M`; panics if the table is invalid (see
/// [`try_model_description`]).
pub fn model_description<M: Model>(generation_date_and_time: &str) -> String {
    try_model_description::<M>(generation_date_and_time).unwrap_or_else(|e| panic!("{e}"))
}

/// The attributes of `<ModelExchange>` or `<CoSimulation>`: the common ones, then the
/// interface's `specific` ones, in the schema's order.
fn interface_attributes<M: Model>(specific: &[(&'static str, String)]) -> Vec<(&'static str, String)> {
    let mut attrs = vec![
        ("modelIdentifier", M::MODEL_IDENTIFIER.to_string()),
        ("needsExecutionTool", b(false)),
        ("canBeInstantiatedOnlyOncePerProcess", b(false)),
        ("canGetAndSetFMUState", b(true)),
        ("canSerializeFMUState", b(true)),
        ("providesDirectionalDerivatives", b(M::PROVIDES_DIRECTIONAL_DERIVATIVE)),
        ("providesAdjointDerivatives", b(M::PROVIDES_DIRECTIONAL_DERIVATIVE)),
        ("providesPerElementDependencies", b(false)),
    ];
    attrs.extend_from_slice(specific);
    attrs
}

/// The FMI 3.0 model description of `M`, after [`validate_table`] and the checks of the FMI 3.0
/// view ([`variables`]): value references unique across types, and (Model Exchange) every event
/// indicator declared as a variable ([`crate::Variable::event_indicator`]).
pub fn try_model_description<M: Model>(generation_date_and_time: &str) -> Result<String, String> {
    validate_table::<M>()?;
    let views = variables::<M>()?;
    check::<M>()?;
    let mut x = Xml::new()?;
    let root =
        d::root_attributes::<M>("3.0", ("instantiationToken", instantiation_token::<M>()), generation_date_and_time);
    x.start("fmiModelDescription", &root)?;

    if has_model_exchange::<M>() {
        let specific = [("needsCompletedIntegratorStep", b(true)), ("providesEvaluateDiscreteStates", b(false))];
        x.empty("ModelExchange", &interface_attributes::<M>(&specific))?;
    }
    // No recommendedIntermediateInputSmoothness: without intermediate update the FMU is given
    // no intermediate inputs (FMI 3.0 has no counterpart of fmi2SetRealInputDerivatives).
    let specific = [
        ("canHandleVariableCommunicationStepSize", b(true)),
        ("maxOutputDerivativeOrder", "0".to_string()),
        ("providesIntermediateUpdate", b(false)),
        ("mightReturnEarlyFromDoStep", b(false)),
        ("canReturnEarlyAfterIntermediateUpdate", b(false)),
        ("hasEventMode", b(false)),
        ("providesEvaluateDiscreteStates", b(false)),
    ];
    x.empty("CoSimulation", &interface_attributes::<M>(&specific))?;

    d::units::<M>(&mut x)?;
    d::enumeration_types::<M>(&mut x, &["EnumerationType"])?;
    d::log_categories(&mut x, "fmi3")?;
    d::default_experiment::<M>(&mut x)?;

    let default = M::default();
    x.start("ModelVariables", &[])?;
    for view in &views {
        let v = view.first;
        let derivative = match v.derivative_of {
            Some(state) => Some(state_reference(&views, state)?.to_string()),
            None => None,
        };
        let start = d::start(view.element_variables(), &default);
        let mut attrs = d::variable_attributes(view.name, view.value_reference, view.description, v);
        attrs.extend(d::value_attributes(v, view.unit, derivative, start));
        let element = view.ty.element_name();
        let dimensions = view.shape.dimensions();
        if dimensions.is_empty() {
            x.empty(element, &attrs)?;
        } else {
            x.start(element, &attrs)?;
            for n in dimensions {
                x.empty("Dimension", &[("start", n.to_string())])?;
            }
            x.end(element)?;
        }
    }
    x.end("ModelVariables")?;

    let structure = model_structure::<M>()?;
    let indicators: Vec<usize> = (0..M::VARIABLES.len()).filter(|&i| M::VARIABLES[i].event_indicator).collect();
    let lists = [
        ("Output", unknowns(&views, &structure.outputs)),
        ("ContinuousStateDerivative", unknowns(&views, &structure.derivatives)),
        ("InitialUnknown", unknowns(&views, &structure.initial_unknowns)),
    ];
    if lists.iter().all(|(_, l)| l.is_empty()) && indicators.is_empty() {
        x.empty("ModelStructure", &[])?;
    } else {
        x.start("ModelStructure", &[])?;
        for (element, list) in &lists {
            for (vr, deps) in list {
                // An empty list says "depends on no known" (without the attribute an importer
                // would have to assume every known). No dependenciesKind: the table does not
                // know the kinds, and without the attribute each is "dependent".
                let deps: Vec<String> = deps.iter().map(u32::to_string).collect();
                x.empty(element, &[("valueReference", vr.to_string()), ("dependencies", deps.join(" "))])?;
            }
        }
        let mut listed = Vec::new();
        for i in indicators {
            let vr = views[position(&views, i)].value_reference;
            if !listed.contains(&vr) {
                listed.push(vr);
                x.empty("EventIndicator", &[("valueReference", vr.to_string())])?;
            }
        }
        x.end("ModelStructure")?;
    }
    x.end("fmiModelDescription")?;
    x.finish()
}

/// What FMI 3.0 asks beyond the table's and the view's checks (one value reference per variable:
/// `view::variables`): the event indicators of a Model Exchange FMU declared as variables (FMI
/// 3.0 lists them by value reference).
fn check<M: Model>() -> Result<(), String> {
    let declared = M::VARIABLES.iter().filter(|v| v.event_indicator).count();
    if declared != number_of_event_indicators::<M>() {
        return Err(format!(
            "FMI 3.0 lists event indicators by variable: {} of the model's {} are declared \
             (Variable::event_indicator)",
            declared,
            number_of_event_indicators::<M>()
        ));
    }
    Ok(())
}

/// The position in `views` of the view holding the table variable at `index`.
fn position<M>(views: &[View<M>], index: usize) -> usize {
    views.iter().position(|v| v.elements.contains(&index)).expect("every table variable is in a view")
}

/// The FMI 3.0 value reference of the continuous state with (FMI 2.0, Real) value reference `vr`.
fn state_reference<M: Model>(views: &[View<M>], vr: u32) -> Result<u32, String> {
    let index = crate::model::known_index::<M>(vr)?;
    Ok(views[position(views, index)].value_reference)
}

/// An FMI 2.0 list of unknowns as FMI 3.0 value references: one entry per variable (the elements
/// of an array joined), its dependencies the variables of the elements' knowns, each once, in
/// table order.
fn unknowns<M>(views: &[View<M>], list: &[Unknown]) -> Vec<(u32, Vec<u32>)> {
    let mut out: Vec<(usize, Vec<usize>)> = Vec::new();
    for u in list {
        let at = position(views, u.index);
        let deps = u.dependencies.iter().map(|&d| position(views, d));
        match out.iter_mut().find(|(k, _)| *k == at) {
            Some((_, known)) => known.extend(deps),
            None => out.push((at, deps.collect())),
        }
    }
    out.into_iter()
        .map(|(at, mut known)| {
            known.sort_unstable();
            known.dedup();
            (views[at].value_reference, known.into_iter().map(|k| views[k].value_reference).collect())
        })
        .collect()
}
