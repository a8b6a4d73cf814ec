//! EDAEA's belief over where it stands (§5.4.1, eq 5.3–5.5): a probability for each cell of
//! a window of belief points around its dead-reckoned pose, updated by a Bayes filter
//!
//!   Bel(s′) = α O(s′, a, z) Σ_{s ∈ Wv} T(s′, a, s) Bel(s)                    (eq 5.5)
//!
//! after every move. Under the text's perfect sensing (§5.4, l.1445: O = 1; Alg 8 line 2:
//! b0 = 1, `EdaeaObservation::Perfect`) the filter restarts certain at the pose the move left
//! ([`Belief::restart`]) and only predicts: Bel(s′) = T(s′, a, s) (§5.4.3). Under
//! `WindowAgainstMemory` the belief carries over, and the agent compares what it
//! senses, z, with what its memory says around each candidate cell s′: a known cell that
//! disagrees with z makes s′ a worse explanation by the factor ε (`edaea_mismatch`), and the
//! most probable cell is the corrected pose ([`Belief::observe`]).

use crate::agent::{Window, terrain_free};
use crate::field::{NEIGHBOURS_8, Pos};
use crate::memory::{FREE, MemoryGrid, OCCUPIED, UNKNOWN};

use super::transition::Transition;

/// A belief over the (2r+1)² cells around `centre`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Belief {
    radius: i32,
    centre: Pos,
    p: Vec<f64>,
    scratch: Vec<f64>,
    /// What memory records of the window and the ring around it (see [`Self::read`]).
    recorded: Vec<Recorded>,
}

/// What memory records of a cell, as far as the filter tells records apart.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Recorded {
    Unknown,
    Free,
    /// Sensed closed, or beyond the grid.
    Occupied,
    /// A filled-in probability (a TeSLiSMA Filler's virtual wall, 0.75): known, not free,
    /// yet no obstacle to a slip.
    Filled,
}

impl Recorded {
    fn of(occupancy: f32) -> Self {
        match occupancy {
            UNKNOWN => Self::Unknown,
            FREE => Self::Free,
            OCCUPIED => Self::Occupied,
            _ => Self::Filled,
        }
    }

    /// A known cell that disagrees with a window cell sensed `free`. A filled-in guess is no
    /// evidence either way (automatic filling, §6.2.3, guesses what the Filler never saw):
    /// counted, a pathway seen where the guess was would move a true belief.
    #[inline]
    fn contradicts(self, free: bool) -> bool {
        matches!(self, Self::Free | Self::Occupied) && (self == Self::Free) != free
    }
}

impl Belief {
    /// Certainty of standing on `at` (the entrance at release, §5.4.1: "an initial belief is
    /// assumed to be known").
    pub fn certain(radius: i32, at: Pos) -> Self {
        let side = (2 * radius + 1) as usize;
        let mut b = Self { radius, centre: at, p: vec![0.0; side * side], scratch: vec![0.0; side * side], recorded: Vec::new() };
        let c = b.slot(at).expect("the centre is in the window");
        b.p[c] = 1.0;
        b
    }

    /// Certainty of standing on `at` again, in place.
    pub fn restart(&mut self, at: Pos) {
        self.p.fill(0.0);
        self.centre = at;
        let c = self.slot(at).expect("the centre is in the window");
        self.p[c] = 1.0;
    }

    pub fn centre(&self) -> Pos {
        self.centre
    }

    fn side(&self) -> i32 {
        2 * self.radius + 1
    }

    #[inline]
    fn slot(&self, p: Pos) -> Option<usize> {
        let d = p - self.centre;
        (d.x.abs() <= self.radius && d.y.abs() <= self.radius).then(|| ((d.y + self.radius) * self.side() + d.x + self.radius) as usize)
    }

    #[inline]
    fn cell(&self, slot: usize) -> Pos {
        let side = self.side() as usize;
        self.centre + Pos::new((slot % side) as i32 - self.radius, (slot / side) as i32 - self.radius)
    }

    /// Bel of cell `p` (0 outside the window).
    pub fn at(&self, p: Pos) -> f64 {
        self.slot(p).map_or(0.0, |i| self.p[i])
    }

