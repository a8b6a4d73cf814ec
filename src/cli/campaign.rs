//! `usar run`, `usar merge` and `usar estimate-params`: campaigns, their shards and resumption
//! (SPEC §10).

use std::collections::HashSet;
use std::path::{Path, PathBuf};

use usar::campaign::{
    Campaign, DirLock, Entry, JOURNAL, Journal, Progress, Results, RunKey, RunPlan, Shard, benchmark_fit, clear_outputs, estimate_params,
    read_journal, write_results,
};
use usar::error::{Error, Result, write_atomically};
use usar::report::{RULE, tally};
use usar::scenario::ScenarioFile;
use usar::scenario::readings::Choices;

use super::readings::ReadingArgs;

/// Options of `usar run`.
#[derive(clap::Args, Debug)]
pub struct RunArgs {
    /// The scenario file (RON, docs/scenarios.md).
    pub scenario: PathBuf,
    /// The directory the results go into (created if needed).
    #[arg(long)]
    pub out: PathBuf,
    /// Only part I of N of the campaign (1 <= I <= N), e.g. one task of a SLURM job array;
    /// join the parts with `usar merge`.
    #[arg(long)]
    pub shard: Option<Shard>,
    /// Go on with the campaign in DIR: skip the runs its journal (runs.jsonl) already holds.
    #[arg(long, conflicts_with = "force")]
    pub resume: bool,
    #[command(flatten)]
    pub readings: ReadingArgs,
    #[command(flatten)]
    pub exec: Execution,
}

