//! The FMI 3.0 modelDescription.xml of a model, from the same variable table as the FMI 2.0
//! one: the same names and value references (FMI 3.0 wants value references unique over all
//! variables, which ours already are), the same units, log categories, default experiment and
//! output dependencies. What differs is FMI 3.0's: typed elements (Float64, Int32, Boolean),
//! the choices as Enumerations of declared types, value references instead of indices in the
//! ModelStructure, and the FMI 2.0 GUID as the instantiation token, so that both descriptions
//! name the same model and one binary serves both (docs/fmi.md, "FMI 3.0").

use serde::Serialize;

use crate::fmi::logging::LOG_CATEGORIES;
use crate::fmi2::describe::{
    c_name, default_experiment, fmi_causality, fmi_variability, guid, items_text, unit_definitions,
    value_reference_defines, write_xml, CategoryXml, DefaultExperimentXml, DescribeError, LogCategoriesXml,
    UnitDefinitionsXml,
};
use crate::model::{Causality, EnumerationType, Kind, ModelSpec, Unit, Variable, VariableTable};

#[derive(Serialize)]
#[serde(rename = "fmiModelDescription")]
struct ModelDescriptionXml<'a> {
    #[serde(rename = "@fmiVersion")]
    fmi_version: &'static str,
    #[serde(rename = "@modelName")]
    model_name: &'a str,
    #[serde(rename = "@instantiationToken")]
    instantiation_token: &'a str,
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
    #[serde(rename = "CoSimulation")]
    co_simulation: CoSimulationXml<'a>,
    #[serde(rename = "UnitDefinitions")]
    unit_definitions: UnitDefinitionsXml,
    #[serde(rename = "TypeDefinitions", skip_serializing_if = "Option::is_none")]
    type_definitions: Option<TypeDefinitionsXml>,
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
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    can_handle_variable_communication_step_size: bool,
    #[serde(rename = "@canGetAndSetFMUState")]
    can_get_and_set_fmu_state: bool,
    #[serde(rename = "@canSerializeFMUState")]
    can_serialize_fmu_state: bool,
    #[serde(rename = "@hasEventMode")]
    has_event_mode: bool,
    #[serde(rename = "@providesIntermediateUpdate")]
    provides_intermediate_update: bool,
    #[serde(rename = "@canReturnEarlyAfterIntermediateUpdate")]
    can_return_early_after_intermediate_update: bool,
    #[serde(rename = "@maxOutputDerivativeOrder")]
    max_output_derivative_order: u32,
}

#[derive(Serialize)]
struct TypeDefinitionsXml {
    #[serde(rename = "EnumerationType")]
    enumerations: Vec<EnumerationTypeXml>,
}

#[derive(Serialize)]
struct EnumerationTypeXml {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@description")]
    description: &'static str,
    #[serde(rename = "Item")]
    items: Vec<ItemXml>,
}

#[derive(Serialize)]
struct ItemXml {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@value")]
    value: i32,
    #[serde(rename = "@description")]
    description: &'static str,
}

#[derive(Serialize)]
struct ModelVariablesXml {
    #[serde(rename = "$value")]
    variables: Vec<VariableXml>,
}

/// One variable: the attributes every type has, then the type's own.
#[derive(Serialize)]
struct CommonXml {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    #[serde(rename = "@description")]
    description: &'static str,
    #[serde(rename = "@causality")]
    causality: &'static str,
    #[serde(rename = "@variability")]
    variability: &'static str,
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none")]
    initial: Option<&'static str>,
}

#[derive(Serialize)]
enum VariableXml {
    Float64 {
        #[serde(flatten)]
        common: CommonXml,
        #[serde(rename = "@unit")]
        unit: &'static str,
        #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
        min: Option<f64>,
        #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
        max: Option<f64>,
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
        start: Option<f64>,
    },
    Int32 {
        #[serde(flatten)]
        common: CommonXml,
        #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
        min: Option<i32>,
        #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
        max: Option<i32>,
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
        start: Option<i32>,
    },
    Boolean {
        #[serde(flatten)]
        common: CommonXml,
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
        start: Option<bool>,
    },
    Enumeration {
        #[serde(flatten)]
        common: CommonXml,
        #[serde(rename = "@declaredType")]
        declared_type: &'static str,
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
        start: Option<i64>,
    },
}

