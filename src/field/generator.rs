//! The search field generator of §3.2.1, Alg 1, as SPEC §3 reads it.

use bevy::math::IVec2;
use rand::RngExt;
use serde::{Deserialize, Serialize};

use super::complexity::Complexity;
use super::grid::{CellKind, FieldMap, NEIGHBOURS_4, NEIGHBOURS_8, Pos, victim_cells};
use crate::brownian::{BoxMuller, Segment, Walk};
use crate::error::{Error, Result};
use crate::rng::{SimRng, derive_seed, rng_from, stream};

/// When the generator agents stop digging (Alg 1 line 4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum GeneratorStop {
    /// Every victim has been in some generator's 8-cell window (SPEC's default): every victim
    /// is then discoverable from a pathway.
    #[default]
    AllVictims,
    /// The literal Alg 1: stop at the first victim seen; later victims may be sealed in rubble.
    FirstVictim,
}

/// What to generate: Alg 1's inputs plus SPEC §4's FDP band.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GeneratorParams {
    pub width: u32,
    pub height: u32,
    pub victims: u32,
    pub generators: u32,
    pub stop: GeneratorStop,
    /// Keep only fields whose FDP (FracLac convention, in [2, 3]) lies in `lo..=hi`.
    pub fdp_band: Option<(f64, f64)>,
    /// How many fields to try for the band before giving up.
    pub max_attempts: u32,
    /// How the band's box counting counts edge boxes (the reading `fd-edge-boxes`).
    #[serde(default)]
    pub edge_boxes: super::complexity::EdgeBoxes,
}

impl GeneratorParams {
    pub fn new(width: u32, height: u32) -> Self {
        Self {
            width,
            height,
            victims: 1,
            generators: 1,
            stop: GeneratorStop::AllVictims,
            fdp_band: None,
            max_attempts: 2000,
            edge_boxes: Default::default(),
        }
    }

    /// Rejects what Alg 1 cannot generate, before any work is done.
    pub fn validate(&self) -> Result<()> {
        use crate::limits;
        limits::cells(self.width as u64, self.height as u64, limits::MAX_FIELD_CELLS).map_err(|e| e.context("field"))?;
        // A victim lies beyond Chebyshev distance 2 of the entrance (0, 0) (place_victims).
        if self.width < 4 || self.height < 4 || (self.width < 5 && self.height < 5) {
            return Err(Error::input(format!(
                "field size {}x{}: a 2x2 victim away from the entrance needs at least 4x5 or 5x4",
                self.width, self.height
            )));
        }
        let max = max_victims(self.width, self.height).min(limits::MAX_VICTIMS as u32);
        if self.victims == 0 || self.victims > max {
            return Err(Error::input(format!(
                "{} victims for a {}x{} field: between 1 and {max} fit (§3.2.2)",
                self.victims, self.width, self.height
            )));
        }
        if self.generators == 0 {
            return Err(Error::input("at least 1 generator agent is needed"));
        }
        limits::at_most("generators", self.generators as u64, limits::MAX_GENERATORS)?;
        if let Some((lo, hi)) = self.fdp_band
            && !(lo.is_finite() && hi.is_finite() && lo <= hi)
        {
            return Err(Error::input(format!("FDP band {lo}..{hi} is empty")));
        }
        if let Some((lo, hi)) = self.fdp_band
            && (hi < 2.0 || lo > 3.0)
        {
            return Err(Error::input(format!("FDP band {lo}..{hi} lies outside [2, 3], where every field's FDP is")));
        }
        if self.max_attempts == 0 {
            return Err(Error::input("max_attempts must be at least 1"));
        }
        limits::at_most("max_attempts", self.max_attempts as u64, limits::MAX_ATTEMPTS)?;
        Ok(())
    }
}

/// §3.2.2's maximum number of victims: 3 for 33×33, 4 for 50×50, 7 for 100×100, linear in
/// the side √(W·H) between and beyond these anchors (SPEC §3), and at least 1.
pub fn max_victims(width: u32, height: u32) -> u32 {
    let side = ((width as f64) * (height as f64)).sqrt();
    let v = if side <= 50.0 { 3.0 + (side - 33.0) / 17.0 } else { 4.0 + (side - 50.0) * 3.0 / 50.0 };
    (v + 1e-9).floor().max(1.0) as u32
}

