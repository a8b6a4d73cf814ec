//! `usar sim`, and the options that set up one run — its field, team, error models, stop
//! and readings — that it shares with `usar animate`.

use std::path::PathBuf;

use serde_json::json;
use std::sync::Arc;

use crate::error::{Error, Result};
use crate::field::Complexity;
use crate::field::{FieldMap, GeneratorParams, files, generate};
use crate::memory::{Kidnap, MemoryMode, Odometry};
use crate::metrics::{RunOutcome, strategy_columns};
use crate::rng::{derive_seed, stream};
use crate::scenario::{RunSpec, Team};
use crate::strategy::Algorithm;
use crate::{RunConfig, Sim, StopRule};

use super::{parse_algorithm, parse_size, parse_stop};

/// Options of `usar sim`.
#[derive(clap::Args, Debug)]
pub struct SimArgs {
    #[command(flatten)]
    setup: SimSetup,
    /// Sample coverage every N steps into `coverage_trace` (JSON).
    #[arg(long)]
    trace_every: Option<u32>,
    /// After the run, write the team's memories, merged, as a ROS map_server map (.yaml + .pgm).
    #[arg(long, value_name = "YAML")]
    memory_map: Option<PathBuf>,
    #[arg(long)]
    json: bool,
}

/// One run: a field file or a generated field, a team, its error models, stop and readings.
#[derive(clap::Args, Debug)]
pub struct SimSetup {
    /// A field file (.ron, .png, .map); otherwise one is generated with --size.
    #[arg(long, conflicts_with = "size")]
    pub field: Option<PathBuf>,
    /// Generate a field of this size (e.g. 33x33) from the seed.
    #[arg(long, value_parser = parse_size)]
    pub size: Option<(u32, u32)>,
    /// Victims of the generated field (default 1; a field file brings its own).
    #[arg(long)]
    pub victims: Option<u32>,
    /// Generator agents of the generated field (default 1).
    #[arg(long)]
    pub generators: Option<u32>,
    /// Exploration strategy.
    #[arg(long, default_value = "brw", value_parser = parse_algorithm)]
    pub algorithm: Algorithm,
    #[arg(long, default_value_t = 3)]
    pub agents: u32,
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// first-victim, all-victims, coverage[=F], team-done or max-steps.
    #[arg(long, default_value = "first-victim", value_parser = parse_stop)]
    pub stop: StopRule,
    #[arg(long, default_value_t = 1_000_000)]
    pub max_steps: u64,
    /// Step budget per agent (battery).
    #[arg(long)]
    pub battery: Option<u32>,
    #[command(flatten)]
    pub memory: MemoryArgs,
    #[command(flatten)]
    pub readings: super::readings::ReadingArgs,
}

/// Memory and error-model options (SPEC §5); they act on memory-based strategies.
#[derive(clap::Args, Debug)]
pub struct MemoryArgs {
    /// Periodic odometry error: every N steps a random frontier cell is recorded as visited
    /// (§5.4.4; 15 is the dissertation's "6.6 %").
    #[arg(long, value_name = "EVERY")]
    odometry: Option<u32>,
    /// Actuation slip: probability of deviating to each side of an intended move (§5.4: 0.15).
    #[arg(long, value_name = "P")]
    slip: Option<f64>,
    /// Kidnap agent 0 at this step: it loses its last 10 records (§5.7).
    #[arg(long, value_name = "STEP")]
    kidnap: Option<u64>,
    /// One memory shared by the team instead of one per agent.
    #[arg(long)]
    shared_memory: bool,
    /// Moves of ANT, Oracle, Frontier and the walk home: 4 or 8.
    #[arg(long, default_value_t = 8)]
    neighbourhood: u8,
}

/// A run set up: its field, the spec it runs under, its team and the world's configuration.
pub struct Setup {
    pub map: Arc<FieldMap>,
    pub spec: RunSpec,
    pub team: Team,
    pub config: RunConfig,
}

