//! Every reading usar knows, with the lines of the dissertation it rests on (SPEC §8a;
//! `docs/interpretations.md` gives each its full paragraph).

use super::{Reading, Stage};
use crate::metrics::StopRule;
use crate::mother::TeamCoverage;
use crate::strategy::teslisma::FillerDone;
use crate::strategy::teslisma::{PairRelease, WallMoves};
use crate::strategy::{BmLoopDetection, BmMarking, HybridFallback};
use crate::strategy::{BrwSegment, BrwTurn, DaeaSecondMode, EdaeaFallback, EdaeaRewardGate, EdaeaSequenceEnd, FrontierGoal};
use crate::strategy::{EantScatter, EantWeights, TreeRandomStep};
use crate::strategy::{EdaeaHorizon, EdaeaObservation};

use super::kinds::{BenchmarkH, OdometryEffect, QeeUnits, TeamMemory};

/// Scenes whose fields are chosen by their FDP (`fdp_band`) or whose claims read it.
const FDP_SCENES: &[&str] = &[
    "fig3_5_fdp_vs_brw",
    "fig3_5_any_fdp",
    "fig3_8_tree_ant_brw_oracle",
    "fig4_2_4_3_psd_regression",
    "fig4_4_oracle_vs_predicted",
    "fig5_1_discovery_33",
    "sec4_3_2_estimate_params",
    "fig6_13_tech1_50",
    "fig6_14_tech2_50",
    "fig6_15_tech1_100",
    "fig6_16_kidnap",
    "fig6_17_18_percentage",
    "fig7_1_multiagent",
    "fig7_2_team_size",
    "sec8_1_1_pvalues",
    "table6_3_6_4_efficiency",
];

/// Scenes with a TeSLiSMA team.
const TESLISMA_SCENES: &[&str] = &[
    "fig6_13_tech1_50",
    "fig6_14_tech2_50",
    "fig6_15_tech1_100",
    "fig6_16_kidnap",
    "fig6_17_18_percentage",
    "fig7_1_multiagent",
    "fig7_2_team_size",
    "sec8_1_1_pvalues",
    "table6_3_6_4_efficiency",
];

/// Scenes with a claim on a BRW team. (EANT's scatter walks Brownian segments only under
/// `eant-scatter=brownian`, and an ablation changes one reading at a time.)
const BRW_SCENES: &[&str] = &[
    "fig3_5_fdp_vs_brw",
    "fig3_5_any_fdp",
    "fig4_2_4_3_psd_regression",
    "fig4_4_oracle_vs_predicted",
    "fig5_1_discovery_33",
    "fig7_2_team_size",
];

/// Scenes with an EDAEA team or TeSLiSMA's Fillers, which explore by EDAEA.
const EDAEA_SCENES: &[&str] = &[
    "fig5_4_odometry_error",
    "fig5_5_edaea_coverage",
    "sec5_4_2_frontier_reach",
    "fig6_13_tech1_50",
    "fig6_14_tech2_50",
    "fig6_15_tech1_100",
    "fig6_16_kidnap",
    "fig6_17_18_percentage",
    "fig7_1_multiagent",
    "fig7_2_team_size",
    "sec8_1_1_pvalues",
    "table6_3_6_4_efficiency",
];

/// Scenes with a frontier explorer: DAEA's frontier mode, EDAEA's fallback, the Fillers.
const FRONTIER_SCENES: &[&str] = &[
    "fig5_1_discovery_33",
    "fig5_4_odometry_error",
    "sec5_4_2_frontier_reach",
    "fig6_13_tech1_50",
    "fig6_14_tech2_50",
    "fig6_15_tech1_100",
    "fig6_16_kidnap",
    "fig6_17_18_percentage",
    "fig7_1_multiagent",
    "fig7_2_team_size",
    "sec8_1_1_pvalues",
    "table6_3_6_4_efficiency",
];

/// Scenes with a Brick & Mortar or Hybrid B&M team.
const BM_SCENES: &[&str] = &[
    "fig5_1_discovery_33",
    "fig5_4_odometry_error",
    "sec5_3_bm_completion_with_error",
    "fig7_1_multiagent",
    "fig7_2_team_size",
    "sec8_1_1_pvalues",
];

/// Scenes whose memory-based teams run under the 6.6 % odometry error without slip.
const ODOMETRY_SCENES: &[&str] =
    &["fig5_4_odometry_error", "sec5_3_bm_completion_with_error", "fig7_1_multiagent", "fig7_2_team_size", "sec8_1_1_pvalues"];

