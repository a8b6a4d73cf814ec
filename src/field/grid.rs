//! The search field as data (§3.2): a W×H grid of cell kinds with its victims and entrance.
//! This is what the generator makes, the box counter measures and the file formats store; a
//! run spawns its cell and victim entities from it (see [`super::plugin`]).

use std::collections::VecDeque;

use bevy::math::IVec2;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// A cell position: x east, y north, (0,0) the south-west corner (§3.2).
pub type Pos = IVec2;

/// The state of a cell as terrain (§3.2 states 1, 2 and 4; agents, state 3, are tracked
/// by the [`super::Field`] index because they move).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum CellKind {
    /// Rubble, including a victim's undetectable body parts.
    Obstacle,
    /// A victim's detectable part: one cell of a 2×2 block.
    Victim,
    /// A pathway.
    Free,
}

/// The eight neighbours in the order of SPEC §2: E, NE, N, NW, W, SW, S, SE
/// (counter-clockwise from east). The even indices are the 4-neighbourhood E, N, W, S.
pub const NEIGHBOURS_8: [Pos; 8] = [
    IVec2::new(1, 0),
    IVec2::new(1, 1),
    IVec2::new(0, 1),
    IVec2::new(-1, 1),
    IVec2::new(-1, 0),
    IVec2::new(-1, -1),
    IVec2::new(0, -1),
    IVec2::new(1, -1),
];

/// The 4-neighbourhood E, N, W, S (counter-clockwise from east, §3.3 / Fig 3.7).
pub const NEIGHBOURS_4: [Pos; 4] = [IVec2::new(1, 0), IVec2::new(0, 1), IVec2::new(-1, 0), IVec2::new(0, -1)];

/// The four cells of the 2×2 victim block whose south-west cell is `sw`.
pub fn victim_cells(sw: Pos) -> [Pos; 4] {
    // Saturating: a victim a file puts at i32::MAX is outside every field, not a panic.
    [sw, sw.saturating_add(IVec2::X), sw.saturating_add(IVec2::Y), sw.saturating_add(IVec2::ONE)]
}

/// A search field: terrain, the victims' south-west cells, and the entrance.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FieldMap {
    width: u32,
    height: u32,
    entrance: Pos,
    kinds: Vec<CellKind>,
    victims: Vec<Pos>,
}

impl FieldMap {
    /// A field of one kind everywhere, without victims.
    pub fn filled(width: u32, height: u32, kind: CellKind) -> Result<Self> {
        if width == 0 || height == 0 {
            return Err(Error::input(format!("field size {width}x{height}: both sides must be at least 1")));
        }
        let cells =
            crate::limits::cells(width as u64, height as u64, crate::limits::MAX_FIELD_CELLS).map_err(|e| e.context("field"))? as usize;
        Ok(Self { width, height, entrance: Pos::ZERO, kinds: vec![kind; cells], victims: Vec::new() })
    }

    /// Builds a field from terrain rows listed south to north, checking that the victim cells
    /// form the listed 2×2 blocks and that the entrance is a free cell.
    pub fn from_kinds(width: u32, height: u32, kinds: Vec<CellKind>, victims: Vec<Pos>, entrance: Pos) -> Result<Self> {
        let mut field = Self::filled(width, height, CellKind::Obstacle)?;
        if kinds.len() != field.kinds.len() {
            return Err(Error::input(format!("{} cells given for a {width}x{height} field", kinds.len())));
        }
        field.kinds = kinds;
        field.victims = victims;
        field.victims.sort_by_key(|v| (v.y, v.x));
        field.entrance = entrance;
        field.check()?;
        Ok(field)
    }

