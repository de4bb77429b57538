//! The check every model's directional derivatives must pass (run by each model's tests): for
//! every Real output and state derivative that `ModelStructure` lists, fmi2GetDirectionalDerivative
//! against each known (Real input, and in Model Exchange continuous state) equals a central
//! finite difference where the table declares the dependency, and is 0 (with a finite difference
//! of 0) where it does not.

use crate::common::instance::{status_of, Instance};
use crate::common::machine::Interface;
use crate::common::model::{continuous_states, number_of_states, Model};
use crate::common::structure::model_structure;
use crate::common::variables::{BaseType, Causality};
use crate::ffi::Status;

/// Relative agreement required between the exact derivative and the finite difference.
pub const TOLERANCE: f64 = 1e-6;

/// A known of the directional derivative: a Real input by value reference, or the k-th state.
#[derive(Clone, Copy, Debug)]
enum Known {
    Input(u32),
    State(usize),
}

/// Checks the directional derivatives of `fmu` at its current point (choose one away from the
/// model's kinks: saturations, limits); the point is left as it was. `Ok(n)`: the `n`
/// (unknown, known) pairs checked; `Err` names the first pair that disagrees.
pub fn check<M: Model>(fmu: &mut Instance<M>) -> Result<usize, String> {
    if !M::PROVIDES_DIRECTIONAL_DERIVATIVE {
        return Err(format!("{} says providesDirectionalDerivative=\"false\"", M::MODEL_IDENTIFIER));
    }
    let structure = model_structure::<M>()?;
    let unknowns: Vec<_> = structure
        .outputs
        .iter()
        .chain(&structure.derivatives)
        .map(|u| &M::VARIABLES[u.index])
        .filter(|v| v.base_type() == BaseType::Real)
        .collect();
    let mut knowns: Vec<(Known, usize)> = M::VARIABLES
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Input && v.base_type() == BaseType::Real)
        .map(|(i, v)| (Known::Input(v.value_reference), i))
        .collect();
    if fmu.interface() == Interface::ModelExchange {
        knowns.extend(continuous_states::<M>().enumerate().map(|(k, (_, s))| (Known::State(k), s)));
    }
    let unknown_vrs: Vec<u32> = unknowns.iter().map(|v| v.value_reference).collect();
    let read = |fmu: &mut Instance<M>| -> Result<Vec<f64>, String> {
        let mut y = vec![0.0; unknown_vrs.len()];
        match fmu.get_real(&unknown_vrs, &mut y) {
            Ok(()) => Ok(y),
            Err(r) => Err(format!("fmi2GetReal of the unknowns: {}", r.message)),
        }
    };
    let y0 = read(fmu)?;
    let mut pairs = 0;
    for &(known, index) in &knowns {
        let known_vr = M::VARIABLES[index].value_reference;
        let x0 = value(fmu, known)?;
        let delta = 1e-6 * x0.abs().max(1.0);
        set(fmu, known, x0 + delta)?;
        let up = read(fmu)?;
        set(fmu, known, x0 - delta)?;
        let down = read(fmu)?;
        set(fmu, known, x0)?;
        for (k, v) in unknowns.iter().enumerate() {
            let what = format!("d {} / d {}", v.name, M::VARIABLES[index].name);
            let fd = (up[k] - down[k]) / (2.0 * delta);
            let mut exact = [f64::NAN];
            if let Err(r) = fmu.get_directional_derivative(&[v.value_reference], &[known_vr], &[1.0], &mut exact) {
                return Err(format!("{what}: fmi2GetDirectionalDerivative refused: {}", r.message));
            }
            let exact = exact[0];
            let scale = 1.0 + fd.abs() + y0[k].abs();
            if !v.depends_on.contains(&known_vr) {
                if exact != 0.0 || fd.abs() > TOLERANCE * scale {
                    return Err(format!(
                        "{what}: not a declared dependency, but the directional derivative is {exact} and the \
                         finite difference {fd}"
                    ));
                }
            } else if (exact - fd).is_nan() || (exact - fd).abs() > TOLERANCE * scale {
                return Err(format!("{what}: the directional derivative is {exact}, the finite difference {fd}"));
            }
            pairs += 1;
        }
    }
    Ok(pairs)
}

fn value<M: Model>(fmu: &mut Instance<M>, known: Known) -> Result<f64, String> {
    match known {
        Known::Input(vr) => {
            let mut x = [0.0];
            fmu.get_real(&[vr], &mut x).map_err(|r| r.message)?;
            Ok(x[0])
        }
        Known::State(k) => {
            let mut x = vec![0.0; number_of_states::<M>()];
            fmu.get_continuous_states(&mut x).map_err(|r| r.message)?;
            Ok(x[k])
        }
    }
}

fn set<M: Model>(fmu: &mut Instance<M>, known: Known, value: f64) -> Result<(), String> {
    let r = match known {
        Known::Input(vr) => fmu.set_real(&[vr], &[value]),
        Known::State(k) => {
            let mut x = vec![0.0; number_of_states::<M>()];
            fmu.get_continuous_states(&mut x).map_err(|r| r.message)?;
            x[k] = value;
            fmu.set_continuous_states(&x)
        }
    };
    match status_of(&r) {
        Status::Ok => Ok(()),
        _ => Err(format!("setting a known to {value}: {}", r.unwrap_err().message)),
    }
}
