//! Issue 38's defects, one test each, every one failing before its fix: what a hostile user
//! found after issue 18's round (docs/reliability.md, "Round two").

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::support::{bad, bad_flag, ok, s, scratch, usar};

/// A small BRW campaign in `dir`, `c.ron`, with `rest` appended to its scenario (the stop
/// rule is the first victim's unless `rest` sets one).
fn campaign(dir: &Path, rest: &str) -> String {
    let path = dir.join("c.ron");
    let text = format!(
        "Scenario(name: \"c\", seed: 5, fields: [Generate(size: (20, 20), count: 2, generators: 2)], runs: 2, \
         teams: [Team(algorithm: Brw, agents: 2)]{rest})"
    );
    std::fs::write(&path, text).unwrap();
    s(&path)
}

/// The campaign of [`campaign`] run into `dir/out`.
fn ran(dir: &Path) -> (String, std::path::PathBuf) {
    let scenario = campaign(dir, "");
    let out = dir.join("out");
    ok(&["run", &scenario, "--out", &s(&out), "--quiet"]);
    (scenario, out)
}

/// The journal's lines, the header edited by `edit`.
fn edit_header(out: &Path, edit: impl Fn(&mut serde_json::Value)) {
    let path = out.join("runs.jsonl");
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let mut header: serde_json::Value = serde_json::from_str(&lines[0]).unwrap();
    edit(&mut header);
    lines[0] = header.to_string();
    std::fs::write(&path, lines.join("\n") + "\n").unwrap();
}

#[test]
fn a_journal_header_of_zero_shards_or_part_zero_is_refused_by_every_reader() {
    let dir = scratch("defects-shard");
    let (_, out) = ran(&dir);
    for (field, value) in [("count", 0), ("index", 0), ("index", 3)] {
        edit_header(&out, |h| h["shard"][field] = value.into());
        for args in [vec!["report", &s(&out)], vec!["fit-benchmark", &s(&out)], vec!["merge", &s(&out), "--out", &s(&dir.join("m"))]] {
            bad(&usar(&args), "shard");
        }
        edit_header(&out, |h| h["shard"] = serde_json::json!({"index": 1, "count": 1}));
    }
}

#[test]
fn a_journal_header_without_readings_is_refused_and_one_records_the_program() {
    let dir = scratch("defects-readings");
    let (scenario, out) = ran(&dir);
    let header: serde_json::Value =
        serde_json::from_str(std::fs::read_to_string(out.join("runs.jsonl")).unwrap().lines().next().unwrap()).unwrap();
    assert_eq!(header["program"], format!("usar {}", env!("CARGO_PKG_VERSION")));
    edit_header(&out, |h| {
        h.as_object_mut().unwrap().remove("readings");
    });
    bad(&usar(&["report", &s(&out)]), "readings");
    bad(&usar(&["run", &scenario, "--out", &s(&out), "--resume"]), "readings");
}

#[test]
fn outcomes_no_run_can_have_are_refused_not_written_to_runs_csv() {
    let dir = scratch("defects-outcomes");
    let (_, out) = ran(&dir);
    let path = out.join("runs.jsonl");
    let good = std::fs::read_to_string(&path).unwrap();
    let edits: [(&str, fn(&mut serde_json::Value)); 3] = [
        ("covered cells", |o| o["covered_cells"] = (o["reachable_cells"].as_u64().unwrap() + 1).into()),
        ("victims", |o| o["victim_discovery_steps"].as_array_mut().unwrap().push(serde_json::json!(1))),
        ("an event at step", |o| o["coverage_steps"][0] = (o["steps"].as_u64().unwrap() + 5).into()),
    ];
    for (needle, edit) in edits {
        let mut lines: Vec<String> = good.lines().map(String::from).collect();
        let mut entry: serde_json::Value = serde_json::from_str(&lines[1]).unwrap();
        edit(&mut entry["Run"]["outcome"]);
        lines[1] = entry.to_string();
        std::fs::write(&path, lines.join("\n") + "\n").unwrap();
        let _ = std::fs::remove_file(out.join("runs.csv"));
        bad(&usar(&["report", &s(&out)]), needle);
        assert!(!out.join("runs.csv").exists(), "{needle}: nothing written");
    }
}

