//! Electromechanical augmentation of a second-order structural model (a Craig-Bampton model of
//! the MVMS) with voice-coil actuators (docs/models.md 2.3), and its state space [2.13-2.20].
//!
//! Each actuator pushes with f = mu i on its coil coordinate and -f on its body coordinate; in
//! voltage mode its current obeys L di/dt = e - R i - mu (u_coil' - u_body'). The currents are
//! first-order states, as docs/models.md 2.4 asks: x = [u; u'; i], so the study's "1 on the mass
//! diagonal of the current row" is not needed. In force mode the inputs are the forces and
//! there are no current states.
//!
//! Inputs: the actuator commands (voltages or forces, in actuator order), then the columns of
//! the external load pattern. Outputs: displacement, velocity and acceleration of each observed
//! coordinate (three blocks, in that order), then, in voltage mode, the currents, then the
//! actuator forces.

use nalgebra::DMatrix;

use super::equivalent::Actuators;
use super::StructureError;
use crate::lti::StateSpace;

/// The two coordinates an actuator acts between.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ActuatorCoordinates {
    pub coil: usize,
    pub body: usize,
}

/// A second-order model M u'' + D u' + K u = F.
#[derive(Debug, Clone, PartialEq)]
pub struct SecondOrder {
    pub mass: DMatrix<f64>,
    pub damping: DMatrix<f64>,
    pub stiffness: DMatrix<f64>,
}

