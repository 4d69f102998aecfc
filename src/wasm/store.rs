//! A run kept where it was computed, in the worker's wasm memory: [`run_stored`] simulates
//! and returns a [`StoredRun`], which answers what the page draws and downloads without the
//! channels ever crossing to the page whole.
//!
//! - [`StoredRun::info`]: the report (`summary.json` as an object and as text), the digest for
//!   B/A, the reading against the sweep's limits (the results card), the channels' names and
//!   units (recorded and shown);
//! - [`StoredRun::envelope`]: the channels a chart shows, over its time window, reduced in
//!   Rust to the min and max of each pixel column and scaled to the unit shown (kN, mm);
//! - [`StoredRun::values_at`]: the samples nearest a time (a cursor's read-out);
//! - [`StoredRun::spectrum`]: the amplitude spectrum or the Welch PSD of one channel over a
//!   time window, reduced to a logarithmic frequency axis;
//! - [`StoredRun::channels_csv`], [`StoredRun::units_csv`]: the full `channels.csv` (the
//!   core's writer, every sample exact) and its sidecar `channels.units.csv`.
//!
//! A 120 s run at 5 kHz holds some 600 000 samples of 68 channels (330 MB); the page's own
//! memory holds only what it draws.

use super::{hook, to_js, valid_params, with_js_progress};
use crate::analysis::envelope::{envelope, log_envelope, nearest};
use crate::analysis::spectrum::{segment_count, segment_step, window_samples};
use crate::analysis::{amplitude_spectrum, welch_psd, WelchOptions, Window};
use crate::report::units::{display_unit, run_units_csv, DisplayUnit};
use crate::report::{ReportOptions, RunReport};
use crate::results::RunResult;
use crate::solver::simulate;
use crate::sweep::{read_run, Limits};
use js_sys::{Array, Float64Array, Object, Reflect};
use serde::Deserialize;
use wasm_bindgen::prelude::*;

fn set(obj: &Object, key: &str, value: &JsValue) -> Result<(), JsError> {
    Reflect::set(obj, &JsValue::from_str(key), value)
        .map(|_| ())
        .map_err(|_| JsError::new("cannot build the result object"))
}

/// A run and its report, held in the memory of the worker that computed it.
#[wasm_bindgen]
pub struct StoredRun {
    result: RunResult,
    report: RunReport,
    engine_time_s: f64,
}

/// Runs the simulation of `params` (a parameter tree as the form holds it) and keeps it:
/// `progress` as for [`super::run`]. Fails with the engine's message.
#[wasm_bindgen(js_name = runStored)]
pub fn run_stored(params: JsValue, progress: &js_sys::Function) -> Result<StoredRun, JsError> {
    hook();
    let p = valid_params(params)?;
    let start = js_sys::Date::now();
    let result = with_js_progress(progress, |on_progress| simulate(&p, on_progress))?
        .map_err(|e| JsError::new(&e.to_string()))?;
    let engine_time_s = (js_sys::Date::now() - start) / 1e3;
    let mut report = RunReport::build(&p, &result, &ReportOptions::default());
    report.run_time_s = Some(engine_time_s);
    Ok(StoredRun {
        result,
        report,
        engine_time_s,
    })
}

/// What [`StoredRun::spectrum`] is asked for.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SpectrumRequest {
    /// `amplitude` (one-sided, Hann, amplitude-corrected) or `psd` (Welch, Hann, 50 %).
    kind: String,
    /// Time window (s).
    t0: f64,
    t1: f64,
    /// Welch segment (s); default the smaller of 5 s and half the window.
    #[serde(default)]
    segment_s: Option<f64>,
    /// Pixel columns of the chart.
    columns: usize,
}

impl StoredRun {
    fn channel(&self, name: &str) -> Result<(usize, DisplayUnit), JsError> {
        let i = self
            .result
            .channel_index(name)
            .ok_or_else(|| JsError::new(&format!("the run has no channel `{name}`")))?;
        Ok((i, display_unit(self.result.channels[i].unit)))
    }

    fn names(names: &Array) -> Result<Vec<String>, JsError> {
        names
            .iter()
            .map(|n| {
                n.as_string()
                    .ok_or_else(|| JsError::new("channel names must be strings"))
            })
            .collect()
    }
}

