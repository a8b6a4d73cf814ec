//! Frontier-based exploration (§5.2, Yamauchi 1997): a frontier is a cell the agent's memory
//! knows free next to one it has never sensed. The agent marks the frontiers as its goal
//! cells, picks one of all it can reach at random ("Among multi goal cells one will be
//! selected randomly"; under `FrontierGoal::Nearest`, Yamauchi's nearest, ties at random),
//! takes the shortest path through known-free memory to it, and gives it up when it has not
//! got closer to it for a while — "its location will be assigned to 0 probability". With
//! no frontier left it is done.

use bevy::prelude::*;

use crate::strategy::{FrontierGoal, StrategyParams};

use super::{Decider, Explorer};
use crate::field::Pos;
use crate::memory::{Memories, MemoryGrid, PathSearch, Route};
use crate::rng::SimRng;
use crate::schedule::SimStep;

pub(super) fn plugin(app: &mut App) {
    app.add_systems(SimStep, decide.in_set(Decider::Frontier));
}

/// A frontier agent's goal and the frontiers it has given up.
#[derive(Component, Debug, Clone, Default, PartialEq, Eq)]
pub struct Frontier {
    pub target: Option<Pos>,
    /// The shortest distance to `target` seen so far, and the steps since it last shrank.
    closest: u32,
    stalled: u32,
    pub abandoned: Vec<Pos>,
}

impl Frontier {
    /// Follows `route` to its target, keeping count of progress: a target the agent has not
    /// got closer to for `timeout` steps, or one next to it with a teammate on it (the
    /// teammate's to resolve, as in Brick & Mortar), is given up. Returns the direction to
    /// head in, or `None` when the target was just given up.
    pub(crate) fn pursue(&mut self, route: &Route, teammate_on_target: bool, timeout: u32) -> Option<usize> {
        if self.target != Some(route.target) {
            self.target = Some(route.target);
            (self.closest, self.stalled) = (route.length, 0);
        } else if route.length < self.closest {
            (self.closest, self.stalled) = (route.length, 0);
        } else {
            self.stalled += 1;
        }
        if (route.length == 1 && teammate_on_target) || self.stalled > timeout {
            self.abandoned.push(route.target);
            self.target = None;
            return None;
        }
        Some(route.first)
    }
}

/// The route through known-free memory to the goal cell `params.frontier_goal` picks (§5.2:
/// "Among multi goal cells one will be selected randomly"): the nearest, or one drawn from
/// all that are reachable; the current `target` is kept while it is still a goal.
pub(crate) fn route_to_goal(
    search: &mut PathSearch,
    memory: &MemoryGrid,
    from: Pos,
    params: &StrategyParams,
    goal: impl Fn(Pos) -> bool,
    target: Option<Pos>,
    rng: &mut SimRng,
) -> Option<Route> {
    let passable = |p| memory.is_free(p);
    match params.frontier_goal {
        FrontierGoal::Nearest => search.nearest(memory, from, params.moves(), passable, goal, target, rng),
        // A kept target still a goal is where the draw over all goals stops, by a shortest
        // path to it and without a draw: the path `toward` keeps while memory is unchanged.
        FrontierGoal::Random => target
            .filter(|&t| goal(t))
            .and_then(|t| search.toward(memory, from, params.moves(), t, false))
            .or_else(|| search.random(memory, from, params.moves(), passable, goal, target, rng)),
    }
}

fn decide(
    params: Res<StrategyParams>,
    memories: Res<Memories>,
    mut search: Local<PathSearch>,
    mut agents: Query<(Explorer, &mut Frontier)>,
) {
    let params = &*params;
    let moves = params.moves();
    for (mut a, mut frontier) in &mut agents {
        if !a.is_active() {
            continue;
        }
        a.intent.0 = None;
        let memory = &memories.0[a.slot.0];
        let abandoned = &frontier.abandoned;
        let goal = |p| memory.is_frontier(p) && !abandoned.contains(&p);
        let route = route_to_goal(&mut search, memory, a.believed.0, params, goal, frontier.target, &mut a.rng.rng);
        let Some(route) = route else {
            a.done(params);
            continue;
        };
        let taken = a.window.0[route.first].agent_id().is_some();
        if let Some(k) = frontier.pursue(&route, taken, params.frontier_timeout) {
            a.head(k, moves, params, |_| true);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::agent::Window;
    use crate::field::CellCode;
    use crate::rng::rng_from;

    /// A one-cell corridor along y = 1 of a 12×3 memory, sensed from x = 3 to 6: its two
    /// frontiers are (2, 1), next to the agent at (3, 1), and (7, 1), four moves east.
    fn corridor() -> MemoryGrid {
        let mut m = MemoryGrid::new(12, 3);
        let window = Window(std::array::from_fn(|k| if k % 4 == 0 { CellCode::FREE } else { CellCode::OBSTACLE }));
        for x in 3..=6 {
            m.sense(Pos::new(x, 1), &window);
        }
        m
    }

    /// §5.2's "one will be selected randomly" read over all goal cells: the far frontier is
    /// taken about half the time (never under `Nearest`), by a shortest path, and a target
    /// still a frontier is kept.
    #[test]
    fn a_random_frontier_goal_is_any_reachable_frontier() {
        let memory = corridor();
        let (near, far) = (Pos::new(2, 1), Pos::new(7, 1));
        let mut search = PathSearch::default();
        let goal = |p| memory.is_frontier(p);
        let targets = |params: &StrategyParams, search: &mut PathSearch| {
            (0..200)
                .map(|seed| route_to_goal(search, &memory, Pos::new(3, 1), params, goal, None, &mut rng_from(seed)).unwrap())
                .collect::<Vec<_>>()
        };
        let nearest = StrategyParams { frontier_goal: FrontierGoal::Nearest, ..Default::default() };
        let nearest = targets(&nearest, &mut search);
        assert!(nearest.iter().all(|r| r.target == near && r.length == 1));
        let random = StrategyParams::default();
        let routes = targets(&random, &mut search);
        let to_far: Vec<_> = routes.iter().filter(|r| r.target == far).collect();
        assert!((60..=140).contains(&to_far.len()), "{} of 200 to the far frontier", to_far.len());
        assert!(routes.iter().all(|r| r.target == near || r.target == far));
        assert!(to_far.iter().all(|r| r.length == 4 && r.first == 0), "east, four moves");
        let kept = route_to_goal(&mut search, &memory, Pos::new(3, 1), &random, goal, Some(far), &mut rng_from(0)).unwrap();
        assert_eq!(kept.target, far);
    }
}
