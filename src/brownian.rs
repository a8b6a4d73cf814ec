//! The Brownian segment lengths shared by the field generator (Alg 1) and the BRW explorer
//! (Alg 4): ω = |GRN × Δt| / Δt steps, eq 3.1, with the Gaussian random number drawn by the
//! Box–Muller method (Box & Muller 1958, the dissertation's reference BM58) as §3.1.3 prescribes.

use rand::RngExt;

use crate::rng::SimRng;

/// Δt of eq 3.1, the duration of one time step: "Δt = 36 seconds- corresponding to that of
/// Millibot" (§3.1.3).
pub const DELTA_T: f64 = 36.0;

/// A Box–Muller source of standard normal numbers: each pair of uniforms gives two normals,
/// the second kept for the next draw (§3.1.3 "a pair of Gaussian random numbers").
#[derive(Debug, Clone, Default)]
pub struct BoxMuller {
    spare: Option<f64>,
}

impl BoxMuller {
    pub fn sample(&mut self, rng: &mut SimRng) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        // u1 in (0, 1] so that ln(u1) is finite.
        let u1 = 1.0 - rng.random::<f64>();
        let u2 = rng.random::<f64>();
        let radius = (-2.0 * u1.ln()).sqrt();
        let angle = std::f64::consts::TAU * u2;
        self.spare = Some(radius * angle.sin());
        radius * angle.cos()
    }
}

/// How a walk draws its segments: the cap on ω and the two readings of Alg 4 (the
/// strategies' `BrwTurn` and `BrwSegment`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Walk {
    /// The larger side of the field (SPEC §3).
    pub cap: u32,
    /// A new segment may head straight back the way the last one came (Alg 4 line 9, "select
    /// a free cell randomly"); without, only out of a dead end.
    pub reverse: bool,
    /// ω = |scale / Z| steps (eq 3.1, ω = |1/GRN × Δt| seconds): 1 when ω's seconds are
    /// converted to steps (Δt cancels), [`DELTA_T`] when Alg 4's "ω − −" counts them down
    /// one a step.
    pub scale: f64,
}

impl Walk {
    /// SPEC §3's walk, the field generator's (Alg 1): any open heading, ω in steps.
    pub fn standard(cap: u32) -> Self {
        Self { cap, reverse: true, scale: 1.0 }
    }

    /// eq 3.1: the number of steps of one straight segment, max(1, round(|scale/Z|)) capped
    /// at `cap`: a segment always makes at least one step.
    pub fn segment_length(&self, normal: &mut BoxMuller, rng: &mut SimRng) -> u32 {
        let z = normal.sample(rng);
        let omega = (self.scale / z).abs().round();
        // |1/Z| is huge when Z is near 0; the cap keeps it finite before the cast.
        (omega.min(self.cap as f64) as u32).clamp(1, self.cap.max(1))
    }
}

/// One straight segment of a Brownian walk (Alg 4's θ and ω): the heading, a 4-neighbour
/// index (0 E, 1 N, 2 W, 3 S), and the moves left in the segment.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Segment {
    pub heading: Option<u8>,
    pub remaining: u32,
}

