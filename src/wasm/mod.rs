//! Browser bindings (wasm32 only): the one place that uses wasm-bindgen, js-sys, web-sys and
//! plotters-canvas.
//!
//! Thin by design: every function converts its JS arguments, calls the core and converts the
//! answer back, returning `Result<_, JsError>` so that failures reach JS as `Error` objects
//! with the core's message. No physics lives here.
//!
//! - [`specs`], [`defaults`], [`validate`]: the parameter tree for the form; [`set_param_text`]
//!   and [`reset_param`] for the link; [`palette`], [`wheels`], [`max_flats`]: what the page
//!   would otherwise type again;
//! - [`presets`], [`preset`], [`scenario`], [`compare_labels`], [`to_display`],
//!   [`from_display`], [`explain_violations`], [`read_param_file`], [`stable_time_step`],
//!   [`display_units`]: presets, words for a run and for two, display units, messages by label
//!   and parameter files, all the core's;
//! - [`run`]: a run with its report, `channelsCsv` and `compareRuns` for its downloads and B/A;
//! - [`store`]: a run kept in the worker that computed it, answering envelopes, read-outs,
//!   spectra and the full CSV (what the page uses);
//! - [`sweep`]: the speed sweep for the page's pool of workers (plan, one job, assemble);
//!   [`sweep_chart`]: its charts against speed; [`map`]: a map of sweeps (the fields it can
//!   vary, its plan, its assembly), [`map_chart`]: the depot chart and the heat maps;
//! - [`chart`]: charts drawn with plotters on a `<canvas>` (main thread only: plotters measures
//!   text through `window.document`, which a worker lacks); [`series`] time histories,
//!   [`spectrum_chart`] spectra on log axes with the ride weightings;
//! - [`study`]: the paper's study, one case at a time, its report, tables and figures.

pub mod chart;
mod input;
pub mod map;
pub mod map_chart;
pub mod run;
pub mod series;
pub mod spectrum_chart;
pub mod store;
pub mod study;
pub mod sweep;
pub mod sweep_chart;

pub use run::run;

use crate::params::display::{from_display_text, to_display_text};
use crate::params::{ParamError, Params, Violation, Wheel, MAX_FLATS, PRESETS};
use serde::Serialize;
use wasm_bindgen::prelude::*;

/// Installs the panic hook once, so that a panic that escapes (a bug) is logged to the console
/// with its message instead of an opaque `unreachable` trap.
pub(crate) fn hook() {
    console_error_panic_hook::set_once();
}

/// Converts a Rust value to a plain JS value (objects, arrays, numbers, strings, `null`).
pub(crate) fn to_js<T: Serialize + ?Sized>(value: &T) -> Result<JsValue, JsError> {
    value
        .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| JsError::new(&format!("cannot convert to a JS value: {e}")))
}

/// Runs `work` with a progress callback that forwards the simulated fraction (0–1) to the JS
/// function `progress`, at most once per 1 % and always at the end; `progress` returning
/// `false` cancels the work. A `progress` that throws stops the work and is the error.
pub(crate) fn with_js_progress<T>(
    progress: &js_sys::Function,
    work: impl FnOnce(&mut dyn FnMut(f64) -> bool) -> T,
) -> Result<T, JsError> {
    let mut last = -1.0;
    let mut callback_error: Option<String> = None;
    let out = work(&mut |fraction| {
        if fraction - last < 0.01 && fraction < 1.0 {
            return true;
        }
        last = fraction;
        match progress.call1(&JsValue::NULL, &JsValue::from_f64(fraction)) {
            Ok(v) => v.as_bool() != Some(false),
            Err(e) => {
                callback_error = Some(format!("the progress callback failed: {e:?}"));
                false
            }
        }
    });
    match callback_error {
        Some(e) => Err(JsError::new(&e)),
        None => Ok(out),
    }
}

/// Installs the panic hook. Every other export also does this; calling it first is harmless.
#[wasm_bindgen(js_name = initPanicHook)]
pub fn init_panic_hook() {
    hook();
}

/// The version of the railvib crate this module was built from.
#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}

/// The specification of every parameter field, in form order: an array of
/// `{path, group, label, unit, kind, default, min, max, options, help, source}`.
#[wasm_bindgen]
pub fn specs() -> Result<JsValue, JsError> {
    hook();
    to_js(&Params::specs())
}

