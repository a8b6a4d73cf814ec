//! Scenario files (RON): the schema, its defaults, and validation with `file:line:col`
//! errors. `docs/scenarios.md` documents every key.

use std::path::{Path, PathBuf};

use ron::extensions::Extensions;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result, read_input};
use crate::field::import::ImportOptions;
use crate::field::{GeneratorParams, GeneratorStop};
use crate::limits;
use crate::memory::{Kidnap, MemoryMode, Odometry};
use crate::metrics::StopRule;
use crate::run::RunConfig;
use crate::strategy::{Algorithm, StrategyParams};

pub mod readings;
mod spec;
pub use spec::RunSpec;

/// One experiment: fields × runs × teams, with the rules every run follows.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(from = "ScenarioRon", into = "ScenarioRon")]
pub struct Scenario {
    pub name: String,
    pub description: String,
    /// The root of every random stream of the campaign.
    pub seed: u64,
    /// Field groups, expanded in order into the campaign's numbered fields.
    pub fields: Vec<FieldSource>,
    /// Victim placements per field: the field's own and `goals - 1` relocations (§3.3).
    pub goals: u32,
    /// Independent runs per field, placement and team.
    pub runs: u32,
    /// The teams compared; every team runs on every field.
    pub teams: Vec<Team>,
    /// The rules of every run: the file's per-run keys.
    pub spec: RunSpec,
}

/// A scenario as its file writes it: the run keys at the top level beside the campaign's.
/// (Not `#[serde(flatten)]`: it does not work with `deny_unknown_fields`, nor reliably in RON.)
#[derive(Serialize, Deserialize)]
#[serde(rename = "Scenario", deny_unknown_fields)]
struct ScenarioRon {
    name: String,
    #[serde(default)]
    description: String,
    #[serde(default)]
    seed: u64,
    fields: Vec<FieldSource>,
    #[serde(default = "defaults::runs")]
    goals: u32,
    #[serde(default = "defaults::runs")]
    runs: u32,
    teams: Vec<Team>,
    #[serde(default = "spec_default::stop")]
    stop: StopRule,
    #[serde(default = "spec_default::max_steps")]
    max_steps: u64,
    #[serde(default = "spec_default::battery")]
    battery: Option<u32>,
    #[serde(default = "spec_default::pmf_slot")]
    pmf_slot: u32,
    #[serde(default = "spec_default::trace_every")]
    trace_every: Option<u32>,
    #[serde(default = "spec_default::memory")]
    memory: MemoryMode,
    #[serde(default = "spec_default::odometry")]
    odometry: Option<Odometry>,
    #[serde(default = "spec_default::slip")]
    slip: Option<f64>,
    #[serde(default = "spec_default::kidnap")]
    kidnap: Option<Kidnap>,
    #[serde(default = "spec_default::params")]
    params: StrategyParams,
    /// Readings picked by name (SPEC §8a), set after every other key.
    #[serde(default, skip_serializing_if = "readings::Choices::is_empty")]
    readings: readings::Choices,
}

// Both ways name every key, so a key added to one side and not the other does not compile.
impl From<ScenarioRon> for Scenario {
    fn from(file: ScenarioRon) -> Self {
        let ScenarioRon {
            name,
            description,
            seed,
            fields,
            goals,
            runs,
            teams,
            stop,
            max_steps,
            battery,
            pmf_slot,
            trace_every,
            memory,
            odometry,
            slip,
            kidnap,
            params,
            readings,
        } = file;
        let mut spec = RunSpec {
            stop,
            max_steps,
            battery,
            pmf_slot,
            trace_every,
            memory,
            odometry,
            slip,
            kidnap,
            params,
            readings: Default::default(),
        };
        readings.apply(&name, &mut spec);
        Self { name, description, seed, fields, goals, runs, teams, spec }
    }
}

impl From<Scenario> for ScenarioRon {
    fn from(scenario: Scenario) -> Self {
        let Scenario { name, description, seed, fields, goals, runs, teams, spec } = scenario;
        let readings = readings::Choices::departures_of(&name, &spec);
        let RunSpec { stop, max_steps, battery, pmf_slot, trace_every, memory, odometry, slip, kidnap, params, readings: _ } = spec;
        Self {
            name,
            description,
            seed,
            fields,
            goals,
            runs,
            teams,
            stop,
            max_steps,
            battery,
            pmf_slot,
            trace_every,
            memory,
            odometry,
            slip,
            kidnap,
            params,
            readings,
        }
    }
}

