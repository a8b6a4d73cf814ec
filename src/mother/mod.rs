//! The mother robot (§3.2, SPEC §2): she waits outside the entrance and releases the team
//! into (0,0) one agent at a time, whenever the entrance is empty. For a team whose agents
//! report to her (TeSLiSMA's) she also holds the global memory grid, merges what they deliver
//! into it and sends them in again toward what is still unexplored (§6.2.4–6.2.5,
//! [`reports`]): deliveries and orders are messages, and she knows nothing of the strategy.

pub mod global;
mod reports;
pub mod topology;

use std::collections::VecDeque;

use bevy::prelude::*;

pub use global::{GlobalMap, Report, bayes_update};
pub use reports::{Delivery, Dispatching, Orders, Reporter, TeamCoverage, team_map, team_reports};
pub use topology::{Route, Topology};

use crate::agent::{Agent, AgentRng, AgentState, Arrived, Battery, BelievedPose, Pose};
use crate::field::Field;
use crate::rng::{derive_seed, rng_from, stream};
use crate::schedule::{BoardSet, ClearSet, DispatchSet, ResetSet, RunSeed, SimReset, SimStep};

/// The mother; `merging`: she also receives reports (a team whose agents report to her).
#[derive(Debug, Clone, Copy, Default)]
pub struct MotherPlugin {
    pub merging: bool,
}

impl Plugin for MotherPlugin {
    fn build(&self, app: &mut App) {
        app.add_systems(
            SimReset,
            (recall_team.in_set(ClearSet::Forget), board_team.in_set(BoardSet::Spawn), release.in_set(ResetSet::Start)),
        );
        app.add_systems(SimStep, release.in_set(DispatchSet::Release));
        if self.merging {
            reports::plugin(app);
        }
    }
}

/// The team she takes on board: how many agents, and the step budget of each (ENERGY-LIM).
#[derive(Resource, Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Boarding {
    pub agents: usize,
    pub battery: Option<u32>,
}

/// The mother: her team in release order (agent id = position), how many she has released,
/// and the agents she is to send in again, in order.
#[derive(Component, Debug, Clone, Default, PartialEq, Eq)]
pub struct Mother {
    pub team: Vec<Entity>,
    pub released: usize,
    pub again: VecDeque<Entity>,
}

impl Mother {
    /// Nobody left on board: the team is out and nobody waits to be sent in again.
    pub fn all_released(&self) -> bool {
        self.released >= self.team.len() && self.again.is_empty()
    }
}

fn recall_team(mut commands: Commands, mut mothers: Query<&mut Mother>) {
    match mothers.single_mut() {
        Ok(mut mother) => *mother = Mother::default(),
        Err(_) => {
            commands.spawn(Mother::default());
        }
    }
}

/// Every agent of the team is an entity from the start, carried by the mother until released;
/// spawning them here keeps the step schedule free of structural changes. Their strategies
/// equip them next ([`BoardSet::Equip`]).
fn board_team(mut commands: Commands, boarding: Res<Boarding>, seed: Res<RunSeed>, mut mothers: Query<&mut Mother>) {
    let Ok(mut mother) = mothers.single_mut() else { return };
    for id in 0..boarding.agents as u16 {
        let rng = rng_from(derive_seed(seed.0, &[stream::AGENT, id as u64]));
        let mut agent = commands.spawn((Agent { id }, AgentState::WithMother, AgentRng { rng, normal: Default::default() }));
        if let Some(budget) = boarding.battery {
            agent.insert(Battery(budget));
        }
        mother.team.push(agent.id());
    }
}

/// Puts the next agent on the entrance when it is empty.
fn release(
    mut field: ResMut<Field>,
    mut mothers: Query<&mut Mother>,
    mut agents: Query<(&Agent, &mut AgentState, &mut Pose, &mut BelievedPose, &mut Arrived)>,
) {
    let Ok(mut mother) = mothers.single_mut() else { return };
    let entrance = field.map().entrance();
    if mother.all_released() || !field.is_open(entrance) {
        return;
    }
    // An agent sent in again waits while teammates walk home: meeting them head-on in a
    // one-cell corridor, nobody could give way.
    if mother.released >= mother.team.len() && agents.iter().any(|(_, state, ..)| *state == AgentState::Returning) {
        return;
    }
    let entity = if mother.released < mother.team.len() {
        mother.released += 1;
        mother.team[mother.released - 1]
    } else {
        mother.again.pop_front().expect("someone is on board")
    };
    let (agent, mut state, mut pose, mut believed, mut arrived) = agents.get_mut(entity).expect("the team is on board");
    *state = AgentState::Active;
    pose.0 = entrance;
    believed.0 = entrance;
    arrived.0 = true;
    field.place(entrance, agent.id, entity);
}
