//! Parameter declarations and their validation errors.
//!
//! Every parameter of [`PlantParams`](crate::PlantParams) and
//! [`ControllerParams`](crate::ControllerParams) is declared once, as a [`Param`] in the list of
//! its struct (`PlantParams::declarations`, `ControllerParams::declarations`): name, unit,
//! description, rule and accessors; its default is what the accessor reads from the struct's
//! `Default`. `validate()` iterates the list (cross-parameter rules are extra checks after it);
//! the FMU variable tables, the CLI flags, the sweep's names and the parameter tables of docs/parameters.md
//! are all built from it. The accessors are generic over a [`Host`] (the struct itself, or an FMU
//! model holding it), so the FMU tables use them as they are.
//!
//! **Stable value references.** A declaration's position in its list is its identity: the FMU
//! gives it value reference `base + position` (plant 20, controller 100). The lists are
//! append-only: a new parameter goes at the end; none is removed, moved or inserted.

use std::fmt;

/// A rejected parameter: which one, and why.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamError {
    /// The parameter's name as the FMUs and the CLI spell it (e.g. `gamma_f`).
    pub name: String,
    pub message: String,
}

impl ParamError {
    pub fn new(name: impl Into<String>, message: impl Into<String>) -> Self {
        Self { name: name.into(), message: message.into() }
    }
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "invalid parameter `{}`: {}", self.name, self.message)
    }
}

impl std::error::Error for ParamError {}

/// `value` must be finite.
pub fn finite(name: &str, value: f64) -> Result<(), ParamError> {
    Rule::Finite.check(name, value)
}

/// `value` must be finite and > 0.
pub fn positive(name: &str, value: f64) -> Result<(), ParamError> {
    Rule::Positive.check(name, value)
}

/// `value` must be finite and ≥ 0.
pub fn non_negative(name: &str, value: f64) -> Result<(), ParamError> {
    Rule::NonNegative.check(name, value)
}

/// The smallest positive double (the subnormal 4.9e-324): `v > 0` is `v ≥ SMALLEST_POSITIVE`.
pub const SMALLEST_POSITIVE: f64 = f64::from_bits(1);

/// What holds a parameter struct `P`: `P` itself, or e.g. an FMU model with a `P` field.
pub trait Host<P>: 'static {
    fn params(&self) -> &P;
    fn params_mut(&mut self) -> &mut P;
}

impl<P: 'static> Host<P> for P {
    fn params(&self) -> &P {
        self
    }
    fn params_mut(&mut self) -> &mut P {
        self
    }
}

/// The rule a Real parameter's value must satisfy (every rule implies finite).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Rule {
    /// No rule (Booleans and enumerations).
    Any,
    Finite,
    Positive,
    NonNegative,
    /// `min ≤ v ≤ max`.
    Range {
        min: f64,
        max: f64,
    },
    /// `|v| ≤ max`, for `reason`.
    Magnitude {
        max: f64,
        reason: &'static str,
    },
}

impl Rule {
    /// `Err` naming `name` if `value` breaks the rule.
    pub fn check(self, name: &str, value: f64) -> Result<(), ParamError> {
        let fail = |m: String| Err(ParamError::new(name, m));
        if self == Rule::Any {
            return Ok(());
        }
        if !value.is_finite() {
            return fail(format!("must be finite (got {value})"));
        }
        match self {
            Rule::Positive if value <= 0.0 => fail(format!("must be > 0 (got {value})")),
            Rule::NonNegative if value < 0.0 => fail(format!("must be >= 0 (got {value})")),
            Rule::Range { min, max } if !(min..=max).contains(&value) => {
                fail(format!("must lie in [{min}, {max}] (got {value})"))
            }
            Rule::Magnitude { max, reason } if value.abs() > max => {
                fail(format!("|{value}| exceeds {max:e}: {reason}"))
            }
            _ => Ok(()),
        }
    }

    /// The bounds an importer can see (FMI `min`, `max`, inclusive), equivalent to the rule on
    /// finite doubles: `> 0` is `≥` [`SMALLEST_POSITIVE`], as no double lies between. Finiteness
    /// itself is not a bound.
    pub const fn bounds(self) -> (Option<f64>, Option<f64>) {
        match self {
            Rule::Positive => (Some(SMALLEST_POSITIVE), None),
            Rule::NonNegative => (Some(0.0), None),
            Rule::Range { min, max } => (Some(min), Some(max)),
            Rule::Magnitude { max, .. } => (Some(-max), Some(max)),
            Rule::Any | Rule::Finite => (None, None),
        }
    }

