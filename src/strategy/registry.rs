//! The strategies usar can run, built-in or registered from outside the crate: each is one
//! [`Strategy`], named by an [`Algorithm`] handle in scenarios (`BrickMortar`), on the command
//! line (`brick-mortar`) and in a run's team.
//!
//! Writing one (README, "Write your own strategy"): a component for its agents' state, a
//! system in [`super::Decider::Other`] that sets each active agent's [`crate::agent::Intent`],
//! and an `impl Strategy` whose `build` adds the system and whose `equip` gives a boarded
//! agent the component; [`register`] it before a scenario naming it is read.

use std::fmt;
use std::str::FromStr;
use std::sync::{LazyLock, RwLock};

use bevy::prelude::*;
use serde::de::{self, EnumAccess, VariantAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use super::StrategyParams;
use super::parts::{OutcomeColumn, ParamsSection, StrategyOverlay};
use super::{ant, brick_mortar, brw, daea, eant, edaea, frontier, oracle, teslisma, tree};
use crate::agent::Led;
use crate::error::{Error, Result};

/// A strategy: its names, what it needs of the run, its systems and its agents' components.
pub trait Strategy: Send + Sync + 'static {
    /// The name in scenario files, as a RON identifier (`BrickMortar`).
    fn name(&self) -> &'static str;
    /// The command-line name, in kebab case (`brick-mortar`).
    fn cli_name(&self) -> &'static str;
    /// Keeps an occupancy grid memory (a [`crate::memory::MemorySlot`]), and so is subject to
    /// the error models (SPEC §5) and walks home when done.
    fn uses_memory(&self) -> bool;
    /// Its agents need memories of their own (no `memory: Shared`).
    fn needs_own_memory(&self) -> bool {
        false
    }
    /// Its agents report to the mother, who merges their grids and sends them in again
    /// ([`crate::mother::Reporter`]).
    fn reports_to_mother(&self) -> bool {
        false
    }
    /// Adds its systems (and resources) to a run's app; once per app, whatever the number of
    /// its agents. Plugins shared by several strategies are added with [`add_once`].
    fn build(&self, app: &mut App);
    /// Gives a newly boarded agent of id `id` its components (the memory slot and error
    /// models of a memory-based agent are given after).
    fn equip(&self, id: u16, agent: &mut EntityCommands);
    /// The overlays it draws over the field, in drawing order.
    fn overlays(&self) -> &'static [StrategyOverlay] {
        &[]
    }
    /// The outcome columns it measures of each run it takes part in.
    fn columns(&self) -> &'static [OutcomeColumn] {
        &[]
    }
    /// Its own section of a scenario's `params`, if it takes one.
    fn params(&self) -> Option<ParamsSection> {
        None
    }
    /// What the app's inspector shows of its agent `agent` beyond what every agent has:
    /// (label, value) rows.
    fn inspect(&self, world: &World, agent: Entity) -> Vec<(&'static str, String)> {
        let _ = (world, agent);
        Vec::new()
    }
    /// What its agents' LED colours mean (Table 6.1), for the app's legend.
    fn legend(&self) -> &'static [(&'static str, Led)] {
        &[]
    }
    /// Its part of a run's set-up beyond its systems, from the run's parameters: once per
    /// run whose team has it, before the first step (TeSLiSMA sets up how its mother merges
    /// and dispatches).
    fn configure(&self, params: &StrategyParams, world: &mut World) {
        let _ = (params, world);
    }
}

/// Adds `plugin` unless the app has it: for plugins several strategies share.
pub fn add_once<P: Plugin>(app: &mut App, plugin: P) {
    if !app.is_plugin_added::<P>() {
        app.add_plugins(plugin);
    }
}

/// A built-in strategy: its names, flags and functions.
struct Builtin {
    name: &'static str,
    cli_name: &'static str,
    memory: bool,
    own_memory: bool,
    reports: bool,
    build: fn(&mut App),
    equip: fn(u16, &mut EntityCommands),
    overlays: &'static [StrategyOverlay],
    configure: fn(&StrategyParams, &mut World),
    inspect: fn(&World, Entity) -> Vec<(&'static str, String)>,
    legend: &'static [(&'static str, Led)],
}

impl Strategy for Builtin {
    fn name(&self) -> &'static str {
        self.name
    }
    fn cli_name(&self) -> &'static str {
        self.cli_name
    }
    fn uses_memory(&self) -> bool {
        self.memory
    }
    fn needs_own_memory(&self) -> bool {
        self.own_memory
    }
    fn reports_to_mother(&self) -> bool {
        self.reports
    }
    fn build(&self, app: &mut App) {
        (self.build)(app)
    }
    fn equip(&self, id: u16, agent: &mut EntityCommands) {
        (self.equip)(id, agent)
    }
    fn overlays(&self) -> &'static [StrategyOverlay] {
        self.overlays
    }
    fn configure(&self, params: &StrategyParams, world: &mut World) {
        (self.configure)(params, world)
    }
    fn inspect(&self, world: &World, agent: Entity) -> Vec<(&'static str, String)> {
        (self.inspect)(world, agent)
    }
    fn legend(&self) -> &'static [(&'static str, Led)] {
        self.legend
    }
}

