//! Field files (SPEC §3, §10), chosen by extension: canonical RON, PNG (white pathway, black
//! obstacle, red victim), MovingAI `.map`, ROS map_server `.yaml` (+ `.pgm`), and — for
//! export only — a Player/Stage `.world`. Every format lists the north edge first. Maps from
//! elsewhere go through [`import`] with [`ImportOptions`] (crop, resample, entrance, victims).

use std::collections::VecDeque;
use std::path::Path;

use bevy::math::IVec2;
use serde::{Deserialize, Serialize};

use super::grid::{CellKind, FieldMap, NEIGHBOURS_4, Pos};
use super::import::{ImportOptions, Raster, nearest_free_to_origin};
use super::{ros, stage};
use crate::error::{Error, Result, read_input, write_atomically};
use crate::limits;

/// The formats a field can be kept in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FieldFormat {
    Ron,
    Png,
    MovingAi,
    /// ROS map_server: the YAML, with its image beside it.
    Ros,
    /// Player/Stage `.world` with its bitmap (export only).
    Stage,
}

impl FieldFormat {
    pub fn of_path(path: &Path) -> Result<Self> {
        match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
            Some("ron") => Ok(Self::Ron),
            Some("png") => Ok(Self::Png),
            Some("map") => Ok(Self::MovingAi),
            Some("yaml" | "yml") => Ok(Self::Ros),
            Some("world") => Ok(Self::Stage),
            other => Err(Error::input(format!(
                "{}: unsupported field format {} (supported: .ron, .png, .map, .yaml; .world to export)",
                path.display(),
                other.map_or("without an extension".to_string(), |e| format!("'.{e}'"))
            ))),
        }
    }
}

/// Reads a field as the file has it; errors name the file (and line:col where the format
/// has lines). A ROS map is resampled from its resolution to 0.1 m cells.
pub fn load(path: &Path) -> Result<FieldMap> {
    import(path, &ImportOptions::default())
}

/// Reads any map as a field under `options`.
pub fn import(path: &Path, options: &ImportOptions) -> Result<FieldMap> {
    let raster = match FieldFormat::of_path(path)? {
        FieldFormat::Ros => ros::read(path)?,
        FieldFormat::Stage => return Err(Error::input(format!("{}: Stage worlds are written, not read", path.display()))),
        format => {
            let bytes = read_input(path)?;
            if *options == ImportOptions::default() {
                return decode(&bytes, format).map_err(|e| e.in_file(path));
            }
            // Read within the map limit, not a field's: the crop and resampling come after.
            let (width, height, kinds) = match format {
                FieldFormat::Png => png_terrain(&bytes),
                FieldFormat::MovingAi => moving_ai_terrain(&bytes),
                _ => decode(&bytes, format).map(|f| (f.width(), f.height(), f.kinds().to_vec())),
            }
            .map_err(|e| e.in_file(path))?;
            let entrance = Some(nearest_free_to_origin(width, &kinds).map_err(|e| e.in_file(path))?);
            Raster { width, height, kinds, resolution: None, entrance }
        }
    };
    raster.into_field(options).map_err(|e| e.context(path.display()))
}

/// The other files a field file reads, by their names relative to its folder: a ROS map's
/// image.
pub fn companions(path: &Path) -> Result<Vec<String>> {
    match FieldFormat::of_path(path)? {
        FieldFormat::Ros => Ok(vec![ros::image_name(path)?]),
        _ => Ok(Vec::new()),
    }
}

/// Writes a field atomically in the format its extension names (a Stage world with one agent;
/// see [`stage::write`] for a team).
pub fn save(field: &FieldMap, path: &Path) -> Result<()> {
    match FieldFormat::of_path(path)? {
        FieldFormat::Ros => ros::write(field, path),
        FieldFormat::Stage => stage::write(field, path, 1),
        format => write_atomically(path, &encode(field, format)?),
    }
}

/// A field from the bytes of a single-file format (RON, PNG, `.map`).
pub fn decode(bytes: &[u8], format: FieldFormat) -> Result<FieldMap> {
    match format {
        FieldFormat::Ron => from_ron(bytes),
        FieldFormat::Png => from_png(bytes),
        FieldFormat::MovingAi => from_moving_ai(bytes),
        FieldFormat::Ros | FieldFormat::Stage => Err(Error::input("this format spans several files: use load or import")),
    }
}

