//! Campaigns: a scenario expanded into fields × runs × teams, run in parallel (rayon across
//! runs, one single-threaded world per worker), with results that never depend on the thread
//! count: every run's seed comes from its place in the campaign alone.

mod directory;
mod estimate;
mod integrity;
mod journal;
mod lock;
mod output;
mod progress;

use std::collections::HashSet;
use std::fmt;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::str::FromStr;
use std::sync::Arc;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

pub use directory::{Execution, Thesis, check_out_dir, load_runs, merge_into, refuse_results, run_into};
pub use estimate::{BenchmarkFit, ParamEstimate, benchmark_fit, estimate_params};
pub use integrity::clear_outputs;
pub use journal::{Entry, JOURNAL, Journal, JournalHeader, read_journal, read_lines, readings_differ};
pub use lock::{DirLock, LOCK};
pub(crate) use output::csv_bytes;
pub use output::{Comparison, Results, write_results};
pub use progress::Progress;

use crate::error::{Error, Result};
use crate::field::{Complexity, FieldMap, GeneratorParams, generate, relocate_victims};
use crate::metrics::RunOutcome;
use crate::rng::{derive_seed, stream};
use crate::run::Sim;
use crate::scenario::{FieldSource, InputFile, ScenarioFile};

/// A field of the campaign with where it came from and its complexity.
#[derive(Debug, Clone)]
pub struct CampaignField {
    pub index: usize,
    /// The scenario's field group (`fields[group]`) it belongs to.
    pub group: usize,
    /// `generated` or the file path.
    pub source: String,
    pub map: Arc<FieldMap>,
    /// The field with each victim placement: `[0]` is `map` itself, then the relocations.
    pub goals: Vec<Arc<FieldMap>>,
    pub complexity: Complexity,
    /// Generator attempts it took (1 for files).
    pub attempts: u32,
}

impl CampaignField {
    /// P(f) of Alg 5's benchmark (eq 4.11) for this field, with H read by `h`.
    pub fn psd(&self, h: crate::scenario::readings::BenchmarkH) -> f64 {
        crate::metrics::benchmark::psd(self.map.free_cells(), self.map.cell_count(), h.dimension(&self.complexity))
    }
}

/// A run's place in the campaign.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub struct RunKey {
    pub field: usize,
    /// Victim placement index: 0 the field's own, then relocations (§3.3).
    pub goal: usize,
    pub run: usize,
    pub team: usize,
}

/// One finished run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    pub key: RunKey,
    pub seed: u64,
    pub outcome: RunOutcome,
}

/// A run that panicked: recorded with its seed to reproduce it, and the campaign went on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FailedRun {
    pub key: RunKey,
    pub seed: u64,
    pub message: String,
}

/// Part `index` of `count` of a campaign (`--shard I/N`, 1 ≤ I ≤ N): the runs whose ordinal
/// in key order is `index − 1` modulo `count`. A run's seed and key never depend on it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "ShardFields")]
pub struct Shard {
    pub index: u32,
    pub count: u32,
}

/// A shard as a journal header spells it, checked into a [`Shard`] as it is read.
#[derive(Deserialize)]
struct ShardFields {
    index: u32,
    count: u32,
}

impl TryFrom<ShardFields> for Shard {
    type Error = String;

    fn try_from(s: ShardFields) -> std::result::Result<Self, String> {
        Self::new(s.index, s.count).ok_or_else(|| format!("shard {}/{}: expected I/N with 1 <= I <= N", s.index, s.count))
    }
}

impl Shard {
    pub const WHOLE: Self = Self { index: 1, count: 1 };

    /// Part `index` of `count`, if 1 ≤ index ≤ count.
    pub fn new(index: u32, count: u32) -> Option<Self> {
        (index >= 1 && index <= count).then_some(Self { index, count })
    }

    pub fn holds(self, ordinal: usize) -> bool {
        ordinal % self.count as usize == (self.index - 1) as usize
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = Error;

    fn from_str(s: &str) -> Result<Self> {
        let bad = || Error::input(format!("--shard '{s}': expected I/N with 1 <= I <= N, e.g. 2/8"));
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count) = (i.trim().parse::<u32>().map_err(|_| bad())?, n.trim().parse::<u32>().map_err(|_| bad())?);
        Self::new(index, count).ok_or_else(bad)
    }
}

/// Which runs a call of [`Campaign::run`] does: those of `shard` not already `done`,
/// appending each to `journal` as it ends.
pub struct RunPlan<'a> {
    pub shard: Shard,
    pub done: &'a HashSet<RunKey>,
    pub journal: Option<&'a Journal>,
}

/// A scenario with its fields made, ready to run.
pub struct Campaign {
    pub file: ScenarioFile,
    pub fields: Vec<CampaignField>,
    /// The field files read, hashed before they were loaded.
    pub inputs: Vec<InputFile>,
}

