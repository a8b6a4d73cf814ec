//! Subcommands of the `usar` binary that live in their own files.

pub mod maps;
