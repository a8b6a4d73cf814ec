//! The kinds of claim the dissertation makes, each with what it states and how ours is measured.
//! A team is picked by its algorithm (the scenario's first team of it) or by its algorithm and
//! agent count ([`Pick`]).

use crate::metrics::RunOutcome;
use crate::strategy::Algorithm;

/// A measure of one run, averaged over the runs of a team that reached it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Metric {
    /// Steps to the first victim (Fig 3.5, 5.1, 7.1).
    Discovery,
    /// Steps to full coverage (Fig 6.13–6.15).
    FullCoverage,
    /// Steps to 60 % coverage (§6.4).
    SixtyPercent,
    /// 1 for a run that stood on every reachable cell, else 0 (§5.3).
    Completed,
    /// The share of EDAEA's information episodes that reached new ground (§5.4.2).
    FrontierReach,
    /// The reward per step by eq 5.1 over the team (Fig 5.2; the summed reward grows with a
    /// run's length, so a figure of "earned rewards" across teams can only mean the rate).
    Reward,
}

impl Metric {
    pub(super) fn of(self, o: &RunOutcome) -> Option<f64> {
        match self {
            Self::Discovery => o.first_discovery_step.map(|s| s as f64),
            Self::FullCoverage => o.reached(1.0).map(|s| s as f64),
            Self::SixtyPercent => o.reached(0.6).map(|s| s as f64),
            Self::Completed => Some((o.coverage >= 1.0) as u32 as f64),
            Self::FrontierReach => o.frontier_reach_share(),
            Self::Reward => o.reward_per_step(),
        }
    }

    /// What a run that this metric counts did, for "found the victim in 0 of 400 runs".
    pub(super) fn event(self) -> &'static str {
        match self {
            Self::Discovery => "found the victim",
            Self::FullCoverage => "covered every cell",
            Self::SixtyPercent => "reached 60 % coverage",
            Self::Completed => "ended",
            Self::FrontierReach => "had an information episode",
            Self::Reward => "took a step",
        }
    }
}

/// A team a claim reads: the scenario's first team of `algorithm`, or its team of `agents`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Pick {
    pub algorithm: Algorithm,
    pub agents: Option<u32>,
    /// The name the claim gives it ("TeSLiSMA"); a sized pick prints as "TeSLiSMA-12".
    pub name: &'static str,
}

/// The first team of `algorithm`, named `name`.
pub(super) const fn first(algorithm: Algorithm, name: &'static str) -> Pick {
    Pick { algorithm, agents: None, name }
}

/// The team of `agents` agents of `algorithm`, named `name`.
pub(super) const fn sized(algorithm: Algorithm, agents: u32, name: &'static str) -> Pick {
    Pick { algorithm, agents: Some(agents), name }
}

impl Pick {
    pub(super) fn label(self) -> String {
        match self.agents {
            Some(n) => format!("{}-{n}", self.name),
            None => self.name.to_string(),
        }
    }
}

/// The fields a claim reads.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Fields {
    All,
    /// The scenario's field group (its `fields` entry).
    Group(usize),
    /// The fields whose FDP is above the bound ("for FDP > 2.65").
    FdpAbove(f64),
}

/// What a claim states of one quantity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Expect {
    /// A stated number, and the precision the text gives it (0 for 15 % alone).
    Near { value: f64, precision: f64 },
    /// A direction: below the bound.
    Below(f64),
    /// A direction: above the bound.
    Above(f64),
    /// A direction: at least the bound (100 % for "every run").
    AtLeast(f64),
}

/// How two teams' times are stated to relate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Relation {
    /// `a` faster than `b`, significantly.
    Faster,
    /// `a` "very close" to `b`: within 15 % of its time.
    Close,
    /// `a`'s gain over `b` "small": its time at least 85 % of `b`'s (no gain at all is small).
    SmallGain,
}