/// The bytes of a single-file format (RON, PNG, `.map`).
pub fn encode(field: &FieldMap, format: FieldFormat) -> Result<Vec<u8>> {
    match format {
        FieldFormat::Ron => Ok(to_ron(field).into_bytes()),
        FieldFormat::Png => to_png(field),
        FieldFormat::MovingAi => Ok(to_moving_ai(field).into_bytes()),
        FieldFormat::Ros | FieldFormat::Stage => Err(Error::input("this format spans several files: use save")),
    }
}

/// The canonical RON form: `Field(width, height, entrance, rows, victims)`, rows north first,
/// `.` free, `@` obstacle, `V` victim; victims by their south-west cell.
#[derive(Debug, Serialize, Deserialize)]
#[serde(rename = "Field", deny_unknown_fields)]
struct FieldFile {
    width: u32,
    height: u32,
    entrance: (i32, i32),
    rows: Vec<String>,
    victims: Vec<(i32, i32)>,
}

fn symbol(kind: CellKind) -> char {
    match kind {
        CellKind::Free => '.',
        CellKind::Obstacle => '@',
        CellKind::Victim => 'V',
    }
}

fn rows_north_first(field: &FieldMap) -> Vec<String> {
    let w = field.width() as usize;
    field.kinds().chunks(w).rev().map(|row| row.iter().map(|&k| symbol(k)).collect()).collect()
}

pub fn to_ron(field: &FieldMap) -> String {
    let file = FieldFile {
        width: field.width(),
        height: field.height(),
        entrance: (field.entrance().x, field.entrance().y),
        rows: rows_north_first(field),
        victims: field.victims().iter().map(|v| (v.x, v.y)).collect(),
    };
    let config = ron::ser::PrettyConfig::new().struct_names(true);
    ron::ser::to_string_pretty(&file, config).expect("a field always serialises") + "\n"
}

fn from_ron(bytes: &[u8]) -> Result<FieldMap> {
    let text = std::str::from_utf8(bytes).map_err(|e| Error::input(format!("not UTF-8 text: {e}")))?;
    let file: FieldFile = ron::from_str(text)?;
    limits::cells(file.width as u64, file.height as u64, limits::MAX_FIELD_CELLS)?;
    if file.rows.len() != file.height as usize {
        return Err(Error::input(format!("{} rows for a height of {}", file.rows.len(), file.height)));
    }
    let kinds = parse_rows(&file.rows, file.width)?;
    let victims = file.victims.iter().map(|&(x, y)| IVec2::new(x, y)).collect();
    FieldMap::from_kinds(file.width, file.height, kinds, victims, IVec2::new(file.entrance.0, file.entrance.1))
}

/// Cell kinds, south row first, from rows of `.` `@` `V` listed north first.
fn parse_rows(rows: &[impl AsRef<str>], width: u32) -> Result<Vec<CellKind>> {
    let mut kinds = vec![CellKind::Obstacle; width as usize * rows.len()];
    for (r, row) in rows.iter().enumerate() {
        let row = row.as_ref();
        if row.chars().count() != width as usize {
            return Err(Error::input(format!("row {r} has {} cells for a width of {width}", row.chars().count())));
        }
        let y = (rows.len() - 1 - r) * width as usize;
        for (x, c) in row.chars().enumerate() {
            kinds[y + x] = match c {
                '.' => CellKind::Free,
                '@' => CellKind::Obstacle,
                'V' => CellKind::Victim,
                other => return Err(Error::input(format!("row {r}, column {x}: unknown cell '{other}' (use . @ V)"))),
            };
        }
    }
    Ok(kinds)
}

