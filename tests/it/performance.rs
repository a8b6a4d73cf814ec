//! Performance-aware agents (Ch 4–5): the effectiveness of coverage and reward every agent
//! is scored by, DAEA against the Oracle and BRW, and EDAEA under slip against the
//! dead-reckoning explorers.

use std::sync::Arc;

use usar::agent::{BelievedPose, Pose};
use usar::field::{FieldMap, GeneratorParams, generate};
use usar::memory::Memories;
use usar::metrics::RunOutcome;
use usar::performance::Effectiveness;
use usar::rng::{derive_seed, stream};
use usar::schedule::StopReason;
use usar::stats::welch;
use usar::strategy::{Algorithm, StrategyParams};
use usar::{RunConfig, Sim, StopRule};

fn field(size: u32, seed: u64) -> Arc<FieldMap> {
    Arc::new(generate(&GeneratorParams { generators: 2, ..GeneratorParams::new(size, size) }, seed).unwrap().field)
}

/// EDAEA as usar ran it before issue 37: its window-against-memory filter, the two-step V,
/// the gate that wants new ground. Under the text's O = 1 (the default) nothing corrects a
/// pose, so the tests of the filter under slip run under this reading.
fn filtering() -> StrategyParams {
    use usar::strategy::{EdaeaHorizon, EdaeaObservation, EdaeaRewardGate};
    StrategyParams {
        edaea_observation: EdaeaObservation::WindowAgainstMemory,
        edaea_horizon: EdaeaHorizon::TwoStep,
        edaea_reward_gate: EdaeaRewardGate::LambdaAndNewGround,
        ..Default::default()
    }
}

fn run(map: Arc<FieldMap>, team: Vec<Algorithm>, stop: StopRule, max_steps: u64, slip: Option<f64>, seed: u64) -> (Sim, RunOutcome) {
    run_with(map, team, stop, max_steps, slip, seed, StrategyParams::default())
}

fn run_with(
    map: Arc<FieldMap>,
    team: Vec<Algorithm>,
    stop: StopRule,
    max_steps: u64,
    slip: Option<f64>,
    seed: u64,
    params: StrategyParams,
) -> (Sim, RunOutcome) {
    let mut config = RunConfig { stop, max_steps, params, ..RunConfig::new(team) };
    config.errors.slip = slip;
    let mut sim = Sim::new(map, config, seed).unwrap();
    let outcome = sim.run();
    (sim, outcome)
}

fn mean(xs: &[f64]) -> f64 {
    xs.iter().sum::<f64>() / xs.len() as f64
}

/// A lone Oracle walks a shortest path: every step reaches a new cell, so after step t it
/// has Ns = t and Nr = t + 1 (the entrance counts), U_t = t(1 − P) / ((t + 1)(9 − 8P)) and
/// R_t = 1 − U_t (eq 4.9, 5.1). The run's earned reward is their sum.
#[test]
fn the_oracle_earns_the_reward_of_eq_5_1_step_by_step() {
    let e = Effectiveness::default();
    for seed in 0..5 {
        let (_, o) = run(field(33, seed), vec![Algorithm::Oracle], StopRule::FirstVictim, 10_000, None, seed);
        let steps = o.agent_steps[0] as u64;
        assert!(steps > 0);
        assert_eq!(o.max_visits, 1, "a shortest path revisits nothing");
        let expected: f64 = (1..=steps).map(|t| 1.0 - e.coverage(t as f64, (t + 1) as f64)).sum();
        assert!((o.reward[0] - expected).abs() < 1e-9, "earned {} expected {expected}", o.reward[0]);
        assert!((o.effectiveness[0] - e.coverage(steps as f64, (steps + 1) as f64)).abs() < 1e-12);
        assert_eq!(o.visit_histogram.iter().sum::<u32>() as u64, steps + 1);
    }
}

