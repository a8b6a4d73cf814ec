//! The desktop app (feature `gui`): the same simulation plugins as headless runs — the window
//! holds a [`crate::Sim`] and steps it — drawn in a Bevy window and steered from an egui side
//! panel, so a seed gives the same run here as in `usar sim`.

mod draw;
mod live;
mod panel;

use std::path::PathBuf;

use bevy::prelude::*;
use bevy::render::view::screenshot::{Screenshot, ScreenshotCaptured};
use bevy::window::WindowResolution;
use bevy_egui::{EguiPlugin, EguiPrimaryContextPass};

pub use live::{Live, Settings};

use crate::error::{Error, Result};

/// What `usar gui` was asked for.
#[derive(Debug, Clone, Default)]
pub struct GuiOptions {
    /// Render this many frames, save a screenshot here and exit.
    pub screenshot: Option<(PathBuf, u32)>,
    /// Start playing at once.
    pub play: bool,
    /// Steps played before the first frame.
    pub steps: u64,
    /// The overlays on at the start (`--overlays`).
    pub overlays: crate::picture::Overlays,
    /// The scene file the settings came from.
    pub scene: Option<PathBuf>,
    /// Print the status bar and the controls' places as they change (`--trace`).
    pub trace: bool,
}

/// Opens the app on `settings`; returns when the window closes (or the screenshot is saved).
pub fn run(settings: Settings, options: GuiOptions) -> Result<()> {
    let mut live = Live::new(settings)?;
    for _ in 0..options.steps {
        live.step();
    }
    live.playing = options.play;
    live.overlays = options.overlays;
    live.scene = options.scene;
    live.trace_out = options.trace;
    let mut app = App::new();
    app.add_plugins(DefaultPlugins.set(WindowPlugin {
        primary_window: Some(Window {
            title: "usar — search and rescue teams".into(),
            resolution: WindowResolution::new(1280, 800),
            ..default()
        }),
        ..default()
    }))
    .add_plugins(EguiPlugin::default())
    .insert_resource(ClearColor(Color::srgb(0.12, 0.12, 0.14)))
    .insert_resource(live)
    .add_systems(Startup, draw::setup)
    .add_systems(Update, (live::keyboard, draw::select, live::advance, draw::draw).chain())
    .add_systems(EguiPrimaryContextPass, panel::panel);
    if let Some((path, frames)) = options.screenshot {
        app.insert_resource(ScreenshotAfter { path, frames, taken: false }).add_systems(Update, screenshot);
    }
    match app.run() {
        AppExit::Success => Ok(()),
        AppExit::Error(code) => Err(Error::internal(format!("the app exited with code {code}"))),
    }
}

#[derive(Resource)]
struct ScreenshotAfter {
    path: PathBuf,
    frames: u32,
    taken: bool,
}

/// Frame timing in screenshot mode, printed at exit (docs/performance.md).
#[derive(Resource, Default)]
struct FrameClock {
    first: Option<std::time::Instant>,
    frames: u32,
}

/// After the given number of frames, captures the window, saves it and exits.
fn screenshot(mut commands: Commands, mut after: ResMut<ScreenshotAfter>, mut clock: Local<FrameClock>, live: Res<Live>) {
    if after.taken {
        return;
    }
    // The first frames open the window and compile shaders: time from the fifth on.
    clock.frames += 1;
    if clock.frames == 5 {
        clock.first = Some(std::time::Instant::now());
    }
    if after.frames > 0 {
        after.frames -= 1;
        return;
    }
    after.taken = true;
    if let Some(first) = clock.first.filter(|_| clock.frames > 5) {
        let per_frame = first.elapsed().as_secs_f64() * 1e3 / (clock.frames - 5) as f64;
        println!(
            "{} frames, {per_frame:.2} ms per frame ({}x{} field, {} agents, step {})",
            clock.frames - 5,
            live.map.width(),
            live.map.height(),
            live.running.team.agents,
            live.sim.steps()
        );
    }
    let path = after.path.clone();
    commands.spawn(Screenshot::primary_window()).observe(move |captured: On<ScreenshotCaptured>, mut exit: MessageWriter<AppExit>| {
        let saved = captured
            .image
            .clone()
            .try_into_dynamic()
            .map_err(|e| e.to_string())
            .and_then(|img| img.to_rgb8().save(&path).map_err(|e| e.to_string()));
        match saved {
            Ok(()) => {
                exit.write(AppExit::Success);
            }
            Err(e) => {
                error!("cannot save the screenshot {}: {e}", path.display());
                exit.write(AppExit::error());
            }
        }
    });
}
