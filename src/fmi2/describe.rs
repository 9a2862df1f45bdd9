//! modelDescription.xml, written from a model's variable table and nothing else, and the GUID
//! derived from it.

use serde::Serialize;

use crate::fmi::logging::LOG_CATEGORIES;
use crate::model::{Causality, Kind, ModelSpec, Unit, Variability, VariableTable};

/// The communication step of every DefaultExperiment, s: the actuator time constant L/R.
pub const DEFAULT_STEP: f64 = 1e-4;

#[derive(Debug, thiserror::Error)]
pub enum DescribeError {
    #[error("variable table of {model}: {reason}")]
    Table { model: &'static str, reason: String },
    #[error("XML serialisation of {model}: {reason}")]
    Xml { model: &'static str, reason: String },
}

#[derive(Serialize)]
#[serde(rename = "fmiModelDescription")]
struct ModelDescriptionXml<'a> {
    #[serde(rename = "@fmiVersion")]
    fmi_version: &'static str,
    #[serde(rename = "@modelName")]
    model_name: &'a str,
    #[serde(rename = "@guid")]
    guid: &'a str,
    #[serde(rename = "@description")]
    description: &'a str,
    #[serde(rename = "@generationTool")]
    generation_tool: String,
    #[serde(rename = "@version")]
    version: &'static str,
    #[serde(rename = "@license")]
    license: &'static str,
    #[serde(rename = "@variableNamingConvention")]
    variable_naming_convention: &'static str,
    #[serde(rename = "@numberOfEventIndicators")]
    number_of_event_indicators: u32,
    #[serde(rename = "CoSimulation")]
    co_simulation: CoSimulationXml<'a>,
    #[serde(rename = "UnitDefinitions")]
    unit_definitions: UnitDefinitionsXml,
    #[serde(rename = "LogCategories")]
    log_categories: LogCategoriesXml,
    #[serde(rename = "DefaultExperiment")]
    default_experiment: DefaultExperimentXml,
    #[serde(rename = "ModelVariables")]
    model_variables: ModelVariablesXml,
    #[serde(rename = "ModelStructure")]
    model_structure: ModelStructureXml,
}

#[derive(Serialize)]
struct CoSimulationXml<'a> {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: &'a str,
    #[serde(rename = "@needsExecutionTool")]
    needs_execution_tool: bool,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    can_handle_variable_communication_step_size: bool,
    #[serde(rename = "@canInterpolateInputs")]
    can_interpolate_inputs: bool,
    #[serde(rename = "@maxOutputDerivativeOrder")]
    max_output_derivative_order: u32,
    #[serde(rename = "@canRunAsynchronuously")]
    can_run_asynchronuously: bool,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    can_be_instantiated_only_once_per_process: bool,
    #[serde(rename = "@canNotUseMemoryManagementFunctions")]
    can_not_use_memory_management_functions: bool,
    #[serde(rename = "@canGetAndSetFMUstate")]
    can_get_and_set_fmu_state: bool,
    #[serde(rename = "@canSerializeFMUstate")]
    can_serialize_fmu_state: bool,
    #[serde(rename = "@providesDirectionalDerivative")]
    provides_directional_derivative: bool,
}

#[derive(Serialize)]
pub(crate) struct UnitDefinitionsXml {
    #[serde(rename = "Unit")]
    units: Vec<UnitXml>,
}

#[derive(Serialize)]
pub(crate) struct UnitXml {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "BaseUnit")]
    base_unit: BaseUnitXml,
}

#[derive(Serialize)]
pub(crate) struct BaseUnitXml {
    #[serde(rename = "@kg", skip_serializing_if = "is_zero")]
    kg: i8,
    #[serde(rename = "@m", skip_serializing_if = "is_zero")]
    m: i8,
    #[serde(rename = "@s", skip_serializing_if = "is_zero")]
    s: i8,
    #[serde(rename = "@A", skip_serializing_if = "is_zero")]
    a: i8,
    #[serde(rename = "@rad", skip_serializing_if = "is_zero")]
    rad: i8,
}