#[wasm_bindgen]
impl StoredRun {
    /// `{summary, summary_json, digest, reading, names, units, display_units, duration_s,
    /// samples, engine_time_s, params}`: `summary` the report as `summary.json` lays it out,
    /// `summary_json` its text exactly as `railvib run` writes it, `digest` what `compareRuns`
    /// needs, `reading` the run against the sweep's limits (`sweep::read_run`: the results
    /// card, `null` with `reading_error` when it cannot be read), `units` the recorded SI
    /// unit and `display_units` the unit shown of each channel.
    pub fn info(&self) -> Result<JsValue, JsError> {
        hook();
        let out = Object::new();
        set(&out, "summary", &to_js(&self.report.summary())?)?;
        set(
            &out,
            "summary_json",
            &JsValue::from_str(&self.report.summary_json()),
        )?;
        set(&out, "digest", &to_js(&self.report.digest())?)?;
        match read_run(&self.report, &Limits::default()) {
            Ok(r) => set(&out, "reading", &to_js(&r)?)?,
            Err(e) => {
                set(&out, "reading", &JsValue::NULL)?;
                set(&out, "reading_error", &JsValue::from_str(&e.to_string()))?;
            }
        }
        let names: Vec<&str> = self
            .result
            .channels
            .iter()
            .map(|c| c.name.as_str())
            .collect();
        let units: Vec<&str> = self.result.channels.iter().map(|c| c.unit).collect();
        let shown: Vec<DisplayUnit> = units.iter().map(|u| display_unit(u)).collect();
        set(&out, "names", &to_js(&names)?)?;
        set(&out, "units", &to_js(&units)?)?;
        set(&out, "display_units", &to_js(&shown)?)?;
        set(
            &out,
            "duration_s",
            &JsValue::from_f64(self.result.duration_s()),
        )?;
        set(
            &out,
            "samples",
            &JsValue::from_f64(self.result.time_s.len() as f64),
        )?;
        set(
            &out,
            "engine_time_s",
            &JsValue::from_f64(self.engine_time_s),
        )?;
        set(&out, "params", &to_js(&self.report.params)?)?;
        Ok(out.into())
    }

    /// The channels `names` over [t0, t1] for a chart `columns` pixels wide: `[{name, unit,
    /// x, y}]`, `x` (s) and `y` (in the unit shown) as `Float64Array`s of the min and max of
    /// each pixel column (`analysis::envelope`), at most about 2·`columns` points each.
    pub fn envelope(
        &self,
        names: Array,
        t0: f64,
        t1: f64,
        columns: usize,
    ) -> Result<Array, JsError> {
        hook();
        if !(t0.is_finite() && t1.is_finite() && t1 > t0) {
            return Err(JsError::new("the time window must have t1 > t0"));
        }
        let out = Array::new();
        for name in Self::names(&names)? {
            let (i, shown) = self.channel(&name)?;
            let pts = envelope(
                &self.result.time_s,
                &self.result.channels[i].samples,
                t0,
                t1,
                columns,
            );
            let x: Vec<f64> = pts.iter().map(|p| p.0).collect();
            let y: Vec<f64> = pts.iter().map(|p| p.1 * shown.display_factor).collect();
            let o = Object::new();
            set(&o, "name", &JsValue::from_str(&name))?;
            set(&o, "unit", &JsValue::from_str(shown.display_unit))?;
            set(&o, "x", &Float64Array::from(&x[..]).into())?;
            set(&o, "y", &Float64Array::from(&y[..]).into())?;
            out.push(&o);
        }
        Ok(out)
    }

    /// The samples of `names` nearest time `t`: `{time_s, values}`, the values in the units
    /// shown (in the order of `names`).
    #[wasm_bindgen(js_name = valuesAt)]
    pub fn values_at(&self, names: Array, t: f64) -> Result<JsValue, JsError> {
        hook();
        let Some(k) = nearest(&self.result.time_s, t) else {
            return to_js(&serde_json::json!({"time_s": null, "values": []}));
        };
        let mut values = Vec::new();
        for name in Self::names(&names)? {
            let (i, shown) = self.channel(&name)?;
            values.push(self.result.channels[i].samples[k] * shown.display_factor);
        }
        to_js(&serde_json::json!({"time_s": self.result.time_s[k], "values": values}))
    }