    /// The rule for people (the parameter tables of docs/parameters.md, docs/model.md §6 and the archives).
    pub fn text(self) -> String {
        match self {
            Rule::Any => String::new(),
            Rule::Finite => "finite".into(),
            Rule::Positive => "> 0".into(),
            Rule::NonNegative => "≥ 0".into(),
            Rule::Range { min, max } => format!("in [{min}, {max}]"),
            Rule::Magnitude { max, .. } => format!("|x| ≤ {max:e}"),
        }
    }
}

/// An item of a [`Access::Choice`] parameter (an FMI enumeration item).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Item {
    pub name: &'static str,
    pub value: i32,
    pub description: &'static str,
}

/// How a parameter is read and written in its host `H`.
pub enum Access<H: 'static> {
    Real {
        get: fn(&H) -> f64,
        set: fn(&mut H, f64),
    },
    Boolean {
        get: fn(&H) -> bool,
        set: fn(&mut H, bool),
    },
    /// One of `items` (by value); `type_name` names the enumeration. `set` ignores other values.
    Choice {
        type_name: &'static str,
        items: &'static [Item],
        get: fn(&H) -> i32,
        set: fn(&mut H, i32),
    },
}

/// Membership of a structured group `name[i,j]` (e.g. `c0`): a vector of `rows · m` values, row
/// i (the fuzzy input) first. The declarations list the elements of the default m = 2, one
/// [`Param`] each; validation, the CLI and the README treat the whole vector as one.
pub struct Group<H: 'static> {
    pub name: &'static str,
    pub description: &'static str,
    /// Element index in the vector (0-based).
    pub index: usize,
    pub rows: usize,
    pub values: fn(&H) -> &Vec<f64>,
    pub values_mut: fn(&mut H) -> &mut Vec<f64>,
}

/// A condition under which a parameter's rule is not checked: the Boolean parameter `name` is set.
pub struct Unless<H: 'static> {
    pub name: &'static str,
    pub is_set: fn(&H) -> bool,
}

/// One declared parameter (see the module documentation).
pub struct Param<H: 'static> {
    /// As the FMU, the CLI (`--` + name with `-` for `_`) and the sweep spell it.
    pub name: &'static str,
    pub unit: Option<&'static str>,
    pub description: &'static str,
    pub rule: Rule,
    /// May change during a run (FMI variability `tunable`): a user retunes it between steps or
    /// at an event, and it acts from then on. Fixed otherwise (what sets up the structure or the
    /// initial state).
    pub tunable: bool,
    pub unless: Option<Unless<H>>,
    pub group: Option<Group<H>>,
    pub access: Access<H>,
}

// Manual impls: derives would needlessly require `H: Clone`.
impl<H> Clone for Access<H> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<H> Copy for Access<H> {}
impl<H> Clone for Group<H> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<H> Copy for Group<H> {}
impl<H> Clone for Unless<H> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<H> Copy for Unless<H> {}
impl<H> Clone for Param<H> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<H> Copy for Param<H> {}

impl<H> Param<H> {
    /// A Real parameter with no rule yet (refine with the const builders).
    pub const fn real(name: &'static str, description: &'static str, get: fn(&H) -> f64, set: fn(&mut H, f64)) -> Self {
        Self::new(name, description, Rule::Finite, Access::Real { get, set })
    }

    pub const fn boolean(
        name: &'static str,
        description: &'static str,
        get: fn(&H) -> bool,
        set: fn(&mut H, bool),
    ) -> Self {
        Self::new(name, description, Rule::Any, Access::Boolean { get, set })
    }

    pub const fn choice(
        name: &'static str,
        description: &'static str,
        type_name: &'static str,
        items: &'static [Item],
        get: fn(&H) -> i32,
        set: fn(&mut H, i32),
    ) -> Self {
        Self::new(name, description, Rule::Any, Access::Choice { type_name, items, get, set })
    }

    const fn new(name: &'static str, description: &'static str, rule: Rule, access: Access<H>) -> Self {
        Param { name, unit: None, description, rule, tunable: false, unless: None, group: None, access }
    }

    pub const fn unit(mut self, unit: &'static str) -> Self {
        self.unit = Some(unit);
        self
    }

    /// [`Self::unit`] if `unit` is some (dimensionless otherwise).
    pub const fn maybe_unit(mut self, unit: Option<&'static str>) -> Self {
        self.unit = unit;
        self
    }

    pub const fn rule(mut self, rule: Rule) -> Self {
        self.rule = rule;
        self
    }

    /// Tunable: may change during a run (see [`Param::tunable`]).
    pub const fn tunable(mut self) -> Self {
        self.tunable = true;
        self
    }

