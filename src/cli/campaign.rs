//! `usar run`, `usar merge` and `usar estimate-params`: campaigns, their shards and resumption
//! (SPEC §10).

use std::path::{Path, PathBuf};

use crate::campaign::{
    Campaign, DirLock, Execution, Results, Shard, Thesis, benchmark_fit, estimate_params, load_runs, merge_into, run_into, write_results,
};
use crate::error::{Error, Result, write_atomically};
use crate::report::{RULE, tally};
use crate::scenario::ScenarioFile;
use crate::scenario::readings::Choices;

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
    pub exec: ExecArgs,
}

/// How a campaign command runs and writes.
#[derive(clap::Args, Debug, Clone, Copy)]
pub struct ExecArgs {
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
    pub exec: ExecArgs,
}

pub(super) fn thread_count(threads: Option<usize>) -> Result<usize> {
    let cores = || std::thread::available_parallelism().map_or(1, |n| n.get()).min(crate::limits::MAX_THREADS as usize);
    let threads = threads.unwrap_or_else(cores);
    if threads == 0 {
        return Err(Error::input("--threads must be at least 1"));
    }
    crate::limits::at_most("--threads", threads as u64, crate::limits::MAX_THREADS)?;
    Ok(threads)
}

impl ExecArgs {
    /// The campaign library's execution of `shard`, resumed or not.
    pub fn execution(self, shard: Option<Shard>, resume: bool) -> Result<Execution> {
        let threads = thread_count(self.threads)?;
        Ok(Execution { shard: shard.unwrap_or(Shard::WHOLE), resume, force: self.force, threads, quiet: self.quiet })
    }
}

/// Runs (or resumes) the campaign of `file` (already loaded and picked; `args.scenario` and
/// `args.readings` unused) into `args.out` and writes its outputs.
pub(super) fn run_file(file: ScenarioFile, args: &RunArgs) -> Result<(Campaign, Results)> {
    run_into(file, &args.out, args.exec.execution(args.shard, args.resume)?)
}

/// `usar run`.
pub fn run(args: &RunArgs) -> Result<()> {
    let file = ScenarioFile::load(&args.scenario)?.picking(&args.readings.choices()?)?;
    let (campaign, results) = run_file(file, args)?;
    print!("{}", campaign.summary_text(&results));
    println!("results in {}", args.out.display());
    Ok(())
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
    pub exec: ExecArgs,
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
    let bytes = crate::error::read_input(path)?;
    let text = String::from_utf8_lossy(&bytes);
    let Some(list) = Thesis::parse(&text) else {
        println!("ok: {}", validate_scenario(path)?.0);
        return Ok(());
    };
    list.check(path)?;
    let mut runs = 0;
    for scene in list.scene_paths(path) {
        let (line, n) = validate_scenario(&scene).map_err(|e| e.context(path.display()))?;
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
    let list = Thesis::load(&args.list)?;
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
    for (scene, path) in list.scenes.iter().zip(list.scene_paths(&args.list)) {
        let stem = Thesis::stem(&path);
        let out = args.out.join(&stem);
        if !args.exec.quiet {
            note!("{stem}: running");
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
        crate::report::write_report(&campaign, &results, &out)?;
        let mut ablation_seconds = None;
        if args.ablate && (crate::report::has_claims(&campaign.file.scenario.name) || super::ablate::listed(&campaign.file)) {
            drop(_lock);
            let t = std::time::Instant::now();
            let (start, max, dir) = (args.ablate_scale, args.ablate_max_scale, out.join("ablation"));
            super::ablate::ablate_against(&campaign.file, (&campaign, &results), &dir, start, max, args.resume, args.exec)?;
            ablation_seconds = Some(super::ablate::spent(&dir, t.elapsed().as_secs_f64(), args.resume)?);
        }
        // An ablation in DIR, run now or by `usar ablate` before, is linked as it is.
        if out.join("ablation/ablation.md").is_file() {
            ablations.push(format!("- [{stem}]({stem}/ablation/ablation.md)"));
        } else if crate::report::has_claims(&campaign.file.scenario.name) {
            unablated.push(format!("`{stem}`"));
        }
        let ablated = ablation_seconds.map_or(String::new(), |a| format!("{a:.1}"));
        let _ =
            writeln!(index, "| `{}` | {} | {:.1} | {ablated} | [{stem}]({stem}/report.md) |", scene.display(), results.runs.len(), seconds);
        let _ = writeln!(timings, "{stem},{},{seconds:.1},{ablated}", results.runs.len());
        for c in crate::report::claims(&campaign, &results) {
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

/// `usar merge`: the shards' journals joined into the outputs one unsharded run gives.
pub fn merge(args: &MergeArgs) -> Result<()> {
    let (campaign, results) = merge_into(&args.dirs, &args.out, args.scenario.as_deref(), args.force)?;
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
    let path = crate::report::write_report(&campaign, &results, &args.dir)?;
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
    #[arg(long, default_value_t = 0.0, value_parser = super::parse_non_negative)]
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
    use crate::metrics::benchmark;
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
    let file = ScenarioFile::load(&args.scenario)?.picking(&args.readings.choices()?)?;
    let exec = args.exec.execution(None, false)?;
    let (campaign, results) = match &args.out {
        Some(out) => run_into(file, out, exec)?,
        None => {
            let campaign = Campaign::prepare(file)?;
            let results = campaign.run_whole(exec.threads, exec.quiet)?;
            (campaign, results)
        }
    };
    let estimates = estimate_params(&campaign, &results, args.n);
    let text = serde_json::to_string_pretty(&estimates).map_err(|e| Error::internal(format!("JSON: {e}")))?;
    if let Some(out) = &args.out {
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
