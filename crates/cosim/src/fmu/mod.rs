//! An imported FMI 2.0 Co-Simulation FMU: unpacked into a temporary folder (removed when the
//! last instance is dropped), its modelDescription.xml read, its shared library loaded with
//! `libloading` and called through the C types of `fmi2_schema::types`, which the FMUs export
//! with, so the exporter and the importer share one definition of the ABI.

#![allow(non_upper_case_globals)] // the FMI status constants keep the standard's spelling

use std::collections::HashMap;
use std::ffi::{c_char, CStr, CString};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use super::scratch::ScratchFolder;
use super::xml::{self, Element};
use super::{archive, CosimError};
use fmi2_schema::types::*;
use fmi2_schema::{Causality, ValueType, Variability};

#[derive(Debug, Clone, PartialEq)]
pub struct ScalarVariable {
    pub name: String,
    pub value_reference: fmi2ValueReference,
    pub causality: Causality,
    pub variability: Variability,
    /// Strings are read from the description but never connected or set.
    pub value_type: ValueType,
    /// The SimpleType of an Enumeration.
    pub declared_type: Option<String>,
    /// For an output: the positions (in `variables`) of the inputs it depends on directly,
    /// from ModelStructure; `None` where the FMU does not say (then it may depend on all).
    pub depends_on: Option<Vec<usize>>,
}

/// Why the master does not set a variable (`--set`, a parameter set, a campaign's factor).
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum NotSettable {
    /// Only parameters and inputs are set (FMI 2.0 section 2.2.7).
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
    pub model_name: String,
    pub guid: String,
    pub model_identifier: String,
    pub instantiate_once: bool,
    pub variables: Vec<ScalarVariable>,
    /// The items (name, value) of each Enumeration type.
    pub enumerations: HashMap<String, Vec<(String, i32)>>,
    /// The position of each variable in `variables`, by name (names are unique).
    by_name: HashMap<String, usize>,
}

