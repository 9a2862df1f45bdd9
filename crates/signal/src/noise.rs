//! Reproducible random samples for the excitation sources and the sensor noise.
//!
//! Sample n of a stream is a pure function of (seed, n): SplitMix64's output function applied
//! to the counter key + n gamma (Steele, Lea, Flood, "Fast splittable pseudorandom number
//! generators", OOPSLA 2014). So a source held over its own sample time gives the same value at
//! a time t whatever communication steps led there, and a snapshot needs no generator state.

const GAMMA: u64 = 0x9e37_79b9_7f4a_7c15;

fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// A stream of independent samples selected by a seed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SampleStream {
    key: u64,
}

impl SampleStream {
    /// The stream of `seed`. Sample n depends on the seed and n alone, so any sample can be
    /// drawn in any order:
    ///
    /// ```
    /// use mvms_signal::noise::SampleStream;
    /// let stream = SampleStream::new(7);
    /// let late_first = stream.gaussian(1_000_000);
    /// let _ = (0..10).map(|n| stream.gaussian(n)).sum::<f64>();
    /// assert_eq!(stream.gaussian(1_000_000).to_bits(), late_first.to_bits());
    /// assert!((0.0..1.0).contains(&SampleStream::new(8).uniform(3)));
    /// ```
    pub fn new(seed: i64) -> Self {
        // Scramble the seed so that neighbouring seeds start far apart in the sequence.
        SampleStream { key: mix((seed as u64).wrapping_mul(GAMMA).wrapping_add(0x5851_f42d_4c95_7f2d)) }
    }

    fn bits(&self, counter: u64) -> u64 {
        mix(self.key.wrapping_add(counter.wrapping_add(1).wrapping_mul(GAMMA)))
    }

    /// Sample n, uniform in [0, 1), with 53 random bits.
    pub fn uniform(&self, n: i64) -> f64 {
        (self.bits(2 * n as u64) >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Sample n, standard normal (Box-Muller on two uniforms of the stream).
    pub fn gaussian(&self, n: i64) -> f64 {
        let u1 = (self.bits(2 * n as u64) >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
        let u2 = (self.bits(2 * n as u64 + 1) >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
        // 1 - u1 lies in (0, 1], so the logarithm is finite.
        (-2.0 * (1.0 - u1).ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }
}

/// The index of the sample held at time `t` for a sample time `period`: floor(t / period),
/// except that a time within rounding of a sample instant counts as that instant (a master's
/// accumulated clock reaches 0.03 as 0.029999999999999999).
pub fn sample_index(t: f64, period: f64) -> i64 {
    let x = t / period;
    let nearest = x.round();
    if (x - nearest).abs() <= 1e-9 * nearest.abs().max(1.0) {
        nearest as i64
    } else {
        x.floor() as i64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_and_gaussian_moments() {
        let s = SampleStream::new(42);
        let n = 200_000;
        let u: Vec<f64> = (0..n).map(|k| s.uniform(k)).collect();
        let mean = u.iter().sum::<f64>() / n as f64;
        let var = u.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!((mean - 0.5).abs() < 0.005 && (var - 1.0 / 12.0).abs() < 0.002);
        let g: Vec<f64> = (0..n).map(|k| s.gaussian(k)).collect();
        let mean = g.iter().sum::<f64>() / n as f64;
        let var = g.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        let kurt = g.iter().map(|x| (x - mean).powi(4)).sum::<f64>() / n as f64 / var.powi(2);
        assert!(mean.abs() < 0.01 && (var - 1.0).abs() < 0.01 && (kurt - 3.0).abs() < 0.05);
    }

    #[test]
    fn sample_index_tolerates_clock_rounding() {
        let mut t = 0.0;
        for k in 0..1000 {
            assert_eq!(sample_index(t, 0.01), k / 10);
            t += 0.001;
        }
        assert_eq!(sample_index(0.0149, 0.01), 1);
        assert_eq!(sample_index(-0.005, 0.01), -1);
    }
}
