//! What a strategy owns beyond its systems, declared through [`super::Strategy`]: the
//! overlays it draws over the field, the outcome columns it adds to every output, and its own
//! section of a scenario's `params`. The generic layers read these; they name no strategy.

use std::any::Any;
use std::fmt;
use std::sync::Mutex;

use bevy::prelude::World;
use serde::de::DeserializeOwned;
use serde::{Deserializer, Serialize};

use crate::canvas::{Rgba, Sketch};

/// An overlay a strategy draws over the field: `--overlays NAME` of `usar animate` and `usar
/// gui`, a switch in the app's Overlays section, with its colours in the legend.
#[derive(Clone, Copy)]
pub struct StrategyOverlay {
    /// Its name on the command line (`chain`).
    pub name: &'static str,
    /// Its switch in the app.
    pub label: &'static str,
    /// Draws it on the picture of the run's world as it stands.
    pub draw: fn(&mut World, &mut Sketch),
    /// What each of its colours marks, for the legend.
    pub colours: &'static [(&'static str, Rgba)],
}

impl fmt::Debug for StrategyOverlay {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name)
    }
}

/// A number a strategy measures of each run it takes part in, read from the run's world when
/// it ends: a column of `runs.csv` and `--json`, summarised in `summary.csv` and the report.
/// A run with no agent of the strategy, or where `value` gives none, leaves it empty.
#[derive(Clone, Copy)]
pub struct OutcomeColumn {
    /// The column's name, in snake case.
    pub name: &'static str,
    /// What it measures, for the report.
    pub doc: &'static str,
    pub value: fn(&mut World) -> Option<f64>,
}

impl fmt::Debug for OutcomeColumn {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name)
    }
}

/// A strategy's own section of a scenario's `params` (`params: (nearest_unvisited: (…))`),
/// read into its type `T` with the scenario and checked as the rest is, with a line and a
/// column on error. Its systems read it from [`super::StrategyParams::section`].
#[derive(Clone, Copy)]
pub struct ParamsSection {
    /// The key of the section in `params`, in snake case.
    pub key: &'static str,
    parse: fn(&mut dyn erased_serde::Deserializer) -> Result<Box<dyn SectionValue>, erased_serde::Error>,
}

impl ParamsSection {
    /// The section `key`, read as a `T`.
    pub fn of<T: Section>(key: &'static str) -> Self {
        Self { key, parse: |d| Ok(Box::new(erased_serde::deserialize::<T>(d)?)) }
    }

    /// Reads the section's value from `deserializer`.
    pub(crate) fn read<'de, D: Deserializer<'de>>(&self, deserializer: D) -> Result<&'static dyn SectionValue, D::Error> {
        let mut erased = <dyn erased_serde::Deserializer>::erase(deserializer);
        let value = (self.parse)(&mut erased).map_err(serde::de::Error::custom)?;
        Ok(intern(value))
    }
}

/// The type of a strategy's section: read from RON, written back, compared.
pub trait Section: DeserializeOwned + Serialize + fmt::Debug + PartialEq + Send + Sync + 'static {}
impl<T: DeserializeOwned + Serialize + fmt::Debug + PartialEq + Send + Sync + 'static> Section for T {}

/// A section's value, whatever its type.
pub trait SectionValue: Any + fmt::Debug + Send + Sync + erased_serde::Serialize {
    fn as_any(&self) -> &dyn Any;
    /// The value written as RON: two values are the same section when their texts are.
    fn text(&self) -> String;
}

impl<T: Section> SectionValue for T {
    fn as_any(&self) -> &dyn Any {
        self
    }
    fn text(&self) -> String {
        ron::to_string(self).unwrap_or_else(|e| format!("{self:?} ({e})"))
    }
}

/// Every section value read, once each: `StrategyParams` is `Copy` (each run's world gets its
/// own copy), so it holds its sections by `&'static`. A scenario read again, or the app's
/// reload, finds the value already kept, so what is kept grows only with the distinct values.
static KEPT: Mutex<Vec<&'static dyn SectionValue>> = Mutex::new(Vec::new());

fn intern(value: Box<dyn SectionValue>) -> &'static dyn SectionValue {
    let mut kept = KEPT.lock().unwrap_or_else(|e| e.into_inner());
    let text = value.text();
    if let Some(&same) = kept.iter().find(|k| k.as_any().type_id() == value.as_any().type_id() && k.text() == text) {
        return same;
    }
    let value: &'static dyn SectionValue = Box::leak(value);
    kept.push(value);
    value
}
