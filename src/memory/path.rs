//! Shortest paths through an agent's memory: Brick & Mortar's walk to the nearest unexplored
//! cell, Frontier's path to the nearest frontier (§5.2), and the way home to the mother.
//!
//! A breadth-first search over the believed grid, written by hand because it runs inside a
//! step: its scratch arrays live in the system's `Local` and are stamped, not cleared, so a
//! search allocates nothing and costs only the cells it reaches.

use std::collections::VecDeque;

use rand::RngExt;

use super::MemoryGrid;
use crate::agent::Moves;
use crate::field::{NEIGHBOURS_8, Pos};
use crate::rng::SimRng;

/// The first step of a shortest path and where it leads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Route {
    /// Direction of the first move, an index into [`NEIGHBOURS_8`].
    pub first: usize,
    pub target: Pos,
    /// Moves to the target.
    pub length: u32,
}

/// Reusable breadth-first search scratch.
#[derive(Debug, Default)]
pub struct PathSearch {
    stamp: Vec<u32>,
    /// Per reached cell, the direction it was entered by.
    came_by: Vec<u8>,
    generation: u32,
    frontier: VecDeque<(Pos, u32)>,
    /// The goals `random` reached, and their distances.
    goals: Vec<(Pos, u32)>,
    /// The paths `toward` found, for the revisions they hold in.
    kept: Vec<KeptPath>,
}

impl PathSearch {
    /// The nearest cell satisfying `goal`, reached from `from` through cells that are
    /// `passable` (the goal cell itself need only be a goal), moving by `moves` with corners
    /// checked against known-free memory. Of several goals at the same distance, `prefer`
    /// wins if it is one, else one at random (§5.2: "one will be selected randomly").
    pub fn nearest(
        &mut self,
        memory: &MemoryGrid,
        from: Pos,
        moves: Moves,
        passable: impl Fn(Pos) -> bool,
        goal: impl Fn(Pos) -> bool,
        prefer: Option<Pos>,
        rng: &mut SimRng,
    ) -> Option<Route> {
        let from = self.start(memory, from);
        let take = |found: Option<(Pos, u32)>, q: Pos, ties: u32| match found {
            None => true,
            Some((best, _)) if Some(best) == prefer => false,
            Some(_) if Some(q) == prefer => true,
            Some(_) => rng.random_range(0..ties) == 0,
        };
        let (target, length) = self.nearest_goal(memory, moves, passable, goal, take)?;
        Some(self.route(memory, from, target, length))
    }

    /// The shortest path from `from` to the one cell `target` through known-free memory
    /// ([`Self::nearest`] with that single goal, which must itself be known free if
    /// `free_target`): the walk home (§5.5) and a Filler's walk in (§6.2.4), every step of
    /// them.
    ///
    /// The path found is kept and answers later calls on the same revision of `memory` from
    /// any cell along it, without a search. That is the route a search would give: its
    /// breadth-first search enters each cell first from the neighbour queued first, so the
    /// path it finds is, among all shortest paths, the one whose directions come first in
    /// [`Moves::directions`]' order read step by step — and every tail of that path is the
    /// same for its own first cell (a shortest path from it coming earlier would make one
    /// from the start do so too). A single goal has no ties, so no draw is spared.
    pub fn toward(&mut self, memory: &MemoryGrid, from: Pos, moves: Moves, target: Pos, free_target: bool) -> Option<Route> {
        let key = (memory.revision().key(), moves, target, free_target);
        let at = memory.clamp(from);
        if let Some(route) = self.kept.iter().find_map(|k| k.route_from(&key, at)) {
            return Some(route);
        }
        let from = self.start(memory, from);
        let goal = |p: Pos| p == target && (!free_target || memory.is_free(p));
        let (target, _) = self.nearest_goal(memory, moves, |p| memory.is_free(p), goal, |found, _, _| found.is_none())?;
        let path = self.path(memory, from, target);
        // One kept path per grid: an older revision's can no longer answer.
        self.kept.retain(|k| k.key.0.0 != key.0.0);
        if self.kept.len() >= KEPT_PATHS {
            self.kept.remove(0);
        }
        self.kept.push(KeptPath { key, path });
        self.kept.last().and_then(|k| k.route_from(&key, at))
    }

    /// The breadth-first search of [`Self::nearest`] from the cell [`Self::start`] queued:
    /// the goal it settles on and its distance. Of goals at the distance of the first,
    /// `take(found, q, ties)` says whether the goal `q`, the `ties`-th, replaces `found`.
    fn nearest_goal(
        &mut self,
        memory: &MemoryGrid,
        moves: Moves,
        passable: impl Fn(Pos) -> bool,
        goal: impl Fn(Pos) -> bool,
        mut take: impl FnMut(Option<(Pos, u32)>, Pos, u32) -> bool,
    ) -> Option<(Pos, u32)> {
        let mut found: Option<(Pos, u32)> = None;
        let mut ties = 0u32;
        while let Some((p, d)) = self.frontier.pop_front() {
            if found.is_some_and(|(_, fd)| d >= fd) {
                break;
            }
            for (k, q) in self.unreached(memory, p, moves) {
                let is_goal = goal(q);
                if !is_goal && !passable(q) {
                    continue;
                }
                self.reach(memory, q, k);
                if is_goal {
                    ties += 1;
                    if take(found, q, ties) {
                        found = Some((q, d + 1));
                    }
                } else {
                    self.frontier.push_back((q, d + 1));
                }
            }
        }
        found
    }

