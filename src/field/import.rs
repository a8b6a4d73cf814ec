//! Maps from elsewhere as search fields (§7.3.2; SPEC §3): a raster of free and blocked
//! cells at some resolution, cropped, resampled to robot-sized cells, given an entrance and
//! victims. The file readers (`.map`, PNG, ROS map_server) produce a [`Raster`].

use bevy::math::IVec2;
use serde::{Deserialize, Serialize};

use super::generator::place_on_rubble;
use super::grid::{CellKind, FieldMap, Pos, victim_cells};
use crate::error::{Error, Result};
use crate::limits;

/// The side of a usar cell in metres (SPEC §2).
pub const CELL_SIZE_M: f64 = 0.1;

/// A map as read: cells south row first, and the side of a cell in metres if the format says.
#[derive(Debug, Clone, PartialEq)]
pub struct Raster {
    pub width: u32,
    pub height: u32,
    pub kinds: Vec<CellKind>,
    pub resolution: Option<f64>,
    /// An entrance the file itself names (usar's own exports).
    pub entrance: Option<Pos>,
}

/// Where an imported field's victims come from.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub enum VictimSource {
    /// The victims the file marks (`V` cells, red pixels, usar's ROS extras); none otherwise.
    #[default]
    Keep,
    /// `count` victims on rubble next to reachable pathways, placed from `seed`.
    Random { count: u32, seed: u64 },
    /// 2×2 victims with these south-west cells (after cropping and resampling).
    At(Vec<(i32, i32)>),
}

/// How a map becomes a field.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ImportOptions {
    /// Side of a field cell in metres: robot-sized cells (0.1 m, §3.1).
    pub cell_size: f64,
    /// The map's own cell side in metres where the file does not say (`.map`, PNG); `None`:
    /// one map cell is one field cell.
    pub resolution: Option<f64>,
    /// (x, y, width, height) in map cells, y from the south edge, before resampling.
    pub crop: Option<(u32, u32, u32, u32)>,
    /// The entrance; by default the free cell nearest the south-west corner.
    pub entrance: Option<(i32, i32)>,
    pub victims: VictimSource,
}

impl Default for ImportOptions {
    fn default() -> Self {
        Self { cell_size: CELL_SIZE_M, resolution: None, crop: None, entrance: None, victims: VictimSource::Keep }
    }
}

impl Raster {
    pub fn kind(&self, x: u32, y: u32) -> CellKind {
        self.kinds[y as usize * self.width as usize + x as usize]
    }

    /// The field this map gives under `options`.
    pub fn into_field(self, options: &ImportOptions) -> Result<FieldMap> {
        if !(options.cell_size > 0.0 && options.cell_size.is_finite()) {
            return Err(Error::input(format!("cell size {} m must be positive", options.cell_size)));
        }
        let raster = match options.crop {
            Some(crop) => self.crop(crop)?,
            None => self,
        };
        let resolution = raster.resolution.or(options.resolution);
        if let Some(r) = resolution.filter(|r| !(r.is_finite() && *r > 0.0)) {
            return Err(Error::input(format!("map resolution {r} m must be a positive number")));
        }
        let raster = match resolution {
            Some(r) if (r - options.cell_size).abs() > 1e-9 * options.cell_size => raster.resample(r, options.cell_size)?,
            _ => raster,
        };
        let mut kinds = raster.kinds.clone();
        let marked = super::files::victims_from_cells(raster.width, raster.height, &kinds)?;
        let keep = matches!(options.victims, VictimSource::Keep);
        if !keep {
            for k in kinds.iter_mut().filter(|k| **k == CellKind::Victim) {
                *k = CellKind::Obstacle;
            }
        }
        if let VictimSource::At(positions) = &options.victims {
            for &(x, y) in positions {
                let sw = IVec2::new(x, y);
                for c in victim_cells(sw) {
                    if c.x < 0 || c.y < 0 || c.x >= raster.width as i32 || c.y >= raster.height as i32 {
                        return Err(Error::input(format!("victim at ({x}, {y}): its 2x2 block leaves the field")));
                    }
                    kinds[(c.y as usize) * raster.width as usize + c.x as usize] = CellKind::Victim;
                }
            }
        }
        let victims = match &options.victims {
            VictimSource::Keep => marked,
            VictimSource::Random { .. } => Vec::new(),
            VictimSource::At(p) => p.iter().map(|&(x, y)| IVec2::new(x, y)).collect(),
        };
        let entrance = match options.entrance.map(|(x, y)| IVec2::new(x, y)).or(raster.entrance) {
            Some(e) => e,
            None => nearest_free_to_origin(raster.width, &kinds)?,
        };
        let i = (entrance.x >= 0 && entrance.y >= 0 && entrance.x < raster.width as i32 && entrance.y < raster.height as i32)
            .then(|| entrance.y as usize * raster.width as usize + entrance.x as usize);
        if i.is_none_or(|i| kinds[i] != CellKind::Free) {
            return Err(Error::input(format!("entrance ({}, {}) is not a free cell of the field", entrance.x, entrance.y)));
        }
        let mut field = FieldMap::from_kinds(raster.width, raster.height, kinds, victims, entrance)?;
        if let VictimSource::Random { count, seed } = options.victims {
            place_on_rubble(&mut field, count as usize, seed)?;
        }
        Ok(field)
    }

