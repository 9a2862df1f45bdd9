//! The subset of SSP 1.0's SystemStructureDescription that `mvms simulate` runs: one system of
//! FMU components, their connections (with the linear transformation), parameter values inline
//! or in .ssv files, the default experiment and the step size in OSP's annotation (the form
//! libcosim reads). Anything else of the standard is refused by name, never ignored.

use std::path::{Path, PathBuf};

use super::xml::{self, Element};

/// A parameter value as SSV gives it. Enumerations may name an item or give its number.
#[derive(Debug, Clone, PartialEq)]
pub enum ParameterValue {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    Enumeration(String),
}

#[derive(Debug, Clone, PartialEq)]
pub struct Component {
    pub name: String,
    /// As written in the SSD, relative to the SSD's folder (or the SSP's root).
    pub source: String,
    pub parameters: Vec<(String, ParameterValue)>,
}

/// A connection from an output to an input, with y = factor x + offset on the way.
#[derive(Debug, Clone, PartialEq)]
pub struct Connection {
    pub start_element: String,
    pub start_connector: String,
    pub end_element: String,
    pub end_connector: String,
    pub factor: f64,
    pub offset: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct SystemStructure {
    pub name: String,
    pub components: Vec<Component>,
    pub connections: Vec<Connection>,
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    pub step_size: Option<f64>,
}

/// The message of a refused or broken SSD: the file, the byte offset and the problem.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}: byte {offset}: {reason}", path.display())]
pub struct SsdError {
    pub path: PathBuf,
    pub offset: u64,
    pub reason: String,
}

struct Reader<'a> {
    path: &'a Path,
    /// Where .ssv files named by a ParameterBinding's source are read from.
    folder: &'a Path,
    /// What a source must stay inside, in messages: "SSP archive" or "SSD's folder".
    inside: &'a str,
    read_file: &'a dyn Fn(&Path) -> Result<String, String>,
}

