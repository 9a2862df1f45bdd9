//! What the master reads of a modelDescription.xml, FMI 2.0 or FMI 3.0, into one form: the
//! variables under the FMI 2.0 vocabulary of `fmi2-schema` (an FMI 3.0 Float64 is a Real, an
//! Int32 an Integer), with the variables the master cannot move kept by name with the reason,
//! so that a connection to one is refused with it (docs/simulate.md, "FMI 3.0 FMUs").

use std::collections::HashMap;
use std::fmt;

use crate::xml::{self, Element};
use fmi2_schema::{Causality, ValueType, Variability};
use fmi3_schema::VariableType;

/// The standard an FMU was exported under, which decides the functions the master calls.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Standard {
    Fmi2,
    Fmi3,
}

impl fmt::Display for Standard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Standard::Fmi2 => "FMI 2.0",
            Standard::Fmi3 => "FMI 3.0",
        })
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct ScalarVariable {
    pub name: String,
    pub value_reference: u32,
    pub causality: Causality,
    pub variability: Variability,
    /// Strings are read from the description but never connected or set.
    pub value_type: ValueType,
    /// The type definition of an Enumeration (a SimpleType in FMI 2.0, an EnumerationType in
    /// FMI 3.0).
    pub declared_type: Option<String>,
    /// For an output: the positions (in `variables`) of the inputs it depends on directly,
    /// from ModelStructure; `None` where the FMU does not say (then it may depend on all).
    pub depends_on: Option<Vec<usize>>,
}

/// Why the master does not set a variable (`--set`, a parameter set, a campaign's factor).
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum NotSettable {
    /// Only parameters and inputs are set (FMI 2.0 section 2.2.7, FMI 3.0 section 2.4.7.4).
    #[error("is {0}: only parameters and inputs can be set")]
    Causality(Causality),
    /// A connection sets it at every communication point, over any value given.
    #[error("is a connected input: the connection sets it")]
    ConnectedInput,
    /// This master neither connects nor sets String variables.
    #[error("is a String variable, which this master does not set")]
    String,
}

impl ScalarVariable {
    /// Whether the master sets this variable, `connected` saying whether a connection of the
    /// system ends on it.
    ///
    /// # Errors
    /// [`NotSettable`] names the reason: a causality other than parameter or input, a
    /// connected input, or a String.
    pub fn settable(&self, connected: bool) -> Result<(), NotSettable> {
        if !self.causality.is_settable() {
            return Err(NotSettable::Causality(self.causality));
        }
        if connected && self.causality == Causality::Input {
            return Err(NotSettable::ConnectedInput);
        }
        if self.value_type == ValueType::String {
            return Err(NotSettable::String);
        }
        Ok(())
    }
}

/// What the master needs of a modelDescription.xml.
#[derive(Debug, Clone)]
pub struct ModelDescription {
    pub standard: Standard,
    pub model_name: String,
    /// The FMI 2.0 GUID or the FMI 3.0 instantiation token: what instantiation passes back,
    /// and what a campaign records to name the FMU it ran.
    pub guid: String,
    pub model_identifier: String,
    pub instantiate_once: bool,
    pub variables: Vec<ScalarVariable>,
    /// The items (name, value) of each Enumeration type.
    pub enumerations: HashMap<String, Vec<(String, i32)>>,
    /// The position of each variable in `variables`, by name (names are unique).
    by_name: HashMap<String, usize>,
    /// The variables the master cannot move (an FMI 3.0 array, a type other than Float64,
    /// Int32, Boolean, Enumeration or String, a structural parameter), by name, with the reason.
    unsupported: HashMap<String, String>,
}

