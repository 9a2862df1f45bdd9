//! One FMU instance: the FMI 2.0 Co-Simulation state machine around a [`Model`], the checks
//! on every get/set, and logging through the importer's callback.

use std::ffi::CString;
use std::path::PathBuf;

use super::snapshot::Snapshot;
use super::types::*;
use crate::describe::LOG_CATEGORIES;
use crate::model::{Causality, Kind, Model, ModelSpec, Resources, ValueReference, Values, Variability, VariableTable};

/// Marks memory that holds a live instance, so that a stale or foreign pointer is refused
/// instead of being used (a best effort: the standard gives no way to be certain).
pub const INSTANCE_MAGIC: u64 = 0x4d56_4d53_2d46_4d55;

/// The states of the FMI 2.0 Co-Simulation state machine that this FMU can be in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    Instantiated,
    InitializationMode,
    StepComplete,
    Terminated,
    /// A step failed; only getters, fmi2SetFMUstate, fmi2Reset and fmi2FreeInstance help.
    Error,
    /// A panic was caught inside the instance: nothing but fmi2FreeInstance is safe.
    Fatal,
}

impl Phase {
    pub fn code(self) -> u8 {
        match self {
            Phase::Instantiated => 0,
            Phase::InitializationMode => 1,
            Phase::StepComplete => 2,
            Phase::Terminated => 3,
            Phase::Error => 4,
            Phase::Fatal => 5,
        }
    }

    pub fn from_code(code: u8) -> Option<Phase> {
        [Phase::Instantiated, Phase::InitializationMode, Phase::StepComplete, Phase::Terminated]
            .into_iter()
            .find(|p| p.code() == code)
    }
}

/// A refused call: the status to return and the reason to log.
#[derive(Debug)]
pub struct Refusal {
    pub status: fmi2Status,
    pub message: String,
}

impl Refusal {
    pub fn error(message: impl Into<String>) -> Self {
        Refusal { status: fmi2Error, message: message.into() }
    }
}

pub type CallResult = Result<fmi2Status, Refusal>;

/// The logger callback and the categories the importer asked to see.
pub struct Logger {
    callback: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
    instance_name: CString,
    enabled: [bool; LOG_CATEGORIES.len()],
}

impl Logger {
    pub fn new(callback: fmi2CallbackLogger, environment: fmi2ComponentEnvironment, instance_name: &str, logging_on: bool) -> Self {
        Logger {
            callback,
            environment,
            instance_name: to_c_string(instance_name),
            enabled: [logging_on; LOG_CATEGORIES.len()],
        }
    }

    /// Errors and warnings are always reported, so that a refusal never goes unexplained;
    /// other messages only when the importer switched their category on.
    pub fn log(&self, status: fmi2Status, category: &str, message: &str) {
        let Some(callback) = self.callback else { return };
        let always = matches!(status, fmi2Warning | fmi2Error | fmi2Fatal);
        let wanted = LOG_CATEGORIES
            .iter()
            .position(|(name, _)| *name == category)
            .map(|i| self.enabled[i])
            .unwrap_or(false);
        if !(always || wanted) {
            return;
        }
        // The message is a printf format string for the importer: double every '%'.
        let message = to_c_string(&message.replace('%', "%%"));
        let category = to_c_string(category);
        // SAFETY: the importer gave this callback for exactly this use; the strings outlive
        // the call, and no variadic argument is passed because the format has none.
        unsafe {
            callback(self.environment, self.instance_name.as_ptr(), status, category.as_ptr(), message.as_ptr());
        }
    }

    pub fn status_category(status: fmi2Status) -> &'static str {
        match status {
            fmi2Warning => "logStatusWarning",
            fmi2Fatal => "logStatusFatal",
            _ => "logStatusError",
        }
    }

    /// fmi2SetDebugLogging: no categories means all of them. Nothing changes when a name is
    /// unknown.
    pub fn configure(&mut self, logging_on: bool, categories: &[String]) -> Result<(), Refusal> {
        let mut indices = Vec::with_capacity(categories.len());
        for name in categories {
            match LOG_CATEGORIES.iter().position(|(known, _)| known == name) {
                Some(i) => indices.push(i),
                None => {
                    let known: Vec<&str> = LOG_CATEGORIES.iter().map(|(n, _)| *n).collect();
                    return Err(Refusal::error(format!(
                        "fmi2SetDebugLogging: unknown log category \"{name}\" (known: {})",
                        known.join(", ")
                    )));
                }
            }
        }
        if indices.is_empty() {
            self.enabled = [logging_on; LOG_CATEGORIES.len()];
        } else {
            for i in indices {
                self.enabled[i] = logging_on;
            }
        }
        Ok(())
    }
}