/// A run sampled at every step for longer than a journal line's trace budget keeps every other
/// sample and samples half as often: `run` exits 0 and what it wrote is read back, where a
/// line over the readers' 16 MiB used to leave a campaign that could never be reported.
#[test]
fn a_long_traced_run_writes_a_journal_line_every_reader_reads() {
    let dir = scratch("defects-trace");
    let path = dir.join("c.ron");
    std::fs::write(
        &path,
        "Scenario(name: \"c\", seed: 5, fields: [Generate(size: (20, 20))], teams: [Team(algorithm: Brw, agents: 10)], \
         stop: MaxSteps, max_steps: 120000, trace_every: 1)",
    )
    .unwrap();
    let out = dir.join("out");
    ok(&["run", &s(&path), "--out", &s(&out), "--quiet"]);
    ok(&["report", &s(&out)]);
    let journal = std::fs::read_to_string(out.join("runs.jsonl")).unwrap();
    let line = journal.lines().nth(1).unwrap();
    assert!(line.len() <= usar::limits::MAX_JOURNAL_LINE, "a journal line of {} bytes", line.len());
    let entry: serde_json::Value = serde_json::from_str(line).unwrap();
    let trace = entry["Run"]["outcome"]["coverage_trace"].as_array().unwrap();
    let steps: Vec<u64> = trace.iter().map(|s| s[0].as_u64().unwrap()).collect();
    let traces =
        entry["Run"]["outcome"]["coverage_trace"].to_string().len() + entry["Run"]["outcome"]["performance_trace"].to_string().len();
    assert!(traces <= usar::limits::MAX_TRACE_BYTES, "traces of {traces} bytes");
    let gaps: std::collections::BTreeSet<u64> = steps.windows(2).map(|w| w[1] - w[0]).collect();
    assert!(gaps.len() == 1 && *gaps.first().unwrap() > 1, "evenly spaced, coarser than every step: {gaps:?}");
    assert_eq!(steps.first(), Some(&0));
    assert!(120_000 - steps.last().unwrap() < *gaps.first().unwrap() * 2, "the whole run, to its end");
}

#[test]
fn counts_past_what_usar_can_hold_are_refused() {
    let dir = scratch("defects-counts");
    let field = dir.join("f.ron");
    ok(&["generate", "--size", "20x20", "--out", &s(&field)]);
    for agents in ["4294967295", "100000", "0"] {
        bad_flag(&usar(&["export", &s(&field), "--format", "stage", "--out", &s(&dir.join("w.world")), "--agents", agents]), "agents");
    }
    for runs in ["0", "1000000000", "18446744073709551615"] {
        bad_flag(&usar(&["bench", "--map", &s(&field), "--runs", runs]), "runs");
    }
    bad(&usar(&["run", &campaign(&dir, ""), "--out", &s(&dir.join("out")), "--threads", "100000"]), "--threads");
    let teams = vec!["Team(algorithm: Brw, agents: 1)"; 1000].join(", ");
    let many = dir.join("teams.ron");
    std::fs::write(&many, format!("Scenario(name: \"t\", fields: [Generate(size: (20, 20))], teams: [{teams}])")).unwrap();
    bad(&usar(&["validate", &s(&many)]), "teams");
}

#[test]
fn two_thesis_scenes_with_one_stem_or_none_at_all_are_refused_by_validate_and_thesis() {
    let dir = scratch("defects-thesis");
    for sub in ["a", "b"] {
        std::fs::create_dir_all(dir.join(sub)).unwrap();
        campaign(&dir.join(sub), "");
    }
    let list = dir.join("list.ron");
    std::fs::write(&list, "Thesis(name: \"t\", scenes: [\"a/c.ron\", \"b/c.ron\"])").unwrap();
    bad(&usar(&["validate", &s(&list)]), "both write into c/");
    bad(&usar(&["thesis", &s(&list), "--out", &s(&dir.join("out"))]), "both write into c/");
    assert!(!dir.join("out/c").exists(), "nothing run");
    std::fs::write(&list, "Thesis(name: \"t\", scenes: [])").unwrap();
    bad(&usar(&["validate", &s(&list)]), "at least one scene");
}

