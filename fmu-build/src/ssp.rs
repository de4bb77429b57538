//! `WingRockClosedLoop.ssp`: an SSP 1.0 package (`SystemStructure.ssd` + both FMUs under
//! `resources/`) wiring `plant` and `controller` as in docs/model.md §5.3, with an unconnected output to
//! watch as a connector too ([`EXPOSED`]), element and connector geometry for
//! graphical editors, and SSV parameter sets: `resources/default.ssv` (bound by the system's
//! `ParameterBindings`) and one per paper case (`resources/<case>.ssv`, names relative to the
//! system: a tool picks one by binding it instead, FMPy by `simulate_ssp(parameter_set=...)`).
//!
//! SSP 1.0 has no step size in `DefaultExperiment` (only `startTime`/`stopTime`); the 1 ms step
//! stays in each FMU's own `DefaultExperiment` and in an OSP annotation that libcosim reads.
//!
//! No FMI 3.0 SSP: neither SSP master here runs FMI 3.0 FMUs. FMPy 0.3.32's `simulate_ssp`
//! instantiates every non-1.0 FMU as an `FMU2Slave` (`fmpy/ssp/simulation.py`: it looks for
//! `binaries/linux64/`) and gets and sets `Real`/`Integer`/`Boolean` only; libcosim (libcosimpy
//! 0.0.6, and libcosim's `importer.cpp` to date) knows FMI 1.0 and 2.0 and answers "Unsupported FMI
//! version" for the FMI 3.0 archives.

use std::{fs::File, io::Write, path::Path};

use fmi_layer::{BaseType, Causality, Model, Unit};
use quick_xml::{
    events::{BytesDecl, Event},
    Writer,
};
use wingrock::{cases::paper_cases, PlantParams};
use wingrock_fmus::{ControllerFmu, PlantFmu, DEFAULT_EXPERIMENT, GENERATION_DATE};
use zip::{write::SimpleFileOptions, CompressionMethod, DateTime, ZipWriter};

/// Name of the system and of the archive (`<NAME>.ssp`).
pub const NAME: &str = "WingRockClosedLoop";

const NS_SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
const NS_SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
const NS_SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";
/// Namespace of the Open Simulation Platform's SSP annotations (libcosim reads the step from it).
const NS_OSP: &str = "http://opensimulationplatform.com/SSP/OSPAnnotations";
const GENERATION_TOOL: &str = concat!("wingrock-fmu fmu-build ", env!("CARGO_PKG_VERSION"));

/// docs/model.md §5.3 wiring: (start element, start connector, end element, end connector).
pub const CONNECTIONS: [(&str, &str, &str, &str); 3] =
    [("plant", "phi", "controller", "phi"), ("plant", "p", "controller", "p"), ("controller", "u", "plant", "u")];

/// Connectors of no connection: outputs to watch. Not the inputs a user may drive (`d_ext`,
/// `phi_ref`, `p_ref`, `pdot_ref`): FMPy 0.3.32's `simulate_ssp` wires an unconnected component
/// input to the source of the input before it (`plant.d_ext` would get `controller.u`), and
/// libcosim refuses the SSP-correct alternative, system connectors with connections lacking a
/// `startElement`.
pub const EXPOSED: [(&str, &str); 1] = [("controller", "e1")];

/// The parameter set the system binds (`resources/<DEFAULT_SET>.ssv`).
pub const DEFAULT_SET: &str = "default";

/// Placement in the system's diagram (x1, y1, x2, y2; x right, y up): controller left, plant right.
const GEOMETRY: [(&str, [f64; 4]); 2] =
    [("controller", [-60.0, -20.0, -20.0, 20.0]), ("plant", [20.0, -20.0, 60.0, 20.0])];

type XmlResult = std::io::Result<()>;

/// One SSD connector, taken from an FMU's variable table.
struct Connector {
    name: &'static str,
    kind: &'static str,
    unit: Option<&'static str>,
}

/// A component: its name, FMU model identifier, connectors, unit definitions and geometry.
struct Component {
    name: &'static str,
    model_identifier: &'static str,
    connectors: Vec<Connector>,
    units: &'static [Unit],
    geometry: [f64; 4],
}

impl Component {
    fn source(&self) -> String {
        format!("resources/{}.fmu", self.model_identifier)
    }
}

