//! ANT (§3.3, Alg 2; Koenig & Liu 2001): count the visits of every cell in the occupancy grid
//! memory and move to the least-visited free neighbour. An ANT agent cannot tell when it has
//! covered the field (§7.1), so it never stops by itself.

use bevy::prelude::*;

use crate::strategy::StrategyParams;

use super::{Decider, Explorer};
use crate::agent::{Moves, Window, terrain_free};
use crate::field::Pos;
use crate::memory::{Memories, MemoryGrid};
use crate::rng::SimRng;
use crate::schedule::SimStep;
use crate::strategy::TieBreak;

pub(super) fn plugin(app: &mut App) {
    app.add_systems(SimStep, decide.in_set(Decider::Ant));
}

/// Marks an ANT agent.
#[derive(Component, Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Ant;

/// Alg 2: the free neighbour (by the window) whose believed cell has the fewest recorded
/// visits C; equal counts are broken by `ties`. A teammate may stand on it: the agent then
/// waits or gives way by [`super::Traffic`] rather than take a worse cell — two agents each
/// avoiding the cell the other stands on can otherwise swing back and forth in step for
/// ever. `None`: boxed in.
pub(crate) fn least_visited(
    memory: &MemoryGrid,
    believed: Pos,
    window: &Window,
    moves: Moves,
    ties: TieBreak,
    rng: &mut SimRng,
) -> Option<usize> {
    let mut best = None;
    let mut choice = None;
    let visits = memory.visits_around(believed);
    for k in moves.directions() {
        let reachable = terrain_free(window.0[k]) && moves.corner_ok(k, |j| terrain_free(window.0[j]));
        if reachable && ties.offer(&mut best, visits[k] as f64, rng) {
            choice = Some(k);
        }
    }
    choice
}

fn decide(params: Res<StrategyParams>, memories: Res<Memories>, mut agents: Query<Explorer, With<Ant>>) {
    let params = &*params;
    let moves = params.moves();
    for mut a in &mut agents {
        if !a.is_active() {
            continue;
        }
        a.intent.0 = None;
        if let Some(k) = least_visited(&memories.0[a.slot.0], a.believed.0, a.window, moves, params.ties, &mut a.rng.rng) {
            a.head(k, moves, params, |_| true);
        }
    }
}