impl Reader<'_> {
    fn error(&self, at: &Element, reason: impl Into<String>) -> SsdError {
        SsdError { path: self.path.to_path_buf(), offset: at.offset, reason: reason.into() }
    }

    fn required<'e>(&self, e: &'e Element, name: &str) -> Result<&'e str, SsdError> {
        e.attribute(name).ok_or_else(|| self.error(e, format!("<{}> has no {name} attribute", e.name)))
    }

    fn number(&self, e: &Element, name: &str) -> Result<Option<f64>, SsdError> {
        e.attribute(name)
            .map(|text| {
                text.trim()
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| self.error(e, format!("{name}=\"{text}\" is not a finite number")))
            })
            .transpose()
    }

    fn unsupported(&self, e: &Element, context: &str) -> SsdError {
        self.error(e, format!("<{}> in {context} is not supported by mvms simulate", e.name))
    }

    fn system(&self, root: &Element) -> Result<SystemStructure, SsdError> {
        if root.name != "SystemStructureDescription" {
            return Err(
                self.error(root, format!("the root element is <{}>, not <ssd:SystemStructureDescription>", root.name))
            );
        }
        let mut system = None;
        let (mut start_time, mut stop_time, mut step_size) = (None, None, None);
        for child in &root.children {
            match child.name.as_str() {
                "System" if system.is_none() => system = Some(child),
                "DefaultExperiment" => {
                    start_time = self.number(child, "startTime")?;
                    stop_time = self.number(child, "stopTime")?;
                    step_size = self.step_annotation(child)?;
                }
                "Annotations" => {}
                _ => return Err(self.unsupported(child, "the SystemStructureDescription")),
            }
        }
        let system = system.ok_or_else(|| self.error(root, "the SSD has no <ssd:System>"))?;
        let mut components: Vec<Component> = Vec::new();
        let mut named: std::collections::HashMap<String, u64> = std::collections::HashMap::new();
        let mut connections = Vec::new();
        for child in &system.children {
            match child.name.as_str() {
                "Elements" => {
                    for element in &child.children {
                        match element.name.as_str() {
                            "Component" => {
                                let component = self.component(element)?;
                                if let Some(first) = named.insert(component.name.clone(), element.offset) {
                                    return Err(self.error(element, format!(
                                        "a second component is named {} (the first at byte {first}); names must be unique",
                                        component.name
                                    )));
                                }
                                components.push(component);
                            }
                            "System" => return Err(self.error(element, "nested systems (an <ssd:System> among the elements) are not supported by mvms simulate")),
                            _ => return Err(self.unsupported(element, "the system's elements")),
                        }
                    }
                }
                "Connections" => {
                    for connection in &child.children {
                        if connection.name != "Connection" {
                            return Err(self.unsupported(connection, "the connections"));
                        }
                        connections.push(self.connection(connection)?);
                    }
                }
                "Connectors" if child.children.is_empty() => {}
                "Annotations" => {}
                _ => return Err(self.unsupported(child, "the system")),
            }
        }
        Ok(SystemStructure {
            name: self.required(system, "name")?.to_owned(),
            components,
            connections,
            start_time,
            stop_time,
            step_size,
        })
    }

    /// OSP's `<osp:FixedStepAlgorithm baseStepSize="..."/>` inside the default experiment's
    /// annotations.
    fn step_annotation(&self, experiment: &Element) -> Result<Option<f64>, SsdError> {
        let mut step = None;
        for annotations in experiment.children_named("Annotations") {
            for annotation in annotations.children_named("Annotation") {
                for algorithm in annotation.children_named("Algorithm") {
                    for fixed in algorithm.children_named("FixedStepAlgorithm") {
                        step = self.number(fixed, "baseStepSize")?;
                        if !step.is_some_and(|s| s > 0.0) {
                            return Err(self.error(fixed, "baseStepSize must be a positive number of seconds"));
                        }
                    }
                }
            }
        }
        Ok(step)
    }

    fn component(&self, e: &Element) -> Result<Component, SsdError> {
        let name = self.required(e, "name")?.to_owned();
        let source = self.required(e, "source")?.to_owned();
        if !super::archive::stays_inside(&source) {
            return Err(self.error(
                e,
                format!(
                    "component {name}: source=\"{source}\" leaves the {}; a source is a path inside it, without `..`",
                    self.inside
                ),
            ));
        }
        match e.attribute("type") {
            None | Some("application/x-fmu-sharedlibrary") => {}
            Some(other) => return Err(self.error(e, format!("component {name} has type \"{other}\"; mvms simulate runs FMUs only (application/x-fmu-sharedlibrary)"))),
        }
        if let Some(implementation) = e.attribute("implementation").filter(|i| *i != "CoSimulation" && *i != "any") {
            return Err(self.error(e, format!("component {name}: implementation \"{implementation}\" is not supported; mvms simulate runs Co-Simulation FMUs")));
        }
        let mut parameters = Vec::new();
        for child in &e.children {
            match child.name.as_str() {
                "Connectors" | "Annotations" | "ElementGeometry" => {}
                "ParameterBindings" => {
                    for binding in &child.children {
                        if binding.name != "ParameterBinding" {
                            return Err(self.unsupported(binding, &format!("component {name}'s parameter bindings")));
                        }
                        parameters.extend(self.binding(binding)?);
                    }
                }
                _ => return Err(self.unsupported(child, &format!("component {name}"))),
            }
        }
        Ok(Component { name, source, parameters })
    }

    fn binding(&self, binding: &Element) -> Result<Vec<(String, ParameterValue)>, SsdError> {
        if let Some(prefix) = binding.attribute("prefix").filter(|p| !p.is_empty()) {
            return Err(self.error(binding, format!("a parameter binding with prefix \"{prefix}\" is not supported")));
        }
        for child in &binding.children {
            if child.name == "ParameterMapping" {
                return Err(self.error(child, "<ssd:ParameterMapping> is not supported by mvms simulate"));
            }
        }
        match (binding.attribute("source"), binding.child("ParameterValues")) {
            (Some(_), Some(_)) => Err(self.error(binding, "a parameter binding gives both a source and inline values")),
            (Some(source), None) => {
                if !super::archive::stays_inside(source) {
                    return Err(self.error(binding, format!(
                        "a parameter binding's source=\"{source}\" leaves the {}; a source is a path inside it, without `..`",
                        self.inside
                    )));
                }
                let path = self.folder.join(source);
                let text =
                    (self.read_file)(&path).map_err(|reason| self.error(binding, format!("{source}: {reason}")))?;
                let root = xml::parse(&text).map_err(|e| SsdError {
                    path: path.clone(),
                    offset: e.offset,
                    reason: e.reason,
                })?;
                let ssv = Reader { path: &path, folder: self.folder, inside: self.inside, read_file: self.read_file };
                ssv.parameter_set(&root)
            }
            (None, Some(values)) => match values.child("ParameterSet") {
                Some(set) if values.children.len() == 1 => self.parameter_set(set),
                _ => Err(self.error(values, "<ssd:ParameterValues> must hold one <ssv:ParameterSet>")),
            },
            (None, None) => Ok(Vec::new()),
        }
    }

    /// An `<ssv:ParameterSet>`, inline or the root of an .ssv file.
    pub fn parameter_set(&self, set: &Element) -> Result<Vec<(String, ParameterValue)>, SsdError> {
        if set.name != "ParameterSet" {
            return Err(self.error(set, format!("<{}> is not an <ssv:ParameterSet>", set.name)));
        }
        let mut values = Vec::new();
        let mut named: std::collections::HashMap<String, u64> = std::collections::HashMap::new();
        for child in &set.children {
            match child.name.as_str() {
                "Parameters" => {
                    for parameter in &child.children {
                        if parameter.name != "Parameter" {
                            return Err(self.unsupported(parameter, "a parameter set"));
                        }
                        let (name, value) = self.parameter(parameter)?;
                        if let Some(first) = named.insert(name.clone(), parameter.offset) {
                            return Err(self.error(parameter, format!(
                                "parameter {name} is given a second time (first at byte {first}); each parameter is given once"
                            )));
                        }
                        values.push((name, value));
                    }
                }
                "Annotations" => {}
                _ => return Err(self.unsupported(child, "a parameter set")),
            }
        }
        Ok(values)
    }

    fn parameter(&self, p: &Element) -> Result<(String, ParameterValue), SsdError> {
        let name = self.required(p, "name")?.to_owned();
        let [value] = p.children.as_slice() else {
            return Err(self.error(p, format!("parameter {name} must hold exactly one value element")));
        };
        let text = self.required(value, "value")?;
        let bad = || self.error(value, format!("parameter {name}: \"{text}\" is not a valid {}", value.name));
        let parsed = match value.name.as_str() {
            "Real" => ParameterValue::Real(text.trim().parse().ok().filter(|v: &f64| v.is_finite()).ok_or_else(bad)?),
            "Integer" => ParameterValue::Integer(text.trim().parse().map_err(|_| bad())?),
            "Boolean" => ParameterValue::Boolean(match text.trim() {
                "true" | "1" => true,
                "false" | "0" => false,
                _ => return Err(bad()),
            }),
            "Enumeration" => ParameterValue::Enumeration(text.to_owned()),
            other => {
                return Err(self.error(value, format!("parameter {name}: values of type {other} are not supported")))
            }
        };
        Ok((name, parsed))
    }

    fn connection(&self, c: &Element) -> Result<Connection, SsdError> {
        let mut connection = Connection {
            start_element: self.required(c, "startElement")?.to_owned(),
            start_connector: self.required(c, "startConnector")?.to_owned(),
            end_element: self.required(c, "endElement")?.to_owned(),
            end_connector: self.required(c, "endConnector")?.to_owned(),
            factor: 1.0,
            offset: 0.0,
        };
        if c.attribute("suppressUnitConversion").is_some() {
            return Err(self.error(c, "suppressUnitConversion is not supported (mvms simulate converts no units)"));
        }
        for child in &c.children {
            match child.name.as_str() {
                "LinearTransformation" => {
                    connection.factor = self.number(child, "factor")?.unwrap_or(1.0);
                    connection.offset = self.number(child, "offset")?.unwrap_or(0.0);
                }
                "Annotations" | "ConnectionGeometry" => {}
                _ => return Err(self.unsupported(child, "a connection")),
            }
        }
        Ok(connection)
    }
}

