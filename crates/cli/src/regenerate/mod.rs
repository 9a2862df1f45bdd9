//! `mvms regenerate`: every committed file that the project's own code computes, computed again
//! (docs/regenerate.md). With `--check` it writes nothing and fails, naming each file that
//! differs from what this build computes: the test command runs it, so a change to the
//! reference model, the reduction or the designs cannot land with stale data.

use std::path::{Path, PathBuf};

use clap::Parser;

use crate::hinf_command::{design_controller, HinfArgs};
use crate::plant_command::{build_reference_plants, ReferencePlants, DEFAULT_CELLS, DEFAULT_CUT_OFF_HZ};
use mvms::structure::plant_data::PlantData;

mod six_dof_systems;

#[derive(clap::Args)]
pub struct RegenerateArgs {
    /// Write nothing: compare each file with what this build computes, and fail naming each
    /// that differs or is missing.
    #[arg(long)]
    check: bool,
    /// The repository's root.
    #[arg(long, default_value = ".")]
    root: PathBuf,
}

/// One generated file: where it goes in the repository, its bytes, and what makes it.
pub struct Generated {
    pub path: String,
    pub bytes: Vec<u8>,
    pub made_by: &'static str,
}

impl Generated {
    fn new(path: impl Into<String>, bytes: impl Into<Vec<u8>>, made_by: &'static str) -> Generated {
        Generated { path: path.into(), bytes: bytes.into(), made_by }
    }
}

pub fn run(args: &RegenerateArgs) -> Result<(), String> {
    if !args.root.join("modelDescription").is_dir() || !args.root.join("data").is_dir() {
        return Err(format!(
            "{}: not the project's root (it has no modelDescription/ and data/); run from the root or give --root",
            args.root.display()
        ));
    }
    let begin = std::time::Instant::now();
    let files = generate()?;
    let elapsed = begin.elapsed().as_secs_f64();
    if args.check {
        check(&args.root, &files, elapsed)
    } else {
        write(&args.root, &files, elapsed)
    }
}

/// Every generated file, in the order in which each is computed from the ones before it.
pub fn generate() -> Result<Vec<Generated>, String> {
    const PLANTS: &str = "the reference model (docs/models.md 2.6-2.8)";
    let plants = build_reference_plants(DEFAULT_CELLS, DEFAULT_CUT_OFF_HZ)?;
    let mut files = vec![
        Generated::new("data/mvms_cb.plant", plants.craig_bampton.to_bytes(), PLANTS),
        Generated::new("data/mvms_condensed_cb.plant", plants.condensed.to_bytes(), PLANTS),
        Generated::new(format!("data/{}", mvms::models::GEOMETRY_RESOURCE), plants.geometry.to_json(), PLANTS),
    ];
    files.extend(controllers(&plants)?);
    files.push(Generated::new("ssp/ActuatorModeCB.ssd", six_dof_systems::actuator_mode(), "the six-DoF loops' lists"));
    files.push(Generated::new("ssp/SensorModeCB.ssd", six_dof_systems::sensor_mode(), "the six-DoF loops' lists"));
    Ok(files)
}

/// The `mvms hinf` arguments as the command line takes them, with its defaults for the rest.
fn hinf_arguments(arguments: &[String]) -> Result<HinfArgs, String> {
    #[derive(Parser)]
    struct Hinf {
        #[command(flatten)]
        args: HinfArgs,
    }
    let argv = std::iter::once("hinf".to_string()).chain(arguments.iter().cloned());
    Hinf::try_parse_from(argv).map(|h| h.args).map_err(|e| format!("mvms hinf {}: {e}", arguments.join(" ")))
}

fn design(arguments: &[String], condensed: &PlantData) -> Result<Vec<u8>, String> {
    let args = hinf_arguments(arguments)?;
    let designed =
        design_controller(&args, condensed, false).map_err(|e| format!("mvms hinf {}: {e}", arguments.join(" ")))?;
    Ok(designed.json.into_bytes())
}

fn strings(arguments: &[&str]) -> Vec<String> {
    arguments.iter().map(|a| a.to_string()).collect()
}

/// The controllers the FMUs carry: HinfController's two designs (docs/models.md 4.1, 4.2) and
/// MplatController's six per-axis designs (docs/models.md 4.3).
fn controllers(plants: &ReferencePlants) -> Result<Vec<Generated>, String> {
    const HINF: &str = "`mvms hinf` (docs/models.md 4)";
    let condensed = &plants.condensed;
    let mut files = vec![
        Generated::new("data/hinf_controller.json", design(&[], condensed)?, HINF),
        Generated::new(
            "data/hinf_controller_condensed_cb.json",
            design(&strings(&["--plant", "condensed-cb", "--design-modes-below", "200"]), condensed)?,
            HINF,
        ),
    ];
    for (axis, arguments) in mplat_design_arguments(&plants.geometry)? {
        files.push(Generated::new(format!("data/hinf_mplat_{axis}.json"), design(&arguments, condensed)?, HINF));
    }
    Ok(files)
}

/// The reference model's tuned isolators [x, y, z, rx, ry, rz] (N/m, N m/rad), docs/models.md 4.3.
const VIBISIO_ISOLATOR: [f64; 6] = [6562.09, 6562.09, 2500.0, 1116.9, 1116.9, 316.15];
const MPLAT_ISOLATOR: [f64; 6] = [2031.44, 2031.44, 1499.0, 20.91, 20.91, 158.87];
/// Every axis is designed for an MPLAT of this mass (docs/models.md 4.3).
const DESIGN_MASS: f64 = 67.1;

