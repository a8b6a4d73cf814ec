//! The [`Field`] resource: the O(1) spatial index of a run.
//!
//! Hot path, written by hand: every agent reads its 8-cell window every step, so the index is
//! one dense array of 2-byte [`CellCode`]s with a ring of `OUTSIDE` cells around the field.
//! A window is then eight loads at fixed offsets, without bounds checks or branches (measured
//! with callgrind: the first, `Option<Entity>`-per-cell version spent ~270 instructions per
//! agent-step in sensing). The other per-cell arrays share the padded indexing.

use std::sync::Arc;

use bevy::prelude::*;

use super::grid::{CellKind, FieldMap, NEIGHBOURS_8, Pos, victim_cells};
use super::{Cell, Discovered, Victim};

/// At most this many victims per field: the window index keeps one bit per victim.
pub const MAX_VICTIMS_PER_FIELD: usize = crate::limits::MAX_VICTIMS as usize;
/// Agent ids stay below the codes reserved for terrain.
pub const MAX_AGENTS: usize = CellCode::FREE.0 as usize;

/// What one cell holds: an agent (its id) or a kind of terrain.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct CellCode(u16);

impl CellCode {
    pub const OUTSIDE: Self = Self(u16::MAX);
    pub const OBSTACLE: Self = Self(u16::MAX - 1);
    pub const VICTIM: Self = Self(u16::MAX - 2);
    pub const FREE: Self = Self(u16::MAX - 3);

    pub fn agent(id: u16) -> Self {
        debug_assert!((id as usize) < MAX_AGENTS);
        Self(id)
    }

    fn terrain(kind: CellKind) -> Self {
        match kind {
            CellKind::Free => Self::FREE,
            CellKind::Obstacle => Self::OBSTACLE,
            CellKind::Victim => Self::VICTIM,
        }
    }

    /// Free and unoccupied: a cell an agent may move into (§3.2 state 4).
    #[inline]
    pub fn is_open(self) -> bool {
        self == Self::FREE
    }

    #[inline]
    pub fn agent_id(self) -> Option<u16> {
        ((self.0 as usize) < MAX_AGENTS).then_some(self.0)
    }

    pub fn seen(self) -> Seen {
        match self {
            Self::OUTSIDE => Seen::Outside,
            Self::OBSTACLE => Seen::Obstacle,
            Self::VICTIM => Seen::Victim,
            Self::FREE => Seen::Free,
            Self(id) => Seen::Agent(id),
        }
    }
}

impl Default for CellCode {
    fn default() -> Self {
        Self::OUTSIDE
    }
}

/// What an agent sees in one cell of its window (§3.1.1; sensing is perfect, SPEC §2).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Seen {
    /// Beyond the field's border.
    Outside,
    Free,
    Obstacle,
    Victim,
    /// Another agent, by id; [`Field::agent_entity`] gives its entity (LED, role).
    Agent(u16),
}

/// The spatial index of a run over the cell, victim and agent entities.
#[derive(Resource, Debug)]
pub struct Field {
    map: Arc<FieldMap>,
    /// Width of a padded row: the field's width plus the two border cells.
    stride: usize,
    window_offsets: [isize; 8],
    cells: Vec<Entity>,
    victims: Vec<Entity>,
    agents: Vec<Entity>,
    /// Terrain codes, padded; the state to return to at a reset.
    terrain: Vec<CellCode>,
    state: Vec<CellCode>,
    reachable: Vec<bool>,
    reachable_count: usize,
    /// Bit k set: victim k is in the 8-cell window of this cell.
    victim_view: Vec<u64>,
    visits: Vec<u32>,
    /// Per cell, the lowest id of the agents aiming at it this step (`UNCLAIMED` otherwise).
    claims: Vec<u16>,
}

const UNCLAIMED: u16 = u16::MAX;

impl Field {
    pub fn map(&self) -> &FieldMap {
        &self.map
    }

    pub fn shared_map(&self) -> Arc<FieldMap> {
        self.map.clone()
    }

    #[inline]
    pub fn kind(&self, p: Pos) -> Option<CellKind> {
        self.map.kind(p)
    }

    /// The padded index of a cell inside the field.
    #[inline]
    pub fn slot(&self, p: Pos) -> Option<usize> {
        self.map.index(p).map(|_| (p.y as usize + 1) * self.stride + p.x as usize + 1)
    }

    /// The padded index of a cell known to be inside the field (an agent's pose): no bounds
    /// check on the hot path; the padding ring keeps neighbours in range.
    #[inline]
    fn slot_inside(&self, p: Pos) -> usize {
        debug_assert!(self.map.index(p).is_some(), "({}, {}) is outside the field", p.x, p.y);
        (p.y as usize + 1) * self.stride + p.x as usize + 1
    }

    /// Length of the padded arrays (for per-cell scratch indexed by [`Field::slot`]).
    pub fn slot_count(&self) -> usize {
        self.state.len()
    }

    #[inline]
    pub fn code(&self, p: Pos) -> CellCode {
        self.slot(p).map_or(CellCode::OUTSIDE, |i| self.state[i])
    }

    /// The 8-cell window of a cell inside the field, in [`NEIGHBOURS_8`] order.
    #[inline]
    pub fn window(&self, p: Pos) -> [CellCode; 8] {
        let base = self.slot_inside(p) as isize;
        std::array::from_fn(|k| self.state[(base + self.window_offsets[k]) as usize])
    }

    #[inline]
    pub fn is_open(&self, p: Pos) -> bool {
        self.code(p).is_open()
    }

    /// The id of the agent standing on `p`.
    #[inline]
    pub fn occupant(&self, p: Pos) -> Option<u16> {
        self.code(p).agent_id()
    }

