//! Readings (SPEC §8a): every place where the dissertation is ambiguous, inconsistent, or
//! where usar departs from it, as a named switch with one default and its alternatives.
//!
//! A reading holds no state of its own: it is a lens on the keys of a [`RunSpec`] (a
//! strategy parameter, an error model, a rule of the report), so the spec stays the one
//! source of truth. [`registry::READINGS`] lists them; [`Choices`] is a set of `NAME=VALUE`
//! picks, from the command line (`--reading`) or a scenario's `readings: {...}` key, applied
//! onto a spec; [`record`] gives the readings a spec runs under, for every output.

use std::collections::BTreeMap;
use std::fmt;

use serde::{Deserialize, Serialize};

use super::RunSpec;
use crate::error::{Error, Result};

mod kinds;
mod registry;
pub use kinds::{BenchmarkH, OdometryEffect, QeeUnits, SpecReadings, TeamMemory};
pub use registry::READINGS;

/// When a reading acts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Stage {
    /// On the fields a campaign makes (their complexity, hence the FDP band's choice).
    Field,
    /// On every run.
    Run,
    /// Only on how the report reads finished runs: no run changes.
    Report,
}

/// One named reading.
pub struct Reading {
    pub name: &'static str,
    /// The values it can take; the first is the default.
    pub values: &'static [&'static str],
    /// The dissertation's sections, equations and lines it rests on.
    pub sections: &'static str,
    /// Why the default is what it is, and where usar departs from the text.
    pub rationale: &'static str,
    /// The scenes of `scenes/thesis.ron` whose claims it can move.
    pub scenes: &'static [&'static str],
    pub stage: Stage,
    /// Only in these scenes (`usar thesis --reading` leaves the others as they are); `None`:
    /// wherever it is asked for.
    pub only_in: Option<&'static [&'static str]>,
    /// The value a spec has (an index into `values`); `None` when the spec's own keys set
    /// something no value names (e.g. a `frame_offset` of 10).
    get: fn(&RunSpec) -> Option<usize>,
    /// Sets the spec's keys to value `values[i]`.
    set: fn(&mut RunSpec, usize),
}

impl Reading {
    pub fn default_value(&self) -> &'static str {
        self.values[0]
    }

    /// The value `spec` runs under, "custom" where its own keys set one no value names.
    pub fn value_of(&self, spec: &RunSpec) -> &'static str {
        (self.get)(spec).map_or("custom", |i| self.values[i])
    }

    /// Whether this reading acts in the scene named `scene`.
    pub fn acts_in(&self, scene: &str) -> bool {
        self.only_in.is_none_or(|s| s.contains(&scene))
    }

    fn index(&self, value: &str) -> Result<usize> {
        self.values
            .iter()
            .position(|v| *v == value)
            .ok_or_else(|| Error::input(format!("reading {}: no value {value:?} (one of: {})", self.name, self.values.join(", "))))
    }
}

/// The reading named `name`.
pub fn find(name: &str) -> Result<&'static Reading> {
    READINGS.iter().find(|r| r.name == name).ok_or_else(|| {
        Error::input(format!(
            "no reading {name:?} (`usar readings` lists them: {})",
            READINGS.iter().map(|r| r.name).collect::<Vec<_>>().join(", ")
        ))
    })
}

/// The readings `spec` runs under in the scene `scene`, by name: every reading that acts there.
pub fn record(scene: &str, spec: &RunSpec) -> BTreeMap<String, String> {
    READINGS.iter().filter(|r| r.acts_in(scene)).map(|r| (r.name.to_string(), r.value_of(spec).to_string())).collect()
}

/// The readings of `record` that act on runs (not only on the report): what runs that are
/// to be joined in one campaign must share.
pub fn run_stage(record: &BTreeMap<String, String>) -> BTreeMap<String, String> {
    record.iter().filter(|(n, _)| find(n).is_ok_and(|r| r.stage != Stage::Report)).map(|(n, v)| (n.clone(), v.clone())).collect()
}

/// The readings of `record` that differ from their defaults, as `NAME=VALUE`.
pub fn departures(record: &BTreeMap<String, String>) -> Vec<String> {
    record.iter().filter(|(n, v)| find(n).is_ok_and(|r| r.default_value() != v.as_str())).map(|(n, v)| format!("{n}={v}")).collect()
}

/// One pick: a reading and one of its values.
#[derive(Clone, Copy)]
pub struct Choice {
    pub reading: &'static Reading,
    pub value: usize,
}

impl Choice {
    pub fn new(name: &str, value: &str) -> Result<Self> {
        let reading = find(name)?;
        Ok(Self { reading, value: reading.index(value)? })
    }

    pub fn value(&self) -> &'static str {
        self.reading.values[self.value]
    }
}

impl PartialEq for Choice {
    fn eq(&self, other: &Self) -> bool {
        self.reading.name == other.reading.name && self.value == other.value
    }
}