/// Scenes with a Hybrid B&M team: the odometry scenes, every one of which has one.
const HYBRID_BM_SCENES: &[&str] = ODOMETRY_SCENES;

/// TeSLiSMA scenes that spread by Technique 1 (all but Fig 6.14's Technique 2).
const TECHNIQUE1_SCENES: &[&str] = &[
    "fig6_13_tech1_50",
    "fig6_15_tech1_100",
    "fig6_16_kidnap",
    "fig6_17_18_percentage",
    "fig7_1_multiagent",
    "fig7_2_team_size",
    "sec8_1_1_pvalues",
    "table6_3_6_4_efficiency",
];

/// Scenes with a TREE team.
const TREE_SCENES: &[&str] = &[
    "fig3_8_tree_ant_brw_oracle",
    "fig4_4_oracle_vs_predicted",
    "fig5_1_discovery_33",
    "fig5_4_odometry_error",
    "table6_3_6_4_efficiency",
    "fig7_1_multiagent",
    "fig7_2_team_size",
];

/// Scenes with an EANT team.
const EANT_SCENES: &[&str] = &["fig7_1_multiagent", "fig7_2_team_size"];

/// The scenes of Ch 6–7 that compare teams which may share what they learn.
const SHARING_SCENES: &[&str] = &["fig7_1_multiagent", "fig7_2_team_size", "table6_3_6_4_efficiency"];

