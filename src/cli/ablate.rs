//! `usar ablate`: a scene under its defaults and under each alternative of each reading that
//! can move its claims, one at a time, with the same seeds; `ablation.md` sets them side by
//! side (SPEC §8a).

use std::path::{Path, PathBuf};

use crate::campaign::{Campaign, Results};
use crate::error::{Error, Result, write_atomically};
use crate::report::ablation::{Probe, Variant, ablation_md, disagreements};
use crate::scenario::ScenarioFile;
use crate::scenario::readings::{Choice, Choices, READINGS, Stage};

use super::campaign::{ExecArgs, RunArgs, run_file};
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
    pub exec: ExecArgs,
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
pub fn ablate_file(file: &ScenarioFile, out: &Path, scale: f64, resume: bool, exec: ExecArgs) -> Result<PathBuf> {
    ablate_at(file, out, out, scale, None, &[], resume, exec)
}

/// The scales `usar thesis --ablate` tries: from `start`, doubling, up to `max` (both in
/// (0, 1], checked by `usar thesis` before any scene runs).
fn scales(start: f64, max: f64) -> Vec<f64> {
    debug_assert!(start > 0.0 && start <= max && max <= 1.0, "scales({start}, {max})");
    let (mut s, mut out) = (start, Vec::new());
    while s < max {
        out.push(s);
        s *= 2.0;
    }
    out.push(max);
    out
}

/// The ablation of `file` at the smallest scale of [`scales`] whose reduced copy's defaults
/// agree with the full scene `full` ([`disagreements`]): every claim's verdict the same and
/// every team's mean steps inside the copy's interval, 95 % jointly over the teams. At scale
/// 1 the defaults are the full scene's own runs. Each copy tried is listed in ablation.md;
/// one still disagreeing at `max` is marked there. Runs go to `out/scale-S/`.
#[allow(clippy::too_many_arguments)]
pub fn ablate_against(
    file: &ScenarioFile,
    full: (&Campaign, &Results),
    out: &Path,
    start: f64,
    max: f64,
    resume: bool,
    exec: ExecArgs,
) -> Result<PathBuf> {
    let mut probes = Vec::new();
    for scale in scales(start, max) {
        let dir = out.join(format!("scale-{scale}"));
        if scale >= 1.0 {
            probes.push(Probe { scale, disagreements: Vec::new() });
            return ablate_at(file, out, &dir, scale, Some(full), &probes, resume, exec);
        }
        let (copy, copy_results) = run_variant(file.scaled(scale)?, &dir, "defaults", resume, exec)?;
        let disagree = disagreements((&copy, &copy_results), full);
        let agrees = disagree.is_empty();
        if !exec.quiet {
            note!(
                "{}: scale {scale} {}",
                file.scenario.name,
                if agrees { "agrees with the full scene" } else { "disagrees with the full scene" }
            );
        }
        probes.push(Probe { scale, disagreements: disagree });
        if agrees || scale >= max {
            return ablate_at(file, out, &dir, scale, Some((&copy, &copy_results)), &probes, resume, exec);
        }
    }
    unreachable!("scales() ends at max")
}

/// One campaign of an ablation, run (or resumed) into `dir/label`.
fn run_variant(f: ScenarioFile, dir: &Path, label: &str, resume: bool, exec: ExecArgs) -> Result<(Campaign, Results)> {
    let args = RunArgs { scenario: f.path.clone(), out: dir.join(label), shard: None, resume, readings: ReadingArgs::default(), exec };
    if !exec.quiet {
        note!("{}: {label}", f.scenario.name);
    }
    run_file(f, &args)
}

/// With `resume`, a variant directory whose journal holds runs under other readings than
/// `file`'s is refused.
fn refuse_other_readings(file: &ScenarioFile, dir: &Path, resume: bool) -> Result<()> {
    let journal = dir.join(crate::campaign::JOURNAL);
    if !resume || !journal.exists() {
        return Ok(());
    }
    let (header, _, _) = crate::campaign::read_journal(&journal)?;
    let now = crate::scenario::readings::run_stage(&file.readings());
    match crate::campaign::readings_differ(&header.readings, &now) {
        Some(why) => Err(Error::input(format!("{}: {why}; use --force to start again", journal.display()))),
        None => Ok(()),
    }
}

/// Every variant of `file` at `scale` run into `dir` beside `defaults` (run there too when
/// not given), and `out/ablation.md` over them with `probes`.
#[allow(clippy::too_many_arguments)]
fn ablate_at(
    file: &ScenarioFile,
    out: &Path,
    dir: &Path,
    scale: f64,
    defaults: Option<(&Campaign, &Results)>,
    probes: &[Probe],
    resume: bool,
    exec: ExecArgs,
) -> Result<PathBuf> {
    let scaled = file.scaled(scale)?;
    let ran;
    let (base, base_results) = match defaults {
        Some(d) => d,
        None => {
            ran = run_variant(scaled.clone(), dir, "defaults", resume, exec)?;
            (&ran.0, &ran.1)
        }
    };
    let mut runs: Vec<(String, Campaign, Option<Results>)> = Vec::new();
    let mut failed = Vec::new();
    for choice in variants(&scaled) {
        let picked = scaled.clone().picking(&Choices(vec![choice]))?;
        let label = choice.to_string();
        // A reading of the report alone reads the defaults' runs again.
        let variant = if choice.reading.stage == Stage::Report {
            Campaign::prepare(picked).map(|c| (c, None))
        } else {
            // Runs of other readings in the variant's directory are the user's to settle, not
            // a variant that cannot run.
            refuse_other_readings(&picked, &dir.join(&label), resume)?;
            run_variant(picked, dir, &label, resume, exec).map(|(c, r)| (c, Some(r)))
        };
        // A variant that cannot run (e.g. no field in the scene's FDP band under another box
        // counting) is reported as such; the others still are.
        match variant {
            Ok((c, r)) => runs.push((label, c, r)),
            Err(e @ crate::error::Error::Input(_)) => failed.push((label, e.to_string())),
            Err(e) => return Err(e),
        }
    }
    let whole = if scale == 1.0 { "the whole scene".to_string() } else { format!("--scale {scale} of the scene") };
    let mut variants = vec![Variant { label: "defaults".into(), campaign: base, results: base_results }];
    variants.extend(runs.iter().map(|(label, c, r)| Variant {
        label: label.clone(),
        campaign: c,
        results: r.as_ref().unwrap_or(base_results),
    }));
    let mut md = ablation_md(&variants, &whole, probes);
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

/// The seconds an ablation in `dir` has taken: `now` (this call's), added to those the calls
/// before it recorded in `dir/ablation.json` where this one resumed them; recorded anew.
pub fn spent(dir: &Path, now: f64, resume: bool) -> Result<f64> {
    let path = dir.join("ablation.json");
    let before =
        || -> Option<f64> { serde_json::from_str::<serde_json::Value>(&std::fs::read_to_string(&path).ok()?).ok()?["seconds"].as_f64() };
    let seconds = if resume { before().unwrap_or(0.0) + now } else { now };
    write_atomically(&path, serde_json::json!({ "seconds": seconds }).to_string().as_bytes())?;
    Ok(seconds)
}

/// `usar ablate`.
pub fn ablate(args: &AblateArgs) -> Result<()> {
    let file = ScenarioFile::load(&args.scenario)?.picking(&args.readings.choices()?)?;
    let path = ablate_file(&file, &args.out, args.scale, args.resume, args.exec)?;
    println!("wrote {}", path.display());
    Ok(())
}
