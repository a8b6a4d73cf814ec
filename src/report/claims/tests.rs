//! The claims on hand-set outcomes: what each evaluator measures, the verdict it gets, the
//! runs it says it rests on, and the row it gives when its team never reaches its event.

use std::collections::HashSet;
use std::path::Path;

use super::evaluate::{View, hours, pct, signed};
use super::spec::{ClaimSpec, Expect, Fields, Metric, Relation, first, sized};
use super::verdict::Verdict;
use super::*;
use crate::campaign::{Progress, RunKey, RunPlan, Shard};
use crate::metrics::RunOutcome;
use crate::scenario::ScenarioFile;
use crate::strategy::Algorithm;

fn scenes() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes")
}

#[test]
fn every_thesis_scene_has_a_registry_entry_and_every_entry_is_a_scene() {
    let thesis = std::fs::read_to_string(scenes().join("thesis.ron")).unwrap();
    let listed: Vec<&str> = thesis.split('"').filter_map(|s| s.strip_suffix(".ron")).collect();
    assert_eq!(listed.len(), 22, "the thesis lists its 22 scenes");
    for scene in &listed {
        assert!(has_claims(scene), "{scene}: no claims in the registry");
    }
    let mut keys = HashSet::new();
    for (key, specs) in registry::REGISTRY {
        assert!(keys.insert(*key), "{key} twice in the registry");
        assert!(!specs.is_empty(), "{key}: an entry without claims");
        // claims() looks the scene up by the name inside the file, not the file's name.
        let file = ScenarioFile::load(&scenes().join(format!("{key}.ron"))).unwrap_or_else(|e| panic!("{key}: {e}"));
        assert_eq!(file.scenario.name, *key);
    }
}

#[test]
fn every_stated_text_names_its_seed_line() {
    fn stated(spec: &ClaimSpec) -> Vec<&'static str> {
        use ClaimSpec::*;
        match *spec {
            Correlation { stated, .. } | Best { stated, .. } | Extreme { stated, .. } | Compare { stated, .. } => vec![stated],
            Share { stated, .. } | OneAgainstTeams { stated, .. } | Lone { stated, .. } | Hours { stated, .. } => vec![stated],
            GroupMeans { stated, .. } | Efficiency { stated, .. } | TeamSize { stated, .. } | SizeCurve { stated, .. } => vec![stated],
            KidnapRecovery { stated_mean, stated_longest, .. } => vec![stated_mean, stated_longest],
            WelchPerGroup { section, .. } => vec![section],
            Prediction { what, .. } => vec![what],
            BenchmarkFit { stated, .. } => vec![stated],
            // Its stated texts are written in evaluate/fits.rs, with l.1170 and l.1171.
            EstimateParams { .. } => vec![],
        }
    }
    for (key, specs) in registry::REGISTRY {
        for text in specs.iter().flat_map(stated) {
            assert!(text.contains("l."), "{key}: \"{text}\" names no line of the dissertation");
        }
    }
}

#[test]
fn a_scene_of_ones_own_has_no_claims() {
    assert!(!has_claims("quickstart"));
    assert!(!has_claims(""));
}

#[test]
fn the_formatting_helpers_read_as_the_report_prints_them() {
    assert_eq!(pct(0.17), "17.0 %");
    assert_eq!(pct(1.0), "100.0 %");
    assert_eq!(hours(1200.0), 12.0, "a step is 36 s");
    assert_eq!((signed(0.6 - 0.6000000000000001, 3), signed(-0.05, 3), signed(2.25, 1)), ("+0.000".into(), "-0.050".into(), "+2.3".into()));
}

/// Six fields in two groups of three (fields 0–2, 3–5), two runs each, of `teams`; every
/// run's outcome then set by `set` from its key, so each claim's numbers follow by hand.
fn hand_made(teams: &str, set: impl Fn(RunKey, &mut RunOutcome)) -> (Campaign, Results) {
    hand_named("hand", teams, set)
}

/// [`hand_made`] under the scene name `name` (whose claims the registry may hold).
fn hand_named(name: &str, teams: &str, set: impl Fn(RunKey, &mut RunOutcome)) -> (Campaign, Results) {
    let text = format!(
        "Scenario(name: \"{name}\", seed: 3, runs: 2, stop: FirstVictim, max_steps: 5, teams: [{teams}], \
         fields: [Generate(size: (16, 16), count: 3, victims: 1, generators: 2), Generate(size: (16, 16), count: 3, victims: 1, generators: 2)])"
    );
    let campaign = Campaign::prepare(ScenarioFile::parse(text.as_bytes(), Path::new("hand.ron")).unwrap()).unwrap();
    let done = HashSet::new();
    let mut results = campaign.run(1, &Progress::new(0, true), &RunPlan { shard: Shard::WHOLE, done: &done, journal: None }).unwrap();
    assert_eq!(results.runs.len(), 6 * 2 * campaign.file.scenario.teams.len());
    assert_eq!(campaign.fields.iter().map(|f| f.group).collect::<Vec<_>>(), [0, 0, 0, 1, 1, 1]);
    for r in &mut results.runs {
        set(r.key, &mut r.outcome);
    }
    (campaign, results)
}

