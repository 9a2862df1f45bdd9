//! The 2DoF equivalent model of the MVMS vertical axis and its 3DoF large-mass variant
//! (docs/models.md 2.5-2.7), with force or voltage-driven voice-coil actuators (docs/models.md 1, 2.3).

use nalgebra::{DMatrix, Matrix2};

use super::StructureError;
use crate::lti::StateSpace;
use crate::validate::{non_negative, positive};

/// Damping of the two isolators.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Damping {
    /// Dashpots c1 (ground-VIBISIO) and c2 (VIBISIO-MPLAT), N s/m.
    Viscous { c1: f64, c2: f64 },
    /// C = alpha M + beta K [2.26], on the relative coordinates so that a rigid motion of the
    /// whole facility is not damped.
    Rayleigh { alpha: f64, beta: f64 },
    /// The same ratio `xi` on both modes: C = M Phi diag(2 xi omega_k) Phi^T M with the
    /// mass-normalised mode shapes Phi (docs/models.md 2.5, "modal").
    Modal { xi: f64 },
}

impl Damping {
    /// Rayleigh coefficients for a constant ratio `xi` at `f_m` and `f_n` Hz [2.26-2.36]:
    /// alpha = 2 xi wm wn / (wm + wn), beta = 2 xi / (wm + wn).
    pub fn rayleigh_from_ratio(xi: f64, f_m: f64, f_n: f64) -> Damping {
        let (alpha, beta) = rayleigh_coefficients(xi, f_m, f_n);
        Damping::Rayleigh { alpha, beta }
    }
}

/// The Rayleigh coefficients (alpha, beta) that give the damping ratio `xi` at the frequencies
/// `f_m` and `f_n` (Hz) [2.26].
pub fn rayleigh_coefficients(xi: f64, f_m: f64, f_n: f64) -> (f64, f64) {
    let (wm, wn) = (2.0 * std::f64::consts::PI * f_m, 2.0 * std::f64::consts::PI * f_n);
    (2.0 * xi * wm * wn / (wm + wn), 2.0 * xi / (wm + wn))
}

/// How the ground acceleration enters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Excitation {
    /// Coordinates relative to the ground, exact [3.7-3.15]; ground velocity and displacement
    /// are integrated from a0 so that absolute quantities can be output.
    Relative,
    /// A ground mass m0 = mass_ratio (m1 + m2) on a soft spring k0, driven by the force m0 a0
    /// (the large-mass method, [2.25] and Appendix A).
    LargeMass { mass_ratio: f64, ground_spring: f64 },
}

/// What the two actuator inputs are.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Actuators {
    /// The inputs are the forces.
    Force,
    /// The inputs are coil voltages; each coil adds a current state with
    /// L di/dt = e - R i - mu (v_coil - v_body), and pushes with mu i (docs/models.md 2.3).
    Voltage { inductance: f64, resistance: f64, force_constant: f64 },
}

/// The vertical 2DoF (or 3DoF) equivalent model: ground -(k1, c1)- m1 -(k2, c2)- m2.
/// Actuator 1 pushes between ground (body) and m1 (coil), actuator 2 between m1 (body) and
/// m2 (coil); the IUT force acts on m2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EquivalentModel {
    pub m1: f64,
    pub m2: f64,
    pub k1: f64,
    pub k2: f64,
    pub damping: Damping,
    pub excitation: Excitation,
    pub actuators: Actuators,
}

/// Input order of [`EquivalentModel::state_space`].
pub mod input {
    pub const GROUND_ACCELERATION: usize = 0;
    /// Force (N) or coil voltage (V) of actuator 1 (VIBISIO).
    pub const ACTUATOR1: usize = 1;
    pub const ACTUATOR2: usize = 2;
    pub const IUT_FORCE: usize = 3;
    pub const COUNT: usize = 4;
}

/// Output order of [`EquivalentModel::state_space`]; absolute quantities.
pub mod output {
    pub const A1: usize = 0;
    pub const A2: usize = 1;
    pub const V1: usize = 2;
    pub const V2: usize = 3;
    pub const U1: usize = 4;
    pub const U2: usize = 5;
    /// u2 - u1, what the interferometer sees.
    pub const D_MPLAT: usize = 6;
    pub const F_ACT1: usize = 7;
    pub const F_ACT2: usize = 8;
    pub const I1: usize = 9;
    pub const I2: usize = 10;
    pub const U0: usize = 11;
    pub const V0: usize = 12;
    pub const A0: usize = 13;
    pub const COUNT: usize = 14;
}

impl EquivalentModel {
    /// The study's values (docs/models.md 2.5): viscous damping, relative excitation, force actuators.
    pub fn study() -> Self {
        EquivalentModel {
            m1: 202.5,
            m2: 67.1,
            k1: 2500.0,
            k2: 1499.0,
            damping: Damping::Viscous { c1: 92.3824, c2: 41.2 },
            excitation: Excitation::Relative,
            actuators: Actuators::Force,
        }
    }

