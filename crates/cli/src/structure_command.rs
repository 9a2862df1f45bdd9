//! `mvms reference`, `mvms reduce` and `mvms modes`: the structural pipeline from the command
//! line (issue 4, item 7).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Args;
use nalgebra::{DMatrix, Vector3};

use mvms::io::matrix::Triplets;
use mvms::sparse::SparseMatrix;
use mvms::structure::craig_bampton::{check_mass, check_symmetric, CraigBampton, InterfaceDof};
use mvms::structure::eigen::{lowest_modes, LanczosOptions};
use mvms::structure::modal::rigid_body_vectors;
use mvms::structure::reference::{ReferenceModel, ReferenceOptions};

#[derive(Args)]
pub struct ReferenceArgs {
    /// Cells per plate side, at least 3: 8 gives about 2,700 DoFs, 74 about 113,000 (with 2,
    /// the plates alone would outweigh the study's masses).
    #[arg(long, default_value_t = 8, value_parser = clap::value_parser!(u16).range(3..))]
    cells: u16,
    /// Hold the feet (the study's full model); without it their translations stay free and
    /// appear in the interface file (for a reduction and the large-mass method).
    #[arg(long)]
    fixed_feet: bool,
    /// Directory to write stiffness.mtx, mass.mtx, influence.mtx, interface.txt, dofs.csv and
    /// dof_map.toml (every port at its node, for `mvms export-plant --cut-off`; with free feet).
    #[arg(long)]
    output: PathBuf,
}

/// A model's K and M, from any format the readers take.
#[derive(Args)]
pub struct MatrixPair {
    /// Stiffness matrix (.mtx, .mat, .op4, .pch/.bdf/.dat/.blk).
    #[arg(long)]
    stiffness: PathBuf,
    /// Mass matrix, same formats.
    #[arg(long)]
    mass: PathBuf,
    /// Variable (MAT) or matrix name (OP4, DMIG) of the stiffness, when the file holds several.
    #[arg(long)]
    stiffness_variable: Option<String>,
    /// Variable or matrix name of the mass.
    #[arg(long)]
    mass_variable: Option<String>,
}

#[derive(Args)]
pub struct ReduceArgs {
    #[command(flatten)]
    matrices: MatrixPair,
    /// Interface DoFs, one per line, 1-based rows: `ROW`, or `RX RY RZ AX AY AZ` for the
    /// translation along the axis (AX, AY, AZ) of the node whose x, y, z are rows RX, RY, RZ.
    /// `#` starts a comment.
    #[arg(long)]
    interface: PathBuf,
    /// Fixed-interface modes up to this frequency, Hz.
    #[arg(long, default_value_t = 500.0)]
    cut_off: f64,
    /// Directory to write mass_cb.mtx, stiffness_cb.mtx and fixed_interface_modes.csv.
    #[arg(long)]
    output: PathBuf,
}

#[derive(Args)]
pub struct ModesArgs {
    #[command(flatten)]
    matrices: MatrixPair,
    /// Influence vectors (one column per direction T1, T2, T3, R1, R2, R3: the rigid motion of a
    /// unit ground displacement) for the effective masses; `mvms reference` writes them.
    #[arg(long)]
    influence: Option<PathBuf>,
    /// Every mode up to this frequency, Hz.
    #[arg(long, default_value_t = 100.0)]
    max_frequency: f64,
}

fn write(path: &Path, text: &str) -> Result<(), String> {
    mvms_files::write_atomically(path, text.as_bytes()).map_err(|e| format!("{}: {e}", path.display()))
}

fn create(directory: &Path) -> Result<(), String> {
    std::fs::create_dir_all(directory).map_err(|e| format!("{}: {e}", directory.display()))
}

