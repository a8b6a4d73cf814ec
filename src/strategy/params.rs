//! Parameters of the strategies that the dissertation leaves open or that a researcher may
//! want to vary; each default is the reading recorded in `docs/interpretations.md`.

use rand::RngExt;
use serde::{Deserialize, Serialize};

use crate::agent::Moves;
use crate::brownian::{DELTA_T, Walk};
use crate::error::{Error, Result};
use crate::rng::SimRng;

/// How a strategy chooses among equally good moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum TieBreak {
    /// At random, from the agent's own stream.
    #[default]
    Random,
    /// The first in counter-clockwise order from east (Alg 2's literal `MIN > C` scan).
    ScanOrder,
}

impl TieBreak {
    /// Keeps a running choice among the best candidates seen so far: call with every
    /// candidate's score; the lowest wins. Returns whether `score` is now the choice.
    #[inline]
    pub fn offer(self, best: &mut Option<(f64, u32)>, score: f64, rng: &mut SimRng) -> bool {
        match best {
            Some((b, _)) if score > *b => false,
            Some((b, ties)) if score == *b => {
                *ties += 1;
                self == Self::Random && rng.random_range(0..*ties) == 0
            }
            _ => {
                *best = Some((score, 1));
                true
            }
        }
    }
}

/// How a Brownian walk picks the heading of a new segment (§3.1.3, Alg 4 line 9: "select a
/// free cell randomly, direction α"; §3.1.3: "Agent selects one of the sensor directions
/// randomly if it reads empty space").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum BrwTurn {
    /// Any open direction of the four, the way it came included: the text names no exception.
    #[default]
    Any,
    /// Any open direction but straight back the way it came, unless that is the only open
    /// one (a dead end): a walk that may not reverse would stand there for ever.
    NoReversal,
}

/// The unit of eq 3.1's segment length ω = |1/GRN × Δt| seconds (§3.1.3, Δt = 36 s), which
/// Alg 4 counts down by one each time step (line 6, "ω − −").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum BrwSegment {
    /// ω seconds make ω / Δt steps: Δt cancels, max(1, round(|1/Z|)) steps (SPEC §3).
    #[default]
    Steps,
    /// Alg 4's count taken at its word: the number ω = |Δt/Z| (in seconds) is decremented
    /// once per step, so a segment makes max(1, round(36 / |Z|)) steps, still capped at the
    /// field's larger side. (Converting the seconds back to steps is `Steps`.)
    Seconds,
}

/// Which frontier a frontier explorer heads for (§5.2, Basic Frontier-based: "frontiers are
/// detected … It marks them as its goal cells, and attempt to find them as fast as possible
/// … the shortest obstacle-free path to the cell containing the goal location. Among multi
/// goal cells one will be selected randomly").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum FrontierGoal {
    /// The nearest by a shortest path, one at random among equals (Yamauchi 1997).
    #[default]
    Nearest,
    /// One of all the goal cells its memory can reach, uniformly at random, kept until it is
    /// resolved or given up ("among multi goal cells one will be selected randomly").
    Random,
}

/// When DAEA leaves its reward mode for its frontier mode (§5.2, eq 5.2, Alg 6 lines 7–13).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum DaeaSecondMode {
    /// SPEC §6: when no neighbour would improve U (none is unvisited) or every neighbour's
    /// reward is −1; back to reward mode as soon as an unvisited neighbour appears.
    #[default]
    NoGain,
    /// §5.2 at its word: only "when all eligible cells around the agent have R = −1"
    /// (Alg 6 line 7, "if R ≠ −1 … else"); otherwise the best reward, a visited cell too.
    Penalised,
    /// eq 5.2's scalar condition, "a* = max E[R(s)] if R ≠ −1; a* = max Nr otherwise", with R
    /// the reward the agent earned for its latest step (§5.1: "reward after each time step";
    /// §5.2: "follows frontier-based algorithm till R ≠ −1").
    OwnReward,
}

