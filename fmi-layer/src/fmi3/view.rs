//! The FMI 3.0 view of a variable table: every scalar as it is, every run of array elements
//! ([`Element`]) as one array variable with the first element's value reference. Derived, never
//! declared: the table stays the one declaration of both versions.

use crate::common::model::Model;
use crate::common::variables::{Access, Causality, Dim, Element, Variable};

/// The FMI 3.0 type a variable is read and written with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Type {
    Float64,
    Int32,
    /// Enumerations: `fmi3GetInt64` / `fmi3SetInt64` (FMI 3.0 §2.2.6.5).
    Enumeration,
    Boolean,
    /// Structural parameters (Integer variables of the table): `fmi3GetUInt64` / `fmi3SetUInt64`.
    UInt64,
}

impl Type {
    /// The type of a table variable.
    pub const fn of<M>(v: &Variable<M>) -> Type {
        match v.access {
            Access::Real { .. } => Type::Float64,
            Access::Integer { .. } if matches!(v.causality, Causality::StructuralParameter) => Type::UInt64,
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
            Type::UInt64 => "UInt64",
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
    /// A matrix with at least one dimension sized by a structural parameter ([`Element::dims`]).
    Sized([Extent; 2]),
}

/// A dimension of a [`Shape::Sized`] array.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Extent {
    Fixed(usize),
    /// The structural parameter with this value reference, at this position in the table.
    Parameter {
        value_reference: u32,
        index: usize,
    },
}

/// A `<Dimension>` element: a fixed size or the value reference of a structural parameter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dimension {
    Start(usize),
    ValueReference(u32),
}

impl Shape {
    /// The `<Dimension>` elements, outermost first (none for a scalar).
    pub fn dimensions(self) -> Vec<Dimension> {
        match self {
            Shape::Scalar => vec![],
            Shape::Vector(n) => vec![Dimension::Start(n)],
            Shape::Matrix(r, c) => vec![Dimension::Start(r), Dimension::Start(c)],
            Shape::Sized(dims) => dims
                .iter()
                .map(|d| match *d {
                    Extent::Fixed(n) => Dimension::Start(n),
                    Extent::Parameter { value_reference, .. } => Dimension::ValueReference(value_reference),
                })
                .collect(),
        }
    }
}

/// The current size `extent` has in `model` (a structural parameter's value; 0 if it is no
/// Integer variable, which [`variables`] rules out).
fn extent_of<M: Model>(extent: Extent, model: &M) -> usize {
    match extent {
        Extent::Fixed(n) => n,
        Extent::Parameter { index, .. } => crate::common::model::structural_value(index, model),
    }
}

/// One FMI 3.0 variable: a scalar of the table, or an array of its elements.
pub struct View<M: 'static> {
    pub value_reference: u32,
    pub name: &'static str,
    pub description: &'static str,
    pub ty: Type,
    pub shape: Shape,
    /// Positions in `M::VARIABLES` of its values, in row-major order (one for a scalar); for a
    /// [`Shape::Sized`] array those of its largest size, of which the current sizes take the
    /// first ([`View::len_in`]).
    pub elements: Vec<usize>,
    /// The unit all its elements share, if they share one (FMI 3.0 has one per variable).
    pub unit: Option<&'static str>,
    /// The first element: causality, variability, initial, min/max and the rest of its
    /// attributes are the same for every element ([`variables`] checks).
    pub first: &'static Variable<M>,
}

impl<M: Model> View<M> {
    /// The table variables of its values (of the largest size, for a sized array).
    pub fn element_variables(&self) -> impl Iterator<Item = &'static Variable<M>> + '_ {
        self.elements.iter().map(|&i| &M::VARIABLES[i])
    }

    /// Number of values (of the largest size, for a sized array).
    pub fn len(&self) -> usize {
        self.elements.len()
    }

    /// Whether it has no values (never: every variable has at least one).
    pub fn is_empty(&self) -> bool {
        self.elements.is_empty()
    }

