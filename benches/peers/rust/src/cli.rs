//! The command line and the JSON every implementation of the benchmark prints (usar's
//! `usar bench`, the krABMaga and raw-loop peers here, Mesa's `peer.py`): one object with
//! one entry per run.

use crate::{Map, Model};

pub struct Args {
    pub map_path: String,
    pub map: Map,
    pub model: Model,
    pub agents: u16,
    pub runs: u64,
    pub seed: u64,
    /// Stop at the first victim (else run the whole step budget).
    pub first_victim: bool,
    pub max_steps: u64,
}

const USAGE: &str = "usage: PEER --map FILE.map [--model brw|ant] [--agents 10] [--runs 1] [--seed 0] [--stop first-victim|max-steps] [--max-steps 1000000]";

impl Args {
    pub fn parse() -> Result<Args, String> {
        let argv: Vec<String> = std::env::args().skip(1).collect();
        let get = |key: &str| argv.iter().position(|a| a == key).map(|i| argv.get(i + 1).cloned().ok_or(format!("{key} needs a value")));
        let num = |key: &str, default: u64| -> Result<u64, String> {
            get(key).transpose()?.map_or(Ok(default), |v| v.parse().map_err(|_| format!("{key}: '{v}' is not a whole number")))
        };
        if argv.iter().any(|a| a == "--help" || a == "-h") {
            return Err(USAGE.to_string());
        }
        let map_path = get("--map").transpose()?.ok_or(USAGE.to_string())?;
        let model = match get("--model").transpose()?.as_deref() {
            None | Some("brw") => Model::Brw,
            Some("ant") => Model::Ant,
            Some(other) => return Err(format!("unknown model '{other}' (brw, ant)")),
        };
        let first_victim = match get("--stop").transpose()?.as_deref() {
            None | Some("first-victim") => true,
            Some("max-steps") => false,
            Some(other) => return Err(format!("unknown stop rule '{other}' (first-victim, max-steps)")),
        };
        Ok(Args {
            map: Map::load(&map_path)?,
            map_path,
            model,
            agents: num("--agents", 10)? as u16,
            runs: num("--runs", 1)?,
            seed: num("--seed", 0)?,
            first_victim,
            max_steps: num("--max-steps", 1_000_000)?,
        })
    }
}

/// What one run gives.
pub struct RunResult {
    pub seed: u64,
    pub steps: u64,
    pub agent_steps: u64,
    pub discovery: Option<u64>,
    /// Wall time of the stepping alone (the model's set-up is outside).
    pub seconds: f64,
}

/// Parses the arguments, runs `run` for seeds seed, seed+1, ... and prints the JSON.
pub fn main(implementation: &str, run: impl Fn(&Args, u64) -> RunResult) {
    let args = Args::parse().unwrap_or_else(|e| {
        eprintln!("{implementation}: {e}");
        std::process::exit(2)
    });
    let results: Vec<String> = (0..args.runs)
        .map(|r| {
            let res = run(&args, args.seed + r);
            let discovery = res.discovery.map_or("null".to_string(), |d| d.to_string());
            format!(
                "{{\"seed\":{},\"steps\":{},\"agent_steps\":{},\"discovery\":{},\"seconds\":{:e}}}",
                res.seed, res.steps, res.agent_steps, discovery, res.seconds
            )
        })
        .collect();
    let model = match args.model {
        Model::Brw => "brw",
        Model::Ant => "ant",
    };
    println!(
        "{{\"implementation\":\"{implementation}\",\"model\":\"{model}\",\"map\":\"{}\",\"agents\":{},\"stop\":\"{}\",\"runs\":[{}]}}",
        args.map_path,
        args.agents,
        if args.first_victim { "first-victim" } else { "max-steps" },
        results.join(",")
    );
}
