//! The readings that have no other key of their own in a spec: their values, and what each
//! does where it acts.

use crate::field::{Complexity, EdgeBoxes};
use crate::memory::MemoryMode;
use crate::strategy::Algorithm;

/// The spec's readings beyond its other keys (the rest are strategy parameters and the stop
/// rule, which [`super::READINGS`] reads and sets in place).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SpecReadings {
    pub q_ee_units: QeeUnits,
    pub benchmark_h: BenchmarkH,
    pub odometry_effect: OdometryEffect,
    pub team_memory: TeamMemory,
    pub edge_boxes: EdgeBoxes,
}

/// The units Tables 6.3–6.4's Q_EE and R_SC are compared in (`q-ee-units`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum QeeUnits {
    /// Visited cells per agent-hour: eq 4.2's number (SPEC §8's default).
    #[default]
    CellsPerAgentHour,
    /// m² per agent-hour, as the tables' label says.
    M2PerAgentHour,
}

impl QeeUnits {
    /// A value in m² per (agent-)hour in these units.
    pub fn from_m2(self, m2: f64) -> f64 {
        match self {
            Self::CellsPerAgentHour => m2 / crate::metrics::CELL_AREA_M2,
            Self::M2PerAgentHour => m2,
        }
    }

    pub fn label(self) -> &'static str {
        match self {
            Self::CellsPerAgentHour => "cells per agent-hour",
            Self::M2PerAgentHour => "m² per agent-hour",
        }
    }
}

/// The Hurst exponent of Alg 5's PSD (`benchmark-h`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BenchmarkH {
    /// H = 2 − FDP, the FracLac convention (SPEC §8's default).
    #[default]
    TwoMinusFdp,
    /// H = 2 − fdp_2d, the planar box-counting dimension.
    TwoMinusFdp2d,
}

impl BenchmarkH {
    /// The fractal dimension `psd` takes (it computes H = 2 − D).
    pub fn dimension(self, c: &Complexity) -> f64 {
        match self {
            Self::TwoMinusFdp => c.fdp,
            Self::TwoMinusFdp2d => c.fdp_2d,
        }
    }
}

/// What §5.4.4's odometry error does to a memory-based agent (`odometry-effect`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum OdometryEffect {
    /// False visits recorded in memory; no pose is ever wrong.
    #[default]
    FalseVisits,
    /// False visits, and §5.4's slip of 0.15 per side on every move of a run that has the
    /// odometry error and no slip of its own.
    FalseVisitsAndSlip,
}

impl OdometryEffect {
    /// §5.4's T: the probability of landing on each cell beside the intended one.
    pub const SLIP: f64 = 0.15;
}

/// Whose memory an agent writes in a campaign that gives every agent its own (`team-memory`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TeamMemory {
    /// Every agent its own, as Ch 5 builds them.
    #[default]
    Own,
    /// ANT and EANT teams share one: ants read the marks every ant leaves ([KL01]).
    SharedAntMarks,
    /// Every team that can share one shares it, except Hybrid B&M (§7.1: "all algorithms
    /// except Hybrid-B&M (with no information sharing among the team) and EANT").
    SharedExceptHybrid,
}

impl TeamMemory {
    /// The memory of a run of `algorithm` in a campaign whose memory is `memory`.
    pub fn memory(self, algorithm: Algorithm, memory: MemoryMode) -> MemoryMode {
        match self {
            Self::SharedAntMarks if matches!(algorithm, Algorithm::Ant | Algorithm::Eant) => MemoryMode::Shared,
            Self::SharedExceptHybrid if algorithm != Algorithm::HybridBrickMortar && !algorithm.needs_own_memory() => MemoryMode::Shared,
            _ => memory,
        }
    }
}
