//! The memory-based explorers (SPEC §5–6) on generated fields: what each must do without
//! errors, and what the error models do to them.

use std::collections::VecDeque;
use std::sync::Arc;

use bevy::prelude::*;
use proptest::prelude::*;
use usar::agent::{Agent, AgentState, BelievedPose, Pose};
use usar::field::{CellKind, FieldMap, GeneratorParams, NEIGHBOURS_8, files, generate, victim_cells};
use usar::memory::{ErrorModels, Kidnap, Memories, MemoryMode, Odometry};
use usar::metrics::RunOutcome;
use usar::schedule::StopReason;
use usar::strategy::{Algorithm, EantScatter, EantWeights, HybridFallback, StrategyParams, TreeRandomStep};
use usar::{RunConfig, Sim, StopRule};

fn field(size: u32, generators: u32, seed: u64) -> Arc<FieldMap> {
    Arc::new(generate(&GeneratorParams { generators, ..GeneratorParams::new(size, size) }, seed).unwrap().field)
}

/// usar's former Hybrid B&M fallback (ANT only once B&M is done), which the tests that use it
/// were written for; B&M's marking and loop walk are the defaults (SPEC §6), and
/// `tests/it/brick_mortar.rs` tests the others.
fn hybrid_when_done() -> StrategyParams {
    StrategyParams { hybrid_fallback: HybridFallback::WhenDone, ..Default::default() }
}

fn config(algorithm: Algorithm, agents: usize, stop: StopRule, max_steps: u64) -> RunConfig {
    RunConfig { stop, max_steps, ..RunConfig::new(vec![algorithm; agents]) }
}

/// EANT agents ranking their segments by `weights`.
fn eant_config(weights: EantWeights, agents: usize, stop: StopRule, max_steps: u64) -> RunConfig {
    let mut config = config(Algorithm::Eant, agents, stop, max_steps);
    config.params.eant_weights = weights;
    config
}

fn states(sim: &mut Sim) -> Vec<AgentState> {
    sim.world_mut().query::<&AgentState>().iter(sim.world()).copied().collect()
}

