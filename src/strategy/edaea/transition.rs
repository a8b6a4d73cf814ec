//! EDAEA's transition model T(s', a, s) (§5.4): a move lands on the intended cell, or with
//! probability `side` on each of the two cells beside it (±45°) "if they are free"; the
//! share of a blocked side stays with the intended cell (the T′ matrices of §5.4.3 put
//! 0.85 on NE when E is occupied).

/// The transition model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transition {
    /// The probability of each side cell (§5.4: 0.15).
    pub side: f64,
}

/// Where an intended move may land: directions (indices into `NEIGHBOURS_8`) with their
/// probabilities, the intended one first; a side that cannot be reached has probability 0.
pub type Outcomes = [(usize, f64); 3];

impl Transition {
    /// T′(a) for the intended direction `k`, given which directions are `open`.
    pub fn outcomes(&self, k: usize, open: impl Fn(usize) -> bool) -> Outcomes {
        let left = (k + 1) % 8;
        let right = (k + 7) % 8;
        let p_left = if open(left) { self.side } else { 0.0 };
        let p_right = if open(right) { self.side } else { 0.0 };
        [(k, 1.0 - p_left - p_right), (left, p_left), (right, p_right)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// §5.4.3's T′ matrices: SW with both sides open is 0.70 / 0.15 / 0.15; SE and NE with E
    /// occupied keep 0.85 on the intended cell.
    #[test]
    fn a_blocked_side_keeps_its_share_on_the_intended_cell() {
        let t = Transition { side: 0.15 };
        let all = |_| true;
        let sw = t.outcomes(5, all);
        assert_eq!(sw.map(|o| o.0), [5, 6, 4]);
        assert!((sw[0].1 - 0.70).abs() < 1e-12 && sw[1].1 == 0.15 && sw[2].1 == 0.15);
        let east_blocked = |k| k != 0;
        let ne = t.outcomes(1, east_blocked);
        assert!((ne[0].1 - 0.85).abs() < 1e-12 && ne[1].1 == 0.15 && ne[2].1 == 0.0);
        let se = t.outcomes(7, east_blocked);
        assert!((se[0].1 - 0.85).abs() < 1e-12 && se[1].1 == 0.0 && se[2].1 == 0.15);
    }
}
