//! The paper's study through the binding: thin wrappers over `crate::study` for the page's
//! Validation view (`www/validation.js`). The page runs one case per worker with
//! [`run_study_case`] (and the checks with [`study_checks`]), assembles the report on the main
//! thread with [`assemble_study`] and shows it with [`study_tables`] and [`study_figures`] —
//! the same report, tables and figures the command line and `docs/VALIDATION.md` use.

use super::{hook, to_js, with_js_progress};
use crate::study::{
    self, figures, render, CaseResult, Check, StudyCase, StudyJob, StudyOptions, StudyReport,
};
use js_sys::{Array, Float64Array, Object, Reflect};
use wasm_bindgen::prelude::*;

fn set(obj: &Object, key: &str, value: &JsValue) -> Result<(), JsError> {
    Reflect::set(obj, &JsValue::from_str(key), value)
        .map(|_| ())
        .map_err(|_| JsError::new("cannot build the result object"))
}

fn from_js<T: serde::de::DeserializeOwned>(value: JsValue, what: &str) -> Result<T, JsError> {
    serde_wasm_bindgen::from_value(value).map_err(|e| JsError::new(&format!("{what}: {e}")))
}

fn options_of(options: JsValue) -> Result<StudyOptions, JsError> {
    from_js(options, "study options")
}

fn case_of(id: &str) -> Result<StudyCase, JsError> {
    StudyCase::from_id(id).ok_or_else(|| {
        let known: Vec<&str> = StudyCase::ALL.iter().map(|c| c.id()).collect();
        JsError::new(&format!("no study case \"{id}\" ({})", known.join(", ")))
    })
}

/// The study's options: the full study of the paper (10 s runs), or with `shortened` the
/// browser's and the tests' shortened study (`StudyOptions::shortened`).
#[wasm_bindgen(js_name = studyOptions)]
pub fn study_options(shortened: bool) -> Result<JsValue, JsError> {
    hook();
    to_js(&if shortened {
        StudyOptions::shortened()
    } else {
        StudyOptions::default()
    })
}

/// The cases a study with `options` runs, in report order: `[{id, label, cost, kind}]`,
/// `cost` the relative run time (for overall progress), `kind` always `case`.
#[wasm_bindgen(js_name = studyCases)]
pub fn study_cases(options: JsValue) -> Result<JsValue, JsError> {
    hook();
    let o = options_of(options)?;
    let cases: Vec<StudyJob> = o.cases().into_iter().map(StudyJob::Case).collect();
    jobs_to_js(&cases)
}

/// `[{id, label, cost, kind}]` of jobs.
fn jobs_to_js(jobs: &[StudyJob]) -> Result<JsValue, JsError> {
    let list: Vec<serde_json::Value> = jobs
        .iter()
        .map(|j| {
            let kind = match j {
                StudyJob::Case(_) => "case",
                StudyJob::Checks => "checks",
            };
            serde_json::json!({"id": j.id(), "label": j.label(), "cost": j.cost(), "kind": kind})
        })
        .collect();
    to_js(&list)
}

/// Every job of a study with `options`, as the page's pool runs them: `[{id, label, cost,
/// kind}]`, the cases in report order (`kind` `case`) and the analytical checks (`kind`
/// `checks`, [`run_study_case`] and [`study_checks`] answer them); `cost` is the job's
/// relative run time, the weight of its progress.
#[wasm_bindgen(js_name = studyJobs)]
pub fn study_jobs(options: JsValue) -> Result<JsValue, JsError> {
    hook();
    jobs_to_js(&options_of(options)?.jobs())
}

/// Runs one case of the study (`id` as in [`study_cases`]). `progress` is called with the
/// simulated fraction (0–1), about every 1 %; returning `false` cancels.
///
/// Returns `{result, time_s: Float64Array, names: [..], samples: [Float64Array..]}`: `result`
/// the core's case result (what the tables need), the channels those the figures draw for the
/// case (`study::figures::channels`), in SI units.
#[wasm_bindgen(js_name = runStudyCase)]
pub fn run_study_case(
    id: &str,
    options: JsValue,
    progress: &js_sys::Function,
) -> Result<JsValue, JsError> {
    hook();
    let case = case_of(id)?;
    let o = options_of(options)?;
    let outcome = with_js_progress(progress, |on_progress| {
        study::simulate_case(case, &o, on_progress)
    })?;
    let (result, run) = outcome.map_err(|e| JsError::new(&e.to_string()))?;
    let out = Object::new();
    set(&out, "result", &to_js(&result)?)?;
    set(&out, "time_s", &Float64Array::from(&run.time_s[..]).into())?;
    let names = Array::new();
    let samples = Array::new();
    for name in figures::channels(case, &o) {
        let c = run
            .channel(&name)
            .ok_or_else(|| JsError::new(&format!("the run has no channel {name}")))?;
        names.push(&JsValue::from_str(&name));
        samples.push(&Float64Array::from(&c.samples[..]).into());
    }
    set(&out, "names", &names)?;
    set(&out, "samples", &samples)?;
    Ok(out.into())
}

/// The analytical checks (`study::analytical_checks`): `[{id, group, case, expected, railvib,
/// error, tolerance, passes, unit, source, test}]`.
#[wasm_bindgen(js_name = studyChecks)]
pub fn study_checks() -> Result<JsValue, JsError> {
    hook();
    let checks = study::analytical_checks().map_err(|e| JsError::new(&e.to_string()))?;
    to_js(&checks)
}

/// The report of the study (`study::assemble`) from the case results (`result` of
/// [`run_study_case`], any order) and the checks of [`study_checks`]; `wall_time_s` is the
/// study's time in this browser, if measured. The same JSON as the command line's
/// `study.json`.
#[wasm_bindgen(js_name = assembleStudy)]
pub fn assemble_study(
    options: JsValue,
    results: JsValue,
    checks: JsValue,
    wall_time_s: Option<f64>,
) -> Result<JsValue, JsError> {
    hook();
    let o = options_of(options)?;
    let results: Vec<CaseResult> = from_js(results, "case results")?;
    let checks: Vec<Check> = from_js(checks, "checks")?;
    let mut report =
        study::assemble(&o, &results, checks).map_err(|e| JsError::new(&e.to_string()))?;
    report.wall_time_s = wall_time_s;
    to_js(&report)
}

/// The tables of a report (`study::render::tables`): `{intro, study: [table], footer,
/// checks: table}`, a table `{id, caption, columns, rows: [{key, cells}]}`, a cell a list of
/// spans `{kind: text|code|strong|break, text}`. The page renders them as HTML; the command
/// line renders the same model as the Markdown of `docs/VALIDATION.md`.
#[wasm_bindgen(js_name = studyTables)]
pub fn study_tables(report: JsValue) -> Result<JsValue, JsError> {
    hook();
    let r: StudyReport = from_js(report, "study report")?;
    to_js(&render::tables(&r))
}

/// The figures of a study run with `options` (`study::figures::figures`), in the style of the
/// paper's Figs. 5–11: `[{id, paper, title, caption, panels: [{id, letter, title, y_label, t0,
/// t1, shifted, sperling, curves: [{case, channel, sperling, label, colour, scale}]}]}]`.
#[wasm_bindgen(js_name = studyFigures)]
pub fn study_figures(options: JsValue) -> Result<JsValue, JsError> {
    hook();
    to_js(&figures::figures(&options_of(options)?))
}
