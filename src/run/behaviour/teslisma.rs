//! TeSLiSMA's chain's behaviours on small hand-built fields (Fig 6.3–6.9, Alg 11–17, §6.2.6).

use std::sync::Arc;

use bevy::prelude::*;

use crate::agent::{Agent, AgentState, Led, Pose};
use crate::field::{Field, Pos, files};
use crate::memory::{Memories, MemorySlot};
use crate::mother::{GlobalMap, TeamCoverage};
use crate::strategy::Algorithm;
use crate::strategy::teslisma::filler::Phase;
use crate::strategy::teslisma::{Docking, FillerDone, FillerState, Role, Teslisma, TeslismaParams};
use crate::{RunConfig, Sim, StopRule};

pub(crate) fn sim(rows: &[&str], team: Vec<Algorithm>, tune: impl FnOnce(&mut TeslismaParams)) -> Sim {
    let mut config = RunConfig::new(team);
    config.stop = StopRule::TeamDone;
    config.max_steps = 20_000;
    tune(&mut config.params.teslisma);
    Sim::new(Arc::new(files::from_rows(rows).unwrap()), config, 7).unwrap()
}

/// A TeSLiSMA agent as a test sees it: id, pose, state, its chain state, Filler task and
/// hand-over to the mother.
pub(crate) type Seen = (u16, Pos, AgentState, Teslisma, FillerState, Docking);

