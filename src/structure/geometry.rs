//! The facility's geometry as the six-DoF controllers need it, derived from a plant's ports and
//! stiffness (docs/models.md 2.10), so that a user's own plant gets its own: every motion and
//! every wrench is expressed at the top-plate centre (the `top_plate.*` ports, where the IUT
//! acts), in x, y, z, rx, ry, rz.
//!
//! The rigid-body motions of the free structure (ground rows free) are the displacements that
//! strain nothing: the minimum-energy displacement with a unit motion of the top-plate centre
//! in one DoF and no other load, K u = P lambda, P^T u = e_d, has zero energy exactly when the
//! structure is free. Read through a sensor port, a rigid motion gives the sensor's row of
//! the kinematics; a coil's share of an actuator port, transposed onto the rigid motions,
//! gives the wrench of a unit coil force by virtual work.
//!
//! A port that measures or drives between two bodies (an interferometer, an actuator) is +1 on
//! the rows of the moving end (the MPLAT mirror; the coil) and -1 on those of the other; its
//! positive part is that end.

use nalgebra::{DMatrix, DVector};

use crate::structure::plant_data::PlantData;
use crate::structure::ports::{ACTUATOR_LABELS, DOF_NAMES, INTERFEROMETER_PORTS, SEISMOMETER_PORTS, TOP_PLATE_PORTS};

/// The relative strain energy of the computed rigid motions above which the structure is taken
/// to be held somewhere (not free): rounding leaves about 1e-15 on the reference plant.
pub const FREE_TOLERANCE: f64 = 1e-12;

/// Why the geometry could not be derived.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GeometryError {
    #[error("the plant has no port {0}")]
    MissingPort(String),
    #[error("the plant is not free with its ground rows free: a rigid motion of the top plate strains it by {0:.1e} of its stiffness (is it held somewhere?)")]
    NotFree(f64),
    #[error("{what} is singular: it cannot tell the six DoFs apart (condition number {condition:.1e})")]
    Singular { what: &'static str, condition: f64 },
    #[error("the stiffness bordered by the top-plate ports is singular")]
    Bordered,
}

/// A matrix that maps measurements (or wrenches) onto what the controller wants, with the
/// condition number of the kinematics it inverts.
#[derive(Debug, Clone, PartialEq)]
pub struct Mapping {
    /// The names of the columns: sensor ports, or wrench components.
    pub inputs: Vec<String>,
    /// The names of the rows: DoFs, or actuator labels.
    pub outputs: Vec<String>,
    pub matrix: DMatrix<f64>,
    /// sigma_max / sigma_min of the kinematics inverted (1 is ideal).
    pub condition: f64,
}

/// The mappings of docs/models.md 2.10. Each is `None` when the plant lacks its ports.
#[derive(Debug, Clone, PartialEq)]
pub struct Geometry {
    /// The nine channels of seismometers 1 to 3 (on the VIBISIO) to the VIBISIO's six rigid
    /// motions at the top-plate centre, by least squares.
    pub seismometers: Option<Mapping>,
    /// The six interferometers to the MPLAT's six motions relative to the VIBISIO.
    pub interferometers: Option<Mapping>,
    /// A wrench at the top-plate centre to the six VIBISIO coil forces that exert it on the
    /// VIBISIO.
    pub vibisio_actuators: Option<Mapping>,
    /// A wrench at the top-plate centre to the six MPLAT coil forces that exert it on the MPLAT.
    pub mplat_actuators: Option<Mapping>,
}

/// The columns of the named ports, or the first missing name.
fn ports(data: &PlantData, names: &[&str], part: fn(f64) -> f64) -> Result<DMatrix<f64>, GeometryError> {
    let mut matrix = DMatrix::zeros(data.dofs(), names.len());
    for (k, name) in names.iter().enumerate() {
        // A port of zeros is one the plant does not have (`mvms export-plant` writes the ports its
        // DOF map leaves out that way).
        let port = data
            .port(name)
            .filter(|p| p.vector.iter().any(|&x| x != 0.0))
            .ok_or_else(|| GeometryError::MissingPort((*name).into()))?;
        for (r, &x) in port.vector.iter().enumerate() {
            matrix[(r, k)] = part(x);
        }
    }
    Ok(matrix)
}

