//! `mvms reference-plants` and `mvms export-plant`: the plant data the structural FMUs carry,
//! from the reference model or from a user's matrices.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;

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
    use std::fmt::Write as _;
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
    let mut map =
        String::from("# DOF map of the reference Craig-Bampton plant (1-based rows of stiffness.mtx and mass.mtx)\n");
    map.push_str("description = \"MVMS reference model, Craig-Bampton plant\"\n");
    let feet: Vec<String> = (0..data.ground[0].rows.len())
        .map(|k| {
            format!("[{}]", data.ground.iter().map(|g| (g.rows[k] + 1).to_string()).collect::<Vec<_>>().join(", "))
        })
        .collect();
    let _ = writeln!(
        map,
        "# each foot's x, y, z rows: tied to the ground, driven by the large masses\nfeet = [{}]",
        feet.join(", ")
    );
    let top: Vec<String> =
        TOP_PLATE_PORTS.iter().map(|p| row(p, 1.0).map(|r| r.to_string())).collect::<Result<_, _>>()?;
    let _ = writeln!(
        map,
        "# x, y, z, rx, ry, rz of the top-plate centre, where the IUT acts\ntop_plate = [{}]",
        top.join(", ")
    );
    let beams: Vec<String> = INTERFEROMETER_PORTS
        .iter()
        .map(|p| Ok(format!("[{}, {}]", row(p, -1.0)?, row(p, 1.0)?)))
        .collect::<Result<_, String>>()?;
    let _ = writeln!(
        map,
        "# each interferometer's head (VIBISIO) and mirror (MPLAT) rows along its beam\ninterferometer = [{}]",
        beams.join(", ")
    );
    // A port that is one row at +1 is that row; any other is the weighted sum of rows that
    // recovers it, written with every digit so that the export gets the same port bit for bit.
    let reading = |name: &str| -> Result<String, String> {
        let vector = port(name)?;
        let terms: Vec<(usize, f64)> =
            vector.iter().enumerate().filter(|(_, &x)| x != 0.0).map(|(r, &x)| (r + 1, x)).collect();
        Ok(match terms.as_slice() {
            [(row, w)] if *w == 1.0 => row.to_string(),
            _ => format!(
                "{{ rows = [{}], weights = [{}] }}",
                terms.iter().map(|(r, _)| r.to_string()).collect::<Vec<_>>().join(", "),
                terms.iter().map(|(_, w)| format!("{w:?}")).collect::<Vec<_>>().join(", ")
            ),
        })
    };
    let readings = |names: &[&str]| -> Result<String, String> {
        Ok(names.iter().map(|n| reading(n)).collect::<Result<Vec<_>, _>>()?.join(",\n    "))
    };
    let _ = writeln!(
        map,
        "# x, y, z, rx, ry, rz of the VIBISIO's centre: no DoFs of the reduced plant, so the sums of its rows\n\
         # that recover them\nvibisio = [\n    {},\n]",
        readings(&VIBISIO_PORTS)?
    );
    let seismometers: Vec<String> = SEISMOMETER_PORTS
        .chunks(3)
        .map(|axes| Ok(format!("  [\n    {},\n  ]", readings(axes)?)))
        .collect::<Result<_, String>>()?;
    let _ = writeln!(
        map,
        "# x, y, z of each seismometer, recovered the same way\nseismometer = [\n{},\n]",
        seismometers.join(",\n")
    );
    if let (Some(first), Some(last)) = (data.modal.first(), data.modal.last()) {
        let _ = writeln!(
            map,
            "# the fixed-interface modal coordinates, first and last row\nmodal = [[{}, {}]]",
            first + 1,
            last + 1
        );
    }
    for (key, mass) in [("vibisio_mass", &geometry.vibisio_mass), ("mplat_mass", &geometry.mplat_mass)] {
        if let Some(mass) = mass {
            let _ = writeln!(
                map,
                "\n# rigid-body mass matrix for motions of the top-plate centre (x, y, z, rx, ry, rz)\n{key} = {}",
                toml_matrix(mass)
            );
        }
    }
    for label in ACTUATOR_LABELS {
        let _ = writeln!(
            map,
            "\n[[actuator]]\nlabel = \"{label}\"\ncoil = {}\nbody = {}",
            row(label, 1.0)?,
            row(label, -1.0)?
        );
    }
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

