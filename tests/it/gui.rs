//! The desktop app under Xvfb (Mesa's llvmpipe Vulkan): it opens on the quickstart scene with
//! a fixed seed, plays a fixed number of steps, saves a screenshot and exits; the image shows the field, an agent
//! and the side panel. `scripts/test` installs Xvfb and Mesa on a fresh machine.
#![cfg(feature = "gui")]

use std::path::Path;

use crate::support::x11::Display;

/// Runs `usar gui ARGS --screenshot PATH` on an Xvfb display of its own (1280×800): its stdout
/// and the picture.
fn screenshot(args: &[&str], path: &Path) -> (String, image::RgbImage) {
    let display = Display::start();
    let out = display
        .command(env!("CARGO_BIN_EXE_usar"))
        .arg("gui")
        .args(args)
        .arg("--screenshot")
        .arg(path)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("usar runs");
    assert!(out.status.success(), "the app failed under Xvfb ({args:?}):\n{}", String::from_utf8_lossy(&out.stderr));
    (String::from_utf8_lossy(&out.stdout).into_owned(), image::open(path).expect("a screenshot").to_rgb8())
}

/// Pixels of `img` within columns `x0..x1` equal to `rgb` (within a small tolerance).
fn count(img: &image::RgbImage, x0: u32, x1: u32, rgb: [u8; 3]) -> usize {
    crate::support::x11::count(img, (x0, x1), (0, img.height()), rgb)
}