/// `thesis --ablate` refuses an ablation share out of (0, 1] before any scene runs, where 3
/// and 7 (and NaN) ran and were reported as 1, and 0 doubled for ever.
#[test]
fn thesis_ablation_shares_out_of_range_are_refused_not_run_as_their_bound() {
    let dir = scratch("defects-ablate-scale");
    campaign(&dir, "");
    let list = dir.join("list.ron");
    std::fs::write(&list, "Thesis(name: \"t\", scenes: [\"c.ron\"])").unwrap();
    let (out, list) = (dir.join("out"), s(&list));
    for (flags, needle) in [
        (vec!["--ablate-scale", "3"], "--ablate-scale 3: must be in (0, 1]"),
        (vec!["--ablate-scale", "0"], "--ablate-scale 0: must be in (0, 1]"),
        (vec!["--ablate-scale=nan"], "--ablate-scale NaN"),
        (vec!["--ablate-max-scale", "7"], "--ablate-max-scale 7: must be in (0, 1]"),
        (vec!["--ablate-scale", "0.5", "--ablate-max-scale", "0.25"], "--ablate-scale 0.5 is over --ablate-max-scale 0.25"),
    ] {
        let target = s(&out);
        let args = [vec!["thesis", list.as_str(), "--out", target.as_str(), "--ablate"], flags].concat();
        bad(&usar(&args), needle);
        assert!(!out.exists(), "{args:?}: nothing run");
    }
}

/// Under `ulimit -f` a write past the limit is an `error:` line and exit 1, and no temporary
/// file is left, where SIGXFSZ used to kill usar silently.
#[test]
fn a_file_size_limit_is_an_error_line_and_leaves_no_temporary_files() {
    let dir = scratch("defects-xfsz");
    let scenario = campaign(&dir, "");
    let out = dir.join("out");
    let run = Command::new("bash")
        .args(["-c", &format!("ulimit -f 2; exec \"$0\" run {scenario} --out {} --quiet", s(&out))])
        .arg(env!("CARGO_BIN_EXE_usar"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(1), "{stderr}");
    assert!(stderr.starts_with("error: ") && stderr.contains("too large"), "{stderr}");
    let left: Vec<String> = std::fs::read_dir(&out).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    assert!(left.iter().all(|n| !n.contains(".tmp-")), "temporary files left: {left:?}");
}

#[test]
fn a_symlink_planted_as_the_lock_file_is_refused_and_its_target_untouched() {
    let dir = scratch("defects-symlink");
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    let target = dir.join("precious.txt");
    std::fs::write(&target, "keep me").unwrap();
    std::os::unix::fs::symlink(&target, out.join(".usar.lock")).unwrap();
    bad(&usar(&["run", &campaign(&dir, ""), "--out", &s(&out)]), "symbolic link");
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "keep me");
}

#[test]
fn numbers_that_are_not_numbers_are_refused() {
    let dir = scratch("defects-nan");
    let field = dir.join("f.png");
    ok(&["generate", "--size", "20x20", "--out", &s(&dir.join("f.ron"))]);
    ok(&["export", &s(&dir.join("f.ron")), "--format", "png", "--out", &s(&field)]);
    for value in ["nan", "inf", "-0.1", "0"] {
        bad_flag(&usar(&["import", &s(&field), "--out", &s(&dir.join("g.ron")), &format!("--resolution={value}")]), "positive");
    }
    let (_, out) = ran(&dir);
    for value in ["nan", "-1", "inf"] {
        bad_flag(&usar(&["fit-benchmark", &s(&out), &format!("--lambda={value}")]), "at least 0");
    }
}

