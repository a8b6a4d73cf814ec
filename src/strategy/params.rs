//! Parameters of the strategies that the dissertation leaves open or that a researcher may
//! want to vary; each default is the reading recorded in `docs/interpretations.md`.

use rand::RngExt;
use serde::{Deserialize, Serialize};

use crate::agent::Moves;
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
