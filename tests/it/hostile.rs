//! Issue 18's hostile inputs, one test each: a tiny file or flag that claimed gigabytes, wrapped
//! a number or panicked now gets one `error:` line and exit 2, at once (docs/reliability.md).

use crate::support::{bad, bad_flag, usar};
use std::path::{Path, PathBuf};
use std::process::Command;

fn scratch(name: &str) -> PathBuf {
    crate::support::scratch(&format!("hostile-{name}"))
}

fn write(dir: &Path, name: &str, bytes: impl AsRef<[u8]>) -> String {
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    path.display().to_string()
}

fn scenario(fields: &str, rest: &str) -> String {
    format!("Scenario(name: \"h\", fields: [{fields}], teams: [Team(algorithm: Brw, agents: 2)]{rest})")
}

#[test]
fn map_headers_claiming_billions_of_cells_are_refused_before_allocating() {
    let dir = scratch("map");
    for (h, w) in [("4294967295", "4"), ("1", "4294967295"), ("100000", "100000")] {
        let map = write(&dir, "m.map", format!("type octile\nheight {h}\nwidth {w}\nmap\n....\n"));
        bad(&usar(&["fd", &map]), "limit");
    }
}

#[test]
fn a_field_ron_of_width_4294967295_is_refused() {
    let dir = scratch("ron");
    let f = write(&dir, "f.ron", "Field(width: 4294967295, height: 1, entrance: (0, 0), rows: [\"....\"], victims: [])");
    bad(&usar(&["fd", &f]), "limit");
}

#[test]
fn scenario_sizes_counts_and_run_totals_past_the_limits_fail_validate_and_run_alike() {
    let dir = scratch("scenario");
    let cases = [
        (scenario("Generate(size: (4294967295, 4294967295))", ""), "limit"),
        (scenario("Generate(size: (100000, 100000))", ""), "limit"),
        (scenario("Generate(size: (33, 33), generators: 4000000000)", ""), "generators"),
        (scenario("Generate(size: (33, 33))", ", runs: 4294967295"), "runs"),
        (scenario("Generate(size: (33, 33), count: 3)", ", goals: 4294967295, runs: 4294967295"), "runs"),
        (scenario("Generate(size: (4, 4))", ""), "4x4"),
        (scenario("Generate(size: (33, 33), max_attempts: 4000000000)", ""), "max_attempts"),
        (scenario("Generate(size: (33, 33), fdp_band: Some((1.0, 1.5)))", ""), "outside [2, 3]"),
        ("Scenario(name: \"h\", fields: [Generate(size: (33, 33))], teams: [Team(algorithm: Brw, agents: 1000000)])".into(), "agents"),
        (scenario("Generate(size: (33, 33))", ", params: (teslisma: (local_frame: 3000000000, frame_offset: 2999999999))"), "local_frame"),
    ];
    for (i, (text, needle)) in cases.iter().enumerate() {
        let s = write(&dir, &format!("s{i}.ron"), text);
        bad(&usar(&["validate", &s]), needle);
        bad(&usar(&["run", &s, "--out", &dir.join(format!("out{i}")).display().to_string(), "-q"]), needle);
    }
}

#[test]
fn ros_maps_whose_resolution_would_blow_a_tiny_image_up_are_refused() {
    let dir = scratch("ros");
    write(&dir, "m.pgm", b"P5\n2 2\n255\n\xfe\xfe\xfe\xfe");
    for resolution in ["1000000", "400", "inf", "1e-300"] {
        let yaml = write(&dir, "m.yaml", format!("image: m.pgm\nresolution: {resolution}\n"));
        let out = usar(&["fd", &yaml]);
        assert_eq!(out.status.code(), Some(2), "resolution {resolution}: {}", String::from_utf8_lossy(&out.stderr));
    }
}

#[test]
fn import_with_a_tiny_cell_size_is_refused() {
    let dir = scratch("import");
    let map = write(&dir, "m.map", "type octile\nheight 4\nwidth 4\nmap\n....\n....\n....\n....\n");
    let out = dir.join("f.ron").display().to_string();
    bad(&usar(&["import", &map, "--out", &out, "--resolution", "0.1", "--cell-size", "1e-9"]), "limit");
    bad_flag(&usar(&["import", &map, "--out", &out, "--entrance", "4294967296,0"]), "out of range");
    bad_flag(&usar(&["import", &map, "--out", &out, "--crop", "0,0,4294967297,1"]), "out of range");
    assert!(!Path::new(&out).exists(), "nothing written");
}

#[test]
fn import_with_more_victims_than_a_field_holds_is_refused_not_written() {
    let dir = scratch("victims");
    let map = dir.join("m.map").display().to_string();
    assert!(usar(&["generate", "--size", "100x100", "--out", &map]).status.success());
    let out = dir.join("f.ron").display().to_string();
    bad(&usar(&["import", &map, "--out", &out, "--victims", "100"]), "victims");
    assert!(!Path::new(&out).exists());
}

#[test]
fn an_fdp_band_outside_two_to_three_is_refused_at_once() {
    let dir = scratch("band");
    bad(&usar(&["generate", "--size", "33x33", "--fdp-band", "3.5..4", "--out", &dir.join("f.ron").display().to_string()]), "[2, 3]");
}

#[test]
fn validate_of_an_endless_file_ends_at_the_size_limit() {
    bad(&usar(&["validate", "/dev/zero"]), "limit");
    let dir = scratch("zero");
    let map = dir.join("z.map");
    std::os::unix::fs::symlink("/dev/zero", &map).unwrap();
    bad(&usar(&["fd", &map.display().to_string()]), "limit");
}

#[test]
fn sim_on_a_field_file_refuses_the_generator_flags_instead_of_ignoring_them() {
    let dir = scratch("sim");
    let map = dir.join("f.ron").display().to_string();
    assert!(usar(&["generate", "--size", "20x20", "--out", &map]).status.success());
    bad(&usar(&["sim", "--field", &map, "--victims", "2"]), "--victims");
    bad(&usar(&["sim", "--size", "20x20", "--agents", "4000000000"]), "agents");
}

#[cfg(feature = "gui")]
#[test]
fn the_app_without_a_display_says_so_instead_of_panicking() {
    let out = Command::new(env!("CARGO_BIN_EXE_usar")).arg("gui").env_remove("DISPLAY").env_remove("WAYLAND_DISPLAY").output().unwrap();
    bad(&out, "no display");
}
