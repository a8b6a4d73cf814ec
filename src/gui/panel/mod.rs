//! The egui side panel (scenario, field, team, errors, run controls, overlays, inspector,
//! live charts) and the status bar.

mod inspector;
mod overlays;
mod readings;
#[cfg(test)]
mod tests;
mod trace;

use std::path::PathBuf;

use bevy::prelude::*;
use bevy_egui::EguiContexts;
use bevy_egui::egui::{self, LayerId, Ui, UiBuilder};

use super::live::Live;
use crate::memory::{MemoryMode, Odometry};
use crate::metrics::StopRule;
use crate::scenario::{ScenarioFile, Team};
use crate::strategy::Algorithm;

use inspector::{charts, inspector};
use overlays::overlay_section;
use readings::readings_section;
pub use trace::Controls;

/// Width of the side panel in logical pixels.
pub const PANEL_WIDTH: f32 = 330.0;

/// Height of the strategy lists: all eleven at once, no scrolling.
const STRATEGY_LIST: f32 = 300.0;

pub fn panel(mut contexts: EguiContexts, mut live: ResMut<Live>, mut printed: Local<trace::Printed>) -> Result {
    let ctx = contexts.ctx_mut()?;
    live.controls = Controls::default();
    draw(ctx, &mut live);
    if live.trace_out {
        trace::print_changes(ctx, &live, &mut printed);
    }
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
    ui.horizontal(|ui| {
        for (i, part) in trace::status_parts(live).into_iter().enumerate() {
            if i > 0 {
                ui.separator();
            }
            ui.label(part);
        }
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
        let open = if live.edited { format!("{open} (edited)") } else { open };
        egui::ComboBox::from_label("scene").selected_text(open).show_ui(ui, |ui| {
            for path in &scenes {
                let name = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
                if ui.selectable_label(false, name).clicked() {
                    open_scenario(live, path);
                }
            }
        });
        // The path box starts from the scene open (afresh when another is opened).
        let id = ui.id().with("path").with(&live.scene);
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

/// Opens the scene at `path`; if it does not load or build, the run on screen stays.
fn open_scenario(live: &mut Live, path: &std::path::Path) {
    match ScenarioFile::load(path).and_then(|file| live.build(super::live::Settings::from_scenario(&file))) {
        Ok(()) => {
            live.scene = Some(path.to_path_buf());
            live.edited = false;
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
            live.controls.note("seed", ui.add(egui::DragValue::new(&mut s.seed)));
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
        if live.controls.note("regenerate", ui.button("Regenerate")).clicked() {
            live.rebuild();
        }
    });
}

fn team_section(ui: &mut Ui, live: &mut Live) {
    egui::CollapsingHeader::new("Team and errors").default_open(true).show(ui, |ui| {
        let (s, controls) = (&mut live.settings, &mut live.controls);
        egui::Grid::new("team").num_columns(2).show(ui, |ui| {
            ui.label("strategy");
            let list = egui::ComboBox::from_id_salt("strategy").height(STRATEGY_LIST).selected_text(s.team.algorithm.name());
            let combo = list.show_ui(ui, |ui| {
                for a in Algorithm::all() {
                    controls.note(format!("strategy={}", a.name()), ui.selectable_value(&mut s.team.algorithm, a, a.name()));
                }
            });
            controls.note("strategy", combo.response);
            ui.end_row();
            ui.label("agents");
            ui.add(egui::DragValue::new(&mut s.team.agents).range(1..=100));
            ui.end_row();
            ui.label("side by side");
            ui.horizontal(|ui| {
                let mut on = s.rival.is_some();
                ui.checkbox(&mut on, "");
                let mut rival = s.rival.clone().unwrap_or(Team { algorithm: Algorithm::HybridBrickMortar, name: None, ..s.team.clone() });
                ui.add_enabled_ui(on, |ui| {
                    egui::ComboBox::from_id_salt("rival").height(STRATEGY_LIST).selected_text(rival.algorithm.name()).show_ui(ui, |ui| {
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
        if live.controls.note("apply", ui.button("Apply (new run)")).clicked() {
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
            if live.controls.note("play", ui.button(label).on_hover_text("space")).clicked() {
                live.playing = !live.playing;
            }
            if live.controls.note("step", ui.button("Step").on_hover_text("→")).clicked() {
                live.playing = false;
                live.step();
            }
            if live.controls.note("reset", ui.button("Reset").on_hover_text("R")).clicked() {
                live.reset();
            }
            let to_stop = ui.button("To the stop").on_hover_text("as fast as possible until the stop rule");
            if live.controls.note("to-the-stop", to_stop).clicked() {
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
