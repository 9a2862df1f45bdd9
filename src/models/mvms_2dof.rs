//! `Mvms2Dof`: the 2DoF equivalent plant of the vertical axis (mvms.md 2.5), optionally with
//! the large ground mass (3DoF, 2.7), force or voltage actuators.

use crate::control::saturate;
use super::linear::{Linear, LinearModel};
use crate::lti::StateSpace;
use crate::model::{
    Kind, Model, ModelError, ModelSpec, Resources, Unit, Values, Variable, VariableTable,
};
use crate::structure::equivalent::{input, output, Actuators, Damping, EquivalentModel, Excitation};

pub const SPEC: ModelSpec = ModelSpec {
    identifier: "Mvms2Dof",
    description: "MVMS 2DoF equivalent plant of the vertical axis (VIBISIO m1, MPLAT m2), optional large ground mass (3DoF), force or voltage-driven voice-coil actuators; exact zero-order-hold stepping",
    variables,
    create,
    default_stop_time: 10.0,
    resource_files: &[],
};

/// Value references, in table order.
pub mod vr {
    use crate::model::ValueReference;
    pub const M1: ValueReference = 0;
    pub const M2: ValueReference = 1;
    pub const K1: ValueReference = 2;
    pub const K2: ValueReference = 3;
    pub const DAMPING: ValueReference = 4;
    pub const C1: ValueReference = 5;
    pub const C2: ValueReference = 6;
    pub const RAYLEIGH_ALPHA: ValueReference = 7;
    pub const RAYLEIGH_BETA: ValueReference = 8;
    pub const XI: ValueReference = 9;
    pub const RAYLEIGH_FROM_XI: ValueReference = 10;
    pub const F_M: ValueReference = 11;
    pub const F_N: ValueReference = 12;
    pub const EXCITATION: ValueReference = 13;
    pub const MASS_RATIO: ValueReference = 14;
    pub const K0: ValueReference = 15;
    pub const ACTUATORS: ValueReference = 16;
    pub const L: ValueReference = 17;
    pub const R: ValueReference = 18;
    pub const MU: ValueReference = 19;
    pub const F_SAT: ValueReference = 20;
    pub const A0: ValueReference = 21;
    pub const F_C1: ValueReference = 22;
    pub const F_C2: ValueReference = 23;
    pub const F_IUT: ValueReference = 24;
    pub const E1: ValueReference = 25;
    pub const E2: ValueReference = 26;
    /// The first output; outputs follow in the order of `structure::equivalent::output`.
    pub const FIRST_OUTPUT: ValueReference = 27;
}

pub static DAMPING_TYPE: crate::model::EnumerationType = crate::model::EnumerationType {
    name: "Damping",
    description: "Damping model of the isolators",
    items: &[
        ("viscous", 1, "dashpots c1, c2"),
        ("rayleigh", 2, "C = alpha M + beta K"),
        ("modal", 3, "ratio xi on every mode"),
    ],
};

pub static EXCITATION_TYPE: crate::model::EnumerationType = crate::model::EnumerationType {
    name: "Excitation",
    description: "How the ground acceleration a0 enters the plant",
    items: &[
        ("relative", 1, "coordinates relative to the ground, exact"),
        ("large_mass", 2, "large ground mass on a soft spring driven by m0 a0"),
    ],
};

pub static ACTUATORS_TYPE: crate::model::EnumerationType = crate::model::EnumerationType {
    name: "Actuators",
    description: "What drives the voice-coil actuators",
    items: &[
        ("force", 1, "inputs f_c1, f_c2 are forces, saturated at f_sat"),
        ("voltage", 2, "inputs e1, e2 are coil voltages; coil currents are states"),
    ],
};

