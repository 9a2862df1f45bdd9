//! The Jacobi step on several threads (docs/simulate.md, "Threads").
//!
//! Under Jacobi every component steps from the same instant with inputs fixed at the last
//! communication point, so the components of one step are independent: FMI 2.0 lets
//! different instances run on different threads at once, and one instance move between
//! threads between calls. The components are split into lanes of about equal cost, one per
//! thread; each step, every lane (the calling thread runs the first) writes its components'
//! inputs, steps them and reads their outputs, and the calling thread then records and routes
//! every connection, alone, while the other lanes wait. The values each FMU sees, and so the
//! results, are the bits of the one-thread run in any split.
//!
//! The split is kept only while it pays: after the one-thread steps that time the components,
//! a trial of [`TRIAL_STEPS`] steps runs on the lanes, and the run goes on whichever took less
//! time a step, for [`REVIEW_STEPS`] steps; then the other way has a trial again, and so on.
//! On a virtual machine whose second core the host gives and takes, a choice made once at the
//! start could cost a long run a fifth of its time.
//!
//! The lanes meet twice a step. A meeting is a counter each side publishes with release
//! ordering and the other spins on with acquire ordering (a step of the loops here lasts a few
//! microseconds, too short to park a thread and wake it again); a side that has spun for long
//! yields its core, so that more threads than cores stay correct, only slower.

use std::sync::atomic::{AtomicPtr, AtomicU64, Ordering};
use std::sync::Mutex;

use super::wiring::Channels;
use super::{CosimError, Instance};

/// How many steps run on one thread first, each component's step timed after the first
/// [`WARM_UP_STEPS`], to split them.
pub(super) const CALIBRATION_STEPS: u64 = 250;
pub(super) const WARM_UP_STEPS: u64 = 50;
/// How many steps then run on the lanes as a trial: the rest runs on the lanes only if they
/// took less time a step than the one thread did. Meeting twice a step costs what it costs on
/// the machine at hand (more between the virtual cores of a busy host), and a loop whose
/// costliest component is most of it gains little from a second lane.
pub(super) const TRIAL_STEPS: u64 = 2000;
/// How many steps run on the faster way before the other is tried again: a trial costs at most
/// about a fiftieth of a stretch, and a stretch is about a second of the six-DoF loops' wall time.
pub(super) const REVIEW_STEPS: u64 = 100_000;

/// The posted step number that tells the other lanes to stop.
const STOP: u64 = u64::MAX;

/// Splits components of the given costs into at most `lanes` lanes of about equal total cost:
/// the costliest first, each to the lane with the least so far (longest processing time first;
/// ties to the lowest lane). Every lane is in component order; empty lanes are dropped.
pub(super) fn partition(costs: &[f64], lanes: usize) -> Vec<Vec<usize>> {
    let lanes = lanes.clamp(1, costs.len().max(1));
    let mut order: Vec<usize> = (0..costs.len()).collect();
    order.sort_by(|&a, &b| costs[b].total_cmp(&costs[a]).then(a.cmp(&b)));
    let mut split = vec![Vec::new(); lanes];
    let mut load = vec![0.0f64; lanes];
    for k in order {
        let lightest = (0..lanes).min_by(|&a, &b| load[a].total_cmp(&load[b]).then(a.cmp(&b))).unwrap_or(0);
        load[lightest] += costs[k].max(0.0);
        split[lightest].push(k);
    }
    for lane in &mut split {
        lane.sort_unstable();
    }
    split.retain(|lane| !lane.is_empty());
    split
}

/// The buffers the lanes share during one step, as raw pointers: each lane touches only its
/// own components' entries until the step's meeting, and only the calling thread touches any
/// between meetings. The calling thread takes the pointers afresh from its buffers for every
/// step it posts, so that none outlives a use of the buffers through the simulation itself.
#[derive(Clone, Copy)]
pub(super) struct Shared {
    pub instances: *mut Instance,
    pub inputs: *const Channels,
    pub outputs: *mut Channels,
}

/// One lane's part of a step: for each of its components, the inputs of the last transfer
/// (unless the transfer wrote them already), the step, the new outputs.
///
/// # Safety
/// No other thread may touch the entries of `members` in `shared` meanwhile, and each
/// pointer must cover every index in `members`.
pub(super) unsafe fn step_lane(
    shared: Shared,
    members: &[usize],
    write_inputs: bool,
    time: f64,
    step: f64,
) -> Result<(), CosimError> {
    for &k in members {
        // SAFETY: the caller's contract: these entries are this lane's alone for now.
        let instance = unsafe { &mut *shared.instances.add(k) };
        if write_inputs {
            unsafe { &*shared.inputs.add(k) }.write(instance)?;
        }
        instance.do_step(time, step)?;
        unsafe { &mut *shared.outputs.add(k) }.read(instance)?;
    }
    Ok(())
}

/// Where the calling thread posts the step to run and the other lanes report having run it.
pub(super) struct Meeting {
    posted: AtomicU64,
    /// The posted step's [`Shared`], published with the step.
    instances: AtomicPtr<Instance>,
    inputs: AtomicPtr<Channels>,
    outputs: AtomicPtr<Channels>,
    done: Vec<AtomicU64>,
    errors: Vec<Mutex<Option<CosimError>>>,
}

/// Tells the other lanes to return when dropped: however the calling thread leaves its loop,
/// by an error or by a panic unwinding through it, the lanes stop, so that the scope that
/// joins them does not wait for ever.
pub(super) struct StopOnDrop<'a>(pub &'a Meeting);

