//! A fixed-step co-simulation master for SSP systems of FMI 2.0 Co-Simulation FMUs: what
//! `mvms simulate` runs, and what the campaign runner and the benches call. It knows nothing
//! of the MVMS: any FMU with a binary for this platform runs.
//!
//! The algorithm is libcosim's fixed-step Jacobi (docs/simulate.md): every FMU steps from the
//! same instant with the inputs of the last communication point, then every connection
//! transfers. Time is counted in integer nanoseconds, as libcosim counts it, so the instants
//! passed to the FMUs are libcosim's to the bit.

pub mod archive;
pub mod campaign;
pub mod fmu;
mod parallel;
pub mod scratch;
pub mod ssd;
pub mod xml;

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use fmi2_schema::{Causality, ValueType};
use fmu::{Fmu, Instance, ScalarVariable};
use ssd::{ParameterValue, SsdError, SystemStructure};

/// Why a system cannot be loaded, set up or run. Every message names the file or the
/// component and variable concerned.
#[derive(Debug, thiserror::Error)]
pub enum CosimError {
    #[error("{0}")]
    Ssd(#[from] SsdError),
    #[error("{}: {reason}", path.display())]
    System { path: PathBuf, reason: String },
    #[error("{}: {reason}", path.display())]
    Fmu { path: PathBuf, reason: String },
    /// A connection, a setting, a record request or a replacement that does not fit the FMUs.
    #[error("{0}")]
    Wiring(String),
    #[error("component {component}: {function}{} failed: {message}", time.map(|t| format!(" at t = {t} s")).unwrap_or_default())]
    Refused { component: String, function: &'static str, time: Option<f64>, message: String },
    #[error("component {component}: {variable} = {value} at t = {time} s is not finite")]
    NotFinite { component: String, variable: String, value: f64, time: f64 },
    #[error("{}: {reason}", path.display())]
    Output { path: PathBuf, reason: String },
    #[error("an FMU's instance counter was poisoned by a panic")]
    Poisoned,
}

/// A variable of one component, as `Component.variable`.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct VariablePath {
    pub component: String,
    pub variable: String,
}

impl VariablePath {
    pub fn parse(text: &str) -> Result<Self, CosimError> {
        match text.split_once('.') {
            Some((component, variable)) if !component.is_empty() && !variable.is_empty() => {
                Ok(VariablePath { component: component.into(), variable: variable.into() })
            }
            _ => Err(CosimError::Wiring(format!("\"{text}\" is not Component.variable"))),
        }
    }
}

impl std::fmt::Display for VariablePath {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}.{}", self.component, self.variable)
    }
}

/// A value given on the command line or in a campaign: parsed by the variable's type when the
/// FMU is known (an Enumeration by item name or number, a Boolean as true/false/1/0).
#[derive(Debug, Clone, PartialEq)]
pub struct Setting {
    pub target: VariablePath,
    pub value: String,
}

impl Setting {
    /// `Component.variable=value`.
    pub fn parse(text: &str) -> Result<Self, CosimError> {
        let (target, value) = text
            .split_once('=')
            .ok_or_else(|| CosimError::Wiring(format!("\"{text}\" is not Component.variable=value")))?;
        Ok(Setting { target: VariablePath::parse(target.trim())?, value: value.trim().into() })
    }
}

/// What to run and how: everything `mvms simulate`'s options say.
#[derive(Debug, Clone, Default)]
pub struct Options {
    /// Overrides of the SSD's default experiment and step annotation, s.
    pub start: Option<f64>,
    pub stop: Option<f64>,
    pub step: Option<f64>,
    /// Parameter sets (.ssv) applied in order after the SSD's own bindings. Each entry: the
    /// file, and the component it applies to; without one, the file's parameters are named
    /// `Component.variable` (a parameter set of the whole system).
    pub parameter_sets: Vec<(Option<String>, PathBuf)>,
    /// Values applied after the SSD's bindings and the parameter sets.
    pub settings: Vec<Setting>,
    /// Components whose FMU is swapped for another.
    pub replacements: Vec<(String, PathBuf)>,
    /// What to record; `None`: every connected output.
    pub record: Option<Vec<VariablePath>>,
    /// Record every n-th communication point; 1 (or 0): every one.
    pub record_every: usize,
    /// Record, at every n-th point, the mean of the n points since the last row instead of the
    /// point itself: a boxcar anti-alias filter for signals with content above half the record
    /// rate (a differentiated noise, a staircase), which sampling alone folds into the band.
    pub record_mean: bool,
    /// Keep the FMUs' OK-level log messages off standard error.
    pub quiet: bool,
    pub algorithm: Algorithm,
    /// Threads that step the components under Jacobi (0 or 1: the calling thread alone); the
    /// results are the same bits whatever the number. Gauss-Seidel steps on one.
    pub threads: usize,
}

/// How the components advance over one communication step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Algorithm {
    /// libcosim's fixed-step order: every component steps from the same instant with the inputs
    /// of the last communication point, then every connection transfers.
    #[default]
    Jacobi,
    /// The components step one after the other in the order of the connections' dependency
    /// graph, each with the outputs its sources have just reached (a feedback loop is opened
    /// at the component declared first); see `Simulation::order`.
    GaussSeidel,
}

/// A system read from an .ssp or .ssd, with its FMUs' files found (an .ssp is unpacked into a
/// temporary folder, removed when the system is dropped).
pub struct System {
    pub path: PathBuf,
    pub structure: SystemStructure,
    /// The FMU file of each component, in the order of `structure.components`.
    pub sources: Vec<PathBuf>,
    /// The .ssv files the SSD's parameter bindings read.
    pub parameter_files: Vec<PathBuf>,
    /// The folder an .ssp was unpacked into, removed with the system.
    unpacked: Option<scratch::ScratchFolder>,
}

impl System {
    pub fn read(path: &Path) -> Result<System, CosimError> {
        let fail = |reason: String| CosimError::System { path: path.to_path_buf(), reason };
        let is_ssp = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("ssp"));
        let (folder, unpacked) = if is_ssp {
            let folder = scratch::ScratchFolder::new("mvms-ssp-")
                .map_err(|e| fail(format!("cannot make a temporary folder: {e}")))?;
            archive::unpack(path, folder.path(), archive::SSP).map_err(fail)?;
            (folder.path().to_path_buf(), Some(folder))
        } else {
            (path.parent().unwrap_or(Path::new(".")).to_path_buf(), None)
        };
        let ssd_path = if is_ssp { folder.join("SystemStructure.ssd") } else { path.to_path_buf() };
        let text = ssd::read_text(&ssd_path)
            .map_err(|e| fail(if is_ssp { format!("SystemStructure.ssd: {e}") } else { e }))?;
        let shown = if is_ssp { path.join("SystemStructure.ssd") } else { path.to_path_buf() };
        // The parameter sets the SSD binds, remembered as they are read.
        let bound = std::cell::RefCell::new(Vec::new());
        let read = |p: &Path| {
            bound.borrow_mut().push(p.to_path_buf());
            ssd::read_text(p)
        };
        let structure = SystemStructure::parse(&text, &shown, &folder, &read)?;
        let sources = structure.components.iter().map(|c| folder.join(&c.source)).collect();
        let parameter_files = bound.into_inner();
        Ok(System { path: path.to_path_buf(), structure, sources, parameter_files, unpacked })
    }

    /// Every file the system reads: its own file, the FMUs of its components and the parameter
    /// sets they bind (for an .ssp, the archive alone), as paths that exist.
    pub fn input_files(&self) -> Vec<PathBuf> {
        let mut files = vec![self.path.clone()];
        if self.unpacked.is_none() {
            files.extend(self.sources.iter().cloned());
            files.extend(self.parameter_files.iter().cloned());
        }
        files
    }
}

