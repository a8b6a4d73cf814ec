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
        let mut found: Option<(Pos, u32)> = None;
        let mut ties = 0u32;
        while let Some((p, d)) = self.frontier.pop_front() {
            if found.is_some_and(|(_, fd)| d >= fd) {
                break;
            }
            for k in moves.directions() {
                let Some(q) = self.unreached(memory, p, k, moves) else { continue };
                let is_goal = goal(q);
                if !is_goal && !passable(q) {
                    continue;
                }
                self.reach(memory, q, k);
                if is_goal {
                    ties += 1;
                    let take = match found {
                        None => true,
                        Some((best, _)) if Some(best) == prefer => false,
                        Some(_) if Some(q) == prefer => true,
                        Some(_) => rng.random_range(0..ties) == 0,
                    };
                    if take {
                        found = Some((q, d + 1));
                    }
                } else {
                    self.frontier.push_back((q, d + 1));
                }
            }
        }
        let (target, length) = found?;
        Some(self.route(memory, from, target, length))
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
            for k in moves.directions() {
                let Some(q) = self.unreached(memory, p, k, moves) else { continue };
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

    /// The neighbour of `p` in direction `k` the search may step to and has not reached:
    /// inside memory, its corner checked against known-free memory.
    #[inline]
    fn unreached(&self, memory: &MemoryGrid, p: Pos, k: usize, moves: Moves) -> Option<Pos> {
        let q = p + NEIGHBOURS_8[k];
        let fresh = memory.contains(q) && self.stamp[q.y as usize * memory.width() as usize + q.x as usize] != self.generation;
        (fresh && moves.corner_ok(k, |j| memory.is_free(p + NEIGHBOURS_8[j]))).then_some(q)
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
}
