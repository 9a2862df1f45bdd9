//! A fixed-step co-simulation master for SSP systems of FMI 2.0 and FMI 3.0 Co-Simulation FMUs
//! (docs/simulate.md, "FMI 3.0 FMUs"): what
//! `mvms simulate` runs, and what the campaign runner and the benches call. It knows nothing
//! of the MVMS: any FMU with a binary for this platform runs.
//!
//! The algorithm is libcosim's fixed-step Jacobi (docs/simulate.md): every FMU steps from the
//! same instant with the inputs of the last communication point, then every connection
//! transfers. Time is counted in integer nanoseconds, as libcosim counts it, so the instants
//! passed to the FMUs are libcosim's to the bit.

mod algorithms;
pub mod archive;
pub mod campaign;
mod experiment;
pub mod fmu;
mod loading;
mod observers;
mod order;
mod parallel;
pub mod scratch;
pub mod ssd;
mod values;
mod wiring;
pub mod xml;

pub use experiment::Experiment;
use experiment::NANOSECONDS;
pub use loading::FmuCache;
pub use observers::{CsvWriter, History, Observer};
pub use values::{parse_value, Value};

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use fmi2_schema::ValueType;
use fmu::Instance;
use loading::instantiate;
use order::Graph;
use ssd::{SsdError, SystemStructure};
use values::assign_values;
use wiring::{index_of, recording, Channels, Lookup, Route, Wiring};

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
    /// `Component.variable`, split at the first dot (a variable's name may hold dots).
    ///
    /// # Errors
    /// [`CosimError::Wiring`] for a text without a dot or with an empty side.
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
    ///
    /// # Errors
    /// [`CosimError::Wiring`] for a text without `=` or whose target is not
    /// `Component.variable`.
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
    /// Reads an SSD, or an `.ssp` unpacked into a scratch folder that lives as long as the
    /// system, with the parameter sets its bindings name.
    ///
    /// # Errors
    /// [`CosimError::System`] naming the file and the place for an archive or SSD that cannot
    /// be read or does not follow docs/simulate.md; the SSD reader's errors for its contents.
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
///
/// # Errors
/// [`CosimError::Output`] naming the option and the input it would overwrite.
pub fn refuse_overwriting(output: &Path, option: &str, inputs: &[PathBuf]) -> Result<(), CosimError> {
    match inputs.iter().find(|input| same_file(output, input)) {
        Some(input) => Err(CosimError::Output {
            path: output.to_path_buf(),
            reason: format!("{option} names {}, which this run reads; write the output elsewhere", input.display()),
        }),
        None => Ok(()),
    }
}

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
    /// The recorded points are the means over each interval of `record_every` steps
    /// ([`observers::IntervalMean`]).
    record_mean: bool,
    threads: usize,
    row: Vec<f64>,
}

impl Simulation {
    /// Loads every FMU (each file once), checks every connection, setting and record request
    /// against the FMUs' descriptions, instantiates and initialises.
    ///
    /// # Errors
    /// Every refusal of docs/simulate.md: an FMU that cannot be loaded, a connection, setting
    /// or record request its description does not allow, an instance that refuses to
    /// instantiate or initialise, each naming the component and the variable.
    pub fn new(system: &System, options: &Options) -> Result<Simulation, CosimError> {
        Simulation::with_fmus(system, options, &FmuCache::default())
    }

    /// As [`Simulation::new`], taking FMUs already loaded from `cache` (and leaving there those
    /// it loads): a campaign unpacks each FMU once, not once a case.
    ///
    /// # Errors
    /// As [`Simulation::new`].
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
        self.routes[r].carry(&self.outputs, &mut self.inputs)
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