impl SystemStructure {
    /// Reads an SSD from its text; `path` names it in messages, `folder` is where the .ssv
    /// files it names are found, through `read_file` (a file system or an SSP archive).
    pub fn parse(
        text: &str,
        path: &Path,
        folder: &Path,
        read_file: &dyn Fn(&Path) -> Result<String, String>,
    ) -> Result<Self, SsdError> {
        let root =
            xml::parse(text).map_err(|e| SsdError { path: path.to_path_buf(), offset: e.offset, reason: e.reason })?;
        let inside = if path.parent().is_some_and(|p| p.extension().is_some_and(|e| e.eq_ignore_ascii_case("ssp"))) {
            "SSP archive"
        } else {
            "SSD's folder"
        };
        Reader { path, folder, inside, read_file }.system(&root)
    }
}

/// Reads a system's text file (an .ssd or .ssv): a regular file, at most
/// [`super::archive::MAX_TEXT_BYTES`].
pub fn read_text(path: &Path) -> Result<String, String> {
    mvms_files::bounded::read_text(path, super::archive::MAX_TEXT_BYTES).map_err(|e| e.to_string())
}

/// Reads an .ssv file (a parameter set) on its own, for `--parameter-set`.
pub fn read_parameter_set(path: &Path) -> Result<Vec<(String, ParameterValue)>, SsdError> {
    let text = read_text(path).map_err(|reason| SsdError { path: path.to_path_buf(), offset: 0, reason })?;
    parse_parameter_set(&text, path)
}

