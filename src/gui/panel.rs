//! The egui side panel (scenario, field, team, errors, run controls, overlays, inspector,
//! live charts) and the status bar.

use std::path::PathBuf;

use bevy::prelude::*;
use bevy_egui::EguiContexts;
use bevy_egui::egui::{self, LayerId, Ui, UiBuilder};
use egui_plot::{Line, Plot, PlotPoints};

use super::live::Live;
use crate::agent::{AgentState, BelievedPose, Led, Pose, StepsTaken};
use crate::field::Field;
use crate::memory::{MemoryMode, Odometry};
use crate::metrics::StopRule;
use crate::metrics::{RunMetrics, STEP_SECONDS};
use crate::mother::GlobalMap;
use crate::performance::Performance;
use crate::picture::{Overlay, palette};
use crate::scenario::readings::{Choice, Choices, READINGS, Stage};
use crate::scenario::{ScenarioFile, Team};
use crate::strategy::Algorithm;
use crate::strategy::daea::Daea;
use crate::strategy::edaea::Edaea;
use crate::strategy::teslisma::{FillerState, Role, Teslisma};

/// Width of the side panel in logical pixels.
pub const PANEL_WIDTH: f32 = 330.0;

pub fn panel(mut contexts: EguiContexts, mut live: ResMut<Live>) -> Result {
    draw(contexts.ctx_mut()?, &mut live);
    Ok(())
}

/// The status bar and the side panel over the whole window, one frame.
fn draw(ctx: &egui::Context, live: &mut Live) {
    let mut root = Ui::new(ctx.clone(), "usar".into(), UiBuilder::new().layer_id(LayerId::background()).max_rect(ctx.viewport_rect()));
    egui::Panel::bottom("status").exact_size(26.0).show(&mut root, |ui| status_bar(ui, live));
    egui::Panel::left("controls").exact_size(PANEL_WIDTH).resizable(false).show(&mut root, |ui| {
        egui::ScrollArea::vertical().show(ui, |ui| controls(ui, live));
    });
}

fn status_bar(ui: &mut Ui, live: &Live) {
    let metrics = live.sim.world().resource::<RunMetrics>();
    let step = live.sim.steps();
    let reachable = live.map.reachable_cells().max(1);
    let state = match live.sim.stopped() {
        Some(reason) => format!("stopped: {}", reason.name()),
        None if live.playing => "playing".into(),
        None => "paused".into(),
    };
    ui.horizontal(|ui| {
        ui.label(format!("step {step}"));
        ui.separator();
        ui.label(format!("{:.2} h robot time", step as f64 * STEP_SECONDS / 3600.0));
        ui.separator();
        ui.label(format!("coverage {:.1} %", 100.0 * metrics.covered as f64 / reachable as f64));
        ui.separator();
        ui.label(format!("victims found {} of {}", metrics.discovered, live.map.victims().len()));
        if let Some(rival) = &live.rival {
            let m = rival.sim.world().resource::<RunMetrics>();
            ui.separator();
            let name = live.settings.rival.as_ref().map_or(String::new(), |t| t.label());
            let stopped = rival.sim.stopped().map_or(String::new(), |r| format!(", stopped: {}", r.name()));
            ui.label(format!(
                "right, {name}: coverage {:.1} %, victims {}{stopped}",
                100.0 * m.covered as f64 / reachable as f64,
                m.discovered
            ));
        }
        ui.separator();
        ui.label(state);
    });
}

fn controls(ui: &mut Ui, live: &mut Live) {
    ui.heading("usar");
    if let Some(message) = &live.message {
        ui.colored_label(egui::Color32::from_rgb(240, 90, 90), message);
    }
    scenario_section(ui, live);
    let before = live.settings.clone();
    field_section(ui, live);
    team_section(ui, live);
    readings_section(ui, live);
    if live.settings != before {
        live.message = None;
    }
    run_section(ui, live);
    overlay_section(ui, live);
    inspector(ui, live);
    charts(ui, live);
}

