//! Parameters of the strategies that the dissertation leaves open or that a researcher may
//! want to vary; each default is the reading recorded in `docs/interpretations.md`.

use rand::RngExt;
use serde::de::value::MapAccessDeserializer;
use serde::de::{DeserializeSeed, IntoDeserializer, MapAccess, Visitor};
use serde::{Deserialize, Serialize};

use super::parts::SectionValue;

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

/// What TREE does back at its parent with no unvisited neighbour (§3.3, Alg 3 lines 14–29).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum TreeRandomStep {
    /// Alg 3 line 22: a step to a random free neighbour, which becomes the parent cell where
    /// the scan is repeated (§3.3: "If the parent cell did not scan any new cell, it selects
    /// a random free cell around it"). The parent is the cell one step back from the dead end:
    /// §3.3's "it returns to its parent and rechecks the neighbours" wins over line 1's
    /// `parent_cell: (0, 0)`, which would send it back to the start unscanned. The stack never
    /// empties, so the agent is done when its memory is complete.
    #[default]
    RandomStep,
    /// A strict depth-first search, backing along the stack until it is
    /// empty, the agent back at the start (Gabriely & Rimon's spanning tree).
    Strict,
}

/// How EANT ranks its free segments after scattering (§7.1, Alg 9 lines 4–35, eq 7.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum EantWeights {
    /// Alg 9 and §7.1 at their word: "it selects among the free segments the one with minimum
    /// weight", the weight of eq 7.4 alone. The segment opposite the default angle carries NP
    /// (W_o): eq 7.3, eq 7.4 and §7.1's "prevents the agent from moving in the opposite
    /// direction" all say so, and they win over Alg 9 lines 11 and 18, which swap the labels
    /// W_o and W_s. The minimum is taken over the free segments: Alg 9 line 1's W_min = 1
    /// would leave an agent whose only way out weighs more than 1 standing for ever.
    #[default]
    WeightsAlone,
    /// ANT's least-visited free neighbour first, the weight ordering
    /// equally visited segments ("differs from the ANT algorithm by using a weight factor").
    VisitsThenWeights,
}

/// How EANT scatters along its default angle (§7.1, Alg 9 lines 36–38, Alg 4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum EantScatter {
    /// Alg 9 line 37 with Alg 4: θ = angle_p for the scatter's ω = NP × 36 s, i.e. NP steps
    /// (§7.1: "follows the default angle … for a number of predefined steps"; Table 7.1: NP,
    /// the "number of steps that agent follows angle_p"). At an obstacle Alg 4 lines 8–10
    /// pick a random free cell of the four; no ω of eq 3.1 is drawn there, for the
    /// next step starts from angle_p again (§7.1: "Once the obstacle has been avoided it
    /// continues to follow the default angle"). Every step of the phase counts: counting only
    /// the steps along angle_p would leave an agent whose angle never opens (NE in a 1-wide
    /// corridor) scattering for ever, which "until it reaches the pre-define step limit"
    /// does not allow for.
    #[default]
    DefaultAngle,
    /// NP steps, the default angle whenever open and Brownian
    /// segments of eq 3.1 round obstacles (§7.1: "it tries to avoid it by using the BRW
    /// algorithm").
    Brownian,
}

/// Which frontier a frontier explorer heads for (§5.2, Basic Frontier-based: "frontiers are
/// detected … It marks them as its goal cells, and attempt to find them as fast as possible
/// … the shortest obstacle-free path to the cell containing the goal location. Among multi
/// goal cells one will be selected randomly").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum FrontierGoal {
    /// The nearest by a shortest path, one at random among equals (Yamauchi 1997).
    Nearest,
    /// One of all the goal cells its memory can reach, uniformly at random, kept until it is
    /// resolved or given up ("among multi goal cells one will be selected randomly"): the
    /// text's letter.
    #[default]
    Random,
}

