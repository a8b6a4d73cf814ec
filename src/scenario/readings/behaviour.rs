//! Readings picked by name do what their rationale says (SPEC §8a): the mechanism each sets,
//! observed in a run or in what it computes, not only that something changed. TeSLiSMA's
//! behaviours themselves are held in `run::behaviour::teslisma`, whose corridors these
//! readings' tests walk.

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

/// TeSLiSMA's readings, picked by name, on the corridors of `run::behaviour::teslisma`.
mod teslisma {
    use std::sync::Arc;

    use crate::agent::AgentState;
    use crate::run::behaviour::teslisma::{drops, team};
    use crate::strategy::Algorithm;
    use crate::strategy::teslisma::{Spreading, TeslismaParams};
    use crate::{RunConfig, Sim, StopRule};

    /// TeSLiSMA's parameters as `tune` leaves them, then under the reading `choice`
    /// (`name=value`), picked by name as a scene's `readings:` or `--reading` picks it.
    fn reading(choice: &'static str, tune: impl FnOnce(&mut TeslismaParams)) -> impl FnOnce(&mut TeslismaParams) {
        move |p| {
            tune(p);
            let mut spec = crate::scenario::RunSpec::default();
            spec.params.teslisma = *p;
            crate::scenario::readings::Choices(vec![choice.parse().unwrap()]).apply("fig6_13_tech1_50", &mut spec);
            *p = spec.params.teslisma;
        }
    }

    #[test]
    fn technique_1_dispatches_a_filler_and_a_head_every_nns_steps() {
        // Six agents: nns = 50·33/36 = 55, lowered to eq 6.4's 33. At the first release two
        // leave (l.1852, `technique1-agents=pair-two`): the Tail fills and the member before it
        // heads alone.
        let technique1 = |p: &mut TeslismaParams| p.spreading = Spreading::Technique1;
        let (at, heads, _) = drops(6, 60, 40, reading("technique1-agents=pair-two", technique1));
        assert_eq!(heads.first(), Some(&2), "a Filler and a second Head: {at:?} {heads:?}");
        // Under `pair-rear-half` the front of the rear three (eq 6.5) heads a chain of its own.
        let (at, heads, _) = drops(6, 60, 40, reading("technique1-agents=pair-rear-half", technique1));
        assert_eq!((at.len(), heads.first()), (1, Some(&2)), "one Filler and a second Head: {at:?} {heads:?}");
        // With the reading of one agent per release only the Tail leaves.
        let (at, heads, _) = drops(6, 60, 40, reading("technique1-agents=one", technique1));
        assert_eq!((at.len(), heads.first()), (1, Some(&1)), "{at:?} {heads:?}");
    }

    #[test]
    fn redispatch_off_sends_no_one_in_again_and_on_sends_returned_fillers_back() {
        // Teams of ten on generated 50×50 fields: under `redispatch=off` (l.1895–1913: the Ch 6
        // experiments ran the chain and its Fillers once) an agent that has docked stays docked
        // and the run ends when the team is done; under `on` the mother sends some back in.
        use crate::field::{GeneratorParams, generate};
        let mut again = [0u32; 2];
        for seed in 0..4 {
            let field =
                Arc::new(generate(&GeneratorParams { victims: 1, generators: 2, ..GeneratorParams::new(50, 50) }, seed).unwrap().field);
            for (i, choice) in ["redispatch=off", "redispatch=on"].into_iter().enumerate() {
                let mut config = RunConfig::new(vec![Algorithm::Teslisma; 10]);
                config.stop = StopRule::TeamDone;
                config.max_steps = 20_000;
                reading(choice, |_| ())(&mut config.params.teslisma);
                let mut sim = Sim::new(field.clone(), config, seed).unwrap();
                let mut docked = [false; 10];
                while sim.stopped().is_none() {
                    sim.step();
                    for (id, _, state, ..) in team(&mut sim) {
                        let was = std::mem::replace(&mut docked[id as usize], state == AgentState::Docked);
                        again[i] += u32::from(was && state != AgentState::Docked);
                    }
                }
                assert_eq!(sim.stopped(), Some(crate::schedule::StopReason::TeamDone), "field {seed}, {choice}");
            }
        }
        assert_eq!(again[0], 0, "redispatch=off: nobody left the mother twice");
        assert!(again[1] > 0, "redispatch=on: {} agents sent in again", again[1]);
    }

    #[test]
    fn the_frame_anchor_puts_the_merging_point_at_6_6_of_the_frame_or_at_its_centre() {
        // §6.2.3, Fig 6.8: (x0, y0) = (6, 6) of the 33×33 frame (`offset-6`), or its centre, 16
        // (`centred`). A corridor 150 cells long: a frame sticks out of it only in height, where
        // it is moved inside, and along it only for a drop within 16 cells of an end.
        for (choice, x0) in [("filler-frame-anchor=offset-6", 6), ("filler-frame-anchor=centred", 16)] {
            let (at, _, frames) = drops(6, 150, 120, reading(choice, |_| ()));
            let inside: Vec<_> = at.iter().zip(&frames).filter(|(p, _)| p.x >= 16 && p.x + 17 <= 150).collect();
            assert!(inside.len() >= 2, "{choice}: {at:?}");
            for (p, &(lo, end)) in inside {
                assert_eq!((p.x - lo.x, end.x - lo.x), (x0, 33), "{choice}: merging point {p}, frame {lo}..{end}");
                assert_eq!((lo.y, end.y), (0, 2), "{choice}: moved into the corridor's two rows");
            }
        }
    }
}