impl ModelDescription {
    /// Reads what the master needs of a modelDescription.xml.
    ///
    /// # Errors
    /// Text naming the byte offset and the problem: not an FMI 2.0 Co-Simulation description,
    /// a missing or malformed attribute, an unknown causality, variability or type, two
    /// variables of one name, a ModelStructure index that is no variable's, or a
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
        if root.attribute("fmiVersion") != Some("2.0") {
            return Err(format!("fmiVersion is {:?}; this master runs FMI 2.0 FMUs", root.attribute("fmiVersion")));
        }
        let required = |e: &Element, name: &str| {
            e.attribute(name).map(str::to_owned).ok_or_else(|| format!("byte {}: <{}> has no {name}", e.offset, e.name))
        };
        let co_simulation = root.child("CoSimulation").ok_or(
            "the FMU has no <CoSimulation> element: it is a Model Exchange FMU, which this master does not run",
        )?;
        let mut enumerations = HashMap::new();
        for simple_type in root.child("TypeDefinitions").into_iter().flat_map(|t| t.children_named("SimpleType")) {
            if let Some(enumeration) = simple_type.child("Enumeration") {
                let mut items = Vec::new();
                for item in enumeration.children_named("Item") {
                    let value = required(item, "value")?;
                    let value = value
                        .parse()
                        .map_err(|_| format!("byte {}: item value {value:?} is not an integer", item.offset))?;
                    items.push((required(item, "name")?, value));
                }
                enumerations.insert(required(simple_type, "name")?, items);
            }
        }
        let mut variables = Vec::new();
        let mut by_name = HashMap::new();
        for v in root.child("ModelVariables").into_iter().flat_map(|m| m.children_named("ScalarVariable")) {
            let value_reference = required(v, "valueReference")?;
            let value_reference = value_reference.parse().map_err(|_| {
                format!("byte {}: valueReference {value_reference:?} is not an unsigned integer", v.offset)
            })?;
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
            let name = required(v, "name")?;
            if let Some(&first) = by_name.get(&name) {
                let first: &ScalarVariable = &variables[first];
                return Err(format!(
                    "byte {}: a second variable is named {name:?} (value references {} and {value_reference}); \
                     names must be unique",
                    v.offset, first.value_reference
                ));
            }
            by_name.insert(name.clone(), variables.len());
            variables.push(ScalarVariable {
                name,
                value_reference,
                causality: optional_attribute(v, "causality", Causality::DEFAULT)?,
                variability: optional_attribute(v, "variability", Variability::DEFAULT)?,
                value_type,
                declared_type,
                depends_on: None,
            });
        }
        let outputs = root.child("ModelStructure").and_then(|m| m.child("Outputs"));
        for unknown in outputs.into_iter().flat_map(|o| o.children_named("Unknown")) {
            let position = |text: &str| {
                text.parse::<usize>().ok().filter(|&k| k >= 1 && k <= variables.len()).map(|k| k - 1).ok_or_else(|| {
                    format!("byte {}: ModelStructure index {text:?} is not a variable's", unknown.offset)
                })
            };
            let output = position(&required(unknown, "index")?)?;
            if let Some(list) = unknown.attribute("dependencies") {
                variables[output].depends_on = Some(list.split_whitespace().map(position).collect::<Result<_, _>>()?);
            }
        }
        let model_identifier = required(co_simulation, "modelIdentifier")?;
        // The identifier names the binary that is loaded: a path in it would load a library
        // from outside the FMU.
        if !super::archive::is_plain_file_name(&model_identifier) {
            return Err(format!(
                "byte {}: modelIdentifier {model_identifier:?} is not a plain file name",
                co_simulation.offset
            ));
        }
        Ok(ModelDescription {
            model_name: required(&root, "modelName")?,
            guid: required(&root, "guid")?,
            model_identifier,
            instantiate_once: co_simulation.attribute("canBeInstantiatedOnlyOncePerProcess") == Some("true"),
            variables,
            enumerations,
            by_name,
        })
    }

    pub fn variable(&self, name: &str) -> Option<&ScalarVariable> {
        self.position(name).map(|k| &self.variables[k])
    }

    /// The position of the variable `name` in `variables`.
    pub fn position(&self, name: &str) -> Option<usize> {
        self.by_name.get(name).copied()
    }

    /// The items of an Enumeration variable's type.
    pub fn items_of(&self, variable: &ScalarVariable) -> &[(String, i32)] {
        variable.declared_type.as_ref().and_then(|t| self.enumerations.get(t)).map(Vec::as_slice).unwrap_or(&[])
    }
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

/// The entry points the master calls, copied out of the loaded library.
struct Api {
    instantiate: fmi2InstantiateTYPE,
    free_instance: fmi2FreeInstanceTYPE,
    setup_experiment: fmi2SetupExperimentTYPE,
    enter_initialization_mode: fmi2EnterInitializationModeTYPE,
    exit_initialization_mode: fmi2ExitInitializationModeTYPE,
    terminate: fmi2TerminateTYPE,
    get_real: fmi2GetRealTYPE,
    get_integer: fmi2GetIntegerTYPE,
    get_boolean: fmi2GetBooleanTYPE,
    set_real: fmi2SetRealTYPE,
    set_integer: fmi2SetIntegerTYPE,
    set_boolean: fmi2SetBooleanTYPE,
    do_step: fmi2DoStepTYPE,
}

/// An unpacked and loaded FMU. Instances hold it through an `Arc`, so the library stays loaded
/// and the folder stays on disk while any instance lives.
pub struct Fmu {
    pub path: PathBuf,
    pub description: ModelDescription,
    api: Api,
    // Field order matters: the library is unloaded before its folder is removed.
    _library: libloading::Library,
    folder: ScratchFolder,
    instances: Mutex<usize>,
}