impl Eq for Choice {}

impl fmt::Debug for Choice {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{self}")
    }
}

impl fmt::Display for Choice {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}={}", self.reading.name, self.value())
    }
}

impl std::str::FromStr for Choice {
    type Err = Error;

    /// `NAME=VALUE`, as `--reading` takes it.
    fn from_str(s: &str) -> Result<Self> {
        let (name, value) =
            s.split_once('=').ok_or_else(|| Error::input(format!("--reading {s:?}: write NAME=VALUE, e.g. brw-turn=no-reversal")))?;
        Self::new(name.trim(), value.trim())
    }
}

/// Readings picked, in order (a later pick of the same reading wins).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Choices(pub Vec<Choice>);

impl Choices {
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// Two picks of one reading with different values, if any.
    pub fn conflict(&self) -> Option<(&Choice, &Choice)> {
        self.0
            .iter()
            .enumerate()
            .find_map(|(i, a)| self.0[i + 1..].iter().find(|b| b.reading.name == a.reading.name && b.value != a.value).map(|b| (a, b)))
    }

    /// Refuses a pick of a reading that does not act in the scene `scene`.
    pub fn check(&self, scene: &str) -> Result<()> {
        match self.0.iter().find(|c| !c.reading.acts_in(scene)) {
            Some(c) => Err(Error::input(format!(
                "--reading {c}: acts only in {}, not in scene {scene:?}",
                c.reading.only_in.unwrap_or_default().join(", ")
            ))),
            None => Ok(()),
        }
    }

    /// Sets `spec`'s keys to every pick that acts in the scene `scene`.
    pub fn apply(&self, scene: &str, spec: &mut RunSpec) {
        for c in self.0.iter().filter(|c| c.reading.acts_in(scene)) {
            (c.reading.set)(spec, c.value);
        }
    }

    /// The picks that differ from the defaults in the scene `scene`'s `spec`, for writing a
    /// scenario back.
    pub fn departures_of(scene: &str, spec: &RunSpec) -> Self {
        let picked = READINGS.iter().filter(|r| r.acts_in(scene));
        Self(picked.filter_map(|r| (r.get)(spec).filter(|&i| i != 0).map(|value| Choice { reading: r, value })).collect())
    }
}

impl Choices {
    /// The picks that bring `spec` to the readings `record` names (a journal's): every
    /// recorded value the spec does not already have. Names or values this build does not
    /// know are refused.
    pub fn reaching(spec: &RunSpec, record: &BTreeMap<String, String>) -> Result<Self> {
        let differs = record.iter().filter(|(n, v)| find(n).map_or(true, |r| r.value_of(spec) != v.as_str() && v.as_str() != "custom"));
        differs.map(|(n, v)| Choice::new(n, v)).collect::<Result<Vec<_>>>().map(Self)
    }
}

impl Serialize for Choices {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        s.collect_map(self.0.iter().map(|c| (c.reading.name, c.value())))
    }
}

impl<'de> Deserialize<'de> for Choices {
    /// A scenario's `readings: {"brw-turn": "no-reversal", …}`, in file order; an unknown
    /// name or value is refused where it stands in the file.
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct Picks;
        impl<'de> serde::de::Visitor<'de> for Picks {
            type Value = Choices;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a map of reading names to values, e.g. {\"brw-turn\": \"no-reversal\"}")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> std::result::Result<Choices, A::Error> {
                let mut picks = Vec::new();
                while let Some((name, value)) = map.next_entry::<String, String>()? {
                    let choice = Choice::new(&name, &value).map_err(serde::de::Error::custom)?;
                    if picks.iter().any(|c: &Choice| c.reading.name == choice.reading.name) {
                        return Err(serde::de::Error::custom(format!("readings: {name} is given twice")));
                    }
                    picks.push(choice);
                }
                Ok(Choices(picks))
            }
        }
        d.deserialize_map(Picks)
    }
}

