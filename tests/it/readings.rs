//! Readings (SPEC §8a): every value of every reading runs on a small field, shows in what
//! the campaign records, and changes what it says it changes; a campaign refuses to mix runs
//! of two readings; `usar readings`, `--reading` and `usar ablate` from the command line.

use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use usar::campaign::{Campaign, Progress, Results, RunPlan, Shard};
use usar::scenario::ScenarioFile;
use usar::scenario::readings::{Choice, Choices, READINGS, Stage};

fn usar(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_usar")).args(args).output().expect("usar runs")
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// One small field, every strategy a reading touches, under the 6.6 % odometry error; named
/// as §4.3.2's scene so that `estimate-stop` acts too (and as another where a reading acts
/// only there).
const EVERY_STRATEGY: &str = "Scenario(name: \"sec4_3_2_estimate_params\", seed: 5,
    fields: [Generate(size: (50, 50), victims: 1, generators: 2, fdp_band: (2.0, 3.0))], runs: 2,
    teams: [Team(algorithm: Brw, agents: 2), Team(algorithm: Ant, agents: 3), Team(algorithm: Eant, agents: 3),
            Team(algorithm: Tree, agents: 2), Team(algorithm: BrickMortar, agents: 2), Team(algorithm: HybridBrickMortar, agents: 2),
            Team(algorithm: Frontier, agents: 2), Team(algorithm: Daea, agents: 2), Team(algorithm: Edaea, agents: 2),
            Team(algorithm: Teslisma, agents: 8)],
    stop: Coverage(1.0), max_steps: 4000, odometry: Periodic(every: 15))";

/// DAEA alone until its memory is complete: l.1317's second mode (every neighbour at R = −1)
/// and `own-reward` take over only once U passes 1, which the small campaign's budget never
/// reaches, so `daea-second-mode` is held against this campaign's runs instead.
const DAEA_TO_THE_END: &str = "Scenario(name: \"sec4_3_2_estimate_params\", seed: 5,
    fields: [Generate(size: (20, 20), victims: 1, generators: 2)], runs: 2,
    teams: [Team(algorithm: Daea, agents: 2)], stop: TeamDone, max_steps: 20000)";

/// EDAEA alone on an open field (ten generators): `filler-done=known` ends an agent that has
/// sensed every cell it can reach before it has stood on them all, which the Brownian
/// corridors of the small campaign, sensed only by standing in them, never let happen.
const EDAEA_IN_THE_OPEN: &str = "Scenario(name: \"sec4_3_2_estimate_params\", seed: 5,
    fields: [Generate(size: (20, 20), victims: 1, generators: 10)], runs: 2,
    teams: [Team(algorithm: Edaea, agents: 2)], stop: TeamDone, max_steps: 20000)";

fn run(file: ScenarioFile) -> (Campaign, Results) {
    let campaign = Campaign::prepare(file).unwrap();
    let done = HashSet::new();
    let results = campaign.run(2, &Progress::new(0, true), &RunPlan { shard: Shard::WHOLE, done: &done, journal: None }).unwrap();
    assert!(results.failed.is_empty(), "{:?}", results.failed);
    (campaign, results)
}

#[test]
fn every_value_of_every_reading_runs_is_recorded_and_changes_what_it_acts_on() {
    let base = ScenarioFile::parse(EVERY_STRATEGY.as_bytes(), Path::new("every.ron")).unwrap();
    let (default_campaign, every_default) = run(base.clone());
    let daea_defaults = run(ScenarioFile::parse(DAEA_TO_THE_END.as_bytes(), Path::new("daea.ron")).unwrap()).1;
    let open_defaults = run(ScenarioFile::parse(EDAEA_IN_THE_OPEN.as_bytes(), Path::new("open.ron")).unwrap()).1;
    let outcomes = |r: &Results| r.runs.iter().map(|r| format!("{:?}", r.outcome)).collect::<Vec<_>>();
    let same = |a: &Results, b: &Results| outcomes(a) == outcomes(b);
    for reading in READINGS {
        let (text, defaults) = match reading.name {
            "daea-second-mode" => (DAEA_TO_THE_END, &daea_defaults),
            "filler-done" => (EDAEA_IN_THE_OPEN, &open_defaults),
            _ => (EVERY_STRATEGY, &every_default),
        };
        // The scene's name only decides which readings act: the runs are the same under any.
        let scene = reading.only_in.map_or("sec4_3_2_estimate_params", |s| s[0]);
        let named = ScenarioFile::parse(text.replace("sec4_3_2_estimate_params", scene).as_bytes(), Path::new("every.ron")).unwrap();
        for value in 0..reading.values.len() {
            let choice = Choice { reading, value };
            let file = named.clone().picking(&Choices(vec![choice])).unwrap();
            assert_eq!(file.readings().get(reading.name).map(String::as_str), Some(choice.value()), "{choice} recorded");
            if reading.value_of(&named.scenario.spec) == choice.value() {
                continue; // the defaults' campaign
            }
            let (campaign, results) = run(file);
            match reading.stage {
                Stage::Report => assert!(same(&results, defaults), "{choice}: a report reading changes no run"),
                Stage::Run => assert!(!same(&results, defaults), "{choice}: changes no run of the small campaign"),
                Stage::Field => {
                    let fdp = |c: &Campaign| c.fields.iter().map(|f| f.complexity.fdp).collect::<Vec<_>>();
                    assert_ne!(fdp(&campaign), fdp(&default_campaign), "{choice}: changes no field's complexity");
                }
            }
        }
    }
}