/// A matrix as a TOML array of its rows, each number written to read back to the same bits.
pub fn toml_matrix(m: &nalgebra::DMatrix<f64>) -> String {
    let rows: Vec<String> = m
        .row_iter()
        .map(|r| format!("[{}]", r.iter().map(|x| format!("{x:?}")).collect::<Vec<_>>().join(", ")))
        .collect();
    format!("[{}]", rows.join(", "))
}

/// One actuator of the DOF map.
#[derive(Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct ActuatorRows {
    label: String,
    coil: Point,
    body: Point,
    /// The actuator's axis, when coil and body are given as x, y, z rows.
    #[serde(default)]
    axis: Option<[f64; 3]>,
}

/// One end of an actuator or of an interferometer's beam: a single row along the axis, or the
/// x, y, z rows of its node (then the entry gives the axis).
#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize)]
#[serde(untagged)]
enum Point {
    Row(usize),
    Node([usize; 3]),
}

impl Point {
    fn rows(&self) -> Vec<usize> {
        match *self {
            Point::Row(r) => vec![r],
            Point::Node(rows) => rows.to_vec(),
        }
    }
}

/// An interferometer: [head, mirror] rows along the beam, or the heads' and mirrors' nodes with
/// the beam's axis.
#[derive(Debug, Clone, Copy, serde::Deserialize)]
#[serde(untagged)]
enum Beam {
    Rows([usize; 2]),
    Nodes { head: [usize; 3], mirror: [usize; 3], axis: [f64; 3] },
}

impl Beam {
    fn ends(&self) -> (Point, Point, Option<[f64; 3]>) {
        match *self {
            Beam::Rows([head, mirror]) => (Point::Row(head), Point::Row(mirror), None),
            Beam::Nodes { head, mirror, axis } => (Point::Node(head), Point::Node(mirror), Some(axis)),
        }
    }
}

/// What a sensor of the DOF map reads along one axis: a row, or a weighted sum of rows. The sum
/// is for a point the matrices do not hold as a DoF of its own, read from those they do, as a
/// Craig-Bampton reduction recovers an interior node from the interface DoFs and the modal
/// coordinates (or a Nastran output transformation matrix does).
#[derive(Debug, Clone, PartialEq, serde::Deserialize)]
#[serde(untagged)]
enum Reading {
    Row(usize),
    Recovered(Recovery),
}

#[derive(Debug, Clone, PartialEq, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Recovery {
    rows: Vec<usize>,
    weights: Vec<f64>,
}

impl Reading {
    /// The rows it names, each with its weight.
    fn terms(&self) -> Vec<(usize, f64)> {
        match self {
            Reading::Row(r) => vec![(*r, 1.0)],
            Reading::Recovered(Recovery { rows, weights }) => {
                rows.iter().copied().zip(weights.iter().copied()).collect()
            }
        }
    }

    /// Why a weighted sum is malformed, if it is.
    fn check(&self, what: &str) -> Result<(), String> {
        let Reading::Recovered(Recovery { rows, weights }) = self else { return Ok(()) };
        if rows.is_empty() || rows.len() != weights.len() {
            return Err(format!(
                "{what}: a recovered reading needs as many weights as rows, and at least one ({} rows, {} weights)",
                rows.len(),
                weights.len()
            ));
        }
        if let Some(w) = weights.iter().find(|w| !w.is_finite()) {
            return Err(format!("{what}: weight {w} is not a number"));
        }
        Ok(())
    }
}

/// The unit axis of an entry whose ends are nodes, or why the entry is inconsistent.
fn entry_axis(what: &str, ends: [Point; 2], axis: Option<[f64; 3]>) -> Result<Option<nalgebra::Vector3<f64>>, String> {
    match (ends, axis) {
        ([Point::Row(_), Point::Row(_)], None) => Ok(None),
        ([Point::Row(_), Point::Row(_)], Some(_)) => {
            Err(format!("{what}: an axis is given, but its ends are single rows (already along the axis); give each end's x, y, z rows, or no axis"))
        }
        ([Point::Node(_), Point::Node(_)], Some(axis)) => {
            let v = nalgebra::Vector3::from(axis);
            let norm = v.norm();
            if !(norm.is_finite() && norm > 0.0) {
                return Err(format!("{what}: axis {axis:?} has no direction"));
            }
            Ok(Some(v / norm))
        }
        ([Point::Node(_), Point::Node(_)], None) => {
            Err(format!("{what}: its ends are x, y, z rows, so it needs an axis = [x, y, z]"))
        }
        _ => Err(format!("{what}: one end is a single row and the other x, y, z rows; give both the same way")),
    }
}

