//! The run on screen: its settings, the headless [`Sim`] it steps, the player's controls
//! and the traces the charts draw.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

use bevy::prelude::*;

use crate::error::Result;
use crate::field::{FieldMap, GeneratorParams, files, generate};
use crate::metrics::RunMetrics;
use crate::performance::Performance;
use crate::picture::Overlays;
use crate::rng::{derive_seed, stream};
use crate::run::{RunConfig, Sim};
use crate::scenario::{FieldSource, RunSpec, Scenario, ScenarioFile, Team};
use crate::strategy::Algorithm;

/// Everything the side panel can set: one field, one team and the rules of the run (a
/// scenario's [`RunSpec`], every key of it, whether the panel edits it or not).
/// A seed gives the same run here as `usar sim` with the same options.
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    pub size: (u32, u32),
    pub victims: u32,
    pub generators: u32,
    pub fdp_band: Option<(f64, f64)>,
    /// A field file instead of a generated field.
    pub field_file: Option<PathBuf>,
    pub seed: u64,
    pub team: Team,
    /// A second team on the same field with the same seed, stepped in lockstep beside the
    /// first (a scenario's second team).
    pub rival: Option<Team>,
    pub spec: RunSpec,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            size: (33, 33),
            victims: 1,
            generators: 2,
            fdp_band: None,
            field_file: None,
            seed: 0,
            team: Team { algorithm: Algorithm::Brw, agents: 3, name: None },
            rival: None,
            spec: RunSpec::default(),
        }
    }
}

impl Settings {
    /// A scenario's first field source and first team, with its seed and its run keys.
    pub fn from_scenario(file: &ScenarioFile) -> Self {
        let s = &file.scenario;
        let mut settings = Self { seed: s.seed, spec: s.spec, ..Self::default() };
        if let Some(team) = s.teams.first() {
            settings.team = team.clone();
        }
        settings.rival = s.teams.get(1).cloned();
        match s.fields.first() {
            Some(FieldSource::Generate { size, victims, generators, fdp_band, .. }) => {
                (settings.size, settings.victims, settings.generators, settings.fdp_band) = (*size, *victims, *generators, *fdp_band);
            }
            Some(FieldSource::File(path) | FieldSource::Import { path, .. }) => settings.field_file = Some(file.resolve(path)),
            None => {}
        }
        settings
    }

    /// These settings as a scenario file of one run.
    pub fn to_scenario(&self) -> Scenario {
        let field = match &self.field_file {
            Some(path) => FieldSource::File(path.display().to_string()),
            None => FieldSource::generate(&self.generator_params()),
        };
        Scenario {
            description: "Saved from the usar desktop app".into(),
            seed: self.seed,
            spec: self.spec,
            ..Scenario::new("from-the-app", vec![field], std::iter::once(&self.team).chain(&self.rival).cloned().collect())
        }
    }

    fn generator_params(&self) -> GeneratorParams {
        let (victims, generators, fdp_band) = (self.victims, self.generators, self.fdp_band);
        GeneratorParams { victims, generators, fdp_band, ..GeneratorParams::new(self.size.0, self.size.1) }
    }

    /// The field: the file, or generated from the seed as `usar sim --size` does.
    pub fn field(&self) -> Result<FieldMap> {
        match &self.field_file {
            Some(path) => files::load(path),
            None => Ok(generate(&self.generator_params(), derive_seed(self.seed, &[stream::FIELD]))?.field),
        }
    }

    pub fn config(&self) -> RunConfig {
        self.spec.run_config(&self.team)
    }

    /// The second team's configuration, if there is one.
    pub fn rival_config(&self) -> Option<RunConfig> {
        self.rival.as_ref().map(|team| self.spec.run_config(team))
    }
}

/// One point of the live charts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    pub step: u64,
    pub coverage: f64,
    pub victims_found: usize,
    /// The team's mean effectiveness of coverage U^t (eq 4.9) and mean reward per step so
    /// far (eq 5.1), over the agents released.
    pub effectiveness: f64,
    pub reward_per_step: f64,
}

/// The second team's run, beside the first: same field, same seed, stepped with it.
pub struct Rival {
    pub sim: Sim,
    pub trace: Vec<Sample>,
}

