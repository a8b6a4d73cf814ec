//! EDAEA, the extended DAEA (§5.4, Alg 8, eq 5.3–5.9): DAEA made aware of its positional
//! uncertainty.
//!
//! - Its moves follow the transition model T (0.70 / 0.15 / 0.15, [`transition`]); the real
//!   motion is the run's slip model.
//! - After every move a Bayes filter over a window of belief points (24, 48 or 80 cells,
//!   [`belief`]) predicts where the move took it and corrects that by comparing what it
//!   senses with its memory; the most probable cell becomes its believed pose before the
//!   step's sensing is written to memory.
//! - Its visit counts Cr and unique cells Nr are fractional: each arrival adds to every cell
//!   of the window the belief that the agent stands there (§5.4).
//! - It keeps belief points T per cell, the largest transition probability with which it has
//!   reached the cell (§5.4.3).
//! - The dual-mode controller of eq 5.9 ([`controller`]) picks reward or information
//!   seeking, and falls back to DAEA's frontier mode when no short sequence reaches new
//!   ground. It is done when its memory is complete.

mod belief;
pub mod controller;
mod transition;

use bevy::prelude::*;

use crate::strategy::StrategyParams;

pub use belief::Belief;
pub use controller::{Choice, Situation};
pub use transition::Transition;

use super::daea::to_frontier;
use super::{Decider, Explorer};
use crate::agent::{Agent, AgentState, Arrived, BelievedPose, Window, direction_of};
use crate::field::{CellCode, Field, NEIGHBOURS_8, Pos};
use crate::memory::{Memories, MemorySlot, OCCUPIED, PathSearch};
use crate::performance::FrameValues;
use crate::schedule::{SenseSet, SimStep};
use crate::strategy::frontier::Frontier;

pub(super) fn plugin(app: &mut App) {
    app.add_systems(SimStep, (localise.in_set(SenseSet::Localise), decide.in_set(Decider::Edaea)));
}

/// EDAEA's mode of the latest decision.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum EdaeaMode {
    /// argmax V (eq 5.9, Λ ≤ n′).
    #[default]
    Reward,
    /// argmin EE (eq 5.9, otherwise).
    Information,
    /// DAEA's frontier mode.
    Frontier,
}

/// An EDAEA agent's belief, fractional counts, belief points and mode.
#[derive(Component, Debug, Clone, Default, PartialEq)]
pub struct Edaea {
    pub mode: EdaeaMode,
    pub belief: Belief,
    /// The believed pose after the previous localisation: the move since is dead reckoning's.
    last: Option<Pos>,
    /// Cr (§5.4).
    pub counts: FrameValues<f32>,
    /// T (§5.4.3).
    pub points: FrameValues<f32>,
    /// Nr, fractional.
    pub unique: f64,
    /// Steps on which the filter moved the believed pose.
    pub corrections: u32,
    /// Information-mode episodes begun, and those that reached new ground before the agent
    /// had to fall back to its frontier mode (§5.4.2's frontier reach).
    pub episodes: u32,
    pub reached: u32,
    /// Steps of the current information-mode episode.
    seeking: u32,
    /// The frontier mode's pursuit (DAEA's).
    pub frontier: Frontier,
    /// Another behaviour drives the agent for now (a TeSLiSMA chain member, or a Filler on
    /// its way): EDAEA localises it but does not decide.
    pub paused: bool,
}

impl Edaea {
    /// A fresh EDAEA state that waits for another behaviour to hand over (see `paused`).
    pub fn paused() -> Self {
        Self { paused: true, ..default() }
    }
}

/// What the filter reads and writes of an EDAEA agent.
type Localising =
    (&'static MemorySlot, &'static Window, &'static AgentState, &'static Arrived, &'static mut BelievedPose, &'static mut Edaea);

