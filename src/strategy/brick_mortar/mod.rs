//! Brick & Mortar (§5.3, Alg 7; Ferranti, Trigoni & Levene 2007) and its hybrid with ANT
//! (§2.3.1, §5.4.4; Ferranti et al. 2008).
//!
//! Cells of the agent's memory are unexplored, explored (stood on, still needed as a
//! corridor) or visited — a virtual wall, as good as rubble. Each step the agent
//! 1. marks its current cell visited by the marking rule of [`BmMarking`] ([`marking`]), and
//! 2. moves to an unexplored neighbour, preferring the one with most walls and visited cells
//!    around it; with none it goes on by [`BmLoopDetection`]: to an explored neighbour,
//!    closing the loops its tags show it ([`tags`], the paper's), or by a shortest walk
//!    through explored cells of its memory to the nearest unexplored one (SPEC §6's
//!    stand-in).
//!
//! With nowhere left to go it is done. The hybrid walks by ANT counting (ignoring its virtual
//! walls) instead, for as long as its memory is incomplete — the way out when wrongly laid
//! walls trap it; by [`HybridFallback`] it also does so at once when walled in on every side,
//! and looks for B&M's way on again every step, or only every 16 steps.

mod marking;
mod tags;

use bevy::prelude::*;

use crate::strategy::{BmLoopDetection, BmMarking, HybridFallback, StrategyParams};

use super::ant::least_visited;
use super::{Decider, Explorer};
use crate::agent::{Moves, Window};
use crate::field::{NEIGHBOURS_4, NEIGHBOURS_8, Pos};
use crate::memory::{Marks, Memories, MemoryGrid, PathSearch};
use crate::rng::SimRng;
use crate::schedule::SimStep;

pub use marking::{can_brick, two_walls};
pub use tags::Loops;

pub(super) fn plugin(app: &mut App) {
    app.add_systems(SimStep, decide.in_set(Decider::BrickMortar));
}

/// A Brick & Mortar agent; `hybrid` adds the ANT fallback.
#[derive(Component, Debug, Clone, Default, PartialEq, Eq)]
pub struct BrickMortar {
    pub hybrid: bool,
    /// The hybrid is walking by ANT counting.
    pub trapped: bool,
    /// Its tags, under [`BmLoopDetection::Tags`].
    pub loops: Loops,
}

/// How often a hybrid that fell back once B&M was done looks for a way back to unexplored
/// cells (steps; [`HybridFallback::WhenDone`]).
const RETRY: u32 = 16;

/// How walled-in an unexplored cell is: its 4-neighbours that are rubble or virtual walls,
/// counting the agent's own cell if it is being bricked now.
fn walls_around(memory: &MemoryGrid, cell: Pos, bricked: Option<Pos>) -> u32 {
    NEIGHBOURS_4.iter().filter(|&&d| Some(cell + d) == bricked || !memory.is_accessible(cell + d)).count() as u32
}