/// Whether `a` and `b` name the same existing file (through links, `..` or another spelling).
pub fn same_file(a: &Path, b: &Path) -> bool {
    match (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    }
}

/// Refuses an output file that would overwrite one of `inputs`.
pub fn refuse_overwriting(output: &Path, option: &str, inputs: &[PathBuf]) -> Result<(), CosimError> {
    match inputs.iter().find(|input| same_file(output, input)) {
        Some(input) => Err(CosimError::Output {
            path: output.to_path_buf(),
            reason: format!("{option} names {}, which this run reads; write the output elsewhere", input.display()),
        }),
        None => Ok(()),
    }
}

/// The connected or recorded variables of one component, by type, with one buffer each so
/// that one fmi2Get/Set call moves them all.
#[derive(Default)]
struct Channels {
    real: (Vec<u32>, Vec<f64>),
    integer: (Vec<u32>, Vec<i32>),
    boolean: (Vec<u32>, Vec<i32>),
    /// For messages: the name of each Real, in order.
    real_names: Vec<String>,
    /// The slot of each value reference already added, by type.
    slots: HashMap<(ValueType, u32), usize>,
}

impl Channels {
    /// The index of `v` in its type's buffer, added if new.
    fn slot(&mut self, v: &ScalarVariable) -> (ValueType, usize) {
        let (list, kind) = match v.value_type {
            ValueType::Real => (&mut self.real.0, ValueType::Real),
            ValueType::Boolean => (&mut self.boolean.0, ValueType::Boolean),
            _ => (&mut self.integer.0, ValueType::Integer),
        };
        if let Some(&i) = self.slots.get(&(kind, v.value_reference)) {
            return (kind, i);
        }
        self.slots.insert((kind, v.value_reference), list.len());
        list.push(v.value_reference);
        match kind {
            ValueType::Real => {
                self.real.1.push(0.0);
                self.real_names.push(v.name.clone());
            }
            ValueType::Boolean => self.boolean.1.push(0),
            _ => self.integer.1.push(0),
        }
        (kind, list.len() - 1)
    }

    fn value(&self, (kind, i): (ValueType, usize)) -> f64 {
        match kind {
            ValueType::Real => self.real.1[i],
            ValueType::Boolean => f64::from(self.boolean.1[i]),
            _ => f64::from(self.integer.1[i]),
        }
    }

    fn read(&mut self, instance: &mut Instance) -> Result<(), CosimError> {
        if !self.real.0.is_empty() {
            instance.get_real(&self.real.0, &mut self.real.1)?;
        }
        if !self.integer.0.is_empty() {
            instance.get_integer(&self.integer.0, &mut self.integer.1)?;
        }
        if !self.boolean.0.is_empty() {
            instance.get_boolean(&self.boolean.0, &mut self.boolean.1)?;
        }
        Ok(())
    }

    fn write(&self, instance: &mut Instance) -> Result<(), CosimError> {
        if !self.real.0.is_empty() {
            instance.set_real(&self.real.0, &self.real.1)?;
        }
        if !self.integer.0.is_empty() {
            instance.set_integer(&self.integer.0, &self.integer.1)?;
        }
        if !self.boolean.0.is_empty() {
            instance.set_boolean(&self.boolean.0, &self.boolean.1)?;
        }
        Ok(())
    }

    /// The first Real that is not finite.
    fn non_finite(&self) -> Option<(&str, f64)> {
        self.real.1.iter().position(|v| !v.is_finite()).map(|i| (self.real_names[i].as_str(), self.real.1[i]))
    }
}

/// One connection, resolved to buffer slots: y = factor x + offset.
struct Route {
    from: (usize, (ValueType, usize)),
    to: (usize, (ValueType, usize)),
    factor: f64,
    offset: f64,
}

/// What receives the recorded values at each recorded communication point.
pub trait Observer {
    fn record(&mut self, time: f64, values: &[f64]) -> Result<(), CosimError>;
}

/// The recorded histories in memory, one column per recorded variable.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct History {
    pub names: Vec<VariablePath>,
    pub time: Vec<f64>,
    pub columns: Vec<Vec<f64>>,
}

impl Observer for History {
    fn record(&mut self, time: f64, values: &[f64]) -> Result<(), CosimError> {
        self.time.push(time);
        self.columns.resize(values.len(), Vec::new());
        for (column, &v) in self.columns.iter_mut().zip(values) {
            column.push(v);
        }
        Ok(())
    }
}

const NANOSECONDS: f64 = 1e9;

/// A system instantiated and initialised, ready to step.
pub struct Simulation {
    names: Vec<String>,
    instances: Vec<Instance>,
    outputs: Vec<Channels>,
    inputs: Vec<Channels>,
    recorded: Vec<Channels>,
    routes: Vec<Route>,
    /// The routes leaving each component, and the components each one drives.
    routes_from: Vec<Vec<usize>>,
    targets_of: Vec<Vec<usize>>,
    /// The order in which the components step (Gauss-Seidel) or are listed (Jacobi).
    order: Vec<usize>,
    algorithm: Algorithm,
    /// How many transfers carry an initial output along the longest chain of direct
    /// feedthrough.
    initial_transfers: usize,
    /// (component, slot) of each recorded variable, in the order of `recorded_names`.
    record_slots: Vec<(usize, (ValueType, usize))>,
    pub recorded_names: Vec<VariablePath>,
    start_ns: i64,
    step_ns: i64,
    steps: u64,
    record_every: u64,
    record_mean: bool,
    threads: usize,
    row: Vec<f64>,
    /// The sums of the points since the last row, when recording means.
    sums: Vec<f64>,
}

fn seconds_to_ns(what: &str, seconds: f64) -> Result<i64, CosimError> {
    let ns = (seconds * NANOSECONDS).round();
    if !seconds.is_finite() || ns.abs() > 9.0e18 {
        return Err(CosimError::Wiring(format!("{what} = {seconds} s is not a time this master counts")));
    }
    Ok(ns as i64)
}

impl Simulation {
    /// Loads every FMU (each file once), checks every connection, setting and record request
    /// against the FMUs' descriptions, instantiates and initialises.
    pub fn new(system: &System, options: &Options) -> Result<Simulation, CosimError> {
        Simulation::with_fmus(system, options, &FmuCache::default())
    }

    /// As [`Simulation::new`], taking FMUs already loaded from `cache` (and leaving there those
    /// it loads): a campaign unpacks each FMU once, not once a case.
    pub fn with_fmus(system: &System, options: &Options, cache: &FmuCache) -> Result<Simulation, CosimError> {
        let structure = &system.structure;
        let experiment = Experiment::of(system, options)?;
        let names: Vec<String> = structure.components.iter().map(|c| c.name.clone()).collect();
        // The SSD reader refused two components of one name.
        let index: HashMap<&str, usize> = names.iter().enumerate().map(|(k, n)| (n.as_str(), k)).collect();
        let mut sources = system.sources.clone();
        for (component, path) in &options.replacements {
            sources[index_of(&names, &index, component, "--replace")?] = path.clone();
        }
        let mut instances = instantiate(&names, &sources, options.quiet, cache)?;
        let lookup = Lookup { names: &names, index: &index, fmus: instances.iter().map(|i| i.fmu.clone()).collect() };
        let wiring = Wiring::of(&lookup, structure)?;
        let graph = Graph::of(&lookup, structure)?;
        let (recorded_names, recorded, record_slots) = recording(&lookup, structure, options)?;
        for instance in &mut instances {
            instance.setup_experiment(experiment.start, None)?;
            instance.enter_initialization_mode()?;
        }
        assign_values(&lookup, &mut instances, structure, options, &wiring.connected_inputs)?;

        let count = names.len();
        let mut routes_from = vec![Vec::new(); count];
        let mut targets_of: Vec<Vec<usize>> = vec![Vec::new(); count];
        let mut linked = std::collections::HashSet::new();
        for (r, route) in wiring.routes.iter().enumerate() {
            routes_from[route.from.0].push(r);
            if linked.insert((route.from.0, route.to.0)) {
                targets_of[route.from.0].push(route.to.0);
            }
        }
        let mut simulation = Simulation {
            names,
            instances,
            outputs: wiring.outputs,
            inputs: wiring.inputs,
            recorded,
            routes: wiring.routes,
            routes_from,
            targets_of,
            order: graph.stepping_order(),
            algorithm: options.algorithm,
            initial_transfers: graph.longest_feedthrough_chain + 1,
            record_slots,
            recorded_names,
            start_ns: experiment.start_ns,
            step_ns: experiment.step_ns,
            steps: experiment.steps,
            record_every: options.record_every.max(1) as u64,
            record_mean: options.record_mean,
            threads: options.threads.max(1),
            row: Vec::new(),
            sums: Vec::new(),
        };
        simulation.propagate_initial_outputs()?;
        for instance in &mut simulation.instances {
            instance.exit_initialization_mode()?;
        }
        Ok(simulation)
    }