    /// The rule is not checked while the Boolean parameter `name` is set.
    pub const fn unless(mut self, name: &'static str, is_set: fn(&H) -> bool) -> Self {
        self.unless = Some(Unless { name, is_set });
        self
    }

    pub const fn group(mut self, group: Group<H>) -> Self {
        self.group = Some(group);
        self
    }

    /// The name a whole group goes by (`c0[i,j]`), or the name.
    pub fn display_name(&self) -> String {
        match &self.group {
            Some(g) => format!("{}[i,j]", g.name),
            None => self.name.into(),
        }
    }

    /// Whether this entry stands for itself or its whole group (the group's first element).
    pub fn is_entry(&self) -> bool {
        self.group.as_ref().is_none_or(|g| g.index == 0)
    }

    /// Checks the rule (a group's first element checks the whole vector, naming `name[i,j]`).
    pub fn check(&self, host: &H) -> Result<(), ParamError> {
        if self.unless.as_ref().is_some_and(|u| (u.is_set)(host)) {
            return Ok(());
        }
        match (&self.group, self.access) {
            (Some(g), _) if g.index == 0 => {
                let values = (g.values)(host);
                let m = (values.len() / g.rows).max(1);
                for (k, v) in values.iter().enumerate() {
                    self.rule.check(&format!("{}[{},{}]", g.name, k / m + 1, k % m + 1), *v)?;
                }
                Ok(())
            }
            (Some(_), _) => Ok(()),
            (None, Access::Real { get, .. }) => self.rule.check(self.name, get(host)),
            (None, _) => Ok(()),
        }
    }

    /// The value in `host` as text: numbers in shortest round-trip form, Booleans `true`/`false`,
    /// choices by item name, groups comma-separated.
    pub fn value_text(&self, host: &H) -> String {
        if let Some(g) = &self.group {
            return (g.values)(host).iter().map(f64::to_string).collect::<Vec<_>>().join(",");
        }
        match self.access {
            Access::Real { get, .. } => get(host).to_string(),
            Access::Boolean { get, .. } => get(host).to_string(),
            Access::Choice { items, get, .. } => {
                let v = get(host);
                items.iter().find(|i| i.value == v).map_or(v.to_string(), |i| i.name.to_string())
            }
        }
    }

    /// Sets the value from text in [`Self::value_text`]'s form (not yet validated).
    pub fn set_text(&self, host: &mut H, text: &str) -> Result<(), ParamError> {
        let text = text.trim();
        let err = |what: &str| ParamError::new(self.name, format!("`{text}` is not {what}"));
        let number = |t: &str| t.trim().parse::<f64>().map_err(|_| err("a number"));
        if let Some(g) = &self.group {
            *(g.values_mut)(host) = text.split(',').map(number).collect::<Result<_, _>>()?;
            return Ok(());
        }
        match self.access {
            Access::Real { set, .. } => set(host, number(text)?),
            Access::Boolean { set, .. } => set(host, text.parse().map_err(|_| err("true or false"))?),
            Access::Choice { items, set, .. } => {
                let names: Vec<_> = items.iter().map(|i| i.name).collect();
                let item = items
                    .iter()
                    .find(|i| i.name == text)
                    .ok_or_else(|| err(&format!("one of {}", names.join(", "))))?;
                set(host, item.value)
            }
        }
        Ok(())
    }
}

/// Checks that `next` differs from `current` in tunable declarations only: `Err` names the first
/// fixed parameter that changed (a fixed parameter cannot change during a run).
pub fn only_tunables_changed<H>(declarations: Declarations<H>, current: &H, next: &H) -> Result<(), ParamError> {
    match each(declarations).find(|d| !d.tunable && d.is_entry() && d.value_text(current) != d.value_text(next)) {
        Some(d) => Err(ParamError::new(
            d.display_name(),
            format!(
                "is fixed: it cannot change during a run (from {} to {})",
                d.value_text(current),
                d.value_text(next)
            ),
        )),
        None => Ok(()),
    }
}

/// Copies the values of the tunable declarations from `from` to `to` (allocation-free).
pub fn copy_tunables<H>(declarations: Declarations<H>, from: &H, to: &mut H) {
    for d in each(declarations).filter(|d| d.tunable) {
        match d.access {
            Access::Real { get, set } => set(to, get(from)),
            Access::Boolean { get, set } => set(to, get(from)),
            Access::Choice { get, set, .. } => set(to, get(from)),
        }
    }
}

/// Checks every declaration's rule, in order.
pub fn check_all<H>(declarations: Declarations<H>, host: &H) -> Result<(), ParamError> {
    each(declarations).try_for_each(|d| d.check(host))
}