/// The connectors of `name` used by [`CONNECTIONS`] or [`EXPOSED`], in variable-table order,
/// checked against the table (must exist and be a Real input or output; an output when a
/// connection's start, an input when its end).
fn component<M: Model>(name: &'static str) -> Result<Component, String> {
    let mut connectors = Vec::new();
    for v in M::VARIABLES {
        let as_start = CONNECTIONS.iter().any(|c| c.0 == name && c.1 == v.name);
        let as_end = CONNECTIONS.iter().any(|c| c.2 == name && c.3 == v.name);
        let exposed = EXPOSED.contains(&(name, v.name));
        let (kind, causality) = match (as_start, as_end, exposed) {
            (false, false, false) => continue,
            (true, true, _) => return Err(format!("{name}.{} is both start and end of a connection", v.name)),
            (true, false, _) => ("output", Causality::Output),
            (false, true, _) => ("input", Causality::Input),
            (false, false, true) if v.causality == Causality::Output => ("output", Causality::Output),
            (false, false, true) => ("input", Causality::Input),
        };
        if v.causality != causality || v.access.base_type() != BaseType::Real {
            return Err(format!("{name}.{}: must be a Real {kind} of {}", v.name, M::MODEL_IDENTIFIER));
        }
        connectors.push(Connector { name: v.name, kind, unit: v.unit });
    }
    let wanted = CONNECTIONS.iter().flat_map(|&(se, sc, ee, ec)| [(se, sc), (ee, ec)]).chain(EXPOSED);
    for (e, c) in wanted {
        if e == name && !connectors.iter().any(|k| k.name == c) {
            return Err(format!("{name}.{c}: no such variable in {}", M::MODEL_IDENTIFIER));
        }
    }
    let geometry = GEOMETRY.iter().find(|g| g.0 == name).ok_or_else(|| format!("{name}: no geometry"))?.1;
    Ok(Component { name, model_identifier: M::MODEL_IDENTIFIER, connectors, units: M::UNITS, geometry })
}

fn components() -> Result<[Component; 2], String> {
    Ok([component::<PlantFmu>("plant")?, component::<ControllerFmu>("controller")?])
}

/// `<ssc:Unit>` definitions for `names` (sorted, deduplicated), looked up in `table`.
fn write_units<W: Write>(w: &mut Writer<W>, tag: &str, names: &[&str], table: &[Unit]) -> XmlResult {
    let mut names = names.to_vec();
    names.sort_unstable();
    names.dedup();
    w.create_element(tag).write_inner_content(|w| {
        for name in names {
            let unit = table.iter().find(|u| u.name == name).expect("units of the variable tables are validated");
            let base = unit.base_unit_attributes();
            w.create_element("ssc:Unit").with_attribute(("name", name)).write_inner_content(|w| {
                w.create_element("ssc:BaseUnit")
                    .with_attributes(base.iter().map(|(k, v)| (*k, v.as_str())))
                    .write_empty()?;
                Ok(())
            })?;
        }
        Ok(())
    })?;
    Ok(())
}

fn declaration<W: Write>(w: &mut Writer<W>) -> XmlResult {
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))
}

/// An empty `<tag value=".." unit=".."/>` (a connector's or a parameter's Real type).
fn write_real<W: Write>(w: &mut Writer<W>, tag: &str, value: Option<&str>, unit: Option<&str>) -> XmlResult {
    let attrs = [("value", value), ("unit", unit)];
    w.create_element(tag).with_attributes(attrs.iter().filter_map(|(k, v)| v.map(|v| (*k, v)))).write_empty()?;
    Ok(())
}

