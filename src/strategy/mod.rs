//! Exploration strategies (SPEC §6), one plugin each, adding its components and its systems
//! in [`crate::sim::StepSet::Decide`]. Agents of different strategies can share a run.

pub mod brw;

use std::fmt;
use std::str::FromStr;

use bevy::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::Error;

pub(super) fn plugin(app: &mut App) {
    app.add_plugins(brw::plugin);
}

/// The strategies usar runs. In scenario files they are written as here (`Brw`); on the
/// command line in kebab case (`brw`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Algorithm {
    /// Brownian random walk, §3.1.3, Alg 4.
    Brw,
}

impl Algorithm {
    pub const ALL: [Algorithm; 1] = [Algorithm::Brw];

    /// The command-line name (SPEC §10).
    pub fn name(self) -> &'static str {
        match self {
            Self::Brw => "brw",
        }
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

/// Gives a newly released agent its strategy's components.
pub(crate) fn equip(algorithm: Algorithm, agent: &mut EntityCommands) {
    match algorithm {
        Algorithm::Brw => agent.insert(brw::BrownianWalk::default()),
    };
}
