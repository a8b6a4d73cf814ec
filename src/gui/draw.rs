//! The field as the dissertation draws it: obstacles dark, unexplored pathways white, explored
//! grey, victims red (darker once found), agents in their LED colours, the mother beside the
//! entrance, and the overlays chosen in the panel — drawn on the CPU by `crate::picture`, as
//! `usar animate` draws it, into one texture of a few pixels per cell rewritten each frame
//! (100×100 cells at 8 pixels are 640 000 pixels, far cheaper than a sprite per cell).

use bevy::asset::RenderAssetUsages;
use bevy::image::ImageSampler;
use bevy::prelude::*;
use bevy::render::render_resource::{Extent3d, TextureDimension, TextureFormat};
use bevy::window::PrimaryWindow;

use super::live::Live;
use super::panel::PANEL_WIDTH;
use crate::agent::Agent;
use crate::field::{CellKind, Field, Pos};
use crate::memory::{Memories, MemorySlot, OCCUPIED, UNKNOWN};
use crate::picture::palette::{BELIEVED_RUBBLE, MOTHER, Rgba, UNEXPLORED, dim};

/// The selected agent.
const SELECTED: Rgba = [0, 220, 255, 255];

/// The sprite showing the field texture.
#[derive(Component)]
pub struct FieldView;

/// The mother's marker, outside the entrance.
#[derive(Component)]
pub struct MotherView;

pub fn setup(mut commands: Commands, mut images: ResMut<Assets<Image>>, live: Res<Live>) {
    commands.spawn(Camera2d);
    let image = images.add(field_image(&live));
    commands.spawn((FieldView, Sprite::from_image(image), Transform::default()));
    commands.spawn((MotherView, Sprite::from_color(Color::srgb_u8(MOTHER[0], MOTHER[1], MOTHER[2]), Vec2::ONE), Transform::default()));
}

fn field_image(live: &Live) -> Image {
    let (w, h) = (live.map.width(), live.map.height());
    let s = texture_scale(w, h);
    let mut image = Image::new_fill(
        Extent3d { width: w * s, height: h * s, depth_or_array_layers: 1 },
        TextureDimension::D2,
        &UNEXPLORED,
        TextureFormat::Rgba8UnormSrgb,
        RenderAssetUsages::MAIN_WORLD | RenderAssetUsages::RENDER_WORLD,
    );
    image.sampler = ImageSampler::nearest();
    image
}

type SpriteAt = (&'static mut Sprite, &'static mut Transform);

/// Rewrites the texture from the run's state and fits the field into the window beside the
/// panel.
pub fn draw(
    mut live: ResMut<Live>,
    mut images: ResMut<Assets<Image>>,
    mut view: Query<SpriteAt, (With<FieldView>, Without<MotherView>)>,
    mut mother: Query<SpriteAt, (With<MotherView>, Without<FieldView>)>,
    window: Single<&Window, With<PrimaryWindow>>,
) {
    let Ok((mut sprite, mut transform)) = view.single_mut() else { return };
    let (w, h) = (live.map.width(), live.map.height());
    let s = texture_scale(w, h);
    if images.get(&sprite.image).is_none_or(|i| i.width() != w * s || i.height() != h * s) {
        sprite.image = images.add(field_image(&live));
    }
    let pixels = field_pixels(&mut live);
    if let Some(mut image) = images.get_mut(&sprite.image)
        && let Some(data) = image.data.as_mut()
    {
        data.copy_from_slice(&pixels);
    }
    let cell = cell_size(&window, w, h);
    sprite.custom_size = Some(Vec2::new(w as f32 * cell, h as f32 * cell));
    transform.translation = Vec3::new(PANEL_WIDTH / 2.0, 12.0, 0.0);
    if let Ok((mut m, mut t)) = mother.single_mut() {
        m.custom_size = Some(Vec2::splat(cell * 0.9));
        let entrance = live.map.entrance();
        let at = cell_centre(&window, w, h, entrance - IVec2::new(1, 0));
        t.translation = at.extend(1.0);
    }
}

