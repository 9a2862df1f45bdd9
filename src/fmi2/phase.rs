//! The phases of the FMI 2.0 Co-Simulation state machine, the one table of which call is legal
//! in which phase, and what a refused call returns.

use fmi2_schema::types::{fmi2Error, fmi2Status};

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

/// The calls whose legality depends on the phase.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Call {
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    /// fmi2GetReal, fmi2GetInteger, fmi2GetBoolean, fmi2GetString.
    Get,
    /// fmi2SetReal, fmi2SetInteger, fmi2SetBoolean, fmi2SetString.
    Set,
    DoStep,
    GetFmuState,
    SetFmuState,
    /// fmi2GetStatus and its typed variants.
    StatusInquiry,
}

use Phase::{Error, InitializationMode, Instantiated, StepComplete, Terminated};

impl Call {
    /// The call-legality table: the phases in which each call may be made (FMI 2.0, the
    /// Co-Simulation state machine). A call not allowed in the current phase is refused with
    /// fmi2Error and the instance stays where it is; `Fatal` allows nothing but
    /// fmi2FreeInstance, which needs no entry.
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
