//! What the dissertation states for each of its experiments, keyed by the scene's name
//! (`scenes/<name>.ron`), in the order the report lists them.

use super::spec::ClaimSpec::{self, *};
use super::spec::Metric;
use crate::strategy::Algorithm;

/// Every scene with claims and its claims; a scene not here (one's own) has none.
pub(super) const REGISTRY: &[(&str, &[ClaimSpec])] = &[
    ("fig3_5_fdp_vs_brw", FIG3_5),
    ("fig3_5_any_fdp", FIG3_5),
    ("fig3_8_tree_ant_brw_oracle", FIG3_8),
    ("fig5_1_discovery_33", FIG5_1),
    ("sec5_3_bm_completion_with_error", SEC5_3),
    ("fig5_4_odometry_error", FIG5_4),
    ("fig6_13_tech1_50", FIG6_13_14),
    ("fig6_14_tech2_50", FIG6_13_14),
    ("fig6_15_tech1_100", FIG6_15),
    ("fig6_16_kidnap", FIG6_16),
    ("fig6_17_18_percentage", FIG6_17_18),
    ("table6_3_6_4_efficiency", TABLE6_3_6_4),
    ("fig7_2_team_size", FIG7_2),
    ("sec8_1_1_pvalues", SEC8_1_1),
    ("fig7_1_multiagent", FIG7_1),
    ("sec5_4_2_frontier_reach", SEC5_4_2),
    ("fig4_4_oracle_vs_predicted", FIG4_4),
    ("fig4_2_4_3_psd_regression", FIG4_2_4_3),
    ("sec4_3_2_estimate_params", SEC4_3_2),
];

/// §3.2.2, Fig 3.5: BRW's discovery time rises with FDP and falls with FDO.
const FIG3_5: &[ClaimSpec] = &[
    Correlation { algorithm: Algorithm::Brw, against: "fdp", stated: "positive (§3.2.2, Fig 3.5)", positive: true },
    Correlation { algorithm: Algorithm::Brw, against: "fdo", stated: "negative (§3.2.2, Fig 3.5)", positive: false },
];

/// Fig 3.8: ANT's and TREE's discovery times rise with FDP.
const FIG3_8: &[ClaimSpec] = &[
    Correlation { algorithm: Algorithm::Ant, against: "fdp", stated: "rises with FDP (Fig 3.8)", positive: true },
    Correlation { algorithm: Algorithm::Tree, against: "fdp", stated: "rises with FDP (Fig 3.8)", positive: true },
];

/// Fig 5.1: B&M the fastest after the Oracle; DAEA very close to the Oracle and significantly
/// faster than BRW.
const FIG5_1: &[ClaimSpec] = &[
    FastestIs { what: "fastest team after the Oracle", stated: "B&M", algorithm: Algorithm::BrickMortar },
    Together(&[
        CloseTo {
            what: "DAEA against the Oracle",
            stated: "\"very close\"",
            a: Algorithm::Daea,
            b: Algorithm::Oracle,
            of: "the Oracle's time",
        },
        FasterThan {
            what: "DAEA against BRW",
            stated: "significantly faster, p < 0.008",
            a: Algorithm::Daea,
            b: Algorithm::Brw,
            of: "BRW's time",
            difference: "see the Welch table",
        },
    ]),
];

/// §5.3: B&M under the 6.6 % odometry error covers every cell in 17 runs of 100; Hybrid B&M
/// cannot promise it.
const SEC5_3: &[ClaimSpec] = &[
    Share {
        what: "B&M runs covering every cell under the 6.6 % error",
        stated: "17 of 100 (17 %)",
        algorithm: Algorithm::BrickMortar,
        metric: Metric::Completed,
        percent: Some(17.0),
    },
    Share {
        what: "Hybrid B&M runs covering every cell",
        stated: "\"cannot promise a full coverage\"",
        algorithm: Algorithm::HybridBrickMortar,
        metric: Metric::Completed,
        percent: None,
    },
];