/// The modelDescription.xml of an FMU file, read without unpacking or loading anything else
/// (what a campaign checks its names against).
///
/// # Errors
/// [`CosimError::Fmu`] for a file that is not a zip archive within the limits, has no
/// modelDescription.xml, or whose description is not FMI 2.0 Co-Simulation as the schema reads it.
pub fn read_description(path: &Path) -> Result<ModelDescription, CosimError> {
    let fail = |reason: String| CosimError::Fmu { path: path.to_path_buf(), reason };
    let bytes =
        archive::read_entry(path, "modelDescription.xml", archive::MAX_TEXT_BYTES, archive::FMU).map_err(fail)?;
    let text = String::from_utf8(bytes).map_err(|_| fail("modelDescription.xml is not UTF-8 text".into()))?;
    ModelDescription::parse(&text).map_err(|e| fail(format!("modelDescription.xml: {e}")))
}

impl Fmu {
    /// Unpacks the FMU into a scratch folder and loads its binary for this platform.
    ///
    /// # Errors
    /// [`CosimError::Fmu`] naming the FMU for an archive that cannot be unpacked, a description
    /// that cannot be read, no binary for this platform, a library that cannot be loaded or that
    /// lacks an FMI 2.0 function.
    pub fn load(path: &Path) -> Result<Arc<Fmu>, CosimError> {
        let fail = |reason: String| CosimError::Fmu { path: path.to_path_buf(), reason };
        // The description first, from the archive: an FMU that cannot run is refused before it
        // is unpacked, and the unpacked copy is the same entry.
        let description = read_description(path)?;
        let folder =
            ScratchFolder::new("mvms-fmu-").map_err(|e| fail(format!("cannot make a temporary folder: {e}")))?;
        archive::unpack(path, folder.path(), archive::FMU).map_err(fail)?;
        let binary = folder.path().join("binaries").join(platform_folder()).join(format!(
            "{}{}",
            description.model_identifier,
            std::env::consts::DLL_SUFFIX
        ));
        if !binary.is_file() {
            return Err(fail(format!("it has no binary for this platform ({})", relative(folder.path(), &binary))));
        }
        // SAFETY: loading runs the library's initialisers; an FMU is code the user chose to run.
        let library = unsafe { libloading::Library::new(&binary) }
            .map_err(|e| fail(format!("cannot load {}: {e}", relative(folder.path(), &binary))))?;
        macro_rules! symbol {
            ($name:literal) => {
                // SAFETY: the symbol's type is the one fmi2FunctionTypes.h gives it.
                *unsafe { library.get(concat!($name, "\0").as_bytes()) }
                    .map_err(|_| fail(format!("its binary does not export {}", $name)))?
            };
        }
        let api = Api {
            instantiate: symbol!("fmi2Instantiate"),
            free_instance: symbol!("fmi2FreeInstance"),
            setup_experiment: symbol!("fmi2SetupExperiment"),
            enter_initialization_mode: symbol!("fmi2EnterInitializationMode"),
            exit_initialization_mode: symbol!("fmi2ExitInitializationMode"),
            terminate: symbol!("fmi2Terminate"),
            get_real: symbol!("fmi2GetReal"),
            get_integer: symbol!("fmi2GetInteger"),
            get_boolean: symbol!("fmi2GetBoolean"),
            set_real: symbol!("fmi2SetReal"),
            set_integer: symbol!("fmi2SetInteger"),
            set_boolean: symbol!("fmi2SetBoolean"),
            do_step: symbol!("fmi2DoStep"),
        };
        Ok(Arc::new(Fmu {
            path: path.to_path_buf(),
            description,
            api,
            _library: library,
            folder,
            instances: Mutex::new(0),
        }))
    }

    /// The resources folder as a file URI in the platform's form (`file:///tmp/...` here,
    /// `file:///C:/...` on Windows), percent-encoded by the `url` crate.
    fn resource_uri(&self) -> Result<String, CosimError> {
        let resources = self.folder.path().join("resources");
        url::Url::from_directory_path(&resources).map(String::from).map_err(|()| CosimError::Fmu {
            path: self.path.clone(),
            reason: format!("{} cannot be written as a file URI", resources.display()),
        })
    }
}

fn platform_folder() -> &'static str {
    match (std::env::consts::OS, std::env::consts::ARCH) {
        ("linux", "x86_64") => "linux64",
        ("linux", _) => "linux32",
        ("windows", "x86_64") => "win64",
        ("windows", _) => "win32",
        ("macos", _) => "darwin64",
        _ => "unknown",
    }
}