/// The declaration named `name` (a group by its name), if any.
pub fn find<H>(declarations: Declarations<H>, name: &str) -> Option<&'static Param<H>> {
    each(declarations).filter(|d| d.is_entry()).find(|d| d.group.as_ref().map_or(d.name, |g| g.name) == name)
}

/// One row of a parameter table: a declaration (or a whole group) in words.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// `name`, or `name[i,j]` for a group.
    pub name: String,
    pub unit: String,
    pub default: String,
    pub rule: String,
    /// `tunable` or `fixed` (see [`Param::tunable`]).
    pub variability: &'static str,
    pub description: &'static str,
}

/// The rows of `declarations` (one per entry; defaults from `defaults`).
pub fn rows<H>(declarations: Declarations<H>, defaults: &H) -> Vec<Row> {
    each(declarations)
        .filter(|d| d.is_entry())
        .map(|d| {
            let (unit, description) = match &d.group {
                Some(g) => (d.unit.map_or(String::new(), |_| "rad, rad/s (i = 1: φ, 2: p)".into()), g.description),
                None => (d.unit.unwrap_or("").to_string(), d.description),
            };
            let mut rule = d.rule.text();
            if let Some(u) = &d.unless {
                rule = format!("{rule} unless `{}`", u.name);
            }
            if let Access::Choice { items, .. } = d.access {
                rule = items.iter().map(|i| format!("`{}` = {}", i.name, i.value)).collect::<Vec<_>>().join(", ");
            }
            let variability = if d.tunable { "tunable" } else { "fixed" };
            Row { name: d.display_name(), unit, default: d.value_text(defaults), rule, variability, description }
        })
        .collect()
}

/// The Markdown table of `declarations` (docs/parameters.md, docs/model.md §6).
pub fn markdown_table<H>(declarations: Declarations<H>, defaults: &H) -> String {
    let mut out =
        String::from("| name | unit | default | rule | variability | description |\n|---|---|---|---|---|---|\n");
    let cell = |s: &str| s.replace('|', "\\|");
    for r in rows(declarations, defaults) {
        out.push_str(&format!(
            "| `{}` | {} | {} | {} | {} | {} |\n",
            r.name,
            r.unit,
            r.default,
            cell(&r.rule),
            r.variability,
            cell(r.description)
        ));
    }
    out
}

/// The declarations of the five aerodynamic parameters and C, D of an [`Aero`](crate::Aero)
/// reached as `host.params().<path>`, their names prefixed with `$prefix` and their descriptions
/// with `$who`.
#[macro_export]
#[doc(hidden)]
macro_rules! aero_params {
    ($P:ty, $prefix:literal, $who:literal $(, $path:ident)*) => {
        [
            $crate::params::Param::real(
                concat!($prefix, "alpha"),
                concat!($who, "Angle of attack: 15, 21.5, 25 are table rows, linear in between; must lie in [15, 25] unless ", $prefix, "custom_coefficients (then ignored)"),
                |h| $crate::params::Host::<$P>::params(h)$(.$path)*.alpha,
                |h, v| $crate::params::Host::<$P>::params_mut(h)$(.$path)*.alpha = v,
            )
            .unit("deg")
            .rule($crate::params::Rule::Range { min: $crate::plant::TABLE[0].0, max: $crate::plant::TABLE[2].0 })
            .unless(concat!($prefix, "custom_coefficients"), |h| {
                $crate::params::Host::<$P>::params(h)$(.$path)*.custom_coefficients
            }),
            $crate::params::Param::boolean(
                concat!($prefix, "custom_coefficients"),
                concat!($who, "Use ", $prefix, "a1..", $prefix, "a5 instead of the alpha table"),
                |h| $crate::params::Host::<$P>::params(h)$(.$path)*.custom_coefficients,
                |h, v| $crate::params::Host::<$P>::params_mut(h)$(.$path)*.custom_coefficients = v,
            ),
            $crate::aero_params!(@a $P, $prefix, $who, 0, "a1", "(omega^2 = -C*a1, the term in phi)", None $(, $path)*),
            $crate::aero_params!(@a $P, $prefix, $who, 1, "a2", "(mu1 = C*a2 - D, the term in p)", Some("s") $(, $path)*),
            $crate::aero_params!(@a $P, $prefix, $who, 2, "a3", "(b1 = C*a3, the term in p^3)", Some("s3/rad2") $(, $path)*),
            $crate::aero_params!(@a $P, $prefix, $who, 3, "a4", "(mu2 = C*a4, the term in phi^2*p)", Some("s/rad2") $(, $path)*),
            $crate::aero_params!(@a $P, $prefix, $who, 4, "a5", "(b2 = C*a5, the term in phi*p^2)", Some("s2/rad2") $(, $path)*),
            $crate::params::Param::real(
                concat!($prefix, "C"),
                concat!($who, "Scale C of the aerodynamic coefficients, C = rho*U^2*S*b/(2*Ixx)"),
                |h| $crate::params::Host::<$P>::params(h)$(.$path)*.c,
                |h, v| $crate::params::Host::<$P>::params_mut(h)$(.$path)*.c = v,
            )
            .unit("1/s2"),
            $crate::params::Param::real(
                concat!($prefix, "D"),
                concat!($who, "Damping D in mu1 = C*a2 - D"),
                |h| $crate::params::Host::<$P>::params(h)$(.$path)*.d,
                |h, v| $crate::params::Host::<$P>::params_mut(h)$(.$path)*.d = v,
            )
            .unit("1/s"),
        ]
    };
    (@a $P:ty, $prefix:literal, $who:literal, $i:literal, $a:literal, $what:literal, $unit:expr $(, $path:ident)*) => {
        $crate::params::Param::real(
            concat!($prefix, $a),
            concat!($who, "Aerodynamic coefficient ", $a, " ", $what, ", if ", $prefix, "custom_coefficients"),
            |h| $crate::params::Host::<$P>::params(h)$(.$path)*.a[$i],
            |h, v| $crate::params::Host::<$P>::params_mut(h)$(.$path)*.a[$i] = v,
        )
        .maybe_unit($unit)
    };
}

