//! Extended ANT (§7.1, Alg 9, eq 7.1–7.4): each agent has a default angle from {N, NE, E}
//! that scatters the team. It first follows that angle for NP steps, getting round obstacles
//! as the reading [`EantScatter`] says; then every step it weights each free vision segment by an EWMA (λ = 0.7)
//! of how often it chose that segment (eq 7.1), with the segment opposite its default angle
//! penalised by NP (eq 7.3), and takes the lightest. It stops when its memory frame is
//! complete.
//!
//! Two readings. [`EantScatter`]: the letter scatters for NP steps along the default angle,
//! a random free step of the four at each obstacle (Alg 9 lines 36–38 with Alg 4); `brownian`
//! gets round obstacles by Brownian segments of eq 3.1. [`EantWeights`]: the letter ranks free segments by weight alone (Alg 9,
//! "selects among the free segments the one with minimum weight"), a memoryless walk that
//! may rock back and forth in a dead end and never complete its memory, the run then ending
//! at its step budget; `visits-then-weights` is ANT — the least-visited free neighbour of its
//! memory — with the weight deciding among equally visited segments ("differs from the ANT
//! algorithm by using a weight factor for each vision segment").

use bevy::prelude::*;

use crate::strategy::{EantScatter, EantWeights, StrategyParams};

use super::{Decider, Explorer, random_open};
use crate::agent::{AgentRng, Moves, terrain_free};
use crate::brownian::Segment;
use crate::field::{Field, NEIGHBOURS_8};
use crate::memory::Memories;
use crate::schedule::SimStep;

pub(super) fn plugin(app: &mut App) {
    app.add_systems(SimStep, decide.in_set(Decider::Eant));
}

/// The default angles of §7.1, assigned by agent id in turn: N, NE, E (as direction indices).
const DEFAULT_ANGLES: [usize; 3] = [2, 1, 0];

/// An EANT agent's segment statistics (Table 7.1).
#[derive(Component, Debug, Clone, PartialEq)]
pub struct Eant {
    /// angle_p, a direction index.
    pub default_angle: usize,
    /// NP: steps following angle_p in the scatter phase, then every EANT step (Alg 9 line 30).
    pub np: u32,
    /// N_θi: times each segment was chosen.
    pub chosen: [u32; 8],
    /// W_i at the last step (eq 7.4).
    pub weights: [f64; 8],
    /// The Brownian walk that gets round obstacles while scattering (`EantScatter::Brownian`).
    walk: Segment,
}

impl Eant {
    pub fn new(id: u16) -> Self {
        Self { default_angle: DEFAULT_ANGLES[id as usize % 3], np: 0, chosen: [0; 8], weights: [0.0; 8], walk: Segment::default() }
    }

    /// eq 7.4: the EWMA of each free segment's share of the steps; the segment opposite the
    /// default angle counts NP more choices (eq 7.3: W_o, as eq 7.4 and §7.1 have it; Alg 9
    /// lines 11 and 18 swap the labels). Returns the lightest free segment (`weights-alone`)
    /// or, of the least-visited (`visits-then-weights`), the lightest. (Alg 9 starts W_min at 1, which
    /// would leave an agent whose only way out weighs more than 1 standing for ever; we take
    /// the lightest.)
    fn weigh(
        &mut self,
        by: EantWeights,
        free: impl Iterator<Item = usize>,
        visits: impl Fn(usize) -> u32,
        ns: u32,
        lambda: f64,
        mut better: impl FnMut(f64) -> bool,
    ) -> Option<usize> {
        let opposite = (self.default_angle + 4) % 8;
        let ns = ns.max(1) as f64;
        let mut choice = None;
        for k in free {
            let count = self.chosen[k] + if k == opposite { self.np } else { 0 };
            self.weights[k] = lambda * count as f64 / ns + (1.0 - lambda) * self.weights[k];
            let score = match by {
                EantWeights::WeightsAlone => self.weights[k],
                // Visits first, the weight (below 1 + NP/Ns ≤ 3) to order equal counts.
                EantWeights::VisitsThenWeights => visits(k) as f64 * 4.0 + self.weights[k],
            };
            if better(score) {
                choice = Some(k);
            }
        }
        choice
    }
}

