//! The `usar` command line (SPEC §10): parses arguments, prints, and maps errors to exit
//! codes (2 bad input, 1 internal failure). The `usar` binary is [`main`]; a crate of its own
//! strategies gets the same binary, every command and the app included, from [`main_with`]:
//!
//! ```no_run
//! fn main() -> std::process::ExitCode {
//!     usar::cli::main_with(|strategies| {
//!         // strategies.add(MyStrategy);
//!         let _ = strategies;
//!     })
//! }
//! ```

/// The binary's `print!` and `println!` (textual scope: they shadow std's in every module
/// below): a closed stdout (`usar … | head`) ends the process quietly with exit 0, as Unix
/// tools do, and any other failed write with exit 1 and a message, where std's would panic.
macro_rules! print {
    ($($arg:tt)*) => { $crate::cli::write_stdout(format_args!($($arg)*)) };
}
macro_rules! println {
    () => { $crate::cli::write_stdout(format_args!("\n")) };
    ($($arg:tt)*) => { $crate::cli::write_stdout(format_args!("{}\n", format_args!($($arg)*))) };
}
/// A line on stderr that a closed stderr drops instead of panicking.
macro_rules! note {
    ($($arg:tt)*) => { $crate::cli::write_stderr(format_args!("{}\n", format_args!($($arg)*))) };
}

mod ablate;
mod animate;
mod app;
mod bench;
mod campaign;
mod fields;
mod maps;
mod readings;
mod sim;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

use crate::StopRule;
use crate::error::{Error, Result};
use crate::field::GeneratorStop;
use crate::strategy::{Algorithm, Strategy};

#[derive(Parser)]
#[command(name = "usar", version, about = "Search-and-rescue robot teams in collapsed buildings: fields, strategies, experiments.")]
#[command(long_about = "usar simulates teams of small search-and-rescue robots exploring 2D search fields \
    (after P. Saeedi, UCL 2010). With no command it opens the desktop app on scenes/quickstart.ron, or, with no display (or built without the gui feature), runs that campaign headless and prints its summary.")]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Open the desktop app on a scenario (default scenes/quickstart.ron): watch and steer a run.
    #[cfg(feature = "gui")]
    Gui(app::GuiArgs),
    /// Import a map (MovingAI .map, ROS map_server .yaml, PNG) as a search field: crop, resample
    /// to robot-sized cells, choose the entrance and the victims.
    Import(maps::ImportArgs),
    /// Export a field as PNG, MovingAI .map, ROS map_server YAML + PGM, or a Player/Stage world.
    Export(maps::ExportArgs),
    /// Generate a search field by Brownian walks (Alg 1) and save it.
    Generate(fields::GenerateArgs),
    /// Measure a field's complexity: box-counting dimension of pathways (FDP) and obstacles (FDO).
    Fd(fields::FdArgs),
    /// Run one simulation and print its metrics.
    Sim(sim::SimArgs),
    /// Draw one run as an animated GIF or APNG (or one step of it as a PNG), with TeSLiSMA's
    /// chain, the Fillers' frames, Pebbles and the mother's map as overlays; no window needed.
    Animate(animate::AnimateArgs),
    /// Run a scenario's campaign and write runs.csv, summary.csv, manifest.json and more into DIR:
    /// in parallel, resumable (--resume), or one shard of it (--shard I/N).
    Run(campaign::RunArgs),
    /// Join the outputs of a campaign's shards into exactly what one unsharded run writes.
    Merge(campaign::MergeArgs),
    /// Write report.md with figures (plots/*.png, *.svg), tables, Welch's tests and the
    /// dissertation's numbers beside ours, into a campaign's directory.
    Report(campaign::ReportArgs),
    /// Re-estimate W of the BRW benchmark (Alg 5, eq 4.13, y = w0 + w1 / PSD) from a campaign's
    /// BRW runs by least squares (ridge with --lambda).
    FitBenchmark(campaign::FitArgs),
    /// Run a scene under its default readings and under each alternative of each reading that
    /// can move its claims (one at a time, same seeds), and write ablation.md.
    Ablate(ablate::AblateArgs),
    /// Run every experiment of the dissertation (scenes/thesis.ron) and write one report.
    Thesis(campaign::ThesisArgs),
    /// Re-derive n and P of eq 4.9 / 5.1 from a campaign's runs as §4.3.2 does (e.g.
    /// scenes/sec4_3_2_estimate_params.ron: ANT on 70 fields 50x50).
    EstimateParams(campaign::EstimateArgs),
    /// List the readings of the dissertation usar can switch (SPEC §8a): each one's default,
    /// alternatives, the sections it rests on and the scenes it can move.
    Readings(readings::ListArgs),
    /// Check a scenario file (or a thesis list of them) and print what it expands to.
    Validate { scenario: PathBuf },
    /// Time one strategy on one field: agent-steps/s of the stepping, and the set-up's share
    /// (the usar side of benches/peers/run, the side-by-side benchmark with krABMaga and Mesa).
    Bench(bench::BenchArgs),
}