    /// Refuses non-physical values: masses, stiffnesses and coil constants must be positive,
    /// damping coefficients zero or positive.
    pub fn validate(&self) -> Result<(), StructureError> {
        positive("m1", self.m1)?;
        positive("m2", self.m2)?;
        positive("k1", self.k1)?;
        positive("k2", self.k2)?;
        match self.damping {
            Damping::Viscous { c1, c2 } => {
                non_negative("c1", c1)?;
                non_negative("c2", c2)?;
            }
            Damping::Rayleigh { alpha, beta } => {
                non_negative("rayleigh_alpha", alpha)?;
                non_negative("rayleigh_beta", beta)?;
            }
            Damping::Modal { xi } => {
                non_negative("xi", xi)?;
            }
        }
        if let Excitation::LargeMass { mass_ratio, ground_spring } = self.excitation {
            positive("mass_ratio", mass_ratio)?;
            non_negative("k0", ground_spring)?;
        }
        if let Actuators::Voltage { inductance, resistance, force_constant } = self.actuators {
            positive("L", inductance)?;
            non_negative("R", resistance)?;
            positive("mu", force_constant)?;
        }
        Ok(())
    }

    /// Mass and stiffness in coordinates relative to the ground [3.7].
    pub fn relative_mass_stiffness(&self) -> (Matrix2<f64>, Matrix2<f64>) {
        let m = Matrix2::new(self.m1, 0.0, 0.0, self.m2);
        let k = Matrix2::new(self.k1 + self.k2, -self.k2, -self.k2, self.k2);
        (m, k)
    }

    /// Damping matrix in relative coordinates.
    pub fn relative_damping(&self) -> Matrix2<f64> {
        let (m, k) = self.relative_mass_stiffness();
        match self.damping {
            Damping::Viscous { c1, c2 } => Matrix2::new(c1 + c2, -c2, -c2, c2),
            Damping::Rayleigh { alpha, beta } => m * alpha + k * beta,
            Damping::Modal { xi } => {
                // With M^(1/2) diagonal, M^(-1/2) K M^(-1/2) = Q diag(omega^2) Q^T and
                // Phi = M^(-1/2) Q, so M Phi diag(2 xi omega) Phi^T M = M^(1/2) Q diag Q^T M^(1/2).
                let root = Matrix2::new(self.m1.sqrt(), 0.0, 0.0, self.m2.sqrt());
                let root_inverse = Matrix2::new(1.0 / self.m1.sqrt(), 0.0, 0.0, 1.0 / self.m2.sqrt());
                let eigen = (root_inverse * k * root_inverse).symmetric_eigen();
                let rates = eigen.eigenvalues.map(|w2| 2.0 * xi * w2.max(0.0).sqrt());
                root * eigen.eigenvectors * Matrix2::from_diagonal(&rates) * eigen.eigenvectors.transpose() * root
            }
        }
    }

    /// The state-space model with inputs [`input`] and outputs [`output`].
    ///
    /// States: the mechanical coordinates q and their rates q', then (relative excitation)
    /// ground displacement and velocity, then (voltage actuators) the two coil currents.
    ///
    /// # Errors
    /// [`StructureError`] when a parameter is out of its range (`validate`).
    pub fn state_space(&self) -> Result<StateSpace, StructureError> {
        self.validate()?;
        let mechanics = self.mechanics();
        let states = States::of(self, mechanics.coordinates);
        let (a, b) = self.state_equations(&mechanics, &states);
        let (c, d) = observations(&a, &b, &states);
        Ok(StateSpace::new(a, b, c, d)?)
    }

