//! usar's integration tests, one binary (a binary per file linked Bevy two dozen times: most of
//! the test command's time, issue 38). Each module is one capability's tests at the depth of
//! the CLI or the library's public API; `support` holds what several of them share.

mod animate;
mod brick_mortar;
mod campaigns;
mod cli;
mod custom_strategy;
mod defects;
mod explorers;
mod failed_runs;
mod fields;
mod fuzz;
mod gui;
mod gui_driven;
mod hostile;
mod integrity;
mod large;
mod layers;
mod maps;
mod performance;
mod readings;
mod report_docs;
mod run;
mod support;
mod teslisma;