/// The run keys a file leaves out: [`RunSpec`]'s defaults.
mod spec_default {
    use super::*;

    macro_rules! from_run_spec {
        ($($key:ident: $type:ty),* $(,)?) => {
            $(pub fn $key() -> $type {
                RunSpec::default().$key
            })*
        };
    }

    from_run_spec!(
        stop: StopRule,
        max_steps: u64,
        battery: Option<u32>,
        pmf_slot: u32,
        trace_every: Option<u32>,
        memory: MemoryMode,
        odometry: Option<Odometry>,
        slip: Option<f64>,
        kidnap: Option<Kidnap>,
        params: StrategyParams,
    );
}

mod defaults {
    pub fn runs() -> u32 {
        1
    }
    pub fn count() -> u32 {
        1
    }
    pub fn victims() -> u32 {
        1
    }
    pub fn generators() -> u32 {
        1
    }
    pub fn max_attempts() -> u32 {
        2000
    }
}

/// Where a group of fields comes from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum FieldSource {
    /// `count` fields made by the generator (Alg 1), each from its own derived seed.
    Generate {
        size: (u32, u32),
        #[serde(default = "defaults::count")]
        count: u32,
        #[serde(default = "defaults::victims")]
        victims: u32,
        #[serde(default = "defaults::generators")]
        generators: u32,
        #[serde(default)]
        stop: GeneratorStop,
        /// FDP band (FracLac convention), e.g. `(2.45, 2.75)`.
        #[serde(default)]
        fdp_band: Option<(f64, f64)>,
        #[serde(default = "defaults::max_attempts")]
        max_attempts: u32,
    },
    /// A field file (.ron, .png, .map, ROS .yaml), relative to the scenario file.
    File(String),
    /// A map from elsewhere, cropped, resampled and given victims by `options`.
    Import {
        path: String,
        #[serde(default)]
        options: ImportOptions,
    },
}

impl FieldSource {
    /// How many fields this group contributes.
    pub fn count(&self) -> u32 {
        match self {
            Self::Generate { count, .. } => *count,
            Self::File(_) | Self::Import { .. } => 1,
        }
    }

    /// One field made by the generator with `params` (the inverse of [`Self::generator_params`]).
    pub fn generate(params: &GeneratorParams) -> Self {
        let GeneratorParams { width, height, victims, generators, stop, fdp_band, max_attempts, edge_boxes: _ } = *params;
        Self::Generate { size: (width, height), count: 1, victims, generators, stop, fdp_band, max_attempts }
    }

    pub fn generator_params(&self) -> Option<GeneratorParams> {
        match *self {
            Self::Generate { size, victims, generators, stop, fdp_band, max_attempts, .. } => Some(GeneratorParams {
                width: size.0,
                height: size.1,
                victims,
                generators,
                stop,
                fdp_band,
                max_attempts,
                edge_boxes: Default::default(),
            }),
            Self::File(_) | Self::Import { .. } => None,
        }
    }
}

/// A team: `agents` agents of one strategy, released by the mother one at a time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Team {
    pub algorithm: Algorithm,
    pub agents: u32,
    /// A label for tables; by default `<algorithm>-<agents>`.
    #[serde(default)]
    pub name: Option<String>,
}

impl Team {
    pub fn label(&self) -> String {
        self.name.clone().unwrap_or_else(|| format!("{}-{}", self.algorithm.name(), self.agents))
    }
}

/// A file a scenario's fields are read from, as the scenario names it (a ROS map's image
/// beside its YAML), with the FNV-1a hash of its bytes.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct InputFile {
    pub file: String,
    pub hash: String,
}

/// A scenario read from a file, with where it came from.
#[derive(Debug, Clone)]
pub struct ScenarioFile {
    pub scenario: Scenario,
    pub path: PathBuf,
    /// FNV-1a of the file's bytes, hex: names the exact scenario in manifests.
    pub hash: String,
    /// Readings picked beyond the file's own (`--reading`), already set in its spec.
    pub picked: readings::Choices,
}

impl ScenarioFile {
    pub fn load(path: &Path) -> Result<Self> {
        let bytes = read_input(path)?;
        Self::parse(&bytes, path)
    }

