//! The columns of a run's outcome, listed once: `runs.csv` writes them in this order, `usar sim
//! --json` places each under its key (SPEC §10), and `summary.csv`, the summary table and the
//! report summarise the [`MEASURES`]. The strategies' own columns
//! ([`crate::strategy::OutcomeColumn`]) follow the built-in ones in every output.

use serde_json::{Value, json};

use super::RunOutcome;
use crate::strategy::{Algorithm, OutcomeColumn};

/// One value of an outcome, as every output writes it.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    Count(Option<u64>),
    Number(Option<f64>),
    Text(Option<&'static str>),
    /// A list, `;`-joined in CSV (an empty entry where a value is missing).
    Counts(Vec<Option<u64>>),
    Numbers(Vec<f64>),
}

impl Cell {
    /// As `runs.csv` writes it: empty where there is no value.
    pub fn csv(&self) -> String {
        fn opt<T: ToString>(v: &Option<T>) -> String {
            v.as_ref().map_or(String::new(), T::to_string)
        }
        match self {
            Self::Count(v) => opt(v),
            Self::Number(v) => opt(v),
            Self::Text(v) => v.unwrap_or_default().to_string(),
            Self::Counts(vs) => vs.iter().map(opt).collect::<Vec<_>>().join(";"),
            Self::Numbers(vs) => vs.iter().map(f64::to_string).collect::<Vec<_>>().join(";"),
        }
    }

    /// As `--json` writes it: `null` where there is no value.
    pub fn json(&self) -> Value {
        match self {
            Self::Count(v) => json!(v),
            Self::Number(v) => json!(v),
            Self::Text(v) => json!(v),
            Self::Counts(vs) => json!(vs),
            Self::Numbers(vs) => json!(vs),
        }
    }

    fn is_missing(&self) -> bool {
        matches!(self, Self::Count(None) | Self::Number(None) | Self::Text(None))
    }
}

/// Where a column goes in `usar sim --json`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Json {
    /// A key of the object.
    Key(&'static str),
    /// A key of an object under a key, always present (`coverage_steps: {"50": …}`).
    In(&'static str, &'static str),
    /// A key of an object under a key that is `null` when every value in it is missing
    /// (`frontier_reach: {"episodes", "reached"}` or `null`).
    InOrNull(&'static str, &'static str),
    /// Not in the JSON (it is derived from what is).
    Absent,
}

/// A column of `runs.csv`: its header, its place in the JSON, and its value.
pub struct Column {
    pub name: &'static str,
    pub json: Json,
    pub cell: fn(&RunOutcome) -> Cell,
}

const fn column(name: &'static str, json: Json, cell: fn(&RunOutcome) -> Cell) -> Column {
    Column { name, json, cell }
}

fn counts(xs: &[u32]) -> Cell {
    Cell::Counts(xs.iter().map(|&x| Some(x as u64)).collect())
}

/// The first step at `fraction` coverage.
fn milestone(o: &RunOutcome, fraction: f64) -> Cell {
    Cell::Count(o.reached(fraction))
}

/// Every built-in column, in `runs.csv`'s order (after the run's key, team and seed).
pub const COLUMNS: [Column; 31] = {
    use Cell::*;
    use Json::*;
    [
        column("steps", Key("steps"), |o| Count(Some(o.steps))),
        column("stop_reason", Key("stop_reason"), |o| Text(o.stop_reason.map(|r| r.name()))),
        column("first_discovery_step", Key("first_discovery_step"), |o| Count(o.first_discovery_step)),
        column("victim_discovery_steps", Key("victim_discovery_steps"), |o| Counts(o.victim_discovery_steps.clone())),
        column("covered_cells", Absent, |o| Count(Some(o.covered_cells as u64))),
        column("reachable_cells", In("field", "reachable_cells"), |o| Count(Some(o.reachable_cells as u64))),
        column("coverage", Key("coverage"), |o| Number(Some(o.coverage))),
        column("coverage_50", In("coverage_steps", "50"), |o| milestone(o, 0.5)),
        column("coverage_60", In("coverage_steps", "60"), |o| milestone(o, 0.6)),
        column("coverage_90", In("coverage_steps", "90"), |o| milestone(o, 0.9)),
        column("coverage_95", In("coverage_steps", "95"), |o| milestone(o, 0.95)),
        column("coverage_100", In("coverage_steps", "100"), |o| milestone(o, 1.0)),
        column("agent_steps", Key("agent_steps"), |o| counts(&o.agent_steps)),
        column("p_ea", Key("p_ea"), |o| Number(Some(o.p_ea))),
        column("q_ee", Key("q_ee"), |o| Number(Some(o.q_ee))),
        column("hours", Key("hours"), |o| Number(Some(o.hours))),
        column("area_m2", Key("area_m2"), |o| Number(Some(o.area_m2))),
        column("q_ee_m2_per_hour", Key("q_ee_m2_per_hour"), |o| Number(o.q_ee_m2_per_hour)),
        column("r_sc_m2_per_hour", Key("r_sc_m2_per_hour"), |o| Number(o.r_sc_m2_per_hour)),
        column("pmf", Key("pmf"), |o| Numbers(o.pmf.clone())),
        column("reward", Key("reward"), |o| Numbers(o.reward.clone())),
        column("reward_per_step", Absent, |o| Number(o.reward_per_step())),
        column("effectiveness", Key("effectiveness"), |o| Numbers(o.effectiveness.clone())),
        column("pose_error", Key("pose_error"), |o| counts(&o.pose_error)),
        column("max_visits", Key("max_visits"), |o| Count(Some(o.max_visits as u64))),
        column("frontier_episodes", InOrNull("frontier_reach", "episodes"), |o| Count(o.frontier_reach.map(|f| f.0 as u64))),
        column("frontier_reached", InOrNull("frontier_reach", "reached"), |o| Count(o.frontier_reach.map(|f| f.1 as u64))),
        column("mother_map_right", InOrNull("mother_map", "right"), |o| Count(o.mother_map.map(|m| m.0 as u64))),
        column("mother_map_known", InOrNull("mother_map", "known"), |o| Count(o.mother_map.map(|m| m.1 as u64))),
        column("kidnap_step", InOrNull("kidnap", "step"), |o| Count(o.kidnap.map(|k| k.0))),
        column("kidnap_recovery_steps", InOrNull("kidnap", "recovery_steps"), |o| Count(o.kidnap.and_then(|k| k.1))),
    ]
};