/// When DAEA leaves its reward mode for its frontier mode (§5.2, eq 5.2, Alg 6 lines 7–13).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum DaeaSecondMode {
    /// The default, §5.2 at its word (SPEC §6): only "when all eligible cells around the
    /// agent have R = −1, the agent moves to a boundary" (l.1317; Alg 6 line 7, "if R ≠ −1 …
    /// else"); otherwise the best reward, a visited cell too.
    #[default]
    Penalised,
    /// Also when no neighbour would improve U (none is unvisited);
    /// back to reward mode as soon as an unvisited neighbour appears.
    NoGain,
    /// eq 5.2's scalar condition, "a* = max E[R(s)] if R ≠ −1; a* = max Nr otherwise", with R
    /// the reward the agent earned for its latest step (§5.1: "we apply a reward function
    /// (equ: 5.1) after each time step"; §5.2: "follows frontier-based algorithm till
    /// R ≠ −1").
    OwnReward,
    /// Alg 6 at its word: when every neighbour's reward is −1 (line 7), a step to the
    /// neighbour of largest P^Cr (line 13; P < 1, so the least revisited), one at random
    /// among equals (lines 14–15). The listing has no frontier mode: the agent is done only
    /// when its memory is complete (lines 23–24).
    MaxPcr,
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

/// When EDAEA's controller takes its reward mode (§5.4.2, eq 5.6, eq 5.9).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum EdaeaRewardGate {
    /// The default, Λ ≤ n′ alone: "All the cells with values of Λ ≤ n′ are categorised as a
    /// valid evidence" (§5.4.2), "a* = argmax\[V(s′)\], if Λ ≤ n′" (eq 5.9), and §5.4.4's
    /// "lower than a predefined threshold (Λ ≤ n′) it selects an action with the highest
    /// expected reward". Alg 8 line 8 writes "Λ ≤ n"; the three lines that define the
    /// threshold say n′ = n × T, and they win: line 8 is their shorthand. The unbounded V
    /// (`EdaeaHorizon::Unbounded`) pulls the agent to new ground however far, so the gate
    /// needs nothing more. (Under the two-step V it walks covered ground: 9 of 24 ten-agent
    /// TeSLiSMA teams on 50×50 fields were still going at 50 000 steps.)
    #[default]
    Lambda,
    /// Λ ≤ n′ and the action leads onto a new cell (it improves U, as in
    /// DAEA's reward mode, §5.2) — the stand-in for the unbounded horizon's pull to new
    /// ground while usar's V had two steps.
    LambdaAndNewGround,
}

/// How far EDAEA's V looks (§5.4.2: "V = E\[Σ_{t=1}^∞ γ^t R_t\], where γ is set to 0.95";
/// Alg 8 line 5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum EdaeaHorizon {
    /// The text's unbounded sum: the reward of eq 5.1 on landing, and the discounted gain of
    /// the nearest new ground the agent's memory can reach from there, however far
    /// (`strategy::edaea::value`).
    #[default]
    Unbounded,
    /// The reward on landing plus γ times the best reward one move further.
    TwoStep,
}

/// EDAEA's observation model O(s′, a, z) in eq 5.5 (§5.4, §5.4.3, Alg 8 line 2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum EdaeaObservation {
    /// The text's: "the IR sensor inputs are perfect … O(s′, a, z) = 1" (§5.4), and Alg 8
    /// line 2 sets "O = 1 … b0 = 1" at every step, so eq 5.5 is the transition alone from a
    /// certain prior: Bel(s′) = T(s′, a, s), as §5.4.3 says ("Since we assume that the
    /// observation is complete … Bel(s_t) ≈ T(s′, a, s)"). The believed pose is dead
    /// reckoning's, every arrival is booked where it names (Alg 8 lines 19–23), and only Cr
    /// and Nr carry the transition's uncertainty (§5.4).
    #[default]
    Perfect,
    /// The belief carries over from step to step, and the sensed
    /// window is compared with memory around every candidate cell, each disagreement a
    /// factor `edaea_mismatch`; the pose moves where the window contradicts memory, and a
    /// slipping agent books only the visits its belief confirms.
    WindowAgainstMemory,
}

