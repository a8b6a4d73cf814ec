//! The mother receives her agents' grids and sends them in again (§6.2.4–6.2.5, §6.6). An
//! agent that reports to her carries a [`Reporter`]; its strategy sends a [`Delivery`] when it
//! docks or closes a loop at her, and she merges the delivered memory into the global grid by
//! eq 6.6. While her map still shows attractive cells — known pathways never stood on or next
//! to the unknown — she loads the map into the memory of an agent awaiting orders and sends it
//! in toward the nearest one no teammate claims, with [`Orders`] its strategy carries out.
//!
//! She guides it along the topological map she extracts from her grid ([`Topology`],
//! Fig 6.12): Dijkstra over the region graph gives the doors to pass, and the agent walks
//! from door to door through the grid she loaded.

use std::collections::VecDeque;

use bevy::prelude::*;
use serde::{Deserialize, Serialize};

use super::{GlobalMap, Mother, Report, Topology};
use crate::agent::{Agent, AgentState};
use crate::field::{Field, NEIGHBOURS_4, Pos};
use crate::memory::frame::{Frame, FrameShape, contains};
use crate::memory::{Memories, MemorySlot};
use crate::schedule::{BoardSet, DispatchSet, RunClock, SimReset, SimStep, StepSet};

/// Steps between the mother's looks at her map when nobody has delivered.
const REVIEW_STEPS: u64 = 50;

pub(super) fn plugin(app: &mut App) {
    app.init_resource::<GlobalMap>().init_resource::<Topology>().init_resource::<Dispatching>();
    app.init_resource::<Messages<Delivery>>().init_resource::<Messages<Orders>>();
    app.add_systems(SimReset, clear.in_set(BoardSet::Prepare));
    app.add_systems(SimStep, (turn_over.in_set(StepSet::Clock), receive.in_set(DispatchSet::Orders)));
}

/// How the mother merges and re-dispatches (§6.2.4–6.2.5, §6.6).
#[derive(Resource, Debug, Clone, Copy, PartialEq)]
pub struct Dispatching {
    /// How far she trusts a delivered 0 or 1 in eq 6.6 (a memory's certainty would never let
    /// a later report change a cell).
    pub merge_confidence: f64,
    /// She sends agents in again toward what her map leaves unexplored.
    pub redispatch: bool,
    /// The local frame an agent she sends in will explore around its target: she claims it
    /// for that agent at once.
    pub frame: FrameShape,
    /// What counts as her team's coverage.
    pub coverage: TeamCoverage,
}

impl Default for Dispatching {
    fn default() -> Self {
        Self { merge_confidence: 0.95, redispatch: true, frame: FrameShape { side: 33, offset: 6 }, coverage: TeamCoverage::MotherMap }
    }
}

/// What counts as covered for a team that reports to a mother (the run's coverage, its
/// milestones and its Coverage stop).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum TeamCoverage {
    /// The reachable cells her merged map holds free (eq 6.6): a cell counts once an agent
    /// has delivered it. The rescue team "compare the size of this composite memory grid to
    /// the size of the search field frame size" (§6.6, l.1983); Robots "should also report
    /// back their findings … cover the complete search field (metric: 'coverage time')"
    /// (§1.3, l.303).
    #[default]
    MotherMap,
    /// The reachable cells some agent has stood on (SPEC §8, eq 4.1's visited cells), the
    /// count of every team without a mother.
    StoodOn,
}

/// What an agent that reports to the mother shows her; its strategy keeps it up to date
/// before she looks ([`DispatchSet::Deliver`]).
#[derive(Component, Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Reporter {
    /// Docked, delivered and done: she may send it in again.
    pub awaiting_orders: bool,
    /// The frame it is working on, which she sends nobody else toward.
    pub claim: Option<Frame>,
}

/// An agent hands its memory to the mother: `frame` is the part it explored (its whole
/// memory for `None`).
#[derive(Message, Debug, Clone, Copy, PartialEq, Eq)]
pub struct Delivery {
    pub agent: Entity,
    pub frame: Option<Frame>,
}

/// The mother sends an agent in again: toward `target`, to explore `frame`, passing the
/// doors of `route` (in the order passed). Its memory holds her map already.
#[derive(Message, Debug, Clone, PartialEq, Eq)]
pub struct Orders {
    pub agent: Entity,
    pub target: Pos,
    pub frame: Frame,
    pub route: Vec<Pos>,
}

/// A step's messages are read in the step they are sent; the older buffer goes.
fn turn_over(mut deliveries: ResMut<Messages<Delivery>>, mut orders: ResMut<Messages<Orders>>) {
    deliveries.update();
    orders.update();
}

