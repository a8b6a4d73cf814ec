//! Which one-cell moves an agent may make (SPEC §2): the 4- or 8-neighbourhood, and no corner
//! cutting — a diagonal move needs both orthogonal cells free of obstacles (a parameter).

use super::Window;
use crate::field::{CellCode, NEIGHBOURS_8, Pos};

/// The moves of a strategy: directions are indices into [`NEIGHBOURS_8`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Moves {
    pub eight: bool,
    pub corner_cutting: bool,
}

impl Moves {
    /// The 4-neighbourhood (E, N, W, S), as TREE and Brick & Mortar move.
    pub const FOUR: Self = Self { eight: false, corner_cutting: false };

    /// The direction indices, counter-clockwise from east.
    pub fn directions(self) -> impl Iterator<Item = usize> {
        (0..8).step_by(if self.eight { 1 } else { 2 })
    }

    /// Whether direction `k` is a move of this neighbourhood at all.
    pub fn has(self, k: usize) -> bool {
        self.eight || k.is_multiple_of(2)
    }

    /// Whether the diagonal `k`'s two orthogonal cells allow it, given a test of "free of
    /// obstacles" for a direction.
    #[inline]
    pub fn corner_ok(self, k: usize, clear: impl Fn(usize) -> bool) -> bool {
        k.is_multiple_of(2) || self.corner_cutting || (clear((k + 7) % 8) && clear((k + 1) % 8))
    }

    /// Whether the agent can move in direction `k` now, by what its window shows.
    #[inline]
    pub fn can_move(self, window: &Window, k: usize) -> bool {
        self.has(k) && window.0[k].is_open() && self.corner_ok(k, |j| terrain_free(window.0[j]))
    }
}

/// A pathway, whether or not a teammate stands on it.
#[inline]
pub fn terrain_free(code: CellCode) -> bool {
    code.is_open() || code.agent_id().is_some()
}

/// The direction index of a one-cell step, if it is one.
pub fn direction_of(step: Pos) -> Option<usize> {
    NEIGHBOURS_8.iter().position(|&d| d == step)
}