/// `SystemStructure.ssd`.
pub fn system_structure() -> Result<String, String> {
    let comps = components()?;
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    let start = DEFAULT_EXPERIMENT.start_time.to_string();
    let stop = DEFAULT_EXPERIMENT.stop_time.to_string();
    let step = DEFAULT_EXPERIMENT.step_size.to_string();
    let result: XmlResult = (|| {
        declaration(&mut w)?;
        w.create_element("ssd:SystemStructureDescription")
            .with_attributes([
                ("xmlns:ssd", NS_SSD),
                ("xmlns:ssc", NS_SSC),
                ("xmlns:osp", NS_OSP),
                ("version", "1.0"),
                ("name", NAME),
                ("generationTool", GENERATION_TOOL),
                ("generationDateAndTime", GENERATION_DATE),
            ])
            .write_inner_content(|w| {
                w.create_element("ssd:System")
                    .with_attributes([
                        ("name", NAME),
                        (
                            "description",
                            "Wing-rock plant under the moving-fuzzy sliding-mode controller (docs/model.md §5.3)",
                        ),
                    ])
                    .write_inner_content(|w| {
                        let source = format!("resources/{DEFAULT_SET}.ssv");
                        w.create_element("ssd:ParameterBindings").write_inner_content(|w| {
                            w.create_element("ssd:ParameterBinding")
                                .with_attribute(("source", source.as_str()))
                                .write_empty()?;
                            Ok(())
                        })?;
                        w.create_element("ssd:Elements").write_inner_content(|w| write_components(w, &comps))?;
                        w.create_element("ssd:Connections").write_inner_content(|w| {
                            for (se, sc, ee, ec) in CONNECTIONS {
                                w.create_element("ssd:Connection")
                                    .with_attributes([
                                        ("startElement", se),
                                        ("startConnector", sc),
                                        ("endElement", ee),
                                        ("endConnector", ec),
                                    ])
                                    .write_empty()?;
                            }
                            Ok(())
                        })?;
                        write_geometry(w, "ssd:SystemGeometry", bounding_box(&comps))?;
                        Ok(())
                    })?;
                let units: Vec<&str> = comps.iter().flat_map(|c| c.connectors.iter().filter_map(|k| k.unit)).collect();
                let table: Vec<Unit> = comps.iter().flat_map(|c| c.units.iter().copied()).collect();
                write_units(w, "ssd:Units", &units, &table)?;
                // SSP 1.0 has no step size; the 1 ms step goes into the vendor annotation that
                // OSP's libcosim reads (other masters ignore it).
                w.create_element("ssd:DefaultExperiment")
                    .with_attributes([("startTime", start.as_str()), ("stopTime", stop.as_str())])
                    .write_inner_content(|w| {
                        w.create_element("ssd:Annotations").write_inner_content(|w| {
                            w.create_element("ssc:Annotation")
                                .with_attribute(("type", "com.opensimulationplatform"))
                                .write_inner_content(|w| {
                                w.create_element("osp:Algorithm").write_inner_content(|w| {
                                    w.create_element("osp:FixedStepAlgorithm")
                                        .with_attribute(("baseStepSize", step.as_str()))
                                        .write_empty()?;
                                    Ok(())
                                })?;
                                Ok(())
                            })?;
                            Ok(())
                        })?;
                        Ok(())
                    })?;
                Ok(())
            })?;
        Ok(())
    })();
    result.map_err(|e| format!("SystemStructure.ssd: {e}"))?;
    let mut xml = String::from_utf8(w.into_inner()).map_err(|e| format!("SystemStructure.ssd: {e}"))?;
    xml.push('\n');
    Ok(xml)
}

fn write_components<W: Write>(w: &mut Writer<W>, comps: &[Component]) -> XmlResult {
    for c in comps {
        let source = c.source();
        w.create_element("ssd:Component")
            .with_attributes([
                ("name", c.name),
                ("type", "application/x-fmu-sharedlibrary"),
                ("source", source.as_str()),
                ("implementation", "CoSimulation"),
            ])
            .write_inner_content(|w| {
                w.create_element("ssd:Connectors").write_inner_content(|w| {
                    for (k, (x, y)) in c.connectors.iter().zip(connector_positions(&c.connectors)) {
                        // To 1e-4 of the element's size: plenty for a drawing, short in the file.
                        let [x, y] = [x, y].map(|v| ((v * 1e4).round() / 1e4).to_string());
                        w.create_element("ssd:Connector")
                            .with_attributes([("name", k.name), ("kind", k.kind)])
                            .write_inner_content(|w| {
                                write_real(w, "ssc:Real", None, k.unit)?;
                                w.create_element("ssd:ConnectorGeometry")
                                    .with_attributes([("x", x.as_str()), ("y", y.as_str())])
                                    .write_empty()?;
                                Ok(())
                            })?;
                    }
                    Ok(())
                })?;
                write_geometry(w, "ssd:ElementGeometry", c.geometry)?;
                Ok(())
            })?;
    }
    Ok(())
}