fn whole(x: f64) -> f64 {
    x
}
fn positive(x: f64) -> f64 {
    x.max(0.0)
}

/// The six rigid motions of the free structure (columns), each a unit motion of the top-plate
/// centre in one DoF: the solution u of [[K, P], [P^T, 0]] [u; lambda] = [0; e_d]. It is exact
/// for the stored K, but the stored K is itself rounded: its null space is uncertain by about
/// eps |K| / k along a mode of stiffness k.
pub fn rigid_motions(data: &PlantData) -> Result<DMatrix<f64>, GeometryError> {
    let top = ports(data, &TOP_PLATE_PORTS, whole)?;
    let n = data.dofs();
    // The stiffness and the ports are scaled alike so that the bordered matrix is balanced.
    let scale = data.stiffness.amax().max(f64::MIN_POSITIVE);
    let mut bordered = DMatrix::zeros(n + 6, n + 6);
    bordered.view_mut((0, 0), (n, n)).copy_from(&(&data.stiffness / scale));
    bordered.view_mut((0, n), (n, 6)).copy_from(&top);
    bordered.view_mut((n, 0), (6, n)).copy_from(&top.transpose());
    let mut rhs = DMatrix::<f64>::zeros(n + 6, 6);
    rhs.view_mut((n, 0), (6, 6)).fill_with_identity();
    // The soft isolators make the bordered matrix poorly conditioned (about 1e9 on the reference
    // plant). Refining the solve, even with residuals in twice the precision, does not help:
    // the stored K's own null space is only that accurate (see above), so a plain LU solve is
    // as good as any.
    let solution = bordered.clone().lu().solve(&rhs).ok_or(GeometryError::Bordered)?;
    let rigid = solution.rows(0, n).into_owned();
    // Strain energy relative to the stiffness: zero for a free structure.
    let strained = (&data.stiffness * &rigid).norm() / (data.stiffness.norm() * rigid.norm()).max(f64::MIN_POSITIVE);
    if strained.is_nan() || strained > FREE_TOLERANCE {
        return Err(GeometryError::NotFree(strained));
    }
    Ok(rigid)
}

/// The condition number of a matrix of full column rank, from its singular values.
fn condition(m: &DMatrix<f64>) -> f64 {
    let s = m.clone().svd(false, false).singular_values;
    let (max, min) = (s.max(), s.min());
    if min > 0.0 {
        max / min
    } else {
        f64::INFINITY
    }
}

/// The least-squares inverse of a kinematic matrix (measurements = G motions), refused when it
/// cannot separate the DoFs.
fn left_inverse(g: &DMatrix<f64>, what: &'static str) -> Result<(DMatrix<f64>, f64), GeometryError> {
    let condition = condition(g);
    if condition.is_nan() || condition >= 1e10 {
        return Err(GeometryError::Singular { what, condition });
    }
    let svd = g.clone().svd(true, true);
    let inverse = svd.pseudo_inverse(0.0).map_err(|_| GeometryError::Singular { what, condition })?;
    Ok((inverse, condition))
}

fn strings(names: &[&str]) -> Vec<String> {
    names.iter().map(|s| (*s).to_string()).collect()
}

impl Geometry {
    /// Derives every mapping whose ports the plant has from the plant alone; the top-plate ports
    /// and a free structure are required. The rigid motions come from the stiffness, which
    /// fixes them only to about eps |K| / k_soft along the softest modes (1e-6 on the reference
    /// plant, whose isolators are 1e9 times softer than its steel): ample for control, and
    /// the reason the reference plant's geometry is built from its coordinates instead.
    pub fn of(data: &PlantData) -> Result<Geometry, GeometryError> {
        Self::of_with_ends(data, &[])
    }