const ANT1: &[super::spec::Pick] = &[first(Algorithm::Ant, "ANT")];
const ANT3: &[super::spec::Pick] = &[sized(Algorithm::Ant, 3, "ANT")];
const BRW: &[super::spec::Pick] = &[first(Algorithm::Brw, "BRW")];

const ANT_BRW: &[super::spec::Pick] = &[first(Algorithm::Ant, "ANT"), first(Algorithm::Brw, "BRW")];
const ANT3_BRW1: &[super::spec::Pick] = &[sized(Algorithm::Ant, 3, "ANT"), sized(Algorithm::Brw, 1, "BRW")];

/// Tables 6.3–6.4's claim on the hand-made teams: BRW-1 against ANT-1 on field group 1.
const EFFICIENCY: ClaimSpec = ClaimSpec::Efficiency {
    what: "",
    stated: "",
    agents: 1,
    group: 1,
    a: (Algorithm::Brw, "BRW"),
    b: (Algorithm::Ant, "ANT"),
    stated_q: (2.0, 1.0),
};

const FOUR: &str =
    "Team(algorithm: Brw, agents: 1), Team(algorithm: Oracle, agents: 1), Team(algorithm: Ant, agents: 1), Team(algorithm: Ant, agents: 3)";

/// BRW finds the victim at 100 + 10 f + run steps on field f (per-field means 100.5,
/// 110.5, …, 150.5; overall 125.5); the Oracle at 20 + run; ANT-1 at 60 and 80 (mean 70);
/// ANT-3 at 30 and 40 (mean 35), covering everything in 1000 and 1200 steps (mean 1100)
/// on its first run only, kidnapped at 130 (first run) and 20 and recovered in 30 and 60
/// steps.
fn four_teams() -> (Campaign, Results) {
    hand_made(FOUR, |k, o| {
        let (f, run) = (k.field as u64, k.run as u64);
        o.first_discovery_step = Some(match k.team {
            0 => 100 + 10 * f + run,
            1 => 20 + run,
            2 => [60, 80][k.run],
            _ => [30, 40][k.run],
        });
        o.steps = o.first_discovery_step.unwrap();
        o.coverage = if k.team == 3 && k.run == 0 { 1.0 } else { 0.5 };
        o.coverage_steps[4] = Some(if k.team == 3 { [1000, 1200][k.run] } else { 5000 });
        o.coverage_steps[1] = (k.team == 3).then_some(400 + 100 * f);
        o.kidnap = (k.team == 3).then_some(([130, 20][k.run], Some([30, 60][k.run])));
        // Q_EE and R_SC: BRW 3.0 ± and 0.5, ANT-1 1.5 and 0.25 on group 1; 100 on group 0.
        let group1 = k.field >= 3;
        o.q_ee_m2_per_hour = Some(match (k.team, group1) {
            (_, false) => 100.0,
            (0, true) => 3.0 + 0.1 * run as f64,
            _ => 1.5 + 0.1 * run as f64,
        });
        o.r_sc_m2_per_hour = Some(if k.team == 0 { 0.5 } else { 0.25 });
    })
}

fn one(v: &View, spec: &ClaimSpec) -> Claim {
    let got = v.evaluate(spec);
    assert_eq!(got.len(), 1, "{spec:?}: {got:?}");
    got.into_iter().next().unwrap()
}

fn row(c: &Claim) -> (&str, &str, Verdict) {
    (c.ours.as_str(), c.difference.as_str(), c.verdict)
}

