//! `MvmsCB`: the full Craig-Bampton plant of the reference model (6 DoF) with its 12 voice-coil
//! actuators and their electrical dynamics, ground acceleration at the feet through the
//! large-mass method, and the IUT force and moment at the top-plate centre; read from
//! resources/mvms_cb.plant (or a user's plant written by `mvms export-plant`).

use super::linear::{Linear, LinearModel};
use super::mvms_2dof::ACTUATORS_TYPE;
use super::structural::{self, LoadedPlant, DAMPING_TYPE, STEPPING_TYPE};
use crate::control::saturate;
use crate::lti::{StateSpace, Stepping};
use crate::model::{Kind, Model, ModelError, ModelSpec, Resources, Unit, Values, Variable, VariableTable};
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

/// Applies `$m!` to the actuator labels of mvms.md 1, in the study's order (the order of the
/// plant file's actuator ports).
macro_rules! with_actuator_labels {
    ($m:ident, $prefix:literal) => {
        $m!($prefix, "ACT_VB_L_-X-Y", "ACT_VB_H_-X-Y", "ACT_VB_L_-X+Y", "ACT_VB_H_-X+Y", "ACT_VB_L_+X", "ACT_VB_H_+X", "ACT_MP_L_+X", "ACT_MP_L_-X-Y", "ACT_MP_L_-X+Y", "ACT_MP_H_-X", "ACT_MP_H_+X-Y", "ACT_MP_H_+X+Y")
    };
}
macro_rules! prefixed {
    ($prefix:literal, $($label:literal),*) => {
        [$(concat!($prefix, $label)),*]
    };
}

/// The actuators' labels: the plant's actuator ports.
pub const ACTUATOR_LABELS: [&str; 12] = with_actuator_labels!(prefixed, "");
const VOLTAGE_NAMES: [&str; 12] = with_actuator_labels!(prefixed, "e_");
const FORCE_NAMES: [&str; 12] = with_actuator_labels!(prefixed, "f_c_");
const CURRENT_NAMES: [&str; 12] = with_actuator_labels!(prefixed, "i_");
const APPLIED_NAMES: [&str; 12] = with_actuator_labels!(prefixed, "f_act_");
pub const ACTUATORS: usize = 12;

const GROUND_NAMES: [&str; 3] = ["a0_x", "a0_y", "a0_z"];
const BASE_NAMES: [&str; 3] = ["a_base_x", "a_base_y", "a_base_z"];
const IUT_NAMES: [&str; 6] = ["f_iut_x", "f_iut_y", "f_iut_z", "m_iut_x", "m_iut_y", "m_iut_z"];
pub const TOP_PLATE_PORTS: [&str; 6] = ["top_plate.x", "top_plate.y", "top_plate.z", "top_plate.rx", "top_plate.ry", "top_plate.rz"];
pub const VIBISIO_PORTS: [&str; 6] = ["vibisio.x", "vibisio.y", "vibisio.z", "vibisio.rx", "vibisio.ry", "vibisio.rz"];
const TOP_PLATE_NAMES: [&str; 6] = ["a_top_plate_x", "a_top_plate_y", "a_top_plate_z", "a_top_plate_rx", "a_top_plate_ry", "a_top_plate_rz"];
const VIBISIO_NAMES: [&str; 6] = ["a_vibisio_x", "a_vibisio_y", "a_vibisio_z", "a_vibisio_rx", "a_vibisio_ry", "a_vibisio_rz"];
pub const SEISMOMETER_PORTS: [&str; 12] = [
    "seismometer1.x", "seismometer1.y", "seismometer1.z", "seismometer2.x", "seismometer2.y", "seismometer2.z",
    "seismometer3.x", "seismometer3.y", "seismometer3.z", "seismometer4.x", "seismometer4.y", "seismometer4.z",
];
const SEISMOMETER_NAMES: [&str; 12] = [
    "v_seismometer1_x", "v_seismometer1_y", "v_seismometer1_z", "v_seismometer2_x", "v_seismometer2_y", "v_seismometer2_z",
    "v_seismometer3_x", "v_seismometer3_y", "v_seismometer3_z", "v_seismometer4_x", "v_seismometer4_y", "v_seismometer4_z",
];
pub const INTERFEROMETER_PORTS: [&str; 6] = ["interferometer1", "interferometer2", "interferometer3", "interferometer4", "interferometer5", "interferometer6"];
const INTERFEROMETER_NAMES: [&str; 6] = ["d_interferometer1", "d_interferometer2", "d_interferometer3", "d_interferometer4", "d_interferometer5", "d_interferometer6"];

