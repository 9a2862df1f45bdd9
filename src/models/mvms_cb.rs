//! `MvmsCB`: the full Craig-Bampton plant of the reference model (6 DoF) with its 12 voice-coil
//! actuators and their electrical dynamics, ground acceleration at the feet through the
//! large-mass method, and the IUT force and moment at the top-plate centre; read from
//! resources/mvms_cb.plant (or a user's plant written by `mvms export-plant`).

use super::plant_family::{
    self, ActuatorInput, FilePlant, FilePlantModel, LoadedPlant, StructureDamping, ACTUATORS_TYPE, FULL_DAMPING_TYPE,
    STEPPING_TYPE,
};
use crate::structure::plant_data::PlantData;
use crate::control::saturate;
use crate::model::{Kind, Model, ModelError, ModelSpec, Resources, Unit, ValueReference, Values, Variable};
use crate::structure::plant::{Derivative, Observation, PlantDamping, PlantOptions};

pub const RESOURCE: &str = "mvms_cb.plant";

pub const SPEC: ModelSpec = ModelSpec {
    identifier: "MvmsCB",
    description: "MVMS full Craig-Bampton plant (6 DoF, read from resources/mvms_cb.plant) with 12 voice-coil actuators and their coil dynamics, ground acceleration at the feet through the large-mass method, IUT force and moment at the top-plate centre; exact zero-order-hold stepping in modal form",
    variables,
    create,
    default_stop_time: 10.0,
    resource_files: &[RESOURCE],
};

use crate::structure::ports::{
    with_actuator_labels, ACTUATOR_LABELS, INTERFEROMETER_PORTS, SEISMOMETER_PORTS, TOP_PLATE_PORTS, VIBISIO_PORTS,
};

/// `[prefix + label]` for every actuator label.
macro_rules! prefixed {
    ($prefix:literal, $($label:literal),*) => {
        [$(concat!($prefix, $label)),*]
    };
}

const VOLTAGE_NAMES: [&str; 12] = with_actuator_labels!(prefixed, "e_");
const FORCE_NAMES: [&str; 12] = with_actuator_labels!(prefixed, "f_c_");
const CURRENT_NAMES: [&str; 12] = with_actuator_labels!(prefixed, "i_");
const APPLIED_NAMES: [&str; 12] = with_actuator_labels!(prefixed, "f_act_");
pub const ACTUATOR_COUNT: usize = 12;

const GROUND_NAMES: [&str; 3] = ["a0_x", "a0_y", "a0_z"];
const BASE_NAMES: [&str; 3] = ["a_base_x", "a_base_y", "a_base_z"];
const IUT_NAMES: [&str; 6] = ["f_iut_x", "f_iut_y", "f_iut_z", "m_iut_x", "m_iut_y", "m_iut_z"];
const TOP_PLATE_NAMES: [&str; 6] =
    ["a_top_plate_x", "a_top_plate_y", "a_top_plate_z", "a_top_plate_rx", "a_top_plate_ry", "a_top_plate_rz"];
const VIBISIO_NAMES: [&str; 6] =
    ["a_vibisio_x", "a_vibisio_y", "a_vibisio_z", "a_vibisio_rx", "a_vibisio_ry", "a_vibisio_rz"];
const SEISMOMETER_NAMES: [&str; 12] = super::seismometer_array::channels!("v_");
const INTERFEROMETER_NAMES: [&str; 6] = [
    "d_interferometer1",
    "d_interferometer2",
    "d_interferometer3",
    "d_interferometer4",
    "d_interferometer5",
    "d_interferometer6",
];

