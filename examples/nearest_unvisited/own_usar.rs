//! A user's own `usar`: the binary with every command of `usar` — `sim`, `run`, `thesis`,
//! `animate`, `gui`, … — and one more strategy, "nearest unvisited" (strategy.rs), written
//! outside the crate:
//!
//!     cargo run --release --bin usar-nearest-unvisited -- run examples/nearest_unvisited/scene.ron --out out/nearest
//!
//! runs the scene beside this file — it against Frontier on 20 generated fields — and writes
//! every output of `usar run` (runs.csv, summary.csv, …); `… -- report out/nearest` adds the
//! report, `… -- gui examples/nearest_unvisited/scene.ron` opens the app with the strategy in
//! its list. (In a crate of one's own this file is the crate's `src/main.rs`, with usar as a
//! dependency; here it is a binary of the usar package, so that the tests run it.)

mod strategy;

fn main() -> std::process::ExitCode {
    usar::cli::main_with(|strategies| {
        strategies.add(strategy::NearestUnvisitedStrategy);
    })
}
