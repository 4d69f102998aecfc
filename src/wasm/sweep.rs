//! The speed sweep through the binding, for the page's pool of module workers.
//!
//! Thin: the core (`crate::sweep`) parses, checks, runs, assembles and decides; these
//! functions convert the JS arguments and answers.
//!
//! - [`sweep_fields`]: the sweep's settings (speeds, seeds, limits) with labels, units,
//!   defaults and sources, for the page to build its form from;
//! - [`sweep_check`]: the problems of a set of settings, each at its own link key;
//! - [`sweep_plan`]: settings and parameters checked together into the list of jobs;
//! - [`sweep_job`]: one job (speed, seed) run with progress, answered as a row (in a worker);
//! - [`sweep_assemble`]: the answers put back in speed order, decided, and written as the
//!   command line's `sweep.json` and `sweep.csv`.
//!
//! Settings are text as the user types it, `{speeds, seeds, limits: {force_limit_n, ...},
//! vary}`: speeds and seeds as for `railvib sweep --speeds/--seeds` (seeds empty: the
//! parameters' seed), each limit a number or `off` (empty is off too), `vary` as for
//! `--vary PATH=VALUES` (empty: a single sweep; a map otherwise, `super::map`).

use super::{hook, to_js, valid_params, with_js_progress};
use crate::sweep::{
    assemble, format_limit, parse_seeds, parse_speeds, parse_vary, run_job, sweep_warnings,
    validate_sweep, Job, LimitKind, Limits, SpeedRow, SweepError, SweepGrid, SweepResult, Vary,
    DEFAULT_SPEEDS, MAX_JOBS,
};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use wasm_bindgen::prelude::*;

/// Prefix of the sweep's keys in the shareable link (`sweep.speeds`, `sweep.force_limit_n`).
const LINK_PREFIX: &str = "sweep.";

/// One setting of the sweep as the page shows it.
#[derive(Serialize)]
pub(super) struct Field {
    /// Key in the link (`sweep.speeds`).
    key: String,
    /// Name in the settings object (`speeds`, or the field of `Limits`).
    name: &'static str,
    label: &'static str,
    unit: &'static str,
    /// The default, as text for the input.
    default: String,
    help: String,
    /// Where the default comes from.
    source: &'static str,
}

/// One limit: the setting plus its kind and numeric default (`null`: off).
#[derive(Serialize)]
struct LimitField {
    #[serde(flatten)]
    field: Field,
    /// `wheel_rail_force`, `dynamic_factor`, `sperling`, `contact_loss_time`.
    kind: &'static str,
    default_value: Option<f64>,
}

#[derive(Serialize)]
struct Fields {
    speeds: Field,
    seeds: Field,
    limits: Vec<LimitField>,
    /// The optional varied parameter of a map (`sweep.vary`, `PATH=VALUES`).
    vary: Field,
    max_jobs: usize,
}

/// The settings of a sweep as text, as the page's inputs hold them.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct Settings {
    speeds: String,
    #[serde(default)]
    seeds: String,
    /// Limit texts by field name of `Limits`; a field left out keeps its default.
    #[serde(default)]
    limits: BTreeMap<String, String>,
    /// `PATH=VALUES` of a map's varied parameter; empty for a single sweep.
    #[serde(default)]
    pub(super) vary: String,
}

/// A problem of one setting.
#[derive(Serialize)]
pub(super) struct Problem {
    /// Link key of the setting (`sweep.speeds`).
    key: String,
    /// The text given.
    value: String,
    /// What is wrong (the core's message).
    pub(super) message: String,
}

fn link_key(name: &str) -> String {
    format!("{LINK_PREFIX}{name}")
}

