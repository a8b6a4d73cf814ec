//! moveForwardNextToWall (App E, Alg 18): follow the wall on one side, turning at corners.
//!
//! Alg 18 starts on the west wall (else the south one) and keeps the followed wall on the
//! agent's left as it goes: a wall ahead turns it right (line 14–16, "followedWall =
//! north"), a wall that falls away turns it left around the wall's end (line 19–21). Alg 18
//! takes that turn as one diagonal step (`moveNorthWest`, line 20; lines 30, 40, 50 alike),
//! which passes the corner of the wall's end; it never squeezes between two closed cells.
//! The reading `WallMoves::Four` walks in the 4-neighbourhood instead (the diagonal becomes
//! a step and a turn; docs/interpretations.md). Its `counter > 3` (four turns without a
//! move) is an enclosed agent: the Head fills there (`chain::head`). Teammates are not walls — the agent waits for them —
//! except those it has been told to treat as obstacles (the Idle Head of Fig 6.4, Pebbles).

use serde::{Deserialize, Serialize};

use crate::agent::{Window, terrain_free};
use crate::field::Seen;

/// How the wall follower moves (Alg 18; a reading, docs/interpretations.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum WallMoves {
    /// Alg 18 as written: round a wall's end in one diagonal step.
    #[default]
    Eight,
    /// The 4-neighbourhood: round a wall's end in two orthogonal steps.
    Four,
}

/// Which side the followed wall is kept on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Hand {
    /// Alg 18: the wall on the left (the west wall when heading north from the entrance).
    #[default]
    Left,
    /// The mirror rule, for a second chain that should take the other branches (Technique 2).
    Right,
}

/// A wall follower's state: its heading (0 E, 1 N, 2 W, 3 S), its hand, and its moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct WallFollower {
    pub heading: usize,
    pub hand: Hand,
    pub moves: WallMoves,
}

/// What the follower wants to do.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WallStep {
    /// Move in this window direction (an index into `NEIGHBOURS_8`); the heading after the
    /// move is given by [`WallFollower::commit`].
    Move(usize),
    /// Four turns without a free way (Alg 18 line 10–11: `StuckException`).
    Enclosed,
}

impl WallFollower {
    /// Alg 18 line 1–9: follow the west wall (`scanWestWall`), else the south one; with the
    /// left hand that is heading north, else west. With neither, the first step goes straight
    /// on until a wall is met (see [`Self::next`]).
    pub fn start(window: &Window, hand: Hand, moves: WallMoves) -> Self {
        let headings = match hand {
            Hand::Left => [1, 2],
            Hand::Right => [3, 0],
        };
        let on_wall = |heading| {
            let f = Self { heading, hand, moves };
            is_wall(window, Self::k(f.side()), |_| false).then_some(f)
        };
        on_wall(headings[0]).or_else(|| on_wall(headings[1])).unwrap_or(Self { heading: headings[0], hand, moves })
    }

    /// The heading after a move in window direction `k`: that direction for an orthogonal
    /// move; after a diagonal one round a wall's end, the side it turned to (Alg 18 line 21:
    /// `moveNorthWest`, then `followedWall = "south"`, i.e. heading west).
    pub fn commit(&mut self, k: usize) {
        self.heading = match (k % 2, self.hand) {
            (0, _) => k / 2,
            (_, Hand::Left) => k.div_ceil(2) % 4,
            (_, Hand::Right) => (k - 1) / 2,
        };
    }

    /// The window index of the diagonal between the heading and the followed side.
    fn ahead_side(&self) -> usize {
        let (h, s) = (Self::k(self.heading), Self::k(self.side()));
        if (h + 2) % 8 == s { h + 1 } else { (h + 7) % 8 }
    }

    /// The window index of the 4-direction `d`.
    fn k(d: usize) -> usize {
        2 * (d % 4)
    }

    /// The direction of the followed side, and the turn away from it.
    fn side(&self) -> usize {
        match self.hand {
            Hand::Left => (self.heading + 1) % 4,
            Hand::Right => (self.heading + 3) % 4,
        }
    }