fn relative(folder: &Path, path: &Path) -> String {
    path.strip_prefix(folder).unwrap_or(path).display().to_string()
}

/// Where an instance's log messages go: standard error with the component's name, and the last
/// warning or error kept for the report of a failure.
pub struct LogSink {
    pub component: String,
    pub last_message: Mutex<Option<String>>,
    pub quiet: bool,
}

/// The FMU's logger. C declares it variadic; a Rust function cannot be, so this one takes the
/// five named arguments only and is called through the variadic pointer type. On the C calling
/// conventions of the supported platforms the named arguments are passed alike either way; the
/// message is printed as the FMU formatted it (the project's FMUs double every '%', so their
/// messages need no expansion; a third-party FMU's '%' directives are shown unexpanded).
unsafe extern "C" fn log_message(
    environment: fmi2ComponentEnvironment,
    _instance_name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    message: fmi2String,
) {
    if environment.is_null() {
        return;
    }
    // SAFETY: the environment is the LogSink this module passed at instantiation, alive until
    // after fmi2FreeInstance; the strings are C strings or null.
    let sink = unsafe { &*(environment as *const LogSink) };
    let text = |s: *const c_char| {
        if s.is_null() {
            String::new()
        } else {
            unsafe { CStr::from_ptr(s) }.to_string_lossy().replace("%%", "%")
        }
    };
    let (category, message) = (text(category), text(message));
    let level = match status {
        fmi2OK => "ok",
        fmi2Warning => "warning",
        fmi2Discard => "discard",
        fmi2Error => "error",
        fmi2Fatal => "fatal",
        _ => "pending",
    };
    if status != fmi2OK {
        if let Ok(mut last) = sink.last_message.lock() {
            *last = Some(message.clone());
        }
    }
    if !sink.quiet || status >= fmi2Warning {
        eprintln!("[{}] {level} {category}: {message}", sink.component);
    }
}

/// One instance of an FMU, freed on drop.
pub struct Instance {
    pub name: String,
    pub fmu: Arc<Fmu>,
    component: fmi2Component,
    sink: Box<LogSink>,
    _callbacks: Box<fmi2CallbackFunctions>,
    /// Whether the instance left initialisation mode and has not failed since: only then is
    /// fmi2Terminate legal before fmi2FreeInstance.
    stepping: bool,
}

// SAFETY: an instance is used by one thread at a time (the master owns it); FMI 2.0 allows
// an instance to move between threads between calls.
unsafe impl Send for Instance {}

