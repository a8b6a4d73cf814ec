//! The discriminative complexity index of §2.2.2 and §3.2.2: box-counting dimensions of the
//! pathways (FDP) and of the obstacles (FDO), SPEC §4.

use serde::{Deserialize, Serialize};

use super::grid::{CellKind, FieldMap};

/// How a box that reaches past the foreground's bounding box counts (§3.2.2: the box
/// counting of FracLac, "the number of boxes … that contain pixels" at each size; the
/// dissertation does not say how boxes at the image's edge count).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum EdgeBoxes {
    /// By the share of its side inside the bounding box, on its more clipped axis: a square
    /// comes out at 2 and a line at 1 (see [`box_counting_dimension`]).
    #[default]
    Share,
    /// As a whole box, as FracLac counts a box that holds any foreground pixel: squares of
    /// side 33, 50 and 100 come out at 1.92, 1.84 and 1.87, a diagonal line at 0.95.
    Whole,
}

/// A field's complexity in both conventions of SPEC §4: `*_2d` is the box-counting dimension
/// of the binary image (in [1, 2] for a plane figure); the FracLac convention the
/// dissertation reports (FDP ≈ 2.45–2.75) is `1 + *_2d`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Complexity {
    pub fdp: f64,
    pub fdo: f64,
    pub fdp_2d: f64,
    pub fdo_2d: f64,
}

impl Complexity {
    /// FDP from the free cells (pathways); FDO from the occupied cells, obstacles and victim
    /// parts alike (§3.2.2 counts two cell types, occupied and free).
    pub fn of(field: &FieldMap) -> Self {
        Self::of_with(field, EdgeBoxes::Share)
    }

    /// As [`Complexity::of`], with edge boxes counted by `edges`.
    pub fn of_with(field: &FieldMap, edges: EdgeBoxes) -> Self {
        let (w, h) = (field.width() as usize, field.height() as usize);
        let path: Vec<bool> = field.kinds().iter().map(|&k| k == CellKind::Free).collect();
        let occupied: Vec<bool> = path.iter().map(|&p| !p).collect();
        let fdp_2d = box_counting_dimension_with(&path, w, h, edges);
        let fdo_2d = box_counting_dimension_with(&occupied, w, h, edges);
        Self { fdp: 1.0 + fdp_2d, fdo: 1.0 + fdo_2d, fdp_2d, fdo_2d }
    }
}

/// The box-counting dimension of a binary image (row-major, `width` × `height`): the
/// least-squares slope of log N(s) against log(1/s) (§2.2.2, eq 3.2–3.4).
///
/// * Sizes: 1 cell up to 40 % of the span of the foreground's bounding box (§3.2.2), in a
///   geometric series of ratio √2 (rounded, repeats dropped) so that every octave of scale
///   weighs the same in the fit; an integer series crowds the large sizes.
/// * Offsets: for each size, grids shifted by 0, ¼, ½ and ¾ of a box in each axis; the
///   smallest count is kept (the most efficient cover, Fig 3.4).
/// * Edge boxes: a box that reaches past the bounding box counts only by the share of its
///   side that lies inside it, on its more clipped axis (an axis on which the bounding box is
///   thinner than a box does not clip). Counting such a box as a whole box is what biases
///   naive box counting low: a 64×64 square needs ⌈64/s⌉² whole boxes, not (64/s)², and
///   comes out near 1.89 instead of 2. With the shares a line counts exactly L/s at every
///   size and offset (horizontal, vertical or diagonal), a filled square (L/s)² up to its
///   corner boxes. Measured: squares of side 33–100 give 1.995–1.998, lines 1.000, the
///   Sierpinski carpet 1.864 (81²) and 1.873 (243²) against log 8 / log 3 = 1.893.
///
/// Returns 0 for an empty image and for a single cell.
pub fn box_counting_dimension(image: &[bool], width: usize, height: usize) -> f64 {
    box_counting_dimension_with(image, width, height, EdgeBoxes::Share)
}

/// As [`box_counting_dimension`], with edge boxes counted by `edges`.
pub fn box_counting_dimension_with(image: &[bool], width: usize, height: usize, edges: EdgeBoxes) -> f64 {
    assert_eq!(image.len(), width * height, "image size");
    let Some(bbox) = bounding_box(image, width, height) else { return 0.0 };
    let (x0, y0, x1, y1) = bbox;
    let (span_x, span_y) = (x1 - x0 + 1, y1 - y0 + 1);
    let largest = ((span_x.max(span_y) as f64) * 0.4).floor().max(1.0) as usize;
    let sizes = size_series(largest);
    if sizes.len() < 2 {
        return 0.0;
    }
    let points: Vec<(f64, f64)> = sizes
        .iter()
        .map(|&s| {
            let n = smallest_cover(image, width, bbox, s, (span_x, span_y), edges);
            ((1.0 / s as f64).ln(), n.ln())
        })
        .collect();
    least_squares_slope(&points)
}

fn bounding_box(image: &[bool], width: usize, height: usize) -> Option<(usize, usize, usize, usize)> {
    let mut bbox: Option<(usize, usize, usize, usize)> = None;
    for y in 0..height {
        for x in 0..width {
            if image[y * width + x] {
                let b = bbox.get_or_insert((x, y, x, y));
                *b = (b.0.min(x), b.1.min(y), b.2.max(x), b.3.max(y));
            }
        }
    }
    bbox
}

/// 1, √2, 2, 2√2, 4, … rounded to whole cells, up to `largest`.
fn size_series(largest: usize) -> Vec<usize> {
    let mut sizes: Vec<usize> = (0..).map(|k| (2f64.powf(k as f64 / 2.0)).round() as usize).take_while(|&s| s <= largest).collect();
    sizes.dedup();
    sizes
}

