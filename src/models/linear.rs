//! The shape shared by every FMU that is one linear system between its inputs and outputs
//! (filters, sensors, controllers, plants): build the system from the parameters, hold the
//! inputs, advance exactly (dense or modal zero-order hold), publish the outputs.

use crate::lti::{ComponentDecomposition, LtiError, ModalError, StateSpace, Stepper, Stepping};
use crate::model::{Model, ModelError, ValueReference, Values};

/// What a linear FMU adds to its [`LinearBlock`].
pub trait LinearModel: Send {
    /// The continuous system for the current parameter values.
    fn build(&mut self, values: &Values) -> Result<StateSpace, ModelError>;
    /// Writes the held input vector from the FMU's inputs.
    fn hold_inputs(&self, values: &Values, u: &mut [f64]);
    /// Writes the FMU's outputs from the system's outputs `y` at `time`.
    fn publish(&self, y: &[f64], time: f64, values: &mut Values);
    /// How the system is stepped; [`LinearModel::build`] has run with the same values.
    fn stepping(&self, _values: &Values) -> Stepping {
        Stepping::Dense
    }
    /// See [`Model::start_values`].
    fn start_values(&self, _values: &mut Values) {}
    /// Eigen-decompositions the model brings along for the modal form (a plant file's).
    fn stored_decompositions(&self) -> Option<Stored<'_>> {
        None
    }
    /// The system's output that [`LinearModel::publish`] writes, unchanged, to output `vr`;
    /// None where an output is not one of the system's rows as it stands (or the model does
    /// not say). A model that answers for its outputs lets a step form only those read
    /// ([`Model::focus_outputs`]).
    fn output_row(&self, _vr: ValueReference) -> Option<usize> {
        None
    }
}

/// Eigen-decompositions a model brings along, with the file they came from, which a refusal
/// names.
pub struct Stored<'a> {
    pub origin: &'a str,
    pub decompositions: &'a [ComponentDecomposition],
}

/// A [`Model`] made of a [`LinearModel`] and its stepper.
pub struct Linear<M> {
    model: M,
    block: Option<Stepper>,
    /// The system's outputs a step forms, when the importer reads only some.
    focus: Option<Vec<usize>>,
}

impl<M: LinearModel + 'static> Linear<M> {
    pub fn boxed(model: M) -> Box<dyn Model> {
        Box::new(Linear { model, block: None, focus: None })
    }
}

impl<M: LinearModel> Linear<M> {
    /// The model and its block, once initialised.
    fn parts(&mut self) -> Result<(&mut M, &mut Stepper), ModelError> {
        match &mut self.block {
            Some(block) => Ok((&mut self.model, block)),
            None => Err(ModelError::Numerical("the model was not initialised".into())),
        }
    }
}

pub fn configuration(e: LtiError) -> ModelError {
    ModelError::Configuration(e.to_string())
}

impl<M: LinearModel> Model for Linear<M> {
    fn initialize(&mut self, values: &mut Values, start_time: f64) -> Result<(), ModelError> {
        let system = self.model.build(values)?;
        let stepping = self.model.stepping(values);
        let stored = self.model.stored_decompositions();
        let decompositions = stored.as_ref().map_or(&[][..], |s| s.decompositions);
        self.block = Some(Stepper::with_stored(system, stepping, decompositions).map_err(|e| match (e, &stored) {
            // The file the model was given is wrong: no parameter of the user's mends it.
            (e @ ModalError::StoredMismatch { .. }, Some(s)) => {
                ModelError::Resource { path: s.origin.to_string(), reason: e.to_string() }
            }
            (other, _) => ModelError::Configuration(format!("{other} (the dense stepping works for any system)")),
        })?);
        if let Some(block) = &mut self.block {
            block.focus(self.focus.as_deref());
        }
        self.update_outputs(values, start_time)
    }

    fn update_outputs(&mut self, values: &mut Values, time: f64) -> Result<(), ModelError> {
        let (model, block) = self.parts()?;
        model.hold_inputs(values, block.input_mut());
        model.publish(block.update_output(), time, values);
        Ok(())
    }

    fn do_step(&mut self, values: &mut Values, time: f64, step: f64) -> Result<(), ModelError> {
        let (model, block) = self.parts()?;
        model.hold_inputs(values, block.input_mut());
        let y = block.advance(step).map_err(|e| ModelError::Numerical(e.to_string()))?;
        model.publish(y, time + step, values);
        Ok(())
    }

    fn save_state(&self) -> Vec<f64> {
        self.block.as_ref().map(|b| b.state().to_vec()).unwrap_or_default()
    }

    fn start_values(&self, values: &mut Values) {
        self.model.start_values(values)
    }

    fn save_state_into(&self, target: &mut Vec<f64>) {
        target.clear();
        if let Some(block) = &self.block {
            target.extend_from_slice(block.state());
        }
    }

    fn state_is_finite(&self) -> bool {
        // Every step asks this of every state: a fold without an early exit lets the compiler
        // compare four at a time, where `all` tests and branches one by one.
        self.block.as_ref().is_none_or(|b| b.state().iter().fold(true, |finite, x| finite & x.is_finite()))
    }

    fn restore_state(&mut self, state: &[f64]) -> Result<(), ModelError> {
        self.parts()?.1.set_state(state).map_err(|e| ModelError::BadState(e.to_string()))
    }

    fn focus_outputs(&mut self, outputs: &[ValueReference]) -> bool {
        let mut rows: Vec<usize> = outputs.iter().filter_map(|&vr| self.model.output_row(vr)).collect();
        if rows.is_empty() {
            return false;
        }
        rows.sort_unstable();
        rows.dedup();
        if let Some(block) = &mut self.block {
            block.focus(Some(&rows));
        }
        self.focus = Some(rows);
        true
    }
}
