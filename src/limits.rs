//! The caps on what one input may ask for (docs/reliability.md). Every parser, `usar validate`,
//! a campaign's preparation and the CLI check the same numbers before they allocate, so a
//! file of a few bytes cannot claim gigabytes, and `validate` says ok exactly when a run can
//! start. Sizes and counts are multiplied with checked arithmetic.

pub use crate::error::MAX_FILE_BYTES;
use crate::error::{Error, Result};

/// Cells of one field (2048 × 2048): the field, its index and every agent's memory are per cell.
pub const MAX_FIELD_CELLS: u64 = 1 << 22;
/// Cells of a map as read, before cropping and resampling (8192 × 4096).
pub const MAX_MAP_CELLS: u64 = 1 << 25;
/// Either side of a field or a map, in cells.
pub const MAX_SIDE: u64 = 1 << 16;
/// Victims of one field: the window index keeps one bit per victim.
pub const MAX_VICTIMS: u64 = 64;
/// Agents of one team.
pub const MAX_AGENTS: u64 = 1024;
/// Not a cap but how large memories are cleared: per-cell arrays of at least this many cells
/// (a grid memory, the eq 4.9 visit counts) are allocated anew, zeroed, rather than written
/// cell by cell — the OS backs zeroed memory only where it is written, so a cleared large
/// memory costs nothing until its agent records something (2048×2048: 4 M cells).
pub const ZEROED_ANEW: usize = 1 << 20;
/// Cells the memory grids of one run can come to hold (about 14 bytes each, backed only once
/// written: `ZEROED_ANEW`): each grid at most its field, and at most the 9 cells of its
/// agent's window a step for the run's steps (`RunConfig::check_memory`).
pub const MAX_MEMORY_CELLS: u64 = 1 << 30;
/// Runs of one campaign (fields × goals × runs × teams).
pub const MAX_RUNS: u64 = 10_000_000;
/// Cells of all a campaign's fields and victim placements together, kept in memory at once.
pub const MAX_CAMPAIGN_CELLS: u64 = 1 << 28;
/// Generator agents of Alg 1.
pub const MAX_GENERATORS: u64 = 1024;
/// Generator attempts for an FDP band.
pub const MAX_ATTEMPTS: u64 = 100_000;
/// The largest ratio between a map's cell side and a field's, either way, when resampling.
pub const MAX_RESAMPLING: f64 = 1000.0;
/// Bytes of one line of a campaign journal.
pub const MAX_JOURNAL_LINE: usize = 16 << 20;
/// Teams of one campaign: the report compares every pair.
pub const MAX_TEAMS: u64 = 64;
/// Worker threads (`--threads`).
pub const MAX_THREADS: u64 = 256;

/// Bytes a run's traces may take in its journal line, as JSON: three quarters of
/// [`MAX_JOURNAL_LINE`], the rest for the outcome's other lists, so that what `run` writes
/// every reader can read. A run whose traces would pass it keeps every other sample and
/// samples half as often (`metrics`), however long it runs.
pub const MAX_TRACE_BYTES: usize = MAX_JOURNAL_LINE / 4 * 3;

/// `value` if it is at most `max`, else an input error naming `what`.
pub fn at_most(what: &str, value: u64, max: u64) -> Result<u64> {
    if value > max {
        return Err(Error::input(format!("{what} {value} is over the limit of {max} (docs/reliability.md)")));
    }
    Ok(value)
}

/// The cells of a `width` × `height` grid, checked against the side limit and `max`.
pub fn cells(width: u64, height: u64, max: u64) -> Result<u64> {
    if width == 0 || height == 0 {
        return Err(Error::input(format!("size {width}x{height}: both sides must be at least 1")));
    }
    let n = width.checked_mul(height).filter(|&n| n <= max && width <= MAX_SIDE && height <= MAX_SIDE);
    n.ok_or_else(|| {
        Error::input(format!("size {width}x{height} is over the limit of {max} cells and {MAX_SIDE} a side (docs/reliability.md)"))
    })
}

/// A product of counts, checked against `max`.
pub fn product(what: &str, factors: &[u64], max: u64) -> Result<u64> {
    let n = factors.iter().try_fold(1u64, |n, &f| n.checked_mul(f));
    match n {
        Some(n) if n <= max => Ok(n),
        _ => Err(Error::input(format!(
            "{what} {} is over the limit of {max} (docs/reliability.md)",
            factors.iter().map(u64::to_string).collect::<Vec<_>>().join(" x ")
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_and_products_overflow_into_errors_not_wraps() {
        assert_eq!(cells(33, 33, MAX_FIELD_CELLS).unwrap(), 1089);
        assert!(cells(u32::MAX as u64, u32::MAX as u64, MAX_FIELD_CELLS).is_err());
        assert!(cells(u64::MAX, 2, u64::MAX).is_err());
        assert!(cells(0, 5, MAX_FIELD_CELLS).is_err());
        assert!(product("runs", &[3, u32::MAX as u64, u32::MAX as u64], MAX_RUNS).is_err());
        assert!(product("runs", &[u64::MAX, u64::MAX], u64::MAX).is_err());
        assert_eq!(product("runs", &[2, 3, 4], MAX_RUNS).unwrap(), 24);
    }

    #[test]
    fn an_endless_file_is_refused_at_the_limit() {
        use crate::error::read_input;
        use std::path::Path;
        let err = read_input(Path::new("/dev/zero")).unwrap_err();
        assert_eq!(err.exit_code(), 2);
        assert!(err.to_string().contains("limit"), "{err}");
        assert!(read_input(Path::new("/")).is_err());
    }
}