impl Instance {
    /// Instantiates the FMU as component `name` (Co-Simulation, visible = false).
    ///
    /// # Errors
    /// [`CosimError::Fmu`] for a second instance of an FMU that can be instantiated only once
    /// per process; [`CosimError::Refused`] when `fmi2Instantiate` returns no instance (the
    /// FMU's log says why).
    pub fn new(fmu: &Arc<Fmu>, name: &str, quiet: bool) -> Result<Instance, CosimError> {
        {
            let mut count = fmu.instances.lock().map_err(|_| CosimError::Poisoned)?;
            if fmu.description.instantiate_once && *count > 0 {
                return Err(CosimError::Fmu {
                    path: fmu.path.clone(),
                    reason: format!("component {name}: the FMU can be instantiated only once per process"),
                });
            }
            *count += 1;
        }
        let sink = Box::new(LogSink { component: name.to_owned(), last_message: Mutex::new(None), quiet });
        // SAFETY: transmuting between two function pointer types whose named arguments agree;
        // see `log_message`.
        let logger: fmi2CallbackLogger = Some(unsafe {
            std::mem::transmute::<
                unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String),
                unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...),
            >(log_message)
        });
        let callbacks = Box::new(fmi2CallbackFunctions {
            logger,
            allocateMemory: Some(allocate),
            freeMemory: Some(free),
            stepFinished: None,
            componentEnvironment: &*sink as *const LogSink as *mut std::ffi::c_void,
        });
        let c_string = |s: &str| {
            CString::new(s)
                .map_err(|_| CosimError::Fmu { path: fmu.path.clone(), reason: format!("{s:?} holds a NUL byte") })
        };
        let (instance_name, guid, resources) =
            (c_string(name)?, c_string(&fmu.description.guid)?, c_string(&fmu.resource_uri()?)?);
        // SAFETY: every pointer is valid for the call; the callbacks outlive the instance.
        let component = unsafe {
            (fmu.api.instantiate)(
                instance_name.as_ptr(),
                fmi2CoSimulation,
                guid.as_ptr(),
                resources.as_ptr(),
                &*callbacks,
                fmi2False,
                fmi2True,
            )
        };
        let mut instance = Instance {
            name: name.to_owned(),
            fmu: fmu.clone(),
            component,
            sink,
            _callbacks: callbacks,
            stepping: false,
        };
        if component.is_null() {
            instance.component = std::ptr::null_mut();
            return Err(CosimError::Refused {
                component: name.to_owned(),
                function: "fmi2Instantiate",
                time: None,
                message: instance.last_message(),
            });
        }
        Ok(instance)
    }

    pub fn last_message(&self) -> String {
        self.sink.last_message.lock().ok().and_then(|m| m.clone()).unwrap_or_else(|| "the FMU logged no reason".into())
    }

    fn check(&mut self, function: &'static str, status: fmi2Status, time: Option<f64>) -> Result<(), CosimError> {
        if status <= fmi2Warning {
            return Ok(());
        }
        self.stepping = false;
        Err(CosimError::Refused { component: self.name.clone(), function, time, message: self.last_message() })
    }

    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), CosimError> {
        let status = unsafe {
            (self.fmu.api.setup_experiment)(
                self.component,
                fmi2False,
                0.0,
                start,
                stop.is_some() as fmi2Boolean,
                stop.unwrap_or(0.0),
            )
        };
        self.check("fmi2SetupExperiment", status, Some(start))
    }

    pub fn enter_initialization_mode(&mut self) -> Result<(), CosimError> {
        let status = unsafe { (self.fmu.api.enter_initialization_mode)(self.component) };
        self.check("fmi2EnterInitializationMode", status, None)
    }

    pub fn exit_initialization_mode(&mut self) -> Result<(), CosimError> {
        let status = unsafe { (self.fmu.api.exit_initialization_mode)(self.component) };
        self.stepping = true;
        self.check("fmi2ExitInitializationMode", status, None)
    }

    pub fn get_real(&mut self, vrs: &[fmi2ValueReference], values: &mut [f64]) -> Result<(), CosimError> {
        debug_assert_eq!(vrs.len(), values.len());
        let status = unsafe { (self.fmu.api.get_real)(self.component, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) };
        self.check("fmi2GetReal", status, None)
    }

    pub fn get_integer(&mut self, vrs: &[fmi2ValueReference], values: &mut [i32]) -> Result<(), CosimError> {
        let status =
            unsafe { (self.fmu.api.get_integer)(self.component, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) };
        self.check("fmi2GetInteger", status, None)
    }

    pub fn get_boolean(&mut self, vrs: &[fmi2ValueReference], values: &mut [i32]) -> Result<(), CosimError> {
        let status =
            unsafe { (self.fmu.api.get_boolean)(self.component, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) };
        self.check("fmi2GetBoolean", status, None)
    }

    pub fn set_real(&mut self, vrs: &[fmi2ValueReference], values: &[f64]) -> Result<(), CosimError> {
        let status = unsafe { (self.fmu.api.set_real)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr()) };
        self.check("fmi2SetReal", status, None)
    }

    pub fn set_integer(&mut self, vrs: &[fmi2ValueReference], values: &[i32]) -> Result<(), CosimError> {
        let status = unsafe { (self.fmu.api.set_integer)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr()) };
        self.check("fmi2SetInteger", status, None)
    }

    pub fn set_boolean(&mut self, vrs: &[fmi2ValueReference], values: &[i32]) -> Result<(), CosimError> {
        let status = unsafe { (self.fmu.api.set_boolean)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr()) };
        self.check("fmi2SetBoolean", status, None)
    }

    pub fn do_step(&mut self, time: f64, step: f64) -> Result<(), CosimError> {
        let status = unsafe { (self.fmu.api.do_step)(self.component, time, step, fmi2True) };
        self.check("fmi2DoStep", status, Some(time))
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        if !self.component.is_null() {
            // SAFETY: the component came from this library's fmi2Instantiate and is freed once.
            unsafe {
                if self.stepping {
                    (self.fmu.api.terminate)(self.component);
                }
                (self.fmu.api.free_instance)(self.component);
            }
        }
        if let Ok(mut count) = self.fmu.instances.lock() {
            *count = count.saturating_sub(1);
        }
    }
}

