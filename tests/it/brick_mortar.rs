//! Brick & Mortar's readings on hand-built fields: loop detection by tags (Ferranti, Trigoni
//! & Levene 2007) against the memory walk, Alg 7's two-wall marking against the connectivity
//! rule (§5.3), and Hybrid B&M's ANT fallback when its walls trap it (§2.3.1, §5.4.4).

use std::sync::Arc;

use usar::agent::AgentState;
use usar::field::{Pos, files};
use usar::memory::Memories;
use usar::metrics::RunOutcome;
use usar::schedule::StopReason;
use usar::strategy::{Algorithm, BmLoopDetection, BmMarking, HybridFallback, StrategyParams};
use usar::{RunConfig, Sim, StopRule};

/// A ring corridor one cell wide round a block of rubble; the entrance is its south-west
/// corner.
const RING: &[&str] = &["......", ".@@@@.", ".@@@@.", "......"];

fn params(loops: BmLoopDetection, marking: BmMarking) -> StrategyParams {
    StrategyParams { bm_loop_detection: loops, bm_marking: marking, return_home: false, ..Default::default() }
}

fn sim(rows: &[&str], algorithm: Algorithm, params: StrategyParams, seed: u64) -> Sim {
    let config = RunConfig { stop: StopRule::TeamDone, max_steps: 10_000, params, ..RunConfig::new(vec![algorithm]) };
    Sim::new(Arc::new(files::from_rows(rows).unwrap()), config, seed).unwrap()
}

fn walls(sim: &Sim, rows: &[&str]) -> Vec<Pos> {
    let memory = &sim.world().resource::<Memories>().0[0];
    let (w, h) = (rows[0].len() as i32, rows.len() as i32);
    (0..h).flat_map(|y| (0..w).map(move |x| Pos::new(x, y))).filter(|&p| memory.is_wall(p)).collect()
}

fn state(sim: &mut Sim) -> AgentState {
    let world = sim.world_mut();
    *world.query::<&AgentState>().single(world).unwrap()
}

/// No cell of the ring may be marked by the connectivity rule: each joins its two
/// neighbours only through itself. By tags the agent goes round, meets its own tag on the
/// entrance (loop detection), goes round again taking the loop (control), and back on the
/// entrance breaks the loop, marking every cell of it visited (closing) until nothing is
/// left: it is done walled in. The memory walk is done as soon as no unexplored cell is
/// left, one round earlier, with every ring cell still explored.
#[test]
fn tags_detect_close_and_finish_a_ring_the_memory_walk_just_leaves() {
    let ring_cells = 16;
    for seed in 0..4 {
        let mut tags = sim(RING, Algorithm::BrickMortar, params(BmLoopDetection::Tags, BmMarking::Connectivity), seed);
        let o = tags.run();
        assert_eq!(o.stop_reason, Some(StopReason::TeamDone), "seed {seed}");
        assert_eq!(o.covered_cells, ring_cells);
        assert_eq!(walls(&tags, RING).len(), ring_cells, "seed {seed}: the loop closed, every cell of it visited");
        assert_eq!(state(&mut tags), AgentState::Finished);
        // Round once exploring, once controlling, once closing (the last cell closes where
        // it stands).
        assert_eq!(o.steps, 3 * ring_cells as u64, "seed {seed}: {} steps", o.steps);

        let mut walk = sim(RING, Algorithm::BrickMortar, params(BmLoopDetection::MemoryWalk, BmMarking::Connectivity), seed);
        let w = walk.run();
        assert_eq!(w.stop_reason, Some(StopReason::TeamDone));
        assert_eq!(w.covered_cells, ring_cells);
        assert!(walls(&walk, RING).is_empty(), "the memory walk marks no ring cell");
        assert!(w.steps < o.steps / 2, "the memory walk stops after one round: {} steps", w.steps);
    }
}

