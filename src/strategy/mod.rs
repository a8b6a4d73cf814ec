//! Exploration strategies (SPEC §6), one plugin each, adding its components and its systems
//! in [`crate::schedule::StepSet::Decide`]; the [`registry`] names them and lets strategies
//! from outside the crate join. Agents of different strategies can share a run.

pub mod ant;
pub mod brick_mortar;
pub mod brw;
pub mod daea;
pub mod eant;
pub mod edaea;
pub mod frontier;
mod home;
pub mod oracle;
mod params;
mod parts;
pub mod registry;
pub mod teslisma;
pub mod tree;

use bevy::prelude::*;

pub use params::Sections;
pub use params::{
    BmLoopDetection, BmMarking, BrwSegment, BrwTurn, DaeaSecondMode, EdaeaFallback, EdaeaHorizon, EdaeaObservation, EdaeaRewardGate,
    EdaeaSequenceEnd, FrontierGoal, HybridFallback, StrategyParams, TieBreak,
};
pub use params::{EantScatter, EantWeights, TreeRandomStep};
pub use parts::{OutcomeColumn, ParamsSection, Section, SectionValue, StrategyOverlay};
pub use registry::{Algorithm, Strategy, add_once, register};

use rand::RngExt;

use bevy::ecs::query::QueryData;

use crate::agent::{Agent, AgentRng, AgentState, BelievedPose, Intent, Moves, Pose, Slip, StepsTaken, Waiting, Window};
use crate::field::NEIGHBOURS_8;
use crate::memory::{ErrorModels, Memories, MemoryGrid, MemoryMode, MemorySlot};
use crate::memory::{Marks, Recall, slot_for};
use crate::rng::SimRng;
use crate::schedule::{BoardSet, SimReset, SimStep, StepSet};

/// The strategies of a run's team (or every registered one, for the app), equipping the
/// agents the mother boards, and the walk home.
#[derive(Debug, Clone, Default)]
pub struct StrategiesPlugin {
    pub algorithms: Vec<Algorithm>,
}

impl Plugin for StrategiesPlugin {
    fn build(&self, app: &mut App) {
        // Each strategy decides for its own agents only, so their order does not matter;
        // fixing it keeps the ambiguity check meaningful for everything else they touch.
        app.configure_sets(
            SimStep,
            (
                Decider::Brw,
                Decider::Ant,
                Decider::Tree,
                Decider::Oracle,
                Decider::BrickMortar,
                Decider::Frontier,
                Decider::Daea,
                Decider::Teslisma,
                Decider::Edaea,
                Decider::Eant,
                Decider::Other,
                Decider::Home,
            )
                .chain()
                .in_set(StepSet::Decide),
        );
        for a in &self.algorithms {
            a.strategy().build(app);
        }
        if self.algorithms.iter().any(|a| a.uses_memory()) {
            app.add_plugins(home::plugin);
        }
        app.add_systems(SimReset, equip.in_set(BoardSet::Equip));
    }
}

/// The order of the strategies' decisions inside [`StepSet::Decide`].
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Decider {
    Brw,
    Ant,
    Tree,
    Oracle,
    BrickMortar,
    Frontier,
    Daea,
    /// Before EDAEA: it decides whether its agents fill (with EDAEA) or act in the chain.
    Teslisma,
    Edaea,
    Eant,
    /// Strategies registered from outside the crate.
    Other,
    /// Agents whose strategy is done walk home (§5.5).
    Home,
}

/// The run's team in release order: agent id = position.
#[derive(Resource, Debug, Clone, Default, PartialEq, Eq)]
pub struct Team(pub Vec<Algorithm>);

/// Gives each agent the mother has boarded its strategy's components, and a memory-based one
/// its memory slot and the error models of the run.
fn equip(
    mut commands: Commands,
    team: Res<Team>,
    memory: Res<MemoryMode>,
    errors: Res<ErrorModels>,
    params: Res<StrategyParams>,
    agents: Query<(Entity, &Agent), Added<Agent>>,
) {
    for (entity, agent) in &agents {
        let algorithm = team.0[agent.id as usize];
        let mut e = commands.entity(entity);
        algorithm.strategy().equip(agent.id, &mut e);
        if algorithm.uses_memory() {
            e.insert((slot_for(*memory, agent.id), Recall::default(), Marks::default()));
            if let Some(p) = errors.slip {
                e.insert(Slip::new(p, params.corner_cutting));
            }
        }
    }
}

/// What an agent does when its strategy has nothing left to do: walk home if it has a memory
/// to find the way with (and the run asks for it), else stop where it is.
pub fn done(state: &mut AgentState, params: &StrategyParams, has_memory: bool) {
    *state = if has_memory && params.return_home { AgentState::Returning } else { AgentState::Finished };
}