    /// [`Geometry::of`] for a plant some of whose actuators or interferometers are given by
    /// their nodes and an axis: such a port's vector mixes signs, so its coil (actuator) or
    /// mirror (interferometer) end cannot be told from the signs, and `ends` gives it by name.
    pub fn of_with_ends(data: &PlantData, ends: &[(String, DVector<f64>)]) -> Result<Geometry, GeometryError> {
        Self::from_rigid_motions_with_ends(data, &rigid_motions(data)?, ends)
    }

    /// The mappings for given rigid motions of the plant's DoFs (columns: unit motions of the
    /// top-plate centre in x, y, z, rx, ry, rz), such as the reference model's, built from its
    /// node coordinates.
    pub fn from_rigid_motions(data: &PlantData, rigid: &DMatrix<f64>) -> Result<Geometry, GeometryError> {
        Self::from_rigid_motions_with_ends(data, rigid, &[])
    }

    fn from_rigid_motions_with_ends(
        data: &PlantData,
        rigid: &DMatrix<f64>,
        ends: &[(String, DVector<f64>)],
    ) -> Result<Geometry, GeometryError> {
        // The driven end of each port: the coil of an actuator, the mirror of an interferometer
        // (docs/models.md 2.10). A port of single rows has it as its positive entries.
        // Ends of another plant's size are the caller's mistake, not a port the plant lacks.
        if let Some((name, end)) = ends.iter().find(|(_, end)| end.len() != data.dofs()) {
            return Err(GeometryError::MissingPort(format!(
                "{name} (its end has {} rows, the plant {})",
                end.len(),
                data.dofs()
            )));
        }
        let driven = |names: &[&str]| -> Result<DMatrix<f64>, GeometryError> {
            let mut matrix = ports(data, names, positive)?;
            for (k, name) in names.iter().enumerate() {
                if let Some((_, end)) = ends.iter().find(|(n, _)| n == name) {
                    matrix.set_column(k, end);
                }
            }
            Ok(matrix)
        };
        let sensor = |names: &[&str],
                      columns: Result<DMatrix<f64>, GeometryError>,
                      what: &'static str|
         -> Result<Option<Mapping>, GeometryError> {
            let Ok(columns) = columns else { return Ok(None) };
            let kinematics = columns.transpose() * rigid;
            let (matrix, condition) = left_inverse(&kinematics, what)?;
            Ok(Some(Mapping { inputs: strings(names), outputs: strings(&DOF_NAMES), matrix, condition }))
        };
        let actuators = |names: &[&str], what: &'static str| -> Result<Option<Mapping>, GeometryError> {
            let Ok(coils) = driven(names) else { return Ok(None) };
            // Column j: the wrench at the top-plate centre of a unit force of coil j.
            let wrenches = rigid.transpose() * coils;
            let (matrix, condition) = left_inverse(&wrenches, what)?;
            Ok(Some(Mapping { inputs: strings(&DOF_NAMES), outputs: strings(names), matrix, condition }))
        };
        let seismometers = &SEISMOMETER_PORTS[..9];
        Ok(Geometry {
            seismometers: sensor(seismometers, ports(data, seismometers, whole), "the seismometer kinematics")?,
            interferometers: sensor(
                &INTERFEROMETER_PORTS,
                driven(&INTERFEROMETER_PORTS),
                "the interferometer kinematics",
            )?,
            vibisio_actuators: actuators(&ACTUATOR_LABELS[..6], "the VIBISIO actuator layout")?,
            mplat_actuators: actuators(&ACTUATOR_LABELS[6..], "the MPLAT actuator layout")?,
        })
    }
}

/// The geometry with what the plant file alone cannot give: the bodies' masses, and the
/// fitted IUT wrench estimate. `io::geometry` gives it its file format.
#[derive(Debug, Clone, PartialEq)]
pub struct GeometryData {
    pub description: String,
    pub geometry: Geometry,
    pub vibisio_mass: Option<nalgebra::DMatrix<f64>>,
    pub mplat_mass: Option<nalgebra::DMatrix<f64>>,
    pub wrench_estimate: Option<super::wrench_estimate::WrenchEstimate>,
}
