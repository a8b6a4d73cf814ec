//! A strategy written outside the crate (examples/nearest_unvisited/): registered, it runs in
//! a campaign beside a built-in one through the library, and the user's own `usar` built
//! around it (`usar::cli::main_with`, examples/nearest_unvisited/own_usar.rs) runs every
//! command with it — its section of `params` read from a scenario, its outcome column in
//! runs.csv, summary.csv, `--json` and the report, its overlay drawn by `usar animate`, and
//! its name in the app's list.

#[path = "../../examples/nearest_unvisited/strategy.rs"]
mod nearest;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use usar::campaign::{Execution, Shard, run_into};
use usar::scenario::ScenarioFile;
use usar::strategy::{Algorithm, register};

fn scene() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/nearest_unvisited/scene.ron")
}

#[test]
fn a_strategy_from_outside_the_crate_runs_in_a_campaign_beside_frontier() {
    let custom = register(nearest::NearestUnvisitedStrategy);
    let out = crate::support::scratch("custom-strategy");
    let exec = Execution { shard: Shard::WHOLE, resume: false, force: false, threads: 2, quiet: true };
    let (campaign, results) = run_into(ScenarioFile::load(&scene()).unwrap(), &out, exec).expect("the campaign runs");
    usar::report::write_report(&campaign, &results, &out).unwrap();
    assert_eq!(custom, "nearest-unvisited".parse().expect("registered under its command-line name"));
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
        assert!(r.outcome.column("nearest_route_length").is_some_and(|l| l >= 1.0), "its column: {:?}", r.outcome.columns);
    }

    // The outputs of `usar run` and the report, naming the team by its label.
    let summary = std::fs::read_to_string(out.join("summary.csv")).expect("summary.csv");
    let coverage = summary.lines().find(|l| l.starts_with("all,0,nearest-unvisited-3,coverage,")).expect("its coverage row");
    assert!(coverage.starts_with("all,0,nearest-unvisited-3,coverage,100,100,1,0,"), "{coverage}");
    assert!(summary.lines().any(|l| l.starts_with("all,0,nearest-unvisited-3,nearest_route_length,100,100,")), "its column summarised");
    assert!(!summary.lines().any(|l| l.starts_with("all,1,frontier-3,nearest_route_length,")), "Frontier has none of it");
    let runs = std::fs::read_to_string(out.join("runs.csv")).expect("runs.csv");
    assert_eq!(runs.lines().filter(|l| l.contains(",nearest-unvisited,")).count(), 100, "runs.csv names the strategy");
    let report = std::fs::read_to_string(out.join("report.md")).expect("report.md");
    assert!(report.contains("nearest-unvisited-3") && report.contains("frontier-3"));
    assert!(report.contains("| `nearest_route_length` |"), "the report has its column");
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn registering_a_name_twice_gives_the_first_registration() {
    let first = register(nearest::NearestUnvisitedStrategy);
    assert_eq!(register(nearest::NearestUnvisitedStrategy), first);
    assert_eq!("nearest-unvisited".parse::<Algorithm>().unwrap(), first);
}

/// The user's own `usar` (examples/nearest_unvisited/own_usar.rs).
fn own_usar() -> &'static str {
    env!("CARGO_BIN_EXE_usar-nearest-unvisited")
}

fn own(args: &[&str]) -> Output {
    let out = Command::new(own_usar()).args(args).current_dir(env!("CARGO_MANIFEST_DIR")).output().unwrap();
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    out
}

/// The example's scene, smaller, with a `params` section of the strategy's own: `reach`
/// limits how far an agent goes for an unvisited cell.
fn scene_with_reach(dir: &Path, reach: u32) -> PathBuf {
    let text = std::fs::read_to_string(scene()).unwrap().replace("count: 20", "count: 3").replace("runs: 5", "runs: 2");
    let section = format!("max_steps: 20000,\n    params: (patience: 3, nearest_unvisited: (reach: {reach})),");
    let path = dir.join(format!("reach_{reach}.ron"));
    std::fs::write(&path, text.replacen("max_steps: 20000,", &section, 1)).unwrap();
    path
}

