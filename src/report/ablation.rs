//! `ablation.md`: a scene under its default readings and under each alternative of each
//! reading that can move its claims, one at a time, with the same seeds (SPEC §8a,
//! `usar ablate`). For every claim: the dissertation's number, ours under the defaults and
//! ours under each alternative; for every team, its steps to the stop under each, with
//! Welch's test against the defaults.

use std::fmt::Write as _;

use super::claims::{Claim, claims};
use crate::campaign::{Campaign, Results};
use crate::stats::{PValue, Summary, welch};

/// One campaign of the ablation: the scene under one set of readings.
pub struct Variant<'a> {
    /// `defaults`, or the one reading changed (`NAME=VALUE`).
    pub label: String,
    pub campaign: &'a Campaign,
    pub results: &'a Results,
}

/// Each team's steps to the stop, run by run.
fn steps(v: &Variant, team: usize) -> Vec<f64> {
    v.results.runs.iter().filter(|r| r.key.team == team).map(|r| r.outcome.steps as f64).collect()
}

/// The markdown of the ablation of `variants` (the first is the defaults); `whole` names the
/// scale of the campaigns against the scene's own.
pub fn ablation_md(variants: &[Variant], whole: &str) -> String {
    let mut md = String::new();
    let Some(base) = variants.first() else { return md };
    let s = &base.campaign.file.scenario;
    let _ = writeln!(md, "# Ablation: {}\n", s.name);
    let _ = writeln!(
        md,
        "Every reading (`usar readings`) that can move this scene's claims, one at a time, with the seeds of the defaults' runs. {} fields × {} goal placements × {} runs × {} teams = {} runs per variant ({whole}).\n",
        base.campaign.fields.len(),
        s.goals,
        s.runs,
        s.teams.len(),
        base.results.runs.len()
    );
    let _ = writeln!(md, "{}\n", super::readings_line(&base.campaign.file.readings()));
    let all: Vec<Vec<Claim>> = variants.iter().map(|v| claims(v.campaign, v.results)).collect();
    if !all[0].is_empty() {
        let _ = writeln!(md, "## Claims\n");
        for (i, c) in all[0].iter().enumerate() {
            let _ =
                writeln!(md, "### {}\n\nDissertation: {}\n\n| readings | usar | difference |\n| --- | --- | --- |", c.what, c.dissertation);
            for (v, cs) in variants.iter().zip(&all) {
                // A variant's claims in the defaults' order; matched by name where one is left out.
                let same = cs.get(i).filter(|x| x.what == c.what).or_else(|| cs.iter().find(|x| x.what == c.what));
                match same {
                    // A stated number computed from the fields (Alg 5's prediction) moves with them.
                    Some(x) if x.dissertation != c.dissertation => {
                        _ = writeln!(md, "| {} | {} (dissertation's, here: {}) | {} |", v.label, x.ours, x.dissertation, x.difference)
                    }
                    Some(x) => _ = writeln!(md, "| {} | {} | {} |", v.label, x.ours, x.difference),
                    None => _ = writeln!(md, "| {} | – | – |", v.label),
                }
            }
            md.push('\n');
        }
    }
    let _ = writeln!(
        md,
        "## Steps to the stop, per team\n\nMean steps until each run stopped (its stop rule: {:?}); in brackets Welch's two-sided p against the defaults.\n",
        s.spec.stop
    );
    let _ = writeln!(
        md,
        "| readings | {} |\n| --- |{}",
        s.teams.iter().map(|t| t.label()).collect::<Vec<_>>().join(" | "),
        " --- |".repeat(s.teams.len())
    );
    for v in variants {
        let cells: Vec<String> = (0..s.teams.len())
            .map(|t| {
                let (xs, ys) = (steps(base, t), steps(v, t));
                let Some(m) = Summary::of(&ys) else { return "–".into() };
                if std::ptr::eq(v, base) {
                    return format!("{:.1}", m.mean);
                }
                if xs == ys {
                    return format!("{:.1} (the same runs)", m.mean);
                }
                match welch(&xs, &ys) {
                    Some((_, _, p)) => format!("{:.1} (p {})", m.mean, PValue(p)),
                    None => format!("{:.1} (p –)", m.mean),
                }
            })
            .collect();
        let _ = writeln!(md, "| {} | {} |", v.label, cells.join(" | "));
    }
    md
}
