//! The campaign journal, `runs.jsonl`: every finished run appended as one JSON line the moment
//! it ends, so a campaign killed half-way loses only the runs in flight. `usar run --resume`
//! reads it back and skips what is there; `usar merge` joins the journals of shards.
//!
//! The first line names the campaign (scenario file and hash, the hashes of the files it
//! reads, shard). A kill can cut the last line short; reading keeps complete lines only, and
//! resuming truncates the file to them. Reading streams line by line with a cap on a line's
//! length, so a hostile file cannot claim unbounded memory.

use std::collections::BTreeMap;
use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use serde::{Deserialize, Serialize};

use super::{FailedRun, RunRecord, Shard};
use crate::error::{Error, Result};
use crate::limits::MAX_JOURNAL_LINE;

use crate::scenario::InputFile;

/// The journal's file name inside a campaign directory.
pub const JOURNAL: &str = "runs.jsonl";

/// The program that writes journals: recorded in each header, read back as it was.
pub const PROGRAM: &str = concat!("usar ", env!("CARGO_PKG_VERSION"));

/// The journal's first line.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JournalHeader {
    /// The program that started the journal (`usar 0.1.0`); absent in journals written before
    /// it was recorded.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub program: Option<String>,
    pub scenario_file: PathBuf,
    pub scenario_hash: String,
    pub shard: Shard,
    /// The field files the scenario reads, with their hashes (none for generated fields).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub inputs: Vec<InputFile>,
    /// The readings that act on the runs (SPEC §8a), by name. Required: a header without
    /// them is refused as `{}` is, never read as the defaults.
    pub readings: BTreeMap<String, String>,
}

impl JournalHeader {
    /// Why runs recorded under `self` cannot be joined with runs of `now`: another
    /// scenario, or a field file changed, added or gone since (named).
    pub fn differs_from(&self, now: &Self) -> Option<String> {
        if self.scenario_hash != now.scenario_hash {
            return Some(format!(
                "holds runs of scenario {} (hash {}); this is {} (hash {})",
                self.scenario_file.display(),
                self.scenario_hash,
                now.scenario_file.display(),
                now.scenario_hash
            ));
        }
        for file in &now.inputs {
            match self.inputs.iter().find(|f| f.file == file.file) {
                Some(f) if f.hash == file.hash => {}
                Some(f) => {
                    return Some(format!(
                        "field file {} changed since these runs (hash {}, now {}): the runs would mix two maps",
                        file.file, f.hash, file.hash
                    ));
                }
                None => return Some(format!("field file {} has no recorded hash: these runs may be of another map", file.file)),
            }
        }
        if let Some(f) = self.inputs.iter().find(|f| !now.inputs.iter().any(|n| n.file == f.file)) {
            return Some(format!("field file {} of these runs is no longer read by the scenario", f.file));
        }
        self.readings_differ(now)
    }

    /// Why runs under `self`'s readings cannot be joined with runs under `now`'s.
    fn readings_differ(&self, now: &Self) -> Option<String> {
        readings_differ(&self.readings, &now.readings)
    }
}

/// Why runs recorded under the readings `was` cannot be joined with runs under `is`, naming
/// the first reading they differ in.
pub fn readings_differ(was: &BTreeMap<String, String>, is: &BTreeMap<String, String>) -> Option<String> {
    let names = was.keys().chain(is.keys()).collect::<std::collections::BTreeSet<_>>();
    let none = || "unrecorded".to_string();
    names.into_iter().find(|n| was.get(*n) != is.get(*n)).map(|n| {
        let (a, b) = (was.get(n).cloned().unwrap_or_else(none), is.get(n).cloned().unwrap_or_else(none));
        format!("holds runs under reading {n}={a}; these would run under {n}={b}: the runs would mix two readings")
    })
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
        if let Some(why) = found.differs_from(header) {
            return Err(Error::input(format!("{}: {why}; use --force to start again, or another --out", path.display())));
        }
        if found.shard != header.shard {
            return Err(Error::input(format!("{}: holds runs of shard {}; this is shard {}", path.display(), found.shard, header.shard)));
        }
        let mut file = OpenOptions::new().write(true).open(&path).map_err(|e| Error::internal(format!("{}: {e}", path.display())))?;
        file.set_len(complete)
            .and_then(|_| file.seek(SeekFrom::End(0)))
            .map_err(|e| Error::internal(format!("{}: {e}", path.display())))?;
        Ok((Self { file: Mutex::new(file) }, entries))
    }

    /// Appends one finished run, whole, in one write; never a line longer than every reader
    /// reads (`validate` bounds the traces, so this is the last guard).
    pub fn append(&self, entry: &Entry) -> Result<()> {
        let line = serde_json::to_string(entry).map_err(|e| Error::internal(format!("journal: {e}")))? + "\n";
        if line.len() > MAX_JOURNAL_LINE {
            return Err(Error::input(format!(
                "journal: a run's outcome of {} bytes is over a journal line's limit of {MAX_JOURNAL_LINE} (docs/reliability.md); \
                 not written",
                line.len()
            )));
        }
        let mut file = self.file.lock().expect("journal lock");
        file.write_all(line.as_bytes()).map_err(|e| Error::internal(format!("journal: {e}")))
    }
}

