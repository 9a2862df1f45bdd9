//! The shape shared by the random and harmonic sources: no dynamics, an output that is a pure
//! function of the parameters and the time, so that it does not depend on the communication
//! steps and a snapshot holds nothing but the variable values.

use crate::model::{Model, ModelError, Values};

pub trait SourceModel: Send {
    /// Checks the parameters and prepares the generator.
    fn configure(&mut self, values: &Values) -> Result<(), ModelError>;
    /// Writes the outputs at `time`.
    fn publish(&self, time: f64, values: &mut Values);
}

pub struct Source<S>(pub S);

impl<S: SourceModel + 'static> Source<S> {
    pub fn boxed(source: S) -> Box<dyn Model> {
        Box::new(Source(source))
    }
}

impl<S: SourceModel> Model for Source<S> {
    fn initialize(&mut self, values: &mut Values, start_time: f64) -> Result<(), ModelError> {
        self.0.configure(values)?;
        self.0.publish(start_time, values);
        Ok(())
    }

    fn update_outputs(&mut self, values: &mut Values, time: f64) -> Result<(), ModelError> {
        self.0.publish(time, values);
        Ok(())
    }

    fn do_step(&mut self, values: &mut Values, time: f64, step: f64) -> Result<(), ModelError> {
        self.0.publish(time + step, values);
        Ok(())
    }

    fn save_state(&self) -> Vec<f64> {
        Vec::new()
    }

    fn restore_state(&mut self, state: &[f64]) -> Result<(), ModelError> {
        crate::model::restore_into(&mut [], state)
    }
}
