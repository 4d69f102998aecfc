//! What a map varies: a dotted parameter path and its values, in the field's own unit, read
//! from the command line's and the link's text (`flats.0.length_m=0.02:0.12:0.02`,
//! `vehicle.body_mass_kg=30000,40000,50000`, `irregularity.kind=fra-4,fra-5,fra-6`) and
//! checked against the field's spec before anything runs; and the parameters of one point of
//! a map, with the rule for a varied flat size: **the varied size leads and the other is
//! derived from it by the flat's shape** (`docs/SWEEP.md`).

use super::error::SweepError;
use crate::params::{FlatShape, Kind, ParamSpec, Params};
use serde::{Deserialize, Serialize};
use std::fmt;

/// Largest number of values of one varied parameter.
pub const MAX_VALUES: usize = 100;

/// Largest number of varied parameters in one map.
pub const MAX_VARY: usize = 2;

/// The parameter a map may not vary: the speed is the sweep's own axis (`--speeds`).
pub const SPEED_PATH: &str = "simulation.speed_km_per_h";

/// One value of a varied parameter: a number (in the field's unit) or a choice.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum VaryValue {
    /// A number or a whole number, in the field's unit.
    Number(f64),
    /// One of the field's options.
    Choice(String),
}

impl VaryValue {
    /// The value as a link or `--set` carries it (numbers in Rust's shortest round-trip form).
    pub fn text(&self) -> String {
        match self {
            VaryValue::Number(v) => format!("{v}"),
            VaryValue::Choice(s) => s.clone(),
        }
    }

    /// The number, if it is one.
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            VaryValue::Number(v) => Some(*v),
            VaryValue::Choice(_) => None,
        }
    }
}

impl fmt::Display for VaryValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.text())
    }
}

/// One varied parameter: its dotted path (list items by index) and its values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Vary {
    /// Dotted path, as for `--set` (`flats.0.length_m`).
    pub path: String,
    /// The values, in the field's unit: numbers strictly increasing, choices distinct.
    pub values: Vec<VaryValue>,
}

impl Vary {
    /// The text form `PATH=v1,v2,…`, as `--vary` and the link's `sweep.vary` take it.
    pub fn text(&self) -> String {
        let values: Vec<String> = self.values.iter().map(VaryValue::text).collect();
        format!("{}={}", self.path, values.join(","))
    }

    /// The spec of the varied field.
    pub fn spec(&self) -> Option<ParamSpec> {
        Params::spec_of(&self.path)
    }
}

fn refuse(path: &str, spec: Option<&ParamSpec>, value: &str, reason: String) -> SweepError {
    SweepError::Vary {
        path: path.to_string(),
        label: spec.map(|s| s.label.to_string()).unwrap_or_default(),
        unit: spec.map(|s| s.unit.to_string()).unwrap_or_default(),
        value: value.to_string(),
        reason,
    }
}

fn with_unit(v: f64, unit: &str) -> String {
    if unit.is_empty() {
        format!("{v}")
    } else {
        format!("{v} {unit}")
    }
}

/// The allowed values of a field, for messages: `0 to 0.3 m`, `one of fe, local, paper-zone`.
pub fn allowed_text(spec: &ParamSpec) -> String {
    match spec.kind {
        Kind::Choice => format!("one of {}", spec.options.join(", ")),
        _ => format!(
            "{}{} to {}",
            if spec.kind == Kind::Integer {
                "whole numbers from "
            } else {
                ""
            },
            spec.min.unwrap_or(f64::NEG_INFINITY),
            with_unit(spec.max.unwrap_or(f64::INFINITY), spec.unit)
        ),
    }
}

/// Rounds to 12 significant digits, so that `0.02:0.12:0.02` gives 0.06, not
/// 0.06000000000000001 (relative, whatever the field's magnitude).
fn tidy(v: f64) -> f64 {
    format!("{v:.11e}").parse().unwrap_or(v)
}

