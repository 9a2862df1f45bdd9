//! `MvmsCondensedCB`: the condensed Craig-Bampton plant of mvms.md 2.8 (MPLAT, VIBISIO and base
//! vertical plus 11 modal DoFs of the reference model), read from resources/, with the large
//! mass on the base, and the input and output names of `Mvms2Dof`.

use super::linear::{Linear, LinearModel};
use super::mvms_2dof::{vertical_plant_io, ACTUATORS_TYPE, EXCITATION_TYPE};
use super::structural::{self, LoadedPlant, DAMPING_TYPE, STEPPING_TYPE};
use crate::control::saturate;
use crate::lti::{StateSpace, Stepping};
use crate::model::{Kind, Model, ModelError, ModelSpec, Resources, Unit, Values, Variable, VariableTable};
use crate::structure::equivalent::Damping;
use crate::structure::plant::{Derivative, Observation, PlantDamping, PlantOptions};

pub const RESOURCE: &str = "mvms_condensed_cb.plant";

pub const SPEC: ModelSpec = ModelSpec {
    identifier: "MvmsCondensedCB",
    description: "MVMS condensed Craig-Bampton plant of the vertical axis (mvms.md 2.8: MPLAT, VIBISIO and base plus 11 modal DoFs of the reference model, read from resources/mvms_condensed_cb.plant), large mass on the base, modal, Rayleigh or viscous damping, force or voltage-driven actuators; exact zero-order-hold stepping in modal form",
    variables,
    create,
    default_stop_time: 10.0,
    resource_files: &[RESOURCE],
};

pub mod vr {
    use crate::model::ValueReference;
    pub const DAMPING: ValueReference = 0;
    pub const C1: ValueReference = 1;
    pub const C2: ValueReference = 2;
    pub const RAYLEIGH_ALPHA: ValueReference = 3;
    pub const RAYLEIGH_BETA: ValueReference = 4;
    pub const XI: ValueReference = 5;
    pub const RAYLEIGH_FROM_XI: ValueReference = 6;
    pub const F_M: ValueReference = 7;
    pub const F_N: ValueReference = 8;
    pub const EXCITATION: ValueReference = 9;
    pub const MASS_RATIO: ValueReference = 10;
    pub const K0: ValueReference = 11;
    pub const ACTUATORS: ValueReference = 12;
    pub const L: ValueReference = 13;
    pub const R: ValueReference = 14;
    pub const MU: ValueReference = 15;
    pub const F_SAT: ValueReference = 16;
    pub const STEPPING: ValueReference = 17;
    pub const A0: ValueReference = 18;
    pub const F_C1: ValueReference = 19;
    pub const F_C2: ValueReference = 20;
    pub const F_IUT: ValueReference = 21;
    pub const E1: ValueReference = 22;
    pub const E2: ValueReference = 23;
    /// The first output; the outputs follow the order of [`super::OUTPUTS`].
    pub const FIRST_OUTPUT: ValueReference = 24;
}

/// Ports of the plant data, in the order the model uses them.
const PORTS: [&str; 4] = ["vibisio", "mplat", "actuator1", "actuator2"];
const VIBISIO: usize = 0;
const MPLAT: usize = 1;
const ACTUATOR1: usize = 2;
const ACTUATOR2: usize = 3;

/// The outputs of `Mvms2Dof` (structure::equivalent::output), as observations of the plant.
const OUTPUTS: [Observation; 14] = [
    Observation::Port(VIBISIO, Derivative::Acceleration),
    Observation::Port(MPLAT, Derivative::Acceleration),
    Observation::Port(VIBISIO, Derivative::Velocity),
    Observation::Port(MPLAT, Derivative::Velocity),
    Observation::Port(VIBISIO, Derivative::Displacement),
    Observation::Port(MPLAT, Derivative::Displacement),
    // u2 - u1: the MPLAT actuator's coil-to-body displacement.
    Observation::Port(ACTUATOR2, Derivative::Displacement),
    Observation::Force(0),
    Observation::Force(1),
    Observation::Current(0),
    Observation::Current(1),
    Observation::Ground(0, Derivative::Displacement),
    Observation::Ground(0, Derivative::Velocity),
    Observation::Ground(0, Derivative::Acceleration),
];

