//! Readings picked by name do what their rationale says (SPEC §8a): the mechanism each sets,
//! observed in a run or in what it computes, not only that something changed. TeSLiSMA's
//! readings are held the same way in `strategy::teslisma::behaviour`.

use std::sync::Arc;

use super::{Choices, RunSpec};
use crate::field::{Complexity, GeneratorParams, generate};
use crate::memory::{Memories, MemoryMode};
use crate::scenario::Team;
use crate::schedule::StopReason;
use crate::strategy::Algorithm;
use crate::{Sim, StopRule};

/// The default run rules under the one reading `choice` (`name=value`), picked in the scene
/// `scene` as a scenario's `readings:` or `--reading` picks it.
fn under(choice: &str, scene: &str) -> RunSpec {
    let mut spec = RunSpec::default();
    Choices(vec![choice.parse().unwrap()]).apply(scene, &mut spec);
    spec
}

#[test]
fn benchmark_h_2_fdp_2d_puts_h_in_the_hurst_range_that_2_fdp_leaves() {
    // SPEC §8: on Alg 1's fields H = 2 − FDP (FracLac's dimension, 1 + the planar one) is
    // negative, outside any Hurst range; 2 − fdp_2d lies inside (0, 1), one higher.
    let h = |choice: &str, c: &Complexity| 2.0 - under(choice, "fig4_2_4_3_psd_regression").readings.benchmark_h.dimension(c);
    for seed in 0..8 {
        let field = generate(&GeneratorParams::new(50, 50), seed).unwrap().field;
        let c = Complexity::of(&field);
        let (text, planar) = (h("benchmark-h=2-fdp", &c), h("benchmark-h=2-fdp-2d", &c));
        assert!(text < 0.0 && (0.0..1.0).contains(&planar), "field {seed}: H {text} and {planar}");
        assert!((planar - text - 1.0).abs() < 1e-12, "field {seed}: the two differ by one");
        // Alg 5's PSD, K·f^−(2H+1) with f the free share below 1, grows with H.
        let psd = |h: f64| crate::metrics::benchmark::psd(field.free_cells(), field.cell_count(), 2.0 - h);
        assert!(psd(planar) > psd(text), "field {seed}");
    }
}

#[test]
fn shared_except_hybrid_gives_each_team_one_memory_but_hybrid_bm_and_the_own_memory_strategies() {
    let spec = under("team-memory=shared-except-hybrid", "fig7_1_multiagent");
    let field = Arc::new(generate(&GeneratorParams::new(30, 30), 3).unwrap().field);
    for algorithm in [Algorithm::Ant, Algorithm::Tree, Algorithm::BrickMortar, Algorithm::HybridBrickMortar, Algorithm::Frontier]
        .into_iter()
        .chain([Algorithm::Daea, Algorithm::Edaea, Algorithm::Eant, Algorithm::Teslisma])
    {
        let config = spec.run_config(&Team { algorithm, agents: 3, name: None });
        // §7.1: "all algorithms except Hybrid-B&M (with no information sharing among the
        // team) and EANT"; the strategies that need a memory of their own keep it.
        let shares = algorithm != Algorithm::HybridBrickMortar && !algorithm.needs_own_memory();
        assert_eq!(config.memory == MemoryMode::Shared, shares, "{algorithm}");
        let grids = config.memory_grids();
        let sim = Sim::new(field.clone(), config, 1).unwrap();
        let kept = sim.world().resource::<Memories>().0.len() as u64;
        assert_eq!(kept, grids, "{algorithm}: the grids the run keeps");
        if shares && algorithm.uses_memory() {
            assert_eq!(kept, 1, "{algorithm}: the team writes one grid");
        }
    }
    // Only in the Ch 6–7 comparisons: elsewhere every agent keeps its own.
    assert_eq!(under("team-memory=shared-except-hybrid", "fig5_4_odometry_error").memory, MemoryMode::Own);
}

#[test]
fn estimate_stop_full_coverage_runs_section_4_3_2s_ants_until_every_cell_is_stood_on() {
    let scene = "sec4_3_2_estimate_params";
    let ant = Team { algorithm: Algorithm::Ant, agents: 1, name: None };
    let (goal, end) = (under("estimate-stop=first-victim", scene), under("estimate-stop=full-coverage", scene));
    let mut sooner = 0;
    for seed in 0..6 {
        let field = Arc::new(generate(&GeneratorParams::new(50, 50), seed).unwrap().field);
        let run = |spec: &RunSpec| Sim::new(field.clone(), spec.run_config(&ant), seed).unwrap().run();
        let (to_goal, to_the_end) = (run(&goal), run(&end));
        assert_eq!(to_goal.stop_reason, Some(StopReason::FirstVictim), "field {seed}");
        assert_eq!((to_the_end.stop_reason, to_the_end.coverage), (Some(StopReason::Coverage), 1.0), "field {seed}");
        assert!(to_the_end.steps >= to_goal.steps, "field {seed}");
        sooner += usize::from(to_goal.coverage < 1.0);
    }
    assert!(sooner > 0, "on some field the victim is found before every cell is stood on");
    // It acts in §4.3.2's scene only.
    assert_eq!(under("estimate-stop=full-coverage", "fig3_5_fdp_vs_brw").stop, StopRule::FirstVictim);
}
