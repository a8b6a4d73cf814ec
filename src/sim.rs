//! A run: one Bevy [`World`] with the step and reset schedules every plugin adds to, built,
//! stepped and inspected through [`Sim`] (headless) or driven by the desktop app.

use std::sync::Arc;

use bevy::ecs::schedule::{ScheduleLabel, SingleThreadedExecutor};
use bevy::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::field::{FieldMap, spawn_field};
use crate::memory::{ErrorModels, MemoryMode};
use crate::metrics::RunOutcome;
use crate::strategy::{Algorithm, StrategyParams};

/// One time step of the simulation (36 s of robot time, §3.1.3).
#[derive(ScheduleLabel, Debug, Clone, PartialEq, Eq, Hash)]
pub struct SimStep;

/// Puts a run back at step 0 for the seed in [`RunSeed`]: the mother has every agent again.
#[derive(ScheduleLabel, Debug, Clone, PartialEq, Eq, Hash)]
pub struct SimReset;

/// The ordered parts of one step, chained once in the sim plugin.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StepSet {
    /// Advance the step counter.
    Clock,
    /// Every agent reads its 8-cell window (§3.1.1).
    Sense,
    /// Every strategy picks each of its agents' next cell.
    Decide,
    /// Actuation noise turns some intended moves aside (the slip error model).
    Slip,
    /// Agents wanting the same cell: the lowest id wins, the others wait.
    Resolve,
    /// Winners move one cell; every active agent spends the step.
    Move,
    /// The mother releases the next agent into the entrance if it is empty.
    Dispatch,
    /// Arrivals: coverage, visits, victim discoveries, traces.
    Record,
    /// Check the stop rule.
    Stop,
}

/// The ordered parts of a reset.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ResetSet {
    /// Forget the previous run: agents, visits, discoveries, counters.
    Clear,
    /// The mother takes the new team on board (the agents' entities are spawned).
    Board,
    /// Step 0: the mother releases the first agent.
    Start,
    /// Its arrival on the entrance is recorded.
    Record,
}

/// When a run ends (SPEC §10 `--stop`); `max_steps` always applies as well, and so does a
/// team that has nothing left to do (every agent released and finished or docked).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub enum StopRule {
    /// The first victim is discovered.
    #[default]
    FirstVictim,
    /// Every victim is discovered.
    AllVictims,
    /// This fraction of the reachable free cells has been stood on.
    Coverage(f64),
    /// Every agent has been released and is finished (battery spent, strategy done) or docked.
    TeamDone,
    /// Only the step cap (and a team with nothing left to do): for fixed workloads.
    MaxSteps,
}

impl StopRule {
    /// Parses the CLI form: `first-victim`, `all-victims`, `coverage[=F]`, `team-done`, `max-steps`.
    pub fn parse(s: &str) -> Result<Self> {
        let bad = || Error::input(format!("unknown stop rule '{s}' (first-victim, all-victims, coverage[=F], team-done, max-steps)"));
        Ok(match s {
            "first-victim" => Self::FirstVictim,
            "all-victims" => Self::AllVictims,
            "coverage" => Self::Coverage(1.0),
            "team-done" => Self::TeamDone,
            "max-steps" => Self::MaxSteps,
            _ => match s.strip_prefix("coverage=") {
                Some(f) => Self::Coverage(f.parse().map_err(|_| bad())?),
                None => return Err(bad()),
            },
        })
    }

    pub fn validate(&self) -> Result<()> {
        match *self {
            Self::Coverage(f) if !(f > 0.0 && f <= 1.0) => {
                Err(Error::input(format!("coverage stop fraction {f} must be in (0, 1]")))
            }
            _ => Ok(()),
        }
    }
}

/// Why a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StopReason {
    FirstVictim,
    AllVictims,
    Coverage,
    TeamDone,
    MaxSteps,
}

impl StopReason {
    pub fn name(&self) -> &'static str {
        match self {
            Self::FirstVictim => "first-victim",
            Self::AllVictims => "all-victims",
            Self::Coverage => "coverage",
            Self::TeamDone => "team-done",
            Self::MaxSteps => "max-steps",
        }
    }
}

/// Run-wide parameters: the team in release order and the rules of the run.
#[derive(Resource, Debug, Clone, PartialEq)]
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

    /// Rejects rules that cannot hold on any field.
    pub fn validate_rules(&self) -> Result<()> {
        self.stop.validate()?;
        if self.max_steps == 0 {
            return Err(Error::input("max_steps must be at least 1"));
        }
        if self.pmf_slot == 0 {
            return Err(Error::input("pmf_slot must be at least 1"));
        }
        if self.trace_every == Some(0) {
            return Err(Error::input("trace_every must be at least 1"));
        }
        if self.battery == Some(0) {
            return Err(Error::input("a battery needs at least 1 step"));
        }
        self.errors.validate()?;
        self.params.validate()
    }

    /// Rejects a configuration that cannot run on `field`.
    pub fn validate(&self, field: &FieldMap) -> Result<()> {
        self.validate_rules()?;
        if self.team.is_empty() {
            return Err(Error::input("a team needs at least 1 agent"));
        }
        if self.team.len() > crate::field::MAX_AGENTS {
            return Err(Error::input(format!("{} agents: at most {} per run", self.team.len(), crate::field::MAX_AGENTS)));
        }
        if self.memory == MemoryMode::Shared && self.team.contains(&Algorithm::Teslisma) {
            return Err(Error::input("TeSLiSMA agents keep their own local memories (§6.2.3): use memory: Own"));
        }
        if let Some(k) = self.errors.kidnap
            && k.agent as usize >= self.team.len()
        {
            return Err(Error::input(format!("kidnap: agent {} is not in a team of {}", k.agent, self.team.len())));
        }
        let reachable = field.reachable_cells();
        if self.team.len() > reachable {
            return Err(Error::input(format!(
                "{} agents but only {reachable} free cells reachable from the entrance",
                self.team.len()
            )));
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
}

/// The seed of the current run; every agent's stream derives from it.
#[derive(Resource, Debug, Clone, Copy, Default)]
pub struct RunSeed(pub u64);

/// The run's clock: steps completed, and whether (and why) the run has ended.
#[derive(Resource, Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct RunClock {
    pub step: u64,
    pub stopped: Option<StopReason>,
}

fn tick(mut clock: ResMut<RunClock>) {
    clock.step += 1;
}

fn clear_clock(mut clock: ResMut<RunClock>) {
    *clock = RunClock::default();
}

/// The schedules, their ordered sets, and the clock.
pub(super) fn plugin(app: &mut App) {
    app.init_resource::<RunSeed>().init_resource::<RunClock>();
    app.configure_sets(
        SimStep,
        (
            StepSet::Clock,
            StepSet::Sense,
            StepSet::Decide,
            StepSet::Slip,
            StepSet::Resolve,
            StepSet::Move,
            StepSet::Dispatch,
            StepSet::Record,
            StepSet::Stop,
        )
            .chain(),
    );
    app.configure_sets(SimReset, (ResetSet::Clear, ResetSet::Board, ResetSet::Start, ResetSet::Record).chain());
    app.add_systems(SimStep, tick.in_set(StepSet::Clock));
    app.add_systems(SimReset, clear_clock.in_set(ResetSet::Clear));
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
        app.add_plugins(crate::SimPlugin::for_run(&config));
        app.insert_resource(config);
        app.finish();
        app.cleanup();
        let mut world = std::mem::take(app.world_mut());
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
