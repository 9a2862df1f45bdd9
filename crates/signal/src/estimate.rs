//! Frequency responses estimated from time histories, as MATLAB's tfestimate does it (the
//! study's settings, docs/models.md 3.4): Welch's averaged modified periodogram with a symmetric Hann
//! window, 50 % overlap, no detrending, and the H1 estimator H = P_xy / P_xx.

use nalgebra::Complex;
use rustfft::FftPlanner;

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EstimateError {
    #[error("input and output have {0} and {1} samples; they must be equally long")]
    Lengths(usize, usize),
    #[error("{samples} samples are fewer than one segment of {segment}")]
    TooShort { samples: usize, segment: usize },
    #[error("the segment length must be at least 2, got {0}")]
    Segment(usize),
    #[error("the sampling frequency {0} Hz must be positive and finite")]
    SamplingFrequency(f64),
    #[error("sample {0} is not finite")]
    NonFinite(usize),
    /// H1 divides by the input's power: where it has none, the response is undefined.
    #[error(
        "the input has no power at {0} Hz (is its column all zeros, or constant?), so the response there is undefined"
    )]
    NoInputPower(f64),
}

/// An estimated frequency response on the one-sided grid k fs / segment.
#[derive(Debug, Clone, PartialEq)]
pub struct FrequencyResponseEstimate {
    pub frequency: Vec<f64>,
    /// H1 = P_xy / P_xx.
    pub response: Vec<Complex<f64>>,
    /// Magnitude-squared coherence |P_xy|^2 / (P_xx P_yy).
    pub coherence: Vec<f64>,
    /// Number of averaged segments.
    pub segments: usize,
}

/// The settings of the study: 8192-point segments at 100 Hz.
pub const STUDY_SEGMENT: usize = 8192;
pub const STUDY_SAMPLING_FREQUENCY: f64 = 100.0;

/// H1 estimate of the response from `input` to `output` sampled at `fs` Hz.
pub fn tfestimate(
    input: &[f64],
    output: &[f64],
    fs: f64,
    segment: usize,
) -> Result<FrequencyResponseEstimate, EstimateError> {
    if input.len() != output.len() {
        return Err(EstimateError::Lengths(input.len(), output.len()));
    }
    if segment < 2 {
        return Err(EstimateError::Segment(segment));
    }
    if !(fs > 0.0 && fs.is_finite()) {
        return Err(EstimateError::SamplingFrequency(fs));
    }
    if input.len() < segment {
        return Err(EstimateError::TooShort { samples: input.len(), segment });
    }
    if let Some(k) = input.iter().chain(output).position(|v| !v.is_finite()) {
        return Err(EstimateError::NonFinite(k % input.len()));
    }
    // MATLAB's hann(N): symmetric, zero at both ends.
    let window: Vec<f64> = (0..segment)
        .map(|n| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * n as f64 / (segment - 1) as f64).cos())
        .collect();
    let hop = segment - segment / 2;
    let count = (input.len() - segment) / hop + 1;
    let bins = segment / 2 + 1;
    let fft = FftPlanner::new().plan_fft_forward(segment);
    let (mut pxx, mut pyy) = (vec![0.0; bins], vec![0.0; bins]);
    let mut pxy = vec![Complex::new(0.0, 0.0); bins];
    let mut x_buffer = vec![Complex::new(0.0, 0.0); segment];
    let mut y_buffer = vec![Complex::new(0.0, 0.0); segment];
    for s in 0..count {
        let start = s * hop;
        for n in 0..segment {
            x_buffer[n] = Complex::new(input[start + n] * window[n], 0.0);
            y_buffer[n] = Complex::new(output[start + n] * window[n], 0.0);
        }
        fft.process(&mut x_buffer);
        fft.process(&mut y_buffer);
        for k in 0..bins {
            pxx[k] += x_buffer[k].norm_sqr();
            pyy[k] += y_buffer[k].norm_sqr();
            pxy[k] += x_buffer[k].conj() * y_buffer[k];
        }
    }
    let frequency: Vec<f64> = (0..bins).map(|k| k as f64 * fs / segment as f64).collect();
    if let Some(k) = pxx.iter().position(|&p| p == 0.0) {
        return Err(EstimateError::NoInputPower(frequency[k]));
    }
    // The common scaling of the densities cancels in both ratios. Where the output has no
    // power, nothing of it follows the input: coherence 0.
    Ok(FrequencyResponseEstimate {
        response: pxy.iter().zip(&pxx).map(|(xy, xx)| xy / *xx).collect(),
        coherence: (0..bins).map(|k| if pyy[k] == 0.0 { 0.0 } else { pxy[k].norm_sqr() / (pxx[k] * pyy[k]) }).collect(),
        frequency,
        segments: count,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// y[n] = 0.5 x[n - 1]: |H| = 0.5 at every frequency, coherence 1.
    #[test]
    fn a_delayed_gain_is_recovered() {
        let x: Vec<f64> = (0..40_000u64).map(|n| crate::noise::SampleStream::new(1).gaussian(n as i64)).collect();
        let mut y = vec![0.0; x.len()];
        for n in 1..x.len() {
            y[n] = 0.5 * x[n - 1];
        }
        let e = tfestimate(&x, &y, 100.0, 1024).unwrap();
        for k in 1..500 {
            assert!((e.response[k].norm() - 0.5).abs() < 0.02, "{k}");
            assert!(e.coherence[k] > 0.99);
        }
        assert!(tfestimate(&x, &y[1..], 100.0, 1024).is_err());
        assert!(tfestimate(&x[..10], &y[..10], 100.0, 1024).is_err());
    }
}
