//! The Brownian random walk explorer (§3.1.3, Alg 4): memoryless, four directions, straight
//! segments whose lengths follow eq 3.1.

use bevy::prelude::*;
use rand::RngExt;

use crate::agent::{AgentRng, AgentState, Intent, Pose, Window};
use crate::brownian::segment_length;
use crate::field::{Field, NEIGHBOURS_4};
use crate::sim::{SimStep, StepSet};

pub(super) fn plugin(app: &mut App) {
    app.add_systems(SimStep, walk.in_set(StepSet::Decide));
}

/// Alg 4's state: the heading θ (a 4-neighbour index, E N W S) and the steps ω left in the
/// current segment.
#[derive(Component, Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct BrownianWalk {
    pub heading: Option<u8>,
    pub remaining: u32,
}

/// Alg 4 lines 5–12: keep going while the segment lasts and the cell ahead is free;
/// otherwise draw a new ω (eq 3.1) and a random free direction. A segment of ω makes ω moves.
/// With no free neighbour the agent waits and draws again next step.
fn walk(field: Res<Field>, mut agents: Query<(&Pose, &Window, &AgentState, &mut BrownianWalk, &mut AgentRng, &mut Intent)>) {
    let cap = field.map().width().max(field.map().height());
    for (pose, window, state, mut walk, mut rng, mut intent) in &mut agents {
        if *state != AgentState::Active {
            continue;
        }
        let heading = match walk.heading {
            Some(h) if walk.remaining > 0 && window.orthogonal(h as usize).is_open() => {
                walk.remaining -= 1;
                Some(h)
            }
            _ => {
                let AgentRng { rng, normal } = &mut *rng;
                let omega = segment_length(normal, rng, cap);
                let open = (0..4u8).filter(|&d| window.orthogonal(d as usize).is_open());
                let (mut options, mut n) = ([0u8; 4], 0);
                for d in open {
                    options[n] = d;
                    n += 1;
                }
                if n == 0 {
                    walk.heading = None;
                    walk.remaining = 0;
                    None
                } else {
                    let h = options[rng.random_range(0..n as u32) as usize];
                    walk.heading = Some(h);
                    walk.remaining = omega - 1;
                    Some(h)
                }
            }
        };
        intent.0 = heading.map(|h| pose.0 + NEIGHBOURS_4[h as usize]);
    }
}