/// What every memory-based strategy reads and writes of each of its agents (a strategy from
/// outside the crate queries it too).
#[derive(QueryData)]
#[query_data(mutable)]
pub struct Explorer {
    pub agent: &'static Agent,
    pub pose: &'static Pose,
    pub believed: &'static BelievedPose,
    pub window: &'static Window,
    pub slot: &'static MemorySlot,
    pub steps: &'static StepsTaken,
    pub state: &'static mut AgentState,
    pub intent: &'static mut Intent,
    pub waiting: &'static mut Waiting,
    pub rng: &'static mut AgentRng,
}

impl ExplorerItem<'_, '_> {
    /// Deciding this step: in the field and not done.
    pub fn is_active(&self) -> bool {
        *self.state == AgentState::Active
    }

    /// Heads in direction `k` by the [`Traffic`] rules (giving way to a cell `aside` allows)
    /// and sets the intent; returns the direction it will move in, if any.
    pub fn head(&mut self, k: usize, moves: Moves, params: &StrategyParams, aside: impl Fn(usize) -> bool) -> Option<usize> {
        let moved = Traffic::new(self.agent.id, params).step(k, self.window, moves, &mut self.waiting, &mut self.rng.rng, aside);
        self.intent.0 = moved.map(|m| self.pose.0 + NEIGHBOURS_8[m]);
        moved
    }

    /// Starts a memory-guided decision: clears the intent and gives the agent's memory, or
    /// `None` if the agent is not deciding this step or its memory is complete (it is then
    /// done, §5.5).
    pub fn begin<'m>(&mut self, memories: &'m Memories, params: &StrategyParams) -> Option<&'m MemoryGrid> {
        if !self.is_active() {
            return None;
        }
        self.intent.0 = None;
        let memory = &memories.0[self.slot.0];
        if memory.is_complete() {
            self.done(params);
            return None;
        }
        Some(memory)
    }

    /// The strategy has nothing left to do.
    pub fn done(&mut self, params: &StrategyParams) {
        self.intent.0 = None;
        done(&mut self.state, params, true);
    }
}

/// How an agent moves among teammates: the right of way goes to the lower id, and a
/// blocked agent waits only so long.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Traffic {
    pub id: u16,
    pub patience: u32,
}

impl Traffic {
    fn new(id: u16, params: &StrategyParams) -> Self {
        Self { id, patience: params.patience }
    }

    /// Takes direction `k` if the window shows it open. If a teammate stands there, the
    /// agent gives way at once to a lower id and otherwise waits; after `patience` steps it
    /// gives way too, with probability ½ each further step (the coin keeps neighbours from
    /// stepping aside and back in lockstep). Giving way is a step to a random open cell that
    /// `aside` allows, and then up to `patience` more steps on in the same direction where
    /// it is open: backing off far enough lets opposing traffic through a corridor. A cell
    /// the window shows closed although memory said otherwise (the pose is wrong) is waited
    /// on: this step's sensing corrects the memory for the next decision. Returns the
    /// direction moved.
    pub fn step(
        self,
        k: usize,
        window: &Window,
        moves: Moves,
        waiting: &mut Waiting,
        rng: &mut SimRng,
        aside: impl Fn(usize) -> bool,
    ) -> Option<usize> {
        if waiting.backoff > 0 {
            waiting.backoff -= 1;
            if moves.can_move(window, waiting.heading) && aside(waiting.heading) {
                return Some(waiting.heading);
            }
            waiting.backoff = 0;
        }
        if moves.can_move(window, k) {
            waiting.blocked = 0;
            return Some(k);
        }
        let other = window.0[k].agent_id()?;
        waiting.blocked += 1;
        let give_way = other < self.id || (waiting.blocked > self.patience && rng.random::<bool>());
        if !give_way {
            return None;
        }
        waiting.blocked = 0;
        let aside = random_open(window, moves, rng, aside)?;
        waiting.heading = aside;
        waiting.backoff = rng.random_range(0..=self.patience);
        Some(aside)
    }
}

/// A random direction the window shows open and `allowed` accepts, if any.
pub(crate) fn random_open(window: &Window, moves: Moves, rng: &mut SimRng, allowed: impl Fn(usize) -> bool) -> Option<usize> {
    let ok = |k: &usize| moves.can_move(window, *k) && allowed(*k);
    let open = moves.directions().filter(ok).count() as u32;
    if open == 0 {
        return None;
    }
    let pick = rng.random_range(0..open) as usize;
    moves.directions().filter(ok).nth(pick)
}
