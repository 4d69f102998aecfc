//! `summary.json`, the one serializer of a run's report for the command line (`railvib run`)
//! and the page's download: keys in sorted order (serde_json's map), numbers as serde_json
//! writes them. Layout (documented in docs/MODEL.md §8):
//!
//! - `static`: `wheel_loads_n` (by wheel index), `wheels` (their labels),
//!   `primary_deflection_m`, `secondary_deflection_m`;
//! - `peaks.<channel>`: `max_abs`, `time_s`, `unit`, `resolution` (`step` where the channel
//!   is tracked at every time step, else `output`);
//! - `sperling.<body channel>`: `overall`, `rating`, `window_s`, `form`, `windows`, or
//!   `error`;
//! - `comfort.<body channel>`: `wb_rms_m_s2`, `cc_max_m_s2`, `cc_max_time_s`, `cc_window_s`,
//!   `az_p95_m_s2`, `n_mv_vertical_part`, `rating_at_best`, `blocks`, `covers_5_min`, or
//!   `error` for what could not be computed;
//! - `contact_loss.<wheel>`: `total_s`, `events`, `first_s`;
//! - `modes_hz`, `modes_dominant`: the car's natural frequencies on a rigid track;
//! - `quality`: the run's self-check ([`super::quality`]): `impact_factor`,
//!   `contact_loss_share`, `half_step` (`window_s`, `covers_first_strikes`,
//!   `peak_contact_force_n`, `peak_contact_force_half_step_n`, `relative_change`, or
//!   `error`), each with its bound (`…_max`);
//! - `steps`, `time_step_s`, `dof`, `samples`, `run_time_s`, `params`, `warnings`.

use super::ride::{BodyComfort, BodySperling};
use super::RunReport;
use crate::params::Wheel;
use serde_json::{json, Map, Value};

impl RunReport {
    /// The `summary.json` document as a JSON value.
    pub fn summary(&self) -> Value {
        let mut peaks = Map::new();
        for c in &self.channels {
            let resolution = if c.step_tracked { "step" } else { "output" };
            peaks.insert(
                c.name.clone(),
                json!({"max_abs": c.peak.max_abs, "time_s": c.peak.time_s, "unit": c.unit, "resolution": resolution}),
            );
        }
        let mut loss = Map::new();
        for (w, l) in Wheel::ALL.iter().zip(&self.contact_loss) {
            loss.insert(
                w.label(),
                serde_json::to_value(l).expect("contact loss serializes"),
            );
        }
        let mut doc = json!({
            "static": {
                "wheel_loads_n": self.statics.wheel_loads_n,
                "wheels": Wheel::ALL.iter().map(|w| w.label()).collect::<Vec<_>>(),
                "primary_deflection_m": self.statics.deflection.primary,
                "secondary_deflection_m": self.statics.deflection.secondary,
            },
            "peaks": peaks,
            "steps": self.steps,
            "time_step_s": self.time_step_s,
            "dof": self.dof,
            "samples": self.samples,
            "contact_loss": loss,
            "sperling": self.sperling.iter().map(|s| (s.channel.clone(), sperling_value(s))).collect::<Map<_, _>>(),
            "comfort": self.comfort.iter().map(|c| (c.channel.clone(), comfort_value(c))).collect::<Map<_, _>>(),
            "params": self.params.to_output_value(),
            "warnings": self.warnings,
        });
        if let Some(t) = self.run_time_s {
            doc["run_time_s"] = json!(t);
        }
        if let Some(q) = &self.quality {
            doc["quality"] = q.to_value();
        }
        if let Some(m) = &self.modes {
            doc["modes_hz"] = json!(m.frequencies_hz);
            doc["modes_dominant"] = json!(m.dominant);
        }
        doc
    }

    /// `summary.json` as text (pretty JSON), as `railvib run` writes it and the page downloads.
    pub fn summary_json(&self) -> String {
        serde_json::to_string_pretty(&self.summary()).expect("the summary serializes")
    }
}

