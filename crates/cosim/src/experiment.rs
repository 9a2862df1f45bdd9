//! The experiment of a run: its start, step and number of steps, counted in integer
//! nanoseconds as libcosim counts them, so that the instants handed to the FMUs are libcosim's
//! to the bit (docs/simulate.md).

use super::{CosimError, Options, System};

pub(crate) const NANOSECONDS: f64 = 1e9;

fn seconds_to_ns(what: &str, seconds: f64) -> Result<i64, CosimError> {
    let ns = (seconds * NANOSECONDS).round();
    if !seconds.is_finite() || ns.abs() > 9.0e18 {
        return Err(CosimError::Wiring(format!("{what} = {seconds} s is not a time this master counts")));
    }
    Ok(ns as i64)
}

/// Start, step and number of steps, in libcosim's integer nanoseconds.
pub struct Experiment {
    pub(crate) start: f64,
    pub(crate) start_ns: i64,
    pub(crate) step_ns: i64,
    pub(crate) steps: u64,
}

impl Experiment {
    pub(crate) fn of(system: &System, options: &Options) -> Result<Experiment, CosimError> {
        let structure = &system.structure;
        let start = options.start.or(structure.start_time).unwrap_or(0.0);
        let stop = options.stop.or(structure.stop_time).ok_or_else(|| {
            CosimError::Wiring(format!(
                "{}: no stop time (the SSD's DefaultExperiment gives none); give --stop",
                system.path.display()
            ))
        })?;
        let step = options.step.or(structure.step_size).ok_or_else(|| {
            CosimError::Wiring(format!(
                "{}: no step size (the SSD has no FixedStepAlgorithm annotation); give --step",
                system.path.display()
            ))
        })?;
        let (start_ns, step_ns, steps) = Experiment::count(start, stop, step)?;
        Ok(Experiment { start, start_ns, step_ns, steps })
    }

    /// The start and the step in nanoseconds, and the number of steps from start to stop, as
    /// the master counts them (what a campaign's check asks too).
    pub fn count(start: f64, stop: f64, step: f64) -> Result<(i64, i64, u64), CosimError> {
        let (start_ns, stop_ns, step_ns) =
            (seconds_to_ns("start", start)?, seconds_to_ns("stop", stop)?, seconds_to_ns("step", step)?);
        if step_ns <= 0 {
            return Err(CosimError::Wiring(format!("the step {step} s is not a positive number of nanoseconds")));
        }
        if stop_ns < start_ns {
            return Err(CosimError::Wiring(format!("the stop time {stop} s is before the start {start} s")));
        }
        if (stop_ns - start_ns) % step_ns != 0 {
            return Err(CosimError::Wiring(format!(
                "from {start} s to {stop} s is not a whole number of steps of {step} s"
            )));
        }
        Ok((start_ns, step_ns, ((stop_ns - start_ns) / step_ns) as u64))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_are_counted_in_whole_nanoseconds() {
        assert_eq!(Experiment::count(0.0, 1.0, 1e-3).unwrap(), (0, 1_000_000, 1000));
        // 0.1 + 0.2 is not 0.3 in binary; in nanoseconds it is 300_000_000.
        assert_eq!(Experiment::count(0.1, 0.1 + 0.2 + 0.3, 0.1).unwrap(), (100_000_000, 100_000_000, 5));
        assert_eq!(Experiment::count(2.0, 2.0, 1e-4).unwrap().2, 0);
    }

    #[test]
    fn an_experiment_that_is_no_whole_number_of_steps_is_refused_by_its_numbers() {
        let refused = |start, stop, step| Experiment::count(start, stop, step).unwrap_err().to_string();
        assert!(refused(0.0, 1.0, 0.3).contains("from 0 s to 1 s is not a whole number of steps of 0.3 s"));
        assert!(refused(1.0, 0.5, 0.1).contains("the stop time 0.5 s is before the start 1 s"));
        assert!(refused(0.0, 1.0, 0.0).contains("the step 0 s is not a positive number of nanoseconds"));
        assert!(refused(0.0, 1.0, 1e-12).contains("not a positive number of nanoseconds"));
        assert!(refused(0.0, f64::INFINITY, 0.1).contains("stop = inf s is not a time this master counts"));
        assert!(refused(0.0, 1e10, 0.1).contains("stop = 10000000000 s is not a time this master counts"));
    }
}
