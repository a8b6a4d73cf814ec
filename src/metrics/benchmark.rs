//! The BRW benchmark (§4.4, Alg 5, eq 4.10–4.15): the power spectral density of a field's
//! pathways predicts BRW's discovery time, y = w0 + w1 / P(f).
//!
//! P(f) = K f^−(2H+1) (eq 4.11), with f = N_f / N_a the share of free cells, K = 0.1 and the
//! Hurst exponent H = 2 − fd, fd the pathways' fractal dimension: FDP, FracLac's convention,
//! by default (SPEC §8; reading `benchmark-h`, whose alternative is the planar fdp_2d). The
//! dissertation fitted W = (64, 42) on 100 fields by least squares (eq 4.15, which it
//! calls ridge regression); `fit` re-estimates W from our own runs, with an optional ridge
//! penalty on w1.

use serde::Serialize;

/// K of eq 4.11.
pub const K: f64 = 0.1;
/// W of Alg 5.
pub const DISSERTATION_W: (f64, f64) = (64.0, 42.0);

/// P(f) of eq 4.11 for a field with `free` of `cells` cells free and fractal dimension `fd`.
pub fn psd(free: usize, cells: usize, fd: f64) -> f64 {
    let f = free as f64 / cells as f64;
    let h = 2.0 - fd;
    K * f.powf(-(2.0 * h + 1.0))
}

/// y of eq 4.13 (without the noise term): the predicted BRW discovery steps.
pub fn predicted(w: (f64, f64), psd: f64) -> f64 {
    w.0 + w.1 / psd
}

/// A fit of eq 4.13 and how well it predicts.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Fit {
    pub w: (f64, f64),
    /// Coefficient of determination on the data fitted.
    pub r2: f64,
    /// Mean absolute error in steps.
    pub mean_abs_error: f64,
    pub fields: usize,
}

/// How well `w` predicts `ys` from `xs` = 1 / P(f).
pub fn score(w: (f64, f64), xs: &[f64], ys: &[f64]) -> Fit {
    let n = ys.len() as f64;
    let mean = ys.iter().sum::<f64>() / n;
    let (mut ss_res, mut ss_tot, mut abs) = (0.0, 0.0, 0.0);
    for (&x, &y) in xs.iter().zip(ys) {
        let e = y - (w.0 + w.1 * x);
        ss_res += e * e;
        ss_tot += (y - mean) * (y - mean);
        abs += e.abs();
    }
    Fit { w, r2: if ss_tot > 0.0 { 1.0 - ss_res / ss_tot } else { f64::NAN }, mean_abs_error: abs / n, fields: ys.len() }
}

/// Least squares for y = w0 + w1 x (eq 4.15), with the ridge penalty `lambda` · w1² (0: plain
/// least squares as the dissertation computes it). `None` below two points or without spread.
pub fn fit(xs: &[f64], ys: &[f64], lambda: f64) -> Option<Fit> {
    let n = xs.len();
    if n < 2 || n != ys.len() {
        return None;
    }
    let mx = xs.iter().sum::<f64>() / n as f64;
    let my = ys.iter().sum::<f64>() / n as f64;
    let sxx: f64 = xs.iter().map(|x| (x - mx).powi(2)).sum();
    let sxy: f64 = xs.iter().zip(ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    if sxx + lambda == 0.0 {
        return None;
    }
    let w1 = sxy / (sxx + lambda);
    Some(score((my - w1 * mx, w1), xs, ys))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn least_squares_recovers_a_line_and_the_psd_follows_eq_4_11() {
        let xs = [1.0, 2.0, 3.0, 4.0, 5.0];
        let ys: Vec<f64> = xs.iter().map(|x| 64.0 + 42.0 * x).collect();
        let f = fit(&xs, &ys, 0.0).unwrap();
        assert!((f.w.0 - 64.0).abs() < 1e-9 && (f.w.1 - 42.0).abs() < 1e-9);
        assert!((f.r2 - 1.0).abs() < 1e-12 && f.mean_abs_error < 1e-9);
        // A ridge penalty shrinks the slope.
        assert!(fit(&xs, &ys, 10.0).unwrap().w.1 < 42.0);
        // Half the cells free and fd = 1.5: H = 0.5, P = 0.1 · 0.5^−2 = 0.4.
        assert!((psd(50, 100, 1.5) - 0.4).abs() < 1e-12);
        assert!((predicted(DISSERTATION_W, 0.4) - (64.0 + 42.0 / 0.4)).abs() < 1e-12);
    }
}