/// The DOF map file; rows are 1-based, as in the matrices' own numbering.
#[derive(Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct DofMap {
    #[serde(default)]
    description: String,
    #[serde(default)]
    actuator: Vec<ActuatorRows>,
    /// Each foot's x, y, z rows.
    feet: Vec<[usize; 3]>,
    /// x, y, z, rx, ry, rz of the top-plate centre.
    top_plate: [usize; 6],
    #[serde(default)]
    vibisio: Option<[Reading; 6]>,
    /// x, y, z of each seismometer (at most four).
    #[serde(default)]
    seismometer: Vec<[Reading; 3]>,
    /// (head, mirror) of each interferometer (at most six): rows along the beam, or nodes with
    /// the beam's axis.
    #[serde(default)]
    interferometer: Vec<Beam>,
    /// Inclusive ranges [first, last] of modal rows.
    #[serde(default)]
    modal: Vec<[usize; 2]>,
    /// The rigid-body mass matrices of the VIBISIO and of the MPLAT with its specimen, for
    /// motions of the top-plate centre: the geometry file carries them for the six-DoF
    /// controllers (the MPLAT's is what the IUT estimator needs).
    #[serde(default)]
    vibisio_mass: Option<[[f64; 6]; 6]>,
    #[serde(default)]
    mplat_mass: Option<[[f64; 6]; 6]>,
}

impl DofMap {
    /// Every (what, 1-based row) the map names.
    fn rows(&self) -> Vec<(String, usize)> {
        let mut rows = Vec::new();
        for a in &self.actuator {
            rows.extend(a.coil.rows().into_iter().map(|r| (format!("actuator {} coil", a.label), r)));
            rows.extend(a.body.rows().into_iter().map(|r| (format!("actuator {} body", a.label), r)));
        }
        for (k, foot) in self.feet.iter().enumerate() {
            rows.extend(foot.iter().map(|&r| (format!("foot {}", k + 1), r)));
        }
        rows.extend(self.top_plate.iter().map(|&r| ("top_plate".to_string(), r)));
        for (what, readings) in self.readings() {
            for reading in readings {
                // A recovered reading names rows of every kind (the feet, modal coordinates): it
                // is no point of its own, so check_roles leaves its rows alone.
                let what = match reading {
                    Reading::Row(_) => what.clone(),
                    Reading::Recovered(_) => format!("{RECOVERED}{what}"),
                };
                rows.extend(reading.terms().into_iter().map(|(r, _)| (what.clone(), r)));
            }
        }
        for (k, beam) in self.interferometer.iter().enumerate() {
            let (head, mirror, _) = beam.ends();
            rows.extend(head.rows().into_iter().chain(mirror.rows()).map(|r| (format!("interferometer {}", k + 1), r)));
        }
        for range in &self.modal {
            rows.push(("modal range start".to_string(), range[0]));
            rows.push(("modal range end".to_string(), range[1]));
        }
        rows
    }
}

/// How `DofMap::rows` marks the rows of a recovered reading.
const RECOVERED: &str = "recovered reading of ";

impl DofMap {
    /// The sensors' readings, with what each is.
    fn readings(&self) -> Vec<(String, &[Reading])> {
        let mut all: Vec<(String, &[Reading])> = Vec::new();
        if let Some(v) = &self.vibisio {
            all.push(("vibisio".to_string(), v));
        }
        for (k, s) in self.seismometer.iter().enumerate() {
            all.push((format!("seismometer {}", k + 1), s));
        }
        all
    }

    /// The map's rows play one part each where it matters: an actuator pushes between two
    /// different rows, a foot (tied to the ground) is nothing else, a modal row is no physical
    /// point, and a modal range runs forwards.
    fn check_roles(&self) -> Result<(), String> {
        for a in &self.actuator {
            if let Some(row) = a.coil.rows().into_iter().find(|r| a.body.rows().contains(r)) {
                return Err(format!(
                    "actuator {}: coil and body are both row {row}; an actuator pushes between two points",
                    a.label
                ));
            }
            entry_axis(&format!("actuator {}", a.label), [a.coil, a.body], a.axis)?;
        }
        for (k, beam) in self.interferometer.iter().enumerate() {
            let (head, mirror, axis) = beam.ends();
            entry_axis(&format!("interferometer {}", k + 1), [head, mirror], axis)?;
        }
        for (what, readings) in self.readings() {
            for reading in readings {
                reading.check(&what)?;
            }
        }
        for range in &self.modal {
            if range[0] > range[1] {
                return Err(format!("modal range [{}, {}] runs backwards: give [first, last]", range[0], range[1]));
            }
        }
        let named = self.rows();
        let physical = || named.iter().filter(|(what, _)| !what.starts_with("modal") && !what.starts_with(RECOVERED));
        for (k, foot) in self.feet.iter().enumerate() {
            for &row in foot {
                if let Some((what, _)) = physical().find(|(what, r)| *r == row && !what.starts_with("foot")) {
                    return Err(format!("row {row} is foot {} (tied to the ground) and also {what}", k + 1));
                }
            }
        }
        for range in &self.modal {
            if let Some((what, row)) = physical().find(|(_, r)| (range[0]..=range[1]).contains(r)) {
                return Err(format!("row {row} is {what} and also in the modal range [{}, {}]", range[0], range[1]));
            }
        }
        Ok(())
    }
}

