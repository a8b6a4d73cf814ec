//! The `usar` command line (SPEC §10). All the work is in the library; this file parses
//! arguments, prints, and maps errors to exit codes (2 bad input, 1 internal failure).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// The binary's `print!` and `println!` (textual scope: they shadow std's in every module
/// below): a closed stdout (`usar … | head`) ends the process quietly with exit 0, as Unix
/// tools do, and any other failed write with exit 1 and a message, where std's would panic.
macro_rules! print {
    ($($arg:tt)*) => { $crate::write_stdout(format_args!($($arg)*)) };
}
macro_rules! println {
    () => { $crate::write_stdout(format_args!("\n")) };
    ($($arg:tt)*) => { $crate::write_stdout(format_args!("{}\n", format_args!($($arg)*))) };
}
/// A line on stderr that a closed stderr drops instead of panicking.
#[macro_export]
macro_rules! note {
    ($($arg:tt)*) => { $crate::write_stderr(format_args!("{}\n", format_args!($($arg)*))) };
}

mod cli;
use serde_json::json;

use usar::campaign::{Campaign, Progress, RunPlan, Shard};
use usar::error::{Error, Result};
use usar::field::{Complexity, FieldMap, GeneratorParams, GeneratorStop, files, generate};
use usar::metrics::RunOutcome;
use usar::scenario::ScenarioFile;
use usar::strategy::Algorithm;
use usar::{Sim, StopRule};

