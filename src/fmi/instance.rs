//! One FMU instance: the Co-Simulation state machine around a [`Model`], the checks on every
//! get/set, and logging through the importer's callback. The same instance serves FMI 2.0 and
//! FMI 3.0; the standard shows only in the C names its messages use.

use std::any::TypeId;
use std::path::PathBuf;

use super::logging::Logger;
use super::phase::{Call, CallResult, FunctionNames, Phase, Refusal, Status};
use super::snapshot::Snapshot;
use crate::model::{Causality, Kind, Model, ModelSpec, Resources, ValueReference, Values, Variability, VariableTable};

/// Marks memory that holds a live instance, so that a stale or foreign pointer is refused
/// instead of being used (a best effort: the standard gives no way to be certain).
pub const INSTANCE_MAGIC: u64 = 0x4d56_4d53_2d46_4d55;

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
    /// The values and the model's state before the step under way, to fall back to when the
    /// step ends in a number that is not finite (kept allocated between steps).
    values_before_step: Values,
    state_before_step: Vec<f64>,
    /// The value references of the outputs, which every step checks.
    outputs: Vec<ValueReference>,
    /// The C names of the calls, for the messages, in the standard the importer speaks.
    names: &'static FunctionNames,
    /// The last get and set that passed every check (see [`Checked`]).
    checked_get: Checked,
    checked_set: Checked,
    /// The outputs the importer has read so far, sorted: the model may form only these at a
    /// step ([`Model::focus_outputs`]).
    read_outputs: Vec<ValueReference>,
    /// The model forms only `read_outputs` at a step.
    focused: bool,
    /// A step left the outputs nobody has read yet at older values; the next read of one (or a
    /// snapshot) forms them all first.
    unread_stale: bool,
}

/// The value references of the last get or set that passed every check, with the kind filter
/// that checked them. A master asks for the same variables at every communication point; in the
/// six-DoF sensor loop looking each one up again (table entry, kind, causality, variability)
/// was about a tenth of the run (docs/simulate.md, "Where the time goes"). A call with the same
/// references and the same filter needs none of these checks again: they depend only on the
/// variable table, which never changes. Only the values themselves are checked anew.
#[derive(Debug, Default)]
struct Checked {
    filter: Option<TypeId>,
    vrs: Vec<ValueReference>,
    /// For a set: each variable's [min, max] (infinite where none is declared), filled only
    /// when every variable is a Real, whose value check is then exactly "finite and within".
    bounds: Option<Vec<(f64, f64)>>,
}

impl Checked {
    fn covers<F: 'static>(&self, vrs: &[ValueReference]) -> bool {
        self.filter == Some(TypeId::of::<F>()) && self.vrs == vrs
    }

    fn remember<F: 'static>(&mut self, vrs: &[ValueReference], bounds: Option<Vec<(f64, f64)>>) {
        self.filter = Some(TypeId::of::<F>());
        self.vrs.clear();
        self.vrs.extend_from_slice(vrs);
        self.bounds = bounds;
    }
}

impl Instance {
    pub fn new(
        spec: &'static ModelSpec,
        guid: String,
        resources: Option<PathBuf>,
        logger: Logger,
        names: &'static FunctionNames,
    ) -> Result<Self, Refusal> {
        let table = (spec.variables)();
        let model = (spec.create)(Resources(resources.as_deref()))
            .map_err(|e| Refusal::error(format!("{}: {e}", names.instantiate)))?;
        let mut values = Values::from_start(&table);
        model.start_values(&mut values);
        let outputs = table.variables().iter().filter(|v| v.causality == Causality::Output).map(|v| v.vr).collect();
        Ok(Instance {
            values_before_step: values.clone(),
            state_before_step: Vec::new(),
            outputs,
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
            names,
            checked_get: Checked::default(),
            checked_set: Checked::default(),
            read_outputs: Vec::new(),
            focused: false,
            unread_stale: false,
        })
    }

    pub fn is_live(&self) -> bool {
        self.magic == INSTANCE_MAGIC
    }

