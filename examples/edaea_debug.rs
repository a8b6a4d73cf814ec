use std::sync::Arc;
use usar::agent::{BelievedPose, Pose};
use usar::field::{GeneratorParams, generate};
use usar::strategy::Algorithm;
use usar::strategy::edaea::Edaea;
use usar::{RunConfig, Sim, StopRule};

fn main() {
    if let Ok(s) = std::env::var("TRACE") { trace(s.parse().unwrap()); return; }
    let slip: f64 = std::env::args().nth(1).map_or(0.0, |s| s.parse().unwrap());
    for seed in 0..40 {
        let params = GeneratorParams { victims: 1, generators: 2, ..GeneratorParams::new(30, 30) };
        let field = Arc::new(generate(&params, seed).unwrap().field);
        let mut config = RunConfig::new(vec![Algorithm::Edaea]);
        config.stop = StopRule::Coverage(1.0);
        config.max_steps = 5000;
        if slip > 0.0 { config.errors.slip = Some(slip); }
        let mut sim = Sim::new(field, config, seed).unwrap();
        let mut first_err = None;
        while sim.stopped().is_none() {
            sim.step();
            let w = sim.world_mut();
            let (p, b, e) = w.query::<(&Pose, &BelievedPose, &Edaea)>().single(w).map(|(p, b, e)| (p.0, b.0, e.corrections)).unwrap();
            if p != b && first_err.is_none() { first_err = Some((sim.steps(), p, b, e)); }
        }
        let o = sim.outcome();
        let w = sim.world_mut();
        let (e, m) = w.query::<&Edaea>().single(w).map(|e| (e.corrections, e.mode)).unwrap();
        println!("seed {seed}: cov {:.3} steps {} stop {:?} corrections {e} mode {m:?} first error {first_err:?}", o.coverage, o.steps, o.stop_reason);
    }
}

#[allow(dead_code)]
pub fn trace(seed: u64) {
    use usar::memory::{Memories};
    let params = GeneratorParams { victims: 1, generators: 2, ..GeneratorParams::new(30, 30) };
    let field = Arc::new(generate(&params, seed).unwrap().field);
    let mut config = RunConfig::new(vec![Algorithm::Edaea]);
    config.stop = StopRule::Coverage(1.0);
    config.max_steps = 5000;
    let mut sim = Sim::new(field.clone(), config, seed).unwrap();
    for _ in 0..400 { sim.step(); }
    for _ in 0..12 {
        sim.step();
        let now = sim.steps();
        let w = sim.world_mut();
        let (p, m) = w.query::<(&Pose, &Edaea)>().single(w).map(|(p, e)| (p.0, e.mode)).unwrap();
        let mem = &w.resource::<Memories>().0[0];
        println!("{} {:?} {:?} visits {} unresolved {}", now, p, m, mem.visits(p), mem.unresolved());
    }
    let w = sim.world_mut();
    let p = w.query::<&Pose>().single(w).unwrap().0;
    let mem = &w.resource::<Memories>().0[0];
    for y in (p.y - 5..=p.y + 5).rev() {
        let row: String = (p.x - 8..=p.x + 8).map(|x| {
            let c = usar::field::Pos::new(x, y);
            if c == p { '@' } else if mem.is_unknown(c) { '?' } else if !mem.is_free(c) { '#' } else if mem.visits(c) == 0 { 'o' } else { '.' }
        }).collect();
        println!("{row}");
    }
}
