//! Campaign directories under concurrency, changed inputs, corrupted journals, `--force`, a
//! full disk and closed streams (issue 18; docs/reliability.md).

use crate::support::{bad, ok, s, usar};
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn scratch(name: &str) -> PathBuf {
    crate::support::scratch(&format!("integrity-{name}"))
}

/// A campaign of `runs` BRW runs per field on generated fields, or on `field` if given.
fn campaign(dir: &Path, runs: u32, field: Option<&str>) -> String {
    let fields = match field {
        Some(f) => format!("File(\"{f}\")"),
        None => "Generate(size: (30, 30), count: 4, generators: 2)".into(),
    };
    let path = dir.join("c.ron");
    let text = format!(
        "Scenario(name: \"c\", seed: 5, fields: [{fields}], runs: {runs}, teams: [Team(algorithm: Brw, agents: 2)], stop: FirstVictim)"
    );
    std::fs::write(&path, text).unwrap();
    s(&path)
}

fn lines(path: &Path) -> usize {
    std::fs::read_to_string(path).map_or(0, |t| t.lines().count())
}

fn wait_for(what: &str, mut done: impl FnMut() -> bool) {
    let start = Instant::now();
    while !done() {
        assert!(start.elapsed() < Duration::from_secs(60), "timed out waiting for {what}");
        std::thread::sleep(Duration::from_millis(5));
    }
}