    pub fn invalidate(&mut self) {
        self.magic = 0;
    }

    /// Refuses `function` unless the call-legality table allows `call` in the current phase.
    pub fn require(&self, function: &str, call: Call) -> Result<(), Refusal> {
        call.check(function, self.phase)
    }

    pub fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> CallResult {
        self.require(self.names.setup_experiment, Call::SetupExperiment)?;
        if !start_time.is_finite() {
            return Err(Refusal::error(format!(
                "{}: start time {start_time} is not finite",
                self.names.setup_experiment
            )));
        }
        if let Some(stop) = stop_time {
            if stop.is_nan() || stop < start_time {
                return Err(Refusal::error(format!(
                    "{}: stop time {stop} is before the start time {start_time}",
                    self.names.setup_experiment
                )));
            }
        }
        self.start_time = start_time;
        self.time = start_time;
        Ok(Status::Ok)
    }

    pub fn enter_initialization_mode(&mut self) -> CallResult {
        self.require(self.names.enter_initialization_mode, Call::EnterInitializationMode)?;
        self.phase = Phase::InitializationMode;
        self.time = self.start_time;
        self.needs_initialize = true;
        Ok(Status::Ok)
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
        self.require(self.names.exit_initialization_mode, Call::ExitInitializationMode)?;
        // On error the instance stays in initialisation mode, so that the importer can
        // correct the parameter and try again.
        self.ensure_initialized(self.names.exit_initialization_mode)?;
        self.phase = Phase::StepComplete;
        self.logger.log(Status::Ok, "logEvents", "initialised; stepping may start");
        Ok(Status::Ok)
    }

    pub fn terminate(&mut self) -> CallResult {
        self.require(self.names.terminate, Call::Terminate)?;
        self.phase = Phase::Terminated;
        Ok(Status::Ok)
    }

    pub fn reset(&mut self) -> CallResult {
        self.require(self.names.reset, Call::Reset)?;
        let model = (self.spec.create)(Resources(self.resources.as_deref()))
            .map_err(|e| Refusal::error(format!("{}: {e}", self.names.reset)))?;
        self.model = model;
        self.refocus();
        self.unread_stale = false;
        self.values = Values::from_start(&self.table);
        self.model.start_values(&mut self.values);
        self.phase = Phase::Instantiated;
        self.start_time = 0.0;
        self.time = 0.0;
        self.needs_initialize = true;
        self.outputs_stale = true;
        self.logger.log(Status::Ok, "logEvents", "reset to the instantiated state");
        Ok(Status::Ok)
    }

    /// The variable behind `vr`, checked to be of one of the `expected` kinds. `expected` (and
    /// `get`'s `convert`) are generic rather than function pointers so that each fmi2Get/Set
    /// has its kind check inlined: a master calls these for every connected variable on every
    /// step, and in the six-DoF sensor loop these per-value checks took about a sixth of the
    /// time while the check went through a pointer (README, the six-DoF benchmark).
    fn variable(
        &self,
        function: &str,
        vr: ValueReference,
        expected: impl Fn(&Kind) -> bool,
    ) -> Result<&crate::model::Variable, Refusal> {
        let variable = self.table.get(vr).ok_or_else(|| {
            Refusal::error(format!(
                "{function}: unknown value reference {vr} (this model has 0 to {})",
                self.table.len().saturating_sub(1)
            ))
        })?;
        if !expected(&variable.kind) {
            return Err(Refusal::error(format!(
                "{function}: value reference {vr} is {}, which is {}",
                variable.name,
                variable.kind.describe()
            )));
        }
        Ok(variable)
    }

    /// Brings the outputs up to date for a read; `newly_read`: the read asks for an output
    /// never read before, which a focused step did not form.
    fn prepare_outputs(&mut self, function: &str, newly_read: bool) -> Result<(), Refusal> {
        if self.phase == Phase::InitializationMode {
            self.ensure_initialized(function)?;
        }
        let inputs_changed =
            self.outputs_stale && matches!(self.phase, Phase::InitializationMode | Phase::StepComplete);
        // Outputs a focused step left behind are formed whatever the phase (after fmi2Terminate
        // too), from the state they belong to.
        let unread_behind = newly_read && self.unread_stale && !self.needs_initialize;
        if inputs_changed || unread_behind {
            self.form_every_output(function)?;
            self.outputs_stale = false;
        }
        Ok(())
    }