/// Parses `PATH=VALUES`: a parameter path (as for `--set`, list items by index) and its
/// values in the field's unit: `start:stop:step` (both ends included; stop − start a whole
/// number of steps) or a strictly increasing list `a,b,c` for numbers, a list of distinct
/// options for a choice. Each value is checked against the field's range. Whether a list item
/// (`flats.3`) exists is checked against the parameters by [`Vary::check_in`].
pub fn parse_vary(text: &str) -> Result<Vary, SweepError> {
    let given = text.trim();
    let Some((path, values)) = given.split_once('=') else {
        return Err(refuse(
            given,
            None,
            "",
            "expected PATH=VALUES, e.g. flats.0.length_m=0.02:0.12:0.02 (start:stop:step) or vehicle.body_mass_kg=30000,40000,50000 (a list)".into(),
        ));
    };
    let (path, values) = (path.trim(), values.trim());
    let spec = Params::spec_of(path).ok_or_else(|| {
        refuse(
            path,
            None,
            "",
            "not a parameter: give a dotted path as for --set, list items by index (flats.0.length_m); `railvib specs` lists them".into(),
        )
    })?;
    if path == SPEED_PATH {
        return Err(refuse(
            path,
            Some(&spec),
            "",
            "the speed is the sweep's own axis (--speeds); vary another parameter".into(),
        ));
    }
    let values = match spec.kind {
        Kind::Choice => parse_choices(path, &spec, values)?,
        _ => parse_numbers(path, &spec, values)?,
    };
    Ok(Vary {
        path: path.to_string(),
        values,
    })
}

fn parse_choices(path: &str, spec: &ParamSpec, text: &str) -> Result<Vec<VaryValue>, SweepError> {
    let bad = |value: &str, reason: String| refuse(path, Some(spec), value, reason);
    if text.is_empty() {
        return Err(bad(
            text,
            format!("no values; give a list of {}", allowed_text(spec)),
        ));
    }
    let mut out: Vec<VaryValue> = Vec::new();
    for part in text.split(',').map(str::trim) {
        if !spec.options.contains(&part) {
            return Err(bad(part, format!("must be {}", allowed_text(spec))));
        }
        let v = VaryValue::Choice(part.to_string());
        if out.contains(&v) {
            return Err(bad(part, "appears twice".into()));
        }
        out.push(v);
    }
    if out.len() > MAX_VALUES {
        return Err(bad(
            text,
            format!("{} values; at most {MAX_VALUES}", out.len()),
        ));
    }
    Ok(out)
}

fn parse_numbers(path: &str, spec: &ParamSpec, text: &str) -> Result<Vec<VaryValue>, SweepError> {
    let bad = |value: &str, reason: String| refuse(path, Some(spec), value, reason);
    let unit = spec.unit;
    let number = |part: &str, what: &str| -> Result<f64, SweepError> {
        part.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| {
                bad(
                    text,
                    format!(
                        "{what} `{}` is not a finite number{}",
                        part.trim(),
                        if unit.is_empty() {
                            String::new()
                        } else {
                            format!(" ({unit})")
                        }
                    ),
                )
            })
    };
    if text.is_empty() {
        return Err(bad(
            text,
            "no values; give start:stop:step or a list a,b,c".into(),
        ));
    }
    let values: Vec<f64> = if text.contains(':') {
        let parts: Vec<&str> = text.split(':').collect();
        if parts.len() != 3 {
            return Err(bad(
                text,
                format!(
                    "expected start:stop:step with three numbers, got {} part(s)",
                    parts.len()
                ),
            ));
        }
        let start = number(parts[0], "start")?;
        let stop = number(parts[1], "stop")?;
        let step = number(parts[2], "step")?;
        if step <= 0.0 {
            return Err(bad(
                text,
                format!("step {} must be positive", with_unit(step, unit)),
            ));
        }
        if stop < start {
            return Err(bad(
                text,
                format!(
                    "stop {} is below start {}",
                    with_unit(stop, unit),
                    with_unit(start, unit)
                ),
            ));
        }
        let n = (stop - start) / step;
        if n + 1.0 > MAX_VALUES as f64 {
            return Err(bad(
                text,
                format!("{} values; at most {MAX_VALUES}", n.floor() + 1.0),
            ));
        }
        let k = n.round();
        if (n - k).abs() > 1e-9 * k.max(1.0) {
            return Err(bad(
                text,
                format!(
                    "stop − start = {} is not a whole number of {} steps; use stop {} or {}",
                    with_unit(tidy(stop - start), unit),
                    with_unit(step, unit),
                    tidy(start + n.floor() * step),
                    tidy(start + n.ceil() * step)
                ),
            ));
        }
        let k = k as usize;
        (0..=k)
            .map(|i| {
                if i == k {
                    stop
                } else {
                    tidy(start + i as f64 * step)
                }
            })
            .collect()
    } else {
        let v = text
            .split(',')
            .map(|p| number(p, "value"))
            .collect::<Result<Vec<f64>, _>>()?;
        if v.len() > MAX_VALUES {
            return Err(bad(
                text,
                format!("{} values; at most {MAX_VALUES}", v.len()),
            ));
        }
        for w in v.windows(2) {
            if w[1] <= w[0] {
                return Err(bad(
                    text,
                    format!(
                        "a list must be strictly increasing: {} follows {}",
                        w[1], w[0]
                    ),
                ));
            }
        }
        v
    };
    for &v in &values {
        let (lo, hi) = (
            spec.min.unwrap_or(f64::NEG_INFINITY),
            spec.max.unwrap_or(f64::INFINITY),
        );
        if spec.kind == Kind::Integer && v.fract() != 0.0 {
            return Err(bad(
                &format!("{v}"),
                format!("not a whole number; allowed: {}", allowed_text(spec)),
            ));
        }
        if v < lo || v > hi {
            return Err(bad(
                &with_unit(v, unit),
                format!("outside the field's range, {}", allowed_text(spec)),
            ));
        }
    }
    Ok(values.into_iter().map(VaryValue::Number).collect())
}

