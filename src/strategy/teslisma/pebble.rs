//! Pebble tracking and kidnap recovery (§5.7, §6.3.2, Fig 6.16).
//!
//! Every Peb_steps (eq 6.7) the chain's Tail stays behind next to the wall as a Pebble
//! (white LED), until pna = `pebbles` · tna of the team are (§6.3.2: 20 %; see `chain`). A kidnapped agent — its
//! last records lost, its belief thrown back (`crate::memory::Kidnap`) — leaves its task,
//! follows the wall, and re-localises as soon as a Pebble or a teammate is in its window:
//! its belief becomes the helper's belief plus the offset it sees between them (both come
//! from the same start point, §6.3.2). The recovery time is the steps until its belief is
//! its pose again.

use bevy::prelude::*;

use crate::strategy::StrategyParams;

use super::wall::{WallFollower, WallStep};
use super::{Role, Teslisma};
use crate::agent::{Agent, AgentState, Battery, BelievedPose, Intent, Pose, Window, terrain_free};
use crate::field::{Field, NEIGHBOURS_8, Pos};
use crate::memory::KidnapLog;
use crate::strategy::edaea::Edaea;

/// A cell where an agent may rest as a Pebble: next to a wall (an orthogonal neighbour is
/// rubble or the border) and blocking no way — the open cells of its ring that it could
/// step to form a single run, so that they stay joined without it.
pub fn can_rest(window: &Window) -> bool {
    let open: [bool; 8] = std::array::from_fn(|k| terrain_free(window.0[k]));
    // A diagonal cell between two closed orthogonal ones is no neighbour (no corner cutting).
    let open: [bool; 8] = std::array::from_fn(|k| open[k] && (k % 2 == 0 || open[(k + 1) % 8] || open[(k + 7) % 8]));
    let runs = (0..8).filter(|&k| open[k] && !open[(k + 7) % 8]).count();
    let walled = (0..4).any(|d| !terrain_free(window.0[2 * d]));
    walled && runs == 1
}

/// The kidnapped agent: re-localised by a Pebble or teammate in sight, else it follows the
/// wall (Pebbles count as wall, so it walks up to them) with EDAEA paused.
pub(super) fn relocalise(
    log: Res<KidnapLog>,
    mut agents: Query<(&Agent, &Pose, &mut BelievedPose, &Window, &AgentState, &mut Intent, &mut Teslisma, &mut Edaea)>,
) {
    let Some(id) = log.agent.filter(|&id| log.lost(id)) else { return };
    let mates: Vec<(u16, Pos, Pos, Role)> =
        agents.iter().filter(|m| m.4.is_in_field()).map(|(a, pose, believed, _, _, _, t, _)| (a.id, pose.0, believed.0, t.role)).collect();
    for (agent, pose, mut believed, window, state, mut intent, mut t, mut e) in &mut agents {
        if agent.id != id || *state != AgentState::Active {
            continue;
        }
        let helper = window
            .0
            .iter()
            .filter_map(|c| c.agent_id())
            .filter_map(|m| mates.iter().find(|x| x.0 == m))
            .min_by_key(|x| (x.3 != Role::Pebble, x.0));
        if let Some(&(_, at, their_belief, _)) = helper {
            believed.0 = their_belief + (pose.0 - at);
            continue;
        }
        e.paused = true;
        let pebble = |m: u16| mates.iter().any(|x| x.0 == m && x.3 == Role::Pebble);
        intent.0 = wall_step(&mut t.wall, pose.0, window, pebble);
    }
}

