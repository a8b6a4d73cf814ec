//! Every parser fed arbitrary and mutated bytes (issue 18): scenario RON, field RON, PNG,
//! MovingAI `.map`, ROS YAML + PGM/PNG, and campaign journal lines. None may panic or abort,
//! and each case must stay under 256 MB and 1 s (debug build) — a counting allocator measures
//! what each case allocates on its thread. `USAR_FUZZ_CASES=N` sets the cases per parser
//! (default 200); docs/reliability.md records a long run.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::io::Cursor;
use std::path::{Path, PathBuf};
use std::time::Duration;

use proptest::prelude::*;
use usar::campaign::{Campaign, Journal, Progress, RunPlan, Shard, read_lines};
use usar::field::files::{self, FieldFormat};
use usar::scenario::ScenarioFile;

/// Counts each thread's live bytes and their peak; refuses (so aborts, failing loudly) any
/// single allocation past 1 GiB.
struct Counting;

thread_local! {
    static LIVE: Cell<isize> = const { Cell::new(0) };
    static PEAK: Cell<isize> = const { Cell::new(0) };
}

fn count(delta: isize) {
    let _ = LIVE.try_with(|live| {
        let now = live.get() + delta;
        live.set(now);
        let _ = PEAK.try_with(|peak| peak.set(peak.get().max(now)));
    });
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if layout.size() > 1 << 30 {
            return std::ptr::null_mut();
        }
        count(layout.size() as isize);
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        if layout.size() > 1 << 30 {
            return std::ptr::null_mut();
        }
        count(layout.size() as isize);
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        count(-(layout.size() as isize));
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if new_size > 1 << 30 {
            return std::ptr::null_mut();
        }
        count(new_size as isize - layout.size() as isize);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// CPU time this thread has used: what a case costs whatever else the machine runs (wall
/// time, on two cores busy with the other tests, measured them too).
fn thread_cpu() -> Duration {
    let mut t = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: clock_gettime writes the timespec it is given and nothing else.
    let ok = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) } == 0;
    assert!(ok, "the thread's CPU clock");
    Duration::new(t.tv_sec as u64, t.tv_nsec as u32)
}

/// Runs one case: no panic (proptest reports one), under 256 MB more than before, under 1 s
/// of this thread's CPU time.
fn bounded(what: &str, case: impl FnOnce()) {
    let start = LIVE.with(Cell::get);
    PEAK.with(|p| p.set(start));
    let began = thread_cpu();
    case();
    let (peak, took) = (PEAK.with(Cell::get) - start, thread_cpu() - began);
    assert!(peak <= 256 << 20, "{what}: {peak} bytes at the peak");
    assert!(took <= Duration::from_secs(1), "{what}: {took:?}");
}

fn config() -> ProptestConfig {
    let cases = std::env::var("USAR_FUZZ_CASES").ok().and_then(|c| c.parse().ok()).unwrap_or(200);
    ProptestConfig { cases, failure_persistence: None, ..ProptestConfig::default() }
}

/// Edits that reach past a parser's first check: bytes overwritten, inserted or removed, and
/// numbers a hostile file would write.
fn mutated(seeds: Vec<Vec<u8>>) -> impl Strategy<Value = Vec<u8>> {
    const NUMBERS: [&str; 10] =
        ["4294967295", "-1", "1e308", "NaN", "0", "18446744073709551616", "100000", "1e-9", "2147483647", "-2147483648"];
    let ops = prop::collection::vec((any::<prop::sample::Index>(), 0u8..4, any::<u8>()), 1..8);
    (prop::sample::select(seeds), ops).prop_map(|(mut bytes, ops)| {
        for (at, op, byte) in ops {
            let i = at.index(bytes.len() + 1);
            match op {
                0 if i < bytes.len() => bytes[i] = byte,
                1 => bytes.insert(i, byte),
                2 if i < bytes.len() => {
                    bytes.remove(i);
                }
                _ => {
                    let number = NUMBERS[byte as usize % NUMBERS.len()].bytes();
                    bytes.splice(i..i, number);
                }
            }
        }
        bytes
    })
}