fn scenario_section(ui: &mut Ui, live: &mut Live) {
    egui::CollapsingHeader::new("Scenario").default_open(true).show(ui, |ui| {
        let scenes: Vec<PathBuf> = std::fs::read_dir("scenes")
            .map(|d| d.filter_map(|e| e.ok().map(|e| e.path())).filter(|p| p.extension().is_some_and(|e| e == "ron")).collect())
            .unwrap_or_default();
        let mut scenes = scenes;
        scenes.sort();
        let open = live.scene.as_ref().and_then(|p| p.file_stem()).map_or("a generated field".into(), |s| s.to_string_lossy().into_owned());
        egui::ComboBox::from_label("scene").selected_text(open).show_ui(ui, |ui| {
            for path in &scenes {
                let name = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
                if ui.selectable_label(false, name).clicked() {
                    open_scenario(live, path);
                }
            }
        });
        let id = ui.id().with("path");
        let shown = live.scene.as_ref().map_or("scenes/quickstart.ron".into(), |p| p.display().to_string());
        let mut path: String = ui.data_mut(|d| d.get_temp::<String>(id).unwrap_or(shown));
        ui.horizontal(|ui| {
            ui.text_edit_singleline(&mut path);
        });
        ui.horizontal(|ui| {
            if ui.button("Open RON").clicked() {
                open_scenario(live, &PathBuf::from(&path));
            }
            if ui.button("Save settings as RON").clicked() {
                let text = ron::ser::to_string_pretty(&live.settings.to_scenario(), ron::ser::PrettyConfig::new().struct_names(true));
                live.message = Some(
                    match text
                        .map_err(|e| e.to_string())
                        .and_then(|t| crate::error::write_atomically(std::path::Path::new(&path), t.as_bytes()).map_err(|e| e.to_string()))
                    {
                        Ok(()) => format!("saved {path}"),
                        Err(e) => e,
                    },
                );
            }
        });
        ui.data_mut(|d| d.insert_temp(id, path));
    });
}

fn open_scenario(live: &mut Live, path: &std::path::Path) {
    match ScenarioFile::load(path) {
        Ok(file) => {
            live.settings = super::live::Settings::from_scenario(&file);
            live.rebuild();
            live.scene = Some(path.to_path_buf());
        }
        Err(e) => live.message = Some(e.to_string()),
    }
}

fn field_section(ui: &mut Ui, live: &mut Live) {
    egui::CollapsingHeader::new("Field").default_open(true).show(ui, |ui| {
        let s = &mut live.settings;
        if let Some(path) = &s.field_file {
            ui.label(format!("file: {}", path.display()));
            if ui.button("Generate instead").clicked() {
                s.field_file = None;
            }
        }
        egui::Grid::new("field").num_columns(2).show(ui, |ui| {
            ui.label("size");
            ui.horizontal(|ui| {
                ui.add(egui::DragValue::new(&mut s.size.0).range(4..=512));
                ui.label("×");
                ui.add(egui::DragValue::new(&mut s.size.1).range(4..=512));
            });
            ui.end_row();
            ui.label("victims");
            ui.add(egui::DragValue::new(&mut s.victims).range(1..=64));
            ui.end_row();
            ui.label("generators");
            ui.add(egui::DragValue::new(&mut s.generators).range(1..=20));
            ui.end_row();
            ui.label("seed");
            ui.add(egui::DragValue::new(&mut s.seed));
            ui.end_row();
            ui.label("FDP band");
            ui.horizontal(|ui| {
                let mut on = s.fdp_band.is_some();
                ui.checkbox(&mut on, "");
                let mut band = s.fdp_band.unwrap_or((2.45, 2.75));
                ui.add_enabled(on, egui::DragValue::new(&mut band.0).speed(0.01).range(2.0..=3.0));
                ui.add_enabled(on, egui::DragValue::new(&mut band.1).speed(0.01).range(2.0..=3.0));
                s.fdp_band = on.then_some(band);
            });
            ui.end_row();
        });
        let id = ui.id().with("field-file");
        let mut file: String = ui.data_mut(|d| d.get_temp::<String>(id).unwrap_or_default());
        ui.horizontal(|ui| {
            ui.add(egui::TextEdit::singleline(&mut file).hint_text("field file (.ron .png .map .yaml)").desired_width(190.0));
            if ui.button("Load").clicked() && !file.is_empty() {
                live.settings.field_file = Some(PathBuf::from(&file));
                live.rebuild();
            }
        });
        ui.data_mut(|d| d.insert_temp(id, file));
        if ui.button("Regenerate").clicked() {
            live.rebuild();
        }
    });
}

