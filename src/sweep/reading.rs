//! One run read as an engineer reads it, against the limits of the speed sweep: the figures
//! of the page's results card (the peak wheel–rail force with its dynamic factor and wheel,
//! the peak accelerations of the wheelsets, bogies and body, Sperling's index with its
//! Table 2 class, the EN 12299 class, contact loss, the report's warnings), the window around
//! the largest impact, and one sentence that says which limit holds and which does not, each
//! limit with its source ([`LimitKind::source`]).
//!
//! The numbers are the run's [`SpeedRow`] ([`row_from_report`]): the card and a sweep at the
//! same speed agree to the last digit.

use super::decision::check_metrics;
use super::error::SweepError;
use super::limits::{LimitKind, Limits};
use super::row::{row_from_report, SpeedRow};
use crate::params::display::to_display_text;
use crate::params::scenario::Scenario;
use crate::params::Wheel;
use crate::report::RunReport;
use serde::Serialize;

/// One figure of the card.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Figure {
    /// Stable key: `force`, `dynamic_factor`, `wheelset_accel`, `bogie_accel`, `body_accel`,
    /// `sperling`, `comfort`, `contact_loss`.
    pub key: &'static str,
    /// What it is.
    pub label: &'static str,
    /// The figure as shown, with its unit (`286.6 kN`, `1.92`, `no`).
    pub text: String,
    /// What it refers to (the wheel, the class, the time).
    pub detail: String,
    /// The value in SI (`None` where it could not be computed or is not a number).
    pub value: Option<f64>,
    /// The chart or table of the page that shows it (`contact`, `wheelset-z`, …).
    pub chart: &'static str,
}

/// One limit of the sweep against this run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LimitReading {
    /// Which limit (`wheel_rail_force`, …).
    pub limit: LimitKind,
    /// Its label (`wheel–rail force`).
    pub label: &'static str,
    /// The run's value as text (`286.6 kN`); `could not be computed`.
    pub value: String,
    /// The limit as text (`350.0 kN`).
    pub limit_value: String,
    /// Whether it holds (a value that could not be computed counts as failing).
    pub holds: bool,
    /// Where the limit comes from.
    pub source: &'static str,
}

/// Where to look first: the largest impact.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Impact {
    /// Time of the peak wheel–rail force (s).
    pub time_s: f64,
    /// A window of one wheel revolution centred on it, within the record (s).
    pub window_s: [f64; 2],
}

/// The run read against the limits.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Reading {
    /// The run's parameters in a few words.
    pub scenario: Scenario,
    /// The figures, in the card's order.
    pub figures: Vec<Figure>,
    /// Every limit that is on.
    pub limits: Vec<LimitReading>,
    /// Whether every limit holds.
    pub within_limits: bool,
    /// The result against the limits in one sentence.
    pub sentence: String,
    /// The report's warnings.
    pub warnings: Vec<String>,
    /// The largest impact.
    pub impact: Option<Impact>,
}

fn wheel_text(label: &str) -> String {
    (0..Wheel::COUNT)
        .filter_map(Wheel::from_index)
        .find(|w| w.label() == label)
        .map_or_else(|| label.to_string(), |w| w.to_string())
}

/// The largest of `values` (peaks of parts 1, 2, …) with its part number.
fn largest(values: &[f64]) -> (usize, f64) {
    values
        .iter()
        .copied()
        .enumerate()
        .fold((0, f64::NEG_INFINITY), |best, (i, v)| {
            if v > best.1 {
                (i, v)
            } else {
                best
            }
        })
}

fn accel(v: f64) -> String {
    format!("{} m/s²", to_display_text(round_to(v, 4), 0))
}

/// `x` rounded to `digits` significant digits (a figure, not a record).
fn round_to(x: f64, digits: i32) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let text = format!("{:.*e}", (digits - 1).max(0) as usize, x);
    text.parse().unwrap_or(x)
}

