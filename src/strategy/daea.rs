//! DAEA, the Directed Ahead Exploration Agent (§5.1–5.2, Alg 6): a frontier explorer
//! written as a model of its own performance. Two modes (eq 5.2):
//!
//! - **reward**: every free neighbour is scored by the reward (eq 5.1) the move would earn —
//!   the immediate effectiveness of coverage U^t (eq 4.9) with one more step, and one more
//!   unique cell if the neighbour is unvisited — and the agent takes the best (ties at
//!   random). A move onto a new cell always scores highest, since it lowers U.
//! - **frontier**: when no neighbour would improve U (no unvisited neighbour is left) or every
//!   reward is −1, the agent takes the shortest path through its memory to a cell it still
//!   has to resolve — known free and unvisited or next to the unknown (the boundary between
//!   explored and unexplored space, §5.2's Basic Frontier-based mode), picked as Frontier
//!   picks its goal (`FrontierGoal`) and given up after a timeout as Frontier does. It
//!   returns to reward mode as soon as an unvisited neighbour appears. (`DaeaSecondMode` has
//!   the other triggers §5.2 and eq 5.2 can be read as — every neighbour at −1, or the
//!   agent's own latest reward −1 — and Alg 6's letter, a step to the largest P^Cr.)
//!
//! It is done when its memory is complete or nothing is left to resolve that it has not
//! given up.

use bevy::prelude::*;

use crate::strategy::{DaeaSecondMode, StrategyParams};

use super::{Decider, Explorer};
use crate::agent::terrain_free;
use crate::field::{NEIGHBOURS_8, Pos};
use crate::memory::{Memories, MemoryGrid, PathSearch};
use crate::performance::Performance;
use crate::schedule::SimStep;
use crate::strategy::frontier::{Frontier, route_to_goal};

pub(super) fn plugin(app: &mut App) {
    app.add_systems(SimStep, decide.in_set(Decider::Daea));
}

/// DAEA's mode of the latest decision (eq 5.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DaeaMode {
    /// max E[R(s)] over the neighbours.
    #[default]
    Reward,
    /// To a cell left to resolve, by the memory (picked by `FrontierGoal`).
    Frontier,
    /// Alg 6 line 13: to the neighbour of largest P^Cr (`DaeaSecondMode::MaxPcr`).
    MaxPcr,
}

/// Marks a DAEA agent, with its current mode and its frontier mode's pursuit.
#[derive(Component, Debug, Clone, Default, PartialEq, Eq)]
pub struct Daea {
    pub mode: DaeaMode,
    pub frontier: Frontier,
}

/// The reward mode's choice: the direction with the highest reward of eq 5.1 among the moves
/// the window allows, unless `params.daea_second_mode` calls for the frontier mode: by
/// default when no neighbour is unvisited or that reward is −1; under `Penalised` only when
/// it is −1 (every neighbour penalised); under `OwnReward` when the reward the agent earned
/// for its latest step, on the cell it stands on, was −1. `None` hands over to the second
/// mode: the frontier walk, or under `MaxPcr` Alg 6's step to the largest P^Cr.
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
    let own = e.reward(perf.coverage, perf.visits(a.believed.0) as f64);
    if to_second_mode(params.daea_second_mode, improves, all_penalised, own) { None } else { choice }
}

/// Whether DAEA's second mode (the frontier walk, or `MaxPcr`'s step) takes over (eq 5.2): `improves`, some neighbour is
/// unvisited; `all_penalised`, every neighbour's reward is −1 (or none is open); `own`, the
/// reward of the agent's latest step.
fn to_second_mode(trigger: DaeaSecondMode, improves: bool, all_penalised: bool, own: f64) -> bool {
    match trigger {
        DaeaSecondMode::NoGain => !improves || all_penalised,
        DaeaSecondMode::Penalised | DaeaSecondMode::MaxPcr => all_penalised,
        DaeaSecondMode::OwnReward => own == -1.0,
    }
}

/// Alg 6 lines 13–16: the open neighbour of largest P^Cr, Cr its visits (eq 4.9's P = 0.83:
/// the least revisited), one at random among equals.
fn max_pcr(a: &mut super::ExplorerItem<'_, '_>, perf: &Performance, params: &super::StrategyParams) -> Option<usize> {
    let moves = params.moves();
    let p = params.revisit_probability;
    let mut best = None;
    let mut choice = None;
    for k in moves.directions() {
        let reachable = terrain_free(a.window.0[k]) && moves.corner_ok(k, |j| terrain_free(a.window.0[j]));
        let cr = perf.visits(a.believed.0 + NEIGHBOURS_8[k]);
        // `offer` keeps the lowest score: the largest P^Cr.
        if reachable && params.ties.offer(&mut best, -p.powi(cr as i32), &mut a.rng.rng) {
            choice = Some(k);
        }
    }
    choice
}

/// The frontier mode's move (§5.2's Basic Frontier-based mode): a shortest path through
/// known-free memory to a cell left to resolve that the agent has not given up (picked by
/// `FrontierGoal`), pursued by Frontier's rules — a target it makes no progress towards for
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
    let route = route_to_goal(search, memory, a.believed.0, params, goal, frontier.target, &mut a.rng.rng)?;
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
        if params.daea_second_mode == DaeaSecondMode::MaxPcr {
            daea.mode = DaeaMode::MaxPcr;
            if let Some(k) = max_pcr(&mut a, perf, params) {
                a.head(k, moves, params, |_| true);
            }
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

/// The inspector's row of a DAEA agent: its mode.
pub(super) fn inspect(world: &World, agent: Entity) -> Vec<(&'static str, String)> {
    world.get::<Daea>(agent).map(|d| vec![("DAEA mode", format!("{:?}", d.mode))]).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The three triggers of eq 5.2 on the situations that tell them apart.
    #[test]
    fn each_trigger_reads_its_own_condition() {
        use DaeaSecondMode::*;
        // Only visited neighbours, none penalised, the last step rewarded.
        assert_eq!([NoGain, Penalised, OwnReward].map(|t| to_second_mode(t, false, false, 0.5)), [true, false, false]);
        // Every neighbour at −1 but the last step rewarded.
        assert_eq!([NoGain, Penalised, OwnReward].map(|t| to_second_mode(t, false, true, 0.5)), [true, true, false]);
        // A new neighbour, yet the last step earned −1.
        assert_eq!([NoGain, Penalised, OwnReward].map(|t| to_second_mode(t, true, false, -1.0)), [false, false, true]);
        // Alg 6's trigger is §5.2's: every neighbour at −1.
        assert_eq!([false, true].map(|all| to_second_mode(MaxPcr, false, all, -1.0)), [false, true]);
    }
}