/// The flat index of a path under `flats.` (`flats.2.depth_m` → 2).
pub fn flat_index(path: &str) -> Option<usize> {
    path.strip_prefix("flats.")?.split('.').next()?.parse().ok()
}

/// Which size of a flat a path is, if any: `(index, "length_m" | "depth_m")`.
pub fn flat_size(path: &str) -> Option<(usize, &'static str)> {
    let i = flat_index(path)?;
    if path.ends_with(".length_m") {
        Some((i, "length_m"))
    } else if path.ends_with(".depth_m") {
        Some((i, "depth_m"))
    } else {
        None
    }
}

impl Vary {
    /// Checks the path and every value against `params`: a list item must exist (the map
    /// does not add flats), and each value must set (the core's `Params::set_text`).
    pub fn check_in(&self, params: &Params) -> Result<(), SweepError> {
        let spec = self.spec();
        if let Some(i) = flat_index(&self.path) {
            let n = params.flats.len();
            if i >= n {
                return Err(refuse(
                    &self.path,
                    spec.as_ref(),
                    "",
                    format!(
                        "flat {i} does not exist: the parameters have {n} flat{} ({}); add it first (e.g. --set flats.{i}.wheelset=2)",
                        if n == 1 { "" } else { "s" },
                        match n {
                            0 => "none".to_string(),
                            1 => "flats.0".to_string(),
                            _ => format!("flats.0 … flats.{}", n - 1),
                        }
                    ),
                ));
            }
        }
        for v in &self.values {
            let mut p = params.clone();
            p.set_text(&self.path, &v.text()).map_err(|e| {
                refuse(
                    &self.path,
                    spec.as_ref(),
                    &v.text(),
                    match e {
                        crate::params::ParamError::Set { reason, .. } => reason,
                        other => other.to_string(),
                    },
                )
            })?;
        }
        Ok(())
    }
}

/// How the other size of a varied flat size is obtained, for `map.json` and the docs: the
/// path set to 0 (derived by the shape) and the formula, or `None` when nothing is derived
/// (an `equivalent-dip` flat takes both sizes as given, or both sizes are varied).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DerivedSize {
    /// The size derived at every point (`flats.0.depth_m`), set to 0 so that the shape's rule
    /// gives it from the varied one.
    pub path: String,
    /// The rule, in words.
    pub rule: String,
}

