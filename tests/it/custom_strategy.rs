//! A strategy written outside the crate (examples/nearest_unvisited/) registers itself and
//! runs in a campaign beside a built-in one, with every output and the report.

#[path = "../../examples/nearest_unvisited/main.rs"]
mod example;

use usar::strategy::Algorithm;

#[test]
fn a_strategy_from_outside_the_crate_runs_in_a_campaign_beside_frontier() {
    let out = std::env::temp_dir().join(format!("usar-custom-strategy-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let (campaign, results) = example::run_campaign(&example::scene(), &out, 2).expect("the campaign runs");
    let custom: Algorithm = "nearest-unvisited".parse().expect("registered under its command-line name");
    assert_eq!(campaign.file.scenario.teams[0].algorithm, custom);
    assert_eq!(format!("{custom:?}"), "NearestUnvisited");
    assert!(custom.uses_memory());
    assert!(Algorithm::all().contains(&custom) && !Algorithm::builtins().contains(&custom), "listed beside the eleven built-ins");

    // Every run of both teams, and the new one sweeps every reachable cell of every field.
    assert_eq!(results.runs.len(), campaign.run_count());
    let ours: Vec<_> = results.runs.iter().filter(|r| r.key.team == 0).collect();
    assert_eq!(ours.len(), 20 * 5);
    for r in &ours {
        assert_eq!(r.outcome.coverage, 1.0, "nearest-unvisited covers its field ({:?}: stopped by {:?})", r.key, r.outcome.stop_reason);
        assert!(r.outcome.agent_steps.iter().all(|&s| s > 0), "every agent was released and moved");
    }

    // The outputs of `usar run` and the report, naming the team by its label.
    let summary = std::fs::read_to_string(out.join("summary.csv")).expect("summary.csv");
    let coverage = summary.lines().find(|l| l.starts_with("all,0,nearest-unvisited-3,coverage,")).expect("its coverage row");
    assert!(coverage.starts_with("all,0,nearest-unvisited-3,coverage,100,100,1,0,"), "{coverage}");
    let runs = std::fs::read_to_string(out.join("runs.csv")).expect("runs.csv");
    assert_eq!(runs.lines().filter(|l| l.contains(",nearest-unvisited,")).count(), 100, "runs.csv names the strategy");
    let report = std::fs::read_to_string(out.join("report.md")).expect("report.md");
    assert!(report.contains("nearest-unvisited-3") && report.contains("frontier-3"));
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn registering_a_name_twice_gives_the_first_registration() {
    let first = example::strategy::register_strategy();
    assert_eq!(example::strategy::register_strategy(), first);
    assert_eq!("nearest-unvisited".parse::<Algorithm>().unwrap(), first);
}
