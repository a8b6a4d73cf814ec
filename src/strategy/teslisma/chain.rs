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

use bevy::prelude::*;

use crate::strategy::{StrategyParams, Team};

use super::{filler, pebble};
use super::wall::{Hand, WallFollower, WallStep};
use super::{Role, Spreading, Teslisma, TeslismaParams};
use crate::agent::{Agent, AgentState, Arrived, BelievedPose, Intent, Moves, Pose, Window, terrain_free};
use crate::field::{Field, NEIGHBOURS_8, Pos, Seen};
use crate::memory::{Memories, MemorySlot};
use crate::mother::Mother;

/// What the team sees of one agent this step.
#[derive(Debug, Clone, Copy)]
struct Member {
    pose: Pos,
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
}

impl Context<'_> {
    fn member(&self, id: u16) -> Option<Member> {
        self.snap.get(id as usize).copied().flatten()
    }

    /// The Head of `id`'s chain, if its front is one.
    fn head_of(&self, id: u16) -> Option<Member> {
        self.member(self.chains.front[id as usize]).filter(|m| m.role == Role::Head)
    }

    /// Technique 1 and 3 release now: the chain's Head has walked nns steps since its last.
    fn releases_now(&self, id: u16) -> bool {
        self.chains.len[id as usize] >= 2
            && self.params.spreading != Spreading::Technique2
            && self.head_of(id).is_some_and(|h| h.since_release >= self.nns)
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
        let (front, len) = (self.chains.front[id as usize], self.chains.len[id as usize]);
        let tail = (0..self.snap.len())
            .find(|&m| self.chains.front[m] == front && self.chains.rank[m] + 1 == len && self.member(m as u16).is_some_and(|s| s.role.in_chain()))
            .and_then(|m| self.member(m as u16));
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
        self.snap.iter().enumerate().any(|(m, s)| {
            s.is_some_and(|s| s.role == Role::Lost && s.ahead.is_some()) && self.chains.front[m] == front && m != id as usize
        })
    }

    /// nnr (eq 6.5) for `id`'s chain, leaving the Head in it.
    fn nnr(&self, id: u16) -> usize {
        let len = self.chains.len[id as usize];
        TeslismaParams::release_count(len).min(len - 1)
    }
}

