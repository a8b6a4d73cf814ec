//! EDAEA's dual-mode controller (§5.4.2, eq 5.6–5.9): seek reward while the evidence is
//! valid, seek information when it is not.
//!
//! - Λ (eq 5.6) of an action is the expected visit count of where it lands,
//!   Σ Cr(s′) T(s′, a, s), over its outcomes; it is valid evidence while Λ ≤ n′ = n T
//!   (§5.4.2), T the probability of landing where intended.
//! - Reward mode (eq 5.9, first case): while some action is valid evidence, take the valid
//!   action of largest V, the expected discounted reward (γ = 0.95): the expected reward of
//!   eq 5.1 on landing plus the discounted gain of the nearest new ground beyond each
//!   landing, however far (`EdaeaHorizon::Unbounded`, [`super::value`]), or under
//!   `EdaeaHorizon::TwoStep` γ times the best reward one move further. With no new ground
//!   in reach of any landing, V ranks nothing beyond the step itself and the agent takes its
//!   frontier mode for what memory leaves to resolve. Under
//!   `EdaeaRewardGate::LambdaAndNewGround` a valid action must also lead onto a new cell (it
//!   improves U, as in DAEA).
//! - Information mode (eq 5.9, second case): take the action of least expected entropy
//!   EE = H(b′) T (eq 5.7–5.8), the expectation over where the action lands of the entropy
//!   of the best sequence of up to `edaea_actions` moves on from there, each move straight
//!   on or 45° from the one before (§5.4.3: SW is followed by SW, S or W), scoring each
//!   cell by its belief point as §5.4.3 does. Only sequences that reach new ground (a
//!   cell known free and never stood on) are candidates. Each ends on its fixed end point,
//!   the ring of cells `edaea_actions` away (§5.4.3's s9–s24 for 2), or under
//!   `EdaeaSequenceEnd::FirstNewCell` on the first new cell it reaches; cells memory knows
//!   closed (belief point 2, "always avoided") end a sequence unsuccessfully.
//! - Frontier mode: no sequence reaches an unvisited cell — the DAEA fallback, a shortest
//!   path through memory to the nearest cell still to resolve (chosen by the caller).

use crate::agent::{Moves, Window};
use crate::field::{NEIGHBOURS_8, Pos};
use crate::memory::{MemoryGrid, OCCUPIED};
use crate::performance::{Effectiveness, FrameValues};
use crate::rng::SimRng;
use crate::strategy::{EdaeaRewardGate, EdaeaSequenceEnd, TieBreak};

use super::transition::{Outcomes, Transition};

/// The belief point of a cell memory knows closed (§5.4.3: 2).
pub const OCCUPIED_POINT: f32 = 2.0;
/// The belief point of a revisited cell of least entropy (§5.4.3: 1.5).
pub const REVISITED_POINT: f32 = 1.5;
/// The entropy of a landing cell from which no sequence reaches new ground: as if every
/// move of the sequence were onto an occupied cell.
pub const UNREACHED: f64 = 4.0 * 0.602_059_991_327_962_4;

/// A cell's term of the belief entropy, |b log₁₀ b| (eq 5.7 as §5.4.3 evaluates it; 0 at 0).
pub fn entropy_term(b: f64) -> f64 {
    if b <= 0.0 { 0.0 } else { (b * b.log10()).abs() }
}

/// What the controller decides on: the agent's own view of itself.
pub struct Situation<'a> {
    pub here: Pos,
    pub window: &'a Window,
    pub memory: &'a MemoryGrid,
    /// Cr: fractional visit counts (§5.4).
    pub counts: &'a FrameValues<f32>,
    /// T: the belief points, the largest transition probability each cell was reached with.
    pub points: &'a FrameValues<f32>,
    /// Ns and the fractional Nr.
    pub steps: f64,
    pub unique: f64,
    pub moves: Moves,
    pub transition: Transition,
    pub effectiveness: Effectiveness,
    pub discount: f64,
    pub actions: u32,
    pub ties: TieBreak,
    pub gate: EdaeaRewardGate,
    pub sequence_end: EdaeaSequenceEnd,
    /// Per direction, the moves from that landing to the nearest other new ground
    /// ([`super::value::Horizon::beyond`]): V's unbounded horizon. `None`: the two-step V.
    pub beyond: Option<&'a [Option<u32>; 8]>,
}