#[test]
fn two_runs_on_one_directory_at_once_one_is_refused_and_the_other_matches_a_lone_run() {
    let dir = scratch("concurrent");
    let scenario = campaign(&dir, 60, None);
    let (out, lone) = (dir.join("out"), dir.join("lone"));
    let mut first = Command::new(env!("CARGO_BIN_EXE_usar"))
        .args(["run", &scenario, "--out", &s(&out), "-q"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    wait_for("the first run's lock", || std::fs::read_to_string(out.join(".usar.lock")).is_ok_and(|t| !t.is_empty()));
    // The first run is stopped while the second tries, so it cannot have ended first: no race.
    let signal = |sig| {
        // SAFETY: kill sends a signal to the child this test started; no memory is involved.
        assert_eq!(unsafe { libc::kill(first.id() as i32, sig) }, 0);
    };
    signal(libc::SIGSTOP);
    let second = usar(&["run", &scenario, "--out", &s(&out), "--resume", "-q"]);
    signal(libc::SIGCONT);
    let status = first.wait().unwrap();
    let mut stderr = String::new();
    first.stderr.take().unwrap().read_to_string(&mut stderr).unwrap();
    assert!(status.success(), "{stderr}");
    bad(&second, "in use by process");
    ok(&["run", &scenario, "--out", &s(&lone), "-q"]);
    assert_eq!(std::fs::read(out.join("runs.csv")).unwrap(), std::fs::read(lone.join("runs.csv")).unwrap());
    assert_eq!(lines(&out.join("runs.jsonl")), 1 + 4 * 60, "header and every run once");
    ok(&["run", &scenario, "--out", &s(&out), "--resume", "-q"]);
}

#[test]
fn a_field_file_changed_between_shards_or_before_resume_is_refused_naming_it() {
    let dir = scratch("changed");
    let map = dir.join("m.map");
    ok(&["generate", "--size", "30x30", "--seed", "1", "--out", &s(&map)]);
    let scenario = campaign(&dir, 6, Some("m.map"));
    let (a, b) = (dir.join("a"), dir.join("b"));
    ok(&["run", &scenario, "--shard", "1/2", "--out", &s(&a), "-q"]);
    ok(&["generate", "--size", "30x30", "--seed", "2", "--out", &s(&map)]);
    ok(&["run", &scenario, "--shard", "2/2", "--out", &s(&b), "-q"]);
    bad(&usar(&["merge", &s(&a), &s(&b), "--out", &s(&dir.join("m"))]), "m.map changed");
    bad(&usar(&["run", &scenario, "--shard", "1/2", "--out", &s(&a), "--resume", "-q"]), "m.map changed");
    bad(&usar(&["report", &s(&a)]), "m.map changed");
}

#[test]
fn a_journal_with_a_run_twice_or_a_key_out_of_range_is_refused_by_resume_and_merge() {
    let dir = scratch("journal");
    let scenario = campaign(&dir, 3, None);
    let out = dir.join("out");
    ok(&["run", &scenario, "--out", &s(&out), "-q"]);
    let journal = out.join("runs.jsonl");
    let whole = std::fs::read_to_string(&journal).unwrap();
    let second = whole.lines().nth(1).unwrap().to_string();
    let mut reseeded: serde_json::Value = serde_json::from_str(&second).unwrap();
    reseeded["Run"]["seed"] = 7.into();
    let reseeded = whole.replacen(&second, &reseeded.to_string(), 1);
    let cases = [
        (format!("{whole}{second}\n"), "twice"),
        (whole.replacen("\"team\":0", "\"team\":99", 1), "not one of this campaign's"),
        (whole.replacen("\"run\":0", "\"run\":18446744073709551615", 1), "not one of this campaign's"),
        (reseeded, "has seed 7"),
    ];
    for (text, needle) in cases {
        std::fs::write(&journal, text).unwrap();
        bad(&usar(&["run", &scenario, "--out", &s(&out), "--resume", "-q"]), needle);
        bad(&usar(&["merge", &s(&out), "--out", &s(&dir.join("merged"))]), needle);
        bad(&usar(&["report", &s(&out)]), needle);
    }
    assert!(!dir.join("merged").join("runs.csv").exists());
}

#[test]
fn force_removes_the_old_outputs_before_its_journal_starts() {
    let dir = scratch("force");
    let scenario = campaign(&dir, 40, None);
    let out = dir.join("out");
    ok(&["run", &scenario, "--out", &s(&out), "-q"]);
    let before = lines(&out.join("runs.jsonl"));
    let mut forced = Command::new(env!("CARGO_BIN_EXE_usar"))
        .args(["run", &scenario, "--out", &s(&out), "--force", "-q"])
        .stdout(Stdio::null())
        .spawn()
        .unwrap();
    wait_for("the new journal", || (1..before).contains(&lines(&out.join("runs.jsonl"))));
    forced.kill().unwrap();
    forced.wait().unwrap();
    for old in ["runs.csv", "manifest.json", "summary.csv", "fields.csv", "fields"] {
        assert!(!out.join(old).exists(), "{old} of the old campaign left beside the new journal");
    }
    ok(&["run", &scenario, "--out", &s(&out), "--resume", "-q"]);
    assert!(out.join("runs.csv").exists());
}

#[test]
fn a_full_disk_leaves_no_temporary_files_and_exits_1_with_a_message() {
    let dir = scratch("full");
    let scenario = campaign(&dir, 2, None);
    let out = dir.join("out");
    // A file-size limit with SIGXFSZ ignored: a write past it fails with EFBIG, like a full disk.
    let script = format!("trap '' XFSZ; ulimit -f 16; exec {} run {scenario} --out {} -q", env!("CARGO_BIN_EXE_usar"), s(&out));
    let run = Command::new("sh").args(["-c", &script]).output().unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(1), "{stderr}");
    assert!(stderr.starts_with("error: ") && stderr.lines().count() == 1, "{stderr}");
    let left: Vec<String> = std::fs::read_dir(&out).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    assert!(!left.iter().any(|n| n.contains(".tmp-")), "temporary files left: {left:?}");
}

#[test]
fn a_closed_stdout_ends_quietly_with_exit_0() {
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let out = Command::new(env!("CARGO_BIN_EXE_usar"))
        .args(["sim", "--size", "20x20", "--json"])
        .stdout(writer)
        .stderr(Stdio::piped())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(out.stderr.is_empty(), "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn a_closed_stderr_neither_ends_a_campaign_nor_hides_the_exit_code() {
    let dir = scratch("stderr");
    let scenario = campaign(&dir, 2, None);
    let out = dir.join("out");
    let run = |args: &[&str]| {
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        Command::new(env!("CARGO_BIN_EXE_usar")).args(args).stdout(Stdio::null()).stderr(writer).status().unwrap()
    };
    // --resume on a fresh directory prints "resuming: …" to stderr at once.
    assert_eq!(run(&["run", &scenario, "--out", &s(&out), "--resume"]).code(), Some(0));
    assert!(out.join("runs.csv").exists());
    assert_eq!(run(&["validate", "/nonexistent.ron"]).code(), Some(2));
}
