//! Eight-segmented vision (§3.1.1): each agent sees exactly the 8 cells around it.

use bevy::prelude::*;

use super::{Agent, AgentState, Pose};
use crate::field::{CellCode, Field, Seen};
use crate::schedule::{SenseSet, SimStep};

pub(super) fn plugin(app: &mut App) {
    app.add_systems(SimStep, sense.in_set(SenseSet::Window));
}

/// The 8-cell window, in the order of [`crate::field::NEIGHBOURS_8`] (E, NE, N, NW, W, SW,
/// S, SE), as sensed at the start of the step.
#[derive(Component, Debug, Clone, Copy, PartialEq, Eq)]
pub struct Window(pub [CellCode; 8]);

impl Default for Window {
    fn default() -> Self {
        Self([CellCode::OUTSIDE; 8])
    }
}

impl Window {
    /// The 4-neighbour `d` (0 E, 1 N, 2 W, 3 S).
    #[inline]
    pub fn orthogonal(&self, d: usize) -> CellCode {
        self.0[2 * d]
    }

    /// What the agent sees in window cell `k`.
    pub fn seen(&self, k: usize) -> Seen {
        self.0[k].seen()
    }
}

pub(crate) fn sense(field: Res<Field>, mut agents: Query<(&Pose, &AgentState, &mut Window), With<Agent>>) {
    for (pose, state, mut window) in &mut agents {
        if state.is_in_field() {
            window.0 = field.window(pose.0);
        }
    }
}