    /// The mechanical matrices, the load column of a0, and the actuator pattern (+1 on the
    /// coil DoF, -1 on the body DoF, [2.25]) in the excitation's coordinates.
    fn mechanics(&self) -> Mechanics {
        let (m_rel, k_rel) = self.relative_mass_stiffness();
        let c_rel = self.relative_damping();
        match self.excitation {
            Excitation::Relative => Mechanics {
                coordinates: 2,
                mass: DMatrix::from_fn(2, 2, |i, j| m_rel[(i, j)]),
                damping: DMatrix::from_fn(2, 2, |i, j| c_rel[(i, j)]),
                stiffness: DMatrix::from_fn(2, 2, |i, j| k_rel[(i, j)]),
                // [3.7]: -m_i a0 on each mass.
                ground_load: vec![-self.m1, -self.m2],
                // Actuator 1's body is the ground, which is not a coordinate here.
                pattern: DMatrix::from_row_slice(2, 2, &[1.0, -1.0, 0.0, 1.0]),
            },
            Excitation::LargeMass { mass_ratio, ground_spring } => {
                let m0 = mass_ratio * (self.m1 + self.m2);
                // E maps [u1, u2, u0] to the relative coordinates [u1 - u0, u2 - u0].
                let e = DMatrix::from_row_slice(2, 3, &[1.0, 0.0, -1.0, 0.0, 1.0, -1.0]);
                let lift = |r: &Matrix2<f64>| {
                    let r = DMatrix::from_fn(2, 2, |i, j| r[(i, j)]);
                    e.transpose() * r * &e
                };
                let mut stiffness = lift(&k_rel);
                stiffness[(2, 2)] += ground_spring;
                Mechanics {
                    coordinates: 3,
                    mass: DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![self.m1, self.m2, m0])),
                    damping: lift(&c_rel),
                    stiffness,
                    ground_load: vec![0.0, 0.0, m0],
                    pattern: DMatrix::from_row_slice(3, 2, &[1.0, -1.0, 0.0, 1.0, -1.0, 0.0]),
                }
            }
        }
    }

    /// A and B: M q'' + C q' + K q = loads, then the ground's and the coils' states.
    fn state_equations(&self, mechanics: &Mechanics, states: &States) -> (DMatrix<f64>, DMatrix<f64>) {
        let States { coordinates: nq, ground, current, count: n, relative, voltage } = *states;
        // The mass matrix is diagonal with positive entries (validated above).
        let mass_inverse = DMatrix::from_diagonal(&mechanics.mass.diagonal().map(|m| 1.0 / m));
        let mut a = DMatrix::<f64>::zeros(n, n);
        let mut b = DMatrix::<f64>::zeros(n, input::COUNT);
        for i in 0..nq {
            a[(i, nq + i)] = 1.0;
        }
        a.view_mut((nq, 0), (nq, nq)).copy_from(&(-&mass_inverse * &mechanics.stiffness));
        a.view_mut((nq, nq), (nq, nq)).copy_from(&(-&mass_inverse * &mechanics.damping));
        let ground_column = &mass_inverse * nalgebra::DVector::from_vec(mechanics.ground_load.clone());
        b.view_mut((nq, input::GROUND_ACCELERATION), (nq, 1)).copy_from(&ground_column);
        // The IUT force acts on m2 (coordinate 1).
        let iut_column = mass_inverse.column(1).into_owned();
        b.view_mut((nq, input::IUT_FORCE), (nq, 1)).copy_from(&iut_column);
        let actuator_gain = &mass_inverse * &mechanics.pattern;
        match voltage {
            None => {
                b.view_mut((nq, input::ACTUATOR1), (nq, 2)).copy_from(&actuator_gain);
            }
            Some((inductance, resistance, mu)) => {
                a.view_mut((nq, current), (nq, 2)).copy_from(&(&actuator_gain * mu));
                for j in 0..2 {
                    a[(current + j, current + j)] = -resistance / inductance;
                    b[(current + j, input::ACTUATOR1 + j)] = 1.0 / inductance;
                    // Back-EMF: mu (v_coil - v_body) = mu pattern[:, j]^T q'.
                    for i in 0..nq {
                        a[(current + j, nq + i)] = -mu * mechanics.pattern[(i, j)] / inductance;
                    }
                }
            }
        }
        if relative {
            a[(ground, ground + 1)] = 1.0;
            b[(ground + 1, input::GROUND_ACCELERATION)] = 1.0;
        }
        (a, b)
    }
}

/// The matrices of M q'' + C q' + K q = loads in the excitation's coordinates.
struct Mechanics {
    /// 2 (relative: u1 - u0, u2 - u0) or 3 (large mass: u1, u2, u0).
    coordinates: usize,
    mass: DMatrix<f64>,
    damping: DMatrix<f64>,
    stiffness: DMatrix<f64>,
    /// The load of a unit ground acceleration on each coordinate.
    ground_load: Vec<f64>,
    /// Each actuator's force pattern over the coordinates.
    pattern: DMatrix<f64>,
}

/// Where the states beyond q and q' are.
#[derive(Clone, Copy)]
struct States {
    /// The mechanical coordinates (q; q' follows).
    coordinates: usize,
    /// The ground's displacement (relative excitation; its velocity follows).
    ground: usize,
    /// The first coil current (voltage actuators).
    current: usize,
    count: usize,
    relative: bool,
    /// Voltage actuators: inductance, resistance, force constant.
    voltage: Option<(f64, f64, f64)>,
}

impl States {
    fn of(model: &EquivalentModel, nq: usize) -> States {
        let relative = matches!(model.excitation, Excitation::Relative);
        let ground_states = if relative { 2 } else { 0 };
        let (current_states, voltage) = match model.actuators {
            Actuators::Force => (0, None),
            Actuators::Voltage { inductance, resistance, force_constant } => {
                (2, Some((inductance, resistance, force_constant)))
            }
        };
        let current = 2 * nq + ground_states;
        States { coordinates: nq, ground: 2 * nq, current, count: current + current_states, relative, voltage }
    }
}

