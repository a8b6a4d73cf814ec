//! The chain (Alg 10–17, §6.2.1–6.2.2, Fig 6.3–6.9).
//!
//! Every member decides from what it sees this step — the teammates in its 8-cell window,
//! their LEDs (roles) and whom each follows — so the order agents are processed in never
//! matters: the system first takes a snapshot of the team, then each agent acts on it.
//!
//! - A released agent joins the end of the chain in sight as its Tail, or starts a chain as
//!   its Head (Alg 10).
//! - The Head follows the wall (Alg 18) while it sees the one behind it; every member moves
//!   into the cell of the one ahead, so the chain moves in lockstep (Alg 11–13).
//! - Out of sight of the one ahead, a member turns Lost and steps toward where it saw it;
//!   if that does not reconnect it, its part of the chain goes on as a new chain, or fills
//!   with EDAEA when it has fewer than 3 agents (Alg 16). A Head with nobody behind steps
//!   back once and then fills (Alg 15).
//! - A Head blocked by a teammate turns Idle; the one behind takes over and treats it as a
//!   wall; the Idle joins again as Tail (Alg 17, Fig 6.4). A Head whose only way on is back
//!   through its own chain turns the chain around: the turn passes down to the Tail, which
//!   leads out as the new Head (Fig 6.9).
//! - Members leave as Fillers, or as a new chain, by the run's spreading technique (§6.2.4).

mod head;
mod lost;
mod member;

use head::head;
use lost::{idle, lost, reversing};
use member::{join, member};

use bevy::prelude::*;

use crate::strategy::{StrategyParams, Team};

use super::wall::{Hand, WallMoves};
use super::{Docking, FillerState, Lead, PairRelease, Role, Spreading, Teslisma, TeslismaParams};
use super::{filler, pebble};
use crate::agent::{Agent, AgentState, Arrived, BelievedPose, Intent, Moves, Pose, Window, terrain_free};
use crate::field::{Field, NEIGHBOURS_8, Pos, Seen};
use crate::memory::{Memories, MemorySlot};
use crate::mother::Mother;

/// What the team sees of one agent this step.
#[derive(Debug, Clone, Copy)]
struct Member {
    pose: Pos,
    /// Where it believes it is: where its frame would lie if it filled here.
    believed: Pos,
    role: Role,
    ahead: Option<u16>,
    since_release: u32,
    release_point: Pos,
    split_off: bool,
    hand: Hand,
    reverse_to: Option<u16>,
    since_pebble: u32,
    /// Its cell would do for a Pebble (§6.3.2).
    can_rest: bool,
}

/// The chains of the snapshot: who follows whom, and each member's place.
struct Chains {
    behind: Vec<Option<u16>>,
    /// The front member of each member's chain, its place from the front, and the length.
    front: Vec<u16>,
    rank: Vec<usize>,
    len: Vec<usize>,
}

impl Chains {
    fn of(snap: &[Option<Member>]) -> Self {
        let n = snap.len();
        let member = |id: u16| snap.get(id as usize).copied().flatten().filter(|m| m.role.in_chain());
        let mut behind: Vec<Option<u16>> = vec![None; n];
        for id in 0..n as u16 {
            if let Some(a) = member(id).and_then(|m| m.ahead)
                && member(a).is_some()
                && behind[a as usize].is_none_or(|b| b > id)
            {
                behind[a as usize] = Some(id);
            }
        }
        let (mut front, mut rank, mut len) = ((0..n as u16).collect::<Vec<_>>(), vec![0; n], vec![1; n]);
        let mut placed = vec![false; n];
        for id in 0..n as u16 {
            // A front: no chain member ahead of it that has it as its follower.
            let Some(m) = member(id) else { continue };
            if m.ahead.is_some_and(|a| behind.get(a as usize) == Some(&Some(id))) {
                continue;
            }
            let mut list = vec![id];
            placed[id as usize] = true;
            while let Some(b) = behind[*list.last().unwrap() as usize] {
                if placed[b as usize] {
                    break;
                }
                placed[b as usize] = true;
                list.push(b);
            }
            for (r, &m) in list.iter().enumerate() {
                (front[m as usize], rank[m as usize], len[m as usize]) = (id, r, list.len());
            }
        }
        Self { behind, front, rank, len }
    }

    /// Places from the Tail (0 = the Tail).
    fn rank_from_tail(&self, id: u16) -> usize {
        self.len[id as usize] - 1 - self.rank[id as usize]
    }
}

