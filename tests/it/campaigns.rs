//! Campaigns beyond one process (issue 6): shards merged give exactly the unsharded rows, and
//! a campaign killed with SIGKILL and resumed loses and duplicates nothing.

use crate::support::{ok, scratch, usar};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// A campaign of BRW and ANT teams on small fields, `runs` runs per field.
fn scenario(dir: &Path, runs: u32) -> String {
    let path = dir.join("campaign.ron");
    std::fs::write(
        &path,
        format!(
            "Scenario(name: \"shards\", seed: 9, fields: [Generate(size: (24, 24), count: 5, victims: 1, generators: 2)], \
             goals: 2, runs: {runs}, teams: [Team(algorithm: Brw, agents: 2), Team(algorithm: Ant, agents: 2)], \
             stop: FirstVictim, max_steps: 100000)"
        ),
    )
    .unwrap();
    path.display().to_string()
}

fn read(path: PathBuf) -> Vec<u8> {
    std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn three_shards_merged_give_the_unsharded_runs_byte_for_byte() {
    let dir = scratch("shards");
    let scene = scenario(&dir, 7);
    let whole = dir.join("whole");
    ok(&["run", &scene, "--out", whole.to_str().unwrap(), "-q"]);
    let mut parts = Vec::new();
    for i in 1..=3 {
        let part = dir.join(format!("part{i}"));
        ok(&["run", &scene, "--out", part.to_str().unwrap(), "--shard", &format!("{i}/3"), "--threads", "1", "-q"]);
        parts.push(part.display().to_string());
    }
    // Each shard holds about a third, and together all: 5 fields x 2 goals x 7 runs x 2 teams.
    let rows = |p: &Path| String::from_utf8(read(p.join("runs.csv"))).unwrap().lines().count() - 1;
    let sizes: Vec<usize> = parts.iter().map(|p| rows(Path::new(p))).collect();
    assert_eq!(sizes.iter().sum::<usize>(), 140);
    assert!(sizes.iter().all(|&n| (46..=47).contains(&n)), "{sizes:?}");
    let merged = dir.join("merged");
    ok(&["merge", &parts[2], &parts[0], &parts[1], "--out", merged.to_str().unwrap()]);
    for file in ["runs.csv", "summary.csv", "comparisons.csv", "correlations.csv", "pmf.csv", "fields.csv"] {
        assert!(read(whole.join(file)) == read(merged.join(file)), "{file} differs");
    }
    // A shard missing, or given twice (its directory named twice, or a copy of it), is
    // refused with a one-line error.
    let twice = usar(&["merge", &parts[0], &parts[0], &parts[1], &parts[2], "--out", dir.join("m2").to_str().unwrap()]);
    assert_eq!(twice.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&twice.stderr).contains("named twice"));
    let copy = dir.join("copy");
    std::fs::create_dir_all(&copy).unwrap();
    std::fs::copy(Path::new(&parts[0]).join("runs.jsonl"), copy.join("runs.jsonl")).unwrap();
    let again = usar(&["merge", &parts[0], copy.to_str().unwrap(), &parts[1], &parts[2], "--out", dir.join("m2").to_str().unwrap()]);
    assert_eq!(again.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&again.stderr).contains("more than one"), "{}", String::from_utf8_lossy(&again.stderr));
    let short = usar(&["merge", &parts[0], &parts[1], "--out", dir.join("m3").to_str().unwrap()]);
    assert_eq!(short.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&short.stderr).contains("in none of the directories"));
}

