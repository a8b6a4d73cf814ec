//! `usar report DIR`: a campaign's `report.md` with its figures (`plots/*.png` and `*.svg`):
//! per-field means with standard-deviation bars against FDP as the dissertation draws them,
//! coverage over time and the new-cell pmf; the summary, Welch's tests and correlations; and
//! beside them the dissertation's own numbers for the experiment (SPEC §9) with the
//! difference.

pub mod ablation;
mod claims;
mod figures;

use std::fmt::Write as _;
use std::path::Path;

pub use claims::verdict::{RULE, tally};
pub use claims::{Claim, Verdict, claims, claims_csv, has_claims};
pub use figures::{Figure, Series, Style, draw};

use crate::campaign::{Campaign, Results};
use crate::error::{Error, Result, write_atomically};
use crate::stats::Summary;

/// The runs of team `t`.
fn team_runs(results: &Results, t: usize) -> impl Iterator<Item = &crate::campaign::RunRecord> {
    results.runs.iter().filter(move |r| r.key.team == t)
}

/// `each((t, team))` for every team of the campaign, in order.
fn per_team<T>(campaign: &Campaign, each: impl FnMut((usize, &crate::scenario::Team)) -> T) -> Vec<T> {
    campaign.file.scenario.teams.iter().enumerate().map(each).collect()
}

/// Per team, per field: (FDP, mean, sd) of the first-discovery step over the runs that found a victim.
pub fn discovery_by_fdp(campaign: &Campaign, results: &Results) -> Vec<Series> {
    per_team(campaign, |(t, team)| {
        let points = campaign
            .fields
            .iter()
            .filter_map(|f| {
                let xs: Vec<f64> = team_runs(results, t)
                    .filter(|r| r.key.field == f.index)
                    .filter_map(|r| r.outcome.first_discovery_step.map(|s| s as f64))
                    .collect();
                Summary::of(&xs).map(|s| (f.complexity.fdp, s.mean, s.std))
            })
            .collect();
        Series { name: team.label(), points }
    })
}

/// Per team, the mean covered share at each traced step; a run that ended counts with its
/// final coverage from then on.
fn coverage_over_time(campaign: &Campaign, results: &Results) -> Vec<Series> {
    let teams = &campaign.file.scenario.teams;
    teams
        .iter()
        .enumerate()
        .filter_map(|(t, team)| {
            let runs: Vec<_> = team_runs(results, t).filter(|r| !r.outcome.coverage_trace.is_empty()).collect();
            let steps: Vec<u64> =
                runs.iter().max_by_key(|r| r.outcome.coverage_trace.len())?.outcome.coverage_trace.iter().map(|s| s.0).collect();
            let points = steps
                .iter()
                .enumerate()
                .map(|(i, &step)| {
                    let shares: f64 = runs
                        .iter()
                        .map(|r| {
                            let trace = &r.outcome.coverage_trace;
                            let cells = trace.get(i).map_or(r.outcome.covered_cells, |s| s.1);
                            cells as f64 / r.outcome.reachable_cells.max(1) as f64
                        })
                        .sum();
                    (step as f64, 100.0 * shares / runs.len() as f64, 0.0)
                })
                .collect();
            Some(Series { name: team.label(), points })
        })
        .collect()
}

/// Per team, the mean new-cell probability per pmf slot over the runs that lasted into it (eq 3.5).
fn pmf(campaign: &Campaign, results: &Results) -> Vec<Series> {
    let slot = campaign.file.scenario.spec.pmf_slot as f64;
    per_team(campaign, |(t, team)| {
        let mut sums: Vec<(f64, usize)> = Vec::new();
        for r in team_runs(results, t) {
            for (i, &p) in r.outcome.pmf.iter().enumerate() {
                if sums.len() <= i {
                    sums.push((0.0, 0));
                }
                sums[i].0 += p;
                sums[i].1 += 1;
            }
        }
        let points = sums.iter().enumerate().map(|(i, &(s, n))| ((i as f64 + 1.0) * slot, s / n as f64, 0.0)).collect();
        Series { name: team.label(), points }
    })
}

/// The report header's account of the readings (SPEC §8a) the runs and the report are under.
pub fn readings_line(record: &std::collections::BTreeMap<String, String>) -> String {
    let departures = crate::scenario::readings::departures(record);
    let all: Vec<String> = record.iter().map(|(n, v)| format!("{n}={v}")).collect();
    if departures.is_empty() {
        format!("Readings (`usar readings`): every default — {}.", all.join(", "))
    } else {
        format!("Readings (`usar readings`): **{}** beside the defaults — {}.", departures.join(", "), all.join(", "))
    }
}