/// `{overall, rating, window_s, form, windows}`, or `{error}`.
fn sperling_value(s: &BodySperling) -> Value {
    match &s.value {
        Ok(r) => json!({
            "overall": r.overall,
            "rating": r.rating,
            "window_s": s.window_s,
            "form": "amplitude",
            "windows": r.windows,
        }),
        Err(e) => json!({"error": e.to_string()}),
    }
}

/// The comfort values that could be computed, `error` for the first part that could not.
fn comfort_value(c: &BodyComfort) -> Value {
    let mut v = Map::new();
    match &c.wb_rms_m_s2 {
        Some(Ok(r)) => {
            v.insert("wb_rms_m_s2".into(), (*r).into());
        }
        Some(Err(e)) => {
            v.insert("error".into(), e.to_string().into());
        }
        None => {}
    }
    match &c.blocks {
        Ok(b) => {
            if let Some(top) = b.cc_max {
                v.insert("cc_max_m_s2".into(), top.value.into());
                v.insert("cc_max_time_s".into(), top.time_s.into());
            }
            v.insert("cc_window_s".into(), b.cc_window_s.into());
            v.insert("az_p95_m_s2".into(), b.mean.az_p95_m_s2.into());
            v.insert(
                "n_mv_vertical_part".into(),
                b.mean.n_mv_vertical_part.into(),
            );
            v.insert("rating_at_best".into(), b.rating_at_best.label().into());
            v.insert("blocks".into(), b.mean.blocks.into());
            v.insert("covers_5_min".into(), b.mean.covers_5_min.into());
        }
        Err(e) => {
            v.insert("error".into(), e.to_string().into());
        }
    }
    Value::Object(v)
}

#[cfg(test)]
mod tests {
    use super::super::{ReportOptions, RunReport};
    use crate::analysis::{ComfortRating, Weighting};
    use crate::params::{Params, Wheel};
    use crate::results::{Channel, ContactLoss, RunResult, StaticDeflection};

    /// A result holding only `body.accel_z`, sampled at 200 Hz for `duration_s`.
    fn body_only(duration_s: f64, f: impl Fn(f64) -> f64) -> RunResult {
        let time_s: Vec<f64> = (0..=(duration_s * 200.0) as usize)
            .map(|i| i as f64 / 200.0)
            .collect();
        let samples = time_s.iter().map(|&t| f(t)).collect();
        RunResult {
            time_s,
            channels: vec![Channel {
                name: "body.accel_z".into(),
                unit: "m/s²",
                samples,
            }],
            static_wheel_loads_n: [0.0; Wheel::COUNT],
            static_deflection_m: StaticDeflection::default(),
            steps: 0,
            time_step_s: 1e-3,
            dof: 17,
            contact_loss: [ContactLoss::default(); Wheel::COUNT],
            step_peaks: vec![None],
            unsampled: Vec::new(),
            warnings: Vec::new(),
        }
    }

    fn comfort_summary(r: &RunResult) -> serde_json::Value {
        RunReport::build(&Params::default(), r, &ReportOptions::default()).summary()["comfort"]
            .clone()
    }

