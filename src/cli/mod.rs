//! Subcommands of the `usar` binary that live in their own files.

pub mod campaign;
pub mod maps;
