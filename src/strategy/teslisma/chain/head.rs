//! Alg 11 and 17: the Head follows the wall, releases Fillers, turns its chain, hands over.

use super::super::Role;
use super::super::wall::{WallFollower, WallStep};
use super::super::{Lead, Teslisma};
use super::{Act, Context, MAX_REVERSALS, Me, chebyshev};
use crate::field::NEIGHBOURS_8;

/// Alg 11: the Head follows the wall while the one behind it is in sight.
pub(super) fn head(t: &mut Teslisma, lead: &mut Lead, me: &Me, ctx: &Context) -> Act {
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
        && step == WallFollower::start(me.window, t.wall.hand, t.wall.moves).next(me.window, |_| false).0
    {
        return Act::DeliverAndFill;
    }
    // Back in a state of its walk (cell and heading) it was in before: wall following is
    // deterministic, so the wall it follows is a closed loop (an island of rubble, or the
    // whole field) that it has walked once — the loop is closed (§6.2.1) and the Head fills;
    // the next member leads on. The state is re-anchored after 1, 2, 4 … steps led (Brent),
    // which finds any loop the walk enters, not only one through where it began.
    let here = (me.pose, t.wall.heading);
    match &mut lead.lap {
        Some((p, h, led, at)) if (*p, *h) == here && *led > *at => {
            lead.lap = None;
            return Act::Fill;
        }
        Some((p, h, led, at)) if *led > *at && led.is_power_of_two() => (*p, *h, *at) = (here.0, here.1, *led),
        Some(_) => {}
        None => lead.lap = Some((here.0, here.1, 0, 0)),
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
        lead.reversals = 0;
    }
    if ctx.releases_now(me.id) {
        lead.since_release = 0;
    } else {
        lead.since_release += 1;
    }
    if ctx.splits_now(me.id) {
        lead.release_point = me.pose;
    }
    if ctx.drops_pebble_now(me.id) {
        lead.since_pebble = 0;
    } else {
        lead.since_pebble += 1;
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
                    if lead.reversals >= MAX_REVERSALS {
                        lead.reversals = 0;
                        return Act::Fill;
                    }
                    lead.reversals += 1;
                    t.role = Role::Reversing;
                    t.reverse_to = behind;
                    Act::Wait
                }
                // Its own chain ahead of it: the chain fills a ring of cells round an island
                // of rubble, and the Head would only hand over to the next member in the
                // same ring — the loop is closed (§6.2.1), the Head fills.
                Some(id) if ctx.chains.front.get(id as usize) == Some(&me.id) => Act::Fill,
                Some(id) => {
                    // A teammate in the way: wait for it to leave; stuck, hand over (Alg 17).
                    t.waited += 1;
                    if t.waited > ctx.patience {
                        t.waited = 0;
                        if ctx.home_bound.contains(&id) {
                            // A teammate walking home (or lost) has the right of way (§5.6:
                            // "priority to returning robots"): the Head walks round it as
                            // round a wall, and its chain follows it out of the way.
                            t.avoid = Some(id);
                        } else {
                            t.role = Role::Idle;
                        }
                        Act::Wait
                    } else {
                        Act::MoveTo(target)
                    }
                }
                None => {
                    if let Some(lap) = &mut lead.lap {
                        lap.2 += 1;
                    }
                    Act::MoveTo(target)
                }
            }
        }
    }
}

/// A member becomes the Head (the Head ahead of it left, turned Idle, or the chain turned).
pub(super) fn take_over(t: &mut Teslisma, lead: &mut Lead, me: &Me, ctx: &Context, avoid: Option<u16>) -> Act {
    t.role = Role::Head;
    t.ahead = None;
    t.avoid = avoid;
    t.waited = 0;
    head(t, lead, me, ctx)
}
