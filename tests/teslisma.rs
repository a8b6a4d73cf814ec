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

#[test]
fn a_team_of_ten_covers_every_field_comes_home_and_the_mothers_map_is_true_where_it_went() {
    let mut regions = 0;
    for seed in 0..24u64 {
        let field = Arc::new(generate(&GeneratorParams { victims: 4, ..GeneratorParams::new(50, 50) }, seed).unwrap().field);
        let mut config = RunConfig::new(vec![Algorithm::Teslisma; 10]);
        config.stop = StopRule::TeamDone;
        config.max_steps = 50_000;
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

/// Fig 7.1's field 4, run 45 (6.6 % odometry error): under the former rules two Fillers,
/// lost by beliefs the error drifted, give up in a one-cell corridor and seal the way home
/// of two teammates behind them — the run reached the 20 000-step cap (at 4000 steps one
/// of them has given up for good). A lost agent that
/// gives way to the teammates it sees clears the corridor.
#[test]
fn a_corridor_blocked_by_lost_fillers_clears_when_they_give_way() {
    use usar::campaign::{Campaign, RunKey};
    use usar::scenario::{FieldSource, ScenarioFile};
    use usar::strategy::teslisma::{TeslismaParams, WallMoves};
    let mut file = ScenarioFile::load(std::path::Path::new("scenes/fig7_1_multiagent.ron")).unwrap();
    if let FieldSource::Generate { count, .. } = &mut file.scenario.fields[0] {
        *count = 5;
    }
    let campaign = Campaign::prepare(file).unwrap();
    let scenario = &campaign.file.scenario;
    let key = RunKey { field: 4, goal: 0, run: 45, team: 4 };
    let former = TeslismaParams {
        max_release_steps: u32::MAX,
        release_pair: false,
        claimed_share: 1.0,
        wall_moves: WallMoves::Four,
        reconnect_steps: 4,
        confirm_sealed: false,
        ..TeslismaParams::default()
    };
    let outcome = |give_way: bool| {
        let mut config = scenario.run_config(&scenario.teams[4]);
        config.params.teslisma = TeslismaParams { give_way, ..former };
        config.max_steps = 4000;
        let mut sim = Sim::new(campaign.fields[4].goals[0].clone(), config, campaign.run_seed(key)).unwrap();
        let out = sim.run();
        let world = sim.world_mut();
        let lost = world.query::<&AgentState>().iter(world).filter(|s| **s == AgentState::Finished).count();
        (out.stop_reason, out.steps, lost)
    };
    let (blocked, steps, lost) = outcome(false);
    assert_eq!((blocked, steps), (Some(StopReason::MaxSteps), 4000), "{lost} lost");
    assert!(lost >= 1, "a lost Filler stays in the corridor: {lost}");
    let (cleared, steps, _) = outcome(true);
    assert_eq!(cleared, Some(StopReason::FirstVictim), "the victim is found after {steps} steps");
}