fn is_zero(x: &i8) -> bool {
    *x == 0
}

#[derive(Serialize)]
pub(crate) struct LogCategoriesXml {
    #[serde(rename = "Category")]
    pub categories: Vec<CategoryXml>,
}

#[derive(Serialize)]
pub(crate) struct CategoryXml {
    #[serde(rename = "@name")]
    pub name: &'static str,
    #[serde(rename = "@description")]
    pub description: String,
}

#[derive(Serialize)]
pub(crate) struct DefaultExperimentXml {
    #[serde(rename = "@startTime")]
    start_time: f64,
    #[serde(rename = "@stopTime")]
    stop_time: f64,
    #[serde(rename = "@stepSize")]
    step_size: f64,
}

#[derive(Serialize)]
struct ModelVariablesXml {
    #[serde(rename = "ScalarVariable")]
    variables: Vec<ScalarVariableXml>,
}

#[derive(Serialize)]
struct ScalarVariableXml {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    #[serde(rename = "@description")]
    description: String,
    #[serde(rename = "@causality")]
    causality: &'static str,
    #[serde(rename = "@variability")]
    variability: &'static str,
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none")]
    initial: Option<&'static str>,
    #[serde(rename = "$value")]
    kind: KindXml,
}

#[derive(Serialize)]
enum KindXml {
    Real {
        #[serde(rename = "@unit")]
        unit: &'static str,
        #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
        min: Option<f64>,
        #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
        max: Option<f64>,
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
        start: Option<f64>,
    },
    Integer {
        #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
        min: Option<i32>,
        #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
        max: Option<i32>,
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
        start: Option<i32>,
    },
    Boolean {
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
        start: Option<bool>,
    },
}

#[derive(Serialize)]
struct ModelStructureXml {
    #[serde(rename = "Outputs", skip_serializing_if = "Option::is_none")]
    outputs: Option<UnknownsXml>,
    #[serde(rename = "InitialUnknowns", skip_serializing_if = "Option::is_none")]
    initial_unknowns: Option<UnknownsXml>,
}

#[derive(Serialize)]
struct UnknownsXml {
    #[serde(rename = "Unknown")]
    unknowns: Vec<UnknownXml>,
}

#[derive(Serialize)]
struct UnknownXml {
    #[serde(rename = "@index")]
    index: usize,
    #[serde(rename = "@dependencies", skip_serializing_if = "Option::is_none")]
    dependencies: Option<String>,
}

/// The model's causality as FMI names it. The model layer keeps its own three-valued enum, so
/// that it knows nothing of FMI; the spelling is the schema's, which the master reads.
pub(crate) fn fmi_causality(c: Causality) -> fmi2_schema::Causality {
    match c {
        Causality::Parameter => fmi2_schema::Causality::Parameter,
        Causality::Input => fmi2_schema::Causality::Input,
        Causality::Output => fmi2_schema::Causality::Output,
    }
}

/// The model's variability as FMI names it (see [`fmi_causality`]).
pub(crate) fn fmi_variability(v: Variability) -> fmi2_schema::Variability {
    match v {
        Variability::Fixed => fmi2_schema::Variability::Fixed,
        Variability::Tunable => fmi2_schema::Variability::Tunable,
        Variability::Discrete => fmi2_schema::Variability::Discrete,
        Variability::Continuous => fmi2_schema::Variability::Continuous,
    }
}

fn kind_xml(var: &crate::model::Variable) -> KindXml {
    match var.kind {
        Kind::Real(unit) => KindXml::Real { unit: unit.name, min: var.min, max: var.max, start: var.start },
        Kind::Integer => KindXml::Integer {
            min: var.min.map(|x| x as i32),
            max: var.max.map(|x| x as i32),
            start: var.start.map(|x| x as i32),
        },
        Kind::Boolean => KindXml::Boolean { start: var.start.map(|x| x != 0.0) },
        // Declared as Integer, not as an FMI Enumeration: libcosim (and so OSP) skips
        // Enumeration variables, which would leave them unsettable there. The items and their
        // numbers are in the description (see `variable_description`).
        Kind::Enumeration(e) => KindXml::Integer {
            min: e.items.iter().map(|(_, value, _)| *value).min(),
            max: e.items.iter().map(|(_, value, _)| *value).max(),
            start: var.start.map(|x| x as i32),
        },
    }
}