    pub fn parse(bytes: &[u8], path: &Path) -> Result<Self> {
        let text = std::str::from_utf8(bytes).map_err(|e| Error::input(format!("not UTF-8 text: {e}")).in_file(path))?;
        let options = ron::Options::default().with_default_extension(Extensions::IMPLICIT_SOME);
        let scenario: Scenario = options.from_str(text).map_err(|e| Error::from(e).in_file(path))?;
        scenario.validate().map_err(|e| e.in_file(path))?;
        Ok(Self { scenario, path: path.to_path_buf(), hash: fnv1a(bytes), picked: readings::Choices::default() })
    }

    /// Sets `picks` beyond the file's readings (`--reading`): in every run of the scenario,
    /// and in what its outputs record.
    pub fn pick(&mut self, picks: &readings::Choices) {
        picks.apply(&self.scenario.name, &mut self.scenario.spec);
        self.picked.0.extend(picks.0.iter().filter(|c| c.reading.acts_in(&self.scenario.name)));
    }

    /// The scenario cut down for a quick look (`usar ablate --scale`): `share` of each
    /// generated group's fields, of the goal placements and of the runs, at least one of each: the first
    /// fields of each group (the same fields as in the whole scenario), the runs seeded by
    /// their place in the reduced campaign. Its hash names the scale, so its runs never join
    /// the whole scenario's.
    pub fn scaled(&self, share: f64) -> Result<Self> {
        if !(share > 0.0 && share <= 1.0) {
            return Err(Error::input(format!("--scale {share}: must be in (0, 1]")));
        }
        let mut scaled = self.clone();
        if share == 1.0 {
            return Ok(scaled);
        }
        let keep = |n: u32| ((n as f64 * share).ceil() as u32).clamp(1, n.max(1));
        for source in &mut scaled.scenario.fields {
            if let FieldSource::Generate { count, .. } = source {
                *count = keep(*count);
            }
        }
        scaled.scenario.goals = keep(scaled.scenario.goals);
        scaled.scenario.runs = keep(scaled.scenario.runs);
        scaled.hash = format!("{}-scale-{share}", self.hash);
        Ok(scaled)
    }

    /// The file with `picks` set ([`Self::pick`]); a pick of a reading that does not act in
    /// this scene is refused, naming the scenes it acts in.
    pub fn picking(mut self, picks: &readings::Choices) -> Result<Self> {
        picks.check(&self.scenario.name)?;
        self.pick(picks);
        Ok(self)
    }

    /// The readings the scenario's runs and report are under, by name.
    pub fn readings(&self) -> std::collections::BTreeMap<String, String> {
        readings::record(&self.scenario.name, &self.scenario.spec)
    }

    /// Loads the field of a file or import source.
    pub fn load_field(&self, source: &FieldSource) -> Result<Option<crate::field::FieldMap>> {
        match source {
            FieldSource::Generate { .. } => Ok(None),
            FieldSource::File(path) => crate::field::files::load(&self.resolve(path)).map(Some),
            FieldSource::Import { path, options } => crate::field::files::import(&self.resolve(path), options).map(Some),
        }
    }

    /// Every file the fields are read from, hashed: a campaign records them, and resuming or
    /// merging refuses runs made while any of them was different.
    pub fn inputs(&self) -> Result<Vec<InputFile>> {
        let mut inputs: Vec<InputFile> = Vec::new();
        for source in &self.scenario.fields {
            let (FieldSource::File(name) | FieldSource::Import { path: name, .. }) = source else { continue };
            let resolved = self.resolve(name);
            let mut files = vec![(name.clone(), resolved.clone())];
            for other in crate::field::files::companions(&resolved)? {
                let beside = |p: &Path| p.parent().unwrap_or(Path::new("")).join(&other);
                files.push((beside(Path::new(name)).display().to_string(), beside(&resolved)));
            }
            for (file, path) in files {
                if !inputs.iter().any(|i| i.file == file) {
                    inputs.push(InputFile { hash: fnv1a(&read_input(&path)?), file });
                }
            }
        }
        Ok(inputs)
    }

    /// The file a source names, as written in the scenario.
    pub fn source_name(source: &FieldSource) -> String {
        match source {
            FieldSource::Generate { .. } => "generated".into(),
            FieldSource::File(path) | FieldSource::Import { path, .. } => path.clone(),
        }
    }