/// Writes `report.md` and `plots/` into `dir`; returns the report's path.
pub fn write_report(campaign: &Campaign, results: &Results, dir: &Path) -> Result<std::path::PathBuf> {
    let s = &campaign.file.scenario;
    let plots = dir.join("plots");
    std::fs::create_dir_all(&plots).map_err(|e| Error::internal(format!("{}: cannot create: {e}", plots.display())))?;
    let mut md = String::new();
    let _ = writeln!(md, "# {}\n", s.name);
    if !s.description.is_empty() {
        let _ = writeln!(md, "{}\n", s.description);
    }
    let _ = writeln!(
        md,
        "Scenario `{}` (hash {}): {} fields × {} goal placements × {} runs × {} teams = {} runs{}.\n",
        campaign.file.path.display(),
        campaign.file.hash,
        campaign.fields.len(),
        s.goals,
        s.runs,
        s.teams.len(),
        results.runs.len(),
        if results.failed.is_empty() { String::new() } else { format!(", {} failed", results.failed.len()) }
    );
    let _ = writeln!(md, "{}\n", readings_line(&campaign.file.readings()));
    let claims = claims(campaign, results);
    if !claims.is_empty() {
        let _ = writeln!(
            md,
            "## Beside the dissertation\n\n{}\n\n{RULE}\n\n| claim | dissertation | usar | difference | verdict |\n| --- | --- | --- | --- | --- |",
            tally(claims.iter().map(|c| c.verdict))
        );
        for c in &claims {
            let _ = writeln!(md, "| {} | {} | {} | {} | {} |", c.what, c.dissertation, c.ours, c.difference, c.verdict);
        }
        md.push('\n');
        write_atomically(&dir.join("claims.csv"), &claims_csv(&claims)?)?;
    }
    let _ = writeln!(
        md,
        "## Teams\n\n| team | runs | found | first discovery mean (sd) | 95 % CI | steps | coverage | reward/step |\n| --- | --- | --- | --- | --- | --- | --- | --- |"
    );
    for (t, team) in s.teams.iter().enumerate() {
        let runs: Vec<_> = team_runs(results, t).collect();
        let disc: Vec<f64> = runs.iter().filter_map(|r| r.outcome.first_discovery_step.map(|x| x as f64)).collect();
        let mean = |xs: Vec<f64>| Summary::of(&xs).map_or(f64::NAN, |s| s.mean);
        let d = Summary::of(&disc);
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {:.1} | {:.3} | {:.4} |",
            team.label(),
            runs.len(),
            disc.len(),
            d.map_or("–".into(), |d| format!("{:.1} ({:.1})", d.mean, d.std)),
            d.map_or("–".into(), |d| format!("{:.1} – {:.1}", d.ci95.0, d.ci95.1)),
            mean(runs.iter().map(|r| r.outcome.steps as f64).collect()),
            mean(runs.iter().map(|r| r.outcome.coverage).collect()),
            mean(runs.iter().filter_map(|r| r.outcome.reward_per_step()).collect()),
        );
    }
    md.push('\n');
    own_columns(campaign, results, &mut md);
    if campaign.fields.len() >= 2 {
        let mut series = discovery_by_fdp(campaign, results);
        // Beside a BRW team, the benchmark's prediction for each field (Alg 5, Fig 4.4).
        if s.teams.iter().any(|t| t.algorithm == crate::strategy::Algorithm::Brw) {
            use crate::metrics::benchmark::{DISSERTATION_W, predicted};
            let h = s.spec.readings.benchmark_h;
            let points = campaign.fields.iter().map(|f| (f.complexity.fdp, predicted(DISSERTATION_W, f.psd(h)), 0.0)).collect();
            series.push(Series { name: "BRW benchmark, W = (64, 42)".into(), points });
        }
        draw(
            &Figure {
                title: &format!("{}: first discovery against FDP", s.name),
                x_label: "FDP (box-counting fractal dimension of the pathways)",
                y_label: "time steps to the first victim (mean ± sd, log)",
                style: Style::ErrorBars,
                series: &series,
            },
            &plots.join("discovery_vs_fdp"),
        )?;
        let _ = writeln!(
            md,
            "## First discovery against FDP\n\nEach point is one field's mean over its runs, with ±1 standard deviation.\n\n![first discovery against FDP](plots/discovery_vs_fdp.png)\n"
        );
    }
    let coverage = coverage_over_time(campaign, results);
    if !coverage.is_empty() {
        draw(
            &Figure {
                title: &format!("{}: coverage over time", s.name),
                x_label: "time step",
                y_label: "reachable cells stood on (%)",
                style: Style::Lines,
                series: &coverage,
            },
            &plots.join("coverage"),
        )?;
        let _ = writeln!(
            md,
            "## Coverage over time\n\nMean over the runs; a run that has ended counts with its final coverage.\n\n![coverage over time](plots/coverage.png)\n"
        );
    }
    let pmf = pmf(campaign, results);
    if pmf.iter().any(|p| p.points.len() > 1) {
        draw(
            &Figure {
                title: &format!("{}: probability of a new cell per slot (eq 3.5)", s.name),
                x_label: "time step (end of slot)",
                y_label: "new cells per agent-step",
                style: Style::Lines,
                series: &pmf,
            },
            &plots.join("pmf"),
        )?;
        let _ = writeln!(md, "## New-cell pmf (eq 3.5)\n\n![pmf](plots/pmf.png)\n");
    }
    let corr = campaign.correlations(results);
    if !corr.is_empty() {
        let _ = writeln!(
            md,
            "## Mean first discovery per field against complexity\n\n| team | index | Pearson r | p | fields |\n| --- | --- | --- | --- | --- |"
        );
        for c in corr {
            let _ = writeln!(
                md,
                "| {} | {} | {:+.3} | {} | {} |",
                s.teams[c.team].label(),
                c.against.to_uppercase(),
                c.r,
                crate::stats::PValue(c.p),
                c.fields
            );
        }
        md.push('\n');
    }
    let (all, within): (Vec<_>, Vec<_>) = campaign.comparisons(results).into_iter().partition(|c| c.group.is_none());
    let row = |c: &crate::campaign::Comparison| {
        format!(
            "| {} | {} | {:.1} | {:.1} | {:.3} | {:+.2} | {:.0} | {} |",
            s.teams[c.a].label(),
            s.teams[c.b].label(),
            c.mean_a,
            c.mean_b,
            c.mean_a / c.mean_b,
            c.t,
            c.df,
            crate::stats::PValue(c.p)
        )
    };
    if !all.is_empty() {
        let _ = writeln!(
            md,
            "## Teams compared (Welch's t-test on the first-discovery step)\n\n| team A | team B | mean A | mean B | A / B | t | df | p |\n| --- | --- | --- | --- | --- | --- | --- | --- |"
        );
        for c in &all {
            let _ = writeln!(md, "{}", row(c));
        }
        md.push('\n');
    }
    if !within.is_empty() {
        let _ = writeln!(
            md,
            "## Teams compared within each field group\n\n| fields | team A | team B | mean A | mean B | A / B | t | df | p |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- |"
        );
        for c in &within {
            let g = c.group.expect("within a group");
            let _ = writeln!(md, "| {} {}", describe_group(&s.fields[g], g), row(c));
        }
        md.push('\n');
    }
    let path = dir.join("report.md");
    write_atomically(&path, md.as_bytes())?;
    Ok(path)
}