/// Moves from the entrance to the nearest free cell with a victim cell in its window, by
/// 8-neighbour moves that cut no corner: computed here from the map alone.
fn bfs_to_victim_view(map: &FieldMap) -> Option<u32> {
    let free = |p: IVec2| map.kind(p) == Some(CellKind::Free);
    let sees_victim = |p: IVec2| map.victims().iter().flat_map(|&v| victim_cells(v)).any(|c| NEIGHBOURS_8.iter().any(|&d| p + d == c));
    let mut dist = vec![u32::MAX; map.cell_count()];
    let mut queue = VecDeque::from([map.entrance()]);
    dist[map.index(map.entrance()).unwrap()] = 0;
    while let Some(p) = queue.pop_front() {
        let d = dist[map.index(p).unwrap()];
        if sees_victim(p) {
            return Some(d);
        }
        for (k, &step) in NEIGHBOURS_8.iter().enumerate() {
            let q = p + step;
            let corner_ok = k % 2 == 0 || (free(p + NEIGHBOURS_8[(k + 7) % 8]) && free(p + NEIGHBOURS_8[(k + 1) % 8]));
            if free(q) && corner_ok && dist[map.index(q).unwrap()] == u32::MAX {
                dist[map.index(q).unwrap()] = d + 1;
                queue.push_back(q);
            }
        }
    }
    None
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(40))]

    /// TREE alone, strict, is a depth-first search: it stands on every reachable cell,
    /// moving along each spanning-tree edge twice at most, and ends back at the entrance,
    /// docked.
    #[test]
    fn tree_alone_covers_every_reachable_cell_and_stops(size in 8u32..40, generators in 1u32..3, seed in 0u64..10_000) {
        let map = field(size, generators, seed);
        let mut config = config(Algorithm::Tree, 1, StopRule::TeamDone, 1_000_000);
        config.params.tree_random_step = TreeRandomStep::Strict;
        let mut sim = Sim::new(map, config, seed).unwrap();
        let o = sim.run();
        prop_assert_eq!(o.stop_reason, Some(StopReason::TeamDone));
        prop_assert_eq!(o.covered_cells, o.reachable_cells);
        prop_assert!(o.steps <= 2 * o.reachable_cells as u64, "{} steps for {} cells", o.steps, o.reachable_cells);
        prop_assert_eq!(states(&mut sim), vec![AgentState::Docked]);
    }

    /// TREE alone with Alg 3's random step stands on every reachable cell too, and stops
    /// when its memory is complete (its stack never empties), docked at the entrance.
    #[test]
    fn tree_with_its_random_step_covers_every_reachable_cell_and_stops_complete(size in 8u32..40, generators in 1u32..3, seed in 0u64..10_000) {
        let map = field(size, generators, seed);
        let mut sim = Sim::new(map, config(Algorithm::Tree, 1, StopRule::TeamDone, 1_000_000), seed).unwrap();
        let o = sim.run();
        prop_assert_eq!(o.stop_reason, Some(StopReason::TeamDone));
        prop_assert_eq!(o.covered_cells, o.reachable_cells);
        prop_assert!(sim.world().resource::<Memories>().0[0].is_complete());
        prop_assert_eq!(states(&mut sim), vec![AgentState::Docked]);
    }

    /// Brick & Mortar alone stands on every reachable cell and stops with its memory complete.
    #[test]
    fn brick_and_mortar_alone_covers_every_reachable_cell_and_stops_complete(size in 8u32..40, generators in 1u32..3, seed in 0u64..10_000) {
        let map = field(size, generators, seed);
        let c = RunConfig { params: hybrid_when_done(), ..config(Algorithm::BrickMortar, 1, StopRule::TeamDone, 1_000_000) };
        let mut sim = Sim::new(map, c, seed).unwrap();
        let o = sim.run();
        prop_assert_eq!(o.stop_reason, Some(StopReason::TeamDone));
        prop_assert_eq!(o.covered_cells, o.reachable_cells);
        let memory = &sim.world().resource::<Memories>().0[0];
        prop_assert!(memory.is_complete());
        prop_assert_eq!(memory.unresolved(), memory.count_unresolved());
    }

    /// Oracle's discovery step is the BFS distance to the nearest cell that sees a victim.
    #[test]
    fn oracle_discovers_at_the_bfs_distance(size in 8u32..50, victims in 1u32..3, seed in 0u64..10_000) {
        let victims = victims.min(usar::field::max_victims(size, size));
        let map = Arc::new(generate(&GeneratorParams { victims, ..GeneratorParams::new(size, size) }, seed).unwrap().field);
        let expected = bfs_to_victim_view(&map).expect("AllVictims fields see their victims");
        let o = Sim::new(map, config(Algorithm::Oracle, 1, StopRule::FirstVictim, 100_000), seed).unwrap().run();
        prop_assert_eq!(o.first_discovery_step, Some(expected as u64));
    }

    /// ANT stands on every reachable cell within a step budget.
    #[test]
    fn ant_covers_every_reachable_cell_within_a_budget(size in 8u32..40, generators in 1u32..3, seed in 0u64..10_000) {
        let map = field(size, generators, seed);
        let budget = 50 * map.reachable_cells() as u64;
        let o = Sim::new(map, config(Algorithm::Ant, 1, StopRule::Coverage(1.0), budget), seed).unwrap().run();
        prop_assert_eq!(o.stop_reason, Some(StopReason::Coverage), "not covered in {} steps", budget);
    }

    /// Frontier finishes when nothing reachable is left unknown: every reachable cell is in
    /// its memory as free. (It need not stand on each: it sees eight around it.)
    #[test]
    fn frontier_alone_knows_every_reachable_cell_when_done(size in 8u32..40, seed in 0u64..10_000) {
        let map = field(size, 2, seed);
        let mut sim = Sim::new(map.clone(), config(Algorithm::Frontier, 1, StopRule::TeamDone, 1_000_000), seed).unwrap();
        let o = sim.run();
        prop_assert_eq!(o.stop_reason, Some(StopReason::TeamDone));
        let memory = &sim.world().resource::<Memories>().0[0];
        let reachable = map.reachable();
        for (i, &r) in reachable.iter().enumerate() {
            prop_assert!(!r || memory.is_free(map.pos(i)), "reachable cell {:?} unknown", map.pos(i));
        }
    }

    /// EANT ranking visits first stops with its memory complete, so every reachable cell has
    /// been stood on.
    #[test]
    fn eant_stops_with_the_field_covered(size in 8u32..34, seed in 0u64..10_000) {
        let map = field(size, 2, seed);
        let o = Sim::new(map, eant_config(EantWeights::VisitsThenWeights, 1, StopRule::TeamDone, 1_000_000), seed).unwrap().run();
        prop_assert_eq!(o.stop_reason, Some(StopReason::TeamDone));
        prop_assert_eq!(o.covered_cells, o.reachable_cells);
    }
}

