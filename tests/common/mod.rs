//! Shared by the Rust integration tests and the benchmark: where the packaged FMUs are, and
//! the C entry points of an FMU binary loaded with libloading.
#![allow(dead_code)]

use std::ffi::CString;
use std::path::PathBuf;

use fmi::traits::FmiImport;
use fmi2_schema::types::*;

pub fn fmu(identifier: &str) -> PathBuf {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fmu").join(format!("{identifier}.fmu"));
    assert!(path.is_file(), "{} is missing: run `cargo build --release` first", path.display());
    path
}

/// The entry points a minimal Co-Simulation master needs.
#[derive(Clone, Copy)]
pub struct Api {
    pub instantiate: unsafe extern "C" fn(
        fmi2String,
        fmi2Type,
        fmi2String,
        fmi2String,
        *const fmi2CallbackFunctions,
        fmi2Boolean,
        fmi2Boolean,
    ) -> fmi2Component,
    pub free: unsafe extern "C" fn(fmi2Component),
    pub setup:
        unsafe extern "C" fn(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real) -> fmi2Status,
    pub enter: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    pub exit: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    pub set_real: unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Real) -> fmi2Status,
    pub get_real: unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Real) -> fmi2Status,
    pub set_integer:
        unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Integer) -> fmi2Status,
    pub do_step: unsafe extern "C" fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2Status,
}

/// Loads the binary of an unpacked FMU; keep the library alive while the Api is used.
pub fn load(import: &fmi::fmi2::import::Fmi2Import, identifier: &str) -> (libloading::Library, Api) {
    let binary = import.archive_path().join(format!("binaries/linux64/{identifier}.so"));
    // SAFETY: the FMU's own binary.
    let library = unsafe { libloading::Library::new(&binary) }.expect("load the FMU binary");
    // SAFETY: the symbols have the standard's signatures (tests/c_signatures.rs).
    let api = unsafe {
        Api {
            instantiate: *library.get(b"fmi2Instantiate").unwrap(),
            free: *library.get(b"fmi2FreeInstance").unwrap(),
            setup: *library.get(b"fmi2SetupExperiment").unwrap(),
            enter: *library.get(b"fmi2EnterInitializationMode").unwrap(),
            exit: *library.get(b"fmi2ExitInitializationMode").unwrap(),
            set_real: *library.get(b"fmi2SetReal").unwrap(),
            get_real: *library.get(b"fmi2GetReal").unwrap(),
            set_integer: *library.get(b"fmi2SetInteger").unwrap(),
            do_step: *library.get(b"fmi2DoStep").unwrap(),
        }
    };
    (library, api)
}

/// Instantiates and initialises an instance with the given real parameters; no logger.
///
/// # Safety
/// `api` must come from [`load`] with its library still loaded.
pub unsafe fn start(api: &Api, guid: &str, resources: &str, parameters: &[(fmi2ValueReference, f64)]) -> fmi2Component {
    start_with(api, guid, resources, |c| {
        for (vr, value) in parameters {
            assert_eq!((api.set_real)(c, vr, 1, value), fmi2OK);
        }
    })
}

/// Instantiates and initialises an instance, calling `set` in initialisation mode; no logger.
///
/// # Safety
/// `api` must come from [`load`] with its library still loaded.
pub unsafe fn start_with(api: &Api, guid: &str, resources: &str, set: impl Fn(fmi2Component)) -> fmi2Component {
    let callbacks = fmi2CallbackFunctions::silent();
    let name = CString::new("rust-master").unwrap();
    let guid = CString::new(guid).unwrap();
    let resources = CString::new(resources).unwrap();
    let c = (api.instantiate)(name.as_ptr(), fmi2CoSimulation, guid.as_ptr(), resources.as_ptr(), &callbacks, 0, 0);
    assert!(!c.is_null(), "fmi2Instantiate failed");
    assert_eq!((api.setup)(c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
    assert_eq!((api.enter)(c), fmi2OK);
    set(c);
    assert_eq!((api.exit)(c), fmi2OK);
    c
}

/// The value reference of a variable of a registered model.
pub fn vr(identifier: &str, name: &str) -> fmi2ValueReference {
    let spec = mvms::models::find_by_identifier(identifier).expect("model");
    (spec.variables)().by_name(name).unwrap_or_else(|| panic!("no variable {name}")).vr
}

/// Gaussian random matrices drawn one after another from a seeded stream, for the numerical
/// tests and benchmarks (the same seed gives the same matrices on every machine).
pub struct GaussianMatrices {
    stream: mvms_signal::noise::SampleStream,
    drawn: i64,
}

impl GaussianMatrices {
    pub fn new(seed: i64) -> Self {
        GaussianMatrices { stream: mvms_signal::noise::SampleStream::new(seed), drawn: 0 }
    }

    pub fn next(&mut self, rows: usize, cols: usize) -> nalgebra::DMatrix<f64> {
        nalgebra::DMatrix::from_fn(rows, cols, |_, _| {
            self.drawn += 1;
            self.stream.gaussian(self.drawn)
        })
    }
}
