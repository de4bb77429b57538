//! The FMI 3.0 view of a variable table: every scalar as it is, every run of array elements
//! ([`Element`]) as one array variable with the first element's value reference. Derived, never
//! declared: the table stays the one declaration of both versions.

use std::ops::Range;

use crate::common::model::Model;
use crate::common::variables::{Access, Element, Variable};

/// The FMI 3.0 type a variable is read and written with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Type {
    Float64,
    Int32,
    /// Enumerations: `fmi3GetInt64` / `fmi3SetInt64` (FMI 3.0 §2.2.6.5).
    Enumeration,
    Boolean,
}

impl Type {
    /// The type of a table variable.
    pub const fn of<M>(access: &Access<M>) -> Type {
        match access {
            Access::Real { .. } => Type::Float64,
            Access::Integer { .. } => Type::Int32,
            Access::Enumeration { .. } => Type::Enumeration,
            Access::Boolean { .. } => Type::Boolean,
        }
    }

    /// The element name in `ModelVariables` (and the `fmi3Get…` suffix but for enumerations).
    pub const fn element_name(self) -> &'static str {
        match self {
            Type::Float64 => "Float64",
            Type::Int32 => "Int32",
            Type::Enumeration => "Enumeration",
            Type::Boolean => "Boolean",
        }
    }

    /// The C functions that read and write it, e.g. `"Float64"` for `fmi3GetFloat64`.
    pub const fn access_name(self) -> &'static str {
        match self {
            Type::Enumeration => "Int64",
            t => t.element_name(),
        }
    }
}

/// The dimensions of an FMI 3.0 variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    Scalar,
    Vector(usize),
    Matrix(usize, usize),
}

impl Shape {
    /// The sizes of the `<Dimension>` elements, outermost first (none for a scalar).
    pub fn dimensions(self) -> Vec<usize> {
        match self {
            Shape::Scalar => vec![],
            Shape::Vector(n) => vec![n],
            Shape::Matrix(r, c) => vec![r, c],
        }
    }
}

/// One FMI 3.0 variable: a scalar of the table, or an array of its elements.
pub struct View<M: 'static> {
    pub value_reference: u32,
    pub name: &'static str,
    pub description: &'static str,
    pub ty: Type,
    pub shape: Shape,
    /// Positions in `M::VARIABLES` of its values, in row-major order (one for a scalar).
    pub elements: Range<usize>,
    /// The unit all its elements share, if they share one (FMI 3.0 has one per variable).
    pub unit: Option<&'static str>,
    /// The first element: causality, variability, initial, min/max and the rest of its
    /// attributes are the same for every element ([`variables`] checks).
    pub first: &'static Variable<M>,
}

impl<M> View<M> {
    /// The table variables of its values.
    pub fn element_variables(&self) -> &'static [Variable<M>]
    where
        M: Model,
    {
        &M::VARIABLES[self.elements.clone()]
    }

    /// Number of values.
    pub fn len(&self) -> usize {
        self.elements.len()
    }

    /// Whether it has no values (never: every variable has at least one).
    pub fn is_empty(&self) -> bool {
        self.elements.is_empty()
    }
}

/// The FMI 3.0 variables of `M`, in table order; an error names a run of elements that cannot
/// form an array (not consecutive, value references with gaps, differing attributes), or a value
/// reference two variables share (FMI 2.0 allows that across base types, FMI 3.0 does not).
pub fn variables<M: Model>() -> Result<Vec<View<M>>, String> {
    let table = M::VARIABLES;
    let mut out = Vec::new();
    let mut i = 0;
    while i < table.len() {
        let v = &table[i];
        let Some(e) = v.element_of else {
            out.push(View {
                value_reference: v.value_reference,
                name: v.name,
                description: v.description,
                ty: Type::of(&v.access),
                shape: Shape::Scalar,
                elements: i..i + 1,
                unit: v.unit,
                first: v,
            });
            i += 1;
            continue;
        };
        let end = i + table[i..].iter().take_while(|w| w.element_of.is_some_and(|f| f.array == e.array)).count();
        let run = &table[i..end];
        check_run(e, run)?;
        let n = run.len();
        let shape = match e.rows {
            None => Shape::Vector(n),
            Some(r) if r > 0 && n % r == 0 => Shape::Matrix(r, n / r),
            Some(r) => return Err(format!("array '{}': {n} elements do not fill {r} rows", e.array)),
        };
        let unit = v.unit.filter(|u| run.iter().all(|w| w.unit == Some(u)));
        out.push(View {
            value_reference: v.value_reference,
            name: e.array,
            description: e.description,
            ty: Type::of(&v.access),
            shape,
            elements: i..end,
            unit,
            first: v,
        });
        i = end;
    }
    for (k, a) in out.iter().enumerate() {
        if out[..k].iter().any(|b| b.name == a.name) {
            return Err(format!(
                "FMI 3.0 variable name '{}' is declared twice (array elements not consecutive?)",
                a.name
            ));
        }
    }
    let mut vrs: Vec<(u32, &str)> = out.iter().map(|v| (v.value_reference, v.name)).collect();
    vrs.sort_unstable();
    if let Some(w) = vrs.windows(2).find(|w| w[0].0 == w[1].0) {
        return Err(format!(
            "value reference {} is shared by '{}' and '{}' (FMI 3.0 needs a value reference per variable)",
            w[0].0, w[0].1, w[1].1
        ));
    }
    Ok(out)
}

/// The elements of one array: positions 0, 1, … with consecutive value references, and the same
/// type, causality, variability, initial, bounds and dependencies.
fn check_run<M>(e: Element, run: &[Variable<M>]) -> Result<(), String> {
    let first = &run[0];
    for (k, w) in run.iter().enumerate() {
        let we = w.element_of.expect("a run holds elements only");
        let same = Type::of(&w.access) == Type::of(&first.access)
            && w.causality == first.causality
            && w.variability == first.variability
            && w.initial == first.initial
            && w.min == first.min
            && w.max == first.max
            && w.depends_on == first.depends_on
            && w.derivative_of.is_none()
            && w.set_state.is_none()
            && w.event_indicator == first.event_indicator
            && we.rows == e.rows
            && we.description == e.description;
        if we.index != k || w.value_reference != first.value_reference + k as u32 {
            return Err(format!(
                "array '{}': element '{}' must be element {k} with value reference {}",
                e.array,
                w.name,
                first.value_reference + k as u32
            ));
        }
        if !same {
            return Err(format!(
                "array '{}': element '{}' differs from '{}' in type or attributes",
                e.array, w.name, first.name
            ));
        }
    }
    Ok(())
}
