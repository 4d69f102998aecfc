//! One row of a sweep: the quantities of one run (or their mean and maximum over the seeds of
//! a speed), read from the run's report.

use super::error::SweepError;
use crate::params::{Params, Wheel};
use crate::report::{ReportOptions, RunReport};
use crate::results::RunResult;
use crate::solver::ChannelSelection;
use serde::{Deserialize, Serialize};

/// The quantities of one run (or their mean or maximum over the seeds of a speed).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    /// Peak wheel–rail (contact) force of the evaluated wheels, N.
    pub peak_force_n: f64,
    /// Largest peak / static load over the evaluated wheels.
    pub dynamic_factor: f64,
    /// Largest total time without contact over the evaluated wheels, s.
    pub contact_loss_s: f64,
    /// Largest number of separate losses of contact over the evaluated wheels.
    pub contact_loss_events: f64,
    /// Peak |vertical acceleration| of wheelsets 1–4, m/s².
    pub wheelset_accel_z_m_s2: [f64; 4],
    /// Peak |vertical acceleration| of bogies 1–2, m/s².
    pub bogie_accel_z_m_s2: [f64; 2],
    /// Peak |vertical acceleration| of the body centre, m/s².
    pub body_accel_z_m_s2: f64,
    /// Sperling's Wz of `body.accel_z` (vertical, amplitude form, windows of
    /// min(5 s, duration)), as the run's report gives it; `None` when the report could not
    /// compute it (its `sperling` entry says why).
    pub body_sperling_z: Option<f64>,
}

impl Metrics {
    fn zip(a: &Metrics, b: &Metrics, f: impl Fn(f64, f64) -> f64) -> Metrics {
        let arr4 = |x: [f64; 4], y: [f64; 4]| std::array::from_fn(|i| f(x[i], y[i]));
        let arr2 = |x: [f64; 2], y: [f64; 2]| std::array::from_fn(|i| f(x[i], y[i]));
        Metrics {
            peak_force_n: f(a.peak_force_n, b.peak_force_n),
            dynamic_factor: f(a.dynamic_factor, b.dynamic_factor),
            contact_loss_s: f(a.contact_loss_s, b.contact_loss_s),
            contact_loss_events: f(a.contact_loss_events, b.contact_loss_events),
            wheelset_accel_z_m_s2: arr4(a.wheelset_accel_z_m_s2, b.wheelset_accel_z_m_s2),
            bogie_accel_z_m_s2: arr2(a.bogie_accel_z_m_s2, b.bogie_accel_z_m_s2),
            body_accel_z_m_s2: f(a.body_accel_z_m_s2, b.body_accel_z_m_s2),
            body_sperling_z: match (a.body_sperling_z, b.body_sperling_z) {
                (Some(x), Some(y)) => Some(f(x, y)),
                _ => None,
            },
        }
    }
}

/// The result of one speed: one run, or several seeds merged (mean and maximum).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpeedRow {
    /// Speed (km/h).
    pub speed_km_per_h: f64,
    /// Irregularity seed of each run merged here (the parameters' seed when none was set).
    pub seeds: Vec<u64>,
    /// Wheels evaluated for force, dynamic factor and contact loss (`w1_left`, ...).
    pub wheels: Vec<String>,
    /// True: `wheels` are those carrying `params.flats`. False: there are no flats and all
    /// eight wheels are evaluated (the largest of all).
    pub flat_wheels: bool,
    /// The wheel with the largest peak force (in the run with the largest).
    pub peak_wheel: String,
    /// Static load of `peak_wheel`, N.
    pub static_load_n: f64,
    /// Mean over the seeds (equal to `max` for one run).
    pub mean: Metrics,
    /// Maximum over the seeds: the limits are checked against these.
    pub max: Metrics,
}

impl SpeedRow {
    /// Number of runs merged in this row.
    pub fn runs(&self) -> usize {
        self.seeds.len()
    }

    /// Merges rows of the same speed (different seeds): seeds concatenated, the mean
    /// weighted by the number of runs, the maximum elementwise. Associative, so a pool can
    /// merge as answers arrive.
    pub fn combine(rows: &[SpeedRow]) -> Result<SpeedRow, SweepError> {
        let first = rows
            .first()
            .ok_or_else(|| SweepError::Rows("nothing to combine".into()))?;
        for r in &rows[1..] {
            if r.speed_km_per_h.to_bits() != first.speed_km_per_h.to_bits() {
                return Err(SweepError::Rows(format!(
                    "cannot combine rows of {} and {} km/h",
                    first.speed_km_per_h, r.speed_km_per_h
                )));
            }
            if r.wheels != first.wheels {
                return Err(SweepError::Rows(
                    "cannot combine rows that evaluate different wheels".into(),
                ));
            }
        }
        let total: usize = rows.iter().map(SpeedRow::runs).sum();
        if total == 0 {
            return Err(SweepError::Rows("rows without runs".into()));
        }
        let mut sum = Metrics::zip(&first.mean, &first.mean, |x, _| x * first.runs() as f64);
        let mut max = first.max;
        let mut top = first;
        for r in &rows[1..] {
            let w = r.runs() as f64;
            sum = Metrics::zip(&sum, &r.mean, |s, x| s + w * x);
            max = Metrics::zip(&max, &r.max, f64::max);
            if r.max.peak_force_n > top.max.peak_force_n {
                top = r;
            }
        }
        let n = total as f64;
        Ok(SpeedRow {
            speed_km_per_h: first.speed_km_per_h,
            seeds: rows.iter().flat_map(|r| r.seeds.iter().copied()).collect(),
            wheels: first.wheels.clone(),
            flat_wheels: first.flat_wheels,
            peak_wheel: top.peak_wheel.clone(),
            static_load_n: top.static_load_n,
            mean: Metrics::zip(&sum, &sum, |s, _| s / n),
            max,
        })
    }
}

