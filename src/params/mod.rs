//! The one typed parameter tree used by the engine, the command line, the page and the URL.
//!
//! [`Params::default`] holds every value of Table 1 of the paper plus what the table lacks,
//! [`Params::specs`] exports unit, limits, label, help and source of every field, and
//! [`Params::field_violations`] returns every field out of its range with its path, value and
//! allowed range (the checks across fields and against the model are `crate::validation`'s).
//! The parameters know no physics: nothing here uses the model.

pub mod display;
mod json;
pub mod measured;
mod path;
pub mod presets;
pub mod scenario;
pub mod spec;
mod tree;
mod wheel;

pub use json::GROUPS;
pub use measured::{parse_measured_csv, MeasuredError, MeasuredProfile, MeasuredReference};
pub use presets::{Preset, PRESETS};
pub use spec::{Kind, ParamSpec, Violation};
pub use tree::*;
pub use wheel::Wheel;

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Every parameter of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Params {
    /// Masses, inertias and geometry of the car.
    pub vehicle: Vehicle,
    /// Primary and secondary suspension.
    pub suspension: Suspension,
    /// Track structure and its model.
    pub track: Track,
    /// Wheel–rail contact.
    pub contact: Contact,
    /// Wheel flats (any number, each on a chosen wheel).
    pub flats: Vec<Flat>,
    /// Rail irregularities.
    pub irregularity: Irregularity,
    /// Speed, duration, time step, output rate.
    pub simulation: Simulation,
}

impl Default for Params {
    /// Table 1 of the paper, 80 km/h, one 1 mm flat on the left wheel of wheelset 1, even track.
    fn default() -> Self {
        Params {
            vehicle: Vehicle::default(),
            suspension: Suspension::default(),
            track: Track::default(),
            contact: Contact::default(),
            flats: vec![Flat::default()],
            irregularity: Irregularity::default(),
            simulation: Simulation::default(),
        }
    }
}

/// Why a parameter set could not be used.
#[derive(Debug, Error)]
pub enum ParamError {
    /// The JSON did not parse or did not fit the tree.
    #[error("parameters do not parse: {0}")]
    Parse(String),
    /// A `path=value` override could not be applied.
    #[error("cannot set {}: {reason}", spec::shown_path(path))]
    Set {
        /// The dotted path given.
        path: String,
        /// What went wrong.
        reason: String,
    },
    /// No preset of that name ([`PRESETS`]).
    #[error("unknown preset `{name}`; the presets are: {known}")]
    UnknownPreset {
        /// The name given.
        name: String,
        /// The names there are, comma-separated.
        known: String,
    },
    /// One or more fields are out of range or inconsistent.
    #[error("{} invalid parameter(s):\n  {}", .0.len(), .0.iter().map(|v| v.to_string()).collect::<Vec<_>>().join("\n  "))]
    Invalid(Vec<Violation>),
}

/// Largest number of wheel flats accepted.
pub const MAX_FLATS: usize = 32;

impl Params {
    /// Specifications of every leaf field, grouped as the form shows them. Flat items have
    /// paths `flats[].field`.
    pub fn specs() -> Vec<ParamSpec> {
        let mut s = Vec::new();
        s.extend(Vehicle::specs("vehicle"));
        s.extend(Suspension::specs("suspension"));
        s.extend(Track::specs("track"));
        s.extend(Contact::specs("contact"));
        s.extend(Flat::specs("flats[]"));
        s.extend(Irregularity::specs("irregularity"));
        s.extend(Simulation::specs("simulation"));
        s
    }

    /// Parses parameters from JSON strictly ([`Params::read_json`]); fields left out take
    /// their defaults. Any problem of the text (syntax, shape, a wrong type, an unknown or
    /// repeated key) is an error; the ranges are `Validate`'s.
    pub fn from_json(text: &str) -> Result<Params, ParamError> {
        let (p, problems) = Params::read_json(text)?;
        if problems.is_empty() {
            Ok(p)
        } else {
            Err(ParamError::Invalid(problems))
        }
    }

    /// The parameters as the outputs (`summary.json`, `sweep.json`) keep them: the tree, with
    /// a measured profile replaced by its [`MeasuredReference`] (file, rows, hash,
    /// statistics) instead of its data.
    pub fn to_output_value(&self) -> serde_json::Value {
        let mut v = serde_json::to_value(self).expect("parameters always serialize");
        if let Some(m) = &self.irregularity.measured {
            v["irregularity"]["measured"] =
                serde_json::to_value(m.reference()).expect("a reference serializes");
        }
        v
    }

