use std::sync::Arc;
use usar::agent::{BelievedPose, Pose, Window};
use usar::field::{GeneratorParams, generate};
use usar::memory::Memories;
use usar::strategy::Algorithm;
use usar::strategy::edaea::Edaea;
use usar::{RunConfig, Sim, StopRule};

fn main() {
    let seed: u64 = std::env::args().nth(1).map_or(3, |s| s.parse().unwrap());
    let params = GeneratorParams { victims: 1, generators: 2, ..GeneratorParams::new(30, 30) };
    let field = Arc::new(generate(&params, seed).unwrap().field);
    let mut config = RunConfig::new(vec![Algorithm::Edaea]);
    config.stop = StopRule::MaxSteps;
    config.max_steps = 800;
    config.params.return_home = false;
    config.errors.slip = Some(0.1);
    let mut sim = Sim::new(field.clone(), config, seed).unwrap();
    let mut last = (usar::field::Pos::ZERO, 0);
    while sim.stopped().is_none() {
        sim.step();
        let now = sim.steps();
        let w = sim.world_mut();
        let (p, b, c, m, bel, win) = w.query::<(&Pose, &BelievedPose, &Edaea, &Window)>().single(w).map(|(p, b, e, win)| (p.0, b.0, e.corrections, e.mode, e.belief.at(e.belief.centre()), *win)).unwrap();
        let mem = &w.resource::<Memories>().0[0];
        let free_around = (0..8).filter(|&k| win.0[k].is_open()).count();
        let d = p - b;
        if (d, c) != last {
            println!("{now}: true {p} believed {b} err {d} corrections {c} mode {m:?} bel {bel:.2} open {free_around} mem_known_wrong {}", (0..30).flat_map(|x| (0..30).map(move |y| usar::field::Pos::new(x, y))).filter(|&q| { let f = field.kind(q).map_or(false, |k| k == usar::field::CellKind::Free); !mem.is_unknown(q) && mem.is_free(q) != f }).count());
            last = (d, c);
        }
    }
}
