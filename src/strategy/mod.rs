//! Exploration strategies (SPEC §6), one plugin each, adding its components and its systems
//! in [`crate::sim::StepSet::Decide`]. Agents of different strategies can share a run.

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
pub mod teslisma;
pub mod tree;

use std::fmt;
use std::str::FromStr;

use bevy::prelude::*;
use serde::{Deserialize, Serialize};

pub use params::{StrategyParams, TieBreak};

use rand::RngExt;

use bevy::ecs::query::QueryData;

use crate::agent::{Agent, AgentRng, AgentState, BelievedPose, Intent, Moves, Pose, StepsTaken, Waiting, Window};
use crate::field::NEIGHBOURS_8;
use crate::memory::{Memories, MemoryGrid, MemorySlot};
use crate::error::Error;
use crate::rng::SimRng;
use crate::memory::{Marks, Recall, Slip, slot_for};
use crate::sim::{RunConfig, SimStep, StepSet};

/// The strategies of `algorithms` (all of them for `None`), and the walk home.
pub(crate) fn plugin(app: &mut App, algorithms: Option<&[Algorithm]>) {
    let has = |a: Algorithm| algorithms.is_none_or(|list| list.contains(&a));
    // Each strategy decides for its own agents only, so their order does not matter; fixing
    // it keeps the ambiguity check meaningful for everything else they touch.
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
            Decider::Home,
        )
            .chain()
            .in_set(StepSet::Decide),
    );
    if has(Algorithm::Brw) {
        app.add_plugins(brw::plugin);
    }
    if has(Algorithm::Ant) {
        app.add_plugins(ant::plugin);
    }
    if has(Algorithm::Tree) {
        app.add_plugins(tree::plugin);
    }
    if has(Algorithm::Oracle) {
        app.add_plugins(oracle::plugin);
    }
    if has(Algorithm::BrickMortar) || has(Algorithm::HybridBrickMortar) {
        app.add_plugins(brick_mortar::plugin);
    }
    if has(Algorithm::Frontier) {
        app.add_plugins(frontier::plugin);
    }
    if has(Algorithm::Daea) {
        app.add_plugins(daea::plugin);
    }
    // TeSLiSMA's Fillers explore with EDAEA.
    if has(Algorithm::Edaea) || has(Algorithm::Teslisma) {
        app.add_plugins(edaea::plugin);
    }
    if has(Algorithm::Teslisma) {
        app.add_plugins(teslisma::plugin);
    }
    if has(Algorithm::Eant) {
        app.add_plugins(eant::plugin);
    }
    if Algorithm::ALL.into_iter().any(|a| has(a) && a.uses_memory()) {
        app.add_plugins(home::plugin);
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
    /// Agents whose strategy is done walk home (§5.5).
    Home,
}

/// The strategies usar runs. In scenario files they are written as here (`BrickMortar`); on
/// the command line in kebab case (`brick-mortar`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Algorithm {
    /// Brownian random walk, §3.1.3, Alg 4.
    Brw,
    /// Least-visited neighbour, §3.3, Alg 2.
    Ant,
    /// On-line spanning-tree coverage, §3.3, Alg 3.
    Tree,
    /// Knows the map and the victims: the shortest path, §3.3.
    Oracle,
    /// Brick & Mortar, §5.3, Alg 7.
    BrickMortar,
    /// Brick & Mortar falling back to ANT when trapped, §2.3.1, §5.4.4.
    HybridBrickMortar,
    /// Frontier-based exploration (Yamauchi), §5.2.
    Frontier,
    /// Directed Ahead Exploration Agent: reward by effectiveness of coverage, §5.1–5.2, Alg 6.
    Daea,
    /// Extended DAEA: Bayes belief over its pose and a dual-mode controller, §5.4, Alg 8.
    Edaea,
    /// Extended ANT, §7.1, Alg 9.
    Eant,
    /// The self-organised chain team with its mother, Ch 6, App E, Alg 10–18.
    Teslisma,
}

impl Algorithm {
    pub const ALL: [Algorithm; 11] = [
        Algorithm::Brw,
        Algorithm::Ant,
        Algorithm::Tree,
        Algorithm::Oracle,
        Algorithm::BrickMortar,
        Algorithm::HybridBrickMortar,
        Algorithm::Frontier,
        Algorithm::Daea,
        Algorithm::Edaea,
        Algorithm::Eant,
        Algorithm::Teslisma,
    ];

    /// The command-line name (SPEC §10).
    pub fn name(self) -> &'static str {
        match self {
            Self::Brw => "brw",
            Self::Ant => "ant",
            Self::Tree => "tree",
            Self::Oracle => "oracle",
            Self::BrickMortar => "brick-mortar",
            Self::HybridBrickMortar => "hybrid-brick-mortar",
            Self::Frontier => "frontier",
            Self::Daea => "daea",
            Self::Edaea => "edaea",
            Self::Eant => "eant",
            Self::Teslisma => "teslisma",
        }
    }

    /// Keeps an occupancy grid memory, and so is subject to the error models (SPEC §5).
    pub fn uses_memory(self) -> bool {
        !matches!(self, Self::Brw | Self::Oracle)
    }
}

impl fmt::Display for Algorithm {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Algorithm {
    type Err = Error;

    fn from_str(s: &str) -> Result<Self, Error> {
        Self::ALL.into_iter().find(|a| a.name() == s).ok_or_else(|| {
            let names: Vec<_> = Self::ALL.iter().map(|a| a.name()).collect();
            Error::input(format!("unknown algorithm '{s}' (available: {})", names.join(", ")))
        })
    }
}

/// Gives a newly boarded agent its strategy's components, and a memory-based one its memory
/// and the error models of the run.
pub(crate) fn equip(algorithm: Algorithm, id: u16, config: &RunConfig, agent: &mut EntityCommands) {
    match algorithm {
        Algorithm::Brw => agent.insert(brw::BrownianWalk::default()),
        Algorithm::Ant => agent.insert(ant::Ant),
        Algorithm::Tree => agent.insert(tree::Tree::default()),
        Algorithm::Oracle => agent.insert(oracle::Oracle),
        Algorithm::BrickMortar => agent.insert(brick_mortar::BrickMortar::default()),
        Algorithm::HybridBrickMortar => agent.insert(brick_mortar::BrickMortar { hybrid: true, ..default() }),
        Algorithm::Frontier => agent.insert(frontier::Frontier::default()),
        Algorithm::Daea => agent.insert(daea::Daea::default()),
        Algorithm::Edaea => agent.insert(edaea::Edaea::default()),
        Algorithm::Eant => agent.insert(eant::Eant::new(id)),
        Algorithm::Teslisma => agent.insert((teslisma::Teslisma::default(), edaea::Edaea::paused())),
    };
    if algorithm.uses_memory() {
        agent.insert((slot_for(config.memory, id), Recall::default(), Marks::default()));
        if let Some(p) = config.errors.slip {
            agent.insert(Slip::new(p));
        }
    }
}

/// What an agent does when its strategy has nothing left to do: walk home if it has a memory
/// to find the way with (and the run asks for it), else stop where it is.
pub(crate) fn done(state: &mut AgentState, params: &StrategyParams, has_memory: bool) {
    *state = if has_memory && params.return_home { AgentState::Returning } else { AgentState::Finished };
}

/// What every memory-based strategy reads and writes of each of its agents.
#[derive(QueryData)]
#[query_data(mutable)]
pub(crate) struct Explorer {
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