pub mod vr {
    use crate::model::ValueReference;
    pub const DAMPING: ValueReference = 0;
    pub const RAYLEIGH_ALPHA: ValueReference = 1;
    pub const RAYLEIGH_BETA: ValueReference = 2;
    pub const XI: ValueReference = 3;
    pub const MASS_RATIO: ValueReference = 4;
    pub const K0: ValueReference = 5;
    pub const ACTUATORS: ValueReference = 6;
    pub const L: ValueReference = 7;
    pub const R: ValueReference = 8;
    pub const MU: ValueReference = 9;
    pub const F_SAT: ValueReference = 10;
    pub const STEPPING: ValueReference = 11;
    /// a0_x, a0_y, a0_z.
    pub const GROUND: ValueReference = 12;
    /// The 12 coil voltages, then the 12 force demands, in label order.
    pub const VOLTAGES: ValueReference = 15;
    pub const FORCES: ValueReference = 27;
    /// f_iut_x, f_iut_y, f_iut_z, m_iut_x, m_iut_y, m_iut_z.
    pub const IUT: ValueReference = 39;
    /// The first output, in the order of the output list in `variables`.
    pub const FIRST_OUTPUT: ValueReference = 45;
}

/// Port names of the plant in the order the model indexes them: actuators, top plate,
/// VIBISIO, seismometers, interferometers.
fn port_names() -> Vec<&'static str> {
    ACTUATOR_LABELS.iter().chain(&TOP_PLATE_PORTS).chain(&VIBISIO_PORTS).chain(&SEISMOMETER_PORTS).chain(&INTERFEROMETER_PORTS).copied().collect()
}
const TOP_PLATE: usize = ACTUATORS;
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
    outputs.extend((0..ACTUATORS).map(Observation::Current));
    outputs.extend((0..ACTUATORS).map(Observation::Force));
    outputs.extend((0..3).map(|g| Observation::Ground(g, Derivative::Acceleration)));
    outputs
}