    fn away(&self) -> usize {
        match self.hand {
            Hand::Left => (self.heading + 3) % 4,
            Hand::Right => (self.heading + 1) % 4,
        }
    }

    /// The window index of the cell diagonally behind on the followed side, where the wall
    /// is after the agent has passed its end.
    fn side_back(&self) -> usize {
        let (s, back) = (Self::k(self.side()), Self::k(self.heading + 2));
        // The diagonal between two orthogonal window cells 2 apart.
        if (s + 2) % 8 == back { (s + 1) % 8 } else { (s + 7) % 8 }
    }

    /// The next step by the window: the wall ended on the followed side → turn toward it;
    /// no wall on that side at all (contact lost) → straight on until one is met; the way
    /// ahead walled → turn away and look again. `avoid` says which teammates count as walls.
    pub fn next(&self, window: &Window, avoid: impl Fn(u16) -> bool + Copy) -> (WallStep, WallFollower) {
        let mut f = *self;
        // Alg 18 line 17–21: the wall on the side ends just ahead (the diagonal ahead on that
        // side is open, and so is the way ahead): round its end in one diagonal step.
        if f.moves == WallMoves::Eight
            && is_wall(window, Self::k(f.side()), avoid)
            && !is_wall(window, Self::k(f.heading), avoid)
            && terrain_free(window.0[Self::k(f.heading)])
            && !is_wall(window, f.ahead_side(), avoid)
        {
            let k = f.ahead_side();
            f.commit(k);
            return (WallStep::Move(k), f);
        }
        for _ in 0..4 {
            let side_wall = is_wall(window, Self::k(f.side()), avoid);
            if !side_wall && is_wall(window, f.side_back(), avoid) {
                f.heading = f.side();
                return (WallStep::Move(Self::k(f.heading)), f);
            }
            if !is_wall(window, Self::k(f.heading), avoid) {
                return (WallStep::Move(Self::k(f.heading)), f);
            }
            f.heading = f.away();
        }
        (WallStep::Enclosed, f)
    }

    /// The same follower after turning back (Fig 6.9: a chain reversing out of a dead end).
    pub fn reversed(self) -> Self {
        Self { heading: (self.heading + 2) % 4, ..self }
    }
}

/// Rubble, a victim, the border, or a teammate to avoid.
pub fn is_wall(window: &Window, k: usize, avoid: impl Fn(u16) -> bool) -> bool {
    match window.seen(k) {
        Seen::Free => false,
        Seen::Agent(id) => avoid(id),
        Seen::Obstacle | Seen::Victim | Seen::Outside => true,
    }
}

#[cfg(test)]
mod tests {
    use std::collections::HashSet;

    use super::*;
    use crate::field::{CellCode, FieldMap, NEIGHBOURS_8, Pos, files};

    fn window(map: &FieldMap, p: Pos) -> Window {
        Window(NEIGHBOURS_8.map(|d| match map.kind(p + d) {
            None => CellCode::OUTSIDE,
            Some(crate::field::CellKind::Free) => CellCode::FREE,
            Some(_) => CellCode::OBSTACLE,
        }))
    }

    /// Walks the left wall from the entrance until the state after the first step comes
    /// back; returns the cells and the steps of the circuit.
    fn circuit(rows: &[&str], moves: WallMoves) -> (Vec<Pos>, usize) {
        let map = files::from_rows(rows).unwrap();
        let mut p = map.entrance();
        let mut f = WallFollower::start(&window(&map, p), Hand::Left, moves);
        let mut start = None;
        let mut path = vec![p];
        for steps in 0..10_000 {
            match f.next(&window(&map, p), |_| false) {
                (WallStep::Move(k), g) => {
                    p += NEIGHBOURS_8[k];
                    f = g;
                    assert!(map.kind(p) == Some(crate::field::CellKind::Free));
                }
                (WallStep::Enclosed, _) => panic!("enclosed"),
            }
            if start == Some((p, f)) {
                return (path, steps);
            }
            start.get_or_insert((p, f));
            path.push(p);
        }
        panic!("no loop");
    }

