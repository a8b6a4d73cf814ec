//! One cell per step, never two agents in one cell (§3.1, SPEC §2).
//!
//! Strategies only aim at cells their window shows free, so the only conflict is two agents
//! aiming at the same free cell: the lowest id takes it and the others wait a step. The
//! outcome depends on ids alone, never on the order agents are processed in.

use bevy::prelude::*;

use super::{Agent, AgentState, Arrived, Battery, BelievedPose, Intent, Pose, StepsTaken};
use crate::field::Field;
use crate::schedule::{SimStep, StepSet};

pub(super) fn plugin(app: &mut App) {
    app.add_systems(SimStep, (claim_cells.in_set(StepSet::Resolve), move_agents.in_set(StepSet::Move)));
}

/// Every active agent with an intent claims its target cell in the [`Field`] index.
pub(crate) fn claim_cells(mut field: ResMut<Field>, agents: Query<(&Agent, &Intent, &AgentState)>) {
    for (agent, intent, state) in &agents {
        if state.is_in_field()
            && let Some(target) = intent.0
        {
            field.claim(target, agent.id);
        }
    }
}

/// Winners move, every agent in the field spends a step, spent batteries finish their agents.
/// A winner whose cell is still held by a teammate moves once that teammate has left it this
/// step: a TeSLiSMA chain moves in lockstep, each member into the cell of the one ahead
/// (§6.2.1). Teammates aiming at each other's cells wait.
pub(crate) fn move_agents(
    mut field: ResMut<Field>,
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
        Option<&Slip>,
    )>,
) {
    let mut held = Vec::new();
    for (entity, agent, mut intent, mut pose, mut believed, mut steps, mut state, mut arrived, battery, slip) in &mut agents {
        arrived.set_if_neq(Arrived(false));
        if !state.is_in_field() {
            continue;
        }
        steps.0 += 1;
        if let Some(target) = intent.0.take()
            && field.take_claim(target, agent.id)
        {
            if field.is_open(target) {
                arrive(&mut field, agent.id, target, &mut pose, &mut believed, &mut arrived, slip);
            } else {
                held.push((entity, target));
            }
        }
        if let Some(mut battery) = battery {
            battery.0 = battery.0.saturating_sub(1);
            if battery.0 == 0 {
                *state = AgentState::Finished;
            }
        }
    }
    // Each pass frees the cells the next members of a chain move into.
    while !held.is_empty() {
        let before = held.len();
        held.retain(|&(entity, target)| {
            if !field.is_open(target) {
                return true;
            }
            let (_, agent, _, mut pose, mut believed, _, _, mut arrived, _, slip) = agents.get_mut(entity).expect("queried above");
            arrive(&mut field, agent.id, target, &mut pose, &mut believed, &mut arrived, slip);
            false
        });
        if held.len() == before {
            break;
        }
    }
}

