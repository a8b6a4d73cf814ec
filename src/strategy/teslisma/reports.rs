//! What a TeSLiSMA agent tells the mother and takes from her (§6.2.4–6.2.5): a docked agent,
//! or a Head that closed its loop at her, delivers its memory; a Filler shows her the frame it
//! works on, and one docked with its frame done awaits orders; sent in again, it travels to
//! its target along her route and fills a frame there.

use bevy::prelude::*;

use super::filler::{FillerState, Phase};
use super::{Role, Teslisma};
use crate::agent::AgentState;
use crate::mother::{Delivery, Orders, Reporter};
use crate::strategy::edaea::Edaea;

/// Before the mother looks ([`crate::schedule::DispatchSet::Deliver`]).
pub(super) fn deliver(
    mut deliveries: MessageWriter<Delivery>,
    mut agents: Query<(Entity, &AgentState, &mut Teslisma, &mut Reporter)>,
) {
    for (entity, state, mut t, mut reporter) in &mut agents {
        let docked = *state == AgentState::Docked && !t.reported;
        if docked || t.deliver {
            deliveries.write(Delivery { agent: entity, frame: t.filler.frame });
            t.reported |= docked;
            t.deliver = false;
        }
        let working = t.role == Role::Filler && matches!(t.filler.phase, Phase::Filling | Phase::Travelling(_));
        reporter.set_if_neq(Reporter {
            awaiting_orders: t.reported && t.filler.phase == Phase::Done,
            claim: t.filler.frame.filter(|_| working),
        });
    }
}

/// Sent in again: the doors to pass (the next last), a frame to fill at the target, and
/// EDAEA paused until it gets there.
pub(super) fn obey(mut orders: MessageReader<Orders>, mut agents: Query<(&mut Teslisma, &mut Edaea)>) {
    for order in orders.read() {
        let Ok((mut t, mut e)) = agents.get_mut(order.agent) else { continue };
        t.filler = FillerState { phase: Phase::Travelling(order.target), frame: Some(order.frame), ..default() };
        t.reported = false;
        t.route = order.route.iter().rev().copied().collect();
        *e = Edaea::paused();
    }
}