    /// A cell satisfying `goal` drawn uniformly from all those reachable from `from` as
    /// [`Self::nearest`] reaches them (a goal that is also `passable` leads on to others),
    /// or `prefer` if it is one of them; the route is a shortest path to it. Draws one
    /// number from `rng` when it draws.
    pub fn random(
        &mut self,
        memory: &MemoryGrid,
        from: Pos,
        moves: Moves,
        passable: impl Fn(Pos) -> bool,
        goal: impl Fn(Pos) -> bool,
        prefer: Option<Pos>,
        rng: &mut SimRng,
    ) -> Option<Route> {
        let from = self.start(memory, from);
        self.goals.clear();
        while let Some((p, d)) = self.frontier.pop_front() {
            for (k, q) in self.unreached(memory, p, moves) {
                let (is_goal, through) = (goal(q), passable(q));
                if !is_goal && !through {
                    continue;
                }
                self.reach(memory, q, k);
                if is_goal && Some(q) == prefer {
                    // The kept goal, reached: the full search would keep it too, by the same
                    // route (the cells reached so far, and how, are the same) and without a
                    // draw. Stopping here spares a walk over every reachable cell at every
                    // step of a frontier episode (47 % of a TeSLiSMA step before).
                    return Some(self.route(memory, from, q, d + 1));
                }
                if is_goal {
                    self.goals.push((q, d + 1));
                }
                if through {
                    self.frontier.push_back((q, d + 1));
                }
            }
        }
        let kept = self.goals.iter().find(|g| Some(g.0) == prefer);
        let &(target, length) = match kept {
            Some(g) => g,
            None if self.goals.is_empty() => return None,
            None => &self.goals[rng.random_range(0..self.goals.len())],
        };
        Some(self.route(memory, from, target, length))
    }

    /// The neighbours of `p` the search may step to and has not reached, with their
    /// directions, in [`Moves::directions`]' order: inside memory, by `moves`, a diagonal's
    /// corners known free ([`Moves::corner_ok`] read on [`MemoryGrid::around`]'s bits). Read
    /// all at once: reaching one of them stamps no other.
    #[inline]
    fn unreached(&self, memory: &MemoryGrid, p: Pos, moves: Moves) -> impl Iterator<Item = (usize, Pos)> + use<> {
        let (mut open, _) = open_around(memory, p, moves);
        let width = memory.width() as usize;
        for (k, d) in NEIGHBOURS_8.iter().enumerate() {
            let q = p + *d;
            if open >> k & 1 == 1 && self.stamp[q.y as usize * width + q.x as usize] == self.generation {
                open &= !(1 << k);
            }
        }
        std::iter::successors(Some(open), |&bits| Some(bits & bits.wrapping_sub(1))).take_while(|&bits| bits != 0).map(move |bits| {
            let k = bits.trailing_zeros() as usize;
            (k, p + NEIGHBOURS_8[k])
        })
    }

    /// The search reached `q` by a step in direction `k`.
    #[inline]
    fn reach(&mut self, memory: &MemoryGrid, q: Pos, k: usize) {
        let i = q.y as usize * memory.width() as usize + q.x as usize;
        self.stamp[i] = self.generation;
        self.came_by[i] = k as u8;
    }

    /// Readies the scratch for a search of `memory` from `from` (clamped into it), queued.
    fn start(&mut self, memory: &MemoryGrid, from: Pos) -> Pos {
        let width = memory.width() as usize;
        let cells = width * memory.height() as usize;
        if self.stamp.len() != cells {
            self.stamp = vec![0; cells];
            self.came_by = vec![0; cells];
            self.generation = 0;
        }
        self.generation = self.generation.wrapping_add(1);
        if self.generation == 0 {
            self.stamp.fill(0);
            self.generation = 1;
        }
        let from = memory.clamp(from);
        self.stamp[from.y as usize * width + from.x as usize] = self.generation;
        self.frontier.clear();
        self.frontier.push_back((from, 0));
        from
    }

    /// The route of the search just made from `from` to `target`, `length` moves away.
    fn route(&self, memory: &MemoryGrid, from: Pos, target: Pos, length: u32) -> Route {
        let width = memory.width() as usize;
        let index = |p: Pos| p.y as usize * width + p.x as usize;
        let mut at = target;
        let mut first = self.came_by[index(at)] as usize;
        while at - NEIGHBOURS_8[first] != from {
            at -= NEIGHBOURS_8[first];
            first = self.came_by[index(at)] as usize;
        }
        Route { first, target, length }
    }

