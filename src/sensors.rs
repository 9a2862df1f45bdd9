//! Sensor models of docs/models.md 1 as linear systems.

use nalgebra::DMatrix;

use crate::lti::{LtiError, StateSpace, TransferFunction};

const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

/// 2 pi f for a corner frequency `f` in Hz, which must be positive.
fn corner(name: &'static str, f: f64) -> Result<f64, LtiError> {
    Ok(TWO_PI * crate::validate::positive(name, f)?)
}

/// The band-pass's corners a = 2 pi f_low below b = 2 pi f_high, rad/s.
fn band(f_low: f64, f_high: f64) -> Result<(f64, f64), LtiError> {
    let (a, b) = (corner("f_low", f_low)?, corner("f_high", f_high)?);
    if a >= b {
        return Err(LtiError::TransferFunction(format!("f_low = {f_low} Hz must be below f_high = {f_high} Hz")));
    }
    Ok((a, b))
}

/// The seismometer (Guralp CMG-3T) as the band-pass H(s) = s/(s+a) b/(s+b) on acceleration
/// [3.38], a = 2 pi f_low, b = 2 pi f_high. Outputs: [band-passed acceleration, band-passed
/// velocity], the velocity being H(s)/s times the acceleration (what the instrument's
/// velocity output measures).
pub fn seismometer(f_low: f64, f_high: f64) -> Result<StateSpace, LtiError> {
    let (a, b) = band(f_low, f_high)?;
    // Velocity: G(s) = b / ((s + a)(s + b)); acceleration: s G(s), whose realisation shares
    // the states: C_acc = C A, D_acc = C B.
    let velocity = TransferFunction::new(vec![b], vec![1.0, a + b, a * b])?.to_state_space()?;
    let c_acc = velocity.c() * velocity.a();
    let d_acc = velocity.c() * velocity.b();
    let mut c = DMatrix::zeros(2, 2);
    c.row_mut(0).copy_from(&c_acc.row(0));
    c.row_mut(1).copy_from(&velocity.c().row(0));
    let mut d = DMatrix::zeros(2, 1);
    d[(0, 0)] = d_acc[(0, 0)];
    StateSpace::new(velocity.a().clone(), velocity.b().clone(), c, d)
}

/// The seismometer's band-pass H(s) = s/(s+a) b/(s+b) [3.38] as a transfer function from the
/// velocity to the band-passed velocity (what the voltage output is, over the sensitivity):
/// b s / ((s + a)(s + b)), strictly proper.
pub fn seismometer_on_velocity(f_low: f64, f_high: f64) -> Result<TransferFunction, LtiError> {
    let (a, b) = band(f_low, f_high)?;
    TransferFunction::new(vec![b, 0.0], vec![1.0, a + b, a * b])
}

/// The low-pass w^4 / (s + w)^4, w = 2 pi `corner`, behind the estimate's differentiations
/// (docs/models.md 4.2); its phase at f is 4 atan(f / corner). Four poles, not two, so that
/// the estimates keep a relative degree of two: an FMU's inputs are held over each step, and
/// a filter with a direct term (or one of relative degree one) differentiates the staircase's
/// jumps and reads a 1 Hz sine 1.9 times too large at a 1e-4 s step.
fn estimate_low_pass(corner_hz: f64) -> Result<(f64, Vec<f64>), LtiError> {
    let w = corner("f_estimate", corner_hz)?;
    let w2 = w * w;
    Ok((w2 * w2, vec![1.0, 4.0 * w, 6.0 * w2, 4.0 * w2 * w, w2 * w2]))
}

/// The acceleration a seismometer reads, from its voltage over the sensitivity: the inverse
/// of its band-pass on the velocity times s, (s + a)(s + b) / b [3.38], behind the
/// estimate's low-pass (docs/models.md 4.2).
pub fn acceleration_from_seismometer(f_low: f64, f_high: f64, corner_hz: f64) -> Result<TransferFunction, LtiError> {
    let (a, b) = band(f_low, f_high)?;
    let (gain, den) = estimate_low_pass(corner_hz)?;
    TransferFunction::new(vec![gain / b, gain * (a + b) / b, gain * a], den)
}

