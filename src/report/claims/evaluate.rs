//! Ours beside each kind of claim: one small evaluator per [`ClaimSpec`] variant. A claim
//! whose teams or runs the campaign lacks is left out.

use super::Claim;
use super::spec::{ClaimSpec, Metric, SizedTeam};
use crate::campaign::{Campaign, Results, benchmark_fit, estimate_params};
use crate::metrics::RunOutcome;
use crate::stats::{PValue, Summary};
use crate::strategy::Algorithm;

/// A finished campaign as the claims read it.
pub(super) struct View<'a> {
    pub(super) campaign: &'a Campaign,
    pub(super) results: &'a Results,
}

impl View<'_> {
    /// The scenario's first team of `a`.
    fn team(&self, a: Algorithm) -> Option<usize> {
        self.campaign.file.scenario.teams.iter().position(|t| t.algorithm == a)
    }

    /// The team of `a` with `agents` agents.
    fn team_of(&self, a: Algorithm, agents: u32) -> Option<usize> {
        self.campaign.file.scenario.teams.iter().position(|t| t.algorithm == a && t.agents == agents)
    }

    /// Mean of a metric over team `t`'s runs, restricted to field group `group` if given.
    fn mean(&self, t: usize, group: Option<usize>, f: impl Fn(&RunOutcome) -> Option<f64>) -> Option<f64> {
        self.measured(t, group, f).map(|m| m.mean)
    }

    /// The mean of a metric over the runs of team `t` that reached it, and how many did.
    fn measured(&self, t: usize, group: Option<usize>, f: impl Fn(&RunOutcome) -> Option<f64>) -> Option<Measured> {
        let runs: Vec<&RunOutcome> = self
            .results
            .runs
            .iter()
            .filter(|r| r.key.team == t && group.is_none_or(|g| self.campaign.fields[r.key.field].group == g))
            .map(|r| &r.outcome)
            .collect();
        let xs: Vec<f64> = runs.iter().filter_map(|o| f(o)).collect();
        Summary::of(&xs).map(|s| Measured { mean: s.mean, reached: xs.len(), runs: runs.len() })
    }

    /// Mean discovery of the first team of `a`.
    fn discovery(&self, a: Algorithm) -> Option<f64> {
        self.discovered(a).map(|m| m.mean)
    }

    fn discovered(&self, a: Algorithm) -> Option<Measured> {
        self.measured(self.team(a)?, None, |o| Metric::Discovery.of(o))
    }

    fn correlation(&self, a: Algorithm, against: &str) -> Option<(f64, f64)> {
        let t = self.team(a)?;
        self.campaign.correlations(self.results).into_iter().find(|c| c.team == t && c.against == against).map(|c| (c.r, c.p))
    }

    /// The team with the lowest mean discovery among all but the Oracle, with how many of
    /// its runs found a victim.
    fn fastest_explorer(&self) -> Option<(String, Measured)> {
        let teams = &self.campaign.file.scenario.teams;
        teams
            .iter()
            .enumerate()
            .filter(|(_, t)| t.algorithm != Algorithm::Oracle)
            .filter_map(|(i, t)| self.measured(i, None, |o| Metric::Discovery.of(o)).map(|m| (t.label(), m)))
            .min_by(|a, b| a.1.mean.total_cmp(&b.1.mean))
    }

    /// Our side of `spec`, in the order the report lists it.
    pub(super) fn evaluate(&self, spec: &ClaimSpec) -> Vec<Claim> {
        use ClaimSpec::*;
        let one = match *spec {
            Together(specs) => return self.together(specs),
            KidnapRecovery { stated_mean, mean, stated_longest, longest } => {
                return self.kidnap_recovery(stated_mean, mean, stated_longest, longest);
            }
            WelchPerGroup { a, a_short, b, stated_p, section } => return self.welch_per_group(a, a_short, b, stated_p, section),
            BenchmarkFit { stated, w } => return self.benchmark_fit(stated, w),
            EstimateParams { n, p_bar } => return self.estimate_params(n, p_bar),
            Correlation { algorithm, against, stated, positive } => self.correlation_claim(algorithm, against, stated, positive),
            FastestIs { what, stated, algorithm } => self.fastest_is(what, stated, algorithm),
            FastestAgainst { what, stated, algorithm, name } => self.fastest_against(what, stated, algorithm, name),
            CloseTo { what, stated, a, b, of } => self.close_to(what, stated, a, b, of),
            FasterThan { what, stated, a, b, of, difference } => self.faster_than(what, stated, a, b, of, difference),
            Pair { what, stated, a, b, b_short } => self.pair(what, stated, a, b, b_short),
            Share { what, stated, algorithm, metric, percent } => self.share(what, stated, algorithm, metric, percent),
            EveryRunCovers { what, stated, algorithm, agents } => self.every_run_covers(what, stated, algorithm, agents),
            OneAgainstTeams { what, stated, one, teams, metric } => self.one_against_teams(what, stated, one, teams, metric),
            Lone { what, stated, one, others } => self.lone(what, stated, one, others),
            Hours { what, stated, algorithm, agents, metric, hours } => self.hours(what, stated, algorithm, agents, metric, hours),
            GroupMeans { what, stated, algorithm, agents, ref groups, metric } => {
                self.group_means(what, stated, algorithm, agents, groups.clone(), metric)
            }
            Efficiency { what, stated, agents, group, a, b, stated_q } => self.efficiency(what, stated, agents, group, a, b, stated_q),
            TeamSize { what, stated, algorithm, small, large, metric } => self.team_size(what, stated, algorithm, small, large, metric),
            Prediction { what, algorithm, measured } => self.prediction(what, algorithm, measured),
        };
        one.into_iter().collect()
    }

    fn correlation_claim(&self, a: Algorithm, against: &str, stated: &str, positive: bool) -> Option<Claim> {
        let (r, p) = self.correlation(a, against)?;
        Some(claim(
            &format!("{} mean discovery against {}", a.name(), against.to_uppercase()),
            stated,
            format!("r = {r:+.3} ({})", PValue(p).stated()),
            agreement(r, p, positive),
        ))
    }

    fn fastest_is(&self, what: &str, stated: &str, a: Algorithm) -> Option<Claim> {
        let (team, m) = self.fastest_explorer()?;
        let theirs = self.discovered(a).map_or("–".into(), |t| t.steps());
        let difference = if team.starts_with(a.name()) { "as stated".into() } else { format!("{stated}: {theirs}") };
        Some(claim(what, stated, format!("{team} ({})", m.steps()), difference))
    }

    fn fastest_against(&self, what: &str, stated: &str, a: Algorithm, name: &str) -> Option<Claim> {
        let (team, m) = self.fastest_explorer()?;
        let t = self.discovered(a);
        let theirs = t.map_or("–".into(), |t| t.steps());
        let ratio = t.map_or(f64::NAN, |t| t.mean) / m.mean;
        Some(claim(what, stated, format!("{team} at {}; {name} {theirs}", m.steps()), format!("{name} {ratio:.2} × the fastest")))
    }

    fn close_to(&self, what: &str, stated: &str, a: Algorithm, b: Algorithm, of: &str) -> Option<Claim> {
        let (x, y) = (self.discovery(a)?, self.discovery(b)?);
        Some(claim(what, stated, format!("{:.2} × {of}", x / y), format!("{:.1} steps more", x - y)))
    }

    fn faster_than(&self, what: &str, stated: &str, a: Algorithm, b: Algorithm, of: &str, difference: &str) -> Option<Claim> {
        let (x, y) = (self.discovery(a)?, self.discovery(b)?);
        Some(claim(what, stated, format!("{:.3} × {of}", x / y), difference.into()))
    }

    fn pair(
        &self,
        what: &str,
        stated: &str,
        (a, a_name): (Algorithm, &str),
        (b, b_name): (Algorithm, &str),
        b_short: &str,
    ) -> Option<Claim> {
        let (x, y) = (self.discovered(a)?, self.discovered(b)?);
        let ours = format!("{a_name} {}, {b_name} {}", x.steps(), y.steps());
        Some(claim(what, stated, ours, format!("{a_name} {:.2} × {b_short}'s time", x.mean / y.mean)))
    }

    fn together(&self, specs: &[ClaimSpec]) -> Vec<Claim> {
        let each: Vec<Vec<Claim>> = specs.iter().map(|s| self.evaluate(s)).collect();
        if each.iter().any(Vec::is_empty) { Vec::new() } else { each.concat() }
    }

    fn share(&self, what: &str, stated: &str, a: Algorithm, metric: Metric, percent: Option<f64>) -> Option<Claim> {
        let share = self.mean(self.team(a)?, None, |o| metric.of(o))?;
        Some(claim(what, stated, pct(share), percent.map_or("–".into(), |p| format!("{:+.1} points", 100.0 * share - p))))
    }

    fn every_run_covers(&self, what: &str, stated: &str, a: Algorithm, agents: u32) -> Option<Claim> {
        let t = self.team_of(a, agents)?;
        Some(claim(what, stated, pct(self.mean(t, None, |o| Metric::Completed.of(o)).unwrap_or(0.0)), "–".into()))
    }

    fn one_against_teams(&self, what: &str, stated: &str, one: SizedTeam, teams: &[SizedTeam], metric: Metric) -> Option<Claim> {
        let means = std::iter::once(one)
            .chain(teams.iter().copied())
            .map(|(a, n, name)| Some((format!("{name}-{n}"), self.mean(self.team_of(a, n)?, None, |o| metric.of(o))?)))
            .collect::<Option<Vec<_>>>()?;
        let ours: Vec<String> = means.iter().map(|(name, m)| format!("{name} {m:.0}")).collect();
        let ((_, single), (last, m)) = (&means[0], &means[means.len() - 1]);
        Some(claim(what, stated, format!("{} steps", ours.join(", ")), format!("{last} {:.2} × the single agent's time", m / single)))
    }

    fn lone(&self, what: &str, stated: &str, (one, one_name): (Algorithm, &str), others: &[(Algorithm, &str)]) -> Option<Claim> {
        let o = self.discovery(one)?;
        let theirs = others.iter().map(|&(a, name)| Some((name, self.discovery(a)?))).collect::<Option<Vec<_>>>()?;
        let ours: Vec<String> = theirs.iter().map(|(name, m)| format!("{name} {m:.1}")).collect();
        let ratios: Vec<String> = theirs.iter().map(|(name, m)| format!("{name} {:.1}×", m / o)).collect();
        Some(claim(what, stated, format!("{one_name} {o:.1}, {} steps", ours.join(", ")), format!("{} the {one_name}", ratios.join(", "))))
    }

    fn kidnap_recovery(&self, stated_mean: &str, mean: f64, stated_longest: &str, longest: f64) -> Vec<Claim> {
        let xs: Vec<f64> = self.results.runs.iter().filter_map(|r| r.outcome.kidnap_recovery_steps()).collect();
        let Some(s) = Summary::of(&xs) else { return Vec::new() };
        let max = xs.iter().copied().fold(0.0, f64::max);
        vec![
            claim(
                "kidnap recovery time, mean",
                stated_mean,
                format!("{:.1} steps over {} kidnaps", s.mean, s.n),
                format!("{:+.1} steps", s.mean - mean),
            ),
            claim("kidnap recovery time, longest", stated_longest, format!("{max:.0} steps"), format!("{:+.0} steps", max - longest)),
        ]
    }

    fn hours(&self, what: &str, stated: &str, a: Algorithm, agents: u32, metric: Metric, stated_hours: f64) -> Option<Claim> {
        let t = self.mean(self.team_of(a, agents)?, None, |o| metric.of(o))?;
        Some(claim(
            what,
            stated,
            format!("{t:.0} steps = {:.1} hours", hours(t)),
            format!("{:.2} × the stated time", hours(t) / stated_hours),
        ))
    }

    fn group_means(
        &self,
        what: &str,
        stated: &str,
        a: Algorithm,
        agents: u32,
        groups: std::ops::Range<usize>,
        metric: Metric,
    ) -> Option<Claim> {
        let t = self.team_of(a, agents)?;
        let means: Vec<String> = groups.filter_map(|g| self.mean(t, Some(g), |o| metric.of(o))).map(|m| format!("{m:.0}")).collect();
        Some(claim(what, stated, means.join(", "), "–".into()))
    }

    #[allow(clippy::too_many_arguments)]
    fn efficiency(
        &self,
        what: &str,
        stated: &str,
        agents: u32,
        group: usize,
        (a, a_name): (Algorithm, &str),
        (b, b_name): (Algorithm, &str),
        stated_q: (f64, f64),
    ) -> Option<Claim> {
        let units = self.campaign.file.scenario.spec.readings.q_ee_units;
        let q = |x| self.mean(self.team_of(x, agents)?, Some(group), |o| o.q_ee_m2_per_hour.map(|v| units.from_m2(v)));
        let r = |x| self.mean(self.team_of(x, agents)?, Some(group), |o| o.r_sc_m2_per_hour.map(|v| units.from_m2(v)));
        let (qa, qb, ra, rb) = (q(a)?, q(b)?, r(a)?, r(b)?);
        Some(claim(
            what,
            stated,
            format!("{a_name} {qa:.3}, {b_name} {qb:.3} {} (q-ee-units); R_SC {ra:.2} and {rb:.2}", units.label()),
            format!(
                "{a_name} {:.2} × the stated, {b_name} {:.2} ×; {a_name} {:.2} × {b_name} (stated {:.2} ×)",
                qa / stated_q.0,
                qb / stated_q.1,
                qa / qb,
                stated_q.0 / stated_q.1
            ),
        ))
    }

    fn team_size(&self, what: &str, stated: &str, a: Algorithm, small: u32, large: u32, metric: Metric) -> Option<Claim> {
        let at = |n| self.measured(self.team_of(a, n)?, None, |o| metric.of(o));
        let (s, l) = (at(small)?, at(large)?);
        let ours = if s.reached == s.runs && l.reached == l.runs {
            format!("{:.1} and {:.1} steps", s.mean, l.mean)
        } else {
            format!("{} and {}", s.steps(), l.steps())
        };
        Some(claim(what, stated, ours, format!("{large} agents: {:.2} × the time of {small}", l.mean / s.mean)))
    }

    fn welch_per_group(&self, a: &str, a_short: &str, b: &str, stated_p: &[&str], section: &str) -> Vec<Claim> {
        let within = self.campaign.comparisons(self.results).into_iter().filter_map(|c| c.group.map(|g| (g, c)));
        within
            .map(|(g, c)| {
                claim(
                    &format!("{b} against {a}, level {}", g + 1),
                    &format!("{b} faster, p {} ({section})", stated_p.get(g).unwrap_or(&"–")),
                    format!("{a} {:.1}, {b} {:.1} steps, {}", c.mean_a, c.mean_b, PValue(c.p).stated()),
                    if c.mean_b < c.mean_a { format!("{b} faster") } else { format!("{b} {:.2} × {a_short}'s time", c.mean_b / c.mean_a) },
                )
            })
            .collect()
    }

    fn prediction(&self, what: &str, a: Algorithm, measured: &str) -> Option<Claim> {
        use crate::metrics::benchmark::{DISSERTATION_W, predicted};
        let fields = &self.campaign.fields;
        let h = self.campaign.file.scenario.spec.readings.benchmark_h;
        let predicted: f64 = fields.iter().map(|f| predicted(DISSERTATION_W, f.psd(h))).sum::<f64>() / fields.len().max(1) as f64;
        let m = self.discovery(a)?;
        Some(claim(
            what,
            &format!("{predicted:.1} steps"),
            format!("{m:.1} steps measured ({measured})"),
            format!("{:.2} × the prediction", m / predicted),
        ))
    }

    fn benchmark_fit(&self, stated: &str, (w0, w1): (f64, f64)) -> Vec<Claim> {
        let Ok(fit) = benchmark_fit(self.campaign, self.results, None, 0.0) else { return Vec::new() };
        let (w, d) = (fit.fitted, fit.dissertation);
        vec![
            claim(
                "W of y = w0 + w1 / PSD (eq 4.13), least squares",
                stated,
                format!("({:.1}, {:.1}), R² = {:.3}", w.w.0, w.w.1, w.r2),
                format!("({:+.1}, {:+.1})", w.w.0 - w0, w.w.1 - w1),
            ),
            claim(
                "the dissertation's W on these fields",
                "–",
                format!("R² = {:.3}, mean error {:.1} steps", d.r2, d.mean_abs_error),
                format!("fitted W: mean error {:.1} steps", w.mean_abs_error),
            ),
        ]
    }

    fn estimate_params(&self, n: u32, p_bar: f64) -> Vec<Claim> {
        let (stated_n, stated_p) = (n.to_string(), p_bar.to_string());
        let mut out = Vec::new();
        for e in estimate_params(self.campaign, self.results, None) {
            out.push(claim("n, the revisit limit", &stated_n, e.n.to_string(), format!("{:+}", e.n as i64 - n as i64)));
            out.push(claim("P-bar, the revisit probability", &stated_p, format!("{:.3}", e.p_bar), format!("{:+.3}", e.p_bar - p_bar)));
        }
        for e in estimate_params(self.campaign, self.results, Some(n)) {
            out.push(claim(&format!("P-bar with n = {n}"), &stated_p, format!("{:.3}", e.p_bar), format!("{:+.3}", e.p_bar - p_bar)));
        }
        out
    }
}

