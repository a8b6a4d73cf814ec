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
use crate::field::{CellKind, Field, Pos};
use crate::memory::{Memories, MemorySlot, OCCUPIED, UNKNOWN};
use crate::picture::palette::{BELIEVED_RUBBLE, MOTHER, Rgba, UNEXPLORED, dim, mix};
use crate::strategy::edaea::Edaea;

/// The selected agent.
const SELECTED: Rgba = [0, 220, 255, 255];
/// The selected EDAEA agent's belief over its pose, at its most likely.
const BELIEF: Rgba = [200, 0, 230, 255];

/// The sprite showing a team's field texture: 0 the first team, 1 the second beside it.
#[derive(Component)]
pub struct FieldView(pub usize);

/// The mother's marker outside the entrance, in view 0 or 1.
#[derive(Component)]
pub struct MotherView(pub usize);

pub fn setup(mut commands: Commands, mut images: ResMut<Assets<Image>>, live: Res<Live>) {
    commands.spawn(Camera2d);
    for view in 0..2 {
        let image = images.add(field_image(&live));
        commands.spawn((FieldView(view), Sprite::from_image(image), Transform::default()));
        let mother = Sprite::from_color(Color::srgb_u8(MOTHER[0], MOTHER[1], MOTHER[2]), Vec2::ONE);
        commands.spawn((MotherView(view), mother, Transform::default()));
    }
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

type SpriteAt = (&'static mut Sprite, &'static mut Transform, &'static mut Visibility);

/// Rewrites the textures from the runs' state and fits the fields into the window beside
/// the panel: one view, or the second team's beside the first.
pub fn draw(
    mut live: ResMut<Live>,
    mut images: ResMut<Assets<Image>>,
    mut views: Query<(&FieldView, SpriteAt), Without<MotherView>>,
    mut mothers: Query<(&MotherView, SpriteAt), Without<FieldView>>,
    window: Single<&Window, With<PrimaryWindow>>,
) {
    let (w, h) = (live.map.width(), live.map.height());
    let s = texture_scale(w, h);
    let count = if live.rival.is_some() { 2 } else { 1 };
    let layout = Layout::of(&window, w, h, count);
    for (FieldView(view), (mut sprite, mut transform, mut visibility)) in &mut views {
        *visibility = if *view < count { Visibility::Visible } else { Visibility::Hidden };
        if *view >= count {
            continue;
        }
        if images.get(&sprite.image).is_none_or(|i| i.width() != w * s || i.height() != h * s) {
            sprite.image = images.add(field_image(&live));
        }
        let pixels = if *view == 0 { field_pixels(&mut live) } else { rival_pixels(&mut live) };
        if let Some(mut image) = images.get_mut(&sprite.image)
            && let Some(data) = image.data.as_mut()
        {
            data.copy_from_slice(&pixels);
        }
        sprite.custom_size = Some(Vec2::new(w as f32 * layout.cell, h as f32 * layout.cell));
        transform.translation = layout.centres[*view].extend(0.0);
    }
    for (MotherView(view), (mut m, mut t, mut visibility)) in &mut mothers {
        *visibility = if *view < count { Visibility::Visible } else { Visibility::Hidden };
        m.custom_size = Some(Vec2::splat(layout.cell * 0.9));
        t.translation = layout.cell_centre(*view, w, h, live.map.entrance() - IVec2::new(1, 0)).extend(1.0);
    }
}

/// Where the field views go, right of the panel and above the status bar: one, or two side
/// by side with a gap.
pub struct Layout {
    /// Side of a cell in logical pixels.
    pub cell: f32,
    /// Each view's centre in world coordinates.
    pub centres: [Vec2; 2],
}

impl Layout {
    pub fn of(window: &Window, w: u32, h: u32, views: usize) -> Self {
        const GAP: f32 = 16.0;
        let n = views.max(1) as f32;
        let free_w = (window.width() - PANEL_WIDTH - 40.0).max(50.0);
        let free_h = (window.height() - 70.0).max(50.0);
        let cell = ((free_w - GAP * (n - 1.0)) / n / w as f32).min(free_h / h as f32);
        let middle = Vec2::new(PANEL_WIDTH / 2.0, 12.0);
        let apart = if views > 1 { (w as f32 * cell + GAP) / 2.0 } else { 0.0 };
        Self { cell, centres: [middle - Vec2::new(apart, 0.0), middle + Vec2::new(apart, 0.0)] }
    }

    fn origin(&self, view: usize, w: u32, h: u32) -> Vec2 {
        self.centres[view] - Vec2::new(w as f32, h as f32) * self.cell / 2.0
    }

    /// Where a cell's centre is in world coordinates, in `view`.
    pub fn cell_centre(&self, view: usize, w: u32, h: u32, p: Pos) -> Vec2 {
        self.origin(view, w, h) + (p.as_vec2() + Vec2::splat(0.5)) * self.cell
    }

    /// The cell of `view` under a world position.
    pub fn cell_at(&self, view: usize, w: u32, h: u32, world: Vec2) -> Pos {
        ((world - self.origin(view, w, h)) / self.cell).floor().as_ivec2()
    }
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
    let chosen = selected.and_then(|id| world.resource::<Field>().agent_entity(id));
    // Copied out: the picture is painted from the world mutably.
    let memory = chosen
        .filter(|_| live.memory_overlay)
        .and_then(|e| world.get_resource::<Memories>()?.0.get(world.get::<MemorySlot>(e)?.0).cloned());
    let belief = chosen.filter(|_| live.belief_overlay).and_then(|e| world.get::<Edaea>(e).map(|x| x.belief.clone()));
    let field = world.resource::<Field>();
    let occupants: Vec<Option<u16>> = (0..map.cell_count()).map(|i| field.code(map.pos(i)).agent_id()).collect();
    let tint = |p: Pos, colour| {
        let i = map.index(p).expect("a cell of the field");
        if let Some(id) = occupants[i] {
            return if Some(id) == selected { SELECTED } else { colour };
        }
        let colour = match &memory {
            // The selected agent's memory: unknown dimmed, believed rubble tinted blue.
            Some(m) if m.occupancy(p) == UNKNOWN => dim(colour),
            Some(m) if m.occupancy(p) == OCCUPIED && map.kind(p) == Some(CellKind::Free) => BELIEVED_RUBBLE,
            _ => colour,
        };
        // Its belief over its pose: the likelier a cell, the deeper its magenta.
        match belief.as_ref().map(|b| b.at(p)).filter(|&b| b > 1e-3) {
            Some(b) => mix(colour, BELIEF, (0.25 + 3.0 * b).min(1.0)),
            None => colour,
        }
    };
    let scale = texture_scale(map.width(), map.height());
    crate::picture::paint_with(world, &map, &live.overlays, scale, tint).into_raw()
}

/// The second team's field, with the same overlays.
fn rival_pixels(live: &mut Live) -> Vec<u8> {
    let map = live.map.clone();
    let Some(rival) = &mut live.rival else { return Vec::new() };
    crate::picture::paint(rival.sim.world_mut(), &map, &live.overlays, texture_scale(map.width(), map.height())).into_raw()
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
    let (w, h) = (live.map.width(), live.map.height());
    let p = Layout::of(&window, w, h, if live.rival.is_some() { 2 } else { 1 }).cell_at(0, w, h, world);
    // The inspector follows the left (first) team: a click beyond its view changes nothing.
    if p.x < 0 || p.y < 0 || p.x >= w as i32 || p.y >= h as i32 {
        return;
    }
    let selected = live.sim.world().resource::<Field>().occupant(p);
    live.selected = selected;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::agent::Agent;
    use crate::gui::live::Settings;
    use crate::metrics::StopRule;
    use crate::scenario::Team;
    use crate::strategy::Algorithm;

    /// The selected EDAEA agent's belief over its pose tints the cells it believes it may
    /// stand on, the selected agent itself cyan; the agent's own U and reward are traced
    /// from the step it is selected, afresh for another agent.
    #[test]
    fn the_selected_edaea_agents_belief_is_drawn_and_its_own_curves_traced() {
        let mut settings = Settings { size: (30, 30), seed: 4, ..Settings::default() };
        settings.team = Team { algorithm: Algorithm::Edaea, agents: 2, name: None };
        settings.spec.stop = StopRule::MaxSteps;
        settings.spec.slip = Some(0.15);
        let mut live = Live::new(settings).unwrap();
        for _ in 0..40 {
            live.step();
        }
        live.selected = Some(0);
        for _ in 0..10 {
            live.step();
        }
        assert_eq!((live.traced, live.agent_trace.len()), (Some(0), 10), "ten steps of agent 0");
        let plain = field_pixels(&mut live);
        live.belief_overlay = true;
        let tinted = field_pixels(&mut live);
        let world = live.sim.world_mut();
        let (e, pose) = world
            .query::<(Entity, &Agent, &crate::agent::Pose)>()
            .iter(world)
            .find(|(_, a, _)| a.id == 0)
            .map(|(e, _, p)| (e, p.0))
            .unwrap();
        let belief = world.get::<Edaea>(e).unwrap().belief.clone();
        let (w, h, s) = (live.map.width(), live.map.height(), texture_scale(30, 30));
        let at = |p: Pos| ((((h - 1 - p.y as u32) * s + s / 2) * w * s + p.x as u32 * s + s / 2) * 4) as usize;
        let likely: Vec<Pos> =
            belief.cells().filter(|&(p, b)| b > 0.01 && p != pose && live.map.kind(p) == Some(CellKind::Free)).map(|(p, _)| p).collect();
        assert!(!likely.is_empty(), "a belief over more than one cell after 50 slipping steps");
        let mut checked = 0;
        for p in likely {
            if live.sim.world().resource::<Field>().code(p).agent_id().is_some() {
                continue;
            }
            checked += 1;
            assert_ne!(plain[at(p)..at(p) + 4], tinted[at(p)..at(p) + 4], "the belief at {p} drawn");
            assert!(tinted[at(p) + 2] > tinted[at(p) + 1], "magenta at {p}: {:?}", &tinted[at(p)..at(p) + 4]);
        }
        assert!(checked > 0, "a believed cell without an agent on it");
        assert_eq!(tinted[at(pose)..at(pose) + 4], SELECTED, "the selected agent at {pose}");
        live.selected = Some(1);
        live.step();
        assert_eq!((live.traced, live.agent_trace.len()), (Some(1), 1), "agent 1 traced afresh");
    }
}
