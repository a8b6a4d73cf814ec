//! The chain's behaviours on small hand-built fields (Fig 6.3–6.9, Alg 11–17, §6.2.6).

use std::sync::Arc;

use bevy::prelude::*;

use super::filler::Phase;
use super::{Role, Teslisma, TeslismaParams};
use crate::agent::{Agent, AgentState, Led, Pose};
use crate::field::{Field, Pos, files};
use crate::mother::GlobalMap;
use crate::strategy::Algorithm;
use crate::{RunConfig, Sim, StopRule};

fn sim(rows: &[&str], team: Vec<Algorithm>, tune: impl FnOnce(&mut TeslismaParams)) -> Sim {
    let mut config = RunConfig::new(team);
    config.stop = StopRule::TeamDone;
    config.max_steps = 20_000;
    tune(&mut config.params.teslisma);
    Sim::new(Arc::new(files::from_rows(rows).unwrap()), config, 7).unwrap()
}

/// Every TeSLiSMA agent: id, pose, state and its Teslisma, by id.
fn team(sim: &mut Sim) -> Vec<(u16, Pos, AgentState, Teslisma)> {
    let world = sim.world_mut();
    let mut q = world.query::<(&Agent, &Pose, &AgentState, &Teslisma)>();
    let mut all: Vec<_> = q.iter(world).map(|(a, p, s, t)| (a.id, p.0, *s, t.clone())).collect();
    all.sort_by_key(|a| a.0);
    all
}

fn entity(sim: &Sim, id: u16) -> Entity {
    sim.world().resource::<Field>().agent_entity(id).unwrap()
}

/// Puts agent `id` on the free cell `to` (a slip or a kidnap the chain did not see).
fn teleport(sim: &mut Sim, id: u16, to: Pos) {
    let e = entity(sim, id);
    let from = sim.world().get::<Pose>(e).unwrap().0;
    sim.world_mut().resource_mut::<Field>().move_agent(from, to, id);
    sim.world_mut().get_mut::<Pose>(e).unwrap().0 = to;
    sim.world_mut().get_mut::<crate::agent::BelievedPose>(e).unwrap().0 = to;
}

/// A chain: one front, every other member right behind the one it follows.
fn is_chain(members: &[&(u16, Pos, AgentState, Teslisma)]) -> bool {
    let heads = members.iter().filter(|m| m.3.role == Role::Head).count();
    heads == 1
        && members.iter().filter(|m| m.3.role != Role::Head).all(|m| {
            m.3.ahead.and_then(|a| members.iter().find(|o| o.0 == a)).is_some_and(|o| (o.1 - m.1).abs().max_element() == 1)
        })
}

/// The run ends with every cell covered, every agent back and its grid merged.
fn assert_done(sim: &mut Sim) {
    let outcome = sim.run();
    assert_eq!(outcome.stop_reason, Some(crate::sim::StopReason::TeamDone), "no deadlock: the team finishes");
    assert_eq!(outcome.coverage, 1.0);
    for (id, _, state, t) in team(sim) {
        assert!(state == AgentState::Docked && t.reported, "agent {id} is {state:?}, reported {}", t.reported);
    }
    assert_eq!(sim.world().resource::<GlobalMap>().visited_but_not_free(), 0);
}

/// An entrance room, and east of it a one-cell corridor to a dead end (north row first).
const CORRIDOR: [&str; 4] = ["@@@@@@@@@@@@@@", "...@@@@@@@@@@@", "..............", "...@@@@@@@@@@@"];

#[test]
fn a_chain_enters_a_one_cell_corridor_turns_in_its_dead_end_and_comes_out() {
    let mut sim = sim(&CORRIDOR, vec![Algorithm::Teslisma; 4], |_| {});
    let (mut inside, mut turned) = (false, false);
    for _ in 0..60 {
        sim.step();
        let all = team(&mut sim);
        let members: Vec<_> = all.iter().filter(|m| m.3.role.in_chain()).collect();
        inside |= members.len() == 4 && members.iter().all(|m| m.1.y == 1 && m.1.x >= 4) && is_chain(&members);
        turned |= all.iter().any(|m| m.3.role == Role::Reversing);
    }
    assert!(inside, "all four in the corridor as one chain");
    assert!(turned, "the chain turned in the dead end (Fig 6.9)");
    assert_done(&mut sim);
}