/// Before the step's sensing is memorised: the Bayes filter follows the move dead reckoning
/// recorded, corrects it by the window, and the agent books the arrival fractionally.
fn localise(field: Res<Field>, params: Res<StrategyParams>, mut memories: ResMut<Memories>, mut agents: Query<Localising, With<Agent>>) {
    let params = &*params;
    let t = Transition { side: params.transition_side };
    let (w, h) = (field.map().width(), field.map().height());
    for (slot, window, state, arrived, mut believed, mut e) in &mut agents {
        if !state.is_in_field() {
            continue;
        }
        let e = &mut *e;
        let memory = &memories.0[slot.0];
        e.counts.fit(w, h);
        e.points.fit(w, h);
        let moved = e.last.and_then(|last| direction_of(believed.0 - last).map(|k| (last, k)));
        match moved {
            Some((from, k)) if arrived.0 => {
                for (j, q) in t.outcomes(k, |j| memory.recorded_occupancy(from + NEIGHBOURS_8[j]) != OCCUPIED) {
                    if let Some(p) = e.points.get_mut(from + NEIGHBOURS_8[j]) {
                        *p = p.max(q as f32);
                    }
                }
                e.belief.predict(k, t, memory);
            }
            // Released, kidnapped or clamped at the frame: start again from the believed pose.
            _ if e.last != Some(believed.0) => e.belief = Belief::certain(params.edaea_radius(), believed.0),
            _ => {}
        }
        // The pose moves only when the window contradicts memory at the dead-reckoned pose
        // and another cell explains it better: in ambiguous open ground the belief spreads
        // by T, and a mode drifting there is no evidence.
        let contradicted = e.belief.observe(window, memory, params.edaea_mismatch) < 1.0;
        let best = e.belief.most_probable(params.edaea_radius());
        if contradicted && best != believed.0 && memory.contains(best) {
            // The arrival was recorded at the dead-reckoned cell; it belongs to the corrected one.
            if arrived.0 {
                let memory = &mut memories.0[slot.0];
                memory.unvisit(believed.0);
                memory.visit(best);
            }
            believed.0 = best;
            e.belief.recentre(best);
            e.corrections += 1;
        }
        e.last = Some(believed.0);
        if arrived.0 {
            let mut new = 0.0;
            for (p, b) in e.belief.cells() {
                if b > 0.0
                    && let Some(c) = e.counts.get_mut(p)
                {
                    new += b * (1.0 - *c as f64).max(0.0);
                    *c += b as f32;
                }
            }
            e.unique += new;
        }
    }
}

fn decide(params: Res<StrategyParams>, memories: Res<Memories>, mut search: Local<PathSearch>, mut agents: Query<(Explorer, &mut Edaea)>) {
    let params = &*params;
    let moves = params.moves();
    for (mut a, mut e) in &mut agents {
        if e.paused {
            continue;
        }
        let Some(memory) = a.begin(&memories, params) else { continue };
        // A local frame's border is a virtual wall (a TeSLiSMA Filler's, §6.2.3): the cells
        // beyond it are no moves. (A memory of the whole field leaves the window as sensed.)
        let here = a.believed.0;
        let framed = memory.frame() != memory.whole();
        let inside = |k: usize| !framed || memory.contains(here + NEIGHBOURS_8[k]);
        let window = Window(std::array::from_fn(|k| if inside(k) { a.window.0[k] } else { CellCode::OBSTACLE }));
        let situation = Situation {
            here,
            window: &window,
            memory,
            counts: &e.counts,
            points: &e.points,
            steps: a.steps.0 as f64,
            unique: e.unique,
            moves,
            transition: Transition { side: params.transition_side },
            effectiveness: params.effectiveness(),
            discount: params.discount,
            actions: params.edaea_actions,
            ties: params.ties,
        };
        // An information episode that has not reached new ground within the frontier
        // timeout gives way to the frontier mode until it does.
        let choice = match situation.choose(&mut a.rng.rng) {
            Choice::Information { .. } if e.seeking >= params.frontier_timeout => Choice::Frontier,
            c => c,
        };
        let before = e.mode;
        let here = a.believed.0;
        let k = match choice {
            Choice::Reward(k) => {
                e.reached += (before == EdaeaMode::Information) as u32;
                e.mode = EdaeaMode::Reward;
                e.seeking = 0;
                Some(k)
            }
            Choice::Information { first, revisit } => {
                e.episodes += (before != EdaeaMode::Information) as u32;
                e.mode = EdaeaMode::Information;
                e.seeking += 1;
                // §5.4.3: a revisited cell of least entropy is not to be revisited again.
                if revisit && let Some(p) = e.points.get_mut(here + NEIGHBOURS_8[first]) {
                    *p = controller::REVISITED_POINT;
                }
                Some(first)
            }
            Choice::Frontier => {
                e.mode = EdaeaMode::Frontier;
                match to_frontier(&mut a, memory, &mut search, params, &mut e.frontier) {
                    Some(k) => k,
                    None => {
                        a.done(params);
                        None
                    }
                }
            }
        };
        if let Some(k) = k {
            a.head(k, moves, params, inside);
        }
    }
}