/// `<tag x1=".." y1=".." x2=".." y2=".."/>`.
fn write_geometry<W: Write>(w: &mut Writer<W>, tag: &str, [x1, y1, x2, y2]: [f64; 4]) -> XmlResult {
    let v = [x1, y1, x2, y2].map(|x| x.to_string());
    let names = ["x1", "y1", "x2", "y2"];
    w.create_element(tag).with_attributes(names.iter().zip(&v).map(|(k, v)| (*k, v.as_str()))).write_empty()?;
    Ok(())
}

/// The box around all components.
fn bounding_box(comps: &[Component]) -> [f64; 4] {
    let g = |i: usize, f: fn(f64, f64) -> f64, init: f64| comps.iter().map(|c| c.geometry[i]).fold(init, f);
    [
        g(0, f64::min, f64::INFINITY),
        g(1, f64::min, f64::INFINITY),
        g(2, f64::max, f64::NEG_INFINITY),
        g(3, f64::max, f64::NEG_INFINITY),
    ]
}

/// Connector positions relative to the element (0..1, y up): inputs on the left edge, outputs
/// on the right, each side evenly spaced from the top in table order.
fn connector_positions(connectors: &[Connector]) -> Vec<(f64, f64)> {
    let count = |kind| connectors.iter().filter(|k| k.kind == kind).count();
    let (mut seen_in, mut seen_out) = (0, 0);
    connectors
        .iter()
        .map(|k| {
            let (x, i, n) = match k.kind {
                "input" => (0.0, &mut seen_in, count("input")),
                _ => (1.0, &mut seen_out, count("output")),
            };
            *i += 1;
            (x, 1.0 - *i as f64 / (n + 1) as f64)
        })
        .collect()
}

/// The SSVs: [`DEFAULT_SET`] (the defaults), then one per paper case; each sets `plant.alpha`,
/// `plant.phi0`, `plant.p0` (names relative to the system, i.e. for a system-level
/// ParameterBinding or FMPy's `simulate_ssp(parameter_set=...)`).
pub fn parameter_sets() -> Result<Vec<(String, String)>, String> {
    let units = |n: &str| {
        PlantFmu::VARIABLES
            .iter()
            .find(|v| v.name == n && v.causality == Causality::Parameter && v.access.base_type() == BaseType::Real)
            .map(|v| v.unit)
            .ok_or_else(|| format!("WingRockPlant has no Real parameter {n}"))
    };
    let default = PlantParams::default();
    std::iter::once((DEFAULT_SET.to_string(), default.clone()))
        .chain(paper_cases().into_iter().map(|c| (c.name, c.plant)))
        .map(|(name, plant)| {
            let values = [("alpha", plant.aero.alpha), ("phi0", plant.phi0), ("p0", plant.p0)]
                .into_iter()
                .map(|(n, x)| Ok((n, x.to_string(), units(n)?)))
                .collect::<Result<Vec<_>, String>>()?;
            let xml = parameter_set(&name, "plant.", &values, PlantFmu::UNITS)?;
            Ok((name, xml))
        })
        .collect()
}

