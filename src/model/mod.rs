//! The contract between the FMI plumbing and the physics.
//!
//! A model declares its variables once (with [`variables!`](crate::variables), see declare.rs),
//! and everything else is derived from that table: the value store the plumbing keeps, the
//! checks on every get/set, and the modelDescription.xml. Models never see an FMI C type; the
//! plumbing never names a physical quantity.

mod declare;
mod variable;

pub use variable::{
    Causality, DeclarationError, DeclarationProblem, EnumerationType, Kind, Unit, ValueProblem, ValueRefused,
    Variability, Variable, VariableTable,
};

use std::path::Path;

/// Everything the plumbing, the XML writer and the packager need to know about one FMU.
pub struct ModelSpec {
    /// The FMI model identifier: the FMU's file name and its binary's name.
    pub identifier: &'static str,
    pub description: &'static str,
    /// The variable table; a function so that each instance owns its copy.
    pub variables: fn() -> VariableTable,
    /// Creates a model instance; called by fmi2Instantiate with the FMU's resources folder.
    pub create: fn(Resources) -> Result<Box<dyn Model>, ModelError>,
    /// Stop time of the DefaultExperiment, s (the step is always 1e-4 s).
    pub default_stop_time: f64,
    /// Files under `data/` that the packager copies into the FMU's resources/ folder and that
    /// take part in the GUID.
    pub resource_files: &'static [&'static str],
}

/// A value reference: the index of a variable in its model's table (dense, from 0).
pub type ValueReference = u32;

/// Why a model refused a request. The message is shown to the user through the importer's
/// logger, so it names the variable and the value at fault.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// A parameter value that the physics cannot accept (negative mass, zero stiffness, ...).
    #[error("invalid parameter {name} = {value:?}: {reason}")]
    InvalidParameter { name: &'static str, value: f64, reason: &'static str },
    /// Parameter values that do not fit together, or a model built from them that cannot be
    /// used; the message names the parameters.
    #[error("invalid configuration: {0}")]
    Configuration(String),
    /// A resource file is missing, unreadable or malformed.
    #[error("resource {path}: {reason}")]
    Resource { path: String, reason: String },
    /// The numerics failed (a matrix exponential that is not finite, a singular system, ...).
    #[error("numerical failure: {0}")]
    Numerical(String),
    /// A snapshot blob does not fit this model.
    #[error("state does not fit this model: {0}")]
    BadState(String),
}

/// The values of all variables of one instance, indexed by value reference.
///
/// Every kind is stored as `f64`: a 32-bit integer, an enumeration item and a boolean are
/// represented exactly, which keeps snapshots a single flat array that serialises bit for bit.
#[derive(Debug, Clone, PartialEq)]
pub struct Values(Vec<f64>);

impl Values {
    /// The start values of a variable table.
    pub fn from_start(table: &VariableTable) -> Self {
        Values(table.variables().iter().map(|v| v.start.unwrap_or(0.0)).collect())
    }

    pub fn from_vec(values: Vec<f64>) -> Self {
        Values(values)
    }

    #[inline]
    pub fn get(&self, vr: ValueReference) -> f64 {
        self.0[vr as usize]
    }

    #[inline]
    pub fn set(&mut self, vr: ValueReference, value: f64) {
        self.0[vr as usize] = value;
    }

    /// An integer or enumeration variable.
    #[inline]
    pub fn get_int(&self, vr: ValueReference) -> i32 {
        self.0[vr as usize] as i32
    }

    pub fn as_slice(&self) -> &[f64] {
        &self.0
    }

    /// Copies `other` into these values without allocating (both hold the same table).
    pub fn copy_from(&mut self, other: &Values) {
        self.0.clone_from(&other.0);
    }

    pub fn len(&self) -> usize {
        self.0.len()
    }

    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

/// A choice among numbered items (declared with [`choice!`](crate::choice)), read from an
/// Integer variable by [`Values::choice`].
pub trait Choice: Sized + Copy {
    /// The variant numbered `number`, if there is one.
    fn from_number(number: i32) -> Option<Self>;
}

impl Values {
    /// The choice held by the variable `vr`. Every value that enters an instance is checked
    /// against the variable's items first ([`Variable::check`]), so a number that is no
    /// variant means a table that declares other items than the enum: a configuration error
    /// that names the number.
    pub fn choice<C: Choice>(&self, vr: ValueReference) -> Result<C, ModelError> {
        let number = self.get_int(vr);
        C::from_number(number).ok_or_else(|| {
            ModelError::Configuration(format!(
                "value reference {vr} holds {number}, which is not an item of {}",
                std::any::type_name::<C>().rsplit("::").next().unwrap_or("the choice")
            ))
        })
    }
}

/// Where a model finds its data: the unpacked FMU's resources/ folder, when the importer gave one.
#[derive(Debug, Clone, Copy)]
pub struct Resources<'a>(pub Option<&'a Path>);