    /// Reads a parameter file as users have them: the parameter tree (`railvib defaults`, any
    /// subset of it) or a run's `summary.json` (the page's "summary + parameters" download,
    /// `railvib run`'s file), whose `params` it takes. Returns the parameters and which of
    /// the two the file was (`parameters`, `summary`); a file that is neither is refused with
    /// the reason (the JSON error with its line and column, or the unknown field).
    pub fn from_parameter_file(text: &str) -> Result<(Params, &'static str), ParamError> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut doc: serde_json::Value =
            serde_json::from_str(text).map_err(|e| ParamError::Parse(e.to_string()))?;
        let is_summary = doc.get("params").is_some_and(|p| p.is_object())
            && (doc.get("peaks").is_some() || doc.get("static").is_some());
        let (tree, kind) = if is_summary {
            (doc["params"].take(), "summary")
        } else {
            (doc, "parameters")
        };
        if !tree.is_object() {
            return Err(ParamError::Parse(
                "a parameter file is a JSON object (the tree of `railvib defaults` or a summary.json)".into(),
            ));
        }
        let p = serde_json::from_value(tree).map_err(|e| ParamError::Parse(e.to_string()))?;
        Ok((p, kind))
    }

    /// The parameters as pretty JSON.
    pub fn to_json_pretty(&self) -> String {
        serde_json::to_string_pretty(self).expect("parameters always serialize")
    }

    /// The violations of every field's own range (and of the number of flats), in form
    /// order. The checks across fields and against the model (the output rate against the
    /// time step, the bogies' spacing, the flats' geometry, the irregularity band, the
    /// measured profile against the run) are `crate::validation`'s, which starts from these.
    pub fn field_violations(&self) -> Vec<Violation> {
        let mut out = Vec::new();
        self.vehicle.push_range_violations("vehicle", &mut out);
        self.suspension
            .push_range_violations("suspension", &mut out);
        self.track.push_range_violations("track", &mut out);
        self.contact.push_range_violations("contact", &mut out);
        if self.flats.len() > MAX_FLATS {
            out.push(Violation {
                suggestion: None,
                path: "flats".into(),
                value: format!("{} flats", self.flats.len()),
                constraint: format!("at most {MAX_FLATS} flats"),
            });
        }
        for (i, f) in self.flats.iter().enumerate() {
            f.push_range_violations(&format!("flats.{i}"), &mut out);
        }
        self.irregularity
            .push_range_violations("irregularity", &mut out);
        self.simulation
            .push_range_violations("simulation", &mut out);
        out
    }

    /// Running speed in m/s.
    pub fn speed_m_per_s(&self) -> f64 {
        self.simulation.speed_km_per_h / 3.6
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn specs_cover_every_leaf_with_unique_paths() {
        let specs = Params::specs();
        let mut paths: Vec<&str> = specs.iter().map(|s| s.path.as_str()).collect();
        let n = paths.len();
        paths.sort();
        paths.dedup();
        assert_eq!(paths.len(), n);
        for key in [
            "simulation.speed_km_per_h",
            "simulation.duration_s",
            "simulation.time_step_s",
            "track.rail_model",
            "irregularity.kind",
            "irregularity.seed",
        ] {
            assert!(paths.contains(&key), "missing {key}");
        }
        for s in &specs {
            assert!(!s.label.is_empty() && !s.help.is_empty() && !s.source.is_empty());
            if s.kind != Kind::Choice {
                let d = s.default.as_f64().unwrap();
                assert!(d >= s.min.unwrap() && d <= s.max.unwrap(), "{}", s.path);
            } else {
                assert!(s.options.contains(&s.default.as_str().unwrap()));
            }
        }
    }

    #[test]
    fn a_parameter_file_is_a_tree_or_a_summary() {
        let mut p = Params::default();
        p.simulation.speed_km_per_h = 120.0;
        let (q, kind) = Params::from_parameter_file(&p.to_json_pretty()).unwrap();
        assert_eq!((q, kind), (p.clone(), "parameters"));
        let summary = serde_json::json!({"peaks": {}, "static": {}, "params": p, "warnings": []});
        let (q, kind) = Params::from_parameter_file(&summary.to_string()).unwrap();
        assert_eq!((q.simulation.speed_km_per_h, kind), (120.0, "summary"));
        let e = Params::from_parameter_file(r#"{"vehicle": {"mass": 3}}"#).unwrap_err();
        assert!(e.to_string().contains("unknown field `mass`"), "{e}");
        let e = Params::from_parameter_file("[1, 2]").unwrap_err();
        assert!(e.to_string().contains("JSON object"), "{e}");
        let e = Params::from_parameter_file("{\n  \"vehicle\": ").unwrap_err();
        assert!(e.to_string().contains("line 2"), "{e}");
    }

    #[test]
    fn unknown_fields_are_refused() {
        let e = Params::from_json(r#"{"vehicle": {"body_mass": 1}}"#).unwrap_err();
        assert!(e.to_string().contains("body_mass"));
        let p = Params::from_json(r#"{"simulation": {"speed_km_per_h": 50}}"#).unwrap();
        assert_eq!(p.simulation.speed_km_per_h, 50.0);
        assert_eq!(p.vehicle.body_mass_kg, 38_000.0);
    }
}