#[test]
fn the_app_draws_the_field_an_agent_and_the_side_panel() {
    let dir = std::env::temp_dir().join(format!("usar-gui-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (stdout, img) = screenshot(&["scenes/quickstart.ron", "--steps", "60", "--frames", "40"], &dir.join("shot.png"));
    // 60 steps played before the first frame and none after (not playing): the picture is
    // of step 60 whatever the machine's speed.
    assert!(stdout.contains(", step 60)"), "the frame report names step 60: {stdout}");
    let (w, h) = img.dimensions();
    assert!(w >= 1000 && h >= 600, "screenshot {w}x{h}");
    let panel_end = 330;
    // The field, right of the panel: rubble, pathways, explored pathways.
    let obstacles = count(&img, panel_end, w, [48, 48, 52]);
    let unexplored = count(&img, panel_end, w, [255, 255, 255]);
    let explored = count(&img, panel_end, w, [178, 178, 178]);
    assert!(obstacles > 10_000, "rubble drawn: {obstacles} px");
    assert!(unexplored + explored > 2_000, "pathways drawn: {unexplored} + {explored} px");
    assert!(explored > 0, "the team has walked: the run plays");
    // At least one agent, in its colour (orange: BRW shows no LED).
    assert!(count(&img, panel_end, w, [255, 140, 0]) > 0, "an agent drawn");
    // The side panel: egui's panel fill over most of the left strip, with text on it.
    let left = img.enumerate_pixels().filter(|(x, _, _)| *x < panel_end - 10);
    let mut colours = std::collections::HashMap::new();
    for (_, _, p) in left {
        *colours.entry(p.0).or_insert(0usize) += 1;
    }
    let (fill, n) = colours.iter().max_by_key(|(_, n)| **n).map(|(c, n)| (*c, *n)).unwrap();
    assert!(n > (panel_end as usize - 10) * h as usize / 2, "a uniform panel fill {fill:?} over the left strip");
    assert!(colours.len() > 20, "text and widgets on the panel ({} colours)", colours.len());
    assert_ne!(fill, [31, 31, 36], "the panel is not the window's clear colour (0.12, 0.12, 0.14)");
    std::fs::remove_dir_all(&dir).ok();
}

/// `usar gui … --overlays all`: on a TeSLiSMA team of 12 at step 240 (the README's
/// animation: its chain on the wall, Fillers in their frames), each overlay's colour is in
/// the field only with the overlays on — the chain's magenta links and the Head's dark-red
/// ring, the Fillers' teal frame borders, the mother's dimmed undecided cells. (This run has
/// no Pebble and no topological map yet at step 240: `tests/it/animate.rs` checks those, and
/// every overlay at its exact pixels, through the same drawing.)
#[test]
fn each_overlay_shows_in_the_window_only_when_it_is_on() {
    use usar::picture::palette::{UNEXPLORED, dim};
    use usar::strategy::teslisma::overlays::{CHAIN_LINK, FILLER_FRAME, HEAD_RING};
    let dir = std::env::temp_dir().join(format!("usar-gui-overlays-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("teslisma.ron");
    std::fs::write(
        &scene,
        "Scenario(name: \"teslisma\", seed: 2, fields: [Generate(size: (50, 50), count: 1, victims: 1, generators: 2)], \
         runs: 1, teams: [Team(algorithm: Teslisma, agents: 12)], stop: MaxSteps, max_steps: 600)",
    )
    .unwrap();
    let shot = |overlays: &str| {
        let path = dir.join(format!("{}.png", overlays.replace(',', "-")));
        let (_, img) = screenshot(&[scene.to_str().unwrap(), "--steps", "240", "--frames", "10", "--overlays", overlays], &path);
        // Above the status bar, whose anti-aliased text has greys of every shade.
        image::imageops::crop_imm(&img, 0, 0, img.width(), img.height() - 40).to_image()
    };
    let rgb = |c: [u8; 4]| [c[0], c[1], c[2]];
    let (none, all) = (shot("none"), shot("all"));
    let panel_end = 330;
    let w = all.width();
    for (what, colour) in
        [("chain links", CHAIN_LINK), ("the Head's ring", HEAD_RING), ("frames", FILLER_FRAME), ("undecided cells", dim(UNEXPLORED))]
    {
        let (off, on) = (count(&none, panel_end, w, rgb(colour)), count(&all, panel_end, w, rgb(colour)));
        assert_eq!(off, 0, "{what}: {colour:?} in the field with no overlay");
        assert!(on > 20, "{what}: only {on} px of {colour:?} with the overlays on");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// A scenario with two teams opens side by side: TeSLiSMA and Hybrid B&M on the same field,
/// each half of the field area drawn with the same rubble.
#[test]
fn a_scenario_with_two_teams_opens_side_by_side() {
    let dir = std::env::temp_dir().join(format!("usar-gui-sides-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (_, img) = screenshot(&["scenes/app_teslisma_vs_hybrid.ron", "--steps", "150", "--frames", "10"], &dir.join("sides.png"));
    // Above the status bar, whose anti-aliased text crosses the middle (its greys and whites
    // move with what it says: "coverage 0.0 %" put 3 px of the field's colours there).
    let img = image::imageops::crop_imm(&img, 0, 0, img.width(), img.height() - 40).to_image();
    let (w, panel_end) = (img.width(), 330);
    let middle = (panel_end + w) / 2;
    let left = count(&img, panel_end, middle - 4, [48, 48, 52]);
    let right = count(&img, middle + 4, w, [48, 48, 52]);
    assert!(left > 5_000 && right > 5_000, "rubble in both views: {left} and {right} px");
    // Two views, apart: the window's clear colour down the middle, no field there (one
    // field centred in the window would cover it).
    let gap = count(&img, middle - 2, middle + 2, [31, 31, 36]);
    let field = count(&img, middle - 2, middle + 2, [48, 48, 52]) + count(&img, middle - 2, middle + 2, [255, 255, 255]);
    assert!(gap > 4 * 500 && field == 0, "a gap between the views: {gap} px of the clear colour, {field} px of field");
    // The same field: each view's rubble within a few per cent of the other's.
    assert!(left.abs_diff(right) * 20 < left, "the same field twice: {left} against {right} px");
    std::fs::remove_dir_all(&dir).ok();
}