/// Port names of the plant in the order the model indexes them: actuators, top plate,
/// VIBISIO, seismometers, interferometers.
fn port_names() -> Vec<&'static str> {
    ACTUATOR_LABELS
        .iter()
        .chain(&TOP_PLATE_PORTS)
        .chain(&VIBISIO_PORTS)
        .chain(&SEISMOMETER_PORTS)
        .chain(&INTERFEROMETER_PORTS)
        .copied()
        .collect()
}
const TOP_PLATE: usize = ACTUATOR_COUNT;
const VIBISIO: usize = TOP_PLATE + 6;
const SEISMOMETERS: usize = VIBISIO + 6;
const INTERFEROMETERS: usize = SEISMOMETERS + 12;

/// The outputs, with `port` indexing [`port_names`].
fn observations() -> Vec<Observation> {
    let mut outputs = Vec::new();
    outputs.extend((0..12).map(|k| Observation::Port(SEISMOMETERS + k, Derivative::Velocity)));
    outputs.extend((0..6).map(|k| Observation::Port(INTERFEROMETERS + k, Derivative::Displacement)));
    outputs.extend((0..6).map(|k| Observation::Port(TOP_PLATE + k, Derivative::Acceleration)));
    outputs.extend((0..6).map(|k| Observation::Port(VIBISIO + k, Derivative::Acceleration)));
    outputs.extend((0..ACTUATOR_COUNT).map(Observation::Current));
    outputs.extend((0..ACTUATOR_COUNT).map(Observation::Force));
    outputs.extend((0..3).map(|g| Observation::Ground(g, Derivative::Acceleration)));
    outputs
}

const NEWTON: Kind = Kind::Real(Unit::NEWTON);
const ACCELERATION: Kind = Kind::Real(Unit::METRE_PER_SECOND2);
const ANGULAR_ACCELERATION: Kind = Kind::Real(Unit::RADIAN_PER_SECOND2);
const ONE: Kind = Kind::Real(Unit::ONE);

/// The inputs whose forces reach an acceleration at once: the Craig-Bampton mass matrix couples
/// every DoF, so every acceleration sees every force: the ground's (through the large masses),
/// the actuators' in force mode, and the IUT's. The coil voltages drive currents, which are
/// states, so they feed no output directly.
fn forces() -> Vec<ValueReference> {
    (vr::GROUND..vr::GROUND + 3)
        .chain(vr::FORCES..vr::FORCES + ACTUATOR_COUNT as u32)
        .chain(vr::IUT..vr::IUT + 6)
        .collect()
}

/// Linear accelerations for the first three of six DoFs, angular ones for the rest.
fn acceleration_of_dof(k: usize) -> Kind {
    if k < 3 {
        ACCELERATION
    } else {
        ANGULAR_ACCELERATION
    }
}

