//! What `usar run` writes (SPEC §10): runs.csv, summary.csv, fields.csv, correlations.csv,
//! pmf.csv, comparisons.csv, coverage.csv and performance.csv (with a trace), the fields themselves, and
//! manifest.json.
//! Every file is written whole through a rename: a failed campaign leaves nothing half-done.

use std::fmt::Write as _;
use std::path::Path;

use serde_json::json;

use super::{Campaign, Entry, FailedRun, RunKey, RunRecord, Shard};
use crate::error::{Error, Result, write_atomically};
use crate::field::{Complexity, files};
use crate::metrics::{MEASURES, RunOutcome, csv_headers, measure, strategy_columns};
use crate::stats::{Summary, pearson, welch};
use crate::strategy::OutcomeColumn;

/// The finished runs of a campaign, in key order.
pub struct Results {
    pub runs: Vec<RunRecord>,
    pub failed: Vec<FailedRun>,
    pub wall_seconds: f64,
    pub threads: usize,
}

impl Results {
    /// Adds journal entries (a resumed campaign's earlier runs, or a shard's).
    pub fn add(&mut self, entries: impl IntoIterator<Item = Entry>) {
        for entry in entries {
            match entry {
                Entry::Run(r) => self.runs.push(*r),
                Entry::Failed(f) => self.failed.push(f),
            }
        }
    }

    /// Key order; two records of one run are an error (a shard merged twice).
    pub fn sort(&mut self) {
        self.runs.sort_by_key(|r| r.key);
        self.failed.sort_by_key(|r| r.key);
    }

    /// The keys present twice, if any.
    pub fn duplicates(&self) -> Vec<RunKey> {
        let mut keys: Vec<RunKey> = self.runs.iter().map(|r| r.key).chain(self.failed.iter().map(|f| f.key)).collect();
        keys.sort_unstable();
        keys.windows(2).filter(|w| w[0] == w[1]).map(|w| w[0]).collect()
    }
}

pub(crate) fn csv_bytes(header: &[&str], rows: impl IntoIterator<Item = Vec<String>>) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let fail = |e: csv::Error| Error::internal(format!("CSV: {e}"));
    w.write_record(header).map_err(fail)?;
    for row in rows {
        w.write_record(&row).map_err(fail)?;
    }
    w.into_inner().map_err(|e| Error::internal(format!("CSV: {e}")))
}

