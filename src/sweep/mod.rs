//! Speed sweep: how fast may a car with this wheel flat run to the depot?
//!
//! The same parameters are run at a grid of speeds (and optionally several irregularity
//! seeds per speed); each run's report is reduced to one [`SpeedRow`] (peak wheel–rail force
//! of the flat wheel, its dynamic factor, contact loss, peak accelerations, Sperling of the
//! body), and [`decide`] finds the permissible speed against [`Limits`]. Rules, defaults and
//! their sources: `docs/SWEEP.md`.
//!
//! The pieces are separate so that a browser worker pool can drive them: [`SweepGrid::jobs`]
//! lists the runs, [`run_job`] (or [`run_speed`]) evaluates one in a worker (pure, single
//! threaded), [`assemble`] puts the answers back in speed order (merging the seeds of a
//! speed with [`SpeedRow::combine`]), [`SweepResult::new`] decides and serializes (JSON,
//! [`SweepResult::write_csv`]). Natively, [`run_sweep`] does all of it on the crate's job
//! runner.
//!
//! A **map** repeats the sweep for every value of one varied parameter (or every pair of
//! two): [`MapGrid`] (with [`parse_vary`] for `--vary PATH=VALUES`), [`validate_map`],
//! [`run_map`] on the same job runner, [`assemble_map`] for a browser pool, [`MapResult`]
//! (`map.json`, `map.csv`), and the rules in service it is compared with ([`rules`]).
//!
//! - [`grid`]: the speeds and seeds, parsed and checked, and their jobs;
//! - [`limits`]: the limits, their defaults and sources, their text form;
//! - [`row`]: one run reduced to a row, rows of seeds merged;
//! - [`run`]: one job, the checks before any run, the assembly, the native sweep;
//! - [`decision`]: the permissible speed from the rows;
//! - [`result`]: `sweep.json`; [`csv`](mod@csv): `sweep.csv`;
//! - [`reading`]: one run read against the limits (the page's results card);
//! - [`vary`]: what a map varies, read and checked, and the parameters of one point;
//! - [`map`]: the map's grid, points and jobs, its checks, assembly and the native map;
//! - [`map_result`]: `map.json` and `map.csv`;
//! - [`rules`]: the operating rules for wheel flats, with sources, placed on a map's axis;
//! - [`error`]: what can go wrong.

pub mod csv;
pub mod decision;
pub mod error;
pub mod grid;
pub mod limits;
pub mod map;
pub mod map_result;
pub mod reading;
pub mod result;
pub mod row;
pub mod rules;
pub mod run;
pub mod vary;

pub use csv::{csv_header, row_cells, METRIC_COLUMNS};
pub use decision::{check_metrics, decide, Decision, Exceedance, LimitOutcome, RowCheck};
pub use error::SweepError;
pub use grid::{
    parse_seeds, parse_speeds, speed_range, Job, SweepGrid, DEFAULT_SPEEDS, MAX_JOBS, MAX_SEEDS,
    MAX_SPEEDS,
};
pub use limits::{
    format_limit, LimitKind, Limits, DEFAULT_DYNAMIC_FACTOR_LIMIT, DEFAULT_FORCE_LIMIT_N,
    DEFAULT_SPERLING_LIMIT,
};
pub use map::{
    assemble_map, map_warnings, run_map, validate_map, MapEvent, MapGrid, MapJob, MapPoint,
};
pub use map_result::{
    FlatUsed, ForceComparison, MapAxis, MapPointResult, MapResult, RuleComparison,
    MAP_FORMAT_VERSION,
};
pub use reading::{read_run, Reading};
pub use result::{SweepResult, FORMAT_VERSION};
pub use row::{
    evaluated_wheels, row_channels, row_from_report, row_from_result, Metrics, SpeedRow,
};
pub use rules::{BandKind, RuleOnAxis, RuleQuantity, ServiceRule, RULES};
pub use run::{
    assemble, params_at, run_job, run_jobs, run_speed, run_speed_with_progress, run_sweep,
    sweep_warnings, validate_sweep, SweepEvent,
};
pub use vary::{
    params_for_point, parse_vary, vary_candidates, Vary, VaryValue, MAX_VALUES, MAX_VARY,
};
