//! The rules of a run that the metrics keep: when it stops (SPEC §10 `--stop`) and what is
//! sampled along the way.

use bevy::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// When a run ends (SPEC §10 `--stop`); `max_steps` always applies as well, and so does a
/// team that has nothing left to do (every agent released and finished or docked).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub enum StopRule {
    /// The first victim is discovered.
    #[default]
    FirstVictim,
    /// Every victim is discovered.
    AllVictims,
    /// This fraction of the reachable free cells has been stood on.
    Coverage(f64),
    /// Every agent has been released and is finished (battery spent, strategy done) or docked.
    TeamDone,
    /// Only the step cap (and a team with nothing left to do): for fixed workloads.
    MaxSteps,
}

impl StopRule {
    /// Parses the CLI form: `first-victim`, `all-victims`, `coverage[=F]`, `team-done`, `max-steps`.
    pub fn parse(s: &str) -> Result<Self> {
        let bad = || Error::input(format!("unknown stop rule '{s}' (first-victim, all-victims, coverage[=F], team-done, max-steps)"));
        Ok(match s {
            "first-victim" => Self::FirstVictim,
            "all-victims" => Self::AllVictims,
            "coverage" => Self::Coverage(1.0),
            "team-done" => Self::TeamDone,
            "max-steps" => Self::MaxSteps,
            _ => match s.strip_prefix("coverage=") {
                Some(f) => Self::Coverage(f.parse().map_err(|_| bad())?),
                None => return Err(bad()),
            },
        })
    }

    pub fn validate(&self) -> Result<()> {
        match *self {
            Self::Coverage(f) if !(f > 0.0 && f <= 1.0) => Err(Error::input(format!("coverage stop fraction {f} must be in (0, 1]"))),
            _ => Ok(()),
        }
    }
}

/// The stop rule, the step cap and the sampling of a run.
#[derive(Resource, Debug, Clone, Copy, PartialEq)]
pub struct RunRules {
    pub stop: StopRule,
    pub max_steps: u64,
    /// Width in steps of a slot of the new-cell pmf (eq 3.5: 100).
    pub pmf_slot: u32,
    /// Sample the coverage every this many steps (a coverage-over-time trace), if set.
    pub trace_every: Option<u32>,
}

impl RunRules {
    pub fn validate(&self) -> Result<()> {
        self.stop.validate()?;
        if self.max_steps == 0 {
            return Err(Error::input("max_steps must be at least 1"));
        }
        if self.pmf_slot == 0 {
            return Err(Error::input("pmf_slot must be at least 1"));
        }
        if self.trace_every == Some(0) {
            return Err(Error::input("trace_every must be at least 1"));
        }
        Ok(())
    }
}