/// The wheels evaluated: those carrying a flat (sorted, distinct), or all eight when there
/// are no flats (second value false).
pub fn evaluated_wheels(params: &Params) -> (Vec<Wheel>, bool) {
    let mut w: Vec<Wheel> = params
        .flats
        .iter()
        .filter_map(|f| Wheel::of(f.wheelset, f.side))
        .collect();
    w.sort_unstable();
    w.dedup();
    if w.is_empty() {
        (Wheel::ALL.to_vec(), false)
    } else {
        (w, true)
    }
}

fn peak_abs(r: &RunReport, name: &str) -> Result<f64, SweepError> {
    r.peak(name)
        .map(|p| p.max_abs)
        .ok_or_else(|| SweepError::MissingChannel(name.to_string()))
}

/// The channels a sweep's run stores: `body.accel_z`, for its Sperling index. Every other
/// quantity of a row is an every-step peak (contact forces, accelerations of the wheelsets,
/// bogies and body) or the contact loss, which the engine tracks without storing samples.
pub fn row_channels() -> ChannelSelection {
    ChannelSelection::names(&["body.accel_z"])
}

/// The report options of a sweep's run: peaks over the whole record, 5 s Sperling windows
/// (as `railvib run`), no EN 12299 comfort and no self-check (a row has none).
pub fn report_options() -> ReportOptions {
    ReportOptions {
        comfort: false,
        quality: false,
        ..ReportOptions::default()
    }
}

/// Reduces one run to its row (pure): the report of the run ([`RunReport::build`] with
/// [`report_options`]) read by [`row_from_report`]. `params` are the parameters of that run
/// (see `params_at`).
pub fn row_from_result(params: &Params, r: &RunResult) -> Result<SpeedRow, SweepError> {
    row_from_report(&RunReport::build(params, r, &report_options()))
}

/// The row of a run's report: its peaks, static loads, contact loss and Sperling index of
/// `body.accel_z` (`None` in the row where the report could not compute it).
pub fn row_from_report(report: &RunReport) -> Result<SpeedRow, SweepError> {
    let params = &report.params;
    let (wheels, flat_wheels) = evaluated_wheels(params);
    let mut peak_force = f64::NEG_INFINITY;
    let mut peak_wheel = wheels[0];
    let mut dynamic_factor = f64::NEG_INFINITY;
    let mut loss_s = 0.0f64;
    let mut loss_events = 0u32;
    for &w in &wheels {
        let f = peak_abs(report, &format!("contact.{}.force", w.label()))?;
        let q0 = report.static_load_n(w);
        if !(q0 > 0.0 && q0.is_finite()) {
            return Err(SweepError::Rows(format!(
                "static load of {} is {q0} N; the dynamic factor needs a positive load",
                w.label()
            )));
        }
        if f > peak_force {
            peak_force = f;
            peak_wheel = w;
        }
        dynamic_factor = dynamic_factor.max(f / q0);
        let loss = report.contact_loss_of(w);
        loss_s = loss_s.max(loss.total_s);
        loss_events = loss_events.max(loss.events);
    }
    let mut wheelset = [0.0; 4];
    for (j, a) in wheelset.iter_mut().enumerate() {
        *a = peak_abs(report, &format!("wheelset{}.accel_z", j + 1))?;
    }
    let mut bogie = [0.0; 2];
    for (i, a) in bogie.iter_mut().enumerate() {
        *a = peak_abs(report, &format!("bogie{}.accel_z", i + 1))?;
    }
    let sperling = report
        .sperling("body.accel_z")
        .ok_or_else(|| SweepError::MissingChannel("body.accel_z".into()))?
        .value
        .as_ref()
        .ok()
        .map(|s| s.overall);
    let m = Metrics {
        peak_force_n: peak_force,
        dynamic_factor,
        contact_loss_s: loss_s,
        contact_loss_events: f64::from(loss_events),
        wheelset_accel_z_m_s2: wheelset,
        bogie_accel_z_m_s2: bogie,
        body_accel_z_m_s2: peak_abs(report, "body.accel_z")?,
        body_sperling_z: sperling,
    };
    Ok(SpeedRow {
        speed_km_per_h: params.simulation.speed_km_per_h,
        seeds: vec![params.irregularity.seed],
        wheels: wheels.iter().map(|w| w.label()).collect(),
        flat_wheels,
        peak_wheel: peak_wheel.label(),
        static_load_n: report.static_load_n(peak_wheel),
        mean: m,
        max: m,
    })
}
