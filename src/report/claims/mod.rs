//! What the dissertation states for each experiment, beside what the campaign gives (SPEC §9).
//! Claims are data: [`registry::REGISTRY`] holds each scene's stated results, keyed by the
//! scene's name, as [`spec::ClaimSpec`]s; [`evaluate`] measures ours for each kind, and
//! [`verdict`] judges every row by one rule. A scene of one's own has none.

mod evaluate;
mod registry;
mod spec;
pub mod verdict;

use crate::campaign::{Campaign, Results};
pub use verdict::Verdict;

/// One stated result beside ours, with its verdict.
#[derive(Debug, Clone, PartialEq)]
pub struct Claim {
    pub what: String,
    pub dissertation: String,
    pub ours: String,
    pub difference: String,
    pub verdict: Verdict,
    /// The runs each of ours rests on, "team N/M" (N of M runs reached what is measured),
    /// `; `-separated; empty where nothing was measured.
    pub runs: String,
}

/// The registry's claims for the scene named `scene`; none for a scene not in it.
fn specs(scene: &str) -> &'static [spec::ClaimSpec] {
    registry::REGISTRY.iter().find(|(name, _)| *name == scene).map_or(&[], |(_, specs)| specs)
}

/// Whether the registry has claims for the scene named `scene`.
pub fn has_claims(scene: &str) -> bool {
    !specs(scene).is_empty()
}

/// The dissertation's stated results for this campaign's scene, beside ours: a row for
/// every claim, always.
pub fn claims(campaign: &Campaign, results: &Results) -> Vec<Claim> {
    let v = evaluate::View { campaign, results };
    specs(&campaign.file.scenario.name).iter().flat_map(|s| v.evaluate(s)).collect()
}

/// `claims.csv`: one row a claim, with its verdict and the runs it rests on.
pub fn claims_csv(claims: &[Claim]) -> crate::error::Result<Vec<u8>> {
    let header = ["claim", "dissertation", "usar", "difference", "verdict", "runs"];
    let rows = claims.iter().map(|c| {
        vec![c.what.clone(), c.dissertation.clone(), c.ours.clone(), c.difference.clone(), c.verdict.name().into(), c.runs.clone()]
    });
    crate::campaign::csv_bytes(&header, rows)
}

#[cfg(test)]
mod tests;
