//! The desktop app as a test drives it: started on an X display of its own with `--trace`,
//! its status bar and controls read from what it prints, its controls clicked.
#![allow(dead_code)]

use std::io::{BufRead, BufReader};
use std::process::{Child, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use super::x11::Display;

/// The app on `display`, its `--trace` lines gathered as they come.
pub struct App {
    child: Child,
    lines: Arc<Mutex<Vec<String>>>,
}

impl App {
    pub fn open(display: &Display, scene: &std::path::Path) -> App {
        Self::open_program(display, env!("CARGO_BIN_EXE_usar"), scene)
    }

    /// The app of `program` (a user's own `usar`) on `display`.
    pub fn open_program(display: &Display, program: &str, scene: &std::path::Path) -> App {
        let mut child = display
            .command(program)
            .args(["gui", scene.to_str().unwrap(), "--trace"])
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        let lines = Arc::new(Mutex::new(Vec::new()));
        let sink = lines.clone();
        let stdout = child.stdout.take().unwrap();
        std::thread::spawn(move || {
            for line in BufReader::new(stdout).lines().map_while(|l| l.ok()) {
                sink.lock().unwrap().push(line);
            }
        });
        App { child, lines }
    }

    /// The status bar now (the last `status:` line).
    pub fn status(&self) -> String {
        let lines = self.lines.lock().unwrap();
        lines.iter().rev().find_map(|l| l.strip_prefix("status: ")).unwrap_or_default().to_string()
    }

    /// The step the status bar shows.
    pub fn step(&self) -> u64 {
        self.status().strip_prefix("step ").and_then(|s| s.split(' ').next()).and_then(|s| s.parse().ok()).unwrap_or(0)
    }

    /// Where the control `name` is drawn now: its centre, if it is on screen.
    pub fn control(&self, name: &str) -> Option<(f32, f32)> {
        let lines = self.lines.lock().unwrap();
        let last = lines.iter().rev().find_map(|l| l.strip_prefix("control ")?.strip_prefix(name)?.strip_prefix(' '))?;
        let v: Vec<f32> = last.split(' ').filter_map(|s| s.parse().ok()).collect();
        (v.len() == 4).then(|| (v[0] + v[2] / 2.0, v[1] + v[3] / 2.0))
    }

    /// The app's last lines, for a failure's message.
    pub fn last_lines(&self) -> String {
        let lines = self.lines.lock().unwrap();
        lines[lines.len().saturating_sub(40)..].join("\n")
    }

    /// Waits (at most a minute: a debug build on a loaded machine) until `done` holds.
    pub fn wait_for(&mut self, what: &str, done: impl Fn(&App) -> bool) {
        let start = Instant::now();
        while !done(self) {
            if let Ok(Some(exit)) = self.child.try_wait() {
                panic!("the app exited ({exit}) waiting for {what}");
            }
            if start.elapsed() > Duration::from_secs(60) {
                panic!(
                    "{what}: not within a minute; the status bar says {:?}; the app's last lines:\n{}",
                    self.status(),
                    self.last_lines()
                );
            }
            std::thread::sleep(Duration::from_millis(50));
        }
    }

    /// Waits until nothing new has been printed for half a second: the layout has settled
    /// and the frame that shows the last change is on screen.
    pub fn settle(&mut self) {
        let start = Instant::now();
        let mut seen = (self.lines.lock().unwrap().len(), Instant::now());
        while seen.1.elapsed() < Duration::from_millis(500) {
            assert!(start.elapsed() < Duration::from_secs(60), "the app never settles; its last lines:\n{}", self.last_lines());
            std::thread::sleep(Duration::from_millis(50));
            let n = self.lines.lock().unwrap().len();
            if n != seen.0 {
                seen = (n, Instant::now());
            }
        }
    }

    /// The screen once the app has settled and the picture stands still (two grabs 300 ms
    /// apart the same: on a loaded machine the last frame can be slow to arrive).
    pub fn screen(&mut self, display: &Display) -> image::RgbImage {
        self.settle();
        let start = Instant::now();
        let mut last = display.grab();
        loop {
            std::thread::sleep(Duration::from_millis(300));
            let now = display.grab();
            if now == last {
                return now;
            }
            assert!(start.elapsed() < Duration::from_secs(60), "the screen never stands still");
            last = now;
        }
    }

    /// Clicks the control `name` (waiting for it to be drawn).
    pub fn click(&mut self, display: &Display, name: &str) {
        self.wait_for(&format!("the control {name}"), |app| app.control(name).is_some());
        let (x, y) = self.control(name).unwrap();
        display.click(x, y);
    }
}

impl Drop for App {
    fn drop(&mut self) {
        self.child.kill().ok();
        self.child.wait().ok();
    }
}
