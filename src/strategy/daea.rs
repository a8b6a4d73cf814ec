//! DAEA, the Directed Ahead Exploration Agent (§5.1–5.2, Alg 6): a frontier explorer
//! written as a model of its own performance. Two modes (eq 5.2):
//!
//! - **reward**: every free neighbour is scored by the reward (eq 5.1) the move would earn —
//!   the immediate effectiveness of coverage U^t (eq 4.9) with one more step, and one more
//!   unique cell if the neighbour is unvisited — and the agent takes the best (ties at
//!   random). A move onto a new cell always scores highest, since it lowers U.
//! - **frontier**: when no neighbour would improve U (no unvisited neighbour is left) or every
//!   reward is −1, the agent takes the shortest path through its memory to the nearest cell
//!   it still has to resolve — known free and unvisited or next to the unknown (the boundary
//!   between explored and unexplored space, §5.2's Basic Frontier-based mode), one at random
//!   among equals, given up after a timeout as Frontier does. It returns to reward mode as
//!   soon as an unvisited neighbour appears.
//!
//! It is done when its memory is complete or nothing is left to resolve that it has not
//! given up.

use bevy::prelude::*;

use crate::strategy::StrategyParams;

use super::{Decider, Explorer};
use crate::agent::terrain_free;
use crate::field::{NEIGHBOURS_8, Pos};
use crate::memory::{Memories, MemoryGrid, PathSearch};
use crate::performance::Performance;
use crate::schedule::SimStep;
use crate::strategy::frontier::Frontier;

pub(super) fn plugin(app: &mut App) {
    app.add_systems(SimStep, decide.in_set(Decider::Daea));
}

/// DAEA's mode of the latest decision (eq 5.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DaeaMode {
    /// max E[R(s)] over the neighbours.
    #[default]
    Reward,
    /// To the nearest frontier by the memory.
    Frontier,
}

/// Marks a DAEA agent, with its current mode and its frontier mode's pursuit.
#[derive(Component, Debug, Clone, Default, PartialEq, Eq)]
pub struct Daea {
    pub mode: DaeaMode,
    pub frontier: Frontier,
}

/// The reward mode's choice: the direction with the highest reward of eq 5.1 among the moves
/// the window allows, if any neighbour is unvisited and that reward is not −1.
fn reward_mode(
    a: &mut super::ExplorerItem<'_, '_>,
    perf: &Performance,
    memory: &MemoryGrid,
    params: &super::StrategyParams,
) -> Option<usize> {
    let e = params.effectiveness();
    let moves = params.moves();
    let (ns, nr) = (perf.steps as f64, perf.unique_cells as f64);
    let mut best = None;
    let mut choice = None;
    let mut improves = false;
    for k in moves.directions() {
        let reachable = moves.has(k) && terrain_free(a.window.0[k]) && moves.corner_ok(k, |j| terrain_free(a.window.0[j]));
        if !reachable {
            continue;
        }
        let c = a.believed.0 + NEIGHBOURS_8[k];
        let new = memory.visits(c) == 0;
        improves |= new;
        let r = e.reward_of_move(ns, nr, new as u32 as f64, (perf.visits(c) + 1) as f64);
        // `offer` keeps the lowest score: the highest reward.
        if params.ties.offer(&mut best, -r, &mut a.rng.rng) {
            choice = Some(k);
        }
    }
    let all_penalised = best.is_none_or(|(score, _)| -score == -1.0);
    (improves && !all_penalised).then_some(choice).flatten()
}

/// The frontier mode's move (§5.2's Basic Frontier-based mode): a shortest path through
/// known-free memory to the nearest cell left to resolve that the agent has not given up,
/// pursued by Frontier's rules — a target it makes no progress towards for
/// `frontier_timeout` steps, or one next to it with a teammate on it, is given up ("its
/// location will be assigned to 0 probability"). `Some(None)`: a target was just given up;
/// `None`: nothing is left to resolve.
pub(crate) fn to_frontier(
    a: &mut super::ExplorerItem<'_, '_>,
    memory: &MemoryGrid,
    search: &mut PathSearch,
    params: &super::StrategyParams,
    frontier: &mut Frontier,
) -> Option<Option<usize>> {
    let abandoned = &frontier.abandoned;
    let goal = |p: Pos| memory.is_unresolved(p) && !abandoned.contains(&p);
    let route = search.nearest(memory, a.believed.0, params.moves(), |p| memory.is_free(p), goal, frontier.target, &mut a.rng.rng)?;
    let taken = a.window.0[route.first].agent_id().is_some();
    Some(frontier.pursue(&route, taken, params.frontier_timeout))
}

fn decide(
    params: Res<StrategyParams>,
    memories: Res<Memories>,
    mut search: Local<PathSearch>,
    mut agents: Query<(Explorer, &Performance, &mut Daea)>,
) {
    let params = &*params;
    let moves = params.moves();
    for (mut a, perf, mut daea) in &mut agents {
        let Some(memory) = a.begin(&memories, params) else { continue };
        if let Some(k) = reward_mode(&mut a, perf, memory, params) {
            daea.mode = DaeaMode::Reward;
            a.head(k, moves, params, |_| true);
            continue;
        }
        daea.mode = DaeaMode::Frontier;
        match to_frontier(&mut a, memory, &mut search, params, &mut daea.frontier) {
            Some(Some(k)) => {
                a.head(k, moves, params, |_| true);
            }
            Some(None) => {}
            None => a.done(params),
        }
    }
}