crate::variables! {
    DAMPING = Variable::parameter("damping", Kind::Enumeration(&FULL_DAMPING_TYPE), 3.0, "Damping model: rayleigh (alpha, beta), modal (xi on every mode), fixed_interface (xi on the fixed-interface modal DoFs, [2.2]) or matrix (the plant file's)"),
    RAYLEIGH_ALPHA = Variable::parameter("rayleigh_alpha", Kind::Real(Unit::PER_SECOND), 0.31338, "Rayleigh mass-proportional coefficient alpha [2.26] (model-validation value)").min(0.0),
    RAYLEIGH_BETA = Variable::parameter("rayleigh_beta", Kind::Real(Unit::SECOND), 7.9379e-5, "Rayleigh stiffness-proportional coefficient beta [2.26] (model-validation value)").min(0.0),
    XI = Variable::parameter("xi", ONE, 0.05, "Damping ratio of every mode (modal) or of the fixed-interface modal DoFs (fixed_interface)").min(0.0),
    MASS_RATIO = Variable::parameter("mass_ratio", ONE, 1e6, "Large mass at the feet over the structure's mass, in each direction").min(1.0).max(1e9),
    K0 = Variable::parameter("k0", Kind::Real(Unit::NEWTON_PER_METRE), 1.0, "Soft spring holding the large mass in each direction").min(1e-6),
    ACTUATORS = Variable::parameter("actuators", Kind::Enumeration(&ACTUATORS_TYPE), 2.0, "Actuator inputs: forces (f_c_*) or coil voltages (e_*)"),
    L = Variable::parameter("L", Kind::Real(Unit::HENRY), 6e-4, "Coil inductance of every actuator").min(1e-9),
    R = Variable::parameter("R", Kind::Real(Unit::OHM), 6.0, "Coil resistance of every actuator").min(1e-6),
    MU = Variable::parameter("mu", Kind::Real(Unit::NEWTON_PER_AMPERE), 2.5, "Force constant of every actuator, also the back-EMF constant in V s/m").min(1e-6),
    F_SAT = Variable::parameter("f_sat", NEWTON, 3.0, "Saturation of each actuator force in force mode; 0 disables it").min(0.0).tunable(),
    STEPPING = Variable::parameter("stepping", Kind::Enumeration(&STEPPING_TYPE), 1.0, "Evaluation of the zero-order hold: modal form (fast) or dense (reference)"),
    /// a0_x, a0_y, a0_z.
    GROUND[3] = |k| Variable::input(GROUND_NAMES[k], ACCELERATION, 0.0, "Ground acceleration at the feet along the axis the name ends with (drives the large masses)"),
    /// The 12 coil voltages, then the 12 force demands, in label order.
    VOLTAGES[ACTUATOR_COUNT] = |k| Variable::input(VOLTAGE_NAMES[k], Kind::Real(Unit::VOLT), 0.0, "Coil voltage of the actuator the name carries (voltage mode)"),
    FORCES[ACTUATOR_COUNT] = |k| Variable::input(FORCE_NAMES[k], NEWTON, 0.0, "Force demand of the actuator the name carries (force mode), + pushes the coil along its axis"),
    /// f_iut_x, f_iut_y, f_iut_z, m_iut_x, m_iut_y, m_iut_z.
    IUT[6] = |k| Variable::input(IUT_NAMES[k], if k < 3 { NEWTON } else { Kind::Real(Unit::NEWTON_METRE) }, 0.0, "Force or moment of the item under test at the top-plate centre"),
    /// The first output: the outputs follow in the order of [`observations`].
    SEISMOMETER_VELOCITIES[12] = |k| Variable::output(SEISMOMETER_NAMES[k], Kind::Real(Unit::METRE_PER_SECOND), "Absolute velocity of the seismometer along the axis (seismometers 1-3 hang from the VIBISIO, 4 stands on the base)"),
    INTERFEROMETER_DISPLACEMENTS[6] = |k| Variable::output(INTERFEROMETER_NAMES[k], Kind::Real(Unit::METRE), "Interferometer displacement: MPLAT mirror relative to the VIBISIO head along the beam"),
    TOP_PLATE_ACCELERATIONS[6] = |k| Variable::output(TOP_PLATE_NAMES[k], acceleration_of_dof(k), "Absolute acceleration of the top-plate (MPLAT) centre").depends_on(&forces()),
    VIBISIO_ACCELERATIONS[6] = |k| Variable::output(VIBISIO_NAMES[k], acceleration_of_dof(k), "Absolute acceleration of the VIBISIO top-plate centre").depends_on(&forces()),
    CURRENTS[ACTUATOR_COUNT] = |k| Variable::output(CURRENT_NAMES[k], Kind::Real(Unit::AMPERE), "Coil current of the actuator (voltage mode; 0 in force mode)"),
    // Force mode: the actuator's own saturated demand.
    APPLIED_FORCES[ACTUATOR_COUNT] = |k| Variable::output(APPLIED_NAMES[k], NEWTON, "Force the actuator applies").depends_on(&[FORCES + k as u32]),
    BASE_ACCELERATIONS[3] = |k| Variable::output(BASE_NAMES[k], ACCELERATION, "Acceleration of the feet as the plant sees it (the large mass lags a0 slightly)").depends_on(&forces()),
}

// Every output is one observation of the plant, in order.
#[cfg(test)]
#[test]
fn every_output_is_one_observation() {
    assert_eq!(vr::COUNT - vr::SEISMOMETER_VELOCITIES, observations().len() as u32);
}