impl ModelDescription {
    /// Reads what the master needs of an FMI 2.0 or FMI 3.0 modelDescription.xml.
    ///
    /// # Errors
    /// Text naming the byte offset and the problem: not an FMI 2.0 or 3.0 Co-Simulation
    /// description, a missing or malformed attribute, an unknown causality, variability or type,
    /// two variables of one name, a ModelStructure entry that is no variable's, or a
    /// modelIdentifier that is not a plain file name (it names the binary that is loaded).
    ///
    /// ```
    /// use fmi2_schema::Causality;
    /// use mvms_cosim::fmu::{ModelDescription, NotSettable};
    /// let d = ModelDescription::parse(r#"<fmiModelDescription fmiVersion="2.0" modelName="m" guid="{1}">
    ///     <CoSimulation modelIdentifier="m"/><ModelVariables>
    ///     <ScalarVariable name="k" valueReference="0" causality="parameter"><Real start="1"/></ScalarVariable>
    ///     <ScalarVariable name="y" valueReference="1" causality="output"><Real/></ScalarVariable>
    ///     </ModelVariables></fmiModelDescription>"#).unwrap();
    /// assert_eq!(d.variable("k").unwrap().settable(false), Ok(()));
    /// assert_eq!(d.variable("y").unwrap().settable(false), Err(NotSettable::Causality(Causality::Output)));
    /// ```
    pub fn parse(text: &str) -> Result<Self, String> {
        let root = xml::parse(text).map_err(|e| e.to_string())?;
        if root.name != "fmiModelDescription" {
            return Err(format!("the root element is <{}>, not <fmiModelDescription>", root.name));
        }
        let standard = match root.attribute("fmiVersion") {
            Some("2.0") => Standard::Fmi2,
            // FMI 3.0 versions its releases 3.0, 3.0.1, 3.0.2; all are read alike.
            Some(v) if v == "3.0" || v.starts_with("3.0.") => Standard::Fmi3,
            other => return Err(format!("fmiVersion is {other:?}; this master runs FMI 2.0 and FMI 3.0 FMUs")),
        };
        let co_simulation = root.child("CoSimulation").ok_or(
            "the FMU has no <CoSimulation> element: it is a Model Exchange (or Scheduled Execution) FMU, \
             which this master does not run",
        )?;
        let model_identifier = required(co_simulation, "modelIdentifier")?;
        // The identifier names the binary that is loaded: a path in it would load a library
        // from outside the FMU.
        if !crate::archive::is_plain_file_name(&model_identifier) {
            return Err(format!(
                "byte {}: modelIdentifier {model_identifier:?} is not a plain file name",
                co_simulation.offset
            ));
        }
        let mut description = ModelDescription {
            standard,
            model_name: required(&root, "modelName")?,
            guid: required(&root, if standard == Standard::Fmi2 { "guid" } else { "instantiationToken" })?,
            model_identifier,
            instantiate_once: co_simulation.attribute("canBeInstantiatedOnlyOncePerProcess") == Some("true"),
            variables: Vec::new(),
            enumerations: HashMap::new(),
            by_name: HashMap::new(),
            unsupported: HashMap::new(),
        };
        match standard {
            Standard::Fmi2 => description.read_fmi2(&root)?,
            Standard::Fmi3 => description.read_fmi3(&root)?,
        }
        Ok(description)
    }

    /// TypeDefinitions, ModelVariables and ModelStructure of FMI 2.0 (sections 2.2.3, 2.2.7, 2.2.8).
    fn read_fmi2(&mut self, root: &Element) -> Result<(), String> {
        for simple_type in root.child("TypeDefinitions").into_iter().flat_map(|t| t.children_named("SimpleType")) {
            if let Some(enumeration) = simple_type.child("Enumeration") {
                self.enumerations.insert(required(simple_type, "name")?, items(enumeration)?);
            }
        }
        for v in root.child("ModelVariables").into_iter().flat_map(|m| m.children_named("ScalarVariable")) {
            let (value_type, declared_type) = match v.children.first() {
                Some(t) => {
                    let value_type = t
                        .name
                        .parse::<ValueType>()
                        .map_err(|_| format!("byte {}: unknown variable type <{}>", t.offset, t.name))?;
                    (value_type, t.attribute("declaredType").map(str::to_owned))
                }
                None => return Err(format!("byte {}: a ScalarVariable without a type element", v.offset)),
            };
            let variable = ScalarVariable {
                name: required(v, "name")?,
                value_reference: value_reference(v)?,
                causality: optional_attribute(v, "causality", Causality::DEFAULT)?,
                variability: optional_attribute(v, "variability", Variability::DEFAULT)?,
                value_type,
                declared_type,
                depends_on: None,
            };
            self.add(v, variable)?;
        }
        let outputs = root.child("ModelStructure").and_then(|m| m.child("Outputs"));
        let count = self.variables.len();
        for unknown in outputs.into_iter().flat_map(|o| o.children_named("Unknown")) {
            // FMI 2.0 names variables by their 1-based position in ModelVariables.
            let position = |text: &str| {
                text.parse::<usize>().ok().filter(|&k| k >= 1 && k <= count).map(|k| k - 1).ok_or_else(|| {
                    format!("byte {}: ModelStructure index {text:?} is not a variable's", unknown.offset)
                })
            };
            let output = position(&required(unknown, "index")?)?;
            if let Some(list) = unknown.attribute("dependencies") {
                self.variables[output].depends_on =
                    Some(list.split_whitespace().map(position).collect::<Result<_, _>>()?);
            }
        }
        Ok(())
    }

