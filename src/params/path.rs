//! Setting one field of the tree by its dotted path (`flats.0.depth_m`): from the command
//! line's `--set` (any JSON value; the checks come after), from a link's text (read by the
//! field's spec and checked against its range at once, as the page reads a link), or back to
//! its default.

use super::spec::{shown, Kind, ParamSpec};
use super::{Flat, ParamError, Params};
use serde_json::Value;

impl Params {
    /// Sets one field by its dotted path (list items by index, e.g. `flats.0.depth_m`). The
    /// value is read as JSON where it parses (numbers, quoted strings), else as a bare string,
    /// and checked as [`Params::read_json`] checks that place of the tree: a number for a
    /// number, a whole number its field holds, one of the options, an object of named fields
    /// for a group or a flat, a list for `flats`. The ranges are checked later, with the rest
    /// (`Validate`).
    pub fn set_path(&mut self, path: &str, value: &str) -> Result<(), ParamError> {
        let parsed: Value =
            serde_json::from_str(value).unwrap_or_else(|_| Value::String(value.to_string()));
        self.set_value(path, parsed, true)
    }

    /// Puts `value` at `path` in the JSON form of the tree and reads the tree back; with
    /// `append`, an index one past the end of `flats` adds a default flat.
    fn set_value(&mut self, path: &str, value: Value, append: bool) -> Result<(), ParamError> {
        let err = |reason: String| ParamError::Set {
            path: path.to_string(),
            reason,
        };
        let mut tree = serde_json::to_value(&*self).map_err(|e| err(e.to_string()))?;
        let mut node = &mut tree;
        let parts: Vec<&str> = path.split('.').collect();
        if parts.iter().any(|p| p.is_empty()) {
            return Err(err("empty path component".into()));
        }
        for (k, part) in parts.iter().enumerate() {
            let last = k + 1 == parts.len();
            node = match node {
                Value::Object(map) => {
                    if *part == "measured" && k == 1 && parts[0] == "irregularity" {
                        map.entry("measured").or_insert(Value::Null);
                    }
                    if !map.contains_key(*part) {
                        let known: Vec<&str> = map.keys().map(|s| s.as_str()).collect();
                        return Err(err(format!(
                            "no field `{}` here; known fields: {}",
                            shown(part),
                            known.join(", ")
                        )));
                    }
                    map.get_mut(*part).expect("checked above")
                }
                Value::Array(items) => {
                    let idx: usize = part.parse().map_err(|_| {
                        err(format!("`{}` is not a list index (0, 1, …)", shown(part)))
                    })?;
                    let len = items.len();
                    if append && idx == len && !last {
                        // Appending a new item: start from the item defaults.
                        let template = if parts[0] == "flats" {
                            serde_json::to_value(Flat::default()).map_err(|e| err(e.to_string()))?
                        } else {
                            return Err(err(format!("index {idx} out of range (0..{len})")));
                        };
                        items.push(template);
                    }
                    items
                        .get_mut(idx)
                        .ok_or_else(|| err(format!("index {idx} out of range (0..{len})")))?
                }
                _ => {
                    return Err(err(format!(
                        "`{}` is below a field that holds one value",
                        shown(part)
                    )))
                }
            };
        }
        let value = Params::checked_at(path, value).map_err(|problems| {
            err(problems
                .iter()
                .map(|v| match Params::spec_of(&v.path) {
                    Some(spec) if v.path == path => {
                        format!("{} = {}: {}", spec.label, shown(&v.value), v.constraint)
                    }
                    _ => v.to_string(),
                })
                .collect::<Vec<_>>()
                .join("; "))
        })?;
        *node = value;
        *self = serde_json::from_value(tree).map_err(|e| err(e.to_string()))?;
        Ok(())
    }

    /// The spec of the field at `path`; list items by index (`flats.3.depth_m` is
    /// `flats[].depth_m`).
    pub fn spec_of(path: &str) -> Option<ParamSpec> {
        let generic = match path.split_once('.') {
            Some(("flats", rest)) => match rest.split_once('.') {
                Some((index, field)) if index.parse::<usize>().is_ok() => {
                    format!("flats[].{field}")
                }
                _ => return None,
            },
            _ => path.to_string(),
        };
        Params::specs().into_iter().find(|s| s.path == generic)
    }

    /// Sets the field at `path` from text as a link carries it: a number for a number or a
    /// whole number, one of the options for a choice, within the field's range; a list item
    /// must exist. The reason of a refusal is short (`not a parameter`, `not a number`,
    /// `not a whole number`, `below 1000`, `above 400`, `must be one of …`): the page names it
    /// beside the ignored entry of the link.
    pub fn set_text(&mut self, path: &str, text: &str) -> Result<(), ParamError> {
        let refuse = |reason: String| ParamError::Set {
            path: path.to_string(),
            reason,
        };
        let spec = Params::spec_of(path).ok_or_else(|| refuse("not a parameter".into()))?;
        if let Some(index) = path
            .strip_prefix("flats.")
            .and_then(|rest| rest.split('.').next())
            .and_then(|i| i.parse::<usize>().ok())
        {
            if index >= self.flats.len() {
                return Err(refuse("not a parameter".into()));
            }
        }
        let value = read_text(&spec, text).map_err(refuse)?;
        self.set_value(path, value, false)
    }

