//! Claims read off fits over the fields: correlations with complexity, the benchmark's
//! prediction and its W (Alg 5, eq 4.13), and §4.3.2's n and P̄.

use super::super::Claim;
use super::super::spec::{Fields, Metric, first};
use super::super::verdict::{Evidence, judge, within};
use super::{Measure, Unmeasured, View, claim, runs_of, signed};
use crate::campaign::{benchmark_fit, estimate_params};
use crate::stats::PValue;
use crate::strategy::Algorithm;

impl View<'_> {
    /// Pearson r of the team's per-field mean discovery against an index: the stated sign,
    /// significant.
    pub(super) fn correlation(&self, what: &str, a: Algorithm, against: &str, stated: &str, positive: bool) -> Measure<Claim> {
        let m = self.measure(first(a, a.name()), Fields::All, Metric::Discovery)?;
        let c = self.campaign.correlations(self.results).into_iter().find(|c| c.team == m.team && c.against == against);
        let c = c.ok_or_else(|| Unmeasured::new(format!("{}: fewer than 3 fields with a mean discovery", m.label)))?;
        let holds = (c.r > 0.0) == positive;
        Ok(claim(
            what,
            stated,
            format!("r = {:+.3} ({}, {} fields){}", c.r, PValue(c.p).stated(), c.fields, m.over()),
            agreement(c.r, c.p, positive),
            judge(Evidence::direction(holds, Some(c.p))),
            runs_of([&m]),
        ))
    }

    /// Mean discovery against Alg 5's prediction with the dissertation's W over these fields.
    pub(super) fn prediction(&self, what: &str, a: Algorithm, measured: &str) -> Claim {
        use crate::metrics::benchmark::{DISSERTATION_W, predicted};
        let fields = &self.campaign.fields;
        let h = self.campaign.file.scenario.spec.readings.benchmark_h;
        let predicted: f64 = fields.iter().map(|f| predicted(DISSERTATION_W, f.psd(h))).sum::<f64>() / fields.len().max(1) as f64;
        let stated = format!("{predicted:.1} steps (Alg 5 with W = (64, 42) on these fields)");
        match self.measure(first(a, a.name()), Fields::All, Metric::Discovery) {
            Ok(m) => claim(
                what,
                &stated,
                format!("{} measured ({measured}, {})", m.steps(), m.team_label),
                format!("{:.2} × the prediction", m.mean / predicted),
                judge(Evidence::numbers(1, within(m.mean, predicted, 0.0) as usize)),
                runs_of([&m]),
            ),
            Err(u) => u.row(what, &stated),
        }
    }

    /// W fitted to the first BRW team against the stated W, and the stated W's error on
    /// these fields against their mean discovery.
    pub(super) fn benchmark_fit(&self, stated: &str, (w0, w1): (f64, f64)) -> Vec<Claim> {
        const FIT: &str = "W of y = w0 + w1 / PSD (eq 4.13), least squares";
        const PREDICTS: &str = "W = (64, 42) predicts each field's mean BRW discovery (Fig 4.3's line)";
        const PREDICTS_STATED: &str =
            "the best fitting line (§4.4.1, Fig 4.3, l.1233–1235): its mean error within 15 % of the mean discovery";
        const INVERSE: &str = "BRW discovery rises as the PSD falls (y = w0 + w1 / PSD with w1 > 0)";
        const INVERSE_STATED: &str = "PSD \"is inversely proportional to the number of time steps\" (§4.4, Fig 4.2, l.1203)";
        let brw = self.measure(first(Algorithm::Brw, "brw"), Fields::All, Metric::Discovery);
        let (fit, brw) = match (benchmark_fit(self.campaign, self.results, None, 0.0), brw) {
            (Ok(fit), Ok(brw)) => (fit, brw),
            (Err(e), _) => {
                let u = Unmeasured::new(e.to_string());
                return vec![u.clone().row(FIT, stated), u.clone().row(PREDICTS, PREDICTS_STATED), u.row(INVERSE, INVERSE_STATED)];
            }
            (_, Err(u)) => {
                return vec![u.clone().row(FIT, stated), u.clone().row(PREDICTS, PREDICTS_STATED), u.row(INVERSE, INVERSE_STATED)];
            }
        };
        let (w, d) = (fit.fitted, fit.dissertation);
        let inverse = self.inverse_psd(brw.team);
        let agree = within(w.w.0, w0, 0.5) as usize + within(w.w.1, w1, 0.5) as usize;
        vec![
            claim(
                FIT,
                stated,
                format!("({:.1}, {:.1}), R² = {:.3}", w.w.0, w.w.1, w.r2),
                format!("({}, {})", signed(w.w.0 - w0, 1), signed(w.w.1 - w1, 1)),
                judge(Evidence::numbers(2, agree)),
                runs_of([&brw]),
            ),
            claim(
                PREDICTS,
                PREDICTS_STATED,
                format!("R² = {:.3}, mean error {:.1} steps against a mean of {}", d.r2, d.mean_abs_error, brw.steps()),
                format!("fitted W: mean error {:.1} steps", w.mean_abs_error),
                judge(Evidence::numbers(1, within(d.mean_abs_error, 0.0, 0.15 * brw.mean) as usize)),
                runs_of([&brw]),
            ),
            match inverse {
                Some((r, p, n)) => claim(
                    INVERSE,
                    INVERSE_STATED,
                    format!("r = {r:+.3} ({}, {n} fields) between 1 / PSD and the mean discovery", PValue(p).stated()),
                    agreement(r, p, true),
                    judge(Evidence::direction(r > 0.0, Some(p))),
                    runs_of([&brw]),
                ),
                None => Unmeasured::new("fewer than 3 fields with a mean discovery").row(INVERSE, INVERSE_STATED),
            },
        ]
    }

    /// Pearson r (and p, and the fields) of 1 / P(f) against team `t`'s per-field mean discovery.
    fn inverse_psd(&self, t: usize) -> Option<(f64, f64, usize)> {
        let h = self.campaign.file.scenario.spec.readings.benchmark_h;
        let (mut xs, mut ys) = (Vec::new(), Vec::new());
        for f in &self.campaign.fields {
            let found: Vec<f64> = self
                .results
                .runs
                .iter()
                .filter(|r| r.key.team == t && r.key.field == f.index)
                .filter_map(|r| r.outcome.first_discovery_step.map(|s| s as f64))
                .collect();
            if let Some(s) = crate::stats::Summary::of(&found) {
                xs.push(1.0 / f.psd(h));
                ys.push(s.mean);
            }
        }
        crate::stats::pearson(&xs, &ys).map(|(r, p)| (r, p, xs.len()))
    }

    /// n and P̄ of §4.3.2 for every team, and P̄ with n fixed at the stated n.
    pub(super) fn estimate_params(&self, n: u32, p_bar: f64) -> Vec<Claim> {
        const N: &str = "n, the revisit limit";
        const P: &str = "P-bar, the revisit probability";
        let (stated_n, stated_p) = (format!("{n} (§4.3.2, l.1170)"), format!("{p_bar} (§4.3.2, l.1171)"));
        let free = estimate_params(self.campaign, self.results, None);
        if free.is_empty() {
            return vec![
                Unmeasured::new("no team to estimate from").row(N, &stated_n),
                Unmeasured::new("no team to estimate from").row(P, &stated_p),
            ];
        }
        let fixed = estimate_params(self.campaign, self.results, Some(n));
        let runs = |e: &crate::campaign::ParamEstimate| format!("{} {}/{}", e.team, e.runs_found, e.runs);
        let number = |ours: f64, stated: f64, precision: f64| judge(Evidence::numbers(1, within(ours, stated, precision) as usize));
        let mut out = Vec::new();
        for e in &free {
            out.push(claim(
                N,
                &stated_n,
                e.n.to_string(),
                format!("{:+}", e.n as i64 - n as i64),
                number(e.n as f64, n as f64, 0.5),
                runs(e),
            ));
            out.push(claim(P, &stated_p, format!("{:.3}", e.p_bar), signed(e.p_bar - p_bar, 3), number(e.p_bar, p_bar, 0.005), runs(e)));
        }
        for e in &fixed {
            out.push(claim(
                &format!("P-bar with n = {n}"),
                &stated_p,
                format!("{:.3}", e.p_bar),
                signed(e.p_bar - p_bar, 3),
                number(e.p_bar, p_bar, 0.005),
                runs(e),
            ));
        }
        out
    }
}

/// Whether a correlation `r` (p-value `p`) agrees with the expected sign, significant at 5 %.
pub(in super::super) fn agreement(r: f64, p: f64, positive: bool) -> String {
    if (r > 0.0) == positive && p < super::super::verdict::ALPHA {
        "same sign, significant".into()
    } else {
        format!(
            "{} and {}",
            if r > 0.0 { "positive" } else { "negative" },
            if p < super::super::verdict::ALPHA { "significant" } else { "not significant" }
        )
    }
}
