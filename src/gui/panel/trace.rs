//! `usar gui --trace`: the status bar and the place of every named control, printed on stdout
//! as they change, one line each, so a script driving the window with synthetic input (the
//! test `tests/it/gui_driven.rs` with `xdotool`) knows where to click and sees what each click
//! did — in the words the status bar shows a user.

use std::collections::BTreeMap;

use bevy_egui::egui::{self, Rect, Response};

use super::super::live::Live;
use crate::metrics::{RunMetrics, STEP_SECONDS};

/// Where each named control was drawn this frame, the part of it on screen (a control
/// scrolled out of the panel is not listed).
#[derive(Debug, Default, Clone, PartialEq)]
pub struct Controls(BTreeMap<String, Rect>);

impl Controls {
    /// Notes `response` under `name`; passes it on.
    pub fn note(&mut self, name: impl Into<String>, response: Response) -> Response {
        // The part that senses the pointer: the rect clipped by its scroll area.
        if response.interact_rect.is_positive() {
            self.0.insert(name.into(), response.interact_rect);
        }
        response
    }
}

/// What was last printed.
#[derive(Default)]
pub struct Printed {
    status: String,
    controls: Controls,
}

/// The status bar's parts: step, robot time, coverage, victims, the run on screen, the
/// selected agent, the second team, and whether it plays.
pub(super) fn status_parts(live: &Live) -> Vec<String> {
    let metrics = live.sim.world().resource::<RunMetrics>();
    let step = live.sim.steps();
    let reachable = live.map.reachable_cells().max(1);
    let run = &live.running;
    let mut parts = vec![
        format!("step {step}"),
        format!("{:.2} h robot time", step as f64 * STEP_SECONDS / 3600.0),
        format!("coverage {:.1} %", 100.0 * metrics.covered as f64 / reachable as f64),
        format!("victims found {} of {}", metrics.discovered, live.map.victims().len()),
        format!("{} ×{}, seed {}", run.team.algorithm.name(), run.team.agents, run.seed),
    ];
    if let Some(id) = live.selected {
        parts.push(format!("agent {id} selected"));
    }
    if let (Some(rival), Some(team)) = (&live.rival, &run.rival) {
        let m = rival.sim.world().resource::<RunMetrics>();
        let stopped = rival.sim.stopped().map_or(String::new(), |r| format!(", stopped: {}", r.name()));
        parts.push(format!(
            "right, {}: coverage {:.1} %, victims {}{stopped}",
            team.label(),
            100.0 * m.covered as f64 / reachable as f64,
            m.discovered
        ));
    }
    parts.push(match live.sim.stopped() {
        Some(reason) => format!("stopped: {}", reason.name()),
        None if live.playing => "playing".into(),
        None => "paused".into(),
    });
    parts
}

/// Prints what changed since the last frame: `status: …` (the bar's parts joined by ` | `),
/// `control NAME x y w h` in window pixels, `control NAME gone`.
pub(super) fn print_changes(ctx: &egui::Context, live: &Live, printed: &mut Printed) {
    let status = status_parts(live).join(" | ");
    if status != printed.status {
        println!("status: {status}");
        printed.status = status;
    }
    if live.controls == printed.controls {
        return;
    }
    let scale = ctx.pixels_per_point();
    for (name, rect) in &live.controls.0 {
        if printed.controls.0.get(name) != Some(rect) {
            let r = rect.min * scale;
            println!("control {name} {:.0} {:.0} {:.0} {:.0}", r.x, r.y, rect.width() * scale, rect.height() * scale);
        }
    }
    for name in printed.controls.0.keys().filter(|n| !live.controls.0.contains_key(*n)) {
        println!("control {name} gone");
    }
    printed.controls = live.controls.clone();
}
