//! What fmu-build ships of a model beside its library, declared next to the model: the cargo
//! package of its cdylib, the parts of its documentation page that are its own, its icon and its
//! reference material ([`Shipped`], implemented in `plant/shipped.rs`, `controller/shipped.rs`),
//! and the systems its archives are wired into ([`system`], the `.ssp`). The packer is generic
//! over these declarations: it writes the archives, pages, pictures and XML from them and knows
//! no model.

pub mod figure;
pub mod icon;
pub mod mathml;
pub mod reference;
pub mod system;

use fmi_layer::{
    model::{value_of, Value},
    Access, Model, Variable,
};

pub use wingrock::params::Row;

use crate::terminals::Terminals;

/// The FMI version of an archive.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FmiVersion {
    V2,
    V3,
}

/// How one FMI version names what a page mentions: `{f}` prefixes (`fmi2`, `fmi3`) give the
/// functions and statuses both versions share by name, the fields the ones they name apart.
pub struct Api {
    pub version: FmiVersion,
    /// "2.0" or "3.0".
    pub number: &'static str,
    /// `fmi2` or `fmi3`.
    pub f: &'static str,
    /// The setter of a Real (`fmi2SetReal`, `fmi3SetFloat64`).
    pub set_real: &'static str,
    /// The event update of Model Exchange (`fmi2NewDiscreteStates`, `fmi3UpdateDiscreteStates`).
    pub event_update: &'static str,
    /// The model description attribute the instantiation checks (`guid`, `instantiationToken`).
    pub token: &'static str,
    /// The Co-Simulation state between steps (FMI 2.0 Step Complete, FMI 3.0 Step Mode).
    pub step_state: &'static str,
}

impl Api {
    pub const fn of(version: FmiVersion) -> Api {
        match version {
            FmiVersion::V2 => Api {
                version,
                number: "2.0",
                f: "fmi2",
                set_real: "fmi2SetReal",
                event_update: "fmi2NewDiscreteStates",
                token: "GUID",
                step_state: "Step Complete",
            },
            FmiVersion::V3 => Api {
                version,
                number: "3.0",
                f: "fmi3",
                set_real: "fmi3SetFloat64",
                event_update: "fmi3UpdateDiscreteStates",
                token: "instantiationToken",
                step_state: "Step Mode",
            },
        }
    }

    /// The directional-derivative functions (FMI 3.0 adds the adjoint, vᵀJ).
    pub fn derivatives(&self) -> String {
        match self.version {
            FmiVersion::V2 => "<code>fmi2GetDirectionalDerivative</code> gives".into(),
            FmiVersion::V3 => "<code>fmi3GetDirectionalDerivative</code> (J·v) and \
                               <code>fmi3GetAdjointDerivative</code> (vᵀ·J) give"
                .into(),
        }
    }

    /// Element (i, j) of the 2×2 array `name` in a rule: `name[i,j]` in FMI 2.0, where each
    /// element is a variable; the array `name`, element-wise, in FMI 3.0.
    pub fn element(&self, name: &str) -> String {
        match self.version {
            FmiVersion::V2 => format!("<code>{name}[i,j]</code>"),
            FmiVersion::V3 => format!("<code>{name}</code>"),
        }
    }
}

/// The cargo package of a model's cdylib.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Package {
    /// The package name (`cargo build -p <name>`).
    pub name: &'static str,
    /// Its manifest, relative to the workspace root.
    pub manifest: &'static str,
    /// The library's name (the file `lib<library>.so`, `<library>.dll`, ...).
    pub library: &'static str,
}

/// A section of a documentation page: its title (the packer numbers it) and its HTML.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Section {
    pub title: &'static str,
    pub html: String,
}

/// What fmu-build ships of a model beside its library and its model descriptions (which come
/// from the variable table): implemented next to the model, so the packer is generic over it.
///
/// The documentation page `documentation/index.html` is, in this order: the facts (from the
/// table), [`equations`](Shipped::equations) and the further [`sections`](Shipped::sections),
/// a section for each [system](system::System) the model is a component of, the
/// [`interfaces`](Shipped::interfaces), the parameters ([`parameter_rows`](Shipped::parameter_rows),
/// [`cross_rules`](Shipped::cross_rules)), the variables (from the table), the
/// [`CITATION`](Shipped::CITATION) and the list of the archive's files.
pub trait Shipped: Model + Terminals {
    /// The cargo package of the model's cdylib.
    const PACKAGE: Package;
    /// The page's citation paragraph (HTML), before the build's version and licence.
    const CITATION: &'static str;
    /// The icon: `model.png` (FMI 2.0), `terminalsAndIcons/icon.png` (FMI 3.0).
    fn icon() -> icon::Icon;
    /// The equations (MathML) with a few words, citing docs/model.md: the page's first section.
    fn equations() -> String;
    /// The page's sections after the equations, before those of the systems.
    fn sections() -> Vec<Section>;
    /// The interfaces in words, with the functions of `api`.
    fn interfaces(api: &Api) -> String;
    /// The parameters' meaning, unit, default and rule (FMI 2.0 names: a 2×2 group is one row
    /// `name[i,j]`).
    fn parameter_rows() -> Vec<Row>;
    /// Rules that depend on other parameters (HTML), which no static bound of the model
    /// description can state.
    fn cross_rules(api: &Api) -> String;
    /// The reference material (FMI-LS-REF) and the FMI Cross-Check experiment, computed by the
    /// Rust core with the FMU's semantics.
    fn reference() -> Result<reference::Reference, String>;
}

/// The start value of `v` in `default` as the model description writes it (an enumeration's
/// item name); empty without a start.
pub fn start_text<M: Model>(v: &Variable<M>, default: &M) -> String {
    if !v.has_start() {
        return String::new();
    }
    match (value_of(v, default), v.access) {
        (Value::Integer(k), Access::Enumeration { type_name, .. }) => M::ENUMERATIONS
            .iter()
            .find(|e| e.name == type_name)
            .and_then(|e| e.items.iter().find(|i| i.value == k))
            .map_or(k.to_string(), |i| i.name.to_string()),
        (Value::Real(x), _) => x.to_string(),
        (Value::Integer(k), _) => k.to_string(),
        (Value::Boolean(b), _) => b.to_string(),
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// `M::PACKAGE` is a cdylib of the workspace, named as declared, whose source exports `M`
    /// in both FMI versions.
    pub(crate) fn check_package<M: Shipped>() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        let Package { name, manifest, library } = M::PACKAGE;
        let toml = std::fs::read_to_string(root.join(manifest)).unwrap_or_else(|e| panic!("{manifest}: {e}"));
        assert!(toml.contains(&format!("name = \"{name}\"")), "{manifest} is not the package {name}");
        assert!(toml.contains("crate-type = [\"cdylib\"]"), "{manifest}: no cdylib");
        assert_eq!(library, name.replace('-', "_"), "{manifest}: the library's name is cargo's default");
        let workspace = std::fs::read_to_string(root.join("Cargo.toml")).unwrap();
        let folder = manifest.strip_suffix("/Cargo.toml").unwrap();
        assert!(workspace.contains(&format!("\"{folder}\"")), "{folder} is no workspace member");
        let lib = std::fs::read_to_string(root.join(folder).join("src/lib.rs")).unwrap();
        let ty = std::any::type_name::<M>().rsplit("::").next().unwrap();
        for export in ["export_fmi2", "export_fmi3"] {
            let call = format!("fmi_layer::{export}!(wingrock_fmus::{ty});");
            assert!(lib.contains(&call), "{folder}/src/lib.rs has no {call}");
        }
    }
}
