//! The plant data of the reference model that the `MvmsCB` and `MvmsCondensedCB` FMUs carry
//! (data/mvms_cb.plant, data/mvms_condensed_cb.plant, written by `mvms reference-plants`): the
//! Craig-Bampton model with its ports, and the 14-DoF condensed model of docs/models.md 2.8.

use nalgebra::{DMatrix, DVector};

use super::condensed::{condense, tie};
use super::craig_bampton::{CraigBampton, InterfaceDof};
use super::eigen::LanczosOptions;
use super::geometry::{Geometry, GeometryData};
use super::modal::rigid_body_vectors;
use super::reference::{Part, ReferenceModel};
use super::StructureError;
use crate::sparse::Triplets;
use crate::structure::plant_data::{GroundGroup, PlantData, Port};
use crate::structure::ports::{
    condensed as condensed_ports, INTERFEROMETER_PORTS, SEISMOMETER_PORTS, TOP_PLATE_PORTS, VIBISIO_PORTS,
};

pub use crate::structure::ports::DOF_NAMES;

fn unit(n: usize, row: usize) -> DVector<f64> {
    let mut e = DVector::zeros(n);
    e[row] = 1.0;
    e
}

fn symmetric(a: &DMatrix<f64>) -> DMatrix<f64> {
    (a + a.transpose()) * 0.5
}

/// The Craig-Bampton plant of the reference model (feet free, fixed-interface modes up to
/// `cut_off` Hz). Ports:
/// - each actuator by its label (docs/models.md 1): +1 on its coil, -1 on its body, along its axis;
/// - `top_plate.x` ... `top_plate.rz`: the MPLAT plate centre, where the IUT acts;
/// - `vibisio.x` ... `vibisio.rz`: the VIBISIO top plate centre (recovered through T_CB);
/// - `seismometer1.x` ... `seismometer4.z`: the three hung seismometers, then the ground one;
/// - `interferometer1` ... `interferometer6`: mirror (MPLAT) minus head (VIBISIO) along the beam.
///
/// Ground groups x, y, z: the feet's translations.
pub fn craig_bampton_plant(reference: &ReferenceModel, cut_off: f64) -> Result<PlantData, StructureError> {
    let free = reference.assemble(false)?;
    let interface = reference.interface(&free)?;
    let cb = CraigBampton::reduce(
        &free.stiffness,
        &free.mass,
        &interface,
        &LanczosOptions { max_frequency: cut_off, ..LanczosOptions::default() },
    )?;
    let n = cb.mass.nrows();
    let missing = |what: String| StructureError::Interface(format!("{what} is not in the reference model's interface"));
    let position = |row: usize| interface.iter().position(|d| *d == InterfaceDof::Row(row));
    let row = |node: usize, dof: usize| free.row(node, dof).ok_or_else(|| missing(format!("node {node} DoF {dof}")));

    let mut ground = Vec::new();
    for (d, name) in DOF_NAMES[..3].iter().enumerate() {
        let rows = reference
            .feet
            .iter()
            .map(|&f| position(row(f, d)?).ok_or_else(|| missing(format!("foot {f} {name}"))))
            .collect::<Result<Vec<_>, _>>()?;
        ground.push(GroundGroup { name: (*name).into(), rows });
    }

    let mut ports = Vec::new();
    // The interface lists each actuator's coil, then its body (ReferenceModel::interface).
    for (j, actuator) in reference.actuators.iter().enumerate() {
        ports.push(Port { name: actuator.label.into(), vector: unit(n, 2 * j) - unit(n, 2 * j + 1) });
    }
    for (d, name) in DOF_NAMES.iter().enumerate() {
        let at = position(row(reference.mplat_centre, d)?).ok_or_else(|| missing(format!("top plate {name}")))?;
        ports.push(Port { name: TOP_PLATE_PORTS[d].into(), vector: unit(n, at) });
    }
    let recovered = |rows: &[usize]| cb.recovery(rows);
    let vibisio_rows = (0..6).map(|d| row(reference.vibisio_centre, d)).collect::<Result<Vec<_>, _>>()?;
    let vibisio = recovered(&vibisio_rows)?;
    for (d, name) in VIBISIO_PORTS.iter().enumerate() {
        ports.push(Port { name: (*name).into(), vector: vibisio.row(d).transpose() });
    }
    for (k, &node) in reference.seismometers.iter().enumerate() {
        let rows = (0..3).map(|d| row(node, d)).collect::<Result<Vec<_>, _>>()?;
        let t = recovered(&rows)?;
        let names = SEISMOMETER_PORTS
            .get(3 * k..3 * k + 3)
            .ok_or_else(|| missing(format!("a port name for seismometer {}", k + 1)))?;
        for (d, name) in names.iter().enumerate() {
            ports.push(Port { name: (*name).into(), vector: t.row(d).transpose() });
        }
    }
    let first = 2 * reference.actuators.len() + 3 * reference.feet.len() + 6 + 1;
    for k in 0..reference.interferometers.len() {
        let (head, mirror) = (first + 2 * k, first + 2 * k + 1);
        if !matches!(interface.get(mirror), Some(InterfaceDof::Along { .. })) {
            return Err(missing(format!("interferometer {}", k + 1)));
        }
        let name =
            INTERFEROMETER_PORTS.get(k).ok_or_else(|| missing(format!("a port name for interferometer {}", k + 1)))?;
        ports.push(Port { name: (*name).into(), vector: unit(n, mirror) - unit(n, head) });
    }
    let data = PlantData {
        mass: symmetric(&cb.mass),
        stiffness: symmetric(&cb.stiffness),
        damping: None,
        ground,
        modal: (cb.boundary_len()..n).collect(),
        ports,
        description: format!(
            "MVMS reference model ({} FE DoFs), Craig-Bampton on {} interface DoFs and {} fixed-interface modes up to {cut_off} Hz",
            free.dofs.len(),
            cb.boundary_len(),
            cb.modal_len()
        ),
        defaults: Vec::new(),
        decompositions: Vec::new(),
    };
    data.check().map_err(|e| StructureError::Interface(e.to_string()))?;
    Ok(data)
}

