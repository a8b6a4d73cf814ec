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
        assert_eq!(got[0].ours, "EDAEA 40.0, Hybrid B&M 10.0 steps");
        assert_eq!(got[0].difference, "EDAEA 4.00 × Hybrid's time");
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
        assert_eq!((got[0].ours.as_str(), got[0].difference.as_str()), ("hybrid-brick-mortar-1 (10.0 steps)", "B&M: NaN"));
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
}