impl Segment {
    /// Alg 4 lines 5–11, shared by the field generator and the BRW explorer: keep the heading
    /// while the segment lasts and the cell ahead is open; otherwise draw a new ω (eq 3.1)
    /// and a random open direction — unless `walk.reverse`, not the way back but out of a
    /// dead end. A segment of ω makes ω moves. `None`: no direction is open, and the
    /// next call draws afresh (with no heading to reverse).
    pub fn next(&mut self, open: impl Fn(u8) -> bool, normal: &mut BoxMuller, rng: &mut SimRng, walk: Walk) -> Option<u8> {
        if let Some(h) = self.heading
            && self.remaining > 0
            && open(h)
        {
            self.remaining -= 1;
            return Some(h);
        }
        let omega = walk.segment_length(normal, rng);
        let back = self.heading.map(|h| (h + 2) % 4);
        let allowed = |d: u8| walk.reverse || Some(d) != back;
        let (mut options, mut n) = ([0u8; 4], 0);
        for d in 0..4 {
            if open(d) && allowed(d) {
                options[n] = d;
                n += 1;
            }
        }
        if let Some(b) = back
            && n == 0
            && open(b)
        {
            (options[0], n) = (b, 1);
        }
        if n == 0 {
            *self = Self::default();
            return None;
        }
        let h = options[rng.random_range(0..n as u32) as usize];
        *self = Self { heading: Some(h), remaining: omega - 1 };
        Some(h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::rng_from;

    #[test]
    fn box_muller_is_standard_normal() {
        let mut rng = rng_from(7);
        let mut bm = BoxMuller::default();
        let n = 200_000;
        let xs: Vec<f64> = (0..n).map(|_| bm.sample(&mut rng)).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!(mean.abs() < 0.01, "mean {mean}");
        assert!((var - 1.0).abs() < 0.01, "variance {var}");
        let within_one = xs.iter().filter(|x| x.abs() < 1.0).count() as f64 / n as f64;
        assert!((within_one - 0.6827).abs() < 0.005, "P(|Z|<1) = {within_one}");
    }

    /// Two-sample Kolmogorov–Smirnov against rand_distr's (Ziggurat) standard normal: the
    /// hand-written Box–Muller draws the same distribution.
    #[test]
    fn box_muller_matches_rand_distr() {
        use rand_distr::{Distribution, StandardNormal};
        let n = 50_000;
        let mut bm = BoxMuller::default();
        let mut rng = rng_from(3);
        let mut ours: Vec<f64> = (0..n).map(|_| bm.sample(&mut rng)).collect();
        let mut theirs: Vec<f64> = (0..n).map(|_| StandardNormal.sample(&mut rng)).collect();
        ours.sort_by(f64::total_cmp);
        theirs.sort_by(f64::total_cmp);
        let (mut i, mut j, mut d) = (0, 0, 0f64);
        while i < n && j < n {
            if ours[i] <= theirs[j] {
                i += 1;
            } else {
                j += 1;
            }
            d = d.max((i as f64 - j as f64).abs() / n as f64);
        }
        // Critical value at α = 0.001 for two samples of n: 1.95 · √(2/n).
        assert!(d < 1.95 * (2.0 / n as f64).sqrt(), "KS distance {d}");
    }

    #[test]
    fn a_segment_keeps_its_heading_for_omega_moves_unless_blocked() {
        let mut rng = rng_from(5);
        let mut bm = BoxMuller::default();
        let mut lengths = Vec::new();
        let mut segment = Segment::default();
        let (mut run, mut last) = (0u32, None);
        for _ in 0..100_000 {
            let was_fresh = segment.remaining == 0;
            let h = segment.next(|_| true, &mut bm, &mut rng, Walk::standard(1000)).unwrap();
            assert!(was_fresh || Some(h) == last, "heading changed inside a segment");
            if was_fresh {
                if run > 0 {
                    lengths.push(run);
                }
                run = 0;
            }
            run += 1;
            last = Some(h);
        }
        // Every fresh segment starts a run, so the runs are the segments: one move with
        // P(ω = 1) ≈ 0.505, and never a change of heading inside a segment.
        let ones = lengths.iter().filter(|&&l| l == 1).count() as f64 / lengths.len() as f64;
        assert!((ones - 0.505).abs() < 0.02, "{ones}");
        // A closed cell ahead ends the segment at once; nothing open means wait.
        let mut segment = Segment { heading: Some(0), remaining: 50 };
        assert_eq!(segment.next(|d| d == 2, &mut bm, &mut rng, Walk::standard(1000)), Some(2));
        assert_eq!(segment.next(|_| false, &mut bm, &mut rng, Walk::standard(1000)), None);
        assert_eq!(segment, Segment::default());
    }

    #[test]
    fn segment_lengths_follow_eq_3_1() {
        let mut rng = rng_from(11);
        let mut bm = BoxMuller::default();
        let n = 100_000;
        let lens: Vec<u32> = (0..n).map(|_| Walk::standard(33).segment_length(&mut bm, &mut rng)).collect();
        assert!(lens.iter().all(|&l| (1..=33).contains(&l)));
        // ω = 1 exactly when |1/Z| < 1.5, i.e. |Z| > 2/3: P = 2·(1 − Φ(2/3)) ≈ 0.505.
        let ones = lens.iter().filter(|&&l| l == 1).count() as f64 / n as f64;
        assert!((ones - 0.505).abs() < 0.01, "P(ω=1) = {ones}");
    }

    /// Alg 4 line 9 without reversal: in open ground a new heading is never the way back
    /// (with, it is one new segment in four); in a dead end it is, the only way out.
    #[test]
    fn without_reversal_a_new_segment_never_turns_back_unless_it_must() {
        let reversals = |reverse: bool| {
            let (mut rng, mut bm) = (rng_from(13), BoxMuller::default());
            let walk = Walk { reverse, ..Walk::standard(1000) };
            let mut segment = Segment::default();
            let mut last = None;
            let mut count = 0;
            for _ in 0..20_000 {
                let h = segment.next(|_| true, &mut bm, &mut rng, walk).unwrap();
                count += last.is_some_and(|l: u8| h == (l + 2) % 4) as u32;
                last = Some(h);
            }
            count
        };
        assert_eq!(reversals(false), 0);
        assert!(reversals(true) > 400, "{}", reversals(true));
        let (mut rng, mut bm) = (rng_from(1), BoxMuller::default());
        let walk = Walk { reverse: false, ..Walk::standard(1000) };
        let mut dead_end = Segment { heading: Some(0), remaining: 9 };
        assert_eq!(dead_end.next(|d| d == 2, &mut bm, &mut rng, walk), Some(2));
    }

    /// eq 3.1 with Alg 4 counting seconds: the same normal Z gives max(1, round(36/|Z|))
    /// steps, capped, where the steps' reading gives max(1, round(1/|Z|)).
    #[test]
    fn seconds_count_delta_t_over_z_steps() {
        let cap = 1000;
        let seconds = Walk { scale: DELTA_T, ..Walk::standard(cap) };
        let (mut rng, mut bm) = (rng_from(21), BoxMuller::default());
        let (mut replay, mut normals) = (rng_from(21), BoxMuller::default());
        let mut longer = 0;
        for _ in 0..10_000 {
            let z = normals.sample(&mut replay);
            let len = seconds.segment_length(&mut bm, &mut rng);
            let expected = ((36.0 / z).abs().round().min(cap as f64) as u32).max(1);
            assert_eq!(len, expected, "Z = {z}");
            longer += (len > ((1.0 / z).abs().round() as u32).clamp(1, cap)) as u32;
        }
        // 36/|Z| ≥ 1.5 unless |Z| > 24: every segment is longer than its `Steps` twin but
        // those with 1/|Z| rounding past the cap.
        assert!(longer > 9_900, "{longer}");
    }
}