fn variables() -> VariableTable {
    use Variable as V;
    let newton = Kind::Real(Unit::NEWTON);
    let acceleration = Kind::Real(Unit::METRE_PER_SECOND2);
    let angular = Kind::Real(Unit::RADIAN_PER_SECOND2);
    let one = Kind::Real(Unit::ONE);
    let mut table = vec![
        V::parameter(vr::DAMPING, "damping", Kind::Enumeration(&DAMPING_TYPE), 3.0, "Damping model: rayleigh (alpha, beta), modal (xi on every mode), fixed_interface (xi on the fixed-interface modal DoFs, [2.2]) or matrix (the plant file's)"),
        V::parameter(vr::RAYLEIGH_ALPHA, "rayleigh_alpha", Kind::Real(Unit::PER_SECOND), 0.31338, "Rayleigh mass-proportional coefficient alpha [2.26] (model-validation value)").min(0.0),
        V::parameter(vr::RAYLEIGH_BETA, "rayleigh_beta", Kind::Real(Unit::SECOND), 7.9379e-5, "Rayleigh stiffness-proportional coefficient beta [2.26] (model-validation value)").min(0.0),
        V::parameter(vr::XI, "xi", one, 0.05, "Damping ratio of every mode (modal) or of the fixed-interface modal DoFs (fixed_interface)").min(0.0),
        V::parameter(vr::MASS_RATIO, "mass_ratio", one, 1e6, "Large mass at the feet over the structure's mass, in each direction").min(0.0),
        V::parameter(vr::K0, "k0", Kind::Real(Unit::NEWTON_PER_METRE), 1.0, "Soft spring holding the large mass in each direction").min(0.0),
        V::parameter(vr::ACTUATORS, "actuators", Kind::Enumeration(&ACTUATORS_TYPE), 2.0, "Actuator inputs: forces (f_c_*) or coil voltages (e_*)"),
        V::parameter(vr::L, "L", Kind::Real(Unit::HENRY), 6e-4, "Coil inductance of every actuator").min(0.0),
        V::parameter(vr::R, "R", Kind::Real(Unit::OHM), 6.0, "Coil resistance of every actuator").min(0.0),
        V::parameter(vr::MU, "mu", Kind::Real(Unit::NEWTON_PER_AMPERE), 2.5, "Force constant of every actuator, also the back-EMF constant in V s/m").min(0.0),
        V::parameter(vr::F_SAT, "f_sat", newton, 3.0, "Saturation of each actuator force in force mode; 0 disables it").min(0.0).tunable(),
        V::parameter(vr::STEPPING, "stepping", Kind::Enumeration(&STEPPING_TYPE), 1.0, "Evaluation of the zero-order hold: modal form (fast) or dense (reference)"),
    ];
    for (k, name) in GROUND_NAMES.iter().enumerate() {
        table.push(V::input(vr::GROUND + k as u32, name, acceleration, 0.0, "Ground acceleration at the feet along the axis the name ends with (drives the large masses)"));
    }
    for (k, name) in VOLTAGE_NAMES.iter().enumerate() {
        table.push(V::input(vr::VOLTAGES + k as u32, name, Kind::Real(Unit::VOLT), 0.0, "Coil voltage of the actuator the name carries (voltage mode)"));
    }
    for (k, name) in FORCE_NAMES.iter().enumerate() {
        table.push(V::input(vr::FORCES + k as u32, name, newton, 0.0, "Force demand of the actuator the name carries (force mode), + pushes the coil along its axis"));
    }
    for (k, name) in IUT_NAMES.iter().enumerate() {
        let kind = if k < 3 { newton } else { Kind::Real(Unit::NEWTON_METRE) };
        table.push(V::input(vr::IUT + k as u32, name, kind, 0.0, "Force or moment of the item under test at the top-plate centre"));
    }
    let mut next = vr::FIRST_OUTPUT;
    let mut output = |name: &'static str, kind: Kind, description: &'static str, feedthrough: bool| {
        let v = V::output(next, name, kind, description);
        next += 1;
        if feedthrough { v.feedthrough() } else { v }
    };
    let mut outputs = Vec::new();
    for name in SEISMOMETER_NAMES {
        outputs.push(output(name, Kind::Real(Unit::METRE_PER_SECOND), "Absolute velocity of the seismometer along the axis (seismometers 1-3 hang from the VIBISIO, 4 stands on the base)", false));
    }
    for name in INTERFEROMETER_NAMES {
        outputs.push(output(name, Kind::Real(Unit::METRE), "Interferometer displacement: MPLAT mirror relative to the VIBISIO head along the beam", false));
    }
    for (k, name) in TOP_PLATE_NAMES.into_iter().enumerate() {
        outputs.push(output(name, if k < 3 { acceleration } else { angular }, "Absolute acceleration of the top-plate (MPLAT) centre", true));
    }
    for (k, name) in VIBISIO_NAMES.into_iter().enumerate() {
        outputs.push(output(name, if k < 3 { acceleration } else { angular }, "Absolute acceleration of the VIBISIO top-plate centre", true));
    }
    for name in CURRENT_NAMES {
        outputs.push(output(name, Kind::Real(Unit::AMPERE), "Coil current of the actuator (voltage mode; 0 in force mode)", false));
    }
    for name in APPLIED_NAMES {
        outputs.push(output(name, newton, "Force the actuator applies", true));
    }
    for name in BASE_NAMES {
        outputs.push(output(name, acceleration, "Acceleration of the feet as the plant sees it (the large mass lags a0 slightly)", true));
    }
    debug_assert_eq!(outputs.len(), observations().len());
    table.extend(outputs);
    VariableTable::new(table).expect("MvmsCB variable table")
}

