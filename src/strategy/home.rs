//! The walk home (§5.5): an agent whose memory-based strategy is done follows the shortest
//! path through its memory to the entrance, where the mother takes it in (SPEC §2: it docks).

use bevy::prelude::*;

use crate::strategy::StrategyParams;

use super::{Decider, Explorer};
use crate::agent::AgentState;
use crate::field::Field;
use crate::memory::{Memories, PathSearch};
use crate::schedule::SimStep;

pub(super) fn plugin(app: &mut App) {
    app.add_systems(SimStep, walk_home.in_set(Decider::Home));
}

/// On the entrance the agent docks; elsewhere it heads for where it believes the entrance
/// is. An agent that believes it is home but is not (its pose drifted), or finds no way home
/// in its memory — a memory that holds the entrance as rubble is one its drifted belief has
/// written where the entrance is not — is lost and stops.
fn walk_home(
    params: Res<StrategyParams>,
    mut field: ResMut<Field>,
    memories: Res<Memories>,
    mut search: Local<PathSearch>,
    mut agents: Query<Explorer>,
) {
    let entrance = field.map().entrance();
    let params = &*params;
    let moves = params.moves();
    for mut a in &mut agents {
        if *a.state != AgentState::Returning {
            continue;
        }
        a.intent.0 = None;
        if a.pose.0 == entrance {
            field.remove_agent(a.pose.0, a.agent.id);
            *a.state = AgentState::Docked;
            continue;
        }
        let memory = &memories.0[a.slot.0];
        let here = a.believed.0;
        let route = (here != entrance).then(|| search.toward(memory, here, moves, entrance, true)).flatten();
        match route {
            Some(route) => {
                a.head(route.first, moves, params, |_| true);
            }
            None => *a.state = AgentState::Finished,
        }
    }
}
