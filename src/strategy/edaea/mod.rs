//! EDAEA, the extended DAEA (§5.4, Alg 8, eq 5.3–5.9): DAEA made aware of its positional
//! uncertainty.
//!
//! - Its moves follow the transition model T (0.70 / 0.15 / 0.15, [`transition`]); the real
//!   motion is the run's slip model.
//! - After every move the belief over a window of belief points (24, 48 or 80 cells,
//!   [`belief`]) follows eq 5.5. Under the text's perfect sensing (`EdaeaObservation::Perfect`,
//!   l.1445, Alg 8 line 2: O = 1, b0 = 1) it restarts certain where the move began and is
//!   carried by T alone, Bel(s′) = T(s′, a, s) (§5.4.3), so the believed pose is dead
//!   reckoning's. Under `WindowAgainstMemory` it carries over and is
//!   corrected by comparing what the agent senses with its memory; the most probable cell
//!   becomes the believed pose before the step's sensing is written to memory.
//! - Its visit counts Cr and unique cells Nr are fractional: each arrival adds to every cell
//!   of the window the belief that the agent stands there (§5.4).
//! - It keeps belief points T per cell, the largest transition probability with which it has
//!   reached the cell (§5.4.3).
//! - The dual-mode controller of eq 5.9 ([`controller`]) picks reward or information
//!   seeking; its V is eq 5.9's discounted sum over an unbounded horizon, read from the
//!   distance to the nearest new ground beyond each landing ([`value`]). It falls back to
//!   DAEA's frontier mode when no short sequence reaches new ground (or, under
//!   `EdaeaFallback::Ant`, to ANT's least-visited step). It is done when its memory is
//!   complete — alone, every known free cell stood on (Ch 5's coverage, l.1338); as a
//!   TeSLiSMA Filler, by `filler-done` (by default every reachable cell of its frame sensed,
//!   [`Edaea::ends_when_known`]) — or, moving without slip, when its frontier mode has nothing left to reach
//!   but what it gave up (DAEA's end). A slipping agent never ends merely because what is
//!   left was given up; under `WindowAgainstMemory` its visits count once its belief confirmed
//!   them (`confirm_visit`).

mod belief;
pub mod controller;
mod transition;
pub mod value;

use bevy::prelude::*;

use crate::strategy::{EdaeaFallback, EdaeaHorizon, EdaeaObservation, StrategyParams};

pub use belief::Belief;
pub use controller::{Choice, Situation};
pub use transition::Transition;

use super::daea::to_frontier;
use super::{Decider, Explorer};
use crate::agent::{Agent, AgentState, Arrived, BelievedPose, Slip, Window, direction_of, terrain_free};
use crate::field::{CellCode, Field, NEIGHBOURS_8, Pos};
use crate::memory::{Memories, MemoryGrid, MemorySlot, OCCUPIED, PathSearch};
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
    /// The fallback: DAEA's frontier mode, or ANT's step (`EdaeaFallback`).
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
    /// The distances to new ground the unbounded V reads (`EdaeaHorizon::Unbounded`).
    horizon: value::Horizon,
    /// Another behaviour drives the agent for now (a TeSLiSMA chain member, or a Filler on
    /// its way): EDAEA localises it but does not decide.
    pub paused: bool,
    /// Its memory is complete once every cell it can reach is known, free or occupied, stood
    /// on or not (Alg 8 line 25, l.1616: "if ogm is completed"; `MemoryGrid::is_known`): set
    /// by the behaviour that hands over, a TeSLiSMA Filler under `filler-done=known`. A lone
    /// agent's memory is complete when it has stood on every known free cell (Ch 5 measures
    /// coverage as "all the free passable cells … visited at least once", l.1338; eq 4.1's
    /// "number of visited cells", l.1081).
    pub ends_when_known: bool,
}

impl Edaea {
    /// A fresh EDAEA state that waits for another behaviour to hand over (see `paused`).
    pub fn paused() -> Self {
        Self { paused: true, ..default() }
    }
}

/// What the filter reads and writes of an EDAEA agent.
type Localising =
    (&'static MemorySlot, &'static Window, &'static AgentState, &'static Arrived, &'static mut BelievedPose, &'static mut Edaea, Has<Slip>);

