//! Maps in and out (issue: real maps): round trips through every format, map_server's
//! reading rules, resampling, and the MovingAI benchmark maps run to full coverage.

use std::collections::VecDeque;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use bevy::math::IVec2;
use proptest::prelude::*;
use usar::field::import::{ImportOptions, VictimSource};
use usar::field::{CellKind, FieldMap, GeneratorParams, NEIGHBOURS_4, files, generate, stage};
use usar::schedule::StopReason;
use usar::strategy::Algorithm;
use usar::{RunConfig, Sim, StopRule};

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("usar-maps-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The folder of the MovingAI maps in the `movingai` crate's package, found with `cargo
/// metadata` (the crate is a dev-dependency for this alone).
fn movingai_maps() -> PathBuf {
    let out = std::process::Command::new(env!("CARGO"))
        .args(["metadata", "--format-version", "1"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo metadata runs");
    let meta: serde_json::Value = serde_json::from_slice(&out.stdout).expect("cargo metadata JSON");
    let package = meta["packages"].as_array().unwrap().iter().find(|p| p["name"] == "movingai").expect("movingai is a dev-dependency");
    Path::new(package["manifest_path"].as_str().unwrap()).parent().unwrap().join("tests")
}

/// Free cells 4-connected to `from`, by our own BFS over the map's text (`.`, `G`, `S`).
fn bfs_count(map_text: &str, from: IVec2) -> usize {
    let rows: Vec<&[u8]> = map_text.lines().skip(4).filter(|l| !l.is_empty()).map(str::as_bytes).collect();
    let (h, w) = (rows.len() as i32, rows[0].len() as i32);
    let free =
        |p: IVec2| p.x >= 0 && p.y >= 0 && p.x < w && p.y < h && matches!(rows[(h - 1 - p.y) as usize][p.x as usize], b'.' | b'G' | b'S');
    let mut seen = vec![false; (w * h) as usize];
    let mut queue = VecDeque::from([from]);
    seen[(from.y * w + from.x) as usize] = true;
    let mut n = 0;
    while let Some(p) = queue.pop_front() {
        n += 1;
        for d in NEIGHBOURS_4 {
            let q = p + d;
            if free(q) && !seen[(q.y * w + q.x) as usize] {
                seen[(q.y * w + q.x) as usize] = true;
                queue.push_back(q);
            }
        }
    }
    n
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// A generated field exported and re-imported in each format is the same field.
    #[test]
    fn every_format_round_trips_through_files(size in 8u32..50, victims in 1u32..3, seed in any::<u64>()) {
        let victims = victims.min(usar::field::max_victims(size, size));
        let field = generate(&GeneratorParams { victims, generators: 2, ..GeneratorParams::new(size, size) }, seed).unwrap().field;
        let dir = tmp(&format!("rt-{seed}"));
        for name in ["f.ron", "f.png", "f.map", "f.yaml"] {
            let path = dir.join(name);
            files::save(&field, &path).unwrap();
            prop_assert_eq!(&files::load(&path).unwrap(), &field, "{}", name);
        }
        // Stage: the world's bitmap is the terrain (victims solid), the floorplan sized in metres.
        let world = dir.join("f.world");
        stage::write(&field, &world, 4).unwrap();
        let text = std::fs::read_to_string(&world).unwrap();
        let metres = format!("size [{:.2} {:.2} 0.5]", size as f64 * 0.1, size as f64 * 0.1);
        prop_assert!(text.contains(&metres), "{}", metres);
        prop_assert_eq!(text.matches("usar_robot( name").count(), 4);
        prop_assert_eq!(text.matches("victim( name").count(), field.victims().len());
        let bitmap = files::load(&dir.join("f.png")).unwrap();
        let terrain = |f: &FieldMap| f.kinds().iter().map(|&k| k == CellKind::Free).collect::<Vec<_>>();
        let stage_bitmap = image::open(dir.join("f.png")).unwrap().to_luma8();
        prop_assert_eq!(stage_bitmap.dimensions(), (size, size));
        prop_assert_eq!(terrain(&bitmap), terrain(&field));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

fn write_pgm(path: &Path, rows: &[&[u8]]) {
    let mut pgm = format!("P5\n{} {}\n255\n", rows[0].len(), rows.len()).into_bytes();
    for row in rows {
        pgm.extend_from_slice(row);
    }
    std::fs::write(path, pgm).unwrap();
}

#[test]
fn map_server_maps_read_by_its_rules() {
    let dir = tmp("ros");
    // North row first: 254 free, 0 occupied, 205 unknown (an obstacle to usar).
    write_pgm(&dir.join("m.pgm"), &[&[254, 254, 205], &[254, 0, 254]]);
    std::fs::write(
        dir.join("m.yaml"),
        "image: m.pgm\nresolution: 0.1\norigin: [-1.0, -2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
    )
    .unwrap();
    let f = files::load(&dir.join("m.yaml")).unwrap();
    let free: Vec<bool> = f.kinds().iter().map(|&k| k == CellKind::Free).collect();
    assert_eq!(free, vec![true, false, true, true, true, false], "south row first");
    // negate: 1 reads white as occupied.
    std::fs::write(dir.join("n.yaml"), "image: m.pgm\nresolution: 0.1\nnegate: 1\n").unwrap();
    let n = files::load(&dir.join("n.yaml")).unwrap();
    assert_eq!(n.kinds()[1], CellKind::Free, "the black cell is free when negated");
    // raw mode: values are occupancies in percent, 255 unknown.
    write_pgm(&dir.join("r.pgm"), &[&[0, 100, 255]]);
    std::fs::write(dir.join("r.yaml"), "image: r.pgm\nresolution: 0.1\nmode: raw\n").unwrap();
    let r = files::load(&dir.join("r.yaml")).unwrap();
    assert_eq!(r.kinds(), &[CellKind::Free, CellKind::Obstacle, CellKind::Obstacle]);
    // A 0.05 m map becomes 0.1 m cells; a cell is free only if all four pixels are.
    write_pgm(&dir.join("fine.pgm"), &[&[254, 254, 254, 254], &[254, 254, 254, 0], &[254, 254, 254, 254], &[254, 254, 254, 254]]);
    std::fs::write(dir.join("fine.yaml"), "image: fine.pgm\nresolution: 0.05\n").unwrap();
    let fine = files::load(&dir.join("fine.yaml")).unwrap();
    assert_eq!((fine.width(), fine.height()), (2, 2));
    assert_eq!(fine.kinds(), &[CellKind::Free, CellKind::Free, CellKind::Free, CellKind::Obstacle]);
    // Bad input: one line naming the file and line.
    std::fs::write(dir.join("bad.yaml"), "image: m.pgm\nresolution: fast\n").unwrap();
    let e = files::load(&dir.join("bad.yaml")).unwrap_err().to_string();
    assert!(e.contains("bad.yaml") && e.contains(":2:"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn import_options_crop_place_victims_and_choose_the_entrance() {
    let maps = movingai_maps();
    let options = ImportOptions {
        crop: Some((0, 0, 30, 30)),
        entrance: Some((2, 4)),
        victims: VictimSource::Random { count: 2, seed: 7 },
        ..Default::default()
    };
    let f = files::import(&maps.join("arena.map"), &options).unwrap();
    assert_eq!((f.width(), f.height(), f.entrance()), (30, 30, IVec2::new(2, 4)));
    assert_eq!(f.victims().len(), 2);
    let bad = ImportOptions { entrance: Some((0, 0)), ..Default::default() };
    let e = files::import(&maps.join("arena.map"), &bad).unwrap_err().to_string();
    assert!(e.contains("entrance (0, 0) is not a free cell"), "{e}");
}

/// The MovingAI benchmark maps shipped in the `movingai` package: TREE (its strict
/// depth-first reading: Alg 3's random step from an exhausted parent does not finish the
/// 512² maze in 5 M steps) and Brick & Mortar each stand on every cell a BFS of the map
/// reaches from the entrance, and stop.
#[test]
fn tree_and_brick_and_mortar_cover_the_movingai_benchmark_maps() {
    let maps = movingai_maps();
    for name in ["arena.map", "maze512-32-9.map"] {
        let path = maps.join(name);
        let options = ImportOptions { victims: VictimSource::Random { count: 1, seed: 3 }, ..Default::default() };
        let field = Arc::new(files::import(&path, &options).unwrap());
        let text = std::fs::read_to_string(&path).unwrap();
        let reachable = bfs_count(&text, field.entrance());
        // Victim blocks placed on the floor take four free cells each.
        let on_floor = text.matches('.').count() + text.matches('G').count() + text.matches('S').count() - field.free_cells();
        assert_eq!(field.reachable_cells() + on_floor, reachable, "{name}: reachable cells against our BFS");
        for algorithm in [Algorithm::Tree, Algorithm::BrickMortar] {
            let mut config = RunConfig { stop: StopRule::TeamDone, max_steps: 5_000_000, ..RunConfig::new(vec![algorithm]) };
            config.params.tree_random_step = usar::strategy::TreeRandomStep::Strict;
            let o = Sim::new(field.clone(), config, 1).unwrap().run();
            assert_eq!(o.stop_reason, Some(StopReason::TeamDone), "{name} {algorithm}");
            assert_eq!(o.covered_cells, field.reachable_cells(), "{name} {algorithm}");
        }
    }
}

/// A 512×512 map runs teams of 10 BRW and ANT agents (memory: ten 512×512 grids).
#[test]
fn a_512_map_runs_brw_and_ant_teams() {
    let maps = movingai_maps();
    let field = Arc::new(files::import(&maps.join("maze512-32-9.map"), &ImportOptions::default()).unwrap());
    for algorithm in [Algorithm::Brw, Algorithm::Ant] {
        let config = RunConfig { stop: StopRule::MaxSteps, max_steps: 2000, ..RunConfig::new(vec![algorithm; 10]) };
        let o = Sim::new(field.clone(), config, 2).unwrap().run();
        assert_eq!(o.stop_reason, Some(StopReason::MaxSteps), "{algorithm}: stopped by the budget, not a failure");
        // Released one a step from the entrance, each agent walks nearly every step.
        assert_eq!(o.agent_steps.len(), 10);
        assert!(o.agent_steps.iter().all(|&s| s > 1500), "{algorithm}: every agent walked: {:?}", o.agent_steps);
        assert!(o.covered_cells > 100, "{algorithm}: {} cells", o.covered_cells);
    }
}
