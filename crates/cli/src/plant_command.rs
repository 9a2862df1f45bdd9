//! `mvms reference-plants` and `mvms export-plant`: the plant data the structural FMUs carry,
//! from the reference model or from a user's matrices.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;

use mvms::io::dof_map::{mass_rows, Actuator, Beam, DofMap, MapPorts, Point, Reading};
use mvms::structure::reference::{ReferenceModel, ReferenceOptions};
use mvms::structure::reference_plant::{condensed_plant, craig_bampton_plant, reference_geometry};

#[derive(Args)]
pub struct ReferencePlantsArgs {
    /// Cells per plate side of the reference model (8: 2,163 DoFs).
    #[arg(long, default_value_t = 8)]
    cells: usize,
    /// Fixed-interface modes of the Craig-Bampton plant up to this frequency, Hz.
    #[arg(long, default_value_t = 500.0)]
    cut_off: f64,
    /// Directory to write mvms_cb.plant and mvms_condensed_cb.plant (the project's data/).
    #[arg(long)]
    output: PathBuf,
    /// Also write the Craig-Bampton plant's matrices (stiffness.mtx, mass.mtx) and its DOF
    /// map (dof_map.toml) here: the input `mvms export-plant` takes. The seismometers and the
    /// VIBISIO centre, which are no DoFs of the reduced plant, are written as the weighted
    /// sums of its rows that recover them (their rows of the reduction's transformation).
    #[arg(long)]
    matrices: Option<PathBuf>,
}

