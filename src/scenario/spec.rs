//! The rules of one run, as a scenario states them: the one value `usar sim`, the app's
//! settings and every run of a campaign are built from.

use crate::error::Result;
use crate::memory::{ErrorModels, Kidnap, MemoryMode, Odometry};
use crate::metrics::StopRule;
use crate::run::RunConfig;
use crate::strategy::{Algorithm, StrategyParams};

use super::Team;
use super::readings::{OdometryEffect, SpecReadings};

/// Every per-run key of a scenario; [`Default`] gives the defaults of a scenario file that
/// states none of them (`docs/scenarios.md`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSpec {
    pub stop: StopRule,
    pub max_steps: u64,
    /// Optional step budget per agent (ENERGY-LIM).
    pub battery: Option<u32>,
    /// Slot width of the new-cell pmf (eq 3.5).
    pub pmf_slot: u32,
    /// Write a coverage-over-time trace sampled every this many steps.
    pub trace_every: Option<u32>,
    /// `Own` (default: each agent its own memory, as in Ch 5) or `Shared`.
    pub memory: MemoryMode,
    /// Odometry error of the memory-based agents, e.g. `Periodic(every: 15)` (§5.4.4).
    pub odometry: Option<Odometry>,
    /// Actuation slip probability per side, e.g. `0.15` (§5.4).
    pub slip: Option<f64>,
    /// A kidnap, e.g. `(step: 500, agent: 0)` (§5.7).
    pub kidnap: Option<Kidnap>,
    /// Strategy parameters; see `docs/scenarios.md`.
    pub params: StrategyParams,
    /// The readings with no key of their own above (SPEC §8a; `usar readings`).
    pub readings: SpecReadings,
}

impl Default for RunSpec {
    fn default() -> Self {
        Self {
            stop: StopRule::FirstVictim,
            max_steps: 1_000_000,
            battery: None,
            pmf_slot: 100,
            trace_every: None,
            memory: MemoryMode::Own,
            odometry: None,
            slip: None,
            kidnap: None,
            params: StrategyParams::default(),
            readings: SpecReadings::default(),
        }
    }
}

impl RunSpec {
    /// The configuration of a run of `team` under these rules.
    pub fn run_config(&self, team: &Team) -> RunConfig {
        let mut config = self.config(vec![team.algorithm; team.agents as usize]);
        config.memory = self.readings.team_memory.memory(team.algorithm, self.memory);
        config
    }

    /// Rejects rules that cannot hold on any field, whatever the team.
    pub fn validate(&self) -> Result<()> {
        self.config(Vec::new()).validate_rules()
    }

    /// The run's slip: its own, or under `odometry-effect=false-visits-and-slip` §5.4's 0.15
    /// wherever the odometry error acts.
    fn slip(&self) -> Option<f64> {
        match self.readings.odometry_effect {
            OdometryEffect::FalseVisitsAndSlip if self.odometry.is_some() => self.slip.or(Some(OdometryEffect::SLIP)),
            _ => self.slip,
        }
    }

    fn config(&self, team: Vec<Algorithm>) -> RunConfig {
        RunConfig {
            team,
            stop: self.stop,
            max_steps: self.max_steps,
            battery: self.battery,
            pmf_slot: self.pmf_slot,
            trace_every: self.trace_every,
            memory: self.memory,
            errors: ErrorModels { odometry: self.odometry, slip: self.slip(), kidnap: self.kidnap },
            params: self.params,
        }
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;
    use crate::scenario::{Scenario, ScenarioFile};

    fn parse(text: &str) -> Scenario {
        ScenarioFile::parse(text.as_bytes(), Path::new("test.ron")).expect("a valid scenario").scenario
    }

    const NO_RUN_KEYS: &str = "Scenario(name: \"bare\", fields: [Generate(size: (33, 33))], teams: [Team(algorithm: Brw, agents: 3)])";

    const EVERY_RUN_KEY: &str = "Scenario(
        name: \"all\",
        fields: [Generate(size: (33, 33))],
        teams: [Team(algorithm: Edaea, agents: 3)],
        stop: Coverage(0.9),
        max_steps: 5000,
        battery: 400,
        pmf_slot: 50,
        trace_every: 10,
        memory: Own,
        odometry: Periodic(every: 15),
        slip: 0.1,
        kidnap: (step: 50, agent: 1, records: 5),
        params: (neighbourhood: 4, patience: 5, edaea_points: 24, teslisma: (rf_range: 3)),
    )";

    #[test]
    fn a_run_spec_by_default_is_a_scenario_file_with_no_run_keys() {
        let spec = parse(NO_RUN_KEYS).spec;
        assert_eq!(spec, RunSpec::default());
        assert_eq!((spec.max_steps, spec.pmf_slot, spec.stop), (1_000_000, 100, StopRule::FirstVictim), "docs/scenarios.md's defaults");
    }

    #[test]
    fn the_default_spec_configures_the_run_a_bare_run_config_does() {
        let team = Team { algorithm: Algorithm::Tree, agents: 4, name: None };
        assert_eq!(RunSpec::default().run_config(&team), RunConfig::new(vec![Algorithm::Tree; 4]));
    }

    #[test]
    fn every_run_key_of_a_file_reaches_the_spec_and_the_run() {
        let scenario = parse(EVERY_RUN_KEY);
        let spec = scenario.spec;
        assert_eq!((spec.stop, spec.max_steps, spec.battery), (StopRule::Coverage(0.9), 5000, Some(400)));
        assert_eq!((spec.pmf_slot, spec.trace_every, spec.slip), (50, Some(10), Some(0.1)));
        assert_eq!(spec.odometry, Some(Odometry::Periodic { every: 15 }));
        assert_eq!(spec.kidnap, Some(Kidnap { step: 50, agent: 1, records: 5, draw: None }));
        assert_eq!((spec.params.neighbourhood, spec.params.patience, spec.params.teslisma.rf_range), (4, 5, 3));
        let config = scenario.run_config(&scenario.teams[0]);
        assert_eq!(config.errors, ErrorModels { odometry: spec.odometry, slip: spec.slip, kidnap: spec.kidnap });
        assert_eq!((config.team.len(), config.battery, config.trace_every, config.params), (3, Some(400), Some(10), spec.params));
    }

    #[test]
    fn a_scenario_written_back_as_ron_keeps_its_keys_at_the_top_level() {
        for text in [NO_RUN_KEYS, EVERY_RUN_KEY] {
            let scenario = parse(text);
            let ron = ron::ser::to_string_pretty(&scenario, ron::ser::PrettyConfig::new().struct_names(true)).unwrap();
            assert!(ron.starts_with("Scenario(") && ron.contains("\n    max_steps: ") && !ron.contains("spec"), "{ron}");
            assert_eq!(parse(&ron), scenario);
        }
    }

    #[test]
    fn rules_that_cannot_hold_are_rejected_with_the_key_that_breaks_them() {
        let battery = RunSpec { battery: Some(0), ..RunSpec::default() };
        assert!(battery.validate().unwrap_err().to_string().contains("battery"));
        let slip = RunSpec { slip: Some(0.9), ..RunSpec::default() };
        assert!(slip.validate().unwrap_err().to_string().contains("slip"));
        assert!(RunSpec::default().validate().is_ok());
    }
}