/// Where an action sequence of EDAEA's information mode ends (§5.4.2–5.4.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum EdaeaSequenceEnd {
    /// On its fixed end point: a sequence of `edaea_actions` moves ends on the ring of cells
    /// that far from the agent ("our endpoints are … {s9, s10, …, s24}", the 16 cells two
    /// away, for sequences of 2; §5.4.2 pairs 2, 3, 4 actions with 24, 48, 80 points, the
    /// squares of side 5, 7, 9), and H sums every cell it passes, the end point included
    /// (§5.4.3: H(T_s1, T_s21)). §5.4.2's "48 belief points, with a sequence of 4 actions"
    /// breaks that pairing; the ring is the sequence's own (4 away), since §5.4.3 defines
    /// the end points as where "the available sequence of actions" reach, and every one of
    /// its sequences steps outward on each move.
    #[default]
    FixedEndpoints,
    /// On the first new cell a sequence reaches, or unsuccessfully after
    /// `edaea_actions` moves.
    FirstNewCell,
}

/// How Brick & Mortar finds its way on when no unexplored cell is next to it (§5.3; Ferranti,
/// Trigoni & Levene 2007, "navigation" and "loop detection").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum BmLoopDetection {
    /// The paper's: a step to an explored neighbour; the tags it leaves (its heading, in its
    /// own memory: §5.3 "non intelligent environment", "no interaction among the agents")
    /// tell it when it has come round a loop, which it then controls, closes and cleans.
    /// It does not always stop: on about half of the error-free 30×30 test fields it walks
    /// its explored cells until the step limit.
    Tags,
    /// SPEC §6's stand-in, and the default SPEC fixes: a shortest path through explored
    /// cells of its memory to the nearest unexplored cell.
    #[default]
    MemoryWalk,
}

/// When Brick & Mortar marks the cell it stands on visited (§5.3, Alg 7 lines 2–15).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum BmMarking {
    /// Alg 7 at its word: moving east or north, if the cell's south and west sides are walls
    /// (rubble or virtual walls); moving west or south, if its north and east sides are.
    /// The listing, which §5.3's prose contradicts (it states the connectivity rule and an
    /// example matching neither).
    TwoWalls,
    /// §5.3's "main rule" and Ferranti's, and the default SPEC §6 fixes ("mark the current
    /// cell visited … unless that disconnects its accessible neighbours"): unless that would
    /// disconnect the accessible cells around it (their 8-ring), the rule `can_brick`.
    #[default]
    Connectivity,
}

/// When Hybrid B&M walks by ANT counting (§2.3.1, §5.4.4, §8.1.2; Ferranti et al. 2008).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum HybridFallback {
    /// At once whenever its virtual walls leave it no accessible 4-neighbour (§2.3.1 "rescue
    /// an agent from trapping", §5.4.4 "acts as an ANT agent to keep off from being
    /// trapped"), and whenever B&M finds no way on; back to B&M as soon as B&M finds one,
    /// looking every step; it ends when its memory is complete (§8.1.2).
    #[default]
    WhenTrapped,
    /// Only once B&M finds no way on, until its memory is complete; looking for a way back
    /// every 16 steps or as soon as an unexplored cell is next to it.
    WhenDone,
}