/// A struct's declarations, in sections (so a macro can declare several at once); flattened,
/// their order is the append-only order of the module documentation.
pub type Declarations<H> = &'static [&'static [Param<H>]];

/// The parameter declarations of a struct, for any host `H` of it.
pub trait Declared<H: Host<Self>>: Sized + 'static {
    const DECLARATIONS: Declarations<H>;
}

/// The declarations in order.
pub fn each<H>(declarations: Declarations<H>) -> impl Iterator<Item = &'static Param<H>> {
    declarations.iter().flat_map(|s| s.iter())
}

/// The number of declarations (group elements counted one by one).
pub const fn count<H>(declarations: Declarations<H>) -> usize {
    let (mut n, mut i) = (0, 0);
    while i < declarations.len() {
        n += declarations[i].len();
        i += 1;
    }
    n
}

/// The `k`-th declaration, in const code.
pub const fn nth<H>(declarations: Declarations<H>, mut k: usize) -> &'static Param<H> {
    let mut i = 0;
    while k >= declarations[i].len() {
        k -= declarations[i].len();
        i += 1;
    }
    &declarations[i][k]
}

/// The sets per input of the group declarations ([`grid_group`]: the FMUs' m = 2).
pub const GROUP_SETS: usize = 2;

/// The elements `name[i,j]` of a group of 2 x 2 values (set j of input i; input 1 is phi in rad,
/// input 2 is p in rad/s) at `host.params().<field>`.
#[macro_export]
#[doc(hidden)]
macro_rules! grid_group {
    ($P:ty, $name:literal, $desc:literal, $rule:expr, $field:ident) => {
        [
            $crate::grid_group!(@one $P, $name, $desc, $rule, $field, "[1,1]", 0, " of set 1 of phi", "rad"),
            $crate::grid_group!(@one $P, $name, $desc, $rule, $field, "[1,2]", 1, " of set 2 of phi", "rad"),
            $crate::grid_group!(@one $P, $name, $desc, $rule, $field, "[2,1]", 2, " of set 1 of p", "rad/s"),
            $crate::grid_group!(@one $P, $name, $desc, $rule, $field, "[2,2]", 3, " of set 2 of p", "rad/s"),
        ]
    };
    (@one $P:ty, $name:literal, $desc:literal, $rule:expr, $field:ident, $idx:literal, $k:literal, $set:literal, $unit:literal) => {
        $crate::params::Param::real(
            concat!($name, $idx),
            concat!($desc, $set),
            |h| $crate::params::Host::<$P>::params(h).$field[$k],
            |h, v| $crate::params::Host::<$P>::params_mut(h).$field[$k] = v,
        )
        .unit($unit)
        .rule($rule)
        .group($crate::params::Group {
            name: $name,
            description: $desc,
            index: $k,
            rows: $crate::fuzzy::INPUTS,
            values: |h| &$crate::params::Host::<$P>::params(h).$field,
            values_mut: |h| &mut $crate::params::Host::<$P>::params_mut(h).$field,
        })
    };
}
