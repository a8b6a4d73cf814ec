//! Memory of memory-based agents (§5.2, SPEC §5): occupancy grid memories in believed
//! coordinates, visit counters, Ns/Nr, the error models that corrupt them (odometry, slip,
//! kidnap), and shortest paths through them.
//!
//! The grids live in the [`Memories`] resource and each agent points at its own
//! ([`MemoryMode::Own`], the default of Ch 5) or at the team's one ([`MemoryMode::Shared`]):
//! one source of truth either way. Strategies only read memories while they decide; what an
//! agent learns is written by the systems here, in the Sense and Record parts of the step.

mod errors;
pub mod frame;
mod grid;
mod path;

use std::collections::VecDeque;

use bevy::prelude::*;
use serde::{Deserialize, Serialize};

pub use errors::{ErrorModels, Kidnap, KidnapDraw, KidnapLog, Odometry};
pub use grid::{FREE, MemoryGrid, OCCUPIED, UNKNOWN};
pub use path::{PathSearch, Route, open_around};

use crate::agent::{Agent, AgentState, Arrived, BelievedPose, Window};
use crate::field::{Field, Pos};
use crate::schedule::{BoardSet, RecordSet, SenseSet, SimReset, SimStep};

/// Memories, and the systems of the error models `errors` names (all for `None`).
#[derive(Debug, Clone, Default)]
pub struct MemoryPlugin {
    pub errors: Option<ErrorModels>,
}

impl Plugin for MemoryPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<Memories>();
        app.add_systems(SimReset, (prepare.in_set(BoardSet::Prepare), record.in_set(RecordSet::Memory)));
        app.add_systems(SimStep, (memorise.in_set(SenseSet::Memorise), record.in_set(RecordSet::Memory)));
        app.add_plugins(errors::ErrorModelsPlugin { errors: self.errors });
    }
}

/// Whether each agent keeps its own memory or the team shares one.
#[derive(Resource, Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum MemoryMode {
    /// Each agent its own memory, no information sharing (§5.3: "no team work").
    #[default]
    Own,
    /// One memory written and read by the whole team.
    Shared,
}

/// The occupancy grid memories of the run, indexed by [`MemorySlot`].
#[derive(Resource, Debug, Default)]
pub struct Memories(pub Vec<MemoryGrid>);

/// Which grid of [`Memories`] an agent remembers with.
#[derive(Component, Debug, Clone, Copy, PartialEq, Eq)]
pub struct MemorySlot(pub usize);

/// How many recent records a kidnap can take back, plus the pose before them.
const RECORDS_KEPT: usize = 16;

/// An agent's own account of its exploration: Nr (unique cells it has recorded, Alg 2) and
/// its latest records (the believed cells it arrived on), which a kidnap takes back.
#[derive(Component, Debug, Clone, Default, PartialEq, Eq)]
pub struct Recall {
    pub unique_cells: u32,
    records: VecDeque<Pos>,
}

impl Recall {
    fn push(&mut self, p: Pos) {
        if self.records.len() == RECORDS_KEPT {
            self.records.pop_front();
        }
        self.records.push_back(p);
    }

    /// The agent's latest records, oldest first.
    pub fn records(&self) -> impl Iterator<Item = &Pos> {
        self.records.iter()
    }
}

/// What an agent's strategy asks to write into its memory this step, besides what it senses
/// and where it arrives; the Record systems write it.
#[derive(Component, Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Marks {
    /// A virtual wall: Brick & Mortar's "visited" cell (§5.3).
    pub wall: Option<Pos>,
    /// A cell left to the teammate standing on it, recorded as explored.
    pub ceded: Option<Pos>,
}

/// An agent that knows when it has been kidnapped (TeSLiSMA's, §6.3.2) senses and records
/// nothing until it has re-localised: it would write what it sees where it is not.
#[derive(Component, Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct KnowsWhenLost;

/// One empty memory per agent (or one for the team) over the field's frame: as many as the
/// slots the team's agents point at.
fn prepare(mut memories: ResMut<Memories>, field: Res<Field>, slots: Query<&MemorySlot>) {
    let (w, h) = (field.map().width(), field.map().height());
    let count = slots.iter().map(|s| s.0 + 1).max().unwrap_or(0);
    memories.0.truncate(count);
    for m in &mut memories.0 {
        if (m.width(), m.height()) == (w, h) {
            m.clear();
        } else {
            *m = MemoryGrid::new(w, h);
        }
    }
    while memories.0.len() < count {
        memories.0.push(MemoryGrid::new(w, h));
    }
}

/// The slot an agent of id `id` uses under `mode`.
pub(crate) fn slot_for(mode: MemoryMode, id: u16) -> MemorySlot {
    MemorySlot(match mode {
        MemoryMode::Own => id as usize,
        MemoryMode::Shared => 0,
    })
}

/// Each agent writes its window into its memory around the cell it believes it is on —
/// except one that [`KnowsWhenLost`] until it has re-localised.
fn memorise(
    mut memories: ResMut<Memories>,
    kidnap: Res<KidnapLog>,
    agents: Query<(&Agent, &MemorySlot, &BelievedPose, &Window, &AgentState, Has<KnowsWhenLost>)>,
) {
    for (agent, slot, believed, window, state, knows) in &agents {
        if state.is_in_field() && !(knows && kidnap.lost(agent.id)) {
            memories.0[slot.0].sense(believed.0, window);
        }
    }
}

/// Arrivals are recorded as visits of the believed cell; the strategies' marks are written.
fn record(
    mut memories: ResMut<Memories>,
    kidnap: Res<KidnapLog>,
    mut agents: Query<(&Agent, &MemorySlot, &BelievedPose, &Arrived, &mut Recall, &mut Marks, Has<KnowsWhenLost>)>,
) {
    for (agent, slot, believed, arrived, mut recall, mut marks, knows) in &mut agents {
        if knows && kidnap.lost(agent.id) {
            continue;
        }
        let memory = &mut memories.0[slot.0];
        if let Some(p) = marks.wall.take() {
            memory.brick(p);
        }
        if let Some(p) = marks.ceded.take() {
            memory.visit(p);
        }
        if arrived.0 {
            if memory.visit(believed.0) {
                recall.unique_cells += 1;
            }
            recall.push(believed.0);
        }
    }
}