    /// Each cell of the window with its belief.
    pub fn cells(&self) -> impl Iterator<Item = (Pos, f64)> + '_ {
        (0..self.p.len()).map(|i| (self.cell(i), self.p[i]))
    }

    /// The prediction of eq 5.5: the agent moved in direction `k`, so the window follows the
    /// dead-reckoned pose to `centre + k`, and the belief at each cell s is carried to where
    /// T(s′, a, s) sends it. Sides "free" by memory (free or unknown) can be slipped onto;
    /// a cell whose intended target memory knows closed could not have moved and keeps its
    /// belief. Belief carried out of the window is lost.
    pub fn predict(&mut self, k: usize, t: Transition, memory: &MemoryGrid) {
        let offsets = self.read(memory);
        let (radius, side) = (self.radius, self.side());
        let shift = NEIGHBOURS_8[k];
        self.scratch.fill(0.0);
        for (i, (x, y)) in self.grid().enumerate() {
            let mass = self.p[i];
            if mass == 0.0 {
                continue;
            }
            // The cell, relative to the window's new centre.
            let s = Pos::new(x - radius, y - radius) - shift;
            let at = self.recorded_slot(x, y);
            let open = |j: usize| self.recorded[at.wrapping_add_signed(offsets[j])] != Recorded::Occupied;
            let landings: [(Pos, f64); 3] =
                if open(k) { t.outcomes(k, open).map(|(j, q)| (s + NEIGHBOURS_8[j], q)) } else { [(s, 1.0), (s, 0.0), (s, 0.0)] };
            for (d, q) in landings {
                if q > 0.0 && d.x.abs() <= radius && d.y.abs() <= radius {
                    self.scratch[((d.y + radius) * side + d.x + radius) as usize] += mass * q;
                }
            }
        }
        std::mem::swap(&mut self.p, &mut self.scratch);
        self.centre += shift;
        self.normalise();
    }

    /// The correction of eq 5.5: O(s′, a, z) compares the sensed window `z` with memory
    /// around each s′ — every known cell that disagrees multiplies by `mismatch` — and a
    /// candidate memory knows closed is all but ruled out. Returns O of the centre: below 1
    /// when what the agent senses contradicts its memory at the dead-reckoned pose.
    pub fn observe(&mut self, z: &Window, memory: &MemoryGrid, mismatch: f64) -> f64 {
        let sensed: [bool; 8] = std::array::from_fn(|j| terrain_free(z.0[j]));
        let centre = self.slot(self.centre).expect("centre");
        let offsets = self.read(memory);
        let mut at_centre = 1.0;
        for (i, (x, y)) in self.grid().enumerate() {
            if self.p[i] == 0.0 && i != centre {
                continue;
            }
            let at = self.recorded_slot(x, y);
            let o = explanation(self.recorded[at], |j| self.recorded[at.wrapping_add_signed(offsets[j])], &sensed, mismatch);
            self.p[i] *= o;
            if i == centre {
                at_centre = o;
            }
        }
        self.normalise();
        at_centre
    }

    /// O(s′, a, z) of one cell `s` (see [`Self::observe`]): 1 when memory around `s` agrees
    /// with the sensed window `z`.
    pub fn explains(&self, s: Pos, z: &Window, memory: &MemoryGrid, mismatch: f64) -> f64 {
        let around = |j: usize| Recorded::of(memory.recorded_occupancy(s + NEIGHBOURS_8[j]));
        explanation(Recorded::of(memory.recorded_occupancy(s)), around, &std::array::from_fn(|j| terrain_free(z.0[j])), mismatch)
    }

    /// Reads what memory records of the window and the ring of cells around it into
    /// `recorded` (a square of side 2r + 3), and returns the offsets there of the eight
    /// neighbours of a cell. Every cell of the window asks about itself and its eight
    /// neighbours at each update: one read of the square saves eight of nine lookups, each
    /// with its bounds checks (the filter was a third of an EDAEA step, measured with
    /// callgrind).
    fn read(&mut self, memory: &MemoryGrid) -> [isize; 8] {
        let (r, stride) = (self.radius + 1, self.side() + 2);
        self.recorded.clear();
        for y in -r..=r {
            let y = self.centre.y + y;
            let xs = self.centre.x - r..self.centre.x + r + 1;
            match memory.recorded_row(y, xs.clone()) {
                Some(row) => self.recorded.extend(row.map(Recorded::of)),
                None => self.recorded.extend(xs.map(|x| Recorded::of(memory.recorded_occupancy(Pos::new(x, y))))),
            }
        }
        NEIGHBOURS_8.map(|d| (d.y * stride + d.x) as isize)
    }

    /// The window's cells as (column, row) from its south-west corner, in the order of `p`.
    fn grid(&self) -> impl Iterator<Item = (i32, i32)> + use<> {
        let side = self.side();
        (0..side).flat_map(move |y| (0..side).map(move |x| (x, y)))
    }

    /// Where the window's cell (`x`, `y`) is in `recorded`.
    #[inline]
    fn recorded_slot(&self, x: i32, y: i32) -> usize {
        ((y + 1) * (self.side() + 2) + x + 1) as usize
    }

    /// Normalises (α of eq 5.5); a belief that lost all its mass starts again, certain of
    /// the centre.
    fn normalise(&mut self) {
        let total: f64 = self.p.iter().sum();
        if total > 0.0 && total.is_finite() {
            self.p.iter_mut().for_each(|x| *x /= total);
        } else {
            *self = Self::certain(self.radius, self.centre);
        }
    }

    /// The most probable cell within `reach` of the centre; the centre keeps its place among
    /// equals.
    pub fn most_probable(&self, reach: i32) -> Pos {
        let (r, side) = (self.radius, self.side());
        let reach = reach.min(r);
        let mut best = (self.centre, self.at(self.centre));
        for y in -reach..=reach {
            for x in -reach..=reach {
                let b = self.p[((y + r) * side + x + r) as usize];
                if b > best.1 {
                    best = (self.centre + Pos::new(x, y), b);
                }
            }
        }
        best.0
    }

    /// Moves the window to `to`, keeping the belief of the cells still in it.
    pub fn recentre(&mut self, to: Pos) {
        if to == self.centre {
            return;
        }
        let (radius, side) = (self.radius, self.side());
        self.scratch.fill(0.0);
        for i in 0..self.p.len() {
            let d = self.cell(i) - to;
            if d.x.abs() <= radius && d.y.abs() <= radius {
                self.scratch[((d.y + radius) * side + d.x + radius) as usize] = self.p[i];
            }
        }
        std::mem::swap(&mut self.p, &mut self.scratch);
        self.centre = to;
        self.normalise();
    }
}

