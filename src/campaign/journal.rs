//! The campaign journal, `runs.jsonl`: every finished run appended as one JSON line the moment
//! it ends, so a campaign killed half-way loses only the runs in flight. `usar run --resume`
//! reads it back and skips what is there; `usar merge` joins the journals of shards.
//!
//! The first line names the campaign (scenario file and hash, shard). A kill can cut the last
//! line short; reading keeps complete lines only, and resuming truncates the file to them.

use std::fs::{File, OpenOptions};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use serde::{Deserialize, Serialize};

use super::{FailedRun, RunRecord, Shard};
use crate::error::{Error, Result};

/// The journal's file name inside a campaign directory.
pub const JOURNAL: &str = "runs.jsonl";

/// The journal's first line.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JournalHeader {
    pub scenario_file: PathBuf,
    pub scenario_hash: String,
    pub shard: Shard,
}

/// One line after the header.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub enum Entry {
    Run(Box<RunRecord>),
    Failed(FailedRun),
}

/// An open journal, appended to from the campaign's worker threads.
pub struct Journal {
    file: Mutex<File>,
}

impl Journal {
    /// Starts a fresh journal in `dir` (created if needed).
    pub fn create(dir: &Path, header: &JournalHeader) -> Result<Self> {
        std::fs::create_dir_all(dir).map_err(|e| Error::internal(format!("{}: cannot create: {e}", dir.display())))?;
        let path = dir.join(JOURNAL);
        let mut file = File::create(&path).map_err(|e| Error::internal(format!("{}: cannot create: {e}", path.display())))?;
        let line = serde_json::to_string(header).expect("JSON") + "\n";
        file.write_all(line.as_bytes()).map_err(|e| Error::internal(format!("{}: {e}", path.display())))?;
        Ok(Self { file: Mutex::new(file) })
    }

    /// Opens the journal in `dir` to go on with it: checks it is this campaign's, drops a
    /// line a kill cut short, and returns what it already holds.
    pub fn resume(dir: &Path, header: &JournalHeader) -> Result<(Self, Vec<Entry>)> {
        let path = dir.join(JOURNAL);
        let (found, entries, complete) = read_journal(&path)?;
        if found.scenario_hash != header.scenario_hash || found.shard != header.shard {
            return Err(Error::input(format!(
                "{}: holds runs of scenario {} (hash {}), shard {}; this is {} (hash {}), shard {}",
                path.display(),
                found.scenario_file.display(),
                found.scenario_hash,
                found.shard,
                header.scenario_file.display(),
                header.scenario_hash,
                header.shard
            )));
        }
        let mut file = OpenOptions::new().write(true).open(&path).map_err(|e| Error::internal(format!("{}: {e}", path.display())))?;
        file.set_len(complete)
            .and_then(|_| file.seek(SeekFrom::End(0)))
            .map_err(|e| Error::internal(format!("{}: {e}", path.display())))?;
        Ok((Self { file: Mutex::new(file) }, entries))
    }

    /// Appends one finished run, whole, in one write.
    pub fn append(&self, entry: &Entry) -> Result<()> {
        let line = serde_json::to_string(entry).map_err(|e| Error::internal(format!("journal: {e}")))? + "\n";
        let mut file = self.file.lock().expect("journal lock");
        file.write_all(line.as_bytes()).map_err(|e| Error::internal(format!("journal: {e}")))
    }
}

/// Reads a journal: its header, its complete entries, and the length in bytes they take.
pub fn read_journal(path: &Path) -> Result<(JournalHeader, Vec<Entry>, u64)> {
    let mut text = String::new();
    File::open(path)
        .and_then(|mut f| f.read_to_string(&mut text))
        .map_err(|e| Error::input(format!("{}: cannot read the campaign journal: {e}", path.display())))?;
    // Only what ends in a newline was written whole.
    let complete = text.rfind('\n').map_or(0, |i| i + 1);
    let mut lines = text[..complete].lines().enumerate();
    let bad = |n: usize, e: serde_json::Error| Error::input(format!("{}:{}: not a journal line: {e}", path.display(), n + 1));
    let header: JournalHeader = match lines.next() {
        Some((n, line)) => serde_json::from_str(line).map_err(|e| bad(n, e))?,
        None => return Err(Error::input(format!("{}: an empty journal", path.display()))),
    };
    let entries = lines.map(|(n, line)| serde_json::from_str(line).map_err(|e| bad(n, e))).collect::<Result<Vec<Entry>>>()?;
    Ok((header, entries, complete as u64))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::campaign::RunKey;

    #[test]
    fn a_line_cut_short_by_a_kill_is_dropped_and_truncated_on_resume() {
        let dir = std::env::temp_dir().join(format!("usar-journal-{}", std::process::id()));
        let header = JournalHeader { scenario_file: "s.ron".into(), scenario_hash: "abc".into(), shard: Shard::WHOLE };
        let journal = Journal::create(&dir, &header).unwrap();
        let failed = |run| Entry::Failed(FailedRun { key: RunKey { field: 0, goal: 0, run, team: 0 }, seed: 7, message: "boom".into() });
        journal.append(&failed(0)).unwrap();
        journal.append(&failed(1)).unwrap();
        drop(journal);
        let path = dir.join(JOURNAL);
        let whole = std::fs::read(&path).unwrap();
        // A kill in the middle of the second entry's write.
        std::fs::write(&path, &whole[..whole.len() - 10]).unwrap();
        let (read_header, entries, complete) = read_journal(&path).unwrap();
        assert_eq!(read_header, header);
        assert_eq!(entries.len(), 1);
        let (journal, again) = Journal::resume(&dir, &header).unwrap();
        assert_eq!(again.len(), 1);
        journal.append(&failed(1)).unwrap();
        drop(journal);
        assert_eq!(std::fs::read(&path).unwrap(), whole, "the cut line is replaced, not kept");
        assert!(complete < whole.len() as u64);
        // Another campaign's journal is not resumed.
        let other = JournalHeader { scenario_hash: "def".into(), ..header };
        assert_eq!(Journal::resume(&dir, &other).err().unwrap().exit_code(), 2);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
