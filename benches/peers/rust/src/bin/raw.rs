//! The floor: the same model as a plain loop over a Vec of agents and an occupancy array, no
//! engine. Sense and decide for every agent, then move in id order (the first claim of a cell
//! is the lowest id's), then the mother's release.

use std::time::Instant;

use usar_peers::cli::{self, Args, RunResult};
use usar_peers::{Cell, Walker, window};

const NOBODY: u16 = u16::MAX;

fn run(args: &Args, seed: u64) -> RunResult {
    let map = &args.map;
    let mut occupant = vec![NOBODY; map.cells.len()];
    let mut claimed = vec![0u64; map.cells.len()];
    let mut walkers: Vec<Walker> = Vec::with_capacity(args.agents as usize);
    let mut intents: Vec<Option<(i32, i32)>> = Vec::with_capacity(args.agents as usize);
    let entrance = map.index(map.entrance.0, map.entrance.1);
    let (mut step, mut agent_steps, mut discovery) = (0u64, 0u64, None);
    let t = Instant::now();
    let release = |walkers: &mut Vec<Walker>, occupant: &mut Vec<u16>| {
        if walkers.len() < args.agents as usize && occupant[entrance] == NOBODY {
            let (w, seen) = Walker::release(args.model, walkers.len() as u16, map, seed);
            occupant[entrance] = w.id;
            walkers.push(w);
            return seen;
        }
        false
    };
    let mut found = release(&mut walkers, &mut occupant);
    while !(found && args.first_victim) && step < args.max_steps {
        step += 1;
        intents.clear();
        for w in &mut walkers {
            let free = |x, y| map.cell(x, y) == Cell::Free;
            let win = window(w.x, w.y, free, |x, y| Some(occupant[map.index(x, y)]).filter(|&o| o != NOBODY));
            intents.push(w.decide(map, &win));
        }
        for (w, intent) in walkers.iter_mut().zip(&intents) {
            agent_steps += 1;
            if let Some((x, y)) = *intent {
                let i = map.index(x, y);
                if claimed[i] != step {
                    claimed[i] = step;
                    occupant[map.index(w.x, w.y)] = NOBODY;
                    occupant[i] = w.id;
                    found |= w.arrive(map, x, y);
                }
            }
        }
        found |= release(&mut walkers, &mut occupant);
        if found && discovery.is_none() {
            discovery = Some(step);
        }
    }
    RunResult { seed, steps: step, agent_steps, discovery, seconds: t.elapsed().as_secs_f64() }
}

fn main() {
    cli::main("raw-loop", run);
}
