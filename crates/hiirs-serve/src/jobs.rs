//! Background jobs (the NSGA-II front, Morris screening): bounded in number, run on the
//! blocking pool, followed by polling. A job nobody polls for [`ABANDONED_AFTER`] is
//! cancelled (its page was closed), a finished job nobody fetched is dropped after
//! [`KEPT_FOR`].
//!
//! Cancellation: the study's computations report progress but cannot be asked to stop, so
//! the progress callback of a cancelled job unwinds (`resume_unwind`, which skips the panic
//! hook) out of the computation at its next report; the job's thread catches it. Nothing of
//! a cancelled computation is kept, so no half-updated state is ever read.

use std::panic::{catch_unwind, resume_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::{Duration, Instant};

use hiirs_study::{Progress, ProgressEvent, StudyError};
use serde::Serialize;

use crate::ApiError;

/// Jobs running at once (the machine's cores are shared with the sliders' evaluations).
pub const MAX_RUNNING: usize = 2;
/// Jobs kept (running or finished) at once.
pub const MAX_KEPT: usize = 16;
/// A running job not polled for this long is cancelled.
pub const ABANDONED_AFTER: Duration = Duration::from_secs(10);
/// A finished job is dropped this long after it was last polled.
pub const KEPT_FOR: Duration = Duration::from_secs(300);

/// The state of a job.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum JobState {
    /// Computing.
    Running,
    /// Finished with a result.
    Done,
    /// Finished with an error.
    Failed,
    /// Stopped before the end.
    Cancelled,
}

/// What a poll returns.
#[derive(Debug, Clone, Serialize)]
pub struct JobStatus {
    /// Job id.
    pub id: u64,
    /// `front`, `morris` or `passive`.
    pub kind: &'static str,
    /// State.
    pub state: JobState,
    /// Current stage.
    pub stage: String,
    /// Steps done in the stage.
    pub done: u64,
    /// Steps of the stage (0: unknown).
    pub total: u64,
    /// Last status line.
    pub status: String,
    /// The error of a failed or cancelled job.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// The result (the study's JSON) of a finished job.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub result: Option<Arc<serde_json::Value>>,
}

/// One job.
#[derive(Debug)]
pub struct Job {
    status: Mutex<JobStatus>,
    cancel: AtomicBool,
    seen: Mutex<Instant>,
}

/// The marker a cancelled job unwinds with.
struct Cancelled;

impl Job {
    fn lock(&self) -> MutexGuard<'_, JobStatus> {
        self.status.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// A snapshot, marking the job as seen.
    pub fn poll(&self) -> JobStatus {
        *self.seen.lock().unwrap_or_else(|p| p.into_inner()) = Instant::now();
        self.lock().clone()
    }

    /// Asks the job to stop at its next progress report.
    pub fn cancel(&self, why: &str) {
        self.cancel.store(true, Ordering::SeqCst);
        let mut s = self.lock();
        if s.state == JobState::Running && s.error.is_none() {
            s.error = Some(why.to_string());
        }
    }

    fn running(&self) -> bool {
        self.lock().state == JobState::Running
    }

    fn idle_for(&self) -> Duration {
        self.seen
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .elapsed()
    }

    fn finish(&self, outcome: std::thread::Result<Result<serde_json::Value, StudyError>>) {
        let mut s = self.lock();
        match outcome {
            Ok(Ok(value)) => {
                s.state = JobState::Done;
                s.result = Some(Arc::new(value));
            }
            Ok(Err(e)) => {
                s.state = JobState::Failed;
                s.error = Some(e.to_string());
            }
            Err(payload) if payload.is::<Cancelled>() => {
                s.state = JobState::Cancelled;
                s.error.get_or_insert_with(|| "cancelled".into());
            }
            Err(_) => {
                s.state = JobState::Failed;
                s.error = Some("the computation failed unexpectedly".into());
            }
        }
    }
}

impl Progress for Job {
    fn report(&self, event: ProgressEvent<'_>) {
        if self.cancel.load(Ordering::Relaxed) {
            resume_unwind(Box::new(Cancelled));
        }
        let mut s = self.lock();
        match event {
            ProgressEvent::Stage { name, total } => {
                s.stage = name.to_string();
                s.total = total;
                s.done = 0;
            }
            ProgressEvent::Advance(n) => s.done += n,
            ProgressEvent::Status(text) => s.status = text.to_string(),
        }
    }
}

/// The jobs of a server.
#[derive(Debug, Default)]
pub struct Jobs {
    jobs: Mutex<Vec<Arc<Job>>>,
    next: AtomicU64,
}

/// A job's computation: the study call, reporting to the job, returning its JSON.
pub type Work = Box<dyn FnOnce(&dyn Progress) -> Result<serde_json::Value, StudyError> + Send>;

impl Jobs {
    fn lock(&self) -> MutexGuard<'_, Vec<Arc<Job>>> {
        self.jobs.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Starts a job on the blocking pool; 429 when [`MAX_RUNNING`] jobs run already.
    pub fn start(&self, kind: &'static str, work: Work) -> Result<JobStatus, ApiError> {
        let job = {
            let mut jobs = self.lock();
            if jobs.iter().filter(|j| j.running()).count() >= MAX_RUNNING {
                return Err(ApiError::with(
                    429,
                    Some("jobs".to_string()),
                    format!("{MAX_RUNNING} background jobs are running already: wait for one or cancel it"),
                ));
            }
            while jobs.len() >= MAX_KEPT {
                match jobs.iter().position(|j| !j.running()) {
                    Some(i) => drop(jobs.remove(i)),
                    None => break,
                }
            }
            let id = self.next.fetch_add(1, Ordering::Relaxed) + 1;
            let job = Arc::new(Job {
                status: Mutex::new(JobStatus {
                    id,
                    kind,
                    state: JobState::Running,
                    stage: "starting".into(),
                    done: 0,
                    total: 0,
                    status: String::new(),
                    error: None,
                    result: None,
                }),
                cancel: AtomicBool::new(false),
                seen: Mutex::new(Instant::now()),
            });
            jobs.push(job.clone());
            job
        };
        let runner = job.clone();
        tokio::task::spawn_blocking(move || {
            let outcome = catch_unwind(AssertUnwindSafe(|| work(&*runner)));
            runner.finish(outcome);
        });
        Ok(job.poll())
    }

    /// The job of an id.
    pub fn get(&self, id: u64) -> Option<Arc<Job>> {
        self.lock().iter().find(|j| j.lock().id == id).cloned()
    }

    /// Cancels every running job (the server stops).
    pub fn cancel_all(&self) {
        for job in self.lock().iter() {
            job.cancel("the server stopped");
        }
    }

    /// Cancels abandoned jobs and drops old finished ones.
    pub fn reap(&self) {
        let mut jobs = self.lock();
        for job in jobs.iter() {
            if job.running() && job.idle_for() > ABANDONED_AFTER {
                job.cancel("cancelled: nobody followed the job (page closed?)");
            }
        }
        jobs.retain(|j| j.running() || j.idle_for() < KEPT_FOR);
    }
}

/// Reaps the jobs every second, forever.
pub async fn reap_forever(jobs: Arc<Jobs>) {
    let mut tick = tokio::time::interval(Duration::from_secs(1));
    loop {
        tick.tick().await;
        jobs.reap();
    }
}
