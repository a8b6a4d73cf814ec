//! A run: its configuration, the plugins it needs, and [`Sim`], which builds one Bevy
//! [`World`] with the step and reset schedules ([`crate::schedule`]), steps it and reads its
//! outcome — headless, or driven by the desktop app. This is the top of the simulation's
//! layers: it hands each layer its part of the configuration as a resource of its own.

use std::sync::Arc;

use bevy::ecs::schedule::{ScheduleLabel, SingleThreadedExecutor};
use bevy::prelude::*;

use crate::error::{Error, Result};
use crate::field::{FieldMap, spawn_field};
use crate::memory::{ErrorModels, MemoryMode};
use crate::metrics::{RunOutcome, RunRules, StopRule};
use crate::mother::Boarding;
use crate::schedule::{RunClock, RunSeed, SimReset, SimStep, StopReason};
use crate::strategy::{Algorithm, StrategyParams, Team};

/// Everything a run needs: the team in release order and the rules of the run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunConfig {
    /// One entry per agent, in the order the mother releases them (agent id = position).
    pub team: Vec<Algorithm>,
    pub stop: StopRule,
    pub max_steps: u64,
    /// Optional step budget per agent (ENERGY-LIM); a spent agent stops where it is.
    pub battery: Option<u32>,
    /// Width in steps of a slot of the new-cell pmf (eq 3.5: 100).
    pub pmf_slot: u32,
    /// Sample the coverage every this many steps (a coverage-over-time trace), if set.
    pub trace_every: Option<u32>,
    /// Own memory per agent or one for the team.
    pub memory: MemoryMode,
    /// Error models acting on the memory-based agents.
    pub errors: ErrorModels,
    pub params: StrategyParams,
}

impl RunConfig {
    pub fn new(team: Vec<Algorithm>) -> Self {
        Self {
            team,
            stop: StopRule::FirstVictim,
            max_steps: 1_000_000,
            battery: None,
            pmf_slot: 100,
            trace_every: None,
            memory: MemoryMode::Own,
            errors: ErrorModels::default(),
            params: StrategyParams::default(),
        }
    }

    /// The rules the metrics keep: when to stop and what to sample.
    pub fn rules(&self) -> RunRules {
        RunRules { stop: self.stop, max_steps: self.max_steps, pmf_slot: self.pmf_slot, trace_every: self.trace_every }
    }

    /// Rejects rules that cannot hold on any field.
    pub fn validate_rules(&self) -> Result<()> {
        self.rules().validate()?;
        if self.battery == Some(0) {
            return Err(Error::input("a battery needs at least 1 step"));
        }
        self.errors.validate()?;
        self.params.validate()
    }

    /// The memory grids a run keeps: one per agent whose strategy keeps a memory, one for the
    /// whole team under `memory: Shared`; none for a team that keeps none (BRW, ANT).
    pub fn memory_grids(&self) -> u64 {
        let keeping = self.team.iter().filter(|a| a.uses_memory()).count() as u64;
        if self.memory == MemoryMode::Shared { keeping.min(1) } else { keeping }
    }

    /// What the run's memories can come to hold on a field of `cells` cells, against
    /// [`crate::limits::MAX_MEMORY_CELLS`]: each grid at most the field, and at most what its
    /// agent senses — its 8-cell window and its own cell, 9 a step — in `max_steps` steps (a
    /// memory is backed only where it is written). The one bound every command checks,
    /// before a field is generated where it can be.
    pub fn check_memory(&self, cells: u64) -> Result<()> {
        let sensed = self.max_steps.saturating_add(1).saturating_mul(9);
        let held = cells.min(sensed);
        crate::limits::product("memory grids x cells they can hold:", &[self.memory_grids(), held], crate::limits::MAX_MEMORY_CELLS)
            .map(|_| ())
    }

    /// Rejects a configuration that cannot run on `field`.
    pub fn validate(&self, field: &FieldMap) -> Result<()> {
        self.validate_rules()?;
        self.check_memory(field.cell_count() as u64)?;
        if self.team.is_empty() {
            return Err(Error::input("a team needs at least 1 agent"));
        }
        if self.team.len() > crate::field::MAX_AGENTS {
            return Err(Error::input(format!("{} agents: at most {} per run", self.team.len(), crate::field::MAX_AGENTS)));
        }
        if self.memory == MemoryMode::Shared
            && let Some(a) = self.team.iter().find(|a| a.needs_own_memory())
        {
            return Err(Error::input(format!("{a} agents keep their own memories: use memory: Own")));
        }
        if let Some(k) = self.errors.kidnap
            && k.agent as usize >= self.team.len()
        {
            return Err(Error::input(format!("kidnap: agent {} is not in a team of {}", k.agent, self.team.len())));
        }
        let reachable = field.reachable_cells();
        if self.team.len() > reachable {
            return Err(Error::input(format!("{} agents but only {reachable} free cells reachable from the entrance", self.team.len())));
        }
        if field.victims().len() > crate::field::MAX_VICTIMS_PER_FIELD {
            return Err(Error::input(format!(
                "{} victims: at most {} per field",
                field.victims().len(),
                crate::field::MAX_VICTIMS_PER_FIELD
            )));
        }
        Ok(())
    }