impl Campaign {
    /// The own columns of the campaign's strategies, in the teams' order.
    pub fn own_columns(&self) -> Vec<&'static OutcomeColumn> {
        strategy_columns(self.file.scenario.teams.iter().map(|t| t.algorithm))
    }

    fn runs_csv(&self, results: &Results) -> Result<Vec<u8>> {
        let s = &self.file.scenario;
        let own = self.own_columns();
        let mut header = vec!["scenario", "field", "goal", "run", "team", "team_name", "algorithm", "agents", "seed"];
        header.extend(csv_headers(&own));
        let rows = results.runs.iter().map(|r| {
            let team = &s.teams[r.key.team];
            let mut row = vec![
                s.name.clone(),
                r.key.field.to_string(),
                r.key.goal.to_string(),
                r.key.run.to_string(),
                r.key.team.to_string(),
                team.label(),
                team.algorithm.name().to_string(),
                team.agents.to_string(),
                r.seed.to_string(),
            ];
            row.extend(r.outcome.csv_cells(&own));
            row
        });
        csv_bytes(&header, rows)
    }

    /// The measures `summary.csv` summarises: the built-in ones, then the strategies' own
    /// columns.
    fn measures(&self) -> Vec<(&'static str, Box<dyn Fn(&RunOutcome) -> Option<f64>>)> {
        let builtin = MEASURES.iter().map(|&(name, m)| (name, Box::new(m) as Box<dyn Fn(&RunOutcome) -> Option<f64>>));
        let own = self.own_columns().into_iter().map(|c| (c.name, Box::new(move |o: &RunOutcome| o.column(c.name)) as Box<_>));
        builtin.chain(own).collect()
    }

    fn fields_csv(&self) -> Result<Vec<u8>> {
        let header = [
            "field",
            "source",
            "width",
            "height",
            "free_cells",
            "reachable_cells",
            "victims",
            "fdp",
            "fdo",
            "fdp_2d",
            "fdo_2d",
            "attempts",
        ];
        let rows = self.fields.iter().map(|f| {
            let c = f.complexity;
            vec![
                f.index.to_string(),
                f.source.clone(),
                f.map.width().to_string(),
                f.map.height().to_string(),
                f.map.free_cells().to_string(),
                f.map.reachable_cells().to_string(),
                f.map.victims().len().to_string(),
                c.fdp.to_string(),
                c.fdo.to_string(),
                c.fdp_2d.to_string(),
                c.fdo_2d.to_string(),
                f.attempts.to_string(),
            ]
        });
        csv_bytes(&header, rows)
    }

    /// Runs of one team, optionally on one field.
    fn group<'a>(&self, results: &'a Results, team: usize, field: Option<usize>) -> Vec<&'a RunOutcome> {
        results.runs.iter().filter(|r| r.key.team == team && field.is_none_or(|f| r.key.field == f)).map(|r| &r.outcome).collect()
    }

    fn summary_csv(&self, results: &Results) -> Result<Vec<u8>> {
        let header = ["field", "team", "team_name", "metric", "runs", "n", "mean", "std", "ci95_low", "ci95_high"];
        let mut rows = Vec::new();
        for (t, team) in self.file.scenario.teams.iter().enumerate() {
            let scopes = std::iter::once(None).chain((0..self.fields.len()).map(Some));
            for field in scopes {
                let group = self.group(results, t, field);
                for (name, measure) in self.measures() {
                    let xs: Vec<f64> = group.iter().filter_map(|o| measure(o)).collect();
                    let Some(s) = Summary::of(&xs) else { continue };
                    rows.push(vec![
                        field.map_or("all".to_string(), |f| f.to_string()),
                        t.to_string(),
                        team.label(),
                        name.to_string(),
                        group.len().to_string(),
                        s.n.to_string(),
                        s.mean.to_string(),
                        s.std.to_string(),
                        s.ci95.0.to_string(),
                        s.ci95.1.to_string(),
                    ]);
                }
            }
        }
        csv_bytes(&header, rows)
    }

    /// Fig 3.5: per team, Pearson r of the per-field mean discovery step against FDP and FDO.
    pub fn correlations(&self, results: &Results) -> Vec<Correlation> {
        let mut out = Vec::new();
        for t in 0..self.file.scenario.teams.len() {
            let mut per_field = Vec::new();
            for f in &self.fields {
                let xs: Vec<f64> =
                    self.group(results, t, Some(f.index)).iter().filter_map(|o| o.first_discovery_step).map(|s| s as f64).collect();
                if let Some(s) = Summary::of(&xs) {
                    per_field.push((f.complexity, s.mean));
                }
            }
            let means: Vec<f64> = per_field.iter().map(|p| p.1).collect();
            type Index = (&'static str, fn(&Complexity) -> f64);
            let indices: [Index; 2] = [("fdp", |c| c.fdp), ("fdo", |c| c.fdo)];
            for (against, index) in indices {
                let xs: Vec<f64> = per_field.iter().map(|p| index(&p.0)).collect();
                if let Some((r, p)) = pearson(&xs, &means) {
                    out.push(Correlation { team: t, against, r, p, fields: xs.len() });
                }
            }
        }
        out
    }

    fn correlations_csv(&self, results: &Results) -> Result<Vec<u8>> {
        let header = ["team", "team_name", "metric", "against", "pearson_r", "p_value", "fields"];
        let rows = self.correlations(results).into_iter().map(|c| {
            vec![
                c.team.to_string(),
                self.file.scenario.teams[c.team].label(),
                "mean_first_discovery_step".into(),
                c.against.into(),
                c.r.to_string(),
                c.p.to_string(),
                c.fields.to_string(),
            ]
        });
        csv_bytes(&header, rows)
    }

    /// eq 3.5 per field and team: the mean over runs of each slot's new-cell probability,
    /// over the runs that lasted into that slot (later slots of shorter runs are empty).
    fn pmf_csv(&self, results: &Results) -> Result<Vec<u8>> {
        let slot = self.file.scenario.spec.pmf_slot as u64;
        let header = ["field", "team", "team_name", "slot", "first_step", "last_step", "runs", "mean_p"];
        let mut rows = Vec::new();
        for (t, team) in self.file.scenario.teams.iter().enumerate() {
            for f in 0..self.fields.len() {
                let group = self.group(results, t, Some(f));
                let slots = group.iter().map(|o| o.pmf.len()).max().unwrap_or(0);
                for k in 0..slots {
                    let xs: Vec<f64> = group.iter().filter_map(|o| o.pmf.get(k).copied()).collect();
                    let mean = xs.iter().sum::<f64>() / xs.len() as f64;
                    rows.push(vec![
                        f.to_string(),
                        t.to_string(),
                        team.label(),
                        (k + 1).to_string(),
                        (k as u64 * slot + 1).to_string(),
                        ((k as u64 + 1) * slot).to_string(),
                        xs.len().to_string(),
                        mean.to_string(),
                    ]);
                }
            }
        }
        csv_bytes(&header, rows)
    }

    fn coverage_csv(&self, results: &Results) -> Result<Vec<u8>> {
        let header = ["field", "goal", "run", "team", "step", "covered_cells", "coverage"];
        let rows = results.runs.iter().flat_map(|r| {
            r.outcome.coverage_trace.iter().map(move |&(step, covered)| {
                vec![
                    r.key.field.to_string(),
                    r.key.goal.to_string(),
                    r.key.run.to_string(),
                    r.key.team.to_string(),
                    step.to_string(),
                    covered.to_string(),
                    (covered as f64 / r.outcome.reachable_cells.max(1) as f64).to_string(),
                ]
            })
        });
        csv_bytes(&header, rows)
    }

    /// Every pair of teams compared on the first-discovery step (Fig 5.1): means, their ratio
    /// and Welch's t-test, over all fields and, when the scenario has several field groups,
    /// within each group (§8.1.1's complexity levels).
    pub fn comparisons(&self, results: &Results) -> Vec<Comparison> {
        let teams = self.file.scenario.teams.len();
        let groups = self.file.scenario.fields.len();
        let scopes = std::iter::once(None).chain((groups > 1).then_some(0..groups).into_iter().flatten().map(Some));
        let mut out = Vec::new();
        for group in scopes {
            let discovery = |t: usize| -> Vec<f64> {
                results
                    .runs
                    .iter()
                    .filter(|r| r.key.team == t && group.is_none_or(|g| self.fields[r.key.field].group == g))
                    .filter_map(|r| r.outcome.first_discovery_step.map(|s| s as f64))
                    .collect()
            };
            let samples: Vec<Vec<f64>> = (0..teams).map(discovery).collect();
            for a in 0..teams {
                for b in a + 1..teams {
                    let (Some(sa), Some(sb)) = (Summary::of(&samples[a]), Summary::of(&samples[b])) else { continue };
                    if let Some((t, df, p)) = welch(&samples[a], &samples[b]) {
                        out.push(Comparison { group, a, b, mean_a: sa.mean, mean_b: sb.mean, t, df, p });
                    }
                }
            }
        }
        out
    }

    fn comparisons_csv(&self, results: &Results) -> Result<Vec<u8>> {
        let header = ["metric", "team_a", "team_b", "mean_a", "mean_b", "ratio", "welch_t", "df", "p_value"];
        let teams = &self.file.scenario.teams;
        let rows = self.comparisons(results).into_iter().map(|c| {
            vec![
                c.group.map_or("first_discovery_step".to_string(), |g| format!("first_discovery_step fields[{g}]")),
                teams[c.a].label(),
                teams[c.b].label(),
                c.mean_a.to_string(),
                c.mean_b.to_string(),
                (c.mean_a / c.mean_b).to_string(),
                c.t.to_string(),
                c.df.to_string(),
                c.p.to_string(),
            ]
        });
        csv_bytes(&header, rows)
    }

    /// Per-agent U and earned-reward traces (eq 4.9, 5.1; Fig 5.2), with a trace.
    fn performance_csv(&self, results: &Results) -> Result<Vec<u8>> {
        let header = ["field", "goal", "run", "team", "step", "agent", "effectiveness", "reward"];
        let rows = results.runs.iter().flat_map(|r| {
            r.outcome.performance_trace.iter().map(move |&(step, agent, u, reward)| {
                vec![
                    r.key.field.to_string(),
                    r.key.goal.to_string(),
                    r.key.run.to_string(),
                    r.key.team.to_string(),
                    step.to_string(),
                    agent.to_string(),
                    u.to_string(),
                    reward.to_string(),
                ]
            })
        });
        csv_bytes(&header, rows)
    }

    fn manifest(&self, results: &Results, shards: &[Shard]) -> String {
        let s = &self.file.scenario;
        let mut m = json!({
            "program": "usar",
            "version": env!("CARGO_PKG_VERSION"),
            "scenario": s.name,
            "scenario_file": self.file.path.display().to_string(),
            "scenario_hash": self.file.hash,
            "readings": self.file.readings(),
            "seed": s.seed,
            "fields": self.fields.len(),
            "runs_per_field": s.runs,
            "teams": s.teams.iter().map(|t| t.label()).collect::<Vec<_>>(),
            "runs": results.runs.len(),
            "failed_runs": results.failed.iter().map(|f| json!({"key": f.key, "seed": f.seed, "message": f.message})).collect::<Vec<_>>(),
            "shards_done": shards.iter().map(Shard::to_string).collect::<Vec<_>>(),
            "threads": results.threads,
            "wall_seconds": results.wall_seconds,
        });
        // The field files read and their hashes (generated fields read none).
        if !self.inputs.is_empty() {
            m["inputs"] = json!(self.inputs);
        }
        serde_json::to_string_pretty(&m).expect("JSON") + "\n"
    }

    /// A plain-text summary: per team the main metrics, and the Fig 3.5 correlations.
    pub fn summary_text(&self, results: &Results) -> String {
        let s = &self.file.scenario;
        let mut out = String::new();
        let _ = writeln!(
            out,
            "scenario {}: {} fields x {} goals x {} runs x {} teams = {} runs in {:.2} s ({} threads)",
            s.name,
            self.fields.len(),
            s.goals,
            s.runs,
            s.teams.len(),
            results.runs.len(),
            results.wall_seconds,
            results.threads
        );
        if !results.failed.is_empty() {
            let _ = writeln!(out, "{} runs failed (a panic); their keys and seeds are in manifest.json:", results.failed.len());
            for f in results.failed.iter().take(5) {
                let _ = writeln!(
                    out,
                    "  field {} goal {} run {} team {}, seed {}: {}",
                    f.key.field, f.key.goal, f.key.run, f.key.team, f.seed, f.message
                );
            }
        }
        let _ = writeln!(
            out,
            "{:<21} {:>6} {:>22} {:>12} {:>9} {:>8} {:>8} {:>8}",
            "team", "runs", "first discovery (sd)", "steps", "coverage", "p_EA", "Q_EE", "R/step"
        );
        for (t, team) in s.teams.iter().enumerate() {
            let g = self.group(results, t, None);
            let stat = |name: &str| Summary::of(&g.iter().filter_map(|o| measure(name)(o)).collect::<Vec<_>>());
            let found = g.iter().filter(|o| o.first_discovery_step.is_some()).count();
            let disc = stat("first_discovery_step").map_or("-".into(), |d| format!("{:.1} ({:.1}) [{found}/{}]", d.mean, d.std, g.len()));
            let mean = |name: &str| stat(name).map_or(f64::NAN, |d| d.mean);
            let _ = writeln!(
                out,
                "{:<21} {:>6} {:>22} {:>12.1} {:>9.3} {:>8.2} {:>8.2} {:>8.3}",
                team.label(),
                g.len(),
                disc,
                mean("steps"),
                mean("coverage"),
                mean("p_ea"),
                mean("q_ee"),
                mean("reward_per_step")
            );
        }
        for c in self.own_columns() {
            let _ = writeln!(out, "{} ({}), mean per team:", c.name, c.doc);
            for (t, team) in s.teams.iter().enumerate() {
                let xs: Vec<f64> = self.group(results, t, None).iter().filter_map(|o| o.column(c.name)).collect();
                let mean = Summary::of(&xs).map_or("-".into(), |d| format!("{:.3} ({} runs)", d.mean, d.n));
                let _ = writeln!(out, "  {:<21} {mean}", team.label());
            }
        }
        let pairs = self.comparisons(results);
        if !pairs.is_empty() {
            let _ = writeln!(out, "first-discovery step, team against team (Welch's t-test):");
            for c in pairs {
                let _ = writeln!(
                    out,
                    "  {}{:<21} vs {:<21} mean ratio {:.3}, t = {:+.2} (df {:.0}), {}",
                    c.group.map_or(String::new(), |g| format!("fields[{g}]: ")),
                    s.teams[c.a].label(),
                    s.teams[c.b].label(),
                    c.mean_a / c.mean_b,
                    c.t,
                    c.df,
                    crate::stats::PValue(c.p).stated()
                );
            }
        }
        let corr = self.correlations(results);
        if !corr.is_empty() {
            let _ = writeln!(out, "mean first-discovery step per field against complexity (Fig 3.5):");
            for c in corr {
                let _ = writeln!(
                    out,
                    "  {:<21} vs {}: pearson r = {:+.3} ({}, {} fields)",
                    s.teams[c.team].label(),
                    c.against.to_uppercase(),
                    c.r,
                    crate::stats::PValue(c.p).stated(),
                    c.fields
                );
            }
        }
        out
    }
}

