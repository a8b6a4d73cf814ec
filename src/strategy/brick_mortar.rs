//! Brick & Mortar (§5.3, Alg 7; Ferranti, Trigoni & Levene 2007) and its hybrid with ANT
//! (§2.3.1, §5.4.4; Ferranti et al. 2008).
//!
//! Cells of the agent's memory are unexplored, explored (stood on, still needed as a
//! corridor) or visited — a virtual wall, as good as rubble. Each step the agent
//! 1. marks its current cell visited unless that would disconnect the accessible cells
//!    around it (the rule Alg 7 applies wall by wall), and
//! 2. moves to an unexplored neighbour, preferring the one with most walls and visited cells
//!    around it; with none it walks through explored cells of its memory to the nearest
//!    unexplored one (SPEC §6: our stand-in for Ferranti's tag-based loop detection).
//!
//! With no unexplored cell reachable in memory it is done. The hybrid then falls back to ANT
//! counting (ignoring its virtual walls) for as long as its memory is incomplete — the way out
//! when wrongly laid walls trap it.

use bevy::prelude::*;

use super::ant::least_visited;
use super::{Decider, done, step_or_wait};
use crate::agent::{AgentRng, AgentState, BelievedPose, Intent, Moves, Pose, Waiting, Window};
use crate::field::{NEIGHBOURS_4, NEIGHBOURS_8, Pos};
use crate::memory::{Brick, Memories, MemoryGrid, MemorySlot, PathSearch};
use crate::sim::{RunConfig, SimStep};

pub(super) fn plugin(app: &mut App) {
    app.add_systems(SimStep, decide.in_set(Decider::BrickMortar));
}

/// A Brick & Mortar agent; `hybrid` adds the ANT fallback.
#[derive(Component, Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct BrickMortar {
    pub hybrid: bool,
    /// The hybrid is walking by ANT counting.
    pub trapped: bool,
}

/// The marking rule: `at` may become a virtual wall if the accessible cells of its 8-ring
/// that touch it (its 4-neighbours) stay connected through the ring without it — i.e. at
/// most one run of consecutive accessible ring cells contains a 4-neighbour.
pub fn can_brick(memory: &MemoryGrid, at: Pos) -> bool {
    let open: [bool; 8] = std::array::from_fn(|k| memory.is_accessible(at + NEIGHBOURS_8[k]));
    let Some(start) = (0..8).find(|&k| !open[k]) else { return true };
    let mut runs_touching = 0;
    let mut in_run = false;
    let mut touches = false;
    for i in 1..=8 {
        let k = (start + i) % 8;
        if open[k] {
            in_run = true;
            touches |= k % 2 == 0;
        } else if in_run {
            runs_touching += touches as u32;
            in_run = false;
            touches = false;
        }
    }
    runs_touching <= 1
}

/// How walled-in an unexplored cell is: its 4-neighbours that are rubble or virtual walls,
/// counting the agent's own cell if it is being bricked now.
fn walls_around(memory: &MemoryGrid, cell: Pos, bricked: Option<Pos>) -> u32 {
    NEIGHBOURS_4.iter().filter(|&&d| Some(cell + d) == bricked || !memory.is_accessible(cell + d)).count() as u32
}

#[allow(clippy::type_complexity)]
fn decide(
    config: Res<RunConfig>,
    memories: Res<Memories>,
    mut search: Local<PathSearch>,
    mut agents: Query<(
        &Pose,
        &BelievedPose,
        &Window,
        &MemorySlot,
        &mut AgentState,
        &mut Intent,
        &mut Waiting,
        &mut AgentRng,
        &mut Brick,
        &mut BrickMortar,
    )>,
) {
    let params = &config.params;
    for (pose, believed, window, slot, mut state, mut intent, mut waiting, mut rng, mut brick, mut bm) in &mut agents {
        if *state != AgentState::Active {
            continue;
        }
        intent.0 = None;
        let here = believed.0;
        let memory = &memories.0[slot.0];
        // 1. Marking.
        let bricked = (!memory.is_wall(here) && can_brick(memory, here)).then_some(here);
        brick.0 = bricked;
        // 2. Navigation: an unexplored neighbour, the most walled-in first.
        // (One a teammate stands on is left to it, as TREE does.)
        let unexplored = |k: usize| {
            let c = here + NEIGHBOURS_8[k];
            window.0[k].is_open() && memory.is_accessible(c) && memory.visits(c) == 0
        };
        let mut best = None;
        let mut pick = None;
        for k in Moves::FOUR.directions().filter(|&k| unexplored(k)) {
            let score = -(walls_around(memory, here + NEIGHBOURS_8[k], bricked) as f64);
            if params.ties.offer(&mut best, score, &mut rng.rng) {
                pick = Some(k);
            }
        }
        let (k, moves, trapped) = if let Some(k) = pick {
            (k, Moves::FOUR, false)
        } else if let Some(route) = search.nearest(
            memory,
            here,
            Moves::FOUR,
            |p| memory.is_accessible(p) && memory.visits(p) > 0,
            |p| memory.is_accessible(p) && memory.visits(p) == 0,
            None,
            &mut rng.rng,
        ) {
            (route.first, Moves::FOUR, false)
        } else if bm.hybrid && !memory.is_complete() {
            let moves = params.moves();
            match least_visited(memory, here, window, moves, params.ties, &mut rng.rng) {
                Some(k) => (k, moves, true),
                None => continue,
            }
        } else {
            done(&mut state, params, true);
            continue;
        };
        bm.trapped = trapped;
        if let Some(moved) = step_or_wait(k, window, moves, &mut waiting, params.patience, &mut rng.rng) {
            intent.0 = Some(pose.0 + NEIGHBOURS_8[moved]);
        }
    }
}