#[test]
fn a_campaign_killed_and_resumed_loses_and_duplicates_no_run() {
    let dir = scratch("resume");
    let scene = scenario(&dir, 400);
    let whole = dir.join("whole");
    ok(&["run", &scene, "--out", whole.to_str().unwrap(), "-q"]);
    let killed = dir.join("killed");
    let journal = killed.join("runs.jsonl");
    let mut child = Command::new(env!("CARGO_BIN_EXE_usar"))
        .args(["run", &scene, "--out", killed.to_str().unwrap(), "-q"])
        .stdout(Stdio::null())
        .spawn()
        .unwrap();
    // SIGKILL once a few hundred runs are in the journal, mid-campaign.
    let start = Instant::now();
    loop {
        let lines = std::fs::read(&journal).map_or(0, |b| b.iter().filter(|&&c| c == b'\n').count());
        if lines > 300 {
            break;
        }
        assert!(start.elapsed() < Duration::from_secs(120), "the campaign never got going");
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(!killed.join("runs.csv").exists(), "killed before the end: no runs.csv yet");
    let held = String::from_utf8(read(journal.clone())).unwrap().lines().count() - 1;
    assert!(held < 8000, "killed mid-way ({held} of 8000 runs held)");
    let resumed = usar(&["run", &scene, "--out", killed.to_str().unwrap(), "--resume"]);
    assert!(resumed.status.success(), "{}", String::from_utf8_lossy(&resumed.stderr));
    assert!(String::from_utf8_lossy(&resumed.stderr).contains("resuming:"));
    assert!(read(whole.join("runs.csv")) == read(killed.join("runs.csv")), "resumed runs.csv differs from the uninterrupted one");
    assert!(read(whole.join("summary.csv")) == read(killed.join("summary.csv")));
    // Resuming a finished campaign runs nothing and changes nothing.
    ok(&["run", &scene, "--out", killed.to_str().unwrap(), "--resume", "-q"]);
    assert!(read(whole.join("runs.csv")) == read(killed.join("runs.csv")));
    // Another scenario's directory is not resumed into.
    let other = scenario(&scratch("resume_other"), 3);
    let wrong = usar(&["run", &other, "--out", killed.to_str().unwrap(), "--resume"]);
    assert_eq!(wrong.status.code(), Some(2));
}

#[test]
fn report_and_benchmark_fit_read_a_campaign_directory() {
    let dir = scratch("report");
    let scene = scenario(&dir, 6);
    let out = dir.join("out");
    ok(&["run", &scene, "--out", out.to_str().unwrap(), "-q"]);
    ok(&["report", out.to_str().unwrap()]);
    let md = String::from_utf8(read(out.join("report.md"))).unwrap();
    for section in ["## Teams", "## First discovery against FDP", "## Teams compared (Welch's t-test", "| brw-2 |", "| ant-2 |"] {
        assert!(md.contains(section), "report.md lacks {section}");
    }
    for plot in ["discovery_vs_fdp", "pmf"] {
        let png = read(out.join("plots").join(format!("{plot}.png")));
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{plot}.png is a PNG");
        assert!(png.len() > 5_000, "{plot}.png has a drawing in it");
        let svg = String::from_utf8(read(out.join("plots").join(format!("{plot}.svg")))).unwrap();
        assert!(svg.contains("<svg") && svg.contains("brw-2"), "{plot}.svg has its legend");
    }
    let fit = usar(&["fit-benchmark", out.to_str().unwrap(), "--json"]);
    assert!(fit.status.success(), "{}", String::from_utf8_lossy(&fit.stderr));
    let json: serde_json::Value = serde_json::from_slice(&fit.stdout).unwrap();
    assert_eq!(json["team"], "brw-2");
    assert_eq!(json["fitted"]["fields"], 5);
    // W worked out here from runs.csv (the BRW team's mean first discovery per field) and
    // each field's 1 / P(f) (eq 4.11): ordinary least squares of y on x, in closed form.
    let campaign = usar::campaign::Campaign::prepare(usar::scenario::ScenarioFile::load(Path::new(&scene)).unwrap()).unwrap();
    let csv = String::from_utf8(read(out.join("runs.csv"))).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (field_col, team_col, found_col) = (col("field"), col("team_name"), col("first_discovery_step"));
    let (mut xs, mut ys) = (Vec::new(), Vec::new());
    for f in &campaign.fields {
        let found: Vec<f64> = csv
            .lines()
            .skip(1)
            .map(|l| l.split(',').collect::<Vec<_>>())
            .filter(|r| r[field_col] == f.index.to_string() && r[team_col] == "brw-2" && !r[found_col].is_empty())
            .map(|r| r[found_col].parse().unwrap())
            .collect();
        // H = 2 − FDP, the default reading `benchmark-h` (SPEC §8).
        xs.push(1.0 / usar::metrics::benchmark::psd(f.map.free_cells(), f.map.cell_count(), f.complexity.fdp));
        ys.push(found.iter().sum::<f64>() / found.len() as f64);
    }
    let n = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    let w1 = sxy / sxx;
    let w = (my - w1 * mx, w1);
    let close = |a: &serde_json::Value, b: f64| (a.as_f64().unwrap() - b).abs() <= 1e-9 * b.abs().max(1.0);
    assert!(close(&json["fitted"]["w"][0], w.0) && close(&json["fitted"]["w"][1], w.1), "fitted W {} against {w:?}", json["fitted"]["w"]);
    // The dissertation's W (64, 42) as stated, scored on the same fields: R² = 1 − SSres / SStot.
    assert_eq!(json["dissertation"]["w"], serde_json::json!([64.0, 42.0]));
    let r2 = |w: (f64, f64)| {
        let ss_res: f64 = xs.iter().zip(&ys).map(|(x, y)| (y - w.0 - w.1 * x).powi(2)).sum();
        1.0 - ss_res / ys.iter().map(|y| (y - my).powi(2)).sum::<f64>()
    };
    assert!(close(&json["dissertation"]["r2"], r2((64.0, 42.0))), "{} against {}", json["dissertation"]["r2"], r2((64.0, 42.0)));
    assert!(close(&json["fitted"]["r2"], r2(w)));
    // A directory without a journal is bad input, named.
    let none = usar(&["report", dir.to_str().unwrap()]);
    assert_eq!(none.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&none.stderr).contains("runs.jsonl"));
}

