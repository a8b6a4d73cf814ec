//! A large field (issue 22): a 2048×2048 generated field with a 100-agent ANT team builds,
//! steps and explores. Kept short in steps: the speed and peak-memory figures over fields and
//! team sizes are `benches/growth/run`'s (docs/performance.md, "Growth with the work").

use std::sync::Arc;

use usar::field::{GeneratorParams, generate};
use usar::strategy::Algorithm;
use usar::{RunConfig, Sim, StopRule};

#[test]
fn a_2048_square_field_runs_a_100_agent_ant_team() {
    let params = GeneratorParams { victims: 7, generators: 20, ..GeneratorParams::new(2048, 2048) };
    let map = Arc::new(generate(&params, 1).unwrap().field);
    assert_eq!((map.width(), map.height()), (2048, 2048));
    let config = RunConfig { stop: StopRule::MaxSteps, max_steps: 150, ..RunConfig::new(vec![Algorithm::Ant; 100]) };
    let outcome = Sim::new(map.clone(), config, 1).unwrap().run();
    assert_eq!(outcome.steps, 150, "the step budget ends the run");
    assert_eq!(outcome.agent_steps.len(), 100, "a hundred agents");
    let walked = outcome.agent_steps.iter().filter(|&&d| d > 0).count();
    assert!(walked >= 50, "the mother releases the team into the field: {walked} of 100 walked");
    // The released agents spread out: the team covers three times the cells one agent's 150
    // steps could.
    assert!(outcome.covered_cells > 3 * 150, "{} cells covered", outcome.covered_cells);
}