/// The other size of flat `i` that is derived when `path` (a size of that flat) is varied
/// and `others` (the other varied paths) leave it free.
pub fn derived_size(params: &Params, path: &str, others: &[&str]) -> Option<DerivedSize> {
    let (i, field) = flat_size(path)?;
    let flat = params.flats.get(i)?;
    let other = if field == "length_m" {
        "depth_m"
    } else {
        "length_m"
    };
    let other_path = format!("flats.{i}.{other}");
    if others.contains(&other_path.as_str()) || flat.shape == FlatShape::EquivalentDip {
        return None;
    }
    let rule = match (flat.shape, field) {
        (FlatShape::Haversine, "length_m") => {
            "depth from the length, d = L²/(16R) (a haversine flat, Wu & Thompson 2002)"
        }
        (FlatShape::Haversine, _) => {
            "length from the depth, L = 4·√(R·d) (a haversine flat, Wu & Thompson 2002)"
        }
        (FlatShape::Chord, "length_m") => {
            "depth from the length, d = R − √(R² − L²/4) ≈ L²/(8R) (a chord flat)"
        }
        (FlatShape::Chord, _) => "length from the depth, L = 2·√(2Rd − d²) ≈ √(8Rd) (a chord flat)",
        (FlatShape::RoundedEdge, "length_m") => {
            "depth from the length, d = (R − r)(1 − cos β), sin β = L/(2R) (a rounded-edge flat)"
        }
        (FlatShape::RoundedEdge, _) => {
            "length from the depth, L = 2R·sin β, cos β = 1 − d/(R − r) (a rounded-edge flat)"
        }
        (FlatShape::EquivalentDip, _) => return None,
    };
    Some(DerivedSize {
        rule: format!("{rule}; {other_path} is set to 0 at every point, as the varied size leads"),
        path: other_path,
    })
}

/// The parameters of one point of a map: `params` with each varied path set to its value
/// (as a link sets it, checked against the field), and a varied flat size leading: the other
/// size of that flat set to 0, derived by the shape ([`derived_size`]). A flat whose depth is
/// given would otherwise refuse most varied lengths (a haversine flat is at least the chord
/// of its depth long; a chord flat's depth fixes its length).
pub fn params_for_point(
    params: &Params,
    vary: &[Vary],
    values: &[VaryValue],
) -> Result<Params, SweepError> {
    let mut p = params.clone();
    for (v, x) in vary.iter().zip(values) {
        p.set_text(&v.path, &x.text()).map_err(|e| {
            refuse(
                &v.path,
                v.spec().as_ref(),
                &x.text(),
                match e {
                    crate::params::ParamError::Set { reason, .. } => reason,
                    other => other.to_string(),
                },
            )
        })?;
    }
    let paths: Vec<&str> = vary.iter().map(|v| v.path.as_str()).collect();
    for v in vary {
        if let Some(d) = derived_size(&p, &v.path, &paths) {
            p.set_path(&d.path, "0")
                .map_err(|e| refuse(&d.path, None, "0", format!("cannot derive it: {e}")))?;
        }
    }
    Ok(p)
}

/// A field a map can vary, for the page's choice: every spec of the form except the speed,
/// list items by index for each flat of `params`.
#[derive(Debug, Clone, Serialize)]
pub struct VaryCandidate {
    /// Dotted path (`flats.0.length_m`).
    pub path: String,
    /// The form's group.
    pub group: String,
    /// The field's label (with `Flat N: ` before a flat's).
    pub label: String,
    /// Unit of the values.
    pub unit: String,
    /// `number`, `integer` or `choice`.
    pub kind: Kind,
    /// What the values may be: the range or the options.
    pub allowed: String,
    /// The value in `params`, as text.
    pub current: String,
}