fn figures(report: &RunReport, row: &SpeedRow) -> Vec<Figure> {
    let m = &row.max;
    let mut out = vec![
        Figure {
            key: "force",
            label: "Peak wheel–rail force",
            text: LimitKind::WheelRailForce.format_value(m.peak_force_n),
            detail: format!(
                "{}, static load {}",
                wheel_text(&row.peak_wheel),
                LimitKind::WheelRailForce.format_value(row.static_load_n)
            ),
            value: Some(m.peak_force_n),
            chart: "contact",
        },
        Figure {
            key: "dynamic_factor",
            label: "Dynamic factor",
            text: LimitKind::DynamicFactor.format_value(m.dynamic_factor),
            detail: "peak / static wheel load".into(),
            value: Some(m.dynamic_factor),
            chart: "contact",
        },
    ];
    let (w, wa) = largest(&m.wheelset_accel_z_m_s2);
    out.push(Figure {
        key: "wheelset_accel",
        label: "Peak wheelset acceleration",
        text: accel(wa),
        detail: format!("wheelset {}, vertical", w + 1),
        value: Some(wa),
        chart: "wheelset-z",
    });
    let (b, ba) = largest(&m.bogie_accel_z_m_s2);
    out.push(Figure {
        key: "bogie_accel",
        label: "Peak bogie acceleration",
        text: accel(ba),
        detail: format!("bogie {}, vertical", b + 1),
        value: Some(ba),
        chart: "bogie-z",
    });
    out.push(Figure {
        key: "body_accel",
        label: "Peak body acceleration",
        text: accel(m.body_accel_z_m_s2),
        detail: "car body centre, vertical".into(),
        value: Some(m.body_accel_z_m_s2),
        chart: "body-z",
    });
    let sperling = report.sperling("body.accel_z").map(|s| &s.value);
    out.push(match sperling {
        Some(Ok(s)) => Figure {
            key: "sperling",
            label: "Sperling's index Wz",
            text: LimitKind::Sperling.format_value(s.overall),
            detail: format!("{} (Table 2), car body centre", s.rating),
            value: Some(s.overall),
            chart: "sperling",
        },
        other => Figure {
            key: "sperling",
            label: "Sperling's index Wz",
            text: "–".into(),
            detail: match other {
                Some(Err(e)) => format!("not computed: {e}"),
                _ => "not computed".into(),
            },
            value: None,
            chart: "sperling",
        },
    });
    let comfort = report.comfort.iter().find(|c| c.channel == "body.accel_z");
    out.push(match comfort.map(|c| &c.blocks) {
        Some(Ok(b)) => Figure {
            key: "comfort",
            label: "EN 12299 comfort class",
            text: format!("{} at best", b.rating_at_best.label()),
            detail: format!(
                "vertical part 6·aZP95 = {} of N_MV, car body centre",
                to_display_text(round_to(b.mean.n_mv_vertical_part, 3), 0)
            ),
            value: Some(b.mean.n_mv_vertical_part),
            chart: "comfort",
        },
        other => Figure {
            key: "comfort",
            label: "EN 12299 comfort class",
            text: "–".into(),
            detail: match other {
                Some(Err(e)) => format!("not rated: {e}"),
                _ => "not computed for this run".into(),
            },
            value: None,
            chart: "comfort",
        },
    });
    let lost = m.contact_loss_s > 0.0;
    out.push(Figure {
        key: "contact_loss",
        label: "Contact loss",
        text: if lost {
            format!(
                "yes, {}",
                LimitKind::ContactLossTime.format_value(m.contact_loss_s)
            )
        } else {
            "no".into()
        },
        detail: if lost {
            format!(
                "{} separate loss{} of the {}",
                m.contact_loss_events,
                if m.contact_loss_events == 1.0 {
                    ""
                } else {
                    "es"
                },
                if row.flat_wheels {
                    "flat wheel"
                } else {
                    "wheels"
                }
            )
        } else if row.flat_wheels {
            "the flat wheel stays on the rail".into()
        } else {
            "every wheel stays on the rail".into()
        },
        value: Some(m.contact_loss_s),
        chart: "contact",
    });
    out
}

