//! Why a sweep could not be set up or completed.

use crate::params::spec::{number_text, shown};
use crate::params::ParamError;
use crate::solver::EngineError;
use thiserror::Error;

/// Why a sweep could not be set up or completed.
#[derive(Debug, Error)]
pub enum SweepError {
    /// The speeds do not parse or are out of range.
    #[error("speeds `{}`: {reason}", shown(text))]
    Speeds {
        /// The speeds as given.
        text: String,
        /// What is wrong.
        reason: String,
    },
    /// The seeds do not parse or repeat.
    #[error("seeds `{}`: {reason}", shown(text))]
    Seeds {
        /// The seeds as given.
        text: String,
        /// What is wrong.
        reason: String,
    },
    /// A limit is not a usable number.
    #[error("limit {limit} = {}: {reason}", number_text(*.value))]
    Limit {
        /// Key of the limit (`wheel_rail_force`, ...).
        limit: &'static str,
        /// The value given.
        value: f64,
        /// What is wrong.
        reason: String,
    },
    /// A limit's text is neither a number nor `off`.
    #[error(
        "limit {limit}: `{}` is not a number; give a number or `off`",
        shown(text)
    )]
    LimitText {
        /// Key of the limit (`wheel_rail_force`, ...).
        limit: &'static str,
        /// The text given.
        text: String,
    },
    /// The parameters are invalid at some speed or seed of the sweep (every violation).
    #[error("{0}")]
    Params(ParamError),
    /// A run failed.
    #[error("run at {speed_km_per_h} km/h{}: {source}", seed_text(*.seed))]
    Run {
        /// Speed of the run (km/h).
        speed_km_per_h: f64,
        /// Seed of the run, if one was set.
        seed: Option<u64>,
        /// The engine's error.
        source: EngineError,
    },
    /// A varied parameter (`--vary PATH=VALUES`) does not read or does not fit its field.
    #[error(
        "vary {path}{}{}: {reason}",
        label_text(label, unit),
        value_text(value)
    )]
    Vary {
        /// The dotted path given.
        path: String,
        /// The field's label (empty when the path is not a parameter).
        label: String,
        /// The field's unit.
        unit: String,
        /// The offending value as text (empty when the whole specification is at fault).
        value: String,
        /// What is wrong, with the allowed range.
        reason: String,
    },
    /// The parameters of some points of a map are invalid: each point (`path = value`, …)
    /// with its error.
    #[error("{}", points_text(.0))]
    Points(Vec<(String, SweepError)>),
    /// A run result lacks a channel the sweep needs.
    #[error("run result lacks channel `{0}`")]
    MissingChannel(String),
    /// Rows or job results do not fit the sweep.
    #[error("sweep rows: {0}")]
    Rows(String),
}

fn label_text(label: &str, unit: &str) -> String {
    match (label.is_empty(), unit.is_empty()) {
        (true, _) => String::new(),
        (false, true) => format!(" ({label})"),
        (false, false) => format!(" ({label}, {unit})"),
    }
}

fn value_text(value: &str) -> String {
    if value.is_empty() {
        String::new()
    } else {
        format!(" = {value}")
    }
}

fn points_text(points: &[(String, SweepError)]) -> String {
    let n = points.len();
    let mut lines = vec![format!(
        "the parameters are invalid at {n} point{} of the map:",
        if n == 1 { "" } else { "s" }
    )];
    for (point, e) in points {
        lines.push(format!(
            "  at {point}: {}",
            e.to_string().replace('\n', "\n    ")
        ));
    }
    lines.join("\n")
}

fn seed_text(seed: Option<u64>) -> String {
    seed.map(|s| format!(", seed {s}")).unwrap_or_default()
}

impl SweepError {
    /// True when the input (speeds, seeds, limits, parameters) is at fault, as opposed to a
    /// run: the command line exits with code 2 for these.
    pub fn is_invalid_input(&self) -> bool {
        matches!(
            self,
            SweepError::Speeds { .. }
                | SweepError::Seeds { .. }
                | SweepError::Limit { .. }
                | SweepError::LimitText { .. }
                | SweepError::Params(_)
                | SweepError::Vary { .. }
                | SweepError::Points(_)
                | SweepError::Run {
                    source: EngineError::Invalid(_),
                    ..
                }
        )
    }
}
