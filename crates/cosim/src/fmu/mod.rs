//! An imported FMI 2.0 or FMI 3.0 Co-Simulation FMU: unpacked into a temporary folder (removed
//! when the last instance is dropped), its modelDescription.xml read (`description`), its
//! shared library loaded with `libloading` and called through the standard's C types (`api`).
//! Above this module the master does not know which standard a component speaks: an
//! [`Instance`] gets and sets Reals, Integers, Enumerations and Booleans and steps, and calls the
//! functions of its FMU's standard (docs/simulate.md, "FMI 3.0 FMUs").

mod api;
mod description;

use std::ffi::CString;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use super::scratch::ScratchFolder;
use super::{archive, CosimError};
pub use api::LogSink;
use api::{Api, Names};
pub use description::{ModelDescription, NotSettable, ScalarVariable, Standard};
use fmi2_schema::types::*;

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
/// modelDescription.xml, or whose description is not FMI 2.0 or 3.0 Co-Simulation as the master
/// reads it.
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
    /// lacks a function of its standard the master calls.
    pub fn load(path: &Path) -> Result<Arc<Fmu>, CosimError> {
        let fail = |reason: String| CosimError::Fmu { path: path.to_path_buf(), reason };
        // The description first, from the archive: an FMU that cannot run is refused before it
        // is unpacked, and the unpacked copy is the same entry.
        let description = read_description(path)?;
        let folder =
            ScratchFolder::new("mvms-fmu-").map_err(|e| fail(format!("cannot make a temporary folder: {e}")))?;
        archive::unpack(path, folder.path(), archive::FMU).map_err(fail)?;
        let binary = folder.path().join("binaries").join(platform_folder(description.standard)).join(format!(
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
        let api = Api::load(&library, description.standard, |name| format!("its binary does not export {name}"))
            .map_err(fail)?;
        Ok(Arc::new(Fmu {
            path: path.to_path_buf(),
            description,
            api,
            _library: library,
            folder,
            instances: Mutex::new(0),
        }))
    }

    /// Where the FMU finds its resources folder. FMI 2.0: a file URI in the platform's form
    /// (`file:///tmp/...` here, `file:///C:/...` on Windows), percent-encoded by the `url`
    /// crate. FMI 3.0: the native path, ending in a separator (section 2.2.4).
    fn resource_location(&self) -> Result<String, CosimError> {
        let resources = self.folder.path().join("resources");
        let unwritable = |how: &str| CosimError::Fmu {
            path: self.path.clone(),
            reason: format!("{} cannot be written as {how}", resources.display()),
        };
        match self.description.standard {
            Standard::Fmi2 => {
                url::Url::from_directory_path(&resources).map(String::from).map_err(|()| unwritable("a file URI"))
            }
            Standard::Fmi3 => {
                let mut path = resources.to_str().ok_or_else(|| unwritable("UTF-8 text"))?.to_owned();
                path.push(std::path::MAIN_SEPARATOR);
                Ok(path)
            }
        }
    }
}

/// The folder under binaries/ of this platform's library: FMI 2.0's names (section 2.2.1) or
/// FMI 3.0's architecture-system tuples (section 2.5.1.1).
fn platform_folder(standard: Standard) -> &'static str {
    let (os, arch) = (std::env::consts::OS, std::env::consts::ARCH);
    match standard {
        Standard::Fmi2 => match (os, arch) {
            ("linux", "x86_64") => "linux64",
            ("linux", _) => "linux32",
            ("windows", "x86_64") => "win64",
            ("windows", _) => "win32",
            ("macos", _) => "darwin64",
            _ => "unknown",
        },
        Standard::Fmi3 => match (os, arch) {
            ("linux", "x86_64") => "x86_64-linux",
            ("linux", "aarch64") => "aarch64-linux",
            ("linux", _) => "x86-linux",
            ("windows", "x86_64") => "x86_64-windows",
            ("windows", _) => "x86-windows",
            ("macos", "aarch64") => "aarch64-darwin",
            ("macos", _) => "x86_64-darwin",
            _ => "unknown",
        },
    }
}

fn relative(folder: &Path, path: &Path) -> String {
    path.strip_prefix(folder).unwrap_or(path).display().to_string()
}