pub fn to_c_string(text: &str) -> CString {
    CString::new(text.replace('\0', " ")).unwrap_or_default()
}

/// One instance of one model.
pub struct Instance {
    magic: u64,
    pub logger: Logger,
    pub spec: &'static ModelSpec,
    pub guid: String,
    table: VariableTable,
    resources: Option<PathBuf>,
    pub phase: Phase,
    values: Values,
    model: Box<dyn Model>,
    start_time: f64,
    time: f64,
    /// The parameters changed since the model was last initialised (initialisation mode).
    needs_initialize: bool,
    /// An input changed since the outputs were last computed.
    outputs_stale: bool,
    /// The previous communication step, to report changes of step size.
    last_step: f64,
}

impl Instance {
    pub fn new(
        spec: &'static ModelSpec,
        guid: String,
        resources: Option<PathBuf>,
        logger: Logger,
    ) -> Result<Self, Refusal> {
        let table = (spec.variables)();
        let model = (spec.create)(Resources(resources.as_deref()))
            .map_err(|e| Refusal::error(format!("fmi2Instantiate: {e}")))?;
        let mut values = Values::from_start(&table);
        model.start_values(&mut values);
        Ok(Instance {
            magic: INSTANCE_MAGIC,
            logger,
            spec,
            guid,
            values,
            table,
            resources,
            phase: Phase::Instantiated,
            model,
            start_time: 0.0,
            time: 0.0,
            needs_initialize: true,
            outputs_stale: true,
            last_step: 0.0,
        })
    }

    pub fn is_live(&self) -> bool {
        self.magic == INSTANCE_MAGIC
    }

    pub fn invalidate(&mut self) {
        self.magic = 0;
    }

    pub fn require(&self, function: &str, allowed: &[Phase]) -> Result<(), Refusal> {
        if allowed.contains(&self.phase) {
            Ok(())
        } else {
            Err(Refusal::error(format!(
                "{function} is not allowed in state {:?} (allowed in: {allowed:?})",
                self.phase
            )))
        }
    }

    pub fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> CallResult {
        self.require("fmi2SetupExperiment", &[Phase::Instantiated])?;
        if !start_time.is_finite() {
            return Err(Refusal::error(format!("fmi2SetupExperiment: start time {start_time} is not finite")));
        }
        if let Some(stop) = stop_time {
            if stop.is_nan() || stop < start_time {
                return Err(Refusal::error(format!(
                    "fmi2SetupExperiment: stop time {stop} is before the start time {start_time}"
                )));
            }
        }
        self.start_time = start_time;
        self.time = start_time;
        Ok(fmi2OK)
    }

    pub fn enter_initialization_mode(&mut self) -> CallResult {
        self.require("fmi2EnterInitializationMode", &[Phase::Instantiated])?;
        self.phase = Phase::InitializationMode;
        self.time = self.start_time;
        self.needs_initialize = true;
        Ok(fmi2OK)
    }

    /// Builds the model from the current parameter values if they changed.
    fn ensure_initialized(&mut self, function: &str) -> Result<(), Refusal> {
        if self.needs_initialize {
            self.model
                .initialize(&mut self.values, self.start_time)
                .map_err(|e| Refusal::error(format!("{function}: {e}")))?;
            self.needs_initialize = false;
            self.outputs_stale = false;
        }
        Ok(())
    }

    pub fn exit_initialization_mode(&mut self) -> CallResult {
        self.require("fmi2ExitInitializationMode", &[Phase::InitializationMode])?;
        // On error the instance stays in initialisation mode, so that the importer can
        // correct the parameter and try again.
        self.ensure_initialized("fmi2ExitInitializationMode")?;
        self.phase = Phase::StepComplete;
        self.logger.log(fmi2OK, "logEvents", "initialised; stepping may start");
        Ok(fmi2OK)
    }

    pub fn terminate(&mut self) -> CallResult {
        self.require("fmi2Terminate", &[Phase::StepComplete])?;
        self.phase = Phase::Terminated;
        Ok(fmi2OK)
    }

    pub fn reset(&mut self) -> CallResult {
        self.require(
            "fmi2Reset",
            &[Phase::Instantiated, Phase::InitializationMode, Phase::StepComplete, Phase::Terminated, Phase::Error],
        )?;
        let model = (self.spec.create)(Resources(self.resources.as_deref()))
            .map_err(|e| Refusal::error(format!("fmi2Reset: {e}")))?;
        self.model = model;
        self.values = Values::from_start(&self.table);
        self.model.start_values(&mut self.values);
        self.phase = Phase::Instantiated;
        self.start_time = 0.0;
        self.time = 0.0;
        self.needs_initialize = true;
        self.outputs_stale = true;
        self.logger.log(fmi2OK, "logEvents", "reset to the instantiated state");
        Ok(fmi2OK)
    }