pub static READINGS: &[Reading] = &[
    Reading {
        name: "q-ee-units",
        values: &["cells-per-agent-hour", "m2-per-agent-hour"],
        sections: "§4.2 eq 4.2 and under eq 4.1 (A_Ac counts visited cells); Tables 6.3–6.4 \"m²/hour\" (2.48, 2.61)",
        rationale: "SPEC §8: the stated values exceed 1 m² per agent-hour, the most one agent can cover (0.01 m² cell per 0.01 h step); in cells per agent-hour (eq 4.2's number) they are possible",
        scenes: &["table6_3_6_4_efficiency"],
        stage: Stage::Report,
        only_in: None,
        get: |s| Some(s.readings.q_ee_units as usize),
        set: |s, i| s.readings.q_ee_units = [QeeUnits::CellsPerAgentHour, QeeUnits::M2PerAgentHour][i],
    },
    Reading {
        name: "benchmark-h",
        values: &["2-fdp", "2-fdp-2d"],
        sections: "§4.4: \"H = 2 − FD\" before eq 4.10, the PSD of eq 4.10–4.15 and Alg 5; the text after Alg 5: the fractal dimension computed \"using the FracLac tool\"",
        rationale: "SPEC §8: the dimension is FracLac's, the FDP convention of §3.2.2 (2.45–2.75), so H = 2 − FDP (−0.75 to −0.45, outside any Hurst range); 2 − fdp_2d, the planar dimension, gives 0.25–0.55",
        scenes: &["fig4_2_4_3_psd_regression", "fig4_4_oracle_vs_predicted"],
        stage: Stage::Report,
        only_in: None,
        get: |s| Some(s.readings.benchmark_h as usize),
        set: |s, i| s.readings.benchmark_h = [BenchmarkH::TwoMinusFdp, BenchmarkH::TwoMinusFdp2d][i],
    },
    Reading {
        name: "odometry-effect",
        values: &["false-visits", "false-visits-and-slip"],
        sections: "§5.4.4: every 15 steps the agent picks a cell \"and add it to the list of visited and explored cells\" (6.6 %); §5.4: slip, T of the transition model, 0.15; §6.2.3 \"odometry errors due to slippage\"",
        rationale: "§5.4.4 makes the error false records in memory, so by default no pose is wrong; the alternative adds §5.4's slip of 0.15 where the odometry error acts (§6.2.3 ties the error to slippage), which gives EDAEA's filter something to do",
        scenes: ODOMETRY_SCENES,
        stage: Stage::Run,
        only_in: None,
        get: |s| Some(s.readings.odometry_effect as usize),
        set: |s, i| s.readings.odometry_effect = [OdometryEffect::FalseVisits, OdometryEffect::FalseVisitsAndSlip][i],
    },
    Reading {
        name: "estimate-stop",
        values: &["first-victim", "full-coverage"],
        sections: "§4.3.2: n = 7 and P̄ = 0.83 from ANT runs on 70 fields of 50×50, \"for the minimum discovery time of each search field\", cells \"revisited up to 7 times … to find a goal\"",
        rationale: "the text's runs end at the goal, and so do ours by default; full coverage is no reading of the text but a check of how far n and P̄ depend on the stop (a run to full coverage revisits far more)",
        scenes: &["sec4_3_2_estimate_params"],
        stage: Stage::Run,
        only_in: Some(&["sec4_3_2_estimate_params"]),
        get: |s| match s.stop {
            StopRule::FirstVictim => Some(0),
            StopRule::Coverage(f) if f >= 1.0 => Some(1),
            _ => None,
        },
        set: |s, i| s.stop = [StopRule::FirstVictim, StopRule::Coverage(1.0)][i],
    },
    Reading {
        name: "fd-edge-boxes",
        values: &["share", "whole"],
        sections: "§3.2.2 (box counting of pathways and obstacles with FracLac, boxes up to 40 % of the image); §2.2.2; the dissertation says nothing of edge boxes",
        rationale: "usar's: a box that reaches past the bounding box counts by its share inside it, which removes the low bias of partly filled boxes (a square gives 2); FracLac, which gave every FDP band of the dissertation, counts them whole",
        scenes: FDP_SCENES,
        stage: Stage::Field,
        only_in: None,
        get: |s| Some(s.readings.edge_boxes as usize),
        set: |s, i| s.readings.edge_boxes = [crate::field::EdgeBoxes::Share, crate::field::EdgeBoxes::Whole][i],
    },
    Reading {
        name: "team-memory",
        values: &["own", "shared-ant-marks", "shared-except-hybrid"],
        sections: "§3.3: \"All the visited cells are recorded in an occupancy grid memory\" (ANT after [KL01]); §5.3 \"There is no interaction among the agents\"; §7.1: \"all algorithms except Hybrid-B&M (with no information sharing among the team) and EANT\"; §6.5 \"the traditional collaborating TREE system\"",
        rationale: "Ch 5 gives every agent its own memory and says so; §7.1's aside suggests the other Ch 7 teams shared (shared-except-hybrid), and ants of [KL01] read each other's marks (shared-ant-marks); only in the Ch 6–7 comparisons",
        scenes: SHARING_SCENES,
        stage: Stage::Run,
        only_in: Some(SHARING_SCENES),
        get: |s| Some(s.readings.team_memory as usize),
        set: |s, i| s.readings.team_memory = [TeamMemory::Own, TeamMemory::SharedAntMarks, TeamMemory::SharedExceptHybrid][i],
    },
    Reading {
        name: "brw-turn",
        values: &["any", "no-reversal"],
        sections: "§3.1.3: the agent \"selects one of the sensor directions randomly if it reads empty space\"; Alg 4 line 9: \"select a free cell randomly, direction α\"",
        rationale: "the text names no exception, so the way back is one of the four; no-reversal excludes it unless it is the only open way",
        scenes: BRW_SCENES,
        stage: Stage::Run,
        only_in: None,
        get: |s| Some(s.params.brw_turn as usize),
        set: |s, i| s.params.brw_turn = [BrwTurn::Any, BrwTurn::NoReversal][i],
    },
    Reading {
        name: "brw-segment-units",
        values: &["steps", "seconds"],
        sections: "§3.1.3 eq 3.1: ω = |1/GRN × Δt| seconds with Δt = 36 s; Alg 4 line 6 counts ω down by one per time step",
        rationale: "ω seconds make ω/Δt steps, so Δt cancels: max(1, round(|1/Z|)) steps; seconds takes Alg 4's count at its word, max(1, round(36/|Z|)) steps",
        scenes: BRW_SCENES,
        stage: Stage::Run,
        only_in: None,
        get: |s| Some(s.params.brw_segment as usize),
        set: |s, i| s.params.brw_segment = [BrwSegment::Steps, BrwSegment::Seconds][i],
    },
    Reading {
        name: "tree-random-step",
        values: &["random-step", "strict"],
        sections: "§3.3 Alg 3 lines 14–29 (lines 22–24: \"select randomly a free cell x' = neighbourcell(x)\", \"stack = x\", \"parent_cell = x'\"); §3.3: \"it returns to its parent and rechecks the neighbours … If the parent cell did not scan any new cell, it selects a random free cell around it\"",
        rationale: "Alg 3's letter: back at the parent (one step back from a dead end: the prose wins over line 1's parent_cell (0, 0), which would send it back to the start unscanned) with nothing unvisited, a random free neighbour becomes the parent where the scan repeats; done when its memory is complete; strict, usar's former TREE, backs on until its stack is empty",
        scenes: TREE_SCENES,
        stage: Stage::Run,
        only_in: None,
        get: |s| Some(s.params.tree_random_step as usize),
        set: |s, i| s.params.tree_random_step = [TreeRandomStep::RandomStep, TreeRandomStep::Strict][i],
    },
    Reading {
        name: "eant-weights",
        values: &["weights-alone", "visits-then-weights"],
        sections: "§7.1: \"it selects among the free segments the one with minimum weight\"; Alg 9 lines 1–30; eq 7.3–7.4 (W_o = λ(NP + N_θn)/Ns + (1 − λ)W for the segment opposite angle_p)",
        rationale: "the letter ranks free segments by eq 7.4's weight alone (it may rock in a dead end and never complete its memory: the step budget ends the run); eq 7.3–7.4 and §7.1 give the opposite segment the NP penalty and win over Alg 9 lines 11/18, which swap W_o and W_s; Alg 9's W_min = 1 start is dropped (the lightest is taken); visits-then-weights, usar's former EANT, is ANT with the weight ordering equally visited segments",
        scenes: EANT_SCENES,
        stage: Stage::Run,
        only_in: None,
        get: |s| Some(s.params.eant_weights as usize),
        set: |s, i| s.params.eant_weights = [EantWeights::WeightsAlone, EantWeights::VisitsThenWeights][i],
    },
    Reading {
        name: "eant-scatter",
        values: &["default-angle", "brownian"],
        sections: "§7.1: \"it tries to avoid it by using the BRW algorithm, where its time limit is ω = PRE_DEFINED_STEPS × 36. Once the obstacle has been avoided it continues to follow the default angle\"; Table 7.1 (NP: \"Number of steps that agent follows angle_p\"); Alg 9 lines 36–38; Alg 4 lines 5–10",
        rationale: "Alg 4 with θ = angle_p for ω = NP × 36 s (NP steps) picks a random free cell at an obstacle, after which the next step starts from angle_p again: NP steps, the default angle wherever open and a random free step of the four at each obstacle (every step counts: counting only steps along angle_p would leave an agent whose angle never opens scattering for ever); brownian, usar's former scatter, gets round obstacles by eq 3.1 segments (\"using the BRW algorithm\")",
        scenes: EANT_SCENES,
        stage: Stage::Run,
        only_in: None,
        get: |s| Some(s.params.eant_scatter as usize),
        set: |s, i| s.params.eant_scatter = [EantScatter::DefaultAngle, EantScatter::Brownian][i],
    },
    Reading {
        name: "frontier-goal",
        values: &["random", "nearest"],
        sections: "§5.2 Basic Frontier-based: \"It marks them as its goal cells … the shortest obstacle-free path to the cell containing the goal location. Among multi goal cells one will be selected randomly\"",
        rationale: "the text picks one of its goal cells at random and takes the shortest path to it; nearest is Yamauchi's explorer, which §5.2 cites, and usar's former default (the nearest frontier, ties at random)",
        scenes: FRONTIER_SCENES,
        stage: Stage::Run,
        only_in: None,
        get: |s| Some([FrontierGoal::Random, FrontierGoal::Nearest].iter().position(|&g| g == s.params.frontier_goal).expect("listed")),
        set: |s, i| s.params.frontier_goal = [FrontierGoal::Random, FrontierGoal::Nearest][i],
    },
    Reading {
        name: "daea-second-mode",
        values: &["penalised", "no-gain", "own-reward", "max-pcr"],
        sections: "§5.2 eq 5.2 (a* = max E[R(s)] if R ≠ −1, max Nr otherwise); §5.2 \"When all eligible cells around the agent have R = −1, the agent moves to a boundary\"; Alg 6 lines 7–16; §5.1 \"we apply a reward function (equ: 5.1) after each time step\"",
        rationale: "penalised, the text's words (l.1317) and SPEC §6's rule: frontier mode only when every eligible neighbour has R = −1; no-gain, SPEC §6's former rule: also when no neighbour improves U; own-reward: when the agent's latest step earned −1; the mode's action is a frontier walk in these three (eq 5.2's max Nr read as §5.2's walk to a boundary); max-pcr is Alg 6 at its word: at all R = −1 a step to the neighbour of largest P^Cr, no frontier mode",
        scenes: &["fig5_1_discovery_33"],
        stage: Stage::Run,
        only_in: None,
        get: |s| Some(s.params.daea_second_mode as usize),
        set: |s, i| {
            s.params.daea_second_mode =
                [DaeaSecondMode::Penalised, DaeaSecondMode::NoGain, DaeaSecondMode::OwnReward, DaeaSecondMode::MaxPcr][i]
        },
    },
    Reading {
        name: "edaea-fallback",
        values: &["frontier", "ant"],
        sections: "§5.4.4: \"ANT algorithm can help this technique to deal with its positional uncertainty and complete its exploration\"",
        rationale: "EDAEA builds on DAEA, whose own second mode (the frontier) completes exploration; ant follows §5.4.4's suggestion, said there of the frontier technique and DAEA under odometry errors; under slip, frontier too takes ANT steps once every target is given up",
        scenes: EDAEA_SCENES,
        stage: Stage::Run,
        only_in: None,
        get: |s| Some(s.params.edaea_fallback as usize),
        set: |s, i| s.params.edaea_fallback = [EdaeaFallback::Frontier, EdaeaFallback::Ant][i],
    },
    Reading {
        name: "edaea-reward-gate",
        values: &["lambda", "lambda-and-new-ground"],
        sections: "§5.4.2: \"All the cells with values of Λ ≤ n′ are categorised as a valid evidence\"; eq 5.6, eq 5.9 (argmax V if Λ ≤ n′); §5.4.4 (\"lower than a predefined threshold (Λ ≤ n′) it selects an action with the highest expected reward\"); Alg 8 line 8 (\"if Λ ≤ n\")",
        rationale: "the text gates the reward mode by Λ ≤ n′ alone, three times (Alg 8's n is their shorthand for n′ = n T); its V sums an unbounded horizon (edaea-horizon), which pulls the agent to new ground at any distance, so nothing more is needed (under the unbounded V, an agent with no new ground in reach of any move seeks it by its frontier mode instead); lambda-and-new-ground, usar's former gate, also wants the action to lead onto a new cell, the stand-in it needed while V looked two steps ahead (with lambda alone and the two-step V, 9 of 24 ten-agent TeSLiSMA teams on 50×50 were still going at 50 000 steps)",
        scenes: EDAEA_SCENES,
        stage: Stage::Run,
        only_in: None,
        get: |s| {
            Some(
                [EdaeaRewardGate::Lambda, EdaeaRewardGate::LambdaAndNewGround]
                    .iter()
                    .position(|&v| v == s.params.edaea_reward_gate)
                    .expect("listed"),
            )
        },
        set: |s, i| s.params.edaea_reward_gate = [EdaeaRewardGate::Lambda, EdaeaRewardGate::LambdaAndNewGround][i],
    },
    Reading {
        name: "edaea-horizon",
        values: &["unbounded", "two-step"],
        sections: "§5.4.2: \"The expected gained reward (V) is estimated by V = E[Σ_{t=1}^∞ γ^t R_t], where γ is set to 0.95\" (l.1490); eq 5.9 (argmax V(s′)); Alg 8 line 5 (\"V: compute(γ, R); (expected reward)\")",
        rationale: "the text's V is an unbounded discounted sum: usar takes eq 5.1's reward on landing (by T) and the discounted gain of the nearest new ground memory can reach from there, however far (eq 5.1's reward differs between cells only by whether Nr grows, so beyond the first step the first new cell's gain ranks the actions; the new cells behind it, discounted further, are left out); with no new ground in reach of any landing V ranks nothing and the agent takes its frontier mode; two-step is usar's former V, the landing's reward plus γ times the best one move further, which sees no new ground more than two cells away",
        scenes: EDAEA_SCENES,
        stage: Stage::Run,
        only_in: None,
        get: |s| Some(s.params.edaea_horizon as usize),
        set: |s, i| s.params.edaea_horizon = [EdaeaHorizon::Unbounded, EdaeaHorizon::TwoStep][i],
    },
    Reading {
        name: "edaea-observation",
        values: &["perfect", "window-against-memory"],
        sections: "§5.4: \"the IR sensor inputs are perfect at detecting empty and occupied cells inside its eight segmented window vision O(s′, a, z) = 1\" (l.1445); Alg 8 line 2 (\"O = 1; … b0 = 1\") and line 4 (b by eq 5.5); §5.4.3: \"Since we assume that the observation is complete therefore, we approximate our belief points as: Bel(s_t) ≈ T(s′, a, s)\"",
        rationale: "with O = 1 and a certain prior at every step (b0 = 1 inside Alg 8's loop) eq 5.5 leaves the transition alone: Bel(s′) = T(s′, a, s), the pose is dead reckoning's, every arrival is booked where it names, and Cr and Nr carry T (§5.4); window-against-memory is usar's former filter, the belief carried from step to step and corrected by comparing the window with memory around each cell (ε = edaea_mismatch per disagreement), which moves the pose where memory's false records contradict what is sensed",
        scenes: EDAEA_SCENES,
        stage: Stage::Run,
        only_in: None,
        get: |s| Some(s.params.edaea_observation as usize),
        set: |s, i| s.params.edaea_observation = [EdaeaObservation::Perfect, EdaeaObservation::WindowAgainstMemory][i],
    },
    Reading {
        name: "filler-done",
        values: &["known", "stood-on"],
        sections: "Alg 8 line 19–25: \"if the selected cell is not revisited then Fill the ogm … if ogm is completed then return ogm\" (l.1616); §6.2.3 (a Filler explores its frame with EDAEA); §6.2.6: \"every agent fills more than 50% of the available cells in its predefined local memory\" (l.1897); §6.2.3: automatic filling \"makes the agent think its memory grid is completely filled\" (l.1823); §5.3: coverage as \"all the free passable cells … visited at least once\" (l.1338)",
        rationale: "an occupancy grid is completed when every cell it can reach holds a value, free or occupied, stood on or not: known, the default, ends a Filler there, and its team's coverage is what the mother's map holds (team-coverage); stood-on is usar's former end, every known free cell of the frame also stood on; a lone EDAEA agent keeps stood-on either way, as Ch 5 measures coverage by cells visited (l.1338; eq 4.1, l.1081); Alg 8 fills the ogm on stepping onto a new cell (lines 19–21), which leans the other way, and the text applies line 25 to lone agents too",
        scenes: TESLISMA_SCENES,
        stage: Stage::Run,
        only_in: None,
        get: |s| Some(s.params.teslisma.filler_done as usize),
        set: |s, i| s.params.teslisma.filler_done = [FillerDone::Known, FillerDone::StoodOn][i],
    },
    Reading {
        name: "team-coverage",
        values: &["mother-map", "stood-on"],
        sections: "§6.6: the rescue team \"need to compare the size of this composite memory grid to the size of the search field frame size\", more agents are sent \"when less than 95% of the passable search environment is explored\" (l.1983); §1.3: robots \"should also report back their findings (recorded occupancy grid memory) to their base station … cover the complete search field (metric: 'coverage time')\" (l.303); eq 4.1: A_Ac approximated \"by the number of visited cells by the team of agents\" (l.1081), for the Ch 6 metrics (l.1074); SPEC §8",
        rationale: "Ch 6 has the team's findings reported to the mother and her composite grid compared with the field (l.1983, there to decide whether to send more agents): mother-map, the default, counts a reachable cell once a delivery has merged it into her map as free (eq 6.6), so coverage time includes the way home and a cell only sensed counts; stood-on is SPEC §8's and eq 4.1's count, cells some agent stood on, usar's former count; teams without a mother always count stood-on, so Tables 6.3–6.4 set a TeSLiSMA team's map count against TREE's cells stood on, and p_EA, Q_EE and R_SC follow the count where eq 4.1 says visited cells",
        scenes: TESLISMA_SCENES,
        stage: Stage::Run,
        only_in: None,
        get: |s| Some(s.params.teslisma.coverage as usize),
        set: |s, i| s.params.teslisma.coverage = [TeamCoverage::MotherMap, TeamCoverage::StoodOn][i],
    },
    Reading {
        name: "edaea-sequence-end",
        values: &["fixed-endpoints", "first-new-cell"],
        sections: "§5.4.3: \"all the available sequence of actions that enable the agent to reach to its defined end points … {s9, s10, …, s24}\", H(T_s1, T_s21); §5.4.2: 2, 3, 4 actions \"respectively 24, 48, and 80 belief points\", yet \"48 belief points, with a sequence of 4 actions\"",
        rationale: "the text fixes the end points: a sequence of k actions ends on the ring k cells away (s9–s24 for 2) and H sums every cell it passes; where §5.4.2's 48 points and 4 actions break the pairing, the ring is the sequence's (4 away); first-new-cell is usar's former end, on the first new cell reached",
        scenes: EDAEA_SCENES,
        stage: Stage::Run,
        only_in: None,
        get: |s| Some(s.params.edaea_sequence_end as usize),
        set: |s, i| s.params.edaea_sequence_end = [EdaeaSequenceEnd::FixedEndpoints, EdaeaSequenceEnd::FirstNewCell][i],
    },
    Reading {
        name: "bm-loop-detection",
        values: &["memory-walk", "tags"],
        sections: "§5.3: B&M [FTL07] \"specifically designed for intelligent environments\", \"apply some changes to the algorithm so that our mini robots can utilise it even inside a non intelligent environment\", \"There is no interaction among the agents\"; Ferranti, Trigoni & Levene 2007 (navigation, loop detection, control, closing, cleaning)",
        rationale: "SPEC §6 fixes memory-walk, its stand-in for Ferranti's tags: a shortest walk through explored cells to the nearest unexplored one; tags keeps the paper's navigation (explored neighbours when no unexplored one is left, loops found by the agent's own tags, kept in its memory as §5.3 has no intelligent environment and no interaction, then closed), its loop phases after the MAES implementation, as the paper's text was not to hand; it does not always stop (a known limit: on about half of the error-free 30×30 test fields it walks its explored cells to the step limit)",
        scenes: BM_SCENES,
        stage: Stage::Run,
        only_in: None,
        get: |s| {
            Some(
                [BmLoopDetection::MemoryWalk, BmLoopDetection::Tags].iter().position(|&v| v == s.params.bm_loop_detection).expect("listed"),
            )
        },
        set: |s, i| s.params.bm_loop_detection = [BmLoopDetection::MemoryWalk, BmLoopDetection::Tags][i],
    },
    Reading {
        name: "bm-marking",
        values: &["connectivity", "two-walls"],
        sections: "Alg 7 lines 2–15 (moving EAST or NORTH: visited if \"A.scanSouthWall == \"TRUE\" AND A.scanWestWall == \"TRUE\"\"; WEST or SOUTH: north and east walls); §5.3 \"The main rule … never to mark the current cell as visited if, by doing so, it blocks the path between two accessible cells\" and its example (\"moving west or south, it scans its south wall\")",
        rationale: "the text contradicts itself: §5.3's main rule (Ferranti's) keeps the accessible cells connected, Alg 7's listing marks by two walls, and the prose's own example matches neither; SPEC §6 fixes the main rule (\"unless that disconnects its accessible neighbours\"), the default; two-walls is Alg 7 at its word, which walls off pockets even without error (4 of 12 error-free 30×30 test fields completed)",
        scenes: BM_SCENES,
        stage: Stage::Run,
        only_in: None,
        get: |s| Some([BmMarking::Connectivity, BmMarking::TwoWalls].iter().position(|&v| v == s.params.bm_marking).expect("listed")),
        set: |s, i| s.params.bm_marking = [BmMarking::Connectivity, BmMarking::TwoWalls][i],
    },
    Reading {
        name: "hybrid-fallback",
        values: &["when-trapped", "when-done"],
        sections: "§2.3.1 [FTL08] \"able to rescue an agent from trapping inside a search field, because of the transition errors\"; §5.4.4 \"it acts as an ANT agent to keep off from being trapped\"; §8.1.2 \"Hybrid-B&M agents believed that they filled their occupancy grid memory completely\"",
        rationale: "the text has the hybrid act as ANT whenever it is trapped, and stop when it believes its memory complete: when-trapped takes ANT's step at once whenever its walls leave it no accessible 4-neighbour, and whenever B&M finds no way on, looking for one again every step; when-done is usar's former reading, ANT only once B&M finds no way on, looking again every 16 steps; both fall back in nearly the same places, so they differ little",
        scenes: HYBRID_BM_SCENES,
        stage: Stage::Run,
        only_in: None,
        get: |s| Some(s.params.hybrid_fallback as usize),
        set: |s, i| s.params.hybrid_fallback = [HybridFallback::WhenTrapped, HybridFallback::WhenDone][i],
    },
    Reading {
        name: "technique1-agents",
        values: &["pair-two", "pair-rear-half", "one"],
        sections: "§6.2.4 Technique 1: \"dispatches two agents after nns time steps. One of these is a Filler and the other one the Head\" (l.1852); eq 6.5 (nnr = ana/2); §6.2.2 \"the tail of the chain will sever its connection\"",
        rationale: "Technique 1 dispatches two agents, a Filler and a Head: pair-two is its letter (the Tail a Filler, the agent before it a Head alone — with nobody behind it, Alg 15 has that Head step back and fill, so each release drops two Fillers a cell or two apart); pair-rear-half lets eq 6.5's rear nnr leave (Technique 2's count; the Tail a Filler, the front a Head the others follow), usar's former default; one is the Tail alone",
        scenes: TECHNIQUE1_SCENES,
        stage: Stage::Run,
        only_in: None,
        get: |s| {
            let t = &s.params.teslisma;
            Some(if !t.release_pair {
                2
            } else if t.pair == PairRelease::Two {
                0
            } else {
                1
            })
        },
        set: |s, i| {
            let t = &mut s.params.teslisma;
            (t.release_pair, t.pair) = [(true, PairRelease::Two), (true, PairRelease::RearHalf), (false, PairRelease::RearHalf)][i];
        },
    },
    Reading {
        name: "filler-frame-anchor",
        values: &["offset-6", "centred"],
        sections: "§6.2.3, Fig 6.8: the merging point at (x0, y0) = (6, 6) of the M′×M′ local frame",
        rationale: "§6.2.3 gives x0 = y0 = 6 for the merging point in the frame (X_robot = X_f − x0 read as the frame's origin 6 cells south-west of the release; the frame always extends north-east, whatever the chain's heading); centred, the release at the frame's centre, has no line of its own: the symmetric check",
        scenes: TESLISMA_SCENES,
        stage: Stage::Run,
        only_in: None,
        get: |s| {
            let t = &s.params.teslisma;
            if t.frame_offset == 6 {
                Some(0)
            } else if t.frame_offset == t.local_frame / 2 {
                Some(1)
            } else {
                None
            }
        },
        set: |s, i| s.params.teslisma.frame_offset = if i == 0 { 6 } else { s.params.teslisma.local_frame / 2 },
    },
    Reading {
        name: "filler-subspaces",
        values: &["distributed", "overlapping"],
        sections: "Ch 6 introduction: \"breaking the exploration area up into subspaces and distribute these among themselves\"; §6.2.3",
        rationale: "distributed: a Filler is not dropped where more than half its frame lies in one frame a teammate claimed, and the release waits (the half is usar's: no threshold is given); overlapping drops it anywhere, as \"merging local, often overlapping, memory grids\" (Ch 6) and §6.2.3's \"assign each subspace to two or more agents\" allow",
        scenes: TECHNIQUE1_SCENES,
        stage: Stage::Run,
        only_in: None,
        get: |s| {
            let share = s.params.teslisma.claimed_share;
            if share == 0.5 {
                Some(0)
            } else if share >= 1.0 {
                Some(1)
            } else {
                None
            }
        },
        set: |s, i| s.params.teslisma.claimed_share = [0.5, 1.0][i],
    },
    Reading {
        name: "wall-follow-directions",
        values: &["8", "4"],
        sections: "§6.2.1 and App E.1, Alg 18 (wall following: lines 20, 30, 40, 50 round a wall's end by a diagonal move)",
        rationale: "Alg 18 as written moves diagonally round a wall's end (8 directions), past the blocked corner SPEC §2 otherwise forbids cutting; 4 makes the diagonal a step and a turn",
        scenes: TESLISMA_SCENES,
        stage: Stage::Run,
        only_in: None,
        get: |s| Some(usize::from(s.params.teslisma.wall_moves != WallMoves::Eight)),
        set: |s, i| s.params.teslisma.wall_moves = [WallMoves::Eight, WallMoves::Four][i],
    },
    Reading {
        name: "redispatch",
        values: &["off", "on"],
        sections: "§6.2.6: \"Since we want to test the MAS performance in one experiment we add an extra feature\": (l.1895), a Filler must fill \"more than 50% of the available cells in its predefined local memory\" before it returns, else its frame grows by 10 cells (l.1897); §6.3: \"However, in practice, when each agent fills its local memory grid, it will return to report to the mother instead of extending the frame size. Thus, if further teams of agents are required, they will be dispatched\" (l.1913); §6.6 (more agents below 95 %)",
        rationale: "the Ch 6 experiments ran the chain and its Fillers, growing frames, in one experiment: off, the default, sends no one in again, and a run that does not reach full coverage ends when the team is done and counts as such; on is usar's former default: frames still grow, and the mother also sends returned agents in again toward what her map leaves unexplored — l.1913's \"in practice\" would stop growing frames instead, which on does not (usar's re-dispatch is also looser than §6.6: single agents, no 95 % gate, no recharge delay)",
        scenes: TESLISMA_SCENES,
        stage: Stage::Run,
        only_in: None,
        get: |s| Some(usize::from(s.params.teslisma.redispatch)),
        set: |s, i| s.params.teslisma.redispatch = i == 1,
    },
    Reading {
        name: "sealed-check",
        values: &["on", "off"],
        sections: "§6.2.3, the paragraph on odometry errors: the Filler follows the walls of an area before filling it, \"otherwise it will enter the sub-void\"",
        rationale: "§6.2.3 asks for the wall-following check before automatic filling; off fills what memory seals at once",
        scenes: TESLISMA_SCENES,
        stage: Stage::Run,
        only_in: None,
        get: |s| Some(usize::from(!s.params.teslisma.confirm_sealed)),
        set: |s, i| s.params.teslisma.confirm_sealed = i == 0,
    },
];
