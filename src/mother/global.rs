//! The mother's global memory grid (§6.2.5): every local grid a TeSLiSMA agent delivers is
//! merged into it by the Bayesian update rule of eq 6.6 [Mor88].

use bevy::prelude::*;

use crate::field::{CellKind, FieldMap, NEIGHBOURS_8, Pos};
use crate::memory::{FREE, MemoryGrid, OCCUPIED, UNKNOWN};

/// Eq 6.6: the occupancy of a cell after the reading `reading` = Pr(occ | Se⁽ᵗ⁾), given the
/// prior `prior` = Pr(occ | Se⁽¹⁾ … Se⁽ᵗ⁻¹⁾):
/// 1 − (1 + reading/(1 − reading) · prior/(1 − prior))⁻¹.
pub fn bayes_update(prior: f64, reading: f64) -> f64 {
    let odds = |p: f64| p / (1.0 - p);
    1.0 - 1.0 / (1.0 + odds(reading) * odds(prior))
}

/// A delivered local grid: who, when, and the frame it covered.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Report {
    pub agent: u16,
    pub step: u64,
    pub frame: (Pos, Pos),
}

/// The global memory grid: the log-odds of occupancy of every cell (eq 6.6 is a sum of
/// log-odds, so merging keeps no product that could underflow), and which cells some
/// reporting agent stood on.
#[derive(Resource, Debug, Clone, Default, PartialEq)]
pub struct GlobalMap {
    width: i32,
    height: i32,
    log_odds: Vec<f64>,
    /// The log-odds of the memories' 0s and 1s alone — what was sensed, and the 1s of areas
    /// a Filler sealed and filled automatically (§6.2.3) — without the virtual walls' 0.75.
    direct: Vec<f64>,
    visited: Vec<bool>,
    /// The log-odds at and above which a cell is held occupied: that of one direct reading.
    /// Cells only ever filled behind a virtual wall (0.75, even twice: 0.9) stay uncertain
    /// until an agent looks at them (Fig 6.11: "extra data must be provided").
    sure: f64,
    /// Cells a team member has been sent toward: never twice, so that a cell the error
    /// models keep attractive cannot hold the team in forever.
    targeted: Vec<bool>,
    pub reports: Vec<Report>,
}

impl GlobalMap {
    /// Nothing known of a `width` × `height` field (every cell 0.5); `confidence` is how far
    /// a delivered 0 or 1 is trusted (see [`Self::merge`]).
    pub fn reset(&mut self, width: u32, height: u32, confidence: f64) {
        self.sure = (confidence / (1.0 - confidence)).ln() - 1e-9;
        self.width = width as i32;
        self.height = height as i32;
        let cells = (width * height) as usize;
        self.log_odds.clear();
        self.log_odds.resize(cells, 0.0);
        self.direct.clear();
        self.direct.resize(cells, 0.0);
        self.visited.clear();
        self.visited.resize(cells, false);
        self.targeted.clear();
        self.targeted.resize(cells, false);
        self.reports.clear();
    }

    fn index(&self, p: Pos) -> Option<usize> {
        (p.x >= 0 && p.y >= 0 && p.x < self.width && p.y < self.height).then(|| (p.y * self.width + p.x) as usize)
    }

    fn cells(&self) -> impl Iterator<Item = Pos> + use<> {
        let (w, h) = (self.width, self.height);
        (0..h).flat_map(move |y| (0..w).map(move |x| Pos::new(x, y)))
    }

    /// Merges one delivered grid (eq 6.6 on every cell it records, inside its frame or from
    /// before it — a Filler delivers its interior memory too). A memory's 0 and 1 are read as
    /// sensor probabilities `1 − confidence` and `confidence` — eq 6.6 cannot move a certain
    /// prior — and the Filler's virtual-wall 0.75 (Fig 6.11) as it is; unknown cells (0.5)
    /// leave the map as it was.
    pub fn merge(&mut self, memory: &MemoryGrid, confidence: f64) {
        for p in self.cells() {
            let (Some(i), Some((o, visits))) = (self.index(p), memory.recorded(p)) else { continue };
            if o != UNKNOWN {
                let reading = (o as f64).clamp(1.0 - confidence, confidence);
                let l = (reading / (1.0 - reading)).ln();
                self.log_odds[i] += l;
                if o == FREE || o == OCCUPIED {
                    self.direct[i] += l;
                }
            }
            self.visited[i] |= visits > 0;
        }
    }

    /// Pr(occ) of a cell (1 beyond the field).
    pub fn probability(&self, p: Pos) -> f64 {
        self.index(p).map_or(1.0, |i| 1.0 - 1.0 / (1.0 + self.log_odds[i].exp()))
    }

    /// What the map decides of `p`: free, occupied, or unknown. The 0s and 1s decide (sensed,
    /// or filled automatically as 1) — at least one reading's worth of
    /// eq 6.6 either way; the virtual walls' 0.75s alone never do (Fig 6.11: "extra data must
    /// be provided from another agent"), so such a cell stays unknown and attracts a new
    /// team (their weight is in [`Self::probability`] all the same); a cell some agent
    /// recorded standing on is a pathway unless the readings hold it occupied.
    pub fn belief(&self, p: Pos) -> Option<bool> {
        let i = self.index(p)?;
        let l = self.direct[i];
        if l >= self.sure {
            Some(false)
        } else if self.visited[i] || l <= -self.sure {
            Some(true)
        } else {
            None
        }
    }

