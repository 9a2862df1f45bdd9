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
mod observers;
mod order;
mod parallel;
pub mod scratch;
pub mod ssd;
mod values;
pub mod xml;

pub use observers::{CsvWriter, History, Observer};
pub use values::{parse_value, Value};

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use fmi2_schema::{Causality, ValueType};
use fmu::{Fmu, Instance, ScalarVariable};
use order::Graph;
use ssd::{SsdError, SystemStructure};
use values::assign_values;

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