/// The run in the window.
#[derive(Resource)]
pub struct Live {
    /// The settings the panel edits; they apply at the next Regenerate or Apply.
    pub settings: Settings,
    /// The settings of the run on screen (the status bar, the inspector and Reset use these).
    pub running: Settings,
    pub map: Arc<FieldMap>,
    pub sim: Sim,
    pub rival: Option<Rival>,
    pub playing: bool,
    /// Steps per second; `None`: as fast as the frame allows.
    pub speed: Option<f32>,
    pub trace: Vec<Sample>,
    pub selected: Option<u16>,
    /// What is drawn over the field: TeSLiSMA's chain, the Fillers' frames, Pebbles, the
    /// mother's eq 6.6 map (the team's memories merged where nobody reports to her), visits.
    pub overlays: Overlays,
    /// The selected agent's memory: unknown cells dimmed, believed rubble tinted.
    pub memory_overlay: bool,
    /// The selected EDAEA agent's belief over its pose (eq 5.5–5.6), drawn on the field.
    pub belief_overlay: bool,
    /// The selected agent's own U and reward per step since it was selected (or step 0).
    pub agent_trace: Vec<Sample>,
    /// The agent `agent_trace` follows.
    pub traced: Option<u16>,
    /// The scene file the run came from, if any (the panel's scene box shows it).
    pub scene: Option<PathBuf>,
    /// The run on screen was built from settings edited since the scene was opened.
    pub edited: bool,
    /// The last error (bad settings, a file that did not load), shown in the panel.
    pub message: Option<String>,
    /// Where each named control of the panel was drawn this frame (`usar gui --trace`).
    pub controls: super::panel::Controls,
    /// Print the status bar and the controls' places on stdout as they change (`--trace`).
    pub trace_out: bool,
    owed: f32,
}

impl Live {
    pub fn new(settings: Settings) -> Result<Self> {
        let map = Arc::new(settings.field()?);
        let sim = Sim::new(map.clone(), settings.config(), settings.seed)?;
        let rival = match settings.rival_config() {
            Some(config) => Some(Rival { sim: Sim::new(map.clone(), config, settings.seed)?, trace: Vec::new() }),
            None => None,
        };
        let mut live = Self {
            running: settings.clone(),
            settings,
            map,
            sim,
            rival,
            playing: false,
            speed: Some(30.0),
            trace: Vec::new(),
            selected: None,
            overlays: Overlays::default(),
            memory_overlay: false,
            belief_overlay: false,
            agent_trace: Vec::new(),
            traced: None,
            scene: None,
            edited: false,
            message: None,
            controls: Default::default(),
            trace_out: false,
            owed: 0.0,
        };
        live.sample();
        Ok(live)
    }

    /// Builds the run anew from the settings (a new field if they changed it); on bad
    /// settings the old run stays and the message says why.
    pub fn rebuild(&mut self) {
        let edited = self.edited || self.settings != self.running;
        match self.build(self.settings.clone()) {
            Ok(()) => self.edited = edited,
            Err(e) => self.message = Some(e.to_string()),
        }
    }

    /// Replaces the run by one of `settings`, the view's choices kept; on an error nothing
    /// changes.
    pub fn build(&mut self, settings: Settings) -> Result<()> {
        let mut fresh = Live::new(settings)?;
        (fresh.speed, fresh.memory_overlay, fresh.belief_overlay) = (self.speed, self.memory_overlay, self.belief_overlay);
        fresh.overlays = std::mem::take(&mut self.overlays);
        fresh.scene = self.scene.take();
        fresh.trace_out = self.trace_out;
        *self = fresh;
        Ok(())
    }

    /// Back to step 0 with the same field and seed.
    pub fn reset(&mut self) {
        self.sim.reset(self.running.seed);
        self.trace.clear();
        self.agent_trace.clear();
        if let Some(rival) = &mut self.rival {
            rival.sim.reset(self.running.seed);
            rival.trace.clear();
        }
        self.selected = None;
        self.sample();
    }

    /// One step of each team still running, in lockstep.
    pub fn step(&mut self) {
        if step_and_sample(&mut self.sim, &mut self.trace, &self.map) {
            self.sample_selected();
        }
        if let Some(rival) = &mut self.rival {
            step_and_sample(&mut rival.sim, &mut rival.trace, &self.map);
        }
    }