/// Moves agent `id` onto `target`. Dead reckoning adds the intended move ([`Slip`] says how
/// far the real one was off); the believed pose never leaves the field's frame, which the
/// agent knows.
fn arrive(
    field: &mut Field,
    id: u16,
    target: IVec2,
    pose: &mut Pose,
    believed: &mut BelievedPose,
    arrived: &mut Arrived,
    slip: Option<&Slip>,
) {
    field.move_agent(pose.0, target, id);
    let deviation = slip.map_or(IVec2::ZERO, |s| s.deviation);
    believed.0 += target - pose.0 - deviation;
    if deviation != IVec2::ZERO {
        let map = field.map();
        believed.0 = believed.0.clamp(IVec2::ZERO, IVec2::new(map.width() as i32 - 1, map.height() as i32 - 1));
    }
    pose.0 = target;
    arrived.0 = true;
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use bevy::ecs::system::RunSystemOnce;

    use super::*;
    use crate::field::{files, spawn_field};

    fn agent_at(world: &mut World, id: u16, at: IVec2, aim: Option<IVec2>) -> Entity {
        let e = world.spawn((Agent { id }, Pose(at), BelievedPose(at), Intent(aim))).id();
        world.resource_mut::<Field>().place(at, id, e);
        e
    }

    #[test]
    fn the_lowest_id_takes_a_contested_cell_and_the_other_waits() {
        let mut world = World::new();
        spawn_field(&mut world, Arc::new(files::from_rows(&["...", "..."]).unwrap()));
        let target = IVec2::new(1, 0);
        // Spawned high id first, so that processing order and id order differ.
        let high = agent_at(&mut world, 7, IVec2::new(2, 0), Some(target));
        let low = agent_at(&mut world, 3, IVec2::new(0, 0), Some(target));
        world.run_system_once(claim_cells).unwrap();
        world.run_system_once(move_agents).unwrap();
        assert_eq!(world.get::<Pose>(low).unwrap().0, target);
        assert_eq!(world.get::<Pose>(high).unwrap().0, IVec2::new(2, 0));
        let field = world.resource::<Field>();
        assert_eq!(field.occupant(target), Some(3));
        assert_eq!(field.occupant(IVec2::new(0, 0)), None);
        assert!(field.is_open(IVec2::new(0, 0)));
        assert_eq!(field.occupant(IVec2::new(2, 0)), Some(7));
        assert_eq!(field.agent_entity(7), Some(high));
        // Both spent the step; only the winner arrived.
        assert_eq!(world.get::<StepsTaken>(high).unwrap().0, 1);
        assert!(world.get::<Arrived>(low).unwrap().0 && !world.get::<Arrived>(high).unwrap().0);
        // The claim was cleared: next step the loser may take the cell the winner left.
        world.get_mut::<Intent>(high).unwrap().0 = Some(IVec2::new(2, 1));
        world.run_system_once(claim_cells).unwrap();
        world.run_system_once(move_agents).unwrap();
        assert_eq!(world.get::<Pose>(high).unwrap().0, IVec2::new(2, 1));
    }

    #[test]
    fn a_spent_battery_finishes_the_agent() {
        let mut world = World::new();
        spawn_field(&mut world, Arc::new(files::from_rows(&["...."]).unwrap()));
        let a = agent_at(&mut world, 0, IVec2::new(0, 0), Some(IVec2::new(1, 0)));
        world.entity_mut(a).insert(Battery(1));
        world.run_system_once(claim_cells).unwrap();
        world.run_system_once(move_agents).unwrap();
        assert_eq!(*world.get::<AgentState>(a).unwrap(), AgentState::Finished);
        world.get_mut::<Intent>(a).unwrap().0 = Some(IVec2::new(2, 0));
        world.run_system_once(claim_cells).unwrap();
        world.run_system_once(move_agents).unwrap();
        assert_eq!(world.get::<Pose>(a).unwrap().0, IVec2::new(1, 0), "a finished agent stays");
        assert_eq!(world.get::<StepsTaken>(a).unwrap().0, 1);
    }

    #[test]
    fn a_chain_moves_in_lockstep_into_the_cells_its_members_leave() {
        let mut world = World::new();
        spawn_field(&mut world, Arc::new(files::from_rows(&["....."]).unwrap()));
        // Ids against the order of the chain: the pass order must not matter.
        let head = agent_at(&mut world, 5, IVec2::new(2, 0), Some(IVec2::new(3, 0)));
        let middle = agent_at(&mut world, 1, IVec2::new(1, 0), Some(IVec2::new(2, 0)));
        let tail = agent_at(&mut world, 3, IVec2::new(0, 0), Some(IVec2::new(1, 0)));
        world.run_system_once(claim_cells).unwrap();
        world.run_system_once(move_agents).unwrap();
        for (e, x) in [(head, 3), (middle, 2), (tail, 1)] {
            assert_eq!(world.get::<Pose>(e).unwrap().0, IVec2::new(x, 0));
            assert!(world.get::<Arrived>(e).unwrap().0);
        }
        assert!(world.resource::<Field>().is_open(IVec2::new(0, 0)));
        // Two agents aiming at each other's cells both wait.
        world.get_mut::<Intent>(head).unwrap().0 = Some(IVec2::new(2, 0));
        world.get_mut::<Intent>(middle).unwrap().0 = Some(IVec2::new(3, 0));
        world.run_system_once(claim_cells).unwrap();
        world.run_system_once(move_agents).unwrap();
        assert_eq!(world.get::<Pose>(head).unwrap().0, IVec2::new(3, 0));
        assert_eq!(world.get::<Pose>(middle).unwrap().0, IVec2::new(2, 0));
    }
}

/// Actuation noise on an agent's moves (the slip error model, SPEC §5): `deviation` is how
/// far this step's real move lands from the intended one, so that dead reckoning records the
/// intended cell; a slip never cuts a corner the run's moves may not.
#[derive(Component, Debug, Clone, Copy, PartialEq)]
pub struct Slip {
    pub probability: f64,
    pub corner_cutting: bool,
    pub deviation: IVec2,
}

impl Slip {
    pub fn new(probability: f64, corner_cutting: bool) -> Self {
        Self { probability, corner_cutting, deviation: IVec2::ZERO }
    }
}