    fn check(&self) -> Result<()> {
        crate::limits::at_most("victims", self.victims.len() as u64, crate::limits::MAX_VICTIMS)?;
        let mut expected = vec![false; self.kinds.len()];
        for (k, &v) in self.victims.iter().enumerate() {
            for c in victim_cells(v) {
                let Some(i) = self.index(c) else {
                    return Err(Error::input(format!("victim {k} at ({}, {}) does not fit inside the field", v.x, v.y)));
                };
                if expected[i] {
                    return Err(Error::input(format!("victim {k} at ({}, {}) overlaps another victim", v.x, v.y)));
                }
                expected[i] = true;
            }
        }
        for (i, &kind) in self.kinds.iter().enumerate() {
            if (kind == CellKind::Victim) != expected[i] {
                let p = self.pos(i);
                return Err(Error::input(format!(
                    "cell ({}, {}) is {} but the victim list {} it",
                    p.x,
                    p.y,
                    if kind == CellKind::Victim { "a victim cell" } else { "not a victim cell" },
                    if expected[i] { "includes" } else { "does not include" }
                )));
            }
        }
        if self.kind(self.entrance) != Some(CellKind::Free) {
            return Err(Error::input(format!("entrance ({}, {}) is not a free cell inside the field", self.entrance.x, self.entrance.y)));
        }
        Ok(())
    }

    pub fn width(&self) -> u32 {
        self.width
    }

    pub fn height(&self) -> u32 {
        self.height
    }

    pub fn entrance(&self) -> Pos {
        self.entrance
    }

    /// Victims by their south-west cell, ordered south to north, then west to east
    /// (victim index = list index, the same in every file format).
    pub fn victims(&self) -> &[Pos] {
        &self.victims
    }

    pub fn cell_count(&self) -> usize {
        self.kinds.len()
    }

    /// The row-major index of a cell (south row first), or `None` outside the field.
    #[inline]
    pub fn index(&self, p: Pos) -> Option<usize> {
        (p.x >= 0 && p.y >= 0 && (p.x as u32) < self.width && (p.y as u32) < self.height)
            .then(|| p.y as usize * self.width as usize + p.x as usize)
    }

    #[inline]
    pub fn pos(&self, index: usize) -> Pos {
        IVec2::new((index % self.width as usize) as i32, (index / self.width as usize) as i32)
    }

    #[inline]
    pub fn kind(&self, p: Pos) -> Option<CellKind> {
        self.index(p).map(|i| self.kinds[i])
    }

    pub fn kinds(&self) -> &[CellKind] {
        &self.kinds
    }

    pub(crate) fn set_kind(&mut self, p: Pos, kind: CellKind) {
        if let Some(i) = self.index(p) {
            self.kinds[i] = kind;
        }
    }

    pub(crate) fn sort_victims(&mut self) {
        self.victims.sort_by_key(|v| (v.y, v.x));
    }

    pub(crate) fn clear_victims(&mut self) {
        self.victims.clear();
    }

    pub(crate) fn push_victim(&mut self, sw: Pos) {
        for c in victim_cells(sw) {
            self.set_kind(c, CellKind::Victim);
        }
        self.victims.push(sw);
    }

    pub fn free_cells(&self) -> usize {
        self.kinds.iter().filter(|&&k| k == CellKind::Free).count()
    }

    /// Free cells 4-connected to the entrance: the cells an explorer can stand on. With no
    /// corner cutting an 8-neighbour move joins the same cells as 4-neighbour moves do.
    pub fn reachable(&self) -> Vec<bool> {
        let mut seen = vec![false; self.kinds.len()];
        let Some(start) = self.index(self.entrance) else { return seen };
        if self.kinds[start] != CellKind::Free {
            return seen;
        }
        let mut queue = VecDeque::from([self.entrance]);
        seen[start] = true;
        while let Some(p) = queue.pop_front() {
            for d in NEIGHBOURS_4 {
                let q = p + d;
                if let Some(i) = self.index(q)
                    && !seen[i]
                    && self.kinds[i] == CellKind::Free
                {
                    seen[i] = true;
                    queue.push_back(q);
                }
            }
        }
        seen
    }

    pub fn reachable_cells(&self) -> usize {
        self.reachable().iter().filter(|&&r| r).count()
    }
}
