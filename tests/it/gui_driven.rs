//! The desktop app driven as a user drives it: on an X display of its own, synthetic clicks
//! (`xdotool`) press Step, Play, Pause, Reset, type a seed and Regenerate, pick a strategy and
//! Apply, and click an agent. After each, the test checks what the status bar says (`usar gui
//! --trace` prints it, with where each control is drawn) and what the screen shows (`xwd`).
#![cfg(feature = "gui")]

use std::time::{Duration, Instant};

use crate::support::app::App;
use crate::support::x11::{Display, count};
use usar::picture::palette::{EXPLORED, OBSTACLE, led_colour};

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
