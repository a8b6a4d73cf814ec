//! Fillers (§6.2.2–6.2.3, §6.2.6, Fig 6.7–6.11): a member that leaves the chain explores a
//! local M′×M′ frame with EDAEA, its release point at (x0, y0) = (6, 6) inside it and the
//! frame's border a virtual wall. When the frame is done it must have explored over half of
//! it, else it grows the frame by 10 cells in width and height and goes on. Then enclosed
//! unknown cells are filled automatically — as rubble when real walls seal them, with 0.75
//! behind a virtual wall — and it walks back to the mother, who merges its grid (eq 6.6)
//! and may send it in again toward a region her map leaves unexplored: it then travels
//! there through the map she loaded into its memory and fills a frame around it.

use bevy::prelude::*;

use crate::strategy::StrategyParams;

use super::{FillerDone, Role, Route, Teslisma, TeslismaParams};
use crate::agent::{AgentState, Battery};
use crate::field::{NEIGHBOURS_8, Pos};
use crate::memory::frame::grown;
use crate::memory::{Memories, MemoryGrid, MemorySlot, PathSearch};
use crate::strategy::Explorer;
use crate::strategy::edaea::Edaea;

/// Where a Filler is in its task.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Phase {
    /// Not a Filler (yet).
    #[default]
    None,
    /// Sent in again: on its way to this attractive cell of the mother's map.
    Travelling(Pos),
    /// Exploring its local frame with EDAEA.
    Filling,
    /// Following the walls of the areas its memory has sealed before it fills them (§6.2.3).
    Confirming,
    /// Its frame is done: back to the mother.
    Done,
}

/// A Filler's task.
#[derive(Component, Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct FillerState {
    pub phase: Phase,
    /// The merging point: where it left the chain or reached its target (§6.2.3).
    pub merging_point: Option<Pos>,
    /// Its local frame, first cell and the cell past the last.
    pub frame: Option<(Pos, Pos)>,
    /// Times the frame grew (§6.2.6).
    pub growths: u32,
    /// Cells filled automatically: sealed by real walls, and behind a virtual wall.
    pub filled: (usize, usize),
    /// It has followed the walls of its frame's sealed areas (§6.2.3).
    pub confirmed: bool,
    /// Cells of that walk left when it last got one nearer its end, and steps since.
    pub walk_left: usize,
    pub walk_stalled: u32,
    /// Steps it has travelled towards the target the mother sent it to.
    pub travelled: u32,
}

/// The cells a Filler still has to stand on to follow the walls of the areas its memory
/// has sealed (§6.2.3), in a fixed order.
#[derive(Component, Debug, Clone, Default, PartialEq, Eq)]
pub struct WallCheck(pub Vec<Pos>);

/// The M′×M′ frame with `at` at (x0, y0) inside it, moved into the field if it sticks out.
pub fn local_frame(at: Pos, params: &TeslismaParams, width: u32, height: u32) -> (Pos, Pos) {
    params.frame_shape().around(at, width, height)
}

/// The agent leaves the chain (or arrives where it was sent) and starts filling its frame.
pub(super) fn start(t: &mut Teslisma, filler: &mut FillerState, memory: &mut MemoryGrid, at: Pos, params: &TeslismaParams) {
    t.role = Role::Filler;
    t.ahead = None;
    let frame = local_frame(at, params, memory.width(), memory.height());
    *filler = FillerState { phase: Phase::Filling, merging_point: Some(at), frame: Some(frame), ..default() };
    memory.set_frame(Some(frame));
}