fn create(resources: Resources) -> Result<Box<dyn Model>, ModelError> {
    let plant = LoadedPlant::load(resources, RESOURCE, &port_names(), &variables())?;
    let names: Vec<&str> = plant.data.ground.iter().map(|g| g.name.as_str()).collect();
    if names != ["x", "y", "z"] {
        return Err(ModelError::Resource {
            path: RESOURCE.into(),
            reason: format!("the plant's ground groups are {names:?}, MvmsCB needs x, y, z"),
        });
    }
    Ok(FilePlant::boxed(plant, MvmsCB))
}

struct MvmsCB;

/// The most states for which a plant file stores decompositions. Computing one grows as n^4
/// (a refinement of n eigenpairs, each by a complex LU): about 0.5 s at the reference plant's
/// 210 states, some 16 s at 500, so that `mvms export-plant` stays within a couple of minutes
/// for its five settings; a larger plant computes its decomposition when it is instantiated.
const MAX_STORED_STATES: usize = 500;

/// The decompositions `mvms reference-plants` and `mvms export-plant` store in an `MvmsCB` plant
/// file: for each actuator mode and each damping model the plant has, at the FMU's start
/// values and the file's defaults (docs/models.md 2.4). A setting outside these (another `xi`,
/// say) computes its own when the instance is initialised. None for a plant of more than
/// [`MAX_STORED_STATES`] states.
///
/// # Errors
/// A setting the FMU would refuse for this plant, or one with no modal form.
pub fn decompositions(data: &PlantData) -> Result<Vec<crate::lti::ComponentDecomposition>, ModelError> {
    let table = variables();
    // Two states per DoF and a current per coil in voltage mode.
    if 2 * data.dofs() + ACTUATOR_COUNT > MAX_STORED_STATES {
        return Ok(Vec::new());
    }
    let plant = LoadedPlant::from_data(data.clone(), RESOURCE, &port_names(), &table)?;
    let mut dampings = vec![StructureDamping::Rayleigh, StructureDamping::Modal];
    // Fixed-interface modal damping acts on the plant's modal rows: a plant without any (a
    // user's matrices as given, with a damping matrix) cannot take it, and needs no
    // decomposition for it.
    if !data.modal.is_empty() {
        dampings.push(StructureDamping::FixedInterface);
    }
    if data.damping.is_some() {
        dampings.push(StructureDamping::Matrix);
    }
    let mut settings: Vec<[(ValueReference, f64); 2]> = Vec::new();
    for actuators in [ActuatorInput::Force, ActuatorInput::Voltage] {
        for &damping in &dampings {
            settings.push([(vr::ACTUATORS, f64::from(actuators as i32)), (vr::DAMPING, f64::from(damping as i32))]);
        }
    }
    let settings: Vec<&[(ValueReference, f64)]> = settings.iter().map(|s| &s[..]).collect();
    plant_family::decompositions_for(&MvmsCB, &plant, &table, &settings)
}

/// The linear system an `MvmsCB` instance on `data` steps, with the parameters of `setting`
/// by name over the start values and the file's defaults (for benchmarks and analyses that
/// need the plant's matrices as the FMU forms them).
///
/// # Errors
/// A name that is not a parameter, or a setting the FMU would refuse.
pub fn system(data: &PlantData, setting: &[(&str, f64)]) -> Result<crate::lti::StateSpace, ModelError> {
    let table = variables();
    let plant = LoadedPlant::from_data(data.clone(), RESOURCE, &port_names(), &table)?;
    let setting = setting
        .iter()
        .map(|&(name, value)| match table.by_name(name) {
            Some(v) if v.causality == crate::model::Causality::Parameter => Ok((v.vr, value)),
            _ => Err(ModelError::Configuration(format!("\"{name}\" is not a parameter of MvmsCB"))),
        })
        .collect::<Result<Vec<_>, _>>()?;
    plant_family::system_for(&MvmsCB, &plant, &table, &setting)
}