    /// A field file path as written in the scenario, resolved against its folder.
    pub fn resolve(&self, file: &str) -> PathBuf {
        let p = Path::new(file);
        if p.is_absolute() { p.to_path_buf() } else { self.path.parent().unwrap_or(Path::new(".")).join(p) }
    }
}

impl Scenario {
    /// A scenario of `fields` and `teams` with every other key at its default.
    pub fn new(name: impl Into<String>, fields: Vec<FieldSource>, teams: Vec<Team>) -> Self {
        Self {
            name: name.into(),
            description: String::new(),
            seed: 0,
            fields,
            goals: defaults::runs(),
            runs: defaults::runs(),
            teams,
            spec: RunSpec::default(),
        }
    }

    /// Checks everything that can be checked without generating a field.
    pub fn validate(&self) -> Result<()> {
        if self.fields.is_empty() {
            return Err(Error::input("fields: at least one field source is needed"));
        }
        if self.teams.is_empty() {
            return Err(Error::input("teams: at least one team is needed"));
        }
        limits::at_most("teams:", self.teams.len() as u64, limits::MAX_TEAMS)?;
        if self.runs == 0 {
            return Err(Error::input("runs: must be at least 1"));
        }
        if self.goals == 0 {
            return Err(Error::input("goals: must be at least 1"));
        }
        for (i, source) in self.fields.iter().enumerate() {
            if source.count() == 0 {
                return Err(Error::input(format!("fields[{i}]: count must be at least 1")));
            }
            if let Some(params) = source.generator_params() {
                params.validate().map_err(|e| e.context(format!("fields[{i}]")))?;
            }
        }
        for (i, team) in self.teams.iter().enumerate() {
            if team.agents == 0 {
                return Err(Error::input(format!("teams[{i}]: agents must be at least 1")));
            }
            limits::at_most("agents", team.agents as u64, limits::MAX_AGENTS).map_err(|e| e.context(format!("teams[{i}]")))?;
        }
        self.check_sizes()?;
        self.spec.validate()
    }

    /// The campaign's size against `crate::limits`, in checked arithmetic: its runs, the cells
    /// of its generated fields kept at once, and each team on each generated field.
    fn check_sizes(&self) -> Result<()> {
        let fields = self.fields.iter().try_fold(0u64, |n, f| n.checked_add(f.count() as u64)).unwrap_or(u64::MAX);
        let teams = self.teams.len() as u64;
        limits::product("runs: fields x goals x runs x teams =", &[fields, self.goals as u64, self.runs as u64, teams], limits::MAX_RUNS)?;
        let mut cells = 0u64;
        for (i, source) in self.fields.iter().enumerate() {
            let Some(p) = source.generator_params() else { continue };
            let area = p.width as u64 * p.height as u64;
            let kept =
                limits::product("cells of fields x goals:", &[area, source.count() as u64, self.goals as u64], limits::MAX_CAMPAIGN_CELLS)
                    .map_err(|e| e.context(format!("fields[{i}]")))?;
            cells = cells.saturating_add(kept);
            for team in &self.teams {
                self.check_team(team, area).map_err(|e| e.context(format!("fields[{i}]")))?;
            }
        }
        limits::at_most("cells of all fields x goals:", cells, limits::MAX_CAMPAIGN_CELLS)?;
        Ok(())
    }

    /// A team on a field of `cells` cells: each memory it keeps may grow to the whole field.
    pub fn check_team(&self, team: &Team, cells: u64) -> Result<()> {
        self.run_config(team).check_memory(cells)
    }

    /// The configuration of every run of `team`.
    pub fn run_config(&self, team: &Team) -> RunConfig {
        self.spec.run_config(team)
    }

    /// Fields in the campaign.
    pub fn field_count(&self) -> usize {
        self.fields.iter().fold(0usize, |n, f| n.saturating_add(f.count() as usize))
    }

    /// Runs in the campaign: fields × goals × runs × teams (at most `limits::MAX_RUNS` in a
    /// validated scenario; saturating, never wrapping, in one that is not).
    pub fn run_count(&self) -> usize {
        [self.goals as usize, self.runs as usize, self.teams.len()].iter().fold(self.field_count(), |n, &f| n.saturating_mul(f))
    }
}

fn fnv1a(bytes: &[u8]) -> String {
    let hash = bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| (h ^ b as u64).wrapping_mul(0x0100_0000_01b3));
    format!("{hash:016x}")
}
