//! A user's structural plant made into FMUs (`mvms export-plant`, README "Exporting a plant"):
//! the stiffness, mass and optional damping matrices and a DOF map become the plant data that
//! `MvmsCB` carries (reduced by Craig-Bampton first when asked), checked on the FMU's own code
//! path, and written into a copy of this build's `MvmsCB.fmu`; the plant's geometry (docs/
//! models.md 2.10) goes into copies of `VibisioController.fmu` and `MplatController.fmu` when
//! the plant has what each needs.
//!
//! It sits above the FMU crate (the reduction, the plant data, the models that check it) and
//! `fmu-archive` (the repackaging), which know nothing of each other.
//!
//! ```no_run
//! use std::path::Path;
//! use mvms::io::{dof_map::DofMap, matrix_file::read_matrix};
//! use mvms_plant_export::{build_plant, write_fmus, Request};
//! let (k, m) = (read_matrix(Path::new("k.mtx"), None)?, read_matrix(Path::new("m.mtx"), None)?);
//! let map = DofMap::read(Path::new("dof_map.toml"))?;
//! let request = Request { stiffness: &k, mass: &m, damping: None, map: &map,
//!                         map_path: Path::new("dof_map.toml"), xi: 0.05, cut_off: None };
//! let plant = build_plant(&request)?;
//! let exported = write_fmus(&plant, &map, Path::new("fmu/MvmsCB.fmu"), Path::new("out"))?;
//! println!("{}", exported.fmu.display());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use std::path::{Path, PathBuf};

use nalgebra::{DMatrix, DVector};

use fmu_archive::{Archive, ArchiveError, Compression};
use mvms::io::dof_map::{DofMap, MapPorts};
use mvms::io::matrix::Triplets;
use mvms::model::{Resources, Values};
use mvms::structure::geometry::GeometryData;
use mvms::structure::plant_data::PlantData;

/// Why a plant is not exported. Nothing is written before every check has passed.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    #[error("--xi {0}: a damping ratio is zero or positive")]
    DampingRatio(f64),
    #[error("--damping with --cut-off: a damping matrix is not reduced; damp the reduced plant modally (--xi)")]
    DampingWithCutOff,
    /// A file's contents are refused: the DOF map, the damping matrix, the plant they make.
    #[error("{path}: {reason}")]
    Refused { path: String, reason: String },
    /// The Craig-Bampton reduction failed.
    #[error("{0}")]
    Reduction(String),
    /// The MvmsCB model, created and initialised on the plant, refuses it.
    #[error("the MvmsCB FMU would refuse this plant: {0}")]
    FmuWouldRefuse(String),
    #[error("{0}: the template is not an MvmsCB FMU (its modelDescription.xml names another model)")]
    NotMvmsCb(String),
    /// The template cannot be read, or an archive cannot be written.
    #[error("{0}")]
    Archive(String),
    /// A file or folder cannot be written.
    #[error("{path}: {reason}")]
    Write { path: String, reason: String },
    /// This build lacks a model it needs, or a model's own computation failed.
    #[error("{0}")]
    Model(String),
}

fn refused(path: &Path, reason: impl std::fmt::Display) -> ExportError {
    ExportError::Refused { path: path.display().to_string(), reason: reason.to_string() }
}

fn write_error(path: &Path, reason: impl std::fmt::Display) -> ExportError {
    ExportError::Write { path: path.display().to_string(), reason: reason.to_string() }
}

/// What a plant is made from.
pub struct Request<'a> {
    /// Symmetric stiffness and mass of the same size (the mass positive definite).
    pub stiffness: &'a Triplets,
    pub mass: &'a Triplets,
    /// The damping matrix and the file it came from (named in messages); without it the FMU
    /// damps modally with `xi`.
    pub damping: Option<(&'a Triplets, &'a Path)>,
    pub map: &'a DofMap,
    /// Where the map came from, named in messages.
    pub map_path: &'a Path,
    /// The exported FMU's start value of its modal damping ratio `xi`.
    pub xi: f64,
    /// Reduce first: Craig-Bampton onto every row the map names, with the fixed-interface
    /// modes up to this frequency, Hz.
    pub cut_off: Option<f64>,
}