/// The strategies' own columns (`Strategy::columns`), per team: the mean, its standard
/// deviation and the runs that have a value.
fn own_columns(campaign: &Campaign, results: &Results, md: &mut String) {
    let columns = campaign.own_columns();
    if columns.is_empty() {
        return;
    }
    let _ = writeln!(
        md,
        "## The strategies' own columns\n\n| column | what it measures | team | runs with it | mean (sd) |\n| --- | --- | --- | --- | --- |"
    );
    for c in columns {
        per_team(campaign, |(t, team)| {
            let xs: Vec<f64> = team_runs(results, t).filter_map(|r| r.outcome.column(c.name)).collect();
            let mean = Summary::of(&xs).map_or("–".into(), |d| format!("{:.3} ({:.3})", d.mean, d.std));
            let _ = writeln!(md, "| `{}` | {} | {} | {} | {mean} |", c.name, c.doc, team.label(), xs.len());
        });
    }
    md.push('\n');
}

/// A field group as the report names it: its index and, for generated fields, their FDP band.
fn describe_group(source: &crate::scenario::FieldSource, g: usize) -> String {
    match source {
        crate::scenario::FieldSource::Generate { fdp_band: Some((lo, hi)), .. } => format!("fields[{g}], FDP {lo}–{hi}"),
        _ => format!("fields[{g}]"),
    }
}