fn decide(params: Res<StrategyParams>, field: Res<Field>, memories: Res<Memories>, mut agents: Query<(Explorer, &mut Eant)>) {
    let params = &*params;
    let eight = Moves { eight: true, corner_cutting: params.corner_cutting };
    let rules = params.walk(field.map().width().max(field.map().height()));
    for (mut a, mut eant) in &mut agents {
        let Some(memory) = a.begin(&memories, params) else { continue };
        let window = a.window;
        if eant.np < params.eant_scatter_steps {
            let k = eant.default_angle;
            let AgentRng { rng, normal } = &mut *a.rng;
            // NP counts every step of the scatter phase.
            eant.np += 1;
            let k = if eight.can_move(window, k) {
                Some(k)
            } else {
                match params.eant_scatter {
                    // At an obstacle a random free step of the four (Alg 4 lines 8–10), then
                    // angle_p again.
                    EantScatter::DefaultAngle => random_open(window, Moves::FOUR, rng, |_| true),
                    EantScatter::Brownian => {
                        eant.walk.next(|h| window.orthogonal(h as usize).is_open(), normal, rng, rules).map(|h| 2 * h as usize)
                    }
                }
            };
            a.intent.0 = k.map(|k| a.pose.0 + NEIGHBOURS_8[k]);
            continue;
        }
        let mut best = None;
        // Free segments, teammates or not: see `ant::least_visited`.
        let free = eight.directions().filter(|&k| terrain_free(window.0[k]) && eight.corner_ok(k, |j| terrain_free(window.0[j])));
        let visits = |k: usize| memory.visits(a.believed.0 + NEIGHBOURS_8[k]);
        let rng = &mut a.rng.rng;
        if let Some(k) =
            eant.weigh(params.eant_weights, free, visits, a.steps.0, params.eant_lambda, |w| params.ties.offer(&mut best, w, rng))
        {
            eant.chosen[k] += 1;
            eant.np += 1;
            a.head(k, eight, params, |_| true);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::rng_from;
    use crate::strategy::TieBreak;

    /// eq 7.3–7.4 for an agent whose default angle is north (id 0), 20 steps into its run
    /// with NP = 20: of four equally visited free segments, the one opposite its default
    /// angle (south) weighs λ·NP/Ns = 0.7 and the others 0, so it goes any way but back —
    /// east, the first of the lightest scanning from east. Under `visits-then-weights`
    /// visits still come first: with only south unvisited, south is taken, though it weighs
    /// the most.
    #[test]
    fn the_segment_opposite_the_default_angle_weighs_np_more() {
        let mut eant = Eant::new(0);
        eant.np = 20;
        let mut rng = rng_from(1);
        let mut best = None;
        let by = EantWeights::VisitsThenWeights;
        let choice = eant.weigh(by, [0, 2, 4, 6].into_iter(), |_| 0, 20, 0.7, |w| TieBreak::ScanOrder.offer(&mut best, w, &mut rng));
        assert_eq!(eant.weights, [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.7, 0.0]);
        assert_eq!(choice, Some(0));
        let mut best = None;
        let visits = |k: usize| (k != 6) as u32;
        let choice = eant.weigh(by, [0, 2, 4, 6].into_iter(), visits, 20, 0.7, |w| TieBreak::ScanOrder.offer(&mut best, w, &mut rng));
        assert_eq!(choice, Some(6));
    }

    /// Alg 9 at its word (`weights-alone`): the minimum weight wins whatever the memory
    /// counts. East has been chosen once in 20 steps and visited nine times, south (opposite
    /// the default angle north) never visited; north has been chosen 5 times and west 3.
    /// Weights: E 0.7·1/20 = 0.035, N 0.175, W 0.105, S 0.7·20/20 = 0.7 — east is taken, the
    /// most visited; `visits-then-weights` takes south, the only unvisited.
    #[test]
    fn weights_alone_takes_the_lightest_segment_even_when_it_is_visited_more() {
        let visits = |k: usize| [9, 0, 3, 0, 2, 0, 0, 0][k];
        let choose = |by| {
            let mut eant = Eant::new(0);
            (eant.np, eant.chosen) = (20, [1, 0, 5, 0, 3, 0, 0, 0]);
            let (mut rng, mut best) = (rng_from(1), None);
            let choice = eant.weigh(by, [0, 2, 4, 6].into_iter(), visits, 20, 0.7, |w| TieBreak::ScanOrder.offer(&mut best, w, &mut rng));
            (choice, eant.weights)
        };
        let (choice, weights) = choose(EantWeights::WeightsAlone);
        assert_eq!(choice, Some(0));
        let expect = [0.035, 0.0, 0.175, 0.0, 0.105, 0.0, 0.7, 0.0];
        assert!(weights.iter().zip(expect).all(|(w, e)| (w - e).abs() < 1e-12), "{weights:?}");
        assert_eq!(choose(EantWeights::VisitsThenWeights).0, Some(6));
    }
}