/// A plant checked as the FMU checks it, with its stored modal decompositions.
pub struct Plant {
    pub data: PlantData,
    /// The ports of the map that are not in it (they read 0, or do nothing), and the ends of
    /// each actuator and beam, for the geometry.
    pub absent: Vec<String>,
    pub ends: Vec<(String, DVector<f64>)>,
}

/// The plant data of a request: damping checked, reduced if asked, the map's ports and ground
/// groups, the defaults (`xi`, and the damping choice when there is a matrix), then checked by
/// creating and initialising the MvmsCB model on it, and its modal decompositions stored.
///
/// # Errors
/// [`ExportError`]: a negative or non-finite `xi`, a map whose rows are out of range or play
/// two parts, a damping matrix that is not symmetric, of another size or not positive
/// semi-definite, damping with a reduction, a failed reduction, a plant the MvmsCB model
/// refuses.
pub fn build_plant(request: &Request) -> Result<Plant, ExportError> {
    let (k, m, map) = (request.stiffness, request.mass, request.map);
    if !(request.xi >= 0.0 && request.xi.is_finite()) {
        return Err(ExportError::DampingRatio(request.xi));
    }
    let n = k.rows;
    map.check(n).map_err(|e| refused(request.map_path, e))?;
    let damping = request.damping.map(|(c, path)| checked_damping(c, path, n)).transpose()?;
    let Coordinates { mass, stiffness, damping, coordinate, modal, note } =
        plant_coordinates(k, m, damping, map, request.cut_off)?;
    let MapPorts { ports, absent, ends } = map.ports(&coordinate, mass.nrows());
    let ground = map.ground(&coordinate);
    let mut defaults = vec![("xi".to_string(), request.xi)];
    if damping.is_some() {
        defaults.push(("damping".to_string(), 5.0));
    }
    let description = if map.description.is_empty() {
        format!("user plant ({note})")
    } else {
        format!("{} ({note})", map.description)
    };
    let mut data = PlantData {
        mass,
        stiffness,
        damping: damping.map(|c: DMatrix<f64>| (&c + c.transpose()) * 0.5),
        ground,
        modal,
        ports,
        description,
        defaults,
        decompositions: Vec::new(),
    };
    data.check().map_err(|e| refused(request.map_path, e))?;
    // The FMU's own checks, on its own code path (instantiate the model and initialise it),
    // before anything is written: a refused plant leaves the output folder as it was.
    check_as_the_fmu_would(&data)?;
    data.decompositions =
        mvms::models::mvms_cb::decompositions(&data).map_err(|e| ExportError::Model(e.to_string()))?;
    Ok(Plant { data, absent, ends })
}

/// The damping matrix, checked: symmetric, as large as the stiffness, and positive
/// semi-definite (it takes energy out).
fn checked_damping(c: &Triplets, path: &Path, n: usize) -> Result<DMatrix<f64>, ExportError> {
    mvms::structure::craig_bampton::check_symmetric("damping matrix", c).map_err(|e| refused(path, e))?;
    if (c.rows, c.cols) != (n, n) {
        return Err(refused(path, format!("the damping is {} x {}, the stiffness {n} x {n}", c.rows, c.cols)));
    }
    let dense = c.to_dense();
    check_positive_semi_definite(&dense).map_err(|e| refused(path, e))?;
    Ok(dense)
}

/// A damping matrix dissipates: no eigenvalue below zero (beyond rounding), else the plant
/// feeds energy in and the exported FMU blows up.
pub fn check_positive_semi_definite(c: &DMatrix<f64>) -> Result<(), String> {
    let symmetric = (c + c.transpose()) * 0.5;
    let eigenvalues = symmetric.symmetric_eigenvalues();
    let largest = eigenvalues.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let lowest = eigenvalues.iter().copied().fold(f64::INFINITY, f64::min);
    if lowest < -1e-9 * largest {
        return Err(format!(
            "the damping matrix is not positive semi-definite: its lowest eigenvalue is {lowest:.6e} (largest magnitude {largest:.6e}), so it would feed energy into the structure"
        ));
    }
    Ok(())
}

/// The plant's matrices and where each row of the map went in them.
struct Coordinates {
    mass: DMatrix<f64>,
    stiffness: DMatrix<f64>,
    damping: Option<DMatrix<f64>>,
    /// The plant coordinate of each 0-based row of the given matrices.
    coordinate: Vec<usize>,
    modal: Vec<usize>,
    /// How the plant was made, for its description.
    note: String,
}

