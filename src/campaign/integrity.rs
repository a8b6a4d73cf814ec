//! What keeps a campaign directory whole (docs/reliability.md): journal entries checked
//! against the campaign on every read, and `--force` clearing the old outputs before a new
//! journal starts.

use std::collections::HashSet;
use std::path::Path;

use super::{Campaign, Entry, JOURNAL, JournalHeader, RunKey, Shard};
use crate::error::{Error, Result};

/// The files and folders a campaign command writes into its directory, `runs.csv` first: its
/// presence marks a complete directory, so it goes before anything else.
const OUTPUTS: [&str; 17] = [
    "runs.csv",
    "manifest.json",
    "summary.csv",
    "fields.csv",
    "correlations.csv",
    "pmf.csv",
    "comparisons.csv",
    "coverage.csv",
    "performance.csv",
    "report.md",
    "benchmark.json",
    "estimate.json",
    "timings.csv",
    "fields",
    "plots",
    "tables",
    JOURNAL,
];

impl Campaign {
    /// The journal header of this campaign's `shard`.
    pub fn header(&self, shard: Shard) -> JournalHeader {
        JournalHeader {
            program: Some(super::journal::PROGRAM.into()),
            scenario_file: self.file.path.clone(),
            scenario_hash: self.file.hash.clone(),
            shard,
            inputs: self.inputs.clone(),
            readings: crate::scenario::readings::run_stage(&self.file.readings()),
        }
    }

    /// A run's ordinal in key order (field, goal, run, team), if the key is of this campaign.
    fn ordinal(&self, key: RunKey) -> Option<usize> {
        let s = &self.file.scenario;
        let inside = key.field < self.fields.len() && key.goal < s.goals as usize && key.run < s.runs as usize && key.team < s.teams.len();
        inside.then(|| ((key.field * s.goals as usize + key.goal) * s.runs as usize + key.run) * s.teams.len() + key.team)
    }

    /// Entries read from the journal at `path` (of `shard`, or of any shard for `None`):
    /// every key is one of this campaign's, of that shard, with the seed the campaign gives
    /// it, and none is there twice. Line numbers count the header as line 1.
    pub fn check_entries(&self, path: &Path, shard: Option<Shard>, entries: &[Entry]) -> Result<()> {
        let mut seen = HashSet::with_capacity(entries.len());
        // A field's reachable cells, counted once: every victim placement has the same cells.
        let mut reachable: Vec<Option<usize>> = vec![None; self.fields.len()];
        for (i, entry) in entries.iter().enumerate() {
            let (key, seed) = match entry {
                Entry::Run(r) => (r.key, r.seed),
                Entry::Failed(f) => (f.key, f.seed),
            };
            let at = |what: String| Error::input(format!("{}:{}: {what}", path.display(), i + 2));
            let Some(ordinal) = self.ordinal(key) else {
                return Err(at(format!("run {key:?} is not one of this campaign's {} runs", self.run_count())));
            };
            if shard.is_some_and(|s| !s.holds(ordinal)) {
                return Err(at(format!("run {key:?} is not in shard {}", shard.expect("a shard"))));
            }
            if seed != self.run_seed(key) {
                return Err(at(format!("run {key:?} has seed {seed}, not the campaign's {}", self.run_seed(key))));
            }
            if !seen.insert(key) {
                return Err(at(format!("run {key:?} is in the journal twice")));
            }
            if let Entry::Run(r) = entry {
                let field = &self.fields[key.field];
                let cells = *reachable[key.field].get_or_insert_with(|| field.map.reachable_cells());
                if let Some(why) = r.outcome.impossible(cells, field.goals[key.goal].victims().len()) {
                    return Err(at(format!("run {key:?} {why}")));
                }
            }
        }
        Ok(())
    }
}

/// `--force`: the outputs of an earlier campaign in `dir` removed (runs.csv first) before a
/// new journal starts, so a kill in between never leaves old results beside new runs.
pub fn clear_outputs(dir: &Path) -> Result<()> {
    for name in OUTPUTS {
        let path = dir.join(name);
        let removed = match std::fs::symlink_metadata(&path) {
            Ok(m) if m.is_dir() => std::fs::remove_dir_all(&path),
            Ok(_) => std::fs::remove_file(&path),
            Err(_) => continue,
        };
        removed.map_err(|e| Error::internal(format!("{}: cannot remove: {e}", path.display())))?;
    }
    Ok(())
}
