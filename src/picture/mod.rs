//! A run drawn as a picture, without a window or a GPU: the field, the agents in their LED
//! colours, and the overlays asked for (the strategies' own, such as TeSLiSMA's chain, the
//! mother's eq 6.6 map and topological map, visit counts). `usar animate` writes these frames as GIF or APNG;
//! the desktop app paints its field texture from the same cell colours.

mod encode;
pub mod palette;

pub use encode::{FrameFormat, FrameWriter};

use std::str::FromStr;

use bevy::prelude::*;
use image::{Rgba, RgbaImage};

use crate::agent::{Agent, Led, Pose};
use crate::canvas::Sketch;
use crate::error::{Error, Result};
use crate::field::{CellKind, Discovered, Field, FieldMap, Pos, Victim};
use crate::mother::{Route, Topology};
use crate::strategy::{Algorithm, StrategyOverlay};
use palette::Rgba as Colour;

/// What is drawn over the field, each a switch (`--overlays`): the overlays of the registered
/// strategies (TeSLiSMA's chain, frames and Pebbles among them), and the mother's.
#[derive(Debug, Clone, Copy)]
pub enum Overlay {
    /// An overlay a strategy draws ([`crate::strategy::Strategy::overlays`]).
    Strategy(&'static StrategyOverlay),
    /// The mother's global map (eq 6.6): undecided cells dimmed, free cells she holds to be
    /// rubble tinted blue (the team's memories merged where nobody reports to her).
    Mother,
    /// Visit counts as a heat map over the explored cells.
    Visits,
    /// The mother's topological map (§6.2.5, Fig 6.12) once she has made one: its regions
    /// tinted apart, the skeleton, the critical lines, and the route each re-dispatched
    /// agent follows from door to door.
    Topology,
}

impl Overlay {
    /// Every overlay, in drawing order: the strategies' (in the registry's order), then the
    /// mother's topological map over them.
    pub fn all() -> Vec<Overlay> {
        let strategies = Algorithm::all().into_iter().flat_map(|a| a.strategy().overlays()).map(Self::Strategy);
        strategies.chain([Self::Mother, Self::Visits, Self::Topology]).collect()
    }

    pub fn name(self) -> &'static str {
        match self {
            Self::Strategy(o) => o.name,
            Self::Mother => "mother",
            Self::Visits => "visits",
            Self::Topology => "topology",
        }
    }

    /// Its switch in the app.
    pub fn label(self) -> &'static str {
        match self {
            Self::Strategy(o) => o.label,
            Self::Mother => "the mother's map (eq 6.6)",
            Self::Visits => "visit heat map",
            Self::Topology => "the mother's topological map and routes",
        }
    }
}

impl PartialEq for Overlay {
    fn eq(&self, other: &Self) -> bool {
        self.name() == other.name()
    }
}

impl Eq for Overlay {}

/// A set of overlays: `all`, `none`, or a comma list of their names.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Overlays(pub Vec<Overlay>);

impl Overlays {
    pub fn has(&self, o: Overlay) -> bool {
        self.0.contains(&o)
    }
}

impl FromStr for Overlays {
    type Err = Error;

    fn from_str(s: &str) -> Result<Self> {
        match s.trim() {
            "all" => return Ok(Self(Overlay::all())),
            "none" | "" => return Ok(Self::default()),
            _ => {}
        }
        let mut set = Vec::new();
        for name in s.split(',').map(str::trim) {
            let o = Overlay::all().into_iter().find(|o| o.name() == name).ok_or_else(|| {
                let names: Vec<_> = Overlay::all().iter().map(|o| o.name()).collect();
                Error::input(format!("unknown overlay `{name}`: all, none, or a comma list of {}", names.join(", ")))
            })?;
            if !set.contains(&o) {
                set.push(o);
            }
        }
        Ok(Self(set))
    }
}