/// Rows as the plant file sees them: the original ones, or with `cut_off` their Craig-Bampton
/// coordinates (every row the map names is an interface DoF).
fn plant_coordinates(
    k: &Triplets,
    m: &Triplets,
    damping: Option<DMatrix<f64>>,
    map: &DofMap,
    cut_off: Option<f64>,
) -> Result<Coordinates, ExportError> {
    use mvms::structure::craig_bampton::{CraigBampton, InterfaceDof};
    let n = k.rows;
    let Some(cut_off) = cut_off else {
        return Ok(Coordinates {
            mass: m.to_dense(),
            stiffness: k.to_dense(),
            damping,
            coordinate: (0..n).collect(),
            modal: map.modal_rows(),
            note: format!("{n} DoFs as given"),
        });
    };
    if damping.is_some() {
        return Err(ExportError::DampingWithCutOff);
    }
    let mut named: Vec<usize> =
        map.rows().into_iter().filter(|(what, _)| !what.starts_with("modal")).map(|(_, r)| r - 1).collect();
    named.sort_unstable();
    named.dedup();
    let interface: Vec<InterfaceDof> = named.iter().map(|&r| InterfaceDof::Row(r)).collect();
    let options = mvms::structure::eigen::LanczosOptions { max_frequency: cut_off, ..Default::default() };
    let cb = CraigBampton::reduce(k, m, &interface, &options).map_err(|e| ExportError::Reduction(e.to_string()))?;
    let mut coordinate = vec![usize::MAX; n];
    for (b, &r) in named.iter().enumerate() {
        coordinate[r] = b;
    }
    let note = format!(
        "reduced from {n} DoFs: {} interface DoFs and {} fixed-interface modes up to {cut_off} Hz",
        cb.boundary_len(),
        cb.modal_len()
    );
    Ok(Coordinates {
        mass: (&cb.mass + cb.mass.transpose()) * 0.5,
        stiffness: (&cb.stiffness + cb.stiffness.transpose()) * 0.5,
        damping: None,
        coordinate,
        modal: (cb.boundary_len()..cb.mass.nrows()).collect(),
        note,
    })
}

/// A folder of its own for one check's copies of resources, removed when dropped. Each is
/// named by the process and a counter, so that exports on several threads of one process (the
/// unit tests, a program that uses this crate) never share one.
struct Scratch(PathBuf);

