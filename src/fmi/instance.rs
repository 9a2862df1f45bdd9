//! One FMU instance: the Co-Simulation state machine around a [`Model`], the checks on every
//! get/set, and logging through the importer's callback. The same instance serves FMI 2.0 and
//! FMI 3.0; the standard shows only in the C names its messages use.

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
        expected: impl Fn(&Kind) -> bool + Copy,
        convert: impl Fn(f64) -> T,
    ) -> CallResult {
        self.require(function, Call::Get)?;
        for &vr in vrs {
            self.variable(function, vr, expected)?;
        }
        self.prepare_outputs(function)?;
        for (slot, &vr) in out.iter_mut().zip(vrs) {
            *slot = convert(self.values.get(vr));
        }
        Ok(Status::Ok)
    }

    /// Writes `values` to `vrs`, all or nothing: every value is checked before any is stored.
    pub fn set(
        &mut self,
        function: &str,
        vrs: &[ValueReference],
        values: &[f64],
        expected: impl Fn(&Kind) -> bool + Copy,
    ) -> CallResult {
        self.require(function, Call::Set)?;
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
        if let Some(&vr) = self.outputs.iter().find(|&&vr| !self.values.get(vr).is_finite()) {
            let name = self.table.get(vr).map(|v| v.name).unwrap_or("an output");
            return Some(format!("output {name} (= {})", self.values.get(vr)));
        }
        (!self.model.state_is_finite()).then(|| "the model's internal state".to_owned())
    }

    /// fmi2GetFMUstate.
    pub fn snapshot(&self) -> Result<Snapshot, Refusal> {
        self.require(self.names.get_state, Call::GetFmuState)?;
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
        }
        self.values = Values::from_vec(snapshot.values.clone());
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