/// Teams of three cover every reachable cell, with own or shared memories, and all make it
/// home but on one field: TREE's team of own memories on field 0, pinned here. (Agents of
/// separate memories, each wanting the cells the other stands on, can jam a corridor: that
/// congestion is real, and is what TeSLiSMA's chains are for, §7.1.)
#[test]
fn teams_of_every_memory_strategy_cover_fields_and_go_home() {
    let mut jammed = Vec::new();
    for algorithm in [Algorithm::Tree, Algorithm::BrickMortar, Algorithm::HybridBrickMortar, Algorithm::Eant] {
        for memory in [MemoryMode::Own, MemoryMode::Shared] {
            for f in 0..6 {
                let mut c = RunConfig { params: hybrid_when_done(), ..config(algorithm, 3, StopRule::TeamDone, 100_000) };
                c.memory = memory;
                // EANT by weights alone (Alg 9's letter) need not complete its memory.
                c.params.eant_weights = EantWeights::VisitsThenWeights;
                let mut sim = Sim::new(field(33, 2, 500 + f), c, f).unwrap();
                let o = sim.run();
                assert_eq!(o.covered_cells, o.reachable_cells, "{algorithm} {memory:?} field {f}");
                if !states(&mut sim).iter().all(|s| *s == AgentState::Docked) {
                    jammed.push(format!("{algorithm} {memory:?} field {f}"));
                }
            }
        }
    }
    assert_eq!(jammed, ["tree Own field 0"], "teams not all home");
}

/// Without errors a memory records exactly the arrivals of the agents using it: one shared
/// grid holds the team's visit counts cell by cell, and own grids add up to them.
#[test]
fn memories_count_the_arrivals_of_their_agents() {
    let map = field(33, 2, 5);
    for memory in [MemoryMode::Shared, MemoryMode::Own] {
        let mut c = config(Algorithm::Ant, 4, StopRule::MaxSteps, 300);
        c.memory = memory;
        let mut sim = Sim::new(map.clone(), c, 1).unwrap();
        sim.run();
        let grids = &sim.world().resource::<Memories>().0;
        assert_eq!(grids.len(), if memory == MemoryMode::Shared { 1 } else { 4 });
        let field = sim.world().resource::<usar::field::Field>();
        for i in 0..map.cell_count() {
            let p = map.pos(i);
            let recorded: u32 = grids.iter().map(|g| g.visits(p)).sum();
            assert_eq!(recorded, field.visits(p), "{memory:?} at {p:?}");
        }
    }
}