    /// The cells of the search just made from `from` to `target`, both included.
    fn path(&self, memory: &MemoryGrid, from: Pos, target: Pos) -> Vec<Pos> {
        let width = memory.width() as usize;
        let mut path = vec![target];
        let mut at = target;
        while at != from {
            at -= NEIGHBOURS_8[self.came_by[at.y as usize * width + at.x as usize] as usize];
            path.push(at);
        }
        path.reverse();
        path
    }
}

/// The directions a search through memory may step in from `p` — inside memory, by
/// `moves`, a diagonal's corners known free ([`Moves::corner_ok`] read on
/// [`MemoryGrid::around`]'s bits) — and which of the eight cells around are known free: bit
/// k for direction k of [`NEIGHBOURS_8`]. A step's legality is symmetric (a diagonal's two
/// corners are the same from either end), so a search may run from its goals as well.
#[inline]
pub fn open_around(memory: &MemoryGrid, p: Pos, moves: Moves) -> (u8, u8) {
    const ORTHOGONAL: u8 = 0b0101_0101;
    let (inside, free) = memory.around(p);
    let mut open = if moves.eight { inside } else { inside & ORTHOGONAL };
    if !moves.corner_cutting {
        // Diagonal k needs directions k − 1 and k + 1 free.
        open &= ORTHOGONAL | (free.rotate_left(1) & free.rotate_right(1));
    }
    (open, free)
}

/// How many paths [`PathSearch::toward`] keeps: one per memory walking a path at a time.
const KEPT_PATHS: usize = 64;

/// What a kept path answers for: a grid's revision, the moves, the target and whether it
/// must be known free.
type PathKey = ((u64, u64), Moves, Pos, bool);

/// A shortest path [`PathSearch::toward`] found, from its first cell to its target.
#[derive(Debug)]
struct KeptPath {
    key: PathKey,
    path: Vec<Pos>,
}

impl KeptPath {
    /// The route on from `at` if it lies on this path (short of its end) and `key` is its.
    fn route_from(&self, key: &PathKey, at: Pos) -> Option<Route> {
        if self.key != *key {
            return None;
        }
        let i = self.path.iter().position(|&c| c == at)?;
        let next = *self.path.get(i + 1)?;
        let first = NEIGHBOURS_8.iter().position(|&d| d == next - at).expect("a path of one-cell steps");
        Some(Route { first, target: key.2, length: (self.path.len() - 1 - i) as u32 })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::memory::{FREE, OCCUPIED};
    use crate::rng::rng_from;

    /// A 30×30 memory, every cell known: free, but for a scatter of rubble.
    fn scattered(seed: u64) -> MemoryGrid {
        let mut rng = rng_from(seed);
        let rubble: Vec<bool> = (0..900).map(|_| rng.random_bool(0.3)).collect();
        let mut m = MemoryGrid::new(30, 30);
        m.load(|p| (if rubble[(p.y * 30 + p.x) as usize] { OCCUPIED } else { FREE }, false));
        m
    }

    /// A search made afresh, as every step made one before paths were kept.
    fn fresh(memory: &MemoryGrid, from: Pos, moves: Moves, target: Pos) -> Option<Route> {
        let goal = |p: Pos| p == target && memory.is_free(p);
        PathSearch::default().nearest(memory, from, moves, |p| memory.is_free(p), goal, None, &mut rng_from(0))
    }

    /// Walking a kept path, every step's route is the one a fresh search gives from there, in
    /// both neighbourhoods; once the memory changes, the route is searched again and still
    /// agrees.
    #[test]
    fn a_kept_path_answers_as_a_fresh_search_would() {
        let mut walked = 0;
        for seed in 0..20 {
            let mut memory = scattered(seed);
            let free: Vec<Pos> = memory.frame_cells().filter(|&p| memory.is_free(p)).collect();
            let (start, target) = (free[0], free[free.len() - 1]);
            for moves in [Moves::FOUR, Moves { eight: true, corner_cutting: false }] {
                let mut search = PathSearch::default();
                let mut at = start;
                while at != target {
                    let kept = search.toward(&memory, at, moves, target, true);
                    assert_eq!(kept, fresh(&memory, at, moves, target), "seed {seed}, from {at}");
                    let Some(route) = kept else { break };
                    at += NEIGHBOURS_8[route.first];
                    walked += 1;
                    // Halfway, rubble appears beside the path: the kept path no longer holds.
                    if route.length == 8 {
                        let window = crate::agent::Window(std::array::from_fn(|k| {
                            if k == route.first { crate::field::CellCode::OBSTACLE } else { crate::field::CellCode::FREE }
                        }));
                        memory.sense(at, &window);
                    }
                }
            }
        }
        assert!(walked > 500, "{walked} steps walked");
    }
}