/// Side of a cell in logical pixels so the field fits beside the panel, above the status bar.
pub fn cell_size(window: &Window, w: u32, h: u32) -> f32 {
    let free_w = (window.width() - PANEL_WIDTH - 40.0).max(50.0);
    let free_h = (window.height() - 70.0).max(50.0);
    (free_w / w as f32).min(free_h / h as f32)
}

/// Where a cell's centre is in world coordinates.
pub fn cell_centre(window: &Window, w: u32, h: u32, p: Pos) -> Vec2 {
    let cell = cell_size(window, w, h);
    let origin = Vec2::new(PANEL_WIDTH / 2.0 - w as f32 * cell / 2.0, 12.0 - h as f32 * cell / 2.0);
    origin + (p.as_vec2() + Vec2::splat(0.5)) * cell
}

/// The cell under a world position.
pub fn cell_at(window: &Window, w: u32, h: u32, world: Vec2) -> Pos {
    let cell = cell_size(window, w, h);
    let origin = Vec2::new(PANEL_WIDTH / 2.0 - w as f32 * cell / 2.0, 12.0 - h as f32 * cell / 2.0);
    ((world - origin) / cell).floor().as_ivec2()
}

/// Pixels per cell side of the field texture: enough for the overlays' lines and frames,
/// within about 800 pixels a side.
pub fn texture_scale(w: u32, h: u32) -> u32 {
    (800 / w.max(h)).clamp(1, 8)
}

/// The field as `usar animate` draws it (`crate::picture`), with the selected agent in cyan
/// and, if asked, its memory over the field.
fn field_pixels(live: &mut Live) -> Vec<u8> {
    let map = live.map.clone();
    let world = live.sim.world_mut();
    let selected = live.selected;
    let memory = live
        .memory_overlay
        .then(|| {
            let e = world.query::<(Entity, &Agent)>().iter(world).find(|(_, a)| Some(a.id) == selected)?.0;
            let slot = world.get::<MemorySlot>(e)?;
            world.get_resource::<Memories>()?.0.get(slot.0).cloned()
        })
        .flatten();
    let field = world.resource::<Field>();
    let occupants: Vec<Option<u16>> = (0..map.cell_count()).map(|i| field.code(map.pos(i)).agent_id()).collect();
    let tint = |p: Pos, colour| {
        let i = map.index(p).expect("a cell of the field");
        if let Some(id) = occupants[i] {
            return if Some(id) == selected { SELECTED } else { colour };
        }
        match &memory {
            // The selected agent's memory: unknown dimmed, believed rubble tinted blue.
            Some(m) if m.occupancy(p) == UNKNOWN => dim(colour),
            Some(m) if m.occupancy(p) == OCCUPIED && map.kind(p) == Some(CellKind::Free) => BELIEVED_RUBBLE,
            _ => colour,
        }
    };
    let scale = texture_scale(map.width(), map.height());
    crate::picture::paint_with(world, &map, &live.overlays, scale, tint).into_raw()
}

/// A click on the field selects the agent on that cell (or clears the selection).
pub fn select(
    buttons: Res<ButtonInput<MouseButton>>,
    mut live: ResMut<Live>,
    window: Single<&Window, With<PrimaryWindow>>,
    camera: Single<(&Camera, &GlobalTransform)>,
    mut egui: bevy_egui::EguiContexts,
) {
    if !buttons.just_pressed(MouseButton::Left) || egui.ctx_mut().is_ok_and(|c| c.egui_wants_pointer_input()) {
        return;
    }
    let Some(cursor) = window.cursor_position() else { return };
    let (camera, at) = *camera;
    let Ok(world) = camera.viewport_to_world_2d(at, cursor) else { return };
    let p = cell_at(&window, live.map.width(), live.map.height(), world);
    let selected = live.sim.world().resource::<Field>().occupant(p);
    live.selected = selected;
}
