//! EDAEA's cost (issue 4): the dual-mode decision (eq 5.9, `Situation::choose`) and the Bayes
//! filter's update (eq 5.5, predict + observe) per agent-step, for 24, 48 and 80 belief
//! points (with 2, 3 and 4 actions, the dissertation's pairing) and the default 48 points
//! with 4 actions; and whole runs of 10 EDAEA agents on 100×100 with slip, in agent-steps/s.
//! `cargo bench --bench edaea`. The dissertation waited about 49 s per step at 48 points.
//!
//! The decision is timed on the state of a real run: one EDAEA agent on a 50×50 field with
//! slip 0.15, stopped after 300 steps, mid-exploration.

use std::hint::black_box;
use std::sync::Arc;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use usar::agent::{BelievedPose, StepsTaken, Window};
use usar::field::{FieldMap, GeneratorParams, NEIGHBOURS_8, generate};
use usar::memory::Memories;
use usar::rng::rng_from;
use usar::strategy::Algorithm;
use usar::strategy::edaea::value::Horizon;
use usar::strategy::edaea::{Edaea, Situation, Transition};
use usar::{RunConfig, Sim, StopRule};

fn field(size: u32, victims: u32, generators: u32) -> Arc<FieldMap> {
    Arc::new(generate(&GeneratorParams { victims, generators, ..GeneratorParams::new(size, size) }, 1).unwrap().field)
}

fn config(agents: usize, points: u32, actions: u32, steps: u64) -> RunConfig {
    let mut config = RunConfig::new(vec![Algorithm::Edaea; agents]);
    config.stop = StopRule::MaxSteps;
    config.max_steps = steps;
    config.errors.slip = Some(0.15);
    config.params.edaea_points = points;
    config.params.edaea_actions = actions;
    config
}

const SETTINGS: [(u32, u32); 4] = [(24, 2), (48, 3), (80, 4), (48, 4)];

fn decision(c: &mut Criterion) {
    let map = field(50, 1, 2);
    let mut group = c.benchmark_group("edaea_decision");
    for (points, actions) in SETTINGS {
        let mut sim = Sim::new(map.clone(), config(1, points, actions, 300), 3).unwrap();
        sim.run();
        let world = sim.world_mut();
        let (edaea, window, believed, steps) = world
            .query::<(&Edaea, &Window, &BelievedPose, &StepsTaken)>()
            .single(world)
            .map(|(e, w, b, s)| (e.clone(), *w, b.0, s.0))
            .unwrap();
        let memory = world.resource::<Memories>().0[0].clone();
        let params = *world.resource::<usar::strategy::StrategyParams>();
        // The unbounded V's distances to new ground beyond each landing (eq 5.9, l.1490).
        let moves = params.moves();
        let mut horizon = Horizon::default();
        let beyond: [Option<u32>; 8] = std::array::from_fn(|k| {
            moves.can_move(&window, k).then(|| horizon.beyond(&memory, moves, believed + NEIGHBOURS_8[k])).flatten()
        });
        let situation = Situation {
            here: believed,
            window: &window,
            memory: &memory,
            counts: &edaea.counts,
            points: &edaea.points,
            steps: steps as f64,
            unique: edaea.unique,
            moves: params.moves(),
            transition: Transition { side: params.transition_side },
            effectiveness: params.effectiveness(),
            discount: params.discount,
            actions: params.edaea_actions,
            ties: params.ties,
            gate: params.edaea_reward_gate,
            sequence_end: params.edaea_sequence_end,
            beyond: Some(&beyond),
        };
        let label = format!("{points}_points_{actions}_actions");
        let mut rng = rng_from(7);
        group.bench_function(BenchmarkId::new("choose", &label), |b| b.iter(|| black_box(situation.choose(&mut rng))));
        // The information mode alone: every action's expected entropy over its sequences.
        group.bench_function(BenchmarkId::new("least_entropy", &label), |b| b.iter(|| black_box(situation.least_entropy(&mut rng))));
        // The unbounded V's horizon from a fresh cache: the distance field built anew.
        group.bench_function(BenchmarkId::new("horizon_fresh", &label), |b| {
            b.iter(|| black_box(Horizon::default().beyond(&memory, moves, believed + NEIGHBOURS_8[0])))
        });
        let t = Transition { side: params.transition_side };
        group.bench_function(BenchmarkId::new("filter", &label), |b| {
            b.iter(|| {
                let mut belief = edaea.belief.clone();
                belief.predict(2, t, &memory);
                black_box(belief.observe(&window, &memory, params.edaea_mismatch))
            })
        });
    }
    group.finish();
}

fn runs(c: &mut Criterion) {
    let map = field(100, 7, 3);
    let mut group = c.benchmark_group("edaea_100x100_10_agents");
    group.sample_size(10);
    for (points, actions) in SETTINGS {
        let mut sim = Sim::new(map.clone(), config(10, points, actions, 2000), 1).unwrap();
        let agent_steps: u64 = sim.run().agent_steps.iter().map(|&s| s as u64).sum();
        group.throughput(Throughput::Elements(agent_steps));
        group.bench_function(format!("{points}_points_{actions}_actions"), |b| {
            b.iter(|| {
                sim.reset(1);
                sim.run()
            })
        });
    }
    group.finish();
}

criterion_group!(benches, decision, runs);
criterion_main!(benches);
