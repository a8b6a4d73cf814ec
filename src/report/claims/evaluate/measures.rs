//! Claims on one team's measure: a share of runs, a time in hours, means per field group,
//! kidnap recovery, and Tables 6.3–6.4's efficiency.

use super::super::Claim;
use super::super::spec::{Expect, Fields, Metric, Pick};
use super::super::verdict::{Evidence, Verdict, judge, judge_cases, within};
use super::{Measure, Unmeasured, View, claim, expected, hours, p_welch, pct, runs_of, signed};
use crate::stats::{PValue, Summary};
use crate::strategy::Algorithm;

impl View<'_> {
    /// The team's mean of a 0–1 metric, in percent, against `expect`.
    pub(super) fn share(&self, what: &str, stated: &str, team: Pick, metric: Metric, expect: Expect) -> Measure<Claim> {
        let m = self.measure(team, Fields::All, metric)?;
        let (evidence, difference) = expected(100.0 * m.mean, expect, " %");
        Ok(claim(what, stated, format!("{}{}", pct(m.mean), m.over()), difference, judge(evidence), runs_of([&m])))
    }

    /// The team's mean of a step metric in hours, against `expect` in hours.
    pub(super) fn hours(&self, what: &str, stated: &str, team: Pick, metric: Metric, fields: Fields, expect: Expect) -> Measure<Claim> {
        let m = self.measure(team, fields, metric)?;
        let h = hours(m.mean);
        let (evidence, difference) = expected(h, expect, " h");
        Ok(claim(what, stated, format!("{:.0} steps = {h:.1} hours{}", m.mean, m.over()), difference, judge(evidence), runs_of([&m])))
    }

    /// The longest (`max`) or shortest run's `metric`, in steps or hours, against `expect`.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn extreme(
        &self,
        what: &str,
        stated: &str,
        team: Pick,
        metric: Metric,
        fields: Fields,
        (max, in_hours): (bool, bool),
        expect: Expect,
    ) -> Measure<Claim> {
        let m = self.measure(team, fields, metric)?;
        let fold = if max { f64::max } else { f64::min };
        let x = m.samples.iter().copied().fold(if max { f64::NEG_INFINITY } else { f64::INFINITY }, fold);
        let (ours, unit) = if in_hours { (hours(x), " h") } else { (x, " steps") };
        let (evidence, difference) = expected(ours, expect, unit);
        let shown = if in_hours { format!("{x:.0} steps = {ours:.2} hours") } else { format!("{x:.0} steps") };
        let which = if max { "the longest" } else { "the shortest" };
        Ok(claim(what, stated, format!("{shown}, {which} of {} runs{}", m.reached(), m.over()), difference, judge(evidence), runs_of([&m])))
    }

    /// The team's mean of `metric` in each field group, each a sub-case against `expect`.
    pub(super) fn group_means(
        &self,
        what: &str,
        stated: &str,
        team: Pick,
        groups: std::ops::Range<usize>,
        metric: Metric,
        expect: Expect,
    ) -> Measure<Claim> {
        let first = groups.start;
        let (mut ours, mut cases, mut measured) = (Vec::new(), Vec::new(), Vec::new());
        for g in groups {
            let level = format!("level {}", g - first + 1);
            match self.measure(team, Fields::Group(g), metric) {
                Ok(m) => {
                    ours.push(format!("{level}: {:.0} steps{}", m.mean, m.over()));
                    cases.push((level, judge(expected(m.mean, expect, "").0)));
                    measured.push(m);
                }
                Err(u) => {
                    ours.push(format!("{level}: {}", u.why));
                    cases.push((level, Verdict::Not));
                }
            }
        }
        let (verdict, note) = judge_cases(&cases);
        let difference = if verdict == Verdict::Reproduced {
            "every level".to_string()
        } else if note.is_empty() {
            "no level".into()
        } else {
            note
        };
        Ok(claim(what, stated, ours.join(", "), difference, verdict, runs_of(&measured)))
    }

    /// The mean recovery of the kidnaps at step `from` or later against `mean`; the longest
    /// recovery of every kidnap against `longest`, a kidnap never recovered counting as
    /// longer than any (whole steps, so a precision of half a step).
    pub(super) fn kidnap_recovery(&self, stated_mean: &str, mean: f64, stated_longest: &str, longest: f64, from: u64) -> Vec<Claim> {
        let what_mean = format!("kidnap recovery time, mean (kidnaps at step {from} or later)");
        let what_longest = "kidnap recovery time, longest (every kidnap)".to_string();
        let kidnaps: Vec<(u64, Option<u64>)> = self.results.runs.iter().filter_map(|r| r.outcome.kidnap).collect();
        let over = |n: usize, of: usize| if n == of { format!("over {n} kidnaps") } else { format!("over {n} of {of} kidnaps") };
        let late: Vec<Option<u64>> = kidnaps.iter().filter(|k| k.0 >= from).map(|k| k.1).collect();
        let xs: Vec<f64> = late.iter().flatten().map(|&s| s as f64).collect();
        let mean_row = match Summary::of(&xs) {
            Some(s) => claim(
                &what_mean,
                stated_mean,
                format!("{:.1} steps {}", s.mean, over(xs.len(), late.len())),
                format!("{} steps", signed(s.mean - mean, 1)),
                judge(Evidence::numbers(1, within(s.mean, mean, 0.5) as usize)),
                format!("kidnaps {}/{}", xs.len(), late.len()),
            ),
            None => Unmeasured::new(format!("{} kidnaps at step {from} or later, none recovered", late.len())).row(&what_mean, stated_mean),
        };
        let recovered: Vec<f64> = kidnaps.iter().filter_map(|k| k.1).map(|s| s as f64).collect();
        let never = kidnaps.len() - recovered.len();
        let runs = format!("kidnaps {}/{}", recovered.len(), kidnaps.len());
        let longest_row = if recovered.is_empty() {
            Unmeasured::new(format!("{} kidnaps, none recovered", kidnaps.len())).row(&what_longest, stated_longest)
        } else if never > 0 {
            let max = recovered.iter().copied().fold(0.0, f64::max);
            claim(
                &what_longest,
                stated_longest,
                format!("{never} of {} kidnaps never recovered; the longest recovery {max:.0} steps", kidnaps.len()),
                "a kidnap never recovered takes longer than any".into(),
                judge(Evidence::numbers(1, 0)),
                runs,
            )
        } else {
            let max = recovered.iter().copied().fold(0.0, f64::max);
            claim(
                &what_longest,
                stated_longest,
                format!("{max:.0} steps {}", over(recovered.len(), kidnaps.len())),
                format!("{} steps", signed(max - longest, 0)),
                judge(Evidence::numbers(1, within(max, longest, 0.5) as usize)),
                runs,
            )
        };
        vec![mean_row, longest_row]
    }

    /// Q_EE and R_SC of two teams on one field group: `a` more efficient (Welch on the runs'
    /// Q_EE), with its Q_EE, `b`'s and their ratio against the stated three.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn efficiency(
        &self,
        what: &str,
        stated: &str,
        agents: u32,
        group: usize,
        (a, a_name): (Algorithm, &str),
        (b, b_name): (Algorithm, &str),
        stated_q: (f64, f64),
    ) -> Measure<Claim> {
        let units = self.campaign.file.scenario.spec.readings.q_ee_units;
        let team = |x: Algorithm, name: &str| {
            self.sized(x, agents).ok_or_else(|| Unmeasured::new(format!("no {name}-{agents} team in this campaign")))
        };
        let measure = |x, name, f: fn(&crate::metrics::RunOutcome) -> Option<f64>| {
            // rt is the time to full coverage (Table 6.3): a run stopped short of it has no Q_EE.
            let covered = |o: &crate::metrics::RunOutcome| o.reached(1.0).and(f(o)).map(|v| units.from_m2(v));
            self.measure_team(team(x, name)?, format!("{name}-{agents}"), Fields::Group(group), "covered every cell", covered)
        };
        let (qa, qb) = (measure(a, a_name, |o| o.q_ee_m2_per_hour)?, measure(b, b_name, |o| o.q_ee_m2_per_hour)?);
        let (ra, rb) = (measure(a, a_name, |o| o.r_sc_m2_per_hour)?, measure(b, b_name, |o| o.r_sc_m2_per_hour)?);
        let (ratio, stated_ratio) = (qa.mean / qb.mean, stated_q.0 / stated_q.1);
        let p = p_welch(&qa.samples, &qb.samples);
        let agree = [within(qa.mean, stated_q.0, 0.005), within(qb.mean, stated_q.1, 0.005), within(ratio, stated_ratio, 0.0)];
        let evidence = Evidence::direction(ratio > 1.0, Some(p)).with_numbers(3, agree.iter().filter(|x| **x).count());
        Ok(claim(
            what,
            stated,
            format!(
                "{a_name} {:.3}{}, {b_name} {:.3}{} {} (q-ee-units); R_SC {:.2} and {:.2}",
                qa.mean,
                qa.over(),
                qb.mean,
                qb.over(),
                units.label(),
                ra.mean,
                rb.mean
            ),
            format!(
                "{a_name} {:.2} × the stated, {b_name} {:.2} ×; {a_name} {ratio:.2} × {b_name} (stated {stated_ratio:.2} ×), {}",
                qa.mean / stated_q.0,
                qb.mean / stated_q.1,
                PValue(p).stated()
            ),
            judge(evidence),
            runs_of([&qa, &qb]),
        ))
    }
}