/// A mean over the runs that reached what it measures (a victim found, a coverage level).
#[derive(Debug, Clone, Copy)]
struct Measured {
    mean: f64,
    reached: usize,
    runs: usize,
}

impl Measured {
    /// The mean in steps, and, where some runs never reached it, how many did: a mean over
    /// a few lucky runs must not read as a team's time.
    fn steps(self) -> String {
        if self.reached == self.runs {
            format!("{:.1} steps", self.mean)
        } else {
            format!("{:.1} steps in {} of {} runs", self.mean, self.reached, self.runs)
        }
    }
}

fn claim(what: &str, dissertation: &str, ours: String, difference: String) -> Claim {
    Claim { what: what.into(), dissertation: dissertation.into(), ours, difference }
}

/// A share as the report prints it.
pub(super) fn pct(x: f64) -> String {
    format!("{:.1} %", 100.0 * x)
}

/// Steps as hours (a step is 36 s, §3.1).
pub(super) fn hours(steps: f64) -> f64 {
    steps * 36.0 / 3600.0
}

/// Whether a correlation `r` (p-value `p`) agrees with the expected sign, significant at 5 %.
pub(super) fn agreement(r: f64, p: f64, positive: bool) -> String {
    if (r > 0.0) == positive && p < 0.05 {
        "same sign, significant".into()
    } else {
        format!("{} and {}", if r > 0.0 { "positive" } else { "negative" }, if p < 0.05 { "significant" } else { "not significant" })
    }
}
