//! The kinds of claim the dissertation makes, each with what it states and how ours is measured.
//! A team is named by its algorithm (the scenario's first team of it) or, where the claim is
//! about team sizes, by its algorithm and agent count.

use crate::metrics::RunOutcome;
use crate::strategy::Algorithm;

/// A measure of one run, averaged over a team's runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Metric {
    /// Steps to the first victim (Fig 3.5, 5.1, 7.1).
    Discovery,
    /// Steps to full coverage (Fig 6.13–6.15).
    FullCoverage,
    /// Steps to 60 % coverage (§6.4).
    SixtyPercent,
    /// Steps to 95 % coverage (§6.6: "if less than 95 % … is explored", more agents are sent).
    NinetyFivePercent,
    /// 1 for a run that stood on every reachable cell, else 0 (§5.3).
    Completed,
    /// The share of EDAEA's information episodes that reached new ground (§5.4.2).
    FrontierReach,
}

impl Metric {
    pub(super) fn of(self, o: &RunOutcome) -> Option<f64> {
        match self {
            Self::Discovery => o.first_discovery_step.map(|s| s as f64),
            Self::FullCoverage => o.coverage_steps[4].map(|s| s as f64),
            Self::SixtyPercent => o.coverage_steps[1].map(|s| s as f64),
            Self::NinetyFivePercent => o.coverage_steps[3].map(|s| s as f64),
            Self::Completed => Some((o.coverage >= 1.0) as u32 as f64),
            Self::FrontierReach => o.frontier_reach_share(),
        }
    }
}

/// A team of `agents` agents of an algorithm, with the name the claim gives it.
pub(super) type SizedTeam = (Algorithm, u32, &'static str);

/// One stated result and how ours is computed. `what` and `stated` are the claim's first two
/// columns as the report prints them.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum ClaimSpec {
    /// Pearson r of the team's per-field mean discovery against `against` (`"fdp"` or
    /// `"fdo"`), expected positive or not, significant at 5 %.
    Correlation { algorithm: Algorithm, against: &'static str, stated: &'static str, positive: bool },
    /// The fastest team to the first victim but the Oracle is `algorithm`'s, stated as `stated`.
    FastestIs { what: &'static str, stated: &'static str, algorithm: Algorithm },
    /// The fastest team to the first victim but the Oracle, beside `algorithm`'s (named `name`).
    FastestAgainst { what: &'static str, stated: &'static str, algorithm: Algorithm, name: &'static str },
    /// Mean discovery of `a` as a multiple of `b`'s (`of`, e.g. "the Oracle's time"), and
    /// how many steps more.
    CloseTo { what: &'static str, stated: &'static str, a: Algorithm, b: Algorithm, of: &'static str },
    /// Mean discovery of `a` as a multiple of `b`'s (`of`), the significance left to `difference`.
    FasterThan { what: &'static str, stated: &'static str, a: Algorithm, b: Algorithm, of: &'static str, difference: &'static str },
    /// Two teams' mean discovery side by side, `a`'s as a multiple of `b`'s (`b_short` its
    /// short name).
    Pair { what: &'static str, stated: &'static str, a: (Algorithm, &'static str), b: (Algorithm, &'static str), b_short: &'static str },
    /// Claims the dissertation makes together: all of them, or none when one cannot be made.
    Together(&'static [ClaimSpec]),
    /// The team's mean of a 0–1 metric as a percentage, against `percent` when one is stated.
    Share { what: &'static str, stated: &'static str, algorithm: Algorithm, metric: Metric, percent: Option<f64> },
    /// The share of the team's runs covering every cell, stated to be all; 0 % without runs.
    EveryRunCovers { what: &'static str, stated: &'static str, algorithm: Algorithm, agents: u32 },
    /// A single agent's mean of `metric` against teams', the last team's as a multiple of it.
    OneAgainstTeams { what: &'static str, stated: &'static str, one: SizedTeam, teams: &'static [SizedTeam], metric: Metric },
    /// A lone agent's mean discovery against other teams', theirs as multiples of it.
    Lone { what: &'static str, stated: &'static str, one: (Algorithm, &'static str), others: &'static [(Algorithm, &'static str)] },
    /// Every run's kidnap recovery (§5.7): the mean against `mean`, the longest against `longest`.
    KidnapRecovery { stated_mean: &'static str, mean: f64, stated_longest: &'static str, longest: f64 },
    /// The team's mean of a step `metric` in hours (36 s a step, §3.1) against `hours`.
    Hours { what: &'static str, stated: &'static str, algorithm: Algorithm, agents: u32, metric: Metric, hours: f64 },
    /// The team's mean of `metric` within each field group of `groups`.
    GroupMeans {
        what: &'static str,
        stated: &'static str,
        algorithm: Algorithm,
        agents: u32,
        groups: std::ops::Range<usize>,
        metric: Metric,
    },
    /// Tables 6.3–6.4: Q_EE and R_SC of two teams of `agents` on field group `group`, the
    /// ratio of their Q_EE against the stated values' (`stated_q`).
    Efficiency {
        what: &'static str,
        stated: &'static str,
        agents: u32,
        group: usize,
        a: (Algorithm, &'static str),
        b: (Algorithm, &'static str),
        stated_q: (f64, f64),
    },
    /// One algorithm's mean of `metric` with `small` and with `large` agents.
    TeamSize { what: &'static str, stated: &'static str, algorithm: Algorithm, small: u32, large: u32, metric: Metric },
    /// Welch's test of `b` against `a` within each field group (the scenario's two teams),
    /// beside the p-value stated for that level.
    WelchPerGroup { a: &'static str, a_short: &'static str, b: &'static str, stated_p: &'static [&'static str], section: &'static str },
    /// Mean discovery against the benchmark's prediction with the dissertation's W (Alg 5)
    /// averaged over the fields; `measured` says which team it is.
    Prediction { what: &'static str, algorithm: Algorithm, measured: &'static str },
    /// W of eq 4.13 fitted by least squares to the first BRW team, against `w` (`stated`).
    BenchmarkFit { stated: &'static str, w: (f64, f64) },
    /// §4.3.2's n and P̄ re-derived for every team, and P̄ again with n fixed at the stated n.
    EstimateParams { n: u32, p_bar: f64 },
}
