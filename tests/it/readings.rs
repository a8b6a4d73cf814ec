//! Readings (SPEC §8a): every value of every reading runs on a small field, shows in what
//! the campaign records, and changes what it says it changes; a campaign refuses to mix runs
//! of two readings; `usar readings`, `--reading` and `usar ablate` from the command line.

use std::collections::HashSet;
use std::path::Path;

use crate::support::{scratch, usar};
use usar::campaign::{Campaign, Progress, Results, RunPlan, Shard};
use usar::scenario::ScenarioFile;
use usar::scenario::readings::{Choice, Choices, READINGS, Stage};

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

/// EDAEA and a TeSLiSMA team on an open 30×30 field (ten generators; on 20×20 a frame is the
/// whole field, and both ends give the same runs): `filler-done=known` ends a
/// Filler that has sensed every cell of its frame before it has stood on them all, which the
/// Brownian corridors of the small campaign, sensed only by standing in them, never let
/// happen; a lone EDAEA agent keeps its end under either value.
const EDAEA_IN_THE_OPEN: &str = "Scenario(name: \"sec4_3_2_estimate_params\", seed: 5,
    fields: [Generate(size: (30, 30), victims: 1, generators: 10)], runs: 2,
    teams: [Team(algorithm: Edaea, agents: 2), Team(algorithm: Teslisma, agents: 4)], stop: TeamDone, max_steps: 20000)";

fn run(file: ScenarioFile) -> (Campaign, Results) {
    let campaign = Campaign::prepare(file).unwrap();
    let done = HashSet::new();
    let results = campaign.run(2, &Progress::new(0, true), &RunPlan { shard: Shard::WHOLE, done: &done, journal: None }).unwrap();
    assert!(results.failed.is_empty(), "{:?}", results.failed);
    (campaign, results)
}

/// The teams of the small campaigns (by strategy) each value of a reading that acts on runs
/// changes (`name=value`, or `name` for every value): their runs change, and every other
/// team's stay as they were.
fn acts_on(choice: &str) -> &'static [&'static str] {
    const MEMORY: &[&str] = &["ant", "eant", "tree", "brick-mortar", "hybrid-brick-mortar", "frontier", "daea", "edaea", "teslisma"];
    const EDAEA: &[&str] = &["edaea", "teslisma"];
    const TESLISMA: &[&str] = &["teslisma"];
    let name = choice.split('=').next().unwrap();
    match (choice, name) {
        (_, "odometry-effect") => MEMORY,
        // The teams that find the victim before they cover every cell: the others' runs end
        // the same way under either stop (at the step budget, or done).
        (_, "estimate-stop") => &["ant", "tree", "brick-mortar", "hybrid-brick-mortar", "daea", "edaea"],
        // Ants read each other's marks: only ANT's runs change.
        ("team-memory=shared-ant-marks", _) => &["ant"],
        // The Ch 7 teams share, Hybrid B&M keeps its own (§7.1's aside); EANT's runs stay as
        // they were in this campaign.
        ("team-memory=shared-except-hybrid", _) => &["ant", "tree", "brick-mortar", "frontier", "daea", "edaea"],
        (_, "brw-turn" | "brw-segment-units") => &["brw"],
        (_, "tree-random-step") => &["tree"],
        (_, "eant-weights" | "eant-scatter") => &["eant"],
        // DAEA's frontier mode (l.1317) is not reached within this campaign's budget.
        (_, "frontier-goal") => &["frontier", "edaea", "teslisma"],
        (_, "daea-second-mode") => &["daea"],
        (_, "edaea-fallback" | "edaea-reward-gate" | "edaea-horizon" | "edaea-observation" | "edaea-sequence-end") => EDAEA,
        (_, "filler-done" | "team-coverage") => TESLISMA,
        (_, "bm-loop-detection" | "bm-marking") => &["brick-mortar", "hybrid-brick-mortar"],
        (_, "hybrid-fallback") => &["hybrid-brick-mortar"],
        (
            _,
            "technique1-agents" | "filler-frame-anchor" | "filler-subspaces" | "wall-follow-directions" | "redispatch" | "sealed-check",
        ) => TESLISMA,
        _ => panic!("{choice}: no teams listed for it here"),
    }
}

