//! usar — a simulator and experiment tool for teams of small search-and-rescue robots in
//! collapsed buildings, after P. Saeedi, *Self-Organised Multi Agent System for Search and
//! Rescue Operations* (UCL, 2010). Section, equation and algorithm numbers in the docs point
//! into that dissertation.

pub mod agent;
pub mod brownian;
pub mod campaign;
pub mod error;
pub mod field;
#[cfg(feature = "gui")]
pub mod gui;
pub mod memory;
pub mod metrics;
pub mod mother;
pub mod performance;
pub mod report;
pub mod rng;
pub mod scenario;
pub mod sim;
pub mod stats;
pub mod strategy;

use bevy::prelude::*;

pub use error::{Error, Result};
pub use sim::{RunConfig, Sim, StopRule};

/// Everything a run needs, headless: the same plugins drive the desktop app.
#[derive(Debug, Clone, Default)]
pub struct SimPlugin {
    /// Only these strategies' systems (a run's team); `None`: every strategy.
    pub algorithms: Option<Vec<strategy::Algorithm>>,
    /// Only these error models' systems; `None`: every one.
    pub errors: Option<memory::ErrorModels>,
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
        app.add_plugins((sim::plugin, field::plugin, agent::plugin, metrics::plugin, performance::plugin));
        let algorithms = self.algorithms.as_deref();
        mother::plugin(app, algorithms.is_none_or(|list| list.contains(&strategy::Algorithm::Teslisma)));
        strategy::plugin(app, algorithms);
        if algorithms.is_none_or(|list| list.iter().any(|a| a.uses_memory())) {
            memory::plugin(app, self.errors.as_ref());
        }
    }
}
