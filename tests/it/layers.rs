//! The library's modules are layers (README, Layout): each may name only modules below it.
//! This reads every line of every source file under `src/`, test code included, and fails on
//! any `crate::` path that runs up the layers, and on a module the list does not place. It
//! also reads the generic layers — those that run whatever strategies a run has — and fails
//! where one names a particular strategy (a path into its module, or its `Algorithm`).

use std::fs;
use std::path::{Path, PathBuf};

/// Bottom first. The command line (`cli/`, which `main.rs` calls) stands above them all.
const LAYERS: [&str; 21] = [
    "error",
    "limits",
    "rng",
    "stats",
    "brownian",
    "canvas",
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
    "cli",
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

/// `src/` and every source file under it.
fn source_files() -> (PathBuf, Vec<PathBuf>) {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    sources(&src, &mut files);
    (src, files)
}

fn module_of(src: &Path, file: &Path) -> Option<String> {
    let rel = file.strip_prefix(src).ok()?;
    let first = rel.components().next()?.as_os_str().to_str()?;
    Some(first.trim_end_matches(".rs").to_string())
}

#[test]
fn every_module_imports_only_from_the_layers_below_it() {
    let (src, files) = source_files();
    let mut upward_paths = Vec::new();
    let mut checked = 0;
    for file in &files {
        let Some(module) = module_of(&src, file) else { continue };
        if module == "lib" || module == "main" {
            continue; // the crate's root and the binary's, which only declare and call
        }
        assert!(rank(&module).is_some(), "{}: the module `{module}` is in no layer of LAYERS", file.display());
        checked += 1;
        let text = fs::read_to_string(file).expect("a source file");
        for (line, what) in upward(&module, &text) {
            upward_paths.push(format!("{}:{line}: {what}", file.strip_prefix(&src).unwrap().display()));
        }
    }
    assert!(checked >= 100, "only {checked} files checked: is src/ laid out as LAYERS says?");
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
    assert_eq!(upward("agent", "#[cfg(test)]\nmod tests {\n    use crate::Sim;\n}\n").len(), 1, "test code is checked too");
}

/// The layers that may name particular strategies: `strategy` owns them, and `scenario`'s
/// readings and `report`'s claims are the dissertation's readings of and claims about
/// particular strategies, which name them as data. Every other layer is generic: it runs
/// whatever strategies a run has, and names none.
const NAMING: [&str; 3] = ["strategy", "scenario", "report"];

/// The built-in strategies' modules under `strategy/`, and their `Algorithm` constants.
const STRATEGY_MODULES: [&str; 10] = ["ant", "brick_mortar", "brw", "daea", "eant", "edaea", "frontier", "oracle", "teslisma", "tree"];
const ALGORITHMS: [&str; 11] =
    ["Brw", "Ant", "Tree", "Oracle", "BrickMortar", "HybridBrickMortar", "Frontier", "Daea", "Edaea", "Eant", "Teslisma"];

/// Where a generic layer still names a strategy, each file with why; the check fails on any
/// other, and on a file listed here that no longer does (the list only shrinks).
const NAMES_A_STRATEGY: [(&str, &str); 5] = [
    ("campaign/estimate.rs", "the BRW benchmark of Alg 5 is fitted to BRW's runs by definition"),
    ("gui/draw.rs", "the selected EDAEA agent's belief overlay: to become an agent overlay of EDAEA's"),
    ("gui/live.rs", "the app's default team (BRW) names one"),
    ("gui/panel/mod.rs", "the side-by-side team's default (Hybrid B&M) names one"),
    ("metrics/outcome.rs", "EDAEA's frontier reach (§5.4.2): its columns stay where runs.csv has them"),
];

/// The test modules declared in a file of their own (`#[cfg(test)] mod name;`), each as the
/// paths of its code: `name.rs`, and the folder `name/`.
fn test_modules(files: &[PathBuf]) -> Vec<PathBuf> {
    let mut roots = Vec::new();
    for declaring in files {
        let text = fs::read_to_string(declaring).expect("a source file");
        let lines: Vec<&str> = text.lines().map(str::trim).collect();
        let dir = declaring.parent().expect("a folder");
        let dir = match declaring.file_name().is_some_and(|n| n == "mod.rs" || n == "lib.rs") {
            true => dir.to_path_buf(),
            false => dir.join(declaring.file_stem().expect("a name")),
        };
        for pair in lines.windows(2).filter(|pair| pair[0] == "#[cfg(test)]") {
            let declared = pair[1].trim_start_matches("pub(crate) ").strip_prefix("mod ").and_then(|r| r.strip_suffix(';'));
            if let Some(name) = declared {
                roots.extend([dir.join(format!("{name}.rs")), dir.join(name)]);
            }
        }
    }
    roots
}

/// Every line of `text` that names a particular strategy, outside comments and test code
/// (a test sets up teams of particular strategies).
fn strategy_names(text: &str) -> Vec<String> {
    let mut found = Vec::new();
    let lines: Vec<&str> = text.lines().map(str::trim).collect();
    for (n, &code) in lines.iter().enumerate() {
        // The test module a file ends with (one declared in a file of its own is skipped whole).
        if code == "#[cfg(test)]" && lines.get(n + 1).is_some_and(|next| next.ends_with('{')) {
            break;
        }
        if code.starts_with("//") {
            continue;
        }
        // `strategy::edaea::…`, or `strategy::{…, teslisma::Role}`.
        let module = code.match_indices("strategy::").any(|(i, _)| {
            let rest = &code[i + 10..];
            let named = match rest.strip_prefix('{') {
                Some(group) => group.split('}').next().unwrap_or(""),
                None => rest,
            };
            let idents = |s: &'_ str| s.split(|c: char| !(c.is_alphanumeric() || c == '_')).map(str::to_string).collect::<Vec<_>>();
            let names = if rest.starts_with('{') { idents(named) } else { idents(named).into_iter().take(1).collect() };
            names.iter().any(|n| STRATEGY_MODULES.contains(&n.as_str()))
        });
        let constant = ALGORITHMS.iter().any(|a| {
            code.match_indices("Algorithm::").any(|(i, _)| {
                let name: String = code[i + 11..].chars().take_while(|c| c.is_alphanumeric()).collect();
                name == *a
            })
        });
        if module || constant {
            found.push(code.to_string());
        }
    }
    found
}

#[test]
fn no_generic_layer_names_a_strategy() {
    let (src, files) = source_files();
    let tests = test_modules(&files);
    let mut naming = Vec::new();
    let mut still = Vec::new();
    for file in &files {
        let Some(module) = module_of(&src, file) else { continue };
        if NAMING.contains(&module.as_str()) || rank(&module).is_none() || tests.iter().any(|t| file.starts_with(t)) {
            continue;
        }
        let rel = file.strip_prefix(&src).unwrap().display().to_string();
        let lines = strategy_names(&fs::read_to_string(file).expect("a source file"));
        match (NAMES_A_STRATEGY.iter().any(|(f, _)| *f == rel), lines.is_empty()) {
            (true, false) => still.push(rel),
            (false, false) => naming.push(format!("{rel}: {}", lines.join(" | "))),
            _ => {}
        }
    }
    assert!(naming.is_empty(), "generic layers naming a strategy:\n{}", naming.join("\n"));
    let fixed: Vec<_> = NAMES_A_STRATEGY.iter().filter(|(f, _)| !still.iter().any(|s| s == f)).collect();
    assert!(fixed.is_empty(), "listed as naming a strategy, but no longer do (take them off the list): {fixed:?}");
}

#[test]
fn the_naming_check_sees_a_strategy_named() {
    assert_eq!(strategy_names("use crate::strategy::edaea::Edaea;\n").len(), 1);
    assert_eq!(strategy_names("use crate::strategy::{Algorithm, teslisma::Role};\n").len(), 1);
    assert_eq!(strategy_names("if a == Algorithm::Teslisma {\n").len(), 1);
    assert!(strategy_names("use crate::strategy::{Algorithm, StrategyParams};\n").is_empty());
    assert!(strategy_names("for a in Algorithm::all() {\n").is_empty());
    assert!(strategy_names("/// TeSLiSMA's [`crate::strategy::teslisma`] chain\n").is_empty(), "comments may name one");
    assert!(strategy_names("#[cfg(test)]\nmod tests {\n    use crate::strategy::teslisma::Role;\n}\n").is_empty(), "tests may");
}
