//! Prints the cost of one agent-step in the ECS on a 100×100 field: `STEPS AGENTS ALGORITHM
//! [MAP]` (default 200000 steps, 10 BRW agents; MAP any field or map file instead). A quick probe beside `cargo bench`, and the
//! workload to profile: `cargo run --profile profiling --example step_cost -- 20000 10 ant`.

use std::sync::Arc;
use std::time::Instant;

use usar::field::{GeneratorParams, generate};
use usar::strategy::Algorithm;
use usar::{RunConfig, Sim, StopRule};

fn main() {
    let arg = |n: usize, default: u64| std::env::args().nth(n).and_then(|s| s.parse().ok()).unwrap_or(default);
    let (steps, agents) = (arg(1, 200_000), arg(2, 10) as usize);
    let algorithm: Algorithm = std::env::args().nth(3).map_or(Algorithm::Brw, |s| s.parse().expect("an algorithm"));
    let map = std::env::args().nth(4).map(|p| Arc::new(usar::field::files::load(std::path::Path::new(&p)).expect("a field file")));
    let ns = measure(steps, agents, algorithm, map);
    println!("{algorithm} x{agents}: {:.0} ns per step, {ns:.1} ns per agent-step, {:.2} M agent-steps/s", ns * agents as f64, 1e3 / ns);
}

/// Prints the world's build and reset times; returns ns per agent-step over `steps` steps.
fn measure(steps: u64, agents: usize, algorithm: Algorithm, map: Option<Arc<usar::field::FieldMap>>) -> f64 {
    probe(steps, agents, algorithm, map).1
}

/// The probed run after its warm-up and `steps` timed steps, and ns per agent-step.
fn probe(steps: u64, agents: usize, algorithm: Algorithm, map: Option<Arc<usar::field::FieldMap>>) -> (Sim, f64) {
    let params = GeneratorParams { victims: 7, generators: 3, ..GeneratorParams::new(100, 100) };
    let field = map.unwrap_or_else(|| Arc::new(generate(&params, 1).unwrap().field));
    let mut config = RunConfig::new(vec![algorithm; agents]);
    config.stop = StopRule::MaxSteps;
    config.max_steps = u64::MAX;
    let t = Instant::now();
    let mut sim = Sim::new(field.clone(), config.clone(), 1).unwrap();
    let build = t.elapsed();
    let t = Instant::now();
    for seed in 0..100 {
        sim.reset(seed);
    }
    let reset = t.elapsed() / 100;
    println!("world for {}x{} and {agents} agents: built in {build:?}, reset in {reset:?}", field.width(), field.height());
    for _ in 0..20 * agents {
        sim.step();
    }
    let t = Instant::now();
    for _ in 0..steps {
        sim.step();
    }
    let ns = t.elapsed().as_nanos() as f64 / (steps * agents as u64) as f64;
    (sim, ns)
}

/// The probe times what it says: the warm-up and then `steps` steps of a run that never
/// stops, every agent walking (no timing is asserted: that is the benchmarks' business).
#[test]
fn the_probe_times_the_steps_it_was_asked_for() {
    for algorithm in [Algorithm::Brw, Algorithm::Ant] {
        let (mut sim, _) = probe(50, 3, algorithm, None);
        assert_eq!(sim.steps(), 20 * 3 + 50, "{algorithm}: warm-up and timed steps");
        assert_eq!(sim.stopped(), None, "{algorithm}: nothing stopped the run early");
        let walked = sim.world_mut().query::<&usar::agent::StepsTaken>().iter(sim.world()).filter(|s| s.0 > 0).count();
        assert_eq!(walked, 3, "{algorithm}: all three agents released and walking");
    }
}