/// The sweep's settings for the page's form: `{speeds, seeds, limits: [..], max_jobs}`, each
/// setting `{key, name, label, unit, default, help, source}` (a limit adds `kind` and
/// `default_value`, `null` when off). Every default is the core's (`docs/SWEEP.md`).
#[wasm_bindgen(js_name = sweepFields)]
pub fn sweep_fields() -> Result<JsValue, JsError> {
    hook();
    let defaults = Limits::default();
    let fields = Fields {
        speeds: Field {
            key: link_key("speeds"),
            name: "speeds",
            label: "Speeds",
            unit: "km/h",
            default: DEFAULT_SPEEDS.to_string(),
            help: "start:stop:step (both ends included, e.g. 10:160:10), a strictly increasing list (40,60,80) or one speed.".into(),
            source: "A set range: 10 to 160 km/h in steps of 10 km/h, the speeds a passenger car runs at",
        },
        seeds: Field {
            key: link_key("seeds"),
            name: "seeds",
            label: "Irregularity seeds",
            unit: "",
            default: String::new(),
            help: "Empty: one run per speed with the form's seed. A list (1,2,3) or a range (1:5): each speed is run once per seed, the table gives mean and maximum, the limits are checked against the maximum. Only a random irregularity (not none) makes seeds differ.".into(),
            source: "The irregularity seed of the parameters",
        },
        limits: LimitKind::ALL
            .iter()
            .map(|&kind| LimitField {
                field: Field {
                    key: link_key(kind.field()),
                    name: kind.field(),
                    label: kind.label(),
                    unit: kind.unit(),
                    default: format_limit(defaults.get(kind)),
                    help: format!(
                        "{} Holds when the value is at most the limit; `off` (or empty) switches it off.",
                        kind.help()
                    ),
                    source: kind.source(),
                },
                kind: kind.key(),
                default_value: defaults.get(kind),
            })
            .collect(),
        vary: Field {
            key: link_key("vary"),
            name: "vary",
            label: "Vary a parameter (a map)",
            unit: "",
            default: String::new(),
            help: "Optional: pick a field of the form and give its values in the field's own unit, start:stop:step (both ends included) or a list (a,b,c; a choice: a list of its options). The speed sweep then runs at every value and the page draws the permissible speed against it (the depot chart) and a map of each quantity over speed and the value. A varied flat length or depth leads: the other size is derived from it by the flat's shape.".into(),
            source: "railvib sweep --vary PATH=VALUES gives the same map",
        },
        max_jobs: MAX_JOBS,
    };
    to_js(&fields)
}

/// The grid, limits and varied parameter of the settings, and every problem found (each at
/// its key).
pub(super) fn read_settings(
    s: &Settings,
) -> (Option<SweepGrid>, Limits, Option<Vary>, Vec<Problem>) {
    let mut problems = Vec::new();
    let mut problem = |name: &str, value: &str, message: String| {
        problems.push(Problem {
            key: link_key(name),
            value: value.to_string(),
            message,
        })
    };
    let speeds = parse_speeds(&s.speeds)
        .map_err(|e| problem("speeds", &s.speeds, e.to_string()))
        .ok();
    let seeds = if s.seeds.trim().is_empty() {
        Some(Vec::new())
    } else {
        parse_seeds(&s.seeds)
            .map_err(|e| problem("seeds", &s.seeds, e.to_string()))
            .ok()
    };
    let mut grid = None;
    if let (Some(speeds_km_per_h), Some(seeds)) = (speeds, seeds) {
        let candidate = SweepGrid {
            speeds_km_per_h,
            seeds,
        };
        match candidate.validate() {
            Ok(()) => grid = Some(candidate),
            Err(e @ SweepError::Seeds { .. }) => problem("seeds", &s.seeds, e.to_string()),
            Err(e) => problem("speeds", &s.speeds, e.to_string()),
        }
    }
    let mut limits = Limits::default();
    for (name, text) in &s.limits {
        let Some(kind) = LimitKind::ALL.into_iter().find(|k| k.field() == name) else {
            problem(name, text, "not a limit of the sweep".into());
            continue;
        };
        match kind.parse(text) {
            Ok(v) => limits.set(kind, v),
            Err(e) => problem(name, text, e.to_string()),
        }
    }
    let vary = if s.vary.trim().is_empty() {
        None
    } else {
        parse_vary(&s.vary)
            .map_err(|e| problem("vary", &s.vary, e.to_string()))
            .ok()
    };
    (grid, limits, vary, problems)
}

pub(super) fn settings(value: JsValue) -> Result<Settings, JsError> {
    serde_wasm_bindgen::from_value(value).map_err(|e| {
        JsError::new(&format!(
            "sweep settings must be {{speeds, seeds, limits: {{..}}}} of text: {e}"
        ))
    })
}

/// The problems of sweep settings `{speeds, seeds, limits}` (text), without the parameters:
/// `[{key, value, message}]`, each at the link key of its setting; empty when they read.
#[wasm_bindgen(js_name = sweepCheck)]
pub fn sweep_check(settings_js: JsValue) -> Result<JsValue, JsError> {
    hook();
    let (_, _, _, problems) = read_settings(&settings(settings_js)?);
    to_js(&problems)
}