/// Fig 5.4: EDAEA copes with the odometry error better than Hybrid B&M.
const FIG5_4: &[ClaimSpec] = &[Pair {
    what: "EDAEA against Hybrid B&M",
    stated: "EDAEA deals with the uncertainty better",
    a: (Algorithm::Edaea, "EDAEA"),
    b: (Algorithm::HybridBrickMortar, "Hybrid B&M"),
    b_short: "Hybrid",
}];

/// §6.2.6, Fig 6.13–6.14: TeSLiSMA teams cover a 50×50 field faster than one EDAEA agent,
/// and a team of 12 always covers it.
const FIG6_13_14: &[ClaimSpec] = &[
    OneAgainstTeams {
        what: "full-coverage time, one EDAEA agent against TeSLiSMA teams of 4 and 12 (50x50)",
        stated: "the teams faster than the single agent (§6.2.6)",
        one: (Algorithm::Edaea, 1, "EDAEA"),
        teams: &[(Algorithm::Teslisma, 4, "TeSLiSMA"), (Algorithm::Teslisma, 12, "TeSLiSMA")],
        metric: Metric::FullCoverage,
    },
    OneAgainstTeams {
        what: "95 %-coverage time, the same teams",
        stated: "not stated; §6.6 sends more agents where less than 95 % is explored",
        one: (Algorithm::Edaea, 1, "EDAEA"),
        teams: &[(Algorithm::Teslisma, 4, "TeSLiSMA"), (Algorithm::Teslisma, 12, "TeSLiSMA")],
        metric: Metric::NinetyFivePercent,
    },
    EveryRunCovers {
        what: "TeSLiSMA-12 runs reaching full coverage",
        stated: "every run (Fig 6.13–6.14)",
        algorithm: Algorithm::Teslisma,
        agents: 12,
    },
];

/// §6.3, Fig 6.15: 30 agents cover 100×100 in about 12 hours.
const FIG6_15: &[ClaimSpec] = &[
    Hours {
        what: "full-coverage time of 30 agents on 100x100",
        stated: "about 12 hours (§6.3)",
        algorithm: Algorithm::Teslisma,
        agents: 30,
        metric: Metric::FullCoverage,
        hours: 12.0,
    },
    Hours {
        what: "95 %-coverage time of 30 agents on 100x100, against the full-coverage claim",
        stated: "about 12 hours to full coverage (§6.3; §6.6's 95 %)",
        algorithm: Algorithm::Teslisma,
        agents: 30,
        metric: Metric::NinetyFivePercent,
        hours: 12.0,
    },
];

/// §6.3.2, Fig 6.16: a kidnapped agent recovers in 47 steps on average, 54 at most.
const FIG6_16: &[ClaimSpec] =
    &[KidnapRecovery { stated_mean: "47 steps once the team has spread (§6.3.2)", mean: 47.0, stated_longest: "54 steps", longest: 54.0 }];

/// §6.4, Fig 6.17–6.18: 60 % coverage in under 530 steps at every complexity level.
const FIG6_17_18: &[ClaimSpec] = &[
    GroupMeans {
        what: "steps to 60 % coverage, 8 agents on 50x50 (three levels)",
        stated: "under 530 steps on every field (§6.4)",
        algorithm: Algorithm::Teslisma,
        agents: 8,
        groups: 0..3,
        metric: Metric::SixtyPercent,
    },
    GroupMeans {
        what: "steps to 60 % coverage, 26 agents on 100x100 (three levels)",
        stated: "under 530 steps on every field (§6.4)",
        algorithm: Algorithm::Teslisma,
        agents: 26,
        groups: 3..6,
        metric: Metric::SixtyPercent,
    },
];

/// Tables 6.3–6.4: TeSLiSMA's exploration efficiency against TREE's.
const TABLE6_3_6_4: &[ClaimSpec] = &[
    Efficiency {
        what: "Q_EE, 24 agents",
        stated: "TeSLiSMA 2.48, TREE 1.37 \"m²/hour\" (Table 6.3)",
        agents: 24,
        group: 0,
        a: (Algorithm::Teslisma, "TeSLiSMA"),
        b: (Algorithm::Tree, "TREE"),
        stated_q: (2.48, 1.37),
    },
    Efficiency {
        what: "Q_EE, 8 agents",
        stated: "TeSLiSMA 2.61, TREE 1.24 \"m²/hour\" (Table 6.4)",
        agents: 8,
        group: 1,
        a: (Algorithm::Teslisma, "TeSLiSMA"),
        b: (Algorithm::Tree, "TREE"),
        stated_q: (2.61, 1.24),
    },
];