/// The description of a variable as modelDescription.xml shows it: for a choice among items,
/// the items with their numbers follow the text.
fn variable_description(var: &crate::model::Variable) -> String {
    match var.kind {
        Kind::Enumeration(e) => {
            let items: Vec<String> =
                e.items.iter().map(|(name, value, meaning)| format!("{value} = {name} ({meaning})")).collect();
            format!("{}. {}: {}", var.description, e.name, items.join(", "))
        }
        _ => var.description.to_owned(),
    }
}

/// The units of a variable table's Reals and of `more`, each once, by name: the same
/// UnitDefinitions in both standards (FMI 3.0 adds the second of its time variable).
pub(crate) fn unit_definitions(table: &VariableTable, more: &[Unit]) -> UnitDefinitionsXml {
    let mut units: Vec<Unit> = table
        .variables()
        .iter()
        .filter_map(|v| match v.kind {
            Kind::Real(u) => Some(u),
            _ => None,
        })
        .chain(more.iter().copied())
        .collect();
    units.sort_by_key(|u| u.name);
    units.dedup();
    UnitDefinitionsXml {
        units: units
            .into_iter()
            .map(|u| UnitXml { name: u.name, base_unit: BaseUnitXml { kg: u.kg, m: u.m, s: u.s, a: u.a, rad: u.rad } })
            .collect(),
    }
}

pub(crate) fn default_experiment(spec: &ModelSpec) -> DefaultExperimentXml {
    DefaultExperimentXml { start_time: 0.0, stop_time: spec.default_stop_time, step_size: DEFAULT_STEP }
}

fn document<'a>(spec: &'a ModelSpec, table: &VariableTable, guid: &'a str) -> ModelDescriptionXml<'a> {
    let vars = table.variables();

    // ModelStructure: each output with the inputs it depends on at the same instant, as
    // 1-based indices into ModelVariables (value reference k is variable k + 1).
    let outputs: Vec<UnknownXml> = vars
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, v)| UnknownXml {
            index: i + 1,
            dependencies: Some(v.depends_on.iter().map(|vr| (vr + 1).to_string()).collect::<Vec<_>>().join(" ")),
        })
        .collect();
    let initial_unknowns: Vec<UnknownXml> =
        outputs.iter().map(|o| UnknownXml { index: o.index, dependencies: None }).collect();

    ModelDescriptionXml {
        fmi_version: "2.0",
        model_name: spec.identifier,
        guid,
        description: spec.description,
        generation_tool: format!("mvms-fmu {}", env!("CARGO_PKG_VERSION")),
        version: env!("CARGO_PKG_VERSION"),
        license: env!("CARGO_PKG_LICENSE"),
        variable_naming_convention: "flat",
        number_of_event_indicators: 0,
        co_simulation: CoSimulationXml {
            model_identifier: spec.identifier,
            needs_execution_tool: false,
            can_handle_variable_communication_step_size: true,
            can_interpolate_inputs: false,
            max_output_derivative_order: 0,
            can_run_asynchronuously: false,
            can_be_instantiated_only_once_per_process: false,
            // The FMU allocates with Rust's allocator and never calls allocateMemory.
            can_not_use_memory_management_functions: true,
            can_get_and_set_fmu_state: true,
            can_serialize_fmu_state: true,
            provides_directional_derivative: false,
        },
        unit_definitions: unit_definitions(table, &[]),
        log_categories: LogCategoriesXml {
            categories: LOG_CATEGORIES
                .iter()
                .map(|&(name, description)| CategoryXml { name, description: description.into() })
                .collect(),
        },
        default_experiment: default_experiment(spec),
        model_variables: ModelVariablesXml {
            variables: vars
                .iter()
                .map(|v| ScalarVariableXml {
                    name: v.name,
                    value_reference: v.vr,
                    description: variable_description(v),
                    causality: fmi_causality(v.causality).as_str(),
                    variability: fmi_variability(v.variability).as_str(),
                    initial: match v.causality {
                        Causality::Parameter => Some("exact"),
                        Causality::Output => Some("calculated"),
                        Causality::Input => None,
                    },
                    kind: kind_xml(v),
                })
                .collect(),
        },
        model_structure: ModelStructureXml {
            outputs: (!outputs.is_empty()).then_some(UnknownsXml { unknowns: outputs }),
            initial_unknowns: (!initial_unknowns.is_empty()).then_some(UnknownsXml { unknowns: initial_unknowns }),
        },
    }
}