fn team_section(ui: &mut Ui, live: &mut Live) {
    egui::CollapsingHeader::new("Team and errors").default_open(true).show(ui, |ui| {
        let s = &mut live.settings;
        egui::Grid::new("team").num_columns(2).show(ui, |ui| {
            ui.label("strategy");
            egui::ComboBox::from_id_salt("strategy").selected_text(s.team.algorithm.name()).show_ui(ui, |ui| {
                for a in Algorithm::all() {
                    ui.selectable_value(&mut s.team.algorithm, a, a.name());
                }
            });
            ui.end_row();
            ui.label("agents");
            ui.add(egui::DragValue::new(&mut s.team.agents).range(1..=100));
            ui.end_row();
            ui.label("side by side");
            ui.horizontal(|ui| {
                let mut on = s.rival.is_some();
                ui.checkbox(&mut on, "");
                let mut rival = s.rival.clone().unwrap_or(Team { algorithm: Algorithm::HybridBrickMortar, ..s.team.clone() });
                ui.add_enabled_ui(on, |ui| {
                    egui::ComboBox::from_id_salt("rival").selected_text(rival.algorithm.name()).show_ui(ui, |ui| {
                        for a in Algorithm::all() {
                            ui.selectable_value(&mut rival.algorithm, a, a.name());
                        }
                    });
                    ui.add(egui::DragValue::new(&mut rival.agents).range(1..=100));
                });
                s.rival = on.then_some(rival);
            });
            ui.end_row();
            ui.label("odometry error");
            ui.horizontal(|ui| {
                let mut on = s.spec.odometry.is_some();
                ui.checkbox(&mut on, "every");
                let mut every = s.spec.odometry.map_or(15, |Odometry::Periodic { every }| every);
                ui.add_enabled(on, egui::DragValue::new(&mut every).range(1..=1000));
                ui.label("steps");
                s.spec.odometry = on.then_some(Odometry::Periodic { every });
            });
            ui.end_row();
            ui.label("slip");
            ui.horizontal(|ui| {
                let mut on = s.spec.slip.is_some();
                ui.checkbox(&mut on, "");
                let mut p = s.spec.slip.unwrap_or(0.15);
                ui.add_enabled(on, egui::Slider::new(&mut p, 0.0..=0.5));
                s.spec.slip = on.then_some(p);
            });
            ui.end_row();
            ui.label("memory");
            ui.horizontal(|ui| {
                ui.selectable_value(&mut s.spec.memory, MemoryMode::Own, "own");
                ui.selectable_value(&mut s.spec.memory, MemoryMode::Shared, "shared");
            });
            ui.end_row();
            ui.label("stop");
            egui::ComboBox::from_id_salt("stop").selected_text(stop_name(s.spec.stop)).show_ui(ui, |ui| {
                for rule in [StopRule::FirstVictim, StopRule::AllVictims, StopRule::Coverage(1.0), StopRule::TeamDone, StopRule::MaxSteps] {
                    ui.selectable_value(&mut s.spec.stop, rule, stop_name(rule));
                }
            });
            ui.end_row();
        });
        if ui.button("Apply (new run)").clicked() {
            live.rebuild();
        }
    });
}

