//! TeSLiSMA, the tethered search of limited-sensing multi-agents (Ch 6, App E, Alg 10–18;
//! SPEC §7): a self-organised chain team and its mother.
//!
//! - The mother releases the agents one by one; the first is the Head, the others join the
//!   end of the chain as it leaves the entrance ([`chain`], Alg 10–17). The Head follows the
//!   wall ([`wall`], Alg 18); every member moves into the cell of the one ahead, so the chain
//!   moves in lockstep and squeezes through one-cell corridors.
//! - Members leave the chain as Fillers by the spreading technique of the run (eq 6.1–6.5)
//!   and explore a local M′×M′ frame with EDAEA ([`filler`], §6.2.3, §6.2.6), then walk back
//!   to the mother, who merges their grids by eq 6.6 and sends them in again toward what is
//!   still unexplored (`crate::mother`, §6.2.4–6.2.5, §6.6).
//! - Roles show on the LEDs (Table 6.1) and are what teammates see of each other.
//! - Optionally the chain leaves Pebbles by the wall, and a kidnapped agent re-localises at
//!   one or at a teammate ([`pebble`], §6.3.2); agents in radio range merge grids and
//!   meeting Fillers negotiate Links ([`rf`], §6.3.1).

pub mod chain;
pub mod filler;
pub mod overlays;
pub mod pebble;
mod reports;
pub mod rf;
pub mod wall;

use bevy::prelude::*;
use serde::{Deserialize, Serialize};

pub use filler::{FillerState, WallCheck};
pub use wall::{Hand, WallFollower, WallMoves};

use super::{Decider, edaea};
use crate::agent::Led;
use crate::error::{Error, Result};
use crate::field::Pos;
use crate::memory::KnowsWhenLost;
pub use crate::mother::Route;
use crate::mother::{Dispatching, Reporter, TeamCoverage};
use crate::schedule::{DispatchSet, RecordSet, SimStep, StepSet};

/// The mother's merging and dispatching as the run's TeSLiSMA parameters set them
/// (§6.2.4–6.2.5, §6.6).
pub(super) fn configure(params: &super::StrategyParams, world: &mut World) {
    let t = params.teslisma;
    world.insert_resource(Dispatching {
        merge_confidence: t.merge_confidence,
        redispatch: t.redispatch,
        frame: t.frame_shape(),
        coverage: t.coverage,
    });
}

pub(super) fn plugin(app: &mut App) {
    app.add_systems(SimStep, (rf::negotiate, chain::act, filler::act, pebble::relocalise, show_leds).chain().in_set(Decider::Teslisma));
    app.add_systems(SimStep, filler::finish.in_set(StepSet::Decide).after(Decider::Eant).before(Decider::Home));
    app.add_systems(SimStep, pebble::walk_lost.in_set(StepSet::Decide).after(Decider::Home));
    app.add_systems(SimStep, (reports::deliver.in_set(DispatchSet::Deliver), reports::obey.in_set(DispatchSet::Obey)));
    app.add_systems(SimStep, rf::merge.in_set(RecordSet::Merges));
}

/// A boarded TeSLiSMA agent: its state, EDAEA for when it fills, and what it shows the
/// mother; it knows when it has been kidnapped (§6.3.2).
pub(super) fn equip(agent: &mut EntityCommands) {
    agent.insert((
        Teslisma::default(),
        Lead::default(),
        FillerState::default(),
        WallCheck::default(),
        Route::default(),
        Docking::default(),
        edaea::Edaea::paused(),
        KnowsWhenLost,
        Reporter::default(),
    ));
}

/// The roles' LED colours (Table 6.1), for the app's legend.
pub(crate) const LEGEND: [(&str, Led); 7] = [
    (Role::Head.name(), Led::Red),
    (Role::Follower.name(), Led::Green),
    ("Tail (and joining)", Led::Yellow),
    ("Lost (and reversing)", Led::Blue),
    (Role::Idle.name(), Led::Purple),
    (Role::Filler.name(), Led::Off),
    (Role::Pebble.name(), Led::White),
];