/// The run's facts every member acts on.
struct Context<'a> {
    snap: &'a [Option<Member>],
    chains: &'a Chains,
    params: &'a TeslismaParams,
    nns: u32,
    patience: u32,
    entrance: Pos,
    /// The mother still has agents of the first team on board.
    aboard: bool,
    /// Peb_steps (eq 6.7), and how many of the pna Pebbles are still to be left.
    pebble_steps: u32,
    pebbles_left: usize,
    /// Somebody still explores: a teammate in the field that is no Pebble, or one the
    /// mother has yet to send in.
    exploring: bool,
    /// The frames the team's Fillers have claimed, and the field's size.
    claimed: Vec<(Pos, Pos)>,
    size: (u32, u32),
    /// Teammates on the grid that explore no more: walking home, or lost.
    home_bound: Vec<u16>,
}

impl Context<'_> {
    fn member(&self, id: u16) -> Option<Member> {
        self.snap.get(id as usize).copied().flatten()
    }

    /// The Head of `id`'s chain, if its front is one.
    fn head_of(&self, id: u16) -> Option<Member> {
        self.member(self.chains.front[id as usize]).filter(|m| m.role == Role::Head)
    }

    /// Technique 1 and 3 release now: the chain's Head has walked nns steps since its last,
    /// and its Tail stands where a frame is still to be claimed.
    fn releases_now(&self, id: u16) -> bool {
        self.chains.len[id as usize] >= 2
            && self.params.spreading != Spreading::Technique2
            && self.head_of(id).is_some_and(|h| h.since_release >= self.nns)
            && self.tail_of(id).is_some_and(|t| self.unclaimed(t.believed))
    }

    /// Who leaves `id`'s chain when it releases (§6.2.4, §6.2.6): Technique 3 (where the
    /// field holds a frame for every agent of the chain) nnr Fillers from its end; Technique
    /// 1 its Tail as a Filler and, with `release_pair`, the front of the rear nnr (or, with
    /// `pair: Two`, the agent before the Tail) as the Head of a chain of its own. Places from the Tail: the Fillers, and the new Head's.
    fn release_plan(&self, id: u16) -> (usize, Option<usize>) {
        let (len, nnr) = (self.chains.len[id as usize], self.nnr(id));
        match self.params.spreading {
            Spreading::Technique3 if self.params.technique3_fits(self.size.0 as u64 * self.size.1 as u64, len) => (nnr, None),
            _ if self.params.release_pair && nnr >= 2 => (1, Some(if self.params.pair == PairRelease::Two { 1 } else { nnr - 1 })),
            _ => (1, None),
        }
    }

    /// The Tail of `id`'s chain.
    fn tail_of(&self, id: u16) -> Option<Member> {
        let (front, len) = (self.chains.front[id as usize], self.chains.len[id as usize]);
        (0..self.snap.len())
            .find(|&m| {
                self.chains.front[m] == front && self.chains.rank[m] + 1 == len && self.member(m as u16).is_some_and(|s| s.role.in_chain())
            })
            .and_then(|m| self.member(m as u16))
    }

    /// A Filler left at `at` would explore ground of its own: no more than `claimed_share` of
    /// its frame lies in one a teammate has claimed (Ch 6 introduction: the subspaces are
    /// distributed).
    fn unclaimed(&self, at: Pos) -> bool {
        if self.params.claimed_share >= 1.0 {
            return true;
        }
        let (lo, end) = super::filler::local_frame(at, self.params, self.size.0, self.size.1);
        let area = ((end - lo).x * (end - lo).y) as f64;
        self.claimed.iter().all(|&(clo, cend)| {
            let overlap = (end.min(cend) - lo.max(clo)).max(Pos::ZERO);
            (overlap.x * overlap.y) as f64 <= self.params.claimed_share * area
        })
    }

    /// Technique 2 splits now: the Head has passed M′ beyond its last release point.
    fn splits_now(&self, id: u16) -> bool {
        self.chains.len[id as usize] >= 2
            && self.params.spreading == Spreading::Technique2
            && self.head_of(id).is_some_and(|h| chebyshev(h.pose, h.release_point) > self.params.local_frame as i32)
    }

    /// A Pebble is left now (§6.3.2): the Head has walked Peb_steps since the last, a Pebble
    /// is still due, the chain keeps at least two, and its Tail is next to a wall where it
    /// blocks no way (and clear of the entrance).
    fn drops_pebble_now(&self, id: u16) -> bool {
        let (len, tail) = (self.chains.len[id as usize], self.tail_of(id));
        self.pebbles_left > 0
            && len >= 3
            && !self.releases_now(id)
            && self.head_of(id).is_some_and(|h| h.since_pebble >= self.pebble_steps)
            && tail.is_some_and(|t| t.can_rest && chebyshev(t.pose, self.entrance) > 1)
    }

    fn is_pebble(&self, id: u16) -> bool {
        self.member(id).is_some_and(|m| m.role == Role::Pebble)
    }

    /// A member of `id`'s chain is Lost, stepping to reconnect.
    fn reconnecting(&self, id: u16) -> bool {
        let front = self.chains.front[id as usize];
        self.snap
            .iter()
            .enumerate()
            .any(|(m, s)| s.is_some_and(|s| s.role == Role::Lost && s.ahead.is_some()) && self.chains.front[m] == front && m != id as usize)
    }

    /// nnr (eq 6.5) for `id`'s chain, leaving the Head in it.
    fn nnr(&self, id: u16) -> usize {
        let len = self.chains.len[id as usize];
        TeslismaParams::release_count(len).min(len - 1)
    }
}

