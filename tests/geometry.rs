//! Issue 15: the geometry of docs/models.md 2.10 of the shipped Craig-Bampton plant, checked
//! against the reference model's node coordinates without the plant: a rigid motion of the
//! top-plate centre moves each sensor's point by t + theta x (p - c), and the sensor matrix must
//! turn those readings back into the unit vector of the DoF; the coil forces of a commanded
//! wrench, summed with their lever arms, must be that wrench. The geometry derived from the
//! plant's stiffness alone (the route of a user's plant) must agree with it.

use mvms::structure::geometry::GeometryData;
use mvms::structure::geometry::{Geometry, Mapping};
use mvms::structure::reference::{Part, ReferenceModel};
use mvms::structure::reference_plant::{craig_bampton_plant, reference_geometry};
use nalgebra::{DMatrix, DVector, Vector3};

const TOLERANCE: f64 = 1e-9;

struct Setup {
    reference: ReferenceModel,
    plant: mvms::structure::plant_data::PlantData,
    file: GeometryData,
}

fn setup() -> Setup {
    let reference = ReferenceModel::build(&Default::default()).unwrap();
    // The geometry does not depend on the fixed-interface modes: a low cut-off keeps it quick.
    let plant = craig_bampton_plant(&reference, 50.0).unwrap();
    let file = reference_geometry(&reference, &plant).unwrap();
    Setup { reference, plant, file }
}

impl Setup {
    fn centre(&self) -> Vector3<f64> {
        self.reference.model.nodes()[self.reference.mplat_centre]
    }

    /// The displacement of `point` for the unit rigid motion `dof` of the top-plate centre.
    fn moved(&self, point: Vector3<f64>, dof: usize) -> Vector3<f64> {
        if dof < 3 {
            Vector3::ith(dof, 1.0)
        } else {
            Vector3::ith(dof - 3, 1.0).cross(&(point - self.centre()))
        }
    }
}

fn unit(k: usize) -> DVector<f64> {
    let mut e = DVector::zeros(6);
    e[k] = 1.0;
    e
}

/// mapping * kinematics, which must be the identity.
fn check_inverse(mapping: &Mapping, kinematics: &DMatrix<f64>, what: &str, tolerance: f64) {
    let product = &mapping.matrix * kinematics;
    let error = (&product - DMatrix::<f64>::identity(6, 6)).amax();
    assert!(error < tolerance, "{what}: mapping x kinematics = {product} (error {error:e})");
    println!("{what}: condition number {:.3}, error {error:.1e}", mapping.condition);
}

#[test]
fn rigid_motions_read_back_through_every_sensor_matrix_give_their_dof() {
    let s = setup();
    let nodes = s.reference.model.nodes();
    // Seismometers 1 to 3 on the VIBISIO, x, y, z each: 9 readings of 6 motions.
    let seismometers =
        DMatrix::from_fn(9, 6, |row, dof| s.moved(nodes[s.reference.seismometers[row / 3]], dof)[row % 3]);
    check_inverse(s.file.geometry.seismometers.as_ref().unwrap(), &seismometers, "seismometers", TOLERANCE);
    // The interferometers read the MPLAT mirror's motion along the beam (the VIBISIO held).
    let interferometers = DMatrix::from_fn(6, 6, |k, dof| {
        let i = &s.reference.interferometers[k];
        assert_eq!(s.reference.part[i.mirror], Part::Mplat);
        i.axis.normalize().dot(&s.moved(nodes[i.mirror], dof))
    });
    check_inverse(s.file.geometry.interferometers.as_ref().unwrap(), &interferometers, "interferometers", TOLERANCE);
}

#[test]
fn coil_forces_of_a_commanded_wrench_sum_to_that_wrench_about_the_top_plate_centre() {
    let s = setup();
    let nodes = s.reference.model.nodes();
    let centre = s.centre();
    let g = &s.file.geometry;
    for (mapping, actuators, body) in [
        (g.vibisio_actuators.as_ref().unwrap(), &s.reference.actuators[..6], Part::Vibisio),
        (g.mplat_actuators.as_ref().unwrap(), &s.reference.actuators[6..], Part::Mplat),
    ] {
        println!("{body:?} actuators: condition number {:.3}", mapping.condition);
        for (a, label) in actuators.iter().zip(&mapping.outputs) {
            assert_eq!(a.label, label);
            // The coil drives the body the wrench is meant for.
            assert_eq!(s.reference.part[a.coil], body, "{}", a.label);
        }
        for dof in 0..6 {
            let forces = &mapping.matrix * unit(dof);
            let (mut force, mut moment) = (Vector3::zeros(), Vector3::zeros());
            for (a, f) in actuators.iter().zip(forces.iter()) {
                let along = a.axis.normalize() * *f;
                force += along;
                moment += (nodes[a.coil] - centre).cross(&along);
            }
            let wrench = DVector::from_iterator(6, force.iter().chain(moment.iter()).copied());
            let error = (&wrench - unit(dof)).amax();
            assert!(error < TOLERANCE, "{body:?}, DoF {dof}: {wrench} (error {error:e})");
        }
    }
}

