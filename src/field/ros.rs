//! ROS map_server maps: a YAML file naming an image (PGM or PNG) with its resolution, origin
//! and thresholds (the format of ROS 1 map_server and ROS 2 nav2_map_server).
//!
//! Reading follows map_server: a pixel's occupancy is p = (255 − v) / 255 (v / 255 with
//! `negate: 1`); p > occupied_thresh is occupied, p < free_thresh free, anything else unknown
//! — and unknown cells are obstacles to usar. In `raw` mode the pixel is the occupancy in
//! percent. usar writes trinary maps (254 free, 0 occupied, 205 unknown) and adds its
//! entrance and victims as extra keys, which map_server ignores, so its own fields come
//! back exactly.

use std::path::Path;

use bevy::math::IVec2;

use super::grid::{CellKind, FieldMap, Pos, victim_cells};
use super::import::{CELL_SIZE_M, Raster};
use crate::error::{Error, Result, read_input, write_atomically};

/// map_server's defaults when the YAML does not say.
const OCCUPIED_THRESH: f64 = 0.65;
const FREE_THRESH: f64 = 0.196;

/// The keys of a map_server YAML file that usar reads.
#[derive(Debug, Clone, PartialEq)]
struct MapYaml {
    image: String,
    resolution: f64,
    negate: bool,
    occupied_thresh: f64,
    free_thresh: f64,
    mode: Mode,
    entrance: Option<Pos>,
    victims: Vec<Pos>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Mode {
    Trinary,
    Scale,
    Raw,
}

fn read_yaml(path: &Path) -> Result<MapYaml> {
    let text = read_input(path)?;
    let text = std::str::from_utf8(&text).map_err(|e| Error::input(format!("not UTF-8 text: {e}")).in_file(path))?;
    parse_yaml(text).map_err(|e| e.in_file(path))
}

/// The image a map_server YAML names, relative to the YAML's folder.
pub fn image_name(path: &Path) -> Result<String> {
    Ok(read_yaml(path)?.image)
}

/// Reads a map_server YAML and its image into a raster (victims from usar's extra keys).
pub fn read(path: &Path) -> Result<Raster> {
    let yaml = read_yaml(path)?;
    let image_path = path.parent().unwrap_or(Path::new(".")).join(&yaml.image);
    let bytes = read_input(&image_path)?;
    let img = super::files::decode_image(&bytes, None)
        .map_err(|e| Error::input(format!("not a readable PGM or PNG image: {e}")).in_file(&image_path))?
        .to_luma8();
    let (w, h) = img.dimensions();
    if w == 0 || h == 0 {
        return Err(Error::input("the map image is empty").in_file(&image_path));
    }
    let mut kinds = vec![CellKind::Obstacle; w as usize * h as usize];
    for (x, row, px) in img.enumerate_pixels() {
        let v = px.0[0] as f64;
        let p = match yaml.mode {
            Mode::Raw => (v <= 100.0).then_some(v / 100.0),
            Mode::Trinary | Mode::Scale => Some(if yaml.negate { v / 255.0 } else { (255.0 - v) / 255.0 }),
        };
        let free = p.is_some_and(|p| p < yaml.free_thresh && p <= yaml.occupied_thresh);
        if free {
            kinds[(h - 1 - row) as usize * w as usize + x as usize] = CellKind::Free;
        }
    }
    for &sw in &yaml.victims {
        for c in victim_cells(sw) {
            if c.x < 0 || c.y < 0 || c.x >= w as i32 || c.y >= h as i32 {
                return Err(Error::input(format!("usar_victims: ({}, {}) is outside the map", sw.x, sw.y)).in_file(path));
            }
            kinds[c.y as usize * w as usize + c.x as usize] = CellKind::Victim;
        }
    }
    Ok(Raster { width: w, height: h, kinds, resolution: Some(yaml.resolution), entrance: yaml.entrance })
}

/// Writes `field` as a trinary map: `path` (the YAML) and an image beside it (`.pgm`).
pub fn write(field: &FieldMap, path: &Path) -> Result<()> {
    let victims: Vec<String> = field.victims().iter().map(|v| format!("[{}, {}]", v.x, v.y)).collect();
    let extras = format!(
        "# usar: the entrance and the victims' south-west cells (cells from the south-west corner)\nusar_entrance: [{}, {}]\nusar_victims: [{}]\n",
        field.entrance().x,
        field.entrance().y,
        victims.join(", ")
    );
    write_grid(field.width(), field.height(), |p| Some(field.kind(p) == Some(CellKind::Free)), path, &extras)
}

/// Writes any occupancy grid (`Some(true)` free, `Some(false)` occupied, `None` unknown) as a
/// trinary map with 0.1 m cells and the origin at the field's south-west corner.
pub fn write_grid(width: u32, height: u32, free: impl Fn(Pos) -> Option<bool>, path: &Path, extras: &str) -> Result<()> {
    let stem = path.file_stem().and_then(|s| s.to_str()).ok_or_else(|| Error::input(format!("{}: no file name", path.display())))?;
    let image_name = format!("{stem}.pgm");
    let mut pgm = format!("P5\n# usar\n{width} {height}\n255\n").into_bytes();
    for row in 0..height {
        let y = (height - 1 - row) as i32;
        pgm.extend((0..width as i32).map(|x| match free(IVec2::new(x, y)) {
            Some(true) => 254u8,
            Some(false) => 0,
            None => 205,
        }));
    }
    let yaml = format!(
        "image: {image_name}\nresolution: {CELL_SIZE_M}\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: {OCCUPIED_THRESH}\nfree_thresh: {FREE_THRESH}\nmode: trinary\n{extras}"
    );
    write_atomically(&path.with_file_name(&image_name), &pgm)?;
    write_atomically(path, yaml.as_bytes())
}

/// map_server's YAML is one flat mapping of scalars and short lists; a few lines read it
/// (and keep the line of every error), where a YAML library would add a dependency for it.
fn parse_yaml(text: &str) -> Result<MapYaml> {
    let mut yaml = MapYaml {
        image: String::new(),
        resolution: 0.0,
        negate: false,
        occupied_thresh: OCCUPIED_THRESH,
        free_thresh: FREE_THRESH,
        mode: Mode::Trinary,
        entrance: None,
        victims: Vec::new(),
    };
    let (mut has_image, mut has_resolution) = (false, false);
    let mut seen = std::collections::HashMap::new();
    for (n, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let at = |msg: String| Error::input(format!("{}:1: {msg}", n + 1));
        let (key, value) = line.split_once(':').ok_or_else(|| at(format!("expected 'key: value', found '{line}'")))?;
        // A key given twice is refused, not read as its last line (YAML forbids it too).
        if let Some(first) = seen.insert(key.trim().to_string(), n + 1) {
            return Err(at(format!("{} is given twice (first on line {first})", key.trim())));
        }
        let value = value.trim().trim_matches(|c| c == '"' || c == '\'');
        let number = |v: &str| v.trim().parse::<f64>().map_err(|_| at(format!("{key}: '{v}' is not a number")));
        match key.trim() {
            "image" => (yaml.image, has_image) = (value.to_string(), true),
            "resolution" => (yaml.resolution, has_resolution) = (number(value)?, true),
            "negate" => yaml.negate = matches!(value, "1" | "true" | "True"),
            "occupied_thresh" => yaml.occupied_thresh = number(value)?,
            "free_thresh" => yaml.free_thresh = number(value)?,
            "mode" => {
                yaml.mode = match value {
                    "trinary" => Mode::Trinary,
                    "scale" => Mode::Scale,
                    "raw" => Mode::Raw,
                    other => return Err(at(format!("mode '{other}' (trinary, scale or raw)"))),
                }
            }
            "usar_entrance" => {
                let xy = numbers(value).map_err(at)?;
                if xy.len() != 2 {
                    return Err(at("usar_entrance: expected [x, y]".into()));
                }
                yaml.entrance = Some(IVec2::new(xy[0] as i32, xy[1] as i32));
            }
            "usar_victims" => {
                let xy = numbers(value).map_err(at)?;
                if xy.len() % 2 != 0 {
                    return Err(at("usar_victims: expected [[x, y], …]".into()));
                }
                yaml.victims = xy.chunks(2).map(|c| IVec2::new(c[0] as i32, c[1] as i32)).collect();
            }
            _ => {} // origin and anything else map_server knows: nothing usar needs
        }
    }
    if !has_image || !has_resolution {
        return Err(Error::input("a map_server YAML needs 'image' and 'resolution'"));
    }
    if !(yaml.resolution.is_finite() && yaml.resolution > 0.0) {
        return Err(Error::input(format!("resolution {} must be positive", yaml.resolution)));
    }
    Ok(yaml)
}

/// The numbers of a (possibly nested) flow list such as `[[1, 2], [3, 4]]`.
fn numbers(value: &str) -> std::result::Result<Vec<f64>, String> {
    value
        .split(['[', ']', ','])
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| s.parse::<f64>().map_err(|_| format!("'{s}' is not a number")))
        .collect()
}