    /// The variable behind `vr`, checked to be of one of the `expected` kinds.
    fn variable(&self, function: &str, vr: ValueReference, expected: fn(&Kind) -> bool) -> Result<&crate::model::Variable, Refusal> {
        let variable = self.table.get(vr).ok_or_else(|| {
            Refusal::error(format!(
                "{function}: unknown value reference {vr} (this model has 0 to {})",
                self.table.len().saturating_sub(1)
            ))
        })?;
        if !expected(&variable.kind) {
            return Err(Refusal::error(format!(
                "{function}: value reference {vr} is {}, which is of kind {:?}",
                variable.name, variable.kind
            )));
        }
        Ok(variable)
    }

    fn prepare_outputs(&mut self, function: &str) -> Result<(), Refusal> {
        if self.phase == Phase::InitializationMode {
            self.ensure_initialized(function)?;
        }
        if self.outputs_stale && matches!(self.phase, Phase::InitializationMode | Phase::StepComplete) {
            self.model
                .update_outputs(&mut self.values, self.time)
                .map_err(|e| Refusal::error(format!("{function}: {e}")))?;
            self.outputs_stale = false;
        }
        Ok(())
    }

    /// Reads `vrs` into `out` (converted by `convert`), all or nothing.
    pub fn get<T>(
        &mut self,
        function: &str,
        vrs: &[ValueReference],
        out: &mut [T],
        expected: fn(&Kind) -> bool,
        convert: fn(f64) -> T,
    ) -> CallResult {
        self.require(
            function,
            &[Phase::InitializationMode, Phase::StepComplete, Phase::Terminated, Phase::Error],
        )?;
        for &vr in vrs {
            self.variable(function, vr, expected)?;
        }
        self.prepare_outputs(function)?;
        for (slot, &vr) in out.iter_mut().zip(vrs) {
            *slot = convert(self.values.get(vr));
        }
        Ok(fmi2OK)
    }

    /// Writes `values` to `vrs`, all or nothing: every value is checked before any is stored.
    pub fn set(&mut self, function: &str, vrs: &[ValueReference], values: &[f64], expected: fn(&Kind) -> bool) -> CallResult {
        self.require(function, &[Phase::Instantiated, Phase::InitializationMode, Phase::StepComplete])?;
        let stepping = self.phase == Phase::StepComplete;
        for (&vr, &value) in vrs.iter().zip(values) {
            let v = self.variable(function, vr, expected)?;
            let name = v.name;
            match v.causality {
                Causality::Output => {
                    return Err(Refusal::error(format!("{function}: {name} is an output and cannot be set")))
                }
                Causality::Parameter if stepping && v.variability == Variability::Fixed => {
                    return Err(Refusal::error(format!(
                        "{function}: {name} is a fixed parameter; it can only be set before fmi2ExitInitializationMode"
                    )))
                }
                _ => {}
            }
            if !value.is_finite() {
                return Err(Refusal::error(format!("{function}: {name} = {value} refused, values must be finite")));
            }
            if let Some(min) = v.min {
                if value < min {
                    return Err(Refusal::error(format!("{function}: {name} = {value} is below its minimum {min}")));
                }
            }
            if let Some(max) = v.max {
                if value > max {
                    return Err(Refusal::error(format!("{function}: {name} = {value} is above its maximum {max}")));
                }
            }
            if let Kind::Enumeration(e) = v.kind {
                if !e.contains(value as i32) {
                    let items: Vec<String> = e.items.iter().map(|(n, k, _)| format!("{n} = {k}")).collect();
                    return Err(Refusal::error(format!(
                        "{function}: {name} = {value} is not an item of {} ({})",
                        e.name,
                        items.join(", ")
                    )));
                }
            }
        }
        for (&vr, &value) in vrs.iter().zip(values) {
            let is_parameter = self.table.get(vr).map(|v| v.causality == Causality::Parameter).unwrap_or(false);
            self.values.set(vr, value);
            if is_parameter && !stepping {
                self.needs_initialize = true;
            }
        }
        self.outputs_stale = true;
        Ok(fmi2OK)
    }

