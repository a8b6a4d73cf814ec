//! "Nearest unvisited": a strategy written outside the usar crate. Each agent walks the
//! shortest path through what its memory knows free to the nearest cell it knows free but
//! has never stood on — of several at the same distance, one at random — and is done when
//! none is left within its reach. Unlike Frontier (§5.2) it aims at cells already sensed, so
//! it sweeps every corner its window has seen.
//!
//! A strategy is a component marking its agents (with their state), a system in
//! `Decider::Other` that sets each active agent's intent, and an `impl Strategy` that adds
//! the system and equips a boarded agent with the component. What else it owns it declares
//! there too: its section of a scenario's `params` (`nearest_unvisited: (reach: 6)`), an
//! outcome column (`nearest_route_length`, in runs.csv, summary.csv, `--json` and the report)
//! and an overlay (`--overlays nearest-targets`, and a switch in the app).

use bevy::prelude::*;
use serde::{Deserialize, Serialize};
use usar::canvas::Sketch;
use usar::field::Pos;
use usar::memory::{Marks, Memories, PathSearch};
use usar::schedule::SimStep;
use usar::strategy::{Decider, Explorer, OutcomeColumn, ParamsSection, Strategy, StrategyOverlay, StrategyParams};

/// Its section of a scenario's `params`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct NearestParams {
    /// The longest route, in moves, an agent takes to an unvisited cell; with none that
    /// near it is done.
    pub reach: u32,
}

impl Default for NearestParams {
    fn default() -> Self {
        Self { reach: u32::MAX }
    }
}

/// An agent of this strategy: the cell it is heading for, and the routes it has taken.
#[derive(Component, Debug, Clone, Copy, Default)]
pub struct NearestUnvisited {
    pub target: Option<Pos>,
    /// Targets chosen, and their routes' lengths summed.
    pub routes: u32,
    pub moves: u64,
}

/// The registry entry.
pub struct NearestUnvisitedStrategy;

/// The colour of a target and the line to it.
pub const TARGET: [u8; 4] = [0, 120, 255, 255];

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
        agent.insert(NearestUnvisited::default());
    }

    fn params(&self) -> Option<ParamsSection> {
        Some(ParamsSection::of::<NearestParams>("nearest_unvisited"))
    }

    fn columns(&self) -> &'static [OutcomeColumn] {
        &[OutcomeColumn {
            name: "nearest_route_length",
            doc: "the mean length of the routes its agents chose, in moves",
            value: route_length,
        }]
    }

    fn overlays(&self) -> &'static [StrategyOverlay] {
        &[StrategyOverlay {
            name: "nearest-targets",
            label: "nearest unvisited: each agent's target",
            draw: targets,
            colours: &[("target, and the line to it", TARGET)],
        }]
    }
}

fn decide(
    params: Res<StrategyParams>,
    memories: Res<Memories>,
    mut search: Local<PathSearch>,
    mut agents: Query<(Explorer, &mut Marks, &mut NearestUnvisited)>,
) {
    let reach = params.section::<NearestParams>("nearest_unvisited").copied().unwrap_or_default().reach;
    let moves = params.moves();
    for (mut a, mut marks, mut me) in &mut agents {
        // Not `a.begin`: a memory with nothing left to sense is not done here until every
        // cell it knows free has been stood on.
        if !a.is_active() {
            continue;
        }
        a.intent.0 = None;
        let memory = &memories.0[a.slot.0];
        let unvisited = |p| memory.is_free(p) && memory.visits(p) == 0;
        match search.nearest(memory, a.believed.0, moves, |p| memory.is_free(p), unvisited, None, &mut a.rng.rng) {
            Some(route) if route.length > reach => {
                me.target = None;
                a.done(&params);
            }
            // A teammate stands on the cell next to it: that one has been there.
            Some(route) if route.length == 1 && a.window.0[route.first].agent_id().is_some() => marks.ceded = Some(route.target),
            Some(route) => {
                if me.target != Some(route.target) {
                    me.target = Some(route.target);
                    me.routes += 1;
                    me.moves += route.length as u64;
                }
                a.head(route.first, moves, &params, |_| true);
            }
            None => {
                me.target = None;
                a.done(&params);
            }
        }
    }
}

/// The column `nearest_route_length`: the routes' mean length over the team.
fn route_length(world: &mut World) -> Option<f64> {
    let (routes, moves) = world.query::<&NearestUnvisited>().iter(world).fold((0, 0), |(r, m), n| (r + n.routes, m + n.moves));
    (routes > 0).then(|| moves as f64 / routes as f64)
}

/// The overlay `nearest-targets`: each agent's target ringed, and a line to it.
fn targets(world: &mut World, sketch: &mut Sketch) {
    for (pose, me) in world.query::<(&usar::agent::Pose, &NearestUnvisited)>().iter(world) {
        if let Some(target) = me.target {
            sketch.line(pose.0, target, TARGET);
            sketch.border(target, target, TARGET);
        }
    }
}
