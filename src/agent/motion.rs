//! One cell per step, never two agents in one cell (§3.1, SPEC §2).
//!
//! Strategies only aim at cells their window shows free, so the only conflict is two agents
//! aiming at the same free cell: the lowest id takes it and the others wait a step. The
//! outcome depends on ids alone, never on the order agents are processed in.

use bevy::prelude::*;

use super::{Agent, AgentState, Arrived, Battery, BelievedPose, Intent, Pose, StepsTaken};
use crate::field::Field;
use crate::sim::{ResetSet, SimReset, SimStep, StepSet};

pub(super) fn plugin(app: &mut App) {
    app.add_systems(SimStep, (claim_cells.in_set(StepSet::Resolve), move_agents.in_set(StepSet::Move)));
    app.add_systems(SimReset, size_claims.in_set(ResetSet::Clear));
}

const UNCLAIMED: u16 = u16::MAX;

/// Per cell, the lowest id of the agents aiming at it this step.
#[derive(Resource, Debug, Default)]
pub struct Claims(Vec<u16>);

fn size_claims(mut commands: Commands, field: Res<Field>) {
    commands.insert_resource(Claims(vec![UNCLAIMED; field.map().cell_count()]));
}

fn claim_cells(field: Res<Field>, mut claims: ResMut<Claims>, agents: Query<(&Agent, &Intent, &AgentState)>) {
    for (agent, intent, state) in &agents {
        if *state == AgentState::Active
            && let Some(i) = intent.0.and_then(|t| field.index(t))
        {
            claims.0[i] = claims.0[i].min(agent.id);
        }
    }
}

/// Winners move, every active agent spends a step, spent batteries finish their agents.
#[allow(clippy::type_complexity)]
fn move_agents(
    mut field: ResMut<Field>,
    mut claims: ResMut<Claims>,
    mut agents: Query<(
        Entity,
        &Agent,
        &mut Intent,
        &mut Pose,
        &mut BelievedPose,
        &mut StepsTaken,
        &mut AgentState,
        &mut Arrived,
        Option<&mut Battery>,
    )>,
) {
    for (entity, agent, mut intent, mut pose, mut believed, mut steps, mut state, mut arrived, battery) in &mut agents {
        arrived.0 = false;
        if *state != AgentState::Active {
            continue;
        }
        steps.0 += 1;
        if let Some(target) = intent.0.take()
            && let Some(i) = field.index(target)
            && claims.0[i] == agent.id
        {
            claims.0[i] = UNCLAIMED;
            debug_assert!(field.is_open(target), "agent {} aimed at a closed cell", agent.id);
            field.set_occupant(pose.0, None);
            field.set_occupant(target, Some(entity));
            believed.0 += target - pose.0;
            pose.0 = target;
            arrived.0 = true;
        }
        if let Some(mut battery) = battery {
            battery.0 = battery.0.saturating_sub(1);
            if battery.0 == 0 {
                *state = AgentState::Finished;
            }
        }
    }
}
