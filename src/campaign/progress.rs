//! Progress of a long campaign: a bar with ETA on a terminal, plain lines otherwise.

use std::io::IsTerminal;
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressStyle};

/// Counts finished runs from any thread.
pub struct Progress {
    total: u64,
    done: AtomicU64,
    bar: Option<ProgressBar>,
    plain: Option<Mutex<Instant>>,
    started: Instant,
}

impl Progress {
    /// A bar on a terminal, a line every 10 s elsewhere; `quiet` shows nothing.
    pub fn new(total: u64, quiet: bool) -> Self {
        let terminal = std::io::stderr().is_terminal();
        let bar = (!quiet && terminal).then(|| {
            let bar = ProgressBar::new(total);
            bar.set_style(
                ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {pos}/{len} runs, eta {eta}")
                    .expect("valid template")
                    .progress_chars("=> "),
            );
            bar
        });
        let plain = (!quiet && !terminal).then(|| Mutex::new(Instant::now()));
        Self { total, done: AtomicU64::new(0), bar, plain, started: Instant::now() }
    }

    pub fn advance(&self) {
        let done = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        if let Some(bar) = &self.bar {
            bar.inc(1);
        }
        if let Some(last) = &self.plain {
            let mut last = last.lock().expect("progress lock");
            if last.elapsed() >= Duration::from_secs(10) {
                *last = Instant::now();
                let elapsed = self.started.elapsed().as_secs_f64();
                let eta = elapsed / done as f64 * (self.total - done) as f64;
                // A closed stderr must not end the campaign: the line is dropped.
                let line =
                    format!("progress: {done}/{} runs ({:.0} %), eta {eta:.0} s\n", self.total, 100.0 * done as f64 / self.total as f64);
                let _ = std::io::Write::write_all(&mut std::io::stderr(), line.as_bytes());
            }
        }
    }

    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}