/// The controller's choice.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Choice {
    Reward(usize),
    /// The first action of the chosen sequence, and whether its cell is a revisit.
    Information {
        first: usize,
        revisit: bool,
    },
    Frontier,
}

impl Situation<'_> {
    fn visited(&self, p: Pos) -> f64 {
        self.counts.get(p) as f64
    }

    /// How new a cell is: 1 − Cr, at least 0 (a fractional unique cell).
    fn newness(&self, p: Pos) -> f64 {
        (1.0 - self.visited(p)).max(0.0)
    }

    /// A cell known free and never recorded as stood on: new ground, as in DAEA.
    fn is_new(&self, p: Pos) -> bool {
        self.memory.is_free(p) && self.memory.visits(p) == 0
    }

    /// Whether a move the agent can make leads onto new ground: it stands on a frontier.
    pub fn beside_new(&self) -> bool {
        self.moves.directions().any(|k| self.moves.can_move(self.window, k) && self.is_new(self.here + NEIGHBOURS_8[k]))
    }

    fn outcomes(&self, k: usize) -> Outcomes {
        self.transition.outcomes(k, |j| self.moves.can_move(self.window, j))
    }

    /// The expected reward (eq 5.1) of landing by `outcomes` after `ns` steps over `nr`.
    fn expected_reward(&self, near: &Near, from: Pos, outcomes: &Outcomes, ns: f64, nr: f64) -> f64 {
        outcomes
            .iter()
            .filter(|o| o.1 > 0.0)
            .map(|&(j, q)| {
                let c = near.slot(from + NEIGHBOURS_8[j]);
                q * self.effectiveness.reward_of_move(ns, nr, near.newness[c], near.visited[c] + 1.0)
            })
            .sum()
    }

    /// V of eq 5.9 (divided by γ, which ranks the same): the expected reward of the action,
    /// and from each landing the gain Δ of new ground e moves on, γ^e Δ (Δ: what a new cell
    /// adds to eq 5.1's reward now; [`super::value`]).
    fn value(&self, near: &Near, k: usize, ahead: &mut [Option<f64>; 8]) -> f64 {
        let (ns, nr) = (self.steps, self.unique);
        let first = self.outcomes(k);
        let v = self.expected_reward(near, self.here, &first, ns, nr);
        let Some(beyond) = self.beyond else { return self.two_step(near, &first, ahead, v) };
        let e = &self.effectiveness;
        let gain = e.reward_of_move(ns, nr, 1.0, 1.0) - e.reward_of_move(ns, nr, 0.0, 1.0);
        let gain = if gain.is_finite() && gain > 0.0 { gain } else { 1.0 };
        v + first.iter().filter_map(|&(j, q)| beyond[j].map(|d| q * self.discount.powi(d as i32) * gain)).sum::<f64>()
    }

    /// The two-step V: `v`, the action's expected reward, plus γ times the best expected
    /// reward of a move from where it lands (moves through cells memory knows free), added
    /// landing by landing in that order. `ahead` keeps that best reward for each landing
    /// cell, which several actions share.
    fn two_step(&self, near: &Near, first: &Outcomes, ahead: &mut [Option<f64>; 8], mut v: f64) -> f64 {
        let (ns, nr) = (self.steps, self.unique);
        for &(j, q) in first.iter().filter(|o| o.1 > 0.0) {
            let best = *ahead[j].get_or_insert_with(|| {
                let at = self.here + NEIGHBOURS_8[j];
                let nr_then = nr + near.newness[near.slot(at)];
                let free = |i: usize| near.free[near.slot(at + NEIGHBOURS_8[i])];
                self.moves
                    .directions()
                    .filter(|&m| free(m))
                    .map(|m| self.expected_reward(near, at, &self.transition.outcomes(m, free), ns + 1.0, nr_then))
                    .fold(f64::NEG_INFINITY, f64::max)
            });
            if best.is_finite() {
                v += self.discount * q * best;
            }
        }
        v
    }

    /// Λ of eq 5.6 for action `k`, and its threshold n′ = n T.
    pub fn evidence(&self, k: usize) -> (f64, f64) {
        let outcomes = self.outcomes(k);
        let lambda = outcomes.iter().map(|&(j, q)| q * self.visited(self.here + NEIGHBOURS_8[j])).sum();
        (lambda, self.effectiveness.n * outcomes[0].1)
    }

    /// The belief point a sequence scores a cell by: 2 for a cell memory knows closed, else
    /// the stored T (0 for a cell never reached).
    pub fn point(&self, p: Pos) -> f64 {
        if self.memory.occupancy(p) == OCCUPIED { OCCUPIED_POINT as f64 } else { self.points.get(p) as f64 }
    }

    /// Whether the unbounded V sees new ground: some landing is new or has new ground beyond.
    fn in_reach(&self) -> bool {
        let Some(beyond) = self.beyond else { return true };
        self.moves
            .directions()
            .filter(|&k| self.moves.can_move(self.window, k))
            .any(|k| beyond[k].is_some() || self.is_new(self.here + NEIGHBOURS_8[k]))
    }

    /// eq 5.9.
    pub fn choose(&self, rng: &mut SimRng) -> Choice {
        let mut best = None;
        let mut reward_choice = None;
        let near = Near::read(self);
        let mut ahead = [None; 8];
        let seeks = self.in_reach();
        for k in self.moves.directions().filter(|&k| seeks && self.moves.can_move(self.window, k)) {
            let (lambda, threshold) = self.evidence(k);
            let eligible = match self.gate {
                EdaeaRewardGate::Lambda => true,
                EdaeaRewardGate::LambdaAndNewGround => self.is_new(self.here + NEIGHBOURS_8[k]),
            };
            if eligible && lambda <= threshold && self.ties.offer(&mut best, -self.value(&near, k, &mut ahead), rng) {
                reward_choice = Some(k);
            }
        }
        if let Some(k) = reward_choice {
            return Choice::Reward(k);
        }
        match self.least_entropy(rng) {
            Some((first, _)) => Choice::Information { first, revisit: !self.is_new(self.here + NEIGHBOURS_8[first]) },
            None => Choice::Frontier,
        }
    }

    /// The first action of least expected entropy (eq 5.8) among those from which new ground
    /// can be reached, with that entropy. EE is the expectation over where the action may
    /// land, Σ T′(s′) H(s′): from each landing cell, the least entropy of a sequence on to
    /// new ground (a landing from which none reaches scores [`UNREACHED`]).
    pub fn least_entropy(&self, rng: &mut SimRng) -> Option<(usize, f64)> {
        let mut best = None;
        let mut choice = None;
        let mut passed = Passed { here: self.here, cells: [None; 81] };
        // The least entropy on from a landing depends on its direction alone, and the actions'
        // landings share directions (a slip lands where a neighbouring action would): each
        // is walked once per decision.
        let mut from_landing: [Option<f64>; 8] = [None; 8];
        for k in self.moves.directions().filter(|&k| self.moves.can_move(self.window, k)) {
            let mut reaches = false;
            let mut ee = 0.0;
            for (j, q) in self.outcomes(k).into_iter().filter(|o| o.1 > 0.0) {
                let least = *from_landing[j].get_or_insert_with(|| {
                    let mut least = f64::INFINITY;
                    let (at, report) = (self.here + NEIGHBOURS_8[j], &mut |h: f64| least = least.min(h));
                    match self.sequence_end {
                        EdaeaSequenceEnd::FixedEndpoints => self.to_endpoint(&mut passed, at, j, 1, 0.0, false, report),
                        EdaeaSequenceEnd::FirstNewCell => self.sequences(&mut passed, at, j, 1, 0.0, report),
                    }
                    least
                });
                reaches |= j == k && least.is_finite();
                ee += q * if least.is_finite() { least } else { UNREACHED };
            }
            if reaches && self.ties.offer(&mut best, ee, rng) {
                choice = Some((k, ee));
            }
        }
        choice
    }

    /// Walks the sequences on from `at` (entered by direction `k`, `len` moves so far, `h`
    /// the entropy summed before `at`) and reports the entropy of each that reaches new
    /// ground: a sequence ends on the first new cell it reaches (`EdaeaSequenceEnd::
    /// FirstNewCell`), or unsuccessfully after `actions` moves or on a cell memory knows
    /// closed.
    fn sequences(&self, passed: &mut Passed, at: Pos, k: usize, len: u32, h: f64, report: &mut impl FnMut(f64)) {
        let h = match passed.score(self, at) {
            Passed::CLOSED => return,
            (term, true) => return report(h + term),
            (term, false) => h + term,
        };
        if len == self.actions {
            return;
        }
        for next in [k, (k + 1) % 8, (k + 7) % 8] {
            if self.moves.has(next) {
                self.sequences(passed, at + NEIGHBOURS_8[next], next, len + 1, h, report);
            }
        }
    }
}