fn serialise(spec: &ModelSpec, guid: &str) -> Result<String, DescribeError> {
    let table = (spec.variables)();
    write_xml(spec, &document(spec, &table, guid))
}

/// A model description as the file holds it, in both standards: the XML declaration, then the
/// document indented by two spaces.
pub(crate) fn write_xml(spec: &ModelSpec, document: &impl Serialize) -> Result<String, DescribeError> {
    let mut body = String::new();
    let mut serializer = quick_xml::se::Serializer::new(&mut body);
    serializer.indent(' ', 2);
    document.serialize(serializer).map_err(|e| DescribeError::Xml { model: spec.identifier, reason: e.to_string() })?;
    Ok(format!("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{body}\n"))
}

/// The GUID of a model: a name-based (v5) UUID of its description with an empty GUID and of
/// the digests of its embedded data, so that any change of interface or data changes it.
pub fn guid(spec: &ModelSpec) -> Result<String, DescribeError> {
    let mut material = serialise(spec, "")?.into_bytes();
    for file in spec.resource_files {
        material.extend_from_slice(file.as_bytes());
        material.extend_from_slice(crate::data_digest(file).unwrap_or("missing").as_bytes());
    }
    // A fixed namespace of this project, so that GUIDs are stable across builds and machines.
    let namespace = uuid::Uuid::from_u128(0x6d76_6d73_2d66_6d75_2d67_7569_642d_0001);
    Ok(format!("{{{}}}", uuid::Uuid::new_v5(&namespace, &material)))
}

/// The model of this binary whose GUID is `guid`: how one shared library serves every FMU.
/// The GUIDs are computed once per process (each is a digest of the model's description, whose
/// serialisation is too slow to repeat at every fmi2Instantiate); the index is written once and
/// read only afterwards.
pub fn find_by_guid(guid: &str) -> Option<&'static ModelSpec> {
    static GUIDS: std::sync::OnceLock<Vec<Option<String>>> = std::sync::OnceLock::new();
    let catalogue = crate::models::catalogue();
    let guids = GUIDS.get_or_init(|| catalogue.iter().map(|spec| self::guid(spec).ok()).collect());
    catalogue.iter().zip(guids).find(|(_, known)| known.as_deref() == Some(guid)).map(|(spec, _)| spec)
}

/// The complete modelDescription.xml of a model.
pub fn model_description(spec: &ModelSpec) -> Result<String, DescribeError> {
    serialise(spec, &guid(spec)?)
}

/// A name as C spells it in the generated headers: upper case, the `+` and `-` of the actuator
/// labels as `P` and `M`, any other character that C does not allow in a name as `_`.
pub fn c_name(text: &str) -> String {
    text.chars()
        .map(|c| match c {
            '+' => 'P',
            '-' => 'M',
            c if c.is_ascii_alphanumeric() || c == '_' => c.to_ascii_uppercase(),
            _ => '_',
        })
        .collect()
}