/// Fraction of `fields` 30×30 fields (the size of Fig 5.4) a single agent covers entirely.
fn completion(algorithm: Algorithm, stop: StopRule, errors: ErrorModels, fields: u64) -> (u64, Vec<RunOutcome>) {
    let mut complete = 0;
    let mut outcomes = Vec::new();
    for f in 0..fields {
        let map = field(30, 2, 1000 + f);
        let mut c = RunConfig { params: hybrid_when_done(), ..config(algorithm, 1, stop, 60_000) };
        c.errors = errors;
        let o = Sim::new(map, c, f).unwrap().run();
        complete += (o.covered_cells == o.reachable_cells) as u64;
        outcomes.push(o);
    }
    (complete, outcomes)
}

/// §5.3: with the 6.6 % odometry error B&M completes only 17 of 100 fields, its wrongly laid
/// walls shutting off part of the field (at most half here: 8 of 30); Hybrid B&M and ANT
/// still cover every field.
#[test]
fn periodic_odometry_error_defeats_brick_and_mortar_but_not_hybrid_or_ant() {
    let error = ErrorModels { odometry: Some(Odometry::Periodic { every: 15 }), ..Default::default() };
    let fields = 30;
    let (clean, _) = completion(Algorithm::BrickMortar, StopRule::TeamDone, ErrorModels::default(), fields);
    assert_eq!(clean, fields, "B&M without error completes every field");
    let (bm, outcomes) = completion(Algorithm::BrickMortar, StopRule::TeamDone, error, fields);
    assert!(outcomes.iter().all(|o| o.stop_reason == Some(StopReason::TeamDone)), "B&M still stops");
    assert!(bm * 2 <= fields, "B&M with error completed {bm} of {fields}");
    let (hybrid, _) = completion(Algorithm::HybridBrickMortar, StopRule::TeamDone, error, fields);
    let (ant, _) = completion(Algorithm::Ant, StopRule::Coverage(1.0), error, fields);
    eprintln!("under the 6.6 % error: B&M completed {bm}, Hybrid B&M {hybrid}, ANT {ant} of {fields}");
    assert_eq!((hybrid, ant), (fields, fields), "Hybrid B&M and ANT completed {hybrid} and {ant} of {fields}");
}

/// A lone Hybrid B&M without error is never trapped, so it runs exactly as B&M.
#[test]
fn hybrid_brick_and_mortar_without_error_is_brick_and_mortar() {
    for seed in 0..10 {
        let map = field(33, 2, 21 + seed);
        let run = |a| {
            let c = RunConfig { params: hybrid_when_done(), ..config(a, 1, StopRule::TeamDone, 100_000) };
            Sim::new(map.clone(), c, seed).unwrap().run()
        };
        assert_eq!(run(Algorithm::BrickMortar), run(Algorithm::HybridBrickMortar), "seed {seed}");
    }
}

fn pose_errors(sim: &mut Sim) -> Vec<i32> {
    let w = sim.world_mut();
    let mut v: Vec<(u16, i32)> =
        w.query::<(&Agent, &Pose, &BelievedPose)>().iter(w).map(|(a, p, b)| (a.id, (p.0 - b.0).abs().max_element())).collect();
    v.sort_unstable();
    v.into_iter().map(|e| e.1).collect()
}

/// With slip the agents' dead reckoning drifts from their true pose; without it, it never does.
#[test]
fn slip_makes_believed_poses_drift() {
    let map = field(50, 2, 8);
    let mut drifted = 0;
    for seed in 0..5 {
        let mut clean = config(Algorithm::Ant, 3, StopRule::MaxSteps, 2000);
        let mut sim = Sim::new(map.clone(), clean.clone(), seed).unwrap();
        sim.run();
        assert!(pose_errors(&mut sim).iter().all(|&e| e == 0));
        clean.errors.slip = Some(0.15);
        let mut sim = Sim::new(map.clone(), clean, seed).unwrap();
        sim.run();
        drifted += pose_errors(&mut sim).iter().filter(|&&e| e > 0).count();
    }
    assert!(drifted >= 10, "only {drifted} of 15 agents drifted");
}