fn variables() -> VariableTable {
    use Variable as V;
    let kg = Kind::Real(Unit::KILOGRAM);
    let n_per_m = Kind::Real(Unit::NEWTON_PER_METRE);
    let ns_per_m = Kind::Real(Unit::NEWTON_SECOND_PER_METRE);
    let newton = Kind::Real(Unit::NEWTON);
    let hz = Kind::Real(Unit::HERTZ);
    let one = Kind::Real(Unit::ONE);
    let mut table = vec![
        V::parameter(vr::M1, "m1", kg, 202.5, "VIBISIO mass (mvms.md 2.5)").min(0.0),
        V::parameter(vr::M2, "m2", kg, 67.1, "MPLAT mass").min(0.0),
        V::parameter(vr::K1, "k1", n_per_m, 2500.0, "VIBISIO Minus-K vertical stiffness").min(0.0),
        V::parameter(vr::K2, "k2", n_per_m, 1499.0, "MPLAT Minus-K vertical stiffness").min(0.0),
        V::parameter(vr::DAMPING, "damping", Kind::Enumeration(&DAMPING_TYPE), 1.0, "Damping model: viscous (c1, c2), rayleigh (alpha, beta or from xi, f_m, f_n) or modal (xi)"),
        V::parameter(vr::C1, "c1", ns_per_m, 92.3824, "Viscous damping ground-VIBISIO").min(0.0),
        V::parameter(vr::C2, "c2", ns_per_m, 41.2, "Viscous damping VIBISIO-MPLAT").min(0.0),
        V::parameter(vr::RAYLEIGH_ALPHA, "rayleigh_alpha", Kind::Real(Unit::PER_SECOND), 0.17400, "Rayleigh mass-proportional coefficient alpha [2.26]").min(0.0),
        V::parameter(vr::RAYLEIGH_BETA, "rayleigh_beta", Kind::Real(Unit::SECOND), 0.012243, "Rayleigh stiffness-proportional coefficient beta [2.26]").min(0.0),
        V::parameter(vr::XI, "xi", one, 0.05, "Damping ratio: of every mode (modal), or at f_m and f_n (rayleigh with rayleigh_from_xi)").min(0.0),
        V::parameter(vr::RAYLEIGH_FROM_XI, "rayleigh_from_xi", Kind::Boolean, 0.0, "Rayleigh: compute alpha and beta from xi, f_m, f_n instead of taking them as given"),
        V::parameter(vr::F_M, "f_m", hz, 0.4, "First frequency of constant damping ratio for Rayleigh damping").min(0.0),
        V::parameter(vr::F_N, "f_n", hz, 0.9, "Second frequency of constant damping ratio for Rayleigh damping").min(0.0),
        V::parameter(vr::EXCITATION, "excitation", Kind::Enumeration(&EXCITATION_TYPE), 1.0, "Ground excitation: relative coordinates (exact) or large mass (3DoF)"),
        V::parameter(vr::MASS_RATIO, "mass_ratio", one, 1e6, "Large mass m0 over the structure mass m1 + m2").min(0.0),
        V::parameter(vr::K0, "k0", n_per_m, 1.0, "Soft spring holding the large mass (removes the rigid-body mode)").min(0.0),
        V::parameter(vr::ACTUATORS, "actuators", Kind::Enumeration(&ACTUATORS_TYPE), 1.0, "Actuator inputs: forces or coil voltages"),
        V::parameter(vr::L, "L", Kind::Real(Unit::HENRY), 6e-4, "Coil inductance (time constant L/R = 0.1 ms)").min(0.0),
        V::parameter(vr::R, "R", Kind::Real(Unit::OHM), 6.0, "Coil resistance").min(0.0),
        V::parameter(vr::MU, "mu", Kind::Real(Unit::NEWTON_PER_AMPERE), 2.5, "Force constant, also the back-EMF constant in V s/m").min(0.0),
        V::parameter(vr::F_SAT, "f_sat", newton, 3.0, "Saturation of each actuator force in force mode; 0 disables it").min(0.0).tunable(),
    ];
    table.extend(vertical_plant_io(vr::A0, vr::FIRST_OUTPUT));
    debug_assert_eq!(table.len(), vr::FIRST_OUTPUT as usize + output::COUNT);
    VariableTable::new(table).expect("Mvms2Dof variable table")
}

/// The inputs (a0, f_c1, f_c2, f_iut, e1, e2 from `first_input`) and outputs (in the order of
/// `structure::equivalent::output`, from `first_output`) of the vertical plants, `Mvms2Dof`
/// and `MvmsCondensedCB`, which share their names (fmus.md).
pub(super) fn vertical_plant_io(first_input: crate::model::ValueReference, first_output: crate::model::ValueReference) -> Vec<Variable> {
    use Variable as V;
    let newton = Kind::Real(Unit::NEWTON);
    let metre = Kind::Real(Unit::METRE);
    let velocity = Kind::Real(Unit::METRE_PER_SECOND);
    let acceleration = Kind::Real(Unit::METRE_PER_SECOND2);
    let volt = Kind::Real(Unit::VOLT);
    let ampere = Kind::Real(Unit::AMPERE);
    vec![
        V::input(first_input, "a0", acceleration, 0.0, "Ground acceleration"),
        V::input(first_input + 1, "f_c1", newton, 0.0, "VIBISIO actuator force demand (force mode)"),
        V::input(first_input + 2, "f_c2", newton, 0.0, "MPLAT actuator force demand (force mode)"),
        V::input(first_input + 3, "f_iut", newton, 0.0, "Force of the item under test on the MPLAT"),
        V::input(first_input + 4, "e1", volt, 0.0, "VIBISIO actuator coil voltage (voltage mode)"),
        V::input(first_input + 5, "e2", volt, 0.0, "MPLAT actuator coil voltage (voltage mode)"),
        V::output(first_output, "a1", acceleration, "VIBISIO absolute acceleration").feedthrough(),
        V::output(first_output + 1, "a2", acceleration, "MPLAT absolute acceleration").feedthrough(),
        V::output(first_output + 2, "v1", velocity, "VIBISIO absolute velocity"),
        V::output(first_output + 3, "v2", velocity, "MPLAT absolute velocity"),
        V::output(first_output + 4, "u1", metre, "VIBISIO absolute displacement"),
        V::output(first_output + 5, "u2", metre, "MPLAT absolute displacement"),
        V::output(first_output + 6, "d_mplat", metre, "MPLAT displacement relative to the VIBISIO, u2 - u1 (what the interferometers see)"),
        V::output(first_output + 7, "f_act1", newton, "Force actually applied by the VIBISIO actuator").feedthrough(),
        V::output(first_output + 8, "f_act2", newton, "Force actually applied by the MPLAT actuator").feedthrough(),
        V::output(first_output + 9, "i1", ampere, "VIBISIO coil current (voltage mode; 0 in force mode)"),
        V::output(first_output + 10, "i2", ampere, "MPLAT coil current (voltage mode; 0 in force mode)"),
        V::output(first_output + 11, "u0", metre, "Ground displacement"),
        V::output(first_output + 12, "v0", velocity, "Ground velocity"),
        V::output(first_output + 13, "a_base", acceleration, "Ground acceleration as the plant sees it (the large mass lags a0 slightly)").feedthrough(),
    ]
}

