//! The search field: its data ([`FieldMap`]), generator (Alg 1), complexity index and files,
//! and in a run the cell and victim entities with the [`Field`] spatial index over them.

pub mod complexity;
pub mod files;
pub mod generator;
mod grid;
pub mod import;
mod index;
pub mod ros;
pub mod stage;

use bevy::prelude::*;

pub use complexity::{Complexity, EdgeBoxes};
pub use generator::{GeneratorParams, GeneratorStop, generate, max_victims, place_on_rubble, relocate_victims};
pub use grid::{CellKind, FieldMap, NEIGHBOURS_4, NEIGHBOURS_8, Pos, victim_cells};
pub use index::{CellCode, Field, MAX_AGENTS, MAX_VICTIMS_PER_FIELD, Seen, spawn_field};

use crate::schedule::{ClearSet, SimReset};

/// The field's dynamic state (visits, discoveries) is cleared at each reset.
pub struct FieldPlugin;

impl Plugin for FieldPlugin {
    fn build(&self, app: &mut App) {
        app.add_systems(SimReset, clear_dynamic_state.in_set(ClearSet::Forget));
    }
}

/// A cell of the grid as an entity, for inspection and drawing; its kind never changes in a
/// run (the run's dynamic per-cell state lives in the [`Field`] arrays, for speed).
#[derive(Component, Debug, Clone, Copy)]
pub struct Cell {
    pub pos: Pos,
    pub kind: CellKind,
}

/// A trapped victim (§3.2): its detectable 2×2 block and when it was found.
#[derive(Component, Debug, Clone)]
pub struct Victim {
    pub index: usize,
    /// South-west cell of the block.
    pub pos: Pos,
}

/// When, and by which agent, a victim was first seen (SPEC §2: any of its cells in an
/// agent's 8-cell window).
#[derive(Component, Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Discovered(pub Option<Discovery>);

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Discovery {
    pub step: u64,
    pub by: u16,
}

fn clear_dynamic_state(mut field: ResMut<Field>, mut victims: Query<&mut Discovered>) {
    field.clear();
    for mut d in &mut victims {
        d.0 = None;
    }
}