/// A kidnap takes back the agent's last records and sends its belief back to where it was
/// before them.
#[test]
fn a_kidnap_sends_the_belief_back_ten_records() {
    let map = Arc::new(files::from_rows(&["....................", "...................."]).unwrap());
    let mut c = config(Algorithm::Tree, 1, StopRule::MaxSteps, 15);
    c.errors.kidnap = Some(Kidnap { step: 15, agent: 0, records: 10, draw: None });
    let mut sim = Sim::new(map, c, 0).unwrap();
    sim.run();
    let w = sim.world_mut();
    let (pose, believed) = w.query::<(&Pose, &BelievedPose)>().single(w).map(|(p, b)| (p.0, b.0)).unwrap();
    // TREE sweeps east along the south row: 15 moves, then the belief is 10 records back.
    assert_eq!(pose, IVec2::new(15, 0));
    assert_eq!(believed, IVec2::new(5, 0));
    let grid = &sim.world().resource::<Memories>().0[0];
    assert_eq!(grid.visits(IVec2::new(6, 0)), 0, "the lost records are forgotten");
    assert_eq!(grid.visits(IVec2::new(5, 0)), 1);
}

/// Under every error model the incremental completeness count stays exact.
#[test]
fn the_memory_completeness_count_stays_exact_under_errors() {
    let map = field(33, 2, 4);
    for errors in [
        ErrorModels { odometry: Some(Odometry::Periodic { every: 5 }), ..Default::default() },
        ErrorModels { slip: Some(0.2), kidnap: Some(Kidnap { step: 150, agent: 1, records: 10, draw: None }), ..Default::default() },
    ] {
        let mut c = config(Algorithm::HybridBrickMortar, 3, StopRule::MaxSteps, 400);
        c.errors = errors;
        let mut sim = Sim::new(map.clone(), c, 9).unwrap();
        for _ in 0..40 {
            for _ in 0..10 {
                sim.step();
            }
            for grid in &sim.world().resource::<Memories>().0 {
                assert_eq!(grid.unresolved(), grid.count_unresolved());
            }
        }
    }
}

/// Poses of the agents by id, and each agent's steps in the field.
fn poses_by_id(sim: &mut Sim) -> Vec<(u16, IVec2, u32)> {
    let mut v: Vec<_> =
        sim.world_mut().query::<(&Agent, &Pose, &usar::agent::StepsTaken)>().iter(sim.world()).map(|(a, p, s)| (a.id, p.0, s.0)).collect();
    v.sort_by_key(|x| x.0);
    v
}

/// How EANT differs from ANT (§7.1), first: for its first NP = 20 steps each EANT agent
/// follows its default angle — N, NE, E by id in turn — so on an open floor three agents
/// released at the corner (0,0) fan out along the column, the diagonal and the row, one cell
/// a step. ANT agents, each taking a least-visited neighbour, keep to no such ray.
#[test]
fn eant_agents_scatter_along_their_default_angles_and_ant_agents_do_not() {
    let open: Vec<String> = (0..24).map(|_| ".".repeat(24)).collect();
    let rows: Vec<&str> = open.iter().map(String::as_str).collect();
    let map = Arc::new(files::from_rows(&rows).unwrap());
    assert_eq!(map.entrance(), IVec2::ZERO);
    let on_ray = |id: u16, p: IVec2| match id % 3 {
        0 => p.x == 0,
        1 => p.x == p.y,
        _ => p.y == 0,
    };
    let mut eant = Sim::new(map.clone(), config(Algorithm::Eant, 3, StopRule::MaxSteps, 1000), 4).unwrap();
    for _ in 0..15 {
        eant.step();
    }
    let agents = poses_by_id(&mut eant);
    assert_eq!(agents.len(), 3);
    for &(id, p, steps) in &agents {
        assert!(steps >= 10, "agent {id} in the field {steps} steps");
        assert!(on_ray(id, p), "EANT agent {id} at {p:?} off its default angle");
        assert_eq!(p.x.max(p.y) as u32, steps, "agent {id}: one cell along its angle each step");
    }
    let mut ant = Sim::new(map, config(Algorithm::Ant, 3, StopRule::MaxSteps, 1000), 4).unwrap();
    for _ in 0..15 {
        ant.step();
    }
    let agents = poses_by_id(&mut ant);
    assert!(agents.iter().any(|&(id, p, _)| !on_ray(id, p)), "ANT agents all on EANT's rays: {agents:?}");
}

