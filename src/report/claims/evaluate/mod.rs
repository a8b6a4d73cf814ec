//! Ours beside each kind of claim: one small evaluator per [`ClaimSpec`] variant, each judged
//! by the one rule ([`super::verdict`]). Every claim gives its rows, always: a claim whose
//! team is missing, or whose team never reached what it measures, is a row saying so, judged
//! *not*.

mod fits;
mod measures;
mod teams;

use super::Claim;
use super::spec::{ClaimSpec, Expect, Fields, Metric, Pick};
use super::verdict::{Evidence, Verdict, within};
use crate::campaign::{Campaign, Results};
use crate::metrics::RunOutcome;
use crate::stats::{Summary, welch};
use crate::strategy::Algorithm;

/// A finished campaign as the claims read it.
pub(super) struct View<'a> {
    pub(super) campaign: &'a Campaign,
    pub(super) results: &'a Results,
}

/// Why a claim could not be measured, and the runs it looked at ("eant-5 0/100").
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Unmeasured {
    why: String,
    runs: String,
}

impl Unmeasured {
    fn new(why: impl Into<String>) -> Self {
        Self { why: why.into(), runs: String::new() }
    }

    /// The claim's row: not reproduced, with the reason as ours.
    fn row(self, what: &str, stated: &str) -> Claim {
        Claim {
            what: what.into(),
            dissertation: stated.into(),
            ours: self.why,
            difference: "–".into(),
            verdict: Verdict::Not,
            runs: self.runs,
        }
    }
}

type Measure<T> = std::result::Result<T, Unmeasured>;

/// A team's mean of a metric over the runs that reached it, with the runs themselves.
#[derive(Debug, Clone)]
pub(super) struct Measured {
    /// The team's index in the scenario, the name the claim gives it and its own label.
    team: usize,
    label: String,
    team_label: String,
    samples: Vec<f64>,
    mean: f64,
    runs: usize,
}

impl Measured {
    fn reached(&self) -> usize {
        self.samples.len()
    }

    /// " over N of M runs" where some runs never reached what is measured, else nothing: a
    /// mean over a few lucky runs must not read as a team's time.
    fn over(&self) -> String {
        if self.reached() == self.runs { String::new() } else { format!(" over {} of {} runs", self.reached(), self.runs) }
    }

    /// The mean in steps, with [`Self::over`].
    fn steps(&self) -> String {
        format!("{:.1} steps{}", self.mean, self.over())
    }

    /// `claims.csv`'s account of the runs: "team N/M".
    fn runs_cell(&self) -> String {
        format!("{} {}/{}", self.team_label, self.reached(), self.runs)
    }
}

/// `claims.csv`'s runs column for the means a claim rests on.
fn runs_of<'a>(ms: impl IntoIterator<Item = &'a Measured>) -> String {
    ms.into_iter().map(Measured::runs_cell).collect::<Vec<_>>().join("; ")
}

/// Welch's two-sided p of `xs` against `ys`; 1 where it cannot be tested (fewer than two
/// values), 0 for two samples without spread that differ.
fn p_welch(xs: &[f64], ys: &[f64]) -> f64 {
    match welch(xs, ys) {
        Some((_, _, p)) => p,
        None if xs.len() >= 2 && ys.len() >= 2 && xs[0] != ys[0] => 0.0,
        None => 1.0,
    }
}

/// `ours` against what the claim `expect`s of it: the evidence and the difference column.
/// `unit` follows each number ("%", " h", " steps").
fn expected(ours: f64, expect: Expect, unit: &str) -> (Evidence, String) {
    match expect {
        Expect::Near { value, precision } => {
            let ok = within(ours, value, precision);
            (Evidence::numbers(1, ok as usize), format!("{}{unit} ({:.2} × the stated)", signed(ours - value, 1), ours / value))
        }
        Expect::Below(b) => (Evidence::direction(ours < b, None), format!("{} {b}{unit}", if ours < b { "below" } else { "not below" })),
        Expect::Above(b) => (Evidence::direction(ours > b, None), format!("{} {b}{unit}", if ours > b { "above" } else { "not above" })),
        Expect::AtLeast(b) => (Evidence::direction(ours >= b, None), format!("{} {b}{unit}", if ours >= b { "at least" } else { "below" })),
    }
}

/// A claim's row.
fn claim(what: &str, dissertation: &str, ours: String, difference: String, verdict: Verdict, runs: String) -> Claim {
    Claim { what: what.into(), dissertation: dissertation.into(), ours, difference, verdict, runs }
}

