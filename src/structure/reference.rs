//! The project's representative finite-element model of the MVMS (docs/models.md 1, 2.1), built from
//! beams, 6-DoF springs and point masses: the ground base on three feet with its bearing plate,
//! the VIBISIO isolator, the tetrahedral AISI 316 frame with its top plate, the seismometers and
//! balancing masses, the MPLAT isolator and plate with the specimen allowance, the 12 actuators
//! as coil/body node pairs along their axes and the 6 interferometer node pairs.
//!
//! ESA's model is not public; this one reproduces its published facts. The plates are beam
//! grillages (each cell covered by one beam in x and one in y, each carrying half the plate's
//! density, with the twisting rigidity of an isotropic plate); the base, top and MPLAT plates
//! are ribbed (steel over a fraction of each strip, deeper than a solid plate of the same
//! mass), which is how they reach the study's plate modes with the study's masses. The mesh
//! density `cells` (cells per plate side, at least 10 elements per frame member) scales the
//! model from about 2,700 DoFs (8 cells) to beyond 110,000 (74 cells).
//!
//! Tuning, done when the model is built so that it holds at every mesh:
//! - balancing masses bring the VIBISIO and MPLAT to m1 and m2 of the 2DoF equivalent
//!   (docs/models.md 2.5) and the ground base to the mass that carries the 33 % vertical share;
//! - the isolators' vertical stiffnesses are k1 and k2, so the vertical modes are the
//!   equivalent's 0.4535 and 0.9276 Hz;
//! - their torsional, lateral and rocking stiffnesses are solved so that the torsion modes fall
//!   at 0.601 and 1.347 Hz and the lateral/rocking pairs at 0.396, 0.637 and 1.139 Hz
//!   (docs/models.md 2.1's first ten modes): first on the rigid-body model of the two platforms, then
//!   corrected twice on the FE model's own modes;
//! - the feet's stiffness puts the ground base's vertical mode near 46.5 Hz.
//!
//! The plate depths, the frame tube and the share of balancing mass on the frame were set by
//! hand (at 8 and 16 cells) so that each component's lowest mode lies within 15 % of the
//! study's: bearing plate 120.8 Hz, top plate 132.7 Hz, base plate 161.7 Hz, frame 178.4 Hz.

use nalgebra::{DMatrix, Matrix3, Matrix6, Vector3};

use super::assembly::{Assembled, FeModel};
use super::craig_bampton::InterfaceDof;
use super::eigen::{lowest_modes, LanczosOptions};
use super::elements::{spring, Material, Section};
use super::modal::rigid_body_vectors;
use super::StructureError;
use crate::sparse::SparseMatrix;

/// Which body a node belongs to (they are joined only by the isolator and foot springs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Part {
    Ground,
    Base,
    Vibisio,
    Mplat,
}

/// The structural component a node belongs to, for telling which part a mode deforms (the
/// study lists the lowest mode of each, docs/models.md 2.1). Brackets, posts and hangers count with
/// the component they are fixed to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Component {
    Feet,
    BasePlate,
    BearingPlate,
    Frame,
    TopPlate,
    MplatPlate,
}

/// Every component, in the column order of `ReferenceModel::energy_shares`.
pub const COMPONENTS: [Component; 6] = [
    Component::Feet,
    Component::BasePlate,
    Component::BearingPlate,
    Component::Frame,
    Component::TopPlate,
    Component::MplatPlate,
];

/// One voice-coil actuator of docs/models.md 1: the coil ("upper") and body ("lower") nodes and the
/// actuation axis (local DoF 1).
#[derive(Debug, Clone, PartialEq)]
pub struct ActuatorNodes {
    pub label: &'static str,
    pub coil: usize,
    pub body: usize,
    pub axis: Vector3<f64>,
}

/// One interferometer: the head on the VIBISIO top plate, the mirror on the MPLAT plate and the
/// measuring axis.
#[derive(Debug, Clone, PartialEq)]
pub struct InterferometerNodes {
    pub head: usize,
    pub mirror: usize,
    pub axis: Vector3<f64>,
}

/// Parameters of the reference model; the defaults are the study's values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceOptions {
    /// Cells per plate side (the mesh density); frame members get max(10, cells) elements.
    pub cells: usize,
    /// The specimen allowance on the MPLAT plate, kg (docs/models.md 2.1).
    pub specimen_mass: f64,
    /// Equivalent masses of the two platforms and the isolators' vertical stiffnesses (docs/models.md 2.5).
    pub vibisio_mass: f64,
    pub mplat_mass: f64,
    pub vibisio_vertical_stiffness: f64,
    pub mplat_vertical_stiffness: f64,
    /// Mass of the ground base (its free DoFs), kg: 33 % of the vertical effective mass sits
    /// in its 46.5 Hz mode (docs/models.md 2.1), which with m1 + m2 = 269.6 kg carrying the rest
    /// makes about 143 kg.
    pub base_mass: f64,
    /// The ground base's vertical mode on its feet, Hz.
    pub base_frequency: f64,
    /// Targets of the isolator tuning, Hz: torsion (two), lateral/rocking pairs (four). The
    /// fourth pair lies above the study's first ten modes; with this geometry the three given
    /// pairs can be matched only if it lies above about 2.1 Hz.
    pub torsion_frequencies: [f64; 2],
    pub lateral_frequencies: [f64; 4],
}

impl Default for ReferenceOptions {
    fn default() -> Self {
        ReferenceOptions {
            cells: 8,
            specimen_mass: 50.0,
            vibisio_mass: 202.5,
            mplat_mass: 67.1,
            vibisio_vertical_stiffness: 2500.0,
            mplat_vertical_stiffness: 1499.0,
            base_mass: 143.0,
            base_frequency: 46.5,
            torsion_frequencies: [0.601, 1.347],
            lateral_frequencies: [0.396, 0.637, 1.139, 2.5],
        }
    }
}

/// The reference model: the FE model and its named nodes.
#[derive(Debug, Clone)]
pub struct ReferenceModel {
    pub model: FeModel,
    /// Foot nodes: their rotations are fixed; their translations are where the ground holds
    /// (or, through the large mass, drives) the facility.
    pub feet: [usize; 3],
    /// Centre node of the MPLAT plate (the IUT interface, docs/models.md 2.2).
    pub mplat_centre: usize,
    /// Centre node of the VIBISIO top plate.
    pub vibisio_centre: usize,
    /// Centre node of the ground base plate.
    pub base_centre: usize,
    pub actuators: Vec<ActuatorNodes>,
    pub interferometers: Vec<InterferometerNodes>,
    /// Three upper seismometers on the VIBISIO, then the ground one.
    pub seismometers: [usize; 4],
    pub part: Vec<Part>,
    pub component: Vec<Component>,
    /// The tuned isolator stiffnesses [kx, ky, kz, krx, kry, krz] (VIBISIO, MPLAT) and the
    /// stiffness of each foot.
    pub isolators: [[f64; 6]; 2],
    pub foot_stiffness: [f64; 6],
}

/// A square plate: side, height of its mid-plane, depth and the fraction of each strip's
/// width that is steel (1 for a solid plate; see `Builder::plate`), m.
#[derive(Debug, Clone, Copy)]
struct PlateSpec {
    side: f64,
    z: f64,
    depth: f64,
    fill: f64,
}

/// Heights and sizes, m.
const BASE_Z: f64 = 0.10;
const BASE: PlateSpec = PlateSpec { side: 1.0, z: BASE_Z, depth: 0.065, fill: 0.154 };
const FOOT_RADIUS: f64 = 0.45;
const FOOT_PAD_MASS: f64 = 2.0;
const BEARING: PlateSpec = PlateSpec { side: 0.4, z: 0.20, depth: 0.0075, fill: 1.0 };
const ISOLATOR_Z: f64 = 0.26;
const FRAME_CORNER_RADIUS: f64 = 0.38;
const TOP_Z: f64 = 0.90;
const TOP: PlateSpec = PlateSpec { side: 0.8, z: TOP_Z, depth: 0.041, fill: 0.366 };
/// The share of the VIBISIO's balancing mass carried by the frame members.
const FRAME_BALANCE_SHARE: f64 = 0.9;
const MPLAT_ISOLATOR_Z: f64 = 0.95;
const MPLAT_Z: f64 = 1.00;
const MPLAT: PlateSpec = PlateSpec { side: 0.44, z: MPLAT_Z, depth: 0.03, fill: 0.3 };

/// Angles (degrees) of the three corners of the frame and the actuator locations: +X at 0,
/// -X+Y at 120, -X-Y at 240 (docs/models.md 1's labels name the quadrant).
fn at(radius: f64, degrees: f64, z: f64) -> Vector3<f64> {
    let a = degrees.to_radians();
    Vector3::new(radius * a.cos(), radius * a.sin(), z)
}