fn parse_size(s: &str) -> std::result::Result<(u32, u32), String> {
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(|| format!("'{s}' is not WxH (e.g. 33x33)"))?;
    let side = |v: &str| v.trim().parse::<u32>().map_err(|_| format!("'{s}' is not WxH (e.g. 33x33)"));
    Ok((side(w)?, side(h)?))
}

fn parse_band(s: &str) -> std::result::Result<(f64, f64), String> {
    let (lo, hi) = s.split_once("..").ok_or_else(|| format!("'{s}' is not LO..HI (e.g. 2.45..2.75)"))?;
    let num = |v: &str| v.trim().parse::<f64>().map_err(|_| format!("'{s}' is not LO..HI (e.g. 2.45..2.75)"));
    Ok((num(lo)?, num(hi)?))
}

/// A positive finite number (a length in metres): NaN, infinities, 0 and below are refused.
fn parse_positive(s: &str) -> std::result::Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(format!("'{s}' is not a positive number")),
    }
}

/// A finite number of at least 0 (a penalty): NaN, infinities and negatives are refused.
fn parse_non_negative(s: &str) -> std::result::Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        _ => Err(format!("'{s}' is not a number of at least 0")),
    }
}

fn parse_generator_stop(s: &str) -> std::result::Result<GeneratorStop, String> {
    match s {
        "all-victims" => Ok(GeneratorStop::AllVictims),
        "first-victim" => Ok(GeneratorStop::FirstVictim),
        _ => Err(format!("'{s}': use all-victims or first-victim")),
    }
}

fn parse_algorithm(s: &str) -> std::result::Result<Algorithm, String> {
    s.parse().map_err(|e: Error| e.to_string())
}

fn parse_stop(s: &str) -> std::result::Result<StopRule, String> {
    StopRule::parse(s).map_err(|e| e.to_string())
}

pub(crate) fn write_stdout(args: std::fmt::Arguments) {
    use std::io::Write;
    if let Err(e) = std::io::stdout().lock().write_fmt(args) {
        stdout_failed(e);
    }
}

fn stdout_failed(e: std::io::Error) -> ! {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        std::process::exit(0);
    }
    write_stderr(format_args!("error: cannot write to stdout: {e}\n"));
    std::process::exit(1);
}

pub(crate) fn write_stderr(args: std::fmt::Arguments) {
    let _ = std::io::Write::write_fmt(&mut std::io::stderr(), args);
}

/// Serves every allocation of 1 MiB or more from fresh pages (mmap) and returns it to the
/// OS when freed. glibc otherwise raises that threshold to the size of the largest block
/// freed, and then hands a large memory grid (16 MB a field of 2048×2048) from its heap,
/// written zero in full: every agent's memory would be backed over the whole field at each
/// run, where fresh zeroed pages are backed only where the agent records something
/// (crate::limits::ZEROED_ANEW; docs/performance.md, "Growth with the work").
#[cfg(all(target_os = "linux", target_env = "gnu"))]
fn large_allocations_fresh() {
    // SAFETY: mallopt only sets a tunable of the allocator, before any thread is started.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, 1 << 20);
    }
}

