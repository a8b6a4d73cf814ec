//! The model on krABMaga 0.6 (headless), in its idiom: each robot a `Box<dyn Agent>` in the
//! schedule, ordered by id; the terrain in a `DenseNumberGrid2D`; the robots' cells in a
//! double-buffered `SparseGrid2D` (read: where they stood at the start of the step, write:
//! where they stand now). The dense grid would clear all W×H cells every step, so the
//! sparse one is krABMaga's choice for a few agents on a big field. Agents sense the read
//! buffer; a cell already written this step was taken by a lower id (the schedule pops
//! them in id order); the mother releases in `after_step`.

use std::any::Any;
use std::time::Instant;

use krabmaga::engine::agent::Agent;
use krabmaga::engine::fields::dense_number_grid_2d::DenseNumberGrid2D;
use krabmaga::engine::fields::field::Field;
use krabmaga::engine::fields::sparse_object_grid_2d::SparseGrid2D;
use krabmaga::engine::location::Int2D;
use krabmaga::engine::schedule::Schedule;
use krabmaga::engine::state::State;
use usar_peers::cli::{self, Args, RunResult};
use usar_peers::{Cell, Map, Model, Walker, window};

struct Rescue {
    map: Map,
    model: Model,
    agents: u16,
    seed: u64,
    terrain: DenseNumberGrid2D<u8>,
    robots: SparseGrid2D<u16>,
    released: u16,
    found: bool,
    agent_steps: u64,
}

impl Rescue {
    fn new(map: Map, model: Model, agents: u16, seed: u64) -> Self {
        let (w, h) = (map.width, map.height);
        Self {
            map,
            model,
            agents,
            seed,
            terrain: DenseNumberGrid2D::new(w, h),
            robots: SparseGrid2D::new(w, h),
            released: 0,
            found: false,
            agent_steps: 0,
        }
    }

    fn release(&mut self, schedule: &mut Schedule) {
        let (ex, ey) = self.map.entrance;
        let entrance = Int2D { x: ex, y: ey };
        if self.released == self.agents || self.robots.get_objects_unbuffered(&entrance).is_some_and(|o| !o.is_empty()) {
            return;
        }
        let (walker, seen) = Walker::release(self.model, self.released, &self.map, self.seed);
        self.found |= seen;
        self.robots.set_object_location(walker.id, &entrance);
        schedule.schedule_repeating(Box::new(Robot(walker)), schedule.time + 1.0, self.released as i32);
        self.released += 1;
    }
}

impl State for Rescue {
    fn init(&mut self, schedule: &mut Schedule) {
        for y in 0..self.map.height {
            for x in 0..self.map.width {
                self.terrain.set_value_location(self.map.cell(x, y) as u8, &Int2D { x, y });
            }
        }
        self.terrain.update();
        // Into the write buffer: the schedule's first step swaps it in before anyone senses.
        self.release(schedule);
    }
    fn as_any_mut(&mut self) -> &mut dyn Any {
        self
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
    fn as_state_mut(&mut self) -> &mut dyn State {
        self
    }
    fn as_state(&self) -> &dyn State {
        self
    }
    fn reset(&mut self) {}
    fn update(&mut self, _step: u64) {
        self.robots.lazy_update();
    }
    fn after_step(&mut self, schedule: &mut Schedule) {
        self.release(schedule);
    }
    fn end_condition(&mut self, _schedule: &mut Schedule) -> bool {
        self.found
    }
}

#[derive(Clone)]
struct Robot(Walker);

impl Agent for Robot {
    fn step(&mut self, state: &mut dyn State) {
        let state = state.as_any_mut().downcast_mut::<Rescue>().expect("the Rescue state");
        let w = &mut self.0;
        let (terrain, robots) = (&state.terrain, &state.robots);
        // The window from the fields: terrain, and the robots of the read buffer.
        let (width, height) = (state.map.width, state.map.height);
        let free = |x: i32, y: i32| {
            x >= 0 && y >= 0 && x < width && y < height && terrain.get_value(&Int2D { x, y }) == Some(Cell::Free as u8)
        };
        let win = window(w.x, w.y, free, |x, y| robots.get_objects(&Int2D { x, y }).and_then(|o| o.first().copied()));
        state.agent_steps += 1;
        let mut at = Int2D { x: w.x, y: w.y };
        if let Some((x, y)) = w.decide(&state.map, &win) {
            let target = Int2D { x, y };
            if robots.get_objects_unbuffered(&target).is_none_or(|o| o.is_empty()) {
                state.found |= w.arrive(&state.map, x, y);
                at = target;
            }
        }
        state.robots.set_object_location(w.id, &at);
    }
}

fn run(args: &Args, seed: u64) -> RunResult {
    let mut state = Rescue::new(args.map.clone(), args.model, args.agents, seed);
    let mut schedule = Schedule::new();
    state.init(&mut schedule);
    let found_at_start = state.found;
    let t = Instant::now();
    let mut discovery = None;
    if !(found_at_start && args.first_victim) {
        while schedule.step < args.max_steps {
            schedule.step(&mut state);
            if state.found && discovery.is_none() {
                discovery = Some(schedule.step);
            }
            if args.first_victim && state.end_condition(&mut schedule) {
                break;
            }
        }
    }
    RunResult { seed, steps: schedule.step, agent_steps: state.agent_steps, discovery, seconds: t.elapsed().as_secs_f64() }
}

fn main() {
    cli::main("krabmaga", run);
}
