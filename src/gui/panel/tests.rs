//! The panel driven headless: egui frames with synthetic input, the texts drawn checked.

use bevy_egui::egui::{Event, Modifiers, PointerButton, Pos2, RawInput, Rect, Shape, vec2};

use super::*;
use crate::agent::{Pose, StepsTaken};
use crate::field::Field;
use crate::gui::live::Settings;
use crate::metrics::RunMetrics;
use crate::strategy::teslisma::Teslisma;

/// BRW on a generated 20×20 field with one victim, stopped only by the step budget.
fn small_run() -> Live {
    let mut settings = Settings { size: (20, 20), seed: 3, ..Settings::default() };
    settings.spec.stop = StopRule::MaxSteps;
    Live::new(settings).unwrap()
}

/// One frame of the status bar and panel, headless, with `events`: the texts drawn and
/// their rectangles.
fn frame(ctx: &egui::Context, live: &mut Live, events: Vec<Event>) -> Vec<(String, Rect)> {
    let input = RawInput { screen_rect: Some(Rect::from_min_size(Pos2::ZERO, vec2(1280.0, 2400.0))), events, ..default() };
    // A pass egui asks to discard (a grid sizing itself) is run again, as the app does.
    let mut output = ctx.run_ui(input, |ui| draw(ui.ctx(), live));
    fn texts(shape: &Shape, out: &mut Vec<(String, Rect)>) {
        match shape {
            Shape::Vec(shapes) => shapes.iter().for_each(|s| texts(s, out)),
            Shape::Text(t) => out.push((t.galley.text().to_string(), t.galley.rect.translate(t.pos.to_vec2()))),
            _ => {}
        }
    }
    let mut out = Vec::new();
    for clipped in std::mem::take(&mut output.shapes) {
        texts(&clipped.shape, &mut out);
    }
    // No renderer here to upload the font atlas to.
    output.drop_without_applying_deltas();
    out
}

fn shows(texts: &[(String, Rect)], text: &str) -> bool {
    texts.iter().any(|(t, _)| t == text)
}

/// Clicks the widget labelled `label` (press, then release a frame later); the texts after.
fn click(ctx: &egui::Context, live: &mut Live, label: &str) -> Vec<(String, Rect)> {
    let texts = frame(ctx, live, Vec::new());
    let at = texts.iter().find(|(t, _)| t == label).unwrap_or_else(|| panic!("no '{label}' in {texts:?}")).1.center();
    let button = |pressed| Event::PointerButton { pos: at, button: PointerButton::Primary, pressed, modifiers: Modifiers::NONE };
    frame(ctx, live, vec![Event::PointerMoved(at), button(true)]);
    frame(ctx, live, vec![button(false)]);
    frame(ctx, live, Vec::new())
}

#[test]
fn the_panel_shows_every_section_and_the_status_of_the_run() {
    let (ctx, mut live) = (egui::Context::default(), small_run());
    frame(&ctx, &mut live, Vec::new());
    let texts = frame(&ctx, &mut live, Vec::new());
    for text in ["usar", "Scenario", "Field", "Team and errors", "Run", "Overlays", "Inspector", "Charts"] {
        assert!(shows(&texts, text), "section '{text}' in {texts:?}");
    }
    for text in ["▶ Play", "Step", "Reset", "To the stop", "step 0", "0.00 h robot time", "victims found 0 of 1", "paused"] {
        assert!(shows(&texts, text), "'{text}' in {texts:?}");
    }
    // What the team has covered at step 0, of the field's reachable cells.
    let covered = live.sim.world().resource::<RunMetrics>().covered;
    let coverage = format!("coverage {:.1} %", 100.0 * covered as f64 / live.map.reachable_cells() as f64);
    assert!(covered > 0 && shows(&texts, &coverage), "'{coverage}' in {texts:?}");
    assert!(shows(&texts, "click an agent on the field"), "the inspector before a selection");
    assert!(shows(&texts, "brw"), "the team's strategy");
}

#[test]
fn the_run_buttons_step_play_pause_and_reset_the_run() {
    let (ctx, mut live) = (egui::Context::default(), small_run());
    click(&ctx, &mut live, "Step");
    let texts = click(&ctx, &mut live, "Step");
    assert_eq!(live.sim.steps(), 2);
    assert!(shows(&texts, "step 2"), "the status bar follows: {texts:?}");
    let texts = click(&ctx, &mut live, "▶ Play");
    assert!(live.playing);
    assert!(shows(&texts, "⏸ Pause") && shows(&texts, "playing"), "{texts:?}");
    assert_eq!(live.sim.steps(), 2, "the panel only asks; frames play the run");
    click(&ctx, &mut live, "⏸ Pause");
    assert!(!live.playing);
    let texts = click(&ctx, &mut live, "Reset");
    assert_eq!(live.sim.steps(), 0);
    assert!(shows(&texts, "step 0"));
    click(&ctx, &mut live, "To the stop");
    assert!(live.playing && live.speed.is_none(), "as fast as possible until the stop rule");
}

