//! fmi3GetDirectionalDerivative and fmi3GetAdjointDerivative through the FMI 3.0 C ABI: FMI 3.0
//! lists parameters and `time` among the dependencies of outputs and state derivatives, but the
//! models' partial derivatives are against inputs and continuous states only, so a known that is
//! a parameter or the independent variable is refused with fmi3Error and a message saying so.

use fmi_layer::fmi3::abi as abi3;
use fmi_layer::{Interface, Model};
use fmi_layer_testing::{vr3, Fmu3, ERROR, OK};
use wingrock_fmus::{ControllerFmu, PlantFmu};

/// Which of the two functions.
#[derive(Clone, Copy, Debug)]
enum Derivative {
    Directional,
    Adjoint,
}

/// The function `d` of `unknown` against the scalar known `known` with seed 1: status and
/// sensitivity.
fn derivative<M: Model>(
    f: &Fmu3<M>,
    d: Derivative,
    unknown: u32,
    known: u32,
    n_known_values: usize,
) -> (u32, Vec<f64>) {
    let (u, k) = ([unknown], [known]);
    let call = match d {
        Derivative::Directional => abi3::get_directional_derivative::<M>,
        Derivative::Adjoint => abi3::get_adjoint_derivative::<M>,
    };
    let (seed, mut out) = match d {
        Derivative::Directional => (vec![1.0; n_known_values], vec![f64::NAN; 1]),
        Derivative::Adjoint => (vec![1.0; 1], vec![f64::NAN; n_known_values]),
    };
    let s = unsafe { call(f.c, u.as_ptr(), 1, k.as_ptr(), 1, seed.as_ptr(), seed.len(), out.as_mut_ptr(), out.len()) };
    (s, out)
}

/// An initialized co-simulation instance of `M` at t = 0.3.
fn initialized<M: Model>() -> Fmu3<M> {
    let f = Fmu3::<M>::instantiate(Interface::CoSimulation, false);
    f.ok(f.enter(0.3, None));
    f.ok(f.exit());
    f
}

/// Both functions refuse `known` (`what`: how the message names it) for `unknown`, and answer
/// for the input or state `allowed`.
fn refused<M: Model>(unknown: &str, allowed: &str, known: (&str, usize), what: &str) {
    let f = initialized::<M>();
    for d in [Derivative::Directional, Derivative::Adjoint] {
        let (s, out) = derivative(&f, d, vr3::<M>(unknown), vr3::<M>(allowed), 1);
        f.ok(s);
        assert!(out[0].is_finite(), "{d:?} of {unknown} against {allowed}: {out:?}");
        let (name, n) = known;
        let (s, _) = derivative(&f, d, vr3::<M>(unknown), vr3::<M>(name), n);
        assert_eq!(s, ERROR, "{d:?} of {unknown} against {name}");
        let message = format!(
            "knowns: '{name}' (vr {}) is {what}: this FMU provides derivatives with respect to inputs and continuous \
             states only (not parameters or time)",
            vr3::<M>(name)
        );
        assert!(f.log.contains(&message), "{d:?}: {}", f.log.dump());
    }
    // A refusal is an error of the call, not of the instance: it answers on.
    assert_eq!(derivative(&f, Derivative::Directional, vr3::<M>(unknown), vr3::<M>(allowed), 1).0, OK);
}

#[test]
fn time_is_refused_as_a_known() {
    refused::<PlantFmu>("der(p)", "phi", ("time", 1), "the independent variable");
    refused::<ControllerFmu>("u", "phi", ("time", 1), "the independent variable");
}

#[test]
fn parameters_are_refused_as_knowns() {
    refused::<PlantFmu>("der(p)", "u", ("Ad", 1), "a parameter");
    refused::<ControllerFmu>("u", "p", ("k1", 1), "a parameter");
    // An array parameter, and a Boolean one: the same reason, not a size or type complaint.
    refused::<ControllerFmu>("u", "p", ("sigma0", 4), "a parameter");
    refused::<ControllerFmu>("u", "p", ("external_reference", 1), "a parameter");
}