    /// The number of steps from start to stop.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    pub fn step_size(&self) -> f64 {
        self.step_ns as f64 / NANOSECONDS
    }

    fn time(&self, k: u64) -> f64 {
        (self.start_ns + k as i64 * self.step_ns) as f64 / NANOSECONDS
    }

    /// The order in which the components step under Gauss-Seidel, by name.
    pub fn order(&self) -> Vec<&str> {
        self.order.iter().map(|&k| self.names[k].as_str()).collect()
    }

    /// Reads a component's connected outputs; with a time, a non-finite one stops the run.
    fn read_outputs(&mut self, k: usize, time: Option<f64>) -> Result<(), CosimError> {
        let channels = &mut self.outputs[k];
        channels.read(&mut self.instances[k])?;
        if let (Some(time), Some((variable, value))) = (time, channels.non_finite()) {
            return Err(CosimError::NotFinite {
                component: self.names[k].clone(),
                variable: variable.into(),
                value,
                time,
            });
        }
        Ok(())
    }

    /// Carries connection r's output to its input; returns whether the input's value changed.
    fn route(&mut self, r: usize) -> bool {
        let route = &self.routes[r];
        let x = self.outputs[route.from.0].value(route.from.1);
        let target = &mut self.inputs[route.to.0];
        let (kind, i) = route.to.1;
        match kind {
            ValueType::Real => {
                let y = route.factor * x + route.offset;
                let changed = target.real.1[i].to_bits() != y.to_bits();
                target.real.1[i] = y;
                changed
            }
            ValueType::Boolean => std::mem::replace(&mut target.boolean.1[i], x as i32) != x as i32,
            _ => std::mem::replace(&mut target.integer.1[i], x as i32) != x as i32,
        }
    }

    /// Initial outputs travel along every chain of the structure, through the outputs that
    /// depend directly on inputs: a first transfer of every connection, then rounds in which
    /// only the components whose inputs changed are read again and only their connections
    /// carry on, until nothing changes (at most the longest chain of direct feedthrough). The
    /// values reached are those of as many full transfers, at a cost linear in what changes:
    /// a component whose inputs did not change since it was read gives the same outputs.
    fn propagate_initial_outputs(&mut self) -> Result<(), CosimError> {
        let count = self.instances.len();
        let mut dirty: Vec<usize> = (0..count).collect();
        let mut written = vec![false; count];
        for round in 0..self.initial_transfers {
            if dirty.is_empty() {
                break;
            }
            for &k in &dirty {
                self.read_outputs(k, None)?;
            }
            let mut targets = Vec::new();
            for &k in &dirty {
                for j in 0..self.routes_from[k].len() {
                    let r = self.routes_from[k][j];
                    let changed = self.route(r);
                    let to = self.routes[r].to.0;
                    // The first round writes every input, whatever the buffer held before.
                    if (changed || round == 0) && !written[to] {
                        written[to] = true;
                        targets.push(to);
                    }
                }
            }
            targets.sort_unstable();
            for &t in &targets {
                self.inputs[t].write(&mut self.instances[t])?;
                written[t] = false;
            }
            dirty = targets;
        }
        Ok(())
    }

    /// Reads every connected output, checks it, and sets every connected input.
    fn transfer(&mut self, time: Option<f64>) -> Result<(), CosimError> {
        for k in 0..self.instances.len() {
            self.read_outputs(k, time)?;
        }
        for r in 0..self.routes.len() {
            self.route(r);
        }
        for (channels, instance) in self.inputs.iter().zip(&mut self.instances) {
            channels.write(instance)?;
        }
        Ok(())
    }

    /// One Gauss-Seidel step: each component in turn, its new outputs passed on at once.
    fn gauss_seidel_step(&mut self, time: f64, step: f64, reached: f64) -> Result<(), CosimError> {
        for i in 0..self.order.len() {
            let k = self.order[i];
            self.instances[k].do_step(time, step)?;
            self.read_outputs(k, Some(reached))?;
            for j in 0..self.routes_from[k].len() {
                self.route(self.routes_from[k][j]);
            }
            for j in 0..self.targets_of[k].len() {
                let target = self.targets_of[k][j];
                self.inputs[target].write(&mut self.instances[target])?;
            }
        }
        Ok(())
    }

    fn sample(&mut self, k: u64, observer: &mut dyn Observer) -> Result<(), CosimError> {
        self.read_row(k)?;
        observer.record(self.time(k), &self.row)
    }

    /// Adds point k to the sums, and at every `record_every`-th point records their mean
    /// (each point of the interval (t - interval, t] counted once).
    fn accumulate(&mut self, k: u64, observer: &mut dyn Observer) -> Result<(), CosimError> {
        self.read_row(k)?;
        self.sums.resize(self.row.len(), 0.0);
        for (sum, &value) in self.sums.iter_mut().zip(&self.row) {
            *sum += value;
        }
        if k.is_multiple_of(self.record_every) {
            let count = self.record_every as f64;
            for (value, sum) in self.row.iter_mut().zip(self.sums.iter_mut()) {
                *value = *sum / count;
                *sum = 0.0;
            }
            observer.record(self.time(k), &self.row)?;
        }
        Ok(())
    }

    /// The recorded values at point k into `row`, refusing a value that is not finite.
    fn read_row(&mut self, k: u64) -> Result<(), CosimError> {
        let time = self.time(k);
        for (channels, instance) in self.recorded.iter_mut().zip(&mut self.instances) {
            channels.read(instance)?;
        }
        self.row.clear();
        for &(component, slot) in &self.record_slots {
            self.row.push(self.recorded[component].value(slot));
        }
        for (k, channels) in self.recorded.iter().enumerate() {
            if let Some((variable, value)) = channels.non_finite() {
                return Err(CosimError::NotFinite {
                    component: self.names[k].clone(),
                    variable: variable.into(),
                    value,
                    time,
                });
            }
        }
        Ok(())
    }

    /// Runs from start to stop, handing the recorded values to `observer` at the start and
    /// after every `record_every`-th step (their means over the interval, with `record_mean`);
    /// `progress` is called with the time after each step. On a failure the observer holds every communication point up to the last good one.
    pub fn run(&mut self, observer: &mut dyn Observer, progress: &mut dyn FnMut(f64)) -> Result<(), CosimError> {
        self.sample(0, observer)?;
        self.transfer(Some(self.time(0)))?;
        let parallel = self.algorithm == Algorithm::Jacobi && self.threads > 1 && self.instances.len() > 1;
        if !parallel {
            self.run_serial(1, self.steps, None, observer, progress)?;
            return Ok(());
        }
        // On one thread first, timing each component's steps and the whole steps; then a trial
        // on the lanes; then the rest on whichever was faster (parallel.rs).
        let calibrated = self.steps.min(parallel::CALIBRATION_STEPS);
        let mut costs = vec![0.0; self.instances.len()];
        let serial = self.run_serial(1, calibrated, Some(&mut costs), observer, progress)?;
        let lanes = parallel::partition(&costs, self.threads);
        let tried = self.steps.min(calibrated + parallel::TRIAL_STEPS);
        if lanes.len() < 2 || tried == calibrated {
            self.run_serial(calibrated + 1, self.steps, None, observer, progress)?;
            return Ok(());
        }
        let begin = std::time::Instant::now();
        self.run_lanes(&lanes, calibrated + 1, tried, observer, progress)?;
        let on_lanes = begin.elapsed().as_secs_f64() / (tried - calibrated) as f64;
        if on_lanes < serial {
            self.run_lanes(&lanes, tried + 1, self.steps, observer, progress)?;
        } else {
            self.run_serial(tried + 1, self.steps, None, observer, progress)?;
        }
        Ok(())
    }

    /// Steps `first..=last` on this thread. With `costs`, each component's Jacobi steps after
    /// the first [`parallel::WARM_UP_STEPS`] are timed into it (the first steps discretise, a
    /// matrix exponential per step size, which would weigh a component by its set-up); returns
    /// the wall seconds per step over those steps (0 without `costs`).
    fn run_serial(
        &mut self,
        first: u64,
        last: u64,
        mut costs: Option<&mut [f64]>,
        observer: &mut dyn Observer,
        progress: &mut dyn FnMut(f64),
    ) -> Result<f64, CosimError> {
        let (mut timed_steps, mut wall) = (0u64, 0.0);
        for k in first..=last {
            let (time, step) = (self.time(k - 1), self.step_size());
            let timed = costs.is_some() && k > parallel::WARM_UP_STEPS;
            let begin = timed.then(std::time::Instant::now);
            match self.algorithm {
                Algorithm::Jacobi => {
                    for (c, instance) in self.instances.iter_mut().enumerate() {
                        let started = timed.then(std::time::Instant::now);
                        instance.do_step(time, step)?;
                        if let (Some(costs), Some(started)) = (costs.as_deref_mut(), started) {
                            costs[c] += started.elapsed().as_secs_f64();
                        }
                    }
                }
                Algorithm::GaussSeidel => self.gauss_seidel_step(time, step, self.time(k))?,
            }
            self.after_step(k, observer)?;
            if self.algorithm == Algorithm::Jacobi {
                self.transfer(Some(self.time(k)))?;
            }
            progress(self.time(k));
            if let Some(begin) = begin {
                wall += begin.elapsed().as_secs_f64();
                timed_steps += 1;
            }
        }
        Ok(if timed_steps > 0 { wall / timed_steps as f64 } else { 0.0 })
    }

    /// What follows the step to point k: as libcosim's observers, the values right after the
    /// step, before any input moves.
    fn after_step(&mut self, k: u64, observer: &mut dyn Observer) -> Result<(), CosimError> {
        if self.record_mean && self.record_every > 1 {
            self.accumulate(k, observer)
        } else if k.is_multiple_of(self.record_every) {
            self.sample(k, observer)
        } else {
            Ok(())
        }
    }

    /// Jacobi steps `first..=last` on one thread per lane (parallel.rs): each lane writes its
    /// components' inputs, steps them and reads their outputs; this thread, the first lane's,
    /// then records and routes alone. The inputs of the last transfer are written at the end,
    /// as the one-thread run leaves them.
    fn run_lanes(
        &mut self,
        lanes: &[Vec<usize>],
        first: u64,
        last: u64,
        observer: &mut dyn Observer,
        progress: &mut dyn FnMut(f64),
    ) -> Result<(), CosimError> {
        let meeting = parallel::Meeting::new(lanes.len() - 1);
        let (start_ns, step_ns, step) = (self.start_ns, self.step_ns, self.step_size());
        let time_of = move |k: u64| (start_ns + k as i64 * step_ns) as f64 / NANOSECONDS;
        let result = std::thread::scope(|scope| {
            for (lane, members) in lanes[1..].iter().enumerate() {
                let meeting = &meeting;
                scope.spawn(move || {
                    meeting.serve(lane, |k, shared| {
                        // SAFETY: between a post and its gather, lane `lane` alone touches its
                        // members' entries; the first step's inputs were written by the
                        // transfer that preceded it.
                        unsafe { parallel::step_lane(shared, members, k > first, time_of(k - 1), step) }
                    })
                });
            }
            // However this thread leaves the loop, even by a panic, the other lanes stop.
            let _stop = parallel::StopOnDrop(&meeting);
            (|| {
                for k in first..=last {
                    let shared = parallel::Shared {
                        instances: self.instances.as_mut_ptr(),
                        inputs: self.inputs.as_ptr(),
                        outputs: self.outputs.as_mut_ptr(),
                    };
                    meeting.post(k, shared);
                    // SAFETY: as for the other lanes, with this thread's own members.
                    let own = unsafe { parallel::step_lane(shared, &lanes[0], k > first, time_of(k - 1), step) };
                    let others = meeting.gather(k);
                    own?;
                    others?;
                    // The lanes wait now: this thread alone touches the buffers.
                    self.after_step(k, observer)?;
                    let reached = self.time(k);
                    for c in 0..self.outputs.len() {
                        if let Some((variable, value)) = self.outputs[c].non_finite() {
                            return Err(CosimError::NotFinite {
                                component: self.names[c].clone(),
                                variable: variable.into(),
                                value,
                                time: reached,
                            });
                        }
                    }
                    for r in 0..self.routes.len() {
                        self.route(r);
                    }
                    progress(reached);
                }
                Ok(())
            })()
        });
        result?;
        for (channels, instance) in self.inputs.iter().zip(&mut self.instances) {
            channels.write(instance)?;
        }
        Ok(())
    }
}

