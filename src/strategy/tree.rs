//! TREE (§3.3, Alg 3): on-line spanning-tree coverage after Gabriely & Rimon, as a depth-first
//! search with a sweep width of one cell. The agent scans its four neighbours counter-
//! clockwise from east, enters the first free one its memory has not visited, and keeps the
//! cells it came from on a stack; with no unvisited neighbour it goes back to its parent.
//! When the stack is empty the spanning tree is complete and the agent is back where it
//! started.

use bevy::prelude::*;

use crate::strategy::StrategyParams;

use super::{Decider, Explorer};
use crate::agent::{Moves, direction_of, terrain_free};
use crate::field::{NEIGHBOURS_8, Pos};
use crate::memory::Memories;
use crate::schedule::SimStep;

pub(super) fn plugin(app: &mut App) {
    app.add_systems(SimStep, decide.in_set(Decider::Tree));
}

/// The DFS state of a TREE agent, in believed coordinates.
#[derive(Component, Debug, Clone, Default, PartialEq, Eq)]
pub struct Tree {
    /// Alg 3's `stack[]`: the parents of the current cell, the root first.
    pub stack: Vec<Pos>,
    /// The move asked for last step, committed once the agent sees it was made.
    pending: Option<Pending>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Pending {
    /// Into a new cell: `from` becomes its parent.
    Forward { from: Pos, to: Pos },
    /// Back to the parent on top of the stack.
    Back { to: Pos },
}

fn decide(params: Res<StrategyParams>, memories: Res<Memories>, mut agents: Query<(Explorer, &mut Tree)>) {
    let params = &*params;
    for (mut a, mut tree) in &mut agents {
        if !a.is_active() {
            continue;
        }
        a.intent.0 = None;
        let (here, window) = (a.believed.0, a.window);
        match tree.pending.take() {
            Some(Pending::Forward { from, to }) if here == to => tree.stack.push(from),
            Some(Pending::Back { to }) if here == to => {
                tree.stack.pop();
            }
            _ => {}
        }
        let memory = &memories.0[a.slot.0];
        // Alg 3 line 6: the first CCW unvisited free neighbour. One a teammate stands on is
        // left to that teammate: waiting for it can lock a corridor (each wanting the
        // other's cell), and the team covers it anyway.
        let unvisited = |k: usize| window.0[k].is_open() && memory.visits(here + NEIGHBOURS_8[k]) == 0;
        let (k, back) = match Moves::FOUR.directions().find(|&k| unvisited(k)) {
            Some(k) => (k, false),
            None => {
                // Lines 11–12: back to the parent; an empty stack means the tree is done.
                let Some(&parent) = tree.stack.last() else {
                    a.done(params);
                    continue;
                };
                match direction_of(parent - here).filter(|k| k % 2 == 0) {
                    Some(k) if terrain_free(window.0[k]) => (k, true),
                    // The parent is not where memory put it (the pose drifted): forget it.
                    _ => {
                        tree.stack.pop();
                        continue;
                    }
                }
            }
        };
        let Some(moved) = a.head(k, Moves::FOUR, params, |_| true) else { continue };
        let to = here + NEIGHBOURS_8[moved];
        tree.pending = Some(if back && moved == k { Pending::Back { to } } else { Pending::Forward { from: here, to } });
    }
}
