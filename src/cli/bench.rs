//! `usar bench`: the speed of one strategy on one field, as the side-by-side benchmark of
//! `benches/peers/run` measures it (the same command line and JSON as the peers there): one
//! world built for the field, reset for every run as campaigns do, and the stepping timed
//! apart from the set-up.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use crate::error::Result;
use crate::field::files;
use crate::strategy::Algorithm;
use crate::{RunConfig, Sim, StopRule};

/// Options of `usar bench`.
#[derive(clap::Args, Debug)]
pub struct BenchArgs {
    /// A field file (.ron, .png, .map, .yaml).
    #[arg(long = "map", alias = "field")]
    pub map: PathBuf,
    /// The strategy of every agent (the peers have brw and ant).
    #[arg(long = "model", alias = "algorithm", default_value = "brw", value_parser = super::parse_algorithm)]
    pub algorithm: Algorithm,
    /// Agents of the team (1 to 1024).
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u32).range(1..=crate::limits::MAX_AGENTS as i64))]
    pub agents: u32,
    /// Runs, with seeds seed, seed+1, ... (1 to 100 000: each keeps its figures).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..=100_000))]
    pub runs: u64,
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// first-victim, or max-steps for a fixed step budget.
    #[arg(long, default_value = "first-victim", value_parser = super::parse_stop)]
    pub stop: StopRule,
    #[arg(long, default_value_t = 1_000_000)]
    pub max_steps: u64,
    /// Print one JSON object (per-run figures) instead of the summary.
    #[arg(long)]
    pub json: bool,
}

/// One run's figures.
struct Timed {
    seed: u64,
    steps: u64,
    agent_steps: u64,
    discovery: Option<u64>,
    reset: f64,
    seconds: f64,
}

pub fn bench(args: &BenchArgs) -> Result<()> {
    let field = Arc::new(files::load(&args.map)?);
    let config = RunConfig { stop: args.stop, max_steps: args.max_steps, ..RunConfig::new(vec![args.algorithm; args.agents as usize]) };
    let t = Instant::now();
    let mut sim = Sim::new(field.clone(), config, args.seed)?;
    let build = t.elapsed().as_secs_f64();
    let runs: Vec<Timed> = (0..args.runs)
        .map(|r| {
            let seed = args.seed.wrapping_add(r);
            let t = Instant::now();
            sim.reset(seed);
            let reset = t.elapsed().as_secs_f64();
            let t = Instant::now();
            while sim.stopped().is_none() {
                sim.step();
            }
            let seconds = t.elapsed().as_secs_f64();
            let o = sim.outcome();
            let agent_steps = o.agent_steps.iter().map(|&s| s as u64).sum();
            if !args.json && args.runs >= 10 && (r + 1) % (args.runs / 10) == 0 {
                note!("usar bench: {} of {} runs", r + 1, args.runs);
            }
            Timed { seed, steps: o.steps, agent_steps, discovery: o.first_discovery_step, reset, seconds }
        })
        .collect();
    let t = Instant::now();
    drop(sim);
    let teardown = t.elapsed().as_secs_f64();
    if args.json {
        let runs: Vec<_> = runs
            .iter()
            .map(|r| {
                serde_json::json!({"seed": r.seed, "steps": r.steps, "agent_steps": r.agent_steps, "discovery": r.discovery,
                    "seconds": r.seconds, "reset_seconds": r.reset})
            })
            .collect();
        let stop = if args.stop == StopRule::MaxSteps { "max-steps" } else { "first-victim" };
        println!(
            "{}",
            serde_json::json!({"implementation": "usar", "model": args.algorithm.name(), "map": args.map.display().to_string(),
                "agents": args.agents, "stop": stop, "build_seconds": build, "teardown_seconds": teardown, "runs": runs})
        );
        return Ok(());
    }
    let mut rates: Vec<f64> = runs.iter().map(|r| r.agent_steps as f64 / r.seconds.max(1e-12)).collect();
    rates.sort_by(f64::total_cmp);
    let stepping: f64 = runs.iter().map(|r| r.seconds).sum();
    let setup = build + teardown + runs.iter().map(|r| r.reset).sum::<f64>();
    println!(
        "{} x{} on {} ({}x{}): {} runs, median {:.2} M agent-steps/s; world built in {:.2} ms, reset {:.1} µs a run on average; set-up {:.1} % of {:.3} s",
        args.algorithm,
        args.agents,
        args.map.display(),
        field.width(),
        field.height(),
        runs.len(),
        rates.get(rates.len() / 2).copied().unwrap_or(0.0) / 1e6,
        build * 1e3,
        1e6 * runs.iter().map(|r| r.reset).sum::<f64>() / runs.len().max(1) as f64,
        100.0 * setup / (setup + stepping),
        setup + stepping
    );
    Ok(())
}