/// Groups victim cells into 2×2 blocks (formats without a victim list), south-west cells in
/// row-major order from the south.
pub(super) fn victims_from_cells(width: u32, height: u32, kinds: &[CellKind]) -> Result<Vec<Pos>> {
    let w = width as i32;
    let at = |p: Pos| (p.x >= 0 && p.y >= 0 && p.x < w && p.y < height as i32).then(|| (p.y * w + p.x) as usize);
    let mut seen = vec![false; kinds.len()];
    let mut victims = Vec::new();
    for start in 0..kinds.len() {
        if kinds[start] != CellKind::Victim || seen[start] {
            continue;
        }
        let mut block = vec![IVec2::new(start as i32 % w, start as i32 / w)];
        let mut queue = VecDeque::from([block[0]]);
        seen[start] = true;
        while let Some(p) = queue.pop_front() {
            for d in NEIGHBOURS_4 {
                if let Some(i) = at(p + d)
                    && kinds[i] == CellKind::Victim
                    && !seen[i]
                {
                    seen[i] = true;
                    block.push(p + d);
                    queue.push_back(p + d);
                }
            }
        }
        let sw = block.iter().copied().reduce(|a, b| a.min(b)).expect("block has a cell");
        let square = block.len() == 4 && block.iter().all(|c| (*c - sw).cmpge(IVec2::ZERO).all() && (*c - sw).cmple(IVec2::ONE).all());
        if !square {
            return Err(Error::input(format!(
                "victim cells at ({}, {}) do not form one 2x2 block ({} cells touch)",
                sw.x,
                sw.y,
                block.len()
            )));
        }
        victims.push(sw);
    }
    Ok(victims)
}

/// A field from rows of `.` (free), `@` (obstacle) and `V` (victim), north row first: the
/// quick way to hand-make a field for a test or an example. The entrance is the free cell
/// nearest (0,0).
pub fn from_rows(rows: &[&str]) -> Result<FieldMap> {
    let width = rows.first().map_or(0, |r| r.chars().count()) as u32;
    from_terrain(width, rows.len() as u32, parse_rows(rows, width)?)
}

/// A field from terrain alone: victims from the victim cells, entrance the free cell nearest
/// the south-west corner (SPEC §3).
fn from_terrain(width: u32, height: u32, kinds: Vec<CellKind>) -> Result<FieldMap> {
    let victims = victims_from_cells(width, height, &kinds)?;
    let entrance = nearest_free_to_origin(width, &kinds)?;
    FieldMap::from_kinds(width, height, kinds, victims, entrance)
}

fn to_png(field: &FieldMap) -> Result<Vec<u8>> {
    let (w, h) = (field.width(), field.height());
    let img = image::RgbImage::from_fn(w, h, |x, row| {
        let p = IVec2::new(x as i32, (h - 1 - row) as i32);
        image::Rgb(match field.kind(p).expect("inside") {
            CellKind::Free => [255, 255, 255],
            CellKind::Obstacle => [0, 0, 0],
            CellKind::Victim => [255, 0, 0],
        })
    });
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Png).map_err(|e| Error::internal(format!("PNG encoding: {e}")))?;
    Ok(out.into_inner())
}

/// An image (PNG, PGM) decoded only once its header's size is within the map limit.
pub(super) fn decode_image(bytes: &[u8], format: Option<image::ImageFormat>) -> std::result::Result<image::DynamicImage, String> {
    let reader = || {
        let cursor = std::io::Cursor::new(bytes);
        match format {
            Some(f) => Ok(image::ImageReader::with_format(cursor, f)),
            None => image::ImageReader::new(cursor).with_guessed_format().map_err(|e| e.to_string()),
        }
    };
    let (w, h) = reader()?.into_dimensions().map_err(|e| e.to_string())?;
    limits::cells(w as u64, h as u64, limits::MAX_MAP_CELLS).map_err(|e| e.to_string())?;
    let mut reader = reader()?;
    let mut caps = image::Limits::default();
    caps.max_image_width = Some(limits::MAX_SIDE as u32);
    caps.max_image_height = Some(limits::MAX_SIDE as u32);
    caps.max_alloc = Some(256 << 20);
    reader.limits(caps);
    reader.decode().map_err(|e| e.to_string())
}

fn from_png(bytes: &[u8]) -> Result<FieldMap> {
    let (w, h, kinds) = png_terrain(bytes)?;
    from_terrain(w, h, kinds)
}

