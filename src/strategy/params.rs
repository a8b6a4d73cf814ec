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
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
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
        }
    }
}

impl StrategyParams {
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
        if self.frontier_timeout == 0 {
            return Err(Error::input("params: frontier_timeout must be at least 1"));
        }
        Ok(())
    }
}
