//! §4.3.2's parameter evaluation: n and P̄ of eq 4.9 and 5.1 re-derived from a campaign's
//! runs (`usar estimate-params`, the dissertation's ANT runs on 70 fields of 50×50).
//!
//! - n: on each field, the run that found the victim soonest; its largest revisit count of
//!   one cell (visits − 1); n is the largest of these over the fields.
//! - P̄: in every run, the share of the field's reachable free cells an agent revisited
//!   between 1 and n times; P̄ is their mean.

use serde::Serialize;

use super::{Campaign, Results};
use crate::error::{Error, Result};

/// The estimate for one team of a campaign.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParamEstimate {
    pub team: String,
    /// The revisit limit n.
    pub n: u32,
    /// The mean revisit probability P̄.
    pub p_bar: f64,
    /// Per field, the revisit count of its fastest run (n is their maximum).
    pub fastest_revisits: Vec<u32>,
    /// Runs that found the victim, and runs in all.
    pub runs_found: usize,
    pub runs: usize,
    /// The largest revisit count of each run, over all runs: median, 90th percentile, max.
    pub run_revisits: [u32; 3],
    /// The n P̄ was computed with: the estimate, or the one asked for.
    pub p_bar_n: u32,
}

/// Estimates n and P̄ for every team of a finished campaign; with `fixed_n`, P̄ is computed
/// for that n instead of the estimate (to compare with the dissertation's n = 7).
pub fn estimate_params(campaign: &Campaign, results: &Results, fixed_n: Option<u32>) -> Vec<ParamEstimate> {
    let teams = &campaign.file.scenario.teams;
    teams
        .iter()
        .enumerate()
        .map(|(t, team)| {
            let runs: Vec<_> = results.runs.iter().filter(|r| r.key.team == t).collect();
            let fastest_revisits: Vec<u32> = campaign
                .fields
                .iter()
                .filter_map(|f| {
                    runs.iter()
                        .filter(|r| r.key.field == f.index)
                        .filter_map(|r| r.outcome.first_discovery_step.map(|s| (s, r)))
                        .min_by_key(|(s, r)| (*s, r.key))
                        .map(|(_, r)| r.outcome.max_visits.saturating_sub(1))
                })
                .collect();
            let n = fastest_revisits.iter().copied().max().unwrap_or(0);
            let p_bar_n = fixed_n.unwrap_or(n);
            let mut revisits: Vec<u32> = runs.iter().map(|r| r.outcome.max_visits.saturating_sub(1)).collect();
            revisits.sort_unstable();
            let quantile =
                |q: f64| revisits.get(((revisits.len() as f64 * q) as usize).min(revisits.len().saturating_sub(1))).copied().unwrap_or(0);
            let run_revisits = [quantile(0.5), quantile(0.9), revisits.last().copied().unwrap_or(0)];
            // Cells visited 2 ..= n + 1 times: revisited between 1 and n times.
            let shares: Vec<f64> = runs
                .iter()
                .map(|r| {
                    let h = &r.outcome.visit_histogram;
                    let revisited: u32 = h.iter().skip(2).take(p_bar_n as usize).sum();
                    revisited as f64 / r.outcome.reachable_cells.max(1) as f64
                })
                .collect();
            let p_bar = if shares.is_empty() { 0.0 } else { shares.iter().sum::<f64>() / shares.len() as f64 };
            ParamEstimate {
                team: team.label(),
                n,
                p_bar,
                fastest_revisits,
                runs_found: runs.iter().filter(|r| r.outcome.first_discovery_step.is_some()).count(),
                runs: runs.len(),
                run_revisits,
                p_bar_n,
            }
        })
        .collect()
}

/// The BRW benchmark (Alg 5) fitted to a campaign: per field, the mean first discovery of
/// the BRW team against 1 / P(f); beside it the dissertation's W on the same fields.
#[derive(Debug, Clone, Serialize)]
pub struct BenchmarkFit {
    pub team: String,
    pub lambda: f64,
    pub fitted: crate::metrics::benchmark::Fit,
    pub dissertation: crate::metrics::benchmark::Fit,
}

/// Fits W for team `team` (by label; default the first BRW team), ridge penalty `lambda`.
pub fn benchmark_fit(campaign: &Campaign, results: &Results, team: Option<&str>, lambda: f64) -> Result<BenchmarkFit> {
    if !(lambda.is_finite() && lambda >= 0.0) {
        return Err(Error::input(format!("--lambda {lambda}: a ridge penalty is a finite number of at least 0")));
    }
    use crate::metrics::benchmark;
    let teams = &campaign.file.scenario.teams;
    let t = match team {
        Some(name) => {
            teams.iter().position(|t| t.label() == name).ok_or_else(|| Error::input(format!("no team '{name}' in the campaign")))?
        }
        None => teams
            .iter()
            .position(|t| t.algorithm == crate::strategy::Algorithm::Brw)
            .ok_or_else(|| Error::input("the campaign has no BRW team to fit the benchmark to"))?,
    };
    let (mut xs, mut ys) = (Vec::new(), Vec::new());
    for f in &campaign.fields {
        let found: Vec<f64> = results
            .runs
            .iter()
            .filter(|r| r.key.team == t && r.key.field == f.index)
            .filter_map(|r| r.outcome.first_discovery_step.map(|s| s as f64))
            .collect();
        if !found.is_empty() {
            xs.push(1.0 / f.psd(campaign.file.scenario.spec.readings.benchmark_h));
            ys.push(found.iter().sum::<f64>() / found.len() as f64);
        }
    }
    let fitted = benchmark::fit(&xs, &ys, lambda).ok_or_else(|| Error::input("fewer than 2 fields with a discovery: nothing to fit"))?;
    Ok(BenchmarkFit { team: teams[t].label(), lambda, fitted, dissertation: benchmark::score(benchmark::DISSERTATION_W, &xs, &ys) })
}
