//! The bottom of the house: the step and reset schedules, their ordered system sets, and the
//! run's clock and seed. Every plugin adds its systems to these labels; the order of the sets
//! is configured here, in one place, and no system orders itself by another module's
//! function.

use bevy::ecs::schedule::ScheduleLabel;
use bevy::prelude::*;
use serde::{Deserialize, Serialize};

/// One time step of the simulation (36 s of robot time, §3.1.3).
#[derive(ScheduleLabel, Debug, Clone, PartialEq, Eq, Hash)]
pub struct SimStep;

/// Puts a run back at step 0 for the seed in [`RunSeed`]: the mother has every agent again.
#[derive(ScheduleLabel, Debug, Clone, PartialEq, Eq, Hash)]
pub struct SimReset;

/// The ordered parts of one step.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StepSet {
    /// Advance the step counter.
    Clock,
    /// Every agent reads its 8-cell window (§3.1.1); see [`SenseSet`].
    Sense,
    /// Every strategy picks each of its agents' next cell.
    Decide,
    /// Actuation noise turns some intended moves aside (the slip error model).
    Slip,
    /// Agents wanting the same cell: the lowest id wins, the others wait.
    Resolve,
    /// Winners move one cell; every active agent spends the step.
    Move,
    /// The mother receives reports and releases the next agent; see [`DispatchSet`].
    Dispatch,
    /// Arrivals, merges, memories and their errors; see [`RecordSet`].
    Record,
    /// Check the stop rule.
    Stop,
}

/// The order inside [`StepSet::Sense`].
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SenseSet {
    /// The window is read from the field.
    Window,
    /// Agents that localise correct their believed pose by it (EDAEA, §5.4.1).
    Localise,
    /// What is seen is written into memory around the believed pose.
    Memorise,
}

/// The order inside [`StepSet::Dispatch`].
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum DispatchSet {
    /// Agents hand their reports to the mother (TeSLiSMA's deliveries, §6.2.4).
    Deliver,
    /// The mother merges them and gives orders to agents she will send in again (§6.2.5).
    Orders,
    /// Agents take their orders.
    Obey,
    /// The mother releases the next agent into the entrance if it is empty.
    Release,
}

/// The order inside [`StepSet::Record`] (and [`ResetSet::Record`]).
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum RecordSet {
    /// Coverage, visits and discoveries at the true poses; every agent's step is scored.
    Arrivals,
    /// Teammates in radio range merge memories (TeSLiSMA's RF, §6.3.1).
    Merges,
    /// Arrivals and the strategies' marks are written into memories.
    Memory,
    /// The error models corrupt the memories (odometry, then kidnap; SPEC §5).
    Errors,
}

/// The ordered parts of a reset.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ResetSet {
    /// Forget the previous run: agents, visits, discoveries, counters; see [`ClearSet`].
    Clear,
    /// The mother takes the new team on board (the agents' entities are spawned); see
    /// [`BoardSet`].
    Board,
    /// Step 0: the mother releases the first agent.
    Start,
    /// Its arrival on the entrance is recorded.
    Record,
}

/// The order inside [`ResetSet::Clear`].
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ClearSet {
    /// What the next run reuses (allocations) is taken off the old agents.
    Keep,
    /// The old agents and the run's counters go.
    Forget,
}

/// The order inside [`ResetSet::Board`].
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BoardSet {
    /// The mother spawns her team's agents.
    Spawn,
    /// Each agent gets its strategy's components, and memory-based ones their memory slot.
    Equip,
    /// Run-wide state sized to the team: memories, the mother's map, the kidnap plan.
    Prepare,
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

/// The schedules' ordered sets, and the clock.
pub struct SchedulePlugin;

impl Plugin for SchedulePlugin {
    fn build(&self, app: &mut App) {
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
        app.configure_sets(SimStep, (SenseSet::Window, SenseSet::Localise, SenseSet::Memorise).chain().in_set(StepSet::Sense));
        app.configure_sets(
            SimStep,
            (DispatchSet::Deliver, DispatchSet::Orders, DispatchSet::Obey, DispatchSet::Release).chain().in_set(StepSet::Dispatch),
        );
        let record = || (RecordSet::Arrivals, RecordSet::Merges, RecordSet::Memory, RecordSet::Errors).chain();
        app.configure_sets(SimStep, record().in_set(StepSet::Record));
        app.configure_sets(SimReset, record().in_set(ResetSet::Record));
        app.configure_sets(SimReset, (ResetSet::Clear, ResetSet::Board, ResetSet::Start, ResetSet::Record).chain());
        app.configure_sets(SimReset, (ClearSet::Keep, ClearSet::Forget).chain().in_set(ResetSet::Clear));
        app.configure_sets(SimReset, (BoardSet::Spawn, BoardSet::Equip, BoardSet::Prepare).chain().in_set(ResetSet::Board));
        app.add_systems(SimStep, tick.in_set(StepSet::Clock));
        app.add_systems(SimReset, clear_clock.in_set(ClearSet::Forget));
    }
}