/// The second derivative of a measured displacement behind the estimate's low-pass:
/// w^4 s^2 / (s + w)^4 (docs/models.md 4.2).
pub fn acceleration_from_displacement(corner_hz: f64) -> Result<TransferFunction, LtiError> {
    let (gain, den) = estimate_low_pass(corner_hz)?;
    TransferFunction::new(vec![gain, 0.0, 0.0], den)
}

/// The fitted wrench estimate's view of a seismometer (docs/models.md 4.3), from its voltage
/// over the sensitivity: outputs [acceleration, velocity], both behind the estimate's
/// low-pass. The acceleration is [`acceleration_from_seismometer`]; the velocity undoes the
/// band-pass down to a high-pass at `f_velocity` instead of at 0 Hz, (s + a)(s + b) / (b (s + c)),
/// c = 2 pi f_velocity, because undoing it at 0 Hz would integrate the voltage's offset and
/// drift without bound. Velocity over true velocity is s / (s + c) times the low-pass.
pub fn seismometer_estimates(f_low: f64, f_high: f64, f_velocity: f64, corner_hz: f64) -> Result<StateSpace, LtiError> {
    let (a, b) = band(f_low, f_high)?;
    let c = corner("f_velocity", f_velocity)?;
    let (gain, low_pass) = estimate_low_pass(corner_hz)?;
    let g = gain / b;
    // Over the common denominator (s + w)^4 (s + c).
    let denominator = multiply(&low_pass, &[1.0, c]);
    let band_undone = [g, g * (a + b), g * a * b];
    TransferFunction::bank(&[multiply(&band_undone, &[1.0, c]), band_undone.to_vec()], denominator)
}

/// The fitted wrench estimate's view of an interferometer (docs/models.md 4.3): outputs
/// [d, d', d''], each behind the estimate's low-pass w^4 / (s + w)^4, in four shared states.
pub fn displacement_estimates(corner_hz: f64) -> Result<StateSpace, LtiError> {
    let (gain, low_pass) = estimate_low_pass(corner_hz)?;
    TransferFunction::bank(&[vec![gain], vec![gain, 0.0], vec![gain, 0.0, 0.0]], low_pass)
}

/// The estimate's low-pass w^4 / (s + w)^4 alone, for the forces the fitted estimate reads
/// (docs/models.md 4.3): they balance the motions' terms, which pass it, and must stay in
/// phase with them (at 8.8 Hz the low-pass turns a term by 4 degrees, enough to let the
/// rocking moment into the lateral forces at -29 dB where the two cancel).
pub fn estimate_low_pass_filter(corner_hz: f64) -> Result<StateSpace, LtiError> {
    let (gain, low_pass) = estimate_low_pass(corner_hz)?;
    TransferFunction::new(vec![gain], low_pass)?.to_state_space()
}

/// The product of two polynomials in descending powers.
fn multiply(p: &[f64], q: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; p.len() + q.len() - 1];
    for (i, x) in p.iter().enumerate() {
        for (j, y) in q.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
    out
}