/// Every reading of the dissertation that acts on a run (`usar readings`), switchable: the
/// value the settings run under, the default first; "Apply (new run)" runs under them.
fn readings_section(ui: &mut Ui, live: &mut Live) {
    egui::CollapsingHeader::new("Readings").default_open(false).show(ui, |ui| {
        let spec = &mut live.settings.spec;
        egui::Grid::new("readings").num_columns(2).show(ui, |ui| {
            for reading in READINGS.iter().filter(|r| r.stage != Stage::Report && r.only_in.is_none()) {
                ui.label(reading.name).on_hover_text(reading.sections);
                let now = reading.value_of(spec);
                egui::ComboBox::from_id_salt(reading.name).selected_text(now).show_ui(ui, |ui| {
                    for (i, value) in reading.values.iter().enumerate() {
                        let label = if i == 0 { format!("{value} (default)") } else { value.to_string() };
                        if ui.selectable_label(now == *value, label).clicked() {
                            Choices(vec![Choice { reading, value: i }]).apply("app", spec);
                        }
                    }
                });
                ui.end_row();
            }
        });
        if ui.button("Apply (new run)").clicked() {
            live.rebuild();
        }
    });
}

fn stop_name(rule: StopRule) -> String {
    match rule {
        StopRule::FirstVictim => "first victim".into(),
        StopRule::AllVictims => "all victims".into(),
        StopRule::Coverage(f) => format!("coverage {:.0} %", 100.0 * f),
        StopRule::TeamDone => "team done".into(),
        StopRule::MaxSteps => "max steps".into(),
    }
}

fn run_section(ui: &mut Ui, live: &mut Live) {
    egui::CollapsingHeader::new("Run").default_open(true).show(ui, |ui| {
        ui.horizontal(|ui| {
            let label = if live.playing { "⏸ Pause" } else { "▶ Play" };
            if ui.button(label).on_hover_text("space").clicked() {
                live.playing = !live.playing;
            }
            if ui.button("Step").on_hover_text("→").clicked() {
                live.playing = false;
                live.step();
            }
            if ui.button("Reset").on_hover_text("R").clicked() {
                live.reset();
            }
            if ui.button("To the stop").on_hover_text("as fast as possible until the stop rule").clicked() {
                live.speed = None;
                live.playing = true;
            }
        });
        let mut fastest = live.speed.is_none();
        let mut rate = live.speed.unwrap_or(30.0);
        ui.horizontal(|ui| {
            ui.add_enabled(!fastest, egui::Slider::new(&mut rate, 1.0..=5000.0).logarithmic(true).text("steps/s"));
        });
        ui.checkbox(&mut fastest, "as fast as possible");
        live.speed = (!fastest).then_some(rate);
    });
}

fn overlay_section(ui: &mut Ui, live: &mut Live) {
    egui::CollapsingHeader::new("Overlays").default_open(false).show(ui, |ui| {
        for (overlay, label) in [
            (Overlay::Chain, "TeSLiSMA's chains (links, the Head ringed)"),
            (Overlay::Frames, "Fillers' local frames"),
            (Overlay::Pebbles, "Pebbles"),
            (Overlay::Mother, "the mother's map (eq 6.6)"),
            (Overlay::Visits, "visit heat map"),
            (Overlay::Topology, "the mother's topological map and routes"),
        ] {
            let mut on = live.overlays.has(overlay);
            if ui.checkbox(&mut on, label).changed() {
                live.overlays.0.retain(|&o| o != overlay);
                if on {
                    live.overlays.0.push(overlay);
                }
            }
        }
        ui.checkbox(&mut live.memory_overlay, "selected agent's memory");
        ui.checkbox(&mut live.belief_overlay, "selected EDAEA agent's belief over its pose");
        if live.settings.team.algorithm == Algorithm::Teslisma {
            reports_list(ui, live);
            ui.label("roles (Table 6.1 LEDs):");
            for role in [Role::Head, Role::Follower, Role::Tail, Role::Lost, Role::Idle, Role::Filler, Role::Pebble] {
                ui.horizontal(|ui| {
                    let [r, g, b, _] = palette::led_colour(role.led());
                    let (rect, _) = ui.allocate_exact_size(egui::vec2(12.0, 12.0), egui::Sense::hover());
                    ui.painter().rect_filled(rect, 0.0, egui::Color32::from_rgb(r, g, b));
                    ui.label(role_name(role));
                });
            }
        }
    });
}