#[test]
fn every_value_of_every_reading_runs_is_recorded_and_changes_what_it_acts_on() {
    let base = ScenarioFile::parse(EVERY_STRATEGY.as_bytes(), Path::new("every.ron")).unwrap();
    let every = run(base.clone());
    let daea = run(ScenarioFile::parse(DAEA_TO_THE_END.as_bytes(), Path::new("daea.ron")).unwrap());
    let open = run(ScenarioFile::parse(EDAEA_IN_THE_OPEN.as_bytes(), Path::new("open.ron")).unwrap());
    // Each team's outcomes, in run order, by the team's strategy.
    let by_team = |(c, r): &(Campaign, Results)| -> Vec<(String, Vec<String>)> {
        let teams = &c.file.scenario.teams;
        let runs = |t: usize| r.runs.iter().filter(|x| x.key.team == t).map(|x| format!("{:?}", x.outcome)).collect();
        teams.iter().enumerate().map(|(t, team)| (team.algorithm.to_string(), runs(t))).collect()
    };
    let report = |c: &Campaign, r: &Results, dir: &Path| {
        let path = usar::report::write_report(c, r, dir).unwrap();
        // The readings line names every reading's value: what else the report says is compared.
        std::fs::read_to_string(path).unwrap().lines().filter(|l| !l.contains("q-ee-units=")).collect::<Vec<_>>().join("\n")
    };
    let scratch_dir = scratch("readings_every");
    let mut wrong = Vec::new();
    for reading in READINGS {
        let (text, defaults) = match reading.name {
            "daea-second-mode" => (DAEA_TO_THE_END, &daea),
            "filler-done" => (EDAEA_IN_THE_OPEN, &open),
            _ => (EVERY_STRATEGY, &every),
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
            let picked = run(file);
            match reading.stage {
                Stage::Report => {
                    if by_team(&picked) != by_team(defaults) {
                        wrong.push(format!("{choice}: a report reading changed runs"));
                    }
                    // Its report, on a reduced copy of the first scene whose claims it moves.
                    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("scenes/{}.ron", reading.scenes[0]));
                    let scene = ScenarioFile::load(&path).unwrap().scaled(0.02).unwrap();
                    let (ours, theirs) = (run(scene.clone()), run(scene.picking(&Choices(vec![choice])).unwrap()));
                    if by_team(&ours) != by_team(&theirs) {
                        wrong.push(format!("{choice}: a report reading changed {}'s runs", reading.scenes[0]));
                    }
                    let a = report(&ours.0, &ours.1, &scratch_dir.join("a"));
                    let b = report(&theirs.0, &theirs.1, &scratch_dir.join("b"));
                    if a == b {
                        wrong.push(format!("{choice}: {}'s report says nothing else", reading.scenes[0]));
                    }
                }
                Stage::Run => {
                    let changed: Vec<String> =
                        by_team(&picked).into_iter().zip(by_team(defaults)).filter(|(a, b)| a != b).map(|(a, _)| a.0).collect();
                    let present: Vec<String> = by_team(defaults).into_iter().map(|t| t.0).collect();
                    let want: Vec<String> =
                        acts_on(&choice.to_string()).iter().map(|s| s.to_string()).filter(|s| present.contains(s)).collect();
                    if changed != want {
                        wrong.push(format!("{choice}: changed {changed:?}, acts on {want:?}"));
                    }
                }
                Stage::Field => {
                    let fdp = |c: &Campaign| c.fields.iter().map(|f| f.complexity.fdp).collect::<Vec<_>>();
                    if fdp(&picked.0) == fdp(&every.0) {
                        wrong.push(format!("{choice}: changes no field's complexity"));
                    }
                }
            }
        }
    }
    assert!(wrong.is_empty(), "readings that do not act as listed:\n{}", wrong.join("\n"));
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
    // Every reading of the registry, as the registry holds it.
    for reading in READINGS {
        let r = all.iter().find(|r| r["name"] == reading.name).unwrap_or_else(|| panic!("{} listed", reading.name));
        assert_eq!(r["default"], reading.values[0], "{}", reading.name);
        assert_eq!(r["alternatives"], serde_json::json!(reading.values[1..]), "{}", reading.name);
        assert_eq!(r["sections"], reading.sections, "{}", reading.name);
        assert_eq!(r["rationale"], reading.rationale, "{}", reading.name);
        assert_eq!(r["scenes"], serde_json::json!(reading.scenes), "{}", reading.name);
        assert!(r["stage"].as_str().is_some_and(|s| !s.is_empty()), "{}: stage", reading.name);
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