/// The inspector's rows of a TeSLiSMA agent: its role, the one it follows, a Filler's phase
/// and frame, and, a Filler exploring with EDAEA, EDAEA's rows.
pub(super) fn inspect(world: &World, agent: Entity) -> Vec<(&'static str, String)> {
    let Some(t) = world.get::<Teslisma>(agent) else { return Vec::new() };
    let mut rows = vec![("TeSLiSMA role", t.role.name().to_string())];
    if let Some(ahead) = t.ahead {
        rows.push(("follows", format!("agent {ahead}")));
    }
    if let Some(f) = world.get::<FillerState>(agent).filter(|_| t.role == Role::Filler) {
        rows.push(("Filler", format!("{:?}", f.phase)));
        if let Some((a, b)) = f.frame {
            rows.push(("frame", format!("({}, {}) – ({}, {})", a.x, a.y, b.x - 1, b.y - 1)));
        }
    }
    rows.extend(edaea::inspect(world, agent));
    rows
}

/// A team member's state (Table 6.1, Alg 10).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Role {
    /// Just released: it looks for the end of a chain to join.
    #[default]
    Joining,
    /// The first agent of a chain: it follows the wall (Alg 11).
    Head,
    /// Between Head and Tail: it keeps two teammates in sight (Alg 12).
    Follower,
    /// The last of a chain (Alg 13).
    Tail,
    /// Out of sight of the one ahead (Alg 15–16), or a Head with nobody behind.
    Lost,
    /// A stuck Head that handed over (Alg 17, Fig 6.4); it joins again as Tail (Alg 14).
    Idle,
    /// Turning the chain around in a dead end (Fig 6.9).
    Reversing,
    /// Exploring a local frame with EDAEA, or travelling to one (§6.2.3).
    Filler,
    /// Left by the chain next to the wall as a static landmark for kidnapped teammates
    /// (§6.3.2); it goes home once nobody explores any more.
    Pebble,
}

impl Role {
    pub const fn name(self) -> &'static str {
        match self {
            Self::Head => "Head",
            Self::Follower => "Follower",
            Self::Tail => "Tail",
            Self::Lost => "Lost",
            Self::Idle => "Idle",
            Self::Filler => "Filler",
            Self::Pebble => "Pebble",
            Self::Joining => "Joining",
            Self::Reversing => "Reversing",
        }
    }

    /// A member of a chain (a Reversing or Lost one included).
    pub fn in_chain(self) -> bool {
        matches!(self, Self::Head | Self::Follower | Self::Tail | Self::Lost | Self::Reversing)
    }

    /// Table 6.1's LED colour (Fig 6.9 for the blue of a reversing chain).
    pub fn led(self) -> Led {
        match self {
            Self::Head => Led::Red,
            Self::Follower => Led::Green,
            Self::Tail | Self::Joining => Led::Yellow,
            Self::Lost | Self::Reversing => Led::Blue,
            Self::Idle => Led::Purple,
            Self::Filler => Led::Off,
            Self::Pebble => Led::White,
        }
    }
}

/// A TeSLiSMA agent's place in the team: its role and what it keeps as a chain member. The
/// role is a value, not a marker component: roles change inside the step, and inserting or
/// removing components there would be structural changes that move agents between tables
/// (the step schedule stays free of them, see `crate::mother`'s boarding). What it keeps as
/// a Head is a [`Lead`], its task as a Filler a [`FillerState`], the route the mother gave it a [`Route`],
/// its hand-over to her a [`Docking`]: components of their own.
#[derive(Component, Debug, Clone, Default, PartialEq)]
pub struct Teslisma {
    pub role: Role,
    /// The chain member it follows, by id (none for a Head).
    pub ahead: Option<u16>,
    /// The Head's wall follower; a member's heading is that of its last move.
    pub wall: WallFollower,
    /// A teammate the Head treats as a wall: the Idle Head it took over from (Fig 6.4).
    pub avoid: Option<u16>,
    /// Steps a Head has been blocked by a teammate, or a Lost or Idle agent has been so.
    pub waited: u32,
    /// Where the one ahead was last seen (Alg 16's reconnection).
    pub last_seen: Option<Pos>,
    /// The cell it came from, and its pose at the last decision (to commit the heading).
    pub previous: Option<Pos>,
    last_pose: Option<Pos>,
    /// A reversing member's former follower, who will be ahead of it once the chain has
    /// turned (Fig 6.9).
    pub reverse_to: Option<u16>,
    /// Cut off from a broken chain with fewer than 3 agents (Alg 16): its followers become
    /// Fillers too.
    pub split_off: bool,
    /// Steps it has walked the wall finding no way home (see `pebble::walk_lost`).
    pub lost_steps: u32,
    /// Steps it has walked home through its memory since it set out (or re-localised).
    pub homing: u32,
    /// The cell a lost agent stood on before it last stepped aside (see `pebble::walk_lost`).
    pub aside_from: Option<Pos>,
    /// Times it left its frame in a Link chain (§6.3.1).
    pub links: u32,
    /// Its walk home outlasted `pebble::walk_lost`'s bound a second time with no
    /// re-localisation between: it rests for good, giving way no more.
    pub gave_up: bool,
}