fn tangent(degrees: f64) -> Vector3<f64> {
    let a = degrees.to_radians();
    Vector3::new(-a.sin(), a.cos(), 0.0)
}

struct Builder {
    model: FeModel,
    part: Vec<Part>,
    component: Vec<Component>,
    /// The component new nodes belong to.
    current: Component,
    steel: Material,
    stiff: Section,
}

/// A square grillage plate: its nodes row by row and the node index of grid point (i, j).
struct Plate {
    nodes: Vec<usize>,
    cells: usize,
    side: f64,
}

impl Plate {
    fn node(&self, i: usize, j: usize) -> usize {
        self.nodes[i * (self.cells + 1) + j]
    }

    fn centre(&self) -> usize {
        self.node(self.cells / 2, self.cells / 2)
    }

    /// The grid node nearest to (x, y).
    fn nearest(&self, x: f64, y: f64) -> usize {
        let index = |c: f64| (((c / self.side + 0.5) * self.cells as f64).round().max(0.0) as usize).min(self.cells);
        self.node(index(x), index(y))
    }
}

impl Builder {
    fn node(&mut self, position: Vector3<f64>, part: Part) -> usize {
        self.part.push(part);
        self.component.push(self.current);
        self.model.add_node(position)
    }

    /// A straight member of `segments` beams from node a to node b; returns its inner nodes.
    fn member(
        &mut self,
        a: usize,
        b: usize,
        segments: usize,
        section: Section,
        part: Part,
    ) -> Result<Vec<usize>, StructureError> {
        let (pa, pb) = (self.model.nodes()[a], self.model.nodes()[b]);
        let axis = pb - pa;
        let up = if axis.normalize().z.abs() > 0.9 { Vector3::x() } else { Vector3::z() };
        let mut previous = a;
        let mut inner = Vec::with_capacity(segments - 1);
        for s in 1..=segments {
            let next = if s == segments { b } else { self.node(pa + axis * (s as f64 / segments as f64), part) };
            self.model.add_beam(previous, next, up, self.steel, section)?;
            if s < segments {
                inner.push(next);
            }
            previous = next;
        }
        Ok(inner)
    }

    /// A stiff connection (bracket, post) of one element.
    fn link(&mut self, a: usize, b: usize) -> Result<(), StructureError> {
        let (pa, pb) = (self.model.nodes()[a], self.model.nodes()[b]);
        let up = if (pb - pa).normalize().z.abs() > 0.9 { Vector3::x() } else { Vector3::z() };
        self.model.add_beam(a, b, up, self.steel, self.stiff)
    }

    /// A plate of `side` at height `z`: solid of `depth` when `fill` is 1, or ribbed (steel
    /// over `fill` of every strip's width, `depth` deep) when less, which stiffens a plate of
    /// the same mass. Per unit width, area and second moment do not depend on the mesh.
    fn plate(
        &mut self,
        spec: PlateSpec,
        cells: usize,
        part: Part,
        component: Component,
    ) -> Result<Plate, StructureError> {
        let PlateSpec { side, z, depth, fill } = spec;
        self.current = component;
        let step = side / cells as f64;
        let mut nodes = Vec::with_capacity((cells + 1) * (cells + 1));
        for i in 0..=cells {
            for j in 0..=cells {
                nodes.push(
                    self.node(Vector3::new(-side / 2.0 + step * i as f64, -side / 2.0 + step * j as f64, z), part),
                );
            }
        }
        let plate = Plate { nodes, cells, side };
        // Each cell's strip carries half the density: the x and y beams overlap. A strip's
        // torsion constant is twice its bending moment (w h^3 / 6 for a solid plate): the x and
        // y strips together then have the twisting rigidity D (1 - nu) of an isotropic plate of
        // the same bending stiffness, which a rectangle's own torsion constant, counted in both
        // directions, would not give.
        let grillage = Material { density: self.steel.density / 2.0, ..self.steel };
        let strip = |width: f64| {
            let section = Section::rectangle(fill * width, depth);
            Section { torsion: 2.0 * section.iy, ..section }
        };
        for i in 0..=cells {
            for j in 0..=cells {
                // Edge strips are half as wide.
                let width_j = if j == 0 || j == cells { step / 2.0 } else { step };
                let width_i = if i == 0 || i == cells { step / 2.0 } else { step };
                if i < cells {
                    self.model.add_beam(
                        plate.node(i, j),
                        plate.node(i + 1, j),
                        Vector3::z(),
                        grillage,
                        strip(width_j),
                    )?;
                }
                if j < cells {
                    self.model.add_beam(
                        plate.node(i, j),
                        plate.node(i, j + 1),
                        Vector3::z(),
                        grillage,
                        strip(width_i),
                    )?;
                }
            }
        }
        Ok(plate)
    }

