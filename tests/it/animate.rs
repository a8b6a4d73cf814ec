//! `usar animate` and the pictures it draws: each overlay changes the pixels where it should
//! (a Filler frame's border on its frame's cells, a chain link between two adjacent
//! members, the Head's ring, the mother's undecided cells dimmed), and the GIF and APNG it
//! writes decode to the frames asked for, in which the agents move.

use std::path::{Path, PathBuf};
use std::process::Output;
use std::sync::Arc;

use crate::support::usar;
use usar::agent::Pose;
use usar::field::{CellKind, Field, FieldMap, GeneratorParams, Pos, generate};
use usar::picture::palette;
use usar::picture::{Overlays, paint};
use usar::strategy::Algorithm;
use usar::strategy::teslisma::overlays::{CHAIN_LINK, FILLER_FRAME, HEAD_RING};
use usar::strategy::teslisma::{FillerState, Role, Teslisma};
use usar::{RunConfig, Sim, StopRule};

const SCALE: u32 = 5;

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("usar-animate-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The pixel at the south-west corner of cell `p` (rows of the picture run from the north).
fn corner(map: &FieldMap, p: Pos) -> (u32, u32) {
    (p.x as u32 * SCALE, (map.height() - p.y as u32) * SCALE - 1)
}

fn centre(map: &FieldMap, p: Pos) -> (u32, u32) {
    (p.x as u32 * SCALE + SCALE / 2, (map.height() - 1 - p.y as u32) * SCALE + SCALE / 2)
}

fn pixel(img: &image::RgbaImage, (x, y): (u32, u32)) -> [u8; 4] {
    img.get_pixel(x, y).0
}

type Member = (Pos, Teslisma, Option<FillerState>);

fn members(sim: &mut Sim) -> Vec<(u16, Member)> {
    let world = sim.world_mut();
    let mut q = world.query::<(&usar::agent::Agent, &Pose, &Teslisma, Option<&FillerState>)>();
    q.iter(world).map(|(a, p, t, f)| (a.id, (p.0, t.clone(), f.copied()))).collect()
}

/// A TeSLiSMA team of 8 on a 40×40 field, stepped until a Filler works in its frame and a
/// chain member follows an adjacent one: each overlay is checked on that step's picture.
#[test]
fn each_overlay_changes_the_pixels_where_it_should() {
    let map = Arc::new(generate(&GeneratorParams { generators: 2, ..GeneratorParams::new(40, 40) }, 7).unwrap().field);
    let config = RunConfig { stop: StopRule::MaxSteps, max_steps: 600, ..RunConfig::new(vec![Algorithm::Teslisma; 8]) };
    let mut sim = Sim::new(map.clone(), config, 3).unwrap();
    let overlays = |s: &str| s.parse::<Overlays>().unwrap();
    let (mut framed, mut linked) = (false, false);
    while sim.stopped().is_none() && !(framed && linked) {
        sim.step();
        let team = members(&mut sim);
        let plain = paint(sim.world_mut(), &map, &Overlays::default(), SCALE);
        let frame = team.iter().find_map(|(_, (_, t, f))| (t.role == Role::Filler).then_some(()).and(f.and_then(|f| f.frame)));
        if !framed && let Some((first, past)) = frame {
            let drawn = paint(sim.world_mut(), &map, &overlays("frames"), SCALE);
            // Every in-field cell of the frame's south and west rows has its outer edge drawn.
            let last = past - Pos::ONE;
            let border: Vec<Pos> = (first.x..=last.x)
                .map(|x| Pos::new(x, first.y))
                .chain((first.y..=last.y).map(|y| Pos::new(first.x, y)))
                .filter(|p| map.kind(*p).is_some())
                .collect();
            assert!(!border.is_empty(), "frame {first}..{past} outside the field");
            for p in border {
                assert_eq!(pixel(&drawn, corner(&map, p)), FILLER_FRAME, "frame {first}..{past} at {p}");
                assert_ne!(pixel(&plain, corner(&map, p)), FILLER_FRAME);
            }
            framed = true;
        }
        let link = team.iter().find_map(|(_, (at, t, _))| {
            let ahead = team.iter().find(|(id, _)| t.role.in_chain() && Some(*id) == t.ahead)?;
            let d = ahead.1.0 - *at;
            (d != Pos::ZERO && d.abs().max_element() == 1).then_some((*at, ahead.1.0))
        });
        if !linked && let Some((a, b)) = link {
            let drawn = paint(sim.world_mut(), &map, &overlays("chain"), SCALE);
            let ((ax, ay), (bx, by)) = (centre(&map, a), centre(&map, b));
            let mid = ((ax + bx) / 2, (ay + by) / 2);
            assert_eq!(pixel(&drawn, mid), CHAIN_LINK, "link {a} → {b}");
            assert_ne!(pixel(&plain, mid), CHAIN_LINK);
            let (_, (head, _, _)) = team.iter().find(|(_, (_, t, _))| t.role == Role::Head).expect("a chain has a Head");
            assert_eq!(pixel(&drawn, corner(&map, *head)), HEAD_RING, "the Head at {head} ringed");
            linked = true;
        }
    }
    assert!(framed && linked, "by step {}: a Filler's frame {framed}, a link {linked}", sim.steps());

    // The mother's map: a free cell nobody has seen is undecided, dimmed; with visits on,
    // a visited cell is no longer plain explored grey.
    let mother = paint(sim.world_mut(), &map, &overlays("mother"), SCALE);
    let visits = paint(sim.world_mut(), &map, &overlays("visits"), SCALE);
    let world = sim.world_mut();
    let global = usar::mother::team_map(world).expect("the mother keeps a map");
    let field = world.resource::<Field>();
    let cells =
        || (0..map.cell_count()).map(|i| map.pos(i)).filter(|&p| map.kind(p) == Some(CellKind::Free) && field.code(p).agent_id().is_none());
    let unseen = cells().find(|&p| global.belief(p).is_none() && field.visits(p) == 0).expect("an undecided cell");
    assert_eq!(pixel(&mother, centre(&map, unseen)), palette::dim(palette::UNEXPLORED), "{unseen}");
    let visited = cells().find(|&p| field.visits(p) > 0).expect("a visited cell");
    assert_ne!(pixel(&visits, centre(&map, visited)), palette::EXPLORED, "{visited}");
}

fn animate(out: &Path, extra: &[&str]) -> Output {
    let mut args = vec!["animate", "--size", "30x30", "--generators", "2", "--algorithm", "teslisma", "--agents", "6", "--seed", "4"];
    args.extend(["--stop", "max-steps", "--max-steps", "120", "--scale", "4", "-q", "--out", out.to_str().unwrap()]);
    if !extra.contains(&"--every") {
        args.extend(["--every", "4"]);
    }
    args.extend(extra);
    usar(&args)
}

/// Frames decoded from either file: 31 of 120×120 (before step 1, then every 4th step to
/// the stop at 120), and the agents move: most frames differ from the one before.
fn check_frames(frames: &[Vec<u8>], size: (u32, u32), what: &str) {
    assert_eq!(size, (120, 120), "{what}");
    assert_eq!(frames.len(), 31, "{what}");
    let changed = frames.windows(2).filter(|w| w[0] != w[1]).count();
    assert!(changed >= 25, "{what}: only {changed} of 30 frames differ from the one before");
}

#[test]
fn a_teslisma_run_animates_as_gif_and_as_apng() {
    let dir = tmp("files");
    let gif_path = dir.join("run.gif");
    let out = animate(&gif_path, &["--overlays", "all"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options.read_info(std::fs::File::open(&gif_path).unwrap()).unwrap();
    let size = (decoder.width() as u32, decoder.height() as u32);
    let mut frames = Vec::new();
    while let Some(frame) = decoder.read_next_frame().unwrap() {
        frames.push(frame.buffer.to_vec());
    }
    check_frames(&frames, size, "gif");

    let png_path = dir.join("run.png");
    let out = animate(&png_path, &["--overlays", "chain,frames"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let mut reader = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&png_path).unwrap())).read_info().unwrap();
    let control = *reader.info().animation_control().expect("an APNG");
    assert_eq!(control.num_frames, 31);
    let size = (reader.info().width, reader.info().height);
    let mut frames = Vec::new();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    while frames.len() < control.num_frames as usize {
        let info = reader.next_frame(&mut buf).unwrap();
        frames.push(buf[..info.buffer_size()].to_vec());
    }
    check_frames(&frames, size, "apng");

    // A still of step 60 is one PNG frame of the same size, a picture of that step.
    let still = dir.join("step60.png");
    let out = animate(&still, &["--still", "60", "--overlays", "chain,frames"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let img = image::open(&still).unwrap();
    assert_eq!((img.width(), img.height()), (120, 120));
    assert_eq!(img.to_rgba8().into_raw(), frames[15], "the still of step 60 is the APNG's frame 15");
}

/// Bad input: one `error:` line, exit 2, and no file written.
#[test]
fn bad_animation_options_are_refused_with_one_line() {
    let dir = tmp("bad");
    for (extra, out, needle) in [
        (&["--overlays", "chain,links"][..], "a.gif", "unknown overlay `links`"),
        (&[][..], "a.mp4", "a .gif or a .png"),
        (&["--still", "500"][..], "a.png", "stopped at step 120"),
        (&["--still", "5"][..], "a.gif", "--still writes a PNG"),
        (&["--every", "0"][..], "a.gif", "--every 0"),
    ] {
        let path = dir.join(out);
        let o = animate(&path, extra);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{extra:?}: {stderr}");
        assert!(stderr.starts_with("error: ") && stderr.contains(needle), "{extra:?}: '{needle}' in {stderr}");
        assert!(!path.exists(), "{extra:?}: nothing written");
    }
}

/// The topological map overlay, once the mother has made one to send an agent in again
/// (§6.2.5): every skeleton cell off the critical lines shows the skeleton's dot,
/// and the regions are tinted apart.
#[test]
fn the_mothers_topological_map_is_drawn_once_she_has_one() {
    use usar::mother::Topology;
    use usar::picture::palette::SKELETON;
    let map = Arc::new(generate(&GeneratorParams { generators: 2, ..GeneratorParams::new(40, 40) }, 7).unwrap().field);
    let mut config = RunConfig { stop: StopRule::TeamDone, max_steps: 20_000, ..RunConfig::new(vec![Algorithm::Teslisma; 8]) };
    // She makes one to send agents in again (`redispatch=on`, l.1913).
    config.params.teslisma.redispatch = true;
    let mut sim = Sim::new(map.clone(), config, 3).unwrap();
    while sim.stopped().is_none() && sim.world().get_resource::<Topology>().is_none_or(|t| t.skeleton.is_empty()) {
        sim.step();
    }
    let topology = sim.world().get_resource::<Topology>().cloned().expect("the mother made a topological map");
    assert!(!topology.skeleton.is_empty(), "a skeleton by step {}", sim.steps());
    let plain = paint(sim.world_mut(), &map, &Overlays::default(), SCALE);
    let drawn = paint(sim.world_mut(), &map, &"topology".parse().unwrap(), SCALE);
    let on_lines: Vec<Pos> = topology.graph.edge_weights().flat_map(|d| d.line.clone()).collect();
    let dots = topology.skeleton.iter().filter(|p| !on_lines.contains(p)).filter(|&&p| pixel(&drawn, centre(&map, p)) == SKELETON).count();
    let off = topology.skeleton.iter().filter(|p| !on_lines.contains(p)).count();
    assert_eq!(dots, off, "every skeleton cell off the critical lines shows its dot ({} cells in all)", topology.skeleton.len());
    let tinted = (0..map.cell_count())
        .map(|i| map.pos(i))
        .filter(|&p| topology.region_of(p).is_some() && pixel(&drawn, corner(&map, p)) != pixel(&plain, corner(&map, p)))
        .count();
    assert!(tinted > 0, "regions tinted");
}

/// A Pebble (§6.3.2) left by the chain beside the wall is ringed with the overlay, not without.
#[test]
fn a_pebble_is_ringed() {
    use usar::strategy::teslisma::overlays::PEBBLE_RING;
    let map = Arc::new(generate(&GeneratorParams { generators: 2, ..GeneratorParams::new(40, 40) }, 7).unwrap().field);
    // Fig 6.16's share of Pebbles (§6.3.2: 20 % of the team).
    let mut config = RunConfig { stop: StopRule::TeamDone, max_steps: 20_000, ..RunConfig::new(vec![Algorithm::Teslisma; 10]) };
    config.params.teslisma.pebbles = 0.2;
    let mut sim = Sim::new(map.clone(), config, 3).unwrap();
    let pebble = loop {
        sim.step();
        if let Some((_, (at, _, _))) = members(&mut sim).into_iter().find(|(_, (_, t, _))| t.role == Role::Pebble) {
            break at;
        }
        assert!(sim.stopped().is_none(), "no Pebble by step {}", sim.steps());
    };
    let plain = paint(sim.world_mut(), &map, &Overlays::default(), SCALE);
    let ringed = paint(sim.world_mut(), &map, &"pebbles".parse().unwrap(), SCALE);
    assert_eq!(pixel(&ringed, corner(&map, pebble)), PEBBLE_RING, "the Pebble at {pebble}");
    assert_ne!(pixel(&plain, corner(&map, pebble)), PEBBLE_RING);
}

/// The mother's map shows eq 6.6's probabilities: an undecided cell the readings lean
/// towards rubble (a Filler's virtual walls, 0.75) is drawn dimmed and bluer than one with no
/// reading at all.
#[test]
fn the_mothers_undecided_cells_are_bluer_the_likelier_eq_6_6_holds_them_occupied() {
    let map = Arc::new(generate(&GeneratorParams { generators: 2, ..GeneratorParams::new(40, 40) }, 7).unwrap().field);
    let mut config = RunConfig { stop: StopRule::MaxSteps, max_steps: 3000, ..RunConfig::new(vec![Algorithm::Teslisma; 8]) };
    // The run this test was written on: re-dispatch, and eq 6.5's rear half released.
    config.params.teslisma.redispatch = true;
    config.params.teslisma.pair = usar::strategy::teslisma::PairRelease::RearHalf;
    let mut sim = Sim::new(map.clone(), config, 3).unwrap();
    let leaning = |sim: &mut Sim| {
        let world = sim.world_mut();
        let global = usar::mother::team_map(world)?;
        let field = world.resource::<Field>();
        (0..map.cell_count()).map(|i| map.pos(i)).find(|&p| {
            map.kind(p) == Some(CellKind::Free)
                && field.code(p).agent_id().is_none()
                && field.visits(p) == 0
                && global.belief(p).is_none()
                && global.probability(p) > 0.6
        })
    };
    let p = loop {
        sim.step();
        if let Some(p) = leaning(&mut sim) {
            break p;
        }
        assert!(sim.stopped().is_none(), "no undecided cell leaning to rubble by step {}", sim.steps());
    };
    let mother = paint(sim.world_mut(), &map, &"mother".parse::<Overlays>().unwrap(), SCALE);
    let [r, g, b, _] = pixel(&mother, centre(&map, p));
    let plain = palette::dim(palette::UNEXPLORED);
    assert!(b > r && b > g && r < plain[0], "{p} drawn {:?}, against {plain:?} for no reading", [r, g, b]);
}
