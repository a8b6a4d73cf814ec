//! The overlays section: what is drawn over the field, the roles' legend and the reports
//! the mother has received.

use bevy::prelude::*;
use bevy_egui::egui::{self, Ui};

use super::super::live::Live;
use crate::mother::GlobalMap;
use crate::picture::{Overlay, palette};

pub(super) fn overlay_section(ui: &mut Ui, live: &mut Live) {
    egui::CollapsingHeader::new("Overlays").default_open(false).show(ui, |ui| {
        for overlay in Overlay::all() {
            let mut on = live.overlays.has(overlay);
            if ui.checkbox(&mut on, overlay.label()).changed() {
                live.overlays.0.retain(|&o| o != overlay);
                if on {
                    live.overlays.0.push(overlay);
                }
            }
            // The colours of a strategy's overlay, while it is on.
            if let (true, Overlay::Strategy(o)) = (on, overlay) {
                for &(what, colour) in o.colours {
                    swatch(ui, colour, what);
                }
            }
        }
        ui.checkbox(&mut live.memory_overlay, "selected agent's memory");
        ui.checkbox(&mut live.belief_overlay, "selected EDAEA agent's belief over its pose");
        let strategy = live.running.team.algorithm;
        if strategy.reports_to_mother() {
            reports_list(ui, live);
        }
        let legend = strategy.strategy().legend();
        if !legend.is_empty() {
            ui.label("roles (Table 6.1 LEDs):");
            for &(what, led) in legend {
                swatch(ui, palette::led_colour(led), what);
            }
        }
    });
}

/// A square of `colour` and what it marks.
fn swatch(ui: &mut Ui, [r, g, b, _]: palette::Rgba, what: &str) {
    ui.horizontal(|ui| {
        let (rect, _) = ui.allocate_exact_size(egui::vec2(12.0, 12.0), egui::Sense::hover());
        ui.painter().rect_filled(rect, 0.0, egui::Color32::from_rgb(r, g, b));
        ui.label(what);
    });
}

/// The grids the mother has received (§6.2.5): who delivered, when, and the frame it covered,
/// the latest first.
pub(super) fn reports_list(ui: &mut Ui, live: &Live) {
    let Some(global) = live.sim.world().get_resource::<GlobalMap>() else { return };
    ui.label(format!("the mother's reports: {}", global.reports.len()));
    egui::ScrollArea::vertical().id_salt("reports").max_height(90.0).show(ui, |ui| {
        for r in global.reports.iter().rev() {
            let ((x0, y0), (x1, y1)) = ((r.frame.0.x, r.frame.0.y), (r.frame.1.x - 1, r.frame.1.y - 1));
            ui.label(format!("step {}: agent {}, frame ({x0}, {y0}) – ({x1}, {y1})", r.step, r.agent));
        }
    });
}
