//! A run drawn as a picture, without a window or a GPU: the field, the agents in their LED
//! colours, and the overlays asked for (TeSLiSMA's chain and Fillers' frames, Pebbles, the
//! mother's eq 6.6 map, visit counts). `usar animate` writes these frames as GIF or APNG;
//! the desktop app paints its field texture from the same cell colours.

mod encode;
pub mod palette;

pub use encode::{FrameFormat, FrameWriter};

use std::str::FromStr;

use bevy::prelude::*;
use image::{Rgba, RgbaImage};

use crate::agent::{Agent, Led, Pose};
use crate::error::{Error, Result};
use crate::field::{CellKind, Discovered, Field, FieldMap, Pos, Victim};
use crate::memory::{Memories, MemorySlot, OCCUPIED, UNKNOWN};
use crate::mother::Topology;
use crate::strategy::teslisma::{FillerState, Role, Route, Teslisma};
use palette::Rgba as Colour;

/// What is drawn over the field, each a switch (`--overlays`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Overlay {
    /// TeSLiSMA's chains: a link from each member to the one it follows, the Head ringed (§6.2.1).
    Chain,
    /// Each Filler's M′×M′ local frame (§6.2.3), its border, and the cells its memory has
    /// filled in behind a virtual wall (0.75, Fig 6.11), dotted.
    Frames,
    /// Pebbles, ringed (§6.3.2).
    Pebbles,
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
    pub const ALL: [Overlay; 6] = [Self::Chain, Self::Frames, Self::Pebbles, Self::Mother, Self::Visits, Self::Topology];

    pub fn name(self) -> &'static str {
        match self {
            Self::Chain => "chain",
            Self::Frames => "frames",
            Self::Pebbles => "pebbles",
            Self::Mother => "mother",
            Self::Visits => "visits",
            Self::Topology => "topology",
        }
    }
}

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
            "all" => return Ok(Self(Overlay::ALL.to_vec())),
            "none" | "" => return Ok(Self::default()),
            _ => {}
        }
        let mut set = Vec::new();
        for name in s.split(',').map(str::trim) {
            let o = Overlay::ALL.into_iter().find(|o| o.name() == name).ok_or_else(|| {
                let names: Vec<_> = Overlay::ALL.iter().map(|o| o.name()).collect();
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
    let canvas = Canvas { h, scale };
    // Each TeSLiSMA agent: id, pose, role, the one it follows, its frame, its memory.
    let mut members: Vec<(u16, Pos, Role, Option<u16>, Option<(Pos, Pos)>, Option<usize>)> = world
        .query::<(&Agent, &Pose, &Teslisma, Option<&FillerState>, Option<&MemorySlot>)>()
        .iter(world)
        .map(|(a, p, t, f, m)| (a.id, p.0, t.role, t.ahead, f.and_then(|f| f.frame), m.map(|m| m.0)))
        .collect();
    members.sort_by_key(|m| m.0);
    if overlays.has(Overlay::Frames) {
        let memories = world.get_resource::<Memories>();
        for &(_, _, role, _, frame, slot) in &members {
            if let (Role::Filler, Some((first, past))) = (role, frame) {
                canvas.border(&mut img, first, past - IVec2::ONE, palette::FILLER_FRAME);
                let Some(memory) = slot.and_then(|s| memories?.0.get(s)) else { continue };
                for y in first.y..past.y {
                    for x in first.x..past.x {
                        let p = IVec2::new(x, y);
                        // A filled-in guess: more likely rubble than not, never sensed.
                        if (UNKNOWN + 0.01..OCCUPIED).contains(&memory.occupancy(p)) {
                            canvas.dot(&mut img, p, palette::FILLER_FRAME);
                        }
                    }
                }
            }
        }
    }
    if overlays.has(Overlay::Chain) {
        for &(_, at, role, ahead, _, _) in &members {
            if !role.in_chain() {
                continue;
            }
            if let Some(ahead) = ahead.and_then(|id| members.iter().find(|m| m.0 == id)) {
                canvas.line(&mut img, at, ahead.1, palette::CHAIN_LINK);
            }
            if role == Role::Head {
                canvas.border(&mut img, at, at, palette::HEAD_RING);
            }
        }
    }
    if overlays.has(Overlay::Pebbles) {
        for &(_, at, role, _, _, _) in &members {
            if role == Role::Pebble {
                canvas.border(&mut img, at, at, palette::PEBBLE_RING);
            }
        }
    }
    if overlays.has(Overlay::Topology) {
        draw_topology(world, &canvas, &mut img);
    }
    // The mother, on the entrance's west side (outside the field when it is on the edge).
    let m = map.entrance() - IVec2::new(1, 0);
    if m.x >= 0 {
        canvas.fill(&mut img, m, palette::MOTHER);
    }
    img
}

/// The skeleton as a dot in each of its cells, each critical line's cells outlined, and the
/// route of every agent the mother sent in again, from where it stands through the doors
/// still to pass.
fn draw_topology(world: &mut World, canvas: &Canvas, img: &mut RgbaImage) {
    let routes: Vec<(Pos, Vec<Pos>)> =
        world.query::<(&Pose, &Route)>().iter(world).filter(|(_, r)| !r.0.is_empty()).map(|(p, r)| (p.0, r.0.clone())).collect();
    let Some(topology) = world.get_resource::<Topology>() else { return };
    for &p in &topology.skeleton {
        canvas.dot(img, p, palette::SKELETON);
    }
    for door in topology.graph.edge_weights() {
        for &p in &door.line {
            canvas.border(img, p, p, palette::CRITICAL_LINE);
        }
    }
    for (at, doors) in routes {
        // The next door is last.
        let mut from = at;
        for &door in doors.iter().rev() {
            canvas.line(img, from, door, palette::ROUTE);
            from = door;
        }
    }
}

/// Cells to pixels: a cell is `scale` pixels square, rows counted from the north.
struct Canvas {
    h: u32,
    scale: u32,
}

impl Canvas {
    /// The pixel at the centre of cell `p`.
    fn centre(&self, p: Pos) -> (i64, i64) {
        let s = self.scale as i64;
        (p.x as i64 * s + s / 2, (self.h as i64 - 1 - p.y as i64) * s + s / 2)
    }

    fn put(img: &mut RgbaImage, x: i64, y: i64, c: Colour) {
        if x >= 0 && y >= 0 && (x as u32) < img.width() && (y as u32) < img.height() {
            img.put_pixel(x as u32, y as u32, Rgba(c));
        }
    }

    /// A square a third of the cell's side at its centre (one pixel at least).
    fn dot(&self, img: &mut RgbaImage, p: Pos, c: Colour) {
        let (cx, cy) = self.centre(p);
        let r = (self.scale as i64 / 6).max(0);
        for dy in -r..=r {
            for dx in -r..=r {
                Self::put(img, cx + dx, cy + dy, c);
            }
        }
    }

    fn fill(&self, img: &mut RgbaImage, p: Pos, c: Colour) {
        let s = self.scale as i64;
        let (x0, y0) = (p.x as i64 * s, (self.h as i64 - 1 - p.y as i64) * s);
        for dy in 0..s {
            for dx in 0..s {
                Self::put(img, x0 + dx, y0 + dy, c);
            }
        }
    }

    /// The one-pixel outline of the cells from `a` to `b` (inclusive corners).
    fn border(&self, img: &mut RgbaImage, a: Pos, b: Pos, c: Colour) {
        let s = self.scale as i64;
        let (lo, hi) = (a.min(b), a.max(b));
        let (x0, x1) = (lo.x as i64 * s, (hi.x as i64 + 1) * s - 1);
        let (y0, y1) = ((self.h as i64 - 1 - hi.y as i64) * s, (self.h as i64 - lo.y as i64) * s - 1);
        for x in x0..=x1 {
            Self::put(img, x, y0, c);
            Self::put(img, x, y1, c);
        }
        for y in y0..=y1 {
            Self::put(img, x0, y, c);
            Self::put(img, x1, y, c);
        }
    }

    /// A line between two cells' centres (Bresenham), thickened to two pixels where a cell
    /// is large enough.
    fn line(&self, img: &mut RgbaImage, a: Pos, b: Pos, c: Colour) {
        let ((mut x, mut y), (x1, y1)) = (self.centre(a), self.centre(b));
        let (dx, dy) = ((x1 - x).abs(), -(y1 - y).abs());
        let (sx, sy) = ((x1 - x).signum(), (y1 - y).signum());
        let mut err = dx + dy;
        loop {
            Self::put(img, x, y, c);
            if self.scale >= 4 {
                Self::put(img, x + 1, y, c);
                Self::put(img, x, y + 1, c);
            }
            if x == x1 && y == y1 {
                break;
            }
            let e2 = 2 * err;
            if e2 >= dy {
                err += dy;
                x += sx;
            }
            if e2 <= dx {
                err += dx;
                y += sy;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overlays_parse_all_none_and_lists_and_name_a_bad_one() {
        assert_eq!("all".parse::<Overlays>().unwrap().0.len(), Overlay::ALL.len());
        assert!("none".parse::<Overlays>().unwrap().0.is_empty());
        assert_eq!("chain, frames,chain".parse::<Overlays>().unwrap().0, vec![Overlay::Chain, Overlay::Frames]);
        let e = "chain,links".parse::<Overlays>().unwrap_err().to_string();
        assert!(e.contains("`links`") && e.contains("pebbles"), "{e}");
    }

    #[test]
    fn a_border_outlines_its_cells_and_a_line_joins_two_centres() {
        let canvas = Canvas { h: 4, scale: 5 };
        let mut img = RgbaImage::new(20, 20);
        canvas.border(&mut img, IVec2::new(1, 1), IVec2::new(2, 2), palette::FILLER_FRAME);
        // Cells (1,1)–(2,2) span pixels x 5..=14, y 5..=14 (row 0 is the north edge).
        for (x, y) in [(5, 5), (14, 5), (5, 14), (14, 14), (9, 5)] {
            assert_eq!(img.get_pixel(x, y).0, palette::FILLER_FRAME, "({x}, {y})");
        }
        assert_eq!(img.get_pixel(9, 9).0, [0, 0, 0, 0], "inside untouched");
        let mut img = RgbaImage::new(20, 20);
        canvas.line(&mut img, IVec2::new(0, 0), IVec2::new(3, 0), palette::CHAIN_LINK);
        // The south row's centres are at y = 17; the line runs x 2..=17 along it.
        assert!((2..=17).all(|x| img.get_pixel(x, 17).0 == palette::CHAIN_LINK));
        assert_eq!(img.get_pixel(2, 12).0, [0, 0, 0, 0]);
    }
}