/// A small campaign file in `dir`.
fn small_scene(dir: &Path) -> String {
    let path = dir.join("small.ron");
    std::fs::write(
        &path,
        "Scenario(name: \"small\", seed: 3, fields: [Generate(size: (24, 24), count: 2, generators: 2)], runs: 2, \
         teams: [Team(algorithm: Brw, agents: 2), Team(algorithm: Ant, agents: 2)], stop: FirstVictim, max_steps: 20000)",
    )
    .unwrap();
    path.display().to_string()
}

#[test]
fn a_campaign_resumed_or_merged_under_another_reading_is_refused_naming_it() {
    let dir = scratch("readings_refused");
    let scene = small_scene(&dir);
    let out = dir.join("out").display().to_string();
    let ok = usar(&["run", &scene, "--out", &out, "-q", "--reading", "brw-turn=no-reversal"]);
    assert!(ok.status.success(), "{}", String::from_utf8_lossy(&ok.stderr));
    let manifest: serde_json::Value = serde_json::from_slice(&std::fs::read(dir.join("out/manifest.json")).unwrap()).unwrap();
    assert_eq!(manifest["readings"]["brw-turn"], "no-reversal");
    assert_eq!(manifest["readings"]["q-ee-units"], "cells-per-agent-hour");
    // Resumed under the default reading: refused, naming it; under the same: nothing to do.
    let mixed = usar(&["run", &scene, "--out", &out, "--resume", "-q"]);
    let err = String::from_utf8_lossy(&mixed.stderr);
    assert_eq!(mixed.status.code(), Some(2), "{err}");
    assert!(err.contains("brw-turn=no-reversal") && err.contains("brw-turn=any"), "{err}");
    assert!(usar(&["run", &scene, "--out", &out, "--resume", "-q", "--reading", "brw-turn=no-reversal"]).status.success());
    // Shards of two readings do not merge; the report reads the runs under their own.
    let other = dir.join("other").display().to_string();
    assert!(usar(&["run", &scene, "--out", &other, "-q", "--shard", "1/2"]).status.success());
    let part = dir.join("part").display().to_string();
    assert!(usar(&["run", &scene, "--out", &part, "-q", "--shard", "2/2", "--reading", "brw-turn=no-reversal"]).status.success());
    let merged = usar(&["merge", &other, &part, "--out", &dir.join("merged").display().to_string()]);
    assert_eq!(merged.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&merged.stderr).contains("brw-turn"), "{}", String::from_utf8_lossy(&merged.stderr));
    assert!(usar(&["report", &out]).status.success());
    let report = std::fs::read_to_string(dir.join("out/report.md")).unwrap();
    assert!(report.contains("**brw-turn=no-reversal**"), "{report}");
}

#[test]
fn readings_list_as_json_with_every_field() {
    let out = usar(&["readings", "--json"]);
    assert!(out.status.success());
    let all: Vec<serde_json::Value> = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(all.len(), READINGS.len());
    for name in [
        "q-ee-units",
        "benchmark-h",
        "odometry-effect",
        "estimate-stop",
        "fd-edge-boxes",
        "team-memory",
        "brw-turn",
        "brw-segment-units",
        "frontier-goal",
        "daea-second-mode",
        "edaea-fallback",
        "edaea-reward-gate",
        "edaea-sequence-end",
        "technique1-agents",
        "filler-frame-anchor",
        "filler-subspaces",
        "wall-follow-directions",
        "redispatch",
        "tree-random-step",
        "eant-weights",
        "eant-scatter",
        "bm-loop-detection",
        "bm-marking",
        "hybrid-fallback",
    ] {
        let r = all.iter().find(|r| r["name"] == name).unwrap_or_else(|| panic!("{name} listed"));
        for key in ["default", "alternatives", "sections", "rationale", "scenes", "stage"] {
            assert!(!r[key].is_null(), "{name}: {key}");
        }
    }
    let bad = usar(&["sim", "--size", "20x20", "--reading", "brw-turn=sideways"]);
    assert_eq!(bad.status.code(), Some(2));
    // A reading that acts only in its scenes is refused elsewhere, naming them.
    let elsewhere = usar(&["sim", "--size", "20x20", "--reading", "estimate-stop=full-coverage"]);
    assert_eq!(elsewhere.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&elsewhere.stderr).contains("acts only in sec4_3_2_estimate_params"));
    let sim = usar(&["sim", "--size", "20x20", "--json", "--reading", "brw-turn=no-reversal"]);
    let json: serde_json::Value = serde_json::from_slice(&sim.stdout).unwrap();
    assert_eq!(json["readings"]["brw-turn"], "no-reversal");
}

#[test]
fn an_ablation_sets_every_variant_beside_the_defaults() {
    let dir = scratch("readings_ablate");
    let path = dir.join("fig.ron");
    // Named as Fig 4.4's scene: benchmark-h (a report reading) and the BRW readings act.
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/fig4_4_oracle_vs_predicted.ron")).unwrap();
    std::fs::write(&path, text).unwrap();
    let out = dir.join("abl");
    let run = usar(&["ablate", &path.display().to_string(), "--out", &out.display().to_string(), "--scale", "0.02", "-q"]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let md = std::fs::read_to_string(out.join("ablation.md")).unwrap();
    for row in ["| defaults |", "| benchmark-h=2-fdp-2d |", "| brw-turn=no-reversal |", "| brw-segment-units=seconds |"] {
        assert!(md.contains(row), "{row} in\n{md}");
    }
    assert!(
        out.join("brw-turn=no-reversal/runs.csv").exists() && !out.join("benchmark-h=2-fdp-2d").exists(),
        "a report reading reads the defaults' runs"
    );
}