impl SimSetup {
    /// Loads or generates the field and checks the run's options; `command` names the
    /// command in messages about readings, `trace_every` samples coverage into the outcome.
    pub fn build(&self, command: &str, trace_every: Option<u32>) -> Result<Setup> {
        if self.field.is_some() && (self.victims.is_some() || self.generators.is_some()) {
            return Err(Error::input("--victims and --generators shape a generated field (--size); a field file brings its own"));
        }
        let mut spec = RunSpec { stop: self.stop, max_steps: self.max_steps, battery: self.battery, trace_every, ..RunSpec::default() };
        let m = &self.memory;
        spec.odometry = m.odometry.map(|every| Odometry::Periodic { every });
        spec.slip = m.slip;
        spec.kidnap = m.kidnap.map(|step| Kidnap { step, agent: 0, records: 10, draw: None });
        spec.memory = if m.shared_memory { MemoryMode::Shared } else { MemoryMode::Own };
        spec.params.neighbourhood = m.neighbourhood;
        self.readings.choices()?.check(command)?;
        self.readings.choices()?.apply(command, &mut spec);
        spec.validate()?;
        let team = Team { algorithm: self.algorithm, agents: self.agents, name: None };
        crate::limits::at_most("--agents", self.agents as u64, crate::limits::MAX_AGENTS)?;
        let config = spec.run_config(&team);
        // The team's memories against a generated field's size before generating it.
        let map = match (&self.field, self.size) {
            (Some(path), _) => files::load(path)?,
            (None, Some((w, h))) => {
                config.check_memory(w as u64 * h as u64)?;
                let (victims, generators) = (self.victims.unwrap_or(1), self.generators.unwrap_or(1));
                let params = GeneratorParams { victims, generators, ..GeneratorParams::new(w, h) };
                generate(&params, derive_seed(self.seed, &[stream::FIELD]))?.field
            }
            (None, None) => return Err(Error::input("a field is needed: --field FILE or --size WxH")),
        };
        config.check_memory(map.cell_count() as u64)?;
        Ok(Setup { map: Arc::new(map), spec, team, config })
    }
}

/// `usar sim`.
pub fn sim(args: &SimArgs) -> Result<()> {
    let Setup { map, spec, team, config } = args.setup.build("sim", args.trace_every)?;
    let (algorithm, agents, seed) = (team.algorithm, team.agents, args.setup.seed);
    let complexity = Complexity::of_with(&map, spec.readings.edge_boxes);
    if let Some(path) = &args.memory_map
        && files::FieldFormat::of_path(path)? != files::FieldFormat::Ros
    {
        return Err(Error::input(format!("--memory-map {}: a ROS map is a .yaml file", path.display())));
    }
    let mut sim = Sim::new(map.clone(), config, seed)?;
    let outcome = sim.run();
    if let Some(path) = &args.memory_map {
        // The team's merged memory: the mother's eq 6.6 map (§6.2.5).
        crate::mother::team_map(sim.world()).ok_or_else(|| Error::input("this team keeps no memory"))?.write_ros(path)?;
    }
    if args.json {
        let mut out = sim_json(&map, complexity, algorithm, agents, seed, &outcome);
        out["readings"] = json!(crate::scenario::readings::record("sim", &spec));
        println!("{out}");
    } else {
        print_outcome(&map, complexity, algorithm, agents, seed, &outcome);
    }
    Ok(())
}

fn sim_json(map: &FieldMap, c: Complexity, algorithm: Algorithm, agents: u32, seed: u64, o: &RunOutcome) -> serde_json::Value {
    let mut out = serde_json::Map::new();
    out.insert(
        "field".into(),
        json!({
            "width": map.width(), "height": map.height(), "free_cells": map.free_cells(),
            "victims": super::fields::victims_json(map), "fdp": c.fdp, "fdo": c.fdo,
        }),
    );
    out.insert("algorithm".into(), json!(algorithm.name()));
    out.insert("agents".into(), json!(agents));
    out.insert("seed".into(), json!(seed));
    o.place_json(&mut out, &strategy_columns([algorithm]));
    let trace = o.coverage_trace.iter().map(|&(step, cells)| json!({"step": step, "covered_cells": cells})).collect::<Vec<_>>();
    out.insert("coverage_trace".into(), json!(trace));
    serde_json::Value::Object(out)
}

fn print_outcome(map: &FieldMap, c: Complexity, algorithm: Algorithm, agents: u32, seed: u64, o: &RunOutcome) {
    let step = |s: Option<u64>| s.map_or("-".to_string(), |s| format!("{s} ({:.2} h)", s as f64 * 36.0 / 3600.0));
    println!(
        "field {}x{}: {} reachable cells, {} victims, FDP {:.3}, FDO {:.3}",
        map.width(),
        map.height(),
        o.reachable_cells,
        map.victims().len(),
        c.fdp,
        c.fdo
    );
    println!("{algorithm} x{agents}, seed {seed}: stopped at step {} by {}", step(Some(o.steps)), o.stop_reason.map_or("-", |r| r.name()));
    println!("first victim found at step {}", step(o.first_discovery_step));
    println!(
        "coverage {:.1} % ({} of {} cells, {:.2} m²); p_EA {:.2} %, Q_EE {:.2} %, R_SC {} m²/h",
        100.0 * o.coverage,
        o.covered_cells,
        o.reachable_cells,
        o.area_m2,
        o.p_ea,
        o.q_ee,
        o.r_sc_m2_per_hour.map_or("-".into(), |r| format!("{r:.3}"))
    );
    for c in strategy_columns([algorithm]) {
        println!("{}: {} ({})", c.name, o.column(c.name).map_or("-".into(), |v| v.to_string()), c.doc);
    }
}
