//! Frontier-based exploration (§5.2, Yamauchi 1997): a frontier is a cell the agent's memory
//! knows free next to one it has never sensed. The agent takes the shortest path through
//! known-free memory to the nearest frontier (of several at the same distance, one at
//! random), and gives a frontier up when it has not got closer to it for a while — "its
//! location will be assigned to 0 probability". With no frontier left it is done.

use bevy::prelude::*;

use crate::strategy::StrategyParams;

use super::{Decider, Explorer};
use crate::field::Pos;
use crate::memory::{Memories, PathSearch, Route};
use crate::schedule::SimStep;

pub(super) fn plugin(app: &mut App) {
    app.add_systems(SimStep, decide.in_set(Decider::Frontier));
}

/// A frontier agent's goal and the frontiers it has given up.
#[derive(Component, Debug, Clone, Default, PartialEq, Eq)]
pub struct Frontier {
    pub target: Option<Pos>,
    /// The shortest distance to `target` seen so far, and the steps since it last shrank.
    closest: u32,
    stalled: u32,
    pub abandoned: Vec<Pos>,
}

impl Frontier {
    /// Follows `route` to its target, keeping count of progress: a target the agent has not
    /// got closer to for `timeout` steps, or one next to it with a teammate on it (the
    /// teammate's to resolve, as in Brick & Mortar), is given up. Returns the direction to
    /// head in, or `None` when the target was just given up.
    pub(crate) fn pursue(&mut self, route: &Route, teammate_on_target: bool, timeout: u32) -> Option<usize> {
        if self.target != Some(route.target) {
            self.target = Some(route.target);
            (self.closest, self.stalled) = (route.length, 0);
        } else if route.length < self.closest {
            (self.closest, self.stalled) = (route.length, 0);
        } else {
            self.stalled += 1;
        }
        if (route.length == 1 && teammate_on_target) || self.stalled > timeout {
            self.abandoned.push(route.target);
            self.target = None;
            return None;
        }
        Some(route.first)
    }
}

fn decide(
    params: Res<StrategyParams>,
    memories: Res<Memories>,
    mut search: Local<PathSearch>,
    mut agents: Query<(Explorer, &mut Frontier)>,
) {
    let params = &*params;
    let moves = params.moves();
    for (mut a, mut frontier) in &mut agents {
        if !a.is_active() {
            continue;
        }
        a.intent.0 = None;
        let memory = &memories.0[a.slot.0];
        let abandoned = &frontier.abandoned;
        let route = search.nearest(
            memory,
            a.believed.0,
            moves,
            |p| memory.is_free(p),
            |p| memory.is_frontier(p) && !abandoned.contains(&p),
            frontier.target,
            &mut a.rng.rng,
        );
        let Some(route) = route else {
            a.done(params);
            continue;
        };
        let taken = a.window.0[route.first].agent_id().is_some();
        if let Some(k) = frontier.pursue(&route, taken, params.frontier_timeout) {
            a.head(k, moves, params, |_| true);
        }
    }
}