#[test]
fn a_fifo_as_a_field_is_refused_at_once() {
    let dir = scratch("defects-fifo");
    let fifo = dir.join("f.ron");
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let mut child = Command::new(env!("CARGO_BIN_EXE_usar")).args(["fd", &s(&fifo)]).stderr(Stdio::piped()).spawn().unwrap();
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > Duration::from_secs(30) {
            child.kill().unwrap();
            panic!("usar fd on a FIFO with no writer still waits after 30 s");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    bad(&child.wait_with_output().unwrap(), "FIFO");
}

#[test]
fn one_setting_given_twice_with_two_values_is_refused() {
    let dir = scratch("defects-twice");
    let scenario = campaign(&dir, "");
    let out = s(&dir.join("out"));
    bad(&usar(&["run", &scenario, "--out", &out, "--reading", "brw-turn=no-reversal", "--reading", "brw-turn=any"]), "two values");
    let twice = campaign(&dir, ", readings: {\"brw-turn\": \"no-reversal\", \"brw-turn\": \"any\"}");
    bad(&usar(&["validate", &twice]), "given twice");
    ok(&["generate", "--size", "20x20", "--out", &s(&dir.join("f.ron"))]);
    ok(&["export", &s(&dir.join("f.ron")), "--format", "ros", "--out", &s(&dir.join("m.yaml"))]);
    let yaml = std::fs::read_to_string(dir.join("m.yaml")).unwrap() + "resolution: 0.05\n";
    std::fs::write(dir.join("m.yaml"), yaml).unwrap();
    bad(&usar(&["fd", &s(&dir.join("m.yaml"))]), "resolution is given twice");
}

/// The memory cap counts what the team's grids can come to hold — at most the field, and at
/// most 9 cells a step of the run — not agents × cells: `usar sim --size 2048x2048
/// --algorithm ant --agents 100` (refused before; `bench` ran it in 0.73 GB) is accepted by
/// the same check in `validate`, while 1024 EDAEA agents on it for 10⁶ steps are refused in
/// `sim` before the field is generated (it used to generate for 5 s first), and accepted for
/// 100 steps.
#[test]
fn the_memory_cap_counts_what_memories_can_hold_and_refuses_before_generating() {
    let dir = scratch("defects-memory");
    let scene = |algorithm: &str, agents: u32| {
        let path = dir.join(format!("{algorithm}.ron"));
        let text = format!(
            "Scenario(name: \"m\", fields: [Generate(size: (2048, 2048), victims: 7, generators: 20)], teams: [Team(algorithm: {algorithm}, agents: {agents})])"
        );
        std::fs::write(&path, text).unwrap();
        s(&path)
    };
    ok(&["validate", &scene("Ant", 100)]);
    bad(&usar(&["validate", &scene("Edaea", 1024)]), "memory grids");
    let start = Instant::now();
    let edaea = usar(&["sim", "--size", "2048x2048", "--algorithm", "edaea", "--agents", "1024"]);
    let took = start.elapsed();
    bad(&edaea, "memory grids x cells they can hold");
    assert!(took < Duration::from_secs(3), "refused after {took:?}: before generating the field");
    let short = dir.join("short.ron");
    std::fs::write(&short, std::fs::read_to_string(scene("Edaea", 1024)).unwrap().replace("])", "], max_steps: 100)")).unwrap();
    ok(&["validate", &s(&short)]);
}

#[test]
fn a_png_larger_than_a_field_is_read_when_the_resolution_brings_it_within_one() {
    let dir = scratch("defects-png");
    // 2560 × 2048 pixels (over a field's 2²² cells, under a map's 2²⁵), all free but a
    // border: at 0.05 m a pixel into 0.1 m cells it is 1280 × 1024.
    let img = image::GrayImage::from_fn(2560, 2048, |x, y| image::Luma([if x == 0 || y == 0 || x == 2559 || y == 2047 { 0 } else { 255 }]));
    let png = dir.join("big.png");
    img.save(&png).unwrap();
    bad(&usar(&["fd", &s(&png)]), "limit");
    let out = ok(&["import", &s(&png), "--out", &s(&dir.join("f.ron")), "--resolution", "0.05", "--entrance", "5,5"]);
    assert!(String::from_utf8_lossy(&out.stdout).contains("1280x1024"), "{}", String::from_utf8_lossy(&out.stdout));
}

#[test]
fn messages_name_only_flags_that_exist_and_quote_input_within_bounds() {
    let dir = scratch("defects-messages");
    let (scenario, out) = ran(&dir);
    // merge and estimate-params have no --resume.
    let merged = dir.join("m");
    ok(&["merge", &s(&out), "--out", &s(&merged)]);
    let again = usar(&["merge", &s(&out), "--out", &s(&merged)]);
    bad(&again, "already holds results");
    assert!(!String::from_utf8_lossy(&again.stderr).contains("--resume"));
    // A directory named twice is named.
    bad(&usar(&["merge", &s(&out), &s(&out), "--out", &s(&dir.join("m2"))]), "named twice");
    // A 64 MiB line is not quoted whole.
    let huge = dir.join("huge.map");
    std::fs::write(&huge, format!("type octile\nheight 1\nwidth 1\nmap\n{}\n", "x".repeat(60 << 20))).unwrap();
    let err = usar(&["fd", &s(&huge)]);
    assert_eq!(err.status.code(), Some(2));
    assert!(err.stderr.len() < 4096, "an error line of {} bytes", err.stderr.len());
    // --help into a full device fails as any write does.
    let full = Command::new(env!("CARGO_BIN_EXE_usar")).arg("--help").stdout(std::fs::File::create("/dev/full").unwrap()).output().unwrap();
    assert_eq!(full.status.code(), Some(1), "--help > /dev/full: {}", String::from_utf8_lossy(&full.stderr));
    let _ = scenario;
}

#[test]
fn ablate_resume_over_a_variant_of_other_readings_is_refused_aloud() {
    let dir = scratch("defects-ablate");
    let scenario = campaign(&dir, "");
    let out = dir.join("abl");
    ok(&["ablate", &scenario, "--out", &s(&out), "--scale", "0.5", "--quiet"]);
    // Swap two variants' runs: each directory now holds another reading's journal.
    let variants: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.join("runs.jsonl").exists() && !p.ends_with("defaults"))
        .collect();
    assert!(variants.len() >= 2, "{variants:?}");
    let (a, b) = (variants[0].join("runs.jsonl"), variants[1].join("runs.jsonl"));
    let tmp = dir.join("swap");
    std::fs::rename(&a, &tmp).unwrap();
    std::fs::rename(&b, &a).unwrap();
    std::fs::rename(&tmp, &b).unwrap();
    bad(&usar(&["ablate", &scenario, "--out", &s(&out), "--scale", "0.5", "--resume", "--quiet"]), "readings");
}