/// How a campaign command runs and writes.
#[derive(clap::Args, Debug, Clone, Copy)]
pub struct Execution {
    /// Worker threads (default: all cores; at most 256).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Overwrite results already in DIR.
    #[arg(long)]
    pub force: bool,
    /// No progress output.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Options of `usar merge`.
#[derive(clap::Args, Debug)]
pub struct MergeArgs {
    /// Directories written by `usar run --shard` (or parts of one campaign in any split).
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// The directory the merged results go into.
    #[arg(long)]
    pub out: PathBuf,
    /// The scenario file, if not at the path the shards recorded (its hash must match).
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// Overwrite results already in DIR.
    #[arg(long)]
    pub force: bool,
}

/// Options of `usar estimate-params`.
#[derive(clap::Args, Debug)]
pub struct EstimateArgs {
    /// The scenario file (RON), e.g. scenes/sec4_3_2_estimate_params.ron.
    pub scenario: PathBuf,
    /// Also write the campaign's results and estimate.json into DIR.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Compute P-bar for this n instead of the estimated one (e.g. 7, the dissertation's).
    #[arg(long)]
    pub n: Option<u32>,
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub readings: ReadingArgs,
    #[command(flatten)]
    pub exec: Execution,
}

/// Refuses to write into a directory that already holds results, unless forced; forced, the
/// old outputs are removed before anything new is written (call it with the lock held).
fn check_out_dir(out: &Path, force: bool, resumable: bool) -> Result<()> {
    refuse_results(out, force, resumable)?;
    if force {
        clear_outputs(out)?;
    }
    Ok(())
}

/// Refuses a directory that already holds results unless `force`; the hint names `--resume`
/// only for a command that has it (`resumable`).
fn refuse_results(out: &Path, force: bool, resumable: bool) -> Result<()> {
    if out.exists() && !out.is_dir() {
        return Err(Error::input(format!("{}: exists and is not a directory", out.display())));
    }
    let resume = if resumable { "--resume to go on, " } else { "" };
    for held in ["runs.csv", JOURNAL] {
        if out.join(held).exists() && !force {
            return Err(Error::input(format!(
                "{}: already holds results ({held}); use {resume}--force to overwrite, or another --out",
                out.display()
            )));
        }
    }
    Ok(())
}

pub(super) fn thread_count(threads: Option<usize>) -> Result<usize> {
    let cores = || std::thread::available_parallelism().map_or(1, |n| n.get()).min(usar::limits::MAX_THREADS as usize);
    let threads = threads.unwrap_or_else(cores);
    if threads == 0 {
        return Err(Error::input("--threads must be at least 1"));
    }
    usar::limits::at_most("--threads", threads as u64, usar::limits::MAX_THREADS)?;
    Ok(threads)
}

/// Runs what `plan` asks for with a progress display.
fn execute(campaign: &Campaign, exec: Execution, plan: &RunPlan) -> Result<Results> {
    let threads = thread_count(exec.threads)?;
    let progress = Progress::new(campaign.planned(plan).len() as u64, exec.quiet);
    campaign.run(threads, &progress, plan)
}

/// Runs (or resumes) a campaign into `args.out` and writes its outputs.
fn run_into(args: &RunArgs) -> Result<(Campaign, Results)> {
    let file = ScenarioFile::load(&args.scenario)?.picking(&args.readings.choices()?)?;
    run_file(file, args)
}

/// Runs (or resumes) the campaign of `file` (already loaded and picked; `args.scenario` and
/// `args.readings` unused) into `args.out` and writes its outputs.
pub(super) fn run_file(file: ScenarioFile, args: &RunArgs) -> Result<(Campaign, Results)> {
    let campaign = Campaign::prepare(file)?;
    let shard = args.shard.unwrap_or(Shard::WHOLE);
    let header = campaign.header(shard);
    let _lock = DirLock::acquire(&args.out)?;
    let (journal, earlier) = if args.resume && args.out.join(JOURNAL).exists() {
        let (journal, earlier) = Journal::resume(&args.out, &header)?;
        campaign.check_entries(&args.out.join(JOURNAL), Some(shard), &earlier)?;
        (journal, earlier)
    } else {
        check_out_dir(&args.out, args.exec.force, true)?;
        (Journal::create(&args.out, &header)?, Vec::new())
    };
    let done: HashSet<RunKey> = earlier
        .iter()
        .map(|e| match e {
            Entry::Run(r) => r.key,
            Entry::Failed(f) => f.key,
        })
        .collect();
    if args.resume && !args.exec.quiet {
        crate::note!(
            "resuming: {} runs done, {} to go",
            done.len(),
            campaign.planned(&RunPlan { shard, done: &done, journal: None }).len()
        );
    }
    let mut results = execute(&campaign, args.exec, &RunPlan { shard, done: &done, journal: Some(&journal) })?;
    results.add(earlier);
    results.sort();
    write_results(&campaign, &results, &args.out, &[shard])?;
    Ok((campaign, results))
}

/// `usar run`.
pub fn run(args: &RunArgs) -> Result<()> {
    let (campaign, results) = run_into(args)?;
    print!("{}", campaign.summary_text(&results));
    println!("results in {}", args.out.display());
    Ok(())
}

/// The dissertation's experiments as one campaign: `scenes/thesis.ron`.
#[derive(Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Thesis {
    name: String,
    /// Scene files, relative to the list's folder.
    scenes: Vec<PathBuf>,
}

impl Thesis {
    /// A list `thesis` can run: at least one scene, and no two sharing a file stem (each scene
    /// writes into `OUT/<stem>/`).
    fn check(&self, path: &Path) -> Result<()> {
        if self.scenes.is_empty() {
            return Err(Error::input(format!("{}: scenes: at least one scene is needed", path.display())));
        }
        let mut stems = std::collections::HashMap::new();
        for scene in &self.scenes {
            let stem = Self::stem(scene);
            if let Some(first) = stems.insert(stem.clone(), scene) {
                return Err(Error::input(format!(
                    "{}: scenes {} and {} would both write into {stem}/: rename one",
                    path.display(),
                    first.display(),
                    scene.display()
                )));
            }
        }
        Ok(())
    }

    /// The directory a scene's results go into, under `--out`.
    fn stem(scene: &Path) -> String {
        scene.file_stem().map_or("scene".into(), |s| s.to_string_lossy().into_owned())
    }
}

