//! Agents (§3.1, SPEC §2 and §5): identity, pose, LED, steps, battery and randomness as
//! components; sensing of the 8-cell window; one-cell moves with conflicts resolved.

mod motion;
mod moves;
mod sensing;

use bevy::prelude::*;

pub use motion::Slip;
pub use moves::{Moves, direction_of, terrain_free};
pub use sensing::Window;

use crate::brownian::BoxMuller;
use crate::field::Pos;
use crate::rng::SimRng;
use crate::schedule::{ClearSet, SimReset};

/// Sensing, motion, and the old agents going at each reset.
pub struct AgentPlugin;

impl Plugin for AgentPlugin {
    fn build(&self, app: &mut App) {
        app.add_plugins((sensing::plugin, motion::plugin));
        app.add_systems(SimReset, despawn_agents.in_set(ClearSet::Forget));
    }
}

/// A search agent: a millibot-sized robot with a unique id (§3.1), given in release order.
#[derive(Component, Debug, Clone, Copy, PartialEq, Eq)]
#[require(Pose, BelievedPose, Window, Intent, StepsTaken, Led, AgentState, Arrived, Waiting, crate::performance::Performance)]
pub struct Agent {
    pub id: u16,
}

/// Where the agent really is (meaningful once released).
#[derive(Component, Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Pose(pub Pos);

/// Where the agent believes it is, by dead reckoning (SPEC §5); equal to [`Pose`] unless an
/// error model acts.
#[derive(Component, Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct BelievedPose(pub Pos);

/// The colour an agent signals to its neighbours with its LEDs (§3.1, Table 6.1).
#[derive(Component, Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Led {
    #[default]
    Off,
    Red,
    Green,
    Yellow,
    Blue,
    Purple,
    White,
}

/// Time steps the agent has spent in the field since its release (d_i of eq 4.2).
#[derive(Component, Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct StepsTaken(pub u32);

/// An optional step budget (ENERGY-LIM): steps left before the agent stops.
#[derive(Component, Debug, Clone, Copy, PartialEq, Eq)]
pub struct Battery(pub u32);

/// Where the agent is in its mission.
#[derive(Component, Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum AgentState {
    /// Carried by the mother, not yet released into the field.
    WithMother,
    /// In the field, sensing and moving.
    #[default]
    Active,
    /// Its strategy is done: it walks back through its memory to the mother (§5.5).
    Returning,
    /// Battery spent, strategy done, or lost on the way home: it stands where it is.
    Finished,
    /// Back with the mother, off the grid (SPEC §2: it docks).
    Docked,
}

impl AgentState {
    /// On the grid and acting: sensing, deciding, moving.
    #[inline]
    pub fn is_in_field(self) -> bool {
        matches!(self, Self::Active | Self::Returning)
    }

    /// Done for this run: finished where it stands, or docked.
    pub fn is_done(self) -> bool {
        matches!(self, Self::Finished | Self::Docked)
    }
}

/// The cell the agent's strategy wants next; `None` waits.
#[derive(Component, Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Intent(pub Option<Pos>);

/// The agent in traffic: steps it has waited in a row for a teammate standing in its way,
/// and, after giving way, the steps it keeps backing off and in which direction.
#[derive(Component, Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Waiting {
    pub blocked: u32,
    pub backoff: u32,
    pub heading: usize,
}

/// Set when the agent entered a cell this step (release or move), for the Record systems.
#[derive(Component, Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Arrived(pub bool);

/// The agent's own random stream, derived from the run seed and its id, with its
/// Box–Muller state: results never depend on the order agents are processed in.
#[derive(Component, Debug, Clone)]
pub struct AgentRng {
    pub rng: SimRng,
    pub normal: BoxMuller,
}

fn despawn_agents(mut commands: Commands, agents: Query<Entity, With<Agent>>) {
    for e in &agents {
        commands.entity(e).despawn();
    }
}
