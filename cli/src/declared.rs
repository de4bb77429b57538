//! Command-line flags built from the parameter declarations: one per parameter (a group is one
//! comma-separated flag), named as the parameter with `-` for `_` (`--gamma-f`; `--gamma_f` and
//! lower case are aliases), with its description as help text and its default as the default.
//! Numbers may start with `-` (`--a1 -5.686e-2`).

use clap::{builder::PossibleValuesParser, parser::ValueSource, Arg, ArgMatches, Args, Command, FromArgMatches};
use wingrock::params::{each, Access, Declarations, Declared as Declare, Param};
use wingrock::{ControllerParams, PlantParams};

/// A parameter struct the command line sets, and its help section.
pub trait Heading: Declare<Self> + Default {
    const HEADING: &'static str;
}

impl Heading for PlantParams {
    const HEADING: &'static str = "Plant (docs/model.md §1, §6.1)";
}

impl Heading for ControllerParams {
    const HEADING: &'static str = "Controller (docs/model.md §2, §6.2)";
}

/// The flag of parameter `name`.
pub fn flag(name: &str) -> String {
    name.replace('_', "-")
}

fn entries<P: Heading>() -> impl Iterator<Item = &'static Param<P>> {
    let declarations: Declarations<P> = P::DECLARATIONS;
    each(declarations).filter(|d| d.is_entry())
}

fn arg<P: Heading>(d: &'static Param<P>, defaults: &P) -> Arg {
    let name = d.group.as_ref().map_or(d.name, |g| g.name);
    let long = flag(name);
    let mut arg = Arg::new(d.name).long(long.clone()).help_heading(P::HEADING);
    // The other spelling: `_` for `-` (`--omega_d`, `--M_f`). Case matters (`--phi0` is not `--Phi`).
    if name != long {
        arg = arg.alias(name);
    }
    match (&d.group, d.access) {
        (Some(g), _) => arg
            .help(format!(
                "{}: 2·sets comma-separated values, phi's sets (rad) then p's (rad/s) [default for --sets 2: {}]",
                g.description,
                d.value_text(defaults)
            ))
            .value_parser(clap::value_parser!(f64))
            .value_delimiter(',')
            .allow_hyphen_values(true)
            .value_name("VALUES"),
        (None, Access::Real { .. }) => arg
            .help(d.description)
            .value_parser(clap::value_parser!(f64))
            .default_value(d.value_text(defaults))
            .allow_hyphen_values(true)
            .value_name(d.unit.unwrap_or("VALUE")),
        (None, Access::Boolean { .. }) => arg
            .help(d.description)
            .value_parser(clap::value_parser!(bool))
            .num_args(0..=1)
            .default_value(d.value_text(defaults))
            .default_missing_value("true"),
        (None, Access::Choice { items, .. }) => arg
            .help(d.description)
            .value_parser(PossibleValuesParser::new(items.iter().map(|i| i.name)))
            .default_value(d.value_text(defaults)),
    }
}

/// The values given on the command line for the parameters of `P`.
pub struct Declared<P: 'static> {
    given: Vec<(&'static Param<P>, Given)>,
}

enum Given {
    Real(f64),
    Boolean(bool),
    Text(String),
    List(Vec<f64>),
}

impl<P: Heading> Declared<P> {
    /// Sets the given parameters of `params` (the others keep their values).
    pub fn apply(&self, params: &mut P) {
        for (d, given) in &self.given {
            match (given, d.access, &d.group) {
                (Given::List(v), _, Some(g)) => *(g.values_mut)(params) = v.clone(),
                (Given::Real(v), Access::Real { set, .. }, _) => set(params, *v),
                (Given::Boolean(v), Access::Boolean { set, .. }, _) => set(params, *v),
                (Given::Text(v), _, _) => d.set_text(params, v).expect("clap checked the item"),
                _ => unreachable!("clap parses each kind of parameter into its own kind of value"),
            }
        }
    }

    /// The defaults with the given parameters set.
    pub fn params(&self) -> P {
        let mut params = P::default();
        self.apply(&mut params);
        params
    }
}

impl<P: Heading> Args for Declared<P> {
    fn augment_args(cmd: Command) -> Command {
        let defaults = P::default();
        entries::<P>().fold(cmd, |cmd, d| cmd.arg(arg(d, &defaults)))
    }
    fn augment_args_for_update(cmd: Command) -> Command {
        Self::augment_args(cmd)
    }
}

impl<P: Heading> FromArgMatches for Declared<P> {
    fn from_arg_matches(m: &ArgMatches) -> Result<Self, clap::Error> {
        let given = entries::<P>()
            .filter(|d| m.value_source(d.name) == Some(ValueSource::CommandLine))
            .map(|d| {
                let value = match (&d.group, d.access) {
                    (Some(_), _) => Given::List(m.get_many::<f64>(d.name).into_iter().flatten().copied().collect()),
                    (None, Access::Real { .. }) => Given::Real(*m.get_one::<f64>(d.name).expect("given")),
                    (None, Access::Boolean { .. }) => Given::Boolean(*m.get_one::<bool>(d.name).expect("given")),
                    (None, Access::Choice { .. }) => Given::Text(m.get_one::<String>(d.name).expect("given").clone()),
                };
                (d, value)
            })
            .collect();
        Ok(Self { given })
    }
    fn update_from_arg_matches(&mut self, m: &ArgMatches) -> Result<(), clap::Error> {
        *self = Self::from_arg_matches(m)?;
        Ok(())
    }
}