    #[test]
    fn the_left_wall_circuit_of_a_tree_of_corridors_visits_every_cell_and_closes() {
        // Rows are north first; the entrance is the south-west corner.
        let rows = ["@.@@@", "@...@", "@.@.@", "..@..", ".@@@@"];
        let (path, steps) = circuit(&rows, WallMoves::Four);
        let map = files::from_rows(&rows).unwrap();
        let cells: HashSet<Pos> = path.iter().copied().collect();
        assert_eq!(cells.len(), map.kinds().iter().filter(|k| **k == crate::field::CellKind::Free).count());
        // A tree is walked along both sides of every corridor: each edge twice.
        assert_eq!(steps, 2 * (cells.len() - 1));
    }

    #[test]
    fn a_follower_in_open_ground_keeps_its_wall_and_a_walled_cell_is_enclosed() {
        // A 3×3 room: the circuit runs along the walls and never spins in the middle.
        let (path, steps) = circuit(&["...", "...", "..."], WallMoves::Four);
        assert_eq!(steps, 8);
        assert!(!path.contains(&Pos::new(1, 1)));
        let map = files::from_rows(&["@.@", "@.@"]).unwrap();
        let f = WallFollower { heading: 1, hand: Hand::Left, moves: WallMoves::Four };
        let mut w = window(&map, Pos::new(1, 0));
        w.0[2] = CellCode::agent(4);
        // North is a teammate: not a wall, so the step is north (and waits for it)...
        assert_eq!(f.next(&w, |_| false).0, WallStep::Move(2));
        // ...unless it is the one to avoid: then back south, but south is the border.
        assert_eq!(f.next(&w, |id| id == 4).0, WallStep::Enclosed);
    }

    #[test]
    fn alg_18_rounds_a_wall_end_in_one_diagonal_step_and_four_moves_take_two() {
        // The wall (@ at (0,1)) on the left ends just ahead of (1,1), heading north.
        let map = files::from_rows(&["....", "@...", "...."]).unwrap();
        let at = Pos::new(1, 1);
        let eight = WallFollower { heading: 1, hand: Hand::Left, moves: WallMoves::Eight };
        // moveNorthWest (Alg 18 line 20), then the wall is to the south: heading west.
        assert_eq!(eight.next(&window(&map, at), |_| false), (WallStep::Move(3), WallFollower { heading: 2, ..eight }));
        let four = WallFollower { moves: WallMoves::Four, ..eight };
        assert_eq!(four.next(&window(&map, at), |_| false).0, WallStep::Move(2));
        // The mirror hand rounds a wall on the right the same way (north-east, then east).
        let map = files::from_rows(&["....", "...@", "...."]).unwrap();
        let right = WallFollower { heading: 1, hand: Hand::Right, moves: WallMoves::Eight };
        assert_eq!(right.next(&window(&map, Pos::new(2, 1)), |_| false), (WallStep::Move(1), WallFollower { heading: 0, ..right }));
        // With the way ahead closed it turns as before, never squeezing between two walls.
        let map = files::from_rows(&["@...", "@...", "...."]).unwrap();
        let mut w = window(&map, at);
        w.0[2] = CellCode::OBSTACLE;
        assert_eq!(eight.next(&w, |_| false).0, WallStep::Move(0));
    }

    #[test]
    fn an_eight_move_circuit_closes_on_free_cells_in_fewer_steps() {
        let rows = ["@.@@@", "@...@", "@.@.@", "..@..", ".@@@@"];
        let ((p4, s4), (p8, s8)) = (circuit(&rows, WallMoves::Four), circuit(&rows, WallMoves::Eight));
        let (c4, c8): (HashSet<Pos>, HashSet<Pos>) = (p4.into_iter().collect(), p8.into_iter().collect());
        assert!(c8.is_subset(&c4), "the diagonal walk stays on the corridors");
        assert!(s8 < s4, "{s8} diagonal-walk steps against {s4}");
    }
}