    pub fn do_step(&mut self, current: f64, step: f64) -> CallResult {
        self.require("fmi2DoStep", &[Phase::StepComplete])?;
        if !(step > 0.0 && step.is_finite()) {
            return Err(Refusal::error(format!(
                "fmi2DoStep: communication step size {step} refused, it must be positive and finite"
            )));
        }
        // The master's clock is the reference; allow for its rounding, not for a skipped or
        // repeated step.
        let tolerance = 1e-9 * self.time.abs().max(1.0) + 1e-6 * step;
        if !current.is_finite() || (current - self.time).abs() > tolerance {
            return Err(Refusal::error(format!(
                "fmi2DoStep: communication point {current} s is out of sequence, the FMU is at {} s",
                self.time
            )));
        }
        // Report real changes of the step, not the rounding jitter of a master's clock.
        if (step - self.last_step).abs() > 1e-9 * step {
            self.logger.log(
                fmi2OK,
                "logEvents",
                &format!("communication step size {step:e} s (was {:e} s) at t = {current} s", self.last_step),
            );
            self.last_step = step;
        }
        match self.model.do_step(&mut self.values, current, step) {
            Ok(()) => {
                self.time = current + step;
                self.outputs_stale = false;
                Ok(fmi2OK)
            }
            Err(e) => {
                self.phase = Phase::Error;
                Err(Refusal::error(format!("fmi2DoStep at t = {current} s, h = {step} s: {e}")))
            }
        }
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    /// fmi2GetFMUstate.
    pub fn snapshot(&self) -> Result<Snapshot, Refusal> {
        self.require(
            "fmi2GetFMUstate",
            &[Phase::Instantiated, Phase::InitializationMode, Phase::StepComplete, Phase::Terminated],
        )?;
        Ok(Snapshot {
            guid: self.guid.clone(),
            phase: self.phase,
            start_time: self.start_time,
            time: self.time,
            needs_initialize: self.needs_initialize,
            outputs_stale: self.outputs_stale,
            values: self.values.as_slice().to_vec(),
            model_state: if self.needs_initialize { Vec::new() } else { self.model.save_state() },
        })
    }

    /// fmi2SetFMUstate: rebuilds a model from the snapshot's parameters into a fresh object
    /// and swaps it in only when everything fits, so a bad snapshot changes nothing.
    pub fn restore(&mut self, snapshot: &Snapshot) -> CallResult {
        self.require(
            "fmi2SetFMUstate",
            &[Phase::Instantiated, Phase::InitializationMode, Phase::StepComplete, Phase::Terminated, Phase::Error],
        )?;
        if snapshot.guid != self.guid {
            return Err(Refusal::error(format!(
                "fmi2SetFMUstate: the state belongs to a model with GUID {}, not to {} ({})",
                snapshot.guid, self.spec.identifier, self.guid
            )));
        }
        if snapshot.values.len() != self.table.len() {
            return Err(Refusal::error(format!(
                "fmi2SetFMUstate: the state holds {} variables, the model has {}",
                snapshot.values.len(),
                self.table.len()
            )));
        }
        let refuse = |e: crate::model::ModelError| Refusal::error(format!("fmi2SetFMUstate: {e}"));
        if !snapshot.needs_initialize && !self.needs_initialize && self.same_parameters(&snapshot.values) {
            // The model already stands on these parameters (the usual rollback of a master):
            // restoring its state is enough, and keeps its discretisations and resources.
            // restore_state checks the length before it copies, so a refusal changes nothing.
            self.model.restore_state(&snapshot.model_state).map_err(refuse)?;
        } else {
            // Rebuild into a fresh model and swap it in only when everything fits.
            let mut model = (self.spec.create)(Resources(self.resources.as_deref())).map_err(refuse)?;
            if !snapshot.needs_initialize {
                let mut scratch = Values::from_vec(snapshot.values.clone());
                model
                    .initialize(&mut scratch, snapshot.start_time)
                    .and_then(|()| model.restore_state(&snapshot.model_state))
                    .map_err(refuse)?;
            }
            self.model = model;
        }
        self.values = Values::from_vec(snapshot.values.clone());
        self.phase = snapshot.phase;
        self.start_time = snapshot.start_time;
        self.time = snapshot.time;
        self.needs_initialize = snapshot.needs_initialize;
        self.outputs_stale = snapshot.outputs_stale;
        Ok(fmi2OK)
    }
}

impl Instance {
    /// Whether every parameter in `values` has, bit for bit, its current value.
    fn same_parameters(&self, values: &[f64]) -> bool {
        self.table
            .variables()
            .iter()
            .filter(|v| v.causality == Causality::Parameter)
            .all(|v| values[v.vr as usize].to_bits() == self.values.get(v.vr).to_bits())
    }
}

/// Kind filters for the typed getters and setters.
pub fn is_real(kind: &Kind) -> bool {
    matches!(kind, Kind::Real(_))
}
pub fn is_integer(kind: &Kind) -> bool {
    matches!(kind, Kind::Integer | Kind::Enumeration(_))
}
pub fn is_boolean(kind: &Kind) -> bool {
    matches!(kind, Kind::Boolean)
}
pub fn is_string(_: &Kind) -> bool {
    false
}