/// What a Head keeps of its chain's walk (Alg 11): when and where the chain last released
/// (Technique 1–3, §6.2.4) and left a Pebble (eq 6.7), the loop it may be walking, and the
/// turns it has made.
#[derive(Component, Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Lead {
    /// Steps since its chain last released (Technique 1 and 3), and where it was when it last
    /// released (Technique 2).
    pub since_release: u32,
    pub release_point: Pos,
    /// Steps since its chain last left a Pebble (eq 6.7).
    pub since_pebble: u32,
    /// A cell and heading of its walk (re-anchored after 1, 2, 4, 8 … steps led, as in Brent's
    /// cycle detection), the steps it has led, and the step count at the anchor — back in the
    /// anchored state it is walking a closed loop.
    pub lap: Option<(Pos, usize, u32, u32)>,
    /// Chains it has turned around since its chain last released.
    pub reversals: u32,
}

/// A TeSLiSMA agent's hand-over to the mother (§6.2.4).
#[derive(Component, Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Docking {
    /// Its memory is to be merged by the mother now (a Head that closed its loop at her).
    pub deliver: bool,
    /// Its memory has been merged since it last explored.
    pub reported: bool,
}

/// How Fillers are spread inside the field (§6.2.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Spreading {
    /// Every nns steps (eq 6.3, at least 20) the Tail leaves the chain as a Filler.
    #[default]
    Technique1,
    /// Whenever the Head passes M′ beyond its last release, nnr = ana/2 agents (eq 6.5) leave
    /// as a new chain.
    Technique2,
    /// Every nns steps, nnr Fillers leave from the end of the chain.
    Technique3,
}

/// Who leaves the chain at a Technique 1 release with `release_pair` (§6.2.4: "dispatches
/// two agents after nns time steps. One of these is a Filler and the other one the Head").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum PairRelease {
    /// The default, Technique 1's letter: exactly two, the Tail a Filler, the agent before it
    /// the Head of a chain of its own.
    #[default]
    Two,
    /// The rear nnr = ⌊ana/2⌋ (eq 6.5): the Tail a Filler, the front one the Head of a chain
    /// the agents between them follow.
    RearHalf,
}

/// When a Filler's memory of its frame is complete and it is done (Alg 8 line 25, l.1616:
/// "if ogm is completed then return ogm"; §6.2.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum FillerDone {
    /// The occupancy grid's letter: every cell of the frame it can reach known, free or
    /// occupied, stood on or not (`MemoryGrid::is_known`; l.1823: automatic filling "makes
    /// the agent think its memory grid is completely filled"). What it has only sensed it
    /// leaves: counted by cells stood on (`TeamCoverage::StoodOn`) such cells never count,
    /// so it belongs with `TeamCoverage::MotherMap`, the default (the two are set apart).
    #[default]
    Known,
    /// Every known free cell of the frame stood on as well, the
    /// completeness a lone EDAEA agent keeps (Ch 5's coverage: "all the free passable cells
    /// … visited at least once", l.1338).
    StoodOn,
}

