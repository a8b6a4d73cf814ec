//! Memory-based explorers' speed (issue 3): agent-steps/s of ANT and TREE (and the other
//! memory strategies) with 10 agents on a 100×100 field. `cargo bench --bench explorers`.
//!
//! Each iteration resets the world for the same seed and runs 2000 steps, so agents that
//! finish (TREE, B&M, Frontier dock when done) are counted as they really step: the
//! throughput is the agent-steps of that deterministic run.

use std::sync::Arc;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use usar::field::{FieldMap, GeneratorParams, generate};
use usar::strategy::Algorithm;
use usar::{RunConfig, Sim, StopRule};

const AGENTS: usize = 10;
const STEPS: u64 = 2000;

fn field_100() -> Arc<FieldMap> {
    let params = GeneratorParams { victims: 7, generators: 3, ..GeneratorParams::new(100, 100) };
    Arc::new(generate(&params, 1).unwrap().field)
}

fn explorers(c: &mut Criterion) {
    let field = field_100();
    let mut group = c.benchmark_group("explorers_100x100_10_agents");
    group.sample_size(20);
    for algorithm in [Algorithm::Ant, Algorithm::Tree, Algorithm::BrickMortar, Algorithm::Frontier, Algorithm::Eant] {
        let mut config = RunConfig::new(vec![algorithm; AGENTS]);
        config.stop = StopRule::MaxSteps;
        config.max_steps = STEPS;
        let mut sim = Sim::new(field.clone(), config, 1).unwrap();
        let agent_steps: u64 = sim.run().agent_steps.iter().map(|&s| s as u64).sum();
        group.throughput(Throughput::Elements(agent_steps));
        group.bench_function(algorithm.name(), |b| {
            b.iter(|| {
                sim.reset(1);
                sim.run()
            })
        });
    }
    group.finish();
}

criterion_group!(benches, explorers);
criterion_main!(benches);
