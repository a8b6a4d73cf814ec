//! What a TeSLiSMA agent tells the mother and takes from her (§6.2.4–6.2.5): a docked agent,
//! or a Head that closed its loop at her, delivers its memory; a Filler shows her the frame it
//! works on, and one docked with its frame done awaits orders; sent in again, it travels to
//! its target along her route and fills a frame there.

use bevy::prelude::*;

use super::filler::{FillerState, Phase};
use super::{Docking, Role, Route, Teslisma};
use crate::agent::AgentState;
use crate::mother::{Delivery, Orders, Reporter};
use crate::strategy::edaea::Edaea;

/// Before the mother looks ([`crate::schedule::DispatchSet::Deliver`]).
pub(super) fn deliver(
    mut deliveries: MessageWriter<Delivery>,
    mut agents: Query<(Entity, &AgentState, &Teslisma, &FillerState, &mut Docking, &mut Reporter)>,
) {
    for (entity, state, t, filler, mut docking, mut reporter) in &mut agents {
        let docked = *state == AgentState::Docked && !docking.reported;
        if docked || docking.deliver {
            deliveries.write(Delivery { agent: entity, frame: filler.frame });
            docking.reported |= docked;
            docking.deliver = false;
        }
        let working = t.role == Role::Filler && matches!(filler.phase, Phase::Filling | Phase::Confirming | Phase::Travelling(_));
        reporter.set_if_neq(Reporter {
            awaiting_orders: docking.reported && filler.phase == Phase::Done,
            claim: filler.frame.filter(|_| working),
        });
    }
}

/// Sent in again: the doors to pass (the next last), a frame to fill at the target, and
/// EDAEA paused until it gets there.
pub(super) fn obey(mut orders: MessageReader<Orders>, mut agents: Query<(&mut FillerState, &mut Route, &mut Docking, &mut Edaea)>) {
    for order in orders.read() {
        let Ok((mut filler, mut route, mut docking, mut e)) = agents.get_mut(order.agent) else { continue };
        *filler = FillerState { phase: Phase::Travelling(order.target), frame: Some(order.frame), ..default() };
        docking.reported = false;
        route.0 = order.route.iter().rev().copied().collect();
        *e = Edaea::paused();
    }
}