#[cfg(test)]
mod behaviour;

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;
    use crate::scenario::ScenarioFile;

    #[test]
    fn every_reading_has_a_default_an_alternative_its_sections_and_scenes_of_the_thesis() {
        let thesis = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/thesis.ron")).unwrap();
        let mut names = std::collections::HashSet::new();
        for r in READINGS {
            assert!(names.insert(r.name), "{} twice", r.name);
            assert!(r.values.len() >= 2, "{}: a default and at least one alternative", r.name);
            assert!(!r.sections.is_empty() && !r.rationale.is_empty() && !r.scenes.is_empty(), "{}", r.name);
            for scene in r.scenes.iter().chain(r.only_in.unwrap_or(&[])) {
                assert!(thesis.contains(&format!("\"{scene}.ron\"")), "{}: {scene} is not a scene of the thesis", r.name);
            }
        }
    }

    #[test]
    fn setting_a_value_reads_back_as_that_value_and_the_default_spec_reads_as_every_default() {
        for r in READINGS {
            assert_eq!(r.value_of(&RunSpec::default()), r.default_value(), "{}", r.name);
            for (i, v) in r.values.iter().enumerate() {
                let mut spec = RunSpec::default();
                (r.set)(&mut spec, i);
                assert_eq!(r.value_of(&spec), *v, "{}", r.name);
                // Setting one reading leaves every other as it was.
                for other in READINGS.iter().filter(|o| o.name != r.name) {
                    assert_eq!(other.value_of(&spec), other.default_value(), "{} set {v} moved {}", r.name, other.name);
                }
            }
        }
    }

    #[test]
    fn a_pick_is_name_equals_value_and_a_wrong_one_names_what_is_known() {
        let c: Choice = "brw-turn=no-reversal".parse().unwrap();
        assert_eq!((c.reading.name, c.value()), ("brw-turn", "no-reversal"));
        let e = "brw-turn=sideways".parse::<Choice>().unwrap_err().to_string();
        assert!(e.contains("no value \"sideways\"") && e.contains("any, no-reversal"), "{e}");
        let e = "brw-tur=any".parse::<Choice>().unwrap_err().to_string();
        assert!(e.contains("no reading \"brw-tur\"") && e.contains("q-ee-units"), "{e}");
        assert!("brw-turn".parse::<Choice>().unwrap_err().to_string().contains("NAME=VALUE"));
    }

    #[test]
    fn a_scenario_picks_readings_by_name_after_its_other_keys_and_writes_them_back() {
        let text = "Scenario(name: \"r\", fields: [Generate(size: (33, 33))], teams: [Team(algorithm: Brw, agents: 3)],
            params: (teslisma: (release_pair: true)),
            readings: {\"brw-turn\": \"no-reversal\", \"technique1-agents\": \"one\", \"odometry-effect\": \"false-visits-and-slip\"})";
        let file = ScenarioFile::parse(text.as_bytes(), Path::new("r.ron")).unwrap();
        let spec = file.scenario.spec;
        assert_eq!(spec.params.brw_turn, crate::strategy::BrwTurn::NoReversal);
        assert!(!spec.params.teslisma.release_pair, "readings are set after params");
        assert_eq!(spec.readings.odometry_effect, OdometryEffect::FalseVisitsAndSlip);
        let record = file.readings();
        assert_eq!(departures(&record), ["brw-turn=no-reversal", "odometry-effect=false-visits-and-slip", "technique1-agents=one"]);
        assert!(!record.contains_key("estimate-stop"), "estimate-stop acts only in §4.3.2's scene");
        let ron = ron::ser::to_string_pretty(&file.scenario, Default::default()).unwrap();
        let back = ScenarioFile::parse(ron.as_bytes(), Path::new("r.ron")).unwrap();
        assert_eq!(back.scenario, file.scenario);
    }

    #[test]
    fn a_scenario_naming_an_unknown_reading_is_refused_where_it_stands() {
        let text = "Scenario(name: \"r\", fields: [Generate(size: (33, 33))], teams: [Team(algorithm: Brw, agents: 3)],\n    readings: {\"brw-turn\": \"backwards\"})";
        let e = ScenarioFile::parse(text.as_bytes(), Path::new("r.ron")).unwrap_err().to_string();
        assert!(e.starts_with("r.ron:2:") && e.contains("backwards"), "{e}");
    }

    #[test]
    fn the_odometry_reading_adds_slip_only_where_the_odometry_error_acts() {
        let team = crate::scenario::Team { algorithm: crate::strategy::Algorithm::Edaea, agents: 2, name: None };
        let mut spec = RunSpec {
            readings: SpecReadings { odometry_effect: OdometryEffect::FalseVisitsAndSlip, ..Default::default() },
            ..Default::default()
        };
        assert_eq!(spec.run_config(&team).errors.slip, None, "no odometry error, no slip");
        spec.odometry = Some(crate::memory::Odometry::Periodic { every: 15 });
        assert_eq!(spec.run_config(&team).errors.slip, Some(0.15));
        spec.slip = Some(0.05);
        assert_eq!(spec.run_config(&team).errors.slip, Some(0.05), "a run's own slip stays");
    }

    #[test]
    fn shared_ant_marks_share_memory_in_ant_and_eant_teams_only() {
        use crate::memory::MemoryMode;
        use crate::strategy::Algorithm;
        let spec =
            RunSpec { readings: SpecReadings { team_memory: TeamMemory::SharedAntMarks, ..Default::default() }, ..Default::default() };
        for (a, m) in
            [(Algorithm::Ant, MemoryMode::Shared), (Algorithm::Eant, MemoryMode::Shared), (Algorithm::HybridBrickMortar, MemoryMode::Own)]
        {
            assert_eq!(spec.run_config(&crate::scenario::Team { algorithm: a, agents: 3, name: None }).memory, m, "{a}");
        }
    }
}