/// The grids the mother has received (§6.2.5): who delivered, when, and the frame it covered,
/// the latest first.
fn reports_list(ui: &mut Ui, live: &Live) {
    let Some(global) = live.sim.world().get_resource::<GlobalMap>() else { return };
    ui.label(format!("the mother's reports: {}", global.reports.len()));
    egui::ScrollArea::vertical().id_salt("reports").max_height(90.0).show(ui, |ui| {
        for r in global.reports.iter().rev() {
            let ((x0, y0), (x1, y1)) = ((r.frame.0.x, r.frame.0.y), (r.frame.1.x - 1, r.frame.1.y - 1));
            ui.label(format!("step {}: agent {}, frame ({x0}, {y0}) – ({x1}, {y1})", r.step, r.agent));
        }
    });
}

fn role_name(role: Role) -> &'static str {
    match role {
        Role::Head => "Head",
        Role::Follower => "Follower",
        Role::Tail => "Tail (and joining)",
        Role::Lost => "Lost (and reversing)",
        Role::Idle => "Idle",
        Role::Filler => "Filler",
        Role::Pebble => "Pebble",
        Role::Joining => "Joining",
        Role::Reversing => "Reversing",
    }
}

fn inspector(ui: &mut Ui, live: &mut Live) {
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
        let strategy = live.settings.team.algorithm;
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
        if let Some(t) = world.get::<Teslisma>(e) {
            rows.push(("TeSLiSMA role", role_name(t.role).to_string()));
            if let Some(ahead) = t.ahead {
                rows.push(("follows", format!("agent {ahead}")));
            }
            if let Some(f) = world.get::<FillerState>(e).filter(|_| t.role == Role::Filler) {
                rows.push(("Filler", format!("{:?}", f.phase)));
                if let Some((a, b)) = f.frame {
                    rows.push(("frame", format!("({}, {}) – ({}, {})", a.x, a.y, b.x - 1, b.y - 1)));
                }
            }
        }
        if let Some(d) = world.get::<Daea>(e) {
            rows.push(("DAEA mode", format!("{:?}", d.mode)));
        }
        if let Some(x) = world.get::<Edaea>(e) {
            rows.push(("EDAEA mode", format!("{:?}", x.mode)));
            rows.push(("belief of pose", format!("{:.3}", x.belief.at(believed.0))));
            rows.push(("pose corrections", x.corrections.to_string()));
            rows.push(("fractional Nr", format!("{:.1}", x.unique)));
        }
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
fn charts(ui: &mut Ui, live: &Live) {
    egui::CollapsingHeader::new("Charts").default_open(true).show(ui, |ui| {
        let reset = ui.button("reset the charts' axes").clicked();
        let plot = |name: &str, height: f32| {
            let plot = Plot::new(name.to_owned()).height(height).allow_scroll(false).include_y(0.0);
            if reset { plot.reset() } else { plot }
        };
        // The second team's curves beside the first's, on the same charts.
        let mut teams = vec![(live.settings.team.label(), &live.trace)];
        if let (Some(rival), Some(team)) = (&live.rival, &live.settings.rival) {
            teams.push((team.label(), &rival.trace));
        }
        let curves = |f: fn(&super::live::Sample) -> f64| -> Vec<(String, PlotPoints)> {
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
            let mine =
                |f: fn(&super::live::Sample) -> f64| -> PlotPoints { live.agent_trace.iter().map(|s| [s.step as f64, f(s)]).collect() };
            let from = live.agent_trace[0].step;
            let team = |f: fn(&super::live::Sample) -> f64| -> PlotPoints {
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

#[cfg(test)]
mod tests {
    use bevy_egui::egui::{Event, Modifiers, PointerButton, Pos2, RawInput, Rect, Shape, vec2};

    use super::*;
    use crate::gui::live::Settings;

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
    /// (the default) to usar's former ANT-with-weights.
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
        assert!(shows(&texts, "TeSLiSMA role") && shows(&texts, role_name(role)), "{role:?}: {texts:?}");
        assert!(shows(&texts, &format!("agent {}", ahead.unwrap())), "{texts:?}");
    }
}