fn create(_: Resources) -> Result<Box<dyn Model>, ModelError> {
    Ok(Linear::boxed(Mvms2Dof { force_mode: true }))
}

struct Mvms2Dof {
    /// Whether the actuator inputs are forces (else coil voltages).
    force_mode: bool,
}

fn structure_error(e: crate::structure::StructureError) -> ModelError {
    match e {
        crate::structure::StructureError::Parameter { name, value, reason } => {
            ModelError::InvalidParameter { name, value, reason }
        }
        other => ModelError::Numerical(other.to_string()),
    }
}

/// The equivalent model described by the parameter values.
fn equivalent_model(values: &Values) -> Result<EquivalentModel, ModelError> {
    let damping = match values.get_int(vr::DAMPING) {
        1 => Damping::Viscous { c1: values.get(vr::C1), c2: values.get(vr::C2) },
        2 if values.get(vr::RAYLEIGH_FROM_XI) != 0.0 => {
            let (f_m, f_n) = (values.get(vr::F_M), values.get(vr::F_N));
            for (name, f) in [("f_m", f_m), ("f_n", f_n)] {
                crate::model::require_positive(name, f)?;
            }
            Damping::rayleigh_from_ratio(values.get(vr::XI), f_m, f_n)
        }
        2 => Damping::Rayleigh {
            alpha: values.get(vr::RAYLEIGH_ALPHA),
            beta: values.get(vr::RAYLEIGH_BETA),
        },
        _ => Damping::Modal { xi: values.get(vr::XI) },
    };
    let excitation = match values.get_int(vr::EXCITATION) {
        1 => Excitation::Relative,
        _ => Excitation::LargeMass {
            mass_ratio: values.get(vr::MASS_RATIO),
            ground_spring: values.get(vr::K0),
        },
    };
    let actuators = match values.get_int(vr::ACTUATORS) {
        1 => Actuators::Force,
        _ => Actuators::Voltage {
            inductance: values.get(vr::L),
            resistance: values.get(vr::R),
            force_constant: values.get(vr::MU),
        },
    };
    Ok(EquivalentModel {
        m1: values.get(vr::M1),
        m2: values.get(vr::M2),
        k1: values.get(vr::K1),
        k2: values.get(vr::K2),
        damping,
        excitation,
        actuators,
    })
}

impl LinearModel for Mvms2Dof {
    fn build(&mut self, values: &Values) -> Result<StateSpace, ModelError> {
        self.force_mode = values.get_int(vr::ACTUATORS) == 1;
        equivalent_model(values)?.state_space().map_err(structure_error)
    }

    /// The saturated forces in force mode, the voltages in voltage mode.
    fn hold_inputs(&self, values: &Values, u: &mut [f64]) {
        let (act1, act2) = if self.force_mode {
            let level = values.get(vr::F_SAT);
            (saturate(values.get(vr::F_C1), level), saturate(values.get(vr::F_C2), level))
        } else {
            (values.get(vr::E1), values.get(vr::E2))
        };
        u[input::GROUND_ACCELERATION] = values.get(vr::A0);
        u[input::ACTUATOR1] = act1;
        u[input::ACTUATOR2] = act2;
        u[input::IUT_FORCE] = values.get(vr::F_IUT);
    }

    fn publish(&self, y: &[f64], _time: f64, values: &mut Values) {
        for (k, value) in y.iter().enumerate() {
            values.set(vr::FIRST_OUTPUT + k as u32, *value);
        }
    }
}