/// Steps a Lost member tries to reconnect before its part of the chain goes on alone.
const RECONNECT_STEPS: u32 = 3;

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
    )>,
) {
    let mut snap: Vec<Option<Member>> = Vec::new();
    for (agent, pose, _, window, state, _, _, _, t) in &agents {
        if *state != AgentState::Active {
            continue;
        }
        let id = agent.id as usize;
        if snap.len() <= id {
            snap.resize(id + 1, None);
        }
        snap[id] = Some(Member {
            pose: pose.0,
            role: t.role,
            ahead: t.ahead,
            since_release: t.since_release,
            release_point: t.release_point,
            split_off: t.split_off,
            hand: t.wall.hand,
            reverse_to: t.reverse_to,
            since_pebble: t.since_pebble,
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
    };
    for (agent, pose, believed, window, mut state, arrived, slot, mut intent, mut t) in &mut agents {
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
        let t = &mut *t;
        if arrived.0
            && let Some(last) = t.last_pose.filter(|&l| l != pose.0)
        {
            t.previous = Some(last);
            if let Some(k) = NEIGHBOURS_8.iter().position(|&d| d == pose.0 - last).filter(|k| k % 2 == 0) {
                t.wall.heading = k / 2;
            }
            // A Head that moved is no longer blocked (a Lost one keeps counting its tries).
            if t.role == Role::Head {
                t.waited = 0;
            }
        }
        t.last_pose = Some(pose.0);
        if t.role != Role::Head {
            t.lap = None;
        }
        let me = Me { id: agent.id, pose: pose.0, window };
        let act = match t.role {
            Role::Joining => join(t, &me, &ctx),
            Role::Head => head(t, &me, &ctx),
            Role::Follower | Role::Tail => member(t, &me, &ctx),
            Role::Lost => lost(t, &me, &ctx),
            Role::Reversing => reversing(t, &me, &ctx),
            Role::Idle => idle(t, &me, &ctx),
            Role::Filler | Role::Pebble => Act::Wait,
        };
        match act {
            Act::Wait => {}
            Act::MoveTo(p) => intent.0 = Some(p),
            Act::Fill => filler::start(t, &mut memories.0[slot.0], believed.0, params),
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
    fn follow(&self, p: Pos) -> Act {
        let Some(k) = NEIGHBOURS_8.iter().position(|&d| d == p - self.pose) else { return Act::Wait };
        if CHAIN_MOVES.corner_ok(k, |j| terrain_free(self.window.0[j])) { Act::MoveTo(p) } else { Act::Wait }
    }

    /// One step toward `p` through an open cell of the window (Alg 16's reconnection).
    fn toward(&self, p: Pos) -> Act {
        let best = (0..8)
            .filter(|&k| CHAIN_MOVES.can_move(self.window, k))
            .min_by_key(|&k| (chebyshev(self.pose + NEIGHBOURS_8[k], p), k));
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

/// The end of a chain in sight that `me` may join: a member with nobody behind it.
fn chain_end(me: &Me, ctx: &Context) -> Option<u16> {
    me.in_sight()
        .filter(|&id| {
            ctx.member(id).is_some_and(|m| matches!(m.role, Role::Head | Role::Follower | Role::Tail))
                && ctx.chains.behind[id as usize].is_none()
        })
        .min_by_key(|&id| (ctx.member(id).map(|m| m.role != Role::Tail), id))
}

/// Alg 10 for a newly released agent: the Tail of the chain in sight, or a new Head.
fn join(t: &mut Teslisma, me: &Me, ctx: &Context) -> Act {
    if let Some(end) = chain_end(me, ctx) {
        t.ahead = Some(end);
        t.role = Role::Tail;
        t.last_seen = ctx.member(end).map(|m| m.pose);
        return me.follow(ctx.member(end).expect("in sight").pose);
    }
    t.role = Role::Head;
    t.ahead = None;
    t.wall = WallFollower::start(me.window, Hand::Left);
    t.previous = None;
    t.release_point = me.pose;
    t.since_release = 0;
    head(t, me, ctx)
}

/// Alg 11: the Head follows the wall while the one behind it is in sight.
fn head(t: &mut Teslisma, me: &Me, ctx: &Context) -> Act {
    if me.sees_victim() {
        return Act::Fill;
    }
    if t.avoid.is_some_and(|a| !me.sees(a)) {
        t.avoid = None;
    }
    let avoid = t.avoid;
    let step = t.wall.next(me.window, |id| Some(id) == avoid || ctx.is_pebble(id)).0;
    // Back at the mother, about to walk the same wall again: the loop is closed (§6.2.1)
    // and the Head delivers its interior memory, then fills.
    if me.pose == ctx.entrance
        && t.previous.is_some()
        && step == WallFollower::start(me.window, t.wall.hand).next(me.window, |_| false).0
    {
        t.deliver = true;
        return Act::Fill;
    }
    // Back in a state of its walk (cell and heading) it was in before: wall following is
    // deterministic, so the wall it follows is a closed loop (an island of rubble, or the
    // whole field) that it has walked once — the loop is closed (§6.2.1) and the Head fills;
    // the next member leads on. The state is re-anchored after 1, 2, 4 … steps led (Brent),
    // which finds any loop the walk enters, not only one through where it began.
    let here = (me.pose, t.wall.heading);
    match &mut t.lap {
        Some((p, h, led, at)) if (*p, *h) == here && *led > *at => {
            t.lap = None;
            return Act::Fill;
        }
        Some((p, h, led, at)) if *led > *at && led.is_power_of_two() => (*p, *h, *at) = (here.0, here.1, *led),
        Some(_) => {}
        None => t.lap = Some((here.0, here.1, 0, 0)),
    }
    // The chain is turning, or one of its members is reconnecting (it tells the chain,
    // Alg 16): wait.
    if me.in_sight().any(|id| ctx.member(id).is_some_and(|m| m.role == Role::Reversing)) || ctx.reconnecting(me.id) {
        return Act::Wait;
    }
    let behind = ctx.chains.behind[me.id as usize];
    match behind {
        Some(b) if !me.sees(b) => return Act::Wait,
        None if ctx.aboard && me.pose != ctx.entrance && chebyshev(me.pose, ctx.entrance) <= 1 => return Act::Wait,
        None if !(ctx.aboard && me.pose == ctx.entrance) => {
            // Alg 15: nobody behind — LED blue, one step back, and then fill unless someone
            // has joined.
            t.role = Role::Lost;
            t.waited = 0;
            return t.previous.map_or(Act::Wait, |p| me.follow_open(p));
        }
        _ => {}
    }
    let len = ctx.chains.len[me.id as usize];
    if ctx.releases_now(me.id) || ctx.splits_now(me.id) {
        t.reversals = 0;
    }
    if ctx.releases_now(me.id) {
        t.since_release = 0;
    } else {
        t.since_release += 1;
    }
    if ctx.splits_now(me.id) {
        t.release_point = me.pose;
    }
    if ctx.drops_pebble_now(me.id) {
        t.since_pebble = 0;
    } else {
        t.since_pebble += 1;
    }
    match step {
        WallStep::Enclosed => Act::Fill,
        WallStep::Move(k) => {
            let target = me.pose + NEIGHBOURS_8[k];
            match me.window.0[k].agent_id() {
                Some(id) if Some(id) == behind && len >= 2 => {
                    // The only way on is back through the chain: turn it around (Fig 6.9) —
                    // unless it has turned it twice since the chain last released: the
                    // chain is caught in a space it fills (a ring as long as itself), and
                    // the Head fills there instead.
                    if t.reversals >= MAX_REVERSALS {
                        t.reversals = 0;
                        return Act::Fill;
                    }
                    t.reversals += 1;
                    t.role = Role::Reversing;
                    t.reverse_to = behind;
                    Act::Wait
                }
                Some(_) => {
                    // A teammate in the way: wait for it to leave; stuck, hand over (Alg 17).
                    t.waited += 1;
                    if t.waited > ctx.patience {
                        t.role = Role::Idle;
                        t.waited = 0;
                        Act::Wait
                    } else {
                        Act::MoveTo(target)
                    }
                }
                None => {
                    if let Some(lap) = &mut t.lap {
                        lap.2 += 1;
                    }
                    Act::MoveTo(target)
                }
            }
        }
    }
}

/// Alg 12–13: Followers and the Tail move into the cell of the one ahead.
fn member(t: &mut Teslisma, me: &Me, ctx: &Context) -> Act {
    let behind = ctx.chains.behind[me.id as usize];
    let Some(a) = t.ahead else {
        t.role = Role::Head;
        return head(t, me, ctx);
    };
    let ahead = ctx.member(a);
    match ahead {
        // Alg 12 line 5–6: the one ahead is an Idle Head; take over and avoid it.
        Some(m) if m.role == Role::Idle && me.sees(a) => return take_over(t, me, ctx, Some(a)),
        Some(m) if m.role == Role::Reversing && me.sees(a) => {
            if behind.is_none() {
                // The Tail leads the turned chain out (Fig 6.9), facing away from it (its
                // own last heading may be any: a Tail just released has not moved yet).
                match NEIGHBOURS_8.iter().position(|&d| d == me.pose - m.pose).filter(|k| k % 2 == 0) {
                    Some(k) => t.wall.heading = k / 2,
                    None => t.wall = t.wall.reversed(),
                }
                return take_over(t, me, ctx, None);
            }
            t.role = Role::Reversing;
            t.reverse_to = behind;
            return Act::Wait;
        }
        // The one ahead has left the chain: cut off from a broken chain, fill too; else
        // lead on (the Tail that left as a Filler is never ahead of anyone, Fig 6.7).
        Some(m) if !m.role.in_chain() => {
            if m.split_off {
                t.split_off = true;
                return Act::Fill;
            }
            return take_over(t, me, ctx, None);
        }
        None => return take_over(t, me, ctx, None),
        Some(_) => {}
    }
    // Another agent follows the same one: join again wherever there is room.
    if ctx.chains.behind.get(a as usize) != Some(&Some(me.id)) {
        t.role = Role::Joining;
        t.ahead = None;
        return Act::Wait;
    }
    if !me.sees(a) {
        t.role = Role::Lost;
        t.waited = 0;
        return t.last_seen.map_or(Act::Wait, |p| me.toward(p));
    }
    let ahead = ahead.expect("matched above");
    t.last_seen = Some(ahead.pose);
    t.role = if behind.is_some() { Role::Follower } else { Role::Tail };
    let from_tail = ctx.chains.rank_from_tail(me.id);
    if from_tail == 0 && ctx.drops_pebble_now(me.id) {
        t.role = Role::Pebble;
        t.ahead = None;
        return Act::Wait;
    }
    if ctx.releases_now(me.id) {
        let leaving = match ctx.params.spreading {
            Spreading::Technique3 => ctx.nnr(me.id),
            _ => 1,
        };
        if from_tail < leaving {
            return Act::Fill;
        }
    }
    if ctx.splits_now(me.id) && from_tail + 1 == ctx.nnr(me.id) {
        // Technique 2: the front of the rear nnr agents heads a new chain, along the other
        // wall so that it takes the branches the first chain passes by.
        let hand = match ahead.hand {
            Hand::Left => Hand::Right,
            Hand::Right => Hand::Left,
        };
        t.wall = WallFollower { hand, ..t.wall };
        t.release_point = me.pose;
        t.since_release = 0;
        t.ahead = None;
        t.role = Role::Head;
        return Act::Wait;
    }
    // Alg 12's second teammate in sight: a member left behind turns Lost and says so, and
    // the Head then waits for it (see `head`).
    me.follow(ahead.pose)
}

/// A member becomes the Head (the Head ahead of it left, turned Idle, or the chain turned).
fn take_over(t: &mut Teslisma, me: &Me, ctx: &Context, avoid: Option<u16>) -> Act {
    t.role = Role::Head;
    t.ahead = None;
    t.avoid = avoid;
    t.waited = 0;
    head(t, me, ctx)
}

/// Alg 15–16: out of sight of the one ahead (or a Head with nobody behind).
fn lost(t: &mut Teslisma, me: &Me, ctx: &Context) -> Act {
    let behind = ctx.chains.behind[me.id as usize];
    let Some(a) = t.ahead else {
        // Alg 15 after its step back: someone behind again leads on, else fill.
        if behind.is_some_and(|b| me.sees(b)) {
            t.role = Role::Head;
            return Act::Wait;
        }
        return Act::Fill;
    };
    if me.sees(a) && ctx.member(a).is_some_and(|m| m.role.in_chain()) {
        t.role = if behind.is_some() { Role::Follower } else { Role::Tail };
        return Act::Wait;
    }
    // The chain ahead stops once it sees the signal, a step after the break: a few steps
    // to where the one ahead was seen last, and on the way the chain went.
    if t.waited < RECONNECT_STEPS {
        t.waited += 1;
        return me.reconnect(t.last_seen, t.wall.heading);
    }
    // Not reconnected: fewer than 3 fill, more go on as a new chain (Alg 16).
    t.ahead = None;
    if ctx.chains.len[me.id as usize] - ctx.chains.rank[me.id as usize] < 3 {
        t.split_off = true;
        return Act::Fill;
    }
    take_over(t, me, ctx, None)
}

/// Fig 6.9: the turn passes down the chain to the Tail, which leads out as the new Head;
/// once it does, every reversing member follows its former follower (all in the same step,
/// so the turned chain sets off together).
fn reversing(t: &mut Teslisma, me: &Me, ctx: &Context) -> Act {
    let Some(b) = t.reverse_to else { return take_over(t, me, ctx, None) };
    let mut at = b;
    for _ in 0..ctx.snap.len() {
        match ctx.member(at) {
            Some(m) if m.role == Role::Reversing => match m.reverse_to {
                Some(next) => at = next,
                None => return Act::Wait,
            },
            Some(m) if m.role == Role::Head => {
                t.ahead = Some(b);
                t.reverse_to = None;
                t.role = Role::Tail;
                t.last_seen = ctx.member(b).map(|m| m.pose);
                return Act::Wait;
            }
            // The turn has not reached the Tail yet.
            Some(m) if m.role.in_chain() => return Act::Wait,
            _ => break,
        }
    }
    // The rest of the chain is gone: lead out itself.
    t.reverse_to = None;
    t.wall = t.wall.reversed();
    take_over(t, me, ctx, None)
}

/// Alg 14: the Idle Head joins the end of a chain in sight; with nobody in sight, or after
/// waiting M′ steps, it fills.
fn idle(t: &mut Teslisma, me: &Me, ctx: &Context) -> Act {
    if let Some(end) = chain_end(me, ctx) {
        t.ahead = Some(end);
        t.role = Role::Tail;
        t.avoid = None;
        t.last_seen = ctx.member(end).map(|m| m.pose);
        return Act::Wait;
    }
    t.waited += 1;
    if me.in_sight().next().is_none() || t.waited > ctx.params.local_frame {
        return Act::Fill;
    }
    Act::Wait
}
