//! Controllers: the building blocks of the VIBISIO control (docs/models.md 3) here, and in the
//! submodules the numerics of the MPLAT H-infinity design (docs/models.md 4): Riccati equations,
//! synthesis, closed-loop analysis and the MPLAT problem.

pub mod analysis;
pub mod hinf;
pub mod mplat;
pub mod riccati;

use crate::lti::{LtiError, TransferFunction};
use crate::validate::{non_negative, positive};

const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

/// The sky-hook pseudo-integrator H~(s) = s / (s^2 + 2 xi w s + w^2), w = 2 pi f_int [3.41]:
/// an integrator (acceleration to velocity) above f_int, a band-pass below, so that the
/// feedback f = -g H~ a acts as a damper to an inertial point.
pub fn pseudo_integrator(xi: f64, f_int: f64) -> Result<TransferFunction, LtiError> {
    let xi = positive("xi", xi)?;
    let w = TWO_PI * positive("f_int", f_int)?;
    TransferFunction::new(vec![1.0, 0.0], vec![1.0, 2.0 * xi * w, w * w])
}

/// The disturbance feedforward FF(s) = -1/(s + alpha) (c1 + k1/(s + alpha)) [3.54]
///   = -(c1 s + c1 alpha + k1) / (s + alpha)^2,
/// the leaky form of the perfect cancellation -(c1 s + k1)/s^2 [3.52].
pub fn disturbance_feedforward(alpha: f64, c1_hat: f64, k1_hat: f64) -> Result<TransferFunction, LtiError> {
    let alpha = positive("alpha", alpha)?;
    let c1 = non_negative("c1_hat", c1_hat)?;
    let k1 = non_negative("k1_hat", k1_hat)?;
    TransferFunction::new(vec![-c1, -(c1 * alpha + k1)], vec![1.0, 2.0 * alpha, alpha * alpha])
}

/// Symmetric saturation; a level of 0 disables it.
pub fn saturate(value: f64, level: f64) -> f64 {
    if level > 0.0 {
        value.clamp(-level, level)
    } else {
        value
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Complex;

    #[test]
    fn feedforward_is_the_leaky_double_integrator_form() {
        let (alpha, c1, k1) = (TWO_PI * 0.209, 92.3824, 2500.0);
        let ss = disturbance_feedforward(alpha, c1, k1).unwrap().to_state_space().unwrap();
        for f in [0.01, 0.45, 10.0] {
            let s = Complex::new(0.0, TWO_PI * f);
            let expected = -(Complex::new(c1, 0.0) + k1 / (s + alpha)) / (s + alpha);
            let got = ss.frequency_response(TWO_PI * f).unwrap()[(0, 0)];
            assert!((got - expected).norm() < 1e-12 * expected.norm());
        }
    }

    #[test]
    fn saturation_zero_disables() {
        assert_eq!(saturate(5.0, 3.0), 3.0);
        assert_eq!(saturate(-5.0, 3.0), -3.0);
        assert_eq!(saturate(5.0, 0.0), 5.0);
    }
}
