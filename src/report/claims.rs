//! What the dissertation states for each experiment, beside what the campaign gives (SPEC §9).
//! Claims are keyed by the scene's name; a scene of one's own has none.

use crate::campaign::{Campaign, Results, benchmark_fit, estimate_params};
use crate::stats::Summary;
use crate::strategy::Algorithm;

/// One stated result beside ours.
#[derive(Debug, Clone, PartialEq)]
pub struct Claim {
    pub what: String,
    pub dissertation: String,
    pub ours: String,
    pub difference: String,
}

struct View<'a> {
    campaign: &'a Campaign,
    results: &'a Results,
}

impl View<'_> {
    fn team(&self, a: Algorithm) -> Option<usize> {
        self.campaign.file.scenario.teams.iter().position(|t| t.algorithm == a)
    }

    fn values(&self, t: usize, f: impl Fn(&crate::metrics::RunOutcome) -> Option<f64>) -> Vec<f64> {
        self.results.runs.iter().filter(|r| r.key.team == t).filter_map(|r| f(&r.outcome)).collect()
    }

    fn discovery(&self, a: Algorithm) -> Option<f64> {
        Summary::of(&self.values(self.team(a)?, |o| o.first_discovery_step.map(|s| s as f64))).map(|s| s.mean)
    }

    fn completion(&self, a: Algorithm) -> Option<f64> {
        let xs = self.values(self.team(a)?, |o| Some((o.coverage >= 1.0) as u32 as f64));
        Summary::of(&xs).map(|s| s.mean)
    }

    fn correlation(&self, a: Algorithm, against: &str) -> Option<(f64, f64)> {
        let t = self.team(a)?;
        self.campaign.correlations(self.results).into_iter().find(|c| c.team == t && c.against == against).map(|c| (c.r, c.p))
    }

    /// The team of `a` with `agents` agents.
    fn team_of(&self, a: Algorithm, agents: u32) -> Option<usize> {
        self.campaign.file.scenario.teams.iter().position(|t| t.algorithm == a && t.agents == agents)
    }

    /// Mean of a metric over team `t`'s runs, restricted to field group `group` if given.
    fn mean(&self, t: usize, group: Option<usize>, f: impl Fn(&crate::metrics::RunOutcome) -> Option<f64>) -> Option<f64> {
        let xs: Vec<f64> = self
            .results
            .runs
            .iter()
            .filter(|r| r.key.team == t && group.is_none_or(|g| self.campaign.fields[r.key.field].group == g))
            .filter_map(|r| f(&r.outcome))
            .collect();
        Summary::of(&xs).map(|s| s.mean)
    }

    /// The team with the lowest mean discovery among all but the Oracle.
    fn fastest_explorer(&self) -> Option<(String, f64)> {
        let teams = &self.campaign.file.scenario.teams;
        teams
            .iter()
            .enumerate()
            .filter(|(_, t)| t.algorithm != Algorithm::Oracle)
            .filter_map(|(i, t)| Summary::of(&self.values(i, |o| o.first_discovery_step.map(|s| s as f64))).map(|s| (t.label(), s.mean)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
    }
}

/// Steps to full coverage (Fig 6.13–6.15), to 60 % (§6.4).
fn full(o: &crate::metrics::RunOutcome) -> Option<f64> {
    o.coverage_steps[4].map(|s| s as f64)
}

fn sixty(o: &crate::metrics::RunOutcome) -> Option<f64> {
    o.coverage_steps[1].map(|s| s as f64)
}

/// Steps as hours (a step is 36 s, §3.1).
fn hours(steps: f64) -> f64 {
    steps * 36.0 / 3600.0
}

fn claim(what: &str, dissertation: &str, ours: String, difference: String) -> Claim {
    Claim { what: what.into(), dissertation: dissertation.into(), ours, difference }
}

fn sign(r: f64) -> &'static str {
    if r > 0.0 { "positive" } else { "negative" }
}

fn correlation_claim(v: &View, a: Algorithm, against: &str, stated: &str, expect_positive: bool) -> Option<Claim> {
    let (r, p) = v.correlation(a, against)?;
    let agrees = (r > 0.0) == expect_positive && p < 0.05;
    Some(claim(
        &format!("{} mean discovery against {}", a.name(), against.to_uppercase()),
        stated,
        format!("r = {r:+.3} (p = {p:.2e})"),
        if agrees { "same sign, significant".into() } else { format!("{} and {}", sign(r), if p < 0.05 { "significant" } else { "not significant" }) },
    ))
}

