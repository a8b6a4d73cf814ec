//! Generated fields over many seeds and sizes (Alg 1, SPEC §3) and field files.

use std::collections::VecDeque;

use bevy::math::IVec2;
use proptest::prelude::*;
use usar::field::files::{self, FieldFormat};
use usar::field::{
    CellKind, Complexity, FieldMap, GeneratorParams, GeneratorStop, NEIGHBOURS_4, NEIGHBOURS_8, generate, max_victims, victim_cells,
};

/// Free cells reached from (0,0) by 4-neighbour steps, by our own BFS.
fn connected_from_origin(field: &FieldMap) -> usize {
    let mut seen = vec![false; field.cell_count()];
    let mut queue = VecDeque::from([IVec2::ZERO]);
    seen[field.index(IVec2::ZERO).unwrap()] = true;
    let mut count = 1;
    while let Some(p) = queue.pop_front() {
        for d in NEIGHBOURS_4 {
            if let Some(i) = field.index(p + d)
                && !seen[i]
                && field.kind(p + d) == Some(CellKind::Free)
            {
                seen[i] = true;
                count += 1;
                queue.push_back(p + d);
            }
        }
    }
    count
}

fn params() -> impl Strategy<Value = GeneratorParams> {
    (8u32..60, 8u32..60, 1u32..4, any::<bool>()).prop_flat_map(|(w, h, generators, first)| {
        (1..=max_victims(w, h)).prop_map(move |victims| GeneratorParams {
            victims,
            generators,
            stop: if first { GeneratorStop::FirstVictim } else { GeneratorStop::AllVictims },
            ..GeneratorParams::new(w, h)
        })
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn generated_fields_keep_alg_1s_promises(params in params(), seed in any::<u64>()) {
        let field = generate(&params, seed).unwrap().field;
        prop_assert_eq!((field.width(), field.height()), (params.width, params.height));
        prop_assert_eq!(field.entrance(), IVec2::ZERO);
        prop_assert_eq!(field.kind(IVec2::ZERO), Some(CellKind::Free));
        // Every free cell is 4-connected to the entrance.
        prop_assert_eq!(connected_from_origin(&field), field.free_cells());
        prop_assert_eq!(field.victims().len(), params.victims as usize);
        let mut seen_victims = 0;
        for (k, &v) in field.victims().iter().enumerate() {
            // 2x2, fully inside, away from the entrance.
            for c in victim_cells(v) {
                prop_assert_eq!(field.kind(c), Some(CellKind::Victim), "victim {} cell {:?}", k, c);
            }
            prop_assert!(v.x.max(v.y) > 2, "victim {} within Chebyshev 2 of the entrance", k);
            // Adjacent to a pathway: some free cell has the victim in its 8-cell window.
            let touches = victim_cells(v).iter().any(|&c| NEIGHBOURS_8.iter().any(|&d| field.kind(c + d) == Some(CellKind::Free)));
            if params.stop == GeneratorStop::AllVictims {
                prop_assert!(touches, "victim {} at {:?} is sealed in rubble", k, v);
            }
            seen_victims += touches as usize;
        }
        prop_assert!(seen_victims >= 1, "the generators stop only once a victim is seen");
        let victim_cells_total = field.kinds().iter().filter(|&&k| k == CellKind::Victim).count();
        prop_assert_eq!(victim_cells_total, 4 * params.victims as usize);
    }

    #[test]
    fn every_format_round_trips(params in params(), seed in any::<u64>()) {
        let field = generate(&params, seed).unwrap().field;
        for format in [FieldFormat::Ron, FieldFormat::Png, FieldFormat::MovingAi] {
            let bytes = files::encode(&field, format).unwrap();
            prop_assert_eq!(&files::decode(&bytes, format).unwrap(), &field, "{:?}", format);
        }
    }

    #[test]
    fn relocated_victims_keep_the_pathways_and_stay_discoverable(params in params(), seed in any::<u64>(), goal in any::<u64>()) {
        let field = generate(&params, seed).unwrap().field;
        // A field with no room left for its victims elsewhere is refused as bad input, for
        // that reason only (the error path itself: `a_field_without_room_for_its_victims_…`).
        let moved = match usar::field::relocate_victims(&field, goal) {
            Ok(moved) => moved,
            Err(e) => {
                prop_assert_eq!(e.exit_code(), 2);
                prop_assert!(e.to_string().starts_with("no room for "), "{}", e);
                return Ok(());
            }
        };
        prop_assert_eq!(moved.victims().len(), field.victims().len());
        let free = |f: &FieldMap| (0..f.cell_count()).filter(|&i| f.kinds()[i] == CellKind::Free).collect::<Vec<_>>();
        prop_assert_eq!(free(&moved), free(&field), "pathways unchanged, so FDP is");
        let reachable = moved.reachable();
        for &v in moved.victims() {
            prop_assert!(v.x.max(v.y) > 2);
            let cells = victim_cells(v);
            prop_assert!(cells.iter().all(|&c| moved.kind(c) == Some(CellKind::Victim)));
            let seen = cells.iter().any(|&c| NEIGHBOURS_8.iter().any(|&d| moved.index(c + d).is_some_and(|i| reachable[i])));
            prop_assert!(seen, "victim at {:?} cannot be discovered", v);
        }
        let victim_cells = moved.kinds().iter().filter(|&&k| k == CellKind::Victim).count();
        prop_assert_eq!(victim_cells, 4 * moved.victims().len());
    }

    #[test]
    fn same_seed_same_field(params in params(), seed in any::<u64>()) {
        prop_assert_eq!(generate(&params, seed).unwrap().field, generate(&params, seed).unwrap().field);
    }
}

/// Relocation (§3.3's goals) puts victims only on 2×2 blocks beyond Chebyshev 2 of the
/// entrance corner; a 4×4 field has none, so its victim cannot move and the field is refused,
/// named, rather than given back unchanged. A campaign asking for a second goal on it says so.
#[test]
fn a_field_without_room_for_its_victims_elsewhere_is_refused() {
    let field = files::from_rows(&["@@@@", "@VV@", "@VV@", "...."]).unwrap();
    assert_eq!(field.victims(), &[IVec2::new(1, 1)]);
    let e = usar::field::relocate_victims(&field, 7).unwrap_err();
    assert_eq!(e.exit_code(), 2);
    assert_eq!(e.to_string(), "no room for 1 victims next to the pathways of this 4x4 field");

    let dir = std::env::temp_dir().join(format!("usar-fields-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    files::save(&field, &dir.join("tiny.ron")).unwrap();
    let scene = "Scenario(name: \"tiny\", seed: 1, fields: [File(\"tiny.ron\")], goals: 2, runs: 1, \
                 teams: [Team(algorithm: Brw, agents: 1)], stop: FirstVictim, max_steps: 100)";
    let file = usar::scenario::ScenarioFile::parse(scene.as_bytes(), &dir.join("tiny_scene.ron")).unwrap();
    let Err(e) = usar::campaign::Campaign::prepare(file) else { panic!("a second goal on a field with no room is refused") };
    assert_eq!(e.exit_code(), 2);
    assert!(e.to_string().contains("no room for 1 victims"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn fdp_band_is_honoured_on_the_dissertations_range() {
    for (size, victims) in [(33, 1), (33, 3), (50, 2)] {
        let params = GeneratorParams { victims, fdp_band: Some((2.45, 2.75)), ..GeneratorParams::new(size, size) };
        for seed in 0..15 {
            let g = generate(&params, seed).unwrap();
            assert!((2.45..=2.75).contains(&g.complexity.fdp), "{size}: FDP {}", g.complexity.fdp);
            assert_eq!(Complexity::of(&g.field), g.complexity);
        }
    }
}

#[test]
fn an_unreachable_band_is_bad_input_not_a_hang() {
    let params = GeneratorParams { fdp_band: Some((2.99, 3.0)), max_attempts: 50, ..GeneratorParams::new(33, 33) };
    let err = generate(&params, 1).unwrap_err();
    assert_eq!(err.exit_code(), 2);
    assert!(err.to_string().contains("after 50 attempts"), "{err}");
}

#[test]
fn the_victim_limits_follow_section_3_2_2() {
    assert_eq!(max_victims(33, 33), 3);
    assert_eq!(max_victims(50, 50), 4);
    assert_eq!(max_victims(100, 100), 7);
    assert_eq!(max_victims(8, 8), 1);
    assert!(max_victims(512, 512) > 7);
    let too_many = GeneratorParams { victims: 4, ..GeneratorParams::new(33, 33) };
    assert_eq!(generate(&too_many, 0).unwrap_err().exit_code(), 2);
}

#[test]
fn imported_fields_exclude_unreachable_cells_and_find_an_entrance() {
    // (0,0) is rubble; the free pocket at the top right is cut off.
    let field = files::from_rows(&["@@@.", "@@@@", "...@", "@..@"]).unwrap();
    assert_eq!(field.entrance(), IVec2::new(1, 0));
    assert_eq!(field.free_cells(), 6);
    assert_eq!(field.reachable_cells(), 5);
}