/// Fig 5.1 without errors: three DAEA agents find the victim far sooner than three BRW
/// agents (significantly, by Welch's test); heading for the nearest frontier they are within
/// a small factor of the Oracle, for §5.2's random goal (the default) about 5 × (199 against
/// 38 steps here). Under l.1317's second mode (the default since issue 37: the frontier
/// only once every eligible neighbour has R = −1) DAEA walks covered ground longer: 482
/// steps with the nearest goal, 491 with the random one, a third of BRW's 1564, and more
/// spread (Welch p = 0.01, against < 0.001 under the former `no-gain`, within 0.3 of BRW).
#[test]
fn daea_discovers_far_sooner_than_brw() {
    let found = |algorithm, params| -> Vec<f64> {
        (0..12u64)
            .flat_map(|f| (0..4u64).map(move |r| (f, r)))
            .map(|(f, r)| {
                let (_, o) = run_with(field(33, 100 + f), vec![algorithm; 3], StopRule::FirstVictim, 200_000, None, r, params);
                o.first_discovery_step.expect("found") as f64
            })
            .collect()
    };
    use usar::strategy::{DaeaSecondMode, FrontierGoal};
    let (oracle, brw) = (found(Algorithm::Oracle, StrategyParams::default()), found(Algorithm::Brw, StrategyParams::default()));
    let (mo, mb) = (mean(&oracle), mean(&brw));
    for (mode, share, oracles, alpha) in [(DaeaSecondMode::NoGain, 0.3, 5.0, 0.001), (DaeaSecondMode::Penalised, 0.4, 15.0, 0.05)] {
        let nearest = StrategyParams { frontier_goal: FrontierGoal::Nearest, daea_second_mode: mode, ..Default::default() };
        let daea = found(Algorithm::Daea, nearest);
        let md = mean(&daea);
        let random = mean(&found(Algorithm::Daea, StrategyParams { daea_second_mode: mode, ..Default::default() }));
        eprintln!("mean first discovery: Oracle {mo:.1}, DAEA ({mode:?}) {md:.1} (random goal {random:.1}), BRW {mb:.1}");
        assert!(md < share * mb && random < share * mb, "{mode:?}: DAEA {md}, {random} against BRW {mb}");
        assert!(md < oracles * mo, "{mode:?}: DAEA {md} against the Oracle {mo}");
        let (t, _, p) = welch(&daea, &brw).unwrap();
        assert!(t < 0.0 && p < alpha, "{mode:?}: t {t} p {p}");
    }
}

/// Without errors DAEA stands on every reachable cell and stops with its memory complete.
#[test]
fn daea_alone_covers_the_field_and_completes_its_memory() {
    for seed in 0..8 {
        let map = field(30, seed);
        let (mut sim, o) = run(map, vec![Algorithm::Daea], StopRule::TeamDone, 100_000, None, seed);
        assert_eq!(o.coverage, 1.0, "seed {seed}: coverage {}", o.coverage);
        assert!(sim.world_mut().resource::<Memories>().0[0].is_complete());
    }
}

/// The believed-pose error of a lone agent after `steps` steps with slip `p` (it does not
/// walk home, so a finished agent keeps the error it ended with).
fn pose_error(algorithm: Algorithm, seed: u64, p: f64, steps: u64) -> f64 {
    let mut config = RunConfig { stop: StopRule::MaxSteps, max_steps: steps, params: filtering(), ..RunConfig::new(vec![algorithm]) };
    config.errors.slip = Some(p);
    config.params.return_home = false;
    let mut sim = Sim::new(field(30, seed), config, seed).unwrap();
    sim.run();
    let w = sim.world_mut();
    let (pose, believed) = w.query::<(&Pose, &BelievedPose)>().single(w).map(|(p, b)| (p.0, b.0)).unwrap();
    let d = (pose - believed).abs();
    d.x.max(d.y) as f64
}

/// Slip (0.1 to each side, a fifth of the moves) makes dead reckoning drift; EDAEA's Bayes
/// filter under `edaea-observation=window-against-memory` keeps its believed pose near the
/// true one (under the text's O = 1 its pose is dead reckoning's). Over 24 fields, after 100 and 400
/// steps: the dead-reckoning agents' mean error grows; EDAEA's stays below half of theirs at
/// step 100 and below theirs at 400, at most 1.5 cells on average, and in more than half the
/// runs EDAEA ends exactly where it believes it is (here: 0.54 and 0.79 cells against DAEA's
/// 1.88 and 2.29, ANT's 1.92 and 2.79, Frontier's 2.12 and 4.58; exact in 17 of 24).
#[test]
fn edaea_keeps_its_pose_where_dead_reckoning_drifts() {
    let errors = |algorithm, steps| -> Vec<f64> { (0..24).map(|seed| pose_error(algorithm, seed, 0.1, steps)).collect() };
    let edaea = (mean(&errors(Algorithm::Edaea, 100)), errors(Algorithm::Edaea, 400));
    for reckoner in [Algorithm::Daea, Algorithm::Ant, Algorithm::Frontier] {
        let (early, late) = (mean(&errors(reckoner, 100)), mean(&errors(reckoner, 400)));
        eprintln!("{reckoner}: mean pose error {early:.2} at step 100, {late:.2} at 400; EDAEA {:.2}, {:.2}", edaea.0, mean(&edaea.1));
        assert!(late > early, "{reckoner}: {early} then {late}");
        assert!(mean(&edaea.1) < late, "EDAEA {} against {reckoner} {late}", mean(&edaea.1));
        assert!(edaea.0 < 0.5 * early, "EDAEA {} against {reckoner} {early} at step 100", edaea.0);
    }
    assert!(mean(&edaea.1) <= 1.5, "EDAEA mean error {}", mean(&edaea.1));
    let exact = edaea.1.iter().filter(|&&e| e == 0.0).count();
    eprintln!("EDAEA exact at step 400 in {exact} of {} runs", edaea.1.len());
    assert!(exact * 2 > edaea.1.len(), "EDAEA exact in {exact} of {} runs", edaea.1.len());
}