impl Scratch {
    fn new() -> Result<Scratch, ExportError> {
        static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
        let count = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let folder = std::env::temp_dir().join(format!("mvms-export-plant-{}-{count}", std::process::id()));
        std::fs::create_dir_all(&folder).map_err(|e| write_error(&folder, e))?;
        Ok(Scratch(folder))
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Why a model cannot stand on the resources it was given.
enum Initialisation {
    /// It cannot be created on them (fmi2Instantiate would fail).
    Create(String),
    /// It is created, and its initialisation refuses them (fmi2ExitInitializationMode would).
    Initialise(String),
}

impl Initialisation {
    fn text(self) -> String {
        match self {
            Initialisation::Create(why) | Initialisation::Initialise(why) => why,
        }
    }
}

/// Creates and initialises `identifier`'s model on the resources in `folder`, as
/// fmi2Instantiate and fmi2ExitInitializationMode would.
fn initialise(identifier: &str, folder: &Path) -> Result<(), Initialisation> {
    let spec = mvms::models::find_by_identifier(identifier)
        .ok_or_else(|| Initialisation::Create(format!("this build has no {identifier}")))?;
    let mut model = (spec.create)(Resources(Some(folder))).map_err(|e| Initialisation::Create(e.to_string()))?;
    let mut values = Values::from_start(&(spec.variables)());
    model.start_values(&mut values);
    model.initialize(&mut values, 0.0).map_err(|e| Initialisation::Initialise(e.to_string()))
}

/// Creates and initialises the MvmsCB model on `data` with its defaults, so that a plant the
/// FMU would refuse is refused here.
fn check_as_the_fmu_would(data: &PlantData) -> Result<(), ExportError> {
    let scratch = Scratch::new()?;
    let path = scratch.0.join(mvms::models::mvms_cb::RESOURCE);
    data.write(&path).map_err(|e| write_error(&path, e))?;
    initialise("MvmsCB", &scratch.0).map_err(|e| match e {
        Initialisation::Create(why) => ExportError::Model(why),
        Initialisation::Initialise(why) => ExportError::FmuWouldRefuse(why),
    })
}

/// The FMU at `path`, every entry in memory.
///
/// # Errors
/// [`ExportError::Archive`]: it cannot be read or is not a zip archive.
pub fn read_template(path: &Path) -> Result<Archive, ExportError> {
    Archive::read(path, Compression::Deflated).map_err(|e| {
        ExportError::Archive(match e {
            ArchiveError::Io { .. } => format!("{e} (build the FMUs with `cargo build --release`, or give --template)"),
            other => other.to_string(),
        })
    })
}

/// What [`write_fmus`] wrote.
pub struct Exported {
    pub fmu: PathBuf,
    /// The plant file the FMU carries, beside it.
    pub plant_file: PathBuf,
    pub geometry: GeometryOutcome,
    pub controllers: Vec<ControllerOutcome>,
}

/// The plant's geometry, or why it has none.
pub enum GeometryOutcome {
    Written {
        path: PathBuf,
        data: Box<GeometryData>,
        /// Why the IUT wrench estimate could not be fitted (then the MPLAT controller uses the
        /// rigid-body one).
        no_estimate: Option<String>,
    },
    /// The plant is not free (or lacks a sensor set the geometry needs): no geometry.json,
    /// and no controllers.
    None { reason: String },
}

/// One six-DoF controller repackaged with the plant's geometry, or why not.
pub enum ControllerOutcome {
    Written {
        identifier: &'static str,
        path: PathBuf,
    },
    /// The controller, initialised on the geometry, refuses it.
    Refused {
        identifier: &'static str,
        reason: String,
    },
    /// No such FMU beside the template.
    NoTemplate {
        identifier: &'static str,
        template: PathBuf,
    },
}

/// Writes MvmsCB.fmu (`template` with the plant and its defaults as start values),
/// plant.mvmsplant and, when the plant has a geometry, geometry.json and the six-DoF
/// controllers beside the template repackaged with it, into `output`. Files of an earlier
/// export that would not describe this plant are removed.
///
/// # Errors
/// [`ExportError`]: the template is not an MvmsCB FMU or cannot be read, its description
/// cannot be edited, a file cannot be written.
pub fn write_fmus(plant: &Plant, map: &DofMap, template: &Path, output: &Path) -> Result<Exported, ExportError> {
    let data = &plant.data;
    // The template must be an MvmsCB FMU: another one would be packaged with this plant and
    // fail only when someone instantiates it. Read once: its description is checked and
    // edited, and the archive repackaged.
    let mut archive = read_template(template)?;
    let xml = archive.text("modelDescription.xml").map_err(|e| ExportError::Archive(e.to_string()))?;
    if !xml.contains("modelIdentifier=\"MvmsCB\"") {
        return Err(ExportError::NotMvmsCb(template.display().to_string()));
    }
    let xml = fmi2_schema::edit::with_start_values(xml, &data.defaults)
        .map_err(|e| ExportError::Archive(format!("the template's {e}")))?;
    std::fs::create_dir_all(output).map_err(|e| write_error(output, e))?;
    let plant_file = output.join("plant.mvmsplant");
    data.write(&plant_file).map_err(|e| write_error(&plant_file, e))?;
    let resource = format!("resources/{}", mvms::models::mvms_cb::RESOURCE);
    let fmu = output.join("MvmsCB.fmu");
    for (name, bytes) in [(resource.as_str(), data.to_bytes()), ("modelDescription.xml", xml.into_bytes())] {
        archive.replace(name, bytes).map_err(|e| ExportError::Archive(e.to_string()))?;
    }
    archive.write(&fmu).map_err(|e| ExportError::Archive(e.to_string()))?;
    let geometry = write_geometry(plant, map, output)?;
    let mut controllers = Vec::new();
    if let GeometryOutcome::Written { data, .. } = &geometry {
        // The bytes of geometry.json, as GeometryData::write wrote them.
        let bytes = data.to_json().into_bytes();
        for identifier in ["VibisioController", "MplatController"] {
            controllers.push(export_controller(identifier, template, &bytes, output)?);
        }
    }
    Ok(Exported { fmu, plant_file, geometry, controllers })
}

/// The geometry of the plant from its stiffness and ports (docs/models.md 2.10), with the
/// masses the DOF map gives, written to geometry.json. A plant that is not free gets none.
fn write_geometry(plant: &Plant, map: &DofMap, output: &Path) -> Result<GeometryOutcome, ExportError> {
    let data = &plant.data;
    let mass = |m: &Option<[[f64; 6]; 6]>| m.map(|m| DMatrix::from_fn(6, 6, |i, j| m[i][j]));
    let path = output.join("geometry.json");
    match mvms::structure::geometry::Geometry::of_with_ends(data, &plant.ends) {
        Ok(geometry) => {
            // The fitted estimate is optional: without it the MPLAT controller measures with the
            // rigid-body estimate, so a plant it cannot be fitted on still gets its controllers.
            let xi = mvms::structure::wrench_estimate::DEFAULT_XI;
            let (wrench_estimate, no_estimate) = match mvms::structure::wrench_estimate::fit(data, &geometry, xi) {
                Ok(estimate) => (estimate, None),
                Err(e) => (None, Some(e.to_string())),
            };
            let file = GeometryData {
                description: format!("geometry of {}", data.description),
                geometry,
                vibisio_mass: mass(&map.vibisio_mass),
                mplat_mass: mass(&map.mplat_mass),
                wrench_estimate,
            };
            file.write(&path).map_err(|e| write_error(&path, e))?;
            Ok(GeometryOutcome::Written { path, data: Box::new(file), no_estimate })
        }
        Err(e) => {
            // A geometry.json or controllers of an earlier export would not describe this plant.
            for stale in ["geometry.json", "VibisioController.fmu", "MplatController.fmu"] {
                remove_stale(&output.join(stale))?;
            }
            Ok(GeometryOutcome::None { reason: e.to_string() })
        }
    }
}

fn remove_stale(path: &Path) -> Result<(), ExportError> {
    if path.exists() {
        std::fs::remove_file(path).map_err(|e| write_error(path, e))?;
    }
    Ok(())
}

/// `identifier`.fmu (beside the MvmsCB template) repackaged with this plant's geometry, so that
/// the six-DoF loops run on the user's plant as they do on the reference one. The controller is
/// created and initialised on the new geometry first: a geometry that lacks what it needs (a
/// plant without seismometers has no seismometer mapping, a DOF map without mplat_mass no
/// MPLAT mass) is reported, and no controller is written for it.
fn export_controller(
    identifier: &'static str,
    template: &Path,
    geometry: &[u8],
    output: &Path,
) -> Result<ControllerOutcome, ExportError> {
    let fmu = output.join(format!("{identifier}.fmu"));
    let source = template.with_file_name(format!("{identifier}.fmu"));
    if !source.exists() {
        remove_stale(&fmu)?;
        return Ok(ControllerOutcome::NoTemplate { identifier, template: template.to_path_buf() });
    }
    // Read once: its resources are checked with the geometry, and the archive repackaged. A
    // source that cannot be read is one more reason not to repackage it.
    let scratch = Scratch::new()?;
    let folder = &scratch.0;
    let checked = read_template(&source).map_err(|e| e.to_string()).and_then(|archive| {
        let spec =
            mvms::models::find_by_identifier(identifier).ok_or_else(|| format!("this build has no {identifier}"))?;
        for resource in spec.resource_files {
            let text = archive.text(&format!("resources/{resource}")).map_err(|e| e.to_string())?;
            std::fs::write(folder.join(resource), text).map_err(|e| e.to_string())?;
        }
        std::fs::write(folder.join(mvms::models::GEOMETRY_RESOURCE), geometry).map_err(|e| e.to_string())?;
        initialise(identifier, folder).map_err(Initialisation::text)?;
        Ok(archive)
    });
    match checked {
        Ok(mut archive) => {
            let resource = format!("resources/{}", mvms::models::GEOMETRY_RESOURCE);
            archive.replace(&resource, geometry.to_vec()).map_err(|e| ExportError::Archive(e.to_string()))?;
            archive.write(&fmu).map_err(|e| ExportError::Archive(e.to_string()))?;
            Ok(ControllerOutcome::Written { identifier, path: fmu })
        }
        Err(why) => {
            remove_stale(&fmu)?;
            // Name the files the user has, not the check's temporary copies.
            let why = why
                .replace(
                    &folder.join(mvms::models::GEOMETRY_RESOURCE).display().to_string(),
                    &output.join("geometry.json").display().to_string(),
                )
                .replace(&folder.display().to_string(), &format!("{}: resources", source.display()));
            Ok(ControllerOutcome::Refused { identifier, reason: why })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A foot (rows 1-3) on springs under a top plate (rows 4-9, its rotations on springs to
    /// the frame), and a 1 kg mass on a spring above the top plate's z (row 10, which the map
    /// does not name): 10 DoFs, and the map of the foot and the top plate. Every stiffness and
    /// mass differs from axis to axis, so that no two modes share a frequency.
    fn small_plant() -> (Triplets, Triplets, DofMap) {
        let spring = |k: &mut Triplets, a: usize, b: usize, value: f64| {
            k.entries.extend([(a, a, value), (b, b, value), (a, b, -value), (b, a, -value)]);
        };
        let mut k = Triplets::new(10, 10);
        for (i, value) in [1.0e4, 1.3e4, 2.1e4].into_iter().enumerate() {
            spring(&mut k, i, i + 3, value);
        }
        for (i, value) in [50.0, 70.0, 95.0].into_iter().enumerate() {
            k.entries.push((i + 6, i + 6, value));
        }
        spring(&mut k, 5, 9, 3.0e3);
        let mut m = Triplets::new(10, 10);
        for (i, mass) in [10.0, 11.0, 12.0, 100.0, 103.0, 107.0, 5.0, 5.5, 6.5, 1.0].into_iter().enumerate() {
            m.entries.push((i, i, mass));
        }
        let map = DofMap { feet: vec![[1, 2, 3]], top_plate: [4, 5, 6, 7, 8, 9], ..DofMap::default() };
        (k, m, map)
    }

    /// The undamped natural frequencies squared of (K, M), ascending: the eigenvalues of
    /// L^-1 K L^-T with M = L L^T.
    fn eigenvalues(k: &DMatrix<f64>, m: &DMatrix<f64>) -> Vec<f64> {
        let l = m.clone().cholesky().unwrap().l();
        let inverse = l.try_inverse().unwrap();
        let scaled = &inverse * k * inverse.transpose();
        let mut values: Vec<f64> =
            ((&scaled + scaled.transpose()) * 0.5).symmetric_eigenvalues().iter().copied().collect();
        values.sort_by(f64::total_cmp);
        values
    }

    fn request<'a>(k: &'a Triplets, m: &'a Triplets, map: &'a DofMap) -> Request<'a> {
        Request { stiffness: k, mass: m, damping: None, map, map_path: Path::new("map.toml"), xi: 0.05, cut_off: None }
    }

    #[test]
    fn a_plant_holds_the_matrices_the_ground_groups_and_the_damping_ratio_it_was_given() {
        let (k, m, map) = small_plant();
        // Without modal rows the FMU's default modal damping has nothing to damp: the plant
        // brings its own damping matrix (0.1 % of the stiffness), which becomes its default.
        let mut c = k.clone();
        c.entries.iter_mut().for_each(|e| e.2 *= 1e-3);
        let plant = build_plant(&Request { damping: Some((&c, Path::new("c.mtx"))), ..request(&k, &m, &map) }).unwrap();
        let data = &plant.data;
        assert_eq!(data.dofs(), 10);
        assert_eq!(data.stiffness, k.to_dense());
        assert_eq!(data.mass, m.to_dense());
        // One ground group per axis, holding the foot's row along it.
        let rows: Vec<Vec<usize>> = data.ground.iter().map(|g| g.rows.clone()).collect();
        assert_eq!(rows, vec![vec![0], vec![1], vec![2]]);
        assert_eq!(data.defaults, vec![("xi".to_string(), 0.05), ("damping".to_string(), 5.0)]);
        assert_eq!(data.damping.as_ref(), Some(&c.to_dense()));
        // No actuator, seismometer, interferometer or VIBISIO in the map: their ports are absent.
        assert!(plant.absent.iter().any(|p| p.contains("ACT_VB")), "{:?}", plant.absent);
        assert!(data.description.contains("10 DoFs as given"));
    }

    /// Craig-Bampton onto the rows the map names, keeping the one fixed-interface mode (the
    /// 1 kg mass on its spring, 8.7 Hz against the held top plate), keeps every mode: the
    /// reduced plant has the full plant's frequencies.
    #[test]
    fn a_reduction_that_keeps_every_mode_keeps_the_frequencies() {
        let (k, m, map) = small_plant();
        let reduced = build_plant(&Request { cut_off: Some(100.0), ..request(&k, &m, &map) }).unwrap();
        assert_eq!((reduced.data.dofs(), reduced.data.modal.clone()), (10, vec![9]));
        assert!(reduced.data.description.contains("9 interface DoFs and 1 fixed-interface modes"));
        let full = eigenvalues(&k.to_dense(), &m.to_dense());
        let cb = eigenvalues(&reduced.data.stiffness, &reduced.data.mass);
        for (a, b) in full.iter().zip(&cb) {
            assert!((a - b).abs() <= 1e-9 * full[9], "{full:?} against {cb:?}");
        }
        // Below the internal mode's frequency, it is left out and the plant has 9 DoFs.
        let truncated = build_plant(&Request { cut_off: Some(5.0), ..request(&k, &m, &map) }).unwrap();
        assert_eq!(truncated.data.dofs(), 9);
    }

    #[test]
    fn a_damping_ratio_a_damping_matrix_or_a_map_that_cannot_be_is_refused_by_name() {
        let (k, m, map) = small_plant();
        let refused = |r: Request| build_plant(&r).err().map(|e| e.to_string()).unwrap_or_default();
        assert!(refused(Request { xi: -0.1, ..request(&k, &m, &map) }).contains("--xi -0.1"));
        assert!(refused(Request { xi: f64::NAN, ..request(&k, &m, &map) }).contains("--xi NaN"));
        let mut negative = Triplets::new(10, 10);
        negative.entries.push((0, 0, -1.0));
        let path = Path::new("c.mtx");
        let message = refused(Request { damping: Some((&negative, path)), ..request(&k, &m, &map) });
        assert!(message.starts_with("c.mtx: the damping matrix is not positive semi-definite"), "{message}");
        let small = Triplets::new(2, 2);
        let message = refused(Request { damping: Some((&small, path)), ..request(&k, &m, &map) });
        assert_eq!(message, "c.mtx: the damping is 2 x 2, the stiffness 10 x 10");
        let mut good = k.clone();
        good.entries.iter_mut().for_each(|e| e.2 *= 1e-3);
        let message = refused(Request { damping: Some((&good, path)), cut_off: Some(100.0), ..request(&k, &m, &map) });
        assert!(message.starts_with("--damping with --cut-off"), "{message}");
        let outside = DofMap { top_plate: [4, 5, 6, 7, 8, 11], ..map.clone() };
        let message = refused(request(&k, &m, &outside));
        assert!(message.starts_with("map.toml: ") && message.contains("11"), "{message}");
        // A damping matrix that is positive semi-definite is taken, and chosen by default.
        let damped = build_plant(&Request { damping: Some((&good, path)), ..request(&k, &m, &map) }).unwrap();
        assert!(damped.data.damping.is_some() && damped.data.defaults.contains(&("damping".to_string(), 5.0)));
    }

    #[test]
    fn only_a_matrix_without_negative_eigenvalues_passes_as_damping() {
        let symmetric = |a: f64, b: f64| DMatrix::from_row_slice(2, 2, &[a, b, b, a]);
        assert!(check_positive_semi_definite(&symmetric(2.0, -1.0)).is_ok()); // eigenvalues 1, 3
        assert!(check_positive_semi_definite(&symmetric(1.0, 1.0)).is_ok()); // 0, 2
        let refused = check_positive_semi_definite(&symmetric(1.0, 2.0)).unwrap_err(); // -1, 3
        assert!(refused.contains("lowest eigenvalue is -1.000000e0"), "{refused}");
    }
}