/// The C header of one FMU: its identifier, its GUID and the value reference of every variable
/// as `<IDENTIFIER>_VR_<NAME>`, from the same variable table as modelDescription.xml. It
/// declares no types and no functions: those come from the standard FMI 2.0 headers
/// (fmi2Functions.h), which the header is meant to be included beside.
pub fn c_header(spec: &ModelSpec) -> Result<String, DescribeError> {
    let prefix = c_name(spec.identifier);
    let guid = guid(spec)?;
    let head = format!(
        "/* Value references of the MVMS FMU {id} (FMI 2.0 Co-Simulation), generated from its\n   variable table; do not edit. Include it after the standard fmi2Functions.h, which\n   declares the FMI types and functions. Names: {prefix}_VR_ and the variable's name in upper\n   case, with + and - spelt P and M. */\n#ifndef {prefix}_H\n#define {prefix}_H\n\n#define {prefix}_MODEL_IDENTIFIER \"{id}\"\n#define {prefix}_GUID \"{guid}\"\n",
        id = spec.identifier
    );
    let kind = |kind: &Kind| match kind {
        Kind::Real(unit) => format!("Real, {}", unit.name),
        Kind::Integer => "Integer".into(),
        Kind::Boolean => "Boolean".into(),
        Kind::Enumeration(e) => format!("Integer, {}", items_text(e)),
    };
    Ok(format!("{head}{}\n#endif /* {prefix}_H */\n", value_reference_defines(spec, &prefix, kind)?))
}

/// An enumeration's items as `1 = viscous, 2 = rayleigh`, for the headers' comments.
pub(crate) fn items_text(e: &crate::model::EnumerationType) -> String {
    e.items.iter().map(|(n, value, _)| format!("{value} = {n}")).collect::<Vec<_>>().join(", ")
}

/// The `#define <prefix>_VR_<NAME> <vr>u` lines of a header, parameters, inputs and outputs
/// under a heading each, every one with its name, kind (as `kind` spells it for the standard)
/// and description in a comment. Refused when two variables have the same C name.
pub(crate) fn value_reference_defines(
    spec: &ModelSpec,
    prefix: &str,
    kind: impl Fn(&Kind) -> String,
) -> Result<String, DescribeError> {
    let table = (spec.variables)();
    let mut text = String::new();
    let mut seen = std::collections::BTreeMap::new();
    for (heading, causality) in
        [("Parameters", Causality::Parameter), ("Inputs", Causality::Input), ("Outputs", Causality::Output)]
    {
        text.push_str(&format!("\n/* {heading} */\n"));
        for v in table.variables().iter().filter(|v| v.causality == causality) {
            let name = format!("{prefix}_VR_{}", c_name(v.name));
            if let Some(other) = seen.insert(name.clone(), v.name) {
                return Err(DescribeError::Table {
                    model: spec.identifier,
                    reason: format!("variables {other} and {} have the same C name {name}", v.name),
                });
            }
            // The description must not close the comment.
            let description = v.description.replace("*/", "* /");
            text.push_str(&format!("#define {name} {}u /* {} ({}): {description} */\n", v.vr, v.name, kind(&v.kind)));
        }
    }
    Ok(text)
}

#[cfg(test)]
mod tests {
    use super::*;
    use quick_xml::events::Event;

    /// The attributes of every element called `name`, in document order, read with quick-xml's
    /// event reader (not the serialiser that wrote them).
    fn elements(xml: &str, name: &str) -> Vec<std::collections::HashMap<String, String>> {
        let mut reader = quick_xml::Reader::from_str(xml);
        let mut found = Vec::new();
        loop {
            match reader.read_event().unwrap() {
                Event::Start(e) | Event::Empty(e) if e.name().as_ref() == name.as_bytes() => {
                    found.push(
                        e.attributes()
                            .map(|a| {
                                let a = a.unwrap();
                                let key = String::from_utf8(a.key.as_ref().to_vec()).unwrap();
                                (key, a.unescape_value().unwrap().into_owned())
                            })
                            .collect(),
                    );
                }
                Event::Eof => return found,
                _ => {}
            }
        }
    }