fn variables() -> VariableTable {
    use Variable as V;
    let ns_per_m = Kind::Real(Unit::NEWTON_SECOND_PER_METRE);
    let newton = Kind::Real(Unit::NEWTON);
    let hz = Kind::Real(Unit::HERTZ);
    let one = Kind::Real(Unit::ONE);
    let mut table = vec![
        V::parameter(vr::DAMPING, "damping", Kind::Enumeration(&DAMPING_TYPE), 3.0, "Damping model: viscous (c1, c2 along the actuators), rayleigh (alpha, beta or from xi, f_m, f_n), modal (xi on every mode) or fixed_interface (xi on the 11 modal DoFs, [2.2])"),
        V::parameter(vr::C1, "c1", ns_per_m, 92.3824, "Viscous damping ground-VIBISIO (along the VIBISIO actuator)").min(0.0),
        V::parameter(vr::C2, "c2", ns_per_m, 41.2, "Viscous damping VIBISIO-MPLAT (along the MPLAT actuator)").min(0.0),
        V::parameter(vr::RAYLEIGH_ALPHA, "rayleigh_alpha", Kind::Real(Unit::PER_SECOND), 0.17400, "Rayleigh mass-proportional coefficient alpha [2.26]").min(0.0),
        V::parameter(vr::RAYLEIGH_BETA, "rayleigh_beta", Kind::Real(Unit::SECOND), 0.012243, "Rayleigh stiffness-proportional coefficient beta [2.26]").min(0.0),
        V::parameter(vr::XI, "xi", one, 0.05, "Damping ratio: of every mode (modal), of the modal DoFs (fixed_interface), or at f_m and f_n (rayleigh with rayleigh_from_xi)").min(0.0),
        V::parameter(vr::RAYLEIGH_FROM_XI, "rayleigh_from_xi", Kind::Boolean, 0.0, "Rayleigh: compute alpha and beta from xi, f_m, f_n instead of taking them as given"),
        V::parameter(vr::F_M, "f_m", hz, 0.4, "First frequency of constant damping ratio for Rayleigh damping").min(0.0),
        V::parameter(vr::F_N, "f_n", hz, 0.9, "Second frequency of constant damping ratio for Rayleigh damping").min(0.0),
        V::parameter(vr::EXCITATION, "excitation", Kind::Enumeration(&EXCITATION_TYPE), 2.0, "Ground excitation: the condensed model is driven through the large mass on its base (large_mass)"),
        V::parameter(vr::MASS_RATIO, "mass_ratio", one, 1e6, "Large mass over the structure's mass").min(0.0),
        V::parameter(vr::K0, "k0", Kind::Real(Unit::NEWTON_PER_METRE), 1.0, "Soft spring holding the large mass").min(0.0),
        V::parameter(vr::ACTUATORS, "actuators", Kind::Enumeration(&ACTUATORS_TYPE), 1.0, "Actuator inputs: forces or coil voltages"),
        V::parameter(vr::L, "L", Kind::Real(Unit::HENRY), 6e-4, "Coil inductance").min(0.0),
        V::parameter(vr::R, "R", Kind::Real(Unit::OHM), 6.0, "Coil resistance").min(0.0),
        V::parameter(vr::MU, "mu", Kind::Real(Unit::NEWTON_PER_AMPERE), 2.5, "Force constant, also the back-EMF constant in V s/m").min(0.0),
        V::parameter(vr::F_SAT, "f_sat", newton, 3.0, "Saturation of each actuator force in force mode; 0 disables it").min(0.0).tunable(),
        V::parameter(vr::STEPPING, "stepping", Kind::Enumeration(&STEPPING_TYPE), 1.0, "Evaluation of the zero-order hold: modal form (fast) or dense (reference)"),
    ];
    table.extend(vertical_plant_io(vr::A0, vr::FIRST_OUTPUT));
    debug_assert_eq!(table.len(), vr::FIRST_OUTPUT as usize + OUTPUTS.len());
    VariableTable::new(table).expect("MvmsCondensedCB variable table")
}

fn create(resources: Resources) -> Result<Box<dyn Model>, ModelError> {
    let plant = LoadedPlant::load(resources, RESOURCE, &PORTS, &variables())?;
    if plant.data.ground.len() != 1 {
        return Err(ModelError::Resource { path: RESOURCE.into(), reason: format!("the condensed plant has one ground DoF (vertical), this file has {} ground groups", plant.data.ground.len()) });
    }
    Ok(Linear::boxed(MvmsCondensedCB { plant, force_mode: true }))
}

struct MvmsCondensedCB {
    /// The plant file, with [`PORTS`] found in it.
    plant: LoadedPlant,
    force_mode: bool,
}