    /// TypeDefinitions, ModelVariables and ModelStructure of FMI 3.0 (sections 2.4.6, 2.4.7,
    /// 2.4.8): each variable's element is its type; ModelStructure names variables by value
    /// reference.
    fn read_fmi3(&mut self, root: &Element) -> Result<(), String> {
        for definition in root.child("TypeDefinitions").into_iter().flat_map(|t| t.children_named("EnumerationType")) {
            self.enumerations.insert(required(definition, "name")?, items(definition)?);
        }
        // The positions in `variables` of each variable and its aliases (pushed one after the
        // other), by value reference.
        let mut by_reference: HashMap<u32, std::ops::Range<usize>> = HashMap::new();
        let mut unsupported_references = std::collections::HashSet::new();
        for v in root.child("ModelVariables").into_iter().flat_map(|m| m.children.iter()) {
            let Some(variable_type) = VariableType::from_element(&v.name) else {
                return Err(format!("byte {}: unknown variable type <{}>", v.offset, v.name));
            };
            let name = required(v, "name")?;
            let vr = value_reference(v)?;
            let causality_text = v.attribute("causality").unwrap_or("local");
            let unsupported = if v.child("Dimension").is_some() {
                Some(format!("is an array ({variable_type}), which this master does not move"))
            } else if causality_text == "structuralParameter" {
                Some("is a structural parameter, set only in configuration mode, which this master does not use".into())
            } else {
                match variable_type {
                    VariableType::Float64
                    | VariableType::Int32
                    | VariableType::Boolean
                    | VariableType::Enumeration
                    | VariableType::String => None,
                    other => Some(format!("is {other}, a type this master does not move")),
                }
            };
            if let Some(reason) = unsupported {
                unsupported_references.insert(vr);
                for alias in [name].into_iter().chain(aliases(v)?) {
                    self.claim(v, &alias, vr)?;
                    self.unsupported.insert(alias, reason.clone());
                }
                continue;
            }
            let causality = match causality_text {
                "parameter" => Causality::Parameter,
                "calculatedParameter" => Causality::CalculatedParameter,
                "input" => Causality::Input,
                "output" => Causality::Output,
                "local" => Causality::Local,
                "independent" => Causality::Independent,
                other => return Err(format!("byte {}: {other:?} is not an FMI 3.0 causality", v.offset)),
            };
            // FMI 3.0 section 2.4.7.4: a variable without the attribute is continuous if it is
            // a float, discrete otherwise.
            let variability = match v.attribute("variability") {
                None if variable_type == VariableType::Float64 => Variability::Continuous,
                None => Variability::Discrete,
                Some(text) => {
                    text.parse().map_err(|_| format!("byte {}: {text:?} is not an FMI 3.0 variability", v.offset))?
                }
            };
            let value_type = match variable_type {
                VariableType::Float64 => ValueType::Real,
                VariableType::Int32 => ValueType::Integer,
                VariableType::Boolean => ValueType::Boolean,
                VariableType::Enumeration => ValueType::Enumeration,
                _ => ValueType::String,
            };
            let variable = ScalarVariable {
                name,
                value_reference: vr,
                causality,
                variability,
                value_type,
                declared_type: v.attribute("declaredType").map(str::to_owned),
                depends_on: None,
            };
            if by_reference.contains_key(&vr) {
                return Err(format!(
                    "byte {}: a second variable has value reference {vr}; FMI 3.0 makes them unique",
                    v.offset
                ));
            }
            // An alias is another name of the same variable (section 2.4.7.5).
            let (first, names) = (self.variables.len(), aliases(v)?);
            self.add(v, variable.clone())?;
            for alias in names {
                self.add(v, ScalarVariable { name: alias, ..variable.clone() })?;
            }
            by_reference.insert(vr, first..self.variables.len());
        }
        for output in root.child("ModelStructure").into_iter().flat_map(|m| m.children_named("Output")) {
            let position = |text: &str| -> Result<Option<std::ops::Range<usize>>, String> {
                let vr = text.parse::<u32>().ok();
                match vr.and_then(|vr| by_reference.get(&vr)) {
                    Some(positions) => Ok(Some(positions.clone())),
                    // A dependency on a variable the master does not move is one it cannot
                    // connect either: there is nothing to order.
                    None if vr.is_some_and(|vr| unsupported_references.contains(&vr)) => Ok(None),
                    None => Err(format!(
                        "byte {}: ModelStructure value reference {text:?} is not a variable's",
                        output.offset
                    )),
                }
            };
            let Some(names) = position(&required(output, "valueReference")?)? else { continue };
            if let Some(list) = output.attribute("dependencies") {
                // Each input once, under its own name (the first of its positions).
                let mut inputs = Vec::new();
                for text in list.split_whitespace() {
                    inputs.extend(position(text)?.map(|input| input.start));
                }
                // The output under each of its names.
                for variable in &mut self.variables[names] {
                    variable.depends_on = Some(inputs.clone());
                }
            }
        }
        Ok(())
    }