/// Turns of its chain a Head makes between two releases before it fills instead.
const MAX_REVERSALS: u32 = 2;

fn chebyshev(a: Pos, b: Pos) -> i32 {
    (a - b).abs().max_element()
}

/// What one agent's decision changes besides its own [`Teslisma`].
enum Act {
    Wait,
    MoveTo(Pos),
    /// It leaves the chain as a Filler at its cell.
    Fill,
    /// A Head back at the mother with its loop closed: she merges its memory (§6.2.1), and
    /// it fills.
    DeliverAndFill,
}

pub(super) fn act(
    params: Res<StrategyParams>,
    team: Res<Team>,
    field: Res<Field>,
    mothers: Query<&Mother>,
    mut memories: ResMut<Memories>,
    mut agents: Query<(
        &Agent,
        &Pose,
        &BelievedPose,
        &Window,
        &mut AgentState,
        &Arrived,
        &MemorySlot,
        &mut Intent,
        &mut Teslisma,
        &mut Lead,
        &mut FillerState,
        &mut Docking,
    )>,
) {
    let mut snap: Vec<Option<Member>> = Vec::new();
    let (mut claimed, mut home_bound) = (Vec::new(), Vec::new());
    for (agent, pose, believed, window, state, _, _, _, t, lead, filler, _) in &agents {
        claimed.extend(filler.frame.filter(|_| filler.phase != filler::Phase::None));
        if matches!(*state, AgentState::Returning | AgentState::Finished) {
            home_bound.push(agent.id);
        }
        if *state != AgentState::Active {
            continue;
        }
        let id = agent.id as usize;
        if snap.len() <= id {
            snap.resize(id + 1, None);
        }
        snap[id] = Some(Member {
            pose: pose.0,
            believed: believed.0,
            role: t.role,
            ahead: t.ahead,
            since_release: lead.since_release,
            release_point: lead.release_point,
            split_off: t.split_off,
            hand: t.wall.hand,
            reverse_to: t.reverse_to,
            since_pebble: lead.since_pebble,
            can_rest: pebble::can_rest(window),
        });
    }
    let chains = Chains::of(&snap);
    let patience = params.patience;
    let params = &params.teslisma;
    let tna = team.0.len();
    let nf_max = field.map().width().max(field.map().height());
    let pebbles = snap.iter().flatten().filter(|m| m.role == Role::Pebble).count();
    let ctx = Context {
        snap: &snap,
        chains: &chains,
        params,
        nns: params.release_steps(nf_max, tna),
        patience,
        entrance: field.map().entrance(),
        aboard: mothers.iter().any(|m| m.released < m.team.len()),
        pebble_steps: params.pebble_steps(nf_max, tna),
        pebbles_left: params.pebble_count(tna).saturating_sub(pebbles),
        exploring: snap.iter().flatten().any(|m| m.role != Role::Pebble) || mothers.iter().any(|m| !m.all_released()),
        claimed,
        size: (field.map().width(), field.map().height()),
        home_bound,
    };
    for (agent, pose, believed, window, mut state, arrived, slot, mut intent, mut t, mut lead, mut filler, mut docking) in &mut agents {
        if *state != AgentState::Active || t.role == Role::Filler {
            continue;
        }
        if t.role == Role::Pebble {
            // Nobody left to re-localise: home.
            intent.0 = None;
            if !ctx.exploring {
                *state = AgentState::Returning;
            }
            continue;
        }
        intent.0 = None;
        let (t, lead) = (&mut *t, &mut *lead);
        t.wall.moves = params.wall_moves;
        if arrived.0
            && let Some(last) = t.last_pose.filter(|&l| l != pose.0)
        {
            t.previous = Some(last);
            // Round a wall's end diagonally (Alg 18), the heading turns to the side; with
            // four moves a diagonal step (reconnecting) leaves it as it was.
            if let Some(k) =
                NEIGHBOURS_8.iter().position(|&d| d == pose.0 - last).filter(|k| k % 2 == 0 || t.wall.moves == WallMoves::Eight)
            {
                t.wall.commit(k);
            }
            // A Head that moved is no longer blocked (a Lost one keeps counting its tries).
            if t.role == Role::Head {
                t.waited = 0;
            }
        }
        t.last_pose = Some(pose.0);
        if t.role != Role::Head {
            lead.lap = None;
        }
        let me = Me { id: agent.id, pose: pose.0, window };
        let act = match t.role {
            Role::Joining => join(t, lead, &me, &ctx),
            Role::Head => head(t, lead, &me, &ctx),
            Role::Follower | Role::Tail => member(t, lead, &me, &ctx),
            Role::Lost => lost(t, lead, &me, &ctx),
            Role::Reversing => reversing(t, lead, &me, &ctx),
            Role::Idle => idle(t, &me, &ctx),
            Role::Filler | Role::Pebble => Act::Wait,
        };
        match act {
            Act::Wait => {}
            Act::MoveTo(p) => intent.0 = Some(p),
            Act::Fill => filler::start(t, &mut filler, &mut memories.0[slot.0], believed.0, params),
            Act::DeliverAndFill => {
                docking.deliver = true;
                filler::start(t, &mut filler, &mut memories.0[slot.0], believed.0, params);
            }
        }
    }
}

