//! The effectiveness of coverage (§4.3.1, eq 4.3–4.9) and the reward built on it (§5.1,
//! eq 5.1): an agent's on-line measure of how well its steps cover new ground.

/// The two parameters of eq 4.9 and 5.1, fitted in §4.3.2 (`usar estimate-params`).
#[derive(bevy::prelude::Resource, Debug, Clone, Copy, PartialEq)]
pub struct Effectiveness {
    /// P: the probability that a cell is revisited (§4.3.2: P̄ = 0.83).
    pub p: f64,
    /// n: the visits a cell may have before a move onto it earns −1 (§4.3.2: 7). A real
    /// number because EDAEA's visit counts are fractional (§5.4).
    pub n: f64,
}

impl Default for Effectiveness {
    fn default() -> Self {
        Self { p: 0.83, n: 7.0 }
    }
}

impl Effectiveness {
    /// mes = Nr (9 − 8P) / (1 − P), the maximum number of expected steps (§4.3.1): eq 4.8
    /// with N_T estimated as 8 Nr, since each step shows the agent 8 cells.
    pub fn max_expected_steps(&self, nr: f64) -> f64 {
        nr * (9.0 - 8.0 * self.p) / (1.0 - self.p)
    }

    /// U^t = Ns (1 − P) / (Nr (9 − 8P)) (eq 4.9) after `ns` steps over `nr` unique cells;
    /// 0 before the agent has stood anywhere.
    pub fn coverage(&self, ns: f64, nr: f64) -> f64 {
        if nr <= 0.0 { 0.0 } else { ns / self.max_expected_steps(nr) }
    }

    /// R (eq 5.1): 1 − U^t if the cell's visit count `cr` is within n or U^t < 1, else −1.
    pub fn reward(&self, u: f64, cr: f64) -> f64 {
        if cr <= self.n || u < 1.0 { 1.0 - u } else { -1.0 }
    }

    /// The reward of a move onto a cell: U^t with one more step, and one more unique cell if
    /// the cell is new (`new` may be fractional, §5.4), and the cell's count after the move.
    pub fn reward_of_move(&self, ns: f64, nr: f64, new: f64, cr_after: f64) -> f64 {
        self.reward(self.coverage(ns + 1.0, nr + new), cr_after)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Values worked by hand with P = 0.83, n = 7: 9 − 8P = 2.36 and 1 − P = 0.17, so
    /// mes = Nr · 2.36 / 0.17 = 13.882 Nr.
    #[test]
    fn effectiveness_and_reward_match_hand_worked_values() {
        let e = Effectiveness::default();
        assert!((e.max_expected_steps(1.0) - 13.882_352_9).abs() < 1e-6);
        // 10 steps over 10 cells (the Oracle's Ns = Nr): U = 10 / 138.82 = 0.072034.
        assert!((e.coverage(10.0, 10.0) - 0.072_033_9).abs() < 1e-6);
        // 100 steps over 5 cells: U = 100 / 69.41 = 1.440678 ≥ 1.
        let u = e.coverage(100.0, 5.0);
        assert!((u - 1.440_678).abs() < 1e-6);
        // R = 1 − U while the cell has at most n = 7 visits, whatever U is…
        assert!((e.reward(0.072_033_9, 1.0) - 0.927_966_1).abs() < 1e-6);
        assert!((e.reward(u, 7.0) - (1.0 - 1.440_678)).abs() < 1e-6);
        // …or while U < 1 however often the cell was visited; −1 only when both fail.
        assert!((e.reward(0.5, 20.0) - 0.5).abs() < 1e-12);
        assert_eq!(e.reward(u, 8.0), -1.0);
        assert_eq!(e.coverage(0.0, 0.0), 0.0);
    }

    #[test]
    fn a_new_cell_earns_more_than_a_revisit() {
        let e = Effectiveness::default();
        // After 20 steps over 12 cells: a new cell gives U = 21/(13·13.882) = 0.11636,
        // a revisit U = 21/(12·13.882) = 0.12606.
        let new = e.reward_of_move(20.0, 12.0, 1.0, 1.0);
        let old = e.reward_of_move(20.0, 12.0, 0.0, 3.0);
        assert!((new - (1.0 - 21.0 / (13.0 * 13.882_352_9))).abs() < 1e-6);
        assert!((old - (1.0 - 21.0 / (12.0 * 13.882_352_9))).abs() < 1e-6);
        assert!(new > old);
    }
}
