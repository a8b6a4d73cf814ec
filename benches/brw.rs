//! BRW speed (issue: ≥ 10 M agent-steps/s on one core, 100×100, 10 agents): the ECS run
//! beside a plain loop of the same walk, the floor to approach. `cargo bench --bench brw`.

use std::hint::black_box;
use std::sync::Arc;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use rand::RngExt;
use usar::brownian::{BoxMuller, segment_length};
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

/// The same walk as a plain loop over vectors: Alg 4 with Box–Muller segments, the agent
/// occupancy grid, lowest-id-first moves and a victim check of the 8-cell window.
struct RawWalk {
    width: i32,
    height: i32,
    free: Vec<bool>,
    victim_near: Vec<bool>,
    occupied: Vec<bool>,
    agents: Vec<(i32, i32, Option<usize>, u32, SimRng, BoxMuller)>,
    found: u64,
}

impl RawWalk {
    fn new(field: &FieldMap, n: usize) -> Self {
        let (w, h) = (field.width() as i32, field.height() as i32);
        let free: Vec<bool> = field.kinds().iter().map(|&k| k == CellKind::Free).collect();
        let victim_near: Vec<bool> = (0..free.len())
            .map(|i| NEIGHBOURS_8.iter().any(|&d| field.kind(field.pos(i) + d) == Some(CellKind::Victim)))
            .collect();
        let mut occupied = vec![false; free.len()];
        // Spread the agents over the first free cells, as after their release.
        let agents = (0..free.len())
            .filter(|&i| free[i])
            .take(n)
            .enumerate()
            .map(|(k, i)| {
                occupied[i] = true;
                ((i as i32 % w), (i as i32 / w), None, 0, rng_from(k as u64), BoxMuller::default())
            })
            .collect();
        Self { width: w, height: h, free, victim_near, occupied, agents, found: 0 }
    }

    fn step(&mut self) {
        let cap = self.width.max(self.height) as u32;
        for (x, y, heading, remaining, rng, normal) in &mut self.agents {
            let open = |d: usize, occupied: &[bool]| {
                let (nx, ny) = (*x + NEIGHBOURS_4[d].x, *y + NEIGHBOURS_4[d].y);
                nx >= 0 && ny >= 0 && nx < self.width && ny < self.height && {
                    let i = (ny * self.width + nx) as usize;
                    self.free[i] && !occupied[i]
                }
            };
            let d = match *heading {
                Some(d) if *remaining > 0 && open(d, &self.occupied) => {
                    *remaining -= 1;
                    Some(d)
                }
                _ => {
                    let omega = segment_length(normal, rng, cap);
                    let mut options = [0usize; 4];
                    let mut n = 0;
                    for d in 0..4 {
                        if open(d, &self.occupied) {
                            options[n] = d;
                            n += 1;
                        }
                    }
                    if n == 0 {
                        None
                    } else {
                        let d = options[rng.random_range(0..n as u32) as usize];
                        *heading = Some(d);
                        *remaining = omega - 1;
                        Some(d)
                    }
                }
            };
            if let Some(d) = d {
                self.occupied[(*y * self.width + *x) as usize] = false;
                *x += NEIGHBOURS_4[d].x;
                *y += NEIGHBOURS_4[d].y;
                let i = (*y * self.width + *x) as usize;
                self.occupied[i] = true;
                self.found += self.victim_near[i] as u64;
            }
        }
    }
}

criterion_group!(benches, ecs);
criterion_main!(benches);
