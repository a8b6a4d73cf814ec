//! TeSLiSMA (Ch 6) whole teams on generated 50×50 fields: full coverage, everyone home and
//! reported, and the mother's merged map true wherever the team stood.

use std::sync::Arc;

use usar::agent::{Agent, AgentState};
use usar::field::{CellKind, Field, GeneratorParams, Pos, generate};
use usar::mother::{GlobalMap, Topology};
use usar::schedule::StopReason;
use usar::strategy::Algorithm;
use usar::strategy::teslisma::{Docking, Teslisma};
use usar::{RunConfig, Sim, StopRule};

/// Field `seed` of the first two tests (50×50, four victims) and a TeSLiSMA team of ten run
/// until it is done. Every field is covered: the mother sends returned Fillers in again
/// (`redispatch=on`; the Ch 6 experiments, by default, do not, l.1895–1913).
fn team_of_ten(seed: u64) -> (Arc<usar::field::FieldMap>, RunConfig) {
    let field = Arc::new(generate(&GeneratorParams { victims: 4, ..GeneratorParams::new(50, 50) }, seed).unwrap().field);
    let mut config = RunConfig::new(vec![Algorithm::Teslisma; 10]);
    config.stop = StopRule::TeamDone;
    config.max_steps = 50_000;
    config.params.teslisma.redispatch = true;
    (field, config)
}

#[test]
fn a_team_of_ten_covers_every_field_comes_home_and_the_mothers_map_is_true_where_it_went() {
    let mut regions = 0;
    for seed in 0..24u64 {
        let (field, mut config) = team_of_ten(seed);
        // The Fillers' frontier goal: the nearest, as when this test was written. The text's
        // random goal (the default) is held by `under_the_random_frontier_goal_every_team_comes_home`.
        config.params.frontier_goal = usar::strategy::FrontierGoal::Nearest;
        let mut sim = Sim::new(field.clone(), config, seed).unwrap();
        let out = sim.run();
        assert_eq!(out.stop_reason, Some(StopReason::TeamDone), "field {seed}: the team finishes");
        assert_eq!(out.coverage, 1.0, "field {seed}");
        let world = sim.world_mut();
        let mut agents = world.query::<(&Agent, &AgentState, &Docking)>();
        for (a, state, docking) in agents.iter(world) {
            assert!(*state == AgentState::Docked && docking.reported, "field {seed}: agent {} {state:?}", a.id);
        }
        let corrections: u32 = world.query::<&usar::strategy::edaea::Edaea>().iter(world).map(|e| e.corrections).sum();
        let (global, index) = (world.resource::<GlobalMap>(), world.resource::<Field>());
        let (mut stood, mut stood_wrong, mut known, mut wrong) = (0, 0, 0, 0);
        for y in 0..50 {
            for x in 0..50 {
                let p = Pos::new(x, y);
                if index.visits(p) > 0 {
                    stood += 1;
                    stood_wrong += (global.belief(p) != Some(true)) as u32;
                }
                if let Some(free) = global.belief(p) {
                    known += 1;
                    wrong += (free != (field.kind(p) == Some(CellKind::Free))) as u32;
                }
            }
        }
        assert!(stood > 0 && known >= stood);
        assert_eq!((stood_wrong, wrong), (0, 0), "field {seed}: cells stood on and not held free, cells held wrong");
        assert_eq!(out.mother_map, Some((known, known)), "field {seed}: the run's map-accuracy metric");
        assert_eq!(corrections, 0, "field {seed}: without error models no belief moves");
        // The topological map of her grid (Fig 6.12) has a region for every cell stood on and
        // a Dijkstra route to each from the entrance.
        let topology = Topology::extract(50, 50, |p| global.belief(p) == Some(true));
        let entrance = field.entrance();
        for p in (0..50).flat_map(|y| (0..50).map(move |x| Pos::new(x, y))).filter(|&p| index.visits(p) > 0) {
            assert!(topology.route(entrance, p).is_some(), "field {seed}: no route to {p}");
        }
        regions += topology.graph.node_count();
    }
    assert!(regions > 24 * 3, "critical lines cut the fields into regions: {regions} in 24 fields");
}