/// A PNG's cells (red victim, light free, dark rubble), rows north first in the image, within
/// the map limit.
fn png_terrain(bytes: &[u8]) -> Result<(u32, u32, Vec<CellKind>)> {
    let img = decode_image(bytes, Some(image::ImageFormat::Png)).map_err(|e| Error::input(format!("not a readable PNG: {e}")))?.to_rgb8();
    let (w, h) = img.dimensions();
    let mut kinds = vec![CellKind::Obstacle; w as usize * h as usize];
    for (x, row, px) in img.enumerate_pixels() {
        let [r, g, b] = px.0;
        let y = (h - 1 - row) as usize;
        kinds[y * w as usize + x as usize] = if r >= 128 && g < 128 && b < 128 {
            CellKind::Victim
        } else if (r as u32 + g as u32 + b as u32) >= 3 * 128 {
            CellKind::Free
        } else {
            CellKind::Obstacle
        };
    }
    Ok((w, h, kinds))
}

fn to_moving_ai(field: &FieldMap) -> String {
    let mut out = format!("type octile\nheight {}\nwidth {}\nmap\n", field.height(), field.width());
    for row in rows_north_first(field) {
        out.push_str(&row);
        out.push('\n');
    }
    out
}

/// MovingAI grid maps: `.` `G` `S` passable, `@` `O` `T` `W` blocked, and usar's `V` victim.
fn from_moving_ai(bytes: &[u8]) -> Result<FieldMap> {
    let (width, height, kinds) = moving_ai_terrain(bytes)?;
    limits::cells(width as u64, height as u64, limits::MAX_FIELD_CELLS).map_err(|e| e.context("3:1"))?;
    from_terrain(width, height, kinds)
}

/// A MovingAI map's cells, within the map limit.
fn moving_ai_terrain(bytes: &[u8]) -> Result<(u32, u32, Vec<CellKind>)> {
    let text = std::str::from_utf8(bytes).map_err(|e| Error::input(format!("not UTF-8 text: {e}")))?;
    let mut lines = text.lines().enumerate();
    let mut header = |key: &str| -> Result<String> {
        let (n, line) = lines.next().ok_or_else(|| Error::input(format!("missing '{key}' header line")))?;
        let mut parts = line.split_whitespace();
        if parts.next() != Some(key) {
            return Err(Error::input(format!("{}:1: expected '{key}', found '{line}'", n + 1)));
        }
        Ok(parts.collect::<Vec<_>>().join(" "))
    };
    header("type")?;
    let number = |s: String, what: &str, line: usize| {
        s.parse::<u32>().map_err(|_| Error::input(format!("{line}:1: {what} '{s}' is not a whole number")))
    };
    let height = number(header("height")?, "height", 2)?;
    let width = number(header("width")?, "width", 3)?;
    header("map")?;
    limits::cells(width as u64, height as u64, limits::MAX_MAP_CELLS).map_err(|e| e.context("3:1"))?;
    let mut kinds = vec![CellKind::Obstacle; width as usize * height as usize];
    let mut rows = 0usize;
    for (n, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        if rows == height as usize {
            return Err(Error::input(format!("{}:1: more than {height} rows", n + 1)));
        }
        if line.chars().count() != width as usize {
            return Err(Error::input(format!("{}:1: row has {} cells for a width of {width}", n + 1, line.chars().count())));
        }
        let y = height as usize - 1 - rows;
        for (x, c) in line.chars().enumerate() {
            kinds[y * width as usize + x] = match c {
                '.' | 'G' | 'S' => CellKind::Free,
                '@' | 'O' | 'T' | 'W' => CellKind::Obstacle,
                'V' => CellKind::Victim,
                other => return Err(Error::input(format!("{}:{}: unknown map cell '{other}'", n + 1, x + 1))),
            };
        }
        rows += 1;
    }
    if rows != height as usize {
        return Err(Error::input(format!("{rows} rows for a height of {height}")));
    }
    if width == 0 || height == 0 {
        return Err(Error::input(format!("field size {width}x{height}: both sides must be at least 1")));
    }
    Ok((width, height, kinds))
}
