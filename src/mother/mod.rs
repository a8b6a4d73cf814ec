//! The mother robot (§3.2, SPEC §2): she waits outside the entrance and releases the team
//! into (0,0) one agent at a time, whenever the entrance is empty.

use bevy::prelude::*;

use crate::agent::{Agent, AgentRng, Arrived, Battery, BelievedPose, Pose};
use crate::field::Field;
use crate::rng::{derive_seed, rng_from, stream};
use crate::sim::{ResetSet, RunConfig, RunSeed, SimReset, SimStep, StepSet};
use crate::strategy;

pub(super) fn plugin(app: &mut App) {
    app.add_systems(SimReset, (recall_team.in_set(ResetSet::Clear), release.in_set(ResetSet::Start)));
    app.add_systems(SimStep, release.in_set(StepSet::Dispatch));
}

/// The mother: how many of the team she has released so far.
#[derive(Component, Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Mother {
    pub released: usize,
}

impl Mother {
    pub fn all_released(&self, config: &RunConfig) -> bool {
        self.released >= config.team.len()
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

fn release(
    mut commands: Commands,
    config: Res<RunConfig>,
    seed: Res<RunSeed>,
    mut field: ResMut<Field>,
    mut mothers: Query<&mut Mother>,
) {
    // At reset the mother is spawned by the Clear set's commands, applied before Start.
    let Ok(mut mother) = mothers.single_mut() else { return };
    let entrance = field.map().entrance();
    if mother.all_released(&config) || !field.is_open(entrance) {
        return;
    }
    let id = mother.released as u16;
    let rng = rng_from(derive_seed(seed.0, &[stream::AGENT, id as u64]));
    let mut agent = commands.spawn((
        Agent { id },
        Pose(entrance),
        BelievedPose(entrance),
        Arrived(true),
        AgentRng { rng, normal: Default::default() },
    ));
    if let Some(budget) = config.battery {
        agent.insert(Battery(budget));
    }
    strategy::equip(config.team[mother.released], &mut agent);
    field.place(entrance, id, agent.id());
    mother.released += 1;
}