    /// Ground base: base plate on three feet, bearing plate on four posts, and the seat of
    /// the VIBISIO's isolator on the bearing plate.
    fn ground_base(&mut self, cells: usize) -> Result<GroundBase, StructureError> {
        let base = self.plate(BASE, cells, Part::Base, Component::BasePlate)?;
        self.current = Component::Feet;
        let mut feet = [0; 3];
        for (k, foot) in feet.iter_mut().enumerate() {
            let angle = 90.0 + 120.0 * k as f64;
            *foot = self.node(at(FOOT_RADIUS, angle, 0.0), Part::Ground);
            self.model.fix(*foot, &[3, 4, 5])?;
            // The foot pad: with the feet free (a reduction, the large mass) its translations
            // need a mass of their own, or M would be singular.
            self.model.add_point_mass(*foot, FOOT_PAD_MASS, Vector3::zeros())?;
        }
        let bearing = self.plate(BEARING, (cells / 2).max(2), Part::Base, Component::BearingPlate)?;
        self.current = Component::BearingPlate;
        for (i, j) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
            let corner = bearing.node(i * bearing.cells, j * bearing.cells);
            let p = self.model.nodes()[corner];
            let below = base.nearest(p.x, p.y);
            self.link(below, corner)?;
        }
        let vibisio_seat = self.node(Vector3::new(0.0, 0.0, ISOLATOR_Z), Part::Base);
        self.link(bearing.centre(), vibisio_seat)?;
        Ok(GroundBase { base, feet, vibisio_seat })
    }

    /// VIBISIO: the hub on the isolator and a tetrahedral frame of `segments` beams per member
    /// up to the top plate.
    fn vibisio(&mut self, cells: usize, segments: usize) -> Result<VibisioBody, StructureError> {
        let frame_tube = Section::tube(0.05, 0.003);
        let top = self.plate(TOP, cells, Part::Vibisio, Component::TopPlate)?;
        self.current = Component::Frame;
        let hub = self.node(Vector3::new(0.0, 0.0, ISOLATOR_Z), Part::Vibisio);
        let mut corners = [0; 3];
        let mut frame_nodes = Vec::new();
        for (k, corner) in corners.iter_mut().enumerate() {
            let p = at(FRAME_CORNER_RADIUS, 120.0 * k as f64, TOP_Z - 0.05);
            *corner = self.node(p, Part::Vibisio);
            frame_nodes.extend(self.member(hub, *corner, segments, frame_tube, Part::Vibisio)?);
            let above = top.nearest(p.x, p.y);
            self.link(*corner, above)?;
        }
        for k in 0..3 {
            frame_nodes.extend(self.member(corners[k], corners[(k + 1) % 3], segments, frame_tube, Part::Vibisio)?);
        }
        Ok(VibisioBody { top, hub, corners, frame_nodes })
    }

    /// Three seismometers hung 15 cm below the top plate, and the ground one on the base plate.
    fn seismometers(&mut self, top: &Plate, base: &Plate) -> Result<[usize; 4], StructureError> {
        self.current = Component::TopPlate;
        let mut seismometers = [0; 4];
        for (k, seismometer) in seismometers.iter_mut().take(3).enumerate() {
            let p = at(0.3, 60.0 + 120.0 * k as f64, TOP_Z - 0.15);
            let node = self.node(p, Part::Vibisio);
            let above = top.nearest(p.x, p.y);
            self.model.add_beam(above, node, Vector3::x(), self.steel, Section::tube(0.06, 0.006))?;
            self.model.add_point_mass(node, 15.0, Vector3::repeat(0.05))?;
            *seismometer = node;
        }
        let ground_seismometer = at(0.3, 60.0, BASE_Z);
        seismometers[3] = base.nearest(ground_seismometer.x, ground_seismometer.y);
        self.model.add_point_mass(seismometers[3], 15.0, Vector3::repeat(0.05))?;
        Ok(seismometers)
    }

    /// MPLAT on its isolator over the top plate's centre, with the specimen's mass spread over
    /// its plate.
    fn mplat(&mut self, top: &Plate, cells: usize, specimen_mass: f64) -> Result<MplatBody, StructureError> {
        let seat = self.node(Vector3::new(0.0, 0.0, MPLAT_ISOLATOR_Z), Part::Vibisio);
        self.link(top.centre(), seat)?;
        let plate = self.plate(MPLAT, cells, Part::Mplat, Component::MplatPlate)?;
        self.current = Component::MplatPlate;
        let hub = self.node(Vector3::new(0.0, 0.0, MPLAT_ISOLATOR_Z), Part::Mplat);
        self.link(hub, plate.centre())?;
        let specimen_share = specimen_mass / plate.nodes.len() as f64;
        for &node in &plate.nodes {
            self.model.add_point_mass(node, specimen_share, Vector3::zeros())?;
        }
        Ok(MplatBody { plate, seat, hub })
    }

    /// Actuators: VIBISIO pairs between the base plate and posts under the frame corners
    /// (coil on the VIBISIO), MPLAT pairs between the top plate and the MPLAT plate (coil on
    /// the MPLAT). Longitudinal = vertical, horizontal = tangential. Returned in the study's
    /// order (docs/models.md 1): 1..6 VIBISIO L/H pairs, then MPLAT 7..12.
    fn actuators(
        &mut self,
        corners: &[usize; 3],
        base: &Plate,
        top: &Plate,
        mplat: &Plate,
    ) -> Result<Vec<ActuatorNodes>, StructureError> {
        let mut actuators = Vec::new();
        let vibisio_labels = [
            ("ACT_VB_L_-X-Y", "ACT_VB_H_-X-Y", 240.0),
            ("ACT_VB_L_-X+Y", "ACT_VB_H_-X+Y", 120.0),
            ("ACT_VB_L_+X", "ACT_VB_H_+X", 0.0),
        ];
        for (longitudinal, horizontal, angle) in vibisio_labels {
            let corner = corners[((angle / 120.0) as usize) % 3];
            let p = at(FRAME_CORNER_RADIUS, angle, 0.5);
            let q = at(FRAME_CORNER_RADIUS + 0.04, angle, 0.5);
            self.current = Component::Frame;
            let coil = self.node(p, Part::Vibisio);
            self.link(corner, coil)?;
            let coil_h = self.node(q, Part::Vibisio);
            self.link(coil, coil_h)?;
            self.current = Component::BasePlate;
            let body = self.node(p, Part::Base);
            self.link(base.nearest(p.x, p.y), body)?;
            let body_h = self.node(q, Part::Base);
            self.link(body, body_h)?;
            actuators.push(ActuatorNodes { label: longitudinal, coil, body, axis: Vector3::z() });
            actuators.push(ActuatorNodes { label: horizontal, coil: coil_h, body: body_h, axis: tangent(angle) });
        }
        let mplat_labels = [
            ("ACT_MP_L_+X", 0.0, true),
            ("ACT_MP_L_-X-Y", 240.0, true),
            ("ACT_MP_L_-X+Y", 120.0, true),
            ("ACT_MP_H_-X", 180.0, false),
            ("ACT_MP_H_+X-Y", 300.0, false),
            ("ACT_MP_H_+X+Y", 60.0, false),
        ];
        let actuator_z = (TOP_Z + MPLAT_Z) / 2.0 - 0.01;
        for (label, angle, longitudinal) in mplat_labels {
            let p = at(0.2, angle, actuator_z);
            self.current = Component::MplatPlate;
            let coil = self.node(p, Part::Mplat);
            self.link(mplat.nearest(p.x, p.y), coil)?;
            self.current = Component::TopPlate;
            let body = self.node(p, Part::Vibisio);
            self.link(top.nearest(p.x, p.y), body)?;
            actuators.push(ActuatorNodes {
                label,
                coil,
                body,
                axis: if longitudinal { Vector3::z() } else { tangent(angle) },
            });
        }
        let order = super::ports::ACTUATOR_LABELS;
        actuators.sort_by_key(|a| order.iter().position(|l| *l == a.label));
        Ok(actuators)
    }

    /// The foot brackets on the base plate, one above each foot; the springs that join them
    /// follow once the base's mass is final (`foot_springs`).
    fn foot_brackets(&mut self, feet: &[usize; 3], base: &Plate) -> Result<[usize; 3], StructureError> {
        self.current = Component::BasePlate;
        let mut foot_tops = [0; 3];
        for (top_of_foot, &foot_node) in foot_tops.iter_mut().zip(feet) {
            let p = self.model.nodes()[foot_node];
            *top_of_foot = self.node(p, Part::Base);
            self.link(*top_of_foot, base.nearest(p.x, p.y))?;
        }
        Ok(foot_tops)
    }

    /// Balancing masses bring each body to its target mass. On the VIBISIO a share rides on
    /// the frame members (which sets the frame's modes near the study's 170-200 Hz), the rest
    /// on the top plate's perimeter; on the MPLAT on the plate's perimeter (both keep the
    /// in-plane inertia isotropic); on the ground base over the whole plate.
    fn balance_masses(
        &mut self,
        options: &ReferenceOptions,
        base: &Plate,
        vibisio: &VibisioBody,
        mplat: &Plate,
    ) -> Result<(), StructureError> {
        let perimeter = |plate: &Plate| -> Vec<usize> {
            (0..=plate.cells)
                .flat_map(|i| (0..=plate.cells).map(move |j| (i, j)))
                .filter(|&(i, j)| i == 0 || j == 0 || i == plate.cells || j == plate.cells)
                .map(|(i, j)| plate.node(i, j))
                .collect()
        };
        let placements = [
            (Part::Base, options.base_mass, vec![(base.nodes.clone(), 1.0)]),
            (
                Part::Vibisio,
                options.vibisio_mass,
                vec![
                    (vibisio.frame_nodes.clone(), FRAME_BALANCE_SHARE),
                    (perimeter(&vibisio.top), 1.0 - FRAME_BALANCE_SHARE),
                ],
            ),
            (Part::Mplat, options.mplat_mass, vec![(perimeter(mplat), 1.0)]),
        ];
        for (part, target, places) in placements {
            let have = mass_properties(&self.model, &self.part, part)?.mass;
            if have > target {
                return Err(StructureError::Parameter { name: "part mass", value: have, reason: "of the structure alone exceeds the target mass; lower the plate thicknesses or raise the target" });
            }
            for (nodes, fraction) in places {
                let share = (target - have) * fraction / nodes.len() as f64;
                for node in nodes {
                    self.model.add_point_mass(node, share, Vector3::zeros())?;
                }
            }
        }
        Ok(())
    }

    /// Feet: the base's vertical mode at `base_frequency` on three springs [k = w^2 m / 3
    /// each], three times as stiff laterally, which keeps the lateral modes of the base clear
    /// of its vertical one. Returns the stiffness of each foot.
    fn foot_springs(
        &mut self,
        base_frequency: f64,
        feet: &[usize; 3],
        foot_tops: &[usize; 3],
    ) -> Result<[f64; 6], StructureError> {
        let base_mass = mass_properties(&self.model, &self.part, Part::Base)?.mass;
        let foot = (2.0 * std::f64::consts::PI * base_frequency).powi(2) * base_mass / 3.0;
        let foot_stiffness = [3.0 * foot, 3.0 * foot, foot, 0.0, 0.0, 0.0];
        for (&foot_node, &top_of_foot) in feet.iter().zip(foot_tops) {
            self.model.add_spring(foot_node, top_of_foot, foot_stiffness, Matrix3::identity())?;
        }
        Ok(foot_stiffness)
    }
}

/// The ground base's plate, its feet, and the seat of the VIBISIO's isolator.
struct GroundBase {
    base: Plate,
    feet: [usize; 3],
    vibisio_seat: usize,
}

/// The VIBISIO's top plate, its isolator hub, the frame's three corners and the inner nodes of
/// the frame's members (where most of its balancing mass goes).
struct VibisioBody {
    top: Plate,
    hub: usize,
    corners: [usize; 3],
    frame_nodes: Vec<usize>,
}

/// The MPLAT's plate, and its isolator's seat (on the VIBISIO) and hub (on the MPLAT).
struct MplatBody {
    plate: Plate,
    seat: usize,
    hub: usize,
}

/// Interferometers: plate-to-plate, three vertical and three tangential.
fn interferometers(top: &Plate, mplat: &Plate) -> Vec<InterferometerNodes> {
    (0..6)
        .map(|k| {
            let angle = 30.0 + 60.0 * k as f64;
            let p = at(0.15, angle, 0.0);
            InterferometerNodes {
                head: top.nearest(p.x, p.y),
                mirror: mplat.nearest(p.x, p.y),
                axis: if k % 2 == 0 { Vector3::z() } else { tangent(angle) },
            }
        })
        .collect()
}

