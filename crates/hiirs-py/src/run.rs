//! Running study calls from Python: without the GIL, on all cores (or a given number of
//! threads), interruptible by Ctrl-C, with every failure turned into a Python exception and
//! no panic crossing into Python.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{channel, RecvTimeoutError};
use std::sync::{Mutex, Once};
use std::time::Duration;

use hiirs_study::{ErrorKind, Progress, ProgressEvent, Silent, StudyError};
use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;

pyo3::create_exception!(
    _hiirs,
    NumericalError,
    pyo3::exceptions::PyRuntimeError,
    "A numerical failure during a computation (the model, the integration or an optimiser), \
     never a silent number; the message names the design."
);

/// The payload of the panic that unwinds a computation the user interrupted: the study's
/// progress hook has no other way to stop a run (it returns nothing).
struct Interrupted;

/// How often the waiting interpreter thread looks for Ctrl-C.
const SIGNAL_POLL: Duration = Duration::from_millis(50);

/// Installs (once) a panic hook that stays silent for [`Interrupted`] and defers to the
/// previous hook for every other panic.
pub fn install_panic_hook() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if info.payload().downcast_ref::<Interrupted>().is_none() {
                previous(info);
            }
        }));
    });
}

/// The Python exception of a study error: input → `ValueError`, numerical →
/// `NumericalError`, files → `OSError`. Command-line flag spellings (`--bounds`) become the
/// keyword names of the Python call (`bounds`).
pub fn to_py(e: StudyError) -> PyErr {
    let text = e.to_string().replace("--", "");
    match e.kind() {
        ErrorKind::Input => PyValueError::new_err(text),
        ErrorKind::Numerical => NumericalError::new_err(text),
        ErrorKind::Io => PyOSError::new_err(text),
    }
}

/// A panic that escaped a computation, as a Python exception (a bug, reported as such).
fn panic_to_py(payload: Box<dyn std::any::Any + Send>) -> PyErr {
    let message = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into());
    PyRuntimeError::new_err(format!(
        "internal error in the hiirs engine (please report): {message}"
    ))
}

type Outcome<T> = std::thread::Result<Result<T, StudyError>>;

fn finish<T>(outcome: Outcome<T>) -> PyResult<T> {
    match outcome {
        Ok(result) => result.map_err(to_py),
        Err(payload) => Err(panic_to_py(payload)),
    }
}

/// Runs `work` on `threads` threads (the global pool of all cores when `None`).
fn on_threads<T: Send>(
    threads: Option<usize>,
    work: impl FnOnce() -> T + Send,
) -> Result<T, StudyError> {
    match threads {
        None => Ok(work()),
        Some(0) => Err(StudyError::Input(
            "threads 0: need at least one thread".into(),
        )),
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map(|pool| pool.install(work))
            .map_err(|e| StudyError::Numerical(format!("cannot start {n} threads: {e}"))),
    }
}

/// Runs a short computation without the GIL (no Ctrl-C: it returns in milliseconds).
pub fn run_short<T: Send>(
    py: Python<'_>,
    work: impl FnOnce(&dyn Progress) -> Result<T, StudyError> + Send,
) -> PyResult<T> {
    finish(py.allow_threads(|| catch_unwind(AssertUnwindSafe(|| work(&Silent)))))
}

/// Runs a long computation on its own thread without the GIL while this (the
/// interpreter's) thread waits, looking for Ctrl-C every 50 ms. On Ctrl-C the computation
/// is stopped at its next progress report and `KeyboardInterrupt` is raised.
pub fn run_long<T: Send>(
    py: Python<'_>,
    threads: Option<usize>,
    work: impl FnOnce(&dyn Progress) -> Result<T, StudyError> + Send,
) -> PyResult<T> {
    let cancel = AtomicBool::new(false);
    let (sender, receiver) = channel::<Outcome<T>>();
    // Shared with the GIL-free waits below (a receiver alone is not `Sync`).
    let receiver = Mutex::new(receiver);
    let wait = |timeout: Option<Duration>| {
        let receiver = receiver.lock().unwrap_or_else(|e| e.into_inner());
        match timeout {
            Some(t) => receiver.recv_timeout(t),
            None => receiver.recv().map_err(|_| RecvTimeoutError::Disconnected),
        }
    };
    std::thread::scope(|scope| {
        let cancel = &cancel;
        scope.spawn(move || {
            let progress = move |_: ProgressEvent<'_>| {
                if cancel.load(Ordering::Relaxed) {
                    std::panic::panic_any(Interrupted);
                }
            };
            let outcome = catch_unwind(AssertUnwindSafe(|| {
                on_threads(threads, || work(&progress)).and_then(|r| r)
            }));
            // The receiver outlives this thread (the scope joins it).
            let _ = sender.send(outcome);
        });
        loop {
            match py.allow_threads(|| wait(Some(SIGNAL_POLL))) {
                Ok(outcome) => return finish(outcome),
                Err(RecvTimeoutError::Timeout) => {
                    if let Err(interrupt) = py.check_signals() {
                        cancel.store(true, Ordering::Relaxed);
                        // Wait for the workers to unwind before the borrowed data goes away.
                        let _ = py.allow_threads(|| wait(None));
                        return Err(interrupt);
                    }
                }
                Err(RecvTimeoutError::Disconnected) => return Err(PyRuntimeError::new_err(
                    "internal error in the hiirs engine: the computation ended without a result",
                )),
            }
        }
    })
}
