//! Alg 10, 12–13: joining a chain, and Followers and the Tail moving into the cell of the one
//! ahead.

use super::super::wall::{Hand, WallFollower};
use super::super::{Lead, Role, Teslisma};
use super::head::{head, take_over};
use super::{Act, Context, Me};
use crate::field::NEIGHBOURS_8;

/// The end of a chain in sight that `me` may join: a member with nobody behind it.
pub(super) fn chain_end(me: &Me, ctx: &Context) -> Option<u16> {
    me.in_sight()
        .filter(|&id| {
            ctx.member(id).is_some_and(|m| matches!(m.role, Role::Head | Role::Follower | Role::Tail))
                && ctx.chains.behind[id as usize].is_none()
        })
        .min_by_key(|&id| (ctx.member(id).map(|m| m.role != Role::Tail), id))
}

/// Alg 10 for a newly released agent: the Tail of the chain in sight, or a new Head.
pub(super) fn join(t: &mut Teslisma, lead: &mut Lead, me: &Me, ctx: &Context) -> Act {
    if let Some(end) = chain_end(me, ctx) {
        t.ahead = Some(end);
        t.role = Role::Tail;
        t.last_seen = ctx.member(end).map(|m| m.pose);
        return me.follow(ctx.member(end).expect("in sight").pose, ctx.params.wall_moves);
    }
    t.role = Role::Head;
    t.ahead = None;
    t.wall = WallFollower::start(me.window, Hand::Left, ctx.params.wall_moves);
    t.previous = None;
    lead.release_point = me.pose;
    lead.since_release = 0;
    head(t, lead, me, ctx)
}

/// Alg 12–13: Followers and the Tail move into the cell of the one ahead.
pub(super) fn member(t: &mut Teslisma, lead: &mut Lead, me: &Me, ctx: &Context) -> Act {
    let behind = ctx.chains.behind[me.id as usize];
    let Some(a) = t.ahead else {
        t.role = Role::Head;
        return head(t, lead, me, ctx);
    };
    let ahead = ctx.member(a);
    match ahead {
        // Alg 12 line 5–6: the one ahead is an Idle Head; take over and avoid it.
        Some(m) if m.role == Role::Idle && me.sees(a) => return take_over(t, lead, me, ctx, Some(a)),
        Some(m) if m.role == Role::Reversing && me.sees(a) => {
            if behind.is_none() {
                // The Tail leads the turned chain out (Fig 6.9), facing away from it (its
                // own last heading may be any: a Tail just released has not moved yet).
                match NEIGHBOURS_8.iter().position(|&d| d == me.pose - m.pose).filter(|k| k % 2 == 0) {
                    Some(k) => t.wall.heading = k / 2,
                    None => t.wall = t.wall.reversed(),
                }
                return take_over(t, lead, me, ctx, None);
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
            return take_over(t, lead, me, ctx, None);
        }
        None => return take_over(t, lead, me, ctx, None),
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
        let (fillers, new_head) = ctx.release_plan(me.id);
        if from_tail < fillers {
            return Act::Fill;
        }
        if new_head == Some(from_tail) {
            return lead_rear(t, lead, me, ahead.hand);
        }
    }
    if ctx.splits_now(me.id) && from_tail + 1 == ctx.nnr(me.id) {
        return lead_rear(t, lead, me, ahead.hand);
    }
    // Alg 12's second teammate in sight: a member left behind turns Lost and says so, and
    // the Head then waits for it (see `head`).
    me.follow(ahead.pose, ctx.params.wall_moves)
}

/// Technique 2's split, and Technique 1's second agent (§6.2.4): the front of the rear part
/// of the chain heads a chain of its own, along the other wall so that it takes the branches
/// the first chain passes by.
fn lead_rear(t: &mut Teslisma, lead: &mut Lead, me: &Me, ahead: Hand) -> Act {
    let hand = match ahead {
        Hand::Left => Hand::Right,
        Hand::Right => Hand::Left,
    };
    t.wall = WallFollower { hand, ..t.wall };
    lead.release_point = me.pose;
    lead.since_release = 0;
    t.ahead = None;
    t.role = Role::Head;
    Act::Wait
}