/// Before the step's sensing is memorised: the Bayes filter follows the move dead reckoning
/// recorded, corrects it by the window, and the agent books the arrival fractionally.
fn localise(field: Res<Field>, params: Res<StrategyParams>, mut memories: ResMut<Memories>, mut agents: Query<Localising, With<Agent>>) {
    let params = &*params;
    let t = Transition { side: params.transition_side };
    let perfect = params.edaea_observation == EdaeaObservation::Perfect;
    let (w, h) = (field.map().width(), field.map().height());
    for (slot, window, state, arrived, mut believed, mut e, slips) in &mut agents {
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
                // The text's perfect sensing (Alg 8 line 2: "O = 1; … b0 = 1" at every step):
                // eq 5.5 from a certain prior is the transition alone, Bel(s′) = T(s′, a, s)
                // (§5.4.3: "Bel(s_t) ≈ T(s′, a, s)").
                if perfect {
                    e.belief.restart(from);
                }
                e.belief.predict(k, t, memory);
            }
            // Released, kidnapped or clamped at the frame: start again from the believed pose.
            _ if e.last != Some(believed.0) => e.belief = Belief::certain(params.edaea_radius(), believed.0),
            _ => {}
        }
        // Under `WindowAgainstMemory` the pose moves only when the window
        // contradicts memory at the dead-reckoned pose and another cell explains it better:
        // in ambiguous open ground the belief spreads by T, and a mode drifting there is no
        // evidence. With O = 1 nothing contradicts: the pose is dead reckoning's.
        let contradicted = !perfect && e.belief.observe(window, memory, params.edaea_mismatch) < 1.0;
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
        if slips && arrived.0 && !e.paused && !perfect {
            confirm_visit(&mut memories.0[slot.0], believed.0, &e.belief, window, params);
        }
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

/// Confirmed visits (§5.4, Alg 8 line 25). The Record step books every arrival as a visit of
/// the cell dead reckoning names, and the filter above moves it only when the window
/// contradicts memory there; yet memory's visits are what the agent's done test reads ("ogm
/// is completed"). §5.4 says the agent no longer knows it stood on a cell: "Cr\[Nr ×
/// T(s′, a, s)\] … the number of visited a cell is no longer a whole number … multiplied by
/// the probability of robot visiting it", and §5.4.1's Bel(s′) is that probability after
/// the observation. So a slipping agent keeps the booked visit only when it is sure of it —
/// Bel(believed cell) ≥ `edaea_confirm` and what it senses there agrees with its memory
/// (O = 1, eq 5.5) — and takes it back otherwise: the cell stays unresolved, new ground to
/// its reward and frontier modes, and it comes back to stand on it when it knows where it
/// is. Its fractional Cr and Nr are kept as §5.4 defines them. An agent whose moves do not
/// slip knows its dead reckoning is exact and books every arrival, as before.
fn confirm_visit(memory: &mut MemoryGrid, at: Pos, belief: &Belief, window: &Window, params: &StrategyParams) {
    let sure = belief.at(at) >= params.edaea_confirm && belief.explains(at, window, memory, params.edaea_mismatch) == 1.0;
    if !sure {
        memory.unvisit(at);
    }
}

fn decide(
    params: Res<StrategyParams>,
    memories: Res<Memories>,
    mut search: Local<PathSearch>,
    mut agents: Query<(Explorer, &mut Edaea, Has<Slip>)>,
) {
    let params = &*params;
    let moves = params.moves();
    for (mut a, mut e, slips) in &mut agents {
        if e.paused {
            continue;
        }
        let Some(memory) = a.begin(&memories, params) else { continue };
        if e.ends_when_known && memory.is_known() {
            a.done(params);
            continue;
        }
        // A local frame's border is a virtual wall (a TeSLiSMA Filler's, §6.2.3): the cells
        // beyond it are no moves. (A memory of the whole field leaves the window as sensed.)
        // The wall keeps a Filler in, never out: one that believes itself beyond it — it
        // backed off out of its frame to give way, or its filter moved its belief there —
        // may take the steps that bring it nearer its frame, or it would stand there for good.
        let here = a.believed.0;
        let framed = memory.frame() != memory.whole();
        let gap = |p: Pos| (p - memory.clamp(p)).abs().max_element();
        let inside = |k: usize| !framed || gap(here + NEIGHBOURS_8[k]) < gap(here).max(1);
        let window = Window(std::array::from_fn(|k| if inside(k) { a.window.0[k] } else { CellCode::OBSTACLE }));
        let unbounded = params.edaea_horizon == EdaeaHorizon::Unbounded;
        let horizon = &mut e.horizon;
        let beyond: [Option<u32>; 8] = std::array::from_fn(|k| {
            (unbounded && moves.can_move(&window, k)).then(|| horizon.beyond(memory, moves, here + NEIGHBOURS_8[k])).flatten()
        });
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
            gate: params.edaea_reward_gate,
            sequence_end: params.edaea_sequence_end,
            beyond: unbounded.then_some(&beyond),
        };
        // Beyond its frame, with no teammate in sight, it first walks back in by the step
        // that takes it nearest (its memory's ways start from the frame's cell nearest to
        // it, and their first step taken from where it stands turns with every step).
        // Rubble between it and its frame ends its task: it walks home, as a Filler with its
        // frame done. Among teammates the traffic rules below lead it: heading straight
        // back in, it would meet head-on the teammates walking home it stepped out for.
        let backing = a.waiting.backoff > 0;
        let crowded = a.window.0.iter().any(|c| c.agent_id().is_some());
        if gap(here) > 0 && !crowded {
            let terrain = |d: usize| terrain_free(window.0[d]) && moves.corner_ok(d, |j| terrain_free(window.0[j]));
            match moves.directions().filter(|&d| terrain(d)).min_by_key(|&d| gap(here + NEIGHBOURS_8[d])) {
                Some(k) => _ = a.head(k, moves, params, |d| inside(d) || backing),
                None => a.done(params),
            }
            continue;
        }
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
                // The episode reached its frontier if it ends beside new ground (always so
                // when the reward mode asks for new ground, `EdaeaRewardGate`).
                e.reached += (before == EdaeaMode::Information && situation.beside_new()) as u32;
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
            Choice::Frontier if params.edaea_fallback == EdaeaFallback::Ant => {
                e.mode = EdaeaMode::Frontier;
                super::ant::least_visited(memory, here, &window, moves, params.ties, &mut a.rng.rng)
            }
            Choice::Frontier => {
                e.mode = EdaeaMode::Frontier;
                match to_frontier(&mut a, memory, &mut search, params, &mut e.frontier) {
                    Some(k) => k,
                    // Nothing left to resolve but what it gave up, its memory incomplete:
                    // a slipping agent cannot tell a target out of reach from one its
                    // drifted memory misplaces, so it tries them all again and meanwhile
                    // takes ANT's least-visited step (§5.4.4: "ANT algorithm can help this
                    // technique to deal with its positional uncertainty and complete its
                    // exploration").
                    None if slips => {
                        e.frontier.abandoned.clear();
                        super::ant::least_visited(memory, here, &window, moves, params.ties, &mut a.rng.rng)
                    }
                    None => {
                        a.done(params);
                        None
                    }
                }
            }
        };
        if let Some(k) = k {
            // The virtual wall yields to a teammate's right of way (§6.2.3 read with §5.6's
            // traffic rules): a Filler that must give way and has no open cell inside its
            // frame to step to steps out of it, and backs off as far as any agent would.
            let room_inside = moves.directions().any(|d| inside(d) && moves.can_move(a.window, d));
            a.head(k, moves, params, |d| inside(d) || backing || !room_inside);
        }
    }
}

