//! Seeded, portable randomness (STYLE "Determinism is a feature").
//!
//! Every stream in a run descends from the scenario seed through [`derive_seed`], so a run's
//! result depends on its place in the campaign only, never on thread count or shard.

use rand::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;

/// The one PRNG of usar: xoshiro256++ — portable, fast, and fully determined by its seed.
pub type SimRng = Xoshiro256PlusPlus;

/// SplitMix64's finaliser: a bijective mix that spreads neighbouring inputs far apart.
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The seed of a child stream, from its parent seed and a path of indices
/// (e.g. `[FIELD, field_index]`). Stable across versions of usar's dependencies.
pub fn derive_seed(parent: u64, path: &[u64]) -> u64 {
    path.iter().fold(mix(parent ^ 0x5553_4152), |acc, &i| mix(acc.wrapping_add(0x9e37_79b9_7f4a_7c15) ^ mix(i)))
}

/// A generator seeded from a derived seed.
pub fn rng_from(seed: u64) -> SimRng {
    SimRng::seed_from_u64(seed)
}

/// Stream tags for [`derive_seed`] paths, so that sibling streams never coincide.
pub mod stream {
    pub const FIELD: u64 = 1;
    pub const RUN: u64 = 2;
    pub const AGENT: u64 = 3;
    pub const FDP_ATTEMPT: u64 = 4;
    pub const VICTIMS: u64 = 5;
    pub const WALK: u64 = 6;
    pub const KIDNAP: u64 = 7;
}