/// The Sperling classes of the paper's Table 2 as `[{lo, hi, label}]`, ascending; the last
/// class has `hi = null` (open-ended).
#[wasm_bindgen(js_name = sperlingBands)]
pub fn sperling_bands() -> Result<JsValue, JsError> {
    hook();
    let bands: Vec<serde_json::Value> = railvib_bands();
    to_js(&bands)
}

fn railvib_bands() -> Vec<serde_json::Value> {
    crate::analysis::SperlingRating::bands()
        .into_iter()
        .map(|(lo, hi, label)| {
            serde_json::json!({"lo": lo, "hi": if hi.is_finite() { Some(hi) } else { None }, "label": label})
        })
        .collect()
}

/// The curve colours of the charts (`#rrggbb`, the core's one palette), in the order charts
/// hand them out.
#[wasm_bindgen]
pub fn palette() -> Vec<String> {
    crate::palette::CURVES.iter().map(|c| c.hex()).collect()
}

/// The eight wheels, `[{index, label, wheelset, side}]` by index (`w1_left` …).
#[wasm_bindgen]
pub fn wheels() -> Result<JsValue, JsError> {
    hook();
    let list: Vec<serde_json::Value> = Wheel::ALL
        .iter()
        .map(|w| {
            serde_json::json!({"index": w.index(), "label": w.label(), "wheelset": w.wheelset(), "side": w.side()})
        })
        .collect();
    to_js(&list)
}

/// The largest number of wheel flats a parameter tree may hold.
#[wasm_bindgen(js_name = maxFlats)]
pub fn max_flats() -> usize {
    MAX_FLATS
}

/// `params` (a tree of valid types, e.g. the defaults) with the field at `path` set from the
/// text of a link (`Params::set_text`: read by the field's spec, checked against its range).
/// Fails with the short reason alone (`not a number`, `below 1000`, `not a parameter`, …).
#[wasm_bindgen(js_name = setParamText)]
pub fn set_param_text(params: JsValue, path: &str, text: &str) -> Result<JsValue, JsError> {
    hook();
    let mut p = typed_params(params)?;
    p.set_text(path, text).map_err(|e| match e {
        ParamError::Set { reason, .. } => JsError::new(&reason),
        other => JsError::new(&other.to_string()),
    })?;
    to_js(&p)
}

/// `params` with the default put back at `path` (`Params::reset_path`), after the core
/// refused the value there.
#[wasm_bindgen(js_name = resetParam)]
pub fn reset_param(params: JsValue, path: &str) -> Result<JsValue, JsError> {
    hook();
    let mut p = typed_params(params)?;
    p.reset_path(path)
        .map_err(|e| JsError::new(&e.to_string()))?;
    to_js(&p)
}

fn typed_params(params: JsValue) -> Result<Params, JsError> {
    serde_wasm_bindgen::from_value(params)
        .map_err(|e| JsError::new(&format!("parameters do not fit the tree: {e}")))
}

/// The default parameter tree (Table 1 of the paper) as a plain JS object.
#[wasm_bindgen]
pub fn defaults() -> Result<JsValue, JsError> {
    hook();
    to_js(&Params::default())
}

/// Every violated constraint of a parameter tree given as a JS object (as the form holds it:
/// numbers, `null` or `NaN` for an empty or unreadable number, strings for choices), as an
/// array of `{path, value, constraint}` — empty when the parameters are valid.
///
/// Fails with an `Error` when the value is not a parameter tree at all (not an object, a
/// field name that does not exist, a list where a group belongs).
#[wasm_bindgen]
pub fn validate(params: JsValue) -> Result<JsValue, JsError> {
    hook();
    let read = input::read(params)?;
    // With the fields valid, the time step against the stability limit of this track and car
    // (the core's preflight: milliseconds), so that it is marked at its field before Run.
    let violations: Vec<Violation> = if read.violations.is_empty() {
        crate::solver::preflight(&read.params)
    } else {
        read.violations
    };
    to_js(&violations)
}

/// Parses a parameter tree given as a JS object and requires it to be valid: the form of
/// the parameters that the drawing and (later) the run functions take.
pub(crate) fn valid_params(params: JsValue) -> Result<Params, JsError> {
    let read = input::read(params)?;
    if read.violations.is_empty() {
        Ok(read.params)
    } else {
        let list: Vec<String> = read.violations.iter().map(|v| v.to_string()).collect();
        Err(JsError::new(&format!(
            "{} invalid parameter(s): {}",
            list.len(),
            list.join("; ")
        )))
    }
}

