//! Local frames (§6.2.3): the M′×M′ part of a field an agent explores in its own coordinates,
//! as its first cell and the cell past its last.

use crate::field::Pos;

/// A frame: its first cell and the cell past its last.
pub type Frame = (Pos, Pos);

/// Where a frame sits around a cell: its side M′ and the cell's offset (x0 = y0) inside it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FrameShape {
    pub side: u32,
    pub offset: u32,
}

impl FrameShape {
    /// The frame with `at` at (x0, y0) inside it, moved into the field if it sticks out.
    pub fn around(self, at: Pos, width: u32, height: u32) -> Frame {
        let lo = at - Pos::splat(self.offset as i32);
        place((lo, lo + Pos::splat(self.side as i32)), width, height)
    }
}

/// A frame of the same size (at most the field's) moved inside the field.
pub fn place((lo, end): Frame, width: u32, height: u32) -> Frame {
    let field = Pos::new(width as i32, height as i32);
    let size = (end - lo).min(field);
    let lo = lo.min(field - size).max(Pos::ZERO);
    (lo, lo + size)
}

/// The frame grown by `growth` cells in width and height, about its centre.
pub fn grown((lo, end): Frame, growth: u32, width: u32, height: u32) -> Frame {
    let g = growth as i32;
    place((lo - Pos::splat(g / 2), end + Pos::splat(g - g / 2)), width, height)
}

/// Whether `p` lies inside `frame`.
pub fn contains((lo, end): Frame, p: Pos) -> bool {
    p.cmpge(lo).all() && p.cmplt(end).all()
}
