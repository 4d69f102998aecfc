//! One case of the study: its run, reduced to what the study keeps ([`CaseResult`]) from the
//! run's report.

use super::error::StudyError;
use super::options::{case_params, StudyCase, StudyOptions};
use crate::analysis::WindowValue;
use crate::model::flat::describe_flat;
use crate::model::irregularity::describe_irregularity;
use crate::params::{Params, Wheel};
use crate::report::{ReportOptions, RunReport};
use crate::results::{peak_of, RunResult};
use crate::solver::{simulate, EngineError};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The channels whose peaks a case result keeps.
pub const STUDY_CHANNELS: [&str; 16] = [
    "wheelset1.accel_z",
    "wheelset2.accel_z",
    "wheelset3.accel_z",
    "wheelset4.accel_z",
    "wheelset1.accel_roll",
    "wheelset2.accel_roll",
    "wheelset3.accel_roll",
    "wheelset4.accel_roll",
    "bogie1.accel_z",
    "bogie1.accel_roll",
    "bogie1.accel_pitch",
    "bogie2.accel_z",
    "bogie2.accel_roll",
    "bogie2.accel_pitch",
    "body.accel_z",
    "contact.w1_left.force",
];

/// A derived channel: the vertical acceleration of the flat wheel's contact point,
/// z − g·φ of wheelset 1 (left wheel at y = −g), from the output samples.
pub const FLAT_WHEEL_CHANNEL: &str = "wheelset1.left_wheel.accel_z";

/// Peak of one channel over the evaluation interval.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CasePeak {
    /// Largest |value| (channel unit).
    pub max_abs: f64,
    /// Its time (s).
    pub time_s: f64,
    /// `step` when found at every time step, `output` when from the output samples.
    pub resolution: String,
}

/// Sperling's index of one body channel.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseSperling {
    /// Overall value (power mean over windows, amplitude form).
    pub overall: f64,
    /// Table 2 rating of the overall value.
    pub rating: String,
    /// Window length used (s).
    pub window_s: f64,
    /// Value per window.
    pub windows: Vec<StudyWindow>,
}

/// Sperling's index of one window.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StudyWindow {
    /// Start of the window (s).
    pub start_s: f64,
    /// Wz.
    pub value: f64,
}

impl From<WindowValue> for StudyWindow {
    fn from(w: WindowValue) -> Self {
        StudyWindow {
            start_s: w.start_s,
            value: w.value,
        }
    }
}

/// What the study keeps of one run (serializable; the page can post it from a worker).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseResult {
    /// The case.
    pub case: StudyCase,
    /// Rail model and track, in words.
    pub track: String,
    /// The flat, in words (shape, depth, length).
    pub flat: String,
    /// Simulated time (s).
    pub duration_s: f64,
    /// Start of the evaluation interval of the peaks (s).
    pub settle_s: f64,
    /// Peaks over [settle_s, duration_s] of [`STUDY_CHANNELS`] and [`FLAT_WHEEL_CHANNEL`].
    pub peaks: BTreeMap<String, CasePeak>,
    /// Sperling's index (vertical, amplitude form) of `body.accel_z`, `body.accel_z_over_bogie1`
    /// and `body.accel_z_over_bogie2`.
    pub sperling: BTreeMap<String, CaseSperling>,
    /// Static load of wheel w1_left (N).
    pub static_load_w1_left_n: f64,
    /// Time of the first loss of contact of wheel w1_left (s), if any.
    pub first_contact_loss_w1_left_s: Option<f64>,
    /// Number of contact losses of wheel w1_left.
    pub contact_losses_w1_left: u32,
    /// Wheel radius (m) and speed (m/s) of the run, for the derived checks.
    pub wheel_radius_m: f64,
    /// Running speed (m/s).
    pub speed_m_per_s: f64,
    /// The warnings of the case's run (its report's); empty when none.
    #[serde(default)]
    pub warnings: Vec<String>,
}

impl CaseResult {
    /// Peak of a channel (0 when the channel is absent).
    pub fn peak(&self, name: &str) -> f64 {
        self.peaks.get(name).map_or(0.0, |p| p.max_abs)
    }

    /// Overall Sperling index of `body.accel_z` (NaN when it could not be computed).
    pub fn sperling_body(&self) -> f64 {
        self.sperling
            .get("body.accel_z")
            .map_or(f64::NAN, |s| s.overall)
    }
}