/// The presets of the parameters (`params::PRESETS`), in list order: `[{name, label,
/// description}]`.
#[wasm_bindgen]
pub fn presets() -> Result<JsValue, JsError> {
    hook();
    to_js(&PRESETS)
}

/// The parameter tree of preset `name` (`Params::preset`); fails with the list of names.
#[wasm_bindgen]
pub fn preset(name: &str) -> Result<JsValue, JsError> {
    hook();
    let p = Params::preset(name).map_err(|e| JsError::new(&e.to_string()))?;
    to_js(&p)
}

/// A parameter tree in a few words, `{text, slug}` (`Params::scenario`): for chart titles and
/// file names.
#[wasm_bindgen]
pub fn scenario(params: JsValue) -> Result<JsValue, JsError> {
    hook();
    to_js(&typed_params(params)?.scenario())
}

/// What differs between two parameter trees, `{a, b, text, fields}`
/// (`params::scenario::compare_labels`): `A: 80 km/h, 1 mm · B: 120 km/h, 2 mm`.
#[wasm_bindgen(js_name = compareLabels)]
pub fn compare_labels(a: JsValue, b: JsValue) -> Result<JsValue, JsError> {
    hook();
    to_js(&crate::params::scenario::compare_labels(
        &typed_params(a)?,
        &typed_params(b)?,
    ))
}

/// An SI value as text in a display unit 10^`exponent` times smaller (a spec's
/// `display_exponent`): the decimal point moved, exact.
#[wasm_bindgen(js_name = toDisplay)]
pub fn to_display(si: f64, exponent: i32) -> String {
    to_display_text(si, exponent)
}

/// The SI value of a text typed in a display unit 10^`exponent` times smaller; `undefined`
/// when the text is not a finite number.
#[wasm_bindgen(js_name = fromDisplay)]
pub fn from_display(text: &str, exponent: i32) -> Option<f64> {
    from_display_text(text, exponent)
}

/// Violations (of [`validate`]) told with the field's label and in its display unit:
/// `[{path, label, value, constraint, suggestion?}]` (`Params::explain`).
#[wasm_bindgen(js_name = explainViolations)]
pub fn explain_violations(violations: JsValue) -> Result<JsValue, JsError> {
    hook();
    let list: Vec<ViolationIn> = serde_wasm_bindgen::from_value(violations)
        .map_err(|e| JsError::new(&format!("violations: {e}")))?;
    let explained: Vec<_> = list
        .into_iter()
        .map(|v| {
            Params::explain(&Violation {
                path: v.path,
                value: v.value,
                constraint: v.constraint,
                suggestion: v.suggestion,
            })
        })
        .collect();
    to_js(&explained)
}

#[derive(serde::Deserialize)]
struct ViolationIn {
    path: String,
    value: String,
    constraint: String,
    #[serde(default)]
    suggestion: Option<f64>,
}

/// Reads a parameter file's text (`Params::from_parameter_file`: the tree of `railvib
/// defaults`, or a `summary.json`): `{params, kind}`; fails with the reason.
#[wasm_bindgen(js_name = readParamFile)]
pub fn read_param_file(text: &str) -> Result<JsValue, JsError> {
    hook();
    let (p, kind) = Params::from_parameter_file(text).map_err(|e| JsError::new(&e.to_string()))?;
    to_js(&serde_json::json!({"params": p, "kind": kind}))
}

/// The largest stable time step (s) for the track and car of `params`
/// (`solver::stable_time_step`); `undefined` when the parameters are invalid.
#[wasm_bindgen(js_name = stableTimeStep)]
pub fn stable_time_step(params: JsValue) -> Option<f64> {
    hook();
    let read = input::read(params).ok()?;
    if !read.violations.is_empty() {
        return None;
    }
    crate::solver::stable_time_step(&read.params)
}

/// The units shown otherwise than recorded: `[{unit, display_unit, display_exponent,
/// display_factor}]` (`report::units`: N as kN, m as mm).
#[wasm_bindgen(js_name = displayUnits)]
pub fn display_units() -> Result<JsValue, JsError> {
    hook();
    to_js(&crate::report::units::display_units())
}