/// Start, step and number of steps, in libcosim's integer nanoseconds.
pub struct Experiment {
    start: f64,
    start_ns: i64,
    step_ns: i64,
    steps: u64,
}

impl Experiment {
    fn of(system: &System, options: &Options) -> Result<Experiment, CosimError> {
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

fn index_of(names: &[String], index: &HashMap<&str, usize>, name: &str, what: &str) -> Result<usize, CosimError> {
    index.get(name).copied().ok_or_else(|| {
        // A system of thousands of components is named by its first few.
        let shown: Vec<&str> = names.iter().take(12).map(String::as_str).collect();
        let more =
            if names.len() > shown.len() { format!(" and {} more", names.len() - shown.len()) } else { String::new() };
        CosimError::Wiring(format!("{what}: the system has no component {name} (it has {}{more})", shown.join(", ")))
    })
}

/// One instance per component; a file that several components use is loaded once.
fn instantiate(
    names: &[String],
    sources: &[PathBuf],
    quiet: bool,
    cache: &FmuCache,
) -> Result<Vec<Instance>, CosimError> {
    let mut instances = Vec::with_capacity(names.len());
    for (name, source) in names.iter().zip(sources) {
        instances.push(Instance::new(&cache.load(source)?, name, quiet)?);
    }
    Ok(instances)
}

/// Loaded FMUs by file, shared between simulations (and threads). An FMU that may be
/// instantiated only once per process is loaded afresh for each use instead: each copy is
/// unpacked into its own folder, so its library is a library of its own.
#[derive(Default)]
pub struct FmuCache {
    loaded: std::sync::Mutex<HashMap<PathBuf, Arc<Fmu>>>,
}

impl FmuCache {
    pub fn load(&self, path: &Path) -> Result<Arc<Fmu>, CosimError> {
        if let Some(fmu) = self.loaded.lock().map_err(|_| CosimError::Poisoned)?.get(path) {
            return Ok(fmu.clone());
        }
        let fmu = Fmu::load(path)?;
        if !fmu.description.instantiate_once {
            self.loaded.lock().map_err(|_| CosimError::Poisoned)?.insert(path.to_path_buf(), fmu.clone());
        }
        Ok(fmu)
    }
}

/// Finds components and their variables, with messages that name them.
struct Lookup<'a> {
    names: &'a [String],
    index: &'a HashMap<&'a str, usize>,
    fmus: Vec<Arc<Fmu>>,
}

impl Lookup<'_> {
    fn component(&self, name: &str, what: &str) -> Result<usize, CosimError> {
        index_of(self.names, self.index, name, what)
    }

