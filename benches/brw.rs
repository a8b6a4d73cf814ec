//! BRW speed (issue: ≥ 10 M agent-steps/s on one core, 100×100, 10 agents): the ECS run
//! beside a plain loop of the same walk, the floor to approach. `cargo bench --bench brw`.

use std::hint::black_box;
use std::sync::Arc;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use usar::brownian::{BoxMuller, Segment, Walk};
use usar::field::{CellKind, FieldMap, GeneratorParams, NEIGHBOURS_4, NEIGHBOURS_8, generate};
use usar::rng::{SimRng, rng_from};
use usar::strategy::Algorithm;
use usar::{RunConfig, Sim, StopRule};

const AGENTS: usize = 10;
const STEPS: u64 = 1000;

fn field_100() -> Arc<FieldMap> {
    let params = GeneratorParams { victims: 7, generators: 3, ..GeneratorParams::new(100, 100) };
    Arc::new(generate(&params, 1).unwrap().field)
}

fn ecs(c: &mut Criterion) {
    let field = field_100();
    let mut config = RunConfig::new(vec![Algorithm::Brw; AGENTS]);
    config.stop = StopRule::MaxSteps;
    config.max_steps = u64::MAX;
    let mut group = c.benchmark_group("brw_100x100_10_agents");
    group.throughput(Throughput::Elements(AGENTS as u64 * STEPS));
    let mut sim = Sim::new(field.clone(), config, 1).unwrap();
    for _ in 0..200 {
        sim.step(); // every agent released
    }
    group.bench_function("ecs_step", |b| {
        b.iter(|| {
            for _ in 0..STEPS {
                sim.step();
            }
        })
    });
    group.bench_function("raw_loop", |b| {
        let mut walk = RawWalk::new(&field, AGENTS);
        b.iter(|| {
            for _ in 0..STEPS {
                walk.step();
            }
            black_box(walk.found)
        })
    });
    group.finish();
}

/// The same walk as a plain loop over vectors: Alg 4's segments (the same
/// [`Segment::next`]), the agent occupancy grid, agents moving in id order, and a victim
/// check of the 8-cell window.
struct RawWalk {
    width: i32,
    height: i32,
    free: Vec<bool>,
    victim_near: Vec<bool>,
    occupied: Vec<bool>,
    agents: Vec<(i32, i32, Segment, SimRng, BoxMuller)>,
    found: u64,
}

impl RawWalk {
    fn new(field: &FieldMap, n: usize) -> Self {
        let (w, h) = (field.width() as i32, field.height() as i32);
        let free: Vec<bool> = field.kinds().iter().map(|&k| k == CellKind::Free).collect();
        let victim_near: Vec<bool> =
            (0..free.len()).map(|i| NEIGHBOURS_8.iter().any(|&d| field.kind(field.pos(i) + d) == Some(CellKind::Victim))).collect();
        let mut occupied = vec![false; free.len()];
        // Spread the agents over the first free cells, as after their release.
        let agents = (0..free.len())
            .filter(|&i| free[i])
            .take(n)
            .enumerate()
            .map(|(k, i)| {
                occupied[i] = true;
                ((i as i32 % w), (i as i32 / w), Segment::default(), rng_from(k as u64), BoxMuller::default())
            })
            .collect();
        Self { width: w, height: h, free, victim_near, occupied, agents, found: 0 }
    }

    fn step(&mut self) {
        let cap = self.width.max(self.height) as u32;
        let (w, h) = (self.width, self.height);
        for (x, y, segment, rng, normal) in &mut self.agents {
            let occupied = &self.occupied;
            let free = &self.free;
            let open = |d: u8| {
                let (nx, ny) = (*x + NEIGHBOURS_4[d as usize].x, *y + NEIGHBOURS_4[d as usize].y);
                nx >= 0 && ny >= 0 && nx < w && ny < h && {
                    let i = (ny * w + nx) as usize;
                    free[i] && !occupied[i]
                }
            };
            if let Some(d) = segment.next(open, normal, rng, Walk::standard(cap)) {
                self.occupied[(*y * w + *x) as usize] = false;
                *x += NEIGHBOURS_4[d as usize].x;
                *y += NEIGHBOURS_4[d as usize].y;
                let i = (*y * w + *x) as usize;
                self.occupied[i] = true;
                self.found += self.victim_near[i] as u64;
            }
        }
    }
}

/// Whole BRW runs to the first victim on 33×33 fields with 3 agents, as campaigns make them:
/// one world per field, reset between runs (and, beside it, a world built for every run).
fn runs(c: &mut Criterion) {
    let field = Arc::new(generate(&GeneratorParams { generators: 2, ..GeneratorParams::new(33, 33) }, 3).unwrap().field);
    let config = RunConfig::new(vec![Algorithm::Brw; 3]);
    let mut group = c.benchmark_group("brw_33x33_3_agents_first_victim");
    group.throughput(Throughput::Elements(1));
    let mut sim = Sim::new(field.clone(), config.clone(), 0).unwrap();
    let mut seed = 0;
    group.bench_function("reset_and_run", |b| {
        b.iter(|| {
            seed += 1;
            sim.reset(seed);
            black_box(sim.run().steps)
        })
    });
    group.bench_function("build_world", |b| b.iter(|| black_box(Sim::new(field.clone(), config.clone(), 1).unwrap())));
    group.finish();
}

criterion_group!(benches, ecs, runs);
criterion_main!(benches);