/// The Readings section switches a reading for the next run: EANT's weights from Alg 9's
/// (the default) to `visits-then-weights`, ANT with the weights deciding ties.
#[test]
fn a_reading_is_switched_in_the_panel() {
    let (ctx, mut live) = (egui::Context::default(), small_run());
    let texts = click(&ctx, &mut live, "Readings");
    assert!(shows(&texts, "eant-weights") && shows(&texts, "weights-alone"), "{texts:?}");
    click(&ctx, &mut live, "weights-alone");
    click(&ctx, &mut live, "visits-then-weights");
    assert_eq!(live.settings.spec.params.eant_weights, crate::strategy::EantWeights::VisitsThenWeights);
    let texts = frame(&ctx, &mut live, Vec::new());
    assert!(shows(&texts, "visits-then-weights"), "the combo shows the value picked: {texts:?}");
}

#[test]
fn the_inspector_shows_the_selected_agent() {
    let (ctx, mut live) = (egui::Context::default(), small_run());
    for _ in 0..6 {
        live.step();
    }
    live.selected = Some(0);
    frame(&ctx, &mut live, Vec::new());
    let texts = frame(&ctx, &mut live, Vec::new());
    let world = live.sim.world();
    let e = world.resource::<Field>().agent_entity(0).unwrap();
    let (pose, steps) = (world.get::<Pose>(e).unwrap().0, world.get::<StepsTaken>(e).unwrap().0);
    for text in ["agent", "true pose", "believed pose", "U (eq 4.9)"] {
        assert!(shows(&texts, text), "'{text}' in {texts:?}");
    }
    assert!(shows(&texts, &format!("({}, {})", pose.x, pose.y)), "agent 0 at {pose:?}: {texts:?}");
    assert!(shows(&texts, &steps.to_string()));
    assert!(!shows(&texts, "TeSLiSMA role"), "a BRW agent has none");
}

/// A TeSLiSMA agent shows its role (Table 6.1) and whom it follows.
#[test]
fn the_inspector_shows_a_teslisma_agents_role() {
    let mut settings = Settings { size: (30, 30), seed: 3, ..Settings::default() };
    settings.team = crate::scenario::Team { algorithm: Algorithm::Teslisma, agents: 6, name: None };
    let (ctx, mut live) = (egui::Context::default(), Live::new(settings).unwrap());
    for _ in 0..12 {
        live.step();
    }
    let world = live.sim.world_mut();
    let (id, role, ahead) = world
        .query::<(&crate::agent::Agent, &Teslisma)>()
        .iter(world)
        .find(|(_, t)| t.ahead.is_some())
        .map(|(a, t)| (a.id, t.role, t.ahead))
        .unwrap();
    live.selected = Some(id);
    frame(&ctx, &mut live, Vec::new());
    let texts = frame(&ctx, &mut live, Vec::new());
    assert!(shows(&texts, "TeSLiSMA role") && shows(&texts, role.name()), "{role:?}: {texts:?}");
    assert!(shows(&texts, &format!("agent {}", ahead.unwrap())), "{texts:?}");
}

/// The status bar names the run on screen: a seed or strategy edited in the panel shows once
/// Regenerate or Apply builds it, and Reset replays the run on screen, not the edited seed.
#[test]
fn the_status_bar_names_the_run_on_screen_until_the_edits_are_applied() {
    let mut live = small_run();
    let seed = live.running.seed;
    for _ in 0..30 {
        live.step();
    }
    let before = live.sim.world().resource::<RunMetrics>().covered;
    live.settings.seed = seed + 1;
    live.settings.team.algorithm = Algorithm::Ant;
    let status = trace::status_parts(&live).join(" | ");
    assert!(status.contains(&format!("brw ×3, seed {seed}")), "{status}");
    live.reset();
    for _ in 0..30 {
        live.step();
    }
    assert_eq!(live.sim.world().resource::<RunMetrics>().covered, before, "Reset replays the same run");
    live.rebuild();
    let status = trace::status_parts(&live).join(" | ");
    assert!(status.starts_with("step 0 |") && status.contains(&format!("ant ×3, seed {}", seed + 1)), "{status}");
}

/// A scene that does not load leaves the run, its settings and the scene box as they were.
#[test]
fn a_scene_that_does_not_load_changes_nothing_but_the_message() {
    let mut live = small_run();
    live.scene = Some("scenes/quickstart.ron".into());
    let (settings, seed) = (live.settings.clone(), live.running.seed);
    open_scenario(&mut live, std::path::Path::new("scenes/no-such-scene.ron"));
    assert_eq!((live.settings == settings, live.running.seed), (true, seed));
    assert_eq!(live.scene.as_deref(), Some(std::path::Path::new("scenes/quickstart.ron")));
    assert!(live.message.as_deref().is_some_and(|m| m.contains("no-such-scene")), "{:?}", live.message);
}
