//! Summary statistics for campaign results: mean, standard deviation, 95 % confidence
//! intervals (Student t), Pearson correlation with its significance, and Welch's t-test.

use statrs::distribution::{ContinuousCDF, StudentsT};

/// Mean, sample standard deviation and 95 % CI of the mean of a sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Summary {
    pub n: usize,
    pub mean: f64,
    pub std: f64,
    pub ci95: (f64, f64),
}

impl Summary {
    /// `None` for an empty sample; a single value has std 0 and a CI of just that value.
    pub fn of(xs: &[f64]) -> Option<Self> {
        let n = xs.len();
        if n == 0 {
            return None;
        }
        let mean = xs.iter().sum::<f64>() / n as f64;
        if n == 1 {
            return Some(Self { n, mean, std: 0.0, ci95: (mean, mean) });
        }
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
        let std = var.sqrt();
        let t = StudentsT::new(0.0, 1.0, (n - 1) as f64).expect("n > 1").inverse_cdf(0.975);
        let half = t * std / (n as f64).sqrt();
        Some(Self { n, mean, std, ci95: (mean - half, mean + half) })
    }
}

/// Pearson's r between paired samples and the two-sided p-value of r ≠ 0
/// (t = r·√(n−2)/√(1−r²) with n−2 degrees of freedom). `None` below 3 pairs or without spread.
pub fn pearson(xs: &[f64], ys: &[f64]) -> Option<(f64, f64)> {
    assert_eq!(xs.len(), ys.len(), "paired samples");
    let n = xs.len();
    if n < 3 {
        return None;
    }
    let mx = xs.iter().sum::<f64>() / n as f64;
    let my = ys.iter().sum::<f64>() / n as f64;
    let sxy: f64 = xs.iter().zip(ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx).powi(2)).sum();
    let syy: f64 = ys.iter().map(|y| (y - my).powi(2)).sum();
    if sxx == 0.0 || syy == 0.0 {
        return None;
    }
    let r = (sxy / (sxx * syy).sqrt()).clamp(-1.0, 1.0);
    let df = (n - 2) as f64;
    let p = if r.abs() == 1.0 {
        0.0
    } else {
        let t = r * (df / (1.0 - r * r)).sqrt();
        2.0 * StudentsT::new(0.0, 1.0, df).expect("df > 0").sf(t.abs())
    };
    Some((r, p))
}

/// A p-value as the reports print it: two significant digits in scientific notation, and
/// "< 1e-300" for one that underflows (never "0.00e0").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PValue(pub f64);

impl PValue {
    /// "p = 1.23e-4", or "p < 1e-300" for one that underflows.
    pub fn stated(self) -> String {
        if self.0 < 1e-300 { format!("p {self}") } else { format!("p = {self}") }
    }
}

impl std::fmt::Display for PValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.0 < 1e-300 { f.write_str("< 1e-300") } else { write!(f, "{:.2e}", self.0) }
    }
}

/// Welch's t-test of equal means of two independent samples with unequal variances: t,
/// the Welch–Satterthwaite degrees of freedom and the two-sided p-value. `None` below 2 values
/// in either sample or without spread in both.
pub fn welch(xs: &[f64], ys: &[f64]) -> Option<(f64, f64, f64)> {
    let (a, b) = (Summary::of(xs)?, Summary::of(ys)?);
    if a.n < 2 || b.n < 2 {
        return None;
    }
    let (va, vb) = (a.std * a.std / a.n as f64, b.std * b.std / b.n as f64);
    if va + vb == 0.0 {
        return None;
    }
    let t = (a.mean - b.mean) / (va + vb).sqrt();
    let df = (va + vb).powi(2) / (va * va / (a.n - 1) as f64 + vb * vb / (b.n - 1) as f64);
    // The upper tail itself, not 1 − cdf: that is 0 for every p below about 1e-16.
    let p = 2.0 * StudentsT::new(0.0, 1.0, df).expect("df > 0").sf(t.abs());
    Some((t, df, p))
}

/// The two-sided confidence interval of the mean of `xs` at `level` (e.g. 0.95; Student t).
/// `None` for an empty sample; a single value's interval is that value.
pub fn mean_interval(xs: &[f64], level: f64) -> Option<(f64, f64)> {
    let s = Summary::of(xs)?;
    if s.n == 1 {
        return Some((s.mean, s.mean));
    }
    let t = StudentsT::new(0.0, 1.0, (s.n - 1) as f64).expect("n > 1").inverse_cdf(0.5 + level / 2.0);
    let half = t * s.std / (s.n as f64).sqrt();
    Some((s.mean - half, s.mean + half))
}

