//! The FMI 2.0 co-simulation state machine (FMI 2.0.4 §4.2.4, the slave's states): which
//! calls each state admits and where each call leads. A call the current state does not admit
//! is answered `fmi2Error` and leaves the state as it was.

/// The states of a co-simulation slave.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum State {
    /// After `fmi2Instantiate` or `fmi2Reset`.
    Instantiated,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    InitializationMode,
    /// Initialised, ready for `fmi2DoStep` (the standard's `stepComplete`).
    StepComplete,
    /// After `fmi2Terminate`.
    Terminated,
    /// After a call returned `fmi2Error`: only reads, `fmi2Reset` and `fmi2FreeInstance`.
    Error,
}

/// The calls that depend on the state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Call {
    /// `fmi2SetupExperiment`.
    SetupExperiment,
    /// `fmi2EnterInitializationMode`.
    EnterInitializationMode,
    /// `fmi2ExitInitializationMode`.
    ExitInitializationMode,
    /// `fmi2DoStep`.
    DoStep,
    /// `fmi2SetReal` and the other setters, `fmi2SetRealInputDerivatives`.
    Set,
    /// `fmi2GetReal` and the other getters.
    Get,
    /// `fmi2GetStatus` and its typed variants.
    GetStatus,
    /// `fmi2Terminate`.
    Terminate,
    /// `fmi2Reset`.
    Reset,
}

impl Call {
    /// The C function's name.
    pub fn name(self) -> &'static str {
        match self {
            Call::SetupExperiment => "fmi2SetupExperiment",
            Call::EnterInitializationMode => "fmi2EnterInitializationMode",
            Call::ExitInitializationMode => "fmi2ExitInitializationMode",
            Call::DoStep => "fmi2DoStep",
            Call::Set => "fmi2SetReal",
            Call::Get => "fmi2GetReal",
            Call::GetStatus => "fmi2GetStatus",
            Call::Terminate => "fmi2Terminate",
            Call::Reset => "fmi2Reset",
        }
    }

    /// The states that admit the call.
    pub fn admitted_in(self) -> &'static [State] {
        use State::*;
        match self {
            Call::SetupExperiment | Call::EnterInitializationMode => &[Instantiated],
            Call::ExitInitializationMode => &[InitializationMode],
            Call::DoStep => &[StepComplete],
            Call::Set => &[Instantiated, InitializationMode, StepComplete],
            Call::Get => &[InitializationMode, StepComplete, Terminated, Error],
            Call::GetStatus => &[StepComplete, Terminated, Error],
            Call::Terminate => &[StepComplete],
            Call::Reset => &[
                Instantiated,
                InitializationMode,
                StepComplete,
                Terminated,
                Error,
            ],
        }
    }

    /// Where a successful call leads from `from`.
    pub fn leads_to(self, from: State) -> State {
        match self {
            Call::EnterInitializationMode => State::InitializationMode,
            Call::ExitInitializationMode => State::StepComplete,
            Call::Terminate => State::Terminated,
            Call::Reset => State::Instantiated,
            _ => from,
        }
    }
}

impl State {
    /// The state's name in the standard.
    pub fn name(self) -> &'static str {
        match self {
            State::Instantiated => "instantiated",
            State::InitializationMode => "initializationMode",
            State::StepComplete => "stepComplete",
            State::Terminated => "terminated",
            State::Error => "error",
        }
    }

    /// Whether `call` is admitted; if not, the one-line message that says so.
    pub fn admit(self, call: Call) -> Result<(), String> {
        let admitted = call.admitted_in();
        if admitted.contains(&self) {
            return Ok(());
        }
        let names: Vec<&str> = admitted.iter().map(|s| s.name()).collect();
        Err(format!(
            "{} is not allowed in state {} (only in {})",
            call.name(),
            self.name(),
            names.join(", ")
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The standard's sequence is admitted step by step; stepping before the initialisation,
    /// initialising twice and stepping after termination are refused; reset leads back.
    #[test]
    fn the_standard_sequence_is_admitted_and_others_refused() {
        let mut s = State::Instantiated;
        for call in [
            Call::SetupExperiment,
            Call::Set,
            Call::EnterInitializationMode,
            Call::Set,
            Call::Get,
            Call::ExitInitializationMode,
            Call::Set,
            Call::DoStep,
            Call::Get,
            Call::Terminate,
            Call::Get,
            Call::Reset,
        ] {
            s.admit(call).unwrap();
            s = call.leads_to(s);
        }
        assert_eq!(s, State::Instantiated);
        assert!(State::Instantiated.admit(Call::DoStep).is_err());
        assert!(State::Instantiated.admit(Call::Get).is_err());
        assert!(State::StepComplete
            .admit(Call::EnterInitializationMode)
            .is_err());
        assert!(State::Terminated.admit(Call::DoStep).is_err());
        assert!(State::Error.admit(Call::DoStep).is_err());
        assert!(State::Error.admit(Call::Reset).is_ok());
        let text = State::Instantiated.admit(Call::DoStep).unwrap_err();
        assert!(
            text.contains("fmi2DoStep") && text.contains("instantiated"),
            "{text}"
        );
    }
}