pub fn reference_plants(args: &ReferencePlantsArgs) -> Result<(), String> {
    let begin = Instant::now();
    let reference = ReferenceModel::build(&ReferenceOptions { cells: args.cells, ..ReferenceOptions::default() })
        .map_err(|e| e.to_string())?;
    std::fs::create_dir_all(&args.output).map_err(|e| format!("{}: {e}", args.output.display()))?;
    for (file, data) in [
        ("mvms_cb.plant", craig_bampton_plant(&reference, args.cut_off)),
        ("mvms_condensed_cb.plant", condensed_plant(&reference)),
    ] {
        let mut data = data.map_err(|e| e.to_string())?;
        if file == "mvms_cb.plant" {
            data.decompositions = mvms::models::mvms_cb::decompositions(&data).map_err(|e| e.to_string())?;
        }
        let path = args.output.join(file);
        data.write(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        println!(
            "{}: {} DoFs, {} ports, {} stored modal decompositions; {}",
            path.display(),
            data.dofs(),
            data.ports.len(),
            data.decompositions.len(),
            data.description
        );
        if file == "mvms_cb.plant" {
            let geometry = reference_geometry(&reference, &data).map_err(|e| e.to_string())?;
            if let Some(folder) = &args.matrices {
                write_matrices(&data, &geometry, folder)?;
            }
            let path = args.output.join(mvms::models::GEOMETRY_RESOURCE);
            geometry.write(&path).map_err(|e| format!("{}: {e}", path.display()))?;
            print_geometry(&path, &geometry);
        }
    }
    println!("built in {:.1} s", begin.elapsed().as_secs_f64());
    Ok(())
}

/// What a geometry file holds, with the condition numbers of the kinematics it inverts and the
/// wrench estimate's fit.
fn print_geometry(path: &std::path::Path, file: &mvms::structure::geometry::GeometryData) {
    let geometry = &file.geometry;
    let parts = [
        ("seismometers", &geometry.seismometers),
        ("interferometers", &geometry.interferometers),
        ("VIBISIO actuators", &geometry.vibisio_actuators),
        ("MPLAT actuators", &geometry.mplat_actuators),
    ];
    let mut listed: Vec<String> = parts
        .iter()
        .map(|(what, m)| match m {
            Some(m) => format!("{what} (condition number {:.2})", m.condition),
            None => format!("no {what}"),
        })
        .collect();
    let (low, high) = mvms::structure::wrench_estimate::REPORT_BAND;
    listed.push(match &file.wrench_estimate {
        Some(e) => format!(
            "the IUT wrench estimate fitted at xi = {} (condition number {:.0}; from {low} to {high} Hz, \
             within {:.3} dB, cross-talk {:.1e}, ground {:.1e} per m/s^2)",
            e.xi, e.mapping.condition, e.gain_error_db, e.leak, e.ground_leak
        ),
        None => "no fitted IUT wrench estimate (it needs all four seismometers, the interferometers and both sets of coils): the MPLAT controller uses the rigid-body one".into(),
    });
    println!("{}: {}", path.display(), listed.join(", "));
}

/// Writes K, M as Matrix Market and the DOF map of every port, with the bodies' masses of the
/// geometry.
fn write_matrices(
    data: &mvms::structure::plant_data::PlantData,
    geometry: &mvms::structure::geometry::GeometryData,
    folder: &std::path::Path,
) -> Result<(), String> {
    use mvms::structure::ports::{
        ACTUATOR_LABELS, INTERFEROMETER_PORTS, SEISMOMETER_PORTS, TOP_PLATE_PORTS, VIBISIO_PORTS,
    };
    std::fs::create_dir_all(folder).map_err(|e| format!("{}: {e}", folder.display()))?;
    for (name, matrix) in [("stiffness.mtx", &data.stiffness), ("mass.mtx", &data.mass)] {
        let path = folder.join(name);
        let text = mvms::io::matrix_market::to_text(&mvms::sparse::Triplets::from_dense(matrix));
        mvms_files::write_atomically(&path, text.as_bytes()).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    let port = |name: &str| data.port(name).map(|p| &p.vector).ok_or(format!("the plant has no port {name}"));
    // The 1-based row where a port holds `sign`.
    let row = |name: &str, sign: f64| -> Result<usize, String> {
        port(name)?.iter().position(|&x| x == sign).map(|r| r + 1).ok_or(format!("port {name} is not a row"))
    };
    // A port that is one row at +1 is that row; any other is the weighted sum of rows that
    // recovers it, written with every digit so that the export gets the same port bit for bit.
    let reading = |name: &str| port(name).map(|v| Reading::of_vector(v.as_slice()));
    let readings = |names: &[&str]| -> Result<Vec<Reading>, String> { names.iter().map(|n| reading(n)).collect() };
    let fixed = |v: Vec<Reading>| -> [Reading; 3] { v.try_into().expect("three axes") };
    let actuator = ACTUATOR_LABELS
        .iter()
        .map(|label| {
            Ok(Actuator {
                label: (*label).into(),
                coil: Point::Row(row(label, 1.0)?),
                body: Point::Row(row(label, -1.0)?),
                axis: None,
            })
        })
        .collect::<Result<_, String>>()?;
    let mut top_plate = [0; 6];
    for (d, name) in TOP_PLATE_PORTS.iter().enumerate() {
        top_plate[d] = row(name, 1.0)?;
    }
    let map = DofMap {
        description: "MVMS reference model, Craig-Bampton plant".into(),
        actuator,
        feet: (0..data.ground[0].rows.len()).map(|k| std::array::from_fn(|d| data.ground[d].rows[k] + 1)).collect(),
        top_plate,
        vibisio: Some(readings(&VIBISIO_PORTS)?.try_into().expect("six axes")),
        seismometer: SEISMOMETER_PORTS.chunks(3).map(|axes| readings(axes).map(fixed)).collect::<Result<_, _>>()?,
        interferometer: INTERFEROMETER_PORTS
            .iter()
            .map(|p| Ok(Beam::Rows([row(p, -1.0)?, row(p, 1.0)?])))
            .collect::<Result<_, String>>()?,
        modal: match (data.modal.first(), data.modal.last()) {
            (Some(first), Some(last)) => vec![[first + 1, last + 1]],
            _ => Vec::new(),
        },
        vibisio_mass: geometry.vibisio_mass.as_ref().and_then(mass_rows),
        mplat_mass: geometry.mplat_mass.as_ref().and_then(mass_rows),
    };
    let map = map.to_toml("DOF map of the reference Craig-Bampton plant (1-based rows of stiffness.mtx and mass.mtx)");
    let path = folder.join("dof_map.toml");
    mvms_files::write_atomically(&path, map.as_bytes()).map_err(|e| format!("{}: {e}", path.display()))?;
    println!("{}: stiffness.mtx, mass.mtx and dof_map.toml of the Craig-Bampton plant", folder.display());
    Ok(())
}

#[derive(Args)]
pub struct ExportPlantArgs {
    #[command(flatten)]
    matrices: super::structure_command::MatrixPair,
    /// Damping matrix (same formats); without it the FMU damps modally with --xi.
    #[arg(long)]
    damping: Option<PathBuf>,
    /// Variable or matrix name of the damping, when the file holds several.
    #[arg(long)]
    damping_variable: Option<String>,
    /// The DOF map (TOML): which rows are actuator coils and bodies with their labels, feet,
    /// top-plate centre, VIBISIO centre, seismometers, interferometers, and which are modal.
    /// See the README, "Exporting a plant".
    #[arg(long)]
    dof_map: PathBuf,
    /// Modal damping ratio, the exported FMU's start value of `xi`.
    #[arg(long, default_value_t = 0.05)]
    xi: f64,
    /// Reduce full matrices first: Craig-Bampton onto every row the map names, with the
    /// fixed-interface modes up to this frequency, Hz.
    #[arg(long)]
    cut_off: Option<f64>,
    /// The MvmsCB.fmu to repackage (default: fmu/MvmsCB.fmu of this build). The
    /// VibisioController.fmu and MplatController.fmu beside it are repackaged with the plant's
    /// geometry, when it has what each needs.
    #[arg(long)]
    template: Option<PathBuf>,
    /// Directory to write MvmsCB.fmu and plant.mvmsplant (the plant file it carries), and
    /// geometry.json with the six-DoF controllers that carry it.
    #[arg(long)]
    output: PathBuf,
}

/// The damping matrix of `--damping`, checked: symmetric, as large as the stiffness, and
/// positive semi-definite (it takes energy out).
fn read_damping(args: &ExportPlantArgs, n: usize) -> Result<Option<nalgebra::DMatrix<f64>>, String> {
    Ok(match &args.damping {
        Some(path) => {
            let c = super::read_matrix(path, args.damping_variable.as_deref())?;
            mvms::structure::craig_bampton::check_symmetric("damping matrix", &c)
                .map_err(|e| format!("{}: {e}", path.display()))?;
            if (c.rows, c.cols) != (n, n) {
                return Err(format!(
                    "{}: the damping is {} x {}, the stiffness {n} x {n}",
                    path.display(),
                    c.rows,
                    c.cols
                ));
            }
            let dense = c.to_dense();
            check_positive_semi_definite(&dense).map_err(|e| format!("{}: {e}", path.display()))?;
            Some(dense)
        }
        None => None,
    })
}

/// The plant's matrices and where each row of the map went in them.
struct Coordinates {
    mass: nalgebra::DMatrix<f64>,
    stiffness: nalgebra::DMatrix<f64>,
    damping: Option<nalgebra::DMatrix<f64>>,
    /// The plant coordinate of each 0-based row of the given matrices.
    coordinate: Vec<usize>,
    modal: Vec<usize>,
    /// How the plant was made, for its description.
    note: String,
}

/// Rows as the plant file sees them: the original ones, or with `cut_off` their Craig-Bampton
/// coordinates (every row the map names is an interface DoF).
fn plant_coordinates(
    k: &mvms::io::matrix::Triplets,
    m: &mvms::io::matrix::Triplets,
    damping: Option<nalgebra::DMatrix<f64>>,
    map: &DofMap,
    cut_off: Option<f64>,
) -> Result<Coordinates, String> {
    let n = k.rows;
    Ok(match cut_off {
        None => {
            let modal = map.modal_rows();
            Coordinates {
                mass: m.to_dense(),
                stiffness: k.to_dense(),
                damping,
                coordinate: (0..n).collect(),
                modal,
                note: format!("{n} DoFs as given"),
            }
        }
        Some(cut_off) => {
            use mvms::structure::craig_bampton::{CraigBampton, InterfaceDof};
            if damping.is_some() {
                return Err(
                    "--damping with --cut-off: a damping matrix is not reduced; damp the reduced plant modally (--xi)"
                        .into(),
                );
            }
            let mut named: Vec<usize> =
                map.rows().into_iter().filter(|(what, _)| !what.starts_with("modal")).map(|(_, r)| r - 1).collect();
            named.sort_unstable();
            named.dedup();
            let interface: Vec<InterfaceDof> = named.iter().map(|&r| InterfaceDof::Row(r)).collect();
            let cb = CraigBampton::reduce(
                k,
                m,
                &interface,
                &mvms::structure::eigen::LanczosOptions { max_frequency: cut_off, ..Default::default() },
            )
            .map_err(|e| e.to_string())?;
            let mut coordinate = vec![usize::MAX; n];
            for (b, &r) in named.iter().enumerate() {
                coordinate[r] = b;
            }
            let note = format!(
                "reduced from {n} DoFs: {} interface DoFs and {} fixed-interface modes up to {cut_off} Hz",
                cb.boundary_len(),
                cb.modal_len()
            );
            let modal = (cb.boundary_len()..cb.mass.nrows()).collect();
            Coordinates {
                mass: (&cb.mass + cb.mass.transpose()) * 0.5,
                stiffness: (&cb.stiffness + cb.stiffness.transpose()) * 0.5,
                damping: None,
                coordinate,
                modal,
                note,
            }
        }
    })
}

pub fn export_plant(args: &ExportPlantArgs) -> Result<(), String> {
    use mvms::structure::plant_data::PlantData;
    use nalgebra::DMatrix;
    let begin = Instant::now();
    let (k, m) = super::structure_command::read_pair(&args.matrices)?;
    let map = DofMap::read(&args.dof_map).map_err(|e| e.to_string())?;
    if !(args.xi >= 0.0 && args.xi.is_finite()) {
        return Err(format!("--xi {}: a damping ratio is zero or positive", args.xi));
    }
    let n = k.rows;
    map.check(n).map_err(|e| format!("{}: {e}", args.dof_map.display()))?;
    let damping = read_damping(args, n)?;
    let Coordinates { mass, stiffness, damping, coordinate, modal, note } =
        plant_coordinates(&k, &m, damping, &map, args.cut_off)?;
    let MapPorts { ports, absent, ends } = map.ports(&coordinate, mass.nrows());
    let ground = map.ground(&coordinate);
    let mut defaults = vec![("xi".to_string(), args.xi)];
    if damping.is_some() {
        defaults.push(("damping".to_string(), 5.0));
    }
    let description = if map.description.is_empty() {
        format!("user plant ({note})")
    } else {
        format!("{} ({note})", map.description)
    };
    let data = PlantData {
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
    data.check().map_err(|e| format!("{}: {e}", args.dof_map.display()))?;

    // The FMU's own checks, on its own code path (instantiate the model and initialise it),
    // before anything is written: a refused plant leaves the output folder as it was.
    check_as_the_fmu_would(&data)?;
    let mut data = data;
    data.decompositions = mvms::models::mvms_cb::decompositions(&data).map_err(|e| e.to_string())?;
    // The template must be an MvmsCB FMU: another one would be packaged with this plant and
    // fail only when someone instantiates it.
    let template = args.template.clone().unwrap_or_else(|| super::repackage::default_template("MvmsCB.fmu"));
    // Read once: its description is checked and edited, and the archive repackaged.
    let mut archive = super::repackage::read(&template)?;
    let xml = archive.text("modelDescription.xml").map_err(|e| e.to_string())?;
    if !xml.contains("modelIdentifier=\"MvmsCB\"") {
        return Err(format!(
            "{}: the template is not an MvmsCB FMU (its modelDescription.xml names another model)",
            template.display()
        ));
    }
    let xml = with_start_values(xml, &data.defaults)?;
    std::fs::create_dir_all(&args.output).map_err(|e| format!("{}: {e}", args.output.display()))?;
    let plant_path = args.output.join("plant.mvmsplant");
    data.write(&plant_path).map_err(|e| format!("{}: {e}", plant_path.display()))?;
    let resource = format!("resources/{}", mvms::models::mvms_cb::RESOURCE);
    let fmu = args.output.join("MvmsCB.fmu");
    for (name, bytes) in [(resource.as_str(), data.to_bytes()), ("modelDescription.xml", xml.into_bytes())] {
        archive.replace(name, bytes).map_err(|e| e.to_string())?;
    }
    archive.write(&fmu).map_err(|e| e.to_string())?;
    println!(
        "{}: {}; {} ports, {} stored modal decompositions",
        fmu.display(),
        data.description,
        data.ports.len(),
        data.decompositions.len()
    );
    if let Some(geometry) = write_user_geometry(&data, &map, &ends, &args.output)? {
        for identifier in ["VibisioController", "MplatController"] {
            export_controller(identifier, &template, &geometry, &args.output)?;
        }
    }
    if !absent.is_empty() {
        println!("not in the DOF map, so these read 0 (or do nothing): {}", absent.join(", "));
    }
    println!("exported in {:.2} s", begin.elapsed().as_secs_f64());
    Ok(())
}

/// The geometry of a user's plant from its stiffness and ports (docs/models.md 2.10), with the
/// masses the DOF map gives, written to geometry.json; its bytes, for the controllers. A plant
/// that is not free gets none, and the command says why.
fn write_user_geometry(
    data: &mvms::structure::plant_data::PlantData,
    map: &DofMap,
    ends: &[(String, nalgebra::DVector<f64>)],
    output: &std::path::Path,
) -> Result<Option<Vec<u8>>, String> {
    use mvms::structure::geometry::GeometryData;
    let mass = |m: &Option<[[f64; 6]; 6]>| m.map(|m| nalgebra::DMatrix::from_fn(6, 6, |i, j| m[i][j]));
    let path = output.join("geometry.json");
    match mvms::structure::geometry::Geometry::of_with_ends(data, ends) {
        Ok(geometry) => {
            // The fitted estimate is optional: without it the MPLAT controller measures with the
            // rigid-body estimate, so a plant it cannot be fitted on still gets its controllers.
            let wrench_estimate = match mvms::structure::wrench_estimate::fit(
                data,
                &geometry,
                mvms::structure::wrench_estimate::DEFAULT_XI,
            ) {
                Ok(estimate) => estimate,
                Err(e) => {
                    println!("{}: no fitted IUT wrench estimate: {e}", path.display());
                    None
                }
            };
            let file = GeometryData {
                description: format!("geometry of {}", data.description),
                geometry,
                vibisio_mass: mass(&map.vibisio_mass),
                mplat_mass: mass(&map.mplat_mass),
                wrench_estimate,
            };
            file.write(&path).map_err(|e| format!("{}: {e}", path.display()))?;
            print_geometry(&path, &file);
            std::fs::read(&path).map(Some).map_err(|e| format!("{}: {e}", path.display()))
        }
        Err(e) => {
            // A geometry.json or controllers of an earlier export would not describe this plant.
            for stale in ["geometry.json", "VibisioController.fmu", "MplatController.fmu"] {
                remove_stale(&output.join(stale))?;
            }
            println!("no geometry.json (the six-DoF controllers need it): {e}");
            Ok(None)
        }
    }
}

fn remove_stale(path: &std::path::Path) -> Result<(), String> {
    if path.exists() {
        std::fs::remove_file(path).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    Ok(())
}

/// `identifier`.fmu (VibisioController or MplatController, beside the MvmsCB template)
/// repackaged with this plant's geometry, so that the six-DoF loops run on the user's plant as
/// they do on the reference one. The controller is created and initialised on the new geometry
/// first, as fmi2Instantiate and fmi2ExitInitializationMode would: a geometry that lacks what
/// it needs (a plant without seismometers has no seismometer mapping, a DOF map without
/// mplat_mass no MPLAT mass) is reported, and no controller is written for it.
fn export_controller(
    identifier: &str,
    template: &std::path::Path,
    geometry: &[u8],
    output: &std::path::Path,
) -> Result<(), String> {
    use mvms::model::{Resources, Values};
    let fmu = output.join(format!("{identifier}.fmu"));
    let source = template.with_file_name(format!("{identifier}.fmu"));
    if !source.exists() {
        remove_stale(&fmu)?;
        println!("no {identifier}.fmu beside {}: not repackaged with this geometry", template.display());
        return Ok(());
    }
    // Read once: its resources are checked with the geometry, and the archive repackaged. A
    // source that cannot be read is one more reason not to repackage it, as before.
    let mut archive = super::repackage::read(&source);
    let folder = tempfile_folder()?;
    let checked = (|| {
        let archive = archive.as_ref().map_err(Clone::clone)?;
        let spec =
            mvms::models::find_by_identifier(identifier).ok_or_else(|| format!("this build has no {identifier}"))?;
        for resource in spec.resource_files {
            let text = archive.text(&format!("resources/{resource}")).map_err(|e| e.to_string())?;
            std::fs::write(folder.join(resource), text).map_err(|e| e.to_string())?;
        }
        std::fs::write(folder.join(mvms::models::GEOMETRY_RESOURCE), geometry).map_err(|e| e.to_string())?;
        let mut model = (spec.create)(Resources(Some(&folder))).map_err(|e| e.to_string())?;
        let mut values = Values::from_start(&(spec.variables)());
        model.start_values(&mut values);
        model.initialize(&mut values, 0.0).map_err(|e| e.to_string())
    })();
    let _ = std::fs::remove_dir_all(&folder);
    match checked {
        Ok(()) => {
            let resource = format!("resources/{}", mvms::models::GEOMETRY_RESOURCE);
            // The check above read it, so it is there.
            let archive = archive.as_mut().map_err(|e| e.clone())?;
            archive.replace(&resource, geometry.to_vec()).map_err(|e| e.to_string())?;
            archive.write(&fmu).map_err(|e| e.to_string())?;
            println!("{}: {identifier} with this plant's geometry", fmu.display());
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
            println!("{identifier} not repackaged: it would refuse this geometry: {why}");
        }
    }
    Ok(())
}

/// A damping matrix dissipates: no eigenvalue below zero (beyond rounding), else the plant
/// feeds energy in and the exported FMU blows up.
fn check_positive_semi_definite(c: &nalgebra::DMatrix<f64>) -> Result<(), String> {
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

/// Creates and initialises the MvmsCB model on `data` with its defaults, as fmi2Instantiate and
/// fmi2ExitInitializationMode would, so that a plant the FMU would refuse is refused here.
fn check_as_the_fmu_would(data: &mvms::structure::plant_data::PlantData) -> Result<(), String> {
    use mvms::model::{Resources, Values};
    use mvms::models::find_by_identifier;
    let folder = tempfile_folder()?;
    let path = folder.join(mvms::models::mvms_cb::RESOURCE);
    data.write(&path).map_err(|e| e.to_string())?;
    let result = (|| {
        let spec = find_by_identifier("MvmsCB").ok_or("this build has no MvmsCB")?;
        let mut model = (spec.create)(Resources(Some(&folder))).map_err(|e| e.to_string())?;
        let mut values = Values::from_start(&(spec.variables)());
        model.start_values(&mut values);
        model.initialize(&mut values, 0.0).map_err(|e| format!("the MvmsCB FMU would refuse this plant: {e}"))
    })();
    let _ = std::fs::remove_dir_all(&folder);
    result
}

fn tempfile_folder() -> Result<PathBuf, String> {
    let folder = std::env::temp_dir().join(format!("mvms-export-plant-{}", std::process::id()));
    std::fs::create_dir_all(&folder).map_err(|e| format!("{}: {e}", folder.display()))?;
    Ok(folder)
}

/// The modelDescription.xml with the start values of the named parameters replaced (the
/// variables, their references and the GUID stay: the binary is the same).
fn with_start_values(xml: &str, defaults: &[(String, f64)]) -> Result<String, String> {
    fmi2_schema::edit::with_start_values(xml, defaults).map_err(|e| format!("the template's {e}"))
}