/// The scenario `usar` runs with no arguments.
const QUICKSTART: &str = include_str!("../scenes/quickstart.ron");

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
    Gui {
        scenario: Option<PathBuf>,
        /// Render --frames frames, save a screenshot to this PNG and exit.
        #[arg(long, requires = "frames")]
        screenshot: Option<PathBuf>,
        #[arg(long, requires = "screenshot")]
        frames: Option<u32>,
        /// Start playing at once.
        #[arg(long)]
        play: bool,
        /// Play this many steps before the first frame (with --screenshot: a picture of that
        /// step, however fast the machine draws).
        #[arg(long)]
        steps: Option<u64>,
        /// Overlays on at the start: all, none, or a comma list of chain, frames, pebbles,
        /// mother, visits, topology (the panel switches them).
        #[arg(long, default_value = "none")]
        overlays: String,
        /// Print the status bar (`status: …`) and where each named control is drawn
        /// (`control NAME x y w h`, window pixels) on stdout as they change: for scripts that
        /// drive the window with synthetic input.
        #[arg(long)]
        trace: bool,
        #[command(flatten)]
        readings: cli::readings::ReadingArgs,
    },
    /// Import a map (MovingAI .map, ROS map_server .yaml, PNG) as a search field: crop, resample
    /// to robot-sized cells, choose the entrance and the victims.
    Import(cli::maps::ImportArgs),
    /// Export a field as PNG, MovingAI .map, ROS map_server YAML + PGM, or a Player/Stage world.
    Export(cli::maps::ExportArgs),
    /// Generate a search field by Brownian walks (Alg 1) and save it.
    Generate {
        /// Field size, e.g. 33x33.
        #[arg(long, value_parser = parse_size)]
        size: (u32, u32),
        /// Trapped victims (2x2 each); at most 3 for 33x33, 4 for 50x50, 7 for 100x100.
        #[arg(long, default_value_t = 1)]
        victims: u32,
        /// Generator agents walking from the entrance.
        #[arg(long, default_value_t = 1)]
        generators: u32,
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Keep only fields with FDP (FracLac convention) in LO..HI, e.g. 2.45..2.75.
        #[arg(long, value_parser = parse_band)]
        fdp_band: Option<(f64, f64)>,
        /// When the generators stop digging: all-victims (every victim seen) or first-victim (literal Alg 1).
        #[arg(long, default_value = "all-victims", value_parser = parse_generator_stop)]
        stop: GeneratorStop,
        /// Output file: .ron, .png or .map.
        #[arg(long)]
        out: PathBuf,
        /// Print the field's figures as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Measure a field's complexity: box-counting dimension of pathways (FDP) and obstacles (FDO).
    Fd {
        /// A field file: .ron, .png or .map.
        field: PathBuf,
        #[arg(long)]
        json: bool,
    },
    /// Run one simulation and print its metrics.
    Sim {
        #[command(flatten)]
        setup: cli::sim::SimSetup,
        /// Sample coverage every N steps into `coverage_trace` (JSON).
        #[arg(long)]
        trace_every: Option<u32>,
        /// After the run, write the team's memories, merged, as a ROS map_server map (.yaml + .pgm).
        #[arg(long, value_name = "YAML")]
        memory_map: Option<PathBuf>,
        #[arg(long)]
        json: bool,
    },
    /// Draw one run as an animated GIF or APNG (or one step of it as a PNG), with TeSLiSMA's
    /// chain, the Fillers' frames, Pebbles and the mother's map as overlays; no window needed.
    Animate(cli::animate::AnimateArgs),
    /// Run a scenario's campaign and write runs.csv, summary.csv, manifest.json and more into DIR:
    /// in parallel, resumable (--resume), or one shard of it (--shard I/N).
    Run(cli::campaign::RunArgs),
    /// Join the outputs of a campaign's shards into exactly what one unsharded run writes.
    Merge(cli::campaign::MergeArgs),
    /// Write report.md with figures (plots/*.png, *.svg), tables, Welch's tests and the
    /// dissertation's numbers beside ours, into a campaign's directory.
    Report(cli::campaign::ReportArgs),
    /// Re-estimate W of the BRW benchmark (Alg 5, eq 4.13, y = w0 + w1 / PSD) from a campaign's
    /// BRW runs by least squares (ridge with --lambda).
    FitBenchmark(cli::campaign::FitArgs),
    /// Run a scene under its default readings and under each alternative of each reading that
    /// can move its claims (one at a time, same seeds), and write ablation.md.
    Ablate(cli::ablate::AblateArgs),
    /// Run every experiment of the dissertation (scenes/thesis.ron) and write one report.
    Thesis(cli::campaign::ThesisArgs),
    /// Re-derive n and P of eq 4.9 / 5.1 from a campaign's runs as §4.3.2 does (e.g.
    /// scenes/sec4_3_2_estimate_params.ron: ANT on 70 fields 50x50).
    EstimateParams(cli::campaign::EstimateArgs),
    /// List the readings of the dissertation usar can switch (SPEC §8a): each one's default,
    /// alternatives, the sections it rests on and the scenes it can move.
    Readings(cli::readings::ListArgs),
    /// Check a scenario file (or a thesis list of them) and print what it expands to.
    Validate { scenario: PathBuf },
    /// Time one strategy on one field: agent-steps/s of the stepping, and the set-up's share
    /// (the usar side of benches/peers/run, the side-by-side benchmark with krABMaga and Mesa).
    Bench(cli::bench::BenchArgs),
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

fn write_stdout(args: std::fmt::Arguments) {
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

fn write_stderr(args: std::fmt::Arguments) {
    let _ = std::io::Write::write_fmt(&mut std::io::stderr(), args);
}

/// Serves every allocation of 1 MiB or more from fresh pages (mmap) and returns it to the
/// OS when freed. glibc otherwise raises that threshold to the size of the largest block
/// freed, and then hands a large memory grid (16 MB a field of 2048×2048) from its heap,
/// written zero in full: every agent's memory would be backed over the whole field at each
/// run, where fresh zeroed pages are backed only where the agent records something
/// (usar::limits::ZEROED_ANEW; docs/performance.md, "Growth with the work").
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

fn main() -> ExitCode {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        large_allocations_fresh();
        file_size_limit_as_an_error();
    }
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

/// Why the app cannot open a window here, if it cannot. The app draws through X11 (the gui
/// feature builds winit's X11 backend alone), and winit panics where `DISPLAY` is unset,
/// empty or names no X server: so a server must answer on the display `DISPLAY` names, by
/// its Unix socket (`:N`, `unix:N`) or TCP port 6000 + N (`host:N`). A Wayland session is
/// served through XWayland's `DISPLAY`.
#[cfg(feature = "gui")]
fn no_display() -> Option<String> {
    let display = std::env::var("DISPLAY").unwrap_or_default();
    let hint = "use `usar run` for a headless campaign, xvfb-run for a virtual display, or `--no-default-features`";
    if display.is_empty() {
        let wayland = std::env::var_os("WAYLAND_DISPLAY").is_some_and(|w| !w.is_empty());
        let why =
            if wayland { "WAYLAND_DISPLAY is set, but this build draws through X11 and DISPLAY is not" } else { "DISPLAY is not set" };
        return Some(format!("no display ({why}): {hint}"));
    }
    let unreachable = || Some(format!("no display: no X server answers on DISPLAY={display}: {hint}"));
    let malformed = || Some(format!("no display: DISPLAY={display} is not of the form [host]:N[.S]: {hint}"));
    let Some((host, rest)) = display.rsplit_once(':') else { return malformed() };
    let number: u16 = match rest.split('.').next().map(str::parse) {
        Some(Ok(n)) if n < 10_000 => n,
        _ => return malformed(),
    };
    let timeout = std::time::Duration::from_secs(2);
    let answers = if host.is_empty() || host == "unix" {
        use std::os::unix::net::UnixStream;
        let path = format!("/tmp/.X11-unix/X{number}");
        UnixStream::connect(&path).is_ok() || {
            use std::os::linux::net::SocketAddrExt;
            std::os::unix::net::SocketAddr::from_abstract_name(path.as_bytes()).is_ok_and(|a| UnixStream::connect_addr(&a).is_ok())
        }
    } else {
        use std::net::ToSocketAddrs;
        let port = 6000 + number;
        (host, port).to_socket_addrs().is_ok_and(|mut a| a.any(|a| std::net::TcpStream::connect_timeout(&a, timeout).is_ok()))
    };
    if answers { None } else { unreachable() }
}

/// Where there is no display, the windowing library would panic: say so instead.
#[cfg(feature = "gui")]
fn check_display() -> Result<()> {
    no_display().map_or(Ok(()), |why| Err(Error::input(why)))
}

fn dispatch(command: Option<Command>) -> Result<()> {
    match command {
        None => default_command(),
        #[cfg(feature = "gui")]
        Some(Command::Gui { scenario, screenshot, frames, play, steps, overlays, trace, readings }) => {
            let file = quickstart_or(scenario.as_deref())?.picking(&readings.choices()?)?;
            let overlays = overlays.parse()?;
            check_display()?;
            let options = usar::gui::GuiOptions {
                screenshot: screenshot.zip(frames),
                play,
                steps: steps.unwrap_or(0),
                overlays,
                scene: Some(file.path.clone()),
                trace,
            };
            usar::gui::run(usar::gui::Settings::from_scenario(&file), options)
        }
        Some(Command::Import(args)) => cli::maps::import(&args),
        Some(Command::Export(args)) => cli::maps::export(&args),
        Some(Command::Generate { size, victims, generators, seed, fdp_band, stop, out, json }) => {
            let params = GeneratorParams { victims, generators, stop, fdp_band, ..GeneratorParams::new(size.0, size.1) };
            files::FieldFormat::of_path(&out)?;
            let generated = generate(&params, seed)?;
            files::save(&generated.field, &out)?;
            let summary = json!({
                "width": size.0, "height": size.1,
                "free_cells": generated.field.free_cells(),
                "victims": victims_json(&generated.field),
                "fdp": generated.complexity.fdp, "fdo": generated.complexity.fdo,
                "seed": seed,
            });
            if json {
                println!("{summary}");
            } else {
                println!(
                    "wrote {}: {}x{}, {} free cells, {} victims, FDP {:.3}, FDO {:.3} (generator attempts: {})",
                    out.display(),
                    size.0,
                    size.1,
                    generated.field.free_cells(),
                    victims,
                    generated.complexity.fdp,
                    generated.complexity.fdo,
                    generated.attempts
                );
            }
            Ok(())
        }
        Some(Command::Fd { field, json }) => {
            let map = files::load(&field)?;
            let c = Complexity::of(&map);
            if json {
                println!("{}", json!({"fdp": c.fdp, "fdo": c.fdo, "fdp_2d": c.fdp_2d, "fdo_2d": c.fdo_2d}));
            } else {
                println!("FDP {:.4} (2D {:.4})  FDO {:.4} (2D {:.4})", c.fdp, c.fdp_2d, c.fdo, c.fdo_2d);
            }
            Ok(())
        }
        Some(Command::Sim { setup, trace_every, memory_map, json }) => {
            let cli::sim::Setup { map, spec, team, config } = setup.build("sim", trace_every)?;
            let (algorithm, agents, seed) = (team.algorithm, team.agents, setup.seed);
            let complexity = Complexity::of_with(&map, spec.readings.edge_boxes);
            if let Some(path) = &memory_map
                && files::FieldFormat::of_path(path)? != files::FieldFormat::Ros
            {
                return Err(Error::input(format!("--memory-map {}: a ROS map is a .yaml file", path.display())));
            }
            let mut sim = Sim::new(map.clone(), config, seed)?;
            let outcome = sim.run();
            if let Some(path) = &memory_map {
                // The team's merged memory: the mother's eq 6.6 map (§6.2.5).
                usar::mother::team_map(sim.world()).ok_or_else(|| Error::input("this team keeps no memory"))?.write_ros(path)?;
            }
            if json {
                let mut out = sim_json(&map, complexity, algorithm, agents, seed, &outcome);
                out["readings"] = json!(usar::scenario::readings::record("sim", &spec));
                println!("{out}");
            } else {
                print_outcome(&map, complexity, algorithm, agents, seed, &outcome);
            }
            Ok(())
        }
        Some(Command::Animate(args)) => cli::animate::animate(&args),
        Some(Command::Run(args)) => cli::campaign::run(&args),
        Some(Command::Merge(args)) => cli::campaign::merge(&args),
        Some(Command::Report(args)) => cli::campaign::report(&args),
        Some(Command::FitBenchmark(args)) => cli::campaign::fit_benchmark(&args),
        Some(Command::Thesis(args)) => cli::campaign::thesis(&args),
        Some(Command::Ablate(args)) => cli::ablate::ablate(&args),
        Some(Command::EstimateParams(args)) => cli::campaign::estimate(&args),
        Some(Command::Readings(args)) => cli::readings::list(&args),
        Some(Command::Validate { scenario }) => cli::campaign::validate(&scenario),
        Some(Command::Bench(args)) => cli::bench::bench(&args),
    }
}

/// `usar` alone: the desktop app where there is a display to open it on, else the
/// quickstart campaign headless, summary only — from scenes/quickstart.ron when run in the
/// repository, else the copy built into the binary.
fn default_command() -> Result<()> {
    #[cfg(feature = "gui")]
    if no_display().is_none() {
        let file = quickstart_or(None)?;
        let options = usar::gui::GuiOptions { scene: Some(file.path.clone()), ..Default::default() };
        return usar::gui::run(usar::gui::Settings::from_scenario(&file), options);
    }
    quickstart()
}

/// The scenario asked for, or scenes/quickstart.ron (the copy built in if there is no file).
fn quickstart_or(path: Option<&Path>) -> Result<ScenarioFile> {
    match path {
        Some(p) => ScenarioFile::load(p),
        None => {
            let path = Path::new("scenes/quickstart.ron");
            if path.exists() { ScenarioFile::load(path) } else { ScenarioFile::parse(QUICKSTART.as_bytes(), path) }
        }
    }
}

fn quickstart() -> Result<()> {
    let file = quickstart_or(None)?;
    let campaign = Campaign::prepare(file)?;
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let done = std::collections::HashSet::new();
    let plan = RunPlan { shard: Shard::WHOLE, done: &done, journal: None };
    let results = campaign.run(threads, &Progress::new(campaign.run_count() as u64, false), &plan)?;
    print!("{}", campaign.summary_text(&results));
    println!("(usar --help lists the commands; `usar run scenes/quickstart.ron --out DIR` writes the results)");
    Ok(())
}

fn victims_json(map: &FieldMap) -> serde_json::Value {
    json!(map.victims().iter().map(|v| [v.x, v.y]).collect::<Vec<_>>())
}

fn sim_json(map: &FieldMap, c: Complexity, algorithm: Algorithm, agents: u32, seed: u64, o: &RunOutcome) -> serde_json::Value {
    let milestones = |i: usize| o.coverage_steps[i];
    json!({
        "field": {
            "width": map.width(), "height": map.height(),
            "free_cells": map.free_cells(), "reachable_cells": o.reachable_cells,
            "victims": victims_json(map), "fdp": c.fdp, "fdo": c.fdo,
        },
        "algorithm": algorithm.name(), "agents": agents, "seed": seed,
        "steps": o.steps, "stop_reason": o.stop_reason.map(|r| r.name()),
        "first_discovery_step": o.first_discovery_step,
        "victim_discovery_steps": o.victim_discovery_steps,
        "coverage": o.coverage,
        "coverage_steps": {"50": milestones(0), "60": milestones(1), "90": milestones(2), "95": milestones(3), "100": milestones(4)},
        "agent_steps": o.agent_steps, "p_ea": o.p_ea, "q_ee": o.q_ee,
        "hours": o.hours, "area_m2": o.area_m2,
        "q_ee_m2_per_hour": o.q_ee_m2_per_hour, "r_sc_m2_per_hour": o.r_sc_m2_per_hour,
        "pmf": o.pmf,
        "reward": o.reward, "effectiveness": o.effectiveness, "pose_error": o.pose_error,
        "max_visits": o.max_visits,
        "frontier_reach": o.frontier_reach.map(|(episodes, reached)| json!({"episodes": episodes, "reached": reached})),
        "mother_map": o.mother_map.map(|(right, known)| json!({"right": right, "known": known})),
        "kidnap": o.kidnap.map(|(step, after)| json!({"step": step, "recovery_steps": after})),
        "coverage_trace": o.coverage_trace.iter().map(|&(step, cells)| json!({"step": step, "covered_cells": cells})).collect::<Vec<_>>(),
    })
}

fn print_outcome(map: &FieldMap, c: Complexity, algorithm: Algorithm, agents: u32, seed: u64, o: &RunOutcome) {
    let step = |s: Option<u64>| s.map_or("-".to_string(), |s| format!("{s} ({:.2} h)", s as f64 * 36.0 / 3600.0));
    println!(
        "field {}x{}: {} reachable cells, {} victims, FDP {:.3}, FDO {:.3}",
        map.width(),
        map.height(),
        o.reachable_cells,
        map.victims().len(),
        c.fdp,
        c.fdo
    );
    println!("{algorithm} x{agents}, seed {seed}: stopped at step {} by {}", step(Some(o.steps)), o.stop_reason.map_or("-", |r| r.name()));
    println!("first victim found at step {}", step(o.first_discovery_step));
    println!(
        "coverage {:.1} % ({} of {} cells, {:.2} m²); p_EA {:.2} %, Q_EE {:.2} %, R_SC {} m²/h",
        100.0 * o.coverage,
        o.covered_cells,
        o.reachable_cells,
        o.area_m2,
        o.p_ea,
        o.q_ee,
        o.r_sc_m2_per_hour.map_or("-".into(), |r| format!("{r:.3}"))
    );
}