pub fn reference(args: ReferenceArgs) -> Result<(), String> {
    let started = Instant::now();
    let reference =
        ReferenceModel::build(&ReferenceOptions { cells: usize::from(args.cells), ..ReferenceOptions::default() })
            .map_err(|e| e.to_string())?;
    let assembled = reference.assemble(args.fixed_feet).map_err(|e| e.to_string())?;
    create(&args.output)?;
    write(&args.output.join("stiffness.mtx"), &mvms::io::matrix_market::to_text(&assembled.stiffness))?;
    write(&args.output.join("mass.mtx"), &mvms::io::matrix_market::to_text(&assembled.mass))?;
    let mut influence = rigid_body_vectors(&assembled, reference.model.nodes(), Vector3::zeros());
    if !args.fixed_feet {
        // A unit ground motion moves the feet too; with free feet the influence vectors are
        // those of the facility held at its feet, so the feet rows are zero.
        for &foot in &reference.feet {
            for d in 0..3 {
                if let Some(row) = assembled.row(foot, d) {
                    influence.row_mut(row).fill(0.0);
                }
            }
        }
    }
    write(&args.output.join("influence.mtx"), &mvms::io::matrix_market::to_text(&Triplets::from_dense(&influence)))?;
    let mut dofs = String::from("row,node,dof,x,y,z,component\n");
    for (row, &(node, dof)) in assembled.dofs.iter().enumerate() {
        let p = reference.model.nodes()[node];
        let _ = writeln!(
            dofs,
            "{},{node},{},{},{},{},{:?}",
            row + 1,
            ["ux", "uy", "uz", "rx", "ry", "rz"][dof],
            p.x,
            p.y,
            p.z,
            reference.component[node]
        );
    }
    write(&args.output.join("dofs.csv"), &dofs)?;
    if !args.fixed_feet {
        let interface = reference.interface(&assembled).map_err(|e| e.to_string())?;
        let mut text = String::from("# MVMS interface (docs/models.md 2.2): actuator coil/body DoFs along their axes, feet, MPLAT centre, interferometers\n");
        for dof in &interface {
            match dof {
                InterfaceDof::Row(row) => {
                    let _ = writeln!(text, "{}", row + 1);
                }
                InterfaceDof::Along { translations, axis } => {
                    let _ = writeln!(
                        text,
                        "{} {} {} {} {} {}",
                        translations[0] + 1,
                        translations[1] + 1,
                        translations[2] + 1,
                        axis.x,
                        axis.y,
                        axis.z
                    );
                }
            }
        }
        write(&args.output.join("interface.txt"), &text)?;
        write(&args.output.join("dof_map.toml"), &full_dof_map(&reference, &assembled)?)?;
    }
    println!(
        "reference model, {} cells: {} DoFs, {} stiffness and {} mass entries, feet {}; built in {:.2} s; written to {}",
        args.cells,
        assembled.dofs.len(),
        assembled.stiffness.entries.len(),
        assembled.mass.entries.len(),
        if args.fixed_feet { "fixed" } else { "free" },
        started.elapsed().as_secs_f64(),
        args.output.display()
    );
    Ok(())
}

/// The interface file of `mvms reduce`.
pub fn parse_interface(text: &str, origin: &str, size: usize) -> Result<Vec<InterfaceDof>, String> {
    let mut interface = Vec::new();
    for (number, line) in text.lines().enumerate() {
        let content = line.split('#').next().unwrap_or("").trim();
        if content.is_empty() {
            continue;
        }
        let at = |reason: String| format!("{origin}: line {}: {reason}", number + 1);
        let fields: Vec<&str> = content.split_whitespace().collect();
        let row = |field: &str| -> Result<usize, String> {
            let value: usize = field.parse().map_err(|_| at(format!("\"{field}\" is not a row number")))?;
            if value == 0 || value > size {
                return Err(at(format!("row {value} is outside 1..{size}")));
            }
            Ok(value - 1)
        };
        let real = |field: &str| -> Result<f64, String> {
            field
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| at(format!("\"{field}\" is not a number")))
        };
        interface.push(match fields.len() {
            1 => InterfaceDof::Row(row(fields[0])?),
            6 => InterfaceDof::Along {
                translations: [row(fields[0])?, row(fields[1])?, row(fields[2])?],
                axis: Vector3::new(real(fields[3])?, real(fields[4])?, real(fields[5])?),
            },
            n => return Err(at(format!("{n} fields; a line holds one row, or three rows and an axis"))),
        });
    }
    if interface.is_empty() {
        return Err(format!("{origin}: no interface DoFs"));
    }
    Ok(interface)
}