#[test]
fn with_rf_teammates_merge_grids_fillers_negotiate_links_and_the_team_still_covers_every_field() {
    let mut links = 0;
    for seed in 0..8u64 {
        let field = Arc::new(generate(&GeneratorParams { victims: 1, generators: 2, ..GeneratorParams::new(50, 50) }, seed).unwrap().field);
        let mut config = RunConfig::new(vec![Algorithm::Teslisma; 10]);
        config.stop = StopRule::TeamDone;
        config.max_steps = 50_000;
        config.params.teslisma.rf_range = 3;
        config.params.teslisma.redispatch = true;
        let mut sim = Sim::new(field, config, seed).unwrap();
        let out = sim.run();
        assert_eq!((out.stop_reason, out.coverage), (Some(StopReason::TeamDone), 1.0), "field {seed}");
        let world = sim.world_mut();
        let mut agents = world.query::<(&AgentState, &Teslisma)>();
        for (state, t) in agents.iter(world) {
            assert_eq!(*state, AgentState::Docked, "field {seed}");
            links += t.links;
        }
    }
    assert!(links > 0, "Fillers that met formed Link chains (§6.3.1)");
}

/// Replays run `key` of a scene whose first field group is cut to `fields` fields (the
/// fields and seeds are the scene's own), with the run's configuration changed by `tune`:
/// how it stopped, after how many steps, and how many agents ended lost (Finished).
fn replay(scene: &str, fields: u32, key: usar::campaign::RunKey, tune: impl FnOnce(&mut RunConfig)) -> (Option<StopReason>, u64, usize) {
    use usar::campaign::Campaign;
    use usar::scenario::{FieldSource, ScenarioFile};
    let mut file = ScenarioFile::load(std::path::Path::new(scene)).unwrap();
    if let FieldSource::Generate { count, .. } = &mut file.scenario.fields[0] {
        *count = fields;
    }
    let campaign = Campaign::prepare(file).unwrap();
    let scenario = &campaign.file.scenario;
    let mut config = scenario.run_config(&scenario.teams[key.team]);
    tune(&mut config);
    let mut sim = Sim::new(campaign.fields[key.field].goals[key.goal].clone(), config, campaign.run_seed(key)).unwrap();
    let out = sim.run();
    let world = sim.world_mut();
    let lost = world.query::<&AgentState>().iter(world).filter(|s| **s == AgentState::Finished).count();
    (out.stop_reason, out.steps, lost)
}

/// Fig 7.1's field 4, run 45 (6.6 % odometry error): under the former rules two Fillers,
/// lost by beliefs the error drifted, gave up in a one-cell corridor and sealed the way home
/// of two teammates behind them — the run reached the 20 000-step cap. A lost agent that
/// gives way to the teammates it sees (`give_way`) cleared it. Since a Filler's virtual wall
/// also yields to a teammate's right of way, the run takes another course and ends either
/// way: with the former rules, giving way on or off, the victim is found.
#[test]
fn a_corridor_once_blocked_by_lost_fillers_clears() {
    use usar::campaign::RunKey;
    use usar::strategy::teslisma::{TeslismaParams, WallMoves};
    let key = RunKey { field: 4, goal: 0, run: 45, team: 4 };
    let former = TeslismaParams {
        max_release_steps: u32::MAX,
        release_pair: false,
        claimed_share: 1.0,
        wall_moves: WallMoves::Four,
        reconnect_steps: 4,
        confirm_sealed: false,
        relocalise_lost: false,
        ..TeslismaParams::default()
    };
    for give_way in [false, true] {
        let (stop, steps, lost) = replay("scenes/fig7_1_multiagent.ron", 5, key, |config| {
            config.params.teslisma = TeslismaParams { give_way, ..former };
            config.max_steps = 4000;
        });
        assert_eq!(stop, Some(StopReason::FirstVictim), "give_way {give_way}: {steps} steps, {lost} lost");
    }
}

