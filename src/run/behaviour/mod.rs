//! The strategies' behaviours over whole runs: tests that step a [`crate::Sim`], and so sit
//! at the run's layer, above the strategies they watch (`tests/it/layers.rs` checks test code
//! as it checks the rest).

mod daea;
mod edaea;
pub(crate) mod teslisma;
