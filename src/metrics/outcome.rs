//! The result of one run, as `usar sim --json` prints it and `runs.csv` stores it.

use bevy::prelude::*;
use serde::{Deserialize, Serialize};

use super::{CELL_AREA_M2, RunMetrics, STEP_SECONDS};
use crate::agent::{Agent, BelievedPose, Pose, StepsTaken};
use crate::field::{Discovered, Field, Victim};
use crate::memory::{ErrorModels, KidnapLog};
use crate::mother::{GlobalMap, Mother, team_reports};
use crate::performance::Performance;
use crate::schedule::{RunClock, StopReason};
use crate::strategy::Team;
use crate::strategy::edaea::Edaea;

/// Coverage fractions whose first step is reported (SPEC §8).
pub const COVERAGE_MILESTONES: [f64; 5] = [0.5, 0.6, 0.9, 0.95, 1.0];

/// The metrics of SPEC §8 for one run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunOutcome {
    pub steps: u64,
    pub stop_reason: Option<StopReason>,
    pub first_discovery_step: Option<u64>,
    /// Per victim, in field order.
    pub victim_discovery_steps: Vec<Option<u64>>,
    pub covered_cells: usize,
    pub reachable_cells: usize,
    /// Covered over reachable cells, in [0, 1].
    pub coverage: f64,
    /// First step at 50, 60, 90, 95, 100 % coverage.
    pub coverage_steps: [Option<u64>; 5],
    /// d_i: time steps each agent spent in the field, by id.
    pub agent_steps: Vec<u32>,
    /// eq 4.1: covered over free cells, in percent.
    pub p_ea: f64,
    /// eq 4.2: covered cells over Σ d_i, in percent.
    pub q_ee: f64,
    /// Robot time of the run in hours (36 s per step).
    pub hours: f64,
    /// Area covered in m² (0.01 m² per cell).
    pub area_m2: f64,
    /// Tables 6.3–6.4: Q_EE = A / (tna · rt), m² per agent-hour.
    pub q_ee_m2_per_hour: Option<f64>,
    /// Tables 6.3–6.4: R_SC = tna · Q_EE, m² per hour for the team.
    pub r_sc_m2_per_hour: Option<f64>,
    /// eq 3.5: per slot of `pmf_slot` steps, the probability that an agent-step reached a new
    /// cell; the last slot may be partial.
    pub pmf: Vec<f64>,
    /// (step, covered cells) samples, when the run asked for a trace.
    pub coverage_trace: Vec<(u64, usize)>,
    /// Per agent, the reward it earned over its steps (eq 5.1, Fig 5.2).
    pub reward: Vec<f64>,
    /// Per agent, its effectiveness of coverage U^t at the end (eq 4.9).
    pub effectiveness: Vec<f64>,
    /// Per agent, how far its believed pose is from the true one at the end (cells,
    /// Chebyshev): dead reckoning's drift, or what is left of it after EDAEA's corrections.
    pub pose_error: Vec<u32>,
    /// The most visits any agent gave one cell (§4.3.2's n).
    pub max_visits: u32,
    /// Summed over agents, how many cells each stood on exactly k times (k ≥ 1; index 0
    /// unused): §4.3.2's revisit probability P.
    pub visit_histogram: Vec<u32>,
    /// EDAEA agents' information-mode episodes and those that reached new ground (§5.4.2).
    pub frontier_reach: Option<(u32, u32)>,
    /// (step, agent, U^t, earned reward) samples, when the run asked for a trace.
    pub performance_trace: Vec<(u64, u16, f32, f32)>,
    /// A TeSLiSMA team's mother's global map against the truth (SPEC §8): the cells she
    /// holds right, and the cells she has decided on.
    #[serde(default)]
    pub mother_map: Option<(usize, usize)>,
    /// A run with a kidnap (§5.7, Fig 6.16): the step it happened at, and the steps until the
    /// agent's belief was its pose again (none if it never was).
    #[serde(default)]
    pub kidnap: Option<(u64, Option<u64>)>,
    /// The strategies' own columns (`Strategy::columns`): each one's name and this run's value.
    #[serde(default)]
    pub columns: Vec<(String, Option<f64>)>,
}