/// Frames are encoded as they are drawn: 400 frames of 600 × 600 pixels (a 20×20 field at
/// scale 30) were 576 MB held at once; now the peak is a few frames.
#[test]
fn animate_holds_one_frame_not_every_frame() {
    let dir = scratch("defects-animate");
    let out = dir.join("a.png");
    let run = Command::new("/usr/bin/time")
        .args(["-f", "%M"])
        .arg(env!("CARGO_BIN_EXE_usar"))
        .args(["animate", "--size", "20x20", "--algorithm", "brw", "--agents", "2", "--stop", "max-steps", "--max-steps", "399"])
        .args(["--scale", "30", "--quiet", "--out", &s(&out)])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{stderr}");
    let peak_kb: u64 = stderr.lines().last().unwrap().trim().parse().unwrap();
    assert!(peak_kb < 200_000, "peak resident {peak_kb} kB for 400 frames of 1.44 MB");
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&out).unwrap()));
    let reader = decoder.read_info().unwrap();
    assert_eq!(reader.info().animation_control().map(|a| a.num_frames), Some(400), "every frame, the first before step 1");
}

/// docs/reliability.md's one writer per directory, held for every command that writes into
/// one: with the lock held (here by this process), `run`, `merge` (into its output and of
/// its inputs), `report`, `fit-benchmark`, `estimate-params --out` and `thesis` are each
/// refused at once, naming the holder, and nothing in the directory changes.
#[test]
fn every_command_that_writes_a_campaign_directory_takes_its_lock() {
    let dir = scratch("defects-locks");
    let (scenario, out) = ran(&dir);
    let held = usar::campaign::DirLock::acquire(&out).unwrap();
    let before: Vec<_> = std::fs::read_dir(&out).unwrap().map(|e| e.unwrap().path()).collect();
    let holder = format!("in use by process {}", std::process::id());
    let list = dir.join("list.ron");
    std::fs::write(&list, "Thesis(name: \"t\", scenes: [\"c.ron\"])").unwrap();
    let thesis_out = dir.join("thesis");
    std::fs::create_dir_all(&thesis_out).unwrap();
    let thesis_lock = usar::campaign::DirLock::acquire(&thesis_out.join("c")).unwrap();
    for args in [
        vec!["run", &scenario, "--out", &s(&out), "--resume"],
        vec!["merge", &s(&out), "--out", &s(&dir.join("merged"))],
        vec!["merge", &s(&dir.join("other")), "--out", &s(&out), "--force"],
        vec!["report", &s(&out)],
        vec!["fit-benchmark", &s(&out)],
        vec!["estimate-params", &scenario, "--out", &s(&out), "--force"],
        vec!["thesis", &s(&list), "--out", &s(&thesis_out)],
    ] {
        let refused = usar(&args);
        let stderr = String::from_utf8_lossy(&refused.stderr);
        assert_eq!(refused.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(&holder) || stderr.contains("no campaign journal"), "{args:?}: {stderr}");
    }
    let after: Vec<_> = std::fs::read_dir(&out).unwrap().map(|e| e.unwrap().path()).collect();
    assert_eq!(before, after);
    drop((held, thesis_lock));
}

