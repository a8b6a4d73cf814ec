//! The error models of SPEC §5, off by default and applied to every memory-based strategy:
//! the periodic odometry error of §5.4.4 ("6.6 %"), actuation slip (§5.4) and kidnap
//! (§5.7, §6.3.2).

use bevy::prelude::*;
use rand::RngExt;
use serde::{Deserialize, Serialize};

use super::{Memories, MemorySlot, Recall};
use crate::agent::{Agent, AgentRng, AgentState, BelievedPose, Intent, Led, Moves, Pose, Slip, StepsTaken, Window, direction_of};
use crate::error::{Error, Result};
use crate::field::{NEIGHBOURS_8, Pos};
use crate::rng::{derive_seed, rng_from, stream};
use crate::schedule::{BoardSet, RecordSet, RunClock, RunSeed, SimReset, SimStep, StepSet};

/// The systems of the error models `errors` names (every one for `None`): a run without
/// errors steps none of them.
pub(super) struct ErrorModelsPlugin {
    pub errors: Option<ErrorModels>,
}

impl Plugin for ErrorModelsPlugin {
    fn build(&self, app: &mut App) {
        let has = |on: fn(&ErrorModels) -> bool| self.errors.as_ref().is_none_or(on);
        if has(|e| e.slip.is_some()) {
            app.add_systems(SimStep, slip.in_set(StepSet::Slip));
        }
        // After the arrivals are scored at the poses they were recorded at, and written.
        if has(|e| e.odometry.is_some()) {
            app.add_systems(SimStep, odometry.in_set(RecordSet::Errors));
        }
        app.init_resource::<KidnapLog>();
        if has(|e| e.kidnap.is_some()) {
            app.add_systems(SimReset, plan_kidnap.in_set(BoardSet::Prepare));
            app.add_systems(SimStep, (kidnap, recovered).chain().in_set(RecordSet::Errors).after(odometry));
        }
    }
}

/// Which errors corrupt the memory-based agents of a run.
#[derive(Resource, Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ErrorModels {
    pub odometry: Option<Odometry>,
    /// Probability of deviating to each of the two directions beside the intended one.
    pub slip: Option<f64>,
    pub kidnap: Option<Kidnap>,
}

impl ErrorModels {
    pub fn validate(&self) -> Result<()> {
        if let Some(Odometry::Periodic { every: 0 }) = self.odometry {
            return Err(Error::input("odometry: Periodic(every) must be at least 1"));
        }
        if let Some(p) = self.slip
            && !(0.0..=0.5).contains(&p)
        {
            return Err(Error::input(format!("slip {p} must be in [0, 0.5] (it applies to each side)")));
        }
        if let Some(k) = self.kidnap {
            if k.records as usize >= super::RECORDS_KEPT {
                return Err(Error::input(format!("kidnap: at most {} records", super::RECORDS_KEPT - 1)));
            }
            if let Some(d) = k.draw
                && (d.every == 0 || d.last < k.step)
            {
                return Err(Error::input("kidnap: draw needs every >= 1 and last >= step"));
            }
        }
        Ok(())
    }
}

/// Odometry error models.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Odometry {
    /// §5.4.4: every `every` steps (15: "6.6 %") the agent records one random cell of its
    /// frontier — not visited, 8-adjacent to a visited cell, possibly an obstacle — as
    /// visited and explored.
    Periodic { every: u32 },
}

/// A kidnap (§5.7, §6.3.2): at `step`, agent `agent` loses its last `records` memory records
/// and its believed pose jumps back to where it was before them. With `draw`, each run draws
/// the step and the agent instead (Fig 6.16).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Kidnap {
    pub step: u64,
    #[serde(default)]
    pub agent: u16,
    #[serde(default = "ten")]
    pub records: u32,
    #[serde(default)]
    pub draw: Option<KidnapDraw>,
}

/// Fig 6.16's random time limit: the step is drawn from `step`, `step + every`, … up to
/// `last` (15, 25, … 145), and the agent from those in the field at that step, Pebbles
/// (white LED) excluded.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KidnapDraw {
    pub every: u64,
    pub last: u64,
}

/// This run's kidnap: when, whom, and when the agent's belief was its true pose again
/// (the recovery time of Fig 6.16).
#[derive(Resource, Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct KidnapLog {
    pub step: u64,
    /// Drawn at reset, used when `draw` is set.
    pub draw: u64,
    /// The agent kidnapped, once it is.
    pub agent: Option<u16>,
    /// Steps from the kidnap until its believed pose was its pose again.
    pub recovered_after: Option<u64>,
}

impl KidnapLog {
    /// The agent is still lost.
    pub fn lost(&self, id: u16) -> bool {
        self.agent == Some(id) && self.recovered_after.is_none()
    }
}

fn ten() -> u32 {
    10
}

