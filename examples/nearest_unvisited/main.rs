//! A strategy from outside the crate, run in a campaign beside a built-in one:
//!
//!     cargo run --release --no-default-features --example nearest_unvisited -- --out out/nearest
//!
//! registers "nearest unvisited" (strategy.rs), runs examples/nearest_unvisited/scene.ron —
//! it against Frontier on 20 generated fields — and writes every output of `usar run`
//! (runs.csv, summary.csv, …) and the report (report.md with its figures) into the
//! directory.

pub mod strategy;

use std::collections::HashSet;
use std::path::{Path, PathBuf};

use usar::campaign::{Campaign, Progress, Results, RunPlan, Shard, write_results};
use usar::scenario::ScenarioFile;

/// Runs the example's scene (or `scene`) into `out`; the campaign and its results.
pub fn run_campaign(scene: &Path, out: &Path, threads: usize) -> usar::Result<(Campaign, Results)> {
    strategy::register_strategy();
    let campaign = Campaign::prepare(ScenarioFile::load(scene)?)?;
    let shard = Shard::WHOLE;
    let plan = RunPlan { shard, done: &HashSet::new(), journal: None };
    let progress = Progress::new(campaign.run_count() as u64, true);
    let results = campaign.run(threads, &progress, &plan)?;
    write_results(&campaign, &results, out, &[shard])?;
    usar::report::write_report(&campaign, &results, out)?;
    Ok((campaign, results))
}

/// The scene beside this file.
pub fn scene() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/nearest_unvisited/scene.ron")
}

#[allow(dead_code)] // the test drives run_campaign
fn main() -> std::process::ExitCode {
    let args: Vec<String> = std::env::args().collect();
    let out = match args.iter().position(|a| a == "--out") {
        Some(i) if i + 1 < args.len() => PathBuf::from(&args[i + 1]),
        _ => PathBuf::from("out/nearest_unvisited"),
    };
    match run_campaign(&scene(), &out, std::thread::available_parallelism().map_or(1, |n| n.get())) {
        Ok((campaign, results)) => {
            print!("{}", campaign.summary_text(&results));
            println!("results and report.md in {}", out.display());
            std::process::ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            std::process::ExitCode::from(e.exit_code() as u8)
        }
    }
}
