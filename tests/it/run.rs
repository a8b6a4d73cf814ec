//! Whole runs on small fields with fixed seeds, and the invariants of the ECS step.

use std::sync::Arc;

use bevy::ecs::schedule::{LogLevel, ScheduleBuildSettings, ScheduleLabel};
use bevy::prelude::*;
use proptest::prelude::*;
use usar::agent::{Agent, AgentState, Pose};
use usar::field::{CellKind, Field, FieldMap, GeneratorParams, files, generate};
use usar::memory::{ErrorModels, Kidnap, MemoryMode, Odometry};
use usar::schedule::{SimReset, SimStep, StopReason};
use usar::strategy::Algorithm;
use usar::{RunConfig, Sim, StopRule};

fn brw(agents: usize) -> RunConfig {
    RunConfig::new(vec![Algorithm::Brw; agents])
}

/// A corridor along the south edge with a victim at its east end: the agent must walk it.
fn corridor() -> Arc<FieldMap> {
    Arc::new(files::from_rows(&["@@@@@@@@@@VV", "@@@@@@@@@@VV", "..........@@"]).unwrap())
}

#[test]
fn the_step_schedule_has_no_ambiguous_systems() {
    let mut app = App::empty();
    // The built-ins, whatever another test of this binary has registered.
    app.add_plugins(usar::SimPlugin { algorithms: Some(Algorithm::builtins()), ..Default::default() });
    let strict = ScheduleBuildSettings { ambiguity_detection: LogLevel::Error, ..default() };
    for label in [SimStep.intern(), SimReset.intern()] {
        app.edit_schedule(label, |s| {
            s.set_build_settings(strict.clone());
        });
    }
    let world = app.world_mut();
    let mut schedules = world.remove_resource::<Schedules>().unwrap();
    for label in [SimStep.intern(), SimReset.intern()] {
        let schedule = schedules.get_mut(label).unwrap();
        schedule.initialize(world).expect("no ambiguous systems");
    }
}

#[test]
fn brw_walks_the_corridor_to_the_victim() {
    let field = corridor();
    // The victim block at x = 10..11, y = 1..2 is first in view from (9, 0).
    for seed in 0..50 {
        let outcome = Sim::new(field.clone(), brw(1), seed).unwrap().run();
        assert_eq!(outcome.stop_reason, Some(StopReason::FirstVictim));
        let step = outcome.first_discovery_step.unwrap();
        assert!(step >= 9, "seed {seed}: found at step {step}, closer than the corridor allows");
        assert_eq!(outcome.steps, step);
        assert_eq!(outcome.covered_cells, 10, "the whole corridor was walked");
        assert_eq!(outcome.agent_steps, vec![step as u32]);
    }
}

fn on_grid(sim: &mut Sim) -> usize {
    sim.world_mut().query::<&AgentState>().iter(sim.world()).filter(|s| **s != AgentState::WithMother).count()
}

#[test]
fn the_mother_releases_one_agent_at_a_time_into_an_empty_entrance() {
    // In the corridor agent 1, released at step 1, is boxed in by agent 0 at step 2: the
    // entrance stays occupied and the mother waits.
    let mut sim = Sim::new(corridor(), brw(3), 4).unwrap();
    assert_eq!(on_grid(&mut sim), 1, "the first agent enters at step 0");
    sim.step();
    assert_eq!(on_grid(&mut sim), 2);
    sim.step();
    assert_eq!(on_grid(&mut sim), 2, "the entrance is still occupied");
    // In the open, at most one agent a step, until the whole team is in.
    let open = Arc::new(files::from_rows(&["......"; 6]).unwrap());
    for seed in 0..20 {
        let mut sim = Sim::new(open.clone(), brw(5), seed).unwrap();
        let mut count = on_grid(&mut sim);
        for _ in 0..40 {
            sim.step();
            let now = on_grid(&mut sim);
            assert!(now == count || now == count + 1, "seed {seed}: {count} -> {now}");
            count = now;
        }
        assert_eq!(count, 5, "seed {seed}");
    }
}

#[test]
fn a_reset_run_equals_a_fresh_one() {
    let field = Arc::new(generate(&GeneratorParams::new(33, 33), 3).unwrap().field);
    let mut reused = Sim::new(field.clone(), brw(3), 100).unwrap();
    reused.run();
    for seed in [7, 8, 9] {
        reused.reset(seed);
        let again = reused.run();
        let fresh = Sim::new(field.clone(), brw(3), seed).unwrap().run();
        assert_eq!(again, fresh, "seed {seed}");
    }
}

#[test]
fn stop_rules_end_runs_where_they_say() {
    let field = corridor();
    let mut config = brw(2);
    config.stop = StopRule::Coverage(1.0);
    let o = Sim::new(field.clone(), config.clone(), 1).unwrap().run();
    assert_eq!(o.stop_reason, Some(StopReason::Coverage));
    assert_eq!(o.covered_cells, o.reachable_cells);
    assert_eq!(o.coverage_steps[4], Some(o.steps));

    config.stop = StopRule::TeamDone;
    config.battery = Some(5);
    let o = Sim::new(field.clone(), config.clone(), 1).unwrap().run();
    assert_eq!(o.stop_reason, Some(StopReason::TeamDone));
    assert_eq!(o.agent_steps, vec![5, 5]);
    assert_eq!(o.steps, 6, "the second agent enters at step 1 and spends its 5 steps");

    config.stop = StopRule::MaxSteps;
    config.battery = None;
    config.max_steps = 17;
    let o = Sim::new(field, config, 1).unwrap().run();
    assert_eq!((o.stop_reason, o.steps), (Some(StopReason::MaxSteps), 17));
}

