//! The co-simulation algorithms behind one interface (docs/simulate.md): how one communication
//! step is taken, and what follows its recording. `Simulation::run_serial` drives each the
//! same way: step to point k, record point k, then `after_recording`. Jacobi alone also runs on
//! several threads (`Simulation::run_lanes`, parallel.rs), since its components step
//! independently.

use super::{Algorithm, CosimError, Simulation};

pub(crate) trait Stepping {
    /// Steps every component from point k - 1 to point k. With `costs`, the wall time of each
    /// component's step is added to its entry (the calibration of parallel.rs).
    fn step(&self, simulation: &mut Simulation, k: u64, costs: Option<&mut [f64]>) -> Result<(), CosimError>;

    /// What follows the recording of point k.
    fn after_recording(&self, simulation: &mut Simulation, k: u64) -> Result<(), CosimError>;
}

/// libcosim's fixed-step order: every component steps from the same instant with the inputs of
/// the last communication point; after the recording, every connection transfers.
struct Jacobi;

/// The components step one after the other in the graph's order, each one's new outputs
/// passed on at once, so that the next steps with them.
struct GaussSeidel;

impl Algorithm {
    pub(crate) fn stepping(self) -> &'static dyn Stepping {
        match self {
            Algorithm::Jacobi => &Jacobi,
            Algorithm::GaussSeidel => &GaussSeidel,
        }
    }
}

impl Stepping for Jacobi {
    fn step(&self, simulation: &mut Simulation, k: u64, mut costs: Option<&mut [f64]>) -> Result<(), CosimError> {
        let (time, step) = (simulation.time(k - 1), simulation.step_size());
        for (c, instance) in simulation.instances.iter_mut().enumerate() {
            let started = costs.is_some().then(std::time::Instant::now);
            instance.do_step(time, step)?;
            if let (Some(costs), Some(started)) = (costs.as_deref_mut(), started) {
                costs[c] += started.elapsed().as_secs_f64();
            }
        }
        Ok(())
    }

    fn after_recording(&self, simulation: &mut Simulation, k: u64) -> Result<(), CosimError> {
        simulation.transfer(Some(simulation.time(k)))
    }
}

impl Stepping for GaussSeidel {
    fn step(&self, simulation: &mut Simulation, k: u64, _costs: Option<&mut [f64]>) -> Result<(), CosimError> {
        let (time, step, reached) = (simulation.time(k - 1), simulation.step_size(), simulation.time(k));
        for i in 0..simulation.order.len() {
            let c = simulation.order[i];
            simulation.instances[c].do_step(time, step)?;
            simulation.read_outputs(c, Some(reached))?;
            for j in 0..simulation.routes_from[c].len() {
                simulation.route(simulation.routes_from[c][j]);
            }
            for j in 0..simulation.targets_of[c].len() {
                let target = simulation.targets_of[c][j];
                simulation.inputs[target].write(&mut simulation.instances[target])?;
            }
        }
        Ok(())
    }

    fn after_recording(&self, _simulation: &mut Simulation, _k: u64) -> Result<(), CosimError> {
        Ok(())
    }
}