/// What EDAEA does when no short action sequence reaches new ground (§5.4.4: "ANT algorithm
/// can help this technique to deal with its positional uncertainty and complete its
/// exploration").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum EdaeaFallback {
    /// DAEA's own second mode: the shortest way to a cell left to resolve (§5.2; which one,
    /// by `FrontierGoal`), given up after `frontier_timeout`; nothing left: done.
    #[default]
    Frontier,
    /// ANT's rule: the least-visited free neighbour of its memory (§3.3, Alg 2). It has no
    /// end of its own (§7.1): the agent is done only when its memory is complete.
    Ant,
}

/// Strategy parameters of a run.
#[derive(bevy::prelude::Resource, Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StrategyParams {
    /// 8 (default, §3.3 ANT) or 4: the moves of ANT, Oracle, Frontier, Hybrid B&M's ANT
    /// fallback and the walk home. TREE and Brick & Mortar always move in 4, EANT in 8.
    pub neighbourhood: u8,
    /// Allow diagonal moves past a blocked orthogonal cell (SPEC §2: no).
    pub corner_cutting: bool,
    pub ties: TieBreak,
    /// Steps an agent waits for a teammate in its way before stepping aside at random.
    pub patience: u32,
    /// Frontier: steps without getting closer before a frontier is given up (§5.2).
    pub frontier_timeout: u32,
    /// EANT: NP, the steps it follows its default angle before weighting segments (Alg 9's
    /// PRE_DEFINED_STEPS).
    pub eant_scatter_steps: u32,
    /// EANT: λ of the EWMA (eq 7.2, Alg 9: 0.7).
    pub eant_lambda: f64,
    /// A memory-based agent whose strategy is done walks home to the mother and docks (§5.5);
    /// otherwise it stays where it is.
    pub return_home: bool,
    /// n of eq 5.1: the visits a cell may have before a move onto it earns −1 (§4.3.2: 7).
    pub revisit_limit: u32,
    /// P of eq 4.9: the probability that a cell is revisited (§4.3.2: P̄ = 0.83).
    pub revisit_probability: f64,
    /// γ of EDAEA's discounted expected reward (§5.4.2: 0.95).
    pub discount: f64,
    /// T of EDAEA's transition model: the probability of landing on each of the two cells
    /// beside the intended one, when free (§5.4: 0.15; the intended cell gets the rest).
    pub transition_side: f64,
    /// EDAEA's belief points, the cells of its localisation window around it: 24, 48 or 80
    /// (a 5×5, 7×7 or 9×9 window; §5.4.2 uses 48).
    pub edaea_points: u32,
    /// EDAEA's action sequences in information mode: 2, 3 or 4 actions (§5.4.2: 4).
    pub edaea_actions: u32,
    /// EDAEA's observation model: the likelihood that a sensed cell disagrees with memory at
    /// the true pose (a wrong memory or a mis-sensed cell); 0 < ε < 0.5.
    pub edaea_mismatch: f64,
    /// The belief with which an EDAEA agent whose moves slip must stand on its believed cell
    /// (and sense what its memory records around it) for the arrival to count as a visit
    /// (§5.4: Cr and Nr are weighted by the probability of standing there; see
    /// `strategy::edaea`'s confirmed visits). 1 confirms only a certain belief.
    pub edaea_confirm: f64,
    /// The Brownian walk's new heading (BRW, EANT's scatter phase).
    pub brw_turn: BrwTurn,
    /// The unit of eq 3.1's ω (BRW, EANT's scatter phase).
    pub brw_segment: BrwSegment,
    /// Frontier's goal, and DAEA's and EDAEA's in their frontier mode.
    pub frontier_goal: FrontierGoal,
    /// DAEA's trigger of its frontier mode.
    pub daea_second_mode: DaeaSecondMode,
    /// EDAEA's fallback when no sequence reaches new ground.
    pub edaea_fallback: EdaeaFallback,
    /// TeSLiSMA's chain, Fillers and mother (Ch 6).
    pub teslisma: super::teslisma::TeslismaParams,
}