/// "a, b and c".
fn and_list(items: &[String]) -> String {
    match items {
        [] => String::new(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
    }
}

/// Reads the run of `report` against `limits` ([`Reading`]).
pub fn read_run(report: &RunReport, limits: &Limits) -> Result<Reading, SweepError> {
    let row = row_from_report(report)?;
    let failing = check_metrics(&row.max, limits);
    let readings: Vec<LimitReading> = limits
        .active()
        .into_iter()
        .map(|(kind, limit)| {
            let value = kind.value(&row.max).filter(|v| !v.is_nan());
            LimitReading {
                limit: kind,
                label: kind.label(),
                value: value.map_or("could not be computed".into(), |v| kind.format_value(v)),
                limit_value: kind.format_value(limit),
                holds: !failing.iter().any(|e| e.limit == kind),
                source: kind.source(),
            }
        })
        .collect();
    let computed = |r: &LimitReading| r.value != "could not be computed";
    let within = |r: &LimitReading| {
        if computed(r) {
            format!("the {} ({}, limit {})", r.label, r.value, r.limit_value)
        } else {
            format!("the {}", r.label)
        }
    };
    let beyond = |r: &LimitReading| {
        if computed(r) {
            format!(
                "the {} is {}, above its limit of {}",
                r.label, r.value, r.limit_value
            )
        } else {
            format!(
                "the {} could not be computed, which counts as failing",
                r.label
            )
        }
    };
    let holding: Vec<String> = readings.iter().filter(|r| r.holds).map(within).collect();
    let broken: Vec<String> = readings.iter().filter(|r| !r.holds).map(beyond).collect();
    let speed = to_display_text(report.params.simulation.speed_km_per_h, 0);
    let sentence = if readings.is_empty() {
        format!("At {speed} km/h: no limit of the speed sweep is on, so nothing is checked.")
    } else if broken.is_empty() {
        format!(
            "At {speed} km/h every limit the speed sweep applies holds: {}.",
            and_list(&holding)
        )
    } else {
        let mut s = format!("At {speed} km/h {}", and_list(&broken));
        if !holding.is_empty() {
            let verb = if holding.len() == 1 { "holds" } else { "hold" };
            s.push_str(&format!("; {} {verb}", and_list(&holding)));
        }
        s.push_str(". A speed sweep would not permit this speed.");
        s
    };
    let impact = report
        .peak(&format!("contact.{}.force", row.peak_wheel))
        .map(|peak| {
            let p = &report.params;
            let v = p.speed_m_per_s();
            // Half a revolution either side: one impact of the flat, and what it sets ringing.
            let half = if v > 0.0 {
                (std::f64::consts::PI * p.vehicle.wheel_radius_m / v).clamp(0.02, 0.5)
            } else {
                0.05
            };
            let end = report.duration_s;
            let t0 = (peak.time_s - half).max(0.0);
            let t1 = (peak.time_s + half).min(end);
            Impact {
                time_s: peak.time_s,
                window_s: if t1 > t0 { [t0, t1] } else { [0.0, end] },
            }
        });
    Ok(Reading {
        scenario: report.params.scenario(),
        figures: figures(report, &row),
        within_limits: failing.is_empty(),
        limits: readings,
        sentence,
        warnings: report.warnings.clone(),
        impact,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::{Params, RailModel};
    use crate::report::ReportOptions;

    fn short_run() -> RunReport {
        let mut p = Params::default();
        p.track.rail_model = RailModel::Local;
        p.simulation.duration_s = 0.4;
        let r = crate::solver::simulate(&p, &mut |_| true).unwrap();
        RunReport::build(&p, &r, &ReportOptions::default())
    }

    #[test]
    fn the_card_agrees_with_the_sweep_row_and_reads_the_limits() {
        let report = short_run();
        let row = row_from_report(&report).unwrap();
        let reading = read_run(&report, &Limits::default()).unwrap();
        let keys: Vec<&str> = reading.figures.iter().map(|f| f.key).collect();
        assert_eq!(
            keys,
            [
                "force",
                "dynamic_factor",
                "wheelset_accel",
                "bogie_accel",
                "body_accel",
                "sperling",
                "comfort",
                "contact_loss"
            ]
        );
        let force = &reading.figures[0];
        assert_eq!(force.value, Some(row.max.peak_force_n));
        // The dynamic factor is the peak over the static load (its definition).
        let df = reading.figures[1].value.unwrap();
        assert!((df - row.max.peak_force_n / row.static_load_n).abs() < 1e-12);
        assert!(
            force.detail.starts_with("wheelset 1, left"),
            "{}",
            force.detail
        );
        // A 0.4 s record is shorter than EN 12299's 5 s block: not rated, and says why.
        assert_eq!(reading.figures[6].value, None);
        assert!(reading.figures[6].detail.starts_with("not rated"));
        // Three limits are on by default (force, dynamic factor, Sperling).
        assert_eq!(reading.limits.len(), 3);
        assert!(reading.limits.iter().all(|l| !l.source.is_empty()));
        assert!(
            reading.sentence.starts_with("At 80 km/h"),
            "{}",
            reading.sentence
        );

        // A force limit of 1 N fails: the sentence says so and that a sweep would refuse.
        let strict = Limits {
            force_limit_n: Some(1.0),
            ..Limits::default()
        };
        let r = read_run(&report, &strict).unwrap();
        assert!(!r.within_limits);
        assert!(
            r.sentence.contains("the wheel–rail force is")
                && r.sentence.contains("above its limit of 0.0 kN"),
            "{}",
            r.sentence
        );
        assert!(r
            .sentence
            .ends_with("A speed sweep would not permit this speed."));
        // Every limit off: nothing is checked, and the sentence says so.
        let off = Limits {
            force_limit_n: None,
            dynamic_factor_limit: None,
            sperling_limit: None,
            contact_loss_limit_s: None,
        };
        assert!(read_run(&report, &off)
            .unwrap()
            .sentence
            .contains("no limit"));

        // The impact window: one wheel revolution 2πR/v (R = 0.4505 m, v = 80/3.6 m/s:
        // 0.1274 s) centred on the force peak, within the record.
        let i = reading.impact.unwrap();
        let revolution = 2.0 * std::f64::consts::PI * 0.4505 / (80.0 / 3.6);
        assert!(i.window_s[0] <= i.time_s && i.time_s <= i.window_s[1]);
        let width = i.window_s[1] - i.window_s[0];
        assert!(width <= revolution + 1e-12 && width > 0.0, "{width}");
    }
}
