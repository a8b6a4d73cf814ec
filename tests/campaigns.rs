//! Campaigns beyond one process (issue 6): shards merged give exactly the unsharded rows, and
//! a campaign killed with SIGKILL and resumed loses and duplicates nothing.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn usar(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_usar")).args(args).output().expect("usar runs")
}

fn ok(args: &[&str]) {
    let out = usar(args);
    assert!(out.status.success(), "usar {args:?}: {}", String::from_utf8_lossy(&out.stderr));
}

/// A scratch directory under the target directory, empty.
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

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
    // A shard missing, or given twice, is refused with a one-line error.
    let twice = usar(&["merge", &parts[0], &parts[0], &parts[1], &parts[2], "--out", dir.join("m2").to_str().unwrap()]);
    assert_eq!(twice.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&twice.stderr).contains("more than one"));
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
    assert!(json["fitted"]["r2"].as_f64().unwrap() >= json["dissertation"]["r2"].as_f64().unwrap(), "least squares fits its own data best");
    // A directory without a journal is bad input, named.
    let none = usar(&["report", dir.to_str().unwrap()]);
    assert_eq!(none.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&none.stderr).contains("runs.jsonl"));
}
