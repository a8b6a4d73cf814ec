//! DAEA's runs (§5.2, Alg 6): the triggers of its second mode over a run.

use std::sync::Arc;

use bevy::prelude::*;

use crate::field::{GeneratorParams, Pos, generate};
use crate::metrics::StopRule;
use crate::performance::Performance;
use crate::strategy::daea::{Daea, DaeaMode};
use crate::strategy::{Algorithm, DaeaSecondMode, StrategyParams};
use crate::{RunConfig, Sim};

/// The steps a lone DAEA agent spends in frontier mode in its first 300 on a 20×20 field.
fn frontier_steps(trigger: DaeaSecondMode) -> usize {
    let field = Arc::new(generate(&GeneratorParams::new(20, 20), 4).unwrap().field);
    let params = StrategyParams { daea_second_mode: trigger, ..Default::default() };
    let config = RunConfig { stop: StopRule::MaxSteps, max_steps: 300, params, ..RunConfig::new(vec![Algorithm::Daea]) };
    let mut sim = Sim::new(field, config, 1).unwrap();
    let mut steps = 0;
    for _ in 0..300 {
        sim.step();
        let world = sim.world_mut();
        steps += world.query::<&Daea>().iter(world).filter(|d| d.mode == DaeaMode::Frontier).count();
    }
    steps
}

/// Out of new neighbours, the default walks to the nearest cell left to resolve; read at
/// its word, §5.2 keeps maximising the reward over visited cells until every one earns
/// −1 (U ≥ 1 with more than n visits), which 300 steps do not reach.
#[test]
fn penalised_and_own_reward_triggers_keep_reward_mode_where_the_default_leaves_it() {
    assert!(frontier_steps(DaeaSecondMode::NoGain) > 0);
    assert_eq!(frontier_steps(DaeaSecondMode::Penalised), 0);
    assert_eq!(frontier_steps(DaeaSecondMode::OwnReward), 0);
}

/// A 3×3 room with a free cell seen across a corner it may not cut, so its memory is never
/// complete:
/// once U ≥ 1 and every cell is stood on more than n = 7 times, every neighbour earns
/// −1. Alg 6's agent then keeps stepping to the least revisited neighbour (largest P^Cr),
/// so the room's counts stay level; §5.2's penalised agent finds no way to the cell it has
/// left and is done.
#[test]
fn alg6s_agent_steps_to_the_largest_p_cr_once_every_neighbour_is_penalised() {
    let rows = ["@@@@.@", "@...@@", "@...@@", "@...@@", "@@@@@@"];
    let run = |trigger| {
        let field = Arc::new(crate::field::files::from_rows(&rows).unwrap());
        let params = StrategyParams { daea_second_mode: trigger, ..Default::default() };
        let config = RunConfig { stop: StopRule::MaxSteps, max_steps: 400, params, ..RunConfig::new(vec![Algorithm::Daea]) };
        let mut sim = Sim::new(field, config, 3).unwrap();
        let mut pcr_steps = 0;
        for _ in 0..400 {
            sim.step();
            let world = sim.world_mut();
            pcr_steps += world.query::<&Daea>().iter(world).filter(|d| d.mode == DaeaMode::MaxPcr).count();
        }
        let world = sim.world_mut();
        let (perf, state) = world.query::<(&Performance, &crate::agent::AgentState)>().single(world).unwrap();
        let counts: Vec<u32> = (1..4).flat_map(|x| (1..4).map(move |y| Pos::new(x, y))).map(|p| perf.visits(p)).collect();
        (pcr_steps, *state, counts)
    };
    let (pcr_steps, state, counts) = run(DaeaSecondMode::MaxPcr);
    assert!(pcr_steps > 100, "{pcr_steps} steps of Alg 6 line 13");
    assert_eq!(state, crate::agent::AgentState::Active);
    let (lo, hi) = (counts.iter().min().unwrap(), counts.iter().max().unwrap());
    assert!(*lo > 7 && hi - lo <= 3, "least revisited first: {counts:?}");
    let (pcr_steps, state, _) = run(DaeaSecondMode::Penalised);
    assert_eq!(pcr_steps, 0);
    assert_ne!(state, crate::agent::AgentState::Active, "nothing left to resolve: done");
}
