//! usar — a simulator and experiment tool for teams of small search-and-rescue robots in
//! collapsed buildings, after P. Saeedi, *Self-Organised Multi Agent System for Search and
//! Rescue Operations* (UCL, 2010). Section, equation and algorithm numbers in the docs point
//! into that dissertation.
//!
//! The modules are layers, each importing only from the ones below it (README, Layout;
//! `tests/it/layers.rs` checks it): `error`, `limits`, `rng`, `stats`, `brownian`, `canvas` → `schedule` → `field`
//! → `performance` → `agent` → `memory` → `mother` → `strategy` → `metrics` → `run` →
//! `scenario` → `campaign` → `report` → `gui` → `cli`.

pub mod agent;
pub mod brownian;
pub mod campaign;
pub mod canvas;
pub mod cli;
pub mod error;
pub mod field;
#[cfg(feature = "gui")]
pub mod gui;
pub mod limits;
pub mod memory;
pub mod metrics;
pub mod mother;
pub mod performance;
pub mod picture;
pub mod report;
pub mod rng;
pub mod run;
pub mod scenario;
pub mod schedule;
pub mod stats;
pub mod strategy;

pub use error::{Error, Result};
pub use metrics::StopRule;
pub use run::{RunConfig, Sim, SimPlugin};
