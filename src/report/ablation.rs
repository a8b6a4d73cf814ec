//! `ablation.md`: a scene under its default readings and under each alternative of each
//! reading that can move its claims, one at a time, with the same seeds (SPEC §8a,
//! `usar ablate`). For every claim: the dissertation's number, ours under the defaults and
//! ours under each alternative, with the verdict; for every team, its steps to the stop under
//! each, with the difference from the defaults and its 95 % confidence interval. A reduced
//! copy of a scene is first held against the full scene ([`disagreements`]); the scales tried
//! and what disagreed at each are listed ([`Probe`]).

use std::fmt::Write as _;

use super::claims::{Claim, claims};
use crate::campaign::{Campaign, Results};
use crate::stats::{PValue, Summary, difference_ci95, mean_interval, welch};

/// One campaign of the ablation: the scene under one set of readings.
pub struct Variant<'a> {
    /// `defaults`, or the one reading changed (`NAME=VALUE`).
    pub label: String,
    pub campaign: &'a Campaign,
    pub results: &'a Results,
}

/// A reduced copy's defaults held against the full scene at one scale.
#[derive(Debug, Clone, PartialEq)]
pub struct Probe {
    pub scale: f64,
    /// What disagreed with the full scene; empty where the copy agrees.
    pub disagreements: Vec<String>,
}

/// Each team's steps to the stop, run by run.
fn steps(results: &Results, team: usize) -> Vec<f64> {
    results.runs.iter().filter(|r| r.key.team == team).map(|r| r.outcome.steps as f64).collect()
}

/// Each field's mean steps to the stop of team `team`, in field order.
fn field_means(results: &Results, team: usize) -> Vec<f64> {
    let mut sums: std::collections::BTreeMap<usize, (f64, usize)> = std::collections::BTreeMap::new();
    for r in results.runs.iter().filter(|r| r.key.team == team) {
        let e = sums.entry(r.key.field).or_default();
        *e = (e.0 + r.outcome.steps as f64, e.1 + 1);
    }
    sums.values().map(|(s, n)| s / *n as f64).collect()
}

/// How a reduced copy's defaults (`copy`) disagree with the full scene's (`full`): a claim
/// whose verdict differs, or a team whose mean steps to the stop in the full scene lies
/// outside the copy's confidence interval of it (95 % jointly over the teams; over its fields'
/// means where it keeps a share of the fields). Empty where they agree.
pub fn disagreements(copy: (&Campaign, &Results), full: (&Campaign, &Results)) -> Vec<String> {
    let mut out = Vec::new();
    let (ours, theirs) = (claims(copy.0, copy.1), claims(full.0, full.1));
    for (i, c) in theirs.iter().enumerate() {
        // By name: a stated number computed from the fields (Alg 5's prediction) moves with them.
        match ours.get(i).filter(|x| x.what == c.what).or_else(|| ours.iter().find(|x| x.what == c.what)) {
            Some(x) if x.verdict != c.verdict => {
                out.push(format!("\"{}\": {} here ({}), {} in the full scene ({})", c.what, x.verdict, x.ours, c.verdict, c.ours))
            }
            Some(_) => {}
            None => out.push(format!("\"{}\": no row here", c.what)),
        }
    }
    // One interval a team, jointly at 95 % (Bonferroni): with 24 teams, 24 separate 95 %
    // intervals would miss a mean by chance in most copies. A copy that keeps a share of the
    // fields samples fields, and its runs on one field are alike: its interval is over its
    // fields' means (the full scene's mean over fields beside it), not over its runs.
    let teams = &full.0.file.scenario.teams;
    let level = 1.0 - 0.05 / teams.len().max(1) as f64;
    let by_field = copy.0.fields.len() < full.0.fields.len();
    let sample = |results: &Results, t| if by_field { field_means(results, t) } else { steps(results, t) };
    for (t, team) in teams.iter().enumerate() {
        let (xs, ys) = (sample(copy.1, t), sample(full.1, t));
        let (Some(a), Some(b), Some((lo, hi))) = (Summary::of(&xs), Summary::of(&ys), mean_interval(&xs, level)) else { continue };
        if b.mean < lo || b.mean > hi {
            out.push(format!(
                "{}: mean steps {:.1} (interval {lo:.1} – {hi:.1}{}) against the full scene's {:.1}",
                team.label(),
                a.mean,
                if by_field { format!(", over {} fields' means", a.n) } else { String::new() },
                b.mean
            ));
        }
    }
    out
}

