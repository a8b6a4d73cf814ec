//! EDAEA's runs on generated and hand-made fields (§5.4): its belief under odometry error,
//! its fallback and its reward gate.

use std::sync::Arc;

use bevy::prelude::*;

use crate::agent::{AgentState, BelievedPose};
use crate::field::{GeneratorParams, generate};
use crate::memory::{Memories, MemorySlot};
use crate::metrics::StopRule;
use crate::strategy::edaea::{Edaea, EdaeaMode};
use crate::strategy::{Algorithm, EdaeaFallback, EdaeaRewardGate, StrategyParams};
use crate::{RunConfig, Sim};

/// §5.4.4's odometry error adds false visited records and never moves a pose (l.1561):
/// with it alone — no slip, no kidnap — every EDAEA agent, alone or a TeSLiSMA Filler
/// or chain member, stands on the cell it believes at every step of every run, and its
/// belief's mode is that cell.
#[test]
fn odometry_error_alone_never_moves_a_belief_off_the_true_cell() {
    use crate::agent::Pose;
    use crate::memory::Odometry;
    let mut checked = 0;
    for seed in 0..8 {
        let field = Arc::new(generate(&GeneratorParams { victims: 1, generators: 2, ..GeneratorParams::new(33, 33) }, seed).unwrap().field);
        for team in [vec![Algorithm::Edaea; 4], vec![Algorithm::Teslisma; 6]] {
            let mut config = RunConfig { stop: StopRule::TeamDone, max_steps: 6000, ..RunConfig::new(team) };
            config.errors.odometry = Some(Odometry::Periodic { every: 15 });
            let mut sim = Sim::new(field.clone(), config, seed).unwrap();
            // The filter localises a move at the start of the next step, before sensing:
            // the belief then names where the agent stood at the end of the step before.
            let mut before = std::collections::HashMap::new();
            while sim.stopped().is_none() {
                sim.step();
                let world = sim.world_mut();
                let radius = world.resource::<StrategyParams>().edaea_radius();
                let step = world.resource::<crate::schedule::RunClock>().step;
                for (id, pose, believed, e, state) in world.query::<(Entity, &Pose, &BelievedPose, &Edaea, &AgentState)>().iter(world) {
                    if !state.is_in_field() {
                        continue;
                    }
                    assert_eq!(pose.0, believed.0, "seed {seed}, step {step}: the believed pose left the true one");
                    if let Some(&was) = before.get(&id) {
                        assert_eq!(e.belief.most_probable(radius), was, "seed {seed}, step {step}: the belief's mode");
                    }
                    before.insert(id, pose.0);
                    checked += 1;
                }
            }
        }
    }
    assert!(checked > 50_000, "{checked} agent-steps checked");
}

/// A lone EDAEA agent's fallback steps over a run to its memory's completion on a 20×20
/// field, and whether its frontier pursuit ever had a target.
fn fallback(fallback: EdaeaFallback) -> (usize, bool) {
    let field = Arc::new(generate(&GeneratorParams::new(20, 20), 4).unwrap().field);
    let params = StrategyParams { edaea_fallback: fallback, ..Default::default() };
    let config = RunConfig { stop: StopRule::TeamDone, max_steps: 3000, params, ..RunConfig::new(vec![Algorithm::Edaea]) };
    let mut sim = Sim::new(field, config, 2).unwrap();
    let (mut steps, mut targeted) = (0, false);
    while sim.stopped().is_none() {
        sim.step();
        let world = sim.world_mut();
        for e in world.query::<&Edaea>().iter(world) {
            steps += (e.mode == EdaeaMode::Frontier) as usize;
            targeted |= e.frontier.target.is_some();
        }
    }
    (steps, targeted)
}

/// §5.4.4's "ANT algorithm can help this technique … complete its exploration" read as
/// the fallback itself: the agent falls back as often, but never searches its memory
/// for a frontier; it takes ANT's least-visited step instead.
#[test]
fn the_ant_fallback_never_seeks_a_frontier() {
    let (steps, targeted) = fallback(EdaeaFallback::Frontier);
    assert!(steps > 0 && targeted, "the default falls back to the frontier mode");
    let (steps, targeted) = fallback(EdaeaFallback::Ant);
    assert!(steps > 0 && !targeted, "{steps} fallback steps");
}

/// The steps on which a lone EDAEA agent in reward mode moved onto ground it had stood
/// on before, and all its reward-mode steps, while exploring a hand-made room with rubble (no slip: it lands where it
/// meant to).
fn rewarded_revisits(gate: EdaeaRewardGate) -> (usize, usize) {
    let rows =
        ["............", "..@@....@...", "..@@....@...", "......@@....", "............", ".@....@@..@.", ".@........@.", "............"];
    let field = Arc::new(crate::field::files::from_rows(&rows).unwrap());
    let params = StrategyParams { edaea_reward_gate: gate, ..Default::default() };
    let config = RunConfig { stop: StopRule::TeamDone, max_steps: 400, params, ..RunConfig::new(vec![Algorithm::Edaea]) };
    let mut sim = Sim::new(field, config, 5).unwrap();
    let (mut revisits, mut rewarded) = (0, 0);
    while sim.stopped().is_none() {
        sim.step();
        let world = sim.world_mut();
        let mut agents = world.query::<(&Edaea, &BelievedPose, &MemorySlot, &AgentState)>();
        let memories = world.resource::<Memories>();
        for (e, pose, slot, state) in agents.iter(world) {
            let active = *state == AgentState::Active;
            let reward = active && e.mode == EdaeaMode::Reward;
            rewarded += reward as usize;
            revisits += (reward && memories.0[slot.0].visits(pose.0) > 1) as usize;
        }
    }
    (revisits, rewarded)
}

/// eq 5.9 read at its word takes the reward mode on valid evidence (Λ ≤ n′) alone, so in
/// ground it has covered it still maximises V; `lambda-and-new-ground` never rewards a step onto
/// a visited cell.
#[test]
fn the_reward_mode_steps_onto_old_ground_only_under_the_lambda_gate() {
    let (revisits, rewarded) = rewarded_revisits(EdaeaRewardGate::LambdaAndNewGround);
    assert!(revisits == 0 && rewarded > 20, "{revisits} of {rewarded}");
    let (revisits, rewarded) = rewarded_revisits(EdaeaRewardGate::Lambda);
    assert!(revisits > 0, "{revisits} of {rewarded}");
}