    /// The selected agent's U and reward per step now, into `agent_trace` (started afresh
    /// when another agent is selected).
    fn sample_selected(&mut self) {
        if self.traced != self.selected {
            self.agent_trace.clear();
            self.traced = self.selected;
        }
        let Some(id) = self.selected else { return };
        let world = self.sim.world();
        let Some(p) = world.resource::<crate::field::Field>().agent_entity(id).and_then(|e| world.get::<Performance>(e)) else { return };
        let reward_per_step = if p.steps == 0 { 0.0 } else { p.earned / p.steps as f64 };
        let step = self.sim.steps();
        self.agent_trace.push(Sample { step, coverage: 0.0, victims_found: 0, effectiveness: p.coverage, reward_per_step });
    }

    /// Whether every team on screen has stopped.
    pub fn stopped(&self) -> bool {
        self.sim.stopped().is_some() && self.rival.as_ref().is_none_or(|r| r.sim.stopped().is_some())
    }

    /// Steps until the stop rule (or `budget` runs out; the rest waits for the next frame).
    pub fn run_for(&mut self, budget: Duration) {
        let start = Instant::now();
        while !self.stopped() && start.elapsed() < budget {
            for _ in 0..64 {
                self.step();
            }
        }
    }

    fn sample(&mut self) {
        self.trace.push(sample(&mut self.sim, &self.map));
        if let Some(rival) = &mut self.rival {
            rival.trace.push(sample(&mut rival.sim, &self.map));
        }
    }
}

/// One step of `sim` if it is still running, sampled into `trace` every so often (the traces
/// stay a few thousand points long, however long the run); whether it sampled.
fn step_and_sample(sim: &mut Sim, trace: &mut Vec<Sample>, map: &FieldMap) -> bool {
    if sim.stopped().is_some() {
        return false;
    }
    sim.step();
    let step = sim.steps();
    let due = step.is_multiple_of((step / 2000).max(1));
    if due {
        trace.push(sample(sim, map));
    }
    due
}

/// A run's point of the charts now.
fn sample(sim: &mut Sim, map: &FieldMap) -> Sample {
    let step = sim.steps();
    let world = sim.world_mut();
    let (mut released, mut u, mut earned, mut steps) = (0usize, 0.0, 0.0, 0u64);
    for p in world.query::<&Performance>().iter(world) {
        if p.unique_cells > 0 {
            released += 1;
            u += p.coverage;
            earned += p.earned;
            steps += p.steps as u64;
        }
    }
    let metrics = world.resource::<RunMetrics>();
    let reachable = map.reachable_cells().max(1);
    Sample {
        step,
        coverage: 100.0 * metrics.covered as f64 / reachable as f64,
        victims_found: metrics.discovered,
        effectiveness: if released == 0 { 0.0 } else { u / released as f64 },
        reward_per_step: if steps == 0 { 0.0 } else { earned / steps as f64 },
    }
}

/// Plays the run at the chosen speed.
pub fn advance(mut live: ResMut<Live>, time: Res<Time>) {
    if !live.playing {
        return;
    }
    match live.speed {
        None => live.run_for(Duration::from_millis(12)),
        Some(rate) => {
            live.owed = (live.owed + rate * time.delta_secs()).min(rate.max(1.0));
            while live.owed >= 1.0 {
                live.owed -= 1.0;
                live.step();
            }
        }
    }
    if live.stopped() {
        live.playing = false;
    }
}

/// Space plays or pauses, → steps once, R resets (unless a text field has the keyboard).
pub fn keyboard(keys: Res<ButtonInput<KeyCode>>, mut live: ResMut<Live>, mut egui: bevy_egui::EguiContexts) {
    if egui.ctx_mut().is_ok_and(|ctx| ctx.egui_wants_keyboard_input()) {
        return;
    }
    keys_pressed(&keys, &mut live);
}

