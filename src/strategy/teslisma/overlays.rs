//! TeSLiSMA's overlays (`--overlays chain,frames,pebbles`, the app's Overlays section): the
//! Fillers' local frames, the chains and the Pebbles, drawn over the field in that order.

use bevy::prelude::*;

use super::{FillerState, Role, Teslisma};
use crate::agent::{Agent, Pose};
use crate::canvas::{Rgba, Sketch};
use crate::field::Pos;
use crate::memory::{Memories, MemorySlot, OCCUPIED, UNKNOWN};
use crate::strategy::StrategyOverlay;

/// A link of a chain, from a member to the one it follows.
pub const CHAIN_LINK: Rgba = [255, 0, 200, 255];
/// The ring round a chain's Head.
pub const HEAD_RING: Rgba = [150, 0, 0, 255];
/// The border of a Filler's local frame (§6.2.3).
pub const FILLER_FRAME: Rgba = [0, 160, 160, 255];
/// The ring round a Pebble (§6.3.2).
pub const PEBBLE_RING: Rgba = [0, 0, 0, 255];

/// In drawing order: the chains' links over the frames, the rings over both.
pub(crate) const OVERLAYS: [StrategyOverlay; 3] = [
    StrategyOverlay {
        name: "frames",
        label: "Fillers' local frames",
        draw: frames,
        colours: &[("frame, and a cell filled in behind a virtual wall", FILLER_FRAME)],
    },
    StrategyOverlay {
        name: "chain",
        label: "TeSLiSMA's chains (links, the Head ringed)",
        draw: chain,
        colours: &[("link to the member ahead", CHAIN_LINK), ("the Head", HEAD_RING)],
    },
    StrategyOverlay { name: "pebbles", label: "Pebbles", draw: pebbles, colours: &[("Pebble", PEBBLE_RING)] },
];

/// A TeSLiSMA agent as the overlays see it.
struct Member {
    id: u16,
    at: Pos,
    role: Role,
    ahead: Option<u16>,
    frame: Option<(Pos, Pos)>,
    slot: Option<usize>,
}

fn members(world: &mut World) -> Vec<Member> {
    let mut members: Vec<Member> = world
        .query::<(&Agent, &Pose, &Teslisma, Option<&FillerState>, Option<&MemorySlot>)>()
        .iter(world)
        .map(|(a, p, t, f, m)| Member {
            id: a.id,
            at: p.0,
            role: t.role,
            ahead: t.ahead,
            frame: f.and_then(|f| f.frame),
            slot: m.map(|m| m.0),
        })
        .collect();
    members.sort_by_key(|m| m.id);
    members
}

/// Each Filler's M′×M′ local frame (§6.2.3), its border, and the cells its memory has filled
/// in behind a virtual wall (0.75, Fig 6.11), dotted.
fn frames(world: &mut World, sketch: &mut Sketch) {
    let members = members(world);
    let memories = world.get_resource::<Memories>();
    for m in &members {
        let (Role::Filler, Some((first, past))) = (m.role, m.frame) else { continue };
        sketch.border(first, past - IVec2::ONE, FILLER_FRAME);
        let Some(memory) = m.slot.and_then(|s| memories?.0.get(s)) else { continue };
        for y in first.y..past.y {
            for x in first.x..past.x {
                let p = IVec2::new(x, y);
                // A filled-in guess: more likely rubble than not, never sensed.
                if (UNKNOWN + 0.01..OCCUPIED).contains(&memory.occupancy(p)) {
                    sketch.dot(p, FILLER_FRAME);
                }
            }
        }
    }
}

/// The chains (§6.2.1): a link from each member to the one it follows, the Head ringed.
fn chain(world: &mut World, sketch: &mut Sketch) {
    let members = members(world);
    for m in members.iter().filter(|m| m.role.in_chain()) {
        if let Some(ahead) = m.ahead.and_then(|id| members.iter().find(|n| n.id == id)) {
            sketch.line(m.at, ahead.at, CHAIN_LINK);
        }
        if m.role == Role::Head {
            sketch.border(m.at, m.at, HEAD_RING);
        }
    }
}

/// Pebbles, ringed (§6.3.2).
fn pebbles(world: &mut World, sketch: &mut Sketch) {
    for m in members(world).iter().filter(|m| m.role == Role::Pebble) {
        sketch.border(m.at, m.at, PEBBLE_RING);
    }
}