    fn sample(&mut self, k: u64, observer: &mut dyn Observer) -> Result<(), CosimError> {
        self.read_row(k)?;
        observer.record(self.time(k), &self.row)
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
    ///
    /// # Errors
    /// The first FMU call that fails (naming the component, the call and the time), a value
    /// that is not finite, or the observer's own error.
    pub fn run(&mut self, observer: &mut dyn Observer, progress: &mut dyn FnMut(f64)) -> Result<(), CosimError> {
        self.sample(0, observer)?;
        self.transfer(Some(self.time(0)))?;
        if self.means_recorded() {
            // Every point after the first goes into the means.
            let mut means = observers::IntervalMean::new(observer, self.record_every as usize);
            self.run_steps(&mut means, progress)
        } else {
            self.run_steps(observer, progress)
        }
    }

    fn means_recorded(&self) -> bool {
        self.record_mean && self.record_every > 1
    }

    /// Steps 1 to the last, on this thread or on lanes.
    fn run_steps(&mut self, observer: &mut dyn Observer, progress: &mut dyn FnMut(f64)) -> Result<(), CosimError> {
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
        let mut seconds_per_step = [serial, 0.0];
        seconds_per_step[1] = self.run_timed(&lanes, true, calibrated + 1, tried, observer, progress)?;
        // The rest in stretches of REVIEW_STEPS on the faster way, each followed by a trial of
        // the other: a second core that a busy host takes away (or gives back) mid-run moves
        // the run back to one thread (or onto the lanes) within a stretch.
        let mut done = tried;
        while done < self.steps {
            let on_lanes = seconds_per_step[1] < seconds_per_step[0];
            let stretch = self.steps.min(done + parallel::REVIEW_STEPS);
            seconds_per_step[usize::from(on_lanes)] =
                self.run_timed(&lanes, on_lanes, done + 1, stretch, observer, progress)?;
            let trial = self.steps.min(stretch + parallel::TRIAL_STEPS);
            if trial > stretch {
                seconds_per_step[usize::from(!on_lanes)] =
                    self.run_timed(&lanes, !on_lanes, stretch + 1, trial, observer, progress)?;
            }
            done = trial;
        }
        Ok(())
    }

    /// Steps `first..=last` on the lanes or on this thread; returns the wall seconds a step.
    fn run_timed(
        &mut self,
        lanes: &[Vec<usize>],
        on_lanes: bool,
        first: u64,
        last: u64,
        observer: &mut dyn Observer,
        progress: &mut dyn FnMut(f64),
    ) -> Result<f64, CosimError> {
        let begin = std::time::Instant::now();
        if on_lanes {
            self.run_lanes(lanes, first, last, observer, progress)?;
        } else {
            self.run_serial(first, last, None, observer, progress)?;
        }
        Ok(begin.elapsed().as_secs_f64() / (last + 1 - first) as f64)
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
        let algorithm = self.algorithm.stepping();
        for k in first..=last {
            let timed = costs.is_some() && k > parallel::WARM_UP_STEPS;
            let begin = timed.then(std::time::Instant::now);
            algorithm.step(self, k, if timed { costs.as_deref_mut() } else { None })?;
            self.after_step(k, observer)?;
            algorithm.after_recording(self, k)?;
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
        if self.means_recorded() || k.is_multiple_of(self.record_every) {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_variable_path_is_component_dot_variable_split_at_the_first_dot() {
        let path = VariablePath::parse("plant.f_c_ACT_VB_L_+X").unwrap();
        assert_eq!((path.component.as_str(), path.variable.as_str()), ("plant", "f_c_ACT_VB_L_+X"));
        // A variable's own name may hold dots (structured names): only the first one splits.
        assert_eq!(VariablePath::parse("c.a.b").unwrap().variable, "a.b");
        assert_eq!(path.to_string(), "plant.f_c_ACT_VB_L_+X");
        for bad in ["plant", ".y", "plant.", ""] {
            let refused = VariablePath::parse(bad).unwrap_err().to_string();
            assert_eq!(refused, format!("\"{bad}\" is not Component.variable"));
        }
    }

    #[test]
    fn a_setting_is_a_path_and_a_value_around_the_first_equals_sign() {
        let s = Setting::parse(" skyhook.g = 824.83 ").unwrap();
        assert_eq!((s.target.to_string(), s.value.as_str()), ("skyhook.g".to_string(), "824.83"));
        assert_eq!(Setting::parse("c.mode=a=b").unwrap().value, "a=b");
        assert!(Setting::parse("skyhook.g").unwrap_err().to_string().contains("is not Component.variable=value"));
        assert!(Setting::parse("g=1").unwrap_err().to_string().contains("\"g\" is not Component.variable"));
    }

    #[test]
    fn an_output_that_is_an_input_under_another_name_is_refused() {
        let folder = std::env::temp_dir().join(format!("mvms-cosim-lib-{}", std::process::id()));
        std::fs::create_dir_all(folder.join("sub")).unwrap();
        let input = folder.join("system.ssd");
        std::fs::write(&input, "").unwrap();
        let same = folder.join("sub/../system.ssd");
        assert!(same_file(&input, &same));
        let refused = refuse_overwriting(&same, "--output", std::slice::from_ref(&input)).unwrap_err().to_string();
        assert!(refused.contains("--output names") && refused.contains("which this run reads"), "{refused}");
        // A file that does not exist yet is no input.
        assert!(refuse_overwriting(&folder.join("run.csv"), "--output", &[input]).is_ok());
        std::fs::remove_dir_all(&folder).unwrap();
    }
}
