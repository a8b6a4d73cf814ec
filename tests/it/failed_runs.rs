//! A run that panics in a real campaign (SPEC §10: "a run that panics is recorded with its
//! seed and the campaign goes on"): a strategy registered here, "stumbling", walks at random
//! and, on its first decision, panics when its own random stream says so — about one run in
//! three, decided by the run's seed alone. Nothing is injected into the campaign: the panics
//! are the scenario's, and reproduce from the seeds the journal and the manifest record.

use std::collections::HashSet;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;

use bevy::prelude::*;
use rand::RngExt as _;
use usar::campaign::{Campaign, Entry, Journal, Progress, RunPlan, Shard, read_journal, write_results};
use usar::scenario::ScenarioFile;
use usar::schedule::SimStep;
use usar::strategy::{Algorithm, Decider, Explorer, Strategy, StrategyParams, register};
use usar::{Sim, StopRule};

/// A stumbling agent: whether it has made its first decision.
#[derive(Component, Default)]
struct Stumbling {
    started: bool,
}

struct StumblingStrategy;

impl Strategy for StumblingStrategy {
    fn name(&self) -> &'static str {
        "Stumbling"
    }
    fn cli_name(&self) -> &'static str {
        "stumbling"
    }
    /// The [`Explorer`] query needs a memory slot.
    fn uses_memory(&self) -> bool {
        true
    }
    fn build(&self, app: &mut App) {
        app.add_systems(SimStep, decide.in_set(Decider::Other));
    }
    fn equip(&self, _id: u16, agent: &mut EntityCommands) {
        agent.insert(Stumbling::default());
    }
}

const MESSAGE: &str = "stumbled on its first step";

fn decide(params: Res<StrategyParams>, mut agents: Query<(Explorer, &mut Stumbling)>) {
    let moves = params.moves();
    for (mut a, mut stumbling) in &mut agents {
        if !a.is_active() {
            continue;
        }
        if !std::mem::replace(&mut stumbling.started, true) && a.rng.rng.random_range(0..3u32) == 0 {
            panic!("{MESSAGE}");
        }
        let k = a.rng.rng.random_range(0..8u32) as usize;
        a.head(k, moves, &params, |_| true);
    }
}

const SCENE: &str = "Scenario(name: \"stumbles\", seed: 11, fields: [Generate(size: (16, 16), count: 2, victims: 1, generators: 2)], \
                     runs: 9, teams: [Team(algorithm: Stumbling, agents: 1), Team(algorithm: Brw, agents: 1)], \
                     stop: FirstVictim, max_steps: 3000)";

#[test]
fn a_run_that_panics_is_journalled_and_in_the_manifest_and_the_others_finish() {
    register(StumblingStrategy);
    // The stumbles are expected: keep them off the test's output, and every other panic on it.
    let report = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        if info.payload_as_str() != Some(MESSAGE) {
            report(info);
        }
    }));
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("failed_runs");
    let _ = std::fs::remove_dir_all(&out);
    std::fs::create_dir_all(&out).unwrap();
    let campaign = Campaign::prepare(ScenarioFile::parse(SCENE.as_bytes(), &out.join("stumbles.ron")).unwrap()).unwrap();
    let journal = Journal::create(&out, &campaign.header(Shard::WHOLE)).unwrap();
    let done = HashSet::new();
    let plan = RunPlan { shard: Shard::WHOLE, done: &done, journal: Some(&journal) };
    let results = campaign.run(2, &Progress::new(36, true), &plan).unwrap();
    drop(journal);
    write_results(&campaign, &results, &out, &[Shard::WHOLE]).unwrap();

    // Every run is accounted for: finished, or failed with its seed; only stumbling ones fail.
    assert_eq!(results.runs.len() + results.failed.len(), 2 * 9 * 2);
    assert!(!results.failed.is_empty() && results.failed.len() < 18, "{} of 18 stumbling runs failed", results.failed.len());
    assert!(results.failed.iter().all(|f| f.key.team == 0 && f.message == MESSAGE && f.seed == campaign.run_seed(f.key)));

    // Each failure reproduces from its seed alone; each finished run is what a fresh world
    // gives (a run after a panic in its unit's world ran in a new one).
    let scenario = &campaign.file.scenario;
    let config = |team: usize| scenario.run_config(&scenario.teams[team]);
    assert_eq!(config(0).stop, StopRule::FirstVictim);
    for f in &results.failed {
        let map = campaign.fields[f.key.field].map.clone();
        let again = catch_unwind(AssertUnwindSafe(|| Sim::new(map, config(0), f.seed).unwrap().run()));
        assert!(again.is_err(), "{:?} panics again from seed {}", f.key, f.seed);
    }
    for r in &results.runs {
        let fresh = Sim::new(campaign.fields[r.key.field].map.clone(), config(r.key.team), r.seed).unwrap().run();
        assert_eq!(r.outcome, fresh, "{:?}", r.key);
    }

    // The journal holds every run, the failed ones with key, seed and message.
    let (_, entries, _) = read_journal(&out.join("runs.jsonl")).unwrap();
    assert_eq!(entries.len(), 36);
    let mut journalled: Vec<_> = entries.iter().filter_map(|e| if let Entry::Failed(f) = e { Some(f.clone()) } else { None }).collect();
    journalled.sort_by_key(|f| f.key);
    assert_eq!(journalled, results.failed);

    // The manifest lists them; runs.csv has a row for each finished run only.
    let manifest: serde_json::Value = serde_json::from_slice(&std::fs::read(out.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(manifest["runs"], results.runs.len());
    let listed = manifest["failed_runs"].as_array().unwrap();
    assert_eq!(listed.len(), results.failed.len());
    for (m, f) in listed.iter().zip(&results.failed) {
        assert_eq!((m["key"]["field"].as_u64(), m["key"]["run"].as_u64()), (Some(f.key.field as u64), Some(f.key.run as u64)));
        assert_eq!((m["seed"].as_u64(), m["message"].as_str()), (Some(f.seed), Some(MESSAGE)));
    }
    let csv = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + results.runs.len());
    assert!(campaign.summary_text(&results).contains(&format!("{} runs failed (a panic)", results.failed.len())));
    assert_eq!("stumbling".parse::<Algorithm>().unwrap().name(), "stumbling");
}