impl SecondOrder {
    /// The state space [2.13-2.20] with the actuators of docs/models.md 2.3.
    pub fn state_space(
        &self,
        actuators: &[ActuatorCoordinates],
        kind: Actuators,
        loads: &DMatrix<f64>,
        observed: &[usize],
    ) -> Result<StateSpace, StructureError> {
        let n = self.mass.nrows();
        let square = |m: &DMatrix<f64>| m.nrows() == n && m.ncols() == n;
        if !(square(&self.mass) && square(&self.damping) && square(&self.stiffness)) || loads.nrows() != n {
            return Err(StructureError::Parameter {
                name: "matrix size",
                value: n as f64,
                reason: "M, D, K must be square of one size and the load pattern have as many rows",
            });
        }
        for a in actuators {
            if a.coil >= n || a.body >= n || a.coil == a.body {
                return Err(StructureError::Interface(format!(
                    "actuator between coordinates {} and {} of a model of {n}",
                    a.coil, a.body
                )));
            }
        }
        if let Some(&bad) = observed.iter().find(|&&o| o >= n) {
            return Err(StructureError::Interface(format!("observed coordinate {bad} of a model of {n}")));
        }
        let cholesky = self.mass.clone().cholesky().ok_or(StructureError::Parameter {
            name: "mass matrix",
            value: n as f64,
            reason: "is not positive definite",
        })?;
        let na = actuators.len();
        // Force pattern: +1 on the coil, -1 on the body [docs/models.md 2.3].
        let mut pattern = DMatrix::zeros(n, na);
        for (j, a) in actuators.iter().enumerate() {
            pattern[(a.coil, j)] = 1.0;
            pattern[(a.body, j)] = -1.0;
        }
        let (current, mu) = match kind {
            Actuators::Force => (None, 1.0),
            Actuators::Voltage { inductance, resistance, force_constant } => {
                for (name, value) in [("L", inductance), ("R", resistance), ("mu", force_constant)] {
                    if !(value > 0.0 && value.is_finite()) {
                        return Err(StructureError::Parameter { name, value, reason: "must be positive and finite" });
                    }
                }
                (Some((inductance, resistance)), force_constant)
            }
        };
        let electrical = if current.is_some() { na } else { 0 };
        let states = 2 * n + electrical;
        let inputs = na + loads.ncols();
        let (minv_k, minv_d) = (cholesky.solve(&self.stiffness), cholesky.solve(&self.damping));
        let minv_pattern = cholesky.solve(&pattern);
        let minv_loads = cholesky.solve(loads);

        let mut a = DMatrix::zeros(states, states);
        let mut b = DMatrix::zeros(states, inputs);
        a.view_mut((0, n), (n, n)).fill_with_identity();
        a.view_mut((n, 0), (n, n)).copy_from(&-&minv_k);
        a.view_mut((n, n), (n, n)).copy_from(&-&minv_d);
        b.view_mut((n, na), (n, loads.ncols())).copy_from(&minv_loads);
        match current {
            Some((inductance, resistance)) => {
                // [2.14] the force mu i, and the electrical rows
                a.view_mut((n, 2 * n), (n, na)).copy_from(&(&minv_pattern * mu));
                a.view_mut((2 * n, n), (na, n)).copy_from(&(pattern.transpose() * (-mu / inductance)));
                for j in 0..na {
                    a[(2 * n + j, 2 * n + j)] = -resistance / inductance;
                    b[(2 * n + j, j)] = 1.0 / inductance;
                }
            }
            None => b.view_mut((n, 0), (n, na)).copy_from(&minv_pattern),
        }

        let no = observed.len();
        let outputs = 3 * no + electrical + na;
        let mut c = DMatrix::zeros(outputs, states);
        let mut d = DMatrix::zeros(outputs, inputs);
        for (k, &o) in observed.iter().enumerate() {
            c[(k, o)] = 1.0;
            c[(no + k, n + o)] = 1.0;
            // Accelerations are rows of x' [2.17]: the middle block of A and B.
            c.row_mut(2 * no + k).copy_from(&a.row(n + o));
            d.row_mut(2 * no + k).copy_from(&b.row(n + o));
        }
        for j in 0..na {
            if current.is_some() {
                c[(3 * no + j, 2 * n + j)] = 1.0;
                c[(3 * no + electrical + j, 2 * n + j)] = mu;
            } else {
                d[(3 * no + j, j)] = 1.0;
            }
        }
        Ok(StateSpace::new(a, b, c, d)?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Complex;

    const VOICE_COIL: Actuators = Actuators::Voltage { inductance: 0.6e-3, resistance: 6.0, force_constant: 2.5 };

    /// Two masses on springs to the ground with one voice coil between them: the response to
    /// the coil voltage against the closed form of docs/models.md 2.3,
    /// i = e / (L s + R + mu^2 s b^T Z^-1 b), u = Z^-1 b mu i, Z = diag(m s^2 + c s + k).
    #[test]
    fn a_voice_coil_between_two_masses_matches_the_closed_form() {
        let (m, c, k) = ([3.0, 12.0], [4.0, 9.0], [2.0e4, 5.0e4]);
        let diagonal = |v: [f64; 2]| DMatrix::from_diagonal(&nalgebra::DVector::from_row_slice(&v));
        let model = SecondOrder { mass: diagonal(m), damping: diagonal(c), stiffness: diagonal(k) };
        let loads = DMatrix::from_column_slice(2, 1, &[1.0, 0.0]);
        let system =
            model.state_space(&[ActuatorCoordinates { coil: 0, body: 1 }], VOICE_COIL, &loads, &[0, 1]).unwrap();
        assert_eq!((system.states(), system.inputs(), system.outputs()), (5, 2, 8));
        let Actuators::Voltage { inductance, resistance, force_constant: mu } = VOICE_COIL else { unreachable!() };
        for f in [0.3, 5.0, 13.0, 80.0, 2000.0] {
            let w = 2.0 * std::f64::consts::PI * f;
            let s = Complex::new(0.0, w);
            let z: Vec<Complex<f64>> = (0..2).map(|i| s * s * m[i] + s * c[i] + k[i]).collect();
            let b_z_b = 1.0 / z[0] + 1.0 / z[1];
            let current = 1.0 / (s * inductance + resistance + s * b_z_b * mu * mu);
            let u = [current * mu / z[0], -current * mu / z[1]];
            let h = system.frequency_response(w).unwrap();
            let expected = [u[0], u[1], s * u[0], s * u[1], s * s * u[0], s * s * u[1], current, current * mu];
            for (row, e) in expected.iter().enumerate() {
                assert!((h[(row, 0)] - e).norm() <= 1e-9 * e.norm(), "{f} Hz output {row}: {} vs {e}", h[(row, 0)]);
            }
        }
    }

    /// Force mode: the actuator force enters directly; shorted coils (e = 0) in voltage mode
    /// only add electrical damping, so the undamped structure becomes stable.
    #[test]
    fn force_mode_and_the_damping_of_shorted_coils() {
        let mass = DMatrix::from_row_slice(2, 2, &[2.0, 0.3, 0.3, 1.0]);
        let stiffness = DMatrix::from_row_slice(2, 2, &[3e3, -1e3, -1e3, 1e3]);
        let model = SecondOrder { mass: mass.clone(), damping: DMatrix::zeros(2, 2), stiffness: stiffness.clone() };
        let actuator = [ActuatorCoordinates { coil: 1, body: 0 }];
        let force = model.state_space(&actuator, Actuators::Force, &DMatrix::zeros(2, 0), &[0, 1]).unwrap();
        assert_eq!(force.states(), 4);
        // Static response to a unit force pair: K u = [-1, 1].
        let h = force.frequency_response(1e-6).unwrap();
        let u = stiffness.clone().lu().solve(&DMatrix::from_column_slice(2, 1, &[-1.0, 1.0])).unwrap();
        assert!((h[(0, 0)].re - u[0]).abs() < 1e-9 && (h[(1, 0)].re - u[1]).abs() < 1e-9);
        let voltage = model.state_space(&actuator, VOICE_COIL, &DMatrix::zeros(2, 0), &[0]).unwrap();
        let abscissa = crate::control::analysis::spectral_abscissa(voltage.a()).unwrap();
        assert!(abscissa < 0.0, "{abscissa}");
        assert!(model
            .state_space(&[ActuatorCoordinates { coil: 0, body: 0 }], Actuators::Force, &DMatrix::zeros(2, 0), &[])
            .is_err());
        assert!(model
            .state_space(
                &actuator,
                Actuators::Voltage { inductance: 0.0, resistance: 6.0, force_constant: 2.5 },
                &DMatrix::zeros(2, 0),
                &[]
            )
            .is_err());
    }
}