pub(super) fn act(
    params: Res<StrategyParams>,
    mut memories: ResMut<Memories>,
    mut search: Local<PathSearch>,
    mut agents: Query<(Explorer, &mut Teslisma, &mut FillerState, &mut Route, &mut WallCheck, &mut Edaea)>,
) {
    let params = &*params;
    let tp = &params.teslisma;
    for (mut a, mut t, mut filler, mut doors, mut check, mut e) in &mut agents {
        let filling = t.role == Role::Filler && filler.phase == Phase::Filling && a.is_active();
        e.paused = !filling;
        e.ends_when_known = tp.filler_done == FillerDone::Known;
        if t.role != Role::Filler || !a.is_active() {
            continue;
        }
        let memory = &mut memories.0[a.slot.0];
        let here = a.believed.0;
        match filler.phase {
            Phase::Travelling(target) => {
                a.intent.0 = None;
                // Door by door along the mother's route, then to the target.
                while doors.0.last().is_some_and(|&door| (door - here).abs().max_element() <= 1) {
                    doors.0.pop();
                }
                let goal = doors.0.last().copied().unwrap_or(target);
                let route = (here != goal).then(|| search.toward(memory, here, params.moves(), goal, false)).flatten();
                // A walk in longer than any way in — a drifted belief turning the way round
                // as it goes — is no way on: it starts where it is (as the walk home ends,
                // `pebble::walk_lost`).
                filler.travelled += 1;
                let lost = filler.travelled > 4 * (memory.width() + memory.height());
                match route {
                    Some(route) if route.length > 1 && !lost => {
                        // Blocked on its way in by teammates (walking home head-on in a
                        // one-cell corridor, none can give way), or giving way to them step
                        // after step: it turns back home too.
                        if a.head(route.first, params.moves(), params, |_| true) != Some(route.first) {
                            t.waited += 1;
                            if t.waited > 2 * params.patience {
                                t.waited = 0;
                                filler.phase = Phase::Done;
                                doors.0.clear();
                                *a.state = AgentState::Returning;
                            }
                        } else {
                            t.waited = 0;
                        }
                    }
                    // A door its memory has no way to: on to the next.
                    _ if goal != target => {
                        doors.0.pop();
                    }
                    // There, or next to it (it senses the target from here), or no way on.
                    _ => {
                        start(&mut t, &mut filler, memory, here, tp);
                        e.paused = false;
                    }
                }
            }
            Phase::Confirming => {
                // On along the wall: to the nearest cell of the walk not stood on yet. What it
                // senses there is in its memory; once the walk is done (or the rest of it out
                // of reach) EDAEA looks again, and explores whatever the walk opened.
                a.intent.0 = None;
                // A cell of the walk a teammate stands on is followed past (it may be a
                // Pebble resting there for good).
                let window = a.window;
                let taken = |p: Pos| NEIGHBOURS_8.iter().position(|&d| d == p - here).is_some_and(|k| window.0[k].agent_id().is_some());
                check.0.retain(|&p| p != here && !taken(p));
                // A walk that stands on no new cell of it for longer than any way across the
                // field leads nowhere (its way on keeps changing as it senses): it ends.
                if check.0.len() < filler.walk_left {
                    (filler.walk_left, filler.walk_stalled) = (check.0.len(), 0);
                } else {
                    filler.walk_stalled += 1;
                }
                if filler.walk_stalled > 4 * (memory.width() + memory.height()) {
                    check.0.clear();
                }
                let route = (!check.0.is_empty())
                    .then(|| {
                        let walk = &check.0;
                        let goal = |p: Pos| walk.binary_search_by_key(&(p.y, p.x), |q| (q.y, q.x)).is_ok();
                        search.nearest(memory, here, params.moves(), |p| memory.is_free(p), goal, None, &mut a.rng.rng)
                    })
                    .flatten();
                match route {
                    // Blocked by teammates for long, or giving way to them step after
                    // step, it leaves the rest of the walk.
                    Some(route) if route.length > 0 && t.waited <= 2 * params.patience => {
                        t.waited =
                            if a.head(route.first, params.moves(), params, |_| true) == Some(route.first) { 0 } else { t.waited + 1 };
                    }
                    _ => {
                        check.0.clear();
                        t.waited = 0;
                        filler.phase = Phase::Filling;
                        e.paused = false;
                    }
                }
            }
            Phase::None | Phase::Filling | Phase::Done => {}
        }
    }
}

/// After EDAEA has decided: a Filler it found done (its frame holds nothing more it can
/// reach) must have explored over half of the frame, else the frame grows and it goes on;
/// then enclosed cells are filled automatically and it walks home.
pub(super) fn finish(
    params: Res<StrategyParams>,
    mut memories: ResMut<Memories>,
    mut agents: Query<(&MemorySlot, &mut AgentState, &Teslisma, &mut FillerState, &mut WallCheck, Option<&Battery>)>,
) {
    let tp = &params.teslisma;
    for (slot, mut state, t, mut filler, mut check, battery) in &mut agents {
        // A spent battery, not a finished frame: it stands where it is.
        if battery.is_some_and(|b| b.0 == 0) {
            continue;
        }
        if t.role != Role::Filler || filler.phase != Phase::Filling || !matches!(*state, AgentState::Returning | AgentState::Finished) {
            continue;
        }
        let memory = &mut memories.0[slot.0];
        let (w, h) = (memory.width(), memory.height());
        if explored_share(memory) <= tp.explored_share && memory.frame() != memory.whole() {
            let frame = grown(memory.frame(), tp.frame_growth, w, h);
            memory.set_frame(Some(frame));
            filler.frame = Some(frame);
            filler.growths += 1;
            *state = AgentState::Active;
            continue;
        }
        if tp.confirm_sealed && !filler.confirmed {
            filler.confirmed = true;
            check.0 = memory.sealed_wall_walk();
            (filler.walk_left, filler.walk_stalled) = (check.0.len(), 0);
            if !check.0.is_empty() {
                filler.phase = Phase::Confirming;
                *state = AgentState::Active;
                continue;
            }
        }
        filler.filled = memory.fill_enclosed(tp.virtual_wall as f32);
        memory.set_frame(None);
        filler.phase = Phase::Done;
        *state = if params.return_home { AgentState::Returning } else { AgentState::Finished };
    }
}

/// The share of the frame's cells the agent has sensed (automatic filling excluded, §6.2.6).
fn explored_share(memory: &MemoryGrid) -> f64 {
    let (lo, end) = memory.frame();
    let cells = ((end - lo).x * (end - lo).y) as f64;
    memory.frame_cells().filter(|&p| !memory.is_unknown(p)).count() as f64 / cells
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_local_frame_puts_the_release_point_at_six_six_and_stays_in_the_field() {
        let p = TeslismaParams::default();
        assert_eq!(local_frame(Pos::new(20, 10), &p, 100, 100), (Pos::new(14, 4), Pos::new(47, 37)));
        // Near the entrance the frame is moved in; in a small field it is the field.
        assert_eq!(local_frame(Pos::new(0, 0), &p, 100, 100), (Pos::new(0, 0), Pos::new(33, 33)));
        assert_eq!(local_frame(Pos::new(45, 45), &p, 50, 50), (Pos::new(17, 17), Pos::new(50, 50)));
        assert_eq!(local_frame(Pos::new(5, 5), &p, 20, 30), (Pos::new(0, 0), Pos::new(20, 30)));
        assert_eq!(grown((Pos::new(14, 4), Pos::new(47, 37)), 10, 100, 100), (Pos::new(9, 0), Pos::new(52, 43)));
    }
}
