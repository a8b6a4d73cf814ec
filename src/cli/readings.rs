//! `usar readings` and the `--reading NAME=VALUE` option of the commands that run or report
//! (SPEC §8a).

use crate::error::Result;
use crate::scenario::readings::{Choice, Choices, READINGS};
use serde_json::json;

/// `--reading NAME=VALUE`, repeatable.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct ReadingArgs {
    /// Run under this reading of the dissertation instead of the default, e.g.
    /// `--reading brw-turn=no-reversal` (repeatable; `usar readings` lists them).
    #[arg(long = "reading", value_name = "NAME=VALUE", value_parser = parse_choice)]
    pub readings: Vec<Choice>,
}

impl ReadingArgs {
    /// The picks, in order; one reading picked twice with two values is refused, not read as
    /// the last.
    pub fn choices(&self) -> Result<Choices> {
        let picks = Choices(self.readings.clone());
        if let Some((a, b)) = picks.conflict() {
            return Err(crate::error::Error::input(format!("--reading {a} and --reading {b}: one reading, two values")));
        }
        Ok(picks)
    }
}

fn parse_choice(s: &str) -> std::result::Result<Choice, String> {
    s.parse().map_err(|e: crate::error::Error| e.to_string())
}

/// Options of `usar readings`.
#[derive(clap::Args, Debug)]
pub struct ListArgs {
    /// Every reading as JSON: name, default, alternatives, sections, rationale, scenes, stage.
    #[arg(long)]
    pub json: bool,
}

/// `usar readings`: every reading, its default and its alternatives.
pub fn list(args: &ListArgs) -> Result<()> {
    if args.json {
        let all: Vec<_> = READINGS
            .iter()
            .map(|r| {
                json!({
                    "name": r.name,
                    "default": r.default_value(),
                    "alternatives": &r.values[1..],
                    "sections": r.sections,
                    "rationale": r.rationale,
                    "scenes": r.scenes,
                    "stage": r.stage,
                    "only_in": r.only_in,
                })
            })
            .collect();
        println!("{}", serde_json::to_string_pretty(&all).expect("JSON"));
        return Ok(());
    }
    for r in READINGS {
        println!("{} = {}  (alternatives: {})", r.name, r.default_value(), r.values[1..].join(", "));
        println!("    {}", r.sections);
        println!("    {}", r.rationale);
    }
    println!("\nSwitch one with --reading NAME=VALUE on sim, run, thesis, ablate, report and gui, or in a scenario's readings: {{...}}.");
    Ok(())
}