/// Alg 7 marks the entrance corner — walled south and west by the field's edge — visited
/// as the agent leaves it east or north, though the rubble north-east of it means the
/// corner alone joins its two open sides (the connectivity rule keeps it). Each next cell
/// along the edge then has a wall south and a virtual wall west (or south): the marks run on
/// round the ring behind the agent, the letter's cascade.
#[test]
fn alg_7_marks_the_entrance_corner_on_the_first_move_and_the_marks_run_on() {
    for seed in 0..4 {
        let mut two = sim(RING, Algorithm::BrickMortar, params(BmLoopDetection::MemoryWalk, BmMarking::TwoWalls), seed);
        two.step();
        assert_eq!(walls(&two, RING), vec![Pos::new(0, 0)], "seed {seed}");
        two.step();
        assert_eq!(walls(&two, RING).len(), 2, "seed {seed}: its east or north neighbour too");
        let o = two.run();
        assert_eq!(o.covered_cells, 16, "seed {seed}");

        let mut conn = sim(RING, Algorithm::BrickMortar, params(BmLoopDetection::MemoryWalk, BmMarking::Connectivity), seed);
        conn.step();
        conn.step();
        assert!(walls(&conn, RING).is_empty(), "seed {seed}");
    }
}

/// A corner that Alg 7 marks on the way east shuts the corridor north of it off: the dead
/// end east is more walled in, so B&M goes there first, and coming back finds its own wall.
/// B&M is then done with its memory incomplete; the hybrid, walled in, takes ANT's step
/// over the wall and, with an accessible neighbour again, B&M's: it covers the field.
const TRAP: &[&str] = &[".@", ".@", ".."];

fn run(rows: &[&str], algorithm: Algorithm, params: StrategyParams) -> (RunOutcome, bool) {
    let mut s = sim(rows, algorithm, params, 1);
    let o = s.run();
    let complete = s.world().resource::<Memories>().0[0].is_complete();
    (o, complete)
}

#[test]
fn the_hybrid_takes_ants_step_when_its_walls_trap_it() {
    for loops in [BmLoopDetection::Tags, BmLoopDetection::MemoryWalk] {
        let p = params(loops, BmMarking::TwoWalls);
        let (bm, bm_complete) = run(TRAP, Algorithm::BrickMortar, p);
        assert_eq!(bm.stop_reason, Some(StopReason::TeamDone), "{loops:?}");
        assert_eq!((bm.covered_cells, bm.reachable_cells), (2, 4), "{loops:?}: B&M walled itself off");
        assert!(!bm_complete, "{loops:?}");
        for fallback in [HybridFallback::WhenTrapped, HybridFallback::WhenDone] {
            let (hybrid, complete) = run(TRAP, Algorithm::HybridBrickMortar, StrategyParams { hybrid_fallback: fallback, ..p });
            assert_eq!(hybrid.covered_cells, 4, "{loops:?} {fallback:?}");
            assert_eq!(hybrid.stop_reason, Some(StopReason::TeamDone), "{loops:?} {fallback:?}");
            assert!(complete, "{loops:?} {fallback:?}: done when its memory is complete (§8.1.2)");
        }
        // The connectivity rule keeps the corner: B&M covers the field by itself.
        let (c, _) = run(TRAP, Algorithm::BrickMortar, params(loops, BmMarking::Connectivity));
        assert_eq!(c.covered_cells, 4, "{loops:?}");
    }
}

fn generated(size: u32, seed: u64) -> Arc<usar::field::FieldMap> {
    use usar::field::{GeneratorParams, generate};
    Arc::new(generate(&GeneratorParams { generators: 2, ..GeneratorParams::new(size, size) }, seed).unwrap().field)
}

/// Single B&M agents on 12 generated fields of 30×30 (Fig 5.4's size) without error, under
/// each combination of the readings: fields completely covered, and runs that stopped.
fn coverage(algorithm: Algorithm, loops: BmLoopDetection, marking: BmMarking) -> (u32, u32) {
    let (mut complete, mut stopped) = (0, 0);
    for f in 0..12 {
        let params = StrategyParams { bm_loop_detection: loops, bm_marking: marking, ..Default::default() };
        let config = RunConfig { stop: StopRule::TeamDone, max_steps: 60_000, params, ..RunConfig::new(vec![algorithm]) };
        let o = Sim::new(generated(30, 1000 + f), config, f).unwrap().run();
        complete += (o.covered_cells == o.reachable_cells) as u32;
        stopped += (o.stop_reason == Some(StopReason::TeamDone)) as u32;
    }
    (complete, stopped)
}

