//! The inspector (the selected agent) and the live charts.

use bevy::prelude::*;
use bevy_egui::egui::{self, Ui};
use egui_plot::{Line, Plot, PlotPoints};

use super::super::live::Live;
use crate::agent::{AgentState, BelievedPose, Led, Pose, StepsTaken};
use crate::field::Field;
use crate::performance::Performance;

pub(super) fn inspector(ui: &mut Ui, live: &mut Live) {
    egui::CollapsingHeader::new("Inspector").default_open(true).show(ui, |ui| {
        let Some(id) = live.selected else {
            ui.label("click an agent on the field");
            return;
        };
        let world = live.sim.world();
        let Some(e) = world.resource::<Field>().agent_entity(id) else { return };
        let (Some(pose), Some(believed), Some(steps), Some(state), Some(led)) = (
            world.get::<Pose>(e),
            world.get::<BelievedPose>(e),
            world.get::<StepsTaken>(e),
            world.get::<AgentState>(e),
            world.get::<Led>(e),
        ) else {
            return;
        };
        let strategy = live.running.team.algorithm;
        let mut rows = vec![
            ("agent", id.to_string()),
            ("strategy", strategy.name().to_string()),
            ("state", format!("{state:?}")),
            ("LED", format!("{led:?}")),
            ("true pose", format!("({}, {})", pose.0.x, pose.0.y)),
            ("believed pose", format!("({}, {})", believed.0.x, believed.0.y)),
            ("steps", steps.0.to_string()),
        ];
        if let Some(p) = world.get::<Performance>(e) {
            rows.push(("Ns, Nr", format!("{}, {}", p.steps, p.unique_cells)));
            rows.push(("U (eq 4.9)", format!("{:.4}", p.coverage)));
            rows.push(("reward (eq 5.1)", format!("{:.2}", p.earned)));
        }
        // What the agent's own strategy shows of it.
        let own = world.get_resource::<crate::strategy::Team>().and_then(|t| t.0.get(id as usize).copied()).unwrap_or(strategy);
        rows.extend(own.strategy().inspect(world, e));
        egui::Grid::new("inspector").num_columns(2).show(ui, |ui| {
            for (k, v) in rows {
                ui.label(k);
                ui.label(v);
                ui.end_row();
            }
        });
    });
}

/// The charts zoom only on purpose — Ctrl and the wheel, or a drag of the box with the
/// right button — and the wheel alone scrolls the panel over them; a double click or the
/// reset button fits them to the data again.
pub(super) fn charts(ui: &mut Ui, live: &Live) {
    egui::CollapsingHeader::new("Charts").default_open(true).show(ui, |ui| {
        let reset = ui.button("reset the charts' axes").clicked();
        let plot = |name: &str, height: f32| {
            let plot = Plot::new(name.to_owned()).height(height).allow_scroll(false).include_y(0.0);
            if reset { plot.reset() } else { plot }
        };
        // The second team's curves beside the first's, on the same charts.
        let mut teams = vec![(live.running.team.label(), &live.trace)];
        if let (Some(rival), Some(team)) = (&live.rival, &live.running.rival) {
            teams.push((team.label(), &rival.trace));
        }
        let curves = |f: fn(&crate::gui::live::Sample) -> f64| -> Vec<(String, PlotPoints)> {
            teams.iter().map(|(name, trace)| (name.clone(), trace.iter().map(|s| [s.step as f64, f(s)]).collect())).collect()
        };
        ui.label("coverage % over steps");
        let legend = teams.len() > 1;
        let with_legend = |p: Plot<'static>| if legend { p.legend(egui_plot::Legend::default()) } else { p };
        with_legend(plot("coverage", 110.0).include_y(100.0)).show(ui, |p| {
            for (name, points) in curves(|s| s.coverage) {
                p.line(Line::new(name, points));
            }
        });
        ui.label("victims found over steps");
        with_legend(plot("victims", 90.0)).show(ui, |p| {
            for (name, points) in curves(|s| s.victims_found as f64) {
                p.line(Line::new(name, points));
            }
        });
        let u: PlotPoints = live.trace.iter().map(|s| [s.step as f64, s.effectiveness]).collect();
        let r: PlotPoints = live.trace.iter().map(|s| [s.step as f64, s.reward_per_step]).collect();
        ui.label("team mean U (eq 4.9) and reward per step (eq 5.1)");
        plot("effectiveness", 90.0).include_y(1.0).show(ui, |p| {
            p.line(Line::new("U", u));
            p.line(Line::new("reward/step", r));
        });
        if let (Some(id), false) = (live.traced, live.agent_trace.is_empty()) {
            ui.label(format!("agent {id}: its U and reward per step, the team's means dashed"));
            let mine = |f: fn(&crate::gui::live::Sample) -> f64| -> PlotPoints {
                live.agent_trace.iter().map(|s| [s.step as f64, f(s)]).collect()
            };
            let from = live.agent_trace[0].step;
            let team = |f: fn(&crate::gui::live::Sample) -> f64| -> PlotPoints {
                live.trace.iter().filter(|s| s.step >= from).map(|s| [s.step as f64, f(s)]).collect()
            };
            plot("agent", 90.0).include_y(1.0).legend(egui_plot::Legend::default()).show(ui, |p| {
                p.line(Line::new("U", mine(|s| s.effectiveness)));
                p.line(Line::new("reward/step", mine(|s| s.reward_per_step)));
                p.line(Line::new("team U", team(|s| s.effectiveness)).style(egui_plot::LineStyle::dashed_loose()));
                p.line(Line::new("team reward/step", team(|s| s.reward_per_step)).style(egui_plot::LineStyle::dashed_loose()));
            });
        }
    });
}