fn read_dof_map(path: &std::path::Path) -> Result<DofMap, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let map: DofMap = toml::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    use mvms::structure::ports::ACTUATOR_LABELS;
    for a in &map.actuator {
        if !ACTUATOR_LABELS.contains(&a.label.as_str()) {
            return Err(format!(
                "{}: actuator label \"{}\" is not one of the MVMS actuators ({})",
                path.display(),
                a.label,
                ACTUATOR_LABELS.join(", ")
            ));
        }
    }
    if map.feet.is_empty() || map.seismometer.len() > 4 || map.interferometer.len() > 6 {
        return Err(format!(
            "{}: a plant needs at least one foot, at most 4 seismometers and 6 interferometers",
            path.display()
        ));
    }
    Ok(map)
}

pub fn export_plant(args: &ExportPlantArgs) -> Result<(), String> {
    use mvms::structure::plant_data::{GroundGroup, PlantData, Port};
    use mvms::structure::ports::{
        ACTUATOR_LABELS, INTERFEROMETER_PORTS, SEISMOMETER_PORTS, TOP_PLATE_PORTS, VIBISIO_PORTS,
    };
    use nalgebra::{DMatrix, DVector};
    let begin = Instant::now();
    let (k, m) = super::structure_command::read_pair(&args.matrices)?;
    let map = read_dof_map(&args.dof_map)?;
    if !(args.xi >= 0.0 && args.xi.is_finite()) {
        return Err(format!("--xi {}: a damping ratio is zero or positive", args.xi));
    }
    let n = k.rows;
    for (what, row) in map.rows() {
        if row == 0 || row > n {
            return Err(format!(
                "{}: {what} names row {row}, but the matrices have rows 1 to {n}",
                args.dof_map.display()
            ));
        }
    }
    map.check_roles().map_err(|e| format!("{}: {e}", args.dof_map.display()))?;
    let damping = match &args.damping {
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
    };
    // Rows as the plant file sees them: the original ones, or their CB coordinates.
    let (mass, stiffness, damping, coordinate, modal, note) = match args.cut_off {
        None => {
            let modal: Vec<usize> = map.modal.iter().flat_map(|r| (r[0] - 1)..r[1]).collect();
            (m.to_dense(), k.to_dense(), damping, (0..n).collect::<Vec<usize>>(), modal, format!("{n} DoFs as given"))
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
                &k,
                &m,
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
            (
                (&cb.mass + cb.mass.transpose()) * 0.5,
                (&cb.stiffness + cb.stiffness.transpose()) * 0.5,
                None,
                coordinate,
                modal,
                note,
            )
        }
    };
    let size = mass.nrows();
    let unit = |row: usize| {
        let mut e = DVector::zeros(size);
        e[coordinate[row - 1]] = 1.0;
        e
    };
    let mut ports = Vec::new();
    let mut absent = Vec::new();
    let mut port = |name: &str, vector: Option<DVector<f64>>, absent: &mut Vec<String>| {
        if vector.is_none() {
            absent.push(name.to_string());
        }
        ports.push(Port { name: name.to_string(), vector: vector.unwrap_or_else(|| DVector::zeros(size)) });
    };
    // A point's displacement along the entry's axis (a single row is along it already).
    let along = |point: Point, axis: Option<nalgebra::Vector3<f64>>| match (point, axis) {
        (Point::Node(rows), Some(axis)) => {
            (0..3).map(|i| unit(rows[i]) * axis[i]).fold(DVector::zeros(size), |sum, v| sum + v)
        }
        (point, _) => unit(point.rows()[0]),
    };
    // check_roles has checked every entry's axis, so these are the checked ones.
    let axis_of = |what: &str, ends: [Point; 2], axis: Option<[f64; 3]>| entry_axis(what, ends, axis).ok().flatten();
    // The coil or mirror end of each entry given by nodes: its port mixes signs (geometry.rs).
    let mut ends = Vec::new();
    for label in ACTUATOR_LABELS {
        let rows = map.actuator.iter().find(|a| a.label == label);
        let vector = rows.map(|a| {
            let axis = axis_of(label, [a.coil, a.body], a.axis);
            if axis.is_some() {
                ends.push((label.to_string(), along(a.coil, axis)));
            }
            along(a.coil, axis) - along(a.body, axis)
        });
        port(label, vector, &mut absent);
    }
    for (d, name) in TOP_PLATE_PORTS.iter().enumerate() {
        port(name, Some(unit(map.top_plate[d])), &mut absent);
    }
    let read =
        |reading: &Reading| reading.terms().into_iter().fold(DVector::zeros(size), |sum, (r, w)| sum + unit(r) * w);
    for (d, name) in VIBISIO_PORTS.iter().enumerate() {
        port(name, map.vibisio.as_ref().map(|v| read(&v[d])), &mut absent);
    }
    for (k, name) in SEISMOMETER_PORTS.iter().enumerate() {
        port(name, map.seismometer.get(k / 3).map(|s| read(&s[k % 3])), &mut absent);
    }
    for (k, name) in INTERFEROMETER_PORTS.iter().enumerate() {
        let vector = map.interferometer.get(k).map(|beam| {
            let (head, mirror, axis) = beam.ends();
            let axis = axis_of(name, [head, mirror], axis);
            if axis.is_some() {
                ends.push((name.to_string(), along(mirror, axis)));
            }
            along(mirror, axis) - along(head, axis)
        });
        port(name, vector, &mut absent);
    }
    let ground = ["x", "y", "z"]
        .iter()
        .enumerate()
        .map(|(d, name)| GroundGroup {
            name: (*name).into(),
            rows: map.feet.iter().map(|f| coordinate[f[d] - 1]).collect(),
        })
        .collect();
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
    let xml = super::repackage::read_entry(&template, "modelDescription.xml")?;
    if !xml.contains("modelIdentifier=\"MvmsCB\"") {
        return Err(format!(
            "{}: the template is not an MvmsCB FMU (its modelDescription.xml names another model)",
            template.display()
        ));
    }
    let xml = with_start_values(&xml, &data.defaults)?;
    std::fs::create_dir_all(&args.output).map_err(|e| format!("{}: {e}", args.output.display()))?;
    let plant_path = args.output.join("plant.mvmsplant");
    data.write(&plant_path).map_err(|e| format!("{}: {e}", plant_path.display()))?;
    let resource = format!("resources/{}", mvms::models::mvms_cb::RESOURCE);
    let fmu = args.output.join("MvmsCB.fmu");
    super::repackage::repackage(
        &template,
        &fmu,
        &[(resource.as_str(), &data.to_bytes()), ("modelDescription.xml", xml.as_bytes())],
    )?;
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
    let folder = tempfile_folder()?;
    let checked = (|| {
        let spec =
            mvms::models::find_by_identifier(identifier).ok_or_else(|| format!("this build has no {identifier}"))?;
        for resource in spec.resource_files {
            let text = super::repackage::read_entry(&source, &format!("resources/{resource}"))?;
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
            super::repackage::repackage(&source, &fmu, &[(resource.as_str(), geometry)])?;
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
    let mut text = xml.to_string();
    for (name, value) in defaults {
        let key = format!("name=\"{name}\"");
        let at =
            text.find(&key).ok_or_else(|| format!("the template's modelDescription.xml has no variable {name}"))?;
        let end = text[at..].find("</ScalarVariable>").map(|e| at + e).ok_or("malformed modelDescription.xml")?;
        let start = text[at..end]
            .find("start=\"")
            .map(|s| at + s + 7)
            .ok_or_else(|| format!("variable {name} has no start value"))?;
        let close = text[start..].find('"').map(|c| start + c).ok_or("malformed modelDescription.xml")?;
        let formatted = if value.fract() == 0.0 && value.abs() < 1e15 {
            format!("{}", *value as i64)
        } else {
            format!("{value:?}")
        };
        text.replace_range(start..close, &formatted);
    }
    Ok(text)
}
