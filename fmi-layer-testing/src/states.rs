//! A model's continuous-state vector addressed by state name, so a test about some states holds
//! whatever other states the model has.

use fmi_layer::{continuous_states, number_of_states, Model};

/// Position of the continuous state `name` of `M` in its state vectors (fmi2Get/SetContinuousStates,
/// fmi2GetDerivatives, fmi2GetNominalsOfContinuousStates: the order of the derivatives).
pub fn state_index<M: Model>(name: &str) -> usize {
    continuous_states::<M>()
        .position(|(_, s)| M::VARIABLES[s].name == name)
        .unwrap_or_else(|| panic!("{name} is not a continuous state of {}", M::MODEL_IDENTIFIER))
}

/// A state vector of `M` (`number_of_states::<M>()` long) holding `values` at the named states and
/// `rest` at the others.
pub fn state_vector<M: Model>(values: &[(&str, f64)], rest: f64) -> Vec<f64> {
    let mut x = vec![rest; number_of_states::<M>()];
    for (name, v) in values {
        x[state_index::<M>(name)] = *v;
    }
    x
}

/// The entries of the state (or derivative, nominal) vector `x` of `M` at the states `names`.
pub fn pick<M: Model, const N: usize>(x: &[f64], names: [&str; N]) -> [f64; N] {
    assert_eq!(x.len(), number_of_states::<M>(), "a state vector of {}", M::MODEL_IDENTIFIER);
    names.map(|name| x[state_index::<M>(name)])
}

/// `x` with the entries at the states `names` replaced by `values`.
pub fn with_states<M: Model, const N: usize>(x: &[f64], names: [&str; N], values: [f64; N]) -> Vec<f64> {
    let mut x = x.to_vec();
    for (name, v) in names.into_iter().zip(values) {
        x[state_index::<M>(name)] = v;
    }
    x
}