#[derive(Serialize, Deserialize)]
struct Plan {
    /// The speeds and seeds (`spec` for the page).
    #[serde(rename = "spec")]
    grid: SweepGrid,
    limits: Limits,
    jobs: Vec<Job>,
    /// What the page shows before the sweep runs (as `railvib sweep` prints it).
    #[serde(default)]
    warnings: Vec<String>,
}

/// Checks settings and parameters together, as `railvib sweep` does before any run (the
/// parameters at every swept speed and seed), and lists the jobs: `{spec, limits, jobs:
/// [{index, speed_index, speed_km_per_h, seed}], warnings: [text]}`, speed by speed, with the
/// core's warnings (`sweep_warnings`, as the command line prints them). Fails with every
/// problem of the settings, or every parameter violation (each once).
#[wasm_bindgen(js_name = sweepPlan)]
pub fn sweep_plan(params: JsValue, settings_js: JsValue) -> Result<JsValue, JsError> {
    hook();
    let s = settings(settings_js)?;
    if !s.vary.trim().is_empty() {
        return Err(JsError::new(
            "these settings vary a parameter: they make a map (mapPlan), not a single sweep",
        ));
    }
    let (grid, limits, _, problems) = read_settings(&s);
    if !problems.is_empty() {
        let list: Vec<String> = problems.iter().map(|p| p.message.clone()).collect();
        return Err(JsError::new(&list.join("; ")));
    }
    let grid = grid.ok_or_else(|| JsError::new("the sweep settings did not read"))?;
    let p = valid_params(params)?;
    validate_sweep(&p, &grid, &limits).map_err(|e| JsError::new(&e.to_string()))?;
    let jobs = grid.jobs();
    let warnings = sweep_warnings(&p, &grid);
    to_js(&Plan {
        grid,
        limits,
        jobs,
        warnings,
    })
}

pub(super) fn from_js<T: for<'de> Deserialize<'de>>(
    value: JsValue,
    what: &str,
) -> Result<T, JsError> {
    serde_wasm_bindgen::from_value(value).map_err(|e| JsError::new(&format!("{what}: {e}")))
}

/// Runs one job of a plan (`{index, speed_index, speed_km_per_h, seed}`) with `params` (the
/// form's tree) and reduces it to its row (the core's `SpeedRow`, as a plain object).
/// `progress` gets the simulated fraction (0–1) about every 1 %; `false` cancels. Fails with
/// the core's message.
#[wasm_bindgen(js_name = sweepJob)]
pub fn sweep_job(
    params: JsValue,
    job: JsValue,
    progress: &js_sys::Function,
) -> Result<JsValue, JsError> {
    hook();
    let p = valid_params(params)?;
    let job: Job = from_js(job, "a sweep job")?;
    let row = with_js_progress(progress, |on_progress| run_job(&p, &job, on_progress))?;
    to_js(&row.map_err(|e| JsError::new(&e.to_string()))?)
}

#[derive(Deserialize)]
struct Answer {
    job: Job,
    row: SpeedRow,
}

/// Puts the answers of a plan (`[{job, row}]`, in any order; every job exactly once) back in
/// speed order, merges the seeds, decides, and writes the documents of `railvib sweep`:
/// `{result, json, csv}`, where `result` is the core's `SweepResult` as a plain object (the
/// decision at its top level, `rows`), `json` the text of `sweep.json` with `run_time_s` and
/// `threads` (the pool's wall time and size), and `csv` the text of `sweep.csv`.
#[wasm_bindgen(js_name = sweepAssemble)]
pub fn sweep_assemble(
    params: JsValue,
    plan: JsValue,
    answers: JsValue,
    run_time_s: f64,
    threads: usize,
) -> Result<JsValue, JsError> {
    hook();
    let p = valid_params(params)?;
    let plan: Plan = from_js(plan, "a sweep plan")?;
    let answers: Vec<Answer> = from_js(answers, "the sweep answers")?;
    let rows = assemble(
        &plan.grid,
        answers.into_iter().map(|a| (a.job, a.row)).collect(),
    )
    .map_err(|e| JsError::new(&e.to_string()))?;
    let result = SweepResult::new(&p, &plan.grid, &plan.limits, rows)
        .map_err(|e| JsError::new(&e.to_string()))?;
    #[derive(Serialize)]
    struct Out<'a> {
        result: &'a SweepResult,
        json: String,
        csv: String,
    }
    to_js(&Out {
        result: &result,
        json: result.to_json_document(run_time_s, threads),
        csv: result.to_csv(),
    })
}