/// How EANT differs from ANT, second: an EANT agent stops once its memory frame is complete
/// (Alg 9), so a team-done run ends by itself with the field covered; an ANT agent cannot
/// tell that it has covered the field (§7.1) and walks on until the step budget.
#[test]
fn eant_stops_by_itself_when_its_memory_is_complete_and_ant_never_does() {
    for seed in 0..3 {
        let map = field(16, 2, 40 + seed);
        let budget = 60 * map.reachable_cells() as u64;
        let eant = Sim::new(map.clone(), eant_config(EantWeights::VisitsThenWeights, 2, StopRule::TeamDone, budget), seed).unwrap().run();
        assert_eq!(eant.stop_reason, Some(StopReason::TeamDone), "seed {seed}");
        // Alg 9 at its word ranks by weight alone and may never complete its memory: the
        // step budget then ends the run.
        let alone = Sim::new(map.clone(), eant_config(EantWeights::WeightsAlone, 2, StopRule::TeamDone, budget), seed).unwrap().run();
        assert_eq!(alone.stop_reason, Some(StopReason::MaxSteps), "seed {seed}: weights alone ended by itself");
        assert!(alone.covered_cells < alone.reachable_cells, "seed {seed}: weights alone covered the field");
        assert_eq!(eant.covered_cells, eant.reachable_cells);
        let mut ant = Sim::new(map, config(Algorithm::Ant, 2, StopRule::TeamDone, budget), seed).unwrap();
        let o = ant.run();
        assert_eq!(o.stop_reason, Some(StopReason::MaxSteps), "seed {seed}");
        assert_eq!(o.covered_cells, o.reachable_cells, "seed {seed}: ANT covered the field long before, and walked on");
        assert!(states(&mut ant).iter().all(|s| *s == AgentState::Active), "ANT agents still exploring at the budget");
    }
}

/// Alg 3 lines 14–29 on a corridor with a dead end east of the entrance and the rest of the
/// field north of it: TREE goes east to the dead end (3,0) and back to its parent (2,0),
/// where nothing is unvisited. Strict, it backs on to (1,0) every time; with the random
/// step (line 22) it steps to a random free neighbour instead — back into the dead end on
/// some seeds, which the stack never asks for — and still covers the field and stops.
#[test]
fn tree_back_at_a_parent_with_nothing_new_steps_at_random_and_strict_backs_on() {
    let map = Arc::new(files::from_rows(&[".@@@", ".@@@", "...."]).unwrap());
    let after_parent = |reading, seed| {
        let mut config = config(Algorithm::Tree, 1, StopRule::TeamDone, 500);
        config.params.tree_random_step = reading;
        let mut sim = Sim::new(map.clone(), config, seed).unwrap();
        let mut trail = Vec::new();
        for _ in 0..40 {
            sim.step();
            trail.extend(poses_by_id(&mut sim).first().map(|a| a.1));
        }
        trail.dedup();
        // The first step is taken on release, from the entrance (0,0).
        let at = |x, y| IVec2::new(x, y);
        assert_eq!(trail[..4], [at(1, 0), at(2, 0), at(3, 0), at(2, 0)], "{reading:?}, seed {seed}");
        let o = sim.run();
        assert_eq!((o.stop_reason, o.covered_cells), (Some(StopReason::TeamDone), o.reachable_cells), "{reading:?}, seed {seed}");
        trail[4]
    };
    let strict: Vec<_> = (0..16).map(|seed| after_parent(TreeRandomStep::Strict, seed)).collect();
    assert!(strict.iter().all(|&p| p == IVec2::new(1, 0)), "{strict:?}");
    let random: Vec<_> = (0..16).map(|seed| after_parent(TreeRandomStep::RandomStep, seed)).collect();
    assert!(random.iter().all(|&p| p == IVec2::new(1, 0) || p == IVec2::new(3, 0)), "{random:?}");
    assert!(random.contains(&IVec2::new(3, 0)) && random.contains(&IVec2::new(1, 0)), "{random:?}");
}

