//! `Mvms2Dof`: the 2DoF equivalent plant of the vertical axis (docs/models.md 2.5), optionally with
//! the large ground mass (3DoF, 2.7), force or voltage actuators.

use super::linear::{Linear, LinearModel};
use super::plant_family::{
    self, vertical_io, GroundExcitation, MassCoupling, ACTUATORS_TYPE, EXCITATION_TYPE,
};
use crate::lti::StateSpace;
use crate::model::{Kind, Model, ModelError, ModelSpec, Resources, Unit, Values, Variable};
use crate::structure::equivalent::{Actuators, Damping, EquivalentModel, Excitation};

pub const SPEC: ModelSpec = ModelSpec {
    identifier: "Mvms2Dof",
    description: "MVMS 2DoF equivalent plant of the vertical axis (VIBISIO m1, MPLAT m2), optional large ground mass (3DoF), force or voltage-driven voice-coil actuators; exact zero-order-hold stepping",
    variables,
    create,
    default_stop_time: 10.0,
    resource_files: &[],
};

crate::choice! {
    /// The damping models of the equivalent plant.
    pub enum IsolatorDamping: DAMPING_TYPE = "Damping", "Damping model of the isolators" {
        Viscous = 1 ("viscous", "dashpots c1, c2"),
        Rayleigh = 2 ("rayleigh", "C = alpha M + beta K"),
        Modal = 3 ("modal", "ratio xi on every mode"),
    }
}

const KILOGRAM: Kind = Kind::Real(Unit::KILOGRAM);
const NEWTON_PER_METRE: Kind = Kind::Real(Unit::NEWTON_PER_METRE);
const NEWTON_SECOND_PER_METRE: Kind = Kind::Real(Unit::NEWTON_SECOND_PER_METRE);
const HERTZ: Kind = Kind::Real(Unit::HERTZ);
const ONE: Kind = Kind::Real(Unit::ONE);

crate::variables! {
    M1 = Variable::parameter("m1", KILOGRAM, 202.5, "VIBISIO mass").min(1e-3),
    M2 = Variable::parameter("m2", KILOGRAM, 67.1, "MPLAT mass").min(1e-3),
    K1 = Variable::parameter("k1", NEWTON_PER_METRE, 2500.0, "VIBISIO Minus-K vertical stiffness").min(1e-3),
    K2 = Variable::parameter("k2", NEWTON_PER_METRE, 1499.0, "MPLAT Minus-K vertical stiffness").min(1e-3),
    DAMPING = Variable::parameter(
        "damping",
        Kind::Enumeration(&DAMPING_TYPE),
        1.0,
        "Damping model: viscous (c1, c2), rayleigh (alpha, beta or from xi, f_m, f_n) or modal (xi)",
    ),
    C1 = Variable::parameter("c1", NEWTON_SECOND_PER_METRE, 92.3824, "Viscous damping ground-VIBISIO").min(0.0),
    C2 = Variable::parameter("c2", NEWTON_SECOND_PER_METRE, 41.2, "Viscous damping VIBISIO-MPLAT").min(0.0),
    RAYLEIGH_ALPHA = Variable::parameter(
        "rayleigh_alpha",
        Kind::Real(Unit::PER_SECOND),
        0.17400,
        "Rayleigh mass-proportional coefficient alpha [2.26]",
    )
    .min(0.0),
    RAYLEIGH_BETA = Variable::parameter(
        "rayleigh_beta",
        Kind::Real(Unit::SECOND),
        0.012243,
        "Rayleigh stiffness-proportional coefficient beta [2.26]",
    )
    .min(0.0),
    XI = Variable::parameter(
        "xi",
        ONE,
        0.05,
        "Damping ratio: of every mode (modal), or at f_m and f_n (rayleigh with rayleigh_from_xi)",
    )
    .min(0.0),
    RAYLEIGH_FROM_XI = Variable::parameter(
        "rayleigh_from_xi",
        Kind::Boolean,
        0.0,
        "Rayleigh: compute alpha and beta from xi, f_m, f_n instead of taking them as given",
    ),
    F_M = Variable::parameter("f_m", HERTZ, 0.4, "First frequency of constant damping ratio for Rayleigh damping")
        .min(1e-6),
    F_N = Variable::parameter("f_n", HERTZ, 0.9, "Second frequency of constant damping ratio for Rayleigh damping")
        .min(1e-6),
    EXCITATION = Variable::parameter(
        "excitation",
        Kind::Enumeration(&EXCITATION_TYPE),
        1.0,
        "Ground excitation: relative coordinates (exact) or large mass (3DoF)",
    ),
    MASS_RATIO = Variable::parameter("mass_ratio", ONE, 1e6, "Large mass m0 over the structure mass m1 + m2")
        .min(1.0)
        .max(1e9),
    K0 = Variable::parameter("k0", NEWTON_PER_METRE, 1.0, "Soft spring holding the large mass (removes the rigid-body mode)")
        .min(1e-6),
    ACTUATORS = Variable::parameter(
        "actuators",
        Kind::Enumeration(&ACTUATORS_TYPE),
        1.0,
        "Actuator inputs: forces or coil voltages",
    ),
    L = Variable::parameter("L", Kind::Real(Unit::HENRY), 6e-4, "Coil inductance (time constant L/R = 0.1 ms)")
        .min(1e-9),
    R = Variable::parameter("R", Kind::Real(Unit::OHM), 6.0, "Coil resistance").min(1e-6),
    MU = Variable::parameter(
        "mu",
        Kind::Real(Unit::NEWTON_PER_AMPERE),
        2.5,
        "Force constant, also the back-EMF constant in V s/m",
    )
    .min(1e-6),
    F_SAT = Variable::parameter("f_sat", Kind::Real(Unit::NEWTON), 3.0, "Saturation of each actuator force in force mode; 0 disables it")
        .min(0.0)
        .tunable(),
    /// a0 ... e2, then the outputs a1 ... a_base (`vertical_io`).
    IO[vertical_io::COUNT] in vertical_io::variables(MassCoupling::Lumped),
}