/// How members step to a teammate's cell: in the 8-neighbourhood, never cutting a corner.
const CHAIN_MOVES: Moves = Moves { eight: true, corner_cutting: false };

/// The acting agent.
struct Me<'a> {
    id: u16,
    pose: Pos,
    window: &'a Window,
}

impl Me<'_> {
    fn sees(&self, id: u16) -> bool {
        self.window.0.iter().any(|c| c.agent_id() == Some(id))
    }

    fn in_sight(&self) -> impl Iterator<Item = u16> + '_ {
        self.window.0.iter().filter_map(|c| c.agent_id())
    }

    fn sees_victim(&self) -> bool {
        (0..8).any(|k| self.window.seen(k) == Seen::Victim)
    }

    /// The move into the cell of the adjacent teammate at `p`, which it leaves this step;
    /// a diagonal one only past free corners (SPEC §2).
    /// With Alg 18's diagonal steps the chain follows its Head round the corner of a wall's
    /// end (one orthogonal cell free), never between two closed cells.
    fn follow(&self, p: Pos, moves: WallMoves) -> Act {
        let Some(k) = NEIGHBOURS_8.iter().position(|&d| d == p - self.pose) else { return Act::Wait };
        let free = |j: usize| terrain_free(self.window.0[j]);
        let round_a_corner = moves == WallMoves::Eight && (free((k + 7) % 8) || free((k + 1) % 8));
        if CHAIN_MOVES.corner_ok(k, free) || round_a_corner { Act::MoveTo(p) } else { Act::Wait }
    }

    /// One step toward `p` through an open cell of the window (Alg 16's reconnection).
    fn toward(&self, p: Pos) -> Act {
        let best = (0..8).filter(|&k| CHAIN_MOVES.can_move(self.window, k)).min_by_key(|&k| (chebyshev(self.pose + NEIGHBOURS_8[k], p), k));
        match best {
            Some(k) if chebyshev(self.pose + NEIGHBOURS_8[k], p) < chebyshev(self.pose, p) => Act::MoveTo(self.pose + NEIGHBOURS_8[k]),
            _ => Act::Wait,
        }
    }

    /// Alg 16's step to reconnect: toward where the one ahead was last seen, and once there
    /// on in the chain's heading (a 4-direction).
    fn reconnect(&self, last_seen: Option<Pos>, heading: usize) -> Act {
        match last_seen {
            Some(p) if p != self.pose => self.toward(p),
            _ => self.follow_open(self.pose + NEIGHBOURS_8[2 * heading]),
        }
    }

    /// The move to the adjacent cell `p` if the window shows it open.
    fn follow_open(&self, p: Pos) -> Act {
        match NEIGHBOURS_8.iter().position(|&d| d == p - self.pose) {
            Some(k) if CHAIN_MOVES.can_move(self.window, k) => Act::MoveTo(p),
            _ => Act::Wait,
        }
    }
}
