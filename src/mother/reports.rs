//! The mother receives her TeSLiSMA agents' grids and sends them in again (§6.2.4–6.2.5,
//! §6.6): a docked agent's memory, or a Head's that closed its loop at her, is merged into
//! the global grid by eq 6.6. While her map still shows attractive cells — known pathways
//! never stood on or next to the unknown — she loads the map into a docked agent's memory
//! and sends it in toward the nearest one that no Filler is working on.
//!
//! She guides it along the topological map she extracts from her grid ([`Topology`],
//! Fig 6.12): Dijkstra over the region graph gives the doors to pass, and the agent walks
//! from door to door through the grid she loaded.

use std::collections::VecDeque;

use bevy::prelude::*;

use super::{GlobalMap, Mother, Report, Topology};
use crate::agent::{Agent, AgentState};
use crate::field::{Field, NEIGHBOURS_4, Pos};
use crate::memory::{Memories, MemorySlot};
use crate::sim::{ResetSet, RunClock, RunConfig, SimReset, SimStep, StepSet};
use crate::strategy::edaea::Edaea;
use crate::strategy::teslisma::filler::{FillerState, Phase, local_frame};
use crate::strategy::teslisma::{Role, Teslisma};

/// Steps between the mother's looks at her map when nobody has delivered.
const REVIEW_STEPS: u64 = 50;

pub(super) fn plugin(app: &mut App) {
    app.init_resource::<GlobalMap>().init_resource::<Topology>();
    app.add_systems(SimReset, clear.in_set(ResetSet::Board));
    app.add_systems(SimStep, receive.in_set(StepSet::Dispatch).before(super::release));
}

fn clear(mut global: ResMut<GlobalMap>, mut topology: ResMut<Topology>, field: Res<Field>, config: Res<RunConfig>) {
    *topology = Topology::default();
    global.reset(field.map().width(), field.map().height(), config.params.teslisma.merge_confidence);
}

#[allow(clippy::type_complexity)]
fn receive(
    config: Res<RunConfig>,
    field: Res<Field>,
    clock: Res<RunClock>,
    mut global: ResMut<GlobalMap>,
    mut topology: ResMut<Topology>,
    mut memories: ResMut<Memories>,
    mut mothers: Query<&mut Mother>,
    mut agents: Query<(Entity, &Agent, &mut AgentState, &MemorySlot, &mut Teslisma, &mut Edaea)>,
) {
    let tp = &config.params.teslisma;
    let mut delivered = false;
    for (_, agent, state, slot, mut t, _) in &mut agents {
        let docked = *state == AgentState::Docked && !t.reported;
        if docked || t.deliver {
            let memory = &memories.0[slot.0];
            global.merge(memory, tp.merge_confidence);
            let frame = t.filler.frame.unwrap_or(memory.whole());
            global.reports.push(Report { agent: agent.id, step: clock.step, frame });
            t.reported |= docked;
            t.deliver = false;
            delivered = true;
        }
    }
    let Ok(mut mother) = mothers.single_mut() else { return };
    let waiting = |t: &Teslisma, s: AgentState| s == AgentState::Docked && t.reported && t.filler.phase == Phase::Done;
    // What is attractive changes with a delivery; a frame a lost Filler no longer claims is
    // looked at again now and then (the search walks the whole map).
    let look = delivered || clock.step.is_multiple_of(REVIEW_STEPS);
    if !tp.redispatch || !look || !agents.iter().any(|(_, _, s, _, t, _)| waiting(t, *s)) {
        return;
    }
    let mut claimed: Vec<(Pos, Pos)> = agents
        .iter()
        .filter(|(_, _, s, _, t, _)| t.role == Role::Filler && s.is_in_field() && matches!(t.filler.phase, Phase::Filling | Phase::Travelling(_)))
        .filter_map(|(_, _, _, _, t, _)| t.filler.frame)
        .collect();
    let (w, h) = (field.map().width(), field.map().height());
    if delivered || topology.graph.node_count() == 0 {
        *topology = Topology::extract(w, h, |p| global.belief(p) == Some(true));
    }
    let entrance = field.map().entrance();
    for (entity, _, mut state, slot, mut t, mut e) in &mut agents {
        if !waiting(&t, *state) {
            continue;
        }
        let Some(target) = nearest_attractive(&global, entrance, &claimed) else { break };
        let frame = local_frame(target, tp, w, h);
        claimed.push(frame);
        global.target(target);
        memories.0[slot.0].load(|p| global.cell_for_memory(p));
        t.filler = FillerState { phase: Phase::Travelling(target), frame: Some(frame), ..default() };
        t.reported = false;
        // The doors in the order passed, the next last.
        t.route = topology.route(entrance, target).unwrap_or_default();
        t.route.reverse();
        *e = Edaea::paused();
        *state = AgentState::WithMother;
        mother.again.push_back(entity);
    }
}

/// The attractive cell of the map nearest the entrance through known pathways, never a
/// target before and outside every frame claimed by a Filler.
fn nearest_attractive(global: &GlobalMap, entrance: Pos, claimed: &[(Pos, Pos)]) -> Option<Pos> {
    let inside = |p: Pos, (lo, end): (Pos, Pos)| p.cmpge(lo).all() && p.cmplt(end).all();
    let mut seen = std::collections::HashSet::from([entrance]);
    let mut queue = VecDeque::from([entrance]);
    while let Some(p) = queue.pop_front() {
        if global.is_attractive(p) && !global.targeted(p) && !claimed.iter().any(|&f| inside(p, f)) {
            return Some(p);
        }
        for d in NEIGHBOURS_4 {
            let q = p + d;
            if global.belief(q) == Some(true) && seen.insert(q) {
                queue.push_back(q);
            }
        }
    }
    None
}
