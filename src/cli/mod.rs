//! Subcommands of the `usar` binary that live in their own files.

pub mod ablate;
pub mod animate;
pub mod bench;
pub mod campaign;
pub mod maps;
pub mod readings;
pub mod sim;
