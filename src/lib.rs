//! usar — a simulator and experiment tool for teams of small search-and-rescue robots in
//! collapsed buildings, after P. Saeedi, *Self-Organised Multi Agent System for Search and
//! Rescue Operations* (UCL, 2010). Section, equation and algorithm numbers in the docs point
//! into that dissertation.

pub mod agent;
pub mod brownian;
pub mod campaign;
pub mod error;
pub mod field;
pub mod metrics;
pub mod mother;
pub mod rng;
pub mod scenario;
pub mod sim;
pub mod stats;
pub mod strategy;

use bevy::prelude::*;

pub use error::{Error, Result};
pub use sim::{RunConfig, Sim, StopRule};

/// Everything a run needs, headless: the same plugins drive the desktop app.
pub struct SimPlugin;

impl Plugin for SimPlugin {
    fn build(&self, app: &mut App) {
        app.add_plugins((sim::plugin, field::plugin, agent::plugin, mother::plugin, strategy::plugin, metrics::plugin));
    }
}