fn create(resources: Resources) -> Result<Box<dyn Model>, ModelError> {
    let plant = LoadedPlant::load(resources, RESOURCE, &port_names(), &variables())?;
    let names: Vec<&str> = plant.data.ground.iter().map(|g| g.name.as_str()).collect();
    if names != ["x", "y", "z"] {
        return Err(ModelError::Resource { path: RESOURCE.into(), reason: format!("the plant's ground groups are {names:?}, MvmsCB needs x, y, z") });
    }
    Ok(Linear::boxed(MvmsCB { plant, force_mode: false }))
}

struct MvmsCB {
    plant: LoadedPlant,
    force_mode: bool,
}

impl LinearModel for MvmsCB {
    fn build(&mut self, values: &Values) -> Result<StateSpace, ModelError> {
        self.force_mode = values.get_int(vr::ACTUATORS) == 1;
        let damping = match values.get_int(vr::DAMPING) {
            1 => return Err(ModelError::Configuration("damping = viscous: the full CB plant has no dashpots; use modal, fixed_interface, rayleigh or matrix".into())),
            2 => PlantDamping::Rayleigh { alpha: values.get(vr::RAYLEIGH_ALPHA), beta: values.get(vr::RAYLEIGH_BETA) },
            3 => PlantDamping::Modal { xi: values.get(vr::XI) },
            4 => PlantDamping::FixedInterface { xi: values.get(vr::XI) },
            _ => PlantDamping::Matrix,
        };
        let options = PlantOptions {
            damping,
            mass_ratio: values.get(vr::MASS_RATIO),
            ground_spring: values.get(vr::K0),
            actuators: structural::actuators(values, [vr::ACTUATORS, vr::L, vr::R, vr::MU]),
            actuator_ports: self.plant.ports[..ACTUATORS].to_vec(),
            load_ports: self.plant.ports[TOP_PLATE..TOP_PLATE + 6].to_vec(),
            outputs: self.plant.observations(&observations()),
        };
        structural::build(&self.plant.data, &options)
    }

    fn stepping(&self, values: &Values) -> Stepping {
        structural::stepping(values, vr::STEPPING)
    }

    fn start_values(&self, values: &mut Values) {
        self.plant.apply_defaults(values);
    }

    /// Inputs of the plant: a0 x, y, z; the 12 actuator commands; the IUT force and moment.
    fn hold_inputs(&self, values: &Values, u: &mut [f64]) {
        for (k, slot) in u[..3].iter_mut().enumerate() {
            *slot = values.get(vr::GROUND + k as u32);
        }
        let level = values.get(vr::F_SAT);
        for j in 0..ACTUATORS {
            u[3 + j] = if self.force_mode { saturate(values.get(vr::FORCES + j as u32), level) } else { values.get(vr::VOLTAGES + j as u32) };
        }
        for k in 0..6 {
            u[3 + ACTUATORS + k] = values.get(vr::IUT + k as u32);
        }
    }

    fn publish(&self, y: &[f64], _time: f64, values: &mut Values) {
        structural::publish(y, vr::FIRST_OUTPUT, values);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::structural::tests::modal_against_dense;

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
        let inputs: Vec<&str> = GROUND_NAMES.iter().chain(&VOLTAGE_NAMES).chain(&FORCE_NAMES).chain(&IUT_NAMES).copied().collect();
        for actuators in [1.0, 2.0] {
            let error = modal_against_dense("MvmsCB", &[("actuators", actuators), ("f_sat", 0.0)], &inputs, 100_000);
            assert!(error < 1e-9, "actuators = {actuators}: {error:e}");
        }
    }
}
