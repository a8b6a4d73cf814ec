//! Campaigns: a scenario expanded into fields × runs × teams, run in parallel (rayon across
//! runs, one single-threaded world per worker), with results that never depend on the thread
//! count: every run's seed comes from its place in the campaign alone.

mod estimate;
mod output;
mod progress;

use std::sync::Arc;

use rayon::prelude::*;

pub use estimate::{ParamEstimate, estimate_params};
pub use output::{Results, write_results};
pub use progress::Progress;

use crate::error::{Error, Result};
use crate::field::{Complexity, FieldMap, generate, relocate_victims};
use crate::metrics::RunOutcome;
use crate::rng::{derive_seed, stream};
use crate::scenario::{FieldSource, ScenarioFile};
use crate::sim::Sim;

/// A field of the campaign with where it came from and its complexity.
#[derive(Debug, Clone)]
pub struct CampaignField {
    pub index: usize,
    /// `generated` or the file path.
    pub source: String,
    pub map: Arc<FieldMap>,
    /// The field with each victim placement: `[0]` is `map` itself, then the relocations.
    pub goals: Vec<Arc<FieldMap>>,
    pub complexity: Complexity,
    /// Generator attempts it took (1 for files).
    pub attempts: u32,
}

/// A run's place in the campaign.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct RunKey {
    pub field: usize,
    /// Victim placement index: 0 the field's own, then relocations (§3.3).
    pub goal: usize,
    pub run: usize,
    pub team: usize,
}

/// One finished run.
#[derive(Debug, Clone)]
pub struct RunRecord {
    pub key: RunKey,
    pub seed: u64,
    pub outcome: RunOutcome,
}

/// A scenario with its fields made, ready to run.
pub struct Campaign {
    pub file: ScenarioFile,
    pub fields: Vec<CampaignField>,
}

impl Campaign {
    /// Generates or loads every field (in parallel) and checks every team fits on each.
    pub fn prepare(file: ScenarioFile) -> Result<Self> {
        let scenario = &file.scenario;
        let mut jobs = Vec::new();
        for (group, source) in scenario.fields.iter().enumerate() {
            for k in 0..source.count() {
                jobs.push((group, k, source));
            }
        }
        let fields = jobs
            .par_iter()
            .enumerate()
            .map(|(index, &(group, k, source))| {
                let mut field = make_field(&file, index, group, k, source)?;
                for g in 1..scenario.goals as u64 {
                    let seed = derive_seed(scenario.seed, &[stream::VICTIMS, index as u64, g]);
                    let moved = relocate_victims(&field.map, seed)
                        .map_err(|e| e.context(format!("{}: field {index}, goal {g}", file.path.display())))?;
                    field.goals.push(Arc::new(moved));
                }
                Ok(field)
            })
            .collect::<Result<Vec<_>>>()?;
        for field in &fields {
            for (t, team) in scenario.teams.iter().enumerate() {
                scenario
                    .run_config(team)
                    .validate(&field.map)
                    .map_err(|e| e.context(format!("{}: field {} ({}), team {t}", file.path.display(), field.index, field.source)))?;
            }
        }
        Ok(Self { file, fields })
    }

    /// The seed of a run: from the scenario seed and the run's field, goal and run index.
    /// Teams share it (common random numbers), so identical teams give identical runs.
    pub fn run_seed(&self, key: RunKey) -> u64 {
        derive_seed(self.file.scenario.seed, &[stream::RUN, key.field as u64, key.goal as u64, key.run as u64])
    }

    pub fn run_count(&self) -> usize {
        self.file.scenario.run_count()
    }

    /// Runs every run, `threads` at a time, and returns them in key order.
    pub fn run(&self, threads: usize, progress: &Progress) -> Result<Results> {
        let scenario = &self.file.scenario;
        // A unit reuses one world for several runs of one field and team (a reset is cheaper
        // than building the cell entities again); small enough to keep both cores busy.
        const RUNS_PER_UNIT: usize = 16;
        let mut units = Vec::new();
        for field in 0..self.fields.len() {
            for goal in 0..scenario.goals as usize {
                for team in 0..scenario.teams.len() {
                    for first in (0..scenario.runs as usize).step_by(RUNS_PER_UNIT) {
                        units.push((field, goal, team, first..(first + RUNS_PER_UNIT).min(scenario.runs as usize)));
                    }
                }
            }
        }
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| Error::internal(format!("cannot start {threads} threads: {e}")))?;
        let started = std::time::Instant::now();
        let chunks: Vec<Vec<RunRecord>> = pool.install(|| {
            units
                .par_iter()
                .map(|(field, goal, team, runs)| {
                    let config = scenario.run_config(&scenario.teams[*team]);
                    let mut sim: Option<Sim> = None;
                    runs.clone()
                        .map(|run| {
                            let key = RunKey { field: *field, goal: *goal, run, team: *team };
                            let seed = self.run_seed(key);
                            let sim = match sim.as_mut() {
                                Some(sim) => {
                                    sim.reset(seed);
                                    sim
                                }
                                None => sim.insert(
                                    Sim::new(self.fields[*field].goals[*goal].clone(), config.clone(), seed)
                                        .expect("configurations are validated in prepare"),
                                ),
                            };
                            let outcome = sim.run();
                            progress.advance();
                            RunRecord { key, seed, outcome }
                        })
                        .collect()
                })
                .collect()
        });
        let mut runs: Vec<RunRecord> = chunks.into_iter().flatten().collect();
        runs.sort_by_key(|r| r.key);
        progress.finish();
        Ok(Results { runs, wall_seconds: started.elapsed().as_secs_f64(), threads })
    }
}

fn make_field(file: &ScenarioFile, index: usize, group: usize, k: u32, source: &FieldSource) -> Result<CampaignField> {
    let place = || format!("{}: fields[{group}]", file.path.display());
    match source {
        FieldSource::Generate { .. } => {
            let params = source.generator_params().expect("a generator source");
            let seed = derive_seed(file.scenario.seed, &[stream::FIELD, group as u64, k as u64]);
            let generated = generate(&params, seed).map_err(|e| e.context(place()))?;
            let map = Arc::new(generated.field);
            Ok(CampaignField {
                index,
                source: "generated".into(),
                goals: vec![map.clone()],
                map,
                complexity: generated.complexity,
                attempts: generated.attempts,
            })
        }
        FieldSource::File(_) | FieldSource::Import { .. } => {
            let map = file.load_field(source).map_err(|e| e.context(place()))?.expect("a file source");
            let complexity = Complexity::of(&map);
            let map = Arc::new(map);
            let source = ScenarioFile::source_name(source);
            Ok(CampaignField { index, source, goals: vec![map.clone()], map, complexity, attempts: 1 })
        }
    }
}