impl Campaign {
    /// Generates or loads every field (in parallel) and checks every team fits on each.
    pub fn prepare(file: ScenarioFile) -> Result<Self> {
        let inputs = file.inputs().map_err(|e| e.context(file.path.display()))?;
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
                let cells = field.map.kinds().len() as u64;
                crate::limits::product("cells x goals:", &[cells, scenario.goals as u64], crate::limits::MAX_CAMPAIGN_CELLS)
                    .map_err(|e| e.context(format!("{}: field {index}", file.path.display())))?;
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
                let place = || format!("{}: field {} ({}), team {t}", file.path.display(), field.index, field.source);
                scenario.check_team(team, field.map.kinds().len() as u64).map_err(|e| e.context(place()))?;
                scenario.run_config(team).validate(&field.map).map_err(|e| e.context(place()))?;
            }
        }
        // Hashed before and after loading: a file changed while the campaign read it is refused.
        if file.inputs()? != inputs {
            return Err(Error::input(format!("{}: a field file changed while it was being read", file.path.display())));
        }
        Ok(Self { file, fields, inputs })
    }

    /// The seed of a run: from the scenario seed and the run's field, goal and run index.
    /// Teams share it (common random numbers), so identical teams give identical runs.
    pub fn run_seed(&self, key: RunKey) -> u64 {
        derive_seed(self.file.scenario.seed, &[stream::RUN, key.field as u64, key.goal as u64, key.run as u64])
    }

    pub fn run_count(&self) -> usize {
        self.file.scenario.run_count()
    }

    /// Every run's key, in key order (field, goal, run, team): the order of runs.csv.
    pub fn keys(&self) -> Vec<RunKey> {
        let s = &self.file.scenario;
        let mut keys = Vec::with_capacity(self.run_count());
        for field in 0..self.fields.len() {
            for goal in 0..s.goals as usize {
                for run in 0..s.runs as usize {
                    for team in 0..s.teams.len() {
                        keys.push(RunKey { field, goal, run, team });
                    }
                }
            }
        }
        keys
    }

    /// The keys `plan` asks for: its shard's, less those done.
    pub fn planned(&self, plan: &RunPlan) -> Vec<RunKey> {
        self.keys().into_iter().enumerate().filter(|(i, k)| plan.shard.holds(*i) && !plan.done.contains(k)).map(|(_, k)| k).collect()
    }

    /// Runs what `plan` asks for, `threads` at a time; returns the new runs in key order.
    /// A run that panics is recorded as failed and its world built again for the next.
    pub fn run(&self, threads: usize, progress: &Progress, plan: &RunPlan) -> Result<Results> {
        let scenario = &self.file.scenario;
        // A unit reuses one world for several runs of one field, goal and team (a reset is
        // cheaper than building the cell entities again); small enough to keep both cores busy.
        const RUNS_PER_UNIT: usize = 16;
        let mut todo = self.planned(plan);
        todo.sort_by_key(|k| (k.field, k.goal, k.team, k.run));
        let units: Vec<&[RunKey]> = todo
            .chunk_by(|a, b| (a.field, a.goal, a.team) == (b.field, b.goal, b.team))
            .flat_map(|same| same.chunks(RUNS_PER_UNIT))
            .collect();
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| Error::internal(format!("cannot start {threads} threads: {e}")))?;
        let started = std::time::Instant::now();
        let chunks: Vec<Result<Vec<Entry>>> = pool.install(|| {
            units
                .par_iter()
                .map(|keys| {
                    let first = keys[0];
                    let config = scenario.run_config(&scenario.teams[first.team]);
                    let map = &self.fields[first.field].goals[first.goal];
                    let mut sim: Option<Sim> = None;
                    let mut entries = Vec::with_capacity(keys.len());
                    for &key in keys.iter() {
                        let seed = self.run_seed(key);
                        let ran = catch_unwind(AssertUnwindSafe(|| {
                            let sim = match sim.as_mut() {
                                Some(sim) => {
                                    sim.reset(seed);
                                    sim
                                }
                                None => sim
                                    .insert(Sim::new(map.clone(), config.clone(), seed).expect("configurations are validated in prepare")),
                            };
                            sim.run()
                        }));
                        let entry = match ran {
                            Ok(outcome) => Entry::Run(Box::new(RunRecord { key, seed, outcome })),
                            Err(payload) => {
                                sim = None;
                                let message = payload
                                    .downcast_ref::<&str>()
                                    .map(|s| s.to_string())
                                    .or_else(|| payload.downcast_ref::<String>().cloned())
                                    .unwrap_or_else(|| "panic".into());
                                Entry::Failed(FailedRun { key, seed, message })
                            }
                        };
                        if let Some(journal) = plan.journal {
                            journal.append(&entry)?;
                        }
                        progress.advance();
                        entries.push(entry);
                    }
                    Ok(entries)
                })
                .collect()
        });
        progress.finish();
        let mut results = Results { runs: Vec::new(), failed: Vec::new(), wall_seconds: started.elapsed().as_secs_f64(), threads };
        for chunk in chunks {
            results.add(chunk?);
        }
        results.sort();
        Ok(results)
    }
}

fn make_field(file: &ScenarioFile, index: usize, group: usize, k: u32, source: &FieldSource) -> Result<CampaignField> {
    let place = || format!("{}: fields[{group}]", file.path.display());
    match source {
        FieldSource::Generate { .. } => {
            let edge_boxes = file.scenario.spec.readings.edge_boxes;
            let params = GeneratorParams { edge_boxes, ..source.generator_params().expect("a generator source") };
            let seed = derive_seed(file.scenario.seed, &[stream::FIELD, group as u64, k as u64]);
            let generated = generate(&params, seed).map_err(|e| e.context(place()))?;
            let map = Arc::new(generated.field);
            Ok(CampaignField {
                index,
                group,
                source: "generated".into(),
                goals: vec![map.clone()],
                map,
                complexity: generated.complexity,
                attempts: generated.attempts,
            })
        }
        FieldSource::File(_) | FieldSource::Import { .. } => {
            let map = file.load_field(source).map_err(|e| e.context(place()))?.expect("a file source");
            let complexity = Complexity::of_with(&map, file.scenario.spec.readings.edge_boxes);
            let map = Arc::new(map);
            let source = ScenarioFile::source_name(source);
            Ok(CampaignField { index, group, source, goals: vec![map.clone()], map, complexity, attempts: 1 })
        }
    }
}