/// A variant's mean steps beside the defaults': the difference with its 95 % confidence
/// interval, and Welch's p.
fn against_defaults(xs: &[f64], ys: &[f64]) -> String {
    let Some(m) = Summary::of(ys) else { return "–".into() };
    if xs == ys {
        return format!("{:.1} (the same runs)", m.mean);
    }
    let p = welch(xs, ys).map_or("–".to_string(), |w| PValue(w.2).to_string());
    match difference_ci95(xs, ys) {
        Some((d, (lo, hi))) => format!("{:.1} (Δ {d:+.1}, 95 % CI {lo:+.1} – {hi:+.1}; p {p})", m.mean),
        None => format!("{:.1} (Δ –; p {p})", m.mean),
    }
}

/// The markdown of the ablation of `variants` (the first is the defaults); `whole` names the
/// scale of the campaigns against the scene's own, `probes` the reduced copies held against
/// the full scene before it (none where no full scene was at hand).
pub fn ablation_md(variants: &[Variant], whole: &str, probes: &[Probe]) -> String {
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
    if !probes.is_empty() {
        let _ = writeln!(
            md,
            "## The scale, held against the full scene\n\nA reduced copy is used only where its defaults agree with the full scene: every claim's verdict the same, and every team's mean steps to the stop in the full scene inside the copy's confidence interval (95 % jointly over the teams, Bonferroni; over the copy's fields' means where it keeps a share of the fields, since runs on one field are alike). The scale doubles until they agree (at scale 1 the defaults are the full scene itself).\n"
        );
        for p in probes {
            if p.disagreements.is_empty() {
                let _ = writeln!(md, "- scale {}: agrees", p.scale);
            } else {
                let _ = writeln!(md, "- scale {}: **disagrees** — {}", p.scale, p.disagreements.join("; "));
            }
        }
        if probes.last().is_some_and(|p| !p.disagreements.is_empty()) {
            let _ = writeln!(
                md,
                "\n**The copy below still disagrees with the full scene** (the largest scale allowed was reached): read its defaults row beside the full scene's report, and its variants as rough."
            );
        }
        md.push('\n');
    }
    let all: Vec<Vec<Claim>> = variants.iter().map(|v| claims(v.campaign, v.results)).collect();
    if !all[0].is_empty() {
        let _ = writeln!(md, "## Claims\n");
        for (i, c) in all[0].iter().enumerate() {
            let _ = writeln!(
                md,
                "### {}\n\nDissertation: {}\n\n| readings | usar | difference | verdict |\n| --- | --- | --- | --- |",
                c.what, c.dissertation
            );
            for (v, cs) in variants.iter().zip(&all) {
                // A variant's claims in the defaults' order; matched by name where the order differs.
                let same = cs.get(i).filter(|x| x.what == c.what).or_else(|| cs.iter().find(|x| x.what == c.what));
                match same {
                    // A stated number computed from the fields (Alg 5's prediction) moves with them.
                    Some(x) if x.dissertation != c.dissertation => {
                        _ = writeln!(
                            md,
                            "| {} | {} (dissertation's, here: {}) | {} | {} |",
                            v.label, x.ours, x.dissertation, x.difference, x.verdict
                        )
                    }
                    Some(x) => _ = writeln!(md, "| {} | {} | {} | {} |", v.label, x.ours, x.difference, x.verdict),
                    None => _ = writeln!(md, "| {} | – | – | – |", v.label),
                }
            }
            md.push('\n');
        }
    }
    let _ = writeln!(
        md,
        "## Steps to the stop, per team\n\nMean steps until each run stopped (its stop rule: {:?}); in brackets the difference from the defaults with its 95 % confidence interval (Welch), and Welch's two-sided p.\n",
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
                let ys = steps(v.results, t);
                if std::ptr::eq(v, base) {
                    return Summary::of(&ys).map_or("–".into(), |m| format!("{:.1}", m.mean));
                }
                against_defaults(&steps(base.results, t), &ys)
            })
            .collect();
        let _ = writeln!(md, "| {} | {} |", v.label, cells.join(" | "));
    }
    md
}
