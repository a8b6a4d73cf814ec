//! `usar ablate`: a scene under its defaults and under each alternative of each reading that
//! can move its claims, one at a time, with the same seeds; `ablation.md` sets them side by
//! side (SPEC §8a).

use std::path::{Path, PathBuf};

use usar::campaign::{Campaign, Results};
use usar::error::{Result, write_atomically};
use usar::report::ablation::{Variant, ablation_md};
use usar::scenario::ScenarioFile;
use usar::scenario::readings::{Choice, Choices, READINGS, Stage};

use super::campaign::{Execution, RunArgs, run_file};
use super::readings::ReadingArgs;

/// Options of `usar ablate`.
#[derive(clap::Args, Debug)]
pub struct AblateArgs {
    /// The scenario file (RON), e.g. scenes/fig7_1_multiagent.ron.
    pub scenario: PathBuf,
    /// One directory per variant (`defaults`, `NAME=VALUE`), and ablation.md.
    #[arg(long)]
    pub out: PathBuf,
    /// The share of each field group, of the goal placements and of the runs to keep, for a quick look
    /// (e.g. 0.25); 1 runs the whole scene under every variant.
    #[arg(long, default_value_t = 1.0)]
    pub scale: f64,
    /// Go on with variants already (partly) run in DIR.
    #[arg(long, conflicts_with = "force")]
    pub resume: bool,
    /// Readings under which the defaults run (the variants change one more).
    #[command(flatten)]
    pub readings: ReadingArgs,
    #[command(flatten)]
    pub exec: Execution,
}

/// Whether some reading lists the scene of `file` as one whose claims it can move.
pub fn listed(file: &ScenarioFile) -> bool {
    READINGS.iter().any(|r| r.scenes.contains(&file.scenario.name.as_str()))
}

/// The variants of the scene `scene`: one per alternative of every reading that lists it (or,
/// for a scene of one's own that none lists, of every reading acting in it).
fn variants(file: &ScenarioFile) -> Vec<Choice> {
    let scene = file.scenario.name.as_str();
    let listed = listed(file);
    let readings = READINGS.iter().filter(|r| if listed { r.scenes.contains(&scene) } else { r.acts_in(scene) });
    readings
        .flat_map(|r| (0..r.values.len()).map(move |value| Choice { reading: r, value }))
        .filter(|c| c.reading.value_of(&file.scenario.spec) != c.value())
        .collect()
}

/// Runs the ablation of `file` into `out` at `scale`; returns the path of ablation.md.
pub fn ablate_file(file: &ScenarioFile, out: &Path, scale: f64, resume: bool, exec: Execution) -> Result<PathBuf> {
    let scaled = file.scaled(scale)?;
    let run = |f: ScenarioFile, dir: &str| -> Result<(Campaign, Results)> {
        let args = RunArgs { scenario: f.path.clone(), out: out.join(dir), shard: None, resume, readings: ReadingArgs::default(), exec };
        if !exec.quiet {
            crate::note!("{}: {dir}", f.scenario.name);
        }
        run_file(f, &args)
    };
    let (base, base_results) = run(scaled.clone(), "defaults")?;
    let mut runs: Vec<(String, Campaign, Option<Results>)> = Vec::new();
    let mut failed = Vec::new();
    for choice in variants(&scaled) {
        let picked = scaled.clone().picking(&Choices(vec![choice]))?;
        let label = choice.to_string();
        // A reading of the report alone reads the defaults' runs again.
        let variant = if choice.reading.stage == Stage::Report {
            Campaign::prepare(picked).map(|c| (c, None))
        } else {
            run(picked, &label).map(|(c, r)| (c, Some(r)))
        };
        // A variant that cannot run (e.g. no field in the scene's FDP band under another box
        // counting) is reported as such; the others still are.
        match variant {
            Ok((c, r)) => runs.push((label, c, r)),
            Err(e @ usar::error::Error::Input(_)) => failed.push((label, e.to_string())),
            Err(e) => return Err(e),
        }
    }
    let whole = if scale == 1.0 { "the whole scene".to_string() } else { format!("--scale {scale} of the scene") };
    let mut variants = vec![Variant { label: "defaults".into(), campaign: &base, results: &base_results }];
    variants.extend(runs.iter().map(|(label, c, r)| Variant {
        label: label.clone(),
        campaign: c,
        results: r.as_ref().unwrap_or(&base_results),
    }));
    let mut md = ablation_md(&variants, &whole);
    if !failed.is_empty() {
        md.push_str("\n## Variants that could not run\n\n");
        for (label, why) in &failed {
            md.push_str(&format!("- `{label}`: {why}\n"));
        }
    }
    let path = out.join("ablation.md");
    write_atomically(&path, md.as_bytes())?;
    Ok(path)
}

/// `usar ablate`.
pub fn ablate(args: &AblateArgs) -> Result<()> {
    let file = ScenarioFile::load(&args.scenario)?.picking(&args.readings.choices())?;
    let path = ablate_file(&file, &args.out, args.scale, args.resume, args.exec)?;
    println!("wrote {}", path.display());
    Ok(())
}