/// docs/reliability.md's journal checks in `fit-benchmark` and `thesis`, merge refusing
/// another scenario, and a ROS map's image caught by its hash: promises that had no test.
#[test]
fn every_reader_checks_the_journal_and_the_inputs_it_ran_on() {
    let dir = scratch("defects-journal-readers");
    let (scenario, out) = ran(&dir);
    // A run twice in the journal: fit-benchmark refuses it as report and merge do.
    let journal = out.join("runs.jsonl");
    let good = std::fs::read_to_string(&journal).unwrap();
    let second = good.lines().nth(1).unwrap().to_string();
    std::fs::write(&journal, format!("{good}{second}\n")).unwrap();
    bad(&usar(&["fit-benchmark", &s(&out)]), "twice");
    std::fs::write(&journal, &good).unwrap();
    // thesis --resume over a scene whose journal was edited.
    let list = dir.join("list.ron");
    std::fs::write(&list, "Thesis(name: \"t\", scenes: [\"c.ron\"])").unwrap();
    let thesis = dir.join("thesis");
    ok(&["thesis", &s(&list), "--out", &s(&thesis), "--quiet"]);
    let scene_journal = thesis.join("c/runs.jsonl");
    let text = std::fs::read_to_string(&scene_journal).unwrap();
    std::fs::write(&scene_journal, format!("{text}{}\n", text.lines().nth(1).unwrap())).unwrap();
    bad(&usar(&["thesis", &s(&list), "--out", &s(&thesis), "--resume", "--quiet"]), "twice");
    // Shards of two scenarios do not merge.
    let other_dir = dir.join("other");
    std::fs::create_dir_all(&other_dir).unwrap();
    std::fs::write(other_dir.join("c.ron"), std::fs::read_to_string(&scenario).unwrap().replace("seed: 5", "seed: 6")).unwrap();
    ok(&["run", &s(&other_dir.join("c.ron")), "--out", &s(&other_dir.join("out")), "--quiet"]);
    bad(&usar(&["merge", &s(&out), &s(&other_dir.join("out")), "--out", &s(&dir.join("m"))]), "scenario hash");
    // A ROS map whose image changed after the runs: caught by the image's hash.
    let ros = dir.join("ros");
    std::fs::create_dir_all(&ros).unwrap();
    ok(&["generate", "--size", "20x20", "--out", &s(&ros.join("f.ron"))]);
    ok(&["export", &s(&ros.join("f.ron")), "--format", "ros", "--out", &s(&ros.join("m.yaml"))]);
    std::fs::write(
        ros.join("c.ron"),
        "Scenario(name: \"r\", seed: 1, fields: [File(\"m.yaml\")], runs: 2, teams: [Team(algorithm: Brw, agents: 1)], stop: FirstVictim)",
    )
    .unwrap();
    ok(&["run", &s(&ros.join("c.ron")), "--out", &s(&ros.join("out")), "--quiet"]);
    let image = std::fs::read_dir(&ros).unwrap().map(|e| e.unwrap().path()).find(|p| p.extension().is_some_and(|e| e == "pgm")).unwrap();
    let mut bytes = std::fs::read(&image).unwrap();
    *bytes.last_mut().unwrap() ^= 0xff;
    std::fs::write(&image, bytes).unwrap();
    bad(&usar(&["report", &s(&ros.join("out"))]), "changed");
}

/// The caps of docs/reliability.md's table that no test reached: victims of a field, the
/// cells of all fields × goals, a map's cells before resampling, and a journal line.
#[test]
fn each_cap_refuses_what_passes_it() {
    let dir = scratch("defects-caps");
    let scene = |fields: &str, rest: &str| {
        let path = dir.join("s.ron");
        std::fs::write(&path, format!("Scenario(name: \"s\", fields: [{fields}], teams: [Team(algorithm: Brw, agents: 1)]{rest})"))
            .unwrap();
        s(&path)
    };
    bad(&usar(&["validate", &scene("Generate(size: (100, 100), victims: 65)", "")]), "victims");
    bad(&usar(&["validate", &scene("Generate(size: (2048, 2048), count: 40)", ", goals: 2")]), "cells of fields x goals");
    let map = dir.join("m.map");
    std::fs::write(&map, "type octile\nheight 8192\nwidth 4097\nmap\n").unwrap();
    bad(&usar(&["fd", &s(&map)]), "limit");
    // A journal line longer than the readers' 16 MiB.
    let (_, out) = ran(&dir);
    let journal = out.join("runs.jsonl");
    let header = std::fs::read_to_string(&journal).unwrap().lines().next().unwrap().to_string();
    std::fs::write(&journal, format!("{header}\n{}\n", "x".repeat(usar::limits::MAX_JOURNAL_LINE + 1))).unwrap();
    bad(&usar(&["report", &s(&out)]), "longer than");
}