    /// Every description: spellings the schema crate reads, value references of the table, and
    /// a ModelStructure whose outputs are the outputs and depend on inputs only (FMI 2.0 2.2.8).
    #[test]
    fn every_description_has_a_model_structure_of_its_outputs_on_its_inputs() {
        for spec in crate::models::catalogue() {
            let xml = model_description(spec).unwrap();
            let variables = elements(&xml, "ScalarVariable");
            let table = (spec.variables)();
            assert_eq!(variables.len(), table.len(), "{}", spec.identifier);
            let mut causalities = Vec::new();
            for (v, declared) in variables.iter().zip(table.variables()) {
                assert_eq!(v["name"], declared.name);
                assert_eq!(v["valueReference"], declared.vr.to_string());
                let causality: fmi2_schema::Causality = v["causality"].parse().unwrap();
                let _: fmi2_schema::Variability = v["variability"].parse().unwrap();
                causalities.push(causality);
            }
            let unknowns = elements(&xml, "Unknown");
            let outputs: Vec<usize> =
                (0..causalities.len()).filter(|&k| causalities[k] == fmi2_schema::Causality::Output).collect();
            // Outputs, then InitialUnknowns: the same outputs, without dependencies.
            assert_eq!(unknowns.len(), 2 * outputs.len(), "{}", spec.identifier);
            for (unknown, &k) in unknowns.iter().zip(&outputs) {
                assert_eq!(unknown["index"], (k + 1).to_string());
                for index in unknown["dependencies"].split_whitespace() {
                    let on: usize = index.parse().unwrap();
                    assert_eq!(causalities[on - 1], fmi2_schema::Causality::Input, "{}: {unknown:?}", spec.identifier);
                }
            }
            for (unknown, &k) in unknowns[outputs.len()..].iter().zip(&outputs) {
                assert_eq!(unknown["index"], (k + 1).to_string());
                assert!(!unknown.contains_key("dependencies"));
            }
        }
    }

    #[test]
    fn each_model_has_its_own_stable_guid_and_is_found_by_it() {
        let mut seen = std::collections::HashSet::new();
        for spec in crate::models::catalogue() {
            let g = guid(spec).unwrap();
            assert_eq!(g, guid(spec).unwrap());
            // {8-4-4-4-12} hexadecimal, version 5.
            let parts: Vec<&str> = g.trim_matches(|c| c == '{' || c == '}').split('-').collect();
            assert_eq!(parts.iter().map(|p| p.len()).collect::<Vec<_>>(), [8, 4, 4, 4, 12], "{g}");
            assert!(parts[2].starts_with('5'), "{g}");
            assert!(seen.insert(g.clone()), "{g} twice");
            assert_eq!(find_by_guid(&g).map(|s| s.identifier), Some(spec.identifier));
            assert!(model_description(spec).unwrap().contains(&format!("guid=\"{g}\"")));
        }
        assert!(find_by_guid("{00000000-0000-5000-8000-000000000000}").is_none());
    }

    #[test]
    fn c_names_are_upper_case_with_signs_spelt_out() {
        assert_eq!(c_name("f_c_ACT_VB_L_+X-Y"), "F_C_ACT_VB_L_PXMY");
        assert_eq!(c_name("seismometer1.x"), "SEISMOMETER1_X");
        let header = c_header(&crate::models::skyhook_feedback::SPEC).unwrap();
        assert!(header.contains("#define SKYHOOKFEEDBACK_VR_G "));
        assert!(header.starts_with("/*") && header.trim_end().ends_with("#endif /* SKYHOOKFEEDBACK_H */"));
        // No description can close a comment early: one `*/` per line, at its end.
        for line in header.lines().filter(|l| l.starts_with("#define SKYHOOKFEEDBACK_VR_")) {
            assert_eq!(line.matches("*/").count(), 1, "{line}");
        }
    }
}
