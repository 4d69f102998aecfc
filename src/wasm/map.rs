//! A map of sweeps through the binding, for the page's pool of module workers: the fields a
//! map can vary, the plan (every point's parameters and every job), and the answers put back
//! and written as the command line's `map.json` and `map.csv`. Each job runs in a worker as a
//! sweep job (`sweepJob`) on its point's parameters: the core's `run_job`, as the command
//! line's map runs it.
//!
//! Thin: the core (`crate::sweep::{vary, map, map_result}`) reads, checks, derives, assembles
//! and decides.

use super::sweep::{from_js, read_settings, settings};
use super::{hook, to_js, valid_params};
use crate::params::Params;
use crate::sweep::{
    assemble_map, map_warnings, validate_map, vary_candidates, MapGrid, MapJob, MapResult,
    SpeedRow, VaryValue,
};
use serde::{Deserialize, Serialize};
use wasm_bindgen::prelude::*;

/// The fields a map can vary with `params` (the form's tree): `[{path, group, label, unit,
/// kind, allowed, current}]` in form order, a flat's fields once per flat, every field but
/// the speed.
#[wasm_bindgen(js_name = mapVaryFields)]
pub fn map_vary_fields(params: JsValue) -> Result<JsValue, JsError> {
    hook();
    let p: Params = serde_wasm_bindgen::from_value(params)
        .map_err(|e| JsError::new(&format!("parameters do not fit the tree: {e}")))?;
    to_js(&vary_candidates(&p))
}

/// One point of a plan: its values, a description, and the parameters its jobs run with.
#[derive(Serialize)]
struct PlanPoint {
    index: usize,
    values: Vec<VaryValue>,
    /// `path = value unit, …`.
    label: String,
    params: Params,
}

#[derive(Serialize, Deserialize)]
struct Plan {
    /// The varied parameters, speeds and seeds.
    spec: MapGrid,
    limits: crate::sweep::Limits,
    jobs: Vec<MapJob>,
}

/// Checks settings (with a `vary`) and parameters together, as `railvib sweep --vary` does
/// before any run (every point at every speed and seed), and lists the map's jobs: `{spec,
/// limits, jobs: [{index, point, job}], points: [{index, values, label, params}], warnings,
/// derived: [{path, rule}]}`. A job runs in a worker as `sweepJob(points[job.point].params,
/// job.job)`. Fails with every problem of the settings, or every invalid point.
#[wasm_bindgen(js_name = mapPlan)]
pub fn map_plan(params: JsValue, settings_js: JsValue) -> Result<JsValue, JsError> {
    hook();
    let s = settings(settings_js)?;
    let (grid, limits, vary, problems) = read_settings(&s);
    if !problems.is_empty() {
        let list: Vec<String> = problems.iter().map(|p| p.message.clone()).collect();
        return Err(JsError::new(&list.join("; ")));
    }
    let sweep = grid.ok_or_else(|| JsError::new("the sweep settings did not read"))?;
    let vary = vary.ok_or_else(|| JsError::new("a map needs a varied parameter (vary)"))?;
    let map = MapGrid {
        vary: vec![vary],
        speeds_km_per_h: sweep.speeds_km_per_h,
        seeds: sweep.seeds,
    };
    let p = valid_params(params)?;
    validate_map(&p, &map, &limits).map_err(|e| JsError::new(&e.to_string()))?;
    let points = map
        .points()
        .iter()
        .map(|pt| {
            Ok(PlanPoint {
                index: pt.index,
                values: pt.values.clone(),
                label: map.describe(pt),
                params: map
                    .point_params(&p, pt)
                    .map_err(|e| JsError::new(&e.to_string()))?,
            })
        })
        .collect::<Result<Vec<_>, JsError>>()?;
    let paths: Vec<&str> = map.vary.iter().map(|v| v.path.as_str()).collect();
    let derived: Vec<_> = map
        .vary
        .iter()
        .filter_map(|v| crate::sweep::vary::derived_size(&p, &v.path, &paths))
        .collect();
    #[derive(Serialize)]
    struct Out {
        #[serde(flatten)]
        plan: Plan,
        points: Vec<PlanPoint>,
        warnings: Vec<String>,
        derived: Vec<crate::sweep::vary::DerivedSize>,
    }
    let warnings = map_warnings(&p, &map);
    to_js(&Out {
        plan: Plan {
            jobs: map.jobs(),
            spec: map,
            limits,
        },
        points,
        warnings,
        derived,
    })
}

#[derive(Deserialize)]
struct Answer {
    job: MapJob,
    row: SpeedRow,
}

/// Puts the answers of a plan (`[{job, row}]`, in any order; every job exactly once) back per
/// point, decides every point's sweep and writes the documents of `railvib sweep --vary`:
/// `{result, json, csv}`, `result` the core's `MapResult` as a plain object, `json` the text
/// of `map.json` with `run_time_s` and `threads` (the pool's wall time and size), `csv` the
/// text of `map.csv`.
#[wasm_bindgen(js_name = mapAssemble)]
pub fn map_assemble(
    params: JsValue,
    plan: JsValue,
    answers: JsValue,
    run_time_s: f64,
    threads: usize,
) -> Result<JsValue, JsError> {
    hook();
    let p = valid_params(params)?;
    let plan: Plan = from_js(plan, "a map plan")?;
    let answers: Vec<Answer> = from_js(answers, "the map answers")?;
    let rows = assemble_map(
        &plan.spec,
        answers.into_iter().map(|a| (a.job, a.row)).collect(),
    )
    .map_err(|e| JsError::new(&e.to_string()))?;
    let result = MapResult::new(&p, &plan.spec, &plan.limits, rows)
        .map_err(|e| JsError::new(&e.to_string()))?;
    #[derive(Serialize)]
    struct Out<'a> {
        result: &'a MapResult,
        json: String,
        csv: String,
    }
    to_js(&Out {
        result: &result,
        json: result.to_json_document(run_time_s, threads),
        csv: result.to_csv(),
    })
}
