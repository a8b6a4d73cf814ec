//! `usar animate`: one run drawn frame by frame into an animated GIF or APNG, or one step of
//! it as a PNG — the field, the agents in their LED colours (Table 6.1) and the overlays
//! asked for — with no window and no GPU, for papers and slides.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::campaign::{Campaign, RunKey};
use crate::error::{Error, Result};
use crate::field::FieldMap;
use crate::picture::{self, FrameFormat, FrameWriter, Overlays};
use crate::scenario::ScenarioFile;
use crate::{RunConfig, Sim};

use super::sim::SimSetup;

/// Frames beyond which an animation is refused, counted before any is drawn (the run is
/// stepped once undrawn: it is seeded, so it is the run drawn after). Memory holds one frame
/// whatever the count; this bounds the file (a 600×600 GIF frame of a field is some kB).
const MAX_FRAMES: u64 = 20_000;
/// Pixels a frame may have (a side of about 1400).
const MAX_FRAME_PIXELS: u64 = 2_000_000;

#[derive(clap::Args, Debug)]
#[command(after_help = "Colours: obstacles dark grey, unexplored white, explored grey, victims red (dark red once found), \
    agents in their Table 6.1 LED colours (Head red, Follower green, Tail yellow, Lost or reversing blue, Idle purple, \
    Pebble white, Filler and the classic strategies orange), the mother purple beside the entrance. Overlays: chain \
    (magenta links to the member ahead, the Head ringed dark red), frames (each Filler's local frame, teal), pebbles \
    (ringed black), mother (her eq 6.6 map: undecided cells dimmed, bluer the likelier eq 6.6 holds them occupied; free cells she holds as rubble blue), visits (a heat map), topology (the mother's topological map: regions tinted apart, the skeleton green, critical lines orange, re-dispatched agents' routes blue).")]
pub struct AnimateArgs {
    /// The run's field, team, error and stop options, as `usar sim` takes them.
    #[command(flatten)]
    pub setup: SimSetup,
    /// Draw a run of this scenario instead (its field --scene-field, team --scene-team, run --scene-run).
    #[arg(long, conflicts_with_all = ["field", "size", "victims", "generators", "algorithm", "agents", "seed", "stop", "max_steps", "battery"])]
    pub scenario: Option<PathBuf>,
    /// The scenario's field, by index (with --scenario).
    #[arg(long, default_value_t = 0, requires = "scenario")]
    pub scene_field: usize,
    /// The scenario's team, by index (with --scenario).
    #[arg(long, default_value_t = 0, requires = "scenario")]
    pub scene_team: usize,
    /// The scenario's run, by index (with --scenario).
    #[arg(long, default_value_t = 0, requires = "scenario")]
    pub scene_run: usize,
    /// The file: .gif, or .png (an APNG; with --still, one PNG).
    #[arg(long)]
    pub out: PathBuf,
    /// A frame every N steps (the first before step 1, the last at the stop).
    #[arg(long, default_value_t = 1)]
    pub every: u64,
    /// Pixels per cell side (default: as many as keep the frame within 600 pixels, at least 2).
    #[arg(long)]
    pub scale: Option<u32>,
    /// Overlays: all, none, or a comma list of chain, frames, pebbles, mother, visits, topology
    /// and those of any strategy registered from outside the crate.
    #[arg(long, default_value = "none")]
    pub overlays: String,
    /// Milliseconds each frame is shown.
    #[arg(long, default_value_t = 80)]
    pub delay_ms: u16,
    /// Write only the picture of this step (0: before the first) as a PNG.
    #[arg(long)]
    pub still: Option<u64>,
    /// No progress output.
    #[arg(short, long)]
    pub quiet: bool,
}

pub fn animate(args: &AnimateArgs) -> Result<()> {
    let format = FrameFormat::of_path(&args.out)?;
    if args.still.is_some() && format != FrameFormat::Png {
        return Err(Error::input(format!("--still writes a PNG: {} is not a .png", args.out.display())));
    }
    let overlays: Overlays = args.overlays.parse()?;
    if args.every == 0 {
        return Err(Error::input("--every 0: a frame every N ≥ 1 steps"));
    }
    let (map, config, seed) = run_to_draw(args)?;
    let scale = args.scale.unwrap_or_else(|| (600 / map.width().max(map.height())).max(2));
    let pixels = (map.width() as u64 * scale as u64) * (map.height() as u64 * scale as u64);
    if scale == 0 || pixels > MAX_FRAME_PIXELS {
        let chosen = if args.scale.is_some() {
            format!("--scale {scale}")
        } else {
            format!("a {}x{} field at the least scale, {scale},", map.width(), map.height())
        };
        return Err(Error::input(format!("{chosen} gives frames of {pixels} pixels; at most {MAX_FRAME_PIXELS}")));
    }
    let drawn = |sim: &Sim| sim.steps().is_multiple_of(args.every) || sim.stopped().is_some();
    // The frames' count first, from the run stepped undrawn (an APNG names it up front).
    let frames = match args.still {
        Some(_) => 1,
        None => {
            let mut sim = Sim::new(map.clone(), config.clone(), seed)?;
            let mut frames = 1u64;
            while sim.stopped().is_none() {
                sim.step();
                frames += drawn(&sim) as u64;
                if frames > MAX_FRAMES {
                    return Err(Error::input(format!(
                        "more than {MAX_FRAMES} frames: a larger --every or a lower --max-steps (the run is at step {})",
                        sim.steps()
                    )));
                }
            }
            frames
        }
    };
    let mut sim = Sim::new(map.clone(), config, seed)?;
    let draw = |sim: &mut Sim| picture::paint(sim.world_mut(), &map, &overlays, scale);
    let size = (map.width() * scale, map.height() * scale);
    if let Some(step) = args.still {
        while sim.steps() < step && sim.stopped().is_none() {
            sim.step();
        }
        if sim.steps() < step {
            return Err(Error::input(format!("--still {step}: the run stopped at step {}", sim.steps())));
        }
    }
    let mut out = FrameWriter::create(&args.out, frames as u32, size, args.delay_ms)?;
    out.push(&draw(&mut sim))?;
    if args.still.is_none() {
        while sim.stopped().is_none() {
            sim.step();
            if drawn(&sim) {
                out.push(&draw(&mut sim))?;
                if !args.quiet && out.written().is_multiple_of(100) {
                    note!("animate: {} of {frames} frames, step {}", out.written(), sim.steps());
                }
            }
        }
    }
    out.finish()?;
    if !args.quiet {
        note!("wrote {} ({frames} frames of {}×{}, {} steps)", args.out.display(), size.0, size.1, sim.steps());
    }
    Ok(())
}

/// The field, configuration and seed of the run to draw: `usar sim`'s options, or a run of
/// a scenario exactly as its campaign runs it.
fn run_to_draw(args: &AnimateArgs) -> Result<(Arc<FieldMap>, RunConfig, u64)> {
    let Some(path) = &args.scenario else {
        let setup = args.setup.build("animate", None)?;
        return Ok((setup.map, setup.config, args.setup.seed));
    };
    scenario_run(path, args)
}

fn scenario_run(path: &Path, args: &AnimateArgs) -> Result<(Arc<FieldMap>, RunConfig, u64)> {
    let file = ScenarioFile::load(path)?.picking(&args.setup.readings.choices()?)?;
    let s = &file.scenario;
    let out_of = |what: &str, i: usize, n: usize| Error::input(format!("--scene-{what} {i}: {} has {n} (from 0)", path.display()));
    if args.scene_team >= s.teams.len() {
        return Err(out_of("team", args.scene_team, s.teams.len()));
    }
    if args.scene_run >= s.runs as usize {
        return Err(out_of("run", args.scene_run, s.runs as usize));
    }
    let campaign = Campaign::prepare(file)?;
    let fields = campaign.fields.len();
    let field = campaign.fields.get(args.scene_field).ok_or_else(|| out_of("field", args.scene_field, fields))?;
    let scenario = &campaign.file.scenario;
    let key = RunKey { field: args.scene_field, goal: 0, run: args.scene_run, team: args.scene_team };
    Ok((field.goals[0].clone(), scenario.run_config(&scenario.teams[args.scene_team]), campaign.run_seed(key)))
}