fn keys_pressed(keys: &ButtonInput<KeyCode>, live: &mut Live) {
    if keys.just_pressed(KeyCode::Space) {
        live.playing = !live.playing;
    }
    if keys.just_pressed(KeyCode::ArrowRight) {
        live.playing = false;
        live.step();
    }
    if keys.just_pressed(KeyCode::KeyR) {
        live.reset();
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;
    use crate::memory::{Kidnap, MemoryMode, Odometry};
    use crate::metrics::StopRule;

    const EVERY_RUN_KEY: &str = "Scenario(
        name: \"app\",
        seed: 7,
        fields: [Generate(size: (40, 30), victims: 2, generators: 3, fdp_band: (2.4, 2.8))],
        teams: [Team(algorithm: BrickMortar, agents: 4, name: \"bm\")],
        stop: TeamDone,
        max_steps: 9000,
        battery: 300,
        pmf_slot: 25,
        trace_every: 20,
        memory: Shared,
        odometry: Periodic(every: 12),
        slip: 0.05,
        kidnap: (step: 40, agent: 2, records: 6),
        params: (neighbourhood: 4, corner_cutting: true, return_home: false, teslisma: (rf_range: 2)),
    )";

    fn open(text: &str) -> ScenarioFile {
        ScenarioFile::parse(text.as_bytes(), Path::new("scenes/app.ron")).expect("a valid scenario")
    }

    #[test]
    fn a_scenario_opened_in_the_app_and_saved_keeps_every_run_key() {
        let file = open(EVERY_RUN_KEY);
        let settings = Settings::from_scenario(&file);
        let spec = settings.spec;
        assert_eq!(spec, file.scenario.spec);
        assert_eq!((spec.stop, spec.max_steps, spec.memory), (StopRule::TeamDone, 9000, MemoryMode::Shared));
        assert_eq!((spec.battery, spec.pmf_slot, spec.trace_every, spec.params.neighbourhood), (Some(300), 25, Some(20), 4));
        assert_eq!((spec.odometry, spec.slip), (Some(Odometry::Periodic { every: 12 }), Some(0.05)));
        assert_eq!(spec.kidnap, Some(Kidnap { step: 40, agent: 2, records: 6, draw: None }));
        assert_eq!(settings.config(), file.scenario.run_config(&file.scenario.teams[0]), "the run a campaign's would be");

        let saved = settings.to_scenario();
        assert_eq!(saved.spec, file.scenario.spec);
        assert_eq!((saved.seed, &saved.teams, &saved.fields), (7, &file.scenario.teams, &file.scenario.fields));
        // As the panel writes it, and read back as a file.
        let text = ron::ser::to_string_pretty(&saved, ron::ser::PrettyConfig::new().struct_names(true)).unwrap();
        let reopened = Settings::from_scenario(&open(&text));
        assert_eq!(reopened, settings);
    }

    #[test]
    fn every_scene_keeps_its_run_keys_through_the_app() {
        let scenes = std::fs::read_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes")).unwrap();
        let mut opened = 0;
        for path in scenes.map(|e| e.unwrap().path()) {
            // thesis.ron is a list of scenes, not a scenario; every other file must load.
            if path.file_name().is_some_and(|n| n == "thesis.ron") {
                continue;
            }
            let file = ScenarioFile::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            let settings = Settings::from_scenario(&file);
            assert_eq!(settings.to_scenario().spec, file.scenario.spec, "{}", path.display());
            assert_eq!(settings.config(), file.scenario.run_config(&file.scenario.teams[0]), "{}", path.display());
            opened += 1;
        }
        assert_eq!(opened, 22 + 1 + 2, "the experiments, the quickstart and the app's two scenes");
    }

    /// BRW on a generated 20×20 field, stopped only by the step budget.
    fn small_run() -> Live {
        let mut settings = Settings { size: (20, 20), seed: 3, ..Settings::default() };
        settings.spec.stop = StopRule::MaxSteps;
        Live::new(settings).unwrap()
    }

    #[test]
    fn space_plays_and_pauses_the_right_arrow_steps_once_and_r_resets() {
        let mut live = small_run();
        let mut keys = ButtonInput::<KeyCode>::default();
        fn press(keys: &mut ButtonInput<KeyCode>, live: &mut Live, key: KeyCode) {
            keys.press(key);
            keys_pressed(keys, live);
            keys.release(key);
            keys.clear();
        }
        press(&mut keys, &mut live, KeyCode::Space);
        assert!(live.playing);
        press(&mut keys, &mut live, KeyCode::Space);
        assert!(!live.playing);
        press(&mut keys, &mut live, KeyCode::Space);
        press(&mut keys, &mut live, KeyCode::ArrowRight);
        assert!(!live.playing, "a step pauses the run");
        press(&mut keys, &mut live, KeyCode::ArrowRight);
        press(&mut keys, &mut live, KeyCode::ArrowRight);
        assert_eq!(live.sim.steps(), 3);
        // A key held down steps once, not once a frame.
        keys.press(KeyCode::ArrowRight);
        keys_pressed(&keys, &mut live);
        keys.clear();
        keys_pressed(&keys, &mut live);
        assert_eq!(live.sim.steps(), 4);
        keys.release(KeyCode::ArrowRight);
        keys.clear();
        press(&mut keys, &mut live, KeyCode::KeyR);
        assert_eq!(live.sim.steps(), 0);
        assert_eq!(live.trace.len(), 1, "the charts start again from step 0");
        // Other keys do nothing.
        press(&mut keys, &mut live, KeyCode::KeyQ);
        assert_eq!((live.sim.steps(), live.playing), (0, false));
    }

    /// Playing steps the run at `speed` steps per second of frame time, a stalled frame
    /// catching up at most one second's worth; paused, nothing moves.
    #[test]
    fn playing_steps_at_the_chosen_rate_of_frame_time() {
        use bevy::ecs::system::RunSystemOnce;
        let mut world = World::new();
        let mut live = small_run();
        live.speed = Some(10.0);
        world.insert_resource(live);
        let frame = |world: &mut World, ms: u64| {
            world.resource_mut::<Time>().advance_by(Duration::from_millis(ms));
            world.run_system_once(advance).unwrap();
            world.resource::<Live>().sim.steps()
        };
        world.insert_resource(Time::<()>::default());
        assert_eq!(frame(&mut world, 500), 0, "paused");
        world.resource_mut::<Live>().playing = true;
        assert_eq!(frame(&mut world, 500), 5, "half a second at 10 steps/s");
        assert_eq!(frame(&mut world, 250), 7, "2.5 steps: 2, the half owed");
        assert_eq!(frame(&mut world, 50), 8, "the owed half and this frame's");
        assert_eq!(frame(&mut world, 10_000), 18, "a 10 s stall plays one second's steps");
    }

    /// A scenario with two teams opens side by side: the same field and seed, stepped in
    /// lockstep (the second exactly as `usar sim` runs it alone), reset together, and saved
    /// back with both teams.
    #[test]
    fn a_second_team_runs_beside_the_first_in_lockstep() {
        let file = ScenarioFile::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/app_teslisma_vs_hybrid.ron")).unwrap();
        let mut live = Live::new(Settings::from_scenario(&file)).unwrap();
        let rival_team = live.settings.rival.clone().expect("the second team");
        assert_eq!((live.settings.team.algorithm, rival_team.algorithm), (Algorithm::Teslisma, Algorithm::HybridBrickMortar));
        for _ in 0..120 {
            live.step();
        }
        let rival = live.rival.as_mut().expect("its run");
        assert_eq!((live.sim.steps(), rival.sim.steps()), (120, 120));
        assert_eq!(live.trace.len(), rival.trace.len());
        // The same run as the second team alone on the same field and seed.
        let mut alone = Sim::new(live.map.clone(), live.settings.rival_config().unwrap(), live.settings.seed).unwrap();
        for _ in 0..120 {
            alone.step();
        }
        let covered = |sim: &Sim| sim.world().resource::<RunMetrics>().covered;
        assert_eq!(covered(&rival.sim), covered(&alone));
        assert_ne!(rival.trace.last().unwrap().coverage, live.trace.last().unwrap().coverage, "two teams, two runs");
        live.reset();
        assert_eq!((live.sim.steps(), live.rival.as_ref().unwrap().sim.steps()), (0, 0));
        assert_eq!(live.settings.to_scenario().teams, file.scenario.teams);
    }

    #[test]
    fn the_default_settings_save_a_scenario_with_the_default_rules() {
        let saved = Settings::default().to_scenario();
        assert_eq!(saved.spec, RunSpec::default());
        assert_eq!((saved.goals, saved.runs, saved.teams.len(), saved.fields.len()), (1, 1, 1, 1));
        assert!(saved.validate().is_ok());
    }
}
