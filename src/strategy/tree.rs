//! TREE (§3.3, Alg 3): on-line spanning-tree coverage after Gabriely & Rimon, as a depth-first
//! search with a sweep width of one cell. The agent scans its four neighbours counter-
//! clockwise from east, enters the first free one its memory has not visited, and keeps the
//! cells it came from on a stack; with no unvisited neighbour it goes back to its parent.
//!
//! What it does back at the parent with nothing unvisited there is the reading
//! [`TreeRandomStep`]: Alg 3 line 22 steps to a random free neighbour, which becomes the
//! parent where the scan is repeated, and the agent is done when its memory is complete;
//! the strict search backs on along the stack, and is done when the stack is empty (the
//! spanning tree complete, the agent back where it started).

use bevy::prelude::*;

use crate::strategy::{StrategyParams, TreeRandomStep};

use super::{Decider, Explorer, ExplorerItem, random_open};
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
    /// Alg 3's `parent_cell` w while `parent_flag` is 1 (random-step only): the cell where the
    /// agent scans again, one step back from a dead end or where its random step took it.
    pub parent: Option<Pos>,
    /// The move asked for last step, committed once the agent sees it was made.
    pending: Option<Pending>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Pending {
    /// Into a new cell: `from` becomes its parent.
    Forward { from: Pos, to: Pos },
    /// Back to the parent on top of the stack.
    Back { to: Pos },
    /// Alg 3 lines 22–25: `stack = x; parent_cell = x'; x = x'`, read as a push (x on top of
    /// the stack): the stack keeps the way back through every random step, growing by one
    /// cell per random step, which a run's step cap bounds.
    Random { from: Pos, to: Pos },
}

/// What a random-step agent does this step (Alg 3 lines 5–29).
enum Act {
    /// Into the unvisited neighbour in this direction (lines 6–9, 16–20).
    Forward(usize),
    /// Back to the parent on top of the stack (lines 12 and 28).
    Back,
    /// To a random free neighbour (line 22).
    Random,
}

fn decide(params: Res<StrategyParams>, memories: Res<Memories>, mut agents: Query<(Explorer, &mut Tree)>) {
    let params = &*params;
    for (mut a, mut tree) in &mut agents {
        match params.tree_random_step {
            TreeRandomStep::Strict => strict(&mut a, &mut tree, &memories, params),
            TreeRandomStep::RandomStep => random_step(&mut a, &mut tree, &memories, params),
        }
    }
}

/// Commits last step's move if the agent made it.
fn commit(tree: &mut Tree, here: Pos) {
    match tree.pending.take() {
        Some(Pending::Forward { from, to }) if here == to => tree.stack.push(from),
        Some(Pending::Back { to }) if here == to => {
            tree.stack.pop();
        }
        Some(Pending::Random { from, to }) if here == to => {
            tree.stack.push(from);
            tree.parent = Some(to);
        }
        _ => {}
    }
}

/// The strict depth-first search: back along the stack until it is empty.
fn strict(a: &mut ExplorerItem<'_, '_>, tree: &mut Tree, memories: &Memories, params: &StrategyParams) {
    if !a.is_active() {
        return;
    }
    a.intent.0 = None;
    let (here, window) = (a.believed.0, a.window);
    commit(tree, here);
    let memory = &memories.0[a.slot.0];
    // Alg 3 line 6: the first CCW unvisited free neighbour. One a teammate stands on is
    // left to that teammate: waiting for it can lock a corridor (each wanting the
    // other's cell), and the team covers it anyway.
    let unvisited = |k: usize| window.0[k].is_open() && memory.visits(here + NEIGHBOURS_8[k]) == 0;
    let (k, back) = match Moves::FOUR.directions().find(|&k| unvisited(k)) {
        Some(k) => (k, false),
        None => {
            // Lines 11–12: back to the parent; an empty stack means the tree is done.
            if tree.stack.is_empty() {
                a.done(params);
                return;
            }
            let Some(k) = back_to_parent(tree, here, a) else { return };
            (k, true)
        }
    };
    let Some(moved) = a.head(k, Moves::FOUR, params, |_| true) else { return };
    let to = here + NEIGHBOURS_8[moved];
    tree.pending = Some(if back && moved == k { Pending::Back { to } } else { Pending::Forward { from: here, to } });
}

/// The direction back to the parent on top of the stack, if any. A parent that is not where
/// memory put it (the pose drifted) is forgotten.
fn back_to_parent(tree: &mut Tree, here: Pos, a: &ExplorerItem<'_, '_>) -> Option<usize> {
    let &parent = tree.stack.last()?;
    match direction_of(parent - here).filter(|k| k % 2 == 0) {
        Some(k) if terrain_free(a.window.0[k]) => Some(k),
        _ => {
            tree.stack.pop();
            None
        }
    }
}

/// Alg 3 with its random step (line 22): done when the memory is complete, for the stack
/// never empties.
fn random_step(a: &mut ExplorerItem<'_, '_>, tree: &mut Tree, memories: &Memories, params: &StrategyParams) {
    let Some(memory) = a.begin(memories, params) else { return };
    let (here, window) = (a.believed.0, a.window);
    commit(tree, here);
    let unvisited = |k: usize| window.0[k].is_open() && memory.visits(here + NEIGHBOURS_8[k]) == 0;
    let first = Moves::FOUR.directions().find(|&k| unvisited(k));
    let act = match (tree.parent, first) {
        // parent_flag = 0, lines 6–9: on into new ground.
        (None, Some(k)) => Act::Forward(k),
        // Lines 11–12: a dead end; the parent is the cell one step back. At the root with
        // nothing new around, the agent is its own parent (line 1: the start cell).
        (None, None) => {
            tree.parent = Some(tree.stack.last().copied().unwrap_or(here));
            if tree.stack.is_empty() { Act::Random } else { Act::Back }
        }
        // Lines 15–20: at the parent, an unvisited neighbour: the search resumes.
        (Some(w), Some(k)) if here == w => {
            tree.parent = None;
            Act::Forward(k)
        }
        // Lines 21–25: at the parent, nothing new: a random step, not further back.
        (Some(w), None) if here == w => Act::Random,
        // Line 28: not there yet (a teammate made it step aside): on back.
        (Some(_), _) => Act::Back,
    };
    let (k, pending): (usize, fn(Pos, Pos) -> Pending) = match act {
        Act::Forward(k) => (k, |from, to| Pending::Forward { from, to }),
        Act::Back => match back_to_parent(tree, here, a) {
            Some(k) => (k, |_, to| Pending::Back { to }),
            None => {
                // The parent is not where memory put it (the pose drifted): it is
                // forgotten, and the agent rescans here as its own parent.
                tree.parent = Some(here);
                return;
            }
        },
        Act::Random => match random_open(window, Moves::FOUR, &mut a.rng.rng, |_| true) {
            Some(k) => (k, |from, to| Pending::Random { from, to }),
            None => return, // hemmed in by teammates: wait
        },
    };
    let Some(moved) = a.head(k, Moves::FOUR, params, |_| true) else { return };
    let to = here + NEIGHBOURS_8[moved];
    tree.pending = Some(if moved == k { pending(here, to) } else { Pending::Forward { from: here, to } });
}
