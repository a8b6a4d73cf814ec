//! What the dissertation states for each of its experiments, keyed by the scene's name
//! (`scenes/<name>.ron`), in the order the report lists them. Each stated text ends with the
//! section and the line of the dissertation's text in `shared/seed/` it comes from.

use super::spec::ClaimSpec::{self, *};
use super::spec::{Expect, Fields, Metric, Relation, first, sized};
use crate::strategy::Algorithm;

/// Every scene with claims and its claims; a scene not here (one's own) has none.
pub(super) const REGISTRY: &[(&str, &[ClaimSpec])] = &[
    ("fig3_5_fdp_vs_brw", FIG3_5),
    ("fig3_5_any_fdp", FIG3_5),
    ("fig3_6_pmf", FIG3_6),
    ("fig3_8_tree_ant_brw_oracle", FIG3_8),
    ("fig5_1_discovery_33", FIG5_1),
    ("fig5_2_reward", FIG5_2),
    ("sec5_3_bm_completion_with_error", SEC5_3),
    ("fig5_4_odometry_error", FIG5_4),
    ("fig5_5_edaea_coverage", FIG5_5),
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

const fn steps(value: f64) -> Expect {
    Expect::Near { value, precision: 0.5 }
}

/// Hours stated to the second: 15 % decides.
const fn hours(value: f64) -> Expect {
    Expect::Near { value, precision: 0.0 }
}

/// §3.2.2, Fig 3.5: BRW's discovery time rises with FDP and falls with FDO.
const FIG3_5: &[ClaimSpec] = &[
    Correlation { algorithm: Algorithm::Brw, against: "fdp", stated: "positive (§3.2.2, Fig 3.5, l.844)", positive: true },
    Correlation { algorithm: Algorithm::Brw, against: "fdo", stated: "negative (§3.2.2, Fig 3.5, l.843)", positive: false },
];

/// §3.2.3, Fig 3.6: one BRW agent on three fields of rising FDP; the walk's longest run, and
/// the slots of 100 steps each field's runs use.
const FIG3_6: &[ClaimSpec] = &[
    Extreme {
        what: "the longest BRW run to the victim, three fields",
        stated: "1685 steps, \"the maximum time steps taken by the agents\" (§3.2.3, l.867)",
        team: first(Algorithm::Brw, "BRW"),
        metric: Metric::Discovery,
        fields: Fields::All,
        max: true,
        in_hours: false,
        expect: steps(1685.0),
    },
    Extreme {
        what: "the longest run on FD0 (FDP 2.494)",
        stated: "2 slots of 100 steps, ≤ 200 (Fig 3.6, l.875)",
        team: first(Algorithm::Brw, "BRW"),
        metric: Metric::Discovery,
        fields: Fields::Group(0),
        max: true,
        in_hours: false,
        expect: Expect::Below(201.0),
    },
    Extreme {
        what: "the longest run on FD1 (FDP 2.581)",
        stated: "8 slots, ≤ 800 steps (Fig 3.6, l.876)",
        team: first(Algorithm::Brw, "BRW"),
        metric: Metric::Discovery,
        fields: Fields::Group(1),
        max: true,
        in_hours: false,
        expect: Expect::Below(801.0),
    },
    Extreme {
        what: "the longest run on FD2 (FDP 2.658)",
        stated: "17 slots, ≤ 1700 steps (Fig 3.6, l.877)",
        team: first(Algorithm::Brw, "BRW"),
        metric: Metric::Discovery,
        fields: Fields::Group(2),
        max: true,
        in_hours: false,
        expect: Expect::Below(1701.0),
    },
];

/// Fig 3.8: ANT's and TREE's discovery times rise with FDP.
const FIG3_8: &[ClaimSpec] = &[
    Correlation { algorithm: Algorithm::Ant, against: "fdp", stated: "rises with FDP (§3.3, Fig 3.8, l.883)", positive: true },
    Correlation { algorithm: Algorithm::Tree, against: "fdp", stated: "rises with FDP (§3.3, Fig 3.8, l.883)", positive: true },
];

/// Fig 5.1: B&M the fastest after the Oracle; B&M and DAEA very close to the Oracle; DAEA
/// significantly faster than BRW, ANT and TREE.
const FIG5_1: &[ClaimSpec] = &[
    Best {
        what: "fastest team after the Oracle",
        stated: "B&M, \"the best performance among all other 5 strategies\" (§5.3, l.1338; the Oracle, \"our optimum search\", set apart)",
        team: first(Algorithm::BrickMortar, "B&M"),
        metric: Metric::Discovery,
        fields: Fields::All,
        highest: false,
    },
    Compare {
        what: "B&M against the Oracle",
        stated: "\"very closely to our oracle\" (§5.3, l.1338)",
        a: first(Algorithm::BrickMortar, "B&M"),
        b: first(Algorithm::Oracle, "Oracle"),
        metric: Metric::Discovery,
        fields: Fields::All,
        relation: Relation::Close,
    },
    Compare {
        what: "DAEA against the Oracle",
        stated: "\"very closely to our oracle\" (§5.3, l.1338)",
        a: first(Algorithm::Daea, "DAEA"),
        b: first(Algorithm::Oracle, "Oracle"),
        metric: Metric::Discovery,
        fields: Fields::All,
        relation: Relation::Close,
    },
    Compare {
        what: "DAEA against BRW on the fields of FDP > 2.6",
        stated: "significantly faster \"for complex environments\", p < 0.008 (§5.3, l.1385; complex read as Fig 5.2's FDP > 2.6, l.1383)",
        a: first(Algorithm::Daea, "DAEA"),
        b: first(Algorithm::Brw, "BRW"),
        metric: Metric::Discovery,
        fields: Fields::FdpAbove(2.6),
        relation: Relation::Faster,
    },
    Compare {
        what: "DAEA against ANT",
        stated: "significantly faster than \"less aware\" ANT (§5.3, l.1385)",
        a: first(Algorithm::Daea, "DAEA"),
        b: first(Algorithm::Ant, "ANT"),
        metric: Metric::Discovery,
        fields: Fields::All,
        relation: Relation::Faster,
    },
    Compare {
        what: "DAEA against TREE",
        stated: "significantly faster than \"less aware\" TREE (§5.3, l.1385)",
        a: first(Algorithm::Daea, "DAEA"),
        b: first(Algorithm::Tree, "TREE"),
        metric: Metric::Discovery,
        fields: Fields::All,
        relation: Relation::Faster,
    },
];

/// Fig 5.2: B&M earns the most reward on the fields of FDP > 2.6.
const FIG5_2: &[ClaimSpec] = &[Best {
    what: "reward per step (eq 5.1) on the fields of FDP > 2.6",
    stated: "B&M's larger than DAEA's \"and all other exploration agents\" (§5.3, Fig 5.2, l.1383)",
    team: first(Algorithm::BrickMortar, "B&M"),
    metric: Metric::Reward,
    fields: Fields::FdpAbove(2.6),
    highest: true,
}];

/// §5.3: B&M under the 6.6 % odometry error covers every cell in 17 runs of 100; Hybrid B&M
/// cannot promise it, and fails in more than 40 % of §8.1.2's tests.
const SEC5_3: &[ClaimSpec] = &[
    Share {
        what: "B&M runs covering every cell under the 6.6 % error",
        stated: "17 of 100 search fields (17 %; read as a share of runs) (§5.3, l.1338)",
        team: first(Algorithm::BrickMortar, "B&M"),
        metric: Metric::Completed,
        expect: Expect::Near { value: 17.0, precision: 0.5 },
    },
    Share {
        what: "Hybrid B&M runs covering every cell",
        stated: "\"can not promise a full coverage\": below 100 % (§2.3.1, l.531)",
        team: first(Algorithm::HybridBrickMortar, "Hybrid B&M"),
        metric: Metric::Completed,
        expect: Expect::Below(100.0),
    },
    Share {
        what: "Hybrid B&M runs covering every cell, against §8.1.2's failures",
        stated: "failed \"in more than %40 of the tests\": below 60 % (§8.1.2, l.2295; read on §5.3's single agent, the one Hybrid B&M scene under the error)",
        team: first(Algorithm::HybridBrickMortar, "Hybrid B&M"),
        metric: Metric::Completed,
        expect: Expect::Below(60.0),
    },
];

/// Fig 5.4: EDAEA copes with the odometry error better than Hybrid B&M.
const FIG5_4: &[ClaimSpec] = &[Compare {
    what: "EDAEA against Hybrid B&M",
    stated: "Hybrid B&M cannot deal with the uncertainty \"as efficient as\" EDAEA (§5.4.4, Fig 5.4, l.1568)",
    a: first(Algorithm::Edaea, "EDAEA"),
    b: first(Algorithm::HybridBrickMortar, "Hybrid B&M"),
    metric: Metric::Discovery,
    fields: Fields::All,
    relation: Relation::Faster,
}];

/// §5.5, Fig 5.5: more EDAEA agents without collaboration gain little (read as: no more than
/// 15 % faster than one agent, docs/interpretations.md).
const FIG5_5: &[ClaimSpec] = &[
    Compare {
        what: "full-coverage time, 4 EDAEA agents against 1",
        stated: "\"the performance improvement … is small\" (§5.5, Fig 5.5, l.1639)",
        a: sized(Algorithm::Edaea, 4, "EDAEA"),
        b: sized(Algorithm::Edaea, 1, "EDAEA"),
        metric: Metric::FullCoverage,
        fields: Fields::All,
        relation: Relation::SmallGain,
    },
    Compare {
        what: "full-coverage time, 8 EDAEA agents against 1",
        stated: "\"the performance improvement … is small\" (§5.5, Fig 5.5, l.1639)",
        a: sized(Algorithm::Edaea, 8, "EDAEA"),
        b: sized(Algorithm::Edaea, 1, "EDAEA"),
        metric: Metric::FullCoverage,
        fields: Fields::All,
        relation: Relation::SmallGain,
    },
];

/// §6.2.6, Fig 6.13–6.14: TeSLiSMA teams cover a 50×50 field faster than one EDAEA agent,
/// and a team of 12 always covers it (read off the figures).
const FIG6_13_14: &[ClaimSpec] = &[
    OneAgainstTeams {
        what: "full-coverage time, one EDAEA agent against TeSLiSMA teams of 4 and 12 (50x50)",
        stated: "the teams faster than the single agent: read off Fig 6.13–6.14 (§6.2.6, l.1905 sets them side by side; the text states no comparison)",
        one: sized(Algorithm::Edaea, 1, "EDAEA"),
        teams: &[sized(Algorithm::Teslisma, 4, "TeSLiSMA"), sized(Algorithm::Teslisma, 12, "TeSLiSMA")],
        metric: Metric::FullCoverage,
    },
    Share {
        what: "TeSLiSMA-12 runs reaching full coverage",
        stated: "every run: TeSLiSMA \"able to cover large environments completely\" (§8.1.2, l.2279)",
        team: sized(Algorithm::Teslisma, 12, "TeSLiSMA"),
        metric: Metric::Completed,
        expect: Expect::AtLeast(100.0),
    },
];

/// §6.3, Fig 6.15: 30 agents cover 100×100 in about 12 hours.
const FIG6_15: &[ClaimSpec] = &[Hours {
    what: "full-coverage time of 30 agents on 100x100",
    stated: "about 12 hours (§6.3, l.1913)",
    team: sized(Algorithm::Teslisma, 30, "TeSLiSMA"),
    metric: Metric::FullCoverage,
    fields: Fields::All,
    expect: hours(12.0),
}];

/// §6.3.2, Fig 6.16: a kidnapped agent recovers in 47 steps on average once the team has
/// spread (time limits of 125 and more); none takes more than 54.
const FIG6_16: &[ClaimSpec] = &[KidnapRecovery {
    stated_mean: "47 steps for time limits of 125 and more (§6.3.2, l.1939)",
    mean: 47.0,
    stated_longest: "54 steps, the longest of the experiment (§6.3.2, l.1939)",
    longest: 54.0,
    from: 125,
}];

/// §6.4, Fig 6.17–6.18: 60 % coverage in under 530 steps at every complexity level.
const FIG6_17_18: &[ClaimSpec] = &[
    GroupMeans {
        what: "steps to 60 % coverage, 8 agents on 50x50 (three levels)",
        stated: "under 530 steps on every field (§6.4, l.1947)",
        team: sized(Algorithm::Teslisma, 8, "TeSLiSMA"),
        groups: 0..3,
        metric: Metric::SixtyPercent,
        expect: Expect::Below(530.0),
    },
    GroupMeans {
        what: "steps to 60 % coverage, 26 agents on 100x100 (three levels)",
        stated: "under 530 steps on every field (§6.4, l.1947)",
        team: sized(Algorithm::Teslisma, 26, "TeSLiSMA"),
        groups: 3..6,
        metric: Metric::SixtyPercent,
        expect: Expect::Below(530.0),
    },
];

/// Tables 6.3–6.4: TeSLiSMA's exploration efficiency against TREE's; §8.1.2's table of
/// TeSLiSMA's full-coverage times for the same two teams.
const TABLE6_3_6_4: &[ClaimSpec] = &[
    Efficiency {
        what: "Q_EE, 24 agents",
        stated: "TeSLiSMA 2.48, TREE 1.37 \"m²/hour\" (Table 6.3, l.1968–1969)",
        agents: 24,
        group: 0,
        a: (Algorithm::Teslisma, "TeSLiSMA"),
        b: (Algorithm::Tree, "TREE"),
        stated_q: (2.48, 1.37),
    },
    Efficiency {
        what: "Q_EE, 8 agents",
        stated: "TeSLiSMA 2.61, TREE 1.24 \"m²/hour\" (Table 6.4, l.1976–1977)",
        agents: 8,
        group: 1,
        a: (Algorithm::Teslisma, "TeSLiSMA"),
        b: (Algorithm::Tree, "TREE"),
        stated_q: (2.61, 1.24),
    },
    Hours {
        what: "mean full-coverage time, TeSLiSMA-24 on 100x100",
        stated: "12 h and 380 s = 12.11 h (§8.1.2, l.2288)",
        team: sized(Algorithm::Teslisma, 24, "TeSLiSMA"),
        metric: Metric::FullCoverage,
        fields: Fields::Group(0),
        expect: hours(12.0 + 380.0 / 3600.0),
    },
    Extreme {
        what: "longest full-coverage time, TeSLiSMA-24 on 100x100",
        stated: "23 hours (§8.1.2, l.2288)",
        team: sized(Algorithm::Teslisma, 24, "TeSLiSMA"),
        metric: Metric::FullCoverage,
        fields: Fields::Group(0),
        max: true,
        in_hours: true,
        expect: Expect::Near { value: 23.0, precision: 0.5 },
    },
    Extreme {
        what: "shortest full-coverage time, TeSLiSMA-24 on 100x100",
        stated: "72 seconds = 0.02 h (§8.1.2, l.2288)",
        team: sized(Algorithm::Teslisma, 24, "TeSLiSMA"),
        metric: Metric::FullCoverage,
        fields: Fields::Group(0),
        max: false,
        in_hours: true,
        expect: hours(72.0 / 3600.0),
    },
    Hours {
        what: "mean full-coverage time, TeSLiSMA-8 on 50x50",
        stated: "7 h and 174 s = 7.05 h (§8.1.2, l.2293)",
        team: sized(Algorithm::Teslisma, 8, "TeSLiSMA"),
        metric: Metric::FullCoverage,
        fields: Fields::Group(1),
        expect: hours(7.0 + 174.0 / 3600.0),
    },
    Extreme {
        what: "longest full-coverage time, TeSLiSMA-8 on 50x50",
        stated: "12 h and 779 s = 12.22 h (§8.1.2, l.2293)",
        team: sized(Algorithm::Teslisma, 8, "TeSLiSMA"),
        metric: Metric::FullCoverage,
        fields: Fields::Group(1),
        max: true,
        in_hours: true,
        expect: hours(12.0 + 779.0 / 3600.0),
    },
    Extreme {
        what: "shortest full-coverage time, TeSLiSMA-8 on 50x50",
        stated: "83 seconds = 0.023 h (§8.1.2, l.2293)",
        team: sized(Algorithm::Teslisma, 8, "TeSLiSMA"),
        metric: Metric::FullCoverage,
        fields: Fields::Group(1),
        max: false,
        in_hours: true,
        expect: hours(83.0 / 3600.0),
    },
];

/// §7.1, Fig 7.2: Hybrid B&M and EANT change most with team size; BRW, TREE and ANT improve
/// from 5 to 10 agents and then stay; TeSLiSMA improves up to 15 agents and slows at 20, as
/// Hybrid B&M does at 20.
const FIG7_2: &[ClaimSpec] = &[
    TeamSize {
        what: "Hybrid B&M's change of discovery time from 5 to 20 agents, among the two largest",
        stated: "Hybrid B&M and EANT change most; the others \"very little\" (§7.1, l.2054)",
        algorithm: Algorithm::HybridBrickMortar,
        small: 5,
        large: 20,
        among: 2,
        metric: Metric::Discovery,
    },
    TeamSize {
        what: "EANT's change of discovery time from 5 to 20 agents, among the two largest",
        stated: "Hybrid B&M and EANT change most; the others \"very little\" (§7.1, l.2054)",
        algorithm: Algorithm::Eant,
        small: 5,
        large: 20,
        among: 2,
        metric: Metric::Discovery,
    },
    SizeCurve {
        what: "TeSLiSMA discovery time over 5, 10, 15 and 20 agents",
        stated: "improvement till 15; at 20 \"their discovery time increase\" (§7.1, l.2058)",
        algorithm: Algorithm::Teslisma,
        sizes: &[5, 10, 15, 20],
        turn: 15,
        metric: Metric::Discovery,
    },
    SizeCurve {
        what: "Hybrid B&M discovery time with 15 and 20 agents",
        stated: "\"also increased for the hybrid-B&M for the 20 number of agents\" (§7.1, l.2058)",
        algorithm: Algorithm::HybridBrickMortar,
        sizes: &[15, 20],
        turn: 15,
        metric: Metric::Discovery,
    },
    Compare {
        what: "BRW, 10 agents against 5",
        stated: "improves from 5 to 10 (§7.1, l.2054)",
        a: sized(Algorithm::Brw, 10, "BRW"),
        b: sized(Algorithm::Brw, 5, "BRW"),
        metric: Metric::Discovery,
        fields: Fields::All,
        relation: Relation::Faster,
    },
    Compare {
        what: "TREE, 10 agents against 5",
        stated: "improves from 5 to 10 (§7.1, l.2054)",
        a: sized(Algorithm::Tree, 10, "TREE"),
        b: sized(Algorithm::Tree, 5, "TREE"),
        metric: Metric::Discovery,
        fields: Fields::All,
        relation: Relation::Faster,
    },
    Compare {
        what: "ANT, 10 agents against 5",
        stated: "improves from 5 to 10 (§7.1, l.2054)",
        a: sized(Algorithm::Ant, 10, "ANT"),
        b: sized(Algorithm::Ant, 5, "ANT"),
        metric: Metric::Discovery,
        fields: Fields::All,
        relation: Relation::Faster,
    },
    Compare {
        what: "BRW, 20 agents against 10",
        stated: "\"remains unchanged (or a very little changes)\" from 10 to 20 (§7.1, l.2058)",
        a: sized(Algorithm::Brw, 20, "BRW"),
        b: sized(Algorithm::Brw, 10, "BRW"),
        metric: Metric::Discovery,
        fields: Fields::All,
        relation: Relation::Close,
    },
    Compare {
        what: "TREE, 20 agents against 10",
        stated: "\"remains unchanged (or a very little changes)\" from 10 to 20 (§7.1, l.2058)",
        a: sized(Algorithm::Tree, 20, "TREE"),
        b: sized(Algorithm::Tree, 10, "TREE"),
        metric: Metric::Discovery,
        fields: Fields::All,
        relation: Relation::Close,
    },
    Compare {
        what: "ANT, 20 agents against 10",
        stated: "\"remains unchanged (or a very little changes)\" from 10 to 20 (§7.1, l.2058)",
        a: sized(Algorithm::Ant, 20, "ANT"),
        b: sized(Algorithm::Ant, 10, "ANT"),
        metric: Metric::Discovery,
        fields: Fields::All,
        relation: Relation::Close,
    },
];

/// §8.1.1: TeSLiSMA faster than Hybrid B&M at each complexity level.
const SEC8_1_1: &[ClaimSpec] = &[WelchPerGroup {
    a: first(Algorithm::HybridBrickMortar, "Hybrid B&M"),
    b: first(Algorithm::Teslisma, "TeSLiSMA"),
    stated_p: &[0.2, 0.023, 0.042],
    section: "§8.1.1, l.2273–2275",
}];

/// §7.1, Fig 7.1: TeSLiSMA the fastest of 10 agents under the 6.6 % odometry error; EANT
/// very close to Hybrid B&M; TeSLiSMA above 20 hours on the fields of FDP > 2.65.
const FIG7_1: &[ClaimSpec] = &[
    Best {
        what: "fastest team to the first victim, 10 agents, 6.6 % odometry error",
        stated: "TeSLiSMA, \"superior\" to ANT, EANT, Hybrid B&M and TREE (§7.1, Fig 7.1, l.2045–2047)",
        team: first(Algorithm::Teslisma, "TeSLiSMA"),
        metric: Metric::Discovery,
        fields: Fields::All,
        highest: false,
    },
    Compare {
        what: "EANT against Hybrid B&M",
        stated: "very close (§7.1, l.2047)",
        a: first(Algorithm::Eant, "EANT"),
        b: first(Algorithm::HybridBrickMortar, "Hybrid B&M"),
        metric: Metric::Discovery,
        fields: Fields::All,
        relation: Relation::Close,
    },
    Hours {
        what: "TeSLiSMA's discovery time on the fields of FDP > 2.65",
        stated: "\"an elapsed time of more than 20 hours\" (§7.1, l.2047)",
        team: first(Algorithm::Teslisma, "TeSLiSMA"),
        metric: Metric::Discovery,
        fields: Fields::FdpAbove(2.65),
        expect: Expect::Above(20.0),
    },
];

/// §5.4.2: 77.6 % of EDAEA's information episodes (48 points, 4 actions) reach new ground.
const SEC5_4_2: &[ClaimSpec] = &[Share {
    what: "information episodes reaching new ground (48 points, 4 actions)",
    stated: "77.6 % (§5.4.2, l.1496)",
    team: first(Algorithm::Edaea, "EDAEA"),
    metric: Metric::FrontierReach,
    expect: Expect::Near { value: 77.6, precision: 0.05 },
}];

/// Fig 4.4: BRW against the benchmark's prediction; the lone Oracle far faster than TREE and
/// ANT teams.
const FIG4_4: &[ClaimSpec] = &[
    Prediction {
        what: "BRW discovery predicted by the benchmark (W = (64, 42)), mean over the fields (§4.4.2, l.1259)",
        algorithm: Algorithm::Brw,
        measured: "5 BRW agents",
    },
    Lone {
        what: "the lone Oracle against 5 TREE and 5 ANT agents",
        stated: "the Oracle far faster: the others \"perform poorly\" (§4.4.2, l.1259)",
        one: first(Algorithm::Oracle, "Oracle"),
        others: &[first(Algorithm::Tree, "TREE"), first(Algorithm::Ant, "ANT")],
    },
];

/// Fig 4.2–4.3, eq 4.13: the benchmark's W = (64, 42).
const FIG4_2_4_3: &[ClaimSpec] = &[BenchmarkFit { stated: "(64, 42) (§4.4.1, Alg 5, l.1243)", w: (64.0, 42.0) }];

/// §4.3.2: n = 7 and P̄ = 0.83.
const SEC4_3_2: &[ClaimSpec] = &[EstimateParams { n: 7, p_bar: 0.83 }];
