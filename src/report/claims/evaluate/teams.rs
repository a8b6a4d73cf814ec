//! Claims that set teams against each other: the fastest, two teams' times, teams against
//! one agent, the lone Oracle, team sizes, and Welch's tests within field groups.

use super::super::Claim;
use super::super::spec::{Fields, Metric, Pick, Relation};
use super::super::verdict::{ALPHA, Evidence, Verdict, judge, judge_cases, sanity, within};
use super::{Measure, Measured, Unmeasured, View, claim, p_welch, runs_of, signed};
use crate::stats::PValue;
use crate::strategy::Algorithm;

impl View<'_> {
    /// Every team but the Oracle that reached `metric` on `fields`, best first.
    fn ranked(&self, metric: Metric, fields: Fields, highest: bool) -> Vec<Measured> {
        let teams = &self.campaign.file.scenario.teams;
        let mut all: Vec<Measured> = (0..teams.len())
            .filter(|&t| teams[t].algorithm != Algorithm::Oracle)
            .filter_map(|t| self.measure_team(t, teams[t].label(), fields, metric.event(), |o| metric.of(o)).ok())
            .collect();
        all.sort_by(|a, b| if highest { b.mean.total_cmp(&a.mean) } else { a.mean.total_cmp(&b.mean) });
        all
    }

    /// The pick's team the best but the Oracle (the lowest mean, or the highest), and
    /// significantly ahead of the next.
    pub(super) fn best(&self, what: &str, stated: &str, pick: Pick, metric: Metric, fields: Fields, highest: bool) -> Measure<Claim> {
        let theirs = self.measure(pick, fields, metric)?;
        let all = self.ranked(metric, fields, highest);
        let Some(first) = all.first() else { return Err(Unmeasured::new("no team but the Oracle to rank")) };
        let (name, unit) = (pick.label(), if metric == Metric::Reward { "" } else { " steps" });
        let places = if metric == Metric::Reward { 4 } else { 1 };
        let value = |m: &Measured| format!("{:.*}{unit}{}", places, m.mean, m.over());
        if first.team == theirs.team {
            let Some(next) = all.get(1) else {
                return Ok(claim(
                    what,
                    stated,
                    format!("{} ({})", first.label, value(first)),
                    "no other team".into(),
                    Verdict::Not,
                    runs_of([first]),
                ));
            };
            let p = p_welch(&first.samples, &next.samples);
            Ok(claim(
                what,
                stated,
                format!("{} ({}); next {} ({})", first.label, value(first), next.label, value(next)),
                format!("as stated; the next {:.2} × its mean, {}", next.mean / first.mean, PValue(p).stated()),
                judge(Evidence::direction(true, Some(p))),
                runs_of([first, next]),
            ))
        } else {
            let p = p_welch(&theirs.samples, &first.samples);
            Ok(claim(
                what,
                stated,
                format!("{} at {}; {name} {}", first.label, value(first), value(&theirs)),
                format!("{name} {:.2} × the best, {}", theirs.mean / first.mean, PValue(p).stated()),
                Verdict::Not,
                runs_of([first, &theirs]),
            ))
        }
    }

    /// Two teams' means of `metric` on `fields`, `a`'s as a multiple of `b`'s.
    pub(super) fn compare(
        &self,
        what: &str,
        stated: &str,
        (a, b): (Pick, Pick),
        metric: Metric,
        fields: Fields,
        relation: Relation,
    ) -> Measure<Claim> {
        let (x, y) = (self.measure(a, fields, metric)?, self.measure(b, fields, metric)?);
        let (ratio, p) = (x.mean / y.mean, p_welch(&x.samples, &y.samples));
        let ours = format!("{} {}, {} {}", a.label(), x.steps(), b.label(), y.steps());
        let times = format!("{} {ratio:.2} × {}'s time", a.label(), b.label());
        let (evidence, difference) = match relation {
            Relation::Faster => (Evidence::direction(x.mean < y.mean, Some(p)), format!("{times}, {}", PValue(p).stated())),
            Relation::Close => {
                (Evidence::numbers(1, within(x.mean, y.mean, 0.0) as usize), format!("{times} ({} steps)", signed(x.mean - y.mean, 1)))
            }
            Relation::SmallGain => {
                let small = x.mean >= (1.0 - super::super::verdict::TOLERANCE) * y.mean;
                (
                    Evidence::numbers(1, small as usize),
                    format!("{times}: {}", if small { "a small gain or none" } else { "a gain of more than 15 %" }),
                )
            }
        };
        Ok(claim(what, stated, ours, difference, judge(evidence), runs_of([&x, &y])))
    }

    /// A single agent against teams, each team stated to be faster: a sub-case per team.
    pub(super) fn one_against_teams(&self, what: &str, stated: &str, one: Pick, teams: &[Pick], metric: Metric) -> Measure<Claim> {
        let single = self.measure(one, Fields::All, metric)?;
        let (mut ours, mut ratios, mut cases, mut measured) =
            (vec![format!("{} {:.0} steps{}", single.label, single.mean, single.over())], Vec::new(), Vec::new(), vec![single.clone()]);
        for &t in teams {
            match self.measure(t, Fields::All, metric) {
                Ok(m) => {
                    let p = p_welch(&m.samples, &single.samples);
                    ours.push(format!("{} {:.0} steps{}", m.label, m.mean, m.over()));
                    ratios.push(format!("{} {:.2} × ({})", m.label, m.mean / single.mean, PValue(p).stated()));
                    cases.push((m.label.clone(), judge(Evidence::direction(m.mean < single.mean, Some(p)))));
                    measured.push(m);
                }
                Err(u) => {
                    ours.push(u.why);
                    cases.push((t.label(), Verdict::Not));
                }
            }
        }
        let (verdict, note) = judge_cases(&cases);
        let difference =
            format!("{} the single agent's time{}", ratios.join(", "), if note.is_empty() { String::new() } else { format!("; {note}") });
        Ok(claim(what, stated, ours.join(", "), difference, verdict, runs_of(&measured)))
    }

    /// A lone agent far faster than teams: a sanity check, holding when it is faster than each,
    /// significantly.
    pub(super) fn lone(&self, what: &str, stated: &str, one: Pick, others: &[Pick]) -> Measure<Claim> {
        let o = self.measure(one, Fields::All, Metric::Discovery)?;
        let theirs = others.iter().map(|&t| self.measure(t, Fields::All, Metric::Discovery)).collect::<Measure<Vec<_>>>()?;
        let holds = theirs.iter().all(|m| o.mean < m.mean);
        let p = theirs.iter().map(|m| p_welch(&o.samples, &m.samples)).fold(0.0, f64::max);
        let ours: Vec<String> = theirs.iter().map(|m| format!("{} {:.1}{}", m.label, m.mean, m.over())).collect();
        let ratios: Vec<String> = theirs.iter().map(|m| format!("{} {:.1}×", m.label, m.mean / o.mean)).collect();
        Ok(claim(
            what,
            stated,
            format!("{} {:.1}{}, {} steps", o.label, o.mean, o.over(), ours.join(", ")),
            format!("{} the {} (largest {})", ratios.join(", "), o.label, PValue(p).stated()),
            sanity(holds, Some(p)),
            runs_of(std::iter::once(&o).chain(&theirs)),
        ))
    }

    /// `a`'s mean of `metric` with `n` agents, named "ALGORITHM-n".
    fn at_size(&self, a: Algorithm, n: u32, metric: Metric) -> Measure<Measured> {
        let label = format!("{}-{n}", a.name());
        let t = self.sized(a, n).ok_or_else(|| Unmeasured::new(format!("no {label} team in this campaign")))?;
        self.measure_team(t, label, Fields::All, metric.event(), |o| metric.of(o))
    }

    /// `algorithm`'s change from `small` to `large` agents among the `among` largest of the
    /// scenario's algorithms (by |ln ratio|), the change itself significant.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn team_size(
        &self,
        what: &str,
        stated: &str,
        a: Algorithm,
        small: u32,
        large: u32,
        among: usize,
        metric: Metric,
    ) -> Measure<Claim> {
        let (s, l) = (self.at_size(a, small, metric)?, self.at_size(a, large, metric)?);
        let mut algorithms: Vec<Algorithm> = Vec::new();
        for t in &self.campaign.file.scenario.teams {
            if !algorithms.contains(&t.algorithm) {
                algorithms.push(t.algorithm);
            }
        }
        // Every algorithm by the size of its change, largest first: one that reaches the event
        // at one size only has changed most (an infinite ratio); one that reaches it at
        // neither cannot be ranked.
        let mut changes: Vec<(Algorithm, f64)> = algorithms
            .into_iter()
            .filter(|&x| self.sized(x, small).is_some() && self.sized(x, large).is_some())
            .filter_map(|x| match (self.at_size(x, small, metric), self.at_size(x, large, metric)) {
                (Ok(s), Ok(l)) => Some((x, l.mean / s.mean)),
                (Ok(_), Err(_)) => Some((x, f64::INFINITY)),
                (Err(_), Ok(_)) => Some((x, 0.0)),
                (Err(_), Err(_)) => None,
            })
            .collect();
        changes.sort_by(|x, y| y.1.ln().abs().total_cmp(&x.1.ln().abs()));
        let rank = changes.iter().position(|c| c.0 == a).expect("measured above") + 1;
        let p = p_welch(&s.samples, &l.samples);
        let ranking: Vec<String> = changes.iter().map(|(x, r)| format!("{} {r:.2} ×", x.name())).collect();
        Ok(claim(
            what,
            stated,
            format!("{} and {}: {:.2} ×", s.steps(), l.steps(), l.mean / s.mean),
            format!("change {rank} of {} ({}), {}", changes.len(), ranking.join(", "), PValue(p).stated()),
            judge(Evidence::direction(rank <= among, Some(p))),
            runs_of([&s, &l]),
        ))
    }

    /// `a`'s `metric` over team sizes: each step up to `turn` agents faster, each after it
    /// slower, each significant; a sub-case per step.
    pub(super) fn size_curve(&self, what: &str, stated: &str, a: Algorithm, sizes: &[u32], turn: u32, metric: Metric) -> Measure<Claim> {
        let ms = sizes.iter().map(|&n| self.at_size(a, n, metric)).collect::<Measure<Vec<_>>>()?;
        let mut cases = Vec::new();
        let mut steps = Vec::new();
        for (w, n) in ms.windows(2).zip(sizes.windows(2)) {
            let (before, after) = (&w[0], &w[1]);
            let falls = n[1] <= turn;
            let p = p_welch(&before.samples, &after.samples);
            let holds = if falls { after.mean < before.mean } else { after.mean > before.mean };
            let name = format!("{}→{} {}", n[0], n[1], if falls { "faster" } else { "slower" });
            steps.push(format!("{}→{} {:.2} × ({})", n[0], n[1], after.mean / before.mean, PValue(p).stated()));
            cases.push((name, judge(Evidence::direction(holds, Some(p)))));
        }
        let (verdict, note) = judge_cases(&cases);
        let ours: Vec<String> = ms.iter().zip(sizes).map(|(m, n)| format!("{n}: {:.1}{}", m.mean, m.over())).collect();
        let difference = format!("{}{}", steps.join(", "), if note.is_empty() { String::new() } else { format!("; {note}") });
        Ok(claim(what, stated, format!("{} steps", ours.join(", ")), difference, verdict, runs_of(&ms)))
    }

    /// Welch's test of `b` against `a` within each field group: `b` faster, significantly at
    /// 5 % or at the level's stated bound where the text claims less.
    pub(super) fn welch_per_group(&self, a: Pick, b: Pick, stated_p: &[f64], section: &str) -> Vec<Claim> {
        let groups = self.campaign.file.scenario.fields.len();
        let bound = |g: usize| stated_p.get(g).copied();
        let stated = |g: usize| format!("{} faster, p {} ({section})", b.label(), bound(g).map_or("–".into(), |p| format!("< {p}")));
        let what = |g: usize| format!("{} against {}, level {}", b.label(), a.label(), g + 1);
        if groups < 2 {
            return vec![Unmeasured::new("fewer than two field groups").row(&what(0), &stated(0))];
        }
        (0..groups)
            .map(|g| {
                let (x, y) =
                    match (self.measure(a, Fields::Group(g), Metric::Discovery), self.measure(b, Fields::Group(g), Metric::Discovery)) {
                        (Ok(x), Ok(y)) => (x, y),
                        (Err(u), _) | (_, Err(u)) => return u.row(&what(g), &stated(g)),
                    };
                let (faster, p) = (y.mean < x.mean, p_welch(&x.samples, &y.samples));
                let alpha = bound(g).map_or(ALPHA, |s| s.max(ALPHA));
                claim(
                    &what(g),
                    &stated(g),
                    format!("{} {}, {} {}, {}", a.label(), x.steps(), b.label(), y.steps(), PValue(p).stated()),
                    if faster {
                        format!("{} faster", b.label())
                    } else {
                        format!("{} {:.2} × {}'s time", b.label(), y.mean / x.mean, a.label())
                    },
                    judge(Evidence::direction(faster, Some(if p < alpha { 0.0 } else { 1.0 }))),
                    runs_of([&x, &y]),
                )
            })
            .collect()
    }
}