/// The positions and NP counts of a lone EANT agent (id 0, default angle north) after each
/// step of its scatter phase, on a field whose wall at y = 5 blocks the three western
/// columns.
fn scatter_trail(scatter: EantScatter, seed: u64) -> (Arc<FieldMap>, Vec<(IVec2, u32)>) {
    let mut rows: Vec<String> = (0..24).map(|_| ".".repeat(6)).collect();
    rows[24 - 1 - 5] = "@@@...".into();
    let rows: Vec<&str> = rows.iter().map(String::as_str).collect();
    let map = Arc::new(files::from_rows(&rows).unwrap());
    let mut config = config(Algorithm::Eant, 1, StopRule::MaxSteps, 1000);
    config.params.eant_scatter = scatter;
    let mut sim = Sim::new(map.clone(), config, seed).unwrap();
    let mut trail = Vec::new();
    while trail.last().is_none_or(|&(_, np)| np < 20) && sim.steps() < 1000 {
        sim.step();
        let world = sim.world_mut();
        trail.extend(world.query::<(&Pose, &usar::strategy::eant::Eant)>().iter(world).map(|(p, e)| (p.0, e.np)));
    }
    (map, trail)
}

/// Alg 9 lines 36–38 with Alg 4 (`eant-scatter=default-angle`): the agent scatters for NP =
/// 20 steps; each step it goes north where north is free, and where the wall blocks it a
/// single random step of the four (Alg 4 lines 8–10). `brownian`, the former scatter, also
/// ends after NP time steps, but gets round the wall by Brownian segments of eq 3.1.
#[test]
fn eant_keeps_its_default_angle_for_np_steps_with_a_random_step_at_each_obstacle() {
    let north = IVec2::new(0, 1);
    for seed in 0..6 {
        let (map, trail) = scatter_trail(EantScatter::DefaultAngle, seed);
        assert_eq!(trail.last().unwrap().1, 20, "seed {seed}: scatter ends");
        let mut detours = 0;
        for w in trail.windows(2) {
            let ((p, np), (q, next)) = (w[0], w[1]);
            if map.kind(p + north) == Some(CellKind::Free) {
                assert_eq!((q - p, next), (north, np + 1), "seed {seed}: north from {p:?} while free");
            } else {
                detours += 1;
                assert_eq!(next, np + 1, "seed {seed}: a detour step counts");
                assert_eq!((q - p).abs().element_sum(), 1, "seed {seed}: one step of the four from {p:?} to {q:?}");
            }
        }
        assert!(detours > 0, "seed {seed}: the wall was met");
        assert_eq!(trail.iter().filter(|&&(_, np)| np > 0).count(), 20, "seed {seed}: NP time steps");
        let (_, brownian) = scatter_trail(EantScatter::Brownian, seed);
        assert_eq!(brownian.iter().filter(|&&(_, np)| np > 0).count(), 20, "seed {seed}: NP time steps");
        assert!(brownian.windows(2).filter(|w| w[1].0 - w[0].0 == north).count() < 20, "seed {seed}");
    }
}