fn create(_: Resources) -> Result<Box<dyn Model>, ModelError> {
    Ok(Linear::boxed(Mvms2Dof { force_mode: true }))
}

struct Mvms2Dof {
    /// Whether the actuator inputs are forces (else coil voltages).
    force_mode: bool,
}

/// The equivalent model described by the parameter values.
fn equivalent_model(values: &Values) -> Result<EquivalentModel, ModelError> {
    let damping = match values.choice(vr::DAMPING)? {
        IsolatorDamping::Viscous => Damping::Viscous { c1: values.get(vr::C1), c2: values.get(vr::C2) },
        IsolatorDamping::Rayleigh if values.get(vr::RAYLEIGH_FROM_XI) != 0.0 => {
            Damping::rayleigh_from_ratio(values.get(vr::XI), values.get(vr::F_M), values.get(vr::F_N))
        }
        IsolatorDamping::Rayleigh => {
            Damping::Rayleigh { alpha: values.get(vr::RAYLEIGH_ALPHA), beta: values.get(vr::RAYLEIGH_BETA) }
        }
        IsolatorDamping::Modal => Damping::Modal { xi: values.get(vr::XI) },
    };
    let excitation = match values.choice(vr::EXCITATION)? {
        GroundExcitation::Relative => Excitation::Relative,
        GroundExcitation::LargeMass => {
            Excitation::LargeMass { mass_ratio: values.get(vr::MASS_RATIO), ground_spring: values.get(vr::K0) }
        }
    };
    Ok(EquivalentModel {
        m1: values.get(vr::M1),
        m2: values.get(vr::M2),
        k1: values.get(vr::K1),
        k2: values.get(vr::K2),
        damping,
        excitation,
        actuators: plant_family::actuators(values, [vr::ACTUATORS, vr::L, vr::R, vr::MU])?,
    })
}

impl LinearModel for Mvms2Dof {
    fn build(&mut self, values: &Values) -> Result<StateSpace, ModelError> {
        let model = equivalent_model(values)?;
        self.force_mode = model.actuators == Actuators::Force;
        model.state_space().map_err(plant_family::structure_error)
    }

    fn hold_inputs(&self, values: &Values, u: &mut [f64]) {
        plant_family::hold_vertical_inputs(values, vr::IO, vr::F_SAT, self.force_mode, u);
    }

    fn publish(&self, y: &[f64], _time: f64, values: &mut Values) {
        plant_family::publish(y, vr::IO + vertical_io::A1, values);
    }
}
