//! The search field: its data ([`FieldMap`]), generator (Alg 1), complexity index and files,
//! and in a run the cell and victim entities with the [`Field`] spatial index over them.

pub mod complexity;
pub mod files;
pub mod generator;
mod grid;

use std::sync::Arc;

use bevy::prelude::*;

pub use complexity::Complexity;
pub use generator::{GeneratorParams, GeneratorStop, generate, max_victims};
pub use grid::{CellKind, FieldMap, NEIGHBOURS_4, NEIGHBOURS_8, Pos, victim_cells};

use crate::sim::SimReset;

pub(super) fn plugin(app: &mut App) {
    app.add_systems(SimReset, clear_dynamic_state.in_set(crate::sim::ResetSet::Clear));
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

/// The O(1) spatial index of a run: terrain, which agent stands where, the team's visits, and
/// which victims each cell's window shows. Dense arrays, indexed like [`FieldMap::index`].
#[derive(Resource, Debug)]
pub struct Field {
    map: Arc<FieldMap>,
    cells: Vec<Entity>,
    victims: Vec<Entity>,
    reachable: Vec<bool>,
    reachable_count: usize,
    /// Bit k set: victim k is in the 8-cell window of this cell.
    victim_view: Vec<u64>,
    occupant: Vec<Option<Entity>>,
    visits: Vec<u32>,
}

/// At most this many victims per field: the window index keeps one bit per victim.
pub const MAX_VICTIMS_PER_FIELD: usize = 64;

impl Field {
    pub fn map(&self) -> &FieldMap {
        &self.map
    }

    pub fn shared_map(&self) -> Arc<FieldMap> {
        self.map.clone()
    }

    #[inline]
    pub fn index(&self, p: Pos) -> Option<usize> {
        self.map.index(p)
    }

    #[inline]
    pub fn kind(&self, p: Pos) -> Option<CellKind> {
        self.map.kind(p)
    }

    /// The cell entity at `p`.
    pub fn cell_entity(&self, p: Pos) -> Option<Entity> {
        self.index(p).map(|i| self.cells[i])
    }

    pub fn victim_entities(&self) -> &[Entity] {
        &self.victims
    }

    /// Free and not occupied by an agent: where an agent may move (§3.2 state 4).
    #[inline]
    pub fn is_open(&self, p: Pos) -> bool {
        self.index(p).is_some_and(|i| self.map.kinds()[i] == CellKind::Free && self.occupant[i].is_none())
    }

    #[inline]
    pub fn occupant(&self, p: Pos) -> Option<Entity> {
        self.index(p).and_then(|i| self.occupant[i])
    }

    pub(crate) fn set_occupant(&mut self, p: Pos, agent: Option<Entity>) {
        if let Some(i) = self.index(p) {
            self.occupant[i] = agent;
        }
    }

    /// Victims in the window of `p`, as a bit set.
    #[inline]
    pub fn victims_in_view(&self, p: Pos) -> u64 {
        self.index(p).map_or(0, |i| self.victim_view[i])
    }

    /// Arrivals of the team on `p` so far.
    pub fn visits(&self, p: Pos) -> u32 {
        self.index(p).map_or(0, |i| self.visits[i])
    }

    pub fn visit_counts(&self) -> &[u32] {
        &self.visits
    }

    /// Counts an arrival on `p`; true when it is the team's first.
    #[inline]
    pub(crate) fn record_visit(&mut self, p: Pos) -> bool {
        let i = self.index(p).expect("agents stand inside the field");
        self.visits[i] += 1;
        self.visits[i] == 1
    }

    pub fn is_reachable(&self, p: Pos) -> bool {
        self.index(p).is_some_and(|i| self.reachable[i])
    }

    /// Free cells 4-connected to the entrance: the denominator of coverage and p_EA.
    pub fn reachable_count(&self) -> usize {
        self.reachable_count
    }
}

/// Spawns the cell and victim entities of `map` and the [`Field`] index over them.
pub fn spawn_field(world: &mut World, map: Arc<FieldMap>) {
    let cells: Vec<Entity> = world
        .spawn_batch((0..map.cell_count()).map(|i| Cell { pos: map.pos(i), kind: map.kinds()[i] }))
        .collect();
    let victims: Vec<Entity> = map
        .victims()
        .iter()
        .enumerate()
        .map(|(index, &pos)| world.spawn((Victim { index, pos }, Discovered::default())).id())
        .collect();
    let mut victim_view = vec![0u64; map.cell_count()];
    for (k, &sw) in map.victims().iter().enumerate() {
        for c in victim_cells(sw) {
            for d in NEIGHBOURS_8 {
                if let Some(i) = map.index(c + d) {
                    victim_view[i] |= 1 << k;
                }
            }
        }
    }
    let reachable = map.reachable();
    let reachable_count = reachable.iter().filter(|&&r| r).count();
    let n = map.cell_count();
    world.insert_resource(Field {
        map,
        cells,
        victims,
        reachable,
        reachable_count,
        victim_view,
        occupant: vec![None; n],
        visits: vec![0; n],
    });
}

fn clear_dynamic_state(mut field: ResMut<Field>, mut victims: Query<&mut Discovered>) {
    field.occupant.fill(None);
    field.visits.fill(0);
    for mut d in &mut victims {
        d.0 = None;
    }
}