    /// The entity of a released agent.
    pub fn agent_entity(&self, id: u16) -> Option<Entity> {
        self.agents.get(id as usize).copied().filter(|&e| e != Entity::PLACEHOLDER)
    }

    /// The cell entity at `p`.
    pub fn cell_entity(&self, p: Pos) -> Option<Entity> {
        self.map.index(p).map(|i| self.cells[i])
    }

    pub fn victim_entities(&self) -> &[Entity] {
        &self.victims
    }

    /// Puts a newly released agent on `p`.
    pub(crate) fn place(&mut self, p: Pos, id: u16, entity: Entity) {
        let i = self.slot(p).expect("inside");
        debug_assert!(self.state[i].is_open(), "agent {id} placed on a closed cell");
        self.state[i] = CellCode::agent(id);
        if self.agents.len() <= id as usize {
            self.agents.resize(id as usize + 1, Entity::PLACEHOLDER);
        }
        self.agents[id as usize] = entity;
    }

    /// Moves agent `id` from `from` to the open cell `to`.
    #[inline]
    pub(crate) fn move_agent(&mut self, from: Pos, to: Pos, id: u16) {
        let (a, b) = (self.slot_inside(from), self.slot_inside(to));
        debug_assert!(self.state[b].is_open(), "agent {id} moved onto a closed cell");
        self.state[a] = self.terrain[a];
        self.state[b] = CellCode::agent(id);
    }

    /// Takes agent `id` off the grid (it docked with the mother).
    pub(crate) fn remove_agent(&mut self, at: Pos, id: u16) {
        let i = self.slot_inside(at);
        debug_assert_eq!(self.state[i], CellCode::agent(id), "agent {id} is not on ({}, {})", at.x, at.y);
        self.state[i] = self.terrain[i];
    }

    /// Terrain of a cell of the field, agents left aside.
    #[inline]
    pub fn terrain(&self, p: Pos) -> CellCode {
        self.slot(p).map_or(CellCode::OUTSIDE, |i| self.terrain[i])
    }

    /// Agent `id` aims at the cell `to`; of several, the lowest id will get it.
    #[inline]
    pub(crate) fn claim(&mut self, to: Pos, id: u16) {
        if let Some(i) = self.slot(to) {
            self.claims[i] = self.claims[i].min(id);
        }
    }

    /// Whether agent `id` won the cell it claimed; the winner clears the claim.
    #[inline]
    pub(crate) fn take_claim(&mut self, to: Pos, id: u16) -> bool {
        let Some(i) = self.slot(to) else { return false };
        let won = self.claims[i] == id;
        if won {
            self.claims[i] = UNCLAIMED;
        }
        won
    }

    /// Victims in the window of `p`, as a bit set.
    #[inline]
    pub fn victims_in_view(&self, p: Pos) -> u64 {
        self.victim_view[self.slot_inside(p)]
    }

    /// Arrivals of the team on `p` so far.
    pub fn visits(&self, p: Pos) -> u32 {
        self.slot(p).map_or(0, |i| self.visits[i])
    }

    /// Counts an arrival on `p`; true when it is the team's first on a reachable cell.
    #[inline]
    pub(crate) fn record_visit(&mut self, p: Pos) -> bool {
        let i = self.slot_inside(p);
        self.visits[i] += 1;
        self.visits[i] == 1 && self.reachable[i]
    }

    pub fn is_reachable(&self, p: Pos) -> bool {
        self.slot(p).is_some_and(|i| self.reachable[i])
    }

    /// Free cells 4-connected to the entrance: the denominator of coverage and p_EA.
    pub fn reachable_count(&self) -> usize {
        self.reachable_count
    }

    /// Back to the state before any agent was released.
    pub(crate) fn clear(&mut self) {
        self.state.copy_from_slice(&self.terrain);
        self.visits.fill(0);
        self.agents.clear();
    }
}

/// Spawns the cell and victim entities of `map` and the [`Field`] index over them.
pub fn spawn_field(world: &mut World, map: Arc<FieldMap>) {
    let cells: Vec<Entity> = world.spawn_batch((0..map.cell_count()).map(|i| Cell { pos: map.pos(i), kind: map.kinds()[i] })).collect();
    let victims: Vec<Entity> =
        map.victims().iter().enumerate().map(|(index, &pos)| world.spawn((Victim { index, pos }, Discovered::default())).id()).collect();
    let stride = map.width() as usize + 2;
    let padded = stride * (map.height() as usize + 2);
    let slot = |p: Pos| (p.y as usize + 1) * stride + p.x as usize + 1;
    let mut terrain = vec![CellCode::OUTSIDE; padded];
    let mut reachable = vec![false; padded];
    let mut victim_view = vec![0u64; padded];
    let reachable_map = map.reachable();
    for (i, (&kind, &open)) in map.kinds().iter().zip(&reachable_map).enumerate() {
        let p = map.pos(i);
        terrain[slot(p)] = CellCode::terrain(kind);
        reachable[slot(p)] = open;
    }
    for (k, &sw) in map.victims().iter().enumerate() {
        for c in victim_cells(sw) {
            for d in NEIGHBOURS_8 {
                if map.index(c + d).is_some() {
                    victim_view[slot(c + d)] |= 1 << k;
                }
            }
        }
    }
    world.insert_resource(Field {
        stride,
        window_offsets: NEIGHBOURS_8.map(|d| d.y as isize * stride as isize + d.x as isize),
        cells,
        victims,
        agents: Vec::new(),
        state: terrain.clone(),
        terrain,
        reachable_count: reachable_map.iter().filter(|&&r| r).count(),
        reachable,
        victim_view,
        visits: vec![0; padded],
        claims: vec![UNCLAIMED; padded],
        map,
    });
}