/// Every TeSLiSMA agent, by id.
pub(crate) fn team(sim: &mut Sim) -> Vec<Seen> {
    let world = sim.world_mut();
    let mut q = world.query::<(&Agent, &Pose, &AgentState, &Teslisma, &FillerState, &Docking)>();
    let mut all: Vec<_> = q.iter(world).map(|(a, p, s, t, f, d)| (a.id, p.0, *s, t.clone(), *f, *d)).collect();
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
fn is_chain(members: &[&Seen]) -> bool {
    let heads = members.iter().filter(|m| m.3.role == Role::Head).count();
    heads == 1
        && members
            .iter()
            .filter(|m| m.3.role != Role::Head)
            .all(|m| m.3.ahead.and_then(|a| members.iter().find(|o| o.0 == a)).is_some_and(|o| (o.1 - m.1).abs().max_element() == 1))
}

/// The run ends with every cell covered, every agent back and its grid merged, and the
/// mother's map holds every cell stood on as free.
fn assert_done(sim: &mut Sim) {
    let outcome = sim.run();
    assert_eq!(outcome.stop_reason, Some(crate::schedule::StopReason::TeamDone), "no deadlock: the team finishes");
    assert_eq!(outcome.coverage, 1.0);
    for (id, _, state, _, _, docking) in team(sim) {
        assert!(state == AgentState::Docked && docking.reported, "agent {id} is {state:?}, reported {}", docking.reported);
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
fn chain_of_five(reconnect_steps: u32) -> Sim {
    let rows = ["..................................................", ".................................................."];
    let mut sim = sim(&rows, vec![Algorithm::Teslisma; 5], |p| {
        p.spreading = crate::strategy::teslisma::Spreading::Technique2;
        p.reconnect_steps = reconnect_steps;
    });
    for _ in 0..16 {
        sim.step();
    }
    let all = team(&mut sim);
    assert!(is_chain(&all.iter().collect::<Vec<_>>()), "{all:?}");
    sim
}

/// A chain of five whose agent `k` is carried `back` cells off its path (a slip or kidnap it
/// did not see); after a step it has seen it is cut off.
fn broken_chain(reconnect_steps: u32, k: u16, back: i32) -> Sim {
    let mut sim = chain_of_five(reconnect_steps);
    let at = team(&mut sim)[k as usize].1;
    teleport(&mut sim, k, Pos::new((at.x - back).max(1), 0));
    sim.step();
    assert_eq!(team(&mut sim)[k as usize].3.role, Role::Lost, "agent {k} sees it is cut off");
    sim
}

#[test]
fn a_broken_chain_decides_after_the_one_step_alg_16_allows() {
    // Agent k is carried off the chain's path: 1 cell back its step toward the one ahead
    // may bring it in sight again (unless the one behind takes the cell first); 12 cells
    // back it cannot, and it then leads its part of the chain on (3 or more agents) or
    // fills (fewer), Alg 16 line 4–9 — after one step, never more.
    let mut reconnected = 0;
    for k in 1..5u16 {
        for back in [1, 12] {
            let mut sim = broken_chain(1, k, back);
            sim.step();
            let me = &team(&mut sim)[k as usize].3;
            let part = 5 - k as usize;
            let decided = if part >= 3 { Role::Head } else { Role::Filler };
            let back_in = matches!(me.role, Role::Follower | Role::Tail);
            assert!(me.role == decided || (back == 1 && back_in), "agent {k} {back} back, {part} in its part: {:?}", me.role);
            reconnected += back_in as u32;
        }
    }
    assert!(reconnected >= 1, "a member one cell off reconnects in its one step: {reconnected} of 4");
}

#[test]
fn a_broken_chain_reconnects_or_splits() {
    // Agent k is carried off the chain's path (a slip or kidnap it did not see), 1 cell or
    // 12 cells back. The chain must settle: nobody stays Lost, every member follows one in
    // sight, and behind the break fewer than 3 fill while 3 or more form a chain of their
    // own (Alg 16). With the reading of four steps to reconnect, the member behind the
    // break leads that chain.
    for k in 1..5u16 {
        for back in [1, 12] {
            let mut sim = broken_chain(4, k, back);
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
    let (mut grew, mut widest) = (0, 0);
    while sim.stopped().is_none() {
        sim.step();
        let filler = team(&mut sim)[0].4;
        if filler.phase != Phase::None {
            grew = grew.max(filler.growths);
            widest = widest.max(filler.frame.map_or(0, |(lo, end)| (end - lo).x));
        }
    }
    // §6.2.6 (l.1897): under half its 9×9 frame explored, it grows by 10 cells and goes on.
    assert!(grew >= 1 && widest >= 19, "the frame grew from 9 to {widest} cells wide");
    let filler = team(&mut sim)[0].4;
    assert_eq!(filler.phase, Phase::Done);
    assert!(filler.filled.0 > 0, "the rubble it cannot see into is filled as occupied");
    assert_eq!(sim.outcome().coverage, 1.0);
}

/// An open 24×7 room.
const ROOM: [&str; 7] = ["........................"; 7];

/// `filler-done=known`, the default (Alg 8 l.1616, "ogm is completed"): in an open room a
/// lone Filler's frame is known all over — every cell sensed — long before it has stood on
/// every free cell, and it is done then; under `stood-on` it goes on until it has stood on
/// them all.
#[test]
fn a_filler_is_done_when_its_frame_is_known_by_default() {
    let run = |done: Option<FillerDone>| {
        let mut config = RunConfig::new(vec![Algorithm::Teslisma]);
        (config.stop, config.max_steps) = (StopRule::TeamDone, 5000);
        config.params.teslisma.local_frame = 12;
        if let Some(done) = done {
            config.params.teslisma.filler_done = done;
        }
        let mut sim = Sim::new(Arc::new(files::from_rows(&ROOM).unwrap()), config, 7).unwrap();
        // Free cells of its frame never stood on, on the step before it was done.
        let (mut unvisited, mut was) = (usize::MAX, 0);
        while sim.stopped().is_none() {
            sim.step();
            let world = sim.world_mut();
            let (slot, filler) = world.query::<(&MemorySlot, &FillerState)>().single(world).map(|(s, f)| (*s, *f)).unwrap();
            let memory = &world.resource::<Memories>().0[slot.0];
            if filler.phase == Phase::Done {
                unvisited = unvisited.min(was);
            } else if filler.phase == Phase::Filling {
                was = memory.frame_cells().filter(|&p| memory.is_free(p) && memory.visits(p) == 0).count();
            }
        }
        let filler = team(&mut sim)[0].4;
        (filler.phase, unvisited)
    };
    assert_eq!(run(Some(FillerDone::StoodOn)), (Phase::Done, 0), "stood-on: every free cell of the frame stood on");
    let (phase, unvisited) = run(None);
    assert!(phase == Phase::Done && unvisited > 0, "known: done with {unvisited} cells of its frame never stood on");
}

/// A lone EDAEA agent keeps Ch 5's end whatever `filler-done` says: in the same room it
/// stands on every free cell before it is done (eq 4.1's visited cells).
#[test]
fn a_lone_edaea_agent_is_done_only_when_it_has_stood_on_every_free_cell() {
    for done in [FillerDone::Known, FillerDone::StoodOn] {
        let mut config = RunConfig::new(vec![Algorithm::Edaea]);
        (config.stop, config.max_steps, config.params.teslisma.filler_done) = (StopRule::TeamDone, 5000, done);
        let mut sim = Sim::new(Arc::new(files::from_rows(&ROOM).unwrap()), config, 7).unwrap();
        let outcome = sim.run();
        assert_eq!(outcome.stop_reason, Some(crate::schedule::StopReason::TeamDone), "{done:?}");
        assert_eq!(outcome.coverage, 1.0, "{done:?}: every free cell stood on");
    }
}

/// `team-coverage=mother-map`, the default: a TeSLiSMA team's coverage is the reachable cells
/// its mother's merged map holds free — nothing before the first delivery, all of the room
/// once the Fillers are home — where `stood-on` counts cells as agents stand on them.
#[test]
fn a_reporting_teams_coverage_is_what_its_mothers_map_holds() {
    let run = |coverage: Option<TeamCoverage>| {
        let mut config = RunConfig::new(vec![Algorithm::Teslisma; 4]);
        (config.stop, config.max_steps, config.trace_every) = (StopRule::TeamDone, 5000, Some(1));
        if let Some(coverage) = coverage {
            config.params.teslisma.coverage = coverage;
        }
        let mut sim = Sim::new(Arc::new(files::from_rows(&ROOM).unwrap()), config, 7).unwrap();
        let outcome = sim.run();
        let world = sim.world();
        let global = world.resource::<GlobalMap>();
        let field = world.resource::<Field>();
        let first_report = global.reports.first().map(|r| r.step).expect("a delivery");
        let mapped = global.mapped(|p| field.is_reachable(p));
        (outcome, first_report, mapped)
    };
    let (by_map, first, mapped) = run(None);
    assert_eq!(by_map.covered_cells, mapped, "the count is the map's");
    assert_eq!(by_map.coverage, 1.0, "the whole room is in her map at the end");
    let before = |o: &crate::metrics::RunOutcome| o.coverage_trace.iter().filter(|s| s.0 < first).map(|s| s.1).max().unwrap_or(0);
    assert_eq!(before(&by_map), 0, "nothing counts before the first delivery (step {first})");
    let (stood, first, _) = run(Some(TeamCoverage::StoodOn));
    assert!(before(&stood) > 0, "stood-on counts cells before the first delivery (step {first})");
    assert!(by_map.coverage_steps[4].unwrap() > stood.coverage_steps[4].unwrap_or(0), "full once delivered, not once stood on");
}

/// A generated 50×50 field (Alg 1) and a team of 10 that leaves 20 % as Pebbles.
fn pebbled(seed: u64, kidnap: bool) -> Sim {
    use crate::field::{GeneratorParams, generate};
    let field = generate(&GeneratorParams { victims: 1, generators: 2, ..GeneratorParams::new(50, 50) }, seed).unwrap().field;
    let mut config = RunConfig::new(vec![Algorithm::Teslisma; 10]);
    config.stop = StopRule::TeamDone;
    config.max_steps = 20_000;
    config.params.teslisma.pebbles = 0.2;
    // Pebbles and kidnaps are what these test; the full coverage they assert comes from
    // sending Fillers in again (`redispatch=on`, l.1913).
    config.params.teslisma.redispatch = true;
    if kidnap {
        // The kidnap systems; the kidnap itself is done by hand.
        config.errors.kidnap = Some(crate::memory::Kidnap { step: u64::MAX, agent: 0, records: 10, draw: None });
    }
    Sim::new(Arc::new(field), config, seed).unwrap()
}

#[test]
fn the_chain_leaves_pebbles_by_the_wall_that_stay_put_and_come_home_last() {
    let mut dropped = 0;
    for seed in 0..10 {
        let mut sim = pebbled(seed, false);
        let mut seen: Vec<(u16, Pos)> = Vec::new();
        while sim.stopped().is_none() {
            sim.step();
            for (id, pose, state, t, ..) in team(&mut sim) {
                if t.role != Role::Pebble || state != AgentState::Active {
                    continue;
                }
                assert_eq!(*sim.world().get::<Led>(entity(&sim, id)).unwrap(), Led::White);
                match seen.iter().find(|s| s.0 == id) {
                    Some(&(_, at)) => assert_eq!(at, pose, "a Pebble stays where it was left"),
                    None => {
                        let window = *sim.world().get::<crate::agent::Window>(entity(&sim, id)).unwrap();
                        assert!(
                            crate::strategy::teslisma::pebble::can_rest(&window),
                            "field {seed}: Pebble {id} at {pose} blocks a way or is off the wall"
                        );
                        seen.push((id, pose));
                    }
                }
            }
        }
        assert!(seen.len() <= 2, "field {seed}: at most pna = 20 % of 10: {seen:?}");
        dropped += seen.len();
        assert_done(&mut sim);
    }
    assert!(dropped >= 5, "the chains left {dropped} Pebbles on 10 fields");
}

#[test]
fn a_kidnapped_filler_stops_mapping_follows_the_wall_and_relocalises_at_a_pebble_or_teammate() {
    use crate::agent::{BelievedPose, Window};
    use crate::memory::{KidnapLog, Memories};
    let (mut recovered, mut helped) = (0, 0);
    for seed in 0..16 {
        let mut sim = pebbled(seed, true);
        // Run until a Pebble stands and some Filler is filling out of everyone's sight.
        let victim = loop {
            sim.step();
            if sim.stopped().is_some() {
                break None;
            }
            let all = team(&mut sim);
            if !all.iter().any(|m| m.3.role == Role::Pebble) {
                continue;
            }
            let alone = all.iter().find(|m| {
                m.3.role == Role::Filler
                    && m.4.phase == Phase::Filling
                    && m.2 == AgentState::Active
                    && sim.world().get::<Window>(entity(&sim, m.0)).unwrap().0.iter().all(|c| c.agent_id().is_none())
            });
            if let Some(m) = alone {
                break Some(m.0);
            }
        };
        let Some(victim) = victim else {
            // No Filler was ever alone with a Pebble standing: nobody is kidnapped, and the
            // team still finishes.
            assert_eq!(sim.outcome().stop_reason, Some(crate::schedule::StopReason::TeamDone), "field {seed}");
            continue;
        };
        let e = entity(&sim, victim);
        let pose = sim.world().get::<Pose>(e).unwrap().0;
        sim.world_mut().get_mut::<BelievedPose>(e).unwrap().0 = pose + Pos::new(if pose.x >= 3 { -3 } else { 3 }, 0);
        let now = sim.steps();
        *sim.world_mut().resource_mut::<KidnapLog>() = KidnapLog { step: now, draw: 0, agent: Some(victim), recovered_after: None };
        let cells = |sim: &Sim| {
            let memory = &sim.world().resource::<Memories>().0[victim as usize];
            (0..50).flat_map(|y| (0..50).map(move |x| Pos::new(x, y))).map(|p| memory.recorded_occupancy(p)).collect::<Vec<_>>()
        };
        let before = cells(&sim);
        while sim.world().resource::<KidnapLog>().lost(victim) && sim.steps() < now + 2000 {
            let now_cells = cells(&sim);
            let diff: Vec<_> =
                (0..2500).filter(|&i| now_cells[i] != before[i]).map(|i| (i % 50, i / 50, before[i], now_cells[i])).take(5).collect();
            // (EDAEA's belief matching may still move a recorded visit, §5.7.)
            assert!(diff.is_empty(), "field {seed}: a lost agent senses nothing: {diff:?} at step {} of {now}", sim.steps());
            sim.step();
        }
        let after = sim.world().resource::<KidnapLog>().recovered_after;
        assert!(after.is_some_and(|s| s >= 1), "field {seed}: it re-localises, out of sight at first: {after:?}");
        assert_eq!(sim.world().get::<Pose>(e).unwrap().0, sim.world().get::<BelievedPose>(e).unwrap().0, "field {seed}");
        helped += sim.world().get::<Window>(e).unwrap().0.iter().any(|c| c.agent_id().is_some()) as usize;
        recovered += 1;
        // Not assert_done: a visit EDAEA's belief matching moved while the agent was lost
        // may be merged onto rubble, and a cell it walked then may stay uncovered — a kidnap
        // does cost the map. Every team comes home.
        let outcome = sim.run();
        assert_eq!(outcome.stop_reason, Some(crate::schedule::StopReason::TeamDone), "field {seed}: {} steps", outcome.steps);
        assert!(outcome.coverage > 0.99, "field {seed}: {}", outcome.coverage);
        let states: Vec<_> = team(&mut sim).iter().map(|m| m.2).collect();
        assert!(states.iter().all(|&s| s == AgentState::Docked), "field {seed}: {states:?}");
    }
    assert!(recovered >= 5, "{recovered} of 16 fields had a lone Filler to kidnap");
    assert!(helped * 2 >= recovered, "{helped} of {recovered} re-localised by a Pebble or teammate in sight");
}

/// Where Fillers started filling, in the order they did, on a corridor two rows high along
/// which a team of `agents` walks east: the merging point, the Heads of the team then, and
/// the frame it was given.
pub(crate) fn drops(
    agents: usize,
    length: usize,
    steps: usize,
    tune: impl FnOnce(&mut TeslismaParams),
) -> (Vec<Pos>, Vec<usize>, Vec<(Pos, Pos)>) {
    let row = ".".repeat(length);
    let mut sim = sim(&[row.as_str(), row.as_str()], vec![Algorithm::Teslisma; agents], tune);
    let (mut at, mut heads, mut frames) = (Vec::new(), Vec::new(), Vec::new());
    let mut filling = vec![false; agents];
    for _ in 0..steps {
        sim.step();
        let all = team(&mut sim);
        for m in &all {
            if m.4.phase == Phase::Filling && !filling[m.0 as usize] {
                filling[m.0 as usize] = true;
                at.push(m.4.merging_point.unwrap());
                heads.push(all.iter().filter(|o| o.3.role == Role::Head).count());
                frames.push(m.4.frame.unwrap());
            }
        }
    }
    (at, heads, frames)
}

#[test]
fn a_filler_is_not_dropped_where_its_frame_is_claimed() {
    // nns = 20 and 60-wide frames: the Tail leaves about 22 cells after the last drop, where
    // its frame would share (60 − 22)/60 = 63 % with the last one; the chain carries it on
    // until no more than half is claimed (30 cells on). Without the rule it drops there.
    let tune = |claimed: f64| {
        move |p: &mut TeslismaParams| {
            (p.local_frame, p.min_release_steps, p.max_release_steps, p.release_pair, p.claimed_share) = (60, 20, 20, false, claimed);
        }
    };
    let gaps = |at: &[Pos]| at.windows(2).map(|w| (w[1].x - w[0].x).abs()).collect::<Vec<_>>();
    let (distributed, ..) = drops(4, 150, 120, tune(0.5));
    let (anywhere, ..) = drops(4, 150, 120, tune(1.0));
    // The first three are released Tails (the last Head, alone, fills where it stands).
    assert!(distributed.len() >= 3 && anywhere.len() >= 3, "{distributed:?} {anywhere:?}");
    assert!(gaps(&distributed[..3]).iter().all(|&g| g >= 30), "{distributed:?}");
    assert!(gaps(&anywhere[..3]).iter().all(|&g| g < 25), "{anywhere:?}");
}

#[test]
fn a_filler_walks_round_a_sealed_block_before_it_fills_it() {
    // A room with a 3×3 block of rubble whose centre no window ever shows: a sealed area.
    let rows = [".........", ".........", "...@@@...", "...@@@...", "...@@@...", ".........", "........."];
    for confirm in [true, false] {
        let mut sim = sim(&rows, vec![Algorithm::Teslisma], |p| p.confirm_sealed = confirm);
        let mut walked = false;
        while sim.stopped().is_none() {
            sim.step();
            walked |= team(&mut sim)[0].4.phase == Phase::Confirming;
        }
        let filler = team(&mut sim)[0].4;
        assert_eq!(walked, confirm, "the wall walk (§6.2.3) is taken exactly when the rule is on");
        assert!(filler.confirmed == confirm && filler.filled.0 >= 1, "the centre is then filled as rubble: {filler:?}");
        assert_done(&mut sim);
    }
}

/// Two agents in a room: the second, once released, is made lost by hand — its belief five
/// cells off and no way home (as `walk_home` leaves it) — right beside the first.
fn lost_beside_a_teammate(relocalise: bool) -> (Sim, Pos) {
    use crate::agent::BelievedPose;
    let rows = [".........", ".........", ".........", "........."];
    let mut sim = sim(&rows, vec![Algorithm::Teslisma; 2], |p| p.relocalise_lost = relocalise);
    for _ in 0..6 {
        sim.step();
    }
    let first = team(&mut sim)[0].1;
    let beside = [Pos::new(1, 0), Pos::new(-1, 0), Pos::new(0, 1), Pos::new(0, -1)]
        .map(|d| first + d)
        .into_iter()
        .find(|&p| p.x >= 0 && p.y >= 0 && p.x < 9 && p.y < 4 && sim.world().resource::<Field>().is_open(p))
        .unwrap();
    teleport(&mut sim, 1, beside);
    let e = entity(&sim, 1);
    sim.world_mut().get_mut::<BelievedPose>(e).unwrap().0 = beside + Pos::new(5, 0);
    *sim.world_mut().get_mut::<AgentState>(e).unwrap() = AgentState::Finished;
    (sim, beside)
}

#[test]
fn a_lost_agent_relocalises_at_a_teammate_in_sight() {
    use crate::agent::BelievedPose;
    // §6.3.2: its belief becomes the teammate's plus the offset it sees — its pose, as the
    // teammate's belief is true — and it looks for its way home again.
    let (mut sim, at) = lost_beside_a_teammate(true);
    sim.step();
    let e = entity(&sim, 1);
    assert_eq!(sim.world().get::<BelievedPose>(e).unwrap().0, at);
    assert_eq!(*sim.world().get::<AgentState>(e).unwrap(), AgentState::Returning);
    // With the reading off it keeps its belief and walks the wall (or steps aside).
    let (mut sim, _) = lost_beside_a_teammate(false);
    sim.step();
    let e = entity(&sim, 1);
    let (pose, believed) = (sim.world().get::<Pose>(e).unwrap().0, sim.world().get::<BelievedPose>(e).unwrap().0);
    assert_eq!(believed - pose, Pos::new(5, 0), "its belief is still five cells off");
}

#[test]
fn a_lost_agent_that_walks_up_to_the_mother_is_taken_in() {
    // It has given up (its wall walk is over) and stands on the entrance: the mother takes
    // it in, whatever it believes.
    let (mut sim, _) = lost_beside_a_teammate(false);
    let entrance = sim.world().resource::<Field>().map().entrance();
    if !sim.world().resource::<Field>().is_open(entrance) {
        // The first agent stands there: swap them round the room.
        teleport(&mut sim, 0, Pos::new(8, 3));
    }
    teleport(&mut sim, 1, entrance);
    let e = entity(&sim, 1);
    sim.world_mut().get_mut::<crate::agent::BelievedPose>(e).unwrap().0 = Pos::new(6, 2);
    sim.world_mut().get_mut::<Teslisma>(e).unwrap().lost_steps = u32::MAX;
    for _ in 0..2 {
        sim.step();
    }
    assert_eq!(*sim.world().get::<AgentState>(e).unwrap(), AgentState::Docked);
}

/// A Filler exploring from the edge of its frame stands in a one-cell corridor between the
/// entrance and a room it is about to explore; four teammates walking home come down the
/// corridor towards it. None can pass, the queue cannot back off far, and every cell the
/// Filler could give way to lies beyond its frame's virtual wall: it steps out of its frame
/// and backs off (Fig 7.1's field 59 runs 8 and 34, where seven teammates queued behind such
/// a Filler until the step cap).
#[test]
fn a_filler_gives_way_out_of_its_frame_to_teammates_walking_home() {
    use crate::memory::{Memories, MemorySlot};
    // An entrance row, a corridor north from its west end, a room at the corridor's end.
    let mut rows = vec!["........."; 4];
    rows.extend([".@@@@@@@@"; 10]);
    rows.push(".........");
    let walking = 4;
    let mut sim = sim(&rows, vec![Algorithm::Teslisma; walking + 1], |_| {});
    while team(&mut sim).iter().any(|a| a.2 != AgentState::Active) {
        sim.step();
    }
    let map = sim.world().resource::<Field>().map().clone();
    let (filler, room) = (Pos::new(0, 4), 14);
    let frame = (filler, filler + Pos::new(9, 11));
    for id in 0..=walking as u16 {
        // The lower ids walk home, nearest first; the highest fills.
        let walking_home = (id as usize) < walking;
        let at = if walking_home { filler + Pos::new(0, 2 + id as i32) } else { filler };
        teleport(&mut sim, id, at);
        let e = entity(&sim, id);
        let slot = sim.world().get::<MemorySlot>(e).unwrap().0;
        let memory = &mut sim.world_mut().resource_mut::<Memories>().0[slot];
        // The walkers know the whole field (their frames done); the Filler knows the way to
        // the room, not the room.
        let truth = |p: Pos| if map.kind(p) == Some(crate::field::CellKind::Free) { crate::memory::FREE } else { crate::memory::OCCUPIED };
        if walking_home {
            memory.load(|p| (truth(p), true));
        } else {
            memory.load(|p| if p.y < room { (truth(p), false) } else { (crate::memory::UNKNOWN, false) });
            memory.set_frame(Some(frame));
        }
        let mut world = sim.world_mut().entity_mut(e);
        let mut t = world.get_mut::<Teslisma>().unwrap();
        (t.role, t.ahead) = (Role::Filler, None);
        *world.get_mut::<FillerState>().unwrap() = if walking_home {
            *world.get_mut::<AgentState>().unwrap() = AgentState::Returning;
            FillerState { phase: Phase::Done, ..default() }
        } else {
            FillerState { phase: Phase::Filling, merging_point: Some(at), frame: Some(frame), ..default() }
        };
    }
    let home = |sim: &mut Sim| team(sim)[..walking].iter().all(|a| a.2 == AgentState::Docked);
    // A straight walk home takes 15 steps; without the rule the queue shuffles on this seed
    // for about a thousand before chance lets it through.
    let mut stepped_out = false;
    for _ in 0..100 {
        sim.step();
        stepped_out |= team(&mut sim)[walking].1.y < filler.y;
        if home(&mut sim) {
            break;
        }
    }
    assert!(home(&mut sim), "the teammates got home: {:?}", team(&mut sim));
    assert!(stepped_out, "the Filler stepped out of its frame to let them pass");
}

/// §6.2.3: odometry error leaves a Filler's memory with rubble where there is pathway. Here
/// a lone Filler's memory of an open room is made to hold a ring of such phantom rubble
/// round one unknown cell, and everything else as it is: its frame seems done, the unknown
/// cell sealed. Following that wall first, it senses the ring free and explores the cell
/// instead of filling it; without the check it fills a pathway as rubble.
#[test]
fn a_filler_confirms_a_false_sealed_area_by_its_wall_and_does_not_fill_it() {
    use crate::memory::{Memories, MemorySlot};
    let rows = [".........", ".........", ".........", ".........", ".........", ".........", "........."];
    let centre = Pos::new(4, 3);
    for confirm in [true, false] {
        let mut sim = sim(&rows, vec![Algorithm::Teslisma], |p| p.confirm_sealed = confirm);
        while team(&mut sim)[0].4.phase != Phase::Filling {
            sim.step();
        }
        let e = entity(&sim, 0);
        let slot = sim.world().get::<MemorySlot>(e).unwrap().0;
        sim.world_mut().resource_mut::<Memories>().0[slot].load(|p| match (p - centre).abs().max_element() {
            0 => (crate::memory::UNKNOWN, false),
            1 => (crate::memory::OCCUPIED, false),
            _ => (crate::memory::FREE, true),
        });
        let mut walked = false;
        while sim.stopped().is_none() {
            sim.step();
            walked |= team(&mut sim)[0].4.phase == Phase::Confirming;
        }
        let filler = team(&mut sim)[0].4;
        let mother = sim.world().resource::<GlobalMap>();
        if confirm {
            assert!(walked && filler.filled == (0, 0), "the wall walk finds the ring open; nothing is filled: {filler:?}");
            assert_eq!(mother.belief(centre), Some(true), "the centre is explored as the pathway it is");
        } else {
            assert!(!walked && filler.filled.0 >= 1, "the centre is filled as rubble: {filler:?}");
            assert_eq!(mother.belief(centre), Some(false), "the mother holds a pathway as rubble");
        }
    }
}

/// A lone Filler on `rows`, once it is filling, put at `at` beyond its frame `frame` with the
/// memory `load` gives (occupancy and whether stood on, per cell; under `filler-done=stood-on`),
/// and its memory's slot.
fn beyond_its_frame(rows: &[&str], frame: (Pos, Pos), at: Pos, load: impl Fn(Pos) -> (f32, bool)) -> (Sim, usize) {
    use crate::memory::{Memories, MemorySlot};
    // Cells known but not stood on are left under `filler-done=known`: these tests give a
    // Filler such cells to stand on.
    let mut sim = sim(rows, vec![Algorithm::Teslisma], |t| t.filler_done = FillerDone::StoodOn);
    while team(&mut sim)[0].4.phase != Phase::Filling {
        sim.step();
    }
    teleport(&mut sim, 0, at);
    let e = entity(&sim, 0);
    let slot = sim.world().get::<MemorySlot>(e).unwrap().0;
    let memory = &mut sim.world_mut().resource_mut::<Memories>().0[slot];
    memory.load(load);
    memory.set_frame(Some(frame));
    sim.world_mut().get_mut::<FillerState>(e).unwrap().frame = Some(frame);
    (sim, slot)
}

/// §6.2.3's virtual wall keeps a Filler in its frame, never out of it. A Filler that finds
/// itself beyond its frame — it backed off out of it to give way, or its filter moved its
/// belief there — walks back in and finishes its frame. Here it stands two cells east of
/// its frame with two cells by the frame's east edge left to stand on. It walks straight
/// back in. Without the rule its memory's way to them, which starts from the frame's cell
/// nearest to it, turns round with every step it takes outside: here it wanders up and down
/// the edge for nine steps before it drifts in; in Fig 6.16 field 11 run 28, along a row
/// outside the frame's south edge, for 18 000 steps until the cap.
#[test]
fn a_filler_beyond_its_frame_walks_back_in_and_finishes_it() {
    use crate::memory::{FREE, Memories};
    let rows = ["............"; 7];
    let frame = (Pos::ZERO, Pos::new(6, 7));
    let left = [Pos::new(5, 3), Pos::new(5, 5)];
    let (mut sim, slot) = beyond_its_frame(&rows, frame, Pos::new(8, 3), |p| (FREE, !left.contains(&p)));
    let mut back_in = None;
    for step in 1..=50 {
        sim.step();
        if team(&mut sim)[0].1.x < frame.1.x {
            back_in = Some(step);
            break;
        }
    }
    assert_eq!(back_in, Some(3), "three steps west take it straight back into its frame: {:?}", team(&mut sim)[0]);
    let outcome = sim.run();
    assert_eq!(outcome.stop_reason, Some(crate::schedule::StopReason::TeamDone), "it finishes its frame and walks home");
    let memory = &sim.world().resource::<Memories>().0[slot];
    assert!(left.iter().all(|&p| memory.visits(p) > 0), "it stood on both cells left");
}

/// A Filler beyond its frame with rubble between it and its frame has no step back in: its
/// task ends there, and it walks home round the rubble as a Filler with its frame done.
#[test]
fn a_filler_cut_off_from_its_frame_by_rubble_walks_home() {
    use crate::memory::{FREE, OCCUPIED};
    // A rubble column at x = 7, open only on the north row.
    let mut rows = vec!["............"];
    rows.extend([".......@...."; 6]);
    let frame = (Pos::ZERO, Pos::new(6, 7));
    let (mut sim, _) =
        beyond_its_frame(
            &rows,
            frame,
            Pos::new(9, 0),
            |p| {
                if p.x == 7 && p.y < 6 { (OCCUPIED, false) } else { (FREE, p != Pos::new(5, 3)) }
            },
        );
    let outcome = sim.run();
    assert_eq!(outcome.stop_reason, Some(crate::schedule::StopReason::TeamDone), "it walks home: {:?}", team(&mut sim)[0]);
    assert!(outcome.steps < 200, "round the rubble, not at the cap: {} steps", outcome.steps);
    assert_eq!(team(&mut sim)[0].2, AgentState::Docked);
}

/// A lost agent that has given up rests in a pocket of two cells; beside it a Filler has
/// only those two cells left to stand on. Giving way, the lost agent steps aside into the
/// cell the Filler aims at, and wins it (the lower id; `filler-done=stood-on`, under which
/// the Filler must stand on them); were it free to step back, it would
/// step between the two cells for good and the Filler never stand on either (Fig 6.15 field
/// 71 run 1 did so until the cap). It steps on instead, and the Filler finishes.
#[test]
fn a_lost_agent_giving_way_in_a_pocket_does_not_step_back_and_forth() {
    use crate::memory::{Memories, MemorySlot};
    // The pocket is (4, 3)–(5, 3), the Filler's cell (5, 2) below its east end.
    let rows = ["@@@@..", "@@@...", "@@@.@@", "......"];
    let (lost, filler, pocket) = (Pos::new(4, 3), Pos::new(5, 2), [Pos::new(4, 3), Pos::new(5, 3)]);
    let mut sim = sim(&rows, vec![Algorithm::Teslisma; 2], |t| t.filler_done = FillerDone::StoodOn);
    while team(&mut sim).iter().any(|a| a.2 != AgentState::Active) {
        sim.step();
    }
    let map = sim.world().resource::<Field>().map().clone();
    let truth = |p: Pos| if map.kind(p) == Some(crate::field::CellKind::Free) { crate::memory::FREE } else { crate::memory::OCCUPIED };
    teleport(&mut sim, 0, lost);
    teleport(&mut sim, 1, filler);
    for id in 0..2u16 {
        let e = entity(&sim, id);
        let slot = sim.world().get::<MemorySlot>(e).unwrap().0;
        let memory = &mut sim.world_mut().resource_mut::<Memories>().0[slot];
        if id == 0 {
            // Lost: no way home in its memory, its wall walk over.
            memory.load(|_| (crate::memory::UNKNOWN, false));
        } else {
            memory.load(|p| (truth(p), truth(p) == crate::memory::FREE && !pocket.contains(&p)));
        }
        let mut world = sim.world_mut().entity_mut(e);
        let mut t = world.get_mut::<Teslisma>().unwrap();
        (t.role, t.ahead, t.lost_steps) = (Role::Filler, None, if id == 0 { u32::MAX } else { 0 });
        *world.get_mut::<FillerState>().unwrap() = if id == 0 {
            *world.get_mut::<AgentState>().unwrap() = AgentState::Finished;
            FillerState { phase: Phase::Done, ..default() }
        } else {
            FillerState { phase: Phase::Filling, merging_point: Some(filler), frame: None, ..default() }
        };
    }
    let outcome = sim.run();
    let e = entity(&sim, 1);
    let slot = sim.world().get::<MemorySlot>(e).unwrap().0;
    let memory = &sim.world().resource::<Memories>().0[slot];
    assert!(pocket.iter().all(|&p| memory.visits(p) > 0), "the Filler stood on both pocket cells");
    assert_eq!(outcome.stop_reason, Some(crate::schedule::StopReason::TeamDone), "the run ends: {:?}", team(&mut sim));
    assert!(outcome.steps < 500, "long before the cap: {} steps", outcome.steps);
}

/// A lost Filler — no way home in its memory, its wall walk spent — rests in the one-cell
/// corridor by the entrance; three teammates walking home come down the corridor behind it.
/// Giving way (`give_way`), it steps on ahead of them, out of the corridor, and they pass;
/// without (`give_way = false`) it rests where it is for good and seals their way home.
#[test]
fn a_corridor_blocked_by_a_lost_filler_clears() {
    use crate::memory::{Memories, MemorySlot};
    // An entrance row, a corridor north from its west end, a room at the corridor's end.
    let mut rows = vec!["........."; 3];
    rows.extend([".@@@@@@@@"; 10]);
    rows.push(".........");
    for give_way in [true, false] {
        let mut sim = sim(&rows, vec![Algorithm::Teslisma; 4], |p| p.give_way = give_way);
        while team(&mut sim).iter().any(|a| a.2 != AgentState::Active) {
            sim.step();
        }
        let map = sim.world().resource::<Field>().map().clone();
        let truth = |p: Pos| if map.kind(p) == Some(crate::field::CellKind::Free) { crate::memory::FREE } else { crate::memory::OCCUPIED };
        let lost = 3u16;
        for id in 0..=lost {
            teleport(&mut sim, id, Pos::new(0, if id == lost { 4 } else { 6 + id as i32 }));
            let e = entity(&sim, id);
            let slot = sim.world().get::<MemorySlot>(e).unwrap().0;
            let memory = &mut sim.world_mut().resource_mut::<Memories>().0[slot];
            if id == lost {
                memory.load(|_| (crate::memory::UNKNOWN, false));
            } else {
                memory.load(|p| (truth(p), true));
            }
            let mut world = sim.world_mut().entity_mut(e);
            let mut t = world.get_mut::<Teslisma>().unwrap();
            (t.role, t.ahead, t.lost_steps) = (Role::Filler, None, if id == lost { u32::MAX } else { 0 });
            *world.get_mut::<FillerState>().unwrap() = FillerState { phase: Phase::Done, ..default() };
            *world.get_mut::<AgentState>().unwrap() = if id == lost { AgentState::Finished } else { AgentState::Returning };
        }
        let home = |sim: &mut Sim| team(sim)[..lost as usize].iter().all(|a| a.2 == AgentState::Docked);
        for _ in 0..200 {
            sim.step();
            if home(&mut sim) {
                break;
            }
        }
        assert_eq!(
            home(&mut sim),
            give_way,
            "give_way {give_way}: {:?}",
            team(&mut sim).iter().map(|a| (a.0, a.1, a.2)).collect::<Vec<_>>()
        );
    }
}
