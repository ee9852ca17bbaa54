//! A progress bar on stderr for long jobs: shown only when stderr is a terminal, after the job
//! has run a second, and never with `--quiet`. It measures bytes of input read.

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Jobs shorter than this show no bar at all; `CARDINAL_TESS_PROGRESS_DELAY_MS` changes it
/// (tests use 0).
fn show_after() -> Duration {
    let ms = std::env::var("CARDINAL_TESS_PROGRESS_DELAY_MS").ok().and_then(|v| v.parse().ok()).unwrap_or(1000);
    Duration::from_millis(ms)
}

pub struct Progress {
    bar: Option<ProgressBar>,
    started: Instant,
    show_after: Duration,
    shown: bool,
}

impl Progress {
    /// A bar over `total` input bytes (a spinner when the size is unknown, as for stdin).
    pub fn new(quiet: bool, total: Option<u64>) -> Progress {
        let wanted = !quiet && std::io::stderr().is_terminal();
        let bar = wanted.then(|| {
            let (bar, template) = match total {
                Some(total) => (
                    ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::hidden()),
                    "{elapsed_precise} [{wide_bar}] {bytes}/{total_bytes} read, {bytes_per_sec}, ETA {eta} {msg}",
                ),
                None => (
                    ProgressBar::with_draw_target(None, ProgressDrawTarget::hidden()),
                    "{spinner} {elapsed_precise} {bytes} read, {bytes_per_sec} {msg}",
                ),
            };
            bar.set_style(ProgressStyle::with_template(template).expect("valid template").progress_chars("=> "));
            bar
        });
        Progress { bar, started: Instant::now(), show_after: show_after(), shown: false }
    }

    /// Reports `read` bytes of input consumed and `points` written.
    pub fn update(&mut self, read: u64, points: u64) {
        let Some(bar) = &self.bar else { return };
        if !self.shown && self.started.elapsed() >= self.show_after {
            self.shown = true;
            bar.set_draw_target(ProgressDrawTarget::stderr());
            bar.enable_steady_tick(Duration::from_millis(200));
        }
        bar.set_position(read);
        bar.set_message(format!("{points} points written"));
    }

    /// Removes the bar, so the summary line stands alone.
    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        self.finish();
    }
}