/// Reads an .ssv file's text; `path` names it in messages.
pub fn parse_parameter_set(text: &str, path: &Path) -> Result<Vec<(String, ParameterValue)>, SsdError> {
    let root =
        xml::parse(text).map_err(|e| SsdError { path: path.to_path_buf(), offset: e.offset, reason: e.reason })?;
    let folder = path.parent().unwrap_or(Path::new("."));
    Reader { path, folder, inside: "parameter set's folder", read_file: &read_text }.parameter_set(&root)
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEAD: &str = r#"<ssd:SystemStructureDescription version="1.0" name="s"
        xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
        xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"
        xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon">"#;

    fn parse(body: &str) -> Result<SystemStructure, SsdError> {
        let text = format!("{HEAD}{body}</ssd:SystemStructureDescription>");
        let files = |p: &Path| {
            if p.ends_with("p.ssv") {
                Ok(r#"<ssv:ParameterSet xmlns:ssv="x" version="1.0" name="p"><ssv:Parameters>
                      <ssv:Parameter name="k"><ssv:Integer value="7"/></ssv:Parameter></ssv:Parameters></ssv:ParameterSet>"#
                    .to_string())
            } else {
                Err("no such file".to_string())
            }
        };
        SystemStructure::parse(&text, Path::new("t.ssd"), Path::new("."), &files)
    }

    #[test]
    fn components_connections_parameters_and_experiment() {
        let s = parse(
            r#"<ssd:System name="loop"><ssd:Elements>
                 <ssd:Component name="a" source="resources/A.fmu"><ssd:ParameterBindings>
                   <ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet version="1.0" name="x"><ssv:Parameters>
                     <ssv:Parameter name="g"><ssv:Real value="2.5"/></ssv:Parameter>
                     <ssv:Parameter name="mode"><ssv:Enumeration value="voltage"/></ssv:Parameter>
                     <ssv:Parameter name="on"><ssv:Boolean value="true"/></ssv:Parameter>
                   </ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding>
                   <ssd:ParameterBinding source="p.ssv"/>
                 </ssd:ParameterBindings></ssd:Component>
                 <ssd:Component name="b" source="B.fmu"/>
               </ssd:Elements><ssd:Connections>
                 <ssd:Connection startElement="a" startConnector="y" endElement="b" endConnector="u">
                   <ssc:LinearTransformation factor="2" offset="-1"/></ssd:Connection>
               </ssd:Connections></ssd:System>
               <ssd:DefaultExperiment startTime="0" stopTime="5"><ssd:Annotations><ssc:Annotation type="com.opensimulationplatform">
                 <osp:Algorithm xmlns:osp="o"><osp:FixedStepAlgorithm baseStepSize="0.001"/></osp:Algorithm>
               </ssc:Annotation></ssd:Annotations></ssd:DefaultExperiment>"#,
        )
        .unwrap();
        assert_eq!(s.name, "loop");
        assert_eq!(s.components[0].parameters.len(), 4);
        assert_eq!(s.components[0].parameters[1], ("mode".into(), ParameterValue::Enumeration("voltage".into())));
        assert_eq!(s.components[0].parameters[3], ("k".into(), ParameterValue::Integer(7)));
        assert_eq!((s.connections[0].factor, s.connections[0].offset), (2.0, -1.0));
        assert_eq!((s.start_time, s.stop_time, s.step_size), (Some(0.0), Some(5.0), Some(0.001)));
    }

    #[test]
    fn what_is_not_supported_is_refused_by_name() {
        let refused = |body: &str, words: &str| {
            let e = parse(body).unwrap_err().to_string();
            assert!(e.contains(words), "{e}");
        };
        refused(
            r#"<ssd:System name="s"><ssd:Elements><ssd:System name="inner"/></ssd:Elements></ssd:System>"#,
            "nested systems",
        );
        refused(
            r#"<ssd:System name="s"><ssd:Elements><ssd:SignalDictionaryReference name="d"/></ssd:Elements></ssd:System>"#,
            "<SignalDictionaryReference>",
        );
        refused(
            r#"<ssd:System name="s"><ssd:Connections><ssd:Connection startElement="a" startConnector="y" endElement="b" endConnector="u"><ssc:MapTransformation/></ssd:Connection></ssd:Connections></ssd:System>"#,
            "<MapTransformation> in a connection",
        );
        refused(
            r#"<ssd:System name="s"><ssd:Elements><ssd:Component name="c" source="x.ssp" type="application/x-ssp-package"/></ssd:Elements></ssd:System>"#,
            "runs FMUs only",
        );
        refused(
            r#"<ssd:System name="s"><ssd:Elements><ssd:Component name="c" source="c.fmu"><ssd:ParameterBindings><ssd:ParameterBinding source="missing.ssv"/></ssd:ParameterBindings></ssd:Component></ssd:Elements></ssd:System>"#,
            "missing.ssv: no such file",
        );
        refused(
            r#"<ssd:System name="s"/><ssd:DefaultExperiment stopTime="NaN"/>"#,
            "stopTime=\"NaN\" is not a finite number",
        );
        refused(r#"<ssd:Units/>"#, "<Units> in the SystemStructureDescription");
    }

    #[test]
    fn names_must_be_unique_and_sources_stay_inside() {
        let refused = |body: &str, words: &str| {
            let e = parse(body).unwrap_err().to_string();
            assert!(e.contains(words), "{e}");
        };
        refused(
            r#"<ssd:System name="s"><ssd:Elements><ssd:Component name="a" source="A.fmu"/><ssd:Component name="a" source="B.fmu"/></ssd:Elements></ssd:System>"#,
            "a second component is named a",
        );
        for source in ["../A.fmu", "/abs/A.fmu", "file:///A.fmu", "x/../../A.fmu", "C:/A.fmu"] {
            refused(
                &format!(
                    r#"<ssd:System name="s"><ssd:Elements><ssd:Component name="a" source="{source}"/></ssd:Elements></ssd:System>"#
                ),
                &format!("source=\"{source}\" leaves the SSD's folder"),
            );
        }
        refused(
            r#"<ssd:System name="s"><ssd:Elements><ssd:Component name="c" source="c.fmu"><ssd:ParameterBindings><ssd:ParameterBinding source="../p.ssv"/></ssd:ParameterBindings></ssd:Component></ssd:Elements></ssd:System>"#,
            "a parameter binding's source=\"../p.ssv\" leaves",
        );
        refused(
            r#"<ssd:System name="s"><ssd:Elements><ssd:Component name="c" source="c.fmu"><ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet version="1.0" name="x"><ssv:Parameters>
                 <ssv:Parameter name="g"><ssv:Real value="1"/></ssv:Parameter><ssv:Parameter name="g"><ssv:Real value="2"/></ssv:Parameter>
               </ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings></ssd:Component></ssd:Elements></ssd:System>"#,
            "parameter g is given a second time",
        );
    }
}
