//! `usar run`, `usar merge` and `usar estimate-params`: campaigns, their shards and resumption
//! (SPEC §10).

use std::collections::HashSet;
use std::path::{Path, PathBuf};

use usar::campaign::{
    Campaign, Entry, JOURNAL, Journal, JournalHeader, Progress, Results, RunKey, RunPlan, Shard, estimate_params, read_journal,
    write_results,
};
use usar::error::{Error, Result, write_atomically};
use usar::scenario::ScenarioFile;

/// Options of `usar run`.
#[derive(clap::Args, Debug)]
pub struct RunArgs {
    pub scenario: PathBuf,
    #[arg(long)]
    pub out: PathBuf,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Only part I of N of the campaign (1 <= I <= N), e.g. one task of a SLURM job array;
    /// join the parts with `usar merge`.
    #[arg(long)]
    pub shard: Option<Shard>,
    /// Go on with the campaign in DIR: skip the runs its journal (runs.jsonl) already holds.
    #[arg(long, conflicts_with = "force")]
    pub resume: bool,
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
    pub scenario: PathBuf,
    /// Also write the campaign's results and estimate.json into DIR.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Compute P-bar for this n instead of the estimated one (e.g. 7, the dissertation's).
    #[arg(long)]
    pub n: Option<u32>,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Overwrite results already in DIR.
    #[arg(long)]
    pub force: bool,
    #[arg(long)]
    pub json: bool,
    /// No progress output.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Refuses to write into a directory that already holds results, unless forced.
fn check_out_dir(out: &Path, force: bool) -> Result<()> {
    if out.exists() && !out.is_dir() {
        return Err(Error::input(format!("{}: exists and is not a directory", out.display())));
    }
    for held in ["runs.csv", JOURNAL] {
        if out.join(held).exists() && !force {
            return Err(Error::input(format!(
                "{}: already holds results ({held}); use --resume to go on, --force to overwrite, or another --out",
                out.display()
            )));
        }
    }
    Ok(())
}

fn thread_count(threads: Option<usize>) -> Result<usize> {
    let threads = threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if threads == 0 {
        return Err(Error::input("--threads must be at least 1"));
    }
    Ok(threads)
}

fn header(campaign: &Campaign, shard: Shard) -> JournalHeader {
    JournalHeader { scenario_file: campaign.file.path.clone(), scenario_hash: campaign.file.hash.clone(), shard }
}

/// Runs what `plan` asks for with a progress display.
fn execute(campaign: &Campaign, threads: Option<usize>, quiet: bool, plan: &RunPlan) -> Result<Results> {
    let threads = thread_count(threads)?;
    let progress = Progress::new(campaign.planned(plan).len() as u64, quiet);
    campaign.run(threads, &progress, plan)
}

/// `usar run`.
pub fn run(args: &RunArgs) -> Result<()> {
    let campaign = Campaign::prepare(ScenarioFile::load(&args.scenario)?)?;
    let shard = args.shard.unwrap_or(Shard::WHOLE);
    let header = header(&campaign, shard);
    let (journal, earlier) = if args.resume && args.out.join(JOURNAL).exists() {
        Journal::resume(&args.out, &header)?
    } else {
        check_out_dir(&args.out, args.force)?;
        (Journal::create(&args.out, &header)?, Vec::new())
    };
    let done: HashSet<RunKey> = earlier
        .iter()
        .map(|e| match e {
            Entry::Run(r) => r.key,
            Entry::Failed(f) => f.key,
        })
        .collect();
    if args.resume && !args.quiet {
        eprintln!("resuming: {} runs done, {} to go", done.len(), campaign.planned(&RunPlan { shard, done: &done, journal: None }).len());
    }
    let mut results = execute(&campaign, args.threads, args.quiet, &RunPlan { shard, done: &done, journal: Some(&journal) })?;
    results.add(earlier);
    results.sort();
    write_results(&campaign, &results, &args.out, &[shard])?;
    print!("{}", campaign.summary_text(&results));
    println!("results in {}", args.out.display());
    Ok(())
}

/// Reads the journals of `dirs` (one campaign, or shards of it) and the scenario they ran:
/// the campaign, its runs and the shards they came from. Refuses mixed scenarios, a scenario
/// changed since, and runs present twice.
fn load_runs(dirs: &[PathBuf], scenario: Option<&Path>) -> Result<(Campaign, Results, Vec<Shard>)> {
    let mut parts = Vec::new();
    for dir in dirs {
        let (header, entries, _) = read_journal(&dir.join(JOURNAL))?;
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
    let file = ScenarioFile::load(&path)?;
    if file.hash != first.scenario_hash {
        return Err(Error::input(format!(
            "{}: hash {} differs from the runs' {}: the scenario changed since they ran (--scenario gives its old copy)",
            path.display(),
            file.hash,
            first.scenario_hash
        )));
    }
    let campaign = Campaign::prepare(file)?;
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
    check_out_dir(&args.out, args.force)?;
    let (campaign, results, shards) = load_runs(&args.dirs, args.scenario.as_deref())?;
    let missing = campaign.run_count() - results.runs.len() - results.failed.len();
    if missing > 0 {
        let listed: Vec<String> = shards.iter().map(Shard::to_string).collect();
        return Err(Error::input(format!(
            "{missing} of the campaign's {} runs are in none of the directories (shards given: {}); run the missing shards first",
            campaign.run_count(),
            listed.join(", ")
        )));
    }
    let journal = Journal::create(&args.out, &header(&campaign, Shard::WHOLE))?;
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
}

/// `usar report`: report.md and plots/ in the campaign's directory.
pub fn report(args: &ReportArgs) -> Result<()> {
    let (campaign, results, _) = load_runs(std::slice::from_ref(&args.dir), args.scenario.as_deref())?;
    let path = usar::report::write_report(&campaign, &results, &args.dir)?;
    println!("wrote {} ({} runs)", path.display(), results.runs.len());
    Ok(())
}

/// `usar estimate-params`.
pub fn estimate(args: &EstimateArgs) -> Result<()> {
    if let Some(out) = &args.out {
        check_out_dir(out, args.force)?;
    }
    let campaign = Campaign::prepare(ScenarioFile::load(&args.scenario)?)?;
    let done = HashSet::new();
    let journal = args.out.as_ref().map(|out| Journal::create(out, &header(&campaign, Shard::WHOLE))).transpose()?;
    let results = execute(&campaign, args.threads, args.quiet, &RunPlan { shard: Shard::WHOLE, done: &done, journal: journal.as_ref() })?;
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