    fn crop(self, (x0, y0, w, h): (u32, u32, u32, u32)) -> Result<Self> {
        if w == 0 || h == 0 || x0.checked_add(w).is_none_or(|e| e > self.width) || y0.checked_add(h).is_none_or(|e| e > self.height) {
            return Err(Error::input(format!("crop ({x0}, {y0}, {w}, {h}) does not fit in the {}x{} map", self.width, self.height)));
        }
        let kinds = (y0..y0 + h).flat_map(|y| (x0..x0 + w).map(move |x| (x, y))).map(|(x, y)| self.kind(x, y)).collect();
        let entrance = self.entrance.map(|e| e.saturating_sub(IVec2::new(x0 as i32, y0 as i32)));
        Ok(Self { width: w, height: h, kinds, resolution: self.resolution, entrance })
    }

    /// Robot-sized cells from map cells of side `from` (m): a field cell is free only if every
    /// map cell it overlaps is free — a robot needs the whole cell clear. Victim marks do not
    /// survive resampling (give victims with the import options).
    fn resample(self, from: f64, to: f64) -> Result<Self> {
        if !(from > 0.0 && from.is_finite()) {
            return Err(Error::input(format!("map resolution {from} m must be positive")));
        }
        if self.kinds.contains(&CellKind::Victim) {
            return Err(Error::input("a map with victim cells cannot be resampled; give the victims instead"));
        }
        let ratio = from / to;
        if !(1.0 / limits::MAX_RESAMPLING..=limits::MAX_RESAMPLING).contains(&ratio) {
            return Err(Error::input(format!(
                "resampling {from} m cells to {to} m is a factor of {ratio}, over the limit of {} either way (docs/reliability.md)",
                limits::MAX_RESAMPLING
            )));
        }
        // Checked before anything is allocated: the field the resampling would make.
        let size = |n: u32| (n as f64 * ratio).floor().max(1.0);
        let (w, h) = (size(self.width), size(self.height));
        if w * h > limits::MAX_FIELD_CELLS as f64 || w.max(h) > limits::MAX_SIDE as f64 {
            return Err(Error::input(format!(
                "resampling the {}x{} map by {ratio} gives {w}x{h} cells, over the limit of {} cells (docs/reliability.md)",
                self.width,
                self.height,
                limits::MAX_FIELD_CELLS
            )));
        }
        let (w, h) = (w as u32, h as u32);
        let span = |i: u32, n: u32| {
            let lo = ((i as f64 * to / from).floor() as u32).min(n - 1);
            let hi = ((((i + 1) as f64 * to / from).ceil() as u32).max(lo + 1)).min(n);
            lo..hi
        };
        let kinds = (0..h)
            .flat_map(|y| (0..w).map(move |x| (x, y)))
            .map(|(x, y)| {
                let free = span(y, self.height).all(|sy| span(x, self.width).all(|sx| self.kind(sx, sy) == CellKind::Free));
                if free { CellKind::Free } else { CellKind::Obstacle }
            })
            .collect();
        let entrance = self.entrance.map(|e| IVec2::new((e.x as f64 * from / to) as i32, (e.y as f64 * from / to) as i32));
        Ok(Self { width: w, height: h, kinds, resolution: Some(to), entrance })
    }
}

/// SPEC §3: the free cell nearest (0, 0).
pub(super) fn nearest_free_to_origin(width: u32, kinds: &[CellKind]) -> Result<Pos> {
    let w = width as usize;
    (0..kinds.len())
        .filter(|&i| kinds[i] == CellKind::Free)
        .map(|i| IVec2::new((i % w) as i32, (i / w) as i32))
        .min_by_key(|p| (p.length_squared(), p.y, p.x))
        .ok_or_else(|| Error::input("the field has no free cell"))
}