/// A generated field with the complexity it was measured at and the attempt that made it.
#[derive(Debug, Clone)]
pub struct Generated {
    pub field: FieldMap,
    pub complexity: Complexity,
    pub attempts: u32,
}

/// Generates a field by Alg 1, retrying with fresh derived seeds until its FDP lies in the
/// band (when one is asked for). The same `seed` and parameters always give the same field.
pub fn generate(params: &GeneratorParams, seed: u64) -> Result<Generated> {
    params.validate()?;
    for attempt in 0..params.max_attempts {
        let field = generate_once(params, derive_seed(seed, &[stream::FDP_ATTEMPT, attempt as u64]))?;
        let complexity = Complexity::of_with(&field, params.edge_boxes);
        let inside = params.fdp_band.is_none_or(|(lo, hi)| (lo..=hi).contains(&complexity.fdp));
        if inside {
            return Ok(Generated { field, complexity, attempts: attempt + 1 });
        }
    }
    let (lo, hi) = params.fdp_band.unwrap_or_default();
    Err(Error::input(format!(
        "no {}x{} field with FDP in {lo}..{hi} after {} attempts (generated fields of this kind mostly fall elsewhere)",
        params.width, params.height, params.max_attempts
    )))
}

/// One pass of Alg 1.
fn generate_once(params: &GeneratorParams, seed: u64) -> Result<FieldMap> {
    let mut field = FieldMap::filled(params.width, params.height, CellKind::Obstacle)?;
    place_victims(&mut field, params.victims, &mut rng_from(derive_seed(seed, &[stream::VICTIMS])))?;
    dig_pathways(&mut field, params, &mut rng_from(derive_seed(seed, &[stream::WALK])))?;
    Ok(field)
}

/// Alg 1 line 1: v victims, 2×2, uniformly at random, fully inside, not within Chebyshev
/// distance 2 of the entrance, and not touching each other (so that every 2×2 block stays
/// one victim when a field is stored as an image).
fn place_victims(field: &mut FieldMap, count: u32, rng: &mut SimRng) -> Result<()> {
    let (w, h) = (field.width() as i32, field.height() as i32);
    let candidates: Vec<Pos> = (0..h - 1).flat_map(|y| (0..w - 1).map(move |x| IVec2::new(x, y))).filter(|p| p.x.max(p.y) > 2).collect();
    let mut placed: Vec<Pos> = Vec::new();
    for _ in 0..count {
        let free: Vec<Pos> = candidates.iter().copied().filter(|c| placed.iter().all(|p| (*c - *p).abs().max_element() > 2)).collect();
        if free.is_empty() {
            return Err(Error::input(format!("{count} separate 2x2 victims do not fit in a {w}x{h} field away from the entrance")));
        }
        placed.push(free[rng.random_range(0..free.len() as u32) as usize]);
    }
    placed.sort_by_key(|v| (v.y, v.x));
    for sw in placed {
        field.push_victim(sw);
    }
    Ok(())
}

/// §3.3: the same field with its victims placed elsewhere ("for each field we perform 20
/// experiments with the trapped victim placed in different, randomly selected, positions").
/// The pathways stay as dug, so FDP is unchanged: the old victims become rubble and each
/// victim is put, uniformly at random, on a 2×2 block of rubble that a reachable pathway
/// touches (so it can be discovered), away from the entrance and from the other victims as
/// the generator places them.
pub fn relocate_victims(field: &FieldMap, seed: u64) -> Result<FieldMap> {
    let mut moved = field.clone();
    for &sw in field.victims() {
        for c in victim_cells(sw) {
            moved.set_kind(c, CellKind::Obstacle);
        }
    }
    moved.clear_victims();
    place_on_rubble(&mut moved, field.victims().len(), seed)?;
    Ok(moved)
}

