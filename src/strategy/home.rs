//! The walk home (§5.5): an agent whose memory-based strategy is done follows the shortest
//! path through its memory to the entrance, where the mother takes it in (SPEC §2: it docks).

use bevy::prelude::*;

use super::{Decider, Traffic};
use crate::agent::{Agent, AgentRng, AgentState, BelievedPose, Intent, Pose, Waiting, Window};
use crate::field::{Field, NEIGHBOURS_8};
use crate::memory::{Memories, MemorySlot, PathSearch};
use crate::sim::{RunConfig, SimStep};

pub(super) fn plugin(app: &mut App) {
    app.add_systems(SimStep, walk_home.in_set(Decider::Home));
}

/// On the entrance the agent docks; elsewhere it heads for where it believes the entrance
/// is. An agent that believes it is home but is not (its pose drifted), or finds no way home
/// in its memory, is lost and stops.
#[allow(clippy::type_complexity)]
fn walk_home(
    config: Res<RunConfig>,
    mut field: ResMut<Field>,
    memories: Res<Memories>,
    mut search: Local<PathSearch>,
    mut agents: Query<(
        &Agent,
        &Pose,
        &BelievedPose,
        &Window,
        &MemorySlot,
        &mut AgentState,
        &mut Intent,
        &mut Waiting,
        &mut AgentRng,
    )>,
) {
    let entrance = field.map().entrance();
    let moves = config.params.moves();
    for (agent, pose, believed, window, slot, mut state, mut intent, mut waiting, mut rng) in &mut agents {
        if *state != AgentState::Returning {
            continue;
        }
        intent.0 = None;
        if pose.0 == entrance {
            field.remove_agent(pose.0, agent.id);
            *state = AgentState::Docked;
            continue;
        }
        let memory = &memories.0[slot.0];
        let here = believed.0;
        let route = (here != entrance)
            .then(|| {
                search.nearest(memory, here, moves, |p| memory.is_free(p), |p| p == entrance, None, &mut rng.rng)
            })
            .flatten();
        let Some(route) = route else {
            *state = AgentState::Finished;
            continue;
        };
        if let Some(k) = Traffic::new(agent.id, &config.params).step(route.first, window, moves, &mut waiting, &mut rng.rng, |_| true) {
            intent.0 = Some(pose.0 + NEIGHBOURS_8[k]);
        }
    }
}