/// Options of `usar thesis`.
#[derive(clap::Args, Debug)]
pub struct ThesisArgs {
    /// The list of scenes.
    #[arg(default_value = "scenes/thesis.ron")]
    pub list: PathBuf,
    /// One directory per scene, and report.md over them all.
    #[arg(long)]
    pub out: PathBuf,
    /// Skip scenes already complete in DIR and resume a scene cut short.
    #[arg(long, conflicts_with = "force")]
    pub resume: bool,
    /// Also run every scene's ablation (`usar ablate`, at --ablate-scale) into DIR/SCENE/ablation/
    /// and link each from the report.
    #[arg(long)]
    pub ablate: bool,
    /// The share of each field group, of the goal placements and of the runs the ablations
    /// start from: a reduced copy is kept only where its defaults agree with the full scene
    /// (every claim's verdict, every team's mean steps inside the copy's interval, 95 % jointly
    /// over the teams), and the share doubles until they do.
    #[arg(long, default_value_t = 0.25, requires = "ablate")]
    pub ablate_scale: f64,
    /// The largest share the ablations may reach; a copy still disagreeing there is marked.
    #[arg(long, default_value_t = 1.0, requires = "ablate")]
    pub ablate_max_scale: f64,
    #[command(flatten)]
    pub readings: ReadingArgs,
    #[command(flatten)]
    pub exec: Execution,
}

impl ThesisArgs {
    /// The ablations' shares as given, refused before any scene runs: each in (0, 1], the
    /// start at most the largest (a share out of range is never run as its nearest bound).
    fn check_scales(&self) -> Result<()> {
        for (flag, share) in [("--ablate-scale", self.ablate_scale), ("--ablate-max-scale", self.ablate_max_scale)] {
            if !(share > 0.0 && share <= 1.0) {
                return Err(Error::input(format!("{flag} {share}: must be in (0, 1]")));
            }
        }
        if self.ablate_scale > self.ablate_max_scale {
            return Err(Error::input(format!("--ablate-scale {} is over --ablate-max-scale {}", self.ablate_scale, self.ablate_max_scale)));
        }
        Ok(())
    }
}

/// Checks one scenario file: its schema, and that its field files load; returns its summary.
fn validate_scenario(path: &Path) -> Result<(String, usize)> {
    let file = ScenarioFile::load(path)?;
    file.inputs().map_err(|e| e.context(path.display()))?;
    for (i, source) in file.scenario.fields.iter().enumerate() {
        // A field file is checked with every team as the campaign will check it.
        let Some(map) = file.load_field(source).map_err(|e| e.context(path.display()))? else { continue };
        for (t, team) in file.scenario.teams.iter().enumerate() {
            let place = || format!("{}: fields[{i}], team {t}", path.display());
            file.scenario.check_team(team, map.kinds().len() as u64).map_err(|e| e.context(place()))?;
            file.scenario.run_config(team).validate(&map).map_err(|e| e.context(place()))?;
        }
    }
    let s = &file.scenario;
    let line = format!(
        "scenario '{}': {} fields x {} goals x {} runs x {} teams = {} runs",
        s.name,
        s.field_count(),
        s.goals,
        s.runs,
        s.teams.len(),
        s.run_count()
    );
    Ok((line, s.run_count()))
}

/// `usar validate`: a scenario, or a thesis list and every scene it names.
pub fn validate(path: &Path) -> Result<()> {
    let bytes = usar::error::read_input(path)?;
    let text = String::from_utf8_lossy(&bytes);
    let Ok(list) = ron::from_str::<Thesis>(&text) else {
        println!("ok: {}", validate_scenario(path)?.0);
        return Ok(());
    };
    list.check(path)?;
    let base = path.parent().unwrap_or(Path::new("."));
    let mut runs = 0;
    for scene in &list.scenes {
        let (line, n) = validate_scenario(&base.join(scene)).map_err(|e| e.context(path.display()))?;
        println!("  {line}");
        runs += n;
    }
    println!("ok: thesis '{}': {} scenes, {runs} runs", list.name, list.scenes.len());
    Ok(())
}