/// Strategy parameters of a run: the built-in strategies' (a scenario's `params`, key by key),
/// and the sections of strategies from outside the crate (`params: (their_key: (…))`).
#[derive(bevy::prelude::Resource, Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(remote = "Self", default, deny_unknown_fields)]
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
    /// TREE back at its parent with nothing unvisited: a random step (Alg 3) or on back.
    pub tree_random_step: TreeRandomStep,
    /// EANT's ranking of its free segments (Alg 9).
    pub eant_weights: EantWeights,
    /// EANT's scatter along its default angle (Alg 9, Alg 4).
    pub eant_scatter: EantScatter,
    /// Frontier's goal, and DAEA's and EDAEA's in their frontier mode.
    pub frontier_goal: FrontierGoal,
    /// DAEA's trigger of its frontier mode.
    pub daea_second_mode: DaeaSecondMode,
    /// EDAEA's fallback when no sequence reaches new ground.
    pub edaea_fallback: EdaeaFallback,
    /// Brick & Mortar's way on past explored cells.
    pub bm_loop_detection: BmLoopDetection,
    /// Brick & Mortar's marking rule.
    pub bm_marking: BmMarking,
    /// Hybrid B&M's switch to ANT counting.
    pub hybrid_fallback: HybridFallback,
    /// EDAEA's gate of its reward mode (eq 5.9).
    pub edaea_reward_gate: EdaeaRewardGate,
    /// Where EDAEA's information-mode sequences end (§5.4.3).
    pub edaea_sequence_end: EdaeaSequenceEnd,
    /// How far EDAEA's V of eq 5.9 looks.
    pub edaea_horizon: EdaeaHorizon,
    /// EDAEA's O of eq 5.5.
    pub edaea_observation: EdaeaObservation,
    /// TeSLiSMA's chain, Fillers and mother (Ch 6).
    pub teslisma: super::teslisma::TeslismaParams,
    /// The sections of the registered strategies that own one ([`super::ParamsSection`]).
    #[serde(skip)]
    pub sections: Sections,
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
            tree_random_step: TreeRandomStep::RandomStep,
            eant_weights: EantWeights::WeightsAlone,
            eant_scatter: EantScatter::DefaultAngle,
            frontier_goal: FrontierGoal::Random,
            daea_second_mode: DaeaSecondMode::Penalised,
            edaea_fallback: EdaeaFallback::Frontier,
            bm_loop_detection: BmLoopDetection::MemoryWalk,
            bm_marking: BmMarking::Connectivity,
            hybrid_fallback: HybridFallback::WhenTrapped,
            edaea_reward_gate: EdaeaRewardGate::Lambda,
            edaea_sequence_end: EdaeaSequenceEnd::FixedEndpoints,
            edaea_horizon: EdaeaHorizon::Unbounded,
            edaea_observation: EdaeaObservation::Perfect,
            teslisma: Default::default(),
            sections: Sections::default(),
        }
    }
}