/// The `mvms hinf` arguments of each axis's design: a VIBISIO and an MPLAT on their isolators
/// with the inertias of the reference plant at the top-plate centre (the diagonals of the
/// geometry's body masses), scaled to an MPLAT of [`DESIGN_MASS`] (masses and stiffnesses by
/// 67.1 / J), which keeps the axis's frequencies and mass ratio. The rotations cannot be
/// designed in their own units: with inertias of 1.3 kg m^2 the weights' defaults leave the
/// (A4) check without margin at w = 0. The values are rounded to six significant digits, as
/// the designs' descriptions state them.
fn mplat_design_arguments(
    geometry: &mvms::structure::geometry::GeometryData,
) -> Result<Vec<(&'static str, Vec<String>)>, String> {
    let missing = |what| format!("data/{}: the geometry has no {what}", mvms::models::GEOMETRY_RESOURCE);
    let vibisio = geometry.vibisio_mass.as_ref().ok_or_else(|| missing("vibisio_mass"))?;
    let mplat = geometry.mplat_mass.as_ref().ok_or_else(|| missing("mplat_mass"))?;
    let axes = ["x", "y", "z", "rx", "ry", "rz"];
    let mut designs = Vec::new();
    for (d, axis) in axes.into_iter().enumerate() {
        let scale = DESIGN_MASS / mplat[(d, d)];
        let values = [
            ("--m1", vibisio[(d, d)] * scale),
            ("--m2", DESIGN_MASS),
            ("--k1", VIBISIO_ISOLATOR[d] * scale),
            ("--k2", MPLAT_ISOLATOR[d] * scale),
        ];
        let arguments =
            values.iter().flat_map(|(name, v)| [name.to_string(), significant_digits(*v, 6).to_string()]).collect();
        designs.push((axis, arguments));
    }
    Ok(designs)
}

/// `value` rounded to `digits` significant decimal digits (correctly rounded, as printf's %g).
fn significant_digits(value: f64, digits: usize) -> f64 {
    // The formatter rounds the exact binary value; parsing its text gives the nearest double.
    format!("{:.*e}", digits.saturating_sub(1), value).parse().unwrap_or(value)
}

fn write(root: &Path, files: &[Generated], elapsed: f64) -> Result<(), String> {
    for file in files {
        let path = root.join(&file.path);
        let current = std::fs::read(&path).ok();
        if current.as_deref() == Some(file.bytes.as_slice()) {
            println!("{}: unchanged", file.path);
            continue;
        }
        mvms_files::write_atomically(&path, &file.bytes).map_err(|e| format!("{}: {e}", path.display()))?;
        println!("{}: written ({} bytes, from {})", file.path, file.bytes.len(), file.made_by);
    }
    println!(
        "{} files computed in {elapsed:.1} s; `cargo build --release` packages the changed ones into the FMUs",
        files.len()
    );
    Ok(())
}

/// Where two byte strings first differ, as a line and a byte offset (None when equal).
fn first_difference(a: &[u8], b: &[u8]) -> Option<(usize, usize)> {
    let offset = a.iter().zip(b).position(|(x, y)| x != y).or((a.len() != b.len()).then(|| a.len().min(b.len())))?;
    let line = 1 + a[..offset].iter().filter(|&&c| c == b'\n').count();
    Some((line, offset))
}

fn check(root: &Path, files: &[Generated], elapsed: f64) -> Result<(), String> {
    let mut stale = Vec::new();
    for file in files {
        let path = root.join(&file.path);
        match std::fs::read(&path) {
            Err(e) => stale.push(format!("{}: cannot be read ({e})", path.display())),
            Ok(current) => {
                if let Some((line, offset)) = first_difference(&current, &file.bytes) {
                    stale.push(format!(
                        "{}: differs from what {} gives today, from line {line} (byte {offset}; {} bytes committed, {} computed)",
                        path.display(),
                        file.made_by,
                        current.len(),
                        file.bytes.len()
                    ));
                }
            }
        }
    }
    if stale.is_empty() {
        println!("all {} generated files are current (computed in {elapsed:.1} s)", files.len());
        return Ok(());
    }
    Err(format!(
        "{} of {} generated files are stale:\n  {}\nrun `mvms regenerate` from the repository's root and commit them",
        stale.len(),
        files.len(),
        stale.join("\n  ")
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rounding_to_significant_digits_is_printf_g() {
        // The values printf("%.6g") gives for the axes' parameters, typed from its output.
        assert_eq!(significant_digits(1114.3437, 6), 1114.34);
        assert_eq!(significant_digits(57217.649, 6), 57217.6);
        assert_eq!(significant_digits(202.5, 6), 202.5);
        assert_eq!(significant_digits(0.000123456789, 6), 0.000123457);
        // Half-way in decimal but not in binary: 2.675 is stored below the half, so it rounds down.
        assert_eq!(significant_digits(2.675, 3), 2.67);
    }

    #[test]
    fn the_first_difference_is_located_by_line_and_byte() {
        assert_eq!(first_difference(b"a\nb\nc", b"a\nb\nc"), None);
        assert_eq!(first_difference(b"a\nb\nc", b"a\nx\nc"), Some((2, 2)));
        assert_eq!(first_difference(b"a\nb", b"a\nb\nc"), Some((2, 3)));
        assert_eq!(first_difference(b"", b"a"), Some((1, 0)));
    }

    #[test]
    fn the_design_arguments_are_the_command_lines() {
        assert!(hinf_arguments(&strings(&["--plant", "condensed-cb", "--design-modes-below", "200"])).is_ok());
        let refused = hinf_arguments(&strings(&["--plant", "3dof"])).err().unwrap();
        assert!(refused.contains("3dof"), "{refused}");
        let refused = hinf_arguments(&strings(&["--m1"])).err().unwrap();
        assert!(refused.contains("--m1"), "{refused}");
    }
}
