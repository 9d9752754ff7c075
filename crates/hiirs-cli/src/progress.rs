//! Progress on a terminal: an indicatif bar implementing the study's [`Progress`], hidden
//! when `--quiet` or when standard error is not a terminal (piped, CI).

use std::io::IsTerminal;

use hiirs_study::{Progress, ProgressEvent};
use indicatif::{ProgressBar, ProgressStyle};

/// A progress bar on standard error.
pub struct Bar {
    bar: ProgressBar,
}

impl Bar {
    /// A bar, hidden when `quiet` or when standard error is not a terminal.
    pub fn new(quiet: bool) -> Self {
        let bar = if quiet || !std::io::stderr().is_terminal() {
            ProgressBar::hidden()
        } else {
            let bar = ProgressBar::new(0);
            if let Ok(style) = ProgressStyle::with_template(
                "{prefix:20} [{bar:36}] {pos}/{len} {elapsed_precise} eta {eta} {msg}",
            ) {
                bar.set_style(style.progress_chars("=> "));
            }
            bar
        };
        Self { bar }
    }
}

impl Progress for Bar {
    fn report(&self, event: ProgressEvent<'_>) {
        match event {
            ProgressEvent::Stage { name, total } => {
                self.bar.set_prefix(name.to_string());
                self.bar.set_length(total);
                self.bar.set_position(0);
                self.bar.set_message("");
            }
            ProgressEvent::Advance(n) => self.bar.inc(n),
            ProgressEvent::Status(text) => self.bar.set_message(text.to_string()),
        }
    }
}

impl Drop for Bar {
    fn drop(&mut self) {
        self.bar.finish_and_clear();
    }
}