/// The condensed model of docs/models.md 2.8: rows MPLAT z, VIBISIO z, ground z, then 11 modes,
/// from the Craig-Bampton model with its feet tied vertically to the ground DoF and held
/// horizontally. Ports `mplat`, `vibisio`, `actuator1` (VIBISIO: coil on the VIBISIO, body on
/// the ground; [3.60]) and `actuator2` (MPLAT: coil on the MPLAT, body on the VIBISIO; [3.79]);
/// ground group z: row 3.
pub fn condensed_plant(reference: &ReferenceModel) -> Result<PlantData, StructureError> {
    let free = reference.assemble(false)?;
    let interface = reference.interface(&free)?;
    let cb = CraigBampton::reduce(&free.stiffness, &free.mass, &interface, &LanczosOptions::default())?;
    let position = |row: usize| {
        interface
            .iter()
            .position(|d| *d == InterfaceDof::Row(row))
            .ok_or_else(|| StructureError::Interface(format!("row {row} is not in the interface")))
    };
    let foot_positions = |d: usize| {
        reference.feet.iter().map(|&f| position(free.row(f, d).unwrap_or(usize::MAX))).collect::<Result<Vec<_>, _>>()
    };
    let (vertical, horizontal) = (foot_positions(2)?, [foot_positions(0)?, foot_positions(1)?].concat());
    let tied = tie(&Triplets::from_dense(&cb.stiffness), &Triplets::from_dense(&cb.mass), &vertical, &horizontal)?;
    let node_row = |node: usize| -> Result<usize, StructureError> {
        let row = position(free.row(node, 2).unwrap_or(usize::MAX))?;
        tied.row_of[row].ok_or_else(|| StructureError::Interface(format!("node {node} was held")))
    };
    let physical = [node_row(reference.mplat_centre)?, node_row(reference.vibisio_centre)?, tied.tied];
    let condensed = condense(&tied.stiffness, &tied.mass, &physical, 11, 1e6)?;
    let n = condensed.mass.nrows();
    let ports = vec![
        Port { name: condensed_ports::MPLAT.into(), vector: unit(n, 0) },
        Port { name: condensed_ports::VIBISIO.into(), vector: unit(n, 1) },
        Port { name: condensed_ports::ACTUATOR1.into(), vector: unit(n, 1) - unit(n, 2) },
        Port { name: condensed_ports::ACTUATOR2.into(), vector: unit(n, 0) - unit(n, 1) },
    ];
    let data = PlantData {
        mass: symmetric(&condensed.mass),
        stiffness: symmetric(&condensed.stiffness),
        damping: None,
        ground: vec![GroundGroup { name: "z".into(), rows: vec![2] }],
        modal: (3..n).collect(),
        ports,
        description: format!(
            "MVMS reference model condensed to MPLAT, VIBISIO and ground vertical plus {} modes ({} Hz)",
            condensed.frequencies.len(),
            condensed.frequencies.iter().map(|f| format!("{f:.1}")).collect::<Vec<_>>().join(", ")
        ),
        defaults: Vec::new(),
        decompositions: Vec::new(),
    };
    data.check().map_err(|e| StructureError::Interface(e.to_string()))?;
    Ok(data)
}