pub fn read_pair(pair: &MatrixPair) -> Result<(Triplets, Triplets), String> {
    let k = super::read_matrix(&pair.stiffness, pair.stiffness_variable.as_deref())?;
    let m = super::read_matrix(&pair.mass, pair.mass_variable.as_deref())?;
    check_symmetric("stiffness matrix", &k).map_err(|e| format!("{}: {e}", pair.stiffness.display()))?;
    check_mass(&m).map_err(|e| format!("{}: {e}", pair.mass.display()))?;
    if (k.rows, k.cols) != (m.rows, m.cols) {
        return Err(format!("the stiffness is {} x {} but the mass {} x {}", k.rows, k.cols, m.rows, m.cols));
    }
    Ok((k, m))
}

pub fn reduce(args: ReduceArgs) -> Result<(), String> {
    let (k, m) = read_pair(&args.matrices)?;
    let text = std::fs::read_to_string(&args.interface).map_err(|e| format!("{}: {e}", args.interface.display()))?;
    let interface = parse_interface(&text, &args.interface.display().to_string(), k.rows)?;
    let started = Instant::now();
    let cb = CraigBampton::reduce(
        &k,
        &m,
        &interface,
        &LanczosOptions { max_frequency: args.cut_off, ..LanczosOptions::default() },
    )
    .map_err(|e| e.to_string())?;
    let seconds = started.elapsed().as_secs_f64();
    create(&args.output)?;
    write(&args.output.join("mass_cb.mtx"), &mvms::io::matrix_market::to_text(&Triplets::from_dense(&cb.mass)))?;
    write(
        &args.output.join("stiffness_cb.mtx"),
        &mvms::io::matrix_market::to_text(&Triplets::from_dense(&cb.stiffness)),
    )?;
    let mut modes = String::from("mode,frequency_hz\n");
    for (j, f) in cb.frequencies.iter().enumerate() {
        let _ = writeln!(modes, "{},{f}", j + 1);
    }
    write(&args.output.join("fixed_interface_modes.csv"), &modes)?;
    println!(
        "{} DoFs reduced to {} ({} interface DoFs + {} fixed-interface modes up to {} Hz) in {seconds:.2} s; written to {}",
        k.rows,
        cb.mass.nrows(),
        cb.boundary_len(),
        cb.modal_len(),
        args.cut_off,
        args.output.display()
    );
    Ok(())
}

/// The modal table: frequency and, with influence vectors, effective masses per direction as
/// a share of the total and cumulated, as the study tabulates them [2.38-2.42].
pub fn modes(args: ModesArgs) -> Result<(), String> {
    let (k, m) = read_pair(&args.matrices)?;
    let influence = match &args.influence {
        Some(path) => {
            let r = super::read_matrix(path, None)?.to_dense();
            if r.nrows() != k.rows {
                return Err(format!("{}: {} rows, the model has {}", path.display(), r.nrows(), k.rows));
            }
            Some(r)
        }
        None => None,
    };
    let (ks, ms) = (
        SparseMatrix::from_triplets(&k).map_err(|e| e.to_string())?,
        SparseMatrix::from_triplets(&m).map_err(|e| e.to_string())?,
    );
    let modes =
        lowest_modes(&ks, &ms, &LanczosOptions { max_frequency: args.max_frequency, ..LanczosOptions::default() })
            .map_err(|e| e.to_string())?;
    let labels = ["T1", "T2", "T3", "R1", "R2", "R3"];
    match influence {
        None => {
            println!("{:>5} {:>14}", "mode", "frequency_hz");
            for (j, f) in modes.frequencies.iter().enumerate() {
                println!("{:>5} {f:>14.6}", j + 1);
            }
        }
        Some(r) => {
            let gamma = modes.shapes.transpose() * ms.mul_dense(&r);
            let totals: DMatrix<f64> = r.transpose() * ms.mul_dense(&r);
            let directions = r.ncols().min(labels.len());
            let mut header = format!("{:>5} {:>12}", "mode", "freq_hz");
            for label in &labels[..directions] {
                let _ = write!(header, " {:>8} {:>8}", format!("{label}_%"), format!("{label}_sum"));
            }
            println!("{header}");
            let mut cumulated = vec![0.0; directions];
            for (j, f) in modes.frequencies.iter().enumerate() {
                let mut line = format!("{:>5} {f:>12.6}", j + 1);
                for d in 0..directions {
                    let share = 100.0 * gamma[(j, d)].powi(2) / totals[(d, d)];
                    cumulated[d] += share;
                    let _ = write!(line, " {share:>8.3} {:>8.3}", cumulated[d]);
                }
                println!("{line}");
            }
            let mut masses = String::from("total effective mass [kg, kg m^2]:");
            for d in 0..directions {
                let _ = write!(masses, " {} {:.4}", labels[d], totals[(d, d)]);
            }
            println!("{masses}");
        }
    }
    Ok(())
}

