//! Oracle (§3.3): an omniscient agent that knows the true map, its own position and where
//! the victims are, and walks a shortest path to the nearest cell from which an undiscovered
//! victim is in view — the lower bound on discovery time that every other strategy is
//! measured against. It keeps no memory, so the error models do not touch it.

use std::collections::VecDeque;

use bevy::prelude::*;

use crate::strategy::StrategyParams;

use super::{Decider, Traffic};
use crate::agent::{Agent, AgentRng, AgentState, Intent, Moves, Pose, Waiting, Window, terrain_free};
use crate::field::{CellKind, Discovered, Field, FieldMap, NEIGHBOURS_8, Victim};
use crate::schedule::SimStep;

pub(super) fn plugin(app: &mut App) {
    app.init_resource::<OracleMap>().add_systems(SimStep, decide.in_set(Decider::Oracle));
}

/// Marks an Oracle agent.
#[derive(Component, Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Oracle;

/// Distances (in moves) from every cell to the nearest cell that sees a victim of `targets`.
#[derive(Resource, Debug, Default)]
pub struct OracleMap {
    targets: u64,
    moves: Option<Moves>,
    field: Option<std::sync::Arc<FieldMap>>,
    distance: Vec<u32>,
}

const FAR: u32 = u32::MAX;

impl OracleMap {
    /// Recomputes the distances if the victims still to find, the moves or the field changed.
    fn update(&mut self, field: &Field, targets: u64, moves: Moves) {
        let same_field = self.field.as_ref().is_some_and(|f| std::sync::Arc::ptr_eq(f, &field.shared_map()));
        if same_field && self.targets == targets && self.moves == Some(moves) {
            return;
        }
        self.targets = targets;
        self.moves = Some(moves);
        self.field = Some(field.shared_map());
        self.distance = distances(field, targets, moves);
    }

    /// Moves from `p` to the nearest victim in view; `None` if no such victim can be reached.
    pub fn distance(&self, map: &FieldMap, p: IVec2) -> Option<u32> {
        map.index(p).map(|i| self.distance[i]).filter(|&d| d != FAR)
    }
}

/// A breadth-first search outwards from every free cell that sees a victim of `targets`,
/// over the true terrain; moves are symmetric, so this is the distance *to* those cells.
pub fn distances(field: &Field, targets: u64, moves: Moves) -> Vec<u32> {
    let map = field.map();
    let mut distance = vec![FAR; map.cell_count()];
    let mut queue = VecDeque::new();
    let free = |p: IVec2| map.kind(p) == Some(CellKind::Free);
    for (i, &kind) in map.kinds().iter().enumerate() {
        let p = map.pos(i);
        if kind == CellKind::Free && field.victims_in_view(p) & targets != 0 {
            distance[i] = 0;
            queue.push_back(p);
        }
    }
    while let Some(p) = queue.pop_front() {
        let d = distance[map.index(p).expect("inside")];
        for k in moves.directions() {
            let q = p + NEIGHBOURS_8[k];
            if !free(q) || !moves.corner_ok(k, |j| free(p + NEIGHBOURS_8[j])) {
                continue;
            }
            let j = map.index(q).expect("free cells are inside");
            if distance[j] == FAR {
                distance[j] = d + 1;
                queue.push_back(q);
            }
        }
    }
    distance
}

fn decide(
    params: Res<StrategyParams>,
    field: Res<Field>,
    mut map: ResMut<OracleMap>,
    victims: Query<(&Victim, &Discovered)>,
    mut agents: Query<(&Agent, &Pose, &Window, &mut AgentState, &mut Intent, &mut Waiting, &mut AgentRng), With<Oracle>>,
) {
    let targets = victims.iter().filter(|(_, d)| d.0.is_none()).fold(0u64, |m, (v, _)| m | 1 << v.index);
    let moves = params.moves();
    map.update(&field, targets, moves);
    let terrain = field.map();
    for (agent, pose, window, mut state, mut intent, mut waiting, mut rng) in &mut agents {
        if *state != AgentState::Active {
            continue;
        }
        intent.0 = None;
        let Some(here) = map.distance(terrain, pose.0).filter(|_| targets != 0) else {
            *state = AgentState::Finished;
            continue;
        };
        // The first neighbour (counter-clockwise from east) one move nearer; an open one if
        // there is one, else wait for the teammate standing on it.
        let nearer = |k: usize| map.distance(terrain, pose.0 + NEIGHBOURS_8[k]).is_some_and(|d| d < here);
        let step = moves
            .directions()
            .find(|&k| nearer(k) && moves.can_move(window, k))
            .or_else(|| moves.directions().find(|&k| nearer(k) && terrain_free(window.0[k])));
        if let Some(k) = step
            && let Some(moved) = Traffic::new(agent.id, &params).step(k, window, moves, &mut waiting, &mut rng.rng, |_| true)
        {
            intent.0 = Some(pose.0 + NEIGHBOURS_8[moved]);
        }
    }
}
