//! The desktop app driven as a user drives it: on an X display of its own, synthetic clicks
//! (`xdotool`) press Step, Play, Pause, Reset, type a seed and Regenerate, pick a strategy and
//! Apply, and click an agent. After each, the test checks what the status bar says (`usar gui
//! --trace` prints it, with where each control is drawn) and what the screen shows (`xwd`).
#![cfg(feature = "gui")]

use std::io::{BufRead, BufReader};
use std::process::{Child, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use crate::support::x11::{Display, count};
use usar::picture::palette::{EXPLORED, OBSTACLE, led_colour};

/// The app on `display`, its `--trace` lines gathered as they come.
struct App {
    child: Child,
    lines: Arc<Mutex<Vec<String>>>,
}

impl App {
    fn open(display: &Display, scene: &std::path::Path) -> App {
        let mut child = display
            .command(env!("CARGO_BIN_EXE_usar"))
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
    fn status(&self) -> String {
        let lines = self.lines.lock().unwrap();
        lines.iter().rev().find_map(|l| l.strip_prefix("status: ")).unwrap_or_default().to_string()
    }

    /// The step the status bar shows.
    fn step(&self) -> u64 {
        self.status().strip_prefix("step ").and_then(|s| s.split(' ').next()).and_then(|s| s.parse().ok()).unwrap_or(0)
    }

    /// Where the control `name` is drawn now: its centre, if it is on screen.
    fn control(&self, name: &str) -> Option<(f32, f32)> {
        let lines = self.lines.lock().unwrap();
        let last = lines.iter().rev().find_map(|l| l.strip_prefix("control ")?.strip_prefix(name)?.strip_prefix(' '))?;
        let v: Vec<f32> = last.split(' ').filter_map(|s| s.parse().ok()).collect();
        (v.len() == 4).then(|| (v[0] + v[2] / 2.0, v[1] + v[3] / 2.0))
    }

    /// The app's last lines, for a failure's message.
    fn last_lines(&self) -> String {
        let lines = self.lines.lock().unwrap();
        lines[lines.len().saturating_sub(40)..].join("\n")
    }

    /// Waits (at most a minute: a debug build on a loaded machine) until `done` holds.
    fn wait_for(&mut self, what: &str, done: impl Fn(&App) -> bool) {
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
    fn settle(&mut self) {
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
    fn screen(&mut self, display: &Display) -> image::RgbImage {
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
    fn click(&mut self, display: &Display, name: &str) {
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

/// The field's part of a screenshot: right of the side panel, above the status bar.
const FIELD_X: (u32, u32) = (340, 1280);
const FIELD_Y: (u32, u32) = (0, 770);

/// Pixels of the field area that differ between two screenshots.
fn changed(a: &image::RgbImage, b: &image::RgbImage) -> usize {
    let (x, y) = (FIELD_X, FIELD_Y);
    a.enumerate_pixels().filter(|(px, py, p)| (x.0..x.1).contains(px) && (y.0..y.1).contains(py) && b.get_pixel(*px, *py) != *p).count()
}

fn rgb(c: [u8; 4]) -> [u8; 3] {
    [c[0], c[1], c[2]]
}

#[test]
fn synthetic_clicks_step_play_reset_regenerate_pick_a_strategy_and_an_agent() {
    let dir = std::env::temp_dir().join(format!("usar-gui-driven-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("driven.ron");
    std::fs::write(
        &scene,
        "Scenario(name: \"driven\", seed: 5, fields: [Generate(size: (40, 40), count: 1, victims: 1, generators: 2)], \
         runs: 1, teams: [Team(algorithm: Brw, agents: 6)], stop: MaxSteps, max_steps: 100000)",
    )
    .unwrap();
    let display = Display::start();
    let mut app = App::open(&display, &scene);
    app.wait_for("the first frame", |app| app.status().starts_with("step 0 |") && app.control("step").is_some());
    // The keyboard goes to the focused window: there is no window manager to give it focus.
    display.xdotool(&["search", "--sync", "--name", "search and rescue", "windowfocus", "--sync"]);
    app.settle();
    assert!(app.status().contains("brw ×6, seed 5") && app.status().ends_with("| paused"), "{}", app.status());
    // The first frames take a while under load (shaders): wait for the field on screen.
    let opened = Instant::now();
    let start = loop {
        let shot = app.screen(&display);
        if count(&shot, FIELD_X, FIELD_Y, rgb(OBSTACLE)) > 10_000 {
            break shot;
        }
        assert!(opened.elapsed() < Duration::from_secs(60), "the field never showed");
    };

    // Step, twice: the status bar counts them and the team has walked on screen.
    for n in 1..=2 {
        app.click(&display, "step");
        app.wait_for(&format!("step {n}"), |app| app.status().starts_with(&format!("step {n} |")));
    }
    let stepped = app.screen(&display);
    assert!(changed(&start, &stepped) > 0, "two steps change the field on screen");
    assert!(
        count(&stepped, FIELD_X, FIELD_Y, rgb(EXPLORED)) > count(&start, FIELD_X, FIELD_Y, rgb(EXPLORED)),
        "more explored ground after two steps"
    );

    // Play: it plays on its own; Pause: it stops where it is.
    app.click(&display, "play");
    app.wait_for("playing", |app| app.status().ends_with("| playing") && app.step() >= 12);
    app.click(&display, "play");
    app.wait_for("paused", |app| app.status().ends_with("| paused"));
    let paused_at = app.step();
    assert!(paused_at >= 12, "played to step {paused_at}");
    std::thread::sleep(Duration::from_secs(1));
    assert_eq!(app.step(), paused_at, "nothing moves while paused");

    // Reset: back to step 0, the very picture the app opened with.
    app.click(&display, "reset");
    app.wait_for("step 0 after Reset", |app| app.status().starts_with("step 0 |"));
    let reset = app.screen(&display);
    assert_eq!(changed(&start, &reset), 0, "Reset shows step 0 as it was");

    // A new seed typed into the field's seed box, then Regenerate: a new field.
    // (A click on egui's number box edits it with its text selected: typing replaces it.)
    app.click(&display, "seed");
    app.settle();
    display.xdotool(&["type", "--delay", "50", "77"]);
    display.xdotool(&["key", "Return"]);
    app.settle();
    assert!(app.status().contains("seed 5"), "a typed seed waits for Regenerate: {}", app.status());
    app.click(&display, "regenerate");
    app.wait_for("the new field", |app| app.status().contains("brw ×6, seed 77"));
    let regenerated = app.screen(&display);
    let rubble_moved = changed(&reset, &regenerated);
    assert!(rubble_moved > 20_000, "another field on screen: {rubble_moved} px changed");

    // A strategy from the list, then Apply: TeSLiSMA's robots show their Table 6.1 LEDs.
    app.click(&display, "strategy");
    app.settle();
    app.click(&display, "strategy=teslisma");
    app.settle();
    app.click(&display, "apply");
    app.wait_for("TeSLiSMA", |app| app.status().contains("teslisma ×6, seed 77"));
    app.click(&display, "play");
    app.wait_for("TeSLiSMA on its way", |app| app.step() >= 40);
    app.click(&display, "play");
    app.wait_for("paused", |app| app.status().ends_with("| paused"));
    let teslisma = app.screen(&display);
    use usar::agent::Led;
    let leds = [Led::Red, Led::Green, Led::Yellow, Led::Blue, Led::Purple].map(|l| rgb(led_colour(l)));
    let lit = leds.iter().map(|&c| count(&teslisma, FIELD_X, FIELD_Y, c)).sum::<usize>();
    assert!(lit > 50, "TeSLiSMA's LEDs on the field: {lit} px");

    // An agent: click the middle of one drawn in an LED colour; the status bar names it and
    // the field shows it selected (cyan) where it was clicked.
    let inside = |x: u32, y: u32, c: [u8; 3]| {
        [(0i32, 0i32), (-3, 0), (3, 0), (0, -3), (0, 3)].iter().all(|(dx, dy)| {
            teslisma.get_pixel((x as i32 + dx) as u32, (y as i32 + dy) as u32).0.iter().zip(c).all(|(&a, b)| a.abs_diff(b) <= 6)
        })
    };
    let (x, y) = (FIELD_X.0 + 4..FIELD_X.1 - 4)
        .flat_map(|x| (FIELD_Y.0 + 4..FIELD_Y.1 - 4).map(move |y| (x, y)))
        .find(|&(x, y)| leds.iter().any(|&c| inside(x, y, c)))
        .expect("an agent a few pixels wide");
    display.click(x as f32, y as f32);
    app.wait_for("an agent selected", |app| app.status().contains(" selected |"));
    let selected = app.screen(&display);
    let cyan = count(&selected, (x - 12, x + 12), (y - 12, y + 12), [0, 220, 255]);
    assert!(cyan > 20, "the clicked agent drawn selected: {cyan} cyan px at ({x}, {y})");
    std::fs::remove_dir_all(&dir).ok();
}
