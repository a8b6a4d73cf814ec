//! Brick & Mortar (§5.3, Alg 7; Ferranti, Trigoni & Levene 2007) and its hybrid with ANT
//! (§2.3.1, §5.4.4; Ferranti et al. 2008).
//!
//! Cells of the agent's memory are unexplored, explored (stood on, still needed as a
//! corridor) or visited — a virtual wall, as good as rubble. Each step the agent
//! 1. marks its current cell visited unless that would disconnect the accessible cells
//!    around it (the rule Alg 7 applies wall by wall), and
//! 2. moves to an unexplored neighbour, preferring the one with most walls and visited cells
//!    around it; with none it walks through explored cells of its memory to the nearest
//!    unexplored one (SPEC §6: our stand-in for Ferranti's tag-based loop detection).
//!
//! With no unexplored cell reachable in memory it is done. The hybrid then falls back to ANT
//! counting (ignoring its virtual walls) for as long as its memory is incomplete — the way out
//! when wrongly laid walls trap it.

use bevy::prelude::*;

use crate::strategy::StrategyParams;

use super::ant::least_visited;
use super::{Decider, Explorer};
use crate::agent::Moves;
use crate::field::{NEIGHBOURS_4, NEIGHBOURS_8, Pos};
use crate::memory::{Marks, Memories, MemoryGrid, PathSearch};
use crate::rng::SimRng;
use crate::schedule::SimStep;

pub(super) fn plugin(app: &mut App) {
    app.add_systems(SimStep, decide.in_set(Decider::BrickMortar));
}

/// A Brick & Mortar agent; `hybrid` adds the ANT fallback.
#[derive(Component, Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct BrickMortar {
    pub hybrid: bool,
    /// The hybrid is walking by ANT counting.
    pub trapped: bool,
}

/// How often a trapped hybrid looks for a way back to unexplored cells (steps).
const RETRY: u32 = 16;

/// The marking rule: `at` may become a virtual wall if the accessible cells of its 8-ring
/// that touch it (its 4-neighbours) stay connected through the ring without it — i.e. at
/// most one run of consecutive accessible ring cells contains a 4-neighbour.
pub fn can_brick(memory: &MemoryGrid, at: Pos) -> bool {
    // Every agent-step asks this: the ring is read as one byte and the rule looked up.
    BRICKABLE[memory.accessible_around(at) as usize]
}

/// [`can_brick`]'s answer for each ring: bit k set when the cell in direction k (an index
/// into [`NEIGHBOURS_8`]) is accessible.
const BRICKABLE: [bool; 256] = {
    let mut table = [false; 256];
    let mut ring = 0;
    while ring < 256 {
        table[ring] = brickable(ring as u8);
        ring += 1;
    }
    table
};

/// The rule of [`can_brick`] for one ring (see [`BRICKABLE`]).
const fn brickable(ring: u8) -> bool {
    const fn open(ring: u8, k: usize) -> bool {
        ring & (1 << k) != 0
    }
    let mut start = 0;
    while start < 8 && open(ring, start) {
        start += 1;
    }
    if start == 8 {
        return true;
    }
    let (mut runs_touching, mut in_run, mut touches) = (0, false, false);
    let mut i = 1;
    while i <= 8 {
        let k = (start + i) % 8;
        if open(ring, k) {
            in_run = true;
            touches |= k % 2 == 0;
        } else if in_run {
            runs_touching += touches as u32;
            in_run = false;
            touches = false;
        }
        i += 1;
    }
    runs_touching <= 1
}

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
    for (mut a, mut marks, mut bm) in &mut agents {
        if !a.is_active() {
            continue;
        }
        a.intent.0 = None;
        let (here, window) = (a.believed.0, a.window);
        let memory = &memories.0[a.slot.0];
        // 1. Marking.
        let bricked = (!memory.is_wall(here) && can_brick(memory, here)).then_some(here);
        marks.wall = bricked;
        // 2. Navigation: an unexplored neighbour, the most walled-in first.
        let unexplored_next = |k: usize| {
            let c = here + NEIGHBOURS_8[k];
            window.0[k].is_open() && memory.is_accessible(c) && memory.visits(c) == 0
        };
        let mut best = None;
        let mut pick = None;
        for k in Moves::FOUR.directions().filter(|&k| unexplored_next(k)) {
            let score = -(walls_around(memory, here + NEIGHBOURS_8[k], bricked) as f64);
            if params.ties.offer(&mut best, score, &mut a.rng.rng) {
                pick = Some(k);
            }
        }
        let explored = |p: Pos| memory.is_accessible(p) && memory.visits(p) > 0;
        let (search, rng) = (&mut *search, &mut a.rng.rng);
        // An agent that gave way onto one of its virtual walls may stand in a walled pocket:
        // it may then cross walls to get back to what is left. A trapped hybrid searches its
        // memory again only every `RETRY` steps (the search would find nothing most steps
        // and costs the whole explored area); an unexplored neighbour frees it at once.
        let search_now = !bm.trapped || a.steps.0.is_multiple_of(RETRY);
        let route = pick.or_else(|| search_now.then(|| walk(search, memory, here, explored, rng)).flatten()).or_else(|| {
            let on_wall = !memory.is_accessible(here);
            (on_wall && search_now).then(|| walk(search, memory, here, |p| memory.is_free(p), rng)).flatten()
        });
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

/// The first move of a shortest path through the cells `through` allows to the nearest
/// unexplored cell of `memory`.
fn walk(search: &mut PathSearch, memory: &MemoryGrid, here: Pos, through: impl Fn(Pos) -> bool, rng: &mut SimRng) -> Option<usize> {
    let unexplored = |p: Pos| memory.is_accessible(p) && memory.visits(p) == 0;
    search.nearest(memory, here, Moves::FOUR, through, unexplored, None, rng).map(|r| r.first)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::agent::Window;
    use crate::field::CellCode;

    /// A memory of a 3×3 frame sensed from its centre, with `rows` (north first; `.` free,
    /// `#` rubble) as the window showed it.
    fn sensed(rows: [&str; 3]) -> MemoryGrid {
        let mut m = MemoryGrid::new(3, 3);
        let at = Pos::new(1, 1);
        let window = Window(std::array::from_fn(|k| {
            let p = at + NEIGHBOURS_8[k];
            let c = rows[2 - p.y as usize].as_bytes()[p.x as usize];
            if c == b'.' { CellCode::FREE } else { CellCode::OBSTACLE }
        }));
        m.sense(at, &window);
        m
    }

    #[test]
    fn a_cell_is_bricked_only_if_its_open_neighbours_stay_connected() {
        let centre = Pos::new(1, 1);
        // A corridor's middle joins west and east: never bricked.
        assert!(!can_brick(&sensed(["###", "...", "###"]), centre));
        // A dead end: bricked.
        assert!(can_brick(&sensed(["###", "#..", "###"]), centre));
        // A corner whose two open sides also meet through the diagonal: bricked; without
        // the diagonal they meet only through this cell: kept.
        assert!(can_brick(&sensed(["#..", "#..", "###"]), centre));
        assert!(!can_brick(&sensed(["#.#", "#..", "###"]), centre));
        assert!(can_brick(&sensed([".#.", "...", "..."]), centre), "E-SE-S-SW-W-NW-N stays one run");
        assert!(!can_brick(&sensed(["#.#", "...", "#.#"]), centre), "a crossing");
        // A virtual wall counts as a wall.
        let mut m = sensed(["###", "...", "###"]);
        m.brick(Pos::new(0, 1));
        assert!(can_brick(&m, centre));
    }
}
