//! Scenario files (RON): the schema, its defaults, and validation with `file:line:col`
//! errors. `docs/scenarios.md` documents every key.

use std::path::{Path, PathBuf};

use ron::extensions::Extensions;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result, read_input};
use crate::field::import::ImportOptions;
use crate::field::{GeneratorParams, GeneratorStop};
use crate::memory::{ErrorModels, Kidnap, MemoryMode, Odometry};
use crate::metrics::StopRule;
use crate::run::RunConfig;
use crate::strategy::{Algorithm, StrategyParams};

/// One experiment: fields × runs × teams, with the rules every run follows.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    pub name: String,
    #[serde(default)]
    pub description: String,
    /// The root of every random stream of the campaign.
    #[serde(default)]
    pub seed: u64,
    /// Field groups, expanded in order into the campaign's numbered fields.
    pub fields: Vec<FieldSource>,
    /// Victim placements per field: the field's own and `goals - 1` relocations (§3.3).
    #[serde(default = "defaults::runs")]
    pub goals: u32,
    /// Independent runs per field, placement and team.
    #[serde(default = "defaults::runs")]
    pub runs: u32,
    /// The teams compared; every team runs on every field.
    pub teams: Vec<Team>,
    #[serde(default)]
    pub stop: StopRule,
    #[serde(default = "defaults::max_steps")]
    pub max_steps: u64,
    /// Optional step budget per agent (ENERGY-LIM).
    #[serde(default)]
    pub battery: Option<u32>,
    /// Slot width of the new-cell pmf (eq 3.5).
    #[serde(default = "defaults::pmf_slot")]
    pub pmf_slot: u32,
    /// Write a coverage-over-time trace sampled every this many steps.
    #[serde(default)]
    pub trace_every: Option<u32>,
    /// `Own` (default: each agent its own memory, as in Ch 5) or `Shared`.
    #[serde(default)]
    pub memory: MemoryMode,
    /// Odometry error of the memory-based agents, e.g. `Periodic(every: 15)` (§5.4.4).
    #[serde(default)]
    pub odometry: Option<Odometry>,
    /// Actuation slip probability per side, e.g. `0.15` (§5.4).
    #[serde(default)]
    pub slip: Option<f64>,
    /// A kidnap, e.g. `(step: 500, agent: 0)` (§5.7).
    #[serde(default)]
    pub kidnap: Option<Kidnap>,
    /// Strategy parameters; see `docs/scenarios.md`.
    #[serde(default)]
    pub params: StrategyParams,
}

mod defaults {
    pub fn runs() -> u32 {
        1
    }
    pub fn max_steps() -> u64 {
        1_000_000
    }
    pub fn pmf_slot() -> u32 {
        100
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

    pub fn generator_params(&self) -> Option<GeneratorParams> {
        match *self {
            Self::Generate { size, victims, generators, stop, fdp_band, max_attempts, .. } => {
                Some(GeneratorParams { width: size.0, height: size.1, victims, generators, stop, fdp_band, max_attempts })
            }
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

/// A scenario read from a file, with where it came from.
#[derive(Debug, Clone)]
pub struct ScenarioFile {
    pub scenario: Scenario,
    pub path: PathBuf,
    /// FNV-1a of the file's bytes, hex: names the exact scenario in manifests.
    pub hash: String,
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
        Ok(Self { scenario, path: path.to_path_buf(), hash: fnv1a(bytes) })
    }

    /// Loads the field of a file or import source.
    pub fn load_field(&self, source: &FieldSource) -> Result<Option<crate::field::FieldMap>> {
        match source {
            FieldSource::Generate { .. } => Ok(None),
            FieldSource::File(path) => crate::field::files::load(&self.resolve(path)).map(Some),
            FieldSource::Import { path, options } => crate::field::files::import(&self.resolve(path), options).map(Some),
        }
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
    /// Checks everything that can be checked without generating a field.
    pub fn validate(&self) -> Result<()> {
        if self.fields.is_empty() {
            return Err(Error::input("fields: at least one field source is needed"));
        }
        if self.teams.is_empty() {
            return Err(Error::input("teams: at least one team is needed"));
        }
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
        }
        self.run_config(&self.teams[0]).validate_rules()
    }

    /// The rules of every run of `team`.
    pub fn run_config(&self, team: &Team) -> RunConfig {
        RunConfig {
            team: vec![team.algorithm; team.agents as usize],
            stop: self.stop,
            max_steps: self.max_steps,
            battery: self.battery,
            pmf_slot: self.pmf_slot,
            trace_every: self.trace_every,
            memory: self.memory,
            errors: ErrorModels { odometry: self.odometry, slip: self.slip, kidnap: self.kidnap },
            params: self.params,
        }
    }

    /// Fields in the campaign.
    pub fn field_count(&self) -> usize {
        self.fields.iter().map(|f| f.count() as usize).sum()
    }

    /// Runs in the campaign: fields × goals × runs × teams.
    pub fn run_count(&self) -> usize {
        self.field_count() * self.goals as usize * self.runs as usize * self.teams.len()
    }
}

fn fnv1a(bytes: &[u8]) -> String {
    let hash = bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| (h ^ b as u64).wrapping_mul(0x0100_0000_01b3));
    format!("{hash:016x}")
}
