//! `usar gui` and `usar` alone: the desktop app on a scenario where there is a display, else
//! the quickstart campaign headless.

use std::path::Path;
#[cfg(feature = "gui")]
use std::path::PathBuf;

use crate::campaign::Campaign;
#[cfg(feature = "gui")]
use crate::error::Error;
use crate::error::Result;
use crate::scenario::ScenarioFile;

/// The scenario `usar` runs with no arguments.
const QUICKSTART: &str = include_str!("../../scenes/quickstart.ron");

/// Options of `usar gui`.
#[cfg(feature = "gui")]
#[derive(clap::Args, Debug)]
pub struct GuiArgs {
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
    /// mother, visits, topology and those of any strategy registered from outside the crate
    /// (the panel switches them).
    #[arg(long, default_value = "none")]
    overlays: String,
    /// Print the status bar (`status: …`) and where each named control is drawn
    /// (`control NAME x y w h`, window pixels) on stdout as they change: for scripts that
    /// drive the window with synthetic input.
    #[arg(long)]
    trace: bool,
    #[command(flatten)]
    readings: super::readings::ReadingArgs,
}

/// `usar gui`.
#[cfg(feature = "gui")]
pub fn gui(args: &GuiArgs) -> Result<()> {
    let file = quickstart_or(args.scenario.as_deref())?.picking(&args.readings.choices()?)?;
    let overlays = args.overlays.parse()?;
    check_display()?;
    let options = crate::gui::GuiOptions {
        screenshot: args.screenshot.clone().zip(args.frames),
        play: args.play,
        steps: args.steps.unwrap_or(0),
        overlays,
        scene: Some(file.path.clone()),
        trace: args.trace,
    };
    crate::gui::run(crate::gui::Settings::from_scenario(&file), options)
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

/// `usar` alone: the desktop app where there is a display to open it on, else the
/// quickstart campaign headless, summary only — from scenes/quickstart.ron when run in the
/// repository, else the copy built into the binary.
pub(super) fn default_command() -> Result<()> {
    #[cfg(feature = "gui")]
    if no_display().is_none() {
        let file = quickstart_or(None)?;
        let options = crate::gui::GuiOptions { scene: Some(file.path.clone()), ..Default::default() };
        return crate::gui::run(crate::gui::Settings::from_scenario(&file), options);
    }
    quickstart()
}

/// The scenario asked for, or scenes/quickstart.ron (the copy built in if there is no file).
pub(super) fn quickstart_or(path: Option<&Path>) -> Result<ScenarioFile> {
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
    let results = campaign.run_whole(threads, false)?;
    print!("{}", campaign.summary_text(&results));
    println!("(usar --help lists the commands; `usar run scenes/quickstart.ron --out DIR` writes the results)");
    Ok(())
}