/// The dissertation's stated results for this campaign's scene, beside ours.
pub fn claims(campaign: &Campaign, results: &Results) -> Vec<Claim> {
    let v = View { campaign, results };
    let pct = |x: f64| format!("{:.1} %", 100.0 * x);
    let mut out = Vec::new();
    match campaign.file.scenario.name.as_str() {
        "fig3_5_fdp_vs_brw" | "fig3_5_any_fdp" => {
            out.extend(correlation_claim(&v, Algorithm::Brw, "fdp", "positive (§3.2.2, Fig 3.5)", true));
            out.extend(correlation_claim(&v, Algorithm::Brw, "fdo", "negative (§3.2.2, Fig 3.5)", false));
        }
        "fig3_8_tree_ant_brw_oracle" => {
            out.extend(correlation_claim(&v, Algorithm::Ant, "fdp", "rises with FDP (Fig 3.8)", true));
            out.extend(correlation_claim(&v, Algorithm::Tree, "fdp", "rises with FDP (Fig 3.8)", true));
        }
        "fig5_1_discovery_33" => {
            if let Some((team, mean)) = v.fastest_explorer() {
                let bm = v.discovery(Algorithm::BrickMortar).unwrap_or(f64::NAN);
                out.push(claim("fastest team after the Oracle", "B&M", format!("{team} ({mean:.1} steps)"), if team.starts_with("brick-mortar") { "as stated".into() } else { format!("B&M: {bm:.1}") }));
            }
            if let (Some(d), Some(o), Some(b)) = (v.discovery(Algorithm::Daea), v.discovery(Algorithm::Oracle), v.discovery(Algorithm::Brw)) {
                out.push(claim("DAEA against the Oracle", "\"very close\"", format!("{:.2} × the Oracle's time", d / o), format!("{:.1} steps more", d - o)));
                out.push(claim("DAEA against BRW", "significantly faster, p < 0.008", format!("{:.3} × BRW's time", d / b), "see the Welch table".into()));
            }
        }
        "sec5_3_bm_completion_with_error" => {
            if let Some(c) = v.completion(Algorithm::BrickMortar) {
                out.push(claim("B&M runs covering every cell under the 6.6 % error", "17 of 100 (17 %)", pct(c), format!("{:+.1} points", 100.0 * c - 17.0)));
            }
            if let Some(c) = v.completion(Algorithm::HybridBrickMortar) {
                out.push(claim("Hybrid B&M runs covering every cell", "\"cannot promise a full coverage\"", pct(c), "–".into()));
            }
        }
        "fig5_4_odometry_error" => {
            if let (Some(e), Some(h)) = (v.discovery(Algorithm::Edaea), v.discovery(Algorithm::HybridBrickMortar)) {
                out.push(claim("EDAEA against Hybrid B&M", "EDAEA deals with the uncertainty better", format!("EDAEA {e:.1}, Hybrid B&M {h:.1} steps"), format!("EDAEA {:.2} × Hybrid's time", e / h)));
            }
        }
        "fig6_13_tech1_50" | "fig6_14_tech2_50" => {
            let (e, t4, t12) = (v.team_of(Algorithm::Edaea, 1), v.team_of(Algorithm::Teslisma, 4), v.team_of(Algorithm::Teslisma, 12));
            if let (Some(e), Some(t4), Some(t12)) = (e.and_then(|t| v.mean(t, None, full)), t4.and_then(|t| v.mean(t, None, full)), t12.and_then(|t| v.mean(t, None, full))) {
                out.push(claim(
                    "full-coverage time, one EDAEA agent against TeSLiSMA teams of 4 and 12 (50x50)",
                    "the teams faster than the single agent (§6.2.6)",
                    format!("EDAEA-1 {e:.0}, TeSLiSMA-4 {t4:.0}, TeSLiSMA-12 {t12:.0} steps"),
                    format!("TeSLiSMA-12 {:.2} × the single agent's time", t12 / e),
                ));
            }
            if let Some(t) = v.team_of(Algorithm::Teslisma, 12) {
                out.push(claim("TeSLiSMA-12 runs reaching full coverage", "every run (Fig 6.13–6.14)", pct(v.mean(t, None, |o| Some((o.coverage >= 1.0) as u32 as f64)).unwrap_or(0.0)), "–".into()));
            }
        }
        "fig6_15_tech1_100" => {
            if let Some(t) = v.team_of(Algorithm::Teslisma, 30).and_then(|t| v.mean(t, None, full)) {
                out.push(claim("full-coverage time of 30 agents on 100x100", "about 12 hours (§6.3)", format!("{t:.0} steps = {:.1} hours", hours(t)), format!("{:.2} × the stated time", hours(t) / 12.0)));
            }
        }
        "fig6_16_kidnap" => {
            let xs: Vec<f64> = v.results.runs.iter().filter_map(|r| r.outcome.kidnap_recovery_steps()).collect();
            if let Some(s) = Summary::of(&xs) {
                let max = xs.iter().copied().fold(0.0, f64::max);
                out.push(claim("kidnap recovery time, mean", "47 steps once the team has spread (§6.3.2)", format!("{:.1} steps over {} kidnaps", s.mean, s.n), format!("{:+.1} steps", s.mean - 47.0)));
                out.push(claim("kidnap recovery time, longest", "54 steps", format!("{max:.0} steps"), format!("{:+.0} steps", max - 54.0)));
            }
        }
        "fig6_17_18_percentage" => {
            for (agents, groups, size) in [(8, 0..3, "50x50"), (26, 3..6, "100x100")] {
                let Some(t) = v.team_of(Algorithm::Teslisma, agents) else { continue };
                let means: Vec<String> = groups.filter_map(|g| v.mean(t, Some(g), sixty)).map(|m| format!("{m:.0}")).collect();
                out.push(claim(&format!("steps to 60 % coverage, {agents} agents on {size} (three levels)"), "under 530 steps on every field (§6.4)", means.join(", "), "–".into()));
            }
        }
        "table6_3_6_4_efficiency" => {
            for (agents, group, stated) in [(24, 0, "TeSLiSMA 2.48, TREE 1.37 (Table 6.3)"), (8, 1, "TeSLiSMA 2.61, TREE 1.24 (Table 6.4)")] {
                let q = |a| v.team_of(a, agents).and_then(|t| v.mean(t, Some(group), |o| o.q_ee_m2_per_hour));
                let r = |a| v.team_of(a, agents).and_then(|t| v.mean(t, Some(group), |o| o.r_sc_m2_per_hour));
                if let (Some(qt), Some(qr), Some(rt), Some(rr)) = (q(Algorithm::Teslisma), q(Algorithm::Tree), r(Algorithm::Teslisma), r(Algorithm::Tree)) {
                    out.push(claim(
                        &format!("Q_EE in m²/hour, {agents} agents"),
                        stated,
                        format!("TeSLiSMA {qt:.3}, TREE {qr:.3}; R_SC {rt:.2} and {rr:.2}"),
                        format!("TeSLiSMA {:.2} × TREE (stated {:.2} ×)", qt / qr, if agents == 24 { 2.48 / 1.37 } else { 2.61 / 1.24 }),
                    ));
                }
            }
        }
        "fig7_2_team_size" => {
            for a in [Algorithm::HybridBrickMortar, Algorithm::Eant, Algorithm::Teslisma] {
                let at = |n| v.team_of(a, n).and_then(|t| v.mean(t, None, |o| o.first_discovery_step.map(|s| s as f64)));
                if let (Some(five), Some(twenty)) = (at(5), at(20)) {
                    out.push(claim(&format!("{a:?} discovery with 5 and with 20 agents"), "Hybrid B&M and EANT change most with team size (§7.1)", format!("{five:.1} and {twenty:.1} steps"), format!("20 agents: {:.2} × the time of 5", twenty / five)));
                }
            }
        }
        "sec8_1_1_pvalues" => {
            let stated = ["< 0.2", "< 0.023", "< 0.042"];
            for c in campaign.comparisons(results).into_iter().filter(|c| c.group.is_some()) {
                let g = c.group.expect("a level");
                out.push(claim(
                    &format!("TeSLiSMA against Hybrid B&M, level {}", g + 1),
                    &format!("TeSLiSMA faster, p {} (§8.1.1)", stated.get(g).unwrap_or(&"–")),
                    format!("Hybrid B&M {:.1}, TeSLiSMA {:.1} steps, p = {:.2e}", c.mean_a, c.mean_b, c.p),
                    if c.mean_b < c.mean_a { "TeSLiSMA faster".into() } else { format!("TeSLiSMA {:.2} × Hybrid's time", c.mean_b / c.mean_a) },
                ));
            }
        }
        "fig7_1_multiagent" => {
            if let Some((team, mean)) = v.fastest_explorer() {
                let t = v.discovery(Algorithm::Teslisma).unwrap_or(f64::NAN);
                out.push(claim("fastest team to the first victim, 10 agents, 6.6 % odometry error", "TeSLiSMA (§7.1, Fig 7.1)", format!("{team} at {mean:.1} steps; TeSLiSMA {t:.1}"), format!("TeSLiSMA {:.2} × the fastest", t / mean)));
            }
            if let (Some(e), Some(h)) = (v.discovery(Algorithm::Eant), v.discovery(Algorithm::HybridBrickMortar)) {
                out.push(claim("EANT against Hybrid B&M", "very close (§7.1)", format!("EANT {e:.1}, Hybrid B&M {h:.1} steps"), format!("EANT {:.2} × Hybrid's time", e / h)));
            }
        }
        "sec5_4_2_frontier_reach" => {
            if let Some(t) = v.team(Algorithm::Edaea) {
                let xs = v.values(t, |o| o.frontier_reach_share());
                if let Some(s) = Summary::of(&xs) {
                    out.push(claim("information episodes reaching new ground (48 points, 4 actions)", "77.6 %", pct(s.mean), format!("{:+.1} points", 100.0 * s.mean - 77.6)));
                }
            }
        }
        "fig4_4_oracle_vs_predicted" => {
            use crate::metrics::benchmark::{DISSERTATION_W, predicted, psd};
            let fields = &campaign.fields;
            let predicted: f64 = fields.iter().map(|f| predicted(DISSERTATION_W, psd(f.map.free_cells(), f.map.cell_count(), f.complexity.fdp_2d))).sum::<f64>() / fields.len().max(1) as f64;
            if let Some(b) = v.discovery(Algorithm::Brw) {
                out.push(claim("BRW discovery predicted by the benchmark (W = (64, 42)), mean over the fields", &format!("{predicted:.1} steps"), format!("{b:.1} steps measured (5 BRW agents)"), format!("{:.2} × the prediction", b / predicted)));
            }
            if let (Some(o), Some(t), Some(a)) = (v.discovery(Algorithm::Oracle), v.discovery(Algorithm::Tree), v.discovery(Algorithm::Ant)) {
                out.push(claim("the lone Oracle against 5 TREE and 5 ANT agents", "the Oracle far faster (\"perform poorly\")", format!("Oracle {o:.1}, TREE {t:.1}, ANT {a:.1} steps"), format!("TREE {:.1}×, ANT {:.1}× the Oracle", t / o, a / o)));
            }
        }
        "fig4_2_4_3_psd_regression" => {
            if let Ok(fit) = benchmark_fit(campaign, results, None, 0.0) {
                let (w, d) = (fit.fitted, fit.dissertation);
                out.push(claim("W of y = w0 + w1 / PSD (eq 4.13), least squares", "(64, 42)", format!("({:.1}, {:.1}), R² = {:.3}", w.w.0, w.w.1, w.r2), format!("({:+.1}, {:+.1})", w.w.0 - 64.0, w.w.1 - 42.0)));
                out.push(claim("the dissertation's W on these fields", "–", format!("R² = {:.3}, mean error {:.1} steps", d.r2, d.mean_abs_error), format!("fitted W: mean error {:.1} steps", w.mean_abs_error)));
            }
        }
        "sec4_3_2_estimate_params" => {
            for e in estimate_params(campaign, results, None) {
                out.push(claim("n, the revisit limit", "7", e.n.to_string(), format!("{:+}", e.n as i64 - 7)));
                out.push(claim("P-bar, the revisit probability", "0.83", format!("{:.3}", e.p_bar), format!("{:+.3}", e.p_bar - 0.83)));
            }
            for e in estimate_params(campaign, results, Some(7)) {
                out.push(claim("P-bar with n = 7", "0.83", format!("{:.3}", e.p_bar), format!("{:+.3}", e.p_bar - 0.83)));
            }
        }
        _ => {}
    }
    out
}
