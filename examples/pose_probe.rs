use std::sync::Arc;
use usar::agent::{BelievedPose, Pose};
use usar::field::{GeneratorParams, generate};
use usar::strategy::Algorithm;
use usar::{RunConfig, Sim, StopRule};

fn main() {
    let slip: f64 = std::env::args().nth(1).map_or(0.15, |s| s.parse().unwrap());
    let n: u64 = std::env::args().nth(2).map_or(30, |s| s.parse().unwrap());
    let size: u32 = std::env::args().nth(3).map_or(30, |s| s.parse().unwrap());
    let checkpoints = [50u64, 100, 200, 400, 800];
    for alg in [Algorithm::Edaea, Algorithm::Daea, Algorithm::Ant, Algorithm::Frontier] {
        let mut sums = [0.0; 5];
        let mut full = 0;
        for seed in 0..n {
            let params = GeneratorParams { victims: 1, generators: 2, ..GeneratorParams::new(size, size) };
            let field = Arc::new(generate(&params, seed).unwrap().field);
            let mut config = RunConfig::new(vec![alg]);
            config.stop = StopRule::MaxSteps;
            config.max_steps = 800;
            config.params.return_home = false;
            config.errors.slip = Some(slip);
            let mut sim = Sim::new(field, config, seed).unwrap();
            let mut i = 0;
            while i < 5 {
                sim.step();
                if sim.steps() == checkpoints[i] || sim.stopped().is_some() {
                    let w = sim.world_mut();
                    let d = w.query::<(&Pose, &BelievedPose)>().single(w).map(|(p, b)| { let d = (p.0 - b.0).abs(); d.x.max(d.y) }).unwrap();
                    while i < 5 && (sim.steps() >= checkpoints[i] || sim.stopped().is_some()) { sums[i] += d as f64; i += 1; }
                }
            }
            full += (sim.outcome().coverage >= 1.0) as u32;
        }
        println!("{alg}: mean pose error at {checkpoints:?}: {:?} full {full}/{n}", sums.map(|s| (s / n as f64 * 100.0).round() / 100.0));
    }
}