impl Situation<'_> {
    /// Walks the sequences on from `at` as [`Self::sequences`] does, `new` whether a cell
    /// passed before `at` was new ground, and reports the entropy of each that ends on its
    /// fixed end point (§5.4.3: "all the available sequence of actions that enable the agent
    /// to reach to its defined end points", s9–s24 for 2 actions): the cell `actions` moves
    /// out, on the ring that far from the agent. H sums the terms of every cell passed, the
    /// end point included (§5.4.3's H(T_s1, T_s21) for S then SW). A sequence that does not
    /// step one ring further out on each move never stands on its ring after `actions` moves,
    /// and one that never passes new ground is no candidate (as under `FirstNewCell`); a
    /// cell memory knows closed ends it unsuccessfully.
    #[allow(clippy::too_many_arguments)]
    fn to_endpoint(&self, passed: &mut Passed, at: Pos, k: usize, len: u32, h: f64, new: bool, report: &mut impl FnMut(f64)) {
        if (at - self.here).abs().max_element() != len as i32 {
            return;
        }
        let (h, new) = match passed.score(self, at) {
            Passed::CLOSED => return,
            (term, fresh) => (h + term, new || fresh),
        };
        if len == self.actions {
            if new {
                report(h);
            }
            return;
        }
        for next in [k, (k + 1) % 8, (k + 7) % 8] {
            if self.moves.has(next) {
                self.to_endpoint(passed, at + NEIGHBOURS_8[next], next, len + 1, h, new, report);
            }
        }
    }
}