    /// Writes what the map decides (free, rubble, unknown) as a ROS map_server map (what a
    /// rescue team would load).
    pub fn write_ros(&self, path: &std::path::Path) -> crate::error::Result<()> {
        crate::field::ros::write_grid(self.width as u32, self.height as u32, |p| self.belief(p), path, "")
    }

    /// Some reporting agent recorded standing on `p`.
    pub fn visited(&self, p: Pos) -> bool {
        self.index(p).is_some_and(|i| self.visited[i])
    }

    /// A known pathway next to an unknown cell, or never stood on: where more exploration
    /// would add to the map — the attractive cells a new team is sent toward (§6.2.4).
    pub fn is_attractive(&self, p: Pos) -> bool {
        self.belief(p) == Some(true)
            && (!self.visited(p) || NEIGHBOURS_8.iter().any(|&d| self.index(p + d).is_some() && self.belief(p + d).is_none()))
    }

    /// A member is sent toward `p`.
    pub fn target(&mut self, p: Pos) {
        if let Some(i) = self.index(p) {
            self.targeted[i] = true;
        }
    }

    /// Someone has been sent toward `p` before.
    pub fn targeted(&self, p: Pos) -> bool {
        self.index(p).is_some_and(|i| self.targeted[i])
    }

    /// The map as an agent's memory holds it: free, occupied or unknown, and visited.
    pub fn cell_for_memory(&self, p: Pos) -> (f32, bool) {
        let o = match self.belief(p) {
            Some(true) => FREE,
            Some(false) => OCCUPIED,
            None => UNKNOWN,
        };
        (o, self.visited(p))
    }

    /// Accuracy against the truth (SPEC §8): of the cells the map decides, how many it holds
    /// right (free = a pathway, occupied = rubble or a victim's part), and how many it decides.
    pub fn accuracy(&self, map: &FieldMap) -> (usize, usize) {
        let mut right = 0;
        let mut known = 0;
        for p in self.cells() {
            if let Some(free) = self.belief(p) {
                known += 1;
                right += (free == (map.kind(p) == Some(CellKind::Free))) as usize;
            }
        }
        (right, known)
    }

    /// The cells for which `counts` holds (the field's reachable ones) that the map holds
    /// free: the team's coverage as the mother knows it (`TeamCoverage::MotherMap`).
    pub fn mapped(&self, counts: impl Fn(Pos) -> bool) -> usize {
        self.cells().filter(|&p| counts(p) && self.belief(p) == Some(true)).count()
    }

    /// Cells some agent stood on that the map does not hold as free (for tests: 0).
    pub fn visited_but_not_free(&self) -> usize {
        self.cells().filter(|&p| self.visited(p) && self.belief(p) != Some(true)).count()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq_6_6_gives_the_worked_probabilities() {
        // An uninformed prior takes the reading as it is.
        assert!((bayes_update(0.5, 0.75) - 0.75).abs() < 1e-12);
        // Two virtual-wall readings: odds 3 · 3 = 9, Pr = 0.9.
        assert!((bayes_update(0.75, 0.75) - 0.9).abs() < 1e-12);
        // A virtual wall against a free reading of 0.2: odds 3 · 1/4, Pr = 3/7.
        assert!((bayes_update(0.75, 0.2) - 3.0 / 7.0).abs() < 1e-12);
        // Opposite readings of equal confidence cancel.
        assert!((bayes_update(0.95, 0.05) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn merging_grids_is_eq_6_6_in_log_odds() {
        let mut a = MemoryGrid::new(3, 1);
        let mut b = MemoryGrid::new(3, 1);
        let w = |codes: [crate::field::CellCode; 8]| crate::agent::Window(codes);
        use crate::field::CellCode;
        // a senses (0,0) free and (1,0) free; b senses (1,0) occupied-ish through a filled
        // virtual wall and (2,0) unknown.
        let mut codes = [CellCode::OUTSIDE; 8];
        codes[0] = CellCode::FREE;
        a.sense(Pos::new(0, 0), &w(codes));
        a.visit(Pos::new(0, 0));
        b.set_frame(Some((Pos::new(0, 0), Pos::new(1, 1))));
        b.sense(Pos::new(0, 0), &w([CellCode::OUTSIDE; 8]));
        b.set_frame(None);
        let mut g = GlobalMap::default();
        g.reset(3, 1, 0.95);
        g.merge(&a, 0.95);
        assert!((g.probability(Pos::new(1, 0)) - 0.05).abs() < 1e-9);
        assert_eq!(g.belief(Pos::new(2, 0)), None);
        g.merge(&b, 0.95);
        // (0,0): free twice → odds (1/19)², (1,0) untouched by b's frame.
        assert!((g.probability(Pos::new(0, 0)) - bayes_update(0.05, 0.05)).abs() < 1e-9);
        assert!((g.probability(Pos::new(1, 0)) - 0.05).abs() < 1e-9);
        assert!(g.visited(Pos::new(0, 0)) && !g.visited(Pos::new(1, 0)));
        assert!(g.is_attractive(Pos::new(1, 0)), "never stood on, next to the unknown (2,0)");
    }
}
