//! A field's picture as the overlays draw on it: cells to pixels, north up, and the marks an
//! overlay makes — a dot, a filled cell, an outline, a line between two cells. The picture
//! module paints the field and hands each overlay a [`Sketch`]; a strategy's own overlays
//! (`Strategy::overlays`) draw on the same one.

use bevy::math::IVec2;
use image::{Rgba as Pixel, RgbaImage};

/// A colour, red, green, blue and alpha.
pub type Rgba = [u8; 4];

/// A picture of a field of height `h` cells, each cell `scale` pixels square; cell (0, 0) is
/// the south-west corner, pixel row 0 the north edge.
pub struct Sketch<'a> {
    img: &'a mut RgbaImage,
    h: u32,
    scale: u32,
}

impl<'a> Sketch<'a> {
    /// The picture `img` of a field `h` cells high at `scale` pixels a cell.
    pub fn new(img: &'a mut RgbaImage, h: u32, scale: u32) -> Self {
        Self { img, h, scale }
    }

    /// The pixel at the centre of cell `p`.
    fn centre(&self, p: IVec2) -> (i64, i64) {
        let s = self.scale as i64;
        (p.x as i64 * s + s / 2, (self.h as i64 - 1 - p.y as i64) * s + s / 2)
    }

    fn put(&mut self, x: i64, y: i64, c: Rgba) {
        if x >= 0 && y >= 0 && (x as u32) < self.img.width() && (y as u32) < self.img.height() {
            self.img.put_pixel(x as u32, y as u32, Pixel(c));
        }
    }

    /// A square a third of the cell's side at its centre (one pixel at least).
    pub fn dot(&mut self, p: IVec2, c: Rgba) {
        let (cx, cy) = self.centre(p);
        let r = (self.scale as i64 / 6).max(0);
        for dy in -r..=r {
            for dx in -r..=r {
                self.put(cx + dx, cy + dy, c);
            }
        }
    }

    /// The whole cell `p`.
    pub fn fill(&mut self, p: IVec2, c: Rgba) {
        let s = self.scale as i64;
        let (x0, y0) = (p.x as i64 * s, (self.h as i64 - 1 - p.y as i64) * s);
        for dy in 0..s {
            for dx in 0..s {
                self.put(x0 + dx, y0 + dy, c);
            }
        }
    }

    /// The one-pixel outline of the cells from `a` to `b` (inclusive corners).
    pub fn border(&mut self, a: IVec2, b: IVec2, c: Rgba) {
        let s = self.scale as i64;
        let (lo, hi) = (a.min(b), a.max(b));
        let (x0, x1) = (lo.x as i64 * s, (hi.x as i64 + 1) * s - 1);
        let (y0, y1) = ((self.h as i64 - 1 - hi.y as i64) * s, (self.h as i64 - lo.y as i64) * s - 1);
        for x in x0..=x1 {
            self.put(x, y0, c);
            self.put(x, y1, c);
        }
        for y in y0..=y1 {
            self.put(x0, y, c);
            self.put(x1, y, c);
        }
    }

    /// A line between two cells' centres (Bresenham), thickened to two pixels where a cell
    /// is large enough.
    pub fn line(&mut self, a: IVec2, b: IVec2, c: Rgba) {
        let ((mut x, mut y), (x1, y1)) = (self.centre(a), self.centre(b));
        let (dx, dy) = ((x1 - x).abs(), -(y1 - y).abs());
        let (sx, sy) = ((x1 - x).signum(), (y1 - y).signum());
        let mut err = dx + dy;
        loop {
            self.put(x, y, c);
            if self.scale >= 4 {
                self.put(x + 1, y, c);
                self.put(x, y + 1, c);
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
    fn a_border_outlines_its_cells_and_a_line_joins_two_centres() {
        const C: Rgba = [0, 160, 160, 255];
        let mut img = RgbaImage::new(20, 20);
        Sketch::new(&mut img, 4, 5).border(IVec2::new(1, 1), IVec2::new(2, 2), C);
        // Cells (1,1)–(2,2) span pixels x 5..=14, y 5..=14 (row 0 is the north edge).
        for (x, y) in [(5, 5), (14, 5), (5, 14), (14, 14), (9, 5)] {
            assert_eq!(img.get_pixel(x, y).0, C, "({x}, {y})");
        }
        assert_eq!(img.get_pixel(9, 9).0, [0, 0, 0, 0], "inside untouched");
        let mut img = RgbaImage::new(20, 20);
        Sketch::new(&mut img, 4, 5).line(IVec2::new(0, 0), IVec2::new(3, 0), C);
        // The south row's centres are at y = 17; the line runs x 2..=17 along it.
        assert!((2..=17).all(|x| img.get_pixel(x, 17).0 == C));
        assert_eq!(img.get_pixel(2, 12).0, [0, 0, 0, 0]);
    }
}
