//! The phases of the Co-Simulation state machine, the one table of which call is legal in which
//! phase, and what a refused call returns. FMI 2.0 and FMI 3.0 share them: the FMI 3.0 states
//! this FMU can be in (no event mode, no configuration mode) are the FMI 2.0 ones under other
//! names, `StepComplete` being FMI 3.0's Step Mode (docs/fmi.md).

/// The states of the Co-Simulation state machine that this FMU can be in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    Instantiated,
    InitializationMode,
    StepComplete,
    Terminated,
    /// A step failed; only getters, setting a saved FMU state, a reset and freeing help.
    Error,
    /// A panic was caught inside the instance: nothing but freeing it is safe.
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

/// What a call returns, in the words both standards share: fmi2Status and fmi3Status number
/// these five alike (FMI 2.0's fmi2Pending, for asynchronous steps, is never returned here).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(i32)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

impl Status {
    /// The C value, the same in fmi2Status and fmi3Status.
    pub fn code(self) -> i32 {
        self as i32
    }
}

/// A refused call: the status to return and the reason to log.
#[derive(Debug)]
pub struct Refusal {
    pub status: Status,
    pub message: String,
}

impl Refusal {
    pub fn error(message: impl Into<String>) -> Self {
        Refusal { status: Status::Error, message: message.into() }
    }
}

pub type CallResult = Result<Status, Refusal>;

/// The C names of the calls whose refusals an instance words itself, so that a message names
/// the function the importer called, in the standard it called it in.
#[derive(Debug)]
pub struct FunctionNames {
    pub instantiate: &'static str,
    /// FMI 2.0's fmi2SetupExperiment; FMI 3.0 passes the experiment to
    /// fmi3EnterInitializationMode.
    pub setup_experiment: &'static str,
    pub enter_initialization_mode: &'static str,
    pub exit_initialization_mode: &'static str,
    pub terminate: &'static str,
    pub reset: &'static str,
    pub do_step: &'static str,
    pub get_state: &'static str,
    pub set_state: &'static str,
}

/// The calls whose legality depends on the phase.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Call {
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    /// The typed getters (fmi2GetReal, fmi3GetFloat64, ...).
    Get,
    /// The typed setters (fmi2SetReal, fmi3SetFloat64, ...).
    Set,
    DoStep,
    GetFmuState,
    SetFmuState,
    /// fmi2GetStatus and its typed variants (FMI 2.0 only).
    StatusInquiry,
}

use Phase::{Error, InitializationMode, Instantiated, StepComplete, Terminated};

impl Call {
    /// The call-legality table: the phases in which each call may be made (the Co-Simulation
    /// state machine, one table for both standards; docs/fmi.md). A call not allowed in the
    /// current phase is refused with an error status and the instance stays where it is;
    /// `Fatal` allows nothing but freeing the instance, which needs no entry.
    pub fn allowed_in(self) -> &'static [Phase] {
        match self {
            Call::SetupExperiment | Call::EnterInitializationMode => &[Instantiated],
            Call::ExitInitializationMode => &[InitializationMode],
            Call::Terminate | Call::DoStep => &[StepComplete],
            Call::Reset | Call::SetFmuState => &[Instantiated, InitializationMode, StepComplete, Terminated, Error],
            Call::Get => &[InitializationMode, StepComplete, Terminated, Error],
            Call::Set => &[Instantiated, InitializationMode, StepComplete],
            Call::GetFmuState => &[Instantiated, InitializationMode, StepComplete, Terminated],
            Call::StatusInquiry => &[StepComplete, Terminated, Error],
        }
    }

    /// Refuses `function` (the C name, for the message) unless `phase` allows this call.
    pub fn check(self, function: &str, phase: Phase) -> Result<(), Refusal> {
        let allowed = self.allowed_in();
        if allowed.contains(&phase) {
            Ok(())
        } else {
            Err(Refusal::error(format!("{function} is not allowed in state {phase:?} (allowed in: {allowed:?})")))
        }
    }
}