impl FilePlantModel for MvmsCB {
    const STEPPING: ValueReference = vr::STEPPING;
    const FIRST_OUTPUT: ValueReference = vr::SEISMOMETER_VELOCITIES;

    fn options(&self, plant: &LoadedPlant, values: &Values) -> Result<PlantOptions, ModelError> {
        let damping = match values.choice(vr::DAMPING)? {
            StructureDamping::Viscous => return Err(ModelError::Configuration(
                "damping = viscous: the full CB plant has no dashpots; use modal, fixed_interface, rayleigh or matrix"
                    .into(),
            )),
            StructureDamping::Rayleigh => {
                PlantDamping::Rayleigh { alpha: values.get(vr::RAYLEIGH_ALPHA), beta: values.get(vr::RAYLEIGH_BETA) }
            }
            StructureDamping::Modal => PlantDamping::Modal { xi: values.get(vr::XI) },
            StructureDamping::FixedInterface => PlantDamping::FixedInterface { xi: values.get(vr::XI) },
            StructureDamping::Matrix => PlantDamping::Matrix,
        };
        Ok(PlantOptions {
            damping,
            mass_ratio: values.get(vr::MASS_RATIO),
            ground_spring: values.get(vr::K0),
            actuators: plant_family::actuators(values, [vr::ACTUATORS, vr::L, vr::R, vr::MU])?,
            actuator_ports: plant.ports[..ACTUATOR_COUNT].to_vec(),
            load_ports: plant.ports[TOP_PLATE..TOP_PLATE + 6].to_vec(),
            outputs: plant.observations(&observations()),
        })
    }