#[derive(Serialize)]
struct ModelStructureXml {
    #[serde(rename = "Output")]
    outputs: Vec<UnknownXml>,
    #[serde(rename = "InitialUnknown")]
    initial_unknowns: Vec<UnknownXml>,
}

#[derive(Serialize)]
struct UnknownXml {
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    #[serde(rename = "@dependencies", skip_serializing_if = "Option::is_none")]
    dependencies: Option<String>,
}

fn variable_xml(v: &Variable) -> VariableXml {
    let common = CommonXml {
        name: v.name,
        value_reference: v.vr,
        description: v.description,
        causality: fmi_causality(v.causality).as_str(),
        variability: fmi_variability(v.variability).as_str(),
        initial: match v.causality {
            Causality::Parameter => Some("exact"),
            Causality::Output => Some("calculated"),
            Causality::Input => None,
        },
    };
    match v.kind {
        Kind::Real(unit) => VariableXml::Float64 { common, unit: unit.name, min: v.min, max: v.max, start: v.start },
        Kind::Integer => VariableXml::Int32 {
            common,
            min: v.min.map(|x| x as i32),
            max: v.max.map(|x| x as i32),
            start: v.start.map(|x| x as i32),
        },
        Kind::Boolean => VariableXml::Boolean { common, start: v.start.map(|x| x != 0.0) },
        Kind::Enumeration(e) => {
            VariableXml::Enumeration { common, declared_type: e.name, start: v.start.map(|x| x as i64) }
        }
    }
}

/// The value reference of the independent variable, which FMI 3.0 wants declared: the one
/// after the table's last, so that every variable keeps its FMI 2.0 reference.
pub fn time_reference(variable_count: usize) -> u32 {
    variable_count as u32
}

/// FMI 3.0's independent variable, the simulation time.
fn time_xml(table: &VariableTable) -> VariableXml {
    VariableXml::Float64 {
        common: CommonXml {
            name: "time",
            value_reference: time_reference(table.len()),
            description: "Simulation time",
            causality: "independent",
            variability: "continuous",
            initial: None,
        },
        unit: Unit::SECOND.name,
        min: None,
        max: None,
        start: None,
    }
}

/// The enumeration types the table's variables declare, each once, in order of first use.
fn enumeration_types(table: &VariableTable) -> Vec<&'static EnumerationType> {
    let mut types: Vec<&'static EnumerationType> = Vec::new();
    for v in table.variables() {
        if let Kind::Enumeration(e) = v.kind {
            if !types.iter().any(|known| known.name == e.name) {
                types.push(e);
            }
        }
    }
    types
}

