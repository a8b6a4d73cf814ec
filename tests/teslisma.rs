//! TeSLiSMA (Ch 6): the chain's behaviours on hand-built fields, and whole teams on
//! generated ones.

use std::sync::Arc;

use usar::agent::{Agent, AgentState, BelievedPose, Pose};
use usar::memory::{Memories, MemorySlot};
use usar::strategy::edaea::Edaea;
use usar::field::{FieldMap, GeneratorParams, generate};
use usar::mother::GlobalMap;
use usar::strategy::Algorithm;
use usar::strategy::teslisma::Teslisma;
use usar::{RunConfig, Sim, StopRule};

fn team(agents: usize) -> RunConfig {
    let mut c = RunConfig::new(vec![Algorithm::Teslisma; agents]);
    c.stop = StopRule::TeamDone;
    c.max_steps = 100_000;
    c
}

fn field50(seed: u64) -> Arc<FieldMap> {
    Arc::new(generate(&GeneratorParams { victims: 4, ..GeneratorParams::new(50, 50) }, seed).unwrap().field)
}

#[test]
fn debug_states() {
    for seed in 1..4 {
        let mut sim = Sim::new(field50(seed), team(10), seed).unwrap();
        let out = sim.run();
        let w = sim.world_mut();
        let mut q = w.query::<(&Agent, &AgentState, &Pose, &BelievedPose, &Teslisma, &MemorySlot, &Edaea)>();
        let mems = w.resource::<Memories>();
        for (a, s, p, b, t, slot, e) in q.iter(w) {
            let m = &mems.0[slot.0];
            eprintln!("{} {:?} {:?} bel {:?} {:?} {:?} rep={} frame {:?} entrance free {} corrections {} growths {}", a.id, s, p.0, b.0, t.role, t.filler.phase, t.reported, m.frame(), m.is_free(usar::field::Pos::ZERO), e.corrections, t.filler.growths);
        }
        for (a, s, p, b, t, slot, e) in q.iter(w) {
            if *s == AgentState::Finished {
                let m = &mems.0[slot.0];
                for y in (p.0.y - 4..=p.0.y + 4).rev() {
                    let row: String = (p.0.x - 6..=p.0.x + 6).map(|x| { let c = usar::field::Pos::new(x, y); if c == p.0 { 'A' } else { let o = m.occupancy(c); if o == 0.0 { if m.visits(c) > 0 {'.'} else {','} } else if o == 1.0 { '#' } else if o == 0.5 { '?' } else { 'v' } } }).collect();
                    let truth: String = (p.0.x - 6..=p.0.x + 6).map(|x| match w.resource::<usar::field::Field>().kind(usar::field::Pos::new(x, y)) { Some(usar::field::CellKind::Free) => '.', None => ' ', _ => '#' }).collect();
                    eprintln!("{row}   {truth}");
                }
                let _ = (a, b, t, e);
            }
        }
        let g = w.resource::<GlobalMap>();
        eprintln!("steps {} cov {} reports {}", out.steps, out.coverage, g.reports.len());
    }
}