/// Without error: today's B&M (memory walk, connectivity) covers every field and stops;
/// by tags and the connectivity rule it still covers every field but does not always stop
/// (on some fields it walks its explored cells until the step limit: loops it cannot
/// close); Alg 7's two-wall marking shuts parts of most fields off even without error, and
/// the hybrid's fallback (by memory walk) wins them back.
#[test]
fn without_error_each_reading_covers_what_it_can() {
    use BmLoopDetection::{MemoryWalk, Tags};
    use BmMarking::{Connectivity, TwoWalls};
    assert_eq!(coverage(Algorithm::BrickMortar, MemoryWalk, Connectivity), (12, 12));
    let (complete, stopped) = coverage(Algorithm::BrickMortar, Tags, Connectivity);
    eprintln!("tags: complete {complete}, stopped {stopped} of 12");
    assert_eq!(complete, 12);
    assert!((3..12).contains(&stopped), "stopped on {stopped} of 12 (6 here): sometimes, not always");
    let (two, stopped) = coverage(Algorithm::BrickMortar, MemoryWalk, TwoWalls);
    assert!(two <= 6 && stopped == 12, "two walls completed {two} of 12");
    assert_eq!(coverage(Algorithm::HybridBrickMortar, MemoryWalk, TwoWalls), (12, 12));
    assert_eq!(coverage(Algorithm::BrickMortar, Tags, TwoWalls).0, 0);
}

/// Reduced-scale measurement of §5.3 (completion under the 6.6 % error, 33×33, one agent)
/// and Fig 5.4 (mean discovery steps, 30×30, three agents) under every combination of the
/// readings: `cargo test --test it brick_mortar::measure -- --ignored --nocapture` (docs/results.md, §5.3).
#[test]
#[ignore]
fn measure() {
    use usar::memory::{ErrorModels, Odometry};
    let errors = ErrorModels { odometry: Some(Odometry::Periodic { every: 15 }), ..Default::default() };
    let fields = 40;
    for loops in [BmLoopDetection::Tags, BmLoopDetection::MemoryWalk] {
        for marking in [BmMarking::TwoWalls, BmMarking::Connectivity] {
            for fallback in [HybridFallback::WhenTrapped, HybridFallback::WhenDone] {
                let params =
                    StrategyParams { bm_loop_detection: loops, bm_marking: marking, hybrid_fallback: fallback, ..Default::default() };
                let mut line = format!("{loops:?}/{marking:?}/{fallback:?}:");
                for a in [Algorithm::BrickMortar, Algorithm::HybridBrickMortar] {
                    let (mut complete, mut discovery, mut found) = (0, 0u64, 0);
                    for f in 0..fields {
                        let c = RunConfig { stop: StopRule::TeamDone, max_steps: 200_000, errors, params, ..RunConfig::new(vec![a]) };
                        let o = Sim::new(generated(33, 5300 + f), c, f).unwrap().run();
                        complete += (o.covered_cells == o.reachable_cells) as u32;
                        let c = RunConfig { stop: StopRule::FirstVictim, max_steps: 100_000, errors, params, ..RunConfig::new(vec![a; 3]) };
                        let o = Sim::new(generated(30, 5400 + f), c, f).unwrap().run();
                        if let Some(s) = o.first_discovery_step {
                            discovery += s;
                            found += 1;
                        }
                    }
                    line += &format!(
                        " {a} complete {complete}/{fields}, discovery {:.0} ({found} found)",
                        discovery as f64 / found.max(1) as f64
                    );
                }
                eprintln!("{line}");
            }
        }
    }
    for a in [Algorithm::Ant, Algorithm::Edaea, Algorithm::Tree, Algorithm::Brw] {
        let (mut discovery, mut found) = (0u64, 0);
        for f in 0..fields {
            let c = RunConfig { stop: StopRule::FirstVictim, max_steps: 100_000, errors, ..RunConfig::new(vec![a; 3]) };
            if let Some(s) = Sim::new(generated(30, 5400 + f), c, f).unwrap().run().first_discovery_step {
                discovery += s;
                found += 1;
            }
        }
        eprintln!("{a}: discovery {:.0} ({found} found)", discovery as f64 / found.max(1) as f64);
    }
}
