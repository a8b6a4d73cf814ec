//! What the dissertation states for each experiment, beside what the campaign gives (SPEC §9).
//! Claims are data: [`registry::REGISTRY`] holds each scene's stated results, keyed by the
//! scene's name, as [`spec::ClaimSpec`]s; [`evaluate`] measures ours for each kind. A scene of
//! one's own has none.

mod evaluate;
mod registry;
mod spec;

use crate::campaign::{Campaign, Results};

/// One stated result beside ours.
#[derive(Debug, Clone, PartialEq)]
pub struct Claim {
    pub what: String,
    pub dissertation: String,
    pub ours: String,
    pub difference: String,
}

/// The registry's claims for the scene named `scene`; none for a scene not in it.
fn specs(scene: &str) -> &'static [spec::ClaimSpec] {
    registry::REGISTRY.iter().find(|(name, _)| *name == scene).map_or(&[], |(_, specs)| specs)
}

/// The dissertation's stated results for this campaign's scene, beside ours.
pub fn claims(campaign: &Campaign, results: &Results) -> Vec<Claim> {
    let v = evaluate::View { campaign, results };
    specs(&campaign.file.scenario.name).iter().flat_map(|s| v.evaluate(s)).collect()
}

#[cfg(test)]
mod tests {
    use std::collections::HashSet;
    use std::path::Path;

    use super::evaluate::{View, agreement, hours, pct};
    use super::spec::{ClaimSpec, Metric};
    use super::*;
    use crate::campaign::{Progress, RunPlan, Shard};
    use crate::scenario::ScenarioFile;
    use crate::strategy::Algorithm;

    /// The thesis's scenes the dissertation states no number for that usar compares.
    const WITHOUT_CLAIMS: [&str; 3] = ["fig3_6_pmf", "fig5_2_reward", "fig5_5_edaea_coverage"];