/// How the information mode scores the cells within four of the agent (its sequences' reach),
/// each on first use: the sequences pass most of them many times, and each score takes three
/// lookups and a logarithm.
struct Passed {
    here: Pos,
    /// (entropy term of the belief point, new ground), or [`Passed::CLOSED`].
    cells: [Option<(f64, bool)>; 81],
}

impl Passed {
    /// A cell memory knows closed: it ends a sequence unsuccessfully.
    const CLOSED: (f64, bool) = (f64::INFINITY, false);

    fn score(&mut self, s: &Situation, at: Pos) -> (f64, bool) {
        let d = at - self.here + Pos::splat(4);
        *self.cells[(d.y * 9 + d.x) as usize].get_or_insert_with(|| {
            if s.memory.occupancy(at) == OCCUPIED { Self::CLOSED } else { (entropy_term(s.point(at)), s.is_new(at)) }
        })
    }
}

/// What the reward mode reads of the 5×5 cells around the agent, read once per decision:
/// its two-step lookahead asks about each of them many times (a move's landings and the
/// moves on from each), and the lookups with their bounds checks were a third of an EDAEA
/// step (callgrind).
struct Near {
    here: Pos,
    /// Known free by memory.
    free: [bool; 25],
    /// Cr, and how new the cell is (1 − Cr, at least 0).
    visited: [f64; 25],
    newness: [f64; 25],
}

impl Near {
    fn read(s: &Situation) -> Self {
        let cell = |i: usize| s.here + Pos::new(i as i32 % 5 - 2, i as i32 / 5 - 2);
        Self {
            here: s.here,
            free: std::array::from_fn(|i| s.memory.is_free(cell(i))),
            visited: std::array::from_fn(|i| s.visited(cell(i))),
            newness: std::array::from_fn(|i| s.newness(cell(i))),
        }
    }

    /// The index of a cell within two of the agent.
    #[inline]
    fn slot(&self, p: Pos) -> usize {
        let d = p - self.here + Pos::splat(2);
        (d.y * 5 + d.x) as usize
    }
}