    /// Puts the default back at `path` (after its value was refused): a flat's field takes
    /// the default flat's, `flats` the default list, `irregularity.measured` (a file, which a
    /// link never carries) no profile and the default kind.
    pub fn reset_path(&mut self, path: &str) -> Result<(), ParamError> {
        let defaults = Params::default();
        match path {
            "flats" => self.flats = defaults.flats,
            "irregularity.measured" => {
                self.irregularity.measured = defaults.irregularity.measured;
                self.irregularity.kind = defaults.irregularity.kind;
            }
            _ => {
                let tree = serde_json::to_value(&defaults).map_err(|e| ParamError::Set {
                    path: path.to_string(),
                    reason: e.to_string(),
                })?;
                let item = serde_json::to_value(Flat::default()).map_err(|e| ParamError::Set {
                    path: path.to_string(),
                    reason: e.to_string(),
                })?;
                let mut node = &tree;
                for (k, part) in path.split('.').enumerate() {
                    node = match node {
                        Value::Object(map) => map.get(part),
                        Value::Array(items) => part
                            .parse::<usize>()
                            .ok()
                            .map(|i| items.get(i).unwrap_or(&item)),
                        _ => None,
                    }
                    .ok_or_else(|| ParamError::Set {
                        path: path.to_string(),
                        reason: format!("no default at part {} of the path", k + 1),
                    })?;
                }
                self.set_value(path, node.clone(), false)?;
            }
        }
        Ok(())
    }
}

/// The JSON value of `text` for the field of `spec`, or why it does not fit.
fn read_text(spec: &ParamSpec, text: &str) -> Result<Value, String> {
    if spec.kind == Kind::Choice {
        return if spec.options.contains(&text) {
            Ok(Value::from(text))
        } else {
            Err(format!("must be one of {}", spec.options.join(", ")))
        };
    }
    let v: f64 = text
        .trim()
        .parse()
        .ok()
        .filter(|v: &f64| v.is_finite())
        .ok_or("not a number")?;
    if spec.kind == Kind::Integer && v.fract() != 0.0 {
        return Err("not a whole number".into());
    }
    if let Some(min) = spec.min.filter(|&min| v < min) {
        return Err(format!("below {min}"));
    }
    if let Some(max) = spec.max.filter(|&max| v > max) {
        return Err(format!("above {max}"));
    }
    Ok(if spec.kind == Kind::Integer {
        Value::from(v as u64)
    } else {
        Value::from(v)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::RailModel;

    #[test]
    fn set_path_overrides_fields_and_list_items() {
        let mut p = Params::default();
        p.set_path("flats.0.depth_m", "0.002").unwrap();
        assert_eq!(p.flats[0].depth_m, 0.002);
        p.set_path("track.rail_model", "local").unwrap();
        assert_eq!(p.track.rail_model, RailModel::Local);
        p.set_path("flats.1.wheelset", "3").unwrap();
        assert_eq!(p.flats.len(), 2);
        assert_eq!(p.flats[1].wheelset, 3);
        assert!(p.set_path("vehicle.nonsense", "1").is_err());
        assert!(p.set_path("track.rail_model", "steel").is_err());
        assert!(p.set_path("flats.9.depth_m", "1").is_err());
    }

    #[test]
    fn link_text_is_read_by_the_spec_and_its_range() {
        // Truth: the ranges of the specs (Table 1 body mass 1000–200000 kg, speed 0–400
        // km/h), the choices of track.rail_model, the one default flat.
        let mut p = Params::default();
        p.set_text("simulation.speed_km_per_h", "60").unwrap();
        assert_eq!(p.simulation.speed_km_per_h, 60.0);
        p.set_text("irregularity.seed", "7").unwrap();
        assert_eq!(p.irregularity.seed, 7);
        p.set_text("track.rail_model", "local").unwrap();
        assert_eq!(p.track.rail_model, RailModel::Local);
        let reason = |p: &mut Params, path: &str, text: &str| match p.set_text(path, text) {
            Err(ParamError::Set { reason, .. }) => reason,
            other => panic!("{path}={text}: {other:?}"),
        };
        for (path, text, why) in [
            ("simulation.speed_km_per_h", "fast", "not a number"),
            ("vehicle.body_mass_kg", "5", "below 1000"),
            ("simulation.speed_km_per_h", "500", "above 400"),
            ("irregularity.seed", "1.5", "not a whole number"),
            (
                "track.rail_model",
                "steel",
                "must be one of fe, local, paper-zone",
            ),
            ("nonsense.x", "3", "not a parameter"),
            ("flats.1.depth_m", "0.002", "not a parameter"),
        ] {
            assert_eq!(reason(&mut p, path, text), why);
        }
        p.set_text("flats.0.depth_m", "0.002").unwrap();
        p.reset_path("flats.0.depth_m").unwrap();
        p.reset_path("simulation.speed_km_per_h").unwrap();
        p.reset_path("track.rail_model").unwrap();
        p.irregularity.kind = crate::params::IrregularityKind::Measured;
        p.reset_path("irregularity.measured").unwrap();
        p.irregularity.seed = 1;
        assert_eq!(p, Params::default());
    }
}