    /// Every output from the current state and inputs, those a focused step left out included.
    fn form_every_output(&mut self, function: &str) -> Result<(), Refusal> {
        self.model
            .update_outputs(&mut self.values, self.time)
            .map_err(|e| Refusal::error(format!("{function}: {e}")))?;
        self.unread_stale = false;
        Ok(())
    }

    /// Adds the outputs among `vrs` to those read; when that adds one, tells the model (the
    /// next step forms it too) and answers true.
    fn note_read(&mut self, vrs: &[ValueReference]) -> bool {
        let before = self.read_outputs.len();
        for &vr in vrs {
            let is_output = self.table.get(vr).is_some_and(|v| v.causality == Causality::Output);
            if is_output {
                if let Err(at) = self.read_outputs.binary_search(&vr) {
                    self.read_outputs.insert(at, vr);
                }
            }
        }
        let added = self.read_outputs.len() != before;
        if added {
            self.refocus();
        }
        added
    }

    /// Passes the outputs read so far to the (possibly new) model.
    fn refocus(&mut self) {
        if !self.read_outputs.is_empty() {
            self.focused = self.model.focus_outputs(&self.read_outputs);
        }
    }

    /// Reads `vrs` into `out` (converted by `convert`), all or nothing.
    pub fn get<T, F>(
        &mut self,
        function: &str,
        vrs: &[ValueReference],
        out: &mut [T],
        expected: F,
        convert: impl Fn(f64) -> T,
    ) -> CallResult
    where
        F: Fn(&Kind) -> bool + Copy + 'static,
    {
        self.require(function, Call::Get)?;
        let mut newly_read = false;
        if !self.checked_get.covers::<F>(vrs) {
            for &vr in vrs {
                self.variable(function, vr, expected)?;
            }
            self.checked_get.remember::<F>(vrs, None);
            newly_read = self.note_read(vrs);
        }
        self.prepare_outputs(function, newly_read)?;
        for (slot, &vr) in out.iter_mut().zip(vrs) {
            *slot = convert(self.values.get(vr));
        }
        Ok(Status::Ok)
    }

    /// Writes `values` to `vrs`, all or nothing: every value is checked before any is stored.
    pub fn set<F>(&mut self, function: &str, vrs: &[ValueReference], values: &[f64], expected: F) -> CallResult
    where
        F: Fn(&Kind) -> bool + Copy + 'static,
    {
        self.require(function, Call::Set)?;
        let stepping = self.phase == Phase::StepComplete;
        // The checks that depend on the phase (a fixed parameter, a parameter that needs the
        // model initialised again) pass for every variable of a remembered set while stepping.
        if stepping && self.checked_set.covers::<F>(vrs) {
            if let Some(bounds) = &self.checked_set.bounds {
                let within =
                    |(&value, &(min, max)): (&f64, &(f64, f64))| value.is_finite() && value >= min && value <= max;
                if values.iter().zip(bounds).all(within) {
                    for (&vr, &value) in vrs.iter().zip(values) {
                        self.values.set(vr, value);
                    }
                    self.outputs_stale = true;
                    return Ok(Status::Ok);
                }
                // A value out of bounds: the full checks below name it.
            }
        }
        for (&vr, &value) in vrs.iter().zip(values) {
            let v = self.variable(function, vr, expected)?;
            let name = v.name;
            match v.causality {
                Causality::Output => {
                    return Err(Refusal::error(format!("{function}: {name} is an output and cannot be set")))
                }
                Causality::Parameter if stepping && v.variability == Variability::Fixed => {
                    return Err(Refusal::error(format!(
                        "{function}: {name} is a fixed parameter; it can only be set before {}",
                        self.names.exit_initialization_mode
                    )))
                }
                _ => {}
            }
            v.check(value).map_err(|reason| Refusal::error(format!("{function}: {reason}")))?;
        }
        for (&vr, &value) in vrs.iter().zip(values) {
            let is_parameter = self.table.get(vr).map(|v| v.causality == Causality::Parameter).unwrap_or(false);
            self.values.set(vr, value);
            if is_parameter && !stepping {
                self.needs_initialize = true;
            }
        }
        if stepping {
            let bounds = vrs
                .iter()
                .map(|&vr| match self.table.get(vr) {
                    Some(v) if matches!(v.kind, Kind::Real(_)) => {
                        Some((v.min.unwrap_or(f64::NEG_INFINITY), v.max.unwrap_or(f64::INFINITY)))
                    }
                    _ => None,
                })
                .collect();
            self.checked_set.remember::<F>(vrs, bounds);
        }
        self.outputs_stale = true;
        Ok(Status::Ok)
    }