/// An agent that finds no way home in its memory — a kidnap's or an odometry error's
/// phantom rubble across its path, or a belief EDAEA's filter drifted (§5.7) — does not stop
/// where it stands, where in a one-cell corridor it would block the team for good: it
/// follows the wall, sensing as it goes, and looks for a way home again next step; for at
/// most 4·(W + H) steps. With `relocalise_lost` it is lost as a kidnapped agent is (§6.3.2):
/// a Pebble or a teammate that is not lost itself in its window gives it that helper's
/// belief plus the offset it sees, and it looks for its way home from there. With
/// `give_way`, a teammate in its window is one it may be blocking: it steps away from it
/// (whatever its memory says of the cell, its window shows it open), and never gives up
/// while one is in sight — it keeps sensing where it rests, so a teammate that comes up to
/// it later is seen too, and a lost agent never seals a corridor — unless its walk home has
/// outlasted the bound twice (`Teslisma::gave_up`).
pub(super) fn walk_lost(
    params: Res<StrategyParams>,
    field: Res<Field>,
    mut agents: Query<(&Agent, &Pose, &mut BelievedPose, &mut Window, &mut AgentState, &mut Intent, &mut Teslisma, Option<&Battery>)>,
) {
    if !params.return_home {
        return;
    }
    let (w, h) = (field.map().width(), field.map().height());
    let tp = &params.teslisma;
    // Helpers by id: where they are and believe they are. Lost ones (no way home, this step)
    // and those off the grid help nobody; a Pebble (never kidnapped, never lost: it does not
    // move) always does.
    let helpers: Vec<(u16, Pos, Pos, bool)> = agents
        .iter()
        .filter(|m| m.4.is_in_field() || m.6.role == Role::Pebble)
        .map(|(a, pose, believed, _, _, _, t, _)| (a.id, pose.0, believed.0, t.role == Role::Pebble))
        .collect();
    let pebble = |id: u16| helpers.iter().any(|h| h.0 == id && h.3);
    let cap = 4 * (w + h);
    for (_, pose, mut believed, mut window, mut state, mut intent, mut t, battery) in &mut agents {
        // A spent battery stops it for good.
        if battery.is_some_and(|b| b.0 == 0) {
            continue;
        }
        match *state {
            // A walk home through memory longer than any way home — a belief the filter
            // keeps moving between two places, each with its own way home — is no way home:
            // it rests (and gives way, and re-localises) as a lost agent does. A second such
            // walk, lost in between and never re-localised, ends it for good: two groups
            // of teammates head-on in a one-cell corridor, each group with its own way home
            // in its memories, give way to each other for ever (Tables 6.3–6.4, field 1,
            // run 9 of TeSLiSMA-24 under `filler-done=known`, until the cap).
            AgentState::Returning if tp.relocalise_lost => {
                t.homing += 1;
                if t.homing > cap {
                    t.homing = 0;
                    t.gave_up = t.lost_steps >= cap;
                    t.lost_steps = t.lost_steps.max(cap);
                    *state = AgentState::Finished;
                    intent.0 = None;
                }
                continue;
            }
            AgentState::Finished => {}
            _ => {
                t.homing = 0;
                continue;
            }
        }
        // Walked up to the mother: she takes it in, whatever it believes.
        if pose.0 == field.map().entrance() {
            *state = AgentState::Returning;
            continue;
        }
        if tp.give_way || tp.relocalise_lost {
            // A robot at rest still senses (the step's sensing passed it by).
            window.0 = field.window(pose.0);
        }
        // A Pebble is no teammate to give way to (it stays), and a wall to walk along.
        let blocking = tp.give_way && window.0.iter().any(|c| c.agent_id().is_some_and(|id| !pebble(id)));
        if tp.relocalise_lost {
            let helper =
                window.0.iter().filter_map(|c| c.agent_id()).filter_map(|m| helpers.iter().find(|x| x.0 == m)).min_by_key(|x| (!x.3, x.0));
            if let Some(&(_, at, their_belief, _)) = helper
                && believed.0 != their_belief + (pose.0 - at)
            {
                believed.0 = their_belief + (pose.0 - at);
                (t.homing, t.gave_up) = (0, false);
                *state = AgentState::Returning;
                intent.0 = None;
                continue;
            }
        }
        if t.gave_up || (t.lost_steps >= cap && !blocking) {
            t.aside_from = None;
            continue;
        }
        t.lost_steps = t.lost_steps.saturating_add(1);
        *state = AgentState::Returning;
        intent.0 = if blocking {
            let back = t.aside_from.filter(|&p| p != pose.0);
            t.aside_from = Some(pose.0);
            step_aside(pose.0, &window, back)
        } else {
            t.aside_from = None;
            wall_step(&mut t.wall, pose.0, &window, pebble)
        };
    }
}