#[test]
fn metrics_follow_their_equations() {
    let field = Arc::new(generate(&GeneratorParams::new(33, 33), 5).unwrap().field);
    let o = Sim::new(field, brw(3), 11).unwrap().run();
    let total: u32 = o.agent_steps.iter().sum();
    assert!((o.q_ee - 100.0 * o.covered_cells as f64 / total as f64).abs() < 1e-9, "eq 4.2");
    assert!((o.p_ea - 100.0 * o.coverage).abs() < 1e-9, "eq 4.1");
    assert!((o.hours - o.steps as f64 * 0.01).abs() < 1e-9, "36 s per step");
    assert!((o.area_m2 - o.covered_cells as f64 * 0.01).abs() < 1e-9);
    let r_sc = o.r_sc_m2_per_hour.unwrap();
    assert!((r_sc - o.area_m2 / o.hours).abs() < 1e-9);
    assert!((o.q_ee_m2_per_hour.unwrap() * 3.0 - r_sc).abs() < 1e-9, "R_SC = tna · Q_EE");
    assert!(o.pmf.iter().all(|p| (0.0..=1.0).contains(p)));
    assert_eq!(o.pmf.len() as u64, o.steps.div_ceil(100));
}

#[test]
fn the_pmf_accounts_for_every_covered_cell() {
    // One agent spends exactly `slot` agent-steps in every full slot, so Σ p_k × steps_k
    // must give back the covered cells (eq 3.5's new-cell visits, the entrance included).
    let field = Arc::new(generate(&GeneratorParams::new(33, 33), 8).unwrap().field);
    for (seed, slot) in [(1, 100), (2, 37), (3, 1)] {
        let mut config = brw(1);
        config.pmf_slot = slot;
        let o = Sim::new(field.clone(), config, seed).unwrap().run();
        let full = (o.steps / slot as u64) as usize;
        let mut cells = 0.0;
        for (k, p) in o.pmf.iter().enumerate() {
            let steps = if k < full { slot as u64 } else { o.steps - full as u64 * slot as u64 };
            cells += p * steps as f64;
        }
        assert!((cells - o.covered_cells as f64).abs() < 1e-6, "seed {seed}: {cells} vs {}", o.covered_cells);
    }
}

fn check_invariants(sim: &mut Sim) -> std::result::Result<(), TestCaseError> {
    let poses: Vec<(u16, IVec2)> = sim
        .world_mut()
        .query::<(&Agent, &Pose, &AgentState)>()
        .iter(sim.world())
        .filter(|(_, _, s)| !matches!(**s, AgentState::WithMother | AgentState::Docked))
        .map(|(a, p, _)| (a.id, p.0))
        .collect();
    let field = sim.world().resource::<Field>();
    let mut cells: Vec<IVec2> = poses.iter().map(|p| p.1).collect();
    for &(id, p) in &poses {
        prop_assert_eq!(field.kind(p), Some(CellKind::Free), "agent on a blocked cell");
        prop_assert_eq!(field.occupant(p), Some(id), "index and pose disagree");
    }
    cells.sort_by_key(|c| (c.x, c.y));
    cells.dedup();
    prop_assert_eq!(cells.len(), poses.len(), "two agents share a cell");
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    /// No agent ever stands on an obstacle or victim cell or shares a cell: every strategy,
    /// mixed in one team, with and without each error model, own or shared memory.
    #[test]
    fn agents_never_collide_or_enter_rubble(
        field_seed in 0u64..10_000,
        run_seed in any::<u64>(),
        team in prop::collection::vec(prop::sample::select(Algorithm::builtins()), 1..12),
        errors in 0usize..4,
        shared in any::<bool>(),
    ) {
        let field = Arc::new(generate(&GeneratorParams { victims: 2, generators: 2, ..GeneratorParams::new(30, 30) }, field_seed).unwrap().field);
        // A team no larger than the field can hold (Sim::new refuses one that is).
        let team = team[..team.len().min(field.reachable_cells())].to_vec();
        let mut config = RunConfig::new(team);
        config.max_steps = 600;
        config.stop = StopRule::MaxSteps;
        // TeSLiSMA's local memories are its own (Sim::new refuses a shared one).
        config.memory = if shared && !config.team.contains(&Algorithm::Teslisma) { MemoryMode::Shared } else { MemoryMode::Own };
        config.errors = match errors {
            0 => ErrorModels::default(),
            1 => ErrorModels { odometry: Some(Odometry::Periodic { every: 15 }), ..default() },
            2 => ErrorModels { slip: Some(0.15), ..default() },
            _ => ErrorModels { kidnap: Some(Kidnap { step: 100, agent: 0, records: 10, draw: None }), slip: Some(0.15), ..default() },
        };
        let mut sim = Sim::new(field, config, run_seed).unwrap();
        check_invariants(&mut sim)?;
        while sim.stopped().is_none() {
            sim.step();
            check_invariants(&mut sim)?;
        }
    }
}