fn document<'a>(spec: &'a ModelSpec, table: &VariableTable, token: &'a str) -> ModelDescriptionXml<'a> {
    let vars = table.variables();
    // The same dependency analysis as FMI 2.0's: each output on the inputs it feeds through,
    // named here by value reference.
    let outputs: Vec<UnknownXml> = vars
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| UnknownXml {
            value_reference: v.vr,
            dependencies: Some(v.depends_on.iter().map(|vr| vr.to_string()).collect::<Vec<_>>().join(" ")),
        })
        .collect();
    let initial_unknowns =
        outputs.iter().map(|o| UnknownXml { value_reference: o.value_reference, dependencies: None }).collect();
    let enumerations = enumeration_types(table);
    ModelDescriptionXml {
        fmi_version: "3.0",
        model_name: spec.identifier,
        instantiation_token: token,
        description: spec.description,
        generation_tool: format!("mvms-fmu {}", env!("CARGO_PKG_VERSION")),
        version: env!("CARGO_PKG_VERSION"),
        license: env!("CARGO_PKG_LICENSE"),
        variable_naming_convention: "flat",
        co_simulation: CoSimulationXml {
            model_identifier: spec.identifier,
            can_handle_variable_communication_step_size: true,
            can_get_and_set_fmu_state: true,
            can_serialize_fmu_state: true,
            has_event_mode: false,
            provides_intermediate_update: false,
            can_return_early_after_intermediate_update: false,
            max_output_derivative_order: 0,
        },
        unit_definitions: unit_definitions(table, &[Unit::SECOND]),
        type_definitions: (!enumerations.is_empty()).then(|| TypeDefinitionsXml {
            enumerations: enumerations
                .into_iter()
                .map(|e| EnumerationTypeXml {
                    name: e.name,
                    description: e.description,
                    items: e
                        .items
                        .iter()
                        .map(|&(name, value, description)| ItemXml { name, value, description })
                        .collect(),
                })
                .collect(),
        }),
        log_categories: LogCategoriesXml {
            categories: LOG_CATEGORIES
                .iter()
                .map(|&(name, description)| CategoryXml { name, description: description.replace("fmi2", "fmi3") })
                .collect(),
        },
        default_experiment: default_experiment(spec),
        model_variables: ModelVariablesXml {
            variables: vars.iter().map(variable_xml).chain(std::iter::once(time_xml(table))).collect(),
        },
        model_structure: ModelStructureXml { outputs, initial_unknowns },
    }
}

/// The complete FMI 3.0 modelDescription.xml of a model.
///
/// # Errors
/// [`DescribeError`] when the variable table cannot be described (as for FMI 2.0) or the XML
/// cannot be written.
pub fn model_description(spec: &ModelSpec) -> Result<String, DescribeError> {
    let token = guid(spec)?;
    let table = (spec.variables)();
    write_xml(spec, &document(spec, &table, &token))
}

/// The FMI 3.0 C header of one FMU: its identifier, its instantiation token and the value
/// reference of every variable as `<IDENTIFIER>_VR_<NAME>` (the numbers of the FMI 2.0 header,
/// which has the same names), and `<IDENTIFIER>_VR_TIME` of the independent variable. It
/// declares no types and no functions: those come from the standard fmi3Functions.h.
///
/// # Errors
/// [`DescribeError`] when two variables have the same C name or the token cannot be formed.
pub fn c_header(spec: &ModelSpec) -> Result<String, DescribeError> {
    let prefix = c_name(spec.identifier);
    let token = guid(spec)?;
    let count = (spec.variables)().len();
    let kind = |kind: &Kind| match kind {
        Kind::Real(unit) => format!("Float64, {}", unit.name),
        Kind::Integer => "Int32".into(),
        Kind::Boolean => "Boolean".into(),
        Kind::Enumeration(e) => format!("Enumeration {} through fmi3SetInt64, {}", e.name, items_text(e)),
    };
    Ok(format!(
        "/* Value references of the MVMS FMU {id} (FMI 3.0 Co-Simulation), generated from its\n   variable table; do not edit. Include it after the standard fmi3Functions.h, which\n   declares the FMI types and functions. Names: {prefix}_VR_ and the variable's name in upper\n   case, with + and - spelt P and M; the numbers are those of the FMI 2.0 header. */\n#ifndef {prefix}_FMI3_H\n#define {prefix}_FMI3_H\n\n#define {prefix}_MODEL_IDENTIFIER \"{id}\"\n#define {prefix}_INSTANTIATION_TOKEN \"{token}\"\n\n/* The independent variable */\n#define {prefix}_VR_TIME {time}u /* time (Float64, s): simulation time, read only */\n{defines}\n#endif /* {prefix}_FMI3_H */\n",
        id = spec.identifier,
        time = time_reference(count),
        defines = value_reference_defines(spec, &prefix, kind)?,
    ))
}