#[test]
fn the_bodies_masses_are_those_of_the_reference_parts() {
    let s = setup();
    for (mass, part) in [(&s.file.vibisio_mass, Part::Vibisio), (&s.file.mplat_mass, Part::Mplat)] {
        let mass = mass.as_ref().unwrap();
        let properties = s.reference.mass_properties(part).unwrap();
        // Translational block: the part's mass; the coupling block: m [r x] with r the centre
        // of gravity about the top-plate centre.
        let r = properties.centre - s.centre();
        for i in 0..3 {
            assert!((mass[(i, i)] - properties.mass).abs() < 1e-9 * properties.mass);
        }
        let moment_of_unit_rotation = |axis: usize| properties.mass * Vector3::ith(axis, 1.0).cross(&r);
        for axis in 0..3 {
            for i in 0..3 {
                let expected = moment_of_unit_rotation(axis)[i];
                assert!(
                    (mass[(i, 3 + axis)] - expected).abs() < 1e-9 * properties.mass,
                    "{part:?} ({i}, {})",
                    3 + axis
                );
            }
        }
        assert!(mass.clone().cholesky().is_some(), "{part:?}: not positive definite");
    }
}

#[test]
fn the_geometry_of_the_stiffness_alone_agrees_and_a_held_plant_is_refused() {
    let s = setup();
    let derived = Geometry::of(&s.plant).unwrap();
    let g = &s.file.geometry;
    // The stiffness fixes the rigid motions only to eps |K| / k_isolator (see Geometry::of).
    for (name, ours, reference) in [
        ("seismometers", &derived.seismometers, &g.seismometers),
        ("interferometers", &derived.interferometers, &g.interferometers),
        ("vibisio_actuators", &derived.vibisio_actuators, &g.vibisio_actuators),
        ("mplat_actuators", &derived.mplat_actuators, &g.mplat_actuators),
    ] {
        let (a, b) = (&ours.as_ref().unwrap().matrix, &reference.as_ref().unwrap().matrix);
        let difference = (a - b).amax() / b.amax();
        println!("{name}: derived from the stiffness, relative difference {difference:.1e}");
        assert!(difference < 1e-5, "{name}: {difference:e}");
    }
    // Ground the first foot row with a stiff spring: the structure is no longer free.
    let mut held = s.plant.clone();
    let row = held.ground[0].rows[0];
    held.stiffness[(row, row)] += held.stiffness.amax();
    let error = Geometry::of(&held).unwrap_err().to_string();
    assert!(error.contains("not free"), "{error}");
    // A plant without its top-plate ports has no point to refer to.
    let mut plant = s.plant.clone();
    plant.ports.retain(|p| p.name != "top_plate.rz");
    assert!(Geometry::of(&plant).unwrap_err().to_string().contains("top_plate.rz"));
}

#[test]
fn the_geometry_file_reads_back_bit_for_bit_and_refuses_a_wrong_shape() {
    let s = setup();
    let text = s.file.to_json();
    assert_eq!(GeometryData::parse(&text, "geometry.json").unwrap(), s.file);
    let broken = text.replacen("\"condition\"", "\"extra\": 1, \"condition\"", 1);
    let error = GeometryData::parse(&broken, "geometry.json").unwrap_err().to_string();
    assert!(error.contains("geometry.json") && error.contains("extra"), "{error}");
    // The fitted wrench estimate travels with it, and one with a row too few is refused by name.
    let estimate = s.file.wrench_estimate.as_ref().expect("the reference plant has every sensor the fit needs");
    assert_eq!(estimate.mapping.matrix.shape(), (6, 45));
    let mut short = s.file.clone();
    if let Some(e) = short.wrench_estimate.as_mut() {
        e.mapping.matrix = e.mapping.matrix.rows(0, 5).into_owned();
    }
    let error = GeometryData::parse(&short.to_json(), "geometry.json").unwrap_err().to_string();
    assert!(error.contains("wrench_estimate.matrix is 5x45, it must be 6x45"), "{error}");
}