/// Two teams' first-discovery steps compared by Welch's t-test.
#[derive(Debug, Clone, Copy)]
pub struct Comparison {
    /// The field group compared within, or all fields.
    pub group: Option<usize>,
    pub a: usize,
    pub b: usize,
    pub mean_a: f64,
    pub mean_b: f64,
    pub t: f64,
    pub df: f64,
    pub p: f64,
}

/// A correlation of the per-field mean discovery step with a complexity index.
#[derive(Debug, Clone, Copy)]
pub struct Correlation {
    pub team: usize,
    pub against: &'static str,
    pub r: f64,
    pub p: f64,
    pub fields: usize,
}

/// Writes every output file of a campaign into `dir` (created if needed).
pub fn write_results(campaign: &Campaign, results: &Results, dir: &Path, shards: &[Shard]) -> Result<()> {
    let fields_dir = dir.join("fields");
    std::fs::create_dir_all(&fields_dir).map_err(|e| Error::internal(format!("{}: cannot create: {e}", fields_dir.display())))?;
    for f in &campaign.fields {
        files::save(&f.map, &fields_dir.join(format!("field_{:04}.ron", f.index)))?;
    }
    write_atomically(&dir.join("fields.csv"), &campaign.fields_csv()?)?;
    write_atomically(&dir.join("summary.csv"), &campaign.summary_csv(results)?)?;
    write_atomically(&dir.join("correlations.csv"), &campaign.correlations_csv(results)?)?;
    write_atomically(&dir.join("pmf.csv"), &campaign.pmf_csv(results)?)?;
    write_atomically(&dir.join("comparisons.csv"), &campaign.comparisons_csv(results)?)?;
    if campaign.file.scenario.spec.trace_every.is_some() {
        write_atomically(&dir.join("coverage.csv"), &campaign.coverage_csv(results)?)?;
        write_atomically(&dir.join("performance.csv"), &campaign.performance_csv(results)?)?;
    }
    write_atomically(&dir.join("manifest.json"), campaign.manifest(results, shards).as_bytes())?;
    // runs.csv last: its presence marks a complete campaign directory.
    write_atomically(&dir.join("runs.csv"), &campaign.runs_csv(results)?)
}