#[test]
fn the_team_claims_read_the_hand_set_means_and_judge_them() {
    let (campaign, results) = four_teams();
    let v = View { campaign: &campaign, results: &results };
    let p = |xs: &[f64], ys: &[f64]| crate::stats::PValue(crate::stats::welch(xs, ys).unwrap().2).stated();
    let (ant1, ant3) = ([60.0, 80.0].repeat(6), [30.0, 40.0].repeat(6));
    let brw: Vec<f64> = (0..6).flat_map(|f| [100.0 + 10.0 * f as f64, 101.0 + 10.0 * f as f64]).collect();

    let best = ClaimSpec::Best {
        what: "",
        stated: "",
        team: first(Algorithm::Ant, "ANT"),
        metric: Metric::Discovery,
        fields: Fields::All,
        highest: false,
    };
    let c = one(&v, &best);
    assert_eq!(
        row(&c),
        ("ant-3 at 35.0 steps; ANT 70.0 steps", format!("ANT 2.00 × the best, {}", p(&ant1, &ant3)).as_str(), Verdict::Not),
        "the first ANT team is ANT-1, not the fastest"
    );
    let best3 = ClaimSpec::Best {
        what: "",
        stated: "",
        team: sized(Algorithm::Ant, 3, "ANT"),
        metric: Metric::Discovery,
        fields: Fields::All,
        highest: false,
    };
    let c = one(&v, &best3);
    assert_eq!(
        row(&c),
        (
            "ant-3 (35.0 steps); next ant-1 (70.0 steps)",
            format!("as stated; the next 2.00 × its mean, {}", p(&ant3, &ant1)).as_str(),
            Verdict::Reproduced
        ),
        "ANT-3 the fastest, significantly ahead of ANT-1"
    );
    assert_eq!(c.runs, "ant-3 12/12; ant-1 12/12");

    let compare =
        |a, b, relation| ClaimSpec::Compare { what: "", stated: "", a, b, metric: Metric::Discovery, fields: Fields::All, relation };
    let (ant, brw_pick) = (first(Algorithm::Ant, "ANT"), first(Algorithm::Brw, "BRW"));
    let faster = compare(ant, brw_pick, Relation::Faster);
    let c = one(&v, &faster);
    assert_eq!(
        row(&c),
        ("ANT 70.0 steps, BRW 125.5 steps", format!("ANT 0.56 × BRW's time, {}", p(&ant1, &brw)).as_str(), Verdict::Reproduced)
    );
    let close = compare(ant, brw_pick, Relation::Close);
    assert_eq!(one(&v, &close).verdict, Verdict::Not, "0.56 × is not within 15 %");
    let slower = compare(brw_pick, ant, Relation::Faster);
    assert_eq!(one(&v, &slower).verdict, Verdict::Not);

    let lone = ClaimSpec::Lone { what: "", stated: "", one: first(Algorithm::Oracle, "Oracle"), others: ANT_BRW };
    let c = one(&v, &lone);
    assert!(c.ours.starts_with("Oracle 20.5, ANT 70.0, BRW 125.5 steps"), "{}", c.ours);
    assert_eq!(c.verdict, Verdict::SanityCheck { holds: true });

    let size =
        ClaimSpec::TeamSize { what: "", stated: "", algorithm: Algorithm::Ant, small: 1, large: 3, among: 1, metric: Metric::Discovery };
    let c = one(&v, &size);
    assert_eq!(c.ours, "70.0 steps and 35.0 steps: 0.50 ×");
    assert_eq!(c.difference, format!("change 1 of 1 (ant 0.50 ×), {}", p(&ant1, &ant3)));
    assert_eq!(c.verdict, Verdict::Reproduced);

    let curve =
        |turn| ClaimSpec::SizeCurve { what: "", stated: "", algorithm: Algorithm::Ant, sizes: &[1, 3], turn, metric: Metric::Discovery };
    let falls_then_rises = curve(1);
    let c = one(&v, &falls_then_rises);
    assert_eq!((c.ours.as_str(), c.verdict), ("1: 70.0, 3: 35.0 steps", Verdict::Not), "stated to slow after 1 agent");
    assert!(c.difference.starts_with("1→3 0.50 ×"), "{}", c.difference);
    assert_eq!(one(&v, &curve(3)).verdict, Verdict::Reproduced);

    let teams = ClaimSpec::OneAgainstTeams {
        what: "",
        stated: "",
        one: sized(Algorithm::Ant, 1, "ANT"),
        teams: ANT3_BRW1,
        metric: Metric::Discovery,
    };
    let c = one(&v, &teams);
    assert_eq!(c.ours, "ANT-1 70 steps, ANT-3 35 steps, BRW-1 126 steps");
    assert_eq!(c.verdict, Verdict::Partly);
    assert!(c.difference.ends_with("; holds for 1 of 2: ANT-3"), "{}", c.difference);
}