/// Runs of the thesis scenes that reached their step cap before the stall fixes of issue 19
/// (each named by what held it), replayed at the scene's own cap: every one now ends as
/// its scene's stop rule says, before the cap.
#[test]
fn the_runs_that_stalled_at_the_cap_now_end() {
    use usar::campaign::RunKey;
    let key = |field, run, team| RunKey { field, goal: 0, run, team };
    let cases = [
        // A lost Filler resting in a corridor never saw the teammate that came up to it.
        ("scenes/fig7_1_multiagent.ron", 66, key(65, 6, 4), StopReason::TeamDone),
        // A Filler one cell from home by its drifted belief, walking into the border for ever.
        ("scenes/fig7_1_multiagent.ron", 39, key(38, 31, 4), StopReason::FirstVictim),
        // A belief the filter moved back and forth on the way home: the mother waited for it.
        ("scenes/sec8_1_1_pvalues.ron", 20, key(10, 63, 1), StopReason::FirstVictim),
        // A lost agent at a corridor's mouth and a wall walk giving way to it step after step.
        ("scenes/sec8_1_1_pvalues.ron", 20, key(35, 83, 1), StopReason::TeamDone),
        // A chain of four circling a one-cell island, each Head handing over to the next.
        ("scenes/fig6_14_tech2_50.ron", 61, key(60, 0, 1), StopReason::Coverage),
        // A wall walk whose way on changed at every step.
        ("scenes/fig6_16_kidnap.ron", 7, key(6, 43, 0), StopReason::TeamDone),
        // A Filler walking home shut in a dead-end pocket by a chain of two whose Heads took
        // turns to wait for it.
        ("scenes/fig6_16_kidnap.ron", 18, key(17, 14, 0), StopReason::TeamDone),
        // A Filler exploring from its frame's edge in a one-cell corridor by the entrance,
        // every cell to give way to beyond its virtual wall, and teammates walking home
        // queued behind it.
        ("scenes/fig7_1_multiagent.ron", 60, key(59, 8, 4), StopReason::TeamDone),
        ("scenes/fig7_1_multiagent.ron", 60, key(59, 34, 4), StopReason::TeamDone),
        // Four agents in a dead-end corridor, three lost by phantom rubble on the way home
        // with their wall walks spent. No rule is aimed at it: it ends because a Filler
        // earlier in the run now gives way out of its frame, and the run took another course.
        ("scenes/fig7_1_multiagent.ron", 31, key(30, 46, 4), StopReason::TeamDone),
        // A Filler beyond its frame, steered to and fro outside its edge by a way through
        // memory that starts inside it.
        ("scenes/fig6_16_kidnap.ron", 12, key(11, 28, 0), StopReason::TeamDone),
        // A Filler believed two cells beyond its grown frame, no move left inside it.
        ("scenes/fig7_1_multiagent.ron", 39, key(38, 3, 4), StopReason::FirstVictim),
        // A lost agent stepping between the two cells of a pocket, each step into the cell a
        // Filler beside it aimed at. It ends either way now: a Filler beyond its frame
        // earlier in the run walks back in, and the run takes another course.
        ("scenes/fig6_15_tech1_100.ron", 72, key(71, 1, 0), StopReason::TeamDone),
        // A Filler sent in again, travelling for 40 000 steps round a few cells by the east
        // border: its drifted belief turned its way round at every step.
        ("scenes/fig6_15_tech1_100.ron", 1, key(0, 3, 1), StopReason::TeamDone),
        // Two groups of Fillers walking home head-on in a one-cell corridor, four with the
        // long way round in their memories, two with the short way the other side: each
        // gave way to the other for ever (issue 37's `filler-done=known`); their walks home
        // now end for good once they have outlasted the bound twice.
        ("scenes/table6_3_6_4_efficiency.ron", 2, key(1, 9, 0), StopReason::TeamDone),
    ];
    // Each ends before the cap, by the reason pinned beside it. Issue 21's readings and issue
    // 37's defaults changed some of these courses: with no re-dispatch (l.1895–1913) six of
    // these teams now end done, every agent released having finished and docked before the
    // victim was found or every cell stood on (Fig 7.1's four, §8.1.1's second, Fig 6.15's
    // first). A change of any is made here by hand, with its cause.
    let mut ended = Vec::new();
    for (scene, fields, key, stop) in cases {
        let (reason, steps, lost) = replay(scene, fields, key, |_| {});
        ended.push((scene, key, reason, stop, steps, lost));
    }
    for (scene, key, reason, stop, steps, lost) in ended {
        assert_eq!(reason, Some(stop), "{scene} {key:?}: after {steps} steps, {lost} lost");
    }
}

