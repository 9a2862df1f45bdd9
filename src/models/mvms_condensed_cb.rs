//! `MvmsCondensedCB`: the condensed Craig-Bampton plant of docs/models.md 2.8 (MPLAT, VIBISIO and base
//! vertical plus 11 modal DoFs of the reference model), read from resources/, with the large
//! mass on the base, and the input and output names of `Mvms2Dof`.

use super::plant_family::{
    self, vertical_io, FilePlant, FilePlantModel, GroundExcitation, LoadedPlant, MassCoupling, StructureDamping,
    ACTUATORS_TYPE, DAMPING_TYPE, EXCITATION_TYPE, STEPPING_TYPE,
};
use crate::model::{Kind, Model, ModelError, ModelSpec, Resources, Unit, ValueReference, Values, Variable};
use crate::structure::equivalent::rayleigh_coefficients;
use crate::structure::ports::condensed as ports;
use crate::structure::plant::{Derivative, Observation, PlantDamping, PlantOptions};

pub const RESOURCE: &str = "mvms_condensed_cb.plant";

pub const SPEC: ModelSpec = ModelSpec {
    identifier: "MvmsCondensedCB",
    description: "MVMS condensed Craig-Bampton plant of the vertical axis (MPLAT, VIBISIO and base plus 11 modal DoFs of the reference model, read from resources/mvms_condensed_cb.plant), large mass on the base, modal, Rayleigh or viscous damping, force or voltage-driven actuators; exact zero-order-hold stepping in modal form",
    variables,
    create,
    default_stop_time: 10.0,
    resource_files: &[RESOURCE],
};

/// Ports of the plant data, in the order the model uses them.
const PORTS: [&str; 4] = [ports::VIBISIO, ports::MPLAT, ports::ACTUATOR1, ports::ACTUATOR2];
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

const NEWTON_SECOND_PER_METRE: Kind = Kind::Real(Unit::NEWTON_SECOND_PER_METRE);
const HERTZ: Kind = Kind::Real(Unit::HERTZ);
const ONE: Kind = Kind::Real(Unit::ONE);

crate::variables! {
    DAMPING = Variable::parameter("damping", Kind::Enumeration(&DAMPING_TYPE), 3.0, "Damping model: viscous (c1, c2 along the actuators), rayleigh (alpha, beta or from xi, f_m, f_n), modal (xi on every mode) or fixed_interface (xi on the 11 modal DoFs, [2.2])"),
    C1 = Variable::parameter("c1", NEWTON_SECOND_PER_METRE, 92.3824, "Viscous damping ground-VIBISIO (along the VIBISIO actuator)").min(0.0),
    C2 = Variable::parameter("c2", NEWTON_SECOND_PER_METRE, 41.2, "Viscous damping VIBISIO-MPLAT (along the MPLAT actuator)").min(0.0),
    RAYLEIGH_ALPHA = Variable::parameter("rayleigh_alpha", Kind::Real(Unit::PER_SECOND), 0.17400, "Rayleigh mass-proportional coefficient alpha [2.26]").min(0.0),
    RAYLEIGH_BETA = Variable::parameter("rayleigh_beta", Kind::Real(Unit::SECOND), 0.012243, "Rayleigh stiffness-proportional coefficient beta [2.26]").min(0.0),
    XI = Variable::parameter("xi", ONE, 0.05, "Damping ratio: of every mode (modal), of the modal DoFs (fixed_interface), or at f_m and f_n (rayleigh with rayleigh_from_xi)").min(0.0),
    RAYLEIGH_FROM_XI = Variable::parameter("rayleigh_from_xi", Kind::Boolean, 0.0, "Rayleigh: compute alpha and beta from xi, f_m, f_n instead of taking them as given"),
    F_M = Variable::parameter("f_m", HERTZ, 0.4, "First frequency of constant damping ratio for Rayleigh damping").min(1e-6),
    F_N = Variable::parameter("f_n", HERTZ, 0.9, "Second frequency of constant damping ratio for Rayleigh damping").min(1e-6),
    EXCITATION = Variable::parameter("excitation", Kind::Enumeration(&EXCITATION_TYPE), 2.0, "Ground excitation: the condensed model is driven through the large mass on its base (large_mass)"),
    MASS_RATIO = Variable::parameter("mass_ratio", ONE, 1e6, "Large mass over the structure's mass").min(1.0).max(1e9),
    K0 = Variable::parameter("k0", Kind::Real(Unit::NEWTON_PER_METRE), 1.0, "Soft spring holding the large mass").min(1e-6),
    ACTUATORS = Variable::parameter("actuators", Kind::Enumeration(&ACTUATORS_TYPE), 1.0, "Actuator inputs: forces or coil voltages"),
    L = Variable::parameter("L", Kind::Real(Unit::HENRY), 6e-4, "Coil inductance").min(1e-9),
    R = Variable::parameter("R", Kind::Real(Unit::OHM), 6.0, "Coil resistance").min(1e-6),
    MU = Variable::parameter("mu", Kind::Real(Unit::NEWTON_PER_AMPERE), 2.5, "Force constant, also the back-EMF constant in V s/m").min(1e-6),
    F_SAT = Variable::parameter("f_sat", Kind::Real(Unit::NEWTON), 3.0, "Saturation of each actuator force in force mode; 0 disables it").min(0.0).tunable(),
    STEPPING = Variable::parameter("stepping", Kind::Enumeration(&STEPPING_TYPE), 1.0, "Evaluation of the zero-order hold: modal form (fast) or dense (reference)"),
    /// The inputs and outputs of `Mvms2Dof` (`vertical_io`).
    IO[vertical_io::COUNT] in vertical_io::variables(MassCoupling::Coupled),
}