/// The top report's line on the readings: the defaults, or the ones picked.
fn readings_summary(picks: &Choices) -> String {
    if picks.is_empty() {
        "Every scene runs under the default readings (`usar readings`); each scene's report lists them.".into()
    } else {
        let picked: Vec<String> = picks.0.iter().map(ToString::to_string).collect();
        format!(
            "Readings picked beside the defaults (`usar readings`): **{}**; each scene's report lists those that act in it.",
            picked.join(", ")
        )
    }
}

/// `usar thesis`: every scene of the list run (or resumed), each with its report, and one
/// report.md over them with every scene's wall time and its claims beside the dissertation's.
pub fn thesis(args: &ThesisArgs) -> Result<()> {
    use std::fmt::Write as _;
    args.check_scales()?;
    let bytes = usar::error::read_input(&args.list)?;
    let text = std::str::from_utf8(&bytes).map_err(|e| Error::input(format!("{}: not UTF-8 text: {e}", args.list.display())))?;
    let list: Thesis = ron::from_str(text).map_err(|e| Error::input(format!("{}: {e}", args.list.display())))?;
    list.check(&args.list)?;
    let base = args.list.parent().unwrap_or(Path::new("."));
    let mut index = format!("# {}

Every experiment of the dissertation that usar runs (SPEC §9), each at the dissertation's sample size. Each scene's own report has its figures, tables and tests.

", list.name);
    let mut timings = String::from("scene,runs,wall_seconds,ablation_seconds\n");
    let mut claims = String::new();
    let mut verdicts = Vec::new();
    let mut ablations = Vec::new();
    let mut unablated = Vec::new();
    let _ = writeln!(index, "{}\n", readings_summary(&args.readings.choices()?));
    let _ = writeln!(index, "| scene | runs | wall time (s) | ablation (s) | report |\n| --- | --- | --- | --- | --- |");
    let started = std::time::Instant::now();
    let mut total = 0.0;
    for scene in &list.scenes {
        let path = base.join(scene);
        let stem = Thesis::stem(&path);
        let out = args.out.join(&stem);
        if !args.exec.quiet {
            crate::note!("{stem}: running");
        }
        let t = std::time::Instant::now();
        let run = RunArgs {
            scenario: path.clone(),
            out: out.clone(),
            shard: None,
            resume: args.resume,
            readings: ReadingArgs::default(), // the file is picked below, scene by scene
            exec: args.exec,
        };
        let done_before = args.resume && out.join("runs.csv").exists();
        // A scene finished by an earlier call keeps the wall time and threads its manifest
        // recorded; its outputs are written again from its journal.
        let recorded = || -> Option<(f64, usize)> {
            let m: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).ok()?).ok()?;
            Some((m["wall_seconds"].as_f64()?, m["threads"].as_u64()? as usize))
        };
        let (campaign, results) = if done_before {
            let _lock = DirLock::acquire(&out)?;
            let (c, mut r, shards) = load_runs(std::slice::from_ref(&out), Some(&path), &args.readings.choices()?)?;
            (r.wall_seconds, r.threads) = recorded().unwrap_or((f64::NAN, 0));
            write_results(&c, &r, &out, &shards)?;
            (c, r)
        } else {
            // Each scene runs under the picks that act in it.
            let mut file = ScenarioFile::load(&path)?;
            file.pick(&args.readings.choices()?);
            run_file(file, &run)?
        };
        let _lock = DirLock::acquire(&out)?;
        let seconds = if done_before { results.wall_seconds } else { t.elapsed().as_secs_f64() };
        total += seconds;
        usar::report::write_report(&campaign, &results, &out)?;
        let mut ablation_seconds = None;
        if args.ablate && (usar::report::has_claims(&campaign.file.scenario.name) || super::ablate::listed(&campaign.file)) {
            drop(_lock);
            let t = std::time::Instant::now();
            let (start, max, dir) = (args.ablate_scale, args.ablate_max_scale, out.join("ablation"));
            super::ablate::ablate_against(&campaign.file, (&campaign, &results), &dir, start, max, args.resume, args.exec)?;
            ablation_seconds = Some(super::ablate::spent(&dir, t.elapsed().as_secs_f64(), args.resume)?);
        }
        // An ablation in DIR, run now or by `usar ablate` before, is linked as it is.
        if out.join("ablation/ablation.md").is_file() {
            ablations.push(format!("- [{stem}]({stem}/ablation/ablation.md)"));
        } else if usar::report::has_claims(&campaign.file.scenario.name) {
            unablated.push(format!("`{stem}`"));
        }
        let ablated = ablation_seconds.map_or(String::new(), |a| format!("{a:.1}"));
        let _ =
            writeln!(index, "| `{}` | {} | {:.1} | {ablated} | [{stem}]({stem}/report.md) |", scene.display(), results.runs.len(), seconds);
        let _ = writeln!(timings, "{stem},{},{seconds:.1},{ablated}", results.runs.len());
        for c in usar::report::claims(&campaign, &results) {
            let _ = writeln!(claims, "| {stem} | {} | {} | {} | {} | {} |", c.what, c.dissertation, c.ours, c.difference, c.verdict);
            verdicts.push(c.verdict);
        }
    }
    let _ = writeln!(
        index,
        "\nTotal: {total:.1} s of the scenes' wall times on {} threads (scenes finished by an earlier call count with the time their manifests recorded; this call took {:.1} s).\n",
        thread_count(args.exec.threads)?,
        started.elapsed().as_secs_f64()
    );
    if !claims.is_empty() {
        let _ = writeln!(
            index,
            "## Beside the dissertation\n\n{RULE}\n\n| scene | claim | dissertation | usar | difference | verdict |\n| --- | --- | --- | --- | --- | --- |\n{claims}"
        );
    }
    if !ablations.is_empty() || !unablated.is_empty() {
        let _ = writeln!(
            index,
            "## Readings: what each does to the claims\n\nEach scene under its defaults and under each alternative of every reading that can move its claims (`usar ablate`; the scale is in each):\n\n{}\n",
            ablations.join("\n")
        );
    }
    // A scene with claims and no ablation in DIR is named, never left out silently.
    if !unablated.is_empty() {
        let _ = writeln!(index, "{NOT_ABLATED} {} (`usar thesis --resume --ablate` adds them).\n", unablated.join(", "));
    }
    write_atomically(&args.out.join("timings.csv"), timings.as_bytes())?;
    // The report opens with the tally of every claim's verdict.
    let index = format!("{}\n\n{index}", tally(verdicts));
    write_atomically(&args.out.join("report.md"), index.as_bytes())?;
    println!("wrote {}", args.out.join("report.md").display());
    Ok(())
}