/// Reads a journal: its header, its complete entries, and the length in bytes they take.
pub fn read_journal(path: &Path) -> Result<(JournalHeader, Vec<Entry>, u64)> {
    let file = crate::error::open_input(path)?;
    read_lines(BufReader::new(file)).map_err(|e| e.in_file(path))
}

/// The journal in `reader`: header, complete entries, and their length in bytes.
pub fn read_lines(mut reader: impl BufRead) -> Result<(JournalHeader, Vec<Entry>, u64)> {
    let mut header: Option<JournalHeader> = None;
    let mut entries = Vec::new();
    let (mut complete, mut line, mut n) = (0u64, Vec::new(), 0usize);
    loop {
        line.clear();
        let read = reader
            .by_ref()
            .take(MAX_JOURNAL_LINE as u64 + 1)
            .read_until(b'\n', &mut line)
            .map_err(|e| Error::input(format!("cannot read the campaign journal: {e}")))?;
        n += 1;
        if line.last() != Some(&b'\n') {
            if read > MAX_JOURNAL_LINE {
                return Err(Error::input(format!("{n}:1: a journal line longer than {MAX_JOURNAL_LINE} bytes")));
            }
            break; // the end, or a line a kill cut short: only what ends in a newline was written whole
        }
        let bad = |e: serde_json::Error| Error::input(format!("{n}:1: not a journal line: {e}"));
        match header {
            None => header = Some(serde_json::from_slice(&line).map_err(bad)?),
            Some(_) => entries.push(serde_json::from_slice(&line).map_err(bad)?),
        }
        complete += read as u64;
    }
    let header = header.ok_or_else(|| Error::input("an empty journal"))?;
    Ok((header, entries, complete))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::campaign::RunKey;

    #[test]
    fn a_line_cut_short_by_a_kill_is_dropped_and_truncated_on_resume() {
        let dir = std::env::temp_dir().join(format!("usar-journal-{}", std::process::id()));
        let header = JournalHeader {
            scenario_file: "s.ron".into(),
            scenario_hash: "abc".into(),
            shard: Shard::WHOLE,
            inputs: Vec::new(),
            program: Some(PROGRAM.into()),
            readings: BTreeMap::from([("odometry-effect".into(), "false-visits".into())]),
        };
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

    /// Every field of a header is checked as the lines after it are: a shard of 0 parts or
    /// part 0 (a remainder by zero, a wrapped index) and a header with no readings are refused
    /// with the line they are on, not read as something else.
    #[test]
    fn a_header_with_an_impossible_shard_or_no_readings_is_refused() {
        let read = |header: &str| read_lines(format!("{header}\n").as_bytes()).map(|_| ()).map_err(|e| e.to_string());
        let ok = r#"{"scenario_file":"s.ron","scenario_hash":"abc","shard":{"index":1,"count":1},"readings":{}}"#;
        assert_eq!(read(ok), Ok(()));
        for (what, bad) in [
            ("count 0", ok.replace(r#""count":1"#, r#""count":0"#)),
            ("index 0", ok.replace(r#""index":1"#, r#""index":0"#)),
            ("index over count", ok.replace(r#""index":1"#, r#""index":3"#)),
            ("no readings", ok.replace(r#","readings":{}"#, "")),
        ] {
            let err = read(&bad).expect_err(what);
            assert!(err.starts_with("1:1: ") && (err.contains("shard") || err.contains("readings")), "{what}: {err}");
        }
    }
}