    /// Inputs of the plant: a0 x, y, z; the 12 actuator commands; the IUT force and moment.
    fn hold_inputs(&self, values: &Values, force_mode: bool, u: &mut [f64]) {
        for (k, slot) in u[..3].iter_mut().enumerate() {
            *slot = values.get(vr::GROUND + k as u32);
        }
        let level = values.get(vr::F_SAT);
        for j in 0..ACTUATOR_COUNT {
            u[3 + j] = if force_mode {
                saturate(values.get(vr::FORCES + j as u32), level)
            } else {
                values.get(vr::VOLTAGES + j as u32)
            };
        }
        for k in 0..6 {
            u[3 + ACTUATOR_COUNT + k] = values.get(vr::IUT + k as u32);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::plant_family::tests::modal_against_dense;

    #[test]
    fn the_labels_are_the_reference_models_actuators_in_order() {
        let reference = crate::structure::reference::ReferenceModel::build(&Default::default()).unwrap();
        let labels: Vec<&str> = reference.actuators.iter().map(|a| a.label).collect();
        assert_eq!(labels, ACTUATOR_LABELS);
    }

    /// Issue 5: modal-form stepping agrees with dense zero-order-hold stepping to 1e-9
    /// relative over 10^5 steps, with voltage and with force actuators.
    #[test]
    fn modal_stepping_agrees_with_dense_stepping_over_1e5_steps() {
        let inputs: Vec<&str> =
            GROUND_NAMES.iter().chain(&VOLTAGE_NAMES).chain(&FORCE_NAMES).chain(&IUT_NAMES).copied().collect();
        for actuators in [1.0, 2.0] {
            let error = modal_against_dense("MvmsCB", &[("actuators", actuators), ("f_sat", 0.0)], &inputs, 100_000);
            assert!(error < 1e-9, "actuators = {actuators}: {error:e}");
        }
    }

    /// The outputs of `instance` under random inputs on every input for `steps` steps.
    fn outputs_under_random_inputs(folder: &std::path::Path, overrides: &[(&str, f64)], steps: usize) -> Vec<f64> {
        let (mut model, mut values, table) = crate::models::plant_family::tests::instance_in(folder, "MvmsCB", overrides);
        let inputs: Vec<u32> =
            table.variables().iter().filter(|v| v.causality == crate::model::Causality::Input).map(|v| v.vr).collect();
        let stream = mvms_signal::noise::SampleStream::new(5);
        let mut out = Vec::new();
        for k in 0..steps {
            for (j, &input) in inputs.iter().enumerate() {
                values.set(input, stream.gaussian((k * inputs.len() + j) as i64));
            }
            model.do_step(&mut values, k as f64 * 1e-4, 1e-4).unwrap();
            out.extend((vr::SEISMOMETER_VELOCITIES..vr::COUNT).map(|o| values.get(o)));
        }
        out
    }

    /// Issue 29: the shipped plant file stores the decompositions this build computes for every
    /// actuator mode and damping model at the FMU's defaults (so data/ is current), and an
    /// instance that takes them steps the same bits as one that computes them.
    #[test]
    fn stored_decompositions_are_current_and_step_the_bits_of_computed_ones() {
        let shipped = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data");
        let mut data = PlantData::read(&shipped.join(RESOURCE)).unwrap();
        let stored = std::mem::take(&mut data.decompositions);
        assert!(!stored.is_empty());
        assert!(decompositions(&data).unwrap() == stored, "data/{RESOURCE} is stale: run `mvms reference-plants`");
        let bare = tempfile::tempdir().unwrap();
        data.write(&bare.path().join(RESOURCE)).unwrap();
        for actuators in [1.0, 2.0] {
            for damping in [2.0, 3.0, 4.0] {
                let setting = [("actuators", actuators), ("damping", damping), ("f_sat", 0.0)];
                let from_file = outputs_under_random_inputs(&shipped, &setting, 300);
                let computed = outputs_under_random_inputs(bare.path(), &setting, 300);
                assert!(
                    from_file.iter().zip(&computed).all(|(a, b)| a.to_bits() == b.to_bits()),
                    "actuators {actuators}, damping {damping}"
                );
            }
        }
    }

    /// Issue 29: a setting the file does not cover (another damping ratio) computes its own
    /// decomposition, which steps as the dense form does.
    #[test]
    fn a_setting_the_file_does_not_cover_is_computed_and_agrees_with_dense_stepping() {
        let inputs: Vec<&str> =
            GROUND_NAMES.iter().chain(&VOLTAGE_NAMES).chain(&FORCE_NAMES).chain(&IUT_NAMES).copied().collect();
        let error =
            modal_against_dense("MvmsCB", &[("actuators", 2.0), ("xi", 0.02), ("f_sat", 0.0)], &inputs, 20_000);
        assert!(error < 1e-9, "{error:e}");
    }

    /// Issue 29: a plant file whose stored decomposition does not reproduce the plant's matrix
    /// is refused when the instance is initialised, and the refusal names the file.
    #[test]
    fn an_altered_stored_decomposition_is_refused() {
        let shipped = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data");
        let mut data = PlantData::read(&shipped.join(RESOURCE)).unwrap();
        for d in &mut data.decompositions {
            d.vectors[(3, 5)] += 1e-7;
        }
        let folder = tempfile::tempdir().unwrap();
        data.write(&folder.path().join(RESOURCE)).unwrap();
        let spec = crate::models::find_by_identifier("MvmsCB").unwrap();
        let table = (spec.variables)();
        let mut model = (spec.create)(Resources(Some(folder.path()))).unwrap();
        let mut values = Values::from_start(&table);
        model.start_values(&mut values);
        values.set(vr::ACTUATORS, 2.0);
        match model.initialize(&mut values, 0.0) {
            Err(ModelError::Resource { path, reason }) => {
                assert!(path.ends_with(RESOURCE), "{path}");
                assert!(reason.contains("does not reproduce its matrix"), "{reason}");
            }
            Err(other) => panic!("refused for another reason: {other}"),
            Ok(()) => panic!("an altered decomposition was accepted"),
        }
    }
}
