//! Eight-segmented vision (§3.1.1): each agent sees exactly the 8 cells around it.

use bevy::prelude::*;

use super::{Agent, AgentState, Pose};
use crate::field::{CellKind, Field, NEIGHBOURS_8};
use crate::sim::{SimStep, StepSet};

pub(super) fn plugin(app: &mut App) {
    app.add_systems(SimStep, sense.in_set(StepSet::Sense));
}

/// What one cell of the window shows. Sensing is perfect (SPEC §2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Seen {
    /// Beyond the field's border.
    #[default]
    Outside,
    Free,
    Obstacle,
    Victim,
    /// Another agent; its id and LED are read from the entity.
    Agent(Entity),
}

impl Seen {
    /// A cell the agent could move into now.
    #[inline]
    pub fn is_open(self) -> bool {
        self == Seen::Free
    }
}

/// The 8-cell window, in the order of [`NEIGHBOURS_8`] (E, NE, N, NW, W, SW, S, SE).
#[derive(Component, Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Window(pub [Seen; 8]);

impl Window {
    /// The 4-neighbour `d` (0 E, 1 N, 2 W, 3 S).
    #[inline]
    pub fn orthogonal(&self, d: usize) -> Seen {
        self.0[2 * d]
    }
}

pub(crate) fn sense(field: Res<Field>, mut agents: Query<(&Pose, &AgentState, &mut Window), With<Agent>>) {
    for (pose, state, mut window) in &mut agents {
        if *state != AgentState::Active {
            continue;
        }
        let seen = NEIGHBOURS_8.map(|d| {
            let p = pose.0 + d;
            match field.kind(p) {
                None => Seen::Outside,
                Some(kind) => match field.occupant(p) {
                    Some(e) => Seen::Agent(e),
                    None => match kind {
                        CellKind::Free => Seen::Free,
                        CellKind::Obstacle => Seen::Obstacle,
                        CellKind::Victim => Seen::Victim,
                    },
                },
            }
        });
        window.0 = seen;
    }
}