    /// Gives each layer its part of the configuration.
    fn insert_into(self, world: &mut World) {
        world.insert_resource(self.rules());
        world.insert_resource(self.params.effectiveness());
        world.insert_resource(Boarding { agents: self.team.len(), battery: self.battery });
        world.insert_resource(self.memory);
        world.insert_resource(self.errors);
        let mut strategies = self.team.clone();
        strategies.sort_unstable();
        strategies.dedup();
        for a in strategies {
            a.strategy().configure(&self.params, world);
        }
        world.insert_resource(self.params);
        world.insert_resource(Team(self.team));
    }
}

/// Everything a run needs, headless: the same plugins drive the desktop app.
#[derive(Debug, Clone, Default)]
pub struct SimPlugin {
    /// Only these strategies' systems (a run's team); `None`: every strategy.
    pub algorithms: Option<Vec<Algorithm>>,
    /// Only these error models' systems; `None`: every one.
    pub errors: Option<ErrorModels>,
}

impl SimPlugin {
    /// The plugins a run needs, and no idle systems for strategies its team does not use or
    /// error models it does not apply: each costs the step its overhead.
    pub fn for_run(config: &RunConfig) -> Self {
        let mut algorithms = config.team.clone();
        algorithms.sort_unstable();
        algorithms.dedup();
        Self { algorithms: Some(algorithms), errors: Some(config.errors) }
    }
}

impl Plugin for SimPlugin {
    fn build(&self, app: &mut App) {
        let algorithms = self.algorithms.clone().unwrap_or_else(Algorithm::all);
        app.add_plugins((
            crate::schedule::SchedulePlugin,
            crate::field::FieldPlugin,
            crate::agent::AgentPlugin,
            crate::metrics::MetricsPlugin,
            crate::performance::PerformancePlugin,
        ));
        app.add_plugins(crate::mother::MotherPlugin { merging: algorithms.iter().any(|a| a.reports_to_mother()) });
        app.add_plugins(crate::strategy::StrategiesPlugin { algorithms: algorithms.clone() });
        if algorithms.iter().any(|a| a.uses_memory()) {
            app.add_plugins(crate::memory::MemoryPlugin { errors: self.errors });
        }
    }
}

/// A headless run: a world holding one field, and its two schedules.
pub struct Sim {
    world: World,
    step: Schedule,
    reset: Schedule,
}

impl Sim {
    /// Builds the world for `field` and `config` (validated) and resets it for `seed`.
    pub fn new(field: Arc<FieldMap>, config: RunConfig, seed: u64) -> Result<Self> {
        config.validate(&field)?;
        let mut app = App::empty();
        app.add_plugins(SimPlugin::for_run(&config));
        app.finish();
        app.cleanup();
        let mut world = std::mem::take(app.world_mut());
        config.insert_into(&mut world);
        spawn_field(&mut world, field);
        let mut schedules = world.remove_resource::<Schedules>().expect("the app has schedules");
        let mut take = |label| {
            let mut s = schedules.remove(label).expect("the plugins add both schedules");
            s.set_executor(SingleThreadedExecutor::new());
            s
        };
        let (step, reset) = (take(SimStep.intern()), take(SimReset.intern()));
        let mut sim = Self { world, step, reset };
        sim.reset(seed);
        Ok(sim)
    }

    /// Starts the run again from step 0 with a new seed, keeping the field's entities.
    pub fn reset(&mut self, seed: u64) {
        self.world.insert_resource(RunSeed(seed));
        self.reset.run(&mut self.world);
    }

    /// One time step; nothing happens once the run has stopped. (Whoever drives the step
    /// schedule decides whether it runs — the headless loop here, the app's play/pause —
    /// so no system has to check.)
    pub fn step(&mut self) {
        if self.stopped().is_none() {
            self.step.run(&mut self.world);
        }
    }

    /// Steps until the stop rule or the step cap ends the run.
    pub fn run(&mut self) -> RunOutcome {
        while self.stopped().is_none() {
            self.step.run(&mut self.world);
        }
        self.outcome()
    }

    pub fn stopped(&self) -> Option<StopReason> {
        self.world.resource::<RunClock>().stopped
    }

    pub fn steps(&self) -> u64 {
        self.world.resource::<RunClock>().step
    }

    /// The metrics of SPEC §8 for the run so far.
    pub fn outcome(&mut self) -> RunOutcome {
        RunOutcome::of(&mut self.world)
    }

    pub fn world(&self) -> &World {
        &self.world
    }

    pub fn world_mut(&mut self) -> &mut World {
        &mut self.world
    }
}

#[cfg(test)]
pub(crate) mod behaviour;
