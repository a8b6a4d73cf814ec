//! The one verdict rule (issue 36): every claim's row is judged by [`judge`] from what its
//! evaluator measured, never by hand, and [`RULE`] prints the rule at the head of the report.

use std::fmt;

/// The significance level of every comparison a claim makes.
pub const ALPHA: f64 = 0.05;

/// How far a stated number may lie from ours and still agree: 15 % of it, or the precision
/// the text gives it, whichever is larger.
pub const TOLERANCE: f64 = 0.15;

/// The rule as the report prints it.
pub const RULE: &str = "Verdicts follow one rule (src/report/claims/verdict.rs): **reproduced** — the stated \
direction holds (significant at p < 0.05 where the claim is a comparison) and every stated number is within 15 % \
of ours, or within the precision the text gives it; **partly** — the direction holds but a stated number is off, or \
the claim holds on some of its sub-cases (named); **not** — the direction does not hold, is not significant, or no \
run reached what the claim measures; **sanity check** — a claim that a working simulator cannot fail (the Oracle \
far faster than an explorer), counted apart.";

/// A row's verdict.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    Reproduced,
    Partly,
    Not,
    /// A claim that cannot fail in a working simulator; `holds` says whether it did.
    SanityCheck {
        holds: bool,
    },
}

impl Verdict {
    /// The verdict as `claims.csv` and the report's tally name it.
    pub fn name(self) -> &'static str {
        match self {
            Self::Reproduced => "reproduced",
            Self::Partly => "partly",
            Self::Not => "not",
            Self::SanityCheck { holds: true } => "sanity check",
            Self::SanityCheck { holds: false } => "sanity check failed",
        }
    }
}

impl fmt::Display for Verdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// What a claim's evaluator found, for [`judge`].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Evidence {
    /// Whether the stated direction (faster, positive, below a bound, the fastest) holds;
    /// `None` for a claim that states only a number.
    pub direction: Option<bool>,
    /// The p-value of the comparison the direction rests on, where the claim is one.
    pub p: Option<f64>,
    /// How many stated numbers were compared with ours, and how many agree ([`within`]).
    pub numbers: usize,
    pub numbers_within: usize,
}

impl Evidence {
    /// A claim of direction alone (no stated number), tested at `p` where it is a comparison.
    pub fn direction(holds: bool, p: Option<f64>) -> Self {
        Self { direction: Some(holds), p, ..Self::default() }
    }

    /// A claim of stated numbers alone: `within` of `numbers` agree.
    pub fn numbers(numbers: usize, within: usize) -> Self {
        Self { numbers, numbers_within: within, ..Self::default() }
    }

    /// The direction, and stated numbers of which `within` of `numbers` agree.
    pub fn with_numbers(self, numbers: usize, within: usize) -> Self {
        Self { numbers, numbers_within: within, ..self }
    }
}

/// The rule ([`RULE`]) on one claim's evidence.
pub fn judge(e: Evidence) -> Verdict {
    let significant = e.p.is_none_or(|p| p < ALPHA);
    match e.direction {
        Some(false) => Verdict::Not,
        Some(true) if !significant => Verdict::Not,
        Some(true) if e.numbers_within < e.numbers => Verdict::Partly,
        Some(true) => Verdict::Reproduced,
        None if e.numbers == 0 => Verdict::Not,
        None if e.numbers_within == e.numbers => Verdict::Reproduced,
        None if e.numbers_within > 0 => Verdict::Partly,
        None => Verdict::Not,
    }
}

/// A claim of sub-cases (levels, team sizes, steps of a curve), each judged on its own:
/// reproduced when all are, not when none holds, else partly with the ones that hold named.
pub fn judge_cases(cases: &[(String, Verdict)]) -> (Verdict, String) {
    let holds: Vec<&str> =
        cases.iter().filter(|(_, v)| matches!(v, Verdict::Reproduced | Verdict::Partly)).map(|(n, _)| n.as_str()).collect();
    if !cases.is_empty() && cases.iter().all(|(_, v)| *v == Verdict::Reproduced) {
        (Verdict::Reproduced, String::new())
    } else if holds.is_empty() {
        (Verdict::Not, String::new())
    } else {
        (Verdict::Partly, format!("holds for {} of {}: {}", holds.len(), cases.len(), holds.join(", ")))
    }
}

/// A sanity check: it holds when the direction does, significantly where `p` is given.
pub fn sanity(holds: bool, p: Option<f64>) -> Verdict {
    Verdict::SanityCheck { holds: holds && p.is_none_or(|p| p < ALPHA) }
}

/// Whether `ours` agrees with the stated `stated`: within 15 % of it, or within `precision`
/// (the text's own, e.g. 0.5 for a whole number of steps), whichever is wider.
pub fn within(ours: f64, stated: f64, precision: f64) -> bool {
    // A hair of slack so that a value at exactly 15 % agrees despite its binary rounding.
    (ours - stated).abs() <= (TOLERANCE * stated.abs()).max(precision) * (1.0 + 1e-12)
}

