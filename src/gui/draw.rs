//! The field as the dissertation draws it: obstacles dark, unexplored pathways white, explored
//! grey, victims red (darker once found), agents in their LED colours, the mother beside the
//! entrance. One texture of a pixel per cell, rewritten each frame: 100×100 cells are 10 000
//! pixels, far cheaper than a sprite per cell.

use bevy::asset::RenderAssetUsages;
use bevy::image::ImageSampler;
use bevy::prelude::*;
use bevy::render::render_resource::{Extent3d, TextureDimension, TextureFormat};
use bevy::window::PrimaryWindow;

use super::live::Live;
use super::panel::PANEL_WIDTH;
use crate::agent::{Agent, Led};
use crate::field::{CellKind, Discovered, Field, Pos, Victim};
use crate::memory::{Memories, MemorySlot, OCCUPIED, UNKNOWN};
use crate::picture::palette::{BELIEVED_RUBBLE, EXPLORED, MOTHER, OBSTACLE, UNEXPLORED, VICTIM, VICTIM_FOUND, dim, heat, led_colour};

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
    let mut image = Image::new_fill(
        Extent3d { width: w, height: h, depth_or_array_layers: 1 },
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
    if images.get(&sprite.image).is_none_or(|i| i.width() != w || i.height() != h) {
        sprite.image = images.add(field_image(&live));
    }
    let pixels = cell_colours(&mut live);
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

fn cell_colours(live: &mut Live) -> Vec<u8> {
    let map = live.map.clone();
    let (w, h) = (map.width() as i32, map.height() as i32);
    let world = live.sim.world_mut();
    let found: Vec<(Pos, bool)> = world.query::<(&Victim, &Discovered)>().iter(world).map(|(v, d)| (v.pos, d.0.is_some())).collect();
    let leds: Vec<(u16, Led, Entity)> = world.query::<(Entity, &Agent, &Led)>().iter(world).map(|(e, a, l)| (a.id, *l, e)).collect();
    let field = world.resource::<Field>();
    let max_visits = (0..map.cell_count()).map(|i| field.visits(map.pos(i))).max().unwrap_or(1).max(1);
    let memory = live.memory_overlay.then(|| {
        let e = leds.iter().find(|(id, _, _)| Some(*id) == live.selected)?.2;
        let slot = world.get::<MemorySlot>(e)?;
        world.get_resource::<Memories>()?.0.get(slot.0).cloned()
    });
    let memory = memory.flatten();
    // The team's merged memory is the mother's eq 6.6 map (§6.2.5).
    let merged = live.merged_overlay.then(|| crate::mother::team_map(world)).flatten();
    let mut pixels = vec![0u8; (w * h * 4) as usize];
    for y in 0..h {
        for x in 0..w {
            let p = IVec2::new(x, y);
            let code = field.code(p);
            let mut colour = match map.kind(p) {
                Some(CellKind::Obstacle) => OBSTACLE,
                Some(CellKind::Victim) => {
                    let seen = found.iter().any(|&(v, f)| f && (p - v).cmpge(IVec2::ZERO).all() && (p - v).cmple(IVec2::ONE).all());
                    if seen { VICTIM_FOUND } else { VICTIM }
                }
                _ if live.heat_map && field.visits(p) > 0 => heat(field.visits(p) as f32 / max_visits as f32),
                _ if field.visits(p) > 0 => EXPLORED,
                _ => UNEXPLORED,
            };
            if let Some(m) = &memory {
                // The selected agent's memory: unknown dimmed, believed rubble tinted blue.
                let o = m.occupancy(p);
                if o == UNKNOWN {
                    colour = dim(colour);
                } else if o == OCCUPIED && map.kind(p) == Some(CellKind::Free) {
                    colour = BELIEVED_RUBBLE;
                }
            }
            if let Some(global) = &merged {
                match global.belief(p) {
                    None => colour = dim(colour),
                    Some(false) if map.kind(p) == Some(CellKind::Free) => colour = BELIEVED_RUBBLE,
                    _ => {}
                }
            }
            if let Some(id) = code.agent_id() {
                let led = leds.iter().find(|(a, _, _)| *a == id).map_or(Led::Off, |l| l.1);
                colour = if Some(id) == live.selected { [0, 220, 255, 255] } else { led_colour(led) };
            }
            // Textures list rows from the top: the north edge first.
            let i = (((h - 1 - y) * w + x) * 4) as usize;
            pixels[i..i + 4].copy_from_slice(&colour);
        }
    }
    pixels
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