/// TeSLiSMA's parameters (Table 6.2 and §6.2.3–6.2.6).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TeslismaParams {
    pub spreading: Spreading,
    /// M′, the side of a Filler's local frame (§6.2.3: 33).
    pub local_frame: u32,
    /// x0 = y0: the release point's offset inside the local frame (§6.2.3: 6).
    pub frame_offset: u32,
    /// Cells added to a local frame's width and height when the Filler has explored too
    /// little of it (§6.2.6: 10).
    pub frame_growth: u32,
    /// The share of its frame a Filler must have explored before it returns (§6.2.6: 50 %).
    pub explored_share: f64,
    /// The least nns (§6.2.4: 20 steps).
    pub min_release_steps: u32,
    /// The greatest nns (eq 6.4: 20 < nns < 33, i.e. nns < M′).
    pub max_release_steps: u32,
    /// Technique 1 "dispatches two agents after nns time steps. One of these is a Filler and
    /// the other one the Head" (§6.2.4): a pair leaves (who, by `pair`), the Tail as a Filler
    /// and the other as the Head of a chain of its own. false: the Tail alone leaves, as a
    /// Filler.
    pub release_pair: bool,
    /// Who forms the pair of a Technique 1 release: exactly two agents, the Tail as a Filler
    /// and the one before it as a Head alone, or the rear half of the chain (eq 6.5's
    /// nnr).
    pub pair: PairRelease,
    /// Subspaces are distributed (Ch 6 introduction, "breaking the exploration area up into
    /// subspaces and distribute these"): a Filler is not dropped where more than this share
    /// of its frame lies in frames teammates have claimed; the chain carries it on. 1 drops
    /// it anywhere.
    pub claimed_share: f64,
    /// Alg 18's moves: round a wall's end in one diagonal step, or in the 4-neighbourhood.
    pub wall_moves: WallMoves,
    /// Steps a member out of sight of the one ahead tries to reconnect before its part of the
    /// chain goes on alone (Alg 16: "during that one step").
    pub reconnect_steps: u32,
    /// Before automatic filling, a Filler follows the walls of the areas its memory has
    /// sealed, to make sure no entrance remains (§6.2.3, the paragraph on odometry errors).
    pub confirm_sealed: bool,
    /// A lost agent gives way to the teammates it sees (it may be blocking them) and never
    /// gives up while one is in sight, so no corridor stays blocked.
    pub give_way: bool,
    /// A lost agent (no way home in its memory) re-localises at a Pebble or a teammate in
    /// sight, as a kidnapped one does (§6.3.2); with it, a walk home through memory longer
    /// than 4·(W + H) steps also ends as a lost one (see `pebble::walk_lost`).
    pub relocalise_lost: bool,
    /// k of eq 6.2 (12, which gives eq 6.3's 6 = 12/2).
    pub k: f64,
    /// Occupancy of cells behind a virtual wall after automatic filling (Fig 6.11: 0.75).
    pub virtual_wall: f64,
    /// How far the mother trusts a delivered 0 or 1 in eq 6.6 (a memory's certainty would
    /// never let a later report change a cell).
    pub merge_confidence: f64,
    /// The mother sends agents in again toward what her map leaves unexplored (§6.3 "in
    /// practice", §6.6); off, the Ch 6 experiments' own (§6.2.6: frames grow instead).
    pub redispatch: bool,
    /// When a Filler is done with its frame.
    pub filler_done: FillerDone,
    /// What counts as the team's coverage: the cells the mother's merged map holds (§6.6),
    /// or the cells stood on (SPEC §8).
    pub coverage: TeamCoverage,
    /// The share of the team left as Pebbles, pna = share · tna (§6.3.2: 20 %; 0 leaves none).
    pub pebbles: f64,
    /// RF range in cells (Chebyshev); within it agents merge grids and Fillers negotiate
    /// Links (§6.3.1). 0: no RF.
    pub rf_range: u32,
}

impl Default for TeslismaParams {
    fn default() -> Self {
        Self {
            spreading: Spreading::Technique1,
            local_frame: 33,
            frame_offset: 6,
            frame_growth: 10,
            explored_share: 0.5,
            min_release_steps: 20,
            max_release_steps: 33,
            release_pair: true,
            pair: PairRelease::Two,
            claimed_share: 0.5,
            wall_moves: WallMoves::Eight,
            reconnect_steps: 1,
            confirm_sealed: true,
            give_way: true,
            relocalise_lost: true,
            k: 12.0,
            virtual_wall: 0.75,
            merge_confidence: 0.95,
            redispatch: false,
            filler_done: FillerDone::Known,
            coverage: TeamCoverage::MotherMap,
            pebbles: 0.0,
            rf_range: 0,
        }
    }
}

impl TeslismaParams {
    /// Where a Filler's local frame sits around its merging point (§6.2.3).
    pub fn frame_shape(&self) -> crate::memory::frame::FrameShape {
        crate::memory::frame::FrameShape { side: self.local_frame, offset: self.frame_offset }
    }

    /// nns of eq 6.2–6.3: 2·NF_max·M′ / (k·tna), kept in eq 6.4's bounds
    /// [`min_release_steps`, `max_release_steps`].
    pub fn release_steps(&self, nf_max: u32, tna: usize) -> u32 {
        let nns = 2.0 * nf_max as f64 * self.local_frame as f64 / (self.k * tna.max(1) as f64);
        (nns.floor() as u32).min(self.max_release_steps).max(self.min_release_steps)
    }

    /// Technique 3's condition (§6.2.6): External area / (ana · M′² · 10⁻²) ≥ 1, the external
    /// area in m² (a cell is 0.01 m², SPEC §2) — the field holds a frame for every agent
    /// of the chain. Otherwise the chain spreads by Technique 1.
    pub fn technique3_fits(&self, cells: u64, ana: usize) -> bool {
        cells as f64 * 0.01 >= ana as f64 * (self.local_frame as f64).powi(2) * 1e-2
    }