/// A number of each run that `summary.csv` summarises per team and field, the summary table
/// shows and the report's claims read.
pub type Measure = (&'static str, fn(&RunOutcome) -> Option<f64>);

/// The built-in measures, in `summary.csv`'s order.
pub const MEASURES: [Measure; 12] = [
    ("first_discovery_step", |o| o.first_discovery_step.map(|s| s as f64)),
    ("steps", |o| Some(o.steps as f64)),
    ("coverage", |o| Some(o.coverage)),
    ("p_ea", |o| Some(o.p_ea)),
    ("q_ee", |o| Some(o.q_ee)),
    ("r_sc_m2_per_hour", |o| o.r_sc_m2_per_hour),
    ("reward", RunOutcome::mean_reward),
    ("reward_per_step", RunOutcome::reward_per_step),
    ("pose_error", RunOutcome::mean_pose_error),
    ("frontier_reach", RunOutcome::frontier_reach_share),
    ("mother_map_accuracy", RunOutcome::mother_map_accuracy),
    ("kidnap_recovery_steps", RunOutcome::kidnap_recovery_steps),
];

/// The measure `name`, built-in.
pub fn measure(name: &str) -> fn(&RunOutcome) -> Option<f64> {
    MEASURES.iter().find(|m| m.0 == name).map(|m| m.1).unwrap_or_else(|| panic!("`{name}` is no measure of MEASURES"))
}

/// The own columns of the strategies among `algorithms`, each once, in the order given.
pub fn strategy_columns(algorithms: impl IntoIterator<Item = Algorithm>) -> Vec<&'static OutcomeColumn> {
    let mut seen: Vec<Algorithm> = Vec::new();
    let mut columns = Vec::new();
    for a in algorithms {
        if !seen.contains(&a) {
            seen.push(a);
            columns.extend(a.strategy().columns());
        }
    }
    columns
}

impl RunOutcome {
    /// The value of a strategy's own column `name` in this run, if it has one.
    pub fn column(&self, name: &str) -> Option<f64> {
        self.columns.iter().find(|c| c.0 == name).and_then(|c| c.1)
    }

    /// Every built-in column's value, then each of `own`'s, as `runs.csv` writes them.
    pub fn csv_cells(&self, own: &[&OutcomeColumn]) -> Vec<String> {
        let own = own.iter().map(|c| Cell::Number(self.column(c.name)));
        COLUMNS.iter().map(|c| (c.cell)(self)).chain(own).map(|c| c.csv()).collect()
    }

    /// Every column placed into the JSON object `out` (SPEC §10), the strategies' own among
    /// `own` as keys of their names.
    pub fn place_json(&self, out: &mut serde_json::Map<String, Value>, own: &[&OutcomeColumn]) {
        let mut nullable: Vec<&str> = Vec::new();
        for c in &COLUMNS {
            let cell = (c.cell)(self);
            let (parent, key) = match c.json {
                Json::Absent => continue,
                Json::Key(key) => {
                    out.insert(key.into(), cell.json());
                    continue;
                }
                Json::In(parent, key) => (parent, key),
                Json::InOrNull(parent, key) => {
                    if !cell.is_missing() && !nullable.contains(&parent) {
                        nullable.push(parent);
                    }
                    (parent, key)
                }
            };
            let object = out.entry(parent).or_insert_with(|| json!({}));
            object[key] = cell.json();
        }
        // An object every value of which is missing is `null`.
        for c in &COLUMNS {
            if let Json::InOrNull(parent, _) = c.json
                && !nullable.contains(&parent)
            {
                out.insert(parent.into(), Value::Null);
            }
        }
        for c in own {
            out.insert(c.name.into(), json!(self.column(c.name)));
        }
    }
}

/// `runs.csv`'s outcome headers: the built-in columns, then `own`.
pub fn csv_headers(own: &[&OutcomeColumn]) -> Vec<&'static str> {
    COLUMNS.iter().map(|c| c.name).chain(own.iter().map(|c| c.name)).collect()
}
