//! Per-run measures (SPEC §8, §4.2, eq 3.5, 4.1, 4.2): discovery steps, coverage over time,
//! p_EA, Q_EE in both forms, steps per agent, the new-cell pmf, and every agent's U (eq 4.9)
//! and earned reward (eq 5.1), scored in the same pass over the agents.

pub mod benchmark;
mod columns;
mod outcome;
mod rules;

use bevy::prelude::*;

pub use columns::{COLUMNS, Cell, Column, Json, MEASURES, Measure, csv_headers, measure, strategy_columns};
pub use outcome::{COVERAGE_MILESTONES, RunOutcome};

use crate::agent::{Agent, AgentState, Arrived, BelievedPose, Pose, StepsTaken};
use crate::field::{Discovered, Discovery, Field};
use crate::mother::{Dispatching, GlobalMap, Mother, Reporter, TeamCoverage};
use crate::performance::Effectiveness;
use crate::performance::Performance;
use crate::schedule::{ClearSet, RecordSet, RunClock, SimReset, SimStep, StepSet, StopReason};

pub use rules::{RunRules, StopRule};

/// Seconds of robot time per step (§3.1.3, Millibot): eq 3.1's Δt.
pub const STEP_SECONDS: f64 = crate::brownian::DELTA_T;
/// Floor area of one cell in m² (0.1 m × 0.1 m, §3.2).
pub const CELL_AREA_M2: f64 = 0.01;

/// The run's measures, recorded at every arrival, and the stop rule.
pub struct MetricsPlugin;

impl Plugin for MetricsPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<RunMetrics>();
        app.add_systems(SimReset, (clear.in_set(ClearSet::Forget), record_arrivals.in_set(RecordSet::Arrivals)));
        app.add_systems(SimStep, (record_arrivals.in_set(RecordSet::Arrivals), check_stop.in_set(StepSet::Stop)));
    }
}

/// What the Record systems have gathered so far in this run.
#[derive(Resource, Debug, Clone, Default)]
pub struct RunMetrics {
    /// Reachable cells covered: stood on by any agent, or for a team that reports to a
    /// mother under `TeamCoverage::MotherMap` (the default), held free by her merged map.
    pub covered: usize,
    /// Step at which coverage first reached each of [`COVERAGE_MILESTONES`].
    pub coverage_steps: [Option<u64>; 5],
    pub discovered: usize,
    pub first_discovery: Option<u64>,
    /// eq 3.5, closed slots: new cells over agent-steps in each slot of `pmf_slot` steps.
    pub pmf: Vec<f64>,
    /// (step, covered cells) every `trace_every` steps.
    pub coverage_trace: Vec<(u64, usize)>,
    /// Σ d_i so far.
    pub agent_steps: u64,
    /// How many `trace_every` intervals apart samples are now: 1, doubled each time the
    /// traces reach [`crate::limits::MAX_TRACE_BYTES`].
    trace_stride: u64,
    /// The traces' length as JSON in the journal (the coverage trace and every agent's).
    trace_bytes: usize,
    slot_new: usize,
    slot_start_agent_steps: u64,
}

impl RunMetrics {
    /// The share of this slot's agent-steps that reached a cell nobody had stood on.
    fn open_slot(&self) -> Option<f64> {
        let steps = self.agent_steps - self.slot_start_agent_steps;
        (steps > 0).then(|| self.slot_new as f64 / steps as f64)
    }

    /// The pmf with the run's last, partly filled slot included.
    pub fn pmf_with_open_slot(&self) -> Vec<f64> {
        self.pmf.iter().copied().chain(self.open_slot()).collect()
    }
}

fn clear(mut metrics: ResMut<RunMetrics>) {
    *metrics = RunMetrics::default();
}

/// The mother's map where it is what counts as the team's coverage (`TeamCoverage`).
#[derive(bevy::ecs::system::SystemParam)]
struct MotherCoverage<'w, 's> {
    global: Option<Res<'w, GlobalMap>>,
    dispatching: Option<Res<'w, Dispatching>>,
    reporters: Query<'w, 's, (), With<Reporter>>,
}

impl MotherCoverage<'_, '_> {
    /// The map, if the team reports to a mother and her map is what counts.
    fn map(&self) -> Option<&Res<'_, GlobalMap>> {
        let by_map = self.dispatching.as_ref().is_some_and(|d| d.coverage == TeamCoverage::MotherMap);
        (by_map && !self.reporters.is_empty()).then_some(self.global.as_ref()).flatten()
    }
}

