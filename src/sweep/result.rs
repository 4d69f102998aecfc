//! Everything a sweep produces, as `sweep.json`: the grid, the limits, the decision, the rows
//! and the parameters. `sweep.csv` is written by `super::csv`.

use super::decision::{decide, Decision};
use super::error::SweepError;
use super::grid::SweepGrid;
use super::limits::Limits;
use super::row::SpeedRow;
use super::run::sweep_warnings;
use crate::params::Params;
use serde::{Deserialize, Serialize};

/// Version of the `sweep.json` / `sweep.csv` layout.
pub const FORMAT_VERSION: u32 = 1;

/// Everything a sweep produces: what `sweep.json` holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepResult {
    /// Layout version ([`FORMAT_VERSION`]).
    pub format_version: u32,
    /// Speeds and seeds swept (the grid; `spec` is its key in `sweep.json`).
    pub spec: SweepGrid,
    /// The limits applied.
    pub limits: Limits,
    /// The decision (flattened into the top level of the JSON).
    #[serde(flatten)]
    pub decision: Decision,
    /// One row per speed, in speed order.
    pub rows: Vec<SpeedRow>,
    /// The parameters (the speed and seed of each run override them).
    pub params: Params,
    /// What the reader should know ([`sweep_warnings`]), each once; empty when none.
    #[serde(default)]
    pub warnings: Vec<String>,
}

impl SweepResult {
    /// Decides and bundles. `rows` must be one per speed of `grid`, in its order.
    pub fn new(
        params: &Params,
        grid: &SweepGrid,
        limits: &Limits,
        rows: Vec<SpeedRow>,
    ) -> Result<SweepResult, SweepError> {
        if rows.len() != grid.speeds_km_per_h.len()
            || rows
                .iter()
                .zip(&grid.speeds_km_per_h)
                .any(|(r, s)| r.speed_km_per_h.to_bits() != s.to_bits())
        {
            return Err(SweepError::Rows(
                "rows must be one per swept speed, in speed order".into(),
            ));
        }
        Ok(SweepResult {
            format_version: FORMAT_VERSION,
            spec: grid.clone(),
            limits: *limits,
            decision: decide(&rows, limits),
            rows,
            params: params.clone(),
            warnings: sweep_warnings(params, grid),
        })
    }

    /// The result as pretty JSON.
    pub fn to_json_pretty(&self) -> String {
        serde_json::to_string_pretty(self).expect("a sweep result serializes")
    }

    /// `sweep.json` as the command line writes it: the result with `run_time_s` (wall time
    /// of the whole sweep, s) and `threads` (workers used) added, keys in the order of
    /// `serde_json`'s map (sorted). The browser's worker pool writes the same document.
    pub fn to_json_document(&self, run_time_s: f64, threads: usize) -> String {
        let mut json = serde_json::to_value(self).expect("a sweep result serializes");
        // A measured profile by reference, not copied whole.
        json["params"] = self.params.to_output_value();
        json["run_time_s"] = serde_json::json!(run_time_s);
        json["threads"] = serde_json::json!(threads);
        serde_json::to_string_pretty(&json).expect("a sweep result serializes")
    }
}