#[test]
fn the_measure_claims_read_the_hand_set_means_and_judge_them() {
    let (campaign, results) = four_teams();
    let v = View { campaign: &campaign, results: &results };
    let hours = |expect| ClaimSpec::Hours {
        what: "",
        stated: "",
        team: sized(Algorithm::Ant, 3, "ANT"),
        metric: Metric::FullCoverage,
        fields: Fields::All,
        expect,
    };
    let c = one(&v, &hours(Expect::Near { value: 10.0, precision: 0.0 }));
    assert_eq!(row(&c), ("1100 steps = 11.0 hours", "+1.0 h (1.10 × the stated)", Verdict::Reproduced), "1100 steps of 36 s");
    assert_eq!(one(&v, &hours(Expect::Near { value: 9.0, precision: 0.0 })).verdict, Verdict::Not, "11 h is 22 % above 9");
    assert_eq!(one(&v, &hours(Expect::Above(10.0))).verdict, Verdict::Reproduced);
    assert_eq!(one(&v, &hours(Expect::Below(10.0))).verdict, Verdict::Not);

    let share =
        |expect| ClaimSpec::Share { what: "", stated: "", team: sized(Algorithm::Ant, 3, "ANT"), metric: Metric::Completed, expect };
    let c = one(&v, &share(Expect::AtLeast(100.0)));
    assert_eq!(row(&c), ("50.0 %", "below 100 %", Verdict::Not), "one run of two covers");
    assert_eq!(one(&v, &share(Expect::Near { value: 45.0, precision: 0.5 })).verdict, Verdict::Reproduced, "50 is within 15 % of 45");
    assert_eq!(one(&v, &share(Expect::Below(60.0))).verdict, Verdict::Reproduced);

    let extreme = |max, expect| ClaimSpec::Extreme {
        what: "",
        stated: "",
        team: first(Algorithm::Brw, "BRW"),
        metric: Metric::Discovery,
        fields: Fields::Group(1),
        max,
        in_hours: false,
        expect,
    };
    let c = one(&v, &extreme(true, Expect::Below(200.0)));
    assert_eq!(row(&c), ("151 steps, the longest of 6 runs", "below 200 steps", Verdict::Reproduced), "field 5's second run");
    assert_eq!(one(&v, &extreme(false, Expect::Near { value: 130.0, precision: 0.5 })).ours, "130 steps, the shortest of 6 runs");

    let groups = ClaimSpec::GroupMeans {
        what: "",
        stated: "",
        team: sized(Algorithm::Ant, 3, "ANT"),
        groups: 0..2,
        metric: Metric::SixtyPercent,
        expect: Expect::Below(600.0),
    };
    // 60 % at 400 + 100 f: group 0 (fields 0–2) 500, group 1 (fields 3–5) 800.
    let c = one(&v, &groups);
    assert_eq!(row(&c), ("level 1: 500 steps, level 2: 800 steps", "holds for 1 of 2: level 1", Verdict::Partly));

    let kidnap = ClaimSpec::KidnapRecovery { stated_mean: "", mean: 30.0, stated_longest: "", longest: 50.0, from: 125 };
    let got = v.evaluate(&kidnap);
    assert_eq!(got.len(), 2);
    assert_eq!(row(&got[0]), ("30.0 steps over 6 kidnaps", "+0.0 steps", Verdict::Reproduced), "only the kidnaps at 130");
    assert_eq!(
        row(&got[1]),
        ("60 steps over 12 kidnaps", "+10 steps", Verdict::Not),
        "the longest of every kidnap, early ones too: 60 is 20 % above 50"
    );
    let all = ClaimSpec::KidnapRecovery { stated_mean: "", mean: 30.0, stated_longest: "", longest: 50.0, from: 0 };
    assert_eq!(v.evaluate(&all)[0].ours, "45.0 steps over 12 kidnaps");

    let efficiency = |stated_q| ClaimSpec::Efficiency {
        what: "",
        stated: "",
        agents: 1,
        group: 1,
        a: (Algorithm::Brw, "BRW"),
        b: (Algorithm::Ant, "ANT"),
        stated_q,
    };
    // In cells per agent-hour by default (a cell is 0.01 m²): BRW 305, ANT 155 on group 1.
    let c = one(&v, &efficiency((2.0, 1.0)));
    assert_eq!(c.ours, "BRW 305.000, ANT 155.000 cells per agent-hour (q-ee-units); R_SC 50.00 and 25.00");
    assert!(c.difference.starts_with("BRW 152.50 × the stated, ANT 155.00 ×; BRW 1.97 × ANT (stated 2.00 ×)"), "{}", c.difference);
    assert_eq!(c.verdict, Verdict::Partly, "the direction and the ratio hold, the absolute values do not");
    let mut m2 = campaign.file.clone();
    m2.pick(&crate::scenario::readings::Choices(vec!["q-ee-units=m2-per-agent-hour".parse().unwrap()]));
    let m2 = Campaign { file: m2, fields: campaign.fields.clone(), inputs: Vec::new() };
    let v = View { campaign: &m2, results: &results };
    let c = one(&v, &efficiency((3.0, 1.5)));
    assert_eq!(c.ours, "BRW 3.050, ANT 1.550 m² per agent-hour (q-ee-units); R_SC 0.50 and 0.25");
    assert_eq!(c.verdict, Verdict::Reproduced, "every number within 15 %, BRW significantly the more efficient");
}