/// The tally the report opens with: `claims: N — R reproduced, P partly, K not, S sanity checks`.
pub fn tally(verdicts: impl IntoIterator<Item = Verdict>) -> String {
    let (mut r, mut p, mut k, mut s, mut failed) = (0, 0, 0, 0, 0);
    for v in verdicts {
        match v {
            Verdict::Reproduced => r += 1,
            Verdict::Partly => p += 1,
            Verdict::Not => k += 1,
            Verdict::SanityCheck { holds } => {
                s += 1;
                failed += usize::from(!holds);
            }
        }
    }
    let failed = if failed > 0 { format!(" ({failed} failed)") } else { String::new() };
    format!("claims: {} — {r} reproduced, {p} partly, {k} not, {s} sanity checks{failed}", r + p + k + s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_stated_number_agrees_up_to_fifteen_percent_or_the_texts_precision() {
        assert!(within(115.0, 100.0, 0.0), "exactly 15 % above");
        assert!(within(85.0, 100.0, 0.0), "exactly 15 % below");
        assert!(!within(115.01, 100.0, 0.0));
        assert!(!within(84.99, 100.0, 0.0));
        // 7 ± 15 % is 5.95–8.05: 8 agrees, 9 does not; a precision of 2 widens it.
        assert!(within(8.0, 7.0, 0.5) && !within(9.0, 7.0, 0.5) && within(9.0, 7.0, 2.0));
        assert!(within(0.0, 0.0, 0.0) && !within(0.1, 0.0, 0.0));
    }

    #[test]
    fn the_rule_at_each_boundary() {
        use Verdict::*;
        // A comparison: the direction and p < 0.05 both needed.
        assert_eq!(judge(Evidence::direction(true, Some(0.049))), Reproduced);
        assert_eq!(judge(Evidence::direction(true, Some(0.05))), Not, "p = 0.05 is not below 0.05");
        assert_eq!(judge(Evidence::direction(false, Some(1e-9))), Not, "significantly the other way");
        assert_eq!(judge(Evidence::direction(true, None)), Reproduced, "a direction that is no comparison");
        // The direction with stated numbers: any number off makes it partly.
        assert_eq!(judge(Evidence::direction(true, Some(0.01)).with_numbers(3, 3)), Reproduced);
        assert_eq!(judge(Evidence::direction(true, Some(0.01)).with_numbers(3, 2)), Partly);
        assert_eq!(judge(Evidence::direction(true, Some(0.2)).with_numbers(3, 3)), Not, "numbers do not save an insignificant direction");
        assert_eq!(judge(Evidence::direction(false, None).with_numbers(1, 1)), Not);
        // Numbers alone: all, some, none.
        assert_eq!(judge(Evidence::numbers(2, 2)), Reproduced);
        assert_eq!(judge(Evidence::numbers(2, 1)), Partly);
        assert_eq!(judge(Evidence::numbers(2, 0)), Not);
        assert_eq!(judge(Evidence::default()), Not, "nothing measured");
        // 15 % through the rule: a stated 47 steps against 54.05 and 54.06.
        assert_eq!(judge(Evidence::numbers(1, within(54.05, 47.0, 0.5) as usize)), Reproduced);
        assert_eq!(judge(Evidence::numbers(1, within(54.06, 47.0, 0.5) as usize)), Not);
    }

    #[test]
    fn sub_cases_name_the_ones_that_hold() {
        use Verdict::*;
        let case = |n: &str, v| (n.to_string(), v);
        assert_eq!(judge_cases(&[case("a", Reproduced), case("b", Reproduced)]), (Reproduced, String::new()));
        assert_eq!(judge_cases(&[case("a", Reproduced), case("b", Not), case("c", Partly)]), (Partly, "holds for 2 of 3: a, c".into()));
        assert_eq!(judge_cases(&[case("a", Partly)]), (Partly, "holds for 1 of 1: a".into()), "all partly is partly");
        assert_eq!(judge_cases(&[case("a", Not), case("b", Not)]).0, Not);
        assert_eq!(judge_cases(&[]).0, Not);
    }

    #[test]
    fn sanity_checks_are_counted_apart() {
        assert_eq!(sanity(true, Some(0.01)), Verdict::SanityCheck { holds: true });
        assert_eq!(sanity(true, Some(0.5)), Verdict::SanityCheck { holds: false });
        let all = [Verdict::Reproduced, Verdict::Partly, Verdict::Not, Verdict::Not, sanity(true, None), sanity(false, None)];
        assert_eq!(tally(all), "claims: 6 — 1 reproduced, 1 partly, 2 not, 2 sanity checks (1 failed)");
        assert_eq!(tally([]), "claims: 0 — 0 reproduced, 0 partly, 0 not, 0 sanity checks");
    }
}