    /// Refuses `name` (of the variable `vr` in `element`) if a variable or an alias, movable or
    /// not, already has it.
    fn claim(&self, element: &Element, name: &str, vr: u32) -> Result<(), String> {
        let taken = match self.by_name.get(name) {
            Some(&first) => format!(" (value references {} and {vr})", self.variables[first].value_reference),
            None if self.unsupported.contains_key(name) => String::new(),
            None => return Ok(()),
        };
        Err(format!("byte {}: a second variable is named {name:?}{taken}; names must be unique", element.offset))
    }

    fn add(&mut self, element: &Element, variable: ScalarVariable) -> Result<(), String> {
        self.claim(element, &variable.name, variable.value_reference)?;
        self.by_name.insert(variable.name.clone(), self.variables.len());
        self.variables.push(variable);
        Ok(())
    }

    pub fn variable(&self, name: &str) -> Option<&ScalarVariable> {
        self.position(name).map(|k| &self.variables[k])
    }

    /// The position of the variable `name` in `variables`.
    pub fn position(&self, name: &str) -> Option<usize> {
        self.by_name.get(name).copied()
    }

    /// Why the master does not move the variable `name` of the description, if that is so.
    pub fn unsupported(&self, name: &str) -> Option<&str> {
        self.unsupported.get(name).map(String::as_str)
    }

    /// The items of an Enumeration variable's type.
    pub fn items_of(&self, variable: &ScalarVariable) -> &[(String, i32)] {
        variable.declared_type.as_ref().and_then(|t| self.enumerations.get(t)).map(Vec::as_slice).unwrap_or(&[])
    }
}

fn required(element: &Element, name: &str) -> Result<String, String> {
    element
        .attribute(name)
        .map(str::to_owned)
        .ok_or_else(|| format!("byte {}: <{}> has no {name}", element.offset, element.name))
}

fn value_reference(v: &Element) -> Result<u32, String> {
    let text = required(v, "valueReference")?;
    text.parse().map_err(|_| format!("byte {}: valueReference {text:?} is not an unsigned integer", v.offset))
}

/// The items of an enumeration type; FMI 3.0 allows 64-bit values, this master 32-bit ones.
fn items(enumeration: &Element) -> Result<Vec<(String, i32)>, String> {
    let mut items = Vec::new();
    for item in enumeration.children_named("Item") {
        let value = required(item, "value")?;
        let value = value.parse().map_err(|_| {
            format!("byte {}: item value {value:?} is not an integer this master can pass (32 bits)", item.offset)
        })?;
        items.push((required(item, "name")?, value));
    }
    Ok(items)
}

/// The names of an FMI 3.0 variable's `<Alias>` elements.
fn aliases(v: &Element) -> Result<Vec<String>, String> {
    v.children_named("Alias").map(|a| required(a, "name")).collect()
}

/// The value of an optional enumerated attribute of `element`, or `default` where it is absent.
fn optional_attribute<T: std::str::FromStr<Err = fmi2_schema::UnknownName>>(
    element: &Element,
    name: &str,
    default: T,
) -> Result<T, String> {
    match element.attribute(name) {
        None => Ok(default),
        Some(text) => text.parse().map_err(|e| format!("byte {}: {e}", element.offset)),
    }
}