    /// A steady 6 Hz tone of 0.5 m/s² over 60 s: after the 0.4 Hz high-pass has settled every
    /// 5 s block has the rms |Wb(6 Hz)|·A/√2 (EN 12299 weighting, |Wb(6 Hz)| ≈ 1.02), so
    /// aZP95 and the Cc maximum equal it and N_MV's vertical part is 6 times that.
    #[test]
    fn comfort_of_a_steady_tone_is_the_weighted_rms() {
        let (a, f) = (0.5, 6.0);
        let r = body_only(60.0, |t| a * (2.0 * std::f64::consts::PI * f * t).sin());
        let c = &comfort_summary(&r)["body.accel_z"];
        let expected = Weighting::Wb.magnitude(f) * a / 2f64.sqrt();
        let az = c["az_p95_m_s2"].as_f64().unwrap();
        let cc = c["cc_max_m_s2"].as_f64().unwrap();
        assert!(
            (az / expected - 1.0).abs() < 0.01,
            "aZP95 {az} vs {expected}"
        );
        assert!(
            (cc / expected - 1.0).abs() < 0.02,
            "Cc max {cc} vs {expected}"
        );
        let n = c["n_mv_vertical_part"].as_f64().unwrap();
        assert!((n - 6.0 * az).abs() < 1e-12);
        assert_eq!(c["blocks"], 12);
        assert_eq!(c["covers_5_min"], false);
        // 6 · 1.05 · 0.354 ≈ 2.2: the "medium" class of EN 12299, N from 2 up to 4.
        assert!((2.0..4.0).contains(&n), "N = {n}");
        assert_eq!(c["rating_at_best"], "medium");
    }

    /// Shorter than one 5 s block: the weighted rms is given, the block statistics are refused
    /// with a reason (never a NaN).
    #[test]
    fn a_short_record_has_no_block_statistics() {
        let r = body_only(2.0, |t| (20.0 * t).sin());
        let c = &comfort_summary(&r)["body.accel_z"];
        assert!(c["wb_rms_m_s2"].as_f64().unwrap() > 0.0);
        assert!(c["error"].as_str().unwrap().len() > 10, "{c}");
        assert!(c.get("n_mv_vertical_part").is_none());
    }

    /// The EN 12299 / UIC 513 mean comfort scale: N < 1 very comfortable, 1–2 comfortable,
    /// 2–4 medium, 4–5 uncomfortable, ≥ 5 very uncomfortable; lower bounds in the class.
    #[test]
    fn comfort_scale_classes() {
        let cases = [
            (0.0, "very comfortable"),
            (0.99, "very comfortable"),
            (1.0, "comfortable"),
            (1.99, "comfortable"),
            (2.0, "medium"),
            (3.99, "medium"),
            (4.0, "uncomfortable"),
            (5.0, "very uncomfortable"),
            (12.0, "very uncomfortable"),
        ];
        for (n, label) in cases {
            assert_eq!(ComfortRating::from_value(n).label(), label, "N = {n}");
        }
        assert_eq!(ComfortRating::THRESHOLDS, [1.0, 2.0, 4.0, 5.0]);
    }

    /// The layout of `summary.json`: the keys scripts read, the wheels by label, and the
    /// warnings list (empty for a plain run).
    #[test]
    fn the_summary_has_the_documented_keys() {
        let r = body_only(1.0, |t| (20.0 * t).sin());
        let mut report = RunReport::build(&Params::default(), &r, &ReportOptions::default());
        report.run_time_s = Some(0.5);
        let s = report.summary();
        for key in [
            "static",
            "peaks",
            "steps",
            "time_step_s",
            "dof",
            "samples",
            "contact_loss",
            "sperling",
            "comfort",
            "params",
            "run_time_s",
            "modes_hz",
            "modes_dominant",
            "quality",
            "warnings",
        ] {
            assert!(s.get(key).is_some(), "{key}");
        }
        assert_eq!(s["static"]["wheels"][7], "w4_right");
        assert_eq!(s["peaks"]["body.accel_z"]["resolution"], "output");
        assert_eq!(s["modes_hz"].as_array().unwrap().len(), 9);
        assert_eq!(s["warnings"], serde_json::json!([]));
        assert!(
            s["quality"]["half_step"]["relative_change"]
                .as_f64()
                .unwrap()
                < 0.05
        );
        report.push_warning("a flat longer than the contact patch");
        assert_eq!(
            report.summary()["warnings"][0],
            "a flat longer than the contact patch"
        );
        assert!(report.summary_json().starts_with("{\n  \"comfort\""));
    }
}