/// How the report names the scenes with claims that have no ablation in its directory.
const NOT_ABLATED: &str = "Not ablated at this code:";

/// Reads the journals of `dirs` (one campaign, or shards of it) and the scenario they ran:
/// the campaign, its runs and the shards they came from. Refuses mixed scenarios, a scenario
/// changed since, and runs present twice.
fn load_runs(dirs: &[PathBuf], scenario: Option<&Path>, report_picks: &Choices) -> Result<(Campaign, Results, Vec<Shard>)> {
    let mut parts = Vec::new();
    let mut seen = Vec::new();
    for dir in dirs {
        let real = dir.canonicalize().unwrap_or_else(|_| dir.clone());
        if let Some(first) = seen.iter().find(|(r, _)| *r == real).map(|(_, d): &(PathBuf, &PathBuf)| *d) {
            return Err(Error::input(format!(
                "{}: named twice (also as {}): each directory's runs are read once",
                dir.display(),
                first.display()
            )));
        }
        seen.push((real, dir));
        let journal = dir.join(JOURNAL);
        if !journal.exists() {
            return Err(Error::input(format!("{}: no campaign journal ({JOURNAL}) in it", dir.display())));
        }
        let (header, entries, _) = read_journal(&journal)?;
        parts.push((dir, header, entries));
    }
    let first = parts[0].1.clone();
    for (dir, h, _) in &parts[1..] {
        if h.scenario_hash != first.scenario_hash {
            return Err(Error::input(format!(
                "{}: runs of scenario hash {}, not {} like {}",
                dir.display(),
                h.scenario_hash,
                first.scenario_hash,
                parts[0].0.display()
            )));
        }
    }
    let path = scenario.map_or_else(|| first.scenario_file.clone(), Path::to_path_buf);
    let mut file = ScenarioFile::load(&path)?;
    if file.hash != first.scenario_hash {
        return Err(Error::input(format!(
            "{}: hash {} differs from the runs' {}: the scenario changed since they ran{}",
            path.display(),
            file.hash,
            first.scenario_hash,
            if scenario.is_none() { " (--scenario gives its old copy)" } else { "" }
        )));
    }
    // The runs' readings, where --reading picked others than the file's when they ran.
    let picks = Choices::reaching(&file.scenario.spec, &first.readings).map_err(|e| e.context(parts[0].0.join(JOURNAL).display()))?;
    file.pick(&picks);
    file.pick(report_picks);
    let campaign = Campaign::prepare(file)?;
    for (dir, h, entries) in &parts {
        let journal = dir.join(JOURNAL);
        if let Some(why) = h.differs_from(&campaign.header(h.shard)) {
            return Err(Error::input(format!("{}: {why}", journal.display())));
        }
        campaign.check_entries(&journal, Some(h.shard), entries)?;
    }
    let shards: Vec<Shard> = parts.iter().map(|p| p.1.shard).collect();
    let mut results = Results { runs: Vec::new(), failed: Vec::new(), wall_seconds: 0.0, threads: 0 };
    for (_, _, entries) in parts {
        results.add(entries);
    }
    results.sort();
    if let Some(key) = results.duplicates().first() {
        return Err(Error::input(format!("run {key:?} is in more than one of the directories (a shard given twice?)")));
    }
    Ok((campaign, results, shards))
}

