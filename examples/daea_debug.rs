use std::sync::Arc;
use usar::agent::{Agent, Pose, AgentState, Waiting};
use usar::strategy::Algorithm;
use usar::strategy::daea::Daea;
use usar::{RunConfig, Sim, StopRule};

fn main() {
    let path = std::env::args().nth(1).unwrap();
    let seed: u64 = std::env::args().nth(2).unwrap().parse().unwrap();
    let field = Arc::new(usar::field::files::load(std::path::Path::new(&path)).unwrap());
    let mut config = RunConfig::new(vec![Algorithm::Daea; 3]);
    config.stop = StopRule::FirstVictim;
    config.max_steps = 3000;
    let mut sim = Sim::new(field, config, seed).unwrap();
    for _ in 0..2000 { sim.step(); }
    for _ in 0..8 {
        sim.step();
        let now = sim.steps();
        let w = sim.world_mut();
        let v: Vec<_> = w.query::<(&Agent, &Pose, &Daea, &AgentState, &Waiting)>().iter(w).map(|(a, p, d, s, wt)| (a.id, p.0, d.mode, *s, wt.blocked, wt.backoff)).collect();
        println!("{now}: {v:?}");
    }
}