/// Each cell's colour, row by row from the south-west corner (y up): the field, what has
/// been explored (or its visit counts), the mother's map, and the agents on top.
pub fn cell_colours(world: &mut World, map: &FieldMap, overlays: &Overlays) -> Vec<Colour> {
    let found: Vec<(Pos, bool)> = world.query::<(&Victim, &Discovered)>().iter(world).map(|(v, d)| (v.pos, d.0.is_some())).collect();
    let leds: Vec<(u16, Led)> = world.query::<(&Agent, &Led)>().iter(world).map(|(a, l)| (a.id, *l)).collect();
    let mother = overlays.has(Overlay::Mother).then(|| crate::mother::team_map(world)).flatten();
    let topology = overlays.has(Overlay::Topology).then(|| world.get_resource::<Topology>()).flatten();
    let field = world.resource::<Field>();
    let max_visits = (0..map.cell_count()).map(|i| field.visits(map.pos(i))).max().unwrap_or(1).max(1);
    let (w, h) = (map.width() as i32, map.height() as i32);
    let mut cells = Vec::with_capacity((w * h) as usize);
    for y in 0..h {
        for x in 0..w {
            let p = IVec2::new(x, y);
            let mut colour = match map.kind(p) {
                Some(CellKind::Obstacle) => palette::OBSTACLE,
                Some(CellKind::Victim) => {
                    let seen = found.iter().any(|&(v, f)| f && (p - v).cmpge(IVec2::ZERO).all() && (p - v).cmple(IVec2::ONE).all());
                    if seen { palette::VICTIM_FOUND } else { palette::VICTIM }
                }
                _ if overlays.has(Overlay::Visits) && field.visits(p) > 0 => palette::heat(field.visits(p) as f32 / max_visits as f32),
                _ if field.visits(p) > 0 => palette::EXPLORED,
                _ => palette::UNEXPLORED,
            };
            if let Some(global) = &mother {
                match global.belief(p) {
                    // Undecided: dimmed, and bluer the more eq 6.6 holds it occupied (a
                    // Filler's virtual walls, 0.75, lean so without deciding).
                    None => {
                        colour = palette::dim(palette::mix(colour, palette::BELIEVED_RUBBLE, (2.0 * global.probability(p) - 1.0).max(0.0)))
                    }
                    Some(false) if map.kind(p) == Some(CellKind::Free) => colour = palette::BELIEVED_RUBBLE,
                    _ => {}
                }
            }
            if let Some(n) = topology.and_then(|t| t.region_of(p)) {
                colour = palette::mix(colour, palette::REGIONS[n.index() % palette::REGIONS.len()], 0.45);
            }
            if let Some(id) = field.code(p).agent_id() {
                colour = palette::led_colour(leds.iter().find(|(a, _)| *a == id).map_or(Led::Off, |l| l.1));
            }
            cells.push(colour);
        }
    }
    cells
}

/// One frame: every cell a `scale` × `scale` square, north up, with the overlays drawn.
pub fn paint(world: &mut World, map: &FieldMap, overlays: &Overlays, scale: u32) -> RgbaImage {
    paint_with(world, map, overlays, scale, |_, c| c)
}

/// [`paint`], each cell's colour passed through `tint` before the overlays are drawn (the
/// app marks the selected agent and its memory so).
pub fn paint_with(world: &mut World, map: &FieldMap, overlays: &Overlays, scale: u32, tint: impl Fn(Pos, Colour) -> Colour) -> RgbaImage {
    let (w, h) = (map.width(), map.height());
    let cells: Vec<Colour> = cell_colours(world, map, overlays)
        .into_iter()
        .enumerate()
        .map(|(i, c)| tint(IVec2::new((i as u32 % w) as i32, (i as u32 / w) as i32), c))
        .collect();
    let mut img = RgbaImage::from_fn(w * scale, h * scale, |px, py| {
        let (x, y) = (px / scale, h - 1 - py / scale);
        Rgba(cells[(y * w + x) as usize])
    });
    let mut sketch = Sketch::new(&mut img, h, scale);
    for overlay in Overlay::all().into_iter().filter(|o| overlays.has(*o)) {
        match overlay {
            Overlay::Strategy(o) => (o.draw)(world, &mut sketch),
            Overlay::Topology => draw_topology(world, &mut sketch),
            Overlay::Mother | Overlay::Visits => {} // in the cells' colours
        }
    }
    // The mother, on the entrance's west side (outside the field when it is on the edge).
    let m = map.entrance() - IVec2::new(1, 0);
    if m.x >= 0 {
        sketch.fill(m, palette::MOTHER);
    }
    img
}

/// The skeleton as a dot in each of its cells, each critical line's cells outlined, and the
/// route of every agent the mother sent in again, from where it stands through the doors
/// still to pass.
fn draw_topology(world: &mut World, sketch: &mut Sketch) {
    let routes: Vec<(Pos, Vec<Pos>)> =
        world.query::<(&Pose, &Route)>().iter(world).filter(|(_, r)| !r.0.is_empty()).map(|(p, r)| (p.0, r.0.clone())).collect();
    let Some(topology) = world.get_resource::<Topology>() else { return };
    for &p in &topology.skeleton {
        sketch.dot(p, palette::SKELETON);
    }
    for door in topology.graph.edge_weights() {
        for &p in &door.line {
            sketch.border(p, p, palette::CRITICAL_LINE);
        }
    }
    for (at, doors) in routes {
        // The next door is last.
        let mut from = at;
        for &door in doors.iter().rev() {
            sketch.line(from, door, palette::ROUTE);
            from = door;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overlays_parse_all_none_and_lists_and_name_a_bad_one() {
        assert_eq!("all".parse::<Overlays>().unwrap().0.len(), Overlay::all().len());
        assert!("none".parse::<Overlays>().unwrap().0.is_empty());
        let names: Vec<_> = "chain, frames,chain".parse::<Overlays>().unwrap().0.into_iter().map(Overlay::name).collect();
        assert_eq!(names, ["chain", "frames"]);
        let e = "chain,links".parse::<Overlays>().unwrap_err().to_string();
        assert!(e.contains("`links`") && e.contains("pebbles"), "{e}");
    }
}
