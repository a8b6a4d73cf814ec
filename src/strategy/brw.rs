//! The Brownian random walk explorer (§3.1.3, Alg 4): memoryless, four directions, straight
//! segments whose lengths follow eq 3.1.

use bevy::prelude::*;

use super::{Decider, StrategyParams};
use crate::agent::{AgentRng, AgentState, Intent, Pose, Window};
use crate::brownian::Segment;
use crate::field::{Field, NEIGHBOURS_4};
use crate::schedule::SimStep;

pub(super) fn plugin(app: &mut App) {
    app.add_systems(SimStep, walk.in_set(Decider::Brw));
}

/// Alg 4's state: the current straight segment.
#[derive(Component, Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct BrownianWalk(pub Segment);

/// Alg 4: a memoryless walk over the four directions open in the agent's window. With no
/// open neighbour the agent waits and draws again next step.
fn walk(
    field: Res<Field>,
    params: Res<StrategyParams>,
    mut agents: Query<(&Pose, &Window, &AgentState, &mut BrownianWalk, &mut AgentRng, &mut Intent)>,
) {
    let rules = params.walk(field.map().width().max(field.map().height()));
    for (pose, window, state, mut walk, mut rng, mut intent) in &mut agents {
        if *state != AgentState::Active {
            continue;
        }
        let AgentRng { rng, normal } = &mut *rng;
        let heading = walk.0.next(|d| window.orthogonal(d as usize).is_open(), normal, rng, rules);
        intent.0 = heading.map(|h| pose.0 + NEIGHBOURS_4[h as usize]);
    }
}
