//! The readings section: every reading of the dissertation a run can be switched to.

use bevy::prelude::*;
use bevy_egui::egui::{self, Ui};

use super::super::live::Live;
use crate::scenario::readings::{Choice, Choices, READINGS, Stage};

/// Every reading of the dissertation that acts on a run (`usar readings`), switchable: the
/// value the settings run under, the default first; "Apply (new run)" runs under them.
pub(super) fn readings_section(ui: &mut Ui, live: &mut Live) {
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
