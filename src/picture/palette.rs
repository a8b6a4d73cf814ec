//! The colours of a drawn field, one source for the desktop app and `usar animate`: the
//! field as the dissertation draws it (obstacles dark, unexplored pathways white, explored
//! grey, victims red, darker once found) and the agents in their Table 6.1 LED colours.

use crate::agent::Led;

pub use crate::canvas::Rgba;

pub const OBSTACLE: Rgba = [48, 48, 52, 255];
pub const UNEXPLORED: Rgba = [255, 255, 255, 255];
pub const EXPLORED: Rgba = [178, 178, 178, 255];
pub const VICTIM: Rgba = [230, 30, 30, 255];
pub const VICTIM_FOUND: Rgba = [120, 10, 10, 255];
/// A free cell some memory (or the mother's map) holds to be rubble.
pub const BELIEVED_RUBBLE: Rgba = [90, 110, 230, 255];
/// The mother, beside the entrance.
pub const MOTHER: Rgba = [166, 51, 191, 255];
/// The mother's topological map: its skeleton, critical lines and a re-dispatched agent's
/// route (§6.2.5, Fig 6.12).
pub const SKELETON: Rgba = [20, 120, 40, 255];
pub const CRITICAL_LINE: Rgba = [230, 90, 0, 255];
pub const ROUTE: Rgba = [0, 90, 200, 255];
/// The tints that tell the topological map's regions apart.
pub const REGIONS: [Rgba; 6] =
    [[120, 200, 255, 255], [255, 200, 120, 255], [160, 255, 160, 255], [255, 150, 200, 255], [200, 170, 255, 255], [255, 255, 140, 255]];

/// `a` moved a share `t` (0 to 1) of the way to `b`.
pub fn mix(a: Rgba, b: Rgba, t: f64) -> Rgba {
    let m = |x: u8, y: u8| (x as f64 + (y as f64 - x as f64) * t).round() as u8;
    [m(a[0], b[0]), m(a[1], b[1]), m(a[2], b[2]), 255]
}

/// The colour an agent shows: its LED (Table 6.1), or orange while its strategy uses none.
pub fn led_colour(led: Led) -> Rgba {
    match led {
        Led::Red => [255, 40, 40, 255],
        Led::Green => [40, 200, 60, 255],
        Led::Yellow => [250, 220, 40, 255],
        Led::Blue => [50, 90, 255, 255],
        Led::Purple => [160, 60, 200, 255],
        Led::White => [250, 250, 250, 255],
        Led::Off => [255, 140, 0, 255],
    }
}

/// Visit counts as a heat map, pale yellow to deep red.
pub fn heat(t: f32) -> Rgba {
    let t = t.clamp(0.0, 1.0).sqrt();
    [255, (235.0 * (1.0 - t) + 20.0) as u8, (150.0 * (1.0 - t)) as u8, 255]
}

/// Dimmed: a cell nobody knows.
pub fn dim(c: Rgba) -> Rgba {
    [c[0] / 3, c[1] / 3, c[2] / 3, c[3]]
}
