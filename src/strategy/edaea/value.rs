//! Eq 5.9's V over the text's unbounded horizon (§5.4.2: "V = E[Σ_{t=1}^∞ γ^t R_t], where γ
//! is set to 0.95"; Alg 8 line 5).
//!
//! Eq 5.1's reward of a move is 1 − U with U = Ns / mes(Nr): every move adds one to Ns, and
//! only a move onto a new cell adds one to Nr. So along any walk the moves onto cells stood
//! on before all earn the same, and what ranks one walk above another is when it reaches new
//! ground: a new cell reached t moves ahead adds γ^t Δ, Δ the difference a new cell makes to
//! eq 5.1 now. The agent's V of an action is then the expected reward of where it lands (by
//! T) plus, from each landing, γ^e Δ for the nearest new ground e moves on from there
//! through memory — however far, where the two-step V saw nothing beyond two cells. What
//! lies past that first new cell is the same for every action to first order (the agent
//! explores on from new ground wherever it reaches it), so it drops out of the argmax.
//!
//! [`Horizon`] gives e: the moves from a landing to the nearest cell memory knows free and
//! never stood on (other than the landing, which the agent stands on once there), through
//! known-free cells by the agent's moves. Near new ground that is a few cells of
//! breadth-first search; deep in covered ground it is one search from all of new ground at
//! once, kept until the new ground changes (memory's ground key) — so an agent walking back
//! through covered ground searches once, not at every step. Both give the same distances,
//! so what is kept changes no decision.

use std::collections::VecDeque;

use crate::agent::Moves;
use crate::field::{NEIGHBOURS_8, Pos};
use crate::memory::{MemoryGrid, open_around};

/// Cells a search from one landing may take from its queue before the distances of the
/// whole memory are built instead: beyond it the agent is deep in covered ground, where it
/// will stay for a while and the new ground will not change.
const LOCAL: usize = 64;

/// No new ground can be reached.
const NONE: u32 = u32::MAX;

/// The distances to new ground an EDAEA agent keeps between steps (see the module's docs).
#[derive(Debug, Clone, Default)]
pub struct Horizon {
    /// Per cell of the memory grid, moves to the nearest new cell (0 on one, [`NONE`] where
    /// none can be reached), valid for the memory's ground key `key`.
    dist: Vec<u32>,
    key: Option<(u64, u64, u64)>,
    /// A search's scratch: the generation that reached each cell, and its queue.
    stamp: Vec<u32>,
    generation: u32,
    queue: VecDeque<(Pos, u32)>,
}

/// A cache: two agents in the same state are equal whatever they keep.
impl PartialEq for Horizon {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

/// Known free and never stood on: new ground, as in DAEA.
#[inline]
pub fn is_new(memory: &MemoryGrid, p: Pos) -> bool {
    memory.is_free(p) && memory.visits(p) == 0
}

/// The neighbours of `p` a walk through memory may step to: known free, by `moves`.
#[inline]
fn steps(memory: &MemoryGrid, p: Pos, moves: Moves) -> impl Iterator<Item = Pos> + use<> {
    let (open, free) = open_around(memory, p, moves);
    let bits = open & free;
    (0..8).filter(move |k| bits >> k & 1 == 1).map(move |k| p + NEIGHBOURS_8[k])
}

/// What a search from one landing found.
enum Found {
    At(u32),
    Nowhere,
    /// It took [`LOCAL`] cells without reaching new ground.
    Far,
}

impl Horizon {
    /// The moves from `from` (where the agent would stand) to the nearest other new cell of
    /// `memory`, or `None` when memory holds no new ground it can reach.
    pub fn beyond(&mut self, memory: &MemoryGrid, moves: Moves, from: Pos) -> Option<u32> {
        let new = is_new(memory, from);
        // The kept distances count a new cell as its own nearest: from one, search.
        if !new && self.key == Some(memory.revision().ground_key()) {
            return self.kept(memory, from);
        }
        match self.search(memory, moves, from, if new { usize::MAX } else { LOCAL }) {
            Found::At(d) => Some(d),
            Found::Nowhere => None,
            Found::Far => {
                self.build(memory, moves);
                self.kept(memory, from)
            }
        }
    }

    fn index(memory: &MemoryGrid, p: Pos) -> usize {
        p.y as usize * memory.width() as usize + p.x as usize
    }

    fn kept(&self, memory: &MemoryGrid, p: Pos) -> Option<u32> {
        let d = if memory.contains(p) { self.dist[Self::index(memory, p)] } else { NONE };
        (d != NONE).then_some(d)
    }