/// The inspector's rows of an EDAEA agent (a TeSLiSMA Filler's too): its mode, its belief in
/// the pose it believes, its corrections and its fractional Nr (§5.4).
pub(crate) fn inspect(world: &World, agent: Entity) -> Vec<(&'static str, String)> {
    let (Some(x), Some(believed)) = (world.get::<Edaea>(agent), world.get::<BelievedPose>(agent)) else { return Vec::new() };
    vec![
        ("EDAEA mode", format!("{:?}", x.mode)),
        ("belief of pose", format!("{:.3}", x.belief.at(believed.0))),
        ("pose corrections", x.corrections.to_string()),
        ("fractional Nr", format!("{:.1}", x.unique)),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 7×7 room, all free and all sensed, with one booked visit of its middle.
    fn room() -> (MemoryGrid, Pos, Window) {
        let mut m = MemoryGrid::new(7, 7);
        let open = Window([CellCode::FREE; 8]);
        for y in 1..6 {
            for x in 1..6 {
                m.sense(Pos::new(x, y), &open);
            }
        }
        let at = Pos::new(3, 3);
        m.visit(at);
        (m, at, open)
    }

    #[test]
    fn a_visit_booked_under_a_spread_belief_is_taken_back_and_a_sure_one_kept() {
        let params = StrategyParams::default();
        let (mut m, at, open) = room();
        // Dead reckoning came north from (3, 2) in open ground: T spreads the belief to 0.70
        // on the intended cell and 0.15 on each side, and the window cannot tell them apart.
        let mut spread = Belief::certain(params.edaea_radius(), at - Pos::new(0, 1));
        spread.predict(2, Transition { side: params.transition_side }, &m);
        assert!((spread.at(at) - 0.70).abs() < 1e-12);
        confirm_visit(&mut m, at, &spread, &open, &params);
        assert_eq!(m.visits(at), 0, "unconfirmed: the cell is still to be stood on");
        assert!(m.is_unresolved(at));

        let (mut m, at, open) = room();
        confirm_visit(&mut m, at, &Belief::certain(params.edaea_radius(), at), &open, &params);
        assert_eq!(m.visits(at), 1, "a certain belief that the window agrees with confirms it");
    }

    #[test]
    fn a_certain_belief_the_window_contradicts_confirms_nothing() {
        let params = StrategyParams::default();
        let (mut m, at, mut z) = room();
        z.0[0] = CellCode::OBSTACLE; // east: memory knows it free
        confirm_visit(&mut m, at, &Belief::certain(params.edaea_radius(), at), &z, &params);
        assert_eq!(m.visits(at), 0);
    }
}