/// `usar thesis` on a list of two scenes: one of them named like a dissertation scene, so
/// its claim is in the index, and one of one's own; then a second scene cut short (its
/// journal truncated, its outputs gone) and finished by `--resume`, the first left as it was.
#[test]
fn thesis_runs_a_list_of_scenes_into_one_report_and_resumes() {
    let dir = scratch("thesis");
    std::fs::write(
        dir.join("a.ron"),
        "Scenario(name: \"fig3_5_fdp_vs_brw\", seed: 2, fields: [Generate(size: (20, 20), count: 4, victims: 1, generators: 2)], \
         runs: 3, teams: [Team(algorithm: Brw, agents: 2)], stop: FirstVictim, max_steps: 100000)",
    )
    .unwrap();
    std::fs::write(
        dir.join("b.ron"),
        "Scenario(name: \"mine\", seed: 5, fields: [Generate(size: (20, 20), count: 2, victims: 1, generators: 2)], \
         runs: 5, teams: [Team(algorithm: Ant, agents: 2), Team(algorithm: Tree, agents: 2)], stop: FirstVictim, max_steps: 100000)",
    )
    .unwrap();
    let list = dir.join("list.ron");
    std::fs::write(&list, "Thesis(name: \"Two scenes\", scenes: [\"a.ron\", \"b.ron\"])").unwrap();
    let out = dir.join("out");
    let (l, o) = (list.to_str().unwrap(), out.to_str().unwrap());
    ok(&["thesis", l, "--out", o, "-q"]);
    let index = String::from_utf8(read(out.join("report.md"))).unwrap();
    let (tally, index) = index.split_once("\n\n").unwrap();
    // Its two claims' verdicts, counted: four fields decide them, not the hand.
    let verdicts = index
        .lines()
        .filter(|l| l.starts_with("| a |"))
        .map(|l| l.rsplit(" | ").next().unwrap().trim_end_matches(" |").to_string())
        .collect::<Vec<_>>();
    let n = |v: &str| verdicts.iter().filter(|x| *x == v).count();
    assert_eq!(verdicts.len(), 2, "{index}");
    assert_eq!(
        tally,
        format!("claims: 2 — {} reproduced, {} partly, {} not, 0 sanity checks", n("reproduced"), n("partly"), n("not")),
        "the report opens with its verdicts' tally"
    );
    assert!(index.starts_with("# Two scenes\n"), "{index}");
    assert!(index.contains("| `") && index.contains("a.ron` | 12 |") && index.contains("b.ron` | 20 |"), "runs per scene: {index}");
    assert!(index.contains("[a](a/report.md)") && index.contains("[b](b/report.md)"));
    // The claim of the scene named fig3_5_fdp_vs_brw, with r as its correlations.csv has it.
    let correlations = String::from_utf8(read(out.join("a/correlations.csv"))).unwrap();
    let r: f64 = correlations.lines().find(|l| l.contains(",fdp,")).unwrap().split(',').nth(4).unwrap().parse().unwrap();
    assert!(
        index.contains(&format!("| a | brw mean discovery against FDP | positive (§3.2.2, Fig 3.5, l.844) | r = {r:+.3} (p = ")),
        "{index}"
    );
    assert!(out.join("a/claims.csv").exists() && !out.join("b/claims.csv").exists(), "claims.csv where there are claims");
    assert!(!index.contains("| b |"), "a scene of one's own has no claims");
    let timings = String::from_utf8(read(out.join("timings.csv"))).unwrap();
    let rows: Vec<&str> = timings.lines().collect();
    assert_eq!(rows.len(), 3);
    assert!(
        rows[0] == "scene,runs,wall_seconds,ablation_seconds" && rows[1].starts_with("a,12,") && rows[2].starts_with("b,20,"),
        "{timings}"
    );
    for scene in ["a", "b"] {
        assert!(out.join(scene).join("report.md").exists() && out.join(scene).join("runs.csv").exists(), "{scene}");
    }
    // Run again without --resume: refused, nothing changed.
    let again = usar(&["thesis", l, "--out", o, "-q"]);
    assert_eq!(again.status.code(), Some(2), "{}", String::from_utf8_lossy(&again.stderr));
    assert!(String::from_utf8_lossy(&again.stderr).contains("already holds results"));

    // Cut b short: its journal back to the header and 7 runs, its outputs gone.
    let (a_runs, b_runs) = (read(out.join("a/runs.csv")), read(out.join("b/runs.csv")));
    let journal = String::from_utf8(read(out.join("b/runs.jsonl"))).unwrap();
    usar::campaign::clear_outputs(&out.join("b")).unwrap();
    std::fs::write(out.join("b/runs.jsonl"), journal.lines().take(8).map(|l| format!("{l}\n")).collect::<String>()).unwrap();
    let resumed = usar(&["thesis", l, "--out", o, "--resume"]);
    assert!(resumed.status.success(), "{}", String::from_utf8_lossy(&resumed.stderr));
    assert!(String::from_utf8_lossy(&resumed.stderr).contains("resuming:"), "{}", String::from_utf8_lossy(&resumed.stderr));
    assert!(read(out.join("a/runs.csv")) == a_runs, "a, complete, is left as it was");
    assert!(read(out.join("b/runs.csv")) == b_runs, "b resumed gives the runs it gave whole");
    let journal_after = String::from_utf8(read(out.join("b/runs.jsonl"))).unwrap();
    assert_eq!(journal_after.lines().count(), 1 + 20, "the 13 missing runs added, none twice");
    let timings_after = String::from_utf8(read(out.join("timings.csv"))).unwrap();
    let manifest: serde_json::Value = serde_json::from_slice(&read(out.join("a/manifest.json"))).unwrap();
    let recorded = format!("a,12,{:.1},", manifest["wall_seconds"].as_f64().unwrap());
    assert_eq!(timings_after.lines().nth(1), Some(recorded.as_str()), "a keeps the wall time its manifest recorded");
}

