//! RF communication (§6.3.1), optional (`rf_range`, off by default: RF inside rubble is
//! unreliable, §2). Whenever two agents in the field are within radio range they merge their
//! local grids by the Bayesian rule ([`MemoryGrid::merge_from`]). When three or more Fillers
//! meet within range they negotiate a Link: the one with the least battery left keeps
//! filling, and two others form a chain — the smaller id as Head, the other as its Tail —
//! that goes on wall-following from there.

use bevy::prelude::*;

use crate::strategy::StrategyParams;

use super::filler::{FillerState, Phase};
use super::wall::{Hand, WallFollower};
use super::{Lead, Role, Teslisma};
use crate::agent::{Agent, AgentState, Battery, Pose, StepsTaken, Window};
use crate::field::Pos;
use crate::memory::{Memories, MemoryGrid, MemorySlot};

fn in_range(a: Pos, b: Pos, range: u32) -> bool {
    (a - b).abs().max_element() <= range as i32
}

/// Every pair of agents in the field within range merges grids, both ways (each takes what
/// the other knew before this exchange). A Filler that has filled its frame automatically
/// sends nothing: its filled-in rubble is a guess that would read as sensed.
pub(super) fn merge(
    params: Res<StrategyParams>,
    mut memories: ResMut<Memories>,
    agents: Query<(&Pose, &MemorySlot, &AgentState, &FillerState)>,
) {
    let range = params.teslisma.rf_range;
    if range == 0 {
        return;
    }
    let mut here: Vec<(Pos, usize, bool)> =
        agents.iter().filter(|a| a.2.is_in_field()).map(|(p, s, _, f)| (p.0, s.0, f.phase != Phase::Done)).collect();
    here.sort_by_key(|a| a.1);
    for i in 0..here.len() {
        for j in i + 1..here.len() {
            let ((a, sa, sends_a), (b, sb, sends_b)) = (here[i], here[j]);
            if sa == sb || !in_range(a, b, range) {
                continue;
            }
            let before: MemoryGrid = memories.0[sa].clone();
            let (left, right) = memories.0.split_at_mut(sb);
            if sends_b {
                left[sa].merge_from(&right[0]);
            }
            if sends_a {
                right[0].merge_from(&before);
            }
        }
    }
}

/// What the negotiation sees of a Filler.
struct Candidate {
    id: u16,
    pose: Pos,
    /// Battery left (a step budget's rest, else fewer steps taken is more battery).
    battery: i64,
}

/// §6.3.1's negotiation among Fillers within range of each other: of every three, in id
/// order, the one with the least battery goes on filling; the other two, if they see each
/// other, leave their frames as a chain of two.
pub(super) fn negotiate(
    params: Res<StrategyParams>,
    mut memories: ResMut<Memories>,
    mut agents: Query<(
        &Agent,
        &Pose,
        &Window,
        &AgentState,
        &MemorySlot,
        &StepsTaken,
        Option<&Battery>,
        &mut Teslisma,
        &mut Lead,
        &mut FillerState,
    )>,
) {
    let range = params.teslisma.rf_range;
    if range == 0 {
        return;
    }
    let mut fillers: Vec<Candidate> = agents
        .iter()
        .filter(|(.., state, _, _, _, t, _, f)| **state == AgentState::Active && t.role == Role::Filler && f.phase == Phase::Filling)
        .map(|(a, pose, _, _, _, steps, battery, ..)| Candidate {
            id: a.id,
            pose: pose.0,
            battery: battery.map_or(-(steps.0 as i64), |b| b.0 as i64 - steps.0 as i64),
        })
        .collect();
    fillers.sort_by_key(|c| c.id);
    let mut linked: Vec<(u16, u16)> = Vec::new();
    let mut used = vec![false; fillers.len()];
    for i in 0..fillers.len() {
        if used[i] {
            continue;
        }
        let group: Vec<usize> = std::iter::once(i)
            .chain((i + 1..fillers.len()).filter(|&j| !used[j] && in_range(fillers[i].pose, fillers[j].pose, range)))
            .take(3)
            .collect();
        if group.len() < 3 || !group.iter().all(|&a| group.iter().all(|&b| in_range(fillers[a].pose, fillers[b].pose, range))) {
            continue;
        }
        let keeps = *group.iter().min_by_key(|&&k| (fillers[k].battery, fillers[k].id)).expect("three");
        let pair: Vec<usize> = group.iter().copied().filter(|&k| k != keeps).collect();
        let (head, tail) = (&fillers[pair[0]], &fillers[pair[1]]);
        if (head.pose - tail.pose).abs().max_element() > 1 {
            continue;
        }
        group.iter().for_each(|&k| used[k] = true);
        linked.push((head.id, tail.id));
    }
    for (head, tail) in linked {
        for (agent, pose, window, _, slot, _, _, mut t, mut lead, mut filler) in &mut agents {
            if agent.id != head && agent.id != tail {
                continue;
            }
            memories.0[slot.0].set_frame(None);
            *filler = FillerState::default();
            t.links += 1;
            lead.since_release = 0;
            if agent.id == head {
                t.role = Role::Head;
                t.ahead = None;
                t.wall = WallFollower::start(window, Hand::Left, params.teslisma.wall_moves);
                t.previous = None;
                lead.release_point = pose.0;
            } else {
                t.role = Role::Tail;
                t.ahead = Some(head);
                t.last_seen = None;
            }
        }
    }
}