#[cfg(test)]
impl Situation<'_> {
    /// The term of EE (eq 5.8) for the action sequence `dirs` landing where intended, as
    /// §5.4.3 works it: T′ of the first action's intended cell times H, the entropy terms of
    /// the belief points of the cells the sequence passes.
    pub fn expected_entropy(&self, dirs: &[usize]) -> f64 {
        let Some(&first) = dirs.first() else { return 0.0 };
        let mut at = self.here;
        let h: f64 = dirs
            .iter()
            .map(|&k| {
                at += NEIGHBOURS_8[k];
                entropy_term(self.point(at))
            })
            .sum();
        h * self.outcomes(first)[0].1
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::CellCode;
    use crate::rng::rng_from;

    /// §5.4.3's collected belief points around the agent (north row first; 2.00 marks the
    /// cells observed occupied).
    const POINTS: [[f32; 5]; 5] = [
        [0.85, 1.50, 2.00, 0.85, 0.70],
        [0.70, 0.70, 1.50, 0.85, 0.85],
        [0.70, 0.70, 0.00, 2.00, 2.00],
        [0.70, 0.70, 0.70, 0.85, 0.85],
        [0.15, 0.70, 0.70, 0.70, 0.70],
    ];

    /// §5.4.3's worked example on its own 24 belief points: the sequence SW, SW passes the
    /// points 0.7 and 0.15, so H = |0.7 log 0.7| + |0.15 log 0.15| = 0.108 + 0.123 = 0.231,
    /// and with T′(SW) = 0.7 (both of its sides are free) E = 0.231 × 0.7 = 0.162. (The
    /// dissertation truncates: to four places the terms are 0.1084 and 0.1236, H = 0.2320,
    /// E = 0.1624; the checks hold both.)
    #[test]
    fn the_worked_example_of_section_5_4_3() {
        let here = Pos::new(2, 2);
        let cell = |p: Pos| POINTS[4 - p.y as usize][p.x as usize];
        let seen = |at: Pos| {
            Window(std::array::from_fn(|k| {
                let p = at + NEIGHBOURS_8[k];
                let inside = (0..5).contains(&p.x) && (0..5).contains(&p.y);
                if !inside || cell(p) == 2.0 { CellCode::OBSTACLE } else { CellCode::FREE }
            }))
        };
        let mut memory = MemoryGrid::new(5, 5);
        let window = seen(here);
        memory.sense(here, &window);
        memory.sense(Pos::new(2, 3), &seen(Pos::new(2, 3)));
        memory.sense(Pos::new(1, 1), &seen(Pos::new(1, 1)));
        let fresh = memory.clone();
        for y in 0..5 {
            for x in 0..5 {
                if memory.is_free(Pos::new(x, y)) {
                    memory.visit(Pos::new(x, y));
                }
            }
        }
        let mut points = FrameValues::default();
        points.fit(5, 5);
        let mut counts = FrameValues::default();
        counts.fit(5, 5);
        for y in 0..5 {
            for x in 0..5 {
                let p = Pos::new(x, y);
                *points.get_mut(p).unwrap() = if cell(p) == 2.0 { 0.0 } else { cell(p) };
                *counts.get_mut(p).unwrap() = 1.0;
            }
        }
        let s = Situation {
            here,
            window: &window,
            memory: &memory,
            counts: &counts,
            points: &points,
            steps: 10.0,
            unique: 8.0,
            moves: Moves { eight: true, corner_cutting: false },
            transition: Transition { side: 0.15 },
            effectiveness: Effectiveness::default(),
            discount: 0.95,
            actions: 2,
            ties: TieBreak::Random,
            gate: EdaeaRewardGate::LambdaAndNewGround,
            sequence_end: EdaeaSequenceEnd::FirstNewCell,
            beyond: None,
        };
        let (sw, s_, w) = (5, 6, 4);
        // To four places, and as the dissertation truncates each term to three.
        let truncated = |x: f64| (x * 1000.0).floor() / 1000.0;
        assert!((entropy_term(0.7) - 0.1084).abs() < 1e-4 && truncated(entropy_term(0.7)) == 0.108);
        assert!((entropy_term(0.15) - 0.1236).abs() < 1e-4 && truncated(entropy_term(0.15)) == 0.123);
        assert!((truncated(entropy_term(0.7)) + truncated(entropy_term(0.15)) - 0.231).abs() < 1e-12);
        assert!((s.expected_entropy(&[sw, sw]) / 0.7 - 0.2320).abs() < 1e-4);
        assert!((s.expected_entropy(&[sw, sw]) - 0.1624).abs() < 1e-4 && truncated(s.expected_entropy(&[sw, sw])) == 0.162);
        // Its neighbours in the enumeration: SW then S, SW then W.
        assert!((s.expected_entropy(&[sw, s_]) - 0.7 * 2.0 * entropy_term(0.7)).abs() < 1e-6);
        assert!((s.expected_entropy(&[sw, w]) - 0.7 * 2.0 * entropy_term(0.7)).abs() < 1e-6);
        // Occupied cells score 2, more than a revisited minimum-entropy cell (1.5), which
        // scores more than any transition probability below 1.
        assert_eq!(s.point(Pos::new(3, 2)), 2.0);
        let max_below_one = (1..100).map(|i| entropy_term(i as f64 / 100.0)).fold(0.0, f64::max);
        assert!(entropy_term(REVISITED_POINT as f64) > max_below_one);
        assert!(entropy_term(OCCUPIED_POINT as f64) > entropy_term(REVISITED_POINT as f64));
        // Every known cell here is visited: no sequence reaches new ground, so the controller
        // falls back to its frontier mode; leave the far corner unvisited and SW, SW is the
        // way there.
        let mut rng = rng_from(1);
        assert_eq!(s.least_entropy(&mut rng), None);
        assert_eq!(s.choose(&mut rng), Choice::Frontier);
        let mut corner_new = fresh;
        for y in 0..5 {
            for x in 0..5 {
                if corner_new.is_free(Pos::new(x, y)) && (x, y) != (0, 0) {
                    corner_new.visit(Pos::new(x, y));
                }
            }
        }
        let s = Situation { memory: &corner_new, ..s };
        let (first, e) = s.least_entropy(&mut rng).unwrap();
        assert_eq!(first, sw);
        // Landing where intended costs the worked 0.162; from the sides S and W (0.15 each)
        // no sequence of 2 moves reaches the corner.
        assert!((e - (0.1624 + 2.0 * 0.15 * UNREACHED)).abs() < 1e-4);
        assert_eq!(s.choose(&mut rng), Choice::Information { first: sw, revisit: true });
        // Every sequence of 2 ends two away, on s9–s24: with fixed end points the same.
        let fixed = Situation { sequence_end: EdaeaSequenceEnd::FixedEndpoints, ..s };
        let (first, e) = fixed.least_entropy(&mut rng).unwrap();
        assert!(first == sw && (e - (0.1624 + 2.0 * 0.15 * UNREACHED)).abs() < 1e-4);
    }

    /// A hand-made field, every free cell sensed and those marked `v` stood on once (Cr = 1,
    /// belief point 0.7) or `r` once with the point of a revisited cell of least entropy
    /// (1.5); `.` is free and new, `@` rubble. North row first.
    struct Scene {
        memory: MemoryGrid,
        counts: FrameValues<f32>,
        points: FrameValues<f32>,
        window: Window,
        here: Pos,
    }

    fn scene(rows: &[&str], here: Pos) -> Scene {
        let h = rows.len() as i32;
        let terrain: Vec<String> = rows.iter().map(|r| r.replace(['v', 'r'], ".")).collect();
        let map = crate::field::files::from_rows(&terrain.iter().map(String::as_str).collect::<Vec<_>>()).unwrap();
        let seen = |at: Pos| {
            Window(NEIGHBOURS_8.map(|d| match map.kind(at + d) {
                Some(crate::field::CellKind::Free) => CellCode::FREE,
                _ => CellCode::OBSTACLE,
            }))
        };
        let (w, hh) = (map.width(), map.height());
        let mut memory = MemoryGrid::new(w, hh);
        let (mut counts, mut points) = (FrameValues::default(), FrameValues::default());
        counts.fit(w, hh);
        points.fit(w, hh);
        for (row, line) in rows.iter().enumerate() {
            for (x, c) in line.chars().enumerate() {
                let p = Pos::new(x as i32, h - 1 - row as i32);
                if c != '@' {
                    memory.sense(p, &seen(p));
                }
                if c == 'v' || c == 'r' {
                    memory.visit(p);
                    *counts.get_mut(p).unwrap() = 1.0;
                    *points.get_mut(p).unwrap() = if c == 'r' { REVISITED_POINT } else { 0.7 };
                }
            }
        }
        Scene { memory, counts, points, window: seen(here), here }
    }

    impl Scene {
        fn situation(&self, actions: u32, gate: EdaeaRewardGate, sequence_end: EdaeaSequenceEnd) -> Situation<'_> {
            Situation {
                here: self.here,
                window: &self.window,
                memory: &self.memory,
                counts: &self.counts,
                points: &self.points,
                steps: 30.0,
                unique: 20.0,
                moves: Moves { eight: true, corner_cutting: false },
                transition: Transition { side: 0.15 },
                effectiveness: Effectiveness::default(),
                discount: 0.95,
                actions,
                ties: TieBreak::Random,
                gate,
                sequence_end,
                beyond: None,
            }
        }
    }

    /// §5.4.2: "All the cells with values of Λ ≤ n′ are categorised as a valid evidence", and
    /// eq 5.9 takes argmax V on valid evidence. In a room stood on once all over (Λ = 1 ≤
    /// n′ = 7 × 0.7 = 4.9) with new ground only two cells away, the letter stays in reward
    /// mode; `lambda-and-new-ground`, wanting a new neighbour, seeks information. Where Λ > n′ (every
    /// cell stood on six times) both seek information.
    #[test]
    fn the_reward_mode_is_gated_by_lambda_alone() {
        let mut s = scene(&["@@@@@@@", "@vvvvv@", "@vvvvv@", "@vvvvv@", "@vvvvv@", "@.vvvv@", "@@@@@@@"], Pos::new(3, 3));
        let (lambda, threshold) = s.situation(2, EdaeaRewardGate::Lambda, EdaeaSequenceEnd::FixedEndpoints).evidence(5);
        assert!((lambda - 1.0).abs() < 1e-6 && (threshold - 4.9).abs() < 1e-12);
        let mut rng = rng_from(3);
        for end in [EdaeaSequenceEnd::FixedEndpoints, EdaeaSequenceEnd::FirstNewCell] {
            let letter = s.situation(2, EdaeaRewardGate::Lambda, end).choose(&mut rng);
            assert!(matches!(letter, Choice::Reward(_)), "{letter:?}");
            let former = s.situation(2, EdaeaRewardGate::LambdaAndNewGround, end).choose(&mut rng);
            assert_eq!(former, Choice::Information { first: 5, revisit: true }, "south-west, toward the new corner");
        }
        for y in 1..6 {
            for x in 1..6 {
                *s.counts.get_mut(Pos::new(x, y)).unwrap() = 6.0;
            }
        }
        for gate in [EdaeaRewardGate::Lambda, EdaeaRewardGate::LambdaAndNewGround] {
            let c = s.situation(2, gate, EdaeaSequenceEnd::FixedEndpoints).choose(&mut rng);
            assert_eq!(c, Choice::Information { first: 5, revisit: true }, "{gate:?}: Λ = 6 > n′");
        }
    }

    /// Eq 5.9's V = E[Σ γ^t R_t] over an unbounded horizon (l.1490): in a corridor stood on
    /// all over, with new ground 6 cells east behind covered ground and a dead end west, the
    /// unbounded V walks east every time; the two-step V sees no reward within two moves
    /// either way and ranks east and west alike.
    #[test]
    fn the_unbounded_v_walks_toward_new_ground_beyond_covered_ground() {
        let s = scene(&["@@@@@@@@@@@@@@", "@vvvvvvvv....@", "@@@@@@@@@@@@@@"], Pos::new(3, 1));
        let (east, west) = (0, 4);
        let moves = Moves { eight: true, corner_cutting: false };
        let mut horizon = super::super::value::Horizon::default();
        let beyond: [Option<u32>; 8] = std::array::from_fn(|k| {
            moves.can_move(&s.window, k).then(|| horizon.beyond(&s.memory, moves, s.here + NEIGHBOURS_8[k])).flatten()
        });
        assert_eq!((beyond[east], beyond[west]), (Some(5), Some(7)), "new ground 6 cells from the agent");
        let (mut unbounded, mut two_step) = (Vec::new(), Vec::new());
        for seed in 0..40 {
            let mut rng = rng_from(seed);
            let letter = s.situation(2, EdaeaRewardGate::Lambda, EdaeaSequenceEnd::FixedEndpoints);
            unbounded.push(Situation { beyond: Some(&beyond), ..letter }.choose(&mut rng));
            two_step.push(s.situation(2, EdaeaRewardGate::Lambda, EdaeaSequenceEnd::FixedEndpoints).choose(&mut rng));
        }
        assert!(unbounded.iter().all(|&c| c == Choice::Reward(east)), "{unbounded:?}");
        assert!(two_step.contains(&Choice::Reward(west)), "{two_step:?}");
    }

    /// §5.4.3's end points s9–s24: a sequence of 2 actions ends on the ring two cells away
    /// and H sums both cells it passes. In a corridor, east is new ground with a revisited
    /// cell of least entropy (1.5) behind it; west a cell stood on (0.7) with new ground
    /// behind. Ended at the first new cell, east scores H = 0 and wins; ended on its end
    /// point, east scores |1.5 log 1.5| = 0.264 and west |0.7 log 0.7| = 0.108, and west wins.
    #[test]
    fn a_sequence_ends_on_its_fixed_end_point_not_at_the_first_new_cell() {
        let s = scene(&["@@@@@@@@@", "@.v..r.@@", "@@@@@@@@@"], Pos::new(3, 1));
        let mut rng = rng_from(1);
        let gate = EdaeaRewardGate::LambdaAndNewGround;
        let (east, west) = (0, 4);
        let (first, ee) = s.situation(2, gate, EdaeaSequenceEnd::FirstNewCell).least_entropy(&mut rng).unwrap();
        assert_eq!((first, ee), (east, 0.0));
        let (first, ee) = s.situation(2, gate, EdaeaSequenceEnd::FixedEndpoints).least_entropy(&mut rng).unwrap();
        assert_eq!(first, west);
        assert!((ee - entropy_term(0.7)).abs() < 1e-6, "{ee}");
        let r = entropy_term(REVISITED_POINT as f64);
        assert!((r - 0.2641).abs() < 1e-4 && r > ee);
        // With 3 actions the end points are three away: west runs into the wall before its
        // end point; east passes the new cell, the revisited one and the new one behind it.
        let (first, ee) = s.situation(3, gate, EdaeaSequenceEnd::FixedEndpoints).least_entropy(&mut rng).unwrap();
        assert_eq!(first, east);
        assert!((ee - r).abs() < 1e-6, "{ee}");
    }

    /// A sequence that turns back toward the agent never stands on its ring: the only way,
    /// S, SE, E, NE, reaches new ground on its fourth move but ends three cells away, not on
    /// the ring of the end points four away. Ended at the first new cell it is the way on;
    /// with fixed end points no sequence is a candidate and the controller falls back.
    #[test]
    fn a_sequence_that_turns_inward_reaches_no_end_point() {
        let s = scene(&["@@@@@@@@", "@@.@@@@@", "@@v@@.@@", "@@@vv@@@", "@@@@@@@@", "@@@@@@@@"], Pos::new(2, 4));
        let mut rng = rng_from(1);
        let gate = EdaeaRewardGate::LambdaAndNewGround;
        let (first, ee) = s.situation(4, gate, EdaeaSequenceEnd::FirstNewCell).least_entropy(&mut rng).unwrap();
        assert_eq!(first, 6, "south");
        assert!((ee - 3.0 * entropy_term(0.7)).abs() < 1e-6, "{ee}");
        let fixed = s.situation(4, gate, EdaeaSequenceEnd::FixedEndpoints);
        assert_eq!(fixed.least_entropy(&mut rng), None);
        assert_eq!(fixed.choose(&mut rng), Choice::Frontier);
    }
}