    /// nnr of eq 6.5: half the agents available in the chain, at least one.
    pub fn release_count(ana: usize) -> usize {
        (ana / 2).max(1)
    }

    /// pna of §6.3.2: the share of tna, rounded, at least one when the share is not 0.
    pub fn pebble_count(&self, tna: usize) -> usize {
        if self.pebbles == 0.0 { 0 } else { ((self.pebbles * tna as f64).round() as usize).max(1) }
    }

    /// Peb_steps of eq 6.7: 3·N_s / pna, N_s read as NF_max (the field's larger side, as
    /// Technique 1 takes the size estimated from outside; docs/interpretations.md).
    pub fn pebble_steps(&self, nf_max: u32, tna: usize) -> u32 {
        (3 * nf_max) / self.pebble_count(tna).max(1) as u32
    }

    pub fn validate(&self) -> Result<()> {
        // Frame sides are cast to cell coordinates in the run: bounded like a field's side.
        for (key, value) in [("local_frame", self.local_frame), ("frame_offset", self.frame_offset), ("frame_growth", self.frame_growth)] {
            crate::limits::at_most(&format!("params: teslisma {key}"), value as u64, crate::limits::MAX_SIDE)?;
        }
        if !(0.0..1.0).contains(&self.pebbles) {
            return Err(Error::input(format!("params: teslisma pebbles {} must be in [0, 1)", self.pebbles)));
        }
        if self.local_frame < 3 {
            return Err(Error::input(format!("params: teslisma local_frame {} must be at least 3", self.local_frame)));
        }
        if self.frame_offset >= self.local_frame {
            return Err(Error::input("params: teslisma frame_offset must be inside the local frame"));
        }
        if !(0.0..1.0).contains(&self.explored_share) {
            return Err(Error::input(format!("params: teslisma explored_share {} must be in [0, 1)", self.explored_share)));
        }
        if !(self.virtual_wall > 0.5 && self.virtual_wall < 1.0) {
            return Err(Error::input(format!("params: teslisma virtual_wall {} must be in (0.5, 1)", self.virtual_wall)));
        }
        if !(self.merge_confidence > 0.5 && self.merge_confidence < 1.0) {
            return Err(Error::input(format!("params: teslisma merge_confidence {} must be in (0.5, 1)", self.merge_confidence)));
        }
        if self.max_release_steps < self.min_release_steps {
            return Err(Error::input("params: teslisma max_release_steps must be at least min_release_steps"));
        }
        if !(self.claimed_share > 0.0 && self.claimed_share <= 1.0) {
            return Err(Error::input(format!("params: teslisma claimed_share {} must be in (0, 1]", self.claimed_share)));
        }
        if self.reconnect_steps == 0 {
            return Err(Error::input("params: teslisma reconnect_steps must be at least 1"));
        }
        #[allow(clippy::neg_cmp_op_on_partial_ord)] // a NaN fails too
        if !(self.k > 0.0) {
            return Err(Error::input("params: teslisma k must be positive"));
        }
        Ok(())
    }
}

/// Every agent shows its role (Table 6.1).
fn show_leds(mut agents: Query<(&Teslisma, &mut Led)>) {
    for (t, mut led) in &mut agents {
        led.set_if_neq(t.role.led());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq_6_3_and_6_5_give_the_release_steps_and_counts() {
        let p = TeslismaParams::default();
        // 50×50, 10 agents: 50·33/60 = 27.5.
        assert_eq!(p.release_steps(50, 10), 27);
        // 4 agents: 68.75, lowered to eq 6.4's 33; 30 agents: 9.2, raised to the least 20.
        assert_eq!(p.release_steps(50, 4), 33);
        assert_eq!(TeslismaParams { max_release_steps: u32::MAX, ..p }.release_steps(50, 4), 68);
        assert_eq!(p.release_steps(50, 30), 20);
        assert_eq!(TeslismaParams::release_count(7), 3);
        assert_eq!(TeslismaParams::release_count(1), 1);
        // Eq 6.7 with 20 % of 10 agents: pna = 2, Peb_steps = 3·50/2.
        let p = TeslismaParams { pebbles: 0.2, ..p };
        assert_eq!((p.pebble_count(10), p.pebble_steps(50, 10)), (2, 75));
        assert_eq!(p.pebble_count(3), 1);
        assert_eq!(TeslismaParams::default().pebble_count(10), 0);
    }
}