/// §7.1, Fig 7.2: Hybrid B&M and EANT change most with team size.
const FIG7_2: &[ClaimSpec] = &[
    TeamSize {
        what: "HybridBrickMortar discovery with 5 and with 20 agents",
        stated: "Hybrid B&M and EANT change most with team size (§7.1)",
        algorithm: Algorithm::HybridBrickMortar,
        small: 5,
        large: 20,
        metric: Metric::Discovery,
    },
    TeamSize {
        what: "Eant discovery with 5 and with 20 agents",
        stated: "Hybrid B&M and EANT change most with team size (§7.1)",
        algorithm: Algorithm::Eant,
        small: 5,
        large: 20,
        metric: Metric::Discovery,
    },
    TeamSize {
        what: "Teslisma discovery with 5 and with 20 agents",
        stated: "Hybrid B&M and EANT change most with team size (§7.1)",
        algorithm: Algorithm::Teslisma,
        small: 5,
        large: 20,
        metric: Metric::Discovery,
    },
];

/// §8.1.1: TeSLiSMA faster than Hybrid B&M at each complexity level.
const SEC8_1_1: &[ClaimSpec] =
    &[WelchPerGroup { a: "Hybrid B&M", a_short: "Hybrid", b: "TeSLiSMA", stated_p: &["< 0.2", "< 0.023", "< 0.042"], section: "§8.1.1" }];

/// §7.1, Fig 7.1: TeSLiSMA the fastest of 10 agents under the 6.6 % odometry error; EANT
/// very close to Hybrid B&M.
const FIG7_1: &[ClaimSpec] = &[
    FastestAgainst {
        what: "fastest team to the first victim, 10 agents, 6.6 % odometry error",
        stated: "TeSLiSMA (§7.1, Fig 7.1)",
        algorithm: Algorithm::Teslisma,
        name: "TeSLiSMA",
    },
    Pair {
        what: "EANT against Hybrid B&M",
        stated: "very close (§7.1)",
        a: (Algorithm::Eant, "EANT"),
        b: (Algorithm::HybridBrickMortar, "Hybrid B&M"),
        b_short: "Hybrid",
    },
];

/// §5.4.2: 77.6 % of EDAEA's information episodes (48 points, 4 actions) reach new ground.
const SEC5_4_2: &[ClaimSpec] = &[Share {
    what: "information episodes reaching new ground (48 points, 4 actions)",
    stated: "77.6 %",
    algorithm: Algorithm::Edaea,
    metric: Metric::FrontierReach,
    percent: Some(77.6),
}];

/// Fig 4.4: BRW against the benchmark's prediction; the lone Oracle far faster than TREE and
/// ANT teams.
const FIG4_4: &[ClaimSpec] = &[
    Prediction {
        what: "BRW discovery predicted by the benchmark (W = (64, 42)), mean over the fields",
        algorithm: Algorithm::Brw,
        measured: "5 BRW agents",
    },
    Lone {
        what: "the lone Oracle against 5 TREE and 5 ANT agents",
        stated: "the Oracle far faster (\"perform poorly\")",
        one: (Algorithm::Oracle, "Oracle"),
        others: &[(Algorithm::Tree, "TREE"), (Algorithm::Ant, "ANT")],
    },
];

/// Fig 4.2–4.3, eq 4.13: the benchmark's W = (64, 42).
const FIG4_2_4_3: &[ClaimSpec] = &[BenchmarkFit { stated: "(64, 42)", w: (64.0, 42.0) }];

/// §4.3.2: n = 7 and P̄ = 0.83.
const SEC4_3_2: &[ClaimSpec] = &[EstimateParams { n: 7, p_bar: 0.83 }];