impl StrategyParams {
    /// The section `key` of a strategy from outside the crate, if the scenario gave one.
    pub fn section<T: 'static>(&self, key: &str) -> Option<&'static T> {
        self.sections.0.iter().find(|(k, _)| *k == key).and_then(|(_, v)| v.as_any().downcast_ref())
    }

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

/// The sections of a run's `params` that strategies from outside the crate own: a `Copy`
/// handle. Each value is kept once (`parts::intern`); the list of a `params` that has any is
/// kept for the process's life (a few words each time a scenario with sections is read).
#[derive(Clone, Copy, Default)]
pub struct Sections(&'static [(&'static str, &'static dyn SectionValue)]);

impl Sections {
    fn kept(mut sections: Vec<(&'static str, &'static dyn SectionValue)>) -> Self {
        if sections.is_empty() {
            return Self::default();
        }
        sections.sort_by_key(|s| s.0);
        Self(Box::leak(sections.into_boxed_slice()))
    }
}

impl PartialEq for Sections {
    /// The same keys with the same values (each value is kept once, so by address).
    fn eq(&self, other: &Self) -> bool {
        self.0.len() == other.0.len()
            && self.0.iter().zip(other.0).all(|(a, b)| a.0 == b.0 && std::ptr::addr_eq(a.1 as *const _, b.1 as *const _))
    }
}

impl std::fmt::Debug for Sections {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_map().entries(self.0.iter().map(|(k, v)| (k, v.text()))).finish()
    }
}

impl Serialize for StrategyParams {
    /// The built-in keys as derived, then each strategy's own section under its key (the
    /// app's Save writes a scenario back so).
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> std::result::Result<S::Ok, S::Error> {
        StrategyParams::serialize(self, AppendSections(serializer, self.sections))
    }
}

/// The serializer the derived code writes `StrategyParams` to: a struct, with the sections
/// added as fields before it ends. The derived code writes nothing but that struct.
struct AppendSections<S>(S, Sections);

/// The struct being written, and the sections to add to it.
struct WithSections<T>(T, Sections);

impl<T: serde::ser::SerializeStruct> serde::ser::SerializeStruct for WithSections<T> {
    type Ok = T::Ok;
    type Error = T::Error;
    fn serialize_field<V: Serialize + ?Sized>(&mut self, key: &'static str, value: &V) -> std::result::Result<(), T::Error> {
        self.0.serialize_field(key, value)
    }
    fn end(mut self) -> std::result::Result<T::Ok, T::Error> {
        for &(key, value) in self.1.0 {
            self.0.serialize_field(key, value as &dyn erased_serde::Serialize)?;
        }
        self.0.end()
    }
}

/// Every other form the derived code never asks for.
macro_rules! not_a_struct {
    ($($name:ident($($arg:ident: $ty:ty),*) -> $ret:ty;)*) => {
        $(fn $name(self, $($arg: $ty),*) -> std::result::Result<$ret, S::Error> {
            $(let _ = $arg;)*
            Err(serde::ser::Error::custom("StrategyParams is written as a struct"))
        })*
    };
}

impl<S: serde::Serializer> serde::Serializer for AppendSections<S> {
    type Ok = S::Ok;
    type Error = S::Error;
    type SerializeStruct = WithSections<S::SerializeStruct>;
    type SerializeSeq = serde::ser::Impossible<S::Ok, S::Error>;
    type SerializeTuple = serde::ser::Impossible<S::Ok, S::Error>;
    type SerializeTupleStruct = serde::ser::Impossible<S::Ok, S::Error>;
    type SerializeTupleVariant = serde::ser::Impossible<S::Ok, S::Error>;
    type SerializeMap = serde::ser::Impossible<S::Ok, S::Error>;
    type SerializeStructVariant = serde::ser::Impossible<S::Ok, S::Error>;

    fn serialize_struct(self, name: &'static str, len: usize) -> std::result::Result<Self::SerializeStruct, S::Error> {
        Ok(WithSections(self.0.serialize_struct(name, len + self.1.0.len())?, self.1))
    }

    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> std::result::Result<S::Ok, S::Error> {
        let _ = value;
        Err(serde::ser::Error::custom("StrategyParams is written as a struct"))
    }

    fn serialize_newtype_struct<T: Serialize + ?Sized>(self, name: &'static str, value: &T) -> std::result::Result<S::Ok, S::Error> {
        let _ = (name, value);
        Err(serde::ser::Error::custom("StrategyParams is written as a struct"))
    }

    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        name: &'static str,
        index: u32,
        variant: &'static str,
        value: &T,
    ) -> std::result::Result<S::Ok, S::Error> {
        let _ = (name, index, variant, value);
        Err(serde::ser::Error::custom("StrategyParams is written as a struct"))
    }