/// A move deviates to each of the two neighbouring directions with the slip probability, if
/// the window shows that cell open (and no corner is cut); the agent's odometry still
/// records the intended move.
fn slip(mut agents: Query<(&Pose, &Window, &AgentState, &mut Intent, &mut Slip, &mut AgentRng)>) {
    for (pose, window, state, mut intent, mut slip, mut rng) in &mut agents {
        let moves = Moves { eight: true, corner_cutting: slip.corner_cutting };
        slip.deviation = IVec2::ZERO;
        let Some(target) = intent.0 else { continue };
        if !state.is_in_field() {
            continue;
        }
        let Some(k) = direction_of(target - pose.0) else { continue };
        let u: f64 = rng.rng.random();
        let side = if u < slip.probability {
            (k + 1) % 8
        } else if u < 2.0 * slip.probability {
            (k + 7) % 8
        } else {
            continue;
        };
        if moves.can_move(window, side) {
            let actual = pose.0 + NEIGHBOURS_8[side];
            slip.deviation = actual - target;
            intent.0 = Some(actual);
        }
    }
}

/// §5.4.4's periodic error: every `every` steps of its own, each memory-based agent records
/// a random cell of its frontier as visited and explored.
fn odometry(
    errors: Res<ErrorModels>,
    mut memories: ResMut<Memories>,
    mut agents: Query<(&MemorySlot, &StepsTaken, &AgentState, &mut AgentRng)>,
    mut cells: Local<Vec<Pos>>,
) {
    let Some(Odometry::Periodic { every }) = errors.odometry else { return };
    for (slot, steps, state, mut rng) in &mut agents {
        if !state.is_in_field() || steps.0 == 0 || !steps.0.is_multiple_of(every) {
            continue;
        }
        let memory = &mut memories.0[slot.0];
        // The error cells listed once, the draw among them as before.
        cells.clear();
        memory.for_each_error_cell(|p| cells.push(p));
        if cells.is_empty() {
            continue;
        }
        let pick = rng.rng.random_range(0..cells.len() as u32);
        memory.record_false_visit(cells[pick as usize]);
    }
}

/// Draws the run's kidnap step from its own stream (the same for every team of a run).
fn plan_kidnap(errors: Res<ErrorModels>, seed: Res<RunSeed>, mut log: ResMut<KidnapLog>) {
    *log = KidnapLog::default();
    let Some(k) = errors.kidnap else { return };
    let mut rng = rng_from(derive_seed(seed.0, &[stream::KIDNAP]));
    log.draw = rng.random();
    log.step = match k.draw {
        Some(d) => k.step + d.every * rng.random_range(0..=(d.last - k.step) / d.every),
        None => k.step,
    };
}

/// The kidnap: the lost records are taken back from the agent's memory and its believed
/// pose returns to the last record it keeps.
fn kidnap(
    errors: Res<ErrorModels>,
    clock: Res<RunClock>,
    mut log: ResMut<KidnapLog>,
    mut memories: ResMut<Memories>,
    mut agents: Query<(&Agent, &MemorySlot, &AgentState, Option<&Led>, &mut Recall, &mut BelievedPose)>,
) {
    let Some(k) = errors.kidnap else { return };
    if clock.step != log.step {
        return;
    }
    let chosen = match k.draw {
        None => Some(k.agent),
        Some(_) => {
            let mut candidates: Vec<u16> = agents
                .iter()
                .filter(|(_, _, state, led, _, _)| state.is_in_field() && led.is_none_or(|l| *l != Led::White))
                .map(|(a, ..)| a.id)
                .collect();
            candidates.sort_unstable();
            (!candidates.is_empty()).then(|| candidates[(log.draw % candidates.len() as u64) as usize])
        }
    };
    for (agent, slot, state, _, mut recall, mut believed) in &mut agents {
        if Some(agent.id) != chosen || !state.is_in_field() {
            continue;
        }
        let memory = &mut memories.0[slot.0];
        for _ in 0..k.records {
            if recall.records.len() <= 1 {
                break;
            }
            let p = recall.records.pop_back().expect("more than one record");
            memory.unvisit(p);
        }
        if let Some(&back) = recall.records.back() {
            believed.0 = back;
        }
        log.agent = Some(agent.id);
    }
}

/// The kidnapped agent has recovered once its believed pose is its pose again (re-localised
/// by its strategy: a Pebble or a teammate for TeSLiSMA, or EDAEA's belief matching under
/// `edaea-observation=window-against-memory`; under O = 1 nothing corrects a lone agent's pose).
fn recovered(clock: Res<RunClock>, mut log: ResMut<KidnapLog>, agents: Query<(&Agent, &Pose, &BelievedPose)>) {
    let Some(id) = log.agent.filter(|&id| log.lost(id)) else { return };
    if agents.iter().any(|(a, pose, believed)| a.id == id && pose.0 == believed.0) {
        log.recovered_after = Some(clock.step - log.step);
    }
}