/// The first test's frontier goal is the nearest: under the text's random goal (the default)
/// every team of the 24 fields covers and comes home too. One agent of field 1 used to end
/// short of home, having found no way through its memory (a known defect,
/// docs/interpretations.md, issue 21; field 13 before issue 37's EDAEA); with a Filler done
/// once its frame is known (`filler-done=known`) none does. Pinned, so that it cannot come
/// back unseen.
#[test]
fn under_the_random_frontier_goal_every_team_comes_home() {
    let mut short = Vec::new();
    for seed in 0..24u64 {
        let (field, config) = team_of_ten(seed);
        let mut sim = Sim::new(field, config, seed).unwrap();
        let out = sim.run();
        let world = sim.world_mut();
        let out_of_home = world.query::<&AgentState>().iter(world).filter(|s| **s != AgentState::Docked).count();
        if out_of_home > 0 || out.stop_reason != Some(StopReason::TeamDone) || out.coverage < 1.0 {
            short.push((seed, out_of_home));
        }
    }
    assert_eq!(short, [], "fields whose teams did not all come home");
}

/// Fig 6.16's kidnap draw (every other test kidnaps at a fixed step): over 40 runs of its
/// setting the kidnap falls on one of 15, 25, … 145, on more than five of them, and the same
/// seed draws the same step and agent.
#[test]
fn fig_6_16s_kidnap_is_drawn_from_its_time_limits() {
    use usar::memory::{Kidnap, KidnapDraw};
    let field = Arc::new(generate(&GeneratorParams { victims: 1, generators: 2, ..GeneratorParams::new(50, 50) }, 616).unwrap().field);
    let kidnapped = |seed: u64| {
        let mut config = RunConfig::new(vec![Algorithm::Teslisma; 10]);
        (config.stop, config.max_steps) = (StopRule::MaxSteps, 160);
        config.params.teslisma.pebbles = 0.2;
        config.errors.kidnap = Some(Kidnap { step: 15, agent: 0, records: 10, draw: Some(KidnapDraw { every: 10, last: 145 }) });
        let mut sim = Sim::new(field.clone(), config, seed).unwrap();
        let out = sim.run();
        let agent = sim.world().resource::<usar::memory::KidnapLog>().agent;
        (out.kidnap.map(|k| k.0), agent)
    };
    let mut steps = std::collections::BTreeSet::new();
    for seed in 0..40 {
        let (step, agent) = kidnapped(seed);
        let step = step.unwrap_or_else(|| panic!("seed {seed}: a kidnap by step 160"));
        assert!((15..=145).contains(&step) && (step - 15) % 10 == 0, "seed {seed}: kidnapped at {step}");
        assert!(agent.is_some_and(|a| a < 10), "seed {seed}: {agent:?}");
        assert_eq!(kidnapped(seed), (Some(step), agent), "seed {seed}: the same draw again");
        steps.insert(step);
    }
    assert!(steps.len() > 5, "drawn steps {steps:?}");
}