/// Every kind of claim on a campaign in which no team ever reaches what it measures: each
/// still gives its rows, judged *not*, saying why.
#[test]
fn every_evaluator_gives_a_row_judged_not_when_its_team_never_reaches_its_event() {
    let (campaign, results) = hand_made(FOUR, |_, o| {
        o.first_discovery_step = None;
        o.coverage_steps = [None; 5];
        o.coverage = 0.5;
        o.kidnap = Some((130, None));
        o.q_ee_m2_per_hour = Some(1.0);
        o.r_sc_m2_per_hour = None;
        o.frontier_reach = None;
        o.reward = Vec::new();
        o.agent_steps = Vec::new();
    });
    let v = View { campaign: &campaign, results: &results };
    let (ant, brw, oracle) = (first(Algorithm::Ant, "ANT"), first(Algorithm::Brw, "BRW"), first(Algorithm::Oracle, "Oracle"));
    let cases: Vec<(ClaimSpec, &str)> = vec![
        (
            ClaimSpec::Correlation { algorithm: Algorithm::Brw, against: "fdp", stated: "", positive: true },
            "brw found the victim in 0 of 12 runs",
        ),
        (
            ClaimSpec::Best { what: "", stated: "", team: ant, metric: Metric::Discovery, fields: Fields::All, highest: false },
            "ANT found the victim in 0 of 12 runs",
        ),
        (
            ClaimSpec::Best { what: "", stated: "", team: ant, metric: Metric::Reward, fields: Fields::FdpAbove(0.0), highest: true },
            "ANT took a step in 0 of 12 runs on the fields of FDP > 0",
        ),
        (
            ClaimSpec::Extreme {
                what: "",
                stated: "",
                team: brw,
                metric: Metric::Discovery,
                fields: Fields::Group(1),
                max: true,
                in_hours: false,
                expect: Expect::Below(10.0),
            },
            "BRW found the victim in 0 of 6 runs on fields[1]",
        ),
        (
            ClaimSpec::Compare {
                what: "",
                stated: "",
                a: ant,
                b: brw,
                metric: Metric::Discovery,
                fields: Fields::All,
                relation: Relation::Faster,
            },
            "ANT found the victim in 0 of 12 runs",
        ),
        (
            ClaimSpec::Share {
                what: "",
                stated: "",
                team: ant,
                metric: Metric::FrontierReach,
                expect: Expect::Near { value: 77.6, precision: 0.05 },
            },
            "ANT had an information episode in 0 of 12 runs",
        ),
        (
            ClaimSpec::Share {
                what: "",
                stated: "",
                team: sized(Algorithm::Ant, 3, "ANT"),
                metric: Metric::Completed,
                expect: Expect::AtLeast(100.0),
            },
            "0.0 %",
        ),
        (
            ClaimSpec::OneAgainstTeams {
                what: "",
                stated: "",
                one: sized(Algorithm::Ant, 1, "ANT"),
                teams: ANT3,
                metric: Metric::FullCoverage,
            },
            "ANT-1 covered every cell in 0 of 12 runs",
        ),
        (ClaimSpec::Lone { what: "", stated: "", one: oracle, others: ANT1 }, "Oracle found the victim in 0 of 12 runs"),
        (
            ClaimSpec::Hours {
                what: "",
                stated: "",
                team: sized(Algorithm::Ant, 3, "ANT"),
                metric: Metric::FullCoverage,
                fields: Fields::All,
                expect: Expect::Near { value: 12.0, precision: 0.0 },
            },
            "ANT-3 covered every cell in 0 of 12 runs",
        ),
        (
            ClaimSpec::GroupMeans {
                what: "",
                stated: "",
                team: sized(Algorithm::Ant, 3, "ANT"),
                groups: 0..2,
                metric: Metric::SixtyPercent,
                expect: Expect::Below(530.0),
            },
            "level 1: ANT-3 reached 60 % coverage in 0 of 6 runs on fields[0], level 2: ANT-3 reached 60 % coverage in 0 of 6 runs on fields[1]",
        ),
        (EFFICIENCY, "BRW-1 covered every cell in 0 of 6 runs on fields[1]"),
        (
            ClaimSpec::TeamSize {
                what: "",
                stated: "",
                algorithm: Algorithm::Ant,
                small: 1,
                large: 3,
                among: 2,
                metric: Metric::Discovery,
            },
            "ant-1 found the victim in 0 of 12 runs",
        ),
        (
            ClaimSpec::SizeCurve { what: "", stated: "", algorithm: Algorithm::Ant, sizes: &[1, 3], turn: 3, metric: Metric::Discovery },
            "ant-1 found the victim in 0 of 12 runs",
        ),
        (ClaimSpec::Prediction { what: "", algorithm: Algorithm::Brw, measured: "BRW" }, "brw found the victim in 0 of 12 runs"),
    ];
    for (spec, why) in &cases {
        let c = one(&v, spec);
        assert_eq!((c.ours.as_str(), c.verdict), (*why, Verdict::Not), "{spec:?}");
    }
    let kidnaps = v.evaluate(&ClaimSpec::KidnapRecovery { stated_mean: "", mean: 47.0, stated_longest: "", longest: 54.0, from: 125 });
    assert_eq!(kidnaps.len(), 2);
    assert_eq!((kidnaps[0].ours.as_str(), kidnaps[0].verdict), ("48 kidnaps at step 125 or later, none recovered", Verdict::Not));
    assert_eq!((kidnaps[1].ours.as_str(), kidnaps[1].verdict), ("48 kidnaps, none recovered", Verdict::Not));
    let welch = v.evaluate(&ClaimSpec::WelchPerGroup { a: brw, b: oracle, stated_p: &[], section: "" });
    assert_eq!(welch.len(), 2, "a row per field group");
    assert!(welch.iter().all(|c| c.verdict == Verdict::Not && c.ours.contains("in 0 of 6 runs")), "{welch:?}");
    let fit = v.evaluate(&ClaimSpec::BenchmarkFit { stated: "", w: (64.0, 42.0) });
    assert_eq!(fit.len(), 3);
    assert!(fit.iter().all(|c| c.verdict == Verdict::Not), "{fit:?}");
    let params = v.evaluate(&ClaimSpec::EstimateParams { n: 7, p_bar: 0.83 });
    assert!(!params.is_empty() && params.iter().all(|c| c.verdict == Verdict::Not), "{params:?}");
    // A claim on a team the campaign does not have is a row too.
    let absent = ClaimSpec::Compare {
        what: "w",
        stated: "s",
        a: first(Algorithm::Teslisma, "TeSLiSMA"),
        b: brw,
        metric: Metric::Discovery,
        fields: Fields::All,
        relation: Relation::Faster,
    };
    assert_eq!(row(&one(&v, &absent)), ("no TeSLiSMA team in this campaign", "–", Verdict::Not));
}

