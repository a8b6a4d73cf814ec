//! What several test modules share: the binary, scratch directories, and the shape of a
//! refusal.

#[cfg(feature = "gui")]
pub mod app;
#[cfg(feature = "gui")]
pub mod x11;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// `usar ARGS`, run to its end.
pub fn usar(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_usar")).args(args).output().expect("usar runs")
}

/// `usar ARGS` that must succeed.
pub fn ok(args: &[&str]) -> Output {
    let out = usar(args);
    assert!(out.status.success(), "usar {args:?}: {}", String::from_utf8_lossy(&out.stderr));
    out
}

/// A fresh directory of its own under the test target's scratch space.
pub fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

pub fn s(p: &Path) -> String {
    p.display().to_string()
}

/// Exit 2 with a single `error:` line mentioning `needle`.
pub fn bad(out: &Output, needle: &str) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "stderr: {stderr}");
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "one line: {stderr}");
    assert!(lines[0].starts_with("error: ") && lines[0].contains(needle), "'{needle}' in: {stderr}");
}

/// Exit 2 with an `error:` line mentioning `needle` first (clap adds a usage hint below).
pub fn bad_flag(out: &Output, needle: &str) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "stderr: {stderr}");
    assert!(stderr.starts_with("error: ") && stderr.lines().next().unwrap().contains(needle), "'{needle}' in: {stderr}");
}