fn inputs(seeds: Vec<Vec<u8>>) -> impl Strategy<Value = Vec<u8>> {
    prop_oneof![prop::collection::vec(any::<u8>(), 0..256), mutated(seeds)]
}

fn field() -> usar::field::FieldMap {
    files::from_rows(&["......@@@", ".VV...@..", ".VV......", "...@@@...", "........."]).unwrap()
}

fn scratch(name: &str) -> PathBuf {
    crate::support::scratch(&format!("fuzz-{name}"))
}

fn scenario_seeds() -> Vec<Vec<u8>> {
    let small = "Scenario(name: \"f\", seed: 3, fields: [Generate(size: (20, 20), count: 2, victims: 1, fdp_band: (2.4, 2.8))], \
                 goals: 2, runs: 3, teams: [Team(algorithm: Teslisma, agents: 3)], stop: Coverage(0.9), trace_every: 10, \
                 params: (teslisma: (local_frame: 9, frame_offset: 2)))";
    vec![std::fs::read("scenes/quickstart.ron").unwrap(), std::fs::read("scenes/fig6_16_kidnap.ron").unwrap(), small.into()]
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn scenario_files_never_panic(bytes in inputs(scenario_seeds())) {
        bounded("scenario", || {
            if let Ok(file) = ScenarioFile::parse(&bytes, Path::new("fuzz.ron")) {
                let _ = file.scenario.run_count();
            }
        });
    }

    #[test]
    fn field_files_never_panic(
        (format, bytes) in prop::sample::select(vec![FieldFormat::Ron, FieldFormat::Png, FieldFormat::MovingAi])
            .prop_flat_map(|f| (Just(f), inputs(vec![files::encode(&field(), f).unwrap()])))
    ) {
        bounded("field", || {
            let _ = files::decode(&bytes, format);
        });
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn ros_maps_never_panic(
        yaml in inputs(vec![b"image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\nusar_entrance: [0, 0]\nusar_victims: [[1, 2]]\n".to_vec()]),
        image in inputs(vec![b"P5\n3 2\n255\n\xfe\xfe\x00\xfe\xcd\xfe".to_vec(), files::encode(&field(), FieldFormat::Png).unwrap()]),
    ) {
        thread_local!(static DIR: PathBuf = scratch(&format!("ros-{:?}", std::thread::current().id())));
        let dir = DIR.with(Clone::clone);
        std::fs::write(dir.join("m.yaml"), &yaml).unwrap();
        std::fs::write(dir.join("m.pgm"), &image).unwrap();
        bounded("ros", || {
            let _ = files::load(&dir.join("m.yaml"));
        });
    }
}

/// A real journal of a small campaign, and the campaign to check its entries against.
fn journal() -> (Campaign, Vec<u8>) {
    let text = "Scenario(name: \"j\", seed: 1, fields: [Generate(size: (12, 12))], runs: 2, teams: [Team(algorithm: Brw, agents: 1)], \
                stop: FirstVictim, trace_every: 50)";
    let campaign = Campaign::prepare(ScenarioFile::parse(text.as_bytes(), Path::new("j.ron")).unwrap()).unwrap();
    let dir = scratch("journal");
    let journal = Journal::create(&dir, &campaign.header(Shard::WHOLE)).unwrap();
    let done = Default::default();
    campaign.run(1, &Progress::new(2, true), &RunPlan { shard: Shard::WHOLE, done: &done, journal: Some(&journal) }).unwrap();
    drop(journal);
    let bytes = std::fs::read(dir.join(usar::campaign::JOURNAL)).unwrap();
    (campaign, bytes)
}

#[test]
fn journal_lines_never_panic() {
    let (campaign, bytes) = journal();
    let mut runner = proptest::test_runner::TestRunner::new(config());
    runner
        .run(&inputs(vec![bytes]), |bytes| {
            bounded("journal", || {
                if let Ok((_, entries, _)) = read_lines(Cursor::new(&bytes)) {
                    let _ = campaign.check_entries(Path::new("runs.jsonl"), Some(Shard::WHOLE), &entries);
                }
            });
            Ok(())
        })
        .unwrap();
}