/// Runs one case and summarises it. `progress` receives the simulated fraction (0–1) and may
/// return `false` to cancel.
pub fn run_case(
    case: StudyCase,
    options: &StudyOptions,
    progress: &mut dyn FnMut(f64) -> bool,
) -> Result<CaseResult, StudyError> {
    simulate_case(case, options, progress).map(|(summary, _)| summary)
}

/// [`run_case`], keeping the run as well (the page draws its channels).
pub fn simulate_case(
    case: StudyCase,
    options: &StudyOptions,
    progress: &mut dyn FnMut(f64) -> bool,
) -> Result<(CaseResult, RunResult), StudyError> {
    options.validate()?;
    let p = case_params(case, options);
    let r = simulate(&p, progress).map_err(|e| match e {
        EngineError::Cancelled { .. } => StudyError::Cancelled,
        source => StudyError::Engine {
            case: case.id(),
            source,
        },
    })?;
    Ok((summarize_case(case, options, &p, &r)?, r))
}

/// The options of the run's report: peaks over [settle_s, duration_s], the study's Sperling
/// window, no EN 12299 comfort (a case result has none).
pub fn report_options(options: &StudyOptions) -> ReportOptions {
    ReportOptions {
        settle_s: Some(options.settle_s),
        sperling_window_s: options.sperling_window_s,
        comfort: false,
        quality: false,
    }
}

/// The study's summary of a run of `params` (made by [`run_case`] or by the caller): the
/// run's report ([`RunReport::build`] with [`report_options`]) read for the study's channels.
pub fn summarize_case(
    case: StudyCase,
    options: &StudyOptions,
    params: &Params,
    r: &RunResult,
) -> Result<CaseResult, StudyError> {
    let report = RunReport::build(params, r, &report_options(options));
    let mut peaks = BTreeMap::new();
    for name in STUDY_CHANNELS {
        if let Some(c) = report.channel(name) {
            let peak = CasePeak {
                max_abs: c.peak.max_abs,
                time_s: c.peak.time_s,
                resolution: c.source.as_str().into(),
            };
            peaks.insert(name.to_string(), peak);
        }
    }
    if let (Some(z), Some(phi)) = (
        r.channel("wheelset1.accel_z"),
        r.channel("wheelset1.accel_roll"),
    ) {
        let g = params.track.rail_half_gauge_m;
        let wheel: Vec<f64> = z
            .samples
            .iter()
            .zip(&phi.samples)
            .map(|(z, p)| z - g * p)
            .collect();
        let first = r.time_s.partition_point(|t| *t < options.settle_s);
        let pk = peak_of(&wheel[first..], &r.time_s[first..]);
        peaks.insert(
            FLAT_WHEEL_CHANNEL.to_string(),
            CasePeak {
                max_abs: pk.max_abs,
                time_s: pk.time_s,
                resolution: "output".into(),
            },
        );
    }
    let mut sperling = BTreeMap::new();
    for s in &report.sperling {
        let rep = s.value.clone().map_err(|source| StudyError::Analysis {
            case: case.id(),
            source,
        })?;
        sperling.insert(
            s.channel.clone(),
            CaseSperling {
                overall: rep.overall,
                rating: rep.rating.label().to_string(),
                window_s: s.window_s,
                windows: rep.windows.into_iter().map(StudyWindow::from).collect(),
            },
        );
    }
    let flat = match params.flats.first() {
        None => "no flat".to_string(),
        Some(f) => {
            let d = describe_flat(f, params.vehicle.wheel_radius_m)
                .map_err(|e| StudyError::Invalid(format!("flats.0.{e}")))?;
            format!(
                "{} flat on wheelset {} {}, {:.1} mm deep, {:.1} mm long",
                d.shape,
                d.wheelset,
                d.side,
                d.depth_m * 1e3,
                d.length_m * 1e3
            )
        }
    };
    let w1_left = Wheel::ALL[0];
    let loss = report.contact_loss_of(w1_left);
    Ok(CaseResult {
        case,
        track: format!(
            "{} rail, {}",
            params.track.rail_model,
            describe_irregularity(params)
        ),
        flat,
        duration_s: report.duration_s,
        settle_s: options.settle_s,
        peaks,
        sperling,
        static_load_w1_left_n: report.static_load_n(w1_left),
        first_contact_loss_w1_left_s: loss.first_s,
        contact_losses_w1_left: loss.events,
        wheel_radius_m: params.vehicle.wheel_radius_m,
        speed_m_per_s: params.speed_m_per_s(),
        warnings: report.warnings.clone(),
    })
}