    fn scenes() -> std::path::PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes")
    }

    #[test]
    fn every_thesis_scene_with_claims_has_a_registry_entry_and_every_entry_is_a_scene() {
        let thesis = std::fs::read_to_string(scenes().join("thesis.ron")).unwrap();
        let listed: Vec<&str> = thesis.split('"').filter_map(|s| s.strip_suffix(".ron")).collect();
        assert_eq!(listed.len(), 22, "the thesis lists its 22 scenes");
        for scene in &listed {
            assert_eq!(specs(scene).is_empty(), WITHOUT_CLAIMS.contains(scene), "{scene}: claims in the registry or not");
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
    fn a_scene_of_ones_own_has_no_claims() {
        assert!(specs("quickstart").is_empty());
        assert!(specs("").is_empty());
    }

    #[test]
    fn the_formatting_helpers_read_as_the_report_prints_them() {
        assert_eq!(pct(0.17), "17.0 %");
        assert_eq!(pct(1.0), "100.0 %");
        assert_eq!(hours(1200.0), 12.0, "a step is 36 s");
        assert_eq!(agreement(0.3, 0.01, true), "same sign, significant");
        assert_eq!(agreement(-0.3, 0.01, false), "same sign, significant");
        assert_eq!(agreement(0.3, 0.01, false), "positive and significant");
        assert_eq!(agreement(-0.3, 0.2, true), "negative and not significant");
        assert_eq!(agreement(0.3, 0.2, true), "positive and not significant");
    }

    /// Two fields, two runs each, of an EDAEA and a Hybrid B&M agent, their outcomes then set by hand.
    fn campaign() -> (Campaign, Results) {
        let text = "Scenario(name: \"claims\", seed: 5, runs: 2, stop: FirstVictim, max_steps: 50, \
                    fields: [Generate(size: (20, 20), count: 2, victims: 1, generators: 2)], \
                    teams: [Team(algorithm: Edaea, agents: 1), Team(algorithm: HybridBrickMortar, agents: 1)])";
        let campaign = Campaign::prepare(ScenarioFile::parse(text.as_bytes(), Path::new("claims.ron")).unwrap()).unwrap();
        let done = HashSet::new();
        let mut results = campaign.run(1, &Progress::new(8, true), &RunPlan { shard: Shard::WHOLE, done: &done, journal: None }).unwrap();
        assert_eq!(results.runs.len(), 8);
        // EDAEA finds the victim at 30, 50, 40, 40 steps and covers everything once; Hybrid B&M at 10 always, never.
        for (i, r) in results.runs.iter_mut().enumerate() {
            let edaea = r.key.team == 0;
            r.outcome.first_discovery_step = Some(if edaea { [30, 50, 40, 40][i / 2] } else { 10 });
            r.outcome.coverage = if edaea && i == 0 { 1.0 } else { 0.5 };
        }
        (campaign, results)
    }

    #[test]
    fn the_evaluators_measure_ours_from_the_runs() {
        let (campaign, results) = campaign();
        let v = View { campaign: &campaign, results: &results };
        let pair = ClaimSpec::Pair {
            what: "EDAEA against Hybrid B&M",
            stated: "better",
            a: (Algorithm::Edaea, "EDAEA"),
            b: (Algorithm::HybridBrickMortar, "Hybrid B&M"),
            b_short: "Hybrid",
        };
        let got = v.evaluate(&pair);
        assert_eq!(got.len(), 1);
        assert_eq!(got[0].ours, "EDAEA 40.0 steps, Hybrid B&M 10.0 steps");
        assert_eq!(got[0].difference, "EDAEA 4.00 × Hybrid's time");
        // A mean over the runs that found the victim says how many did.
        let (same, mut short) = self::campaign();
        short.runs[0].outcome.first_discovery_step = None;
        let v_short = View { campaign: &same, results: &short };
        assert_eq!(v_short.evaluate(&pair)[0].ours, "EDAEA 43.3 steps in 3 of 4 runs, Hybrid B&M 10.0 steps");
        let share = ClaimSpec::Share {
            what: "covering",
            stated: "17 %",
            algorithm: Algorithm::Edaea,
            metric: Metric::Completed,
            percent: Some(17.0),
        };
        let got = v.evaluate(&share);
        assert_eq!((got[0].ours.as_str(), got[0].difference.as_str()), ("25.0 %", "+8.0 points"));
        let fastest = ClaimSpec::FastestIs { what: "fastest", stated: "B&M", algorithm: Algorithm::BrickMortar };
        let got = v.evaluate(&fastest);
        assert_eq!((got[0].ours.as_str(), got[0].difference.as_str()), ("hybrid-brick-mortar-1 (10.0 steps)", "B&M: –"));
        let teams = ClaimSpec::OneAgainstTeams {
            what: "teams",
            stated: "",
            one: (Algorithm::Edaea, 1, "EDAEA"),
            teams: &[(Algorithm::HybridBrickMortar, 1, "Hybrid")],
            metric: Metric::Discovery,
        };
        let got = v.evaluate(&teams);
        assert_eq!(
            (got[0].ours.as_str(), got[0].difference.as_str()),
            ("EDAEA-1 40, Hybrid-1 10 steps", "Hybrid-1 0.25 × the single agent's time")
        );
        let groups = ClaimSpec::GroupMeans {
            what: "groups",
            stated: "",
            algorithm: Algorithm::Edaea,
            agents: 1,
            groups: 0..2,
            metric: Metric::Discovery,
        };
        assert_eq!(v.evaluate(&groups)[0].ours, "40", "one field group, the second absent");
    }

    #[test]
    fn claims_made_together_are_all_made_or_none() {
        const CLOSE: ClaimSpec =
            ClaimSpec::CloseTo { what: "close", stated: "", a: Algorithm::Edaea, b: Algorithm::HybridBrickMortar, of: "its time" };
        const TO_ORACLE: ClaimSpec =
            ClaimSpec::CloseTo { what: "close", stated: "", a: Algorithm::Edaea, b: Algorithm::Oracle, of: "its time" };
        let (campaign, results) = campaign();
        let v = View { campaign: &campaign, results: &results };
        let got = v.evaluate(&ClaimSpec::Together(&[CLOSE, CLOSE]));
        assert_eq!(got.len(), 2);
        assert_eq!((got[0].ours.as_str(), got[0].difference.as_str()), ("4.00 × its time", "30.0 steps more"));
        assert!(v.evaluate(&ClaimSpec::Together(&[CLOSE, TO_ORACLE])).is_empty(), "no Oracle team");
    }

    /// Six fields in two groups of three (fields 0–2, 3–5), two runs each, of `teams`; every
    /// run's outcome then set by `set` from its key, so each claim's numbers follow by hand.
    fn hand_made(teams: &str, set: impl Fn(crate::campaign::RunKey, &mut crate::metrics::RunOutcome)) -> (Campaign, Results) {
        let text = format!(
            "Scenario(name: \"hand\", seed: 3, runs: 2, stop: FirstVictim, max_steps: 5, teams: [{teams}], \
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

    /// BRW finds the victim at 100 + 10 f + run steps on field f (per-field means 100.5,
    /// 110.5, …, 150.5; overall 125.5); the Oracle at 20; ANT-1 at 60 and 80 (mean 70);
    /// ANT-3 at 30 and 40 (mean 35), covering everything in 1000 and 1200 steps (mean 1100)
    /// on its first run only, kidnapped and recovered in 30 and 60 steps.
    fn four_teams() -> (Campaign, Results) {
        hand_made(
            "Team(algorithm: Brw, agents: 1), Team(algorithm: Oracle, agents: 1), Team(algorithm: Ant, agents: 1), Team(algorithm: Ant, agents: 3)",
            |k, o| {
                let (f, run) = (k.field as u64, k.run as u64);
                o.first_discovery_step = Some(match k.team {
                    0 => 100 + 10 * f + run,
                    1 => 20,
                    2 => [60, 80][k.run],
                    _ => [30, 40][k.run],
                });
                o.coverage = if k.team == 3 && k.run == 0 { 1.0 } else { 0.5 };
                o.coverage_steps[4] = (k.team == 3).then_some([1000, 1200][k.run]);
                o.kidnap = (k.team == 3).then_some((100, Some([30, 60][k.run])));
                // Q_EE and R_SC: BRW 3.0 and 0.5, ANT-1 1.5 and 0.25 on group 1; 100 on group 0.
                let group1 = k.field >= 3;
                o.q_ee_m2_per_hour = Some(match (k.team, group1) {
                    (_, false) => 100.0,
                    (0, true) => 3.0,
                    _ => 1.5,
                });
                o.r_sc_m2_per_hour = Some(if k.team == 0 { 0.5 } else { 0.25 });
            },
        )
    }

    fn one(v: &View, spec: &ClaimSpec) -> (String, String) {
        let got = v.evaluate(spec);
        assert_eq!(got.len(), 1, "{spec:?}: {got:?}");
        (got[0].ours.clone(), got[0].difference.clone())
    }

    fn pair(ours: &str, difference: &str) -> (String, String) {
        (ours.into(), difference.into())
    }

    #[test]
    fn the_team_claims_read_the_hand_set_means() {
        let (campaign, results) = four_teams();
        let v = View { campaign: &campaign, results: &results };
        let fastest = ClaimSpec::FastestAgainst { what: "", stated: "", algorithm: Algorithm::Brw, name: "BRW" };
        assert_eq!(one(&v, &fastest), pair("ant-3 at 35.0 steps; BRW 125.5 steps", "BRW 3.59 × the fastest"), "125.5 / 35 = 3.586");
        let faster =
            ClaimSpec::FasterThan { what: "", stated: "", a: Algorithm::Ant, b: Algorithm::Brw, of: "BRW's time", difference: "see Welch" };
        assert_eq!(one(&v, &faster), pair("0.558 × BRW's time", "see Welch"), "the first ANT team: 70 / 125.5");
        let lone = ClaimSpec::Lone {
            what: "",
            stated: "",
            one: (Algorithm::Oracle, "Oracle"),
            others: &[(Algorithm::Ant, "ANT"), (Algorithm::Brw, "BRW")],
        };
        assert_eq!(one(&v, &lone), pair("Oracle 20.0, ANT 70.0, BRW 125.5 steps", "ANT 3.5×, BRW 6.3× the Oracle"));
        let size = ClaimSpec::TeamSize { what: "", stated: "", algorithm: Algorithm::Ant, small: 1, large: 3, metric: Metric::Discovery };
        assert_eq!(one(&v, &size), pair("70.0 and 35.0 steps", "3 agents: 0.50 × the time of 1"));
        let hours =
            ClaimSpec::Hours { what: "", stated: "", algorithm: Algorithm::Ant, agents: 3, metric: Metric::FullCoverage, hours: 10.0 };
        assert_eq!(one(&v, &hours), pair("1100 steps = 11.0 hours", "1.10 × the stated time"), "1100 steps of 36 s");
        let covers = ClaimSpec::EveryRunCovers { what: "", stated: "", algorithm: Algorithm::Ant, agents: 3 };
        assert_eq!(one(&v, &covers), pair("50.0 %", "–"), "one run of two covers");
        let absent = ClaimSpec::EveryRunCovers { what: "", stated: "", algorithm: Algorithm::Ant, agents: 7 };
        assert!(v.evaluate(&absent).is_empty(), "no ANT team of 7");
        let kidnap = ClaimSpec::KidnapRecovery { stated_mean: "", mean: 40.0, stated_longest: "", longest: 50.0 };
        let got = v.evaluate(&kidnap);
        assert_eq!(got.len(), 2);
        assert_eq!((got[0].ours.as_str(), got[0].difference.as_str()), ("45.0 steps over 12 kidnaps", "+5.0 steps"));
        assert_eq!((got[1].ours.as_str(), got[1].difference.as_str()), ("60 steps", "+10 steps"));
        let efficiency = ClaimSpec::Efficiency {
            what: "",
            stated: "",
            agents: 1,
            group: 1,
            a: (Algorithm::Brw, "BRW"),
            b: (Algorithm::Ant, "ANT"),
            stated_q: (2.0, 1.0),
        };
        // In cells per agent-hour by default (a cell is 0.01 m²), in m² under the other reading.
        assert_eq!(
            one(&v, &efficiency),
            pair(
                "BRW 300.000, ANT 150.000 cells per agent-hour (q-ee-units); R_SC 50.00 and 25.00",
                "BRW 150.00 × the stated, ANT 150.00 ×; BRW 2.00 × ANT (stated 2.00 ×)"
            ),
            "group 1 only"
        );
        let mut m2 = campaign.file.clone();
        m2.pick(&crate::scenario::readings::Choices(vec!["q-ee-units=m2-per-agent-hour".parse().unwrap()]));
        let campaign = crate::campaign::Campaign { file: m2, fields: campaign.fields.clone(), inputs: Vec::new() };
        let v = View { campaign: &campaign, results: &results };
        assert_eq!(
            one(&v, &efficiency),
            pair(
                "BRW 3.000, ANT 1.500 m² per agent-hour (q-ee-units); R_SC 0.50 and 0.25",
                "BRW 1.50 × the stated, ANT 1.50 ×; BRW 2.00 × ANT (stated 2.00 ×)"
            )
        );
    }

    /// BRW and ANT-1 as above; what the statistics give on these samples is computed here
    /// with the tested helpers of `crate::stats`, and the claims must report exactly it.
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
        let got = v.evaluate(&correlation);
        assert_eq!(got[0].what, "brw mean discovery against FDP");
        assert_eq!(
            (got[0].ours.clone(), got[0].difference.clone()),
            (format!("r = {r:+.3} ({})", crate::stats::PValue(p).stated()), agreement(r, p, true))
        );

        let welch = ClaimSpec::WelchPerGroup { a: "BRW", a_short: "B", b: "ANT", stated_p: &["< 0.1"], section: "§x" };
        let got = v.evaluate(&welch);
        assert_eq!(got.len(), 2, "one claim per field group");
        for (g, c) in got.iter().enumerate() {
            let f0 = 3 * g as u64;
            let brw: Vec<f64> = (f0..f0 + 3).flat_map(|f| [100 + 10 * f, 101 + 10 * f]).map(|s| s as f64).collect();
            let (_, _, p) = crate::stats::welch(&brw, &[60.0, 80.0, 60.0, 80.0, 60.0, 80.0]).unwrap();
            assert_eq!(c.what, format!("ANT against BRW, level {}", g + 1));
            assert_eq!(c.dissertation, format!("ANT faster, p {} (§x)", ["< 0.1", "–"][g]), "a level with no stated p");
            assert_eq!(c.ours, format!("BRW {:.1}, ANT 70.0 steps, {}", [110.5, 140.5][g], crate::stats::PValue(p).stated()));
            assert_eq!(c.difference, "ANT faster");
        }
    }

    /// The benchmark claims (Alg 5): W fitted to BRW's per-field means by least squares and
    /// the prediction of the dissertation's W, both worked out here from each field's P(f).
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
            1.0 - xs.iter().zip(&ys).map(|(x, y)| (y - w.0 - w.1 * x).powi(2)).sum::<f64>()
                / ys.iter().map(|y| (y - my).powi(2)).sum::<f64>()
        };
        let got = v.evaluate(&ClaimSpec::BenchmarkFit { stated: "(64, 42)", w: (64.0, 42.0) });
        assert_eq!(got.len(), 2);
        assert_eq!(got[0].ours, format!("({w0:.1}, {w1:.1}), R² = {:.3}", r2((w0, w1))));
        assert_eq!(got[0].difference, format!("({:+.1}, {:+.1})", w0 - 64.0, w1 - 42.0));
        assert_eq!(got[1].ours, format!("R² = {:.3}, mean error {:.1} steps", r2((64.0, 42.0)), error((64.0, 42.0))));
        assert_eq!(got[1].difference, format!("fitted W: mean error {:.1} steps", error((w0, w1))));

        let predicted = xs.iter().map(|x| 64.0 + 42.0 * x).sum::<f64>() / 6.0;
        let got = v.evaluate(&ClaimSpec::Prediction { what: "", algorithm: Algorithm::Brw, measured: "BRW" });
        assert_eq!(got[0].dissertation, format!("{predicted:.1} steps"));
        assert_eq!(
            (got[0].ours.clone(), got[0].difference.clone()),
            pair("125.5 steps measured (BRW)", &format!("{:.2} × the prediction", 125.5 / predicted))
        );
    }

    /// §4.3.2 on runs whose revisits are set by hand: on every field the first run is the
    /// fastest, revisiting its most visited cell 2 times (even fields) or 3 (odd), so n = 3
    /// (the second run's 8 revisits do not count); every run's 100 reachable cells are
    /// visited 1 (40), 2 (30), 3 (20), 4 (5) and 6 (5) times, so P̄ = (30 + 20 + 5) / 100 =
    /// 0.55 with n = 3 and 0.60 with n = 7.
    #[test]
    fn the_parameter_claims_re_derive_n_and_p_bar() {
        let (campaign, results) = hand_made("Team(algorithm: Ant, agents: 1)", |k, o| {
            o.first_discovery_step = Some([50, 90][k.run]);
            o.max_visits = if k.run == 0 { 3 + (k.field as u32 % 2) } else { 9 };
            o.visit_histogram = vec![0, 40, 30, 20, 5, 0, 5];
            o.reachable_cells = 100;
        });
        let v = View { campaign: &campaign, results: &results };
        let got: Vec<(String, String, String)> =
            v.evaluate(&ClaimSpec::EstimateParams { n: 7, p_bar: 0.83 }).into_iter().map(|c| (c.what, c.ours, c.difference)).collect();
        let row = |a: &str, b: &str, c: &str| (a.to_string(), b.to_string(), c.to_string());
        assert_eq!(
            got,
            [
                row("n, the revisit limit", "3", "-4"),
                row("P-bar, the revisit probability", "0.550", "-0.280"),
                row("P-bar with n = 7", "0.600", "-0.230"),
            ]
        );
    }
}