    not_a_struct! {
        serialize_bool(v: bool) -> S::Ok;
        serialize_i8(v: i8) -> S::Ok;
        serialize_i16(v: i16) -> S::Ok;
        serialize_i32(v: i32) -> S::Ok;
        serialize_i64(v: i64) -> S::Ok;
        serialize_u8(v: u8) -> S::Ok;
        serialize_u16(v: u16) -> S::Ok;
        serialize_u32(v: u32) -> S::Ok;
        serialize_u64(v: u64) -> S::Ok;
        serialize_f32(v: f32) -> S::Ok;
        serialize_f64(v: f64) -> S::Ok;
        serialize_char(v: char) -> S::Ok;
        serialize_str(v: &str) -> S::Ok;
        serialize_bytes(v: &[u8]) -> S::Ok;
        serialize_none() -> S::Ok;
        serialize_unit() -> S::Ok;
        serialize_unit_struct(name: &'static str) -> S::Ok;
        serialize_unit_variant(name: &'static str, index: u32, variant: &'static str) -> S::Ok;
        serialize_seq(len: Option<usize>) -> Self::SerializeSeq;
        serialize_tuple(len: usize) -> Self::SerializeTuple;
        serialize_tuple_struct(name: &'static str, len: usize) -> Self::SerializeTupleStruct;
        serialize_tuple_variant(name: &'static str, index: u32, variant: &'static str, len: usize) -> Self::SerializeTupleVariant;
        serialize_map(len: Option<usize>) -> Self::SerializeMap;
        serialize_struct_variant(name: &'static str, index: u32, variant: &'static str, len: usize) -> Self::SerializeStructVariant;
    }
}

impl<'de> Deserialize<'de> for StrategyParams {
    /// The built-in keys as derived, with the sections of the registered strategies that own
    /// one taken out on the way (`SectionFilter`): every value is read from the scenario's
    /// own deserializer, so an error in a section has the line and column of its place.
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> std::result::Result<Self, D::Error> {
        struct Params;
        impl<'de> Visitor<'de> for Params {
            type Value = StrategyParams;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("the strategies' parameters, `(key: value, …)`")
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> std::result::Result<StrategyParams, A::Error> {
                let mut sections = Vec::new();
                let mut params = StrategyParams::deserialize(MapAccessDeserializer::new(SectionFilter { map, sections: &mut sections }))?;
                params.sections = Sections::kept(sections);
                Ok(params)
            }
        }
        deserializer.deserialize_struct("StrategyParams", &[], Params)
    }
}

/// The keys of `params` as they come, with the registered strategies' sections read and kept
/// aside, and every other key handed on to the derived reader.
struct SectionFilter<'s, A> {
    map: A,
    sections: &'s mut Vec<(&'static str, &'static dyn SectionValue)>,
}

impl<'de, A: MapAccess<'de>> MapAccess<'de> for SectionFilter<'_, A> {
    type Error = A::Error;

    fn next_key_seed<K: DeserializeSeed<'de>>(&mut self, seed: K) -> std::result::Result<Option<K::Value>, A::Error> {
        loop {
            let Some(key) = self.map.next_key_seed(KeyName)? else { return Ok(None) };
            let Some(section) = super::Algorithm::all().into_iter().find_map(|a| a.strategy().params().filter(|p| p.key == key)) else {
                return seed.deserialize(key.into_deserializer()).map(Some);
            };
            if self.sections.iter().any(|s| s.0 == section.key) {
                return Err(serde::de::Error::custom(format!("duplicate section `{key}`")));
            }
            let value = self.map.next_value_seed(SectionSeed(section))?;
            self.sections.push((section.key, value));
        }
    }

    fn next_value_seed<V: DeserializeSeed<'de>>(&mut self, seed: V) -> std::result::Result<V::Value, A::Error> {
        self.map.next_value_seed(seed)
    }
}

/// A key of `params`, as the identifier RON writes it.
struct KeyName;

impl<'de> DeserializeSeed<'de> for KeyName {
    type Value = String;
    fn deserialize<D: serde::Deserializer<'de>>(self, deserializer: D) -> std::result::Result<String, D::Error> {
        struct Name;
        impl Visitor<'_> for Name {
            type Value = String;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a parameter's name")
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> std::result::Result<String, E> {
                Ok(v.to_string())
            }
        }
        deserializer.deserialize_identifier(Name)
    }
}

/// A registered strategy's section, read by its own type.
struct SectionSeed(super::ParamsSection);

impl<'de> DeserializeSeed<'de> for SectionSeed {
    type Value = &'static dyn SectionValue;
    fn deserialize<D: serde::Deserializer<'de>>(self, deserializer: D) -> std::result::Result<Self::Value, D::Error> {
        self.0.read(deserializer)
    }
}
