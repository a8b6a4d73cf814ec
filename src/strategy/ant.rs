//! ANT (§3.3, Alg 2; Koenig & Liu 2001): count the visits of every cell in the occupancy grid
//! memory and move to the least-visited free neighbour. An ANT agent cannot tell when it has
//! covered the field (§7.1), so it never stops by itself.

use bevy::prelude::*;

use super::Decider;
use crate::agent::{AgentRng, AgentState, BelievedPose, Intent, Moves, Pose, Window};
use crate::field::{NEIGHBOURS_8, Pos};
use crate::memory::{Memories, MemoryGrid, MemorySlot};
use crate::rng::SimRng;
use crate::sim::{RunConfig, SimStep};
use crate::strategy::TieBreak;

pub(super) fn plugin(app: &mut App) {
    app.add_systems(SimStep, decide.in_set(Decider::Ant));
}

/// Marks an ANT agent.
#[derive(Component, Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Ant;

/// Alg 2: the open neighbour (by the window) whose believed cell has the fewest recorded
/// visits C; equal counts are broken by `ties`. `None`: boxed in.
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
    for k in moves.directions() {
        if moves.can_move(window, k) && ties.offer(&mut best, memory.visits(believed + NEIGHBOURS_8[k]) as f64, rng) {
            choice = Some(k);
        }
    }
    choice
}

fn decide(
    config: Res<RunConfig>,
    memories: Res<Memories>,
    mut agents: Query<(&Pose, &BelievedPose, &Window, &MemorySlot, &AgentState, &mut Intent, &mut AgentRng), With<Ant>>,
) {
    let moves = config.params.moves();
    for (pose, believed, window, slot, state, mut intent, mut rng) in &mut agents {
        if *state != AgentState::Active {
            continue;
        }
        let k = least_visited(&memories.0[slot.0], believed.0, window, moves, config.params.ties, &mut rng.rng);
        intent.0 = k.map(|k| pose.0 + NEIGHBOURS_8[k]);
    }
}
