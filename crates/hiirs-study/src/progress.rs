//! Progress of long work, reported to whatever shows it (a terminal bar, a server's event
//! stream, a Python callback). The study calls it; it never prints.

/// What a long computation reports.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ProgressEvent<'a> {
    /// A new stage begins, with `total` steps (0 when unknown).
    Stage {
        /// What the stage does, in the domain's words.
        name: &'a str,
        /// Its number of steps.
        total: u64,
    },
    /// `n` more steps of the current stage are done.
    Advance(u64),
    /// A short status line for the current stage (e.g. the best value so far).
    Status(&'a str),
}

/// Receives progress; shared by the threads of a parallel computation. Any
/// `Fn(ProgressEvent) + Sync` closure is one.
pub trait Progress: Sync {
    /// Receives one event.
    fn report(&self, event: ProgressEvent<'_>);

    /// A new stage of `total` steps.
    fn stage(&self, name: &str, total: u64) {
        self.report(ProgressEvent::Stage { name, total });
    }

    /// `n` more steps done.
    fn advance(&self, n: u64) {
        self.report(ProgressEvent::Advance(n));
    }

    /// A status line.
    fn status(&self, text: &str) {
        self.report(ProgressEvent::Status(text));
    }
}

impl<F: Fn(ProgressEvent<'_>) + Sync> Progress for F {
    fn report(&self, event: ProgressEvent<'_>) {
        self(event)
    }
}

/// Progress that goes nowhere.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Progress for Silent {
    fn report(&self, _: ProgressEvent<'_>) {}
}

/// An optimiser observer that reports each generation to a [`Progress`]: the generations as
/// steps, and a status line made by `describe`.
pub struct GenerationProgress<'a> {
    progress: &'a dyn Progress,
    describe: Box<dyn Fn(&hiirs_optim::GenerationSummary) -> String + 'a>,
    seen: u64,
}

impl<'a> GenerationProgress<'a> {
    /// Starts a stage `name` of `generations` steps on `progress`.
    pub fn new(
        progress: &'a dyn Progress,
        name: &str,
        generations: usize,
        describe: impl Fn(&hiirs_optim::GenerationSummary) -> String + 'a,
    ) -> Self {
        progress.stage(name, generations as u64);
        Self {
            progress,
            describe: Box::new(describe),
            seen: 0,
        }
    }
}

impl hiirs_optim::Observer for GenerationProgress<'_> {
    fn observe(
        &mut self,
        summary: &hiirs_optim::GenerationSummary,
        _population: &[hiirs_optim::Individual],
    ) {
        let generation = summary.generation as u64;
        if generation > self.seen {
            self.progress.advance(generation - self.seen);
            self.seen = generation;
        }
        self.progress.status(&(self.describe)(summary));
    }
}