/// The fields a map can vary with `params` (see [`VaryCandidate`]), in form order.
pub fn vary_candidates(params: &Params) -> Vec<VaryCandidate> {
    let tree = serde_json::to_value(params).unwrap_or_default();
    let current = |path: &str| -> String {
        let mut node = &tree;
        for part in path.split('.') {
            node = match node {
                serde_json::Value::Object(m) => m.get(part).unwrap_or(&serde_json::Value::Null),
                serde_json::Value::Array(a) => part
                    .parse::<usize>()
                    .ok()
                    .and_then(|i| a.get(i))
                    .unwrap_or(&serde_json::Value::Null),
                _ => &serde_json::Value::Null,
            };
        }
        match node {
            serde_json::Value::String(s) => s.clone(),
            other => other.to_string(),
        }
    };
    let mut out = Vec::new();
    for spec in Params::specs() {
        if spec.path == SPEED_PATH {
            continue;
        }
        let mut push = |path: String, label: String| {
            out.push(VaryCandidate {
                current: current(&path),
                path,
                group: spec.group.to_string(),
                label,
                unit: spec.unit.to_string(),
                kind: spec.kind,
                allowed: allowed_text(&spec),
            })
        };
        match spec.path.strip_prefix("flats[].") {
            Some(field) => {
                for i in 0..params.flats.len() {
                    push(
                        format!("flats.{i}.{field}"),
                        format!("Flat {}: {}", i + 1, spec.label),
                    );
                }
            }
            None => push(spec.path.clone(), spec.label.to_string()),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_lists_and_choices_read_in_the_fields_unit() {
        let v = parse_vary("flats.0.length_m=0.02:0.12:0.02").unwrap();
        let nums: Vec<f64> = v.values.iter().filter_map(VaryValue::as_f64).collect();
        assert_eq!(nums, vec![0.02, 0.04, 0.06, 0.08, 0.1, 0.12]);
        assert_eq!(v.text(), "flats.0.length_m=0.02,0.04,0.06,0.08,0.1,0.12");
        let v = parse_vary(" vehicle.body_mass_kg = 30000,40000 ").unwrap();
        assert_eq!(
            v.values,
            vec![VaryValue::Number(3e4), VaryValue::Number(4e4)]
        );
        let v = parse_vary("irregularity.kind=fra-4,german-low").unwrap();
        assert_eq!(v.values[1], VaryValue::Choice("german-low".into()));
        let v = parse_vary("flats.0.wheelset=1:4:1").unwrap();
        assert_eq!(v.values.len(), 4);
    }

    #[test]
    fn refusals_name_the_field_value_and_range() {
        let msg = |t: &str| parse_vary(t).unwrap_err().to_string();
        // Truth: the spec of flats[].length_m, 0 to 0.3 m (src/params/tree.rs).
        assert_eq!(
            msg("flats.0.length_m=0.1:0.5:0.2"),
            "vary flats.0.length_m (Length (0 = from depth), m) = 0.5 m: outside the field's range, 0 to 0.3 m"
        );
        assert!(msg("vehicle.mass=1,2").contains("not a parameter"));
        assert!(msg("simulation.speed_km_per_h=10,20").contains("--speeds"));
        assert!(msg("flats.0.length_m").contains("expected PATH=VALUES"));
        assert!(msg("flats.0.length_m=0.02:0.05:0.02").contains("use stop 0.04 or 0.06"));
        assert!(msg("flats.0.length_m=0.04,0.02").contains("strictly increasing"));
        assert!(msg("flats.0.wheelset=1.5").contains("not a whole number"));
        assert!(msg("track.rail_model=fe,steel").contains("one of fe, local, paper-zone"));
        assert!(msg("track.rail_model=fe,fe").contains("appears twice"));
        assert!(msg("flats.0.length_m=0:1:0.001").contains("at most 100"));
        let e = parse_vary("flats.1.depth_m=0.001")
            .unwrap()
            .check_in(&Params::default())
            .unwrap_err();
        assert!(e.to_string().contains("flat 1 does not exist"), "{e}");
    }

    #[test]
    fn a_varied_flat_size_leads_and_the_other_is_derived() {
        let p = Params::default(); // a haversine flat 1 mm deep, length from the depth
        let v = vec![parse_vary("flats.0.length_m=0.02,0.12").unwrap()];
        let q = params_for_point(&p, &v, &v[0].values[..1]).unwrap();
        assert_eq!((q.flats[0].length_m, q.flats[0].depth_m), (0.02, 0.0));
        let d = derived_size(&p, "flats.0.length_m", &["flats.0.length_m"]).unwrap();
        assert_eq!(d.path, "flats.0.depth_m");
        assert!(d.rule.contains("L²/(16R)"));
        // Both sizes varied: both as given; an equivalent dip: both as given.
        assert!(derived_size(&p, "flats.0.length_m", &["flats.0.depth_m"]).is_none());
        let mut dip = p.clone();
        dip.flats[0].shape = FlatShape::EquivalentDip;
        dip.flats[0].length_m = 0.02;
        assert!(derived_size(&dip, "flats.0.depth_m", &[]).is_none());
        let q = params_for_point(&dip, &v, &v[0].values[1..]).unwrap();
        assert_eq!((q.flats[0].length_m, q.flats[0].depth_m), (0.12, 0.001));
    }

    #[test]
    fn candidates_cover_the_form_but_the_speed() {
        let c = vary_candidates(&Params::default());
        assert!(c.iter().all(|x| x.path != SPEED_PATH));
        let l = c.iter().find(|x| x.path == "flats.0.length_m").unwrap();
        assert_eq!((l.unit.as_str(), l.current.as_str()), ("m", "0.0"));
        assert_eq!(l.allowed, "0 to 0.3 m");
        let k = c.iter().find(|x| x.path == "irregularity.kind").unwrap();
        assert_eq!(k.current, "none");
        assert_eq!(c.len(), Params::specs().len() - 1);
    }
}