unsafe extern "C" fn allocate(count: usize, size: usize) -> *mut std::ffi::c_void {
    // SAFETY: calloc's contract, which fmi2CallbackAllocateMemory mirrors.
    unsafe { libc_calloc(count, size) }
}

unsafe extern "C" fn free(object: *mut std::ffi::c_void) {
    unsafe { libc_free(object) }
}

extern "C" {
    #[link_name = "calloc"]
    fn libc_calloc(count: usize, size: usize) -> *mut std::ffi::c_void;
    #[link_name = "free"]
    fn libc_free(object: *mut std::ffi::c_void);
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use fmi2_schema::Causality;

    /// A description with an enumeration, an integer parameter and an output, for the
    /// tests of the master's modules.
    pub(crate) const DESCRIPTION: &str = r#"<fmiModelDescription fmiVersion="2.0" modelName="m" guid="{g}">
        <CoSimulation modelIdentifier="m"/>
        <TypeDefinitions><SimpleType name="Mode"><Enumeration>
          <Item name="force" value="1"/><Item name="voltage" value="2"/></Enumeration></SimpleType></TypeDefinitions>
        <ModelVariables>
          <ScalarVariable name="mode" valueReference="3" causality="parameter" variability="fixed"><Enumeration declaredType="Mode" start="1"/></ScalarVariable>
          <ScalarVariable name="n" valueReference="4" causality="parameter" variability="fixed"><Integer start="1"/></ScalarVariable>
          <ScalarVariable name="y" valueReference="0" causality="output"><Real/></ScalarVariable>
        </ModelVariables></fmiModelDescription>"#;

    #[test]
    fn absent_causality_and_variability_take_the_standards_defaults_and_wrong_ones_are_refused() {
        let d = ModelDescription::parse(DESCRIPTION).unwrap();
        // y says neither its variability nor (here) anything else: FMI 2.0's defaults.
        assert_eq!(d.variable("y").unwrap().variability, fmi2_schema::Variability::Continuous);
        let local = DESCRIPTION.replace(r#" causality="output""#, "");
        assert_eq!(ModelDescription::parse(&local).unwrap().variable("y").unwrap().causality, Causality::Local);
        let shouted = DESCRIPTION.replace(r#"causality="output""#, r#"causality="Output""#);
        let e = ModelDescription::parse(&shouted).unwrap_err();
        assert!(e.starts_with("byte ") && e.ends_with("\"Output\" is not an FMI 2.0 causality"), "{e}");
        let wrong = DESCRIPTION.replace(r#"variability="fixed"><Integer"#, r#"variability="sometimes"><Integer"#);
        let e = ModelDescription::parse(&wrong).unwrap_err();
        assert!(e.ends_with("\"sometimes\" is not an FMI 2.0 variability"), "{e}");
    }

    #[test]
    fn descriptions_that_cannot_run_are_refused() {
        let me =
            DESCRIPTION.replace(r#"<CoSimulation modelIdentifier="m"/>"#, r#"<ModelExchange modelIdentifier="m"/>"#);
        assert!(ModelDescription::parse(&me).unwrap_err().contains("Model Exchange"));
        let fmi3 = DESCRIPTION.replace(r#"fmiVersion="2.0""#, r#"fmiVersion="3.0""#);
        assert!(ModelDescription::parse(&fmi3).unwrap_err().contains("FMI 2.0"));
    }
}
