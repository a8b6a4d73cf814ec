//! `usar import` and `usar export`: maps from elsewhere in, fields out (SPEC §3, §10).

use std::path::PathBuf;

use crate::error::{Error, Result};
use crate::field::import::{ImportOptions, VictimSource};
use crate::field::{FieldMap, files, stage};

/// Options of `usar import`.
#[derive(clap::Args, Debug)]
pub struct ImportArgs {
    /// The map: MovingAI .map, ROS map_server .yaml (with its PGM/PNG), PNG, or a usar .ron.
    pub map: PathBuf,
    /// The field file to write (.ron, .png, .map or .yaml).
    #[arg(long)]
    pub out: PathBuf,
    /// Side of a field cell in metres (robot-sized cells).
    #[arg(long, default_value_t = 0.1, value_parser = super::parse_positive)]
    pub cell_size: f64,
    /// Side of a map cell in metres, for formats that do not say (.map, PNG); ROS maps carry theirs.
    #[arg(long, value_parser = super::parse_positive)]
    pub resolution: Option<f64>,
    /// Crop the map first: X,Y,W,H in map cells, Y from the south edge.
    #[arg(long, value_parser = parse_ints::<4>)]
    pub crop: Option<[i64; 4]>,
    /// The entrance X,Y (default: the free cell nearest the south-west corner).
    #[arg(long, value_parser = parse_ints::<2>)]
    pub entrance: Option<[i64; 2]>,
    /// Place this many 2x2 victims on rubble next to reachable pathways.
    #[arg(long, conflicts_with = "victim")]
    pub victims: Option<u32>,
    /// Seed of the victims' placement.
    #[arg(long, default_value_t = 0)]
    pub victim_seed: u64,
    /// A victim's south-west cell X,Y; repeat for more.
    #[arg(long, value_parser = parse_ints::<2>)]
    pub victim: Vec<[i64; 2]>,
}

impl ImportArgs {
    pub fn options(&self) -> ImportOptions {
        let victims = match (self.victims, self.victim.is_empty()) {
            (Some(count), _) => VictimSource::Random { count, seed: self.victim_seed },
            (None, false) => VictimSource::At(self.victim.iter().map(|v| (v[0] as i32, v[1] as i32)).collect()),
            (None, true) => VictimSource::Keep,
        };
        ImportOptions {
            cell_size: self.cell_size,
            resolution: self.resolution,
            crop: self.crop.map(|c| (c[0] as u32, c[1] as u32, c[2] as u32, c[3] as u32)),
            entrance: self.entrance.map(|e| (e[0] as i32, e[1] as i32)),
            victims,
        }
    }
}

/// `usar import`: reads, converts, reports what was left out, writes.
pub fn import(args: &ImportArgs) -> Result<()> {
    files::FieldFormat::of_path(&args.out)?;
    let field = files::import(&args.map, &args.options())?;
    files::save(&field, &args.out)?;
    println!("{} -> {}: {}", args.map.display(), args.out.display(), describe(&field));
    Ok(())
}

/// Options of `usar export`.
#[derive(clap::Args, Debug)]
pub struct ExportArgs {
    /// A field file (.ron, .png, .map, .yaml).
    pub field: PathBuf,
    /// png, map, ros (map_server YAML + PGM) or stage (Player/Stage .world + bitmap).
    #[arg(long)]
    pub format: String,
    /// The file to write; its image (ROS, Stage) goes beside it.
    #[arg(long)]
    pub out: PathBuf,
    /// Stage: robots to place at the entrance, queued for the mother's release (1 to 1024,
    /// a team's limit).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=crate::limits::MAX_AGENTS as i64))]
    pub agents: u32,
}

/// `usar export`: one field in the format asked for.
pub fn export(args: &ExportArgs) -> Result<()> {
    let wanted = match args.format.as_str() {
        "png" => "png",
        "map" => "map",
        "ros" => "yaml",
        "stage" => "world",
        other => return Err(Error::input(format!("unknown export format '{other}' (png, map, ros, stage)"))),
    };
    let ext = args.out.extension().and_then(|e| e.to_str()).unwrap_or("");
    if !(ext == wanted || (wanted == "yaml" && ext == "yml")) {
        return Err(Error::input(format!("--format {} writes a .{wanted} file, not '{}'", args.format, args.out.display())));
    }
    let field = files::load(&args.field)?;
    match args.format.as_str() {
        "stage" => stage::write(&field, &args.out, args.agents)?,
        _ => files::save(&field, &args.out)?,
    }
    println!("{} -> {}: {}", args.field.display(), args.out.display(), describe(&field));
    Ok(())
}

fn describe(field: &FieldMap) -> String {
    let (free, reachable) = (field.free_cells(), field.reachable_cells());
    let left_out = if free > reachable {
        format!(" ({} free cells unreachable from the entrance, left out of coverage)", free - reachable)
    } else {
        String::new()
    };
    format!(
        "{}x{} cells, {free} free, {reachable} reachable{left_out}, {} victims, entrance ({}, {})",
        field.width(),
        field.height(),
        field.victims().len(),
        field.entrance().x,
        field.entrance().y
    )
}

fn parse_ints<const N: usize>(s: &str) -> std::result::Result<[i64; N], String> {
    let parts: Vec<i64> = s
        .split(',')
        .map(|v| v.trim().parse::<i64>())
        .collect::<std::result::Result<_, _>>()
        .map_err(|_| format!("'{s}' is not {N} whole numbers separated by commas"))?;
    let n = parts.len();
    let array: [i64; N] = parts.try_into().map_err(|_| format!("'{s}': {n} numbers, {N} expected"))?;
    if array.iter().any(|&v| v < 0) {
        return Err(format!("'{s}': cells are counted from 0"));
    }
    // So that every later cast to a cell coordinate is exact, never a wrap.
    if let Some(v) = array.iter().find(|&&v| v > i32::MAX as i64) {
        return Err(format!("'{s}': {v} is out of range (at most {})", i32::MAX));
    }
    Ok(array)
}
