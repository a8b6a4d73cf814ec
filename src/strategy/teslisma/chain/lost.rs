//! Alg 14–16 and Fig 6.9: a member out of sight of the one ahead, a chain turning round, an
//! Idle Head joining again.

use super::super::{Lead, Role, Teslisma};
use super::head::take_over;
use super::member::chain_end;
use super::{Act, Context, Me};

/// Alg 15–16: out of sight of the one ahead (or a Head with nobody behind).
pub(super) fn lost(t: &mut Teslisma, lead: &mut Lead, me: &Me, ctx: &Context) -> Act {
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
    // The chain ahead stops once it sees the signal, a step after the break. Alg 16 moves
    // back once (the step it took when it saw the break) and then decides; the reading
    // `reconnect_steps` > 1 tries more steps, to where the one ahead was seen last and on
    // the way the chain went.
    if t.waited + 1 < ctx.params.reconnect_steps {
        t.waited += 1;
        return me.reconnect(t.last_seen, t.wall.heading);
    }
    // Not reconnected: fewer than 3 fill, more go on as a new chain (Alg 16).
    t.ahead = None;
    if ctx.chains.len[me.id as usize] - ctx.chains.rank[me.id as usize] < 3 {
        t.split_off = true;
        return Act::Fill;
    }
    take_over(t, lead, me, ctx, None)
}

/// Fig 6.9: the turn passes down the chain to the Tail, which leads out as the new Head;
/// once it does, every reversing member follows its former follower (all in the same step,
/// so the turned chain sets off together).
pub(super) fn reversing(t: &mut Teslisma, lead: &mut Lead, me: &Me, ctx: &Context) -> Act {
    let Some(b) = t.reverse_to else { return take_over(t, lead, me, ctx, None) };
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
    take_over(t, lead, me, ctx, None)
}

/// Alg 14: the Idle Head joins the end of a chain in sight; with nobody in sight, or after
/// waiting M′ steps, it fills.
pub(super) fn idle(t: &mut Teslisma, me: &Me, ctx: &Context) -> Act {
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