/// The DOF map of the full model for `mvms export-plant` (README, "Exporting a plant"): every
/// port at its node, the skewed actuators and beams with their axes, the seismometers' nodes,
/// and the two bodies' rigid-body masses, so that `export-plant --cut-off` makes the whole
/// six-DoF plant, with its geometry and controllers, from the matrices alone.
fn full_dof_map(
    reference: &ReferenceModel,
    assembled: &mvms::structure::assembly::Assembled,
) -> Result<String, String> {
    use mvms::io::dof_map::{mass_rows, Actuator, Beam, DofMap, Point, Reading};
    use mvms::structure::reference::Part;
    let node = |n: usize| -> Result<[usize; 3], String> {
        ReferenceModel::translations(assembled, n)
            .map(|rows| rows.map(|r| r + 1))
            .ok_or_else(|| format!("node {n} has no free translations"))
    };
    let rows = |n: usize| -> Result<[usize; 6], String> {
        let mut rows = [0; 6];
        for (d, row) in rows.iter_mut().enumerate() {
            *row = assembled.row(n, d).map(|r| r + 1).ok_or_else(|| format!("node {n} lacks a DoF"))?;
        }
        Ok(rows)
    };
    let axis = |a: &Vector3<f64>| [a.x, a.y, a.z];
    let mass = |part| -> Result<Option<[[f64; 6]; 6]>, String> {
        let mass = reference.rigid_mass_at_top_plate(part).map_err(|e| e.to_string())?;
        Ok(mass_rows(&((&mass + mass.transpose()) * 0.5)))
    };
    let map = DofMap {
        description: "MVMS reference model, full".into(),
        actuator: reference
            .actuators
            .iter()
            .map(|a| {
                Ok(Actuator {
                    label: a.label.to_string(),
                    coil: Point::Node(node(a.coil)?),
                    body: Point::Node(node(a.body)?),
                    axis: Some(axis(&a.axis)),
                })
            })
            .collect::<Result<_, String>>()?,
        feet: reference.feet.iter().map(|&f| node(f)).collect::<Result<_, _>>()?,
        top_plate: rows(reference.mplat_centre)?,
        vibisio: Some(rows(reference.vibisio_centre)?.map(Reading::Row)),
        seismometer: reference
            .seismometers
            .iter()
            .map(|&n| node(n).map(|r| r.map(Reading::Row)))
            .collect::<Result<_, _>>()?,
        interferometer: reference
            .interferometers
            .iter()
            .map(|i| Ok(Beam::Nodes { head: node(i.head)?, mirror: node(i.mirror)?, axis: axis(&i.axis) }))
            .collect::<Result<_, String>>()?,
        modal: Vec::new(),
        vibisio_mass: mass(Part::Vibisio)?,
        mplat_mass: mass(Part::Mplat)?,
    };
    Ok(map.to_toml(
        "DOF map of the full reference model (1-based rows of stiffness.mtx and mass.mtx), for `mvms export-plant --cut-off`",
    ))
}