/// `usar merge`: the shards' journals joined into the outputs one unsharded run gives.
pub fn merge(args: &MergeArgs) -> Result<()> {
    refuse_results(&args.out, args.force, false)?;
    let _locks = DirLock::acquire_all(args.dirs.iter().map(PathBuf::as_path).chain([args.out.as_path()]))?;
    let (campaign, results, shards) = load_runs(&args.dirs, args.scenario.as_deref(), &Choices::default())?;
    let missing = campaign.run_count().saturating_sub(results.runs.len() + results.failed.len());
    if missing > 0 {
        let listed: Vec<String> = shards.iter().map(Shard::to_string).collect();
        return Err(Error::input(format!(
            "{missing} of the campaign's {} runs are in none of the directories (shards given: {}); run the missing shards first",
            campaign.run_count(),
            listed.join(", ")
        )));
    }
    check_out_dir(&args.out, args.force, false)?;
    let journal = Journal::create(&args.out, &campaign.header(Shard::WHOLE))?;
    for r in &results.runs {
        journal.append(&Entry::Run(Box::new(r.clone())))?;
    }
    for f in &results.failed {
        journal.append(&Entry::Failed(f.clone()))?;
    }
    write_results(&campaign, &results, &args.out, &shards)?;
    print!("{}", campaign.summary_text(&results));
    println!("merged {} directories into {}", args.dirs.len(), args.out.display());
    Ok(())
}

/// Options of `usar report`.
#[derive(clap::Args, Debug)]
pub struct ReportArgs {
    /// A directory written by `usar run` or `usar merge`.
    pub dir: PathBuf,
    /// The scenario file, if not at the path the runs recorded (its hash must match).
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// Report-stage readings (e.g. q-ee-units) to read the runs under.
    #[command(flatten)]
    pub readings: ReadingArgs,
}

/// `usar report`: report.md and plots/ in the campaign's directory.
pub fn report(args: &ReportArgs) -> Result<()> {
    let _lock = DirLock::acquire(&args.dir)?;
    let (campaign, results, _) = load_runs(std::slice::from_ref(&args.dir), args.scenario.as_deref(), &args.readings.choices()?)?;
    let path = usar::report::write_report(&campaign, &results, &args.dir)?;
    println!("wrote {} ({} runs)", path.display(), results.runs.len());
    Ok(())
}