    pub fn do_step(&mut self, current: f64, step: f64) -> CallResult {
        self.require(self.names.do_step, Call::DoStep)?;
        if !(step > 0.0 && step.is_finite()) {
            return Err(Refusal::error(format!(
                "{}: communication step size {step} refused, it must be positive and finite",
                self.names.do_step
            )));
        }
        // The master's clock is the reference; allow for its rounding (a few units in the last
        // place of the time, and a millionth of the step for a master that adds up steps),
        // never for a skipped or repeated part of a step, however late in the run.
        let tolerance = 1e-6 * step + 16.0 * f64::EPSILON * current.abs().max(self.time.abs());
        if !current.is_finite() || (current - self.time).abs() > tolerance {
            return Err(Refusal::error(format!(
                "{}: communication point {current} s is out of sequence, the FMU is at {} s",
                self.names.do_step, self.time
            )));
        }
        if current + step == current {
            return Err(Refusal::error(format!(
                "{}: communication step size {step:e} s is below the resolution of the time {current} s: the step would not advance time", self.names.do_step
            )));
        }
        // Report real changes of the step, not the rounding jitter of a master's clock.
        if (step - self.last_step).abs() > 1e-9 * step {
            self.logger.log(
                Status::Ok,
                "logEvents",
                &format!("communication step size {step:e} s (was {:e} s) at t = {current} s", self.last_step),
            );
            self.last_step = step;
        }
        self.values_before_step.copy_from(&self.values);
        self.model.save_state_into(&mut self.state_before_step);
        match self.model.do_step(&mut self.values, current, step) {
            Ok(()) => {
                if let Some(what) = self.not_finite() {
                    // Fall back to the state at the start of the step, so that the instance
                    // holds only good numbers (and fmi2SetFMUstate or fmi2Reset can go on).
                    self.values.copy_from(&self.values_before_step);
                    let restored = self.model.restore_state(&self.state_before_step);
                    self.phase = Phase::Error;
                    return Err(Refusal::error(format!(
                        "{} from t = {current} s over h = {step:e} s: {what} is not finite at t = {} s; the instance keeps its values of t = {current} s{}", self.names.do_step,
                        current + step,
                        if restored.is_ok() { "" } else { " (its internal state could not be restored)" }
                    )));
                }
                self.time = current + step;
                self.outputs_stale = false;
                self.unread_stale = self.focused;
                Ok(Status::Ok)
            }
            Err(e) => {
                self.phase = Phase::Error;
                Err(Refusal::error(format!("{} at t = {current} s, h = {step:e} s: {e}", self.names.do_step)))
            }
        }
    }

