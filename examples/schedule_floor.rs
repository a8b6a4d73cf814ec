//! The ECS floor under `step_cost`: a schedule of eight chained systems, each with one
//! resource and one query over the agents, doing nothing. What a step costs before any
//! simulation work. `cargo run --release --example schedule_floor`.

use std::time::Instant;

use bevy::ecs::schedule::SingleThreadedExecutor;
use bevy::prelude::*;

#[derive(Resource, Default)]
struct Counter(u64);

#[derive(Component)]
struct Agent(u64);

fn touch(counter: Res<Counter>, agents: Query<&Agent>) {
    std::hint::black_box((counter.0, agents.iter().map(|a| a.0).sum::<u64>()));
}

fn main() {
    let agents: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(10);
    println!("8 empty systems over {agents} entities: {:.0} ns per schedule run", measure(1_000_000, agents));
}

/// ns per run of the eight-system schedule over `agents` entities.
fn measure(steps: u32, agents: usize) -> f64 {
    let mut world = World::new();
    world.init_resource::<Counter>();
    for i in 0..agents {
        world.spawn(Agent(i as u64));
    }
    let mut schedule = Schedule::default();
    schedule.set_executor(SingleThreadedExecutor::new());
    schedule.add_systems((touch, touch, touch, touch, touch, touch, touch, touch).chain());
    schedule.run(&mut world);
    let t = Instant::now();
    for _ in 0..steps {
        schedule.run(&mut world);
    }
    t.elapsed().as_nanos() as f64 / steps as f64
}