const fn builtin(
    name: &'static str,
    cli_name: &'static str,
    memory: bool,
    build: fn(&mut App),
    equip: fn(u16, &mut EntityCommands),
) -> Builtin {
    Builtin {
        name,
        cli_name,
        memory,
        own_memory: false,
        reports: false,
        build,
        equip,
        overlays: &[],
        configure: |_, _| {},
        inspect: |_, _| Vec::new(),
        legend: &[],
    }
}

/// The built-in strategies, in [`Algorithm`] order.
static BUILTINS: [Builtin; 11] = [
    builtin("Brw", "brw", false, brw::plugin, |_, a| {
        a.insert(brw::BrownianWalk::default());
    }),
    builtin("Ant", "ant", true, ant::plugin, |_, a| {
        a.insert(ant::Ant);
    }),
    builtin("Tree", "tree", true, tree::plugin, |_, a| {
        a.insert(tree::Tree::default());
    }),
    builtin("Oracle", "oracle", false, oracle::plugin, |_, a| {
        a.insert(oracle::Oracle);
    }),
    builtin(
        "BrickMortar",
        "brick-mortar",
        true,
        |app| add_once(app, brick_mortar::plugin),
        |_, a| {
            a.insert(brick_mortar::BrickMortar::default());
        },
    ),
    builtin(
        "HybridBrickMortar",
        "hybrid-brick-mortar",
        true,
        |app| add_once(app, brick_mortar::plugin),
        |_, a| {
            a.insert(brick_mortar::BrickMortar { hybrid: true, ..default() });
        },
    ),
    builtin("Frontier", "frontier", true, frontier::plugin, |_, a| {
        a.insert(frontier::Frontier::default());
    }),
    Builtin {
        inspect: daea::inspect,
        ..builtin("Daea", "daea", true, daea::plugin, |_, a| {
            a.insert(daea::Daea::default());
        })
    },
    Builtin {
        inspect: edaea::inspect,
        ..builtin(
            "Edaea",
            "edaea",
            true,
            |app| add_once(app, edaea::plugin),
            |_, a| {
                a.insert(edaea::Edaea::default());
            },
        )
    },
    builtin("Eant", "eant", true, eant::plugin, |id, a| {
        a.insert(eant::Eant::new(id));
    }),
    // TeSLiSMA's Fillers explore with EDAEA in local memories of their own (§6.2.3), and the
    // team reports to the mother (§6.2.4).
    Builtin {
        own_memory: true,
        reports: true,
        overlays: &teslisma::overlays::OVERLAYS,
        configure: teslisma::configure,
        inspect: teslisma::inspect,
        legend: &teslisma::LEGEND,
        ..builtin(
            "Teslisma",
            "teslisma",
            true,
            |app| {
                add_once(app, edaea::plugin);
                app.add_plugins(teslisma::plugin);
            },
            |_, a| teslisma::equip(a),
        )
    },
];