impl View<'_> {
    /// The team a pick names: the first of its algorithm, or the one of its size.
    fn team(&self, pick: Pick) -> Measure<usize> {
        let teams = &self.campaign.file.scenario.teams;
        teams
            .iter()
            .position(|t| t.algorithm == pick.algorithm && pick.agents.is_none_or(|n| t.agents == n))
            .ok_or_else(|| Unmeasured::new(format!("no {} team in this campaign", pick.label())))
    }

    /// The team of `a` with `agents` agents.
    fn sized(&self, a: Algorithm, agents: u32) -> Option<usize> {
        self.campaign.file.scenario.teams.iter().position(|t| t.algorithm == a && t.agents == agents)
    }

    /// The outcomes of team `t` on `fields`.
    fn outcomes(&self, t: usize, fields: Fields) -> impl Iterator<Item = &RunOutcome> {
        let all = &self.campaign.fields;
        let on = move |f: usize| match fields {
            Fields::All => true,
            Fields::Group(g) => all[f].group == g,
            Fields::FdpAbove(x) => all[f].complexity.fdp > x,
        };
        self.results.runs.iter().filter(move |r| r.key.team == t && on(r.key.field)).map(|r| &r.outcome)
    }

    /// Team `t`'s `f` over the runs on `fields` that reached it, named `label`.
    fn measure_team(
        &self,
        t: usize,
        label: String,
        fields: Fields,
        event: &str,
        f: impl Fn(&RunOutcome) -> Option<f64>,
    ) -> Measure<Measured> {
        let (mut samples, mut runs) = (Vec::new(), 0);
        for o in self.outcomes(t, fields) {
            runs += 1;
            samples.extend(f(o));
        }
        let place = match fields {
            Fields::All => String::new(),
            Fields::Group(g) => format!(" on fields[{g}]"),
            Fields::FdpAbove(x) => format!(" on the fields of FDP > {x}"),
        };
        let team_label = self.campaign.file.scenario.teams[t].label();
        let Some(s) = Summary::of(&samples) else {
            return Err(Unmeasured { why: format!("{label} {event} in 0 of {runs} runs{place}"), runs: format!("{team_label} 0/{runs}") });
        };
        Ok(Measured { team: t, label, team_label, mean: s.mean, samples, runs })
    }

    /// A pick's mean of `metric` on `fields`.
    fn measure(&self, pick: Pick, fields: Fields, metric: Metric) -> Measure<Measured> {
        self.measure_team(self.team(pick)?, pick.label(), fields, metric.event(), |o| metric.of(o))
    }

    /// Our rows of `spec`, in the order the report lists them.
    pub(super) fn evaluate(&self, spec: &ClaimSpec) -> Vec<Claim> {
        use ClaimSpec::*;
        let (what, stated, got): (String, &str, Measure<Claim>) = match *spec {
            KidnapRecovery { stated_mean, mean, stated_longest, longest, from } => {
                return self.kidnap_recovery(stated_mean, mean, stated_longest, longest, from);
            }
            WelchPerGroup { a, b, stated_p, section } => return self.welch_per_group(a, b, stated_p, section),
            BenchmarkFit { stated, w } => return self.benchmark_fit(stated, w),
            EstimateParams { n, p_bar } => return self.estimate_params(n, p_bar),
            Correlation { algorithm, against, stated, positive } => {
                let what = format!("{} mean discovery against {}", algorithm.name(), against.to_uppercase());
                let got = self.correlation(&what, algorithm, against, stated, positive);
                (what, stated, got)
            }
            Prediction { what, algorithm, measured } => return vec![self.prediction(what, algorithm, measured)],
            Best { what, stated, team, metric, fields, highest } => {
                (what.into(), stated, self.best(what, stated, team, metric, fields, highest))
            }
            Extreme { what, stated, team, metric, fields, max, in_hours, expect } => {
                (what.into(), stated, self.extreme(what, stated, team, metric, fields, (max, in_hours), expect))
            }
            Compare { what, stated, a, b, metric, fields, relation } => {
                (what.into(), stated, self.compare(what, stated, (a, b), metric, fields, relation))
            }
            Share { what, stated, team, metric, expect } => (what.into(), stated, self.share(what, stated, team, metric, expect)),
            OneAgainstTeams { what, stated, one, teams, metric } => {
                (what.into(), stated, self.one_against_teams(what, stated, one, teams, metric))
            }
            Lone { what, stated, one, others } => (what.into(), stated, self.lone(what, stated, one, others)),
            Hours { what, stated, team, metric, fields, expect } => {
                (what.into(), stated, self.hours(what, stated, team, metric, fields, expect))
            }
            GroupMeans { what, stated, team, ref groups, metric, expect } => {
                (what.into(), stated, self.group_means(what, stated, team, groups.clone(), metric, expect))
            }
            Efficiency { what, stated, agents, group, a, b, stated_q } => {
                (what.into(), stated, self.efficiency(what, stated, agents, group, a, b, stated_q))
            }
            TeamSize { what, stated, algorithm, small, large, among, metric } => {
                (what.into(), stated, self.team_size(what, stated, algorithm, small, large, among, metric))
            }
            SizeCurve { what, stated, algorithm, sizes, turn, metric } => {
                (what.into(), stated, self.size_curve(what, stated, algorithm, sizes, turn, metric))
            }
        };
        vec![got.unwrap_or_else(|u| u.row(&what, stated))]
    }
}

/// `x` with its sign to `places` decimals, never "-0.0" for a difference that rounds to none.
pub(super) fn signed(x: f64, places: usize) -> String {
    let scale = 10f64.powi(places as i32);
    format!("{:+.*}", places, (x * scale).round() / scale + 0.0)
}

/// A share as the report prints it.
pub(super) fn pct(x: f64) -> String {
    format!("{:.1} %", 100.0 * x)
}

/// Steps as hours (a step is 36 s, §3.1).
pub(super) fn hours(steps: f64) -> f64 {
    steps * 36.0 / 3600.0
}