/// The smallest box count of size `s` over the grid offsets, edge boxes counted by `edges`.
fn smallest_cover(
    image: &[bool],
    width: usize,
    (x0, y0, x1, y1): (usize, usize, usize, usize),
    s: usize,
    (span_x, span_y): (usize, usize),
    edges: EdgeBoxes,
) -> f64 {
    let mut offsets: Vec<usize> = (0..4).map(|q| q * s / 4).collect();
    offsets.dedup();
    let mut best = f64::INFINITY;
    let mut hit = Vec::new();
    for &ox in &offsets {
        for &oy in &offsets {
            // Box (i, j) covers x in [x0 − ox + i·s, x0 − ox + (i+1)·s), likewise in y.
            let nx = (span_x + ox).div_ceil(s);
            let ny = (span_y + oy).div_ceil(s);
            hit.clear();
            hit.resize(nx * ny, false);
            for y in y0..=y1 {
                let j = (y - y0 + oy) / s;
                for x in x0..=x1 {
                    if image[y * width + x] {
                        hit[j * nx + (x - x0 + ox) / s] = true;
                    }
                }
            }
            let share = |i: usize, offset: usize, span: usize| {
                if edges == EdgeBoxes::Whole {
                    return 1.0;
                }
                let lo = (i * s).max(offset);
                let hi = ((i + 1) * s).min(offset + span);
                (hi - lo) as f64 / s.min(span) as f64
            };
            let count: f64 = (0..ny)
                .flat_map(|j| (0..nx).map(move |i| (i, j)))
                .filter(|&(i, j)| hit[j * nx + i])
                .map(|(i, j)| share(i, ox, span_x).min(share(j, oy, span_y)))
                .sum();
            best = best.min(count);
        }
    }
    best
}

fn least_squares_slope(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let mx = points.iter().map(|p| p.0).sum::<f64>() / n;
    let my = points.iter().map(|p| p.1).sum::<f64>() / n;
    let sxy: f64 = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = points.iter().map(|p| (p.0 - mx).powi(2)).sum();
    sxy / sxx
}

#[cfg(test)]
mod tests {
    use super::*;

    fn image(w: usize, h: usize, on: impl Fn(usize, usize) -> bool) -> Vec<bool> {
        (0..h).flat_map(|y| (0..w).map(move |x| (x, y))).map(|(x, y)| on(x, y)).collect()
    }

    #[test]
    fn filled_square_has_dimension_two() {
        for side in [64, 33, 50, 100] {
            let d = box_counting_dimension(&image(side, side, |_, _| true), side, side);
            assert!((d - 2.0).abs() < 0.03, "{side}x{side} square: {d}");
        }
        // Inside a larger frame, away from the origin.
        let d = box_counting_dimension(&image(90, 90, |x, y| (10..74).contains(&x) && (20..84).contains(&y)), 90, 90);
        assert!((d - 2.0).abs() < 0.03, "offset square: {d}");
    }

    #[test]
    fn straight_lines_have_dimension_one() {
        let d = box_counting_dimension(&image(64, 64, |_, y| y == 17), 64, 64);
        assert!((d - 1.0).abs() < 0.03, "horizontal line: {d}");
        let d = box_counting_dimension(&image(100, 100, |x, _| x == 3), 100, 100);
        assert!((d - 1.0).abs() < 0.03, "vertical line: {d}");
        let d = box_counting_dimension(&image(81, 81, |x, y| x == y), 81, 81);
        assert!((d - 1.0).abs() < 0.03, "diagonal line: {d}");
    }

    fn in_carpet(mut x: usize, mut y: usize) -> bool {
        while x > 0 || y > 0 {
            if x % 3 == 1 && y % 3 == 1 {
                return false;
            }
            x /= 3;
            y /= 3;
        }
        true
    }

    #[test]
    fn sierpinski_carpet_has_dimension_log8_over_log3() {
        let expected = 8f64.ln() / 3f64.ln();
        for side in [81, 243] {
            let d = box_counting_dimension(&image(side, side, in_carpet), side, side);
            assert!((d - expected).abs() < 0.08, "carpet {side}: {d} vs {expected}");
        }
    }

    /// FracLac's whole edge boxes bias a filled square low — ⌈L/s⌉² boxes for (L/s)², most
    /// where s divides L worst — and a diagonal line too; the shares do not.
    #[test]
    fn whole_edge_boxes_bias_squares_and_lines_low() {
        for side in [33, 50, 100] {
            let square = image(side, side, |_, _| true);
            let share = box_counting_dimension_with(&square, side, side, EdgeBoxes::Share);
            let whole = box_counting_dimension_with(&square, side, side, EdgeBoxes::Whole);
            assert_eq!(share, box_counting_dimension(&square, side, side));
            assert!(share > 1.99 && whole < 1.93, "{side}×{side}: share {share}, whole {whole}");
        }
        let diagonal = image(81, 81, |x, y| x == y);
        let whole = box_counting_dimension_with(&diagonal, 81, 81, EdgeBoxes::Whole);
        assert!(whole < 0.96, "diagonal: {whole}");
    }

    #[test]
    fn empty_and_single_cell_images_are_zero() {
        assert_eq!(box_counting_dimension(&image(10, 10, |_, _| false), 10, 10), 0.0);
        assert_eq!(box_counting_dimension(&image(10, 10, |x, y| x == 4 && y == 4), 10, 10), 0.0);
    }
}