static REGISTRY: LazyLock<RwLock<Vec<&'static dyn Strategy>>> =
    LazyLock::new(|| RwLock::new(BUILTINS.iter().map(|b| b as &'static dyn Strategy).collect()));

/// Registers a strategy defined outside the crate and gives its handle. A name already
/// registered (in either form) gives the handle of the first registration.
pub fn register(strategy: impl Strategy) -> Algorithm {
    let mut registry = REGISTRY.write().expect("the registry is never poisoned");
    let clash = |s: &&dyn Strategy| s.name() == strategy.name() || s.cli_name() == strategy.cli_name();
    if let Some(i) = registry.iter().position(clash) {
        return Algorithm(i as u16);
    }
    registry.push(Box::leak(Box::new(strategy)));
    Algorithm(registry.len() as u16 - 1)
}

/// A strategy of the registry: built-in or registered. Ordered as registered (the
/// built-ins first, in the order of the constants below).
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Algorithm(u16);

#[allow(non_upper_case_globals)] // named as the enum variants they were, and as in scenarios
impl Algorithm {
    /// Brownian random walk, §3.1.3, Alg 4.
    pub const Brw: Self = Self(0);
    /// Least-visited neighbour, §3.3, Alg 2.
    pub const Ant: Self = Self(1);
    /// On-line spanning-tree coverage, §3.3, Alg 3.
    pub const Tree: Self = Self(2);
    /// Knows the map and the victims: the shortest path, §3.3.
    pub const Oracle: Self = Self(3);
    /// Brick & Mortar, §5.3, Alg 7.
    pub const BrickMortar: Self = Self(4);
    /// Brick & Mortar falling back to ANT when trapped, §2.3.1, §5.4.4.
    pub const HybridBrickMortar: Self = Self(5);
    /// Frontier-based exploration (Yamauchi), §5.2.
    pub const Frontier: Self = Self(6);
    /// Directed Ahead Exploration Agent: reward by effectiveness of coverage, §5.1–5.2, Alg 6.
    pub const Daea: Self = Self(7);
    /// Extended DAEA: Bayes belief over its pose and a dual-mode controller, §5.4, Alg 8.
    pub const Edaea: Self = Self(8);
    /// Extended ANT, §7.1, Alg 9.
    pub const Eant: Self = Self(9);
    /// The self-organised chain team with its mother, Ch 6, App E, Alg 10–18.
    pub const Teslisma: Self = Self(10);
}

impl Algorithm {
    /// The eleven strategies of the dissertation, whatever else is registered.
    pub fn builtins() -> Vec<Algorithm> {
        (0..BUILTINS.len() as u16).map(Algorithm).collect()
    }

    /// Every registered strategy, the built-ins first.
    pub fn all() -> Vec<Algorithm> {
        let n = REGISTRY.read().expect("the registry is never poisoned").len();
        (0..n as u16).map(Algorithm).collect()
    }

    /// Its strategy.
    pub fn strategy(self) -> &'static dyn Strategy {
        REGISTRY.read().expect("the registry is never poisoned")[self.0 as usize]
    }

    /// The command-line name (SPEC §10).
    pub fn name(self) -> &'static str {
        self.strategy().cli_name()
    }

    /// Keeps an occupancy grid memory, and so is subject to the error models (SPEC §5).
    pub fn uses_memory(self) -> bool {
        self.strategy().uses_memory()
    }

    pub fn needs_own_memory(self) -> bool {
        self.strategy().needs_own_memory()
    }

    pub fn reports_to_mother(self) -> bool {
        self.strategy().reports_to_mother()
    }

    fn find(matches: impl Fn(&dyn Strategy) -> bool) -> Option<Algorithm> {
        let registry = REGISTRY.read().expect("the registry is never poisoned");
        registry.iter().position(|s| matches(*s)).map(|i| Algorithm(i as u16))
    }

    fn names(form: fn(&dyn Strategy) -> &'static str) -> String {
        Self::all().into_iter().map(|a| form(a.strategy())).collect::<Vec<_>>().join(", ")
    }
}

impl fmt::Display for Algorithm {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// As in scenario files (`BrickMortar`).
impl fmt::Debug for Algorithm {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.strategy().name())
    }
}

impl FromStr for Algorithm {
    type Err = Error;

    /// The command-line name.
    fn from_str(s: &str) -> Result<Self> {
        Self::find(|a| a.cli_name() == s)
            .ok_or_else(|| Error::input(format!("unknown algorithm '{s}' (available: {})", Self::names(|a| a.cli_name()))))
    }
}

/// A unit variant of the enum `Algorithm`, as RON writes it.
impl Serialize for Algorithm {
    fn serialize<S: Serializer>(&self, serializer: S) -> std::result::Result<S::Ok, S::Error> {
        serializer.serialize_unit_variant("Algorithm", self.0 as u32, self.strategy().name())
    }
}

impl<'de> Deserialize<'de> for Algorithm {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> std::result::Result<Self, D::Error> {
        struct Named;

        impl Named {
            fn lookup<E: de::Error>(name: &str) -> std::result::Result<Algorithm, E> {
                Algorithm::find(|a| a.name() == name)
                    .ok_or_else(|| E::custom(format!("unknown algorithm `{name}` (available: {})", Algorithm::names(|a| a.name()))))
            }
        }

        impl<'de> Visitor<'de> for Named {
            type Value = Algorithm;

            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a strategy's name, such as `BrickMortar`")
            }

            fn visit_str<E: de::Error>(self, name: &str) -> std::result::Result<Algorithm, E> {
                Self::lookup(name)
            }

            fn visit_enum<A: EnumAccess<'de>>(self, data: A) -> std::result::Result<Algorithm, A::Error> {
                let (algorithm, variant) = data.variant_seed(Identifier)?;
                variant.unit_variant()?;
                Ok(algorithm)
            }
        }

        /// The variant's name, read as an identifier (as RON has it).
        struct Identifier;

        impl<'de> de::DeserializeSeed<'de> for Identifier {
            type Value = Algorithm;

            fn deserialize<D: Deserializer<'de>>(self, deserializer: D) -> std::result::Result<Algorithm, D::Error> {
                deserializer.deserialize_identifier(Named)
            }
        }

        deserializer.deserialize_enum("Algorithm", &[], Named)
    }
}
