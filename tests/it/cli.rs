//! The command line as users and other tools meet it (SPEC §10): outputs, determinism across
//! thread counts, and bad input (one `error:` line, exit 2, nothing half-written).

use crate::support::usar;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("usar-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn write(path: &Path, text: &str) -> PathBuf {
    std::fs::write(path, text).unwrap();
    path.to_path_buf()
}

const SMALL: &str = r#"Scenario(
    name: "small",
    seed: 9,
    fields: [Generate(size: (20, 20), count: 3, victims: 1, generators: 2)],
    runs: 7,
    teams: [Team(algorithm: Brw, agents: 3), Team(algorithm: Brw, agents: 1, name: "solo")],
    stop: FirstVictim,
    max_steps: 100000,
)"#;

/// Asserts a failure with exit code 2 and a single `error:` line mentioning `needle`.
fn assert_bad_input(out: &Output, needle: &str) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "stderr: {stderr}");
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "one line: {stderr}");
    assert!(lines[0].starts_with("error: "), "{stderr}");
    assert!(lines[0].contains(needle), "'{needle}' in: {stderr}");
}

#[test]
fn runs_csv_does_not_depend_on_the_thread_count() {
    let dir = tmp("threads");
    let scenario = write(&dir.join("small.ron"), SMALL);
    let mut csvs = Vec::new();
    for threads in ["1", "2", "3"] {
        let out_dir = dir.join(format!("out{threads}"));
        let out = usar(&["run", scenario.to_str().unwrap(), "--out", out_dir.to_str().unwrap(), "--threads", threads]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        csvs.push(std::fs::read(out_dir.join("runs.csv")).unwrap());
        for f in ["summary.csv", "manifest.json", "fields.csv", "correlations.csv", "pmf.csv", "fields/field_0002.ron"] {
            assert!(out_dir.join(f).exists(), "{f} written");
        }
    }
    assert!(csvs.windows(2).all(|w| w[0] == w[1]), "runs.csv differs between thread counts");
    let text = String::from_utf8(csvs.remove(0)).unwrap();
    assert_eq!(text.lines().count(), 1 + 3 * 7 * 2, "header + fields x runs x teams");
    assert!(text.starts_with("scenario,field,goal,run,team,team_name,algorithm,agents,seed,steps,"));
}

#[test]
fn existing_results_are_kept_unless_forced() {
    let dir = tmp("force");
    let scenario = write(&dir.join("small.ron"), SMALL);
    let out_dir = dir.join("out");
    let args = ["run", scenario.to_str().unwrap(), "--out", out_dir.to_str().unwrap(), "-q"];
    assert!(usar(&args).status.success());
    let before = std::fs::read(out_dir.join("runs.csv")).unwrap();
    assert_bad_input(&usar(&args), "already holds results");
    assert_eq!(std::fs::read(out_dir.join("runs.csv")).unwrap(), before);
    // Forced, with a smaller campaign in the same file: what is left is that campaign's
    // outputs alone, none of the first one's (its third field file, its 42 rows).
    write(&scenario, &SMALL.replace("count: 3", "count: 1").replace("runs: 7", "runs: 2"));
    let mut forced = args.to_vec();
    forced.push("--force");
    let out = usar(&forced);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let runs = std::fs::read_to_string(out_dir.join("runs.csv")).unwrap();
    assert_eq!(runs.lines().count(), 1 + 2 * 2, "header + 1 field x 2 runs x 2 teams");
    let journal = std::fs::read_to_string(out_dir.join("runs.jsonl")).unwrap();
    assert_eq!(journal.lines().count(), 1 + 2 * 2, "the journal restarted: its header and the 4 new runs");
    assert!(out_dir.join("fields/field_0000.ron").exists());
    assert!(!out_dir.join("fields/field_0002.ron").exists(), "the first campaign's third field is gone");
    let manifest: serde_json::Value = serde_json::from_slice(&std::fs::read(out_dir.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(manifest["runs"], 4, "{manifest}");
}

#[test]
fn generate_fd_and_sim_work_through_every_field_format() {
    let dir = tmp("formats");
    let mut fdps = Vec::new();
    for ext in ["ron", "png", "map"] {
        let path = dir.join(format!("f.{ext}"));
        let p = path.to_str().unwrap();
        let out = usar(&["generate", "--size", "33x33", "--victims", "2", "--seed", "4", "--out", p, "--json"]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let generated: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        for key in ["width", "height", "free_cells", "victims", "fdp", "fdo", "seed"] {
            assert!(generated.get(key).is_some(), "generate --json has {key}");
        }
        let fd: serde_json::Value = serde_json::from_slice(&usar(&["fd", p, "--json"]).stdout).unwrap();
        assert_eq!(fd["fdp"], generated["fdp"], "{ext}: fd of the saved field");
        fdps.push(fd["fdp"].as_f64().unwrap());
        let out = usar(&["sim", "--field", p, "--algorithm", "brw", "--agents", "3", "--seed", "1", "--trace-every", "10", "--json"]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let sim: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        for key in [
            "field",
            "algorithm",
            "agents",
            "seed",
            "steps",
            "stop_reason",
            "first_discovery_step",
            "victim_discovery_steps",
            "coverage",
            "coverage_steps",
            "agent_steps",
            "p_ea",
            "q_ee",
        ] {
            assert!(sim.get(key).is_some(), "sim --json has {key}");
        }
        for key in ["width", "height", "free_cells", "reachable_cells", "victims", "fdp", "fdo"] {
            assert!(sim["field"].get(key).is_some(), "sim --json field has {key}");
        }
        for key in ["50", "60", "90", "95", "100"] {
            assert!(sim["coverage_steps"].get(key).is_some());
        }
        assert_eq!(sim["field"]["victims"], generated["victims"]);
        let trace = sim["coverage_trace"].as_array().unwrap();
        assert_eq!(trace.len() as u64, sim["steps"].as_u64().unwrap() / 10 + 1, "step 0 and every 10th");
    }
    assert!(fdps.windows(2).all(|w| w[0] == w[1]));
}

#[test]
fn fdp_band_fields_land_inside_the_band() {
    let dir = tmp("band");
    for seed in 0..6 {
        let p = dir.join(format!("f{seed}.ron"));
        let out = usar(&[
            "generate",
            "--size",
            "33x33",
            "--seed",
            &seed.to_string(),
            "--fdp-band",
            "2.45..2.75",
            "--out",
            p.to_str().unwrap(),
            "--json",
        ]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let fdp = v["fdp"].as_f64().unwrap();
        assert!((2.45..=2.75).contains(&fdp), "seed {seed}: FDP {fdp}");
    }
}

#[test]
fn malformed_scenarios_name_file_line_and_column() {
    let dir = tmp("malformed");
    let out_dir = dir.join("out");
    let bad = write(&dir.join("bad.ron"), "Scenario(\n    name: \"x\",\n    fields: [Generate(size: (33, 33)],\n)");
    let out = usar(&["run", bad.to_str().unwrap(), "--out", out_dir.to_str().unwrap()]);
    assert_bad_input(&out, &format!("{}:3:", bad.display()));
    assert!(!out_dir.exists(), "nothing written on bad input");

    let unknown = write(&dir.join("unknown.ron"), &SMALL.replace("runs: 7,", "runs: 7,\n    colour: 3,"));
    let out = usar(&["run", unknown.to_str().unwrap(), "--out", out_dir.to_str().unwrap()]);
    assert_bad_input(&out, "colour");
    assert_bad_input(&out, &format!("{}:6:", unknown.display()));
    assert!(!out_dir.exists());

    let out = usar(&["validate", unknown.to_str().unwrap()]);
    assert_bad_input(&out, "colour");
    let out = usar(&["validate", write(&dir.join("ok.ron"), SMALL).to_str().unwrap()]);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("3 fields x 1 goals x 7 runs x 2 teams = 42 runs"));
}

#[test]
fn impossible_fields_and_teams_are_bad_input() {
    let dir = tmp("impossible");
    let field = dir.join("f.ron");
    let f = field.to_str().unwrap();
    assert_bad_input(&usar(&["generate", "--size", "0x33", "--out", f]), "at least 1");
    assert_bad_input(&usar(&["generate", "--size", "33x33", "--victims", "4", "--out", f]), "between 1 and 3");
    assert!(!field.exists(), "no field file written on bad input");
    assert_bad_input(&usar(&["generate", "--size", "33x33", "--out", dir.join("f.bmp").to_str().unwrap()]), "unsupported field format");

    let tiny = write(&dir.join("tiny.map"), "type octile\nheight 2\nwidth 3\nmap\n...\n@@@\n");
    let t = tiny.to_str().unwrap();
    assert_bad_input(&usar(&["sim", "--field", t, "--agents", "4"]), "only 3 free cells");
    let scenario = write(
        &dir.join("s.ron"),
        &SMALL
            .replace("Generate(size: (20, 20), count: 3, victims: 1, generators: 2)", "File(\"tiny.map\")")
            .replace("agents: 3", "agents: 9"),
    );
    let out_dir = dir.join("out");
    assert_bad_input(&usar(&["run", scenario.to_str().unwrap(), "--out", out_dir.to_str().unwrap()]), "only 3 free cells");
    assert!(!out_dir.exists());

    assert_bad_input(&usar(&["sim", "--field", dir.join("missing.ron").to_str().unwrap()]), "missing.ron: cannot read");
    assert_bad_input(&usar(&["run", dir.join("missing.ron").to_str().unwrap(), "--out", out_dir.to_str().unwrap()]), "cannot read");

    let bad_map = write(&dir.join("bad.map"), "type octile\nheight 2\nwidth 3\nmap\n...\n@x@\n");
    assert_bad_input(&usar(&["fd", bad_map.to_str().unwrap()]), "bad.map:6:2: unknown map cell 'x'");
    let bad_field = write(&dir.join("bad.ron"), "Field(width: 3, height: 1, entrance: (0, 0), rows: [\"...\"], victims: [], extra: 1)");
    assert_bad_input(&usar(&["fd", bad_field.to_str().unwrap()]), "bad.ron:1:");
}

#[test]
fn no_arguments_without_a_display_runs_the_quickstart_headless() {
    let out = Command::new(env!("CARGO_BIN_EXE_usar")).env_remove("DISPLAY").env_remove("WAYLAND_DISPLAY").output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("scenario quickstart"), "{stdout}");
    assert!(stdout.contains("brw-3"));
}

/// A `DISPLAY` that is empty or names no X server, or a Wayland socket alone (this build
/// draws through X11), is no display: `usar gui` says so in one line (exit 2) and bare
/// `usar` runs the quickstart headless, where winit used to panic (exit 101).
#[cfg(feature = "gui")]
#[test]
fn a_display_that_answers_nowhere_is_no_display() {
    let quickstart = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/quickstart.ron");
    for (display, wayland) in [(Some(""), None), (Some(":987"), None), (Some("unix:986.0"), None), (None, Some("wayland-nowhere"))] {
        let with = |args: &[&str]| {
            let mut c = Command::new(env!("CARGO_BIN_EXE_usar"));
            c.args(args).env_remove("DISPLAY").env_remove("WAYLAND_DISPLAY");
            if let Some(d) = display {
                c.env("DISPLAY", d);
            }
            if let Some(w) = wayland {
                c.env("WAYLAND_DISPLAY", w);
            }
            c.output().unwrap()
        };
        let gui = with(&["gui", quickstart.to_str().unwrap()]);
        let stderr = String::from_utf8_lossy(&gui.stderr);
        assert_eq!(gui.status.code(), Some(2), "DISPLAY={display:?} WAYLAND_DISPLAY={wayland:?}: {stderr}");
        assert!(stderr.starts_with("error: no display") && stderr.lines().count() == 1, "{stderr}");
        let bare = with(&[]);
        assert!(bare.status.success(), "bare usar, DISPLAY={display:?}: {}", String::from_utf8_lossy(&bare.stderr));
        assert!(String::from_utf8_lossy(&bare.stdout).contains("scenario quickstart"));
    }
}

#[test]
fn every_scene_validates_and_the_documented_example_parses() {
    let scenes = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let mut count = 0;
    for entry in std::fs::read_dir(&scenes).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "ron") {
            let out = usar(&["validate", path.to_str().unwrap()]);
            assert!(out.status.success(), "{}: {}", path.display(), String::from_utf8_lossy(&out.stderr));
            count += 1;
        }
    }
    // 22 experiments, thesis.ron, the quickstart and the app's two.
    assert_eq!(count, 22 + 1 + 1 + 2, "every .ron of scenes/ validated");
    // The thesis list names every experiment scene (all but the quickstart and the app's).
    let thesis = std::fs::read_to_string(scenes.join("thesis.ron")).unwrap();
    for entry in std::fs::read_dir(&scenes).unwrap() {
        let name = entry.unwrap().file_name().into_string().unwrap();
        let experiment = name.ends_with(".ron") && !["thesis.ron", "quickstart.ron"].contains(&name.as_str()) && !name.starts_with("app_");
        assert!(!experiment || thesis.contains(&format!("\"{name}\"")), "scenes/thesis.ron does not list {name}");
    }
    let listed = usar(&["validate", scenes.join("thesis.ron").to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&listed.stdout).contains("22 scenes"));
    let docs = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/scenarios.md")).unwrap();
    let example = docs.split("```ron\n").nth(1).and_then(|s| s.split("```").next()).expect("a RON example");
    usar::scenario::ScenarioFile::parse(example.as_bytes(), Path::new("docs/scenarios.md")).expect("the example parses");
}

/// Every strategy, with each error model, on a 30×30 field until the team is done or 5000
/// steps: the run ends by the rule it reports; every strategy but BRW, ANT, and TREE, EANT
/// and DAEA as the dissertation ran them (a random walk from each exhausted parent, weights
/// without visit counts, covered ground walked until U ≥ 1: they end only with a complete
/// memory, which may take longer) ends
/// by itself without errors — the Oracle at the victim, Frontier knowing every cell, the
/// others having stood on every reachable cell; and the error models change the runs of memory-based teams
/// only (SPEC §5: they act on the memory's dead reckoning).
#[test]
fn sim_runs_every_strategy_with_each_error_model() {
    let algorithms =
        ["brw", "ant", "tree", "oracle", "brick-mortar", "hybrid-brick-mortar", "frontier", "daea", "edaea", "eant", "teslisma"];
    for algorithm in algorithms {
        let mut outcomes = Vec::new();
        for errors in [&[][..], &["--odometry", "15"][..], &["--slip", "0.15", "--kidnap", "50"][..]] {
            let mut args = vec!["sim", "--size", "30x30", "--algorithm", algorithm, "--agents", "3", "--seed", "4"];
            args.extend_from_slice(&["--stop", "team-done", "--max-steps", "5000", "--json"]);
            args.extend_from_slice(errors);
            let out = usar(&args);
            assert!(out.status.success(), "{algorithm} {errors:?}: {}", String::from_utf8_lossy(&out.stderr));
            let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
            assert_eq!(json["algorithm"], algorithm);
            let (steps, reason) = (json["steps"].as_u64().unwrap(), json["stop_reason"].as_str().unwrap());
            let agent_steps: Vec<u64> = json["agent_steps"].as_array().unwrap().iter().map(|s| s.as_u64().unwrap()).collect();
            assert_eq!(agent_steps.len(), 3, "{algorithm} {errors:?}");
            assert!(
                agent_steps.iter().all(|&s| s <= steps) && agent_steps[0] > 0,
                "{algorithm} {errors:?}: {agent_steps:?} in {steps} steps"
            );
            match reason {
                "max-steps" => assert_eq!(steps, 5000, "{algorithm} {errors:?}"),
                "team-done" => assert!(steps < 5000, "{algorithm} {errors:?}"),
                other => panic!("{algorithm} {errors:?}: stopped by {other}"),
            }
            if errors.is_empty() {
                // DAEA by l.1317 leaves its reward mode only once every neighbour earns −1
                // (U ≥ 1): it ends by itself, with its memory complete, later than 5000 steps.
                if algorithm == "daea" && reason == "team-done" {
                    assert_eq!(json["coverage"], 1.0, "daea: done means every reachable cell stood on");
                }
                let knows_when_done = !["brw", "ant", "tree", "eant", "daea"].contains(&algorithm);
                if knows_when_done || ["brw", "ant"].contains(&algorithm) {
                    assert_eq!(reason == "team-done", knows_when_done, "{algorithm} without errors: {reason}");
                }
                if knows_when_done && !["oracle", "frontier"].contains(&algorithm) {
                    assert_eq!(json["coverage"], 1.0, "{algorithm}: done means every reachable cell stood on");
                }
            }
            outcomes.push(json);
        }
        let memory: usar::strategy::Algorithm = algorithm.parse().unwrap();
        if memory.uses_memory() {
            assert!(outcomes[1] != outcomes[0] && outcomes[2] != outcomes[0], "{algorithm}: the error models change the run");
        } else {
            assert!(outcomes.iter().all(|o| *o == outcomes[0]), "{algorithm} keeps no memory: the error models do not act on it");
        }
    }
    assert_bad_input(&usar(&["sim", "--size", "30x30", "--algorithm", "tree", "--slip", "0.9"]), "slip");
    assert_bad_input(&usar(&["sim", "--size", "30x30", "--algorithm", "tree", "--odometry", "0"]), "odometry");
    assert_bad_input(&usar(&["sim", "--size", "30x30", "--algorithm", "ant", "--neighbourhood", "6"]), "neighbourhood");
}

#[test]
fn import_and_export_convert_maps_and_refuse_bad_input() {
    let dir = tmp("maps");
    let map =
        write(&dir.join("room.map"), "type octile\nheight 6\nwidth 8\nmap\n@@@@@@@@\n@......@\n@..@@..@\n@..@@..@\n@......@\n@@@@@@@@\n");
    let field = dir.join("room.ron");
    let out = usar(&["import", map.to_str().unwrap(), "--out", field.to_str().unwrap(), "--victim", "3,2"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stdout).contains("8x6 cells"), "{}", String::from_utf8_lossy(&out.stdout));
    for (format, name) in [("ros", "room.yaml"), ("stage", "room.world"), ("png", "back.png"), ("map", "back.map")] {
        let target = dir.join(name);
        let out = usar(&["export", field.to_str().unwrap(), "--format", format, "--out", target.to_str().unwrap()]);
        assert!(out.status.success(), "{format}: {}", String::from_utf8_lossy(&out.stderr));
        assert!(target.exists());
    }
    assert!(dir.join("room.pgm").exists() && dir.join("room.png").exists(), "images beside the YAML and the world");
    // The PNG and MovingAI exports read back as the field itself: cells, entrance, victim.
    let imported = usar::field::files::load(&field).unwrap();
    assert_eq!(imported.victims(), &[bevy::math::IVec2::new(3, 2)]);
    for name in ["back.png", "back.map"] {
        assert_eq!(usar::field::files::load(&dir.join(name)).unwrap(), imported, "{name} read back");
    }
    // The world names its bitmap, which is the field's pathways in white.
    let world = std::fs::read_to_string(dir.join("room.world")).unwrap();
    assert!(world.contains("room.png") && world.contains("8x6 cells"), "{world}");
    let bitmap = image::open(dir.join("room.png")).unwrap().to_luma8();
    let white = bitmap.pixels().filter(|p| p.0[0] == 255).count();
    assert_eq!(white, imported.free_cells(), "one white pixel per pathway cell");
    let json = usar(&["sim", "--field", dir.join("room.yaml").to_str().unwrap(), "--algorithm", "oracle", "--agents", "1", "--json"]);
    let json: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    assert_eq!(json["field"]["victims"], serde_json::json!([[3, 2]]), "the ROS export keeps the victim");

    assert_bad_input(&usar(&["export", field.to_str().unwrap(), "--format", "gif", "--out", "x.gif"]), "unknown export format");
    assert_bad_input(&usar(&["export", field.to_str().unwrap(), "--format", "ros", "--out", "x.png"]), ".yaml");
    let crop = usar(&["import", map.to_str().unwrap(), "--out", dir.join("c.ron").to_str().unwrap(), "--crop", "0,0,20,2"]);
    assert_bad_input(&crop, "does not fit");
    assert!(!dir.join("c.ron").exists(), "nothing written on bad input");
    assert_bad_input(&usar(&["import", dir.join("none.map").to_str().unwrap(), "--out", "x.ron"]), "none.map");
}

/// `usar bench` (the usar side of benches/peers/run): per-run figures as JSON, each run the
/// same as a fresh `usar sim` with its seed (a reset world is a new world), and a clear error
/// for a missing map.
#[test]
fn bench_times_runs_that_match_fresh_simulations() {
    let dir = tmp("bench");
    let map = dir.join("f.map");
    let out = usar(&["generate", "--size", "25x25", "--generators", "2", "--seed", "4", "--out", map.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let m = map.to_str().unwrap();
    for model in ["brw", "ant"] {
        let out = usar(&["bench", "--map", m, "--model", model, "--agents", "4", "--runs", "3", "--seed", "7", "--json"]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(json["implementation"], "usar");
        let runs = json["runs"].as_array().unwrap();
        assert_eq!(runs.len(), 3);
        for (i, run) in runs.iter().enumerate() {
            let seed = (7 + i).to_string();
            let sim = usar(&["sim", "--field", m, "--algorithm", model, "--agents", "4", "--seed", &seed, "--json"]);
            let sim: serde_json::Value = serde_json::from_slice(&sim.stdout).unwrap();
            assert_eq!(run["discovery"], sim["first_discovery_step"], "{model} seed {seed}");
            assert_eq!(run["steps"], sim["steps"]);
            let agent_steps: u64 = sim["agent_steps"].as_array().unwrap().iter().map(|s| s.as_u64().unwrap()).sum();
            assert_eq!(run["agent_steps"].as_u64(), Some(agent_steps));
            assert!(run["seconds"].as_f64().unwrap() > 0.0);
        }
    }
    let budget = usar(&["bench", "--map", m, "--runs", "2", "--stop", "max-steps", "--max-steps", "300"]);
    let text = String::from_utf8_lossy(&budget.stdout);
    assert!(budget.status.success() && text.contains("M agent-steps/s") && text.contains("set-up"), "{text}");
    assert_bad_input(&usar(&["bench", "--map", dir.join("missing.map").to_str().unwrap()]), "missing.map");
}

/// `usar sim` builds its run from a `RunSpec` as scenarios and the app do; the same flags give,
/// byte for byte, what they gave when it built its own `RunConfig` (tests/golden/, written by
/// the binary as it stood then; `sim_edaea_errors.json` rewritten since, when slipping EDAEA
/// agents began to confirm their visits by their belief, issue 19, and again when EDAEA took
/// the text's random frontier goal and fixed sequence end points, issue 21, and when EDAEA
/// took eq 5.9's unbounded V, O = 1 and the Λ gate and DAEA's second mode its l.1317 words,
/// issue 37 — `sim_edaea_errors_former.json` is the file before that, which the four former
/// readings give byte for byte; the readings a run records are checked apart, issue 20).
#[test]
fn sim_flags_give_the_runs_they_gave_before_the_run_spec() {
    let base = ["sim", "--size", "33x33", "--generators", "2", "--seed", "4", "--stop", "team-done"];
    let errors = ["--odometry", "15", "--slip", "0.15", "--kidnap", "50", "--max-steps", "5000", "--json"];
    let former = [
        errors.as_slice(),
        &["--reading", "edaea-horizon=two-step", "--reading", "edaea-observation=window-against-memory"],
        &["--reading", "edaea-reward-gate=lambda-and-new-ground", "--reading", "daea-second-mode=no-gain"],
    ]
    .concat();
    let shared = ["--shared-memory", "--neighbourhood", "4", "--battery", "200", "--trace-every", "25", "--max-steps", "3000", "--json"];
    let cases: [(&str, u32, &[&str], &str); 5] = [
        ("brick-mortar", 3, &[], "sim_brick_mortar.txt"),
        ("brick-mortar", 3, &["--json"], "sim_brick_mortar.json"),
        ("edaea", 3, &errors, "sim_edaea_errors.json"),
        ("edaea", 3, &former, "sim_edaea_errors_former.json"),
        ("ant", 4, &shared, "sim_ant_shared_battery.json"),
    ];
    for (algorithm, agents, extra, golden) in cases {
        let agents = agents.to_string();
        let mut args = base.to_vec();
        args.extend_from_slice(&["--algorithm", algorithm, "--agents", &agents]);
        args.extend_from_slice(extra);
        let out = usar(&args);
        assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
        let want = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden").join(golden)).unwrap();
        let mut got = String::from_utf8_lossy(&out.stdout).into_owned();
        if golden.ends_with(".json") {
            // The goldens predate the readings a run records (issue 20): every default here.
            let mut json: serde_json::Value = serde_json::from_str(&got).unwrap();
            let readings = json.as_object_mut().unwrap().remove("readings").expect("sim --json records its readings");
            let mut defaults = usar::scenario::readings::record("sim", &usar::scenario::RunSpec::default());
            for pick in extra.iter().skip_while(|a| **a != "--reading").filter(|a| a.contains('=')) {
                let (name, value) = pick.split_once('=').unwrap();
                defaults.insert(name.to_string(), value.to_string());
            }
            assert_eq!(readings, serde_json::json!(defaults));
            got = json.to_string() + "\n";
        }
        assert_eq!(got, want, "usar {}", args.join(" "));
    }
}

/// `usar sim --memory-map` writes the team's merged memory (the mother's eq 6.6 map): read
/// back pixel by pixel it is the map the same run built in the library gives, and, TREE
/// having stood on every reachable cell without errors, it holds each of them free and
/// decides no cell wrongly.
#[test]
fn the_memory_map_is_the_mothers_map_of_the_run() {
    use usar::field::{CellKind, files};
    let dir = tmp("memory_map");
    let field = dir.join("f.ron");
    let out = usar(&["generate", "--size", "25x25", "--generators", "2", "--seed", "6", "--out", field.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let yaml = dir.join("memory.yaml");
    let args = ["sim", "--field", field.to_str().unwrap(), "--algorithm", "tree", "--agents", "2", "--seed", "3", "--stop", "team-done"];
    let out = usar(&[&args[..], &["--memory-map", yaml.to_str().unwrap()]].concat());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));

    let map = std::sync::Arc::new(files::load(&field).unwrap());
    let spec = usar::scenario::RunSpec { stop: usar::StopRule::TeamDone, ..Default::default() };
    let config = spec.run_config(&usar::scenario::Team { algorithm: usar::strategy::Algorithm::Tree, agents: 2, name: None });
    let mut sim = usar::Sim::new(map.clone(), config, 3).unwrap();
    let outcome = sim.run();
    assert_eq!(outcome.covered_cells, map.reachable_cells());
    let mother = usar::mother::team_map(sim.world()).unwrap();

    let pgm = std::fs::read(dir.join("memory.pgm")).unwrap();
    let (w, h) = (map.width() as usize, map.height() as usize);
    let header = format!("P5\n# usar\n{w} {h}\n255\n");
    assert!(pgm.starts_with(header.as_bytes()) && pgm.len() == header.len() + w * h, "a {w}x{h} PGM");
    let pixels = &pgm[header.len()..];
    let reachable = map.reachable();
    let mut free = 0;
    for (i, &reachable) in reachable.iter().enumerate() {
        let p = map.pos(i);
        let pixel = pixels[(h - 1 - p.y as usize) * w + p.x as usize];
        let belief = match pixel {
            254 => Some(true),
            0 => Some(false),
            205 => None,
            other => panic!("pixel {other} at {p:?}"),
        };
        assert_eq!(belief, mother.belief(p), "{p:?}: the written map against the mother's");
        assert!(!reachable || belief == Some(true), "reachable {p:?} not free in the memory map");
        assert!(belief.is_none_or(|f| f == (map.kind(p) == Some(CellKind::Free))), "{p:?} decided wrongly");
        free += (belief == Some(true)) as usize;
    }
    assert_eq!(free, map.reachable_cells(), "free in the map: exactly the reachable cells");
    let yaml_text = std::fs::read_to_string(&yaml).unwrap();
    assert!(yaml_text.starts_with("image: memory.pgm\n") && yaml_text.contains("mode: trinary"), "{yaml_text}");

    assert_bad_input(&usar(&[&args[..], &["--memory-map", dir.join("m.png").to_str().unwrap()]].concat()), "a ROS map is a .yaml file");
    let b = dir.join("b.yaml");
    let brw = ["sim", "--field", field.to_str().unwrap(), "--algorithm", "brw", "--memory-map", b.to_str().unwrap()];
    assert_bad_input(&usar(&brw), "keeps no memory");
}