/// Puts `count` victims, uniformly at random from `seed`, on 2×2 blocks of rubble that a
/// pathway reachable from the entrance touches, away from the entrance and from each other
/// as the generator places them: victims for a field that has none (an imported map). A map
/// without such rubble (thin walls, as in MovingAI mazes) gets them on the floor instead, on
/// blocks whose loss leaves every other reachable cell reachable.
pub fn place_on_rubble(field: &mut FieldMap, count: usize, seed: u64) -> Result<()> {
    crate::limits::at_most("victims", (field.victims().len() + count) as u64, crate::limits::MAX_VICTIMS)?;
    let reachable = field.reachable();
    let reachable_count = reachable.iter().filter(|&&r| r).count();
    let rubble = |p: Pos| field.kind(p) == Some(CellKind::Obstacle);
    let floor = |p: Pos| field.index(p).is_some_and(|i| reachable[i]) && p != field.entrance();
    let touched =
        |sw: Pos| victim_cells(sw).iter().any(|&c| NEIGHBOURS_8.iter().any(|&d| field.index(c + d).is_some_and(|i| reachable[i])));
    let (w, h) = (field.width() as i32, field.height() as i32);
    let blocks = || (0..h - 1).flat_map(|y| (0..w - 1).map(move |x| IVec2::new(x, y))).filter(|p| p.x.max(p.y) > 2);
    let mut candidates: Vec<Pos> = blocks().filter(|&p| victim_cells(p).iter().all(|&c| rubble(c)) && touched(p)).collect();
    let on_floor = candidates.is_empty();
    if on_floor {
        candidates = blocks().filter(|&p| victim_cells(p).iter().all(|&c| floor(c))).collect();
    }
    let taken: Vec<Pos> = field.victims().to_vec();
    let mut rng = rng_from(seed);
    let mut placed: Vec<Pos> = Vec::new();
    while placed.len() < count {
        let apart = |c: &Pos| taken.iter().chain(&placed).all(|p| (*c - *p).abs().max_element() > 2);
        let free: Vec<Pos> = candidates.iter().copied().filter(apart).collect();
        if free.is_empty() {
            return Err(Error::input(format!("no room for {count} victims next to the pathways of this {w}x{h} field")));
        }
        let sw = free[rng.random_range(0..free.len() as u32) as usize];
        candidates.retain(|&c| c != sw);
        if on_floor {
            let mut trial = field.clone();
            for c in victim_cells(sw) {
                trial.set_kind(c, CellKind::Victim);
            }
            let lost = reachable_count - trial.reachable_cells() - 4 * (placed.len() + 1);
            if lost != 0 {
                continue; // it would cut the field
            }
        }
        field.push_victim(sw);
        placed.push(sw);
    }
    field.sort_victims();
    Ok(())
}

/// Alg 1 lines 3–7: the generator agents walk the Brownian walk of eq 3.1 from the entrance
/// (4 directions; a new random free direction when the segment runs out or the next cell is
/// a border or a victim) until the stop rule holds; every cell stood on becomes a pathway.
/// Generators dig, so they may share cells.
fn dig_pathways(field: &mut FieldMap, params: &GeneratorParams, rng: &mut SimRng) -> Result<()> {
    let cap = field.width().max(field.height());
    let entrance = field.entrance();
    field.set_kind(entrance, CellKind::Free);
    let victim_of = victim_index(field);
    let mut seen = vec![false; field.victims().len()];
    let mut unseen = seen.len();
    let mut walkers = vec![(entrance, Segment::default(), BoxMuller::default()); params.generators as usize];
    let budget = 4000 * field.cell_count() as u64;
    for _ in 0..budget {
        for (pos, segment, normal) in walkers.iter_mut() {
            let open = |d: u8| field.kind(*pos + NEIGHBOURS_4[d as usize]).is_some_and(|k| k != CellKind::Victim);
            let Some(heading) = segment.next(open, normal, rng, Walk::standard(cap)) else { continue };
            *pos += NEIGHBOURS_4[heading as usize];
            field.set_kind(*pos, CellKind::Free);
            for n in NEIGHBOURS_8 {
                if let Some(k) = field.index(*pos + n).and_then(|i| victim_of[i])
                    && !seen[k]
                {
                    seen[k] = true;
                    unseen -= 1;
                }
            }
            let done = match params.stop {
                GeneratorStop::AllVictims => unseen == 0,
                GeneratorStop::FirstVictim => unseen < seen.len(),
            };
            if done {
                return Ok(());
            }
        }
    }
    Err(Error::internal(format!("generator agents did not find the victims within {budget} steps")))
}

/// For each cell, the index of the victim whose block holds it.
fn victim_index(field: &FieldMap) -> Vec<Option<usize>> {
    let mut of = vec![None; field.cell_count()];
    for (k, &sw) in field.victims().iter().enumerate() {
        for c in victim_cells(sw) {
            if let Some(i) = field.index(c) {
                of[i] = Some(k);
            }
        }
    }
    of
}