    fn variable(&self, component: usize, name: &str) -> Result<ScalarVariable, CosimError> {
        let fmu = &self.fmus[component];
        fmu.description.variable(name).cloned().ok_or_else(|| {
            CosimError::Wiring(format!(
                "component {} ({}) has no variable {name}",
                self.names[component],
                fmu.path.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default()
            ))
        })
    }
}

/// The connections checked against the FMUs and resolved to buffer slots.
struct Wiring {
    outputs: Vec<Channels>,
    inputs: Vec<Channels>,
    routes: Vec<Route>,
    /// Each driven input, with the connection that drives it (as shown in messages).
    connected_inputs: HashMap<(usize, u32), String>,
}

impl Wiring {
    fn of(lookup: &Lookup, structure: &SystemStructure) -> Result<Wiring, CosimError> {
        let count = lookup.names.len();
        let mut wiring = Wiring {
            outputs: (0..count).map(|_| Channels::default()).collect(),
            inputs: (0..count).map(|_| Channels::default()).collect(),
            routes: Vec::new(),
            connected_inputs: HashMap::new(),
        };
        for c in &structure.connections {
            let shown = format!("{}.{} -> {}.{}", c.start_element, c.start_connector, c.end_element, c.end_connector);
            let (from, to) = (lookup.component(&c.start_element, &shown)?, lookup.component(&c.end_element, &shown)?);
            let (output, input) = (lookup.variable(from, &c.start_connector)?, lookup.variable(to, &c.end_connector)?);
            let refuse = |why: String| Err(CosimError::Wiring(format!("connection {shown}: {why}")));
            if output.causality != Causality::Output {
                return refuse(format!("{}.{} is {}, not an output", c.start_element, output.name, output.causality));
            }
            if input.causality != Causality::Input {
                return refuse(format!("{}.{} is {}, not an input", c.end_element, input.name, input.causality));
            }
            if !output.value_type.connects_to(input.value_type) || output.value_type == ValueType::String {
                return refuse(format!("a {} output cannot drive a {} input", output.value_type, input.value_type));
            }
            if output.value_type != ValueType::Real && (c.factor != 1.0 || c.offset != 0.0) {
                return refuse("a linear transformation applies to Real connections only".into());
            }
            if let Some(earlier) = wiring.connected_inputs.insert((to, input.value_reference), shown.clone()) {
                return refuse(format!("{}.{} is already driven by {earlier}", c.end_element, input.name));
            }
            wiring.routes.push(Route {
                from: (from, wiring.outputs[from].slot(&output)),
                to: (to, wiring.inputs[to].slot(&input)),
                factor: c.factor,
                offset: c.offset,
            });
        }
        Ok(wiring)
    }
}

type RecordSlots = Vec<(usize, (ValueType, usize))>;

/// The recorded variables (default: every connected output): their names, per-component
/// buffers and slots.
fn recording(
    lookup: &Lookup,
    structure: &SystemStructure,
    options: &Options,
) -> Result<(Vec<VariablePath>, Vec<Channels>, RecordSlots), CosimError> {
    let wanted: Vec<VariablePath> = match &options.record {
        Some(list) => list.clone(),
        None => {
            let mut all = Vec::new();
            let mut seen = std::collections::HashSet::new();
            for c in &structure.connections {
                if seen.insert((c.start_element.as_str(), c.start_connector.as_str())) {
                    all.push(VariablePath { component: c.start_element.clone(), variable: c.start_connector.clone() });
                }
            }
            all
        }
    };
    let mut asked = std::collections::HashSet::new();
    if let Some(twice) = wanted.iter().find(|p| !asked.insert(*p)) {
        return Err(CosimError::Wiring(format!("--record {twice} is asked for twice")));
    }
    let mut recorded: Vec<Channels> = (0..lookup.names.len()).map(|_| Channels::default()).collect();
    let mut slots = Vec::with_capacity(wanted.len());
    for p in &wanted {
        let component = lookup.component(&p.component, &format!("--record {p}"))?;
        let v = lookup.variable(component, &p.variable)?;
        if v.value_type == ValueType::String {
            return Err(CosimError::Wiring(format!("--record {p}: String variables cannot be recorded")));
        }
        slots.push((component, recorded[component].slot(&v)));
    }
    Ok((wanted, recorded, slots))
}

/// Sets the values, each later one winning: the SSD's bindings, the parameter sets, the
/// settings (which may not name a connected input).
fn assign_values(
    lookup: &Lookup,
    instances: &mut [Instance],
    structure: &SystemStructure,
    options: &Options,
    connected_inputs: &HashMap<(usize, u32), String>,
) -> Result<(), CosimError> {
    let mut assignments: Vec<(usize, String, ParameterValue)> = Vec::new();
    for (k, component) in structure.components.iter().enumerate() {
        for (name, value) in &component.parameters {
            assignments.push((k, name.clone(), value.clone()));
        }
    }
    for (component, path) in &options.parameter_sets {
        let shown = format!("--parameter-set {}", path.display());
        for (name, value) in ssd::read_parameter_set(path)? {
            let (k, name) = match component {
                Some(component) => (lookup.component(component, &shown)?, name),
                None => {
                    let target = VariablePath::parse(&name).map_err(|_| {
                        CosimError::Wiring(format!("{shown}: parameter \"{name}\" is not Component.variable (a set for one component is given as COMPONENT=FILE.ssv)"))
                    })?;
                    (lookup.component(&target.component, &shown)?, target.variable)
                }
            };
            assignments.push((k, name, value));
        }
    }
    for (k, name, value) in &assignments {
        let v = lookup.variable(*k, name)?;
        apply(&mut instances[*k], &v, &Parsed::Typed(value.clone()))?;
    }
    for setting in &options.settings {
        let k = lookup.component(&setting.target.component, &format!("--set {}", setting.target))?;
        let v = lookup.variable(k, &setting.target.variable)?;
        if let Some(connection) = connected_inputs.get(&(k, v.value_reference)) {
            return Err(CosimError::Wiring(format!(
                "--set {}: the input is driven by the connection {connection}, which would overwrite the value",
                setting.target
            )));
        }
        apply(&mut instances[k], &v, &Parsed::Text(&setting.value))?;
    }
    Ok(())
}

/// A variable of one component: (component, position in its FMU's description).
type Node = (usize, usize);

/// Which outputs of an FMU depend directly on which inputs (its ModelStructure, by input).
struct Feedthrough {
    /// Outputs whose dependencies the FMU does not list: they may depend on every input.
    from_every_input: Vec<usize>,
    by_input: HashMap<usize, Vec<usize>>,
}