/// An SSV parameter set `name` of Real parameters (name, value, unit), each name prefixed with
/// `prefix` (`"plant."` at system level, `""` for one FMU), with its unit definitions from `table`.
pub fn parameter_set(
    name: &str,
    prefix: &str,
    values: &[(&str, String, Option<&'static str>)],
    table: &[Unit],
) -> Result<String, String> {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    let result: XmlResult = (|| {
        declaration(&mut w)?;
        w.create_element("ssv:ParameterSet")
            .with_attributes([
                ("xmlns:ssv", NS_SSV),
                ("xmlns:ssc", NS_SSC),
                ("version", "1.0"),
                ("name", name),
                ("generationTool", GENERATION_TOOL),
                ("generationDateAndTime", GENERATION_DATE),
            ])
            .write_inner_content(|w| {
                w.create_element("ssv:Parameters").write_inner_content(|w| {
                    for (n, value, unit) in values {
                        let full = format!("{prefix}{n}");
                        w.create_element("ssv:Parameter")
                            .with_attribute(("name", full.as_str()))
                            .write_inner_content(|w| write_real(w, "ssv:Real", Some(value), *unit))?;
                    }
                    Ok(())
                })?;
                let units: Vec<&str> = values.iter().filter_map(|v| v.2).collect();
                if units.is_empty() {
                    return Ok(());
                }
                write_units(w, "ssv:Units", &units, table)
            })?;
        Ok(())
    })();
    result.map_err(|e| format!("{name}.ssv: {e}"))?;
    let mut xml = String::from_utf8(w.into_inner()).map_err(|e| format!("{name}.ssv: {e}"))?;
    xml.push('\n');
    Ok(xml)
}

/// Writes the deterministic `.ssp` (fixed timestamps and order) from the two built FMUs.
pub fn write_ssp(path: &Path, plant_fmu: &Path, controller_fmu: &Path) -> Result<(), String> {
    let ssd = system_structure()?;
    let comps = components()?;
    let mut entries: Vec<(String, Vec<u8>, CompressionMethod)> =
        vec![("SystemStructure.ssd".into(), ssd.into_bytes(), CompressionMethod::Deflated)];
    for (c, fmu) in comps.iter().zip([plant_fmu, controller_fmu]) {
        let data = std::fs::read(fmu).map_err(|e| format!("{}: {e}", fmu.display()))?;
        // Already a zip archive: stored, not compressed again.
        entries.push((c.source(), data, CompressionMethod::Stored));
    }
    for (name, xml) in parameter_sets()? {
        entries.push((format!("resources/{name}.ssv"), xml.into_bytes(), CompressionMethod::Deflated));
    }
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let file = File::create(path).map_err(|e| err(&e))?;
    let mut zip = ZipWriter::new(file);
    for (name, data, method) in entries {
        let options = SimpleFileOptions::default()
            .compression_method(method)
            .last_modified_time(DateTime::default())
            .unix_permissions(0o644);
        zip.start_file(name, options).map_err(|e| err(&e))?;
        zip.write_all(&data).map_err(|e| err(&e))?;
    }
    zip.finish().map_err(|e| err(&e))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ssd_is_deterministic_and_wires_spec_5() {
        let ssd = system_structure().unwrap();
        assert_eq!(ssd, system_structure().unwrap());
        for (se, sc, ee, ec) in CONNECTIONS {
            let conn = format!(
                r#"<ssd:Connection startElement="{se}" startConnector="{sc}" endElement="{ee}" endConnector="{ec}"/>"#
            );
            assert!(ssd.contains(&conn), "missing {conn}");
        }
        assert!(ssd.contains(r#"<ssd:DefaultExperiment startTime="0" stopTime="20">"#));
        assert!(ssd.contains(r#"<osp:FixedStepAlgorithm baseStepSize="0.001"/>"#));
        assert!(ssd.contains(r#"<ssd:Connector name="u" kind="input">"#));
    }

    #[test]
    fn default_and_six_parameter_sets() {
        let sets = parameter_sets().unwrap();
        let names: Vec<_> = sets.iter().map(|s| s.0.as_str()).collect();
        assert_eq!(
            names,
            [
                "default",
                "alpha15_small",
                "alpha15_large",
                "alpha21p5_small",
                "alpha21p5_large",
                "alpha25_small",
                "alpha25_large"
            ]
        );
        assert!(sets[6].1.contains(r#"<ssv:Parameter name="plant.phi0">"#));
        assert!(sets[6].1.contains(r#"<ssv:Real value="1.8" unit="rad"/>"#));
        assert!(sets[0].1.contains(r#"<ssv:Real value="25" unit="deg"/>"#));
        let ssd = system_structure().unwrap();
        assert!(ssd.contains(r#"<ssd:ParameterBinding source="resources/default.ssv"/>"#));
    }

    #[test]
    fn exposed_connectors_and_geometry() {
        let ssd = system_structure().unwrap();
        for (_, c) in EXPOSED {
            assert!(ssd.contains(&format!(r#"<ssd:Connector name="{c}""#)), "{c}");
        }
        assert!(ssd.contains(r#"<ssd:ElementGeometry x1="20" y1="-20" x2="60" y2="20"/>"#));
        assert!(ssd.contains(r#"<ssd:SystemGeometry x1="-60" y1="-20" x2="60" y2="20"/>"#));
        assert_eq!(ssd.matches("<ssd:ConnectorGeometry").count(), 3 * 2 + EXPOSED.len());
    }
}