/// A scenario with the strategy's section, written back as the app's Save writes it, reads
/// back the same section.
#[test]
fn a_strategys_section_is_written_back_with_the_scenario() {
    register(nearest::NearestUnvisitedStrategy);
    let dir = crate::support::scratch("section-written-back");
    let file = ScenarioFile::load(&scene_with_reach(&dir, 3)).unwrap();
    let reach = |f: &ScenarioFile| f.scenario.spec.params.section::<nearest::NearestParams>("nearest_unvisited").map(|p| p.reach);
    assert_eq!(reach(&file), Some(3));
    let text = ron::ser::to_string_pretty(&file.scenario, ron::ser::PrettyConfig::new().struct_names(true)).unwrap();
    assert!(text.contains("nearest_unvisited: NearestParams(\n            reach: 3,"), "{text}");
    let again = ScenarioFile::parse(text.as_bytes(), &dir.join("saved.ron")).unwrap();
    assert_eq!(reach(&again), Some(3));
    assert_eq!(again.scenario.spec.params, file.scenario.spec.params, "the same parameters, section and all");
}

#[test]
fn a_users_own_usar_runs_every_command_with_its_strategy() {
    let dir = crate::support::scratch("own-usar");
    let s = |p: &Path| p.to_str().unwrap().to_string();
    // `run` reads the section: the nearest cells only, and an agent with none near is done.
    let mut coverage = Vec::new();
    for reach in [1, 1000] {
        let out = dir.join(format!("out_{reach}"));
        own(&["run", &s(&scene_with_reach(&dir, reach)), "--out", &s(&out), "--quiet"]);
        let runs = std::fs::read_to_string(out.join("runs.csv")).unwrap();
        let header: Vec<&str> = runs.lines().next().unwrap().split(',').collect();
        let col = |name: &str| header.iter().position(|h| *h == name).unwrap_or_else(|| panic!("{name} in {header:?}"));
        let (cov, len, algorithm) = (col("coverage"), col("nearest_route_length"), col("algorithm"));
        let rows: Vec<Vec<&str>> = runs.lines().skip(1).map(|l| l.split(',').collect()).collect();
        let ours: Vec<&Vec<&str>> = rows.iter().filter(|r| r[algorithm] == "nearest-unvisited").collect();
        assert_eq!(ours.len(), 6);
        let within = |r: &&Vec<&str>| r[len].parse::<f64>().is_ok_and(|l| (1.0..=reach as f64).contains(&l));
        assert!(ours.iter().all(within), "route lengths within reach {reach}");
        assert!(rows.iter().filter(|r| r[algorithm] == "frontier").all(|r| r[len].is_empty()), "Frontier's runs leave it empty");
        coverage.push(ours.iter().map(|r| r[cov].parse::<f64>().unwrap()).sum::<f64>() / 6.0);
        // `report` adds the column's table.
        own(&["report", &s(&out)]);
        let report = std::fs::read_to_string(out.join("report.md")).unwrap();
        assert!(report.contains("## The strategies' own columns") && report.contains("| `nearest_route_length` |"), "{report}");
    }
    assert!(coverage[0] < 0.9 && coverage[1] == 1.0, "reach 1 stops short, 1000 covers: {coverage:?}");

    // `sim --json` carries the column, and a built-in strategy's JSON has none of it.
    let sim = |algorithm: &str| {
        let out = own(&["sim", "--size", "33x33", "--generators", "2", "--algorithm", algorithm, "--stop", "team-done", "--json"]);
        serde_json::from_slice::<serde_json::Value>(&out.stdout).unwrap()
    };
    assert!(sim("nearest-unvisited")["nearest_route_length"].as_f64().is_some_and(|l| l >= 1.0));
    assert!(sim("frontier").get("nearest_route_length").is_none());

    // `animate` draws its overlay: the targets' colour only with it on.
    let small = s(&scene_with_reach(&dir, 1000));
    let still = |overlays: &str| {
        let png = dir.join(format!("still_{overlays}.png"));
        own(&["animate", "--scenario", &small, "--still", "12", "--overlays", overlays, "--scale", "6", "--out", &s(&png), "--quiet"]);
        image::open(&png).unwrap().to_rgba8().pixels().filter(|p| p.0 == nearest::TARGET).count()
    };
    assert!(still("nearest-targets") > 20 && still("none") == 0, "the overlay's colour drawn only with it on");

    // The app lists it: its team in the status bar, its entry in the strategy list.
    #[cfg(feature = "gui")]
    {
        use crate::support::app::App;
        let display = crate::support::x11::Display::start();
        let mut app = App::open_program(&display, own_usar(), &scene());
        app.wait_for("the first frame", |app| app.status().starts_with("step 0 |"));
        assert!(app.status().contains("nearest-unvisited ×3"), "{}", app.status());
        app.click(&display, "strategy");
        let listed = |app: &App| app.control("strategy=nearest-unvisited").is_some() && app.control("strategy=frontier").is_some();
        app.wait_for("its entry in the list", listed);
    }
    let _ = std::fs::remove_dir_all(&dir);
}