/// A write past a file-size limit (`ulimit -f`) fails with EFBIG, which every writer turns
/// into an `error:` line and a clean-up of its temporary file, instead of SIGXFSZ killing
/// the process with neither.
#[cfg(all(target_os = "linux", target_env = "gnu"))]
fn file_size_limit_as_an_error() {
    // SAFETY: sets one signal's disposition to ignore, before any thread is started.
    unsafe {
        libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
    }
}

/// The `usar` binary: every command, with the built-in strategies.
pub fn main() -> ExitCode {
    main_with(|_| {})
}

/// Strategies a crate of its own adds to usar's (handed to [`main_with`]'s closure).
pub struct Strategies(());

impl Strategies {
    /// Registers `strategy` (as [`crate::strategy::register`] does) and gives its handle.
    pub fn add(&mut self, strategy: impl Strategy) -> Algorithm {
        crate::strategy::register(strategy)
    }
}

/// The `usar` binary with the strategies `register` adds: every command (`sim`, `run`,
/// `thesis`, `animate`, `gui`, …) takes their names as it takes the built-ins', and the app
/// lists them. Call it from `main` and return its exit code.
pub fn main_with(register: impl FnOnce(&mut Strategies)) -> ExitCode {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        large_allocations_fresh();
        file_size_limit_as_an_error();
    }
    register(&mut Strategies(()));
    let cli = Cli::try_parse().unwrap_or_else(|e| help_or_exit(e));
    let result = dispatch(cli.command);
    if let Err(e) = std::io::Write::flush(&mut std::io::stdout()) {
        stdout_failed(e);
    }
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            note!("error: {}", one_line(&e.to_string()));
            ExitCode::from(e.exit_code() as u8)
        }
    }
}

/// `--help` and `--version` written to stdout with the write checked (`--help > /dev/full`
/// fails with exit 1 as any other output does); any other clap error as clap prints it.
fn help_or_exit(e: clap::Error) -> ! {
    use clap::error::ErrorKind;
    if !matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
        e.exit();
    }
    let text = e.render().to_string();
    let mut out = std::io::stdout();
    if let Err(e) = std::io::Write::write_all(&mut out, text.as_bytes()).and_then(|_| std::io::Write::flush(&mut out)) {
        stdout_failed(e);
    }
    std::process::exit(0);
}

/// Characters of an `error:` line at most: a message quoting its input (a 64 MiB line of a
/// file) is cut, and kept to one line.
const ERROR_LINE: usize = 1000;

fn one_line(message: &str) -> String {
    let flat: String = message.chars().map(|c| if c.is_control() { ' ' } else { c }).collect();
    match flat.char_indices().nth(ERROR_LINE) {
        Some((cut, _)) => format!("{} … ({} more bytes)", &flat[..cut], flat.len() - cut),
        None => flat,
    }
}

fn dispatch(command: Option<Command>) -> Result<()> {
    match command {
        None => app::default_command(),
        #[cfg(feature = "gui")]
        Some(Command::Gui(args)) => app::gui(&args),
        Some(Command::Import(args)) => maps::import(&args),
        Some(Command::Export(args)) => maps::export(&args),
        Some(Command::Generate(args)) => fields::generate(&args),
        Some(Command::Fd(args)) => fields::fd(&args),
        Some(Command::Sim(args)) => sim::sim(&args),
        Some(Command::Animate(args)) => animate::animate(&args),
        Some(Command::Run(args)) => campaign::run(&args),
        Some(Command::Merge(args)) => campaign::merge(&args),
        Some(Command::Report(args)) => campaign::report(&args),
        Some(Command::FitBenchmark(args)) => campaign::fit_benchmark(&args),
        Some(Command::Thesis(args)) => campaign::thesis(&args),
        Some(Command::Ablate(args)) => ablate::ablate(&args),
        Some(Command::EstimateParams(args)) => campaign::estimate(&args),
        Some(Command::Readings(args)) => readings::list(&args),
        Some(Command::Validate { scenario }) => campaign::validate(&scenario),
        Some(Command::Bench(args)) => bench::bench(&args),
    }
}