/// The difference of means `mean(ys) − mean(xs)` of two independent samples with its 95 %
/// confidence interval (Welch–Satterthwaite degrees of freedom). `None` below 2 values in
/// either sample; without spread in both the interval is the difference itself.
pub fn difference_ci95(xs: &[f64], ys: &[f64]) -> Option<(f64, (f64, f64))> {
    let (a, b) = (Summary::of(xs)?, Summary::of(ys)?);
    if a.n < 2 || b.n < 2 {
        return None;
    }
    let d = b.mean - a.mean;
    let (va, vb) = (a.std * a.std / a.n as f64, b.std * b.std / b.n as f64);
    if va + vb == 0.0 {
        return Some((d, (d, d)));
    }
    let df = (va + vb).powi(2) / (va * va / (a.n - 1) as f64 + vb * vb / (b.n - 1) as f64);
    let half = StudentsT::new(0.0, 1.0, df).expect("df > 0").inverse_cdf(0.975) * (va + vb).sqrt();
    Some((d, (d - half, d + half)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_p_value_that_underflows_prints_as_below_1e_300_never_as_zero() {
        assert_eq!((PValue(0.0).to_string(), PValue(0.0).stated()), ("< 1e-300".into(), "p < 1e-300".into()));
        assert_eq!((PValue(1.234e-4).to_string(), PValue(0.5).stated()), ("1.23e-4".into(), "p = 5.00e-1".into()));
        // t ≈ 15 on 800 degrees of freedom: p ≈ 1e-44, which 1 − cdf would make 0.
        let xs: Vec<f64> = (0..400).map(|i| 150.0 + (i % 7) as f64 * 20.0).collect();
        let ys: Vec<f64> = (0..400).map(|i| 100.0 + (i % 7) as f64 * 20.0).collect();
        let (_, _, p) = welch(&xs, &ys).unwrap();
        assert!(p > 1e-60 && p < 1e-30, "{p:e}");
        let far: Vec<f64> = (0..300).map(|i| 1000.0 + (i % 3) as f64).collect();
        let near: Vec<f64> = (0..300).map(|i| (i % 3) as f64).collect();
        assert_eq!(PValue(welch(&far, &near).unwrap().2).stated(), "p < 1e-300");
    }

    #[test]
    fn the_mean_interval_at_95_percent_is_the_summarys() {
        let xs = [2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0];
        let (lo, hi) = mean_interval(&xs, 0.95).unwrap();
        let s = Summary::of(&xs).unwrap();
        assert!((lo - s.ci95.0).abs() < 1e-12 && (hi - s.ci95.1).abs() < 1e-12);
        let (wide_lo, wide_hi) = mean_interval(&xs, 0.99).unwrap();
        assert!(wide_lo < lo && wide_hi > hi, "a higher level is wider");
        assert_eq!(mean_interval(&[3.0], 0.95), Some((3.0, 3.0)));
        assert_eq!(mean_interval(&[], 0.95), None);
    }

    #[test]
    fn the_difference_interval_matches_welch_at_its_edges() {
        let xs = [10.0, 12.0, 14.0, 16.0];
        let ys = [20.0, 21.0, 25.0, 30.0, 34.0];
        let (d, (lo, hi)) = difference_ci95(&xs, &ys).unwrap();
        assert!((d - 13.0).abs() < 1e-12);
        // A shift of the second sample by an interval's edge makes Welch's p exactly 0.05.
        for edge in [lo, hi] {
            let shifted: Vec<f64> = ys.iter().map(|y| y - edge).collect();
            let (_, _, p) = welch(&xs, &shifted).unwrap();
            assert!((p - 0.05).abs() < 1e-9, "{p}");
        }
        assert_eq!(difference_ci95(&[1.0, 1.0], &[3.0, 3.0]), Some((2.0, (2.0, 2.0))));
        assert_eq!(difference_ci95(&[1.0], &[3.0, 4.0]), None);
    }

    #[test]
    fn summary_matches_hand_values() {
        let s = Summary::of(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]).unwrap();
        assert_eq!(s.mean, 5.0);
        assert!((s.std - 2.138_089_935).abs() < 1e-6);
        // t(0.975, 7) = 2.364624
        assert!((s.ci95.1 - (5.0 + 2.364_624 * s.std / 8f64.sqrt())).abs() < 1e-4);
        assert!(Summary::of(&[]).is_none());
    }

    #[test]
    fn pearson_matches_hand_values() {
        let (r, p) = pearson(&[1.0, 2.0, 3.0, 4.0, 5.0], &[2.0, 4.0, 5.0, 4.0, 5.0]).unwrap();
        assert!((r - 0.774_596_669).abs() < 1e-6, "{r}");
        assert!((p - 0.124_1).abs() < 1e-3, "{p}");
        let (r, _) = pearson(&[1.0, 2.0, 3.0], &[3.0, 2.0, 1.0]).unwrap();
        assert_eq!(r, -1.0);
        assert!(pearson(&[1.0, 1.0, 1.0], &[1.0, 2.0, 3.0]).is_none());
    }

    /// Welch's test on small samples, against t and df worked from the formulas and p from a
    /// numerical integral of the t density (midpoint rule, 200 000 intervals).
    #[test]
    fn welch_matches_r() {
        let x = [19.1, 21.4, 18.7, 22.0, 20.5];
        let y = [25.3, 23.9, 27.1, 24.4, 26.0, 25.5];
        let (t, df, p) = welch(&x, &y).unwrap();
        assert!((t + 6.364_852_5).abs() < 1e-6, "t {t}");
        assert!((df - 7.664_072_0).abs() < 1e-6, "df {df}");
        assert!((p - 0.000_260_405).abs() < 1e-7, "p {p}");
        assert!(welch(&[1.0], &y).is_none());
        assert!(welch(&[1.0, 1.0], &[1.0, 1.0]).is_none());
    }
}