impl RunOutcome {
    pub fn of(world: &mut World) -> Self {
        let RunClock { step: steps, stopped: stop_reason } = *world.resource::<RunClock>();
        let metrics = world.resource::<RunMetrics>().clone();
        let tna: usize = world.query::<&Mother>().iter(world).map(|m| m.team.len()).sum();
        let field = world.resource::<Field>();
        let reachable_cells = field.reachable_count();
        let mut victims: Vec<(usize, Option<u64>)> =
            world.query::<(&Victim, &Discovered)>().iter(world).map(|(v, d)| (v.index, d.0.map(|d| d.step))).collect();
        victims.sort_unstable_by_key(|v| v.0);
        let mut agents: Vec<AgentEnd> = world
            .query::<(&Agent, &StepsTaken, &Performance, &Pose, &BelievedPose, Option<&Edaea>)>()
            .iter(world)
            .map(|(a, s, p, pose, believed, e)| {
                let d = (pose.0 - believed.0).abs();
                AgentEnd {
                    id: a.id,
                    steps: s.0,
                    // What the outcome needs of the account, not a copy of it: its visit
                    // counts are a value per cell of the field.
                    histogram: p.visit_histogram(),
                    trace: p.trace.clone(),
                    earned: p.earned,
                    coverage: p.coverage,
                    max_visits: p.max_visits,
                    pose_error: d.x.max(d.y) as u32,
                    reach: e.map(|e| (e.episodes, e.reached)),
                }
            })
            .collect();
        agents.sort_unstable_by_key(|a| a.id);
        let mut agent_steps: Vec<u32> = agents.iter().map(|a| a.steps).collect();
        agent_steps.resize(tna, 0);
        let mut visit_histogram: Vec<u32> = Vec::new();
        for a in &agents {
            let h = &a.histogram;
            visit_histogram.resize(visit_histogram.len().max(h.len()), 0);
            visit_histogram.iter_mut().zip(h).for_each(|(t, x)| *t += x);
        }
        let frontier_reach = agents.iter().filter_map(|a| a.reach).reduce(|x, y| (x.0 + y.0, x.1 + y.1));
        let performance_trace = {
            let mut t: Vec<_> = agents.iter().flat_map(|a| a.trace.iter().map(|&(s, u, r)| (s, a.id, u, r))).collect();
            t.sort_unstable_by_key(|x| (x.0, x.1));
            t
        };
        let mother_map = team_reports(world).then(|| {
            let truth = world.resource::<Field>().map();
            world.resource::<GlobalMap>().accuracy(truth)
        });
        let kidnap = world.resource::<ErrorModels>().kidnap.and_then(|_| {
            let log = world.get_resource::<KidnapLog>()?;
            log.agent.map(|_| (log.step, log.recovered_after))
        });
        let team = world.get_resource::<Team>().map(|t| t.0.clone()).unwrap_or_default();
        let columns = super::strategy_columns(team).into_iter().map(|c| (c.name.to_string(), (c.value)(world))).collect();
        let covered = metrics.covered;
        let total_steps: u64 = agent_steps.iter().map(|&s| s as u64).sum();
        let percent = |num: usize, den: u64| if den == 0 { 0.0 } else { 100.0 * num as f64 / den as f64 };
        let hours = steps as f64 * STEP_SECONDS / 3600.0;
        let area_m2 = covered as f64 * CELL_AREA_M2;
        let r_sc = (hours > 0.0).then(|| area_m2 / hours);
        Self {
            steps,
            stop_reason,
            first_discovery_step: metrics.first_discovery,
            victim_discovery_steps: victims.into_iter().map(|v| v.1).collect(),
            covered_cells: covered,
            reachable_cells,
            coverage: if reachable_cells == 0 { 0.0 } else { covered as f64 / reachable_cells as f64 },
            coverage_steps: metrics.coverage_steps,
            agent_steps,
            p_ea: percent(covered, reachable_cells as u64),
            q_ee: percent(covered, total_steps),
            hours,
            area_m2,
            q_ee_m2_per_hour: r_sc.map(|r| r / tna as f64),
            r_sc_m2_per_hour: r_sc,
            pmf: metrics.pmf_with_open_slot(),
            coverage_trace: metrics.coverage_trace,
            reward: agents.iter().map(|a| a.earned).collect(),
            effectiveness: agents.iter().map(|a| a.coverage).collect(),
            pose_error: agents.iter().map(|a| a.pose_error).collect(),
            max_visits: agents.iter().map(|a| a.max_visits as u32).max().unwrap_or(0),
            visit_histogram,
            frontier_reach,
            performance_trace,
            mother_map,
            kidnap,
            columns,
        }
    }
}