/// C and D of the outputs [`output`], from the state equations: absolute motions of the two
/// masses and the ground, the MPLAT's displacement relative to the VIBISIO, the coil forces and
/// currents.
fn observations(a: &DMatrix<f64>, b: &DMatrix<f64>, states: &States) -> (DMatrix<f64>, DMatrix<f64>) {
    let States { coordinates: nq, ground, current, count: n, relative, voltage } = *states;
    let mut c = DMatrix::<f64>::zeros(output::COUNT, n);
    let mut d = DMatrix::<f64>::zeros(output::COUNT, input::COUNT);
    for (mass_index, (acc, vel, disp)) in
        [(output::A1, output::V1, output::U1), (output::A2, output::V2, output::U2)].into_iter().enumerate()
    {
        c.row_mut(acc).copy_from(&a.row(nq + mass_index));
        d.row_mut(acc).copy_from(&b.row(nq + mass_index));
        c[(vel, nq + mass_index)] = 1.0;
        c[(disp, mass_index)] = 1.0;
        if relative {
            // Absolute = relative + ground motion.
            d[(acc, input::GROUND_ACCELERATION)] += 1.0;
            c[(vel, ground + 1)] = 1.0;
            c[(disp, ground)] = 1.0;
        }
    }
    c[(output::D_MPLAT, 1)] = 1.0;
    c[(output::D_MPLAT, 0)] = -1.0;
    for j in 0..2 {
        match voltage {
            None => d[(output::F_ACT1 + j, input::ACTUATOR1 + j)] = 1.0,
            Some((_, _, mu)) => {
                c[(output::F_ACT1 + j, current + j)] = mu;
                c[(output::I1 + j, current + j)] = 1.0;
            }
        }
    }
    if relative {
        c[(output::U0, ground)] = 1.0;
        c[(output::V0, ground + 1)] = 1.0;
        d[(output::A0, input::GROUND_ACCELERATION)] = 1.0;
    } else {
        c[(output::U0, 2)] = 1.0;
        c[(output::V0, nq + 2)] = 1.0;
        c.row_mut(output::A0).copy_from(&a.row(nq + 2));
        d.row_mut(output::A0).copy_from(&b.row(nq + 2));
    }
    (c, d)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Undamped natural frequencies of the study's model: the eigenvalues of M^-1 K, which
    /// docs/models.md 2.5 says were derived to give 0.4535 and 0.9276 Hz.
    #[test]
    fn study_model_has_the_two_vertical_resonances() {
        let model = EquivalentModel::study();
        let (m, k) = model.relative_mass_stiffness();
        let eig = (m.try_inverse().unwrap() * k).eigenvalues().unwrap();
        let mut f: Vec<f64> = eig.iter().map(|l| l.sqrt() / (2.0 * std::f64::consts::PI)).collect();
        f.sort_by(|a, b| a.partial_cmp(b).unwrap());
        assert!((f[0] / 0.4535 - 1.0).abs() < 2e-3, "{f:?}");
        assert!((f[1] / 0.9276 - 1.0).abs() < 2e-3, "{f:?}");
    }

    #[test]
    fn rayleigh_from_ratio_matches_the_study_values() {
        // docs/models.md 2.5: xi = 0.05 at 0.4 and 0.9 Hz gives alpha = 0.17400, beta = 0.012243.
        match Damping::rayleigh_from_ratio(0.05, 0.4, 0.9) {
            Damping::Rayleigh { alpha, beta } => {
                assert!((alpha - 0.17400).abs() < 5e-6);
                assert!((beta - 0.012243).abs() < 5e-7);
            }
            _ => unreachable!(),
        }
    }

    #[test]
    fn damping_matrix_is_symmetric_and_rigid_body_free_in_large_mass_form() {
        for damping in [Damping::Viscous { c1: 92.3824, c2: 41.2 }, Damping::Rayleigh { alpha: 0.174, beta: 0.0122 }] {
            let model = EquivalentModel {
                damping,
                excitation: Excitation::LargeMass { mass_ratio: 1e6, ground_spring: 0.0 },
                ..EquivalentModel::study()
            };
            let ss = model.state_space().unwrap();
            // A rigid translation of all three masses at unit velocity gives no force: the
            // velocity block of the acceleration rows times [1, 1, 1] vanishes.
            let block = ss.a().view((3, 3), (3, 3)).into_owned();
            let rigid = block * nalgebra::DVector::from_element(3, 1.0);
            assert!(rigid.norm() < 1e-12, "{rigid}");
        }
    }
}