/// `usar estimate-params` (§4.3.2) where n and P̄ follow by hand. One TREE agent (a
/// depth-first search scanning east first) on a corridor east from the entrance (0,0):
/// at (4,0) a branch goes north to the victim, but east comes first, so the agent walks the
/// dead end (5..9,0) and back before going north; it sees the victim from (4,3).
/// Visits: (0..3,0) once, (4,0) twice, (5..8,0) twice, (9,0) once, (4,1..3) once: 13
/// reachable cells, 5 of them revisited once. So every run's largest revisit count is 1
/// (n = 1), and P̄ = 5 / 13 with n = 1 (or n = 7); with n = 0 nothing counts.
#[test]
fn estimate_params_re_derives_n_and_p_bar_on_a_field_worked_out_by_hand() {
    let dir = scratch("estimate");
    let rows = ["@@@@VV@@@@", "@@@@VV@@@@", "@@@@.@@@@@", "@@@@.@@@@@", "@@@@.@@@@@", ".........."];
    let field = usar::field::files::from_rows(&rows).unwrap();
    assert_eq!((field.entrance(), field.reachable_cells()), (bevy::math::IVec2::ZERO, 13));
    usar::field::files::save(&field, &dir.join("corridor.ron")).unwrap();
    let scene = dir.join("corridor_scene.ron");
    std::fs::write(
        &scene,
        "Scenario(name: \"corridor\", seed: 1, fields: [File(\"corridor.ron\")], runs: 3, \
         teams: [Team(algorithm: Tree, agents: 1)], stop: FirstVictim, max_steps: 1000, \
         readings: {\"tree-random-step\": \"strict\"})",
    )
    .unwrap();
    let s = scene.to_str().unwrap();
    let estimate = |extra: &[&str]| -> serde_json::Value {
        let mut args = vec!["estimate-params", s, "--json"];
        args.extend_from_slice(extra);
        let out = usar(&args);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(json.as_array().unwrap().len(), 1, "one team");
        json[0].clone()
    };
    let e = estimate(&[]);
    assert_eq!(e["team"], "tree-1");
    assert_eq!((e["n"].as_u64(), e["p_bar_n"].as_u64()), (Some(1), Some(1)));
    assert_eq!(e["fastest_revisits"], serde_json::json!([1]));
    assert_eq!((e["runs"].as_u64(), e["runs_found"].as_u64()), (Some(3), Some(3)));
    assert_eq!(e["run_revisits"], serde_json::json!([1, 1, 1]));
    assert!((e["p_bar"].as_f64().unwrap() - 5.0 / 13.0).abs() < 1e-12, "{e}");
    let seven = estimate(&["--n", "7"]);
    assert_eq!((seven["n"].as_u64(), seven["p_bar_n"].as_u64()), (Some(1), Some(7)), "n is still the estimate");
    assert!((seven["p_bar"].as_f64().unwrap() - 5.0 / 13.0).abs() < 1e-12);
    let zero = estimate(&["--n", "0"]);
    assert_eq!(zero["p_bar"].as_f64(), Some(0.0));
    // With --out the campaign's results and estimate.json are written too.
    let out = dir.join("out");
    ok(&["estimate-params", s, "--out", out.to_str().unwrap()]);
    let written: serde_json::Value = serde_json::from_slice(&read(out.join("estimate.json"))).unwrap();
    assert_eq!(written[0], e);
    assert_eq!(String::from_utf8(read(out.join("runs.csv"))).unwrap().lines().count(), 1 + 3);
}
