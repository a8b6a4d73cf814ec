//! moveForwardNextToWall (App E, Alg 18): follow the wall on one side, turning at corners.
//!
//! Alg 18 starts on the west wall (else the south one) and keeps the followed wall on the
//! agent's left as it goes: a wall ahead turns it right (line 14–16, "followedWall =
//! north"), a wall that falls away turns it left around the wall's end (line 19–21). We
//! move in the 4-neighbourhood, in which every search field is connected, so the diagonal
//! steps of Alg 18 become a left turn and a step; its `counter > 3` (four turns without a
//! move) is the stuck agent of Alg 17. Teammates are not walls — the agent waits for them —
//! except those it has been told to treat as obstacles (the Idle Head of Fig 6.4, Pebbles).

use crate::agent::Window;
use crate::field::Seen;

/// Which side the followed wall is kept on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Hand {
    /// Alg 18: the wall on the left (the west wall when heading north from the entrance).
    #[default]
    Left,
    /// The mirror rule, for a second chain that should take the other branches (Technique 2).
    Right,
}

/// A wall follower's state: its heading (0 E, 1 N, 2 W, 3 S) and its hand.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct WallFollower {
    pub heading: usize,
    pub hand: Hand,
}

/// What the follower wants to do.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WallStep {
    /// Move in this window direction (an index into `NEIGHBOURS_8`, always orthogonal); the
    /// heading after the move is that direction.
    Move(usize),
    /// Four turns without a free way (Alg 18 line 10–11: `StuckException`).
    Enclosed,
}

impl WallFollower {
    /// Alg 18 line 1–9: follow the west wall (`scanWestWall`), else the south one; with the
    /// left hand that is heading north, else west. With neither, the first step goes straight
    /// on until a wall is met (see [`Self::next`]).
    pub fn start(window: &Window, hand: Hand) -> Self {
        let headings = match hand {
            Hand::Left => [1, 2],
            Hand::Right => [3, 0],
        };
        let on_wall = |heading| {
            let f = Self { heading, hand };
            is_wall(window, Self::k(f.side()), |_| false).then_some(f)
        };
        on_wall(headings[0]).or_else(|| on_wall(headings[1])).unwrap_or(Self { heading: headings[0], hand })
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
    fn circuit(rows: &[&str]) -> (Vec<Pos>, usize) {
        let map = files::from_rows(rows).unwrap();
        let mut p = map.entrance();
        let mut f = WallFollower::start(&window(&map, p), Hand::Left);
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
        let (path, steps) = circuit(&rows);
        let map = files::from_rows(&rows).unwrap();
        let cells: HashSet<Pos> = path.iter().copied().collect();
        assert_eq!(cells.len(), map.kinds().iter().filter(|k| **k == crate::field::CellKind::Free).count());
        // A tree is walked along both sides of every corridor: each edge twice.
        assert_eq!(steps, 2 * (cells.len() - 1));
    }

    #[test]
    fn a_follower_in_open_ground_keeps_its_wall_and_a_walled_cell_is_enclosed() {
        // A 3×3 room: the circuit runs along the walls and never spins in the middle.
        let (path, steps) = circuit(&["...", "...", "..."]);
        assert_eq!(steps, 8);
        assert!(!path.contains(&Pos::new(1, 1)));
        let map = files::from_rows(&["@.@", "@.@"]).unwrap();
        let f = WallFollower { heading: 1, hand: Hand::Left };
        let mut w = window(&map, Pos::new(1, 0));
        w.0[2] = CellCode::agent(4);
        // North is a teammate: not a wall, so the step is north (and waits for it)...
        assert_eq!(f.next(&w, |_| false).0, WallStep::Move(2));
        // ...unless it is the one to avoid: then back south, but south is the border.
        assert_eq!(f.next(&w, |id| id == 4).0, WallStep::Enclosed);
    }
}