/// The finished structure with its two isolators, each a spring between its (seat, hub).
/// Tuned on the rigid-body model of the two platforms, then corrected on the FE model itself:
/// the structure's flexibility lowers the first lateral/rocking pair by about 1.5 % (more on
/// finer meshes), so each target of the rigid model is scaled by target / FE frequency and the
/// tuning repeated; two corrections bring every isolator mode to within 0.1 % of its target.
fn with_tuned_isolators(
    structure: &Builder,
    isolator_ends: [(usize, usize); 2],
    feet: &[usize; 3],
    options: &ReferenceOptions,
) -> Result<(FeModel, [[f64; 6]; 2]), StructureError> {
    let vibisio = mass_properties(&structure.model, &structure.part, Part::Vibisio)?;
    let mplat = mass_properties(&structure.model, &structure.part, Part::Mplat)?;
    let seats = [Vector3::new(0.0, 0.0, ISOLATOR_Z), Vector3::new(0.0, 0.0, MPLAT_ISOLATOR_Z)];
    let (mut torsion, mut lateral) = (options.torsion_frequencies, options.lateral_frequencies);
    let mut pass = 0;
    loop {
        let isolators = tune_isolators(&vibisio, &mplat, seats, torsion, lateral, options)?;
        let mut model = structure.model.clone();
        for (&(seat, hub), stiffness) in isolator_ends.iter().zip(isolators) {
            model.add_spring(seat, hub, stiffness, Matrix3::identity())?;
        }
        if pass == 2 {
            return Ok((model, isolators));
        }
        pass += 1;
        let assembled = held_at_feet(&model, feet)?.assemble()?;
        let k = SparseMatrix::from_triplets(&assembled.stiffness)
            .map_err(|source| StructureError::Matrix { matrix: "stiffness", source })?;
        let m = SparseMatrix::from_triplets(&assembled.mass)
            .map_err(|source| StructureError::Matrix { matrix: "mass", source })?;
        let highest = lateral.iter().chain(&torsion).fold(0.0f64, |a, b| a.max(*b));
        let modes =
            lowest_modes(&k, &m, &LanczosOptions { max_frequency: 1.2 * highest, ..LanczosOptions::default() })?;
        let kinds = rigid_mode_kinds(&vibisio, &mplat, seats, &isolators)?;
        if modes.frequencies.len() != kinds.len() {
            return Err(StructureError::NotConverged(format!(
                "the isolator tuning expected 12 modes below {:.3} Hz and found {}",
                1.2 * highest,
                modes.frequencies.len()
            )));
        }
        // The mean FE frequency of each kind of isolator mode (a lateral pair counts once).
        let mean = |wanted: RigidMode| {
            let (sum, count) = kinds
                .iter()
                .zip(&modes.frequencies)
                .filter(|(kind, _)| **kind == wanted)
                .fold((0.0, 0), |(s, c), (_, f)| (s + f, c + 1));
            sum / count as f64
        };
        for (i, target) in torsion.iter_mut().enumerate() {
            *target *= options.torsion_frequencies[i] / mean(RigidMode::Torsion(i));
        }
        for (i, target) in lateral.iter_mut().enumerate() {
            *target *= options.lateral_frequencies[i] / mean(RigidMode::Lateral(i));
        }
    }
}

/// Rigid-body mass properties of a part: mass, centre of gravity, inertia about it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassProperties {
    pub mass: f64,
    pub centre: Vector3<f64>,
    pub inertia: Matrix3<f64>,
}

impl ReferenceModel {
    /// Builds the model part by part, in the order that numbers its nodes (which the tests and
    /// the shipped plants rely on): ground base, VIBISIO, seismometers, MPLAT, actuators, foot
    /// brackets; then the balancing masses, the foot springs and the tuned isolators, each of
    /// which needs the masses placed before it.
    pub fn build(options: &ReferenceOptions) -> Result<Self, StructureError> {
        if options.cells < 2 || options.cells > 400 {
            return Err(StructureError::Parameter {
                name: "cells",
                value: options.cells as f64,
                reason: "must be 2 to 400",
            });
        }
        let cells = options.cells + options.cells % 2; // even, so that plates have a centre node
        let mut b = Builder {
            model: FeModel::new(),
            part: Vec::new(),
            component: Vec::new(),
            current: Component::BasePlate,
            steel: Material::aisi_316(),
            stiff: Section::tube(0.10, 0.002),
        };
        let ground = b.ground_base(cells)?;
        let vibisio = b.vibisio(cells, cells.max(10))?;
        let seismometers = b.seismometers(&vibisio.top, &ground.base)?;
        let mplat = b.mplat(&vibisio.top, cells, options.specimen_mass)?;
        let actuators = b.actuators(&vibisio.corners, &ground.base, &vibisio.top, &mplat.plate)?;
        let interferometers = interferometers(&vibisio.top, &mplat.plate);
        let foot_tops = b.foot_brackets(&ground.feet, &ground.base)?;
        b.balance_masses(options, &ground.base, &vibisio, &mplat.plate)?;
        let foot_stiffness = b.foot_springs(options.base_frequency, &ground.feet, &foot_tops)?;
        let seats = [(ground.vibisio_seat, vibisio.hub), (mplat.seat, mplat.hub)];
        let (model, isolators) = with_tuned_isolators(&b, seats, &ground.feet, options)?;
        Ok(ReferenceModel {
            model,
            feet: ground.feet,
            mplat_centre: mplat.plate.centre(),
            vibisio_centre: vibisio.top.centre(),
            base_centre: ground.base.centre(),
            actuators,
            interferometers,
            seismometers,
            part: b.part,
            component: b.component,
            isolators,
            foot_stiffness,
        })
    }

    /// K and M with the feet's translations free (the Craig-Bampton and large-mass form) or
    /// held (the study's full model, fixed at its feet).
    pub fn assemble(&self, feet_fixed: bool) -> Result<Assembled, StructureError> {
        if feet_fixed {
            held_at_feet(&self.model, &self.feet)?.assemble()
        } else {
            self.model.assemble()
        }
    }

    /// Mass, centre of gravity and inertia of one part.
    pub fn mass_properties(&self, part: Part) -> Result<MassProperties, StructureError> {
        mass_properties(&self.model, &self.part, part)
    }

    /// The rigid-body mass matrix of one part (with what it carries) for motions of the MPLAT
    /// plate centre, the point of docs/models.md 2.10.
    pub fn rigid_mass_at_top_plate(&self, part: Part) -> Result<DMatrix<f64>, StructureError> {
        rigid_mass(&self.model, &self.part, part, self.model.nodes()[self.mplat_centre])
    }

    /// The MVMS interface set of docs/models.md 2.2 for a reduction of `assembled` (feet free): each
    /// actuator's coil and body DoF along its axis, the feet translations, the six DoFs of the
    /// MPLAT plate centre (the IUT interface), the vertical DoF of the VIBISIO top plate centre
    /// (the VIBISIO DoF of the condensed model, docs/models.md 2.8) and the interferometers' head and
    /// mirror DoFs along their axes: 52 DoFs. The seismometers are observed through
    /// `CraigBampton::recovery` instead: as interface DoFs their 15 kg masses would be held in
    /// the fixed-interface problem, and the top plate's 129 Hz mode would need modes well
    /// beyond 500 Hz to come within 0.5 % (it came out 0.57 % high).
    pub fn interface(&self, assembled: &Assembled) -> Result<Vec<InterfaceDof>, StructureError> {
        let missing = |node: usize| {
            StructureError::Interface(format!(
                "node {node} has no free translations in this assembly (are the feet fixed?)"
            ))
        };
        let translations = |node: usize| Self::translations(assembled, node).ok_or_else(|| missing(node));
        let mut interface = Vec::new();
        for actuator in &self.actuators {
            interface.push(InterfaceDof::Along { translations: translations(actuator.coil)?, axis: actuator.axis });
            interface.push(InterfaceDof::Along { translations: translations(actuator.body)?, axis: actuator.axis });
        }
        for &foot in &self.feet {
            interface.extend(translations(foot)?.map(InterfaceDof::Row));
        }
        for dof in 0..6 {
            interface.push(InterfaceDof::Row(
                assembled.row(self.mplat_centre, dof).ok_or_else(|| missing(self.mplat_centre))?,
            ));
        }
        interface.push(InterfaceDof::Row(
            assembled.row(self.vibisio_centre, 2).ok_or_else(|| missing(self.vibisio_centre))?,
        ));
        for interferometer in &self.interferometers {
            interface.push(InterfaceDof::Along {
                translations: translations(interferometer.head)?,
                axis: interferometer.axis,
            });
            interface.push(InterfaceDof::Along {
                translations: translations(interferometer.mirror)?,
                axis: interferometer.axis,
            });
        }
        Ok(interface)
    }