/// Counts arrivals (coverage, visits), victim discoveries, milestones, pmf slots and traces,
/// and scores each agent's step ([`Performance::track`]).
#[allow(clippy::too_many_arguments)]
fn record_arrivals(
    mut field: ResMut<Field>,
    clock: Res<RunClock>,
    rules: Res<RunRules>,
    e: Res<Effectiveness>,
    mut metrics: ResMut<RunMetrics>,
    mother: MotherCoverage,
    mut agents: Query<(&Agent, &Pose, &BelievedPose, &AgentState, &Arrived, &StepsTaken, &mut Performance)>,
    mut victims: Query<&mut Discovered>,
) {
    let now = clock.step;
    let map = mother.map();
    let mut agent_steps = 0u64;
    let frame = (field.map().width(), field.map().height());
    let stride = metrics.trace_stride.max(1);
    let every = rules.trace_every.map(|every| every as u64 * stride);
    let trace = every.is_some_and(|every| now.is_multiple_of(every)).then_some(now);
    for (agent, pose, believed, state, arrived, taken, mut perf) in &mut agents {
        perf.track(&e, frame, believed.0, arrived.0, taken.0, state.is_done(), trace);
        if let Some(&(step, u, r)) = perf.trace.last()
            && Some(step) == trace
        {
            metrics.trace_bytes += performance_sample_bytes(step, agent.id, u, r);
        }
        agent_steps += taken.0 as u64;
        if !arrived.0 {
            continue;
        }
        if field.record_visit(pose.0) {
            metrics.covered += usize::from(map.is_none());
            metrics.slot_new += 1;
        }
        let mut in_view = field.victims_in_view(pose.0);
        if in_view == 0 {
            continue;
        }
        while in_view != 0 {
            let k = in_view.trailing_zeros() as usize;
            in_view &= in_view - 1;
            let mut found = victims.get_mut(field.victim_entities()[k]).expect("victim entity");
            match found.0 {
                None => {
                    found.0 = Some(Discovery { step: now, by: agent.id });
                    metrics.discovered += 1;
                    metrics.first_discovery.get_or_insert(now);
                }
                // Found by several agents in one step: credit the lowest id, whatever the order.
                Some(ref mut d) if d.step == now && agent.id < d.by => d.by = agent.id,
                Some(_) => {}
            }
        }
    }
    metrics.agent_steps = agent_steps;
    // The map changes only when the mother merges a delivery (or claims a target).
    if let Some(global) = map.filter(|g| g.is_changed()) {
        metrics.covered = global.mapped(|p| field.is_reachable(p));
    }
    let (covered, reachable) = (metrics.covered, field.reachable_count());
    for (reached, &fraction) in metrics.coverage_steps.iter_mut().zip(&COVERAGE_MILESTONES) {
        if reached.is_none() && covered as f64 >= (fraction * reachable as f64).ceil() {
            *reached = Some(now);
        }
    }
    if now > 0 && now.is_multiple_of(rules.pmf_slot as u64) {
        let p = metrics.open_slot().unwrap_or(0.0);
        metrics.pmf.push(p);
        metrics.slot_new = 0;
        metrics.slot_start_agent_steps = agent_steps;
    }
    if let Some(every) = every
        && now.is_multiple_of(every)
    {
        metrics.coverage_trace.push((now, covered));
        metrics.trace_bytes += json_bytes(&(now, covered)) + 1;
        // At the cap, every other sample goes and sampling halves: a long run's traces stay
        // within what a journal line holds. Runs that stay under it are untouched.
        if metrics.trace_bytes > crate::limits::MAX_TRACE_BYTES {
            let coarser = every * 2;
            metrics.trace_stride = stride * 2;
            metrics.coverage_trace.retain(|&(step, _)| step.is_multiple_of(coarser));
            let mut bytes: usize = metrics.coverage_trace.iter().map(|s| json_bytes(s) + 1).sum();
            for (agent, .., mut perf) in &mut agents {
                perf.trace.retain(|&(step, ..)| step.is_multiple_of(coarser));
                bytes += perf.trace.iter().map(|&(step, u, r)| performance_sample_bytes(step, agent.id, u, r)).sum::<usize>();
            }
            metrics.trace_bytes = bytes;
        }
    }
}

/// A value's length as JSON, as the journal writes it.
fn json_bytes(value: &impl serde::Serialize) -> usize {
    serde_json::to_string(value).map_or(0, |s| s.len())
}

/// One `performance_trace` entry's length in the journal, its comma included.
fn performance_sample_bytes(step: u64, agent: u16, u: f32, r: f32) -> usize {
    json_bytes(&(step, agent, u, r)) + 1
}

/// Ends the run when its stop rule holds, when the whole team is done (nothing can change
/// any more), or at the step cap.
fn check_stop(
    mut clock: ResMut<RunClock>,
    rules: Res<RunRules>,
    metrics: Res<RunMetrics>,
    field: Res<Field>,
    mothers: Query<&Mother>,
    agents: Query<&AgentState>,
) {
    let victims = field.map().victims().len();
    // With every agent released and done nothing can change any more, whatever the rule.
    let team_done = || mothers.iter().all(Mother::all_released) && agents.iter().all(|s| s.is_done());
    let reason = match rules.stop {
        StopRule::FirstVictim => (metrics.discovered >= 1).then_some(StopReason::FirstVictim),
        StopRule::AllVictims => (victims > 0 && metrics.discovered == victims).then_some(StopReason::AllVictims),
        StopRule::Coverage(f) => (metrics.covered as f64 >= (f * field.reachable_count() as f64).ceil()).then_some(StopReason::Coverage),
        StopRule::TeamDone | StopRule::MaxSteps => None,
    };
    let reason = reason.or_else(|| team_done().then_some(StopReason::TeamDone));
    clock.stopped = reason.or_else(|| (clock.step >= rules.max_steps).then_some(StopReason::MaxSteps));
}
