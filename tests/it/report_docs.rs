//! The committed report cannot contradict itself or docs/results.md: results.md's claim
//! table is the report's, row for row; every scene's claims.csv has the report's verdicts
//! and runs; the report opens with the tally of its own rows; and every scene with claims
//! has a current ablation with an interval for every variant.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

fn docs() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("docs")
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The rows of the claims table of docs/report/report.md.
fn report_rows() -> Vec<String> {
    let report = read(&docs().join("report/report.md"));
    let (_, table) = report.split_once("## Beside the dissertation").expect("the report has its claims");
    let rows: Vec<String> =
        table.lines().skip_while(|l| !l.starts_with("| scene |")).take_while(|l| l.starts_with('|')).map(String::from).collect();
    assert!(rows.len() > 2, "a claims table");
    rows
}

/// A markdown row's cells.
fn cells(row: &str) -> Vec<&str> {
    row.trim().trim_matches('|').split(" | ").map(str::trim).collect()
}

#[test]
fn results_md_copies_the_reports_claim_table_row_for_row() {
    let results = read(&docs().join("results.md"));
    let (_, rest) = results.split_once("<!-- claims: begin").expect("results.md marks its claims table (scripts/sync-results)");
    let (block, _) = rest.split_once("<!-- claims: end -->").expect("the table's end");
    let ours: Vec<String> = block.lines().filter(|l| l.starts_with('|')).map(String::from).collect();
    let theirs = report_rows();
    for (i, (a, b)) in ours.iter().zip(&theirs).enumerate() {
        assert_eq!(a, b, "row {i} of results.md's claims differs from the report's: run scripts/sync-results");
    }
    assert_eq!(ours.len(), theirs.len(), "results.md's claims table has another number of rows than the report's");
    let tally = read(&docs().join("report/report.md")).lines().next().unwrap().to_string();
    assert!(block.contains(&tally), "results.md states the report's tally ({tally})");
}

#[test]
fn the_report_opens_with_the_tally_of_its_rows_and_each_claims_csv_agrees() {
    let rows = report_rows();
    let mut by_scene: BTreeMap<String, Vec<Vec<String>>> = BTreeMap::new();
    let mut count: BTreeMap<&str, usize> = BTreeMap::new();
    for row in &rows[2..] {
        let c = cells(row);
        assert_eq!(c.len(), 6, "{row}");
        let verdict = match c[5] {
            "reproduced" => "reproduced",
            "partly" => "partly",
            "not" => "not",
            "sanity check" | "sanity check failed" => "sanity checks",
            other => panic!("{row}: no verdict '{other}'"),
        };
        *count.entry(verdict).or_default() += 1;
        by_scene.entry(c[0].to_string()).or_default().push(c.iter().map(|s| s.to_string()).collect());
    }
    let n = |k| count.get(k).copied().unwrap_or(0);
    let tally = format!(
        "claims: {} — {} reproduced, {} partly, {} not, {} sanity checks",
        rows.len() - 2,
        n("reproduced"),
        n("partly"),
        n("not"),
        n("sanity checks")
    );
    let first = read(&docs().join("report/report.md")).lines().next().unwrap().to_string();
    assert!(first.starts_with(&tally), "the report opens with '{first}', its rows give '{tally}'");
    for (scene, rows) in &by_scene {
        let path = docs().join("report").join(scene).join("claims.csv");
        let mut csv = csv::Reader::from_path(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let headers = csv.headers().unwrap().clone();
        assert_eq!(headers.iter().collect::<Vec<_>>(), ["claim", "dissertation", "usar", "difference", "verdict", "runs"]);
        let records: Vec<csv::StringRecord> = csv.records().map(Result::unwrap).collect();
        assert_eq!(records.len(), rows.len(), "{scene}: claims.csv against the report's rows");
        for (r, row) in records.iter().zip(rows) {
            assert_eq!((&r[0], &r[2], &r[4]), (row[1].as_str(), row[3].as_str(), row[5].as_str()), "{scene}");
        }
    }
}

#[test]
fn every_scene_with_claims_has_an_ablation_with_an_interval_for_every_variant() {
    let rows = report_rows();
    let scenes: std::collections::BTreeSet<String> = rows[2..].iter().map(|r| cells(r)[0].to_string()).collect();
    let report = read(&docs().join("report/report.md"));
    // The report names scenes not ablated at its code (src/cli/campaign.rs): the committed
    // one has none.
    let unablated = report.lines().find(|l| l.starts_with("Not ablated at this code: "));
    assert_eq!(unablated, None, "every scene with claims is ablated at this code");
    for scene in &scenes {
        let path = docs().join("report").join(scene).join("ablation/ablation.md");
        let md = read(&path);
        let (_, steps) = md.split_once("## Steps to the stop, per team").unwrap_or_else(|| panic!("{scene}: no steps table"));
        let variants: Vec<&str> = steps
            .lines()
            .filter(|l| l.starts_with("| ") && !l.starts_with("| ---") && !l.starts_with("| readings") && !l.starts_with("| defaults"))
            .collect();
        for v in &variants {
            assert!(v.contains("95 % CI") || v.contains("the same runs"), "{scene}: a variant without its interval: {v}");
        }
        assert!(md.contains("## The scale, held against the full scene"), "{scene}: its scale is not held against the full scene");
    }
}