impl Drop for StopOnDrop<'_> {
    fn drop(&mut self) {
        self.0.stop();
    }
}

/// Spins until `ready` holds, yielding the core after a while.
fn wait(mut ready: impl FnMut() -> bool) {
    let mut spins = 0u32;
    while !ready() {
        spins = spins.saturating_add(1);
        if spins < 20_000 {
            std::hint::spin_loop();
        } else {
            std::thread::yield_now();
        }
    }
}

impl Meeting {
    /// A meeting of the calling thread and `others` lanes.
    pub fn new(others: usize) -> Self {
        Meeting {
            posted: AtomicU64::new(0),
            instances: AtomicPtr::new(std::ptr::null_mut()),
            inputs: AtomicPtr::new(std::ptr::null_mut()),
            outputs: AtomicPtr::new(std::ptr::null_mut()),
            done: (0..others).map(|_| AtomicU64::new(0)).collect(),
            errors: (0..others).map(|_| Mutex::new(None)).collect(),
        }
    }

    /// Starts step `k` on every other lane, over the buffers of `shared`.
    pub fn post(&self, k: u64, shared: Shared) {
        // Relaxed: the release store of the step below publishes them.
        self.instances.store(shared.instances, Ordering::Relaxed);
        self.inputs.store(shared.inputs.cast_mut(), Ordering::Relaxed);
        self.outputs.store(shared.outputs, Ordering::Relaxed);
        self.posted.store(k, Ordering::Release);
    }

    /// Tells the other lanes to return.
    pub fn stop(&self) {
        self.posted.store(STOP, Ordering::Release);
    }

    /// Waits until every other lane has run step `k`; the first failure among them, if any.
    pub fn gather(&self, k: u64) -> Result<(), CosimError> {
        for done in &self.done {
            wait(|| done.load(Ordering::Acquire) >= k);
        }
        for error in &self.errors {
            if let Some(e) = error.lock().map_err(|_| CosimError::Poisoned)?.take() {
                return Err(e);
            }
        }
        Ok(())
    }

    /// The loop of other lane `lane`: runs each posted step with `run` until told to stop.
    pub fn serve(&self, lane: usize, mut run: impl FnMut(u64, Shared) -> Result<(), CosimError>) {
        let mut last = 0;
        loop {
            let mut posted = last;
            wait(|| {
                posted = self.posted.load(Ordering::Acquire);
                posted != last
            });
            if posted == STOP {
                return;
            }
            // A panic here (a foreign FMU's callback, say) must not leave the calling thread
            // waiting for a lane that is gone: it is reported as this step's failure.
            // Acquire above: the pointers stored before the step was posted are visible.
            let shared = Shared {
                instances: self.instances.load(Ordering::Relaxed),
                inputs: self.inputs.load(Ordering::Relaxed),
                outputs: self.outputs.load(Ordering::Relaxed),
            };
            let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| run(posted, shared)))
                .unwrap_or_else(|_| Err(CosimError::Wiring(format!("lane {} panicked in step {posted}", lane + 1))));
            if let Err(e) = outcome {
                if let Ok(mut slot) = self.errors[lane].lock() {
                    *slot = Some(e);
                }
            }
            last = posted;
            self.done[lane].store(posted, Ordering::Release);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_costliest_components_spread_over_the_lanes() {
        // 5 + 1 + 1 against 4 + 3: the longest-processing-time split.
        assert_eq!(partition(&[1.0, 5.0, 4.0, 3.0, 1.0], 2), vec![vec![0, 1, 4], vec![2, 3]]);
        assert_eq!(partition(&[2.0, 2.0, 2.0], 3), vec![vec![0], vec![1], vec![2]]);
    }

    #[test]
    fn more_lanes_than_components_and_no_components() {
        assert_eq!(partition(&[1.0, 2.0], 8), vec![vec![1], vec![0]]);
        assert_eq!(partition(&[3.0], 2), vec![vec![0]]);
        assert!(partition(&[], 2).is_empty());
        // A cost that is not a number (a clock that failed) still places every component once.
        let split = partition(&[f64::NAN, 1.0, 1.0], 2);
        let mut all: Vec<usize> = split.concat();
        all.sort_unstable();
        assert_eq!(all, vec![0, 1, 2]);
    }

    #[test]
    fn a_meeting_runs_each_posted_step_once_and_reports_a_failure() {
        let meeting = Meeting::new(1);
        let counted = AtomicU64::new(0);
        std::thread::scope(|scope| {
            scope.spawn(|| {
                meeting.serve(0, |k, _| {
                    counted.fetch_add(1, Ordering::Relaxed);
                    if k == 3 {
                        Err(CosimError::Wiring("step 3 failed".into()))
                    } else {
                        Ok(())
                    }
                })
            });
            let nothing =
                Shared { instances: std::ptr::null_mut(), inputs: std::ptr::null(), outputs: std::ptr::null_mut() };
            for k in 1..=2 {
                meeting.post(k, nothing);
                meeting.gather(k).unwrap();
            }
            meeting.post(3, nothing);
            assert!(matches!(meeting.gather(3), Err(CosimError::Wiring(m)) if m == "step 3 failed"));
            // Dropping the guard stops the lane: the scope joins it.
            drop(StopOnDrop(&meeting));
        });
        assert_eq!(counted.load(Ordering::Relaxed), 3);
    }
}