/// Where some runs never reach what a claim measures, every mean says over how many it is.
#[test]
fn every_mean_over_a_subset_says_over_how_many_runs() {
    // Runs of the second run index never reach anything.
    let (campaign, results) = hand_made(FOUR, |k, o| {
        let reached = k.run == 0;
        o.first_discovery_step = reached.then_some(50 + k.team as u64 + k.field as u64);
        o.coverage_steps = [None, reached.then_some(300), None, reached.then_some(900), reached.then_some(1000 + k.field as u64)];
        o.q_ee_m2_per_hour = reached.then_some(1.0 + k.field as f64);
        o.r_sc_m2_per_hour = reached.then_some(1.0);
        o.frontier_reach = reached.then_some((10, 5));
        o.kidnap = Some((130, reached.then_some(40)));
    });
    let v = View { campaign: &campaign, results: &results };
    let (ant1, ant3, brw) = (sized(Algorithm::Ant, 1, "ANT"), sized(Algorithm::Ant, 3, "ANT"), first(Algorithm::Brw, "BRW"));
    let specs = [
        ClaimSpec::Compare {
            what: "",
            stated: "",
            a: ant1,
            b: brw,
            metric: Metric::Discovery,
            fields: Fields::All,
            relation: Relation::Close,
        },
        ClaimSpec::Best { what: "", stated: "", team: brw, metric: Metric::Discovery, fields: Fields::All, highest: false },
        ClaimSpec::Share {
            what: "",
            stated: "",
            team: ant1,
            metric: Metric::FrontierReach,
            expect: Expect::Near { value: 50.0, precision: 0.0 },
        },
        ClaimSpec::OneAgainstTeams { what: "", stated: "", one: ant1, teams: ANT3, metric: Metric::FullCoverage },
        ClaimSpec::Lone { what: "", stated: "", one: first(Algorithm::Oracle, "Oracle"), others: BRW },
        ClaimSpec::Hours {
            what: "",
            stated: "",
            team: ant3,
            metric: Metric::FullCoverage,
            fields: Fields::All,
            expect: Expect::Above(1.0),
        },
        ClaimSpec::Extreme {
            what: "",
            stated: "",
            team: ant3,
            metric: Metric::FullCoverage,
            fields: Fields::All,
            max: true,
            in_hours: true,
            expect: Expect::Above(1.0),
        },
        ClaimSpec::GroupMeans {
            what: "",
            stated: "",
            team: ant3,
            groups: 0..2,
            metric: Metric::SixtyPercent,
            expect: Expect::Below(530.0),
        },
        EFFICIENCY,
        ClaimSpec::TeamSize { what: "", stated: "", algorithm: Algorithm::Ant, small: 1, large: 3, among: 1, metric: Metric::Discovery },
        ClaimSpec::SizeCurve { what: "", stated: "", algorithm: Algorithm::Ant, sizes: &[1, 3], turn: 3, metric: Metric::Discovery },
        ClaimSpec::Correlation { algorithm: Algorithm::Brw, against: "fdp", stated: "", positive: true },
        ClaimSpec::Prediction { what: "", algorithm: Algorithm::Brw, measured: "BRW" },
        ClaimSpec::WelchPerGroup { a: brw, b: first(Algorithm::Oracle, "Oracle"), stated_p: &[], section: "" },
    ];
    for spec in &specs {
        for c in v.evaluate(spec) {
            assert!(c.ours.contains(" over 6 of 12 runs") || c.ours.contains(" over 3 of 6 runs"), "{spec:?}: {}", c.ours);
            assert!(c.runs.contains("/12") || c.runs.contains("/6"), "{spec:?}: runs {}", c.runs);
        }
    }
    let kidnap = v.evaluate(&ClaimSpec::KidnapRecovery { stated_mean: "", mean: 40.0, stated_longest: "", longest: 40.0, from: 0 });
    assert_eq!(kidnap[0].ours, "40.0 steps over 24 of 48 kidnaps");
    assert_eq!(kidnap[0].runs, "kidnaps 24/48");
    // A kidnap never recovered is longer than any: the longest cannot agree.
    assert_eq!(
        row(&kidnap[1]),
        ("24 of 48 kidnaps never recovered; the longest recovery 40 steps", "a kidnap never recovered takes longer than any", Verdict::Not)
    );
}

/// BRW and ANT-1; what the statistics give on these samples is computed here with the
/// tested helpers of `crate::stats`, and the claims must report exactly it.
#[test]
fn the_statistical_claims_test_the_right_samples() {
    let (campaign, results) = hand_made("Team(algorithm: Brw, agents: 1), Team(algorithm: Ant, agents: 1)", |k, o| {
        o.first_discovery_step = Some(if k.team == 0 { 100 + 10 * k.field as u64 + k.run as u64 } else { [60, 80][k.run] });
    });
    let v = View { campaign: &campaign, results: &results };
    let means: Vec<f64> = (0..6).map(|f| 100.5 + 10.0 * f as f64).collect();
    let fdp: Vec<f64> = campaign.fields.iter().map(|f| f.complexity.fdp).collect();
    let (r, p) = crate::stats::pearson(&fdp, &means).unwrap();
    let correlation = ClaimSpec::Correlation { algorithm: Algorithm::Brw, against: "fdp", stated: "positive", positive: true };
    let c = one(&v, &correlation);
    assert_eq!(c.what, "brw mean discovery against FDP");
    assert_eq!(c.ours, format!("r = {r:+.3} ({}, 6 fields)", crate::stats::PValue(p).stated()));
    let expected = if r > 0.0 && p < 0.05 { Verdict::Reproduced } else { Verdict::Not };
    assert_eq!(c.verdict, expected);

    let welch =
        ClaimSpec::WelchPerGroup { a: first(Algorithm::Brw, "BRW"), b: first(Algorithm::Ant, "ANT"), stated_p: &[0.1], section: "§x" };
    let got = v.evaluate(&welch);
    assert_eq!(got.len(), 2, "one claim per field group");
    for (g, c) in got.iter().enumerate() {
        let f0 = 3 * g as u64;
        let brw: Vec<f64> = (f0..f0 + 3).flat_map(|f| [100 + 10 * f, 101 + 10 * f]).map(|s| s as f64).collect();
        let (_, _, p) = crate::stats::welch(&brw, &[60.0, 80.0, 60.0, 80.0, 60.0, 80.0]).unwrap();
        assert_eq!(c.what, format!("ANT against BRW, level {}", g + 1));
        assert_eq!(c.dissertation, format!("ANT faster, p {} (§x)", ["< 0.1", "–"][g]), "a level with no stated p");
        assert_eq!(c.ours, format!("BRW {:.1} steps, ANT 70.0 steps, {}", [110.5, 140.5][g], crate::stats::PValue(p).stated()));
        assert_eq!((c.difference.as_str(), c.verdict), ("ANT faster", Verdict::Reproduced));
    }
}

