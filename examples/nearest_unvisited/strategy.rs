//! "Nearest unvisited": a strategy written outside the usar crate. Each agent walks the
//! shortest path through what its memory knows free to the nearest cell it knows free but
//! has never stood on — of several at the same distance, one at random — and is done when
//! none is left. Unlike Frontier (§5.2) it aims at cells already sensed, so it sweeps every
//! corner its window has seen.
//!
//! A strategy is three things: a component marking its agents (with their state, if any), a
//! system in `Decider::Other` that sets each active agent's intent, and an `impl Strategy`
//! that adds the system and equips a boarded agent with the component.

use bevy::prelude::*;
use usar::memory::{Marks, Memories, PathSearch};
use usar::schedule::SimStep;
use usar::strategy::{Algorithm, Decider, Explorer, Strategy, StrategyParams, register};

/// Marks an agent of this strategy.
#[derive(Component, Debug, Clone, Copy, Default)]
pub struct NearestUnvisited;

/// The registry entry.
pub struct NearestUnvisitedStrategy;

impl Strategy for NearestUnvisitedStrategy {
    fn name(&self) -> &'static str {
        "NearestUnvisited"
    }

    fn cli_name(&self) -> &'static str {
        "nearest-unvisited"
    }

    /// It remembers where it has been, so it also walks home when done, and the error
    /// models act on it.
    fn uses_memory(&self) -> bool {
        true
    }

    fn build(&self, app: &mut App) {
        app.add_systems(SimStep, decide.in_set(Decider::Other));
    }

    fn equip(&self, _id: u16, agent: &mut EntityCommands) {
        agent.insert(NearestUnvisited);
    }
}

/// Registers the strategy; scenarios can then name it `NearestUnvisited`.
pub fn register_strategy() -> Algorithm {
    register(NearestUnvisitedStrategy)
}

fn decide(
    params: Res<StrategyParams>,
    memories: Res<Memories>,
    mut search: Local<PathSearch>,
    mut agents: Query<(Explorer, &mut Marks), With<NearestUnvisited>>,
) {
    let moves = params.moves();
    for (mut a, mut marks) in &mut agents {
        // Not `a.begin`: a memory with nothing left to sense is not done here until every
        // cell it knows free has been stood on.
        if !a.is_active() {
            continue;
        }
        a.intent.0 = None;
        let memory = &memories.0[a.slot.0];
        let unvisited = |p| memory.is_free(p) && memory.visits(p) == 0;
        match search.nearest(memory, a.believed.0, moves, |p| memory.is_free(p), unvisited, None, &mut a.rng.rng) {
            // A teammate stands on the cell next to it: that one has been there.
            Some(route) if route.length == 1 && a.window.0[route.first].agent_id().is_some() => marks.ceded = Some(route.target),
            Some(route) => {
                a.head(route.first, moves, &params, |_| true);
            }
            None => a.done(&params),
        }
    }
}