impl Feedthrough {
    fn of(description: &fmu::ModelDescription) -> Feedthrough {
        let mut feedthrough = Feedthrough { from_every_input: Vec::new(), by_input: HashMap::new() };
        for (output, v) in description.variables.iter().enumerate().filter(|(_, v)| v.causality == Causality::Output) {
            match &v.depends_on {
                None => feedthrough.from_every_input.push(output),
                Some(inputs) => {
                    for &input in inputs {
                        feedthrough.by_input.entry(input).or_default().push(output);
                    }
                }
            }
        }
        feedthrough
    }
}

/// The longest path through the graph, counted in edges between components (an edge inside
/// one component counts nothing), by an explicit-stack depth-first search: a system of a
/// hundred thousand components in a chain must not overflow the call stack. A node met again
/// on the current path closes a cycle, returned as Err with its nodes in order.
fn longest_path(edges: &HashMap<Node, Vec<Node>>, starts: &[Node]) -> Result<usize, Vec<Node>> {
    enum Mark {
        OnPath,
        Done(usize),
    }
    let through = |a: Node, b: Node| usize::from(a.0 != b.0);
    let mut marks: HashMap<Node, Mark> = HashMap::new();
    let mut longest = 0;
    for &start in starts {
        if marks.contains_key(&start) {
            continue;
        }
        // Each frame: the node, the next of its edges to follow, the longest path found from it.
        let mut stack: Vec<(Node, usize, usize)> = vec![(start, 0, 0)];
        marks.insert(start, Mark::OnPath);
        while let Some(&(node, next, best)) = stack.last() {
            let out = edges.get(&node).map(Vec::as_slice).unwrap_or(&[]);
            if let Some(&child) = out.get(next) {
                if let Some(top) = stack.last_mut() {
                    top.1 += 1;
                }
                match marks.get(&child) {
                    Some(Mark::OnPath) => {
                        let at = stack.iter().position(|frame| frame.0 == child).unwrap_or(0);
                        let mut cycle: Vec<Node> = stack[at..].iter().map(|frame| frame.0).collect();
                        cycle.push(child);
                        return Err(cycle);
                    }
                    Some(Mark::Done(length)) => {
                        let length = through(node, child) + length;
                        if let Some(top) = stack.last_mut() {
                            top.2 = top.2.max(length);
                        }
                    }
                    None => {
                        marks.insert(child, Mark::OnPath);
                        stack.push((child, 0, 0));
                    }
                }
            } else {
                stack.pop();
                marks.insert(node, Mark::Done(best));
                longest = longest.max(best);
                if let Some(parent) = stack.last_mut() {
                    parent.2 = parent.2.max(through(parent.0, node) + best);
                }
            }
        }
    }
    Ok(longest)
}

/// The dependencies of a system: between components (who drives whom) and between variables
/// (connections, and each FMU's direct feedthrough from its ModelStructure).
struct Graph {
    /// The components each component drives, in declaration order.
    drives: Vec<Vec<usize>>,
    longest_feedthrough_chain: usize,
}

impl Graph {
    fn of(lookup: &Lookup, structure: &SystemStructure) -> Result<Graph, CosimError> {
        let (fmus, names) = (&lookup.fmus, lookup.names);
        let count = names.len();
        let mut drives = vec![Vec::new(); count];
        // Variable nodes (component, position in its description), and their edges.
        let mut edges: HashMap<Node, Vec<Node>> = HashMap::new();
        let mut connected_inputs: Vec<Node> = Vec::new();
        for c in &structure.connections {
            let (Some(&from), Some(&to)) =
                (lookup.index.get(c.start_element.as_str()), lookup.index.get(c.end_element.as_str()))
            else {
                continue;
            };
            drives[from].push(to);
            let (output, input) =
                (fmus[from].description.position(&c.start_connector), fmus[to].description.position(&c.end_connector));
            if let (Some(output), Some(input)) = (output, input) {
                edges.entry((from, output)).or_default().push((to, input));
                connected_inputs.push((to, input));
            }
        }
        for list in &mut drives {
            list.sort_unstable();
            list.dedup();
        }
        // Inside each FMU: a connected input reaches the outputs that depend on it directly,
        // from each FMU's ModelStructure read once into an index by input.
        let mut feedthrough: HashMap<*const Fmu, Feedthrough> = HashMap::new();
        for &(k, input) in &connected_inputs {
            let of_fmu =
                feedthrough.entry(Arc::as_ptr(&fmus[k])).or_insert_with(|| Feedthrough::of(&fmus[k].description));
            let mut reached: Vec<usize> = of_fmu.from_every_input.clone();
            reached.extend(of_fmu.by_input.get(&input).into_iter().flatten());
            reached.sort_unstable();
            edges.entry((k, input)).or_default().extend(reached.into_iter().map(|output| (k, output)));
        }
        let name = |(k, v): Node| format!("{}.{}", names[k], fmus[k].description.variables[v].name);
        let mut starts: Vec<Node> = edges.keys().copied().collect();
        starts.sort_unstable();
        let chain = longest_path(&edges, &starts).map_err(|cycle| {
            let names: Vec<String> = cycle.into_iter().map(name).collect();
            CosimError::Wiring(format!(
                "algebraic loop: {} (each output depends directly on the input before it; a fixed-step master cannot solve it)",
                names.join(" -> ")
            ))
        })?;
        Ok(Graph { drives, longest_feedthrough_chain: chain })
    }

    /// A topological order of the components (sources first); where a feedback loop leaves no
    /// component free, the one declared first among those waiting is taken next, which opens
    /// the loop there. Ties go to the order of declaration.
    fn stepping_order(&self) -> Vec<usize> {
        use std::cmp::Reverse;
        let count = self.drives.len();
        let mut waiting_on = vec![0usize; count];
        for list in &self.drives {
            for &to in list {
                waiting_on[to] += 1;
            }
        }
        // The free components by declaration (a heap of the smallest index), and a cursor over
        // the declaration order for the component that opens a loop.
        let mut free: std::collections::BinaryHeap<Reverse<usize>> =
            (0..count).filter(|&k| waiting_on[k] == 0).map(Reverse).collect();
        let mut done = vec![false; count];
        let mut first_waiting = 0;
        let mut order = Vec::with_capacity(count);
        while order.len() < count {
            let next = loop {
                match free.pop() {
                    Some(Reverse(k)) if !done[k] => break k,
                    Some(_) => continue,
                    None => {
                        while done[first_waiting] {
                            first_waiting += 1;
                        }
                        break first_waiting;
                    }
                }
            };
            done[next] = true;
            order.push(next);
            for &to in &self.drives[next] {
                waiting_on[to] = waiting_on[to].saturating_sub(1);
                if waiting_on[to] == 0 && !done[to] {
                    free.push(Reverse(to));
                }
            }
        }
        order
    }
}

/// A value to set: from an SSD or .ssv (typed), or from the command line (text, parsed by
/// the variable's type).
enum Parsed<'a> {
    Typed(ParameterValue),
    Text(&'a str),
}

/// A value for one variable, of the variable's type.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    Real(f64),
    /// An Integer's or an Enumeration's value.
    Integer(i32),
    Boolean(bool),
}

