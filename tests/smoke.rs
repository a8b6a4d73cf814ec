use std::sync::Arc;
use usar::field::{GeneratorParams, generate};
use usar::strategy::Algorithm;
use usar::{RunConfig, Sim};

#[test]
fn smoke() {
    let g = generate(&GeneratorParams::new(33, 33), 1).unwrap();
    println!("{:?} attempts {}", g.complexity, g.attempts);
    println!("{}", usar::field::files::to_ron(&g.field));
    let mut sim = Sim::new(Arc::new(g.field), RunConfig::new(vec![Algorithm::Brw; 3]), 5).unwrap();
    let out = sim.run();
    println!("{:?}", out);
}