/// The geometry file of the reference Craig-Bampton plant (docs/models.md 2.10): the mappings
/// derived from the plant's ports and the rigid motions of the model's node coordinates, and
/// the VIBISIO's and the MPLAT's rigid-body masses from the reference model's parts (which the
/// plant file does not record), and the IUT wrench estimate fitted on the plant.
pub fn reference_geometry(reference: &ReferenceModel, plant: &PlantData) -> Result<GeometryData, StructureError> {
    let geometry = Geometry::from_rigid_motions(plant, &rigid_motions(reference, plant.dofs())?)
        .map_err(|e| StructureError::Interface(e.to_string()))?;
    let wrench_estimate = super::wrench_estimate::fit(plant, &geometry, super::wrench_estimate::DEFAULT_XI)?;
    Ok(GeometryData {
        description: format!("geometry of {}", plant.description),
        geometry,
        vibisio_mass: Some(symmetric(&reference.rigid_mass_at_top_plate(Part::Vibisio)?)),
        mplat_mass: Some(symmetric(&reference.rigid_mass_at_top_plate(Part::Mplat)?)),
        wrench_estimate,
    })
}

/// The six rigid motions of the top-plate centre in the Craig-Bampton plant's coordinates, from
/// the reference model's node coordinates: each interface DoF takes its node's motion (along its
/// axis), and the fixed-interface modal coordinates are zero, since the constraint modes carry a
/// rigid motion of the interface into the interior exactly.
pub fn rigid_motions(reference: &ReferenceModel, dofs: usize) -> Result<DMatrix<f64>, StructureError> {
    let free = reference.assemble(false)?;
    let interface = reference.interface(&free)?;
    let centre = reference.model.nodes()[reference.mplat_centre];
    let r = rigid_body_vectors(&free, reference.model.nodes(), centre);
    if interface.len() > dofs {
        return Err(StructureError::Interface(format!(
            "a plant of {dofs} DoFs cannot hold the {} interface DoFs",
            interface.len()
        )));
    }
    let mut rigid = DMatrix::zeros(dofs, 6);
    for (k, dof) in interface.iter().enumerate() {
        for d in 0..6 {
            rigid[(k, d)] = match *dof {
                InterfaceDof::Row(row) => r[(row, d)],
                InterfaceDof::Along { translations, axis } => {
                    let a = axis.normalize();
                    (0..3).map(|i| a[i] * r[(translations[i], d)]).sum()
                }
            };
        }
    }
    Ok(rigid)
}