/// `text` read as a value of `v` (a variable of `description`), as `--set` and a campaign's
/// values give it: a finite number for a Real, a whole number for an Integer, an item's name or
/// number for an Enumeration, true/false/1/0 for a Boolean. `target` names the variable in the
/// message. The campaign's checks call this too, so that what `check` accepts, a run can set.
pub fn parse_value(
    description: &fmu::ModelDescription,
    v: &ScalarVariable,
    target: &str,
    text: &str,
) -> Result<Value, CosimError> {
    v.settable(false).map_err(|why| CosimError::Wiring(format!("{target} {why}")))?;
    let wrong = || CosimError::Wiring(format!("{target} is {}; \"{text}\" does not fit it", v.value_type));
    match v.value_type {
        ValueType::Real => text.trim().parse::<f64>().ok().filter(|x| x.is_finite()).map(Value::Real).ok_or_else(wrong),
        ValueType::Integer | ValueType::Enumeration => {
            integer_value(description.items_of(v), v, target, text).map(Value::Integer)
        }
        ValueType::Boolean => match text.trim() {
            "true" | "1" => Ok(Value::Boolean(true)),
            "false" | "0" => Ok(Value::Boolean(false)),
            _ => Err(wrong()),
        },
        ValueType::String => {
            Err(CosimError::Wiring(format!("{target}: String variables cannot be set by this master")))
        }
    }
}

fn apply(instance: &mut Instance, v: &ScalarVariable, value: &Parsed) -> Result<(), CosimError> {
    let target = format!("{}.{}", instance.name, v.name);
    let wrong = |given: &str| CosimError::Wiring(format!("{target} is {}; {given} does not fit it", v.value_type));
    let typed = match value {
        Parsed::Text(text) => parse_value(&instance.fmu.description, v, &target, text)?,
        Parsed::Typed(given) => {
            v.settable(false).map_err(|why| CosimError::Wiring(format!("{target} {why}")))?;
            match (v.value_type, given) {
                (ValueType::Real, ParameterValue::Real(x)) => Value::Real(*x),
                (ValueType::Real, ParameterValue::Integer(i)) => Value::Real(f64::from(*i)),
                (ValueType::Integer | ValueType::Enumeration, ParameterValue::Integer(i)) => Value::Integer(*i),
                (ValueType::Integer | ValueType::Enumeration, ParameterValue::Enumeration(name)) => {
                    Value::Integer(integer_value(instance.fmu.description.items_of(v), v, &target, name)?)
                }
                (ValueType::Boolean, ParameterValue::Boolean(b)) => Value::Boolean(*b),
                (ValueType::String, _) => {
                    return Err(CosimError::Wiring(format!("{target}: String variables cannot be set by this master")))
                }
                (_, other) => return Err(wrong(&format!("{other:?}"))),
            }
        }
    };
    let vr = [v.value_reference];
    match typed {
        Value::Real(x) => instance.set_real(&vr, &[x]),
        Value::Integer(i) => instance.set_integer(&vr, &[i]),
        Value::Boolean(b) => instance.set_boolean(&vr, &[b as i32]),
    }
    .map_err(|e| match e {
        CosimError::Refused { component, function, time, message } => {
            CosimError::Refused { component, function, time, message: format!("setting {}: {message}", v.name) }
        }
        other => other,
    })
}

/// An Integer's or Enumeration's value from text: an item's name (an Enumeration's) or a
/// whole number.
fn integer_value(items: &[(String, i32)], v: &ScalarVariable, target: &str, text: &str) -> Result<i32, CosimError> {
    let text = text.trim();
    if let Some((_, value)) = items.iter().find(|(name, _)| name == text) {
        return Ok(*value);
    }
    let whole = text.parse::<f64>().ok().filter(|x| x.fract() == 0.0 && x.abs() <= f64::from(i32::MAX));
    match whole {
        Some(x) => Ok(x as i32),
        None if v.value_type == ValueType::Enumeration => {
            let known: Vec<String> = items.iter().map(|(n, k)| format!("{n} = {k}")).collect();
            Err(CosimError::Wiring(format!("{target}: \"{text}\" is not an item ({})", known.join(", "))))
        }
        None => Err(CosimError::Wiring(format!("{target} is Integer; \"{text}\" is not a whole number"))),
    }
}

/// Writes the recorded values as CSV: `time`, then one column per variable named
/// `Component.variable` (quoted, and guarded against spreadsheet formulas, as `io::csv` does);
/// every number in the shortest form that reads back to the same bits.
///
/// The file is written under a temporary name of its own beside the target and renamed when
/// finished, also after a failed run (then it holds every communication point up to the last
/// good one), so that two runs with the same output never cross their data and a reader never
/// sees half a file. A target that is a device or a pipe (`/dev/stdout`, a FIFO) is written to
/// directly instead of being replaced.
pub struct CsvWriter {
    path: PathBuf,
    /// The temporary file, until it takes the target's name; `None` for a device or a pipe.
    partial: Option<PathBuf>,
    out: std::io::BufWriter<std::fs::File>,
    line: String,
}

impl CsvWriter {
    pub fn create(path: &Path, names: &[VariablePath]) -> Result<Self, CosimError> {
        let fail = |e: std::io::Error| CosimError::Output { path: path.to_path_buf(), reason: e.to_string() };
        let (partial, file) = if mvms_files::atomic::is_special(path) {
            (None, std::fs::OpenOptions::new().write(true).open(path).map_err(fail)?)
        } else {
            let (partial, file) = mvms_files::atomic::temporary_beside(path).map_err(fail)?;
            scratch::track(&partial);
            (Some(partial), file)
        };
        let mut writer =
            CsvWriter { path: path.to_path_buf(), partial, out: std::io::BufWriter::new(file), line: String::new() };
        let header: Vec<String> =
            std::iter::once("time".to_string()).chain(names.iter().map(|n| n.to_string())).collect();
        writer.line = mvms_files::csv::line(&header);
        writer.write_line()?;
        Ok(writer)
    }

    fn write_line(&mut self) -> Result<(), CosimError> {
        use std::io::Write;
        self.line.push('\n');
        self.out
            .write_all(self.line.as_bytes())
            .map_err(|e| CosimError::Output { path: self.path.clone(), reason: e.to_string() })?;
        self.line.clear();
        Ok(())
    }

    /// Flushes and moves the file into place.
    pub fn finish(mut self) -> Result<(), CosimError> {
        use std::io::Write;
        let fail =
            |e: std::io::Error, path: &Path| CosimError::Output { path: path.to_path_buf(), reason: e.to_string() };
        self.out.flush().map_err(|e| fail(e, &self.path))?;
        let Some(partial) = self.partial.take() else { return Ok(()) };
        self.out.get_ref().sync_all().map_err(|e| fail(e, &self.path))?;
        let renamed = std::fs::rename(&partial, &self.path).map_err(|e| fail(e, &self.path));
        if renamed.is_err() {
            let _ = std::fs::remove_file(&partial);
        }
        scratch::untrack(&partial);
        renamed
    }
}

impl Drop for CsvWriter {
    /// A writer dropped without `finish` (a failed header, a panic) leaves no temporary file.
    fn drop(&mut self) {
        if let Some(partial) = self.partial.take() {
            let _ = std::fs::remove_file(&partial);
            scratch::untrack(&partial);
        }
    }
}

impl Observer for CsvWriter {
    fn record(&mut self, time: f64, values: &[f64]) -> Result<(), CosimError> {
        number(&mut self.line, time);
        for &v in values {
            self.line.push(',');
            number(&mut self.line, v);
        }
        self.write_line()
    }
}

/// The shortest decimal that reads back to the same bits: plain between 1e-5 and 1e16, with
/// an exponent outside (Rust's plain form of 1e300 has 301 digits).
fn number(line: &mut String, v: f64) {
    use std::fmt::Write;
    let magnitude = v.abs();
    let _ = if v == 0.0 || (1e-5..1e16).contains(&magnitude) { write!(line, "{v}") } else { write!(line, "{v:e}") };
}

#[cfg(test)]
mod tests {
    use super::*;