/// What a run's end says of one agent.
struct AgentEnd {
    id: u16,
    steps: u32,
    /// How many cells it stood on k times (k ≥ 1), and its eq 4.9 / 5.1 account.
    histogram: Vec<u32>,
    trace: Vec<(u64, f32, f32)>,
    earned: f64,
    coverage: f64,
    max_visits: u16,
    /// Chebyshev distance between the believed and the true pose.
    pose_error: u32,
    /// EDAEA's information episodes and those that reached new ground.
    reach: Option<(u32, u32)>,
}

fn mean(xs: impl ExactSizeIterator<Item = f64>) -> Option<f64> {
    let n = xs.len();
    (n > 0).then(|| xs.sum::<f64>() / n as f64)
}

impl RunOutcome {
    /// The first step at which the run covered `fraction` of its reachable cells, one of
    /// [`COVERAGE_MILESTONES`].
    pub fn reached(&self, fraction: f64) -> Option<u64> {
        let i = COVERAGE_MILESTONES.iter().position(|&m| m == fraction);
        self.coverage_steps[i.unwrap_or_else(|| panic!("{fraction} is no coverage milestone"))]
    }

    /// The reward an agent earned in the run, averaged over the team (Fig 5.2).
    pub fn mean_reward(&self) -> Option<f64> {
        mean(self.reward.iter().copied())
    }

    /// The reward per step taken, over the whole team (eq 5.1 averages to 1 − U).
    pub fn reward_per_step(&self) -> Option<f64> {
        let steps: u64 = self.agent_steps.iter().map(|&s| s as u64).sum();
        (steps > 0).then(|| self.reward.iter().sum::<f64>() / steps as f64)
    }

    /// The final believed-pose error, averaged over the team.
    pub fn mean_pose_error(&self) -> Option<f64> {
        mean(self.pose_error.iter().map(|&e| e as f64))
    }

    /// The share of the cells the mother has decided on that her map holds right.
    pub fn mother_map_accuracy(&self) -> Option<f64> {
        self.mother_map.and_then(|(right, known)| (known > 0).then(|| right as f64 / known as f64))
    }

    /// Steps the kidnapped agent took to re-localise (Fig 6.16).
    pub fn kidnap_recovery_steps(&self) -> Option<f64> {
        self.kidnap.and_then(|(_, after)| after).map(|s| s as f64)
    }

    /// Why this outcome cannot be a run's on a field of `reachable` reachable cells and
    /// `victims` victims (a journal edited or of another field): counts beyond what the field
    /// holds, steps beyond the run's, a coverage that is not its cells' share.
    pub fn impossible(&self, reachable: usize, victims: usize) -> Option<String> {
        let steps = self.steps;
        let found = self.victim_discovery_steps.iter().flatten().copied();
        let why = if self.reachable_cells != reachable {
            format!("{} reachable cells, where its field has {reachable}", self.reachable_cells)
        } else if self.covered_cells > reachable {
            format!("{} covered cells of {reachable} reachable", self.covered_cells)
        } else if self.victim_discovery_steps.len() != victims {
            format!("discoveries of {} victims, where its field has {victims}", self.victim_discovery_steps.len())
        } else if self.first_discovery_step != found.clone().min() {
            format!("a first discovery at {:?} that is not its earliest victim's", self.first_discovery_step)
        } else if let Some(late) = found.chain(self.coverage_steps.iter().flatten().copied()).find(|&s| s > steps) {
            format!("an event at step {late} of a run of {steps} steps")
        } else if let Some(d) = self.agent_steps.iter().find(|&&d| d as u64 > steps) {
            format!("an agent in the field for {d} steps of a run of {steps}")
        } else if reachable > 0 && (self.coverage - self.covered_cells as f64 / reachable as f64).abs() > 1e-9 {
            format!("coverage {} where {} of {reachable} cells were covered", self.coverage, self.covered_cells)
        } else if self.mother_map.is_some_and(|(right, known)| right > known) {
            format!("a mother's map with more cells right than decided ({:?})", self.mother_map)
        } else {
            return None;
        };
        Some(format!("records {why}: not an outcome a run can have"))
    }

    /// The share of EDAEA's information episodes that reached new ground (§5.4.2).
    pub fn frontier_reach_share(&self) -> Option<f64> {
        self.frontier_reach.and_then(|(episodes, reached)| (episodes > 0).then(|| reached as f64 / episodes as f64))
    }
}