/// O(s, a, z) of a cell `s` that memory records as `at`, with `around(j)` recorded for its
/// neighbour in direction j: every known cell around `s` that disagrees with what is sensed
/// multiplies by `mismatch`, a candidate memory knows closed by its square.
fn explanation(at: Recorded, around: impl Fn(usize) -> Recorded, sensed: &[bool; 8], mismatch: f64) -> f64 {
    let mut o = if at == Recorded::Occupied { mismatch * mismatch } else { 1.0 };
    // Counted first, multiplied after: the same products, without a branch per cell.
    let disagree = sensed.iter().enumerate().filter(|&(j, &free)| around(j).contradicts(free)).count();
    for _ in 0..disagree {
        o *= mismatch;
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::CellCode;

    /// A memory of a 9×9 frame whose column x = 6 is rubble and the rest free, all known.
    fn walled() -> MemoryGrid {
        let mut m = MemoryGrid::new(9, 9);
        for y in 1..8 {
            for x in 1..8 {
                let at = Pos::new(x, y);
                let w = Window(std::array::from_fn(|j| {
                    let p = at + NEIGHBOURS_8[j];
                    if p.x == 6 { CellCode::OBSTACLE } else { CellCode::FREE }
                }));
                if x != 6 {
                    m.sense(at, &w);
                }
            }
        }
        m
    }

    fn window_at(at: Pos) -> Window {
        Window(std::array::from_fn(|j| {
            let p = at + NEIGHBOURS_8[j];
            if p.x == 6 || !(0..9).contains(&p.x) || !(0..9).contains(&p.y) { CellCode::OBSTACLE } else { CellCode::FREE }
        }))
    }

    #[test]
    fn prediction_spreads_by_the_transition_model() {
        let m = walled();
        let mut b = Belief::certain(3, Pos::new(3, 4));
        b.predict(2, Transition { side: 0.15 }, &m); // north
        assert_eq!(b.centre(), Pos::new(3, 5));
        assert!((b.at(Pos::new(3, 5)) - 0.70).abs() < 1e-12);
        assert!((b.at(Pos::new(4, 5)) - 0.15).abs() < 1e-12);
        assert!((b.at(Pos::new(2, 5)) - 0.15).abs() < 1e-12);
    }

    #[test]
    fn a_slip_beside_a_wall_is_corrected_by_what_the_agent_senses() {
        let m = walled();
        // Dead reckoning says (4, 5) after a move north from (4, 4); the agent really slipped
        // north-east to (5, 5), beside the rubble at x = 6.
        let mut b = Belief::certain(3, Pos::new(4, 4));
        b.predict(2, Transition { side: 0.15 }, &m);
        assert_eq!(b.centre(), Pos::new(4, 5));
        b.observe(&window_at(Pos::new(5, 5)), &m, 0.05);
        assert_eq!(b.most_probable(1), Pos::new(5, 5));
        assert!(b.at(Pos::new(5, 5)) > 0.9);
        b.recentre(Pos::new(5, 5));
        assert_eq!(b.centre(), Pos::new(5, 5));
        assert!(b.at(Pos::new(5, 5)) > 0.9);
    }
}