#[test]
fn a_stuck_head_hands_over_and_follows_again_as_tail() {
    // The Oracle, released first, stops at the victim and blocks the corridor's end.
    let rows = ["@@@@@@@@@@@@VV", "...@@@@@@@@@VV", "............@@", "...@@@@@@@@@@@"];
    let mut team_of = vec![Algorithm::Oracle];
    team_of.extend([Algorithm::Teslisma; 4]);
    let mut sim = sim(&rows, team_of, |_| {});
    let mut idle = None;
    let mut handed_over = false;
    let mut rejoined = false;
    for _ in 0..200 {
        sim.step();
        let all = team(&mut sim);
        if idle.is_none()
            && let Some(m) = all.iter().find(|m| m.3.role == Role::Idle)
        {
            idle = Some(m.0);
            assert_eq!(*sim.world().get::<Led>(entity(&sim, m.0)).unwrap(), Led::Purple);
        }
        if let Some(i) = idle {
            handed_over |= all.iter().any(|m| m.0 != i && m.3.avoid == Some(i));
            rejoined |= all.iter().any(|m| m.0 == i && m.3.role.in_chain() && m.3.ahead.is_some());
        }
    }
    assert!(idle.is_some(), "the Head blocked by the Oracle turns Idle (Alg 17)");
    assert!(handed_over, "the next agent heads the chain and treats the Idle one as a wall");
    assert!(rejoined, "the Idle one follows the chain again");
}

/// Five agents walking east along the north wall of a two-row field.
fn chain_of_five() -> Sim {
    let rows = ["..................................................", ".................................................."];
    let mut sim = sim(&rows, vec![Algorithm::Teslisma; 5], |p| p.spreading = super::Spreading::Technique2);
    for _ in 0..16 {
        sim.step();
    }
    let all = team(&mut sim);
    assert!(is_chain(&all.iter().collect::<Vec<_>>()), "{all:?}");
    sim
}

#[test]
fn a_broken_chain_reconnects_or_splits() {
    // Agent k is carried off the chain's path (a slip or kidnap it did not see), 1 cell or
    // 12 cells back. The chain must settle: nobody stays Lost, every member follows one in
    // sight, and behind the break fewer than 3 fill while 3 or more form a chain of their
    // own (Alg 16).
    for k in 1..5u16 {
        for back in [1, 12] {
            let mut sim = chain_of_five();
            let at = team(&mut sim)[k as usize].1;
            teleport(&mut sim, k, Pos::new((at.x - back).max(1), 0));
            sim.step();
            assert_eq!(team(&mut sim)[k as usize].3.role, Role::Lost, "agent {k} sees it is cut off");
            for _ in 0..10 {
                sim.step();
            }
            let all = team(&mut sim);
            let ctx = format!("agent {k} moved {back} back: {:?}", all.iter().map(|m| (m.0, m.1, m.3.role, m.3.ahead)).collect::<Vec<_>>());
            assert!(all.iter().all(|m| m.3.role != Role::Lost), "{ctx}");
            let members: Vec<_> = all.iter().filter(|m| m.3.role.in_chain()).collect();
            for m in &members {
                if let Some(a) = m.3.ahead {
                    let ahead = all.iter().find(|o| o.0 == a).unwrap();
                    assert!(ahead.3.role.in_chain() && (ahead.1 - m.1).abs().max_element() == 1, "{ctx}");
                }
            }
            let behind = 4 - k as usize;
            if back > 1 && behind < 3 {
                for m in &all[k as usize + 1..] {
                    assert!(m.3.role == Role::Filler && m.3.split_off, "{ctx}");
                }
            }
            if back > 1 && behind >= 3 {
                assert_eq!(all[k as usize + 1].3.role, Role::Head, "{ctx}");
            }
        }
    }
}

#[test]
fn a_filler_boxed_in_by_rubble_grows_its_frame() {
    // A corridor along the south edge under solid rubble: a 9×9 frame holds far less than
    // half of what it could explore.
    let mut rows = vec!["@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@"; 19];
    rows.push("..............................");
    let mut sim = sim(&rows, vec![Algorithm::Teslisma], |p| {
        p.local_frame = 9;
        p.frame_offset = 2;
    });
    let mut grew = 0;
    while sim.stopped().is_none() {
        sim.step();
        let t = &team(&mut sim)[0].3;
        if t.filler.phase != Phase::None {
            grew = grew.max(t.filler.growths);
        }
    }
    assert!(grew >= 1, "the frame grew");
    let t = &team(&mut sim)[0].3;
    assert_eq!(t.filler.phase, Phase::Done);
    assert!(t.filler.filled.0 > 0, "the rubble it cannot see into is filled as occupied");
    assert_eq!(sim.outcome().coverage, 1.0);
}
