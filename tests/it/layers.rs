//! The library's modules are layers (README, Layout): each may name only modules below it.
//! This reads every source file under `src/` (test modules apart: a test may drive a whole
//! run) and fails on any `crate::` path that runs up the layers.

use std::fs;
use std::path::{Path, PathBuf};

/// Bottom first. The binary (`main.rs`, `cli/`) stands above them all.
const LAYERS: [&str; 19] = [
    "error",
    "limits",
    "rng",
    "stats",
    "brownian",
    "schedule",
    "field",
    "performance",
    "agent",
    "memory",
    "mother",
    "strategy",
    "metrics",
    "run",
    "picture",
    "scenario",
    "campaign",
    "report",
    "gui",
];

/// What the crate root re-exports, by the module it comes from.
const ROOT_ITEMS: [(&str, &str); 6] =
    [("Error", "error"), ("Result", "error"), ("StopRule", "metrics"), ("RunConfig", "run"), ("Sim", "run"), ("SimPlugin", "run")];

fn rank(module: &str) -> Option<usize> {
    LAYERS.iter().position(|&m| m == module)
}

fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in fs::read_dir(dir).expect("src/ is readable") {
        let path = entry.expect("a directory entry").path();
        if path.is_dir() {
            sources(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The files declared as `#[cfg(test)] mod name;`, which are test code.
fn test_files(files: &[PathBuf]) -> Vec<PathBuf> {
    let mut tests = Vec::new();
    for file in files {
        let text = fs::read_to_string(file).expect("a source file");
        let lines: Vec<&str> = text.lines().map(str::trim).collect();
        for pair in lines.windows(2) {
            if pair[0] == "#[cfg(test)]"
                && let Some(name) = pair[1].strip_prefix("mod ").and_then(|r| r.strip_suffix(';'))
            {
                let dir = file.parent().expect("a folder");
                let dir = if file.file_name().is_some_and(|n| n == "mod.rs" || n == "lib.rs") {
                    dir.to_path_buf()
                } else {
                    dir.join(file.file_stem().expect("a name"))
                };
                tests.push(dir.join(format!("{name}.rs")));
                tests.push(dir.join(name).join("mod.rs"));
            }
        }
    }
    tests
}

/// The module a `crate::` path names, from the text after `crate::`.
fn target(rest: &str) -> Option<&'static str> {
    let name: String = rest.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
    if let Some(&(_, module)) = ROOT_ITEMS.iter().find(|(item, _)| *item == name) {
        return Some(module);
    }
    LAYERS.iter().copied().find(|&m| m == name)
}

/// Every upward `crate::` path of `text`, a file of `module`: (line number, line).
fn upward(module: &str, text: &str) -> Vec<(usize, String)> {
    let own = rank(module).expect("a layer");
    let mut found = Vec::new();
    let mut in_use_group = false;
    for (n, line) in text.lines().enumerate() {
        let code = line.trim();
        // The unit tests at the end of a file drive whole runs.
        if code == "#[cfg(test)]" {
            break;
        }
        if code.starts_with("//") {
            continue;
        }
        in_use_group |= code.starts_with("use crate::{");
        let mut names: Vec<&'static str> = Vec::new();
        if in_use_group {
            // Inside `use crate::{…}` every name may be a module or a root item.
            let group = code.strip_prefix("use crate::").unwrap_or(code);
            names.extend(group.split(|c: char| !(c.is_alphanumeric() || c == '_')).filter_map(target));
        } else {
            names.extend(code.match_indices("crate::").filter_map(|(i, _)| target(&code[i + 7..])));
        }
        for to in names {
            if rank(to).expect("a layer") > own {
                found.push((n + 1, format!("{module} -> {to}: {code}")));
            }
        }
        if code.ends_with(';') {
            in_use_group = false;
        }
    }
    found
}

fn module_of(src: &Path, file: &Path) -> Option<String> {
    let rel = file.strip_prefix(src).ok()?;
    let first = rel.components().next()?.as_os_str().to_str()?;
    Some(first.trim_end_matches(".rs").to_string())
}

#[test]
fn every_module_imports_only_from_the_layers_below_it() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    sources(&src, &mut files);
    let tests = test_files(&files);
    let mut upward_paths = Vec::new();
    let mut checked = 0;
    for file in &files {
        let Some(module) = module_of(&src, file) else { continue };
        if rank(&module).is_none() || tests.contains(file) {
            continue; // lib.rs, the binary, test code
        }
        checked += 1;
        let text = fs::read_to_string(file).expect("a source file");
        for (line, what) in upward(&module, &text) {
            upward_paths.push(format!("{}:{line}: {what}", file.strip_prefix(&src).unwrap().display()));
        }
    }
    assert!(checked >= 60, "only {checked} files checked: is src/ laid out as LAYERS says?");
    assert!(upward_paths.is_empty(), "imports running up the layers:\n{}", upward_paths.join("\n"));
}

#[test]
fn the_check_sees_an_upward_import() {
    let text = "use bevy::prelude::*;\nuse crate::strategy::Algorithm;\nuse crate::field::Pos;\n";
    assert_eq!(upward("memory", text).len(), 1);
    let grouped = "use crate::{\n    field::Pos, RunConfig,\n};\n";
    assert_eq!(upward("strategy", grouped).len(), 1, "an import group naming a root item of the run layer");
    assert_eq!(upward("memory", "use crate::{field::Pos, mother::Mother};\n").len(), 1);
    assert!(upward("run", "use crate::strategy::Algorithm;\n").is_empty());
    assert!(upward("memory", "/// See [`crate::strategy::Explorer`].\n").is_empty(), "doc links are no imports");
    assert!(upward("agent", "#[cfg(test)]\nmod tests {\n    use crate::Sim;\n}\n").is_empty());
}