    const DESCRIPTION: &str = r#"<fmiModelDescription fmiVersion="2.0" modelName="m" guid="{g}">
        <CoSimulation modelIdentifier="m"/>
        <TypeDefinitions><SimpleType name="Mode"><Enumeration>
          <Item name="force" value="1"/><Item name="voltage" value="2"/></Enumeration></SimpleType></TypeDefinitions>
        <ModelVariables>
          <ScalarVariable name="mode" valueReference="3" causality="parameter" variability="fixed"><Enumeration declaredType="Mode" start="1"/></ScalarVariable>
          <ScalarVariable name="n" valueReference="4" causality="parameter" variability="fixed"><Integer start="1"/></ScalarVariable>
          <ScalarVariable name="y" valueReference="0" causality="output"><Real/></ScalarVariable>
        </ModelVariables></fmiModelDescription>"#;

    #[test]
    fn enumerations_are_set_by_item_name_or_number() {
        let d = fmu::ModelDescription::parse(DESCRIPTION).unwrap();
        let mode = d.variable("mode").unwrap();
        assert_eq!(mode.value_type, ValueType::Enumeration);
        assert_eq!(integer_value(d.items_of(mode), mode, "c.mode", "voltage").unwrap(), 2);
        assert_eq!(integer_value(d.items_of(mode), mode, "c.mode", "1").unwrap(), 1);
        let e = integer_value(d.items_of(mode), mode, "c.mode", "sticky").unwrap_err().to_string();
        assert_eq!(e, "c.mode: \"sticky\" is not an item (force = 1, voltage = 2)");
        let n = d.variable("n").unwrap();
        assert!(integer_value(d.items_of(n), n, "c.n", "1.5").is_err());
        assert_eq!(d.variable("y").unwrap().causality, Causality::Output);
    }

    #[test]
    fn absent_causality_and_variability_take_the_standards_defaults_and_wrong_ones_are_refused() {
        let d = fmu::ModelDescription::parse(DESCRIPTION).unwrap();
        // y says neither its variability nor (here) anything else: FMI 2.0's defaults.
        assert_eq!(d.variable("y").unwrap().variability, fmi2_schema::Variability::Continuous);
        let local = DESCRIPTION.replace(r#" causality="output""#, "");
        assert_eq!(fmu::ModelDescription::parse(&local).unwrap().variable("y").unwrap().causality, Causality::Local);
        let shouted = DESCRIPTION.replace(r#"causality="output""#, r#"causality="Output""#);
        let e = fmu::ModelDescription::parse(&shouted).unwrap_err();
        assert!(e.starts_with("byte ") && e.ends_with("\"Output\" is not an FMI 2.0 causality"), "{e}");
        let wrong = DESCRIPTION.replace(r#"variability="fixed"><Integer"#, r#"variability="sometimes"><Integer"#);
        let e = fmu::ModelDescription::parse(&wrong).unwrap_err();
        assert!(e.ends_with("\"sometimes\" is not an FMI 2.0 variability"), "{e}");
    }

    #[test]
    fn the_master_sets_parameters_and_unconnected_inputs_only_and_says_why_not() {
        let d = fmu::ModelDescription::parse(DESCRIPTION).unwrap();
        let mode = d.variable("mode").unwrap();
        assert_eq!(mode.settable(false), Ok(()));
        assert_eq!(mode.settable(true), Ok(()), "a parameter is never connected, so the flag cannot refuse it");
        let y = d.variable("y").unwrap();
        assert_eq!(y.settable(false), Err(fmu::NotSettable::Causality(Causality::Output)));
        let input = ScalarVariable { causality: Causality::Input, ..y.clone() };
        assert_eq!(input.settable(false), Ok(()));
        assert_eq!(input.settable(true), Err(fmu::NotSettable::ConnectedInput));
        let text = ScalarVariable { value_type: ValueType::String, ..input.clone() };
        assert_eq!(text.settable(false), Err(fmu::NotSettable::String));
        let e = parse_value(&d, y, "c.y", "1").unwrap_err().to_string();
        assert_eq!(e, "c.y is output: only parameters and inputs can be set");
    }

    #[test]
    fn descriptions_that_cannot_run_are_refused() {
        let me =
            DESCRIPTION.replace(r#"<CoSimulation modelIdentifier="m"/>"#, r#"<ModelExchange modelIdentifier="m"/>"#);
        assert!(fmu::ModelDescription::parse(&me).unwrap_err().contains("Model Exchange"));
        let fmi3 = DESCRIPTION.replace(r#"fmiVersion="2.0""#, r#"fmiVersion="3.0""#);
        assert!(fmu::ModelDescription::parse(&fmi3).unwrap_err().contains("FMI 2.0"));
    }

    #[test]
    fn a_million_node_chain_is_walked_without_recursion_and_a_cycle_is_named() {
        // A chain that crosses a component at every edge: its longest path is its length.
        let n = 1_000_000;
        let edges: HashMap<Node, Vec<Node>> = (0..n).map(|k| ((k, 0), vec![(k + 1, 0)])).collect();
        assert_eq!(longest_path(&edges, &[(0, 0)]), Ok(n));
        // Edges inside one component count nothing.
        let inside: HashMap<Node, Vec<Node>> = HashMap::from([((0, 0), vec![(0, 1)]), ((0, 1), vec![(1, 0)])]);
        assert_eq!(longest_path(&inside, &[(0, 0)]), Ok(1));
        let mut cyclic = edges.clone();
        cyclic.insert((n, 0), vec![(n - 2, 0)]);
        assert_eq!(longest_path(&cyclic, &[(0, 0)]), Err(vec![(n - 2, 0), (n - 1, 0), (n, 0), (n - 2, 0)]));
    }

    /// The documented rule of the stepping order, as plainly as it can be written: the first
    /// free component by declaration, else the first not yet taken.
    fn order_by_the_rule(drives: &[Vec<usize>]) -> Vec<usize> {
        let count = drives.len();
        let mut waiting_on = vec![0usize; count];
        for list in drives {
            for &to in list {
                waiting_on[to] += 1;
            }
        }
        let mut done = vec![false; count];
        let mut order = Vec::new();
        while order.len() < count {
            let next = (0..count)
                .find(|&k| !done[k] && waiting_on[k] == 0)
                .or_else(|| (0..count).find(|&k| !done[k]))
                .unwrap();
            done[next] = true;
            order.push(next);
            for &to in &drives[next] {
                waiting_on[to] = waiting_on[to].saturating_sub(1);
            }
        }
        order
    }

    #[test]
    fn the_stepping_order_follows_its_rule_on_graphs_with_loops() {
        // Pseudo-random graphs (a fixed linear congruential sequence), loops included.
        let mut state: u64 = 12345;
        let mut next = |m: usize| {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 33) as usize % m
        };
        for _ in 0..200 {
            let count = 1 + next(12);
            let mut drives = vec![Vec::new(); count];
            for _ in 0..next(3 * count + 1) {
                let (from, to) = (next(count), next(count));
                if from != to && !drives[from].contains(&to) {
                    drives[from].push(to);
                }
            }
            for list in &mut drives {
                list.sort_unstable();
            }
            let graph = Graph { drives: drives.clone(), longest_feedthrough_chain: 0 };
            assert_eq!(graph.stepping_order(), order_by_the_rule(&drives), "{drives:?}");
        }
    }

    #[test]
    fn numbers_are_written_to_read_back_to_the_same_bits() {
        for v in [0.0, -0.0, 1e-300, 1.5, 0.1 + 0.2, 1e300, f64::MIN_POSITIVE, -123456.789e-7, 2.5e15, 1e16] {
            let mut line = String::new();
            number(&mut line, v);
            assert_eq!(line.parse::<f64>().unwrap().to_bits(), v.to_bits(), "{line}");
            assert!(line.len() < 26, "{line}");
        }
    }
}