fn decide(
    params: Res<StrategyParams>,
    memories: Res<Memories>,
    mut search: Local<PathSearch>,
    mut agents: Query<(Explorer, &mut Marks, &mut BrickMortar)>,
) {
    let params = &*params;
    let by_tags = params.bm_loop_detection == BmLoopDetection::Tags;
    let connectivity = params.bm_marking == BmMarking::Connectivity;
    let when_trapped = params.hybrid_fallback == HybridFallback::WhenTrapped;
    for (mut a, mut marks, mut bm) in &mut agents {
        if !a.is_active() {
            continue;
        }
        a.intent.0 = None;
        let (here, window) = (a.believed.0, a.window);
        let memory = &memories.0[a.slot.0];
        let bm = &mut *bm;
        // The loop phases first: closing a loop decides the step.
        let (entered, closing) = if by_tags {
            let entered = bm.loops.arrive(memory, here);
            (entered, bm.loops.advance(memory, here, entered))
        } else {
            (None, tags::Closing::default())
        };
        let marking_on = !by_tags || (bm.loops.is_regular() && !closing.brick);
        // 1. Marking by the connectivity rule, before navigation scores the cells around.
        let mut bricked = (connectivity && marking_on && !memory.is_wall(here) && can_brick(memory, here)).then_some(here);
        if closing.brick {
            bricked = Some(here);
        }
        marks.wall = bricked;
        // A hybrid walled in on every side takes ANT's step at once (§2.3.1, §5.4.4).
        let walled_in = NEIGHBOURS_4.iter().all(|&d| !memory.is_accessible(here + d));
        let ant_now = bm.hybrid && when_trapped && walled_in && !memory.is_complete();
        // 2. Navigation: an unexplored neighbour, the most walled-in first.
        let unexplored_next = |k: usize| {
            let c = here + NEIGHBOURS_8[k];
            window.0[k].is_open() && memory.is_accessible(c) && memory.visits(c) == 0
        };
        let mut route = closing.next;
        if route.is_none() && !ant_now {
            let mut best = None;
            let mut pick = None;
            for k in Moves::FOUR.directions().filter(|&k| unexplored_next(k)) {
                let score = -(walls_around(memory, here + NEIGHBOURS_8[k], bricked) as f64);
                if params.ties.offer(&mut best, score, &mut a.rng.rng) {
                    pick = Some(k);
                }
            }
            // A hybrid that fell back once B&M was done looks again only every `RETRY` steps
            // (a memory search would find nothing most steps and costs the whole explored
            // area); an unexplored neighbour frees it at once.
            let search_now = when_trapped || !bm.trapped || a.steps.0.is_multiple_of(RETRY);
            route = if by_tags {
                pick.or_else(|| search_now.then(|| explored_step(memory, here, window, entered, bricked, params, &mut a.rng.rng)).flatten())
            } else {
                let explored = |p: Pos| memory.is_accessible(p) && memory.visits(p) > 0;
                let (search, rng) = (&mut *search, &mut a.rng.rng);
                // An agent that gave way onto one of its virtual walls may stand in a walled
                // pocket: it may then cross walls to get back to what is left.
                pick.or_else(|| search_now.then(|| walk(search, memory, here, explored, rng)).flatten()).or_else(|| {
                    let on_wall = !memory.is_accessible(here);
                    (on_wall && search_now).then(|| walk(search, memory, here, |p| memory.is_free(p), rng)).flatten()
                })
            };
        }
        let (k, moves, trapped) = if let Some(k) = route {
            (k, Moves::FOUR, false)
        } else if bm.hybrid && !memory.is_complete() {
            let moves = params.moves();
            match least_visited(memory, here, window, moves, params.ties, &mut a.rng.rng) {
                Some(k) => (k, moves, true),
                None => continue,
            }
        } else {
            a.done(params);
            continue;
        };
        // 1'. Marking by Alg 7, which reads the chosen move; a cell left explored may show
        // a loop.
        if !connectivity && marking_on && !trapped && !memory.is_wall(here) && two_walls(memory, here, k) {
            bricked = Some(here);
        }
        if by_tags && marking_on && !trapped && bricked.is_none() {
            bm.loops.detect(here, entered);
        }
        marks.wall = bricked;
        bm.trapped = trapped;
        // An unexplored target a teammate stands on is left to it: this agent records it as
        // explored and plans anew. Waiting for it deadlocks dead ends — the teammate inside
        // wants out through this agent, which wants in.
        let next = here + NEIGHBOURS_8[k];
        if !trapped && window.0[k].agent_id().is_some() && memory.visits(next) == 0 {
            marks.ceded = Some(next);
            continue;
        }
        a.head(k, moves, params, |_| true);
    }
}

/// The paper's step with no unexplored neighbour: onto an explored accessible neighbour,
/// not straight back the way it came unless nothing else is open, the most walled-in first
/// (Ferranti, Trigoni & Levene 2007, navigation).
fn explored_step(
    memory: &MemoryGrid,
    here: Pos,
    window: &Window,
    entered: Option<usize>,
    bricked: Option<Pos>,
    params: &StrategyParams,
    rng: &mut SimRng,
) -> Option<usize> {
    let back = entered.map(|e| (e + 4) % 8);
    let mut best = None;
    let mut pick = None;
    for k in Moves::FOUR.directions() {
        let c = here + NEIGHBOURS_8[k];
        if !(window.0[k].is_open() || window.0[k].agent_id().is_some()) || !memory.is_accessible(c) {
            continue;
        }
        let score = if Some(k) == back { 100.0 } else { 0.0 } - walls_around(memory, c, bricked) as f64;
        if params.ties.offer(&mut best, score, rng) {
            pick = Some(k);
        }
    }
    pick
}

/// The first move of a shortest path through the cells `through` allows to the nearest
/// unexplored cell of `memory`.
fn walk(search: &mut PathSearch, memory: &MemoryGrid, here: Pos, through: impl Fn(Pos) -> bool, rng: &mut SimRng) -> Option<usize> {
    let unexplored = |p: Pos| memory.is_accessible(p) && memory.visits(p) == 0;
    search.nearest(memory, here, Moves::FOUR, through, unexplored, None, rng).map(|r| r.first)
}