// Every output of `vertical_io` is one observation of the plant.
const _: () = assert!(OUTPUTS.len() as u32 == vertical_io::COUNT - vertical_io::A1);

fn create(resources: Resources) -> Result<Box<dyn Model>, ModelError> {
    let plant = LoadedPlant::load(resources, RESOURCE, &PORTS, &variables())?;
    if plant.data.ground.len() != 1 {
        return Err(ModelError::Resource {
            path: RESOURCE.into(),
            reason: format!(
                "the condensed plant has one ground DoF (vertical), this file has {} ground groups",
                plant.data.ground.len()
            ),
        });
    }
    Ok(FilePlant::boxed(plant, MvmsCondensedCB))
}

struct MvmsCondensedCB;

/// The damping model for these values; `plant` holds [`PORTS`] found in the file.
fn damping(plant: &LoadedPlant, values: &Values) -> Result<PlantDamping, ModelError> {
    Ok(match values.choice(vr::DAMPING)? {
        StructureDamping::Viscous => PlantDamping::Viscous(vec![
            (plant.ports[ACTUATOR1], values.get(vr::C1)),
            (plant.ports[ACTUATOR2], values.get(vr::C2)),
        ]),
        StructureDamping::Rayleigh if values.get(vr::RAYLEIGH_FROM_XI) != 0.0 => {
            let (alpha, beta) = rayleigh_coefficients(values.get(vr::XI), values.get(vr::F_M), values.get(vr::F_N));
            PlantDamping::Rayleigh { alpha, beta }
        }
        StructureDamping::Rayleigh => {
            PlantDamping::Rayleigh { alpha: values.get(vr::RAYLEIGH_ALPHA), beta: values.get(vr::RAYLEIGH_BETA) }
        }
        StructureDamping::Modal => PlantDamping::Modal { xi: values.get(vr::XI) },
        StructureDamping::FixedInterface => PlantDamping::FixedInterface { xi: values.get(vr::XI) },
        StructureDamping::Matrix if plant.data.damping.is_some() => PlantDamping::Matrix,
        StructureDamping::Matrix => {
            return Err(ModelError::Configuration(format!(
                "damping = 5 (matrix) needs a damping matrix in the plant file, and {RESOURCE} has none"
            )))
        }
    })
}

impl FilePlantModel for MvmsCondensedCB {
    const STEPPING: ValueReference = vr::STEPPING;
    const FIRST_OUTPUT: ValueReference = vr::IO + vertical_io::A1;

    fn options(&self, plant: &LoadedPlant, values: &Values) -> Result<PlantOptions, ModelError> {
        if values.choice::<GroundExcitation>(vr::EXCITATION)? == GroundExcitation::Relative {
            return Err(ModelError::Configuration("excitation = relative: the condensed CB plant is driven through the large mass on its base only; set excitation = large_mass".into()));
        }
        Ok(PlantOptions {
            damping: damping(plant, values)?,
            mass_ratio: values.get(vr::MASS_RATIO),
            ground_spring: values.get(vr::K0),
            actuators: plant_family::actuators(values, [vr::ACTUATORS, vr::L, vr::R, vr::MU])?,
            actuator_ports: vec![plant.ports[ACTUATOR1], plant.ports[ACTUATOR2]],
            load_ports: vec![plant.ports[MPLAT]],
            outputs: plant.observations(&OUTPUTS),
        })
    }

    fn hold_inputs(&self, values: &Values, force_mode: bool, u: &mut [f64]) {
        plant_family::hold_vertical_inputs(values, vr::IO, vr::F_SAT, force_mode, u);
    }
}

#[cfg(test)]
mod tests {
    use crate::models::plant_family::tests::modal_against_dense;

    #[test]
    fn modal_stepping_agrees_with_dense_stepping_over_1e5_steps() {
        let inputs = ["a0", "f_c1", "f_c2", "f_iut", "e1", "e2"];
        for (actuators, damping) in [(1.0, 3.0), (2.0, 3.0), (1.0, 1.0), (2.0, 1.0), (1.0, 4.0), (2.0, 4.0)] {
            let error = modal_against_dense(
                "MvmsCondensedCB",
                &[("actuators", actuators), ("damping", damping), ("f_sat", 0.0)],
                &inputs,
                100_000,
            );
            assert!(error < 1e-9, "actuators = {actuators}, damping = {damping}: {error:e}");
        }
        // Rayleigh with the control-design beta overdamps every stiff mode, and their slow
        // poles crowd at -1/beta = -81.7 rad/s: a cluster of nearly equal eigenvalues whose
        // individual eigenvectors are ill-determined. The modal form is then good to about
        // 2e-7 over 10^5 steps, not 1e-9; stepping = dense is the choice for that case.
        let error = modal_against_dense(
            "MvmsCondensedCB",
            &[("actuators", 1.0), ("damping", 2.0), ("f_sat", 0.0)],
            &inputs,
            100_000,
        );
        assert!(error < 1e-6, "rayleigh: {error:e}");
    }
}