    /// The spectrum of channel `name`: `request` `{kind: "amplitude" | "psd", t0, t1,
    /// segment_s?, columns}`. Returns `{frequency_hz, values (Float64Arrays, f > 0, reduced
    /// to `columns` logarithmic columns), unit, kind, resolution_hz, segment_s, segments,
    /// samples, t0, t1}`: amplitudes in the unit shown, a PSD in its square per Hz.
    pub fn spectrum(&self, name: &str, request: JsValue) -> Result<JsValue, JsError> {
        hook();
        let q: SpectrumRequest = serde_wasm_bindgen::from_value(request)
            .map_err(|e| JsError::new(&format!("a spectrum request: {e}")))?;
        let (i, shown) = self.channel(name)?;
        let t = &self.result.time_s;
        let (a, b) = (
            t.partition_point(|&s| s < q.t0),
            t.partition_point(|&s| s <= q.t1),
        );
        if b < a + 8 || t.len() < 2 {
            return Err(JsError::new(
                "the time window holds too few samples for a spectrum (at least 8)",
            ));
        }
        let fs = (t.len() - 1) as f64 / (t[t.len() - 1] - t[0]);
        let values: Vec<f64> = self.result.channels[i].samples[a..b]
            .iter()
            .map(|v| v * shown.display_factor)
            .collect();
        let window_s = values.len() as f64 / fs;
        let (spectrum, unit, segment_s, segments) = match q.kind.as_str() {
            "amplitude" => (
                amplitude_spectrum(&values, fs, Window::Hann),
                shown.display_unit.to_string(),
                window_s,
                1,
            ),
            "psd" => {
                let segment_s = q
                    .segment_s
                    .unwrap_or_else(|| 5.0f64.min(window_s / 2.0))
                    .min(window_s);
                let options = WelchOptions {
                    segment_s,
                    ..WelchOptions::default()
                };
                let segments = window_samples(values.len(), fs, segment_s)
                    .and_then(|len| Ok((len, segment_step(len, options.overlap)?)))
                    .map_or(0, |(len, step)| segment_count(values.len(), len, step));
                let unit = if shown.display_unit.is_empty() {
                    "1/Hz".to_string()
                } else {
                    format!("({})²/Hz", shown.display_unit)
                };
                (welch_psd(&values, fs, &options), unit, segment_s, segments)
            }
            other => {
                return Err(JsError::new(&format!(
                    "a spectrum is `amplitude` or `psd`, not `{other}`"
                )))
            }
        };
        let s = spectrum.map_err(|e| JsError::new(&e.to_string()))?;
        let resolution = s.frequency_hz.get(1).copied().unwrap_or(fs / 2.0);
        let top = s.frequency_hz.last().copied().unwrap_or(fs / 2.0);
        let pts = log_envelope(&s.frequency_hz, &s.values, resolution, top, q.columns);
        let f: Vec<f64> = pts.iter().map(|p| p.0).collect();
        let v: Vec<f64> = pts.iter().map(|p| p.1).collect();
        let out = Object::new();
        set(&out, "frequency_hz", &Float64Array::from(&f[..]).into())?;
        set(&out, "values", &Float64Array::from(&v[..]).into())?;
        set(&out, "unit", &JsValue::from_str(&unit))?;
        set(&out, "kind", &JsValue::from_str(&q.kind))?;
        set(&out, "resolution_hz", &JsValue::from_f64(resolution))?;
        set(&out, "segment_s", &JsValue::from_f64(segment_s))?;
        set(&out, "segments", &JsValue::from_f64(segments as f64))?;
        set(&out, "samples", &JsValue::from_f64(values.len() as f64))?;
        set(&out, "t0", &JsValue::from_f64(t[a]))?;
        set(&out, "t1", &JsValue::from_f64(t[b - 1]))?;
        Ok(out.into())
    }

    /// `channels.csv` of the run, every channel and sample, by the core's one writer (the
    /// same text as `railvib run`'s file).
    #[wasm_bindgen(js_name = channelsCsv)]
    pub fn channels_csv(&self) -> Result<String, JsError> {
        hook();
        let mut v = Vec::new();
        crate::report::write_run_csv(&mut v, &self.result)
            .map_err(|e| JsError::new(&e.to_string()))?;
        String::from_utf8(v).map_err(|e| JsError::new(&e.to_string()))
    }

    /// `channels.units.csv`: the unit of every column of `channels.csv`.
    #[wasm_bindgen(js_name = unitsCsv)]
    pub fn units_csv(&self) -> String {
        run_units_csv(&self.result)
    }
}

/// Bytes of this module's wasm memory (in the worker: what its kept runs occupy, and what
/// the engine once needed; wasm memory never shrinks).
#[wasm_bindgen(js_name = wasmMemoryBytes)]
pub fn wasm_memory_bytes() -> f64 {
    wasm_bindgen::memory()
        .dyn_into::<js_sys::WebAssembly::Memory>()
        .ok()
        .and_then(|m| m.buffer().dyn_into::<js_sys::ArrayBuffer>().ok())
        .map_or(0.0, |b| b.byte_length() as f64)
}