    /// For every mode (rows) the share of its kinetic energy in each component (columns, in
    /// the order of `COMPONENTS`): phi_r (M phi)_r summed over the component's rows, which
    /// adds up to 1 for a mass-normalised mode.
    pub fn energy_shares(&self, assembled: &Assembled, mass: &SparseMatrix, shapes: &DMatrix<f64>) -> DMatrix<f64> {
        let m_phi = mass.mul_dense(shapes);
        let mut shares = DMatrix::zeros(shapes.ncols(), COMPONENTS.len());
        for (row, &(node, _)) in assembled.dofs.iter().enumerate() {
            let c = COMPONENTS.iter().position(|c| *c == self.component[node]).unwrap_or(0);
            for k in 0..shapes.ncols() {
                shares[(k, c)] += shapes[(row, k)] * m_phi[(row, k)];
            }
        }
        shares
    }

    /// The lowest mode above `above` Hz whose kinetic energy lies mostly in `component` (its
    /// largest share, and above 40 %): (index, frequency).
    pub fn lowest_mode_of(
        &self,
        component: Component,
        frequencies: &[f64],
        shares: &DMatrix<f64>,
        above: f64,
    ) -> Option<(usize, f64)> {
        let c = COMPONENTS.iter().position(|x| *x == component)?;
        let leads = |k: usize| (0..COMPONENTS.len()).all(|other| shares[(k, other)] <= shares[(k, c)]);
        (0..frequencies.len())
            .find(|&k| frequencies[k] > above && shares[(k, c)] > 0.4 && leads(k))
            .map(|k| (k, frequencies[k]))
    }

    /// Rows of the free DoFs a node's translations occupy in an assembly.
    pub fn translations(assembled: &Assembled, node: usize) -> Option<[usize; 3]> {
        Some([assembled.row(node, 0)?, assembled.row(node, 1)?, assembled.row(node, 2)?])
    }
}