/// The open cell of the window farthest from the teammates in it (the first such, counter-
/// clockwise from east), if it takes the agent no nearer to them than it is: at a corridor's
/// mouth a step to the side clears the cell a teammate comes out by. Never `back` to the
/// cell it stepped aside from: in a pocket of two cells beside a teammate that wants them
/// both, stepping between them for good would keep the teammate from either.
fn step_aside(at: Pos, window: &Window, back: Option<Pos>) -> Option<Pos> {
    let mates: Vec<Pos> = (0..8).filter(|&k| window.0[k].agent_id().is_some()).map(|k| at + NEIGHBOURS_8[k]).collect();
    let distance = |p: Pos| mates.iter().map(|&m| (m - p).abs().max_element()).sum::<i32>();
    let moves = crate::agent::Moves { eight: true, corner_cutting: false };
    (0..8)
        .filter(|&k| moves.can_move(window, k))
        .map(|k| at + NEIGHBOURS_8[k])
        .filter(|&p| distance(p) >= distance(at) && Some(p) != back)
        .max_by_key(|&p| (distance(p), std::cmp::Reverse(NEIGHBOURS_8.iter().position(|&d| d == p - at))))
}

/// The next cell along the wall (Alg 18), the follower turned as it goes; none if enclosed.
fn wall_step(wall: &mut WallFollower, at: Pos, window: &Window, avoid: impl Fn(u16) -> bool + Copy) -> Option<Pos> {
    match wall.next(window, avoid) {
        (WallStep::Move(k), f) => {
            *wall = f;
            Some(at + NEIGHBOURS_8[k])
        }
        (WallStep::Enclosed, _) => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::CellCode;

    fn ring(open: [bool; 8]) -> Window {
        Window(open.map(|o| if o { CellCode::FREE } else { CellCode::OBSTACLE }))
    }

    #[test]
    fn a_lost_agent_gives_way_along_a_corridor_and_sideways_at_its_mouth() {
        // In a one-cell corridor (E, W open) with a teammate to the east: back west.
        let mut w = ring([true, false, false, false, true, false, false, false]);
        w.0[0] = CellCode::agent(3);
        assert_eq!(step_aside(Pos::ZERO, &w, None), Some(Pos::new(-1, 0)));
        // At a corridor's mouth (the teammate comes up from the south, the room's row E–W
        // open, north closed): no cell is farther from it, a step to the side clears its way.
        let mut w = ring([true, false, false, false, true, false, true, false]);
        w.0[6] = CellCode::agent(3);
        assert_eq!(step_aside(Pos::ZERO, &w, None), Some(Pos::new(1, 0)));
        // Boxed in with it: nowhere to go.
        let mut w = ring([false, false, false, false, false, false, true, false]);
        w.0[6] = CellCode::agent(3);
        assert_eq!(step_aside(Pos::ZERO, &w, None), None);
    }

    #[test]
    fn a_pebble_rests_against_a_wall_and_never_in_a_corridor() {
        // Against a straight wall (S, SW, SE closed): one run of five open cells.
        assert!(can_rest(&ring([true, true, true, true, true, false, false, false])));
        // In a one-cell corridor (E and W open, the rest closed): two runs, it would block.
        assert!(!can_rest(&ring([true, false, false, false, true, false, false, false])));
        // In the open, with no wall beside it: no.
        assert!(!can_rest(&ring([true; 8])));
        // A dead end (only E open) is a single run against walls: it blocks nobody.
        assert!(can_rest(&ring([true, false, false, false, false, false, false, false])));
        // A diagonal opening between closed orthogonals is no way out: still one run.
        assert!(can_rest(&ring([true, false, false, true, false, false, false, false])));
    }
}
