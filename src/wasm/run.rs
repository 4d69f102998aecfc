//! The simulation through the binding: [`run`] calls the core's `simulate` and hands the
//! channels to JS as `Float64Array`s (transferable buffers) beside the summary JSON.

use super::{hook, to_js, valid_params, with_js_progress};
use crate::report::{compare_digests, ReportOptions, RunDigest, RunReport, BODY_CHANNELS};
use crate::solver::{simulate_selected, ChannelSelection};
use js_sys::{Array, Float64Array, Object, Reflect};
use wasm_bindgen::prelude::*;

fn set(obj: &Object, key: &str, value: &JsValue) -> Result<(), JsError> {
    Reflect::set(obj, &JsValue::from_str(key), value)
        .map(|_| ())
        .map_err(|_| JsError::new("cannot build the result object"))
}

/// Runs the simulation of `params` (a parameter tree as the form holds it). `progress` is
/// called with the fraction of simulated time done (0–1), at most about every 1 %; a return
/// value of `false` cancels the run.
///
/// Returns `{time_s: Float64Array, names: [..], units: [..], samples: [Float64Array..],
/// summary, summary_json, digest}`: `summary` the run's report as `summary.json` lays it
/// out (with `run_time_s` in this browser), `summary_json` the text of `summary.json`
/// exactly as `railvib run` writes it, `digest` what [`compare_runs`] needs of the run.
/// Fails with an `Error` carrying the engine's message (invalid parameters, instability, a
/// bad measured profile, cancelled).
#[wasm_bindgen]
pub fn run(params: JsValue, progress: &js_sys::Function) -> Result<JsValue, JsError> {
    hook();
    run_channels(params, &ChannelSelection::All, progress)
}

/// [`run`] sampling and returning only the channels that `channels` selects: comma-separated
/// names or patterns (`*` any characters, `?` one), as `railvib run --channels` takes them,
/// e.g. `"body.*,contact.*"`. `names`, `units` and `samples` then hold those channels alone,
/// in the run's order; `summary`/`summary_json` are `railvib run --channels`'s: the peaks of
/// the selected channels and of every channel tracked at every time step, the ride of the
/// body (its three channels are sampled for it besides the selection). Fails, before the
/// run, with the list of the run's channels when a pattern matches none of them.
#[wasm_bindgen(js_name = runSelected)]
pub fn run_selected(
    params: JsValue,
    channels: &str,
    progress: &js_sys::Function,
) -> Result<JsValue, JsError> {
    hook();
    let selection = ChannelSelection::parse(channels).map_err(|e| JsError::new(&e.to_string()))?;
    run_channels(params, &selection, progress)
}

/// The names of the channels a run of `params` records, in the order of `channels.csv`
/// (what [`run_selected`]'s patterns choose from).
#[wasm_bindgen(js_name = channelNames)]
pub fn channel_names(params: JsValue) -> Result<Vec<String>, JsError> {
    hook();
    let p = valid_params(params)?;
    Ok(crate::solver::channel_names(&p))
}

fn run_channels(
    params: JsValue,
    selection: &ChannelSelection,
    progress: &js_sys::Function,
) -> Result<JsValue, JsError> {
    let p = valid_params(params)?;
    let sampled = selection.clone().with_names(&BODY_CHANNELS);
    let now = || js_sys::Date::now();
    let start = now();
    let result = with_js_progress(progress, |on_progress| {
        simulate_selected(&p, &sampled, on_progress)
    })?;
    let result = result.map_err(|e| JsError::new(&e.to_string()))?;
    let run_time_s = (now() - start) / 1e3;

    let mut report = RunReport::build(&p, &result, &ReportOptions::default());
    report.run_time_s = Some(run_time_s);

    let out = Object::new();
    set(
        &out,
        "time_s",
        &Float64Array::from(&result.time_s[..]).into(),
    )?;
    let names = Array::new();
    let units = Array::new();
    let samples = Array::new();
    for c in result
        .channels
        .iter()
        .filter(|c| selection.matches(&c.name))
    {
        names.push(&JsValue::from_str(&c.name));
        units.push(&JsValue::from_str(c.unit));
        samples.push(&Float64Array::from(&c.samples[..]).into());
    }
    set(&out, "names", &names)?;
    set(&out, "units", &units)?;
    set(&out, "samples", &samples)?;
    set(&out, "summary", &to_js(&report.summary())?)?;
    set(
        &out,
        "summary_json",
        &JsValue::from_str(&report.summary_json()),
    )?;
    set(&out, "digest", &to_js(&report.digest())?)?;
    Ok(out.into())
}

/// Parses a measured rail profile (CSV `x_m,left_m,right_m`) with the core's reader; returns
/// `{x_m, left_m, right_m}` to put at `irregularity.measured`, or fails with the reader's
/// message (line and reason).
#[wasm_bindgen(js_name = parseMeasured)]
pub fn parse_measured(text: &str) -> Result<JsValue, JsError> {
    hook();
    let m = crate::params::parse_measured_csv(text).map_err(|e| JsError::new(&e.to_string()))?;
    to_js(&m)
}

/// `channels.csv` of a run as the page holds it (`time_s`, `names`, `samples` of [`run`]),
/// written by the core's one CSV writer: the same text as `railvib run`'s file.
#[wasm_bindgen(js_name = channelsCsv)]
pub fn channels_csv(
    time_s: &Float64Array,
    names: Array,
    samples: Array,
) -> Result<String, JsError> {
    hook();
    let time = time_s.to_vec();
    let names: Vec<String> = names
        .iter()
        .map(|n| {
            n.as_string()
                .ok_or_else(|| JsError::new("channel names must be strings"))
        })
        .collect::<Result<_, _>>()?;
    let columns: Vec<Vec<f64>> = samples
        .iter()
        .map(|s| {
            s.dyn_into::<Float64Array>()
                .map(|a| a.to_vec())
                .map_err(|_| JsError::new("channel samples must be Float64Arrays"))
        })
        .collect::<Result<_, _>>()?;
    if names.len() != columns.len() {
        return Err(JsError::new(&format!(
            "{} channel names for {} sample arrays",
            names.len(),
            columns.len()
        )));
    }
    let table: Vec<(&str, &[f64])> = names
        .iter()
        .map(String::as_str)
        .zip(columns.iter().map(Vec::as_slice))
        .collect();
    crate::report::channels_csv(&time, &table).map_err(|e| JsError::new(&e.to_string()))
}

/// The ratios B/A of two runs from their `digest`s (of [`run`]): `{channels: {name: {max_abs,
/// rms, crest_factor}}, sperling: {name: ratio}, n_mv_vertical_part: {name: ratio}}`, `null`
/// where the denominator is missing or zero (the core's `analysis::stats::compare`).
#[wasm_bindgen(js_name = compareRuns)]
pub fn compare_runs(a: JsValue, b: JsValue) -> Result<JsValue, JsError> {
    hook();
    let read = |v: JsValue| -> Result<RunDigest, JsError> {
        serde_wasm_bindgen::from_value(v).map_err(|e| JsError::new(&format!("a run digest: {e}")))
    };
    to_js(&compare_digests(&read(a)?, &read(b)?))
}