/// One stated result and how ours is computed. `what` and `stated` are the claim's first two
/// columns as the report prints them; `stated` ends with the section and the seed line.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum ClaimSpec {
    /// Pearson r of the team's per-field mean discovery against `against` (`"fdp"` or
    /// `"fdo"`), expected positive or not, significant at 5 %.
    Correlation { algorithm: Algorithm, against: &'static str, stated: &'static str, positive: bool },
    /// The best team but the Oracle is `team`'s — the lowest mean of `metric` on `fields`, or the
    /// highest where `highest` — significantly ahead of the next.
    Best { what: &'static str, stated: &'static str, team: Pick, metric: Metric, fields: Fields, highest: bool },
    /// The longest (`max`) or shortest run's `metric` on `fields`, in steps or `in_hours`,
    /// against `expect`.
    Extreme {
        what: &'static str,
        stated: &'static str,
        team: Pick,
        metric: Metric,
        fields: Fields,
        max: bool,
        in_hours: bool,
        expect: Expect,
    },
    /// Two teams' means of `metric` on `fields`, `a`'s as a multiple of `b`'s, against the
    /// `relation`.
    Compare { what: &'static str, stated: &'static str, a: Pick, b: Pick, metric: Metric, fields: Fields, relation: Relation },
    /// The team's mean of a 0–1 metric as a percentage, against `expect` (in percent).
    Share { what: &'static str, stated: &'static str, team: Pick, metric: Metric, expect: Expect },
    /// A single agent's mean of `metric` against teams', each team stated to be faster.
    OneAgainstTeams { what: &'static str, stated: &'static str, one: Pick, teams: &'static [Pick], metric: Metric },
    /// A lone agent's mean discovery far below other teams': a sanity check.
    Lone { what: &'static str, stated: &'static str, one: Pick, others: &'static [Pick] },
    /// Kidnap recovery (§6.3.2): the mean over the kidnaps at step `from` or later against
    /// `mean`; the longest of every kidnap against `longest`, a kidnap never recovered
    /// counting as longer than any.
    KidnapRecovery { stated_mean: &'static str, mean: f64, stated_longest: &'static str, longest: f64, from: u64 },
    /// The team's mean of a step `metric` in hours (36 s a step, §3.1) on `fields`, against
    /// `expect` (in hours).
    Hours { what: &'static str, stated: &'static str, team: Pick, metric: Metric, fields: Fields, expect: Expect },
    /// The team's mean of `metric` within each field group of `groups`, each against `expect`.
    GroupMeans { what: &'static str, stated: &'static str, team: Pick, groups: std::ops::Range<usize>, metric: Metric, expect: Expect },
    /// Tables 6.3–6.4: Q_EE and R_SC of two teams of `agents` on field group `group`; `a`
    /// stated the more efficient, with Q_EE `stated_q`.
    Efficiency {
        what: &'static str,
        stated: &'static str,
        agents: u32,
        group: usize,
        a: (Algorithm, &'static str),
        b: (Algorithm, &'static str),
        stated_q: (f64, f64),
    },
    /// `algorithm`'s change of `metric` from `small` to `large` agents is among the
    /// `among` largest of the scenario's algorithms (the relative change, significant).
    TeamSize { what: &'static str, stated: &'static str, algorithm: Algorithm, small: u32, large: u32, among: usize, metric: Metric },
    /// `algorithm`'s `metric` over team `sizes`: falling up to `turn` agents, rising after it,
    /// each step significant.
    SizeCurve { what: &'static str, stated: &'static str, algorithm: Algorithm, sizes: &'static [u32], turn: u32, metric: Metric },
    /// Welch's test of `b` against `a` within each field group, `b` stated faster at the
    /// p-value stated for that level: significant at 5 %, or at the stated bound where the
    /// text itself claims less (§8.1.1's level 1, p < 0.2).
    WelchPerGroup { a: Pick, b: Pick, stated_p: &'static [f64], section: &'static str },
    /// Mean discovery against the benchmark's prediction with the dissertation's W (Alg 5)
    /// averaged over the fields; `measured` says which team it is.
    Prediction { what: &'static str, algorithm: Algorithm, measured: &'static str },
    /// W of eq 4.13 fitted by least squares to the first BRW team, against `w` (`stated`).
    BenchmarkFit { stated: &'static str, w: (f64, f64) },
    /// §4.3.2's n and P̄ re-derived for every team, and P̄ again with n fixed at the stated n.
    EstimateParams { n: u32, p_bar: f64 },
}