impl MvmsCondensedCB {
    fn damping(&self, values: &Values) -> Result<PlantDamping, ModelError> {
        Ok(match values.get_int(vr::DAMPING) {
            1 => PlantDamping::Viscous(vec![(self.plant.ports[ACTUATOR1], values.get(vr::C1)), (self.plant.ports[ACTUATOR2], values.get(vr::C2))]),
            2 if values.get(vr::RAYLEIGH_FROM_XI) != 0.0 => {
                let (f_m, f_n) = (crate::model::require_positive("f_m", values.get(vr::F_M))?, crate::model::require_positive("f_n", values.get(vr::F_N))?);
                match Damping::rayleigh_from_ratio(values.get(vr::XI), f_m, f_n) {
                    Damping::Rayleigh { alpha, beta } => PlantDamping::Rayleigh { alpha, beta },
                    _ => return Err(ModelError::Configuration("Rayleigh coefficients from xi, f_m, f_n".into())),
                }
            }
            2 => PlantDamping::Rayleigh { alpha: values.get(vr::RAYLEIGH_ALPHA), beta: values.get(vr::RAYLEIGH_BETA) },
            3 => PlantDamping::Modal { xi: values.get(vr::XI) },
            4 => PlantDamping::FixedInterface { xi: values.get(vr::XI) },
            _ if self.plant.data.damping.is_some() => PlantDamping::Matrix,
            other => return Err(ModelError::Configuration(format!("damping = {other} (matrix) needs a damping matrix in the plant file, and {RESOURCE} has none"))),
        })
    }
}

impl LinearModel for MvmsCondensedCB {
    fn build(&mut self, values: &Values) -> Result<StateSpace, ModelError> {
        if values.get_int(vr::EXCITATION) != 2 {
            return Err(ModelError::Configuration("excitation = relative: the condensed CB plant is driven through the large mass on its base only; set excitation = large_mass".into()));
        }
        self.force_mode = values.get_int(vr::ACTUATORS) == 1;
        let options = PlantOptions {
            damping: self.damping(values)?,
            mass_ratio: values.get(vr::MASS_RATIO),
            ground_spring: values.get(vr::K0),
            actuators: structural::actuators(values, [vr::ACTUATORS, vr::L, vr::R, vr::MU]),
            actuator_ports: vec![self.plant.ports[ACTUATOR1], self.plant.ports[ACTUATOR2]],
            load_ports: vec![self.plant.ports[MPLAT]],
            outputs: self.plant.observations(&OUTPUTS),
        };
        structural::build(&self.plant.data, &options)
    }

    fn stepping(&self, values: &Values) -> Stepping {
        structural::stepping(values, vr::STEPPING)
    }

    fn start_values(&self, values: &mut Values) {
        self.plant.apply_defaults(values);
    }

    fn hold_inputs(&self, values: &Values, u: &mut [f64]) {
        u[0] = values.get(vr::A0);
        if self.force_mode {
            let level = values.get(vr::F_SAT);
            u[1] = saturate(values.get(vr::F_C1), level);
            u[2] = saturate(values.get(vr::F_C2), level);
        } else {
            u[1] = values.get(vr::E1);
            u[2] = values.get(vr::E2);
        }
        u[3] = values.get(vr::F_IUT);
    }

    fn publish(&self, y: &[f64], _time: f64, values: &mut Values) {
        structural::publish(y, vr::FIRST_OUTPUT, values);
    }
}

#[cfg(test)]
mod tests {
    use crate::models::structural::tests::modal_against_dense;

    #[test]
    fn modal_stepping_agrees_with_dense_stepping_over_1e5_steps() {
        let inputs = ["a0", "f_c1", "f_c2", "f_iut", "e1", "e2"];
        for (actuators, damping) in [(1.0, 3.0), (2.0, 3.0), (1.0, 1.0), (2.0, 1.0), (1.0, 4.0), (2.0, 4.0)] {
            let error = modal_against_dense("MvmsCondensedCB", &[("actuators", actuators), ("damping", damping), ("f_sat", 0.0)], &inputs, 100_000);
            assert!(error < 1e-9, "actuators = {actuators}, damping = {damping}: {error:e}");
        }
        // Rayleigh with the control-design beta overdamps every stiff mode, and their slow
        // poles crowd at -1/beta = -81.7 rad/s: a cluster of nearly equal eigenvalues whose
        // individual eigenvectors are ill-determined. The modal form is then good to about
        // 2e-7 over 10^5 steps, not 1e-9; stepping = dense is the choice for that case.
        let error = modal_against_dense("MvmsCondensedCB", &[("actuators", 1.0), ("damping", 2.0), ("f_sat", 0.0)], &inputs, 100_000);
        assert!(error < 1e-6, "rayleigh: {error:e}");
    }
}