/// With the same slip and the former filter, EDAEA completes the coverage of the field (every
/// reachable cell stood on) in most runs, at least three times as many as plain Frontier and
/// DAEA, whose drifted memories end them early or keep them wandering (here 18 of 24 against
/// 2 and 4).
#[test]
fn edaea_completes_coverage_where_frontier_and_daea_stall() {
    let completed = |algorithm| {
        (0..24u64)
            .filter(|&seed| {
                let (_, o) = run_with(field(30, seed), vec![algorithm], StopRule::Coverage(1.0), 3000, Some(0.1), seed, filtering());
                o.coverage == 1.0
            })
            .count()
    };
    let edaea = completed(Algorithm::Edaea);
    for stalls in [Algorithm::Frontier, Algorithm::Daea] {
        let other = completed(stalls);
        eprintln!("coverage completed under slip 0.1: EDAEA {edaea} of 24, {stalls} {other}");
        assert!(edaea >= 3 * other.max(1), "EDAEA {edaea} of 24, {stalls} {other}");
    }
    assert!(edaea * 2 > 24, "EDAEA completed {edaea} of 24");
}

/// "EDAEA finishes what it believes" (issue 19): one EDAEA agent under slip 0.15 on 32
/// generated 33×33 fields (as `usar sim --size 33x33 --slip 0.15 --stop coverage` builds
/// them) never ends its run done while a reachable cell is left that it has not stood on —
/// every run stops at full coverage, or is still exploring at the cap. Before its visits
/// were confirmed by its belief (§5.4), 17 of these 32 ended team-done at 34–99.5 %. That
/// holds under the former frontier goal and sequence end; under the text's (issue 21: a
/// random frontier goal, sequences to fixed end points) two runs of the 32 end done just
/// short of full coverage (one at 99.6 %) — a known defect, pinned here so that it cannot
/// grow unseen. More than half the runs reach full coverage (19 and 20 of 32 here). These are
/// the former filter's runs (`filtering`): under O = 1 a slipping agent books every arrival
/// where dead reckoning names it, and its end follows its memory.
#[test]
fn a_slipping_edaea_agent_is_done_early_only_in_the_pinned_runs() {
    use usar::strategy::{EdaeaSequenceEnd, FrontierGoal};
    let former = StrategyParams { frontier_goal: FrontierGoal::Nearest, edaea_sequence_end: EdaeaSequenceEnd::FirstNewCell, ..filtering() };
    for (params, early_allowed) in [(former, 0), (filtering(), 2)] {
        let (mut covered, mut early) = (0, 0);
        for seed in 0..32u64 {
            let generator = GeneratorParams { victims: 1, generators: 1, ..GeneratorParams::new(33, 33) };
            let map = Arc::new(generate(&generator, derive_seed(seed, &[stream::FIELD])).unwrap().field);
            let (_, o) = run_with(map, vec![Algorithm::Edaea], StopRule::Coverage(1.0), 5000, Some(0.15), seed, params);
            early += (o.stop_reason == Some(StopReason::TeamDone)) as u32;
            covered += (o.coverage == 1.0) as u32;
        }
        eprintln!("slip 0.15: full coverage in {covered} of 32 runs, {early} done early, the rest still exploring at 5000 steps");
        assert!(early <= early_allowed, "{early} of 32 done before standing on every cell");
        assert!(covered * 2 > 32, "full coverage in {covered} of 32");
    }
}
