//! A campaign's directory (SPEC §10): a campaign run into it or resumed from its journal
//! under its lock, the runs of one or more directories (a campaign's shards) read back and
//! merged, and the thesis list of scenes that `usar thesis` runs directory by directory.

use std::collections::HashSet;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use super::{
    Campaign, DirLock, Entry, JOURNAL, Journal, Progress, Results, RunKey, RunPlan, Shard, clear_outputs, read_journal, write_results,
};
use crate::error::{Error, Result};
use crate::scenario::ScenarioFile;
use crate::scenario::readings::Choices;

/// How a campaign is run into its directory.
#[derive(Debug, Clone, Copy)]
pub struct Execution {
    /// The part of the campaign to run.
    pub shard: Shard,
    /// Go on from the directory's journal, skipping the runs it holds.
    pub resume: bool,
    /// Overwrite results already in the directory.
    pub force: bool,
    /// Worker threads, at least 1.
    pub threads: usize,
    /// No progress output.
    pub quiet: bool,
}

impl Campaign {
    /// Runs every run of the campaign on `threads` workers, in memory (no journal), with a
    /// progress bar unless `quiet`.
    pub fn run_whole(&self, threads: usize, quiet: bool) -> Result<Results> {
        let done = HashSet::new();
        let plan = RunPlan { shard: Shard::WHOLE, done: &done, journal: None };
        self.run(threads, &Progress::new(self.run_count() as u64, quiet), &plan)
    }
}

/// Runs (or resumes) the campaign of `file` into `out` under the directory's lock, journal
/// entry by entry, and writes every output (`write_results`).
pub fn run_into(file: ScenarioFile, out: &Path, exec: Execution) -> Result<(Campaign, Results)> {
    let campaign = Campaign::prepare(file)?;
    let shard = exec.shard;
    let header = campaign.header(shard);
    let _lock = DirLock::acquire(out)?;
    let (journal, earlier) = if exec.resume && out.join(JOURNAL).exists() {
        let (journal, earlier) = Journal::resume(out, &header)?;
        campaign.check_entries(&out.join(JOURNAL), Some(shard), &earlier)?;
        (journal, earlier)
    } else {
        check_out_dir(out, exec.force, true)?;
        (Journal::create(out, &header)?, Vec::new())
    };
    let done: HashSet<RunKey> = earlier
        .iter()
        .map(|e| match e {
            Entry::Run(r) => r.key,
            Entry::Failed(f) => f.key,
        })
        .collect();
    let planned = campaign.planned(&RunPlan { shard, done: &done, journal: None }).len();
    if exec.resume && !exec.quiet {
        let _ = writeln!(std::io::stderr(), "resuming: {} runs done, {planned} to go", done.len());
    }
    let progress = Progress::new(planned as u64, exec.quiet);
    let mut results = campaign.run(exec.threads, &progress, &RunPlan { shard, done: &done, journal: Some(&journal) })?;
    results.add(earlier);
    results.sort();
    write_results(&campaign, &results, out, &[shard])?;
    Ok((campaign, results))
}

/// Refuses to write into a directory that already holds results, unless forced; forced, the
/// old outputs are removed before anything new is written (call it with the lock held).
pub fn check_out_dir(out: &Path, force: bool, resumable: bool) -> Result<()> {
    refuse_results(out, force, resumable)?;
    if force {
        clear_outputs(out)?;
    }
    Ok(())
}

/// Refuses a directory that already holds results unless `force`; the hint names `--resume`
/// only for a command that has it (`resumable`).
pub fn refuse_results(out: &Path, force: bool, resumable: bool) -> Result<()> {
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

/// Reads the journals of `dirs` (one campaign, or shards of it) and the scenario they ran:
/// the campaign, its runs and the shards they came from. Refuses mixed scenarios, a scenario
/// changed since, and runs present twice.
pub fn load_runs(dirs: &[PathBuf], scenario: Option<&Path>, report_picks: &Choices) -> Result<(Campaign, Results, Vec<Shard>)> {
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

/// Joins the runs of `dirs` (a campaign's shards, given whole) into `out`: a journal and every
/// output, exactly what one unsharded run writes. Refuses a campaign with runs in none of them.
pub fn merge_into(dirs: &[PathBuf], out: &Path, scenario: Option<&Path>, force: bool) -> Result<(Campaign, Results)> {
    refuse_results(out, force, false)?;
    let _locks = DirLock::acquire_all(dirs.iter().map(PathBuf::as_path).chain([out]))?;
    let (campaign, results, shards) = load_runs(dirs, scenario, &Choices::default())?;
    let missing = campaign.run_count().saturating_sub(results.runs.len() + results.failed.len());
    if missing > 0 {
        let listed: Vec<String> = shards.iter().map(Shard::to_string).collect();
        return Err(Error::input(format!(
            "{missing} of the campaign's {} runs are in none of the directories (shards given: {}); run the missing shards first",
            campaign.run_count(),
            listed.join(", ")
        )));
    }
    check_out_dir(out, force, false)?;
    let journal = Journal::create(out, &campaign.header(Shard::WHOLE))?;
    for r in &results.runs {
        journal.append(&Entry::Run(Box::new(r.clone())))?;
    }
    for f in &results.failed {
        journal.append(&Entry::Failed(f.clone()))?;
    }
    write_results(&campaign, &results, out, &shards)?;
    Ok((campaign, results))
}

/// The dissertation's experiments as one campaign: `scenes/thesis.ron`.
#[derive(Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Thesis {
    pub name: String,
    /// Scene files, relative to the list's folder.
    pub scenes: Vec<PathBuf>,
}

impl Thesis {
    /// Reads and checks the list at `path`.
    pub fn load(path: &Path) -> Result<Self> {
        let bytes = crate::error::read_input(path)?;
        let text = std::str::from_utf8(&bytes).map_err(|e| Error::input(format!("{}: not UTF-8 text: {e}", path.display())))?;
        let list: Self = ron::from_str(text).map_err(|e| Error::input(format!("{}: {e}", path.display())))?;
        list.check(path)?;
        Ok(list)
    }

    /// The list in `text`, if it is one (a scenario file is not).
    pub fn parse(text: &str) -> Option<Self> {
        ron::from_str(text).ok()
    }

    /// The scene files, as paths from where the list at `path` was read.
    pub fn scene_paths(&self, path: &Path) -> Vec<PathBuf> {
        let base = path.parent().unwrap_or(Path::new("."));
        self.scenes.iter().map(|s| base.join(s)).collect()
    }

    /// A list `thesis` can run: at least one scene, and no two sharing a file stem (each scene
    /// writes into `OUT/<stem>/`).
    pub fn check(&self, path: &Path) -> Result<()> {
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
    pub fn stem(scene: &Path) -> String {
        scene.file_stem().map_or("scene".into(), |s| s.to_string_lossy().into_owned())
    }
}