fn clear(
    mut global: ResMut<GlobalMap>,
    mut topology: ResMut<Topology>,
    mut deliveries: ResMut<Messages<Delivery>>,
    mut orders: ResMut<Messages<Orders>>,
    field: Res<Field>,
    dispatching: Res<Dispatching>,
) {
    *topology = Topology::default();
    deliveries.clear();
    orders.clear();
    global.reset(field.map().width(), field.map().height(), dispatching.merge_confidence);
}

fn receive(
    dispatching: Res<Dispatching>,
    field: Res<Field>,
    clock: Res<RunClock>,
    mut global: ResMut<GlobalMap>,
    mut topology: ResMut<Topology>,
    mut memories: ResMut<Memories>,
    mut deliveries: MessageReader<Delivery>,
    mut orders: MessageWriter<Orders>,
    mut mothers: Query<&mut Mother>,
    mut agents: Query<(Entity, &Agent, &mut AgentState, &MemorySlot, &mut Reporter)>,
) {
    let mut delivered = false;
    for delivery in deliveries.read() {
        let Ok((_, agent, _, slot, _)) = agents.get(delivery.agent) else { continue };
        let memory = &memories.0[slot.0];
        global.merge(memory, dispatching.merge_confidence);
        global.reports.push(Report { agent: agent.id, step: clock.step, frame: delivery.frame.unwrap_or(memory.whole()) });
        delivered = true;
    }
    let Ok(mut mother) = mothers.single_mut() else { return };
    // What is attractive changes with a delivery; a frame a lost agent no longer claims is
    // looked at again now and then (the search walks the whole map).
    let look = delivered || clock.step.is_multiple_of(REVIEW_STEPS);
    let waiting = |s: AgentState, r: &Reporter| s == AgentState::Docked && r.awaiting_orders;
    if !dispatching.redispatch || !look || !agents.iter().any(|(_, _, s, _, r)| waiting(*s, r)) {
        return;
    }
    let mut claimed: Vec<Frame> = agents.iter().filter(|(_, _, s, _, _)| s.is_in_field()).filter_map(|(.., r)| r.claim).collect();
    let (w, h) = (field.map().width(), field.map().height());
    if delivered || topology.graph.node_count() == 0 {
        *topology = Topology::extract(w, h, |p| global.belief(p) == Some(true));
    }
    let entrance = field.map().entrance();
    for (entity, _, mut state, slot, mut reporter) in &mut agents {
        if !waiting(*state, &reporter) {
            continue;
        }
        let Some(target) = nearest_attractive(&global, entrance, &claimed) else { break };
        let frame = dispatching.frame.around(target, w, h);
        claimed.push(frame);
        global.target(target);
        memories.0[slot.0].load(|p| global.cell_for_memory(p));
        reporter.awaiting_orders = false;
        let route = topology.route(entrance, target).unwrap_or_default();
        orders.write(Orders { agent: entity, target, frame, route });
        *state = AgentState::WithMother;
        mother.again.push_back(entity);
    }
}

/// The attractive cell of the map nearest the entrance through known pathways, never a
/// target before and outside every frame claimed.
fn nearest_attractive(global: &GlobalMap, entrance: Pos, claimed: &[Frame]) -> Option<Pos> {
    let mut seen = std::collections::HashSet::from([entrance]);
    let mut queue = VecDeque::from([entrance]);
    while let Some(p) = queue.pop_front() {
        if global.is_attractive(p) && !global.targeted(p) && !claimed.iter().any(|&f| contains(f, p)) {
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

/// Whether agents of the run report to the mother (carry a [`Reporter`]).
pub fn team_reports(world: &World) -> bool {
    world.component_id::<Reporter>().is_some_and(|id| world.archetypes().iter().any(|a| !a.is_empty() && a.contains(id)))
}

/// What the team knows together, as the mother's eq 6.6 map: hers where her team reports to
/// her, else every memory of the run merged into a fresh one (`None` if nobody keeps one).
pub fn team_map(world: &World) -> Option<GlobalMap> {
    if team_reports(world) {
        return world.get_resource::<GlobalMap>().cloned();
    }
    let memories = world.get_resource::<Memories>()?;
    let first = memories.0.first()?;
    let confidence = world.get_resource::<Dispatching>().copied().unwrap_or_default().merge_confidence;
    let mut global = GlobalMap::default();
    global.reset(first.width(), first.height(), confidence);
    for memory in &memories.0 {
        global.merge(memory, confidence);
    }
    Some(global)
}
