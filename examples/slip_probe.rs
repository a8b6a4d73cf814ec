use std::sync::Arc;
use usar::field::{GeneratorParams, generate};
use usar::strategy::Algorithm;
use usar::{RunConfig, Sim, StopRule};

fn main() {
    let slip: f64 = std::env::args().nth(1).map_or(0.15, |s| s.parse().unwrap());
    let eps: f64 = std::env::args().nth(2).map_or(0.05, |s| s.parse().unwrap());
    let n: u64 = std::env::args().nth(3).map_or(40, |s| s.parse().unwrap());
    for alg in [Algorithm::Edaea, Algorithm::Daea, Algorithm::Frontier] {
        let (mut full, mut cov, mut err, mut err_max, mut steps) = (0, 0.0, 0.0, 0u32, 0.0);
        let (mut ep, mut re) = (0, 0);
        for seed in 0..n {
            let params = GeneratorParams { victims: 1, generators: 2, ..GeneratorParams::new(30, 30) };
            let field = Arc::new(generate(&params, seed).unwrap().field);
            let mut config = RunConfig::new(vec![alg]);
            config.stop = StopRule::Coverage(1.0);
            config.max_steps = 5000;
            config.errors.slip = Some(slip);
            config.params.edaea_mismatch = eps;
            if let Ok(p) = std::env::var("POINTS") { config.params.edaea_points = p.parse().unwrap(); }
            let mut sim = Sim::new(field, config, seed).unwrap();
            let o = sim.run();
            full += (o.coverage >= 1.0) as u32;
            cov += o.coverage;
            err += o.pose_error[0] as f64;
            err_max = err_max.max(o.pose_error[0]);
            steps += o.steps as f64;
            if let Some((e, r)) = o.frontier_reach { ep += e; re += r; }
        }
        let n = n as f64;
        println!("{alg}: full {full}/{n} mean cov {:.3} pose err mean {:.2} max {err_max} steps {:.0} reach {re}/{ep}", cov / n, err / n, steps / n);
    }
}