/// Options of `usar fit-benchmark`.
#[derive(clap::Args, Debug)]
pub struct FitArgs {
    /// A directory written by `usar run` or `usar merge` with a BRW team.
    pub dir: PathBuf,
    /// The team to fit (its label, e.g. brw-3; default: the first BRW team).
    #[arg(long)]
    pub team: Option<String>,
    /// Ridge penalty on w1 (0: least squares, eq 4.15; finite, at least 0).
    #[arg(long, default_value_t = 0.0, value_parser = crate::parse_non_negative)]
    pub lambda: f64,
    /// The scenario file, if not at the path the runs recorded (its hash must match).
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub readings: ReadingArgs,
}

/// `usar fit-benchmark`: W of eq 4.13 re-estimated from the campaign's BRW runs, against the
/// dissertation's W = (64, 42) on the same fields; writes benchmark.json into the directory.
pub fn fit_benchmark(args: &FitArgs) -> Result<()> {
    use usar::metrics::benchmark;
    let _lock = DirLock::acquire(&args.dir)?;
    let (campaign, results, _) = load_runs(std::slice::from_ref(&args.dir), args.scenario.as_deref(), &args.readings.choices()?)?;
    let fit = benchmark_fit(&campaign, &results, args.team.as_deref(), args.lambda)?;
    let text = serde_json::to_string_pretty(&fit).map_err(|e| Error::internal(format!("JSON: {e}")))? + "\n";
    write_atomically(&args.dir.join("benchmark.json"), text.as_bytes())?;
    if args.json {
        print!("{text}");
        return Ok(());
    }
    let (ours, theirs) = (fit.fitted, fit.dissertation);
    println!(
        "{} over {} fields: W = ({:.1}, {:.1}), R² = {:.3}, mean error {:.1} steps; the dissertation's W = ({}, {}) on the same fields: R² = {:.3}, mean error {:.1} steps",
        fit.team,
        ours.fields,
        ours.w.0,
        ours.w.1,
        ours.r2,
        ours.mean_abs_error,
        benchmark::DISSERTATION_W.0,
        benchmark::DISSERTATION_W.1,
        theirs.r2,
        theirs.mean_abs_error
    );
    Ok(())
}

/// `usar estimate-params`.
pub fn estimate(args: &EstimateArgs) -> Result<()> {
    if let Some(out) = &args.out {
        refuse_results(out, args.exec.force, false)?;
    }
    let campaign = Campaign::prepare(ScenarioFile::load(&args.scenario)?.picking(&args.readings.choices()?)?)?;
    let _lock = args.out.as_deref().map(DirLock::acquire).transpose()?;
    if let Some(out) = &args.out {
        check_out_dir(out, args.exec.force, false)?;
    }
    let done = HashSet::new();
    let journal = args.out.as_ref().map(|out| Journal::create(out, &campaign.header(Shard::WHOLE))).transpose()?;
    let results = execute(&campaign, args.exec, &RunPlan { shard: Shard::WHOLE, done: &done, journal: journal.as_ref() })?;
    let estimates = estimate_params(&campaign, &results, args.n);
    let text = serde_json::to_string_pretty(&estimates).map_err(|e| Error::internal(format!("JSON: {e}")))?;
    if let Some(out) = &args.out {
        write_results(&campaign, &results, out, &[Shard::WHOLE])?;
        write_atomically(&out.join("estimate.json"), (text.clone() + "\n").as_bytes())?;
    }
    if args.json {
        println!("{text}");
        return Ok(());
    }
    for e in &estimates {
        println!(
            "{}: n = {} (the largest revisit count of each field's fastest run, the largest over {} fields); \
             P-bar = {:.3} with n = {} over {} runs ({} found the victim); each run's largest revisit count: \
             median {}, 90th percentile {}, max {}. The dissertation: n = 7, P-bar = 0.83.",
            e.team,
            e.n,
            e.fastest_revisits.len(),
            e.p_bar,
            e.p_bar_n,
            e.runs,
            e.runs_found,
            e.run_revisits[0],
            e.run_revisits[1],
            e.run_revisits[2]
        );
    }
    Ok(())
}