/// The interferometer's high-pass H_int(s) = s / (s + h), h = 2 pi f_high_pass [3.74].
pub fn interferometer(f_high_pass: f64) -> Result<StateSpace, LtiError> {
    let h = corner("f_high_pass", f_high_pass)?;
    TransferFunction::new(vec![1.0, 0.0], vec![1.0, h])?.to_state_space()
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Complex;

    /// The banks read what their single filters read: behind a seismometer, acceleration as
    /// the low-pass and velocity as s / (s + c) times it; behind an interferometer, d, d' and
    /// d'' as the low-pass times 1, s and s^2.
    #[test]
    fn the_estimate_banks_undo_their_sensors() {
        let (a, b, c, w) = (TWO_PI * 0.01, TWO_PI * 100.0, TWO_PI * 0.001, TWO_PI * 500.0);
        let seismometer = seismometer_estimates(0.01, 100.0, 0.001, 500.0).unwrap();
        let interferometer = displacement_estimates(500.0).unwrap();
        assert_eq!((seismometer.states(), seismometer.outputs()), (5, 2));
        assert_eq!((interferometer.states(), interferometer.outputs()), (4, 3));
        for f in [0.03, 1.0, 10.0, 100.0] {
            let s = Complex::new(0.0, TWO_PI * f);
            let low_pass = (w / (s + w)).powi(4);
            let sensor = b * s / ((s + a) * (s + b)); // band-passed velocity per velocity
            let read = seismometer.frequency_response(TWO_PI * f).unwrap();
            let expected = [low_pass * s, low_pass * s / (s + c)];
            for (o, e) in expected.iter().enumerate() {
                let got = read[(o, 0)] * sensor;
                assert!((got - e).norm() < 1e-7 * e.norm(), "{f} Hz, output {o}: {got} against {e}");
            }
            let read = interferometer.frequency_response(TWO_PI * f).unwrap();
            for (o, e) in [low_pass, low_pass * s, low_pass * s * s].iter().enumerate() {
                assert!(
                    (read[(o, 0)] - e).norm() < 1e-7 * e.norm(),
                    "{f} Hz, output {o}: {} against {e}",
                    read[(o, 0)]
                );
            }
        }
    }

    /// Behind the seismometer, the estimate reads the acceleration back: H(s)/s times the
    /// estimate is the low-pass alone, at every frequency.
    #[test]
    fn the_acceleration_estimates_undo_their_sensors() {
        let (a, b, w) = (TWO_PI * 0.01, TWO_PI * 100.0, TWO_PI * 500.0);
        let seismometer = acceleration_from_seismometer(0.01, 100.0, 500.0).unwrap().to_state_space().unwrap();
        let displacement = acceleration_from_displacement(500.0).unwrap().to_state_space().unwrap();
        // From 0.03 Hz: below, evaluating s^2 w^2 / (s + w)^2 loses (w / 2 pi f)^2 eps to rounding.
        for f in [0.03, 1.0, 10.0, 100.0, 1000.0] {
            let s = Complex::new(0.0, TWO_PI * f);
            let low_pass = (w / (s + w)).powi(4);
            // The sensor: band-passed velocity per acceleration, H(s) / s.
            let sensor = b / ((s + a) * (s + b));
            let read = seismometer.frequency_response(TWO_PI * f).unwrap()[(0, 0)] * sensor;
            assert!((read - low_pass).norm() < 1e-7 * low_pass.norm(), "{f}: {read} against {low_pass}");
            let read = displacement.frequency_response(TWO_PI * f).unwrap()[(0, 0)] / (s * s);
            assert!((read - low_pass).norm() < 1e-7 * low_pass.norm(), "{f}: {read} against {low_pass}");
        }
        assert!(acceleration_from_displacement(0.0).is_err());
        assert!(acceleration_from_seismometer(10.0, 1.0, 500.0).is_err());
    }

    #[test]
    fn seismometer_matches_its_transfer_function() {
        let ss = seismometer(0.01, 100.0).unwrap();
        let (a, b) = (TWO_PI * 0.01, TWO_PI * 100.0);
        for f in [0.001, 0.01, 1.0, 100.0, 1000.0] {
            let s = Complex::new(0.0, TWO_PI * f);
            let h = s / (s + a) * b / (s + b);
            let g = ss.frequency_response(TWO_PI * f).unwrap();
            assert!((g[(0, 0)] - h).norm() < 1e-12 * h.norm().max(1e-3), "{f}");
            assert!((g[(1, 0)] - h / s).norm() < 1e-12 * (h / s).norm(), "{f}");
        }
        assert!(seismometer(100.0, 10.0).is_err());
        assert!(seismometer(0.0, 10.0).is_err());
    }
}