/// One instance of an FMU, freed on drop.
pub struct Instance {
    pub name: String,
    pub fmu: Arc<Fmu>,
    /// fmi2Component or fmi3Instance, both `void *`.
    component: *mut std::ffi::c_void,
    sink: Box<LogSink>,
    /// FMI 2.0 passes its callbacks in a struct that must outlive the instance.
    _callbacks: Option<Box<fmi2CallbackFunctions>>,
    /// Whether the instance left initialisation mode and has not failed since: only then is
    /// Terminate legal before FreeInstance.
    stepping: bool,
    /// FMI 3.0 takes the experiment on entering initialisation, FMI 2.0 before: the start
    /// and stop time kept from [`Instance::setup_experiment`] until then.
    experiment: (f64, Option<f64>),
    /// FMI 3.0's Enumerations travel as Int64 and its Booleans as C bools (bytes); the
    /// master's buffers hold 32-bit values, converted through these (kept, so that a step
    /// allocates nothing).
    wide: Vec<i64>,
    bytes: Vec<u8>,
}

// SAFETY: an instance is used by one thread at a time (the master owns it); FMI 2.0 and FMI
// 3.0 allow an instance to move between threads between calls.
unsafe impl Send for Instance {}

impl Instance {
    /// Instantiates the FMU as component `name` (Co-Simulation, not visible; FMI 3.0 without
    /// event mode, early return or intermediate updates).
    ///
    /// # Errors
    /// [`CosimError::Fmu`] for a second instance of an FMU that can be instantiated only once
    /// per process; [`CosimError::Refused`] when instantiation returns no instance (the FMU's
    /// log says why).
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
        let environment = &*sink as *const LogSink as *mut std::ffi::c_void;
        let mut instance = Instance {
            name: name.to_owned(),
            fmu: fmu.clone(),
            component: std::ptr::null_mut(),
            sink,
            _callbacks: None,
            stepping: false,
            experiment: (0.0, None),
            wide: Vec::new(),
            bytes: Vec::new(),
        };
        // From here on a failure drops `instance`, which gives the count back.
        let c_string = |s: &str| {
            CString::new(s)
                .map_err(|_| CosimError::Fmu { path: fmu.path.clone(), reason: format!("{s:?} holds a NUL byte") })
        };
        let (instance_name, token, resources) =
            (c_string(name)?, c_string(&fmu.description.guid)?, c_string(&fmu.resource_location()?)?);
        instance.component = match &fmu.api {
            Api::Fmi2(api) => {
                let callbacks = Box::new(fmi2CallbackFunctions {
                    logger: api::fmi2_logger(),
                    allocateMemory: Some(api::allocate),
                    freeMemory: Some(api::free),
                    stepFinished: None,
                    componentEnvironment: environment,
                });
                // SAFETY: every pointer is valid for the call; the callbacks outlive the instance.
                let component = unsafe {
                    (api.instantiate)(
                        instance_name.as_ptr(),
                        fmi2CoSimulation,
                        token.as_ptr(),
                        resources.as_ptr(),
                        &*callbacks,
                        fmi2False,
                        fmi2True,
                    )
                };
                instance._callbacks = Some(callbacks);
                component
            }
            // SAFETY: as for FMI 2.0; the environment (the sink) outlives the instance.
            Api::Fmi3(api) => unsafe {
                (api.instantiate)(
                    instance_name.as_ptr(),
                    token.as_ptr(),
                    resources.as_ptr(),
                    false,
                    true,
                    false,
                    false,
                    std::ptr::null(),
                    0,
                    environment,
                    Some(api::log_fmi3),
                    None,
                )
            },
        };
        if instance.component.is_null() {
            return Err(CosimError::Refused {
                component: name.to_owned(),
                function: fmu.api.names().instantiate,
                time: None,
                message: instance.last_message(),
            });
        }
        Ok(instance)
    }

    pub fn last_message(&self) -> String {
        self.sink.last_message.lock().ok().and_then(|m| m.clone()).unwrap_or_else(|| "the FMU logged no reason".into())
    }

    /// The standard's name of each function, for messages.
    fn names(&self) -> &'static Names {
        self.fmu.api.names()
    }

    /// `status` (the numbering both standards share) as a result: OK and Warning go on.
    fn check(&mut self, function: &'static str, status: u32, time: Option<f64>) -> Result<(), CosimError> {
        if status <= fmi2Warning {
            return Ok(());
        }
        self.refused(function, time, self.last_message())
    }

    fn refused(&mut self, function: &'static str, time: Option<f64>, message: String) -> Result<(), CosimError> {
        self.stepping = false;
        Err(CosimError::Refused { component: self.name.clone(), function, time, message })
    }

    /// The experiment's start and, if given, stop time. FMI 2.0 passes them now; FMI 3.0 on
    /// entering initialisation, where they are kept for.
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), CosimError> {
        match &self.fmu.api {
            Api::Fmi2(api) => {
                // SAFETY: the component is this library's and alive.
                let status = unsafe {
                    (api.setup_experiment)(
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
            Api::Fmi3(_) => {
                self.experiment = (start, stop);
                Ok(())
            }
        }
    }

    pub fn enter_initialization_mode(&mut self) -> Result<(), CosimError> {
        let (start, stop) = self.experiment;
        // SAFETY (every call below): the component is this library's and alive, each pointer
        // and length describes a live buffer of the type the function takes.
        let status = match &self.fmu.api {
            Api::Fmi2(api) => unsafe { (api.enter_initialization_mode)(self.component) },
            Api::Fmi3(api) => unsafe {
                (api.enter_initialization_mode)(self.component, false, 0.0, start, stop.is_some(), stop.unwrap_or(0.0))
            },
        };
        self.check(self.names().enter_initialization_mode, status, None)
    }

    pub fn exit_initialization_mode(&mut self) -> Result<(), CosimError> {
        let status = match &self.fmu.api {
            Api::Fmi2(api) => unsafe { (api.exit_initialization_mode)(self.component) },
            Api::Fmi3(api) => unsafe { (api.exit_initialization_mode)(self.component) },
        };
        self.stepping = true;
        self.check(self.names().exit_initialization_mode, status, None)
    }

    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), CosimError> {
        debug_assert_eq!(vrs.len(), values.len());
        let (c, n) = (self.component, vrs.len());
        let status = match &self.fmu.api {
            Api::Fmi2(api) => unsafe { (api.get_real)(c, vrs.as_ptr(), n, values.as_mut_ptr()) },
            Api::Fmi3(api) => unsafe { (api.get_float64)(c, vrs.as_ptr(), n, values.as_mut_ptr(), n) },
        };
        self.check(self.names().get_real, status, None)
    }

    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<(), CosimError> {
        debug_assert_eq!(vrs.len(), values.len());
        let (c, n) = (self.component, vrs.len());
        let status = match &self.fmu.api {
            Api::Fmi2(api) => unsafe { (api.get_integer)(c, vrs.as_ptr(), n, values.as_mut_ptr()) },
            Api::Fmi3(api) => unsafe { (api.get_int32)(c, vrs.as_ptr(), n, values.as_mut_ptr(), n) },
        };
        self.check(self.names().get_integer, status, None)
    }

    /// Enumerations: through fmi2GetInteger, or fmi3GetInt64 narrowed to the 32 bits of the
    /// items the description declares (a value outside them is refused, not wrapped).
    pub fn get_enumeration(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<(), CosimError> {
        debug_assert_eq!(vrs.len(), values.len());
        let (c, n) = (self.component, vrs.len());
        let status = match &self.fmu.api {
            Api::Fmi2(api) => unsafe { (api.get_integer)(c, vrs.as_ptr(), n, values.as_mut_ptr()) },
            Api::Fmi3(api) => {
                self.wide.resize(n, 0);
                unsafe { (api.get_int64)(c, vrs.as_ptr(), n, self.wide.as_mut_ptr(), n) }
            }
        };
        let function = self.names().get_enumeration;
        self.check(function, status, None)?;
        if let Api::Fmi3(_) = self.fmu.api {
            for (k, (value, &wide)) in values.iter_mut().zip(&self.wide).enumerate() {
                match i32::try_from(wide) {
                    Ok(narrow) => *value = narrow,
                    Err(_) => {
                        let message =
                            format!("value reference {} is {wide}, outside the 32 bits this master passes", vrs[k]);
                        return self.refused(function, None, message);
                    }
                }
            }
        }
        Ok(())
    }

    pub fn get_boolean(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<(), CosimError> {
        debug_assert_eq!(vrs.len(), values.len());
        let (c, n) = (self.component, vrs.len());
        let status = match &self.fmu.api {
            Api::Fmi2(api) => unsafe { (api.get_boolean)(c, vrs.as_ptr(), n, values.as_mut_ptr()) },
            Api::Fmi3(api) => {
                // The FMU writes C bools into bytes, which are read as bytes.
                self.bytes.resize(n, 0);
                unsafe { (api.get_boolean)(c, vrs.as_ptr(), n, self.bytes.as_mut_ptr().cast(), n) }
            }
        };
        self.check(self.names().get_boolean, status, None)?;
        if let Api::Fmi3(_) = self.fmu.api {
            for (value, &byte) in values.iter_mut().zip(&self.bytes) {
                *value = i32::from(byte != 0);
            }
        }
        Ok(())
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), CosimError> {
        debug_assert_eq!(vrs.len(), values.len());
        let (c, n) = (self.component, vrs.len());
        let status = match &self.fmu.api {
            Api::Fmi2(api) => unsafe { (api.set_real)(c, vrs.as_ptr(), n, values.as_ptr()) },
            Api::Fmi3(api) => unsafe { (api.set_float64)(c, vrs.as_ptr(), n, values.as_ptr(), n) },
        };
        self.check(self.names().set_real, status, None)
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), CosimError> {
        debug_assert_eq!(vrs.len(), values.len());
        let (c, n) = (self.component, vrs.len());
        let status = match &self.fmu.api {
            Api::Fmi2(api) => unsafe { (api.set_integer)(c, vrs.as_ptr(), n, values.as_ptr()) },
            Api::Fmi3(api) => unsafe { (api.set_int32)(c, vrs.as_ptr(), n, values.as_ptr(), n) },
        };
        self.check(self.names().set_integer, status, None)
    }

    /// Enumerations: through fmi2SetInteger or fmi3SetInt64.
    pub fn set_enumeration(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), CosimError> {
        debug_assert_eq!(vrs.len(), values.len());
        let (c, n) = (self.component, vrs.len());
        let status = match &self.fmu.api {
            Api::Fmi2(api) => unsafe { (api.set_integer)(c, vrs.as_ptr(), n, values.as_ptr()) },
            Api::Fmi3(api) => {
                self.wide.clear();
                self.wide.extend(values.iter().map(|&v| i64::from(v)));
                unsafe { (api.set_int64)(c, vrs.as_ptr(), n, self.wide.as_ptr(), n) }
            }
        };
        self.check(self.names().set_enumeration, status, None)
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), CosimError> {
        debug_assert_eq!(vrs.len(), values.len());
        let (c, n) = (self.component, vrs.len());
        let status = match &self.fmu.api {
            Api::Fmi2(api) => unsafe { (api.set_boolean)(c, vrs.as_ptr(), n, values.as_ptr()) },
            Api::Fmi3(api) => {
                // Bytes of 0 or 1 only: valid C bools.
                self.bytes.clear();
                self.bytes.extend(values.iter().map(|&v| u8::from(v != 0)));
                unsafe { (api.set_boolean)(c, vrs.as_ptr(), n, self.bytes.as_ptr().cast(), n) }
            }
        };
        self.check(self.names().set_boolean, status, None)
    }

    /// One communication step from `time`. An FMI 3.0 FMU that asks to end the simulation
    /// (terminateSimulation) stops the run with that reason; one that returns early, which
    /// this master does not allow at instantiation, too.
    pub fn do_step(&mut self, time: f64, step: f64) -> Result<(), CosimError> {
        let c = self.component;
        // terminateSimulation and earlyReturn, as bytes (the FMU writes C bools), and
        // lastSuccessfulTime.
        let mut flags = [0u8; 3];
        let mut last_time = time;
        let status = match &self.fmu.api {
            Api::Fmi2(api) => unsafe { (api.do_step)(c, time, step, fmi2True) },
            Api::Fmi3(api) => unsafe {
                let [event, terminate, early] = flags.each_mut().map(|f| std::ptr::from_mut(f).cast::<bool>());
                (api.do_step)(c, time, step, true, event, terminate, early, &mut last_time)
            },
        };
        let function = self.names().do_step;
        self.check(function, status, Some(time))?;
        // eventHandlingNeeded (flags[0]) means nothing without event mode, which the master
        // declined at instantiation.
        if flags[1] != 0 {
            let message = format!("the FMU asked to end the simulation (terminateSimulation) at t = {last_time}");
            return self.refused(function, Some(time), message);
        }
        if flags[2] != 0 {
            let message = format!("the FMU returned early at t = {last_time}, which this master did not allow");
            return self.refused(function, Some(time), message);
        }
        Ok(())
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        if !self.component.is_null() {
            // Both standards give the two functions the same C type.
            let (terminate, free_instance) = match &self.fmu.api {
                Api::Fmi2(api) => (api.terminate, api.free_instance),
                Api::Fmi3(api) => (api.terminate, api.free_instance),
            };
            // SAFETY: the component came from this library's instantiation and is freed once.
            unsafe {
                if self.stepping {
                    terminate(self.component);
                }
                free_instance(self.component);
            }
        }
        if let Ok(mut count) = self.fmu.instances.lock() {
            *count = count.saturating_sub(1);
        }
    }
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
        let fmi1 = DESCRIPTION.replace(r#"fmiVersion="2.0""#, r#"fmiVersion="1.0""#);
        let e = ModelDescription::parse(&fmi1).unwrap_err();
        assert_eq!(e, "fmiVersion is Some(\"1.0\"); this master runs FMI 2.0 and FMI 3.0 FMUs");
        // An FMI 2.0 description relabelled 3.0 has ScalarVariable elements, no FMI 3.0 type.
        let relabelled = DESCRIPTION.replace(r#"fmiVersion="2.0""#, r#"fmiVersion="3.0" instantiationToken="{g}""#);
        let e = ModelDescription::parse(&relabelled).unwrap_err();
        assert!(e.ends_with("unknown variable type <ScalarVariable>"), "{e}");
    }

    /// An FMI 3.0 description: an Enumeration, an Int32, a Boolean, a Float64 output depending on
    /// two inputs (ModelStructure by value reference), one with an alias, and three variables the
    /// master does not move (an array, a Float32, a structural parameter).
    pub(crate) const FMI3_DESCRIPTION: &str = r#"<fmiModelDescription fmiVersion="3.0" modelName="m" instantiationToken="{t}">
        <CoSimulation modelIdentifier="m" canBeInstantiatedOnlyOncePerProcess="true"/>
        <TypeDefinitions><EnumerationType name="Mode">
          <Item name="force" value="1"/><Item name="voltage" value="2"/></EnumerationType></TypeDefinitions>
        <ModelVariables>
          <Float64 name="time" valueReference="9" causality="independent" variability="continuous"/>
          <Enumeration name="mode" valueReference="3" causality="parameter" variability="fixed" declaredType="Mode" start="1"/>
          <Int32 name="n" valueReference="4" causality="parameter" variability="fixed" start="1"/>
          <Boolean name="on" valueReference="5" causality="input" start="false"/>
          <Float64 name="u" valueReference="1" causality="input" start="0"><Alias name="u_alias"/></Float64>
          <Float64 name="y" valueReference="0" causality="output"><Alias name="y_alias"/></Float64>
          <Float64 name="wrench" valueReference="6" causality="output"><Dimension start="6"/></Float64>
          <Float32 name="f32" valueReference="7" causality="input" start="0"/>
          <Int32 name="size" valueReference="8" causality="structuralParameter" variability="fixed" start="2"/>
        </ModelVariables>
        <ModelStructure><Output valueReference="0" dependencies="1 5"/><Output valueReference="6" dependencies="1 7"/></ModelStructure>
        </fmiModelDescription>"#;

    #[test]
    fn an_fmi3_description_reads_into_the_same_variables_by_value_reference() {
        let d = ModelDescription::parse(FMI3_DESCRIPTION).unwrap();
        assert_eq!((d.standard, d.guid.as_str(), d.instantiate_once), (Standard::Fmi3, "{t}", true));
        let kind = |name: &str| d.variable(name).map(|v| (v.value_type, v.value_reference, v.causality, v.variability));
        use fmi2_schema::{ValueType::*, Variability::*};
        assert_eq!(kind("time"), Some((Real, 9, Causality::Independent, Continuous)));
        assert_eq!(kind("mode"), Some((Enumeration, 3, Causality::Parameter, Fixed)));
        assert_eq!(kind("n"), Some((Integer, 4, Causality::Parameter, Fixed)));
        // FMI 3.0's default variability: discrete for a non-float, continuous for a float.
        assert_eq!(kind("on"), Some((Boolean, 5, Causality::Input, Discrete)));
        assert_eq!(kind("u"), Some((Real, 1, Causality::Input, Continuous)));
        assert_eq!(kind("u_alias"), kind("u"), "an alias is the same variable under another name");
        assert_eq!(d.items_of(d.variable("mode").unwrap()), [("force".into(), 1), ("voltage".into(), 2)]);
        // y depends on u and on; the positions are those of `variables`.
        let inputs: Vec<&str> = d
            .variable("y")
            .unwrap()
            .depends_on
            .as_ref()
            .unwrap()
            .iter()
            .map(|&k| d.variables[k].name.as_str())
            .collect();
        assert_eq!(inputs, ["u", "on"]);
        assert!(d.variable("u").unwrap().depends_on.is_none());
        assert_eq!(d.variable("y_alias").unwrap().depends_on, d.variable("y").unwrap().depends_on);
        for (name, why) in [("wrench", "is an array"), ("f32", "is Float32"), ("size", "is a structural parameter")] {
            assert!(d.variable(name).is_none(), "{name}");
            assert!(d.unsupported(name).is_some_and(|w| w.starts_with(why)), "{name}: {:?}", d.unsupported(name));
        }
    }

    #[test]
    fn fmi3_descriptions_that_cannot_run_or_do_not_hold_together_are_refused() {
        let refused = |from: &str, to: &str| {
            assert!(FMI3_DESCRIPTION.contains(from), "{from}");
            ModelDescription::parse(&FMI3_DESCRIPTION.replace(from, to)).unwrap_err()
        };
        assert!(refused("<CoSimulation", "<ModelExchange").contains("Model Exchange"));
        assert!(refused("<CoSimulation", "<ScheduledExecution").contains("Scheduled Execution"));
        assert!(
            refused(r#" instantiationToken="{t}""#, "").ends_with("<fmiModelDescription> has no instantiationToken")
        );
        let e = refused(r#"causality="input" start="false""#, r#"causality="inputs" start="false""#);
        assert!(e.ends_with("\"inputs\" is not an FMI 3.0 causality"), "{e}");
        let e = refused(r#"dependencies="1 5""#, r#"dependencies="1 55""#);
        assert!(e.ends_with("ModelStructure value reference \"55\" is not a variable's"), "{e}");
        let e = refused(r#"valueReference="4""#, r#"valueReference="3""#);
        assert!(e.contains("a second variable has value reference 3"), "{e}");
        let e = refused(r#"name="n""#, r#"name="mode""#);
        assert!(e.contains("a second variable is named \"mode\""), "{e}");
        let e = refused(r#"name="size""#, r#"name="u""#);
        assert!(e.contains("a second variable is named \"u\""), "{e}");
        // An alias of a variable the master does not move takes its name too.
        let e = refused(r#"<Dimension start="6"/>"#, r#"<Dimension start="6"/><Alias name="n"/>"#);
        assert!(e.contains("a second variable is named \"n\" (value references 4 and 6)"), "{e}");
        let e = refused(r#"<Float32 name"#, r#"<Float128 name"#);
        assert!(e.contains("unknown variable type <Float128>"), "{e}");
        let e = refused(r#"value="2""#, r#"value="4294967296""#);
        assert!(e.contains("32 bits"), "{e}");
        let e = refused(r#"modelIdentifier="m""#, r#"modelIdentifier="../m""#);
        assert!(e.contains("is not a plain file name"), "{e}");
    }
}
