//! `mvms reference-plants` and `mvms export-plant`: the plant data the structural FMUs carry,
//! from the reference model or from a user's matrices.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;

use mvms::io::dof_map::{mass_rows, Actuator, Beam, DofMap, Point, Reading};
use mvms::structure::geometry::GeometryData;
use mvms::structure::plant_data::PlantData;
use mvms::structure::reference::{ReferenceModel, ReferenceOptions};
use mvms::structure::reference_plant::{condensed_plant, craig_bampton_plant, reference_geometry};

/// The reference model's mesh and the Craig-Bampton cut-off of the plants in data/.
pub const DEFAULT_CELLS: usize = 8;
pub const DEFAULT_CUT_OFF_HZ: f64 = 500.0;

#[derive(Args)]
pub struct ReferencePlantsArgs {
    /// Cells per plate side of the reference model (8: 2,163 DoFs).
    #[arg(long, default_value_t = DEFAULT_CELLS)]
    cells: usize,
    /// Fixed-interface modes of the Craig-Bampton plant up to this frequency, Hz.
    #[arg(long, default_value_t = DEFAULT_CUT_OFF_HZ)]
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

/// The plant files the structural FMUs carry, built from the reference model.
pub struct ReferencePlants {
    /// MvmsCB's plant (`data/mvms_cb.plant`), with its stored modal decompositions.
    pub craig_bampton: PlantData,
    /// MvmsCondensedCB's plant (`data/mvms_condensed_cb.plant`).
    pub condensed: PlantData,
    /// MvmsCB's geometry (`data/mvms_cb.geometry.json`).
    pub geometry: GeometryData,
}

/// Builds the reference model with `cells` per plate side and reduces it: Craig-Bampton with
/// the fixed-interface modes up to `cut_off` Hz, and the condensed plant (docs/models.md 2.6-2.8).
pub fn build_reference_plants(cells: usize, cut_off: f64) -> Result<ReferencePlants, String> {
    let reference =
        ReferenceModel::build(&ReferenceOptions { cells, ..ReferenceOptions::default() }).map_err(|e| e.to_string())?;
    let mut craig_bampton = craig_bampton_plant(&reference, cut_off).map_err(|e| e.to_string())?;
    craig_bampton.decompositions = mvms::models::mvms_cb::decompositions(&craig_bampton).map_err(|e| e.to_string())?;
    let condensed = condensed_plant(&reference).map_err(|e| e.to_string())?;
    let geometry = reference_geometry(&reference, &craig_bampton).map_err(|e| e.to_string())?;
    Ok(ReferencePlants { craig_bampton, condensed, geometry })
}

pub fn reference_plants(args: &ReferencePlantsArgs) -> Result<(), String> {
    let begin = Instant::now();
    let plants = build_reference_plants(args.cells, args.cut_off)?;
    std::fs::create_dir_all(&args.output).map_err(|e| format!("{}: {e}", args.output.display()))?;
    for (file, data) in [("mvms_cb.plant", &plants.craig_bampton), ("mvms_condensed_cb.plant", &plants.condensed)] {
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
    }
    if let Some(folder) = &args.matrices {
        write_matrices(&plants.craig_bampton, &plants.geometry, folder)?;
    }
    let path = args.output.join(mvms::models::GEOMETRY_RESOURCE);
    plants.geometry.write(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    print_geometry(&path, &plants.geometry);
    println!("built in {:.1} s", begin.elapsed().as_secs_f64());
    Ok(())
}

/// What a geometry file holds, with the condition numbers of the kinematics it inverts and the
/// wrench estimate's fit.
fn print_geometry(path: &std::path::Path, file: &GeometryData) {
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
fn write_matrices(data: &PlantData, geometry: &GeometryData, folder: &std::path::Path) -> Result<(), String> {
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

pub fn export_plant(args: &ExportPlantArgs) -> Result<(), String> {
    use mvms_plant_export::{build_plant, write_fmus, ControllerOutcome, GeometryOutcome, Request};
    let begin = Instant::now();
    let (k, m) = super::structure_command::read_pair(&args.matrices)?;
    let map = DofMap::read(&args.dof_map).map_err(|e| e.to_string())?;
    let damping = match &args.damping {
        Some(path) => Some((super::read_matrix(path, args.damping_variable.as_deref())?, path.as_path())),
        None => None,
    };
    let request = Request {
        stiffness: &k,
        mass: &m,
        damping: damping.as_ref().map(|(c, path)| (c, *path)),
        map: &map,
        map_path: &args.dof_map,
        xi: args.xi,
        cut_off: args.cut_off,
    };
    let plant = build_plant(&request).map_err(|e| e.to_string())?;
    let template = args.template.clone().unwrap_or_else(|| super::repackage::default_template("MvmsCB.fmu"));
    let exported = write_fmus(&plant, &map, &template, &args.output).map_err(|e| e.to_string())?;
    let data = &plant.data;
    println!(
        "{}: {}; {} ports, {} stored modal decompositions",
        exported.fmu.display(),
        data.description,
        data.ports.len(),
        data.decompositions.len()
    );
    match &exported.geometry {
        GeometryOutcome::Written { path, data, no_estimate } => {
            if let Some(why) = no_estimate {
                println!("{}: no fitted IUT wrench estimate: {why}", path.display());
            }
            print_geometry(path, data);
        }
        GeometryOutcome::None { reason } => println!("no geometry.json (the six-DoF controllers need it): {reason}"),
    }
    for controller in &exported.controllers {
        match controller {
            ControllerOutcome::Written { identifier, path } => {
                println!("{}: {identifier} with this plant's geometry", path.display())
            }
            ControllerOutcome::Refused { identifier, reason } => {
                println!("{identifier} not repackaged: it would refuse this geometry: {reason}")
            }
            ControllerOutcome::NoTemplate { identifier, template } => {
                println!("no {identifier}.fmu beside {}: not repackaged with this geometry", template.display())
            }
        }
    }
    if !plant.absent.is_empty() {
        println!("not in the DOF map, so these read 0 (or do nothing): {}", plant.absent.join(", "));
    }
    println!("exported in {:.2} s", begin.elapsed().as_secs_f64());
    Ok(())
}