/// The behaviour of one FMU, free of FMI types.
///
/// The plumbing calls, in order: [`Model::initialize`] when the importer leaves initialisation
/// mode (and again whenever the initial outputs are asked for after a parameter changed), then
/// any number of [`Model::update_outputs`] and [`Model::do_step`]. All of them read parameters
/// and inputs from, and write outputs to, the instance's [`Values`].
pub trait Model: Send {
    /// Check the parameters and build everything the stepping needs (discretisation,
    /// random generators). Resets the internal state to its initial value. On error nothing
    /// the model had before is lost: the plumbing may call it again with corrected values.
    /// `start_time` is the time of the first communication point.
    fn initialize(&mut self, values: &mut Values, start_time: f64) -> Result<(), ModelError>;

    /// Recompute the outputs at `time` from the current internal state and the current inputs
    /// (direct feedthrough). Called before outputs are read after an input changed.
    fn update_outputs(&mut self, values: &mut Values, time: f64) -> Result<(), ModelError>;

    /// Advance the internal state from `time` to `time + step` with the inputs held
    /// (zero-order hold), then update the outputs. On error the state is left as before.
    fn do_step(&mut self, values: &mut Values, time: f64, step: f64) -> Result<(), ModelError>;

    /// The internal state (continuous states, held samples, random generator state), as a flat
    /// array that [`Model::restore_state`] takes back bit for bit.
    fn save_state(&self) -> Vec<f64>;

    /// Restore what [`Model::save_state`] returned; called after [`Model::initialize`] with the
    /// same parameter values.
    fn restore_state(&mut self, state: &[f64]) -> Result<(), ModelError>;

    /// [`Model::save_state`] into `target`, reusing its allocation: the plumbing keeps the
    /// state before every step, to fall back to when the step ends in a value that is not
    /// finite.
    fn save_state_into(&self, target: &mut Vec<f64>) {
        *target = self.save_state();
    }

    /// Whether every number of the internal state is finite.
    fn state_is_finite(&self) -> bool {
        self.save_state().iter().all(|x| x.is_finite())
    }

    /// Start values that the model's data bring (a plant file's defaults), applied over the
    /// variable table's when the instance is created or reset.
    fn start_values(&self, _values: &mut Values) {}

    /// The outputs the importer reads (value references). A model may then form only these at
    /// [`Model::do_step`], leaving the others at older values, and answers whether it does; it
    /// keeps the choice across [`Model::initialize`]. [`Model::update_outputs`] still forms
    /// every output, with the same bits a step gives the ones it forms. The plant's step in
    /// the six-DoF loops is mostly its outputs, of which the loops read a third (docs/simulate.md,
    /// "Where the time goes").
    fn focus_outputs(&mut self, _outputs: &[ValueReference]) -> bool {
        false
    }
}

/// A parameter that must be positive and finite (validate.rs), as a model error.
pub fn require_positive(name: &'static str, value: f64) -> Result<f64, ModelError> {
    Ok(crate::validate::positive(name, value)?)
}

/// A parameter that must be zero or positive and finite (validate.rs), as a model error.
pub fn require_non_negative(name: &'static str, value: f64) -> Result<f64, ModelError> {
    Ok(crate::validate::non_negative(name, value)?)
}

/// A number refused by validate.rs is an invalid parameter that names it.
impl From<crate::validate::InvalidValue> for ModelError {
    fn from(e: crate::validate::InvalidValue) -> Self {
        ModelError::InvalidParameter { name: e.name, value: e.value, reason: e.requirement.text() }
    }
}

/// Copies a saved state back into a fixed-size slot, refusing one of the wrong length.
pub fn restore_into(target: &mut [f64], state: &[f64]) -> Result<(), ModelError> {
    if target.len() != state.len() {
        return Err(ModelError::BadState(format!(
            "expected {} internal state values, got {}",
            target.len(),
            state.len()
        )));
    }
    target.copy_from_slice(state);
    Ok(())
}
