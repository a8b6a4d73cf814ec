//! Player/Stage worlds (§7.3.2: the dissertation moved its fields to Player/Stage as
//! bitmaps): a `.world` file with the field as a `floorplan` bitmap model sized in metres,
//! the victims as red blocks, and the team as `position` models queued by the mother just
//! outside the entrance, where she releases them one at a time.

use std::path::Path;

use bevy::math::IVec2;

use super::grid::{CellKind, FieldMap};
use super::import::CELL_SIZE_M;
use crate::error::{Error, Result, write_atomically};

/// Writes `path` (the `.world`) and its bitmap `<stem>.png` beside it: black obstacles and
/// victims' bodies, white pathways (Stage reads dark pixels as solid).
pub fn write(field: &FieldMap, path: &Path, agents: u32) -> Result<()> {
    let stem = path.file_stem().and_then(|s| s.to_str()).ok_or_else(|| Error::input(format!("{}: no file name", path.display())))?;
    let bitmap = format!("{stem}.png");
    let (w, h) = (field.width(), field.height());
    let img = image::GrayImage::from_fn(w, h, |x, row| {
        let free = field.kind(IVec2::new(x as i32, (h - 1 - row) as i32)) == Some(CellKind::Free);
        image::Luma([if free { 255 } else { 0 }])
    });
    let mut png = std::io::Cursor::new(Vec::new());
    img.write_to(&mut png, image::ImageFormat::Png).map_err(|e| Error::internal(format!("PNG encoding: {e}")))?;
    let (wm, hm) = (w as f64 * CELL_SIZE_M, h as f64 * CELL_SIZE_M);
    let centre = |p: IVec2| ((p.x as f64 + 0.5) * CELL_SIZE_M, (p.y as f64 + 0.5) * CELL_SIZE_M);
    let mut world = format!(
        "# A usar search field for Player/Stage: {w}x{h} cells of {CELL_SIZE_M} m, entrance at ({ex}, {ey}).
# Stage 4: `stage {stem}.world`.

define floorplan model
(
  color \"gray30\"
  boundary 1
  gui_nose 0
  gui_grid 0
  gui_move 0
  obstacle_return 1
  ranger_return 1.000
)

define victim model
(
  color \"red\"
  size [0.2 0.2 0.1]
  obstacle_return 1
  gui_move 0
)

# A millibot-sized robot (§3.1): 8 cm, differential drive.
define usar_robot position
(
  size [0.08 0.08 0.05]
  drive \"diff\"
  obstacle_return 1
)

resolution 0.01
interval_sim 100
window ( size [800 800] center [{cx:.2} {cy:.2}] scale {scale:.1} )

floorplan
(
  name \"field\"
  bitmap \"{bitmap}\"
  size [{wm:.2} {hm:.2} 0.5]
  pose [{cx:.2} {cy:.2} 0 0]
)
",
        ex = field.entrance().x,
        ey = field.entrance().y,
        cx = wm / 2.0,
        cy = hm / 2.0,
        scale = 700.0 / wm.max(hm),
    );
    for (k, &v) in field.victims().iter().enumerate() {
        let (x, y) = centre(v);
        world.push_str(&format!("victim( name \"victim{k}\" pose [{:.2} {:.2} 0 0] )\n", x + CELL_SIZE_M / 2.0, y + CELL_SIZE_M / 2.0));
    }
    let (ex, ey) = centre(field.entrance());
    for i in 0..agents {
        // Agent 0 on the entrance; the rest wait outside it, west of the field, in release order.
        let x = ex - (i as f64) * CELL_SIZE_M;
        world.push_str(&format!("usar_robot( name \"agent{i}\" pose [{x:.2} {ey:.2} 0 0] color \"white\" )\n"));
    }
    write_atomically(&path.with_file_name(&bitmap), &png.into_inner())?;
    write_atomically(path, world.as_bytes())
}