/// The benchmark claims (Alg 5): W fitted to BRW's per-field means by least squares, the
/// prediction of the dissertation's W, and 1 / PSD against the means, all worked out here.
#[test]
fn the_benchmark_claims_fit_and_predict_from_the_fields() {
    let (campaign, results) = hand_made("Team(algorithm: Brw, agents: 1)", |k, o| {
        o.first_discovery_step = Some(100 + 10 * k.field as u64 + k.run as u64);
    });
    let v = View { campaign: &campaign, results: &results };
    let xs: Vec<f64> = campaign.fields.iter().map(|f| 1.0 / f.psd(Default::default())).collect();
    let ys: Vec<f64> = (0..6).map(|f| 100.5 + 10.0 * f as f64).collect();
    let (mx, my) = (xs.iter().sum::<f64>() / 6.0, ys.iter().sum::<f64>() / 6.0);
    let w1 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum::<f64>() / xs.iter().map(|x| (x - mx).powi(2)).sum::<f64>();
    let w0 = my - w1 * mx;
    let error = |w: (f64, f64)| xs.iter().zip(&ys).map(|(x, y)| (y - w.0 - w.1 * x).abs()).sum::<f64>() / 6.0;
    let r2 = |w: (f64, f64)| {
        1.0 - xs.iter().zip(&ys).map(|(x, y)| (y - w.0 - w.1 * x).powi(2)).sum::<f64>() / ys.iter().map(|y| (y - my).powi(2)).sum::<f64>()
    };
    let got = v.evaluate(&ClaimSpec::BenchmarkFit { stated: "(64, 42)", w: (64.0, 42.0) });
    assert_eq!(got.len(), 3);
    assert_eq!(got[0].ours, format!("({w0:.1}, {w1:.1}), R² = {:.3}", r2((w0, w1))));
    assert_eq!(got[0].difference, format!("({:+.1}, {:+.1})", w0 - 64.0, w1 - 42.0));
    assert_eq!(
        got[1].ours,
        format!("R² = {:.3}, mean error {:.1} steps against a mean of 125.5 steps", r2((64.0, 42.0)), error((64.0, 42.0)))
    );
    let predicts = error((64.0, 42.0)) <= 0.15 * 125.5;
    assert_eq!(got[1].verdict, if predicts { Verdict::Reproduced } else { Verdict::Not });
    let (r, p) = crate::stats::pearson(&xs, &ys).unwrap();
    assert!(got[2].ours.starts_with(&format!("r = {r:+.3} ({}, 6 fields)", crate::stats::PValue(p).stated())), "{}", got[2].ours);

    let predicted = xs.iter().map(|x| 64.0 + 42.0 * x).sum::<f64>() / 6.0;
    let c = one(&v, &ClaimSpec::Prediction { what: "", algorithm: Algorithm::Brw, measured: "BRW" });
    assert_eq!(c.dissertation, format!("{predicted:.1} steps (Alg 5 with W = (64, 42) on these fields)"));
    assert_eq!(
        (c.ours.as_str(), c.difference.clone()),
        ("125.5 steps measured (BRW, brw-1)", format!("{:.2} × the prediction", 125.5 / predicted))
    );
}

/// §4.3.2 on runs whose revisits are set by hand: on every field the first run is the
/// fastest, revisiting its most visited cell 2 times (even fields) or 3 (odd), so n = 3
/// (the second run's 8 revisits do not count); every run's 100 reachable cells are visited
/// 1 (40), 2 (30), 3 (20), 4 (5) and 6 (5) times, so P̄ = (30 + 20 + 5) / 100 = 0.55 with
/// n = 3 and 0.60 with n = 7.
#[test]
fn the_parameter_claims_re_derive_n_and_p_bar() {
    let (campaign, results) = hand_made("Team(algorithm: Ant, agents: 1)", |k, o| {
        o.first_discovery_step = Some([50, 90][k.run]);
        o.max_visits = if k.run == 0 { 3 + (k.field as u32 % 2) } else { 9 };
        o.visit_histogram = vec![0, 40, 30, 20, 5, 0, 5];
        o.reachable_cells = 100;
    });
    let v = View { campaign: &campaign, results: &results };
    let got: Vec<(String, String, String, Verdict)> = v
        .evaluate(&ClaimSpec::EstimateParams { n: 7, p_bar: 0.6 })
        .into_iter()
        .map(|c| (c.what, c.ours, c.difference, c.verdict))
        .collect();
    let row = |a: &str, b: &str, c: &str, v| (a.to_string(), b.to_string(), c.to_string(), v);
    assert_eq!(
        got,
        [
            row("n, the revisit limit", "3", "-4", Verdict::Not),
            row("P-bar, the revisit probability", "0.550", "-0.050", Verdict::Reproduced),
            row("P-bar with n = 7", "0.600", "+0.000", Verdict::Reproduced),
        ]
    );
}