impl Default for StrategyParams {
    fn default() -> Self {
        Self {
            neighbourhood: 8,
            corner_cutting: false,
            ties: TieBreak::Random,
            patience: 3,
            frontier_timeout: 20,
            eant_scatter_steps: 20,
            eant_lambda: 0.7,
            return_home: true,
            revisit_limit: 7,
            revisit_probability: 0.83,
            discount: 0.95,
            transition_side: 0.15,
            edaea_points: 48,
            edaea_actions: 4,
            edaea_mismatch: 0.05,
            edaea_confirm: 0.9,
            brw_turn: BrwTurn::Any,
            brw_segment: BrwSegment::Steps,
            frontier_goal: FrontierGoal::Nearest,
            daea_second_mode: DaeaSecondMode::NoGain,
            edaea_fallback: EdaeaFallback::Frontier,
            teslisma: Default::default(),
        }
    }
}

impl StrategyParams {
    /// The effectiveness of coverage and reward of eq 4.9 and 5.1 with this run's n and P.
    pub fn effectiveness(&self) -> crate::performance::Effectiveness {
        crate::performance::Effectiveness { p: self.revisit_probability, n: self.revisit_limit as f64 }
    }

    /// The radius of EDAEA's belief window: 2, 3 or 4 for 24, 48 or 80 points.
    pub fn edaea_radius(&self) -> i32 {
        match self.edaea_points {
            24 => 2,
            48 => 3,
            _ => 4,
        }
    }

    /// The Brownian walk of BRW and of EANT's scatter phase on a field whose larger side is
    /// `cap`.
    pub fn walk(&self, cap: u32) -> Walk {
        let scale = match self.brw_segment {
            BrwSegment::Steps => 1.0,
            BrwSegment::Seconds => DELTA_T,
        };
        Walk { cap, reverse: self.brw_turn == BrwTurn::Any, scale }
    }

    pub fn moves(&self) -> Moves {
        Moves { eight: self.neighbourhood == 8, corner_cutting: self.corner_cutting }
    }

    pub fn validate(&self) -> Result<()> {
        if !matches!(self.neighbourhood, 4 | 8) {
            return Err(Error::input(format!("params: neighbourhood {} must be 4 or 8", self.neighbourhood)));
        }
        if !(self.eant_lambda > 0.0 && self.eant_lambda <= 1.0) {
            return Err(Error::input(format!("params: eant_lambda {} must be in (0, 1]", self.eant_lambda)));
        }
        if !(0.0..1.0).contains(&self.revisit_probability) {
            return Err(Error::input(format!("params: revisit_probability {} must be in [0, 1)", self.revisit_probability)));
        }
        if !(0.0..1.0).contains(&self.discount) {
            return Err(Error::input(format!("params: discount {} must be in [0, 1)", self.discount)));
        }
        if !(0.0..=0.5).contains(&self.transition_side) {
            return Err(Error::input(format!("params: transition_side {} must be in [0, 0.5]", self.transition_side)));
        }
        if !matches!(self.edaea_points, 24 | 48 | 80) {
            return Err(Error::input(format!("params: edaea_points {} must be 24, 48 or 80", self.edaea_points)));
        }
        if !(2..=4).contains(&self.edaea_actions) {
            return Err(Error::input(format!("params: edaea_actions {} must be 2, 3 or 4", self.edaea_actions)));
        }
        if !(self.edaea_mismatch > 0.0 && self.edaea_mismatch < 0.5) {
            return Err(Error::input(format!("params: edaea_mismatch {} must be in (0, 0.5)", self.edaea_mismatch)));
        }
        if !(self.edaea_confirm > 0.0 && self.edaea_confirm <= 1.0) {
            return Err(Error::input(format!("params: edaea_confirm {} must be in (0, 1]", self.edaea_confirm)));
        }
        if self.frontier_timeout == 0 {
            return Err(Error::input("params: frontier_timeout must be at least 1"));
        }
        self.teslisma.validate()
    }
}
