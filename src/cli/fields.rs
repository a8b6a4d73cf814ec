//! `usar generate` and `usar fd`: a search field made by Brownian walks (Alg 1), and its
//! complexity measured (§3.2).

use std::path::PathBuf;

use serde_json::json;

use super::{parse_band, parse_generator_stop, parse_size};
use crate::error::Result;
use crate::field::{Complexity, FieldMap, GeneratorParams, GeneratorStop, files, generate as generate_field};

/// Options of `usar generate`.
#[derive(clap::Args, Debug)]
pub struct GenerateArgs {
    /// Field size, e.g. 33x33.
    #[arg(long, value_parser = parse_size)]
    size: (u32, u32),
    /// Trapped victims (2x2 each); at most 3 for 33x33, 4 for 50x50, 7 for 100x100.
    #[arg(long, default_value_t = 1)]
    victims: u32,
    /// Generator agents walking from the entrance.
    #[arg(long, default_value_t = 1)]
    generators: u32,
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Keep only fields with FDP (FracLac convention) in LO..HI, e.g. 2.45..2.75.
    #[arg(long, value_parser = parse_band)]
    fdp_band: Option<(f64, f64)>,
    /// When the generators stop digging: all-victims (every victim seen) or first-victim (literal Alg 1).
    #[arg(long, default_value = "all-victims", value_parser = parse_generator_stop)]
    stop: GeneratorStop,
    /// Output file: .ron, .png or .map.
    #[arg(long)]
    out: PathBuf,
    /// Print the field's figures as JSON.
    #[arg(long)]
    json: bool,
}

/// Options of `usar fd`.
#[derive(clap::Args, Debug)]
pub struct FdArgs {
    /// A field file: .ron, .png or .map.
    field: PathBuf,
    #[arg(long)]
    json: bool,
}

/// `usar generate`.
pub fn generate(args: &GenerateArgs) -> Result<()> {
    let GenerateArgs { size, victims, generators, seed, fdp_band, stop, ref out, json } = *args;
    let params = GeneratorParams { victims, generators, stop, fdp_band, ..GeneratorParams::new(size.0, size.1) };
    files::FieldFormat::of_path(out)?;
    let generated = generate_field(&params, seed)?;
    files::save(&generated.field, out)?;
    if json {
        let summary = json!({
            "width": size.0, "height": size.1,
            "free_cells": generated.field.free_cells(),
            "victims": victims_json(&generated.field),
            "fdp": generated.complexity.fdp, "fdo": generated.complexity.fdo,
            "seed": seed,
        });
        println!("{summary}");
    } else {
        println!(
            "wrote {}: {}x{}, {} free cells, {} victims, FDP {:.3}, FDO {:.3} (generator attempts: {})",
            out.display(),
            size.0,
            size.1,
            generated.field.free_cells(),
            victims,
            generated.complexity.fdp,
            generated.complexity.fdo,
            generated.attempts
        );
    }
    Ok(())
}

/// `usar fd`.
pub fn fd(args: &FdArgs) -> Result<()> {
    let map = files::load(&args.field)?;
    let c = Complexity::of(&map);
    if args.json {
        println!("{}", json!({"fdp": c.fdp, "fdo": c.fdo, "fdp_2d": c.fdp_2d, "fdo_2d": c.fdo_2d}));
    } else {
        println!("FDP {:.4} (2D {:.4})  FDO {:.4} (2D {:.4})", c.fdp, c.fdp_2d, c.fdo, c.fdo_2d);
    }
    Ok(())
}

/// The victims' south-west cells, as `[[x, y], …]` (SPEC §10).
pub(super) fn victims_json(map: &FieldMap) -> serde_json::Value {
    json!(map.victims().iter().map(|v| [v.x, v.y]).collect::<Vec<_>>())
}