    /// Breadth-first from `from` to the first new cell, taking at most `budget` cells from
    /// the queue.
    fn search(&mut self, memory: &MemoryGrid, moves: Moves, from: Pos, budget: usize) -> Found {
        let cells = memory.width() as usize * memory.height() as usize;
        if self.stamp.len() != cells {
            (self.stamp, self.generation) = (vec![0; cells], 0);
        }
        self.generation = self.generation.wrapping_add(1);
        if self.generation == 0 {
            self.stamp.fill(0);
            self.generation = 1;
        }
        if !memory.contains(from) {
            return Found::Nowhere;
        }
        self.stamp[Self::index(memory, from)] = self.generation;
        self.queue.clear();
        self.queue.push_back((from, 0));
        let mut taken = 0;
        while let Some((p, d)) = self.queue.pop_front() {
            taken += 1;
            if taken > budget {
                return Found::Far;
            }
            for q in steps(memory, p, moves) {
                let i = Self::index(memory, q);
                if self.stamp[i] == self.generation {
                    continue;
                }
                self.stamp[i] = self.generation;
                // Breadth-first: the first new cell queued is a nearest.
                if memory.visits(q) == 0 {
                    return Found::At(d + 1);
                }
                self.queue.push_back((q, d + 1));
            }
        }
        Found::Nowhere
    }

    /// The distances of every cell of the frame to new ground, from all of it at once (a step
    /// is as legal one way as the other, [`open_around`]).
    fn build(&mut self, memory: &MemoryGrid, moves: Moves) {
        let cells = memory.width() as usize * memory.height() as usize;
        self.dist.clear();
        self.dist.resize(cells, NONE);
        self.queue.clear();
        for p in memory.frame_cells() {
            if is_new(memory, p) {
                self.dist[Self::index(memory, p)] = 0;
                self.queue.push_back((p, 0));
            }
        }
        while let Some((p, d)) = self.queue.pop_front() {
            for q in steps(memory, p, moves) {
                let i = Self::index(memory, q);
                if self.dist[i] == NONE {
                    self.dist[i] = d + 1;
                    self.queue.push_back((q, d + 1));
                }
            }
        }
        self.key = Some(memory.revision().ground_key());
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::agent::Window;
    use crate::field::CellCode;

    /// A memory of `rows` (north first): `.` free and new, `v` free and stood on, `@` rubble,
    /// every cell known.
    fn memory(rows: &[&str]) -> MemoryGrid {
        let h = rows.len() as i32;
        let cell = |p: Pos| rows.get((h - 1 - p.y) as usize).and_then(|r| r.as_bytes().get(p.x as usize)).copied();
        let mut m = MemoryGrid::new(rows[0].len() as u32, h as u32);
        for y in 0..h {
            for x in 0..rows[0].len() as i32 {
                let p = Pos::new(x, y);
                if cell(p) != Some(b'@') {
                    let seen = Window(
                        NEIGHBOURS_8.map(|d| if matches!(cell(p + d), Some(b'.' | b'v')) { CellCode::FREE } else { CellCode::OBSTACLE }),
                    );
                    m.sense(p, &seen);
                }
            }
        }
        for y in 0..h {
            for x in 0..rows[0].len() as i32 {
                if cell(Pos::new(x, y)) == Some(b'v') {
                    m.visit(Pos::new(x, y));
                }
            }
        }
        m
    }

    const MOVES: Moves = Moves { eight: true, corner_cutting: false };

    /// The search near new ground and the distances built from all of it agree everywhere,
    /// and a landing on new ground looks past itself.
    #[test]
    fn the_kept_distances_agree_with_a_search_from_each_cell() {
        let m = memory(&["@@@@@@@@@@", "@vvvv@...@", "@v@@v@.@.@", "@v@vvvv@.@", "@vvv@@vv.@", "@@@@@@@@@@"]);
        let mut near = Horizon::default();
        let mut built = Horizon::default();
        built.build(&m, MOVES);
        let mut compared = 0;
        for p in m.frame_cells().filter(|&p| m.is_free(p)) {
            let searched = match near.search(&m, MOVES, p, usize::MAX) {
                Found::At(d) => Some(d),
                _ => None,
            };
            if !is_new(&m, p) {
                assert_eq!(searched, built.kept(&m, p), "{p}");
                compared += 1;
            }
            assert_eq!(near.beyond(&m, MOVES, p), searched, "{p}");
        }
        assert!(compared > 15);
        // From the far corner: east along the bottom, north round the rubble and east to
        // (6, 2), then north onto (6, 3) — no diagonal cuts a rubble corner.
        assert_eq!(built.kept(&m, Pos::new(1, 1)), Some(7));
    }

    #[test]
    fn no_new_ground_is_none_and_a_change_is_seen() {
        let mut m = memory(&["@@@@@@@@", "@vvvvv.@", "@@@@@@@@"]);
        let mut h = Horizon::default();
        assert_eq!(h.beyond(&m, MOVES, Pos::new(1, 1)), Some(5));
        assert_eq!(h.beyond(&m, MOVES, Pos::new(6, 1)), None, "the only new cell is where it stands");
        m.visit(Pos::new(6, 1));
        assert_eq!(h.beyond(&m, MOVES, Pos::new(1, 1)), None);
    }
}