#[test]
fn claims_csv_carries_the_verdict_and_the_runs() {
    let (campaign, results) = four_teams();
    let v = View { campaign: &campaign, results: &results };
    let spec = ClaimSpec::Compare {
        what: "ANT, against BRW",
        stated: "faster",
        a: first(Algorithm::Ant, "ANT"),
        b: first(Algorithm::Brw, "BRW"),
        metric: Metric::Discovery,
        fields: Fields::All,
        relation: Relation::Faster,
    };
    let csv = String::from_utf8(claims_csv(&v.evaluate(&spec)).unwrap()).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("claim,dissertation,usar,difference,verdict,runs"));
    let row = lines.next().unwrap();
    assert!(row.starts_with("\"ANT, against BRW\",faster,\"ANT 70.0 steps, BRW 125.5 steps\","), "{row}");
    assert!(row.ends_with(",reproduced,ant-1 12/12; brw-1 12/12"), "{row}");
}

/// A reduced copy is held against the full scene: the same verdicts and every team's mean
/// steps inside the copy's interval agree; a verdict turned, or a mean outside, does not.
#[test]
fn a_reduced_copy_disagrees_with_its_full_scene_by_a_verdict_or_a_mean_outside_its_interval() {
    use crate::report::ablation::disagreements;
    let teams = "Team(algorithm: Edaea, agents: 1), Team(algorithm: HybridBrickMortar, agents: 1)";
    // Fig 5.4's claim: EDAEA faster than Hybrid B&M. Steps follow discovery.
    let scene = |edaea: [u64; 2], hybrid: [u64; 2]| {
        hand_named("fig5_4_odometry_error", teams, move |k, o| {
            let s = if k.team == 0 { edaea[k.run] } else { hybrid[k.run] } + k.field as u64;
            o.first_discovery_step = Some(s);
            o.steps = s;
        })
    };
    let full = scene([40, 50], [60, 70]);
    assert_eq!(claims(&full.0, &full.1)[0].verdict, Verdict::Reproduced);
    let same = scene([40, 50], [60, 70]);
    assert_eq!(disagreements((&same.0, &same.1), (&full.0, &full.1)), Vec::<String>::new());
    // Within every interval, the verdict the same: still agrees.
    let near = scene([41, 49], [61, 69]);
    assert!(disagreements((&near.0, &near.1), (&full.0, &full.1)).is_empty());
    // EDAEA slower in the copy: the verdict turns, and both means leave the intervals.
    let turned = scene([80, 90], [30, 40]);
    let got = disagreements((&turned.0, &turned.1), (&full.0, &full.1));
    assert_eq!(got.len(), 3, "{got:?}");
    assert!(got[0].starts_with("\"EDAEA against Hybrid B&M\": not here"), "{}", got[0]);
    assert!(got[1].starts_with("edaea-1: mean steps 87.5 (interval"), "{}", got[1]);
}

/// §8.1.1's level 1 is stated at p < 0.2, "not significant": it is judged at its own bound,
/// the levels stated below 5 % at 5 %.
#[test]
fn a_level_stated_at_a_weaker_p_is_judged_at_it() {
    // ANT faster than BRW by a little on group 0, with much spread; by far on group 1.
    let (campaign, results) = hand_made("Team(algorithm: Brw, agents: 1), Team(algorithm: Ant, agents: 1)", |k, o| {
        let spread = [0, 60][k.run] + 7 * k.field as u64;
        o.first_discovery_step = Some(match (k.team, k.field >= 3) {
            (0, false) => 100 + spread,
            (_, false) => 80 + spread,
            (0, true) => 200 + k.run as u64,
            _ => 50 + k.run as u64,
        });
    });
    let v = View { campaign: &campaign, results: &results };
    let (brw, ant) = (first(Algorithm::Brw, "BRW"), first(Algorithm::Ant, "ANT"));
    let xs: Vec<f64> = (0..3).flat_map(|f| [100.0 + 7.0 * f as f64, 160.0 + 7.0 * f as f64]).collect();
    let ys: Vec<f64> = xs.iter().map(|x| x - 20.0).collect();
    let p = crate::stats::welch(&xs, &ys).unwrap().2;
    assert!(p > 0.05 && p < 0.5, "the hand-set level 1 is not significant at 5 %: {p}");
    let at = |stated_p: &'static [f64]| {
        v.evaluate(&ClaimSpec::WelchPerGroup { a: brw, b: ant, stated_p, section: "" }).iter().map(|c| c.verdict).collect::<Vec<_>>()
    };
    assert_eq!(at(&[0.5, 0.01]), [Verdict::Reproduced, Verdict::Reproduced], "level 1 at its stated bound");
    assert_eq!(at(&[0.01, 0.01]), [Verdict::Not, Verdict::Reproduced], "a bound below 5 % is judged at 5 %");
}