    /// The number of variables of the model's table (value references 0 to count - 1).
    pub fn variable_count(&self) -> usize {
        self.table.len()
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    /// The first output that is not finite, or the model's state if it is not, named for the
    /// message.
    fn not_finite(&self) -> Option<String> {
        // The usual answer is "all finite", asked at every step: test them all without a branch
        // each, and look for the culprit only when there is one.
        let outputs_finite = self.outputs.iter().fold(true, |finite, &vr| finite & self.values.get(vr).is_finite());
        if outputs_finite {
            return (!self.model.state_is_finite()).then(|| "the model's internal state".to_owned());
        }
        if let Some(&vr) = self.outputs.iter().find(|&&vr| !self.values.get(vr).is_finite()) {
            let name = self.table.get(vr).map(|v| v.name).unwrap_or("an output");
            return Some(format!("output {name} (= {})", self.values.get(vr)));
        }
        (!self.model.state_is_finite()).then(|| "the model's internal state".to_owned())
    }

    /// fmi2GetFMUstate.
    pub fn snapshot(&mut self) -> Result<Snapshot, Refusal> {
        self.require(self.names.get_state, Call::GetFmuState)?;
        // A state holds every output as it stands, formed or not by the last step.
        if self.unread_stale && !self.needs_initialize {
            self.form_every_output(self.names.get_state)?;
        }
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
        self.require(self.names.set_state, Call::SetFmuState)?;
        if snapshot.guid != self.guid {
            return Err(Refusal::error(format!(
                "{}: the state belongs to a model with GUID {}, not to {} ({})",
                self.names.set_state, snapshot.guid, self.spec.identifier, self.guid
            )));
        }
        if snapshot.values.len() != self.table.len() {
            return Err(Refusal::error(format!(
                "{}: the state holds {} variables, the model has {}",
                self.names.set_state,
                snapshot.values.len(),
                self.table.len()
            )));
        }
        // A state blob is input like any other: its values pass the checks of a set call, its
        // times and the model's state must be finite. (The CRC only tells a damaged blob from
        // a good one, not a forged one.)
        for (v, &value) in self.table.variables().iter().zip(&snapshot.values) {
            let checked = match v.causality {
                Causality::Output if value.is_finite() => Ok(()),
                Causality::Output => Err(format!("output {} = {value} is not finite", v.name)),
                _ => v.check(value).map_err(|refused| refused.to_string()),
            };
            checked.map_err(|reason| Refusal::error(format!("{}: the state holds {reason}", self.names.set_state)))?;
        }
        if !(snapshot.start_time.is_finite() && snapshot.time.is_finite() && snapshot.time >= snapshot.start_time) {
            return Err(Refusal::error(format!(
                "{}: the state's time {} s (start {} s) is not a finite time at or after its start",
                self.names.set_state, snapshot.time, snapshot.start_time
            )));
        }
        if let Some(x) = snapshot.model_state.iter().find(|x| !x.is_finite()) {
            return Err(Refusal::error(format!(
                "{}: the state's model state holds {x}, which is not finite",
                self.names.set_state
            )));
        }
        let refuse = |e: crate::model::ModelError| Refusal::error(format!("{}: {e}", self.names.set_state));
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
            self.refocus();
        }
        self.values = Values::from_vec(snapshot.values.clone());
        self.unread_stale = false;
        self.phase = snapshot.phase;
        self.start_time = snapshot.start_time;
        self.time = snapshot.time;
        self.needs_initialize = snapshot.needs_initialize;
        self.outputs_stale = snapshot.outputs_stale;
        Ok(Status::Ok)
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
#[inline]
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::skyhook_feedback::{vr, SPEC};

    /// A SkyhookFeedback instance without a logger callback.
    fn instance() -> Instance {
        let logger = Logger::new(Box::new(super::super::logging::Silent), false);
        // The FMI 2.0 names, which the messages below are checked against.
        Instance::new(&SPEC, "{guid}".into(), None, logger, &crate::fmi2::exports::NAMES).unwrap()
    }

    fn stepping() -> Instance {
        let mut i = instance();
        i.setup_experiment(0.0, None).unwrap();
        i.enter_initialization_mode().unwrap();
        i.exit_initialization_mode().unwrap();
        i
    }

    fn message(result: CallResult) -> String {
        result.err().map(|r| r.message).unwrap_or_else(|| "accepted".into())
    }

    /// A value as the instance holds it (fmi2GetReal is not allowed before initialisation).
    fn held(i: &Instance, v: ValueReference) -> f64 {
        i.values.get(v)
    }

    fn real(i: &mut Instance, v: ValueReference) -> f64 {
        let mut out = [0.0];
        i.get("fmi2GetReal", &[v], &mut out, is_real, |x| x).unwrap();
        out[0]
    }

    #[test]
    fn calls_outside_their_phase_are_refused_and_change_nothing() {
        let mut i = instance();
        assert!(message(i.do_step(0.0, 1e-3)).starts_with("fmi2DoStep"));
        assert!(message(i.exit_initialization_mode()).starts_with("fmi2ExitInitializationMode"));
        assert_eq!(i.phase, Phase::Instantiated);
        let mut i = stepping();
        assert!(message(i.setup_experiment(0.0, None)).starts_with("fmi2SetupExperiment"));
        assert!(message(i.enter_initialization_mode()).starts_with("fmi2EnterInitializationMode"));
        assert_eq!(i.phase, Phase::StepComplete);
        i.terminate().unwrap();
        assert!(message(i.do_step(0.0, 1e-3)).starts_with("fmi2DoStep"));
    }

    #[test]
    fn an_experiment_needs_finite_times_in_order() {
        let mut i = instance();
        assert!(message(i.setup_experiment(f64::NAN, None)).contains("start time NaN is not finite"));
        assert!(message(i.setup_experiment(1.0, Some(0.5))).contains("stop time 0.5 is before the start time 1"));
        assert!(message(i.setup_experiment(1.0, Some(f64::NAN))).contains("stop time NaN"));
        i.setup_experiment(1.0, Some(2.0)).unwrap();
        assert_eq!(i.time(), 1.0);
    }

    #[test]
    fn a_repeated_set_or_get_is_still_checked_value_by_value() {
        let mut i = stepping();
        let (vrs, filter) = ([vr::F_SAT, vr::A_MEAS, vr::F_FF], is_real);
        i.set("fmi2SetReal", &vrs, &[2.0, 0.1, 0.2], filter).unwrap();
        // The same references again: the remembered checks, the new values' own checks.
        i.set("fmi2SetReal", &vrs, &[2.5, 0.3, 0.4], filter).unwrap();
        assert_eq!(held(&i, vr::F_SAT), 2.5);
        for (values, named) in
            [([-1.0, 0.0, 0.0], "f_sat"), ([1.0, f64::NAN, 0.0], "a_meas"), ([1.0, 0.0, f64::INFINITY], "f_ff")]
        {
            let refused = message(i.set("fmi2SetReal", &vrs, &values, filter));
            assert!(refused.starts_with("fmi2SetReal: ") && refused.contains(named), "{refused}");
            // All or nothing, as without the memo.
            assert_eq!((held(&i, vr::F_SAT), held(&i, vr::A_MEAS)), (2.5, 0.3));
        }
        // The same references through another type's setter are that setter's to check.
        let refused = message(i.set("fmi2SetInteger", &vrs, &[1.0, 0.0, 0.0], is_integer));
        assert!(refused.contains("is f_sat, which is"), "{refused}");
        // A get remembered for Reals does not pass the same references to the Integer getter.
        let mut out = [0.0; 2];
        i.get("fmi2GetReal", &[vr::F_C, vr::G], &mut out, is_real, |x| x).unwrap();
        let mut whole = [0; 2];
        let refused = message(i.get("fmi2GetInteger", &[vr::F_C, vr::G], &mut whole, is_integer, |x| x as i32));
        assert!(refused.contains("is f_c, which is"), "{refused}");
        let refused = message(i.get("fmi2GetReal", &[vr::F_C, 999], &mut out, is_real, |x| x));
        assert!(refused.contains("unknown value reference 999"), "{refused}");
        // A remembered set made while stepping is not taken for one before initialisation,
        // where a parameter set means initialising again.
        i.reset().unwrap();
        i.set("fmi2SetReal", &vrs, &[2.0, 0.1, 0.2], filter).unwrap();
        assert!(i.needs_initialize);
    }

    /// Bits of the values behind `vrs` as `i` answers a get of them.
    fn read_bits(i: &mut Instance, vrs: &[ValueReference]) -> Vec<u64> {
        let mut out = vec![0.0; vrs.len()];
        i.get("fmi2GetReal", vrs, &mut out, is_real, |x| x).unwrap();
        out.iter().map(|x| x.to_bits()).collect()
    }

    #[test]
    fn a_plant_read_in_part_forms_what_is_read_and_later_the_rest_with_the_same_bits() {
        let spec = crate::models::find_by_identifier("MvmsCB").unwrap();
        let data = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data");
        let table = (spec.variables)();
        let of = |causality| table.variables().iter().filter(|v| v.causality == causality).map(|v| v.vr).collect();
        let (inputs, outputs): (Vec<ValueReference>, Vec<ValueReference>) =
            (of(Causality::Input), of(Causality::Output));
        let read: Vec<ValueReference> = outputs.iter().copied().step_by(3).collect();
        let start = || {
            let logger = Logger::new(Box::new(super::super::logging::Silent), false);
            let mut i =
                Instance::new(spec, "{guid}".into(), Some(data.clone()), logger, &crate::fmi2::exports::NAMES).unwrap();
            i.setup_experiment(0.0, None).unwrap();
            i.enter_initialization_mode().unwrap();
            i.exit_initialization_mode().unwrap();
            i
        };
        // `every` reads every output at every step, `some` a third of them.
        let (mut every, mut some) = (start(), start());
        let step = |every: &mut Instance, some: &mut Instance, from: usize, count: usize| {
            for steps in from..from + count {
                let u: Vec<f64> = (0..inputs.len()).map(|j| 1e-3 * ((steps + j) as f64 * 0.1).sin()).collect();
                for i in [&mut *every, &mut *some] {
                    i.set("fmi2SetReal", &inputs, &u, is_real).unwrap();
                    i.do_step(steps as f64 * 1e-4, 1e-4).unwrap();
                }
                let all = read_bits(every, &outputs);
                let picked: Vec<u64> =
                    outputs.iter().zip(&all).filter(|(vr, _)| read.contains(vr)).map(|(_, &b)| b).collect();
                assert_eq!(read_bits(some, &read), picked, "step {steps}");
            }
        };
        step(&mut every, &mut some, 0, 50);
        assert!(some.focused && some.unread_stale, "the plant forms only the outputs read");
        // The outputs not read so far, asked for after a step: formed from the same state.
        assert_eq!(read_bits(&mut some, &outputs), read_bits(&mut every, &outputs));
        // A snapshot holds every output as it stands.
        let mut some = start();
        let mut every = start();
        step(&mut every, &mut some, 0, 20);
        let snapshot = some.snapshot().unwrap();
        let all = read_bits(&mut every, &outputs);
        let held: Vec<u64> = outputs.iter().map(|&vr| snapshot.values[vr as usize].to_bits()).collect();
        assert_eq!(held, all);
        // And after fmi2Terminate.
        step(&mut every, &mut some, 20, 5);
        some.terminate().unwrap();
        assert_eq!(read_bits(&mut some, &outputs), read_bits(&mut every, &outputs));
    }

    #[test]
    fn a_set_is_checked_whole_before_anything_is_stored() {
        let mut i = instance();
        let g = held(&i, vr::G);
        // The second value is below xi's minimum: neither is stored.
        let refused = message(i.set("fmi2SetReal", &[vr::G, vr::XI], &[1.0, -1.0], is_real));
        assert!(refused.starts_with("fmi2SetReal: ") && refused.contains("xi"), "{refused}");
        assert_eq!(held(&i, vr::G), g);
        let refused = message(i.set("fmi2SetReal", &[vr::F_C], &[1.0], is_real));
        assert_eq!(refused, "fmi2SetReal: f_c is an output and cannot be set");
        let refused = message(i.set("fmi2SetReal", &[999], &[1.0], is_real));
        assert!(refused.contains("unknown value reference 999 (this model has 0 to"), "{refused}");
        let refused = message(i.set("fmi2SetInteger", &[vr::G], &[1.0], is_integer));
        assert!(refused.contains("value reference") && refused.contains("is g, which is"), "{refused}");
        // After initialisation, a fixed parameter is refused and a tunable one is taken.
        let mut i = stepping();
        let refused = message(i.set("fmi2SetReal", &[vr::XI], &[0.5], is_real));
        assert!(refused.contains("xi is a fixed parameter"), "{refused}");
        i.set("fmi2SetReal", &[vr::G], &[100.0], is_real).unwrap();
        assert_eq!(real(&mut i, vr::G), 100.0);
    }

    #[test]
    fn a_step_must_start_where_the_instance_is_and_advance_time() {
        let mut i = stepping();
        assert!(message(i.do_step(0.0, 0.0)).contains("communication step size 0 refused"));
        assert!(message(i.do_step(0.0, f64::INFINITY)).contains("must be positive and finite"));
        assert!(
            message(i.do_step(0.5, 1e-3)).contains("communication point 0.5 s is out of sequence, the FMU is at 0 s")
        );
        i.do_step(0.0, 0.25).unwrap();
        assert_eq!(i.time(), 0.25);
        // A master's clock may be off by rounding, not by a skipped step.
        i.do_step(0.25 + 1e-12, 0.25).unwrap();
        assert!(message(i.do_step(0.75, 0.25)).contains("out of sequence"));
        let mut late = stepping();
        late.do_step(0.0, 1e9).unwrap();
        assert!(message(late.do_step(1e9, 1e-9)).contains("below the resolution of the time"));
    }

    #[test]
    fn a_snapshot_restores_the_instance_and_a_foreign_or_bad_one_is_refused() {
        let mut i = stepping();
        i.set("fmi2SetReal", &[vr::A_MEAS], &[1e-4], is_real).unwrap();
        i.do_step(0.0, 0.01).unwrap();
        let saved = i.snapshot().unwrap();
        let at_snapshot = real(&mut i, vr::F_C);
        for k in 1..10 {
            i.do_step(0.01 * k as f64, 0.01).unwrap();
        }
        assert_ne!(real(&mut i, vr::F_C), at_snapshot);
        i.restore(&saved).unwrap();
        assert_eq!((i.time(), real(&mut i, vr::F_C)), (0.01, at_snapshot));
        // The same steps again give the same bits.
        let mut again = stepping();
        again.set("fmi2SetReal", &[vr::A_MEAS], &[1e-4], is_real).unwrap();
        again.do_step(0.0, 0.01).unwrap();
        i.do_step(0.01, 0.01).unwrap();
        again.do_step(0.01, 0.01).unwrap();
        assert_eq!(real(&mut i, vr::F_C).to_bits(), real(&mut again, vr::F_C).to_bits());

        let foreign = Snapshot { guid: "{other}".into(), ..saved.clone() };
        assert!(message(i.restore(&foreign)).contains("belongs to a model with GUID {other}"));
        let mut bad = saved.clone();
        bad.values[vr::F_C as usize] = f64::NAN;
        assert!(message(i.restore(&bad)).contains("output f_c = NaN is not finite"));
        let backwards = Snapshot { time: -1.0, ..saved.clone() };
        assert!(message(i.restore(&backwards)).contains("is not a finite time at or after its start"));
        let short = Snapshot { values: vec![0.0], ..saved };
        assert!(message(i.restore(&short)).contains("the state holds 1 variables"));
        assert_eq!(i.time(), 0.02, "the refusals changed nothing");
    }

    #[test]
    fn a_reset_returns_to_the_start_values() {
        let mut i = stepping();
        let g = real(&mut i, vr::G);
        i.set("fmi2SetReal", &[vr::G], &[1.0], is_real).unwrap();
        i.do_step(0.0, 0.1).unwrap();
        i.reset().unwrap();
        assert_eq!((i.phase, i.time(), held(&i, vr::G)), (Phase::Instantiated, 0.0, g));
    }
}