    /// Number of values it has in `model` now: for a sized array the product of its sizes.
    pub fn len_in(&self, model: &M) -> usize {
        match self.shape {
            Shape::Sized([a, b]) => (extent_of(a, model) * extent_of(b, model)).min(self.elements.len()),
            _ => self.elements.len(),
        }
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
                ty: Type::of(v),
                shape: Shape::Scalar,
                elements: vec![i],
                unit: v.unit,
                first: v,
            });
            i += 1;
            continue;
        };
        let same = |w: &Variable<M>| w.element_of.is_some_and(|f| f.array == e.array);
        if v.fmi3_only {
            // An element only a sized array has: taken with the array's FMI 2.0 elements.
            if !table[..i].iter().any(|w| same(w) && !w.fmi3_only) {
                return Err(format!("array '{}': element '{}' comes before the FMI 2.0 elements", e.array, v.name));
            }
            i += 1;
            continue;
        }
        let end = i + table[i..].iter().take_while(|w| same(w) && !w.fmi3_only).count();
        let mut elements: Vec<usize> = (i..end).collect();
        elements.extend((end..table.len()).filter(|&k| same(&table[k]) && table[k].fmi3_only));
        let run: Vec<&Variable<M>> = elements.iter().map(|&k| &table[k]).collect();
        check_run(e, &run)?;
        let n = run.len();
        let shape = match e.dims {
            Some(dims) => sized::<M>(e, dims, end - i, n)?,
            None if n > end - i => {
                return Err(format!("array '{}': elements beyond FMI 2.0's need dimensions (Element::dims)", e.array))
            }
            None => match e.rows {
                None => Shape::Vector(n),
                Some(r) if r > 0 && n.is_multiple_of(r) => Shape::Matrix(r, n / r),
                Some(r) => return Err(format!("array '{}': {n} elements do not fill {r} rows", e.array)),
            },
        };
        let unit = v.unit.filter(|u| run.iter().all(|w| w.unit == Some(u)));
        out.push(View {
            value_reference: v.value_reference,
            name: e.array,
            description: e.description,
            ty: Type::of(v),
            shape,
            elements,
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

/// The shape of an array sized by structural parameters, checked: each `Dim::Parameter` names a
/// structural parameter, the array's `fmi2` elements are as many as their start values give, and
/// all `n` as many as their maxima give.
fn sized<M: Model>(e: Element, dims: [Dim; 2], fmi2: usize, n: usize) -> Result<Shape, String> {
    let table = M::VARIABLES;
    let default = M::default();
    let mut extents = [Extent::Fixed(0); 2];
    let (mut start, mut most) = (1, 1);
    for (x, d) in extents.iter_mut().zip(dims) {
        *x = match d {
            Dim::Fixed(k) => Extent::Fixed(k),
            Dim::Parameter(vr) => {
                let index = table
                    .iter()
                    .position(|w| w.value_reference == vr && w.causality == Causality::StructuralParameter)
                    .ok_or_else(|| format!("array '{}': vr {vr} is no structural parameter", e.array))?;
                Extent::Parameter { value_reference: vr, index }
            }
        };
        start *= extent_of(*x, &default);
        most *= match *x {
            Extent::Fixed(k) => k,
            Extent::Parameter { index, .. } => table[index].max.map_or(0, |m| m as usize),
        };
    }
    if start != fmi2 || most != n {
        return Err(format!(
            "array '{}': {fmi2} FMI 2.0 elements and {n} in all, but its sizes give {start} at their start values \
             and {most} at their maxima",
            e.array
        ));
    }
    Ok(Shape::Sized(extents))
}

/// The elements of one array: positions 0, 1, … with consecutive value references, and the same
/// type, causality, variability, initial, bounds and dependencies.
fn check_run<M>(e: Element, run: &[&Variable<M>]) -> Result<(), String> {
    let first = run[0];
    for (k, w) in run.iter().enumerate() {
        let we = w.element_of.expect("a run holds elements only");
        let same = Type::of(w) == Type::of(first)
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
            && we.dims == e.dims
            && we.description == e.description;
        // An FMI 3.0-only element's value reference is the layer's alone (FMI 3.0 reaches the
        // array by the first element's): any, as long as it is unique in the table.
        if we.index != k || (!w.fmi3_only && w.value_reference != first.value_reference + k as u32) {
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