/// Mass, centre of gravity and inertia of one part, from its share of the assembled mass
/// matrix (R^T M R over the part's DoFs).
fn mass_properties(model: &FeModel, part_of: &[Part], part: Part) -> Result<MassProperties, StructureError> {
    let rigid_mass = rigid_mass(model, part_of, part, Vector3::zeros())?;
    let mass = rigid_mass[(0, 0)];
    if mass.is_nan() || mass <= 0.0 {
        return Err(StructureError::Parameter { name: "part mass", value: mass, reason: "must be positive" });
    }
    // Static moments: rigid_mass[(i, 3 + j)] = m (e_j x c)_i.
    let centre = Vector3::new(rigid_mass[(1, 5)], rigid_mass[(2, 3)], rigid_mass[(0, 4)]) / mass;
    let about_origin = Matrix3::from_fn(|i, j| rigid_mass[(3 + i, 3 + j)]);
    let c = centre;
    let parallel = (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * mass;
    Ok(MassProperties { mass, centre, inertia: about_origin - parallel })
}

/// The 6x6 rigid-body mass matrix of one part for motions of `point` (x, y, z, rx, ry, rz):
/// R^T M R with the rigid-body vectors restricted to the part's DoFs.
fn rigid_mass(
    model: &FeModel,
    part_of: &[Part],
    part: Part,
    point: Vector3<f64>,
) -> Result<DMatrix<f64>, StructureError> {
    let assembled = model.assemble()?;
    let mut rigid = rigid_body_vectors(&assembled, model.nodes(), point);
    for (row, &(node, _)) in assembled.dofs.iter().enumerate() {
        if part_of[node] != part {
            rigid.row_mut(row).fill(0.0);
        }
    }
    let m = SparseMatrix::from_triplets(&assembled.mass)
        .map_err(|source| StructureError::Matrix { matrix: "mass", source })?
        .mul_dense(&rigid);
    Ok(rigid.transpose() * m)
}

/// The model with the feet's translations held too (their rotations always are).
fn held_at_feet(model: &FeModel, feet: &[usize; 3]) -> Result<FeModel, StructureError> {
    let mut held = model.clone();
    for &foot in feet {
        held.fix(foot, &[0, 1, 2])?;
    }
    Ok(held)
}

/// The 12-DoF rigid-body model (VIBISIO, MPLAT; each [x, y, z, rx, ry, rz] at its centre of
/// gravity) on the two isolators, as (K, M).
fn rigid_model(
    vibisio: &MassProperties,
    mplat: &MassProperties,
    seats: [Vector3<f64>; 2],
    isolators: &[[f64; 6]; 2],
) -> Result<(DMatrix<f64>, DMatrix<f64>), StructureError> {
    // Displacement of a point p of a body: u_p = u_c + theta x (p - c) = T [u_c; theta].
    let kinematics = |p: Vector3<f64>, c: Vector3<f64>| {
        let r = p - c;
        let mut t = Matrix6::identity();
        // theta x r = -r x theta: the skew matrix of -r.
        let skew = Matrix3::new(0.0, r.z, -r.y, -r.z, 0.0, r.x, r.y, -r.x, 0.0);
        t.fixed_view_mut::<3, 3>(0, 3).copy_from(&skew);
        t
    };
    let mut k = DMatrix::zeros(12, 12);
    let mut m = DMatrix::zeros(12, 12);
    for (b, body) in [vibisio, mplat].iter().enumerate() {
        for d in 0..3 {
            m[(6 * b + d, 6 * b + d)] = body.mass;
        }
        m.view_mut((6 * b + 3, 6 * b + 3), (3, 3)).copy_from(&body.inertia);
    }
    // Isolator 0: ground (fixed) to VIBISIO; isolator 1: VIBISIO to MPLAT.
    for (s, stiffness) in isolators.iter().enumerate() {
        let element = spring(*stiffness, &Matrix3::identity())?;
        let mut t = DMatrix::zeros(12, 12);
        if s == 1 {
            t.view_mut((0, 0), (6, 6)).copy_from(&kinematics(seats[1], vibisio.centre));
        }
        let body = if s == 0 { vibisio } else { mplat };
        t.view_mut((6, 6 * s), (6, 6)).copy_from(&kinematics(seats[s], body.centre));
        let local = DMatrix::from_fn(12, 12, |i, j| element[(i, j)]);
        k += t.transpose() * local * t;
    }
    Ok((k, m))
}

/// What a mode of the rigid-body model is: a lateral/rocking mode (the i-th of the four, each
/// a pair), a torsion mode (i-th of two) or a vertical one.
#[derive(Debug, Clone, Copy, PartialEq)]
enum RigidMode {
    Lateral(usize),
    Torsion(usize),
    Vertical,
}

/// The kinds of the rigid model's twelve modes in order of frequency.
fn rigid_mode_kinds(
    vibisio: &MassProperties,
    mplat: &MassProperties,
    seats: [Vector3<f64>; 2],
    isolators: &[[f64; 6]; 2],
) -> Result<Vec<RigidMode>, StructureError> {
    let (k, m) = rigid_model(vibisio, mplat, seats, isolators)?;
    let modes = super::modal::dense_modes(&k, &m)?;
    let (mut lateral, mut torsion) = (0, 0);
    let mut kinds = Vec::with_capacity(12);
    for mode in modes.shapes.column_iter() {
        let weight = |dofs: &[usize]| dofs.iter().map(|&d| mode[d] * mode[d]).sum::<f64>();
        let (sideways, twist, vertical) = (weight(&[0, 1, 3, 4, 6, 7, 9, 10]), weight(&[5, 11]), weight(&[2, 8]));
        kinds.push(if sideways >= twist && sideways >= vertical {
            lateral += 1;
            RigidMode::Lateral((lateral - 1) / 2)
        } else if twist >= vertical {
            torsion += 1;
            RigidMode::Torsion(torsion - 1)
        } else {
            RigidMode::Vertical
        });
    }
    Ok(kinds)
}

/// Frequencies (Hz, sorted) of the sub-problem of the rigid model on the listed DoFs.
fn block_frequencies(k: &DMatrix<f64>, m: &DMatrix<f64>, dofs: &[usize]) -> Result<Vec<f64>, StructureError> {
    let pick = |a: &DMatrix<f64>| DMatrix::from_fn(dofs.len(), dofs.len(), |i, j| a[(dofs[i], dofs[j])]);
    Ok(super::modal::dense_modes(&pick(k), &pick(m))?.frequencies)
}

/// Solves the isolators' lateral, rocking and torsional stiffnesses so that the rigid-body
/// model has the target frequencies (Newton on the logarithms of the stiffnesses; the
/// directions decouple because both isolators and both centres of gravity lie on the z axis).
fn tune_isolators(
    vibisio: &MassProperties,
    mplat: &MassProperties,
    seats: [Vector3<f64>; 2],
    torsion_targets: [f64; 2],
    lateral_targets: [f64; 4],
    options: &ReferenceOptions,
) -> Result<[[f64; 6]; 2], StructureError> {
    let build = |lateral: [f64; 2], rocking: [f64; 2], torsion: [f64; 2]| {
        [
            [lateral[0], lateral[0], options.vibisio_vertical_stiffness, rocking[0], rocking[0], torsion[0]],
            [lateral[1], lateral[1], options.mplat_vertical_stiffness, rocking[1], rocking[1], torsion[1]],
        ]
    };
    // Torsion: a two-inertia chain, solved by Newton as the rest.
    let solve = |dofs: &[usize],
                 targets: &[f64],
                 start: Vec<f64>,
                 make: &dyn Fn(&[f64]) -> [[f64; 6]; 2]|
     -> Result<Vec<f64>, StructureError> {
        let mut x: Vec<f64> = start.iter().map(|v| v.ln()).collect();
        let residual = |x: &[f64]| -> Result<Vec<f64>, StructureError> {
            let values: Vec<f64> = x.iter().map(|v| v.exp()).collect();
            let (k, m) = rigid_model(vibisio, mplat, seats, &make(&values))?;
            let f = block_frequencies(&k, &m, dofs)?;
            Ok(f.iter().zip(targets).map(|(f, t)| (f / t).ln()).collect())
        };
        for _ in 0..60 {
            let r = residual(&x)?;
            if r.iter().all(|e| e.abs() < 1e-12) {
                return Ok(x.iter().map(|v| v.exp()).collect());
            }
            let n = x.len();
            let mut jacobian = DMatrix::zeros(targets.len(), n);
            for j in 0..n {
                let mut shifted = x.clone();
                shifted[j] += 1e-6;
                let rj = residual(&shifted)?;
                for i in 0..targets.len() {
                    jacobian[(i, j)] = (rj[i] - r[i]) / 1e-6;
                }
            }
            let step = jacobian
                .svd(true, true)
                .solve(&nalgebra::DVector::from_vec(r.clone()), 1e-12)
                .map_err(|e| StructureError::NotConverged(e.to_string()))?;
            let scale = (1.0f64).min(1.0 / step.amax().max(1e-300));
            for j in 0..n {
                x[j] -= scale * step[j];
            }
        }
        Err(StructureError::NotConverged(format!(
            "the isolator tuning found no stiffnesses for the targets {targets:?} Hz"
        )))
    };
    let torsion =
        solve(&[5, 11], &torsion_targets, vec![50.0, 20.0], &|t| build([1.0, 1.0], [1.0, 1.0], [t[0], t[1]]))?;
    let lateral = solve(&[0, 4, 6, 10], &lateral_targets, vec![5000.0, 1000.0, 2000.0, 20.0], &|v| {
        build([v[0], v[2]], [v[1], v[3]], [torsion[0], torsion[1]])
    })?;
    Ok(build([lateral[0], lateral[2]], [lateral[1], lateral[3]], [torsion[0], torsion[1]]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::structure::eigen::{lowest_modes, LanczosOptions};
    use crate::structure::modal::effective_masses;

    /// The FE rows of the feet's three translations.
    fn foot_rows(reference: &ReferenceModel, free: &Assembled) -> Vec<usize> {
        reference.feet.iter().flat_map(|&f| (0..3).map(move |d| free.row(f, d).unwrap())).collect()
    }

    fn modes_of(
        reference: &ReferenceModel,
        max_frequency: f64,
    ) -> (Assembled, crate::structure::modal::Modes, DMatrix<f64>) {
        let assembled = reference.assemble(true).unwrap();
        let k = SparseMatrix::from_triplets(&assembled.stiffness).unwrap();
        let m = SparseMatrix::from_triplets(&assembled.mass).unwrap();
        let modes = lowest_modes(&k, &m, &LanczosOptions { max_frequency, ..LanczosOptions::default() }).unwrap();
        let rigid = rigid_body_vectors(&assembled, reference.model.nodes(), Vector3::zeros());
        // Gamma = Phi^T M R [2.39], with the sparse M.
        let gamma = modes.shapes.transpose() * m.mul_dense(&rigid);
        (assembled, modes, effective_masses(&gamma))
    }

    /// The study's first ten modes (docs/models.md 2.1), the two vertical ones within 1 % and with
    /// their vertical effective-mass shares, the others within 5 %.
    #[test]
    fn the_first_ten_modes_are_the_studys() {
        let reference = ReferenceModel::build(&ReferenceOptions::default()).unwrap();
        let (assembled, modes, effective) = modes_of(&reference, 60.0);
        assert!(assembled.dofs.len() > 2000, "{} DoFs", assembled.dofs.len());
        let study = [0.396, 0.397, 0.454, 0.601, 0.637, 0.640, 0.928, 1.139, 1.141, 1.347];
        for (k, (ours, theirs)) in modes.frequencies.iter().zip(study).enumerate() {
            assert!((ours / theirs - 1.0).abs() < 0.05, "mode {}: {ours} Hz vs {theirs} Hz", k + 1);
        }
        let vertical_total: f64 = effective.column(2).sum();
        // Below 60 Hz the vertical effective masses must already hold most of the free mass.
        let free_mass = reference.mass_properties(Part::Base).unwrap().mass + 202.5 + 67.1;
        assert!(vertical_total > 0.9 * free_mass, "{vertical_total} of {free_mass}");
        for (index, frequency, share) in [(2, 0.4535, 0.625), (6, 0.9276, 0.029)] {
            assert!(
                (modes.frequencies[index] / frequency - 1.0).abs() < 0.01,
                "{} vs {frequency}",
                modes.frequencies[index]
            );
            let ours = effective[(index, 2)] / free_mass;
            assert!((ours - share).abs() < 0.1 * share, "mode {}: vertical share {ours} vs {share}", index + 1);
        }
    }

    /// The vertical modes agree with the 2DoF equivalent of docs/models.md 2.5 (closed form of m1, m2,
    /// k1, k2), and refining the mesh moves none of the first ten modes by more than 0.5 %.
    #[test]
    fn vertical_modes_match_the_2dof_equivalent_and_do_not_move_with_the_mesh() {
        let options = ReferenceOptions::default();
        let coarse = ReferenceModel::build(&options).unwrap();
        // 32 cells (about 23,000 DoFs): a mesh whose random start vectors are dominated by
        // high modes, which once stopped the Lanczos iteration before it had found any.
        let fine = ReferenceModel::build(&ReferenceOptions { cells: 32, ..options }).unwrap();
        let (_, coarse_modes, _) = modes_of(&coarse, 2.0);
        let (fine_assembled, fine_modes, _) = modes_of(&fine, 2.0);
        assert!(
            fine_assembled.dofs.len() > 8 * coarse.assemble(true).unwrap().dofs.len(),
            "{} DoFs",
            fine_assembled.dofs.len()
        );
        for (a, b) in coarse_modes.frequencies.iter().zip(&fine_modes.frequencies).take(10) {
            assert!((a / b - 1.0).abs() < 0.005, "{a} vs {b}");
        }
        let (m1, m2, k1, k2) = (
            options.vibisio_mass,
            options.mplat_mass,
            options.vibisio_vertical_stiffness,
            options.mplat_vertical_stiffness,
        );
        let (b, c) = (-(m1 * k2 + m2 * (k1 + k2)) / (m1 * m2), k1 * k2 / (m1 * m2));
        for (index, root) in [(2, (-b - (b * b - 4.0 * c).sqrt()) / 2.0), (6, (-b + (b * b - 4.0 * c).sqrt()) / 2.0)] {
            let expected = root.sqrt() / (2.0 * std::f64::consts::PI);
            assert!(
                (coarse_modes.frequencies[index] / expected - 1.0).abs() < 0.002,
                "{} vs {expected}",
                coarse_modes.frequencies[index]
            );
        }
    }

    /// Every actuator's coil and body nodes sit at one point on different bodies, with the
    /// study's labels in the study's order; the masses are the equivalent's.
    #[test]
    fn actuators_and_masses_are_where_the_study_puts_them() {
        let reference = ReferenceModel::build(&ReferenceOptions::default()).unwrap();
        let labels: Vec<&str> = reference.actuators.iter().map(|a| a.label).collect();
        assert_eq!(labels[0], "ACT_VB_L_-X-Y");
        assert_eq!(labels[6], "ACT_MP_L_+X");
        assert_eq!(labels[11], "ACT_MP_H_+X+Y");
        for actuator in &reference.actuators {
            let nodes = reference.model.nodes();
            assert!((nodes[actuator.coil] - nodes[actuator.body]).norm() < 1e-12);
            assert_ne!(reference.part[actuator.coil], reference.part[actuator.body]);
            let p = nodes[actuator.coil];
            let quadrant = actuator.label.rsplit('_').next().unwrap();
            assert_eq!(quadrant.contains("+X"), p.x > 1e-9, "{} at {p:?}", actuator.label);
            assert_eq!(quadrant.contains("-X"), p.x < -1e-9, "{} at {p:?}", actuator.label);
            assert_eq!(quadrant.contains("+Y"), p.y > 1e-9, "{} at {p:?}", actuator.label);
            assert_eq!(quadrant.contains("-Y"), p.y < -1e-9, "{} at {p:?}", actuator.label);
        }
        assert!((reference.mass_properties(Part::Vibisio).unwrap().mass - 202.5).abs() < 1e-9);
        assert!((reference.mass_properties(Part::Mplat).unwrap().mass - 67.1).abs() < 1e-9);
    }

    /// The Craig-Bampton model of the reference model on the MVMS interface against the full
    /// model, both fixed at the feet. With the default 500 Hz cut-off every mode below 200 Hz
    /// (the band of the study is 100 Hz) lies within 0.5 %; the first 30 modes (to 219 Hz)
    /// need the cut-off at 750 Hz, the usual rule of about three times the highest frequency
    /// kept. Effective masses of every mode above a 1 % share within 2 % (issue 4).
    #[test]
    fn craig_bampton_model_matches_the_full_model() {
        use crate::structure::craig_bampton::CraigBampton;
        use crate::structure::modal::dense_modes;
        let reference = ReferenceModel::build(&ReferenceOptions::default()).unwrap();
        let (_, full, full_effective) = modes_of(&reference, 400.0);
        let free = reference.assemble(false).unwrap();
        let interface = reference.interface(&free).unwrap();
        assert_eq!(interface.len(), 52);
        let foot_rows = foot_rows(&reference, &free);
        let feet: Vec<usize> = (0..interface.len())
            .filter(|&b| matches!(interface[b], InterfaceDof::Row(r) if foot_rows.contains(&r)))
            .collect();
        assert_eq!(feet.len(), 9);
        // The fixed model's influence vectors: rigid motion of every DoF but the held feet (a
        // unit ground motion), expressed in CB coordinates. With the feet rows zeroed first, the
        // modal coordinates pick up what the feet's constraint modes would have carried.
        let mut rigid = rigid_body_vectors(&free, reference.model.nodes(), Vector3::zeros());
        for &row in &foot_rows {
            rigid.row_mut(row).fill(0.0);
        }
        for (cut_off, count) in [(500.0, full.frequencies.iter().filter(|f| **f < 200.0).count()), (750.0, 30)] {
            let cb = CraigBampton::reduce(
                &free.stiffness,
                &free.mass,
                &interface,
                &LanczosOptions { max_frequency: cut_off, ..LanczosOptions::default() },
            )
            .unwrap();
            // Hold the feet: drop their nine boundary coordinates.
            let keep: Vec<usize> = (0..cb.mass.nrows()).filter(|i| !feet.contains(i)).collect();
            let pick = |a: &DMatrix<f64>| DMatrix::from_fn(keep.len(), keep.len(), |i, j| a[(keep[i], keep[j])]);
            let reduced = dense_modes(&pick(&cb.stiffness), &pick(&cb.mass)).unwrap();
            assert!(count >= 25, "{count}");
            for k in 0..count {
                let (ours, reference_frequency) = (reduced.frequencies[k], full.frequencies[k]);
                assert!(
                    (ours / reference_frequency - 1.0).abs() < 0.005,
                    "cut-off {cut_off} Hz, mode {}: CB {ours} Hz, full {reference_frequency} Hz",
                    k + 1
                );
            }
            let rigid_cb = cb.coordinates_of(&rigid);
            let rigid_kept = DMatrix::from_fn(keep.len(), 6, |i, d| rigid_cb[(keep[i], d)]);
            let cb_effective = effective_masses(&(reduced.shapes.transpose() * pick(&cb.mass) * rigid_kept));
            for d in 0..3 {
                let total: f64 = full_effective.column(d).sum();
                for k in 0..count {
                    if full_effective[(k, d)] > 0.01 * total {
                        let (ours, theirs) = (cb_effective[(k, d)], full_effective[(k, d)]);
                        assert!(
                            (ours / theirs - 1.0).abs() < 0.02,
                            "cut-off {cut_off} Hz, mode {} direction {d}: CB {ours} kg, full {theirs} kg",
                            k + 1
                        );
                    }
                }
            }
        }
    }

    /// The lowest mode of each structural component (the one whose kinetic energy it leads,
    /// above the rigid-body modes of the base on its feet) where the study lists it
    /// (docs/models.md 2.1), within 15 %, at the default mesh and a finer one.
    #[test]
    fn structural_modes_fall_where_the_study_lists_them() {
        let study = [
            (Component::BearingPlate, 120.78),
            (Component::TopPlate, 132.69),
            (Component::BasePlate, 161.68),
            (Component::Frame, 178.36),
        ];
        for cells in [8, 16] {
            let reference = ReferenceModel::build(&ReferenceOptions { cells, ..ReferenceOptions::default() }).unwrap();
            let (assembled, modes, _) = modes_of(&reference, 260.0);
            let mass = SparseMatrix::from_triplets(&assembled.mass).unwrap();
            let shares = reference.energy_shares(&assembled, &mass, &modes.shapes);
            for row in 0..shares.nrows() {
                assert!((shares.row(row).sum() - 1.0).abs() < 1e-9);
            }
            for (component, frequency) in study {
                let (_, ours) = reference
                    .lowest_mode_of(component, &modes.frequencies, &shares, 100.0)
                    .unwrap_or_else(|| panic!("no {component:?} mode below 260 Hz"));
                assert!(
                    (ours / frequency - 1.0).abs() < 0.15,
                    "{cells} cells: {component:?} at {ours} Hz, the study's at {frequency} Hz"
                );
            }
        }
    }

    /// The validation chain of the study (docs/models.md 2): vertical transmissibilities a_MPLAT/a_base
    /// and a_VIBISIO/a_base of the full model (a sparse solve per frequency, [2.23]), its
    /// Craig-Bampton model and the 14-DoF condensed model agree within 0.5 dB from 0.1 to
    /// 20 Hz, and the 2DoF equivalent within 1 dB at both resonances; every model's resonances
    /// lie within 1 % of the study's 0.4535 and 0.9276 Hz. With the ground motion enforced and
    /// by the large-mass method. Structural damping eta = 0.04 (docs/models.md 2.5) in every model.
    #[test]
    fn vertical_transmissibilities_of_the_whole_model_chain_overlap() {
        use crate::structure::condensed::{condense, tie, transmissibility, GroundMotion};
        use crate::structure::craig_bampton::CraigBampton;
        use nalgebra::Complex;
        let options = ReferenceOptions::default();
        let reference = ReferenceModel::build(&options).unwrap();
        let free = reference.assemble(false).unwrap();
        let feet = |d: usize| reference.feet.iter().map(|&f| free.row(f, d).unwrap()).collect::<Vec<_>>();
        let (vertical, horizontal) = (feet(2), [feet(0), feet(1)].concat());
        let (mplat, vibisio) =
            (free.row(reference.mplat_centre, 2).unwrap(), free.row(reference.vibisio_centre, 2).unwrap());
        // Full model: feet tied vertically to one ground DoF, held horizontally.
        let full = tie(&free.stiffness, &free.mass, &vertical, &horizontal).unwrap();
        let full_rows = [full.row_of[mplat].unwrap(), full.row_of[vibisio].unwrap()];
        // CB model of the free model, its feet coordinates tied the same way.
        let interface = reference.interface(&free).unwrap();
        let position = |row: usize| interface.iter().position(|d| *d == InterfaceDof::Row(row)).unwrap();
        let cb = CraigBampton::reduce(&free.stiffness, &free.mass, &interface, &LanczosOptions::default()).unwrap();
        let (cb_k, cb_m) =
            (crate::sparse::Triplets::from_dense(&cb.stiffness), crate::sparse::Triplets::from_dense(&cb.mass));
        let cb_tied = tie(
            &cb_k,
            &cb_m,
            &vertical.iter().map(|&r| position(r)).collect::<Vec<_>>(),
            &horizontal.iter().map(|&r| position(r)).collect::<Vec<_>>(),
        )
        .unwrap();
        let cb_rows = [cb_tied.row_of[position(mplat)].unwrap(), cb_tied.row_of[position(vibisio)].unwrap()];
        // Condensed model: MPLAT, VIBISIO and ground vertical plus 11 modal DoFs (docs/models.md 2.8).
        let condensed =
            condense(&cb_tied.stiffness, &cb_tied.mass, &[cb_rows[0], cb_rows[1], cb_tied.tied], 11, 1e6).unwrap();
        assert_eq!(condensed.mass.nrows(), 14);
        let (co_k, co_m) = (
            crate::sparse::Triplets::from_dense(&condensed.stiffness),
            crate::sparse::Triplets::from_dense(&condensed.mass),
        );

        let eta = 0.04;
        let band: Vec<f64> = (0..=120).map(|k| 0.1 * 200f64.powf(k as f64 / 120.0)).collect();
        let near = |centre: f64| -> Vec<f64> { (0..=60).map(|k| centre * (0.97 + 0.06 * k as f64 / 60.0)).collect() };
        let (m1, m2, k1, k2) = (
            options.vibisio_mass,
            options.mplat_mass,
            options.vibisio_vertical_stiffness,
            options.mplat_vertical_stiffness,
        );
        // The 2DoF equivalent, closed form: [[k1' + k2' - w^2 m1, -k2'], [-k2', k2' - w^2 m2]] u = [k1'; 0].
        let two_dof = |f: f64| -> [Complex<f64>; 2] {
            let w2 = (2.0 * std::f64::consts::PI * f).powi(2);
            let (a, b) = (Complex::new(k1, eta * k1), Complex::new(k2, eta * k2));
            let (d11, d12, d22) = (a + b - w2 * m1, -b, b - w2 * m2);
            let det = d11 * d22 - d12 * d12;
            [(-d12 * a) / det, (d22 * a) / det] // [MPLAT, VIBISIO]
        };
        let db = |z: Complex<f64>| 20.0 * z.norm().log10();
        let total_mass = options.vibisio_mass + options.mplat_mass + options.base_mass;
        for motion in [GroundMotion::Enforced, GroundMotion::LargeMass { mass: 1e6 * total_mass, spring: 1.0 }] {
            let run = |k: &crate::sparse::Triplets,
                       m: &crate::sparse::Triplets,
                       ground: usize,
                       rows: [usize; 2],
                       frequencies: &[f64]| {
                transmissibility(k, m, eta, ground, &rows, frequencies, motion).unwrap()
            };
            let full_t = run(&full.stiffness, &full.mass, full.tied, full_rows, &band);
            let cb_t = run(&cb_tied.stiffness, &cb_tied.mass, cb_tied.tied, cb_rows, &band);
            let co_t = run(&co_k, &co_m, 2, [0, 1], &band);
            for (column, f) in band.iter().enumerate() {
                for output in 0..2 {
                    let reference_db = db(full_t[(output, column)]);
                    for (name, other) in [("CB", &cb_t), ("condensed", &co_t)] {
                        let ours = db(other[(output, column)]);
                        assert!(
                            (ours - reference_db).abs() < 0.5,
                            "{motion:?} {name} output {output} at {f:.3} Hz: {ours:.3} dB vs full {reference_db:.3} dB"
                        );
                    }
                }
            }
            // Resonances: the peaks of a_VIBISIO/a_base near each of the study's frequencies.
            for study in [0.4535, 0.9276] {
                let grid = near(study);
                let peak = |t: &DMatrix<Complex<f64>>| {
                    let best = (0..grid.len()).max_by(|&a, &b| t[(1, a)].norm().total_cmp(&t[(1, b)].norm())).unwrap();
                    (grid[best], db(t[(0, best)]), db(t[(1, best)]))
                };
                let peaks = [
                    peak(&run(&full.stiffness, &full.mass, full.tied, full_rows, &grid)),
                    peak(&run(&cb_tied.stiffness, &cb_tied.mass, cb_tied.tied, cb_rows, &grid)),
                    peak(&run(&co_k, &co_m, 2, [0, 1], &grid)),
                ];
                let equivalent: Vec<[Complex<f64>; 2]> = grid.iter().map(|&f| two_dof(f)).collect();
                let best = (0..grid.len())
                    .max_by(|&a, &b| equivalent[a][1].norm().total_cmp(&equivalent[b][1].norm()))
                    .unwrap();
                for (name, (frequency, mplat_db, vibisio_db)) in ["full", "CB", "condensed"].iter().zip(peaks) {
                    assert!(
                        (frequency / study - 1.0).abs() < 0.01,
                        "{motion:?} {name}: resonance at {frequency} Hz, the study's at {study} Hz"
                    );
                    let (two_mplat, two_vibisio) = (db(two_dof(frequency)[0]), db(two_dof(frequency)[1]));
                    assert!((mplat_db - two_mplat).abs() < 1.0 && (vibisio_db - two_vibisio).abs() < 1.0, "{motion:?} {name} at {frequency} Hz: {mplat_db:.2}/{vibisio_db:.2} dB, 2DoF {two_mplat:.2}/{two_vibisio:.2} dB");
                }
                assert!((grid[best] / study - 1.0).abs() < 0.01, "2DoF resonance at {} Hz", grid[best]);
            }
        }
    }

    /// The reference CB model, feet held, with its 12 voice coils (docs/models.md 2.3): one volt on
    /// each of the three vertical VIBISIO actuators lifts the VIBISIO and the MPLAT statically
    /// by 3 mu (1 V / R) / k1, as the 2DoF equivalent's isolator spring says (within 0.5 %: the
    /// structure is not rigid), and each coil
    /// adds its electrical pole near -R/L.
    #[test]
    fn the_cb_model_with_its_voice_coils_has_the_equivalents_static_gain() {
        use crate::structure::craig_bampton::CraigBampton;
        use crate::structure::electromechanical::{ActuatorCoordinates, SecondOrder};
        use crate::structure::equivalent::Actuators;
        let options = ReferenceOptions::default();
        let reference = ReferenceModel::build(&options).unwrap();
        let free = reference.assemble(false).unwrap();
        let interface = reference.interface(&free).unwrap();
        let cb = CraigBampton::reduce(&free.stiffness, &free.mass, &interface, &LanczosOptions::default()).unwrap();
        let foot_rows = foot_rows(&reference, &free);
        let keep: Vec<usize> = (0..cb.mass.nrows())
            .filter(|&i| {
                !(i < interface.len() && matches!(interface[i], InterfaceDof::Row(r) if foot_rows.contains(&r)))
            })
            .collect();
        let new_index = |old: usize| keep.iter().position(|&k| k == old).unwrap();
        let pick = |a: &DMatrix<f64>| DMatrix::from_fn(keep.len(), keep.len(), |i, j| a[(keep[i], keep[j])]);
        let model = SecondOrder {
            mass: pick(&cb.mass),
            damping: pick(&cb.modal_damping(0.02)),
            stiffness: pick(&cb.stiffness),
        };
        // The interface lists each actuator's coil, then body, in the study's order.
        let actuators: Vec<ActuatorCoordinates> =
            (0..12).map(|j| ActuatorCoordinates { coil: new_index(2 * j), body: new_index(2 * j + 1) }).collect();
        let position = |row: usize| new_index(interface.iter().position(|d| *d == InterfaceDof::Row(row)).unwrap());
        let observed = [
            position(free.row(reference.mplat_centre, 2).unwrap()),
            position(free.row(reference.vibisio_centre, 2).unwrap()),
        ];
        let coil = Actuators::Voltage { inductance: 0.6e-3, resistance: 6.0, force_constant: 2.5 };
        let system = model.state_space(&actuators, coil, &DMatrix::zeros(keep.len(), 0), &observed).unwrap();
        assert_eq!(system.states(), 2 * keep.len() + 12);
        assert_eq!(system.inputs(), 12);
        let dc = system.frequency_response(2.0 * std::f64::consts::PI * 1e-4).unwrap();
        let vertical_vibisio = [0, 2, 4]; // ACT_VB_L_-X-Y, ACT_VB_L_-X+Y, ACT_VB_L_+X
        let expected = 3.0 * 2.5 / 6.0 / options.vibisio_vertical_stiffness;
        for (k, name) in ["MPLAT", "VIBISIO"].iter().enumerate() {
            let lift: f64 = vertical_vibisio.iter().map(|&j| dc[(k, j)].re).sum();
            // The structure's own compliance (feet, base plate, frame) adds about 0.1 %.
            assert!(lift > expected && lift / expected - 1.0 < 5e-3, "{name}: {lift} m per volt, expected {expected}");
        }
        let eigenvalues = crate::control::analysis::eigenvalues(system.a()).unwrap();
        let electrical =
            eigenvalues.iter().filter(|l| (l.re / (-6.0 / 0.6e-3) - 1.0).abs() < 0.05 && l.im.abs() < 1.0).count();
        assert_eq!(electrical, 12, "poles near -R/L");
        assert!(eigenvalues.iter().all(|l| l.re < 0.0));
    }
}
