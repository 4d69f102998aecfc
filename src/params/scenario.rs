//! A run's parameters in a few words, for chart titles, file names and the comparison of two
//! runs: [`Params::scenario`] names the speed, the flats, the rail model and the track
//! (`80 km/h, 1 mm flat, fe rail, even track`, file names `80kmh-1mm-fe-even`), and
//! [`compare_labels`] says what differs between two parameter sets
//! (`A: 80 km/h, 1 mm · B: 120 km/h, 2 mm`), each value in its field's display unit.

use super::display::to_display_text;
use super::spec::{Kind, ParamSpec};
use super::{IrregularityKind, Params};
use serde::Serialize;
use serde_json::Value;

/// A run's parameters in a few words.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Scenario {
    /// For titles: `80 km/h, 1 mm flat, fe rail, even track`.
    pub text: String,
    /// For file names (letters, digits, `.` and `-`): `80kmh-1mm-fe-even`.
    pub slug: String,
}

/// What differs between two parameter sets, each side in a few words.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct CompareLabels {
    /// `A: 80 km/h, 1 mm`.
    pub a: String,
    /// `B: 120 km/h, 2 mm`.
    pub b: String,
    /// Both: `A: 80 km/h, 1 mm · B: 120 km/h, 2 mm`, or that they are the same.
    pub text: String,
    /// The dotted paths of the fields that differ (`flats.n` for the number of flats).
    pub fields: Vec<String>,
}

const SPEED: &str = "simulation.speed_km_per_h";

/// Differences named before the rest are summed up as "+N more".
const NAMED: usize = 3;

fn mm(depth_m: f64) -> String {
    to_display_text(depth_m, 3)
}

fn flats_text(p: &Params) -> (String, String) {
    let depth = |f: &super::Flat| {
        if f.depth_m > 0.0 {
            format!("{} mm", mm(f.depth_m))
        } else {
            format!("{} mm long", mm(f.length_m))
        }
    };
    match p.flats.as_slice() {
        [] => ("no flat".into(), "round".into()),
        [f] => (
            format!("{} flat", depth(f)),
            depth(f).replace(" long", "L").replace(' ', ""),
        ),
        many => (
            format!(
                "{} flats ({})",
                many.len(),
                many.iter().map(depth).collect::<Vec<_>>().join(", ")
            ),
            format!("{}flats", many.len()),
        ),
    }
}

impl Params {
    /// The speed, the flats, the rail model and the track in a few words ([`Scenario`]).
    pub fn scenario(&self) -> Scenario {
        let speed = to_display_text(self.simulation.speed_km_per_h, 0);
        let (flats, flats_slug) = flats_text(self);
        let rail = self.track.rail_model.as_str();
        let track = match self.irregularity.kind {
            IrregularityKind::None => "even".to_string(),
            k => k.as_str().to_string(),
        };
        let text = format!("{speed} km/h, {flats}, {rail} rail, {track} track");
        let slug: String = format!("{speed}kmh-{flats_slug}-{rail}-{track}")
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || c == '.' || c == '-' {
                    c.to_ascii_lowercase()
                } else {
                    '-'
                }
            })
            .collect();
        Scenario { text, slug }
    }
}

/// The value of `spec`'s field as a label shows it: `80 km/h`, `2 mm`, `german-low`, `seed 7`.
fn value_text(spec: &ParamSpec, v: &Value) -> String {
    match (spec.kind, v) {
        (Kind::Choice, Value::String(s)) => s.clone(),
        (_, Value::Number(n)) => {
            let x = to_display_text(n.as_f64().unwrap_or(f64::NAN), spec.display_exponent);
            if spec.display_unit.is_empty() {
                format!("{} {x}", spec.label.to_lowercase())
            } else {
                format!("{x} {}", spec.display_unit)
            }
        }
        (_, other) => other.to_string(),
    }
}

fn leaf<'a>(tree: &'a Value, path: &str) -> Option<&'a Value> {
    path.split('.').try_fold(tree, |node, k| match node {
        Value::Array(items) => items.get(k.parse::<usize>().ok()?),
        _ => node.get(k),
    })
}

/// What differs between `a` and `b`, the speed first, then field by field in form order
/// ([`CompareLabels`]).
pub fn compare_labels(a: &Params, b: &Params) -> CompareLabels {
    let (ta, tb) = (
        serde_json::to_value(a).unwrap_or(Value::Null),
        serde_json::to_value(b).unwrap_or(Value::Null),
    );
    let mut fields = Vec::new();
    let mut sides = (Vec::new(), Vec::new());
    let mut differ = |path: String, va: String, vb: String| {
        fields.push(path);
        sides.0.push(va);
        sides.1.push(vb);
    };
    for spec in Params::specs() {
        match spec.path.strip_prefix("flats[].") {
            None => {
                let (x, y) = (leaf(&ta, &spec.path), leaf(&tb, &spec.path));
                if x != y {
                    let show = |v: Option<&Value>| v.map_or("–".into(), |v| value_text(&spec, v));
                    differ(spec.path.clone(), show(x), show(y));
                }
            }
            Some(_) if spec.path != "flats[].wheelset" => {}
            Some(_) => {
                // The flats, once, where their list comes in the form.
                if a.flats.len() != b.flats.len() {
                    let n = |p: &Params| match p.flats.len() {
                        1 => "1 flat".to_string(),
                        k => format!("{k} flats"),
                    };
                    differ("flats.n".into(), n(a), n(b));
                }
                for i in 0..a.flats.len().min(b.flats.len()) {
                    for s in Params::specs() {
                        let Some(key) = s.path.strip_prefix("flats[].") else {
                            continue;
                        };
                        let path = format!("flats.{i}.{key}");
                        let (x, y) = (leaf(&ta, &path), leaf(&tb, &path));
                        if x != y {
                            let show = |v: Option<&Value>| {
                                let t = v.map_or("–".into(), |v| value_text(&s, v));
                                if a.flats.len().max(b.flats.len()) > 1 {
                                    format!("flat {}: {t}", i + 1)
                                } else {
                                    t
                                }
                            };
                            differ(path, show(x), show(y));
                        }
                    }
                }
            }
        }
    }
    // The speed first (what a comparison is most often about), then the form's order.
    if let Some(i) = fields.iter().position(|f| f == SPEED) {
        let f = fields.remove(i);
        fields.insert(0, f);
        let x = sides.0.remove(i);
        sides.0.insert(0, x);
        let y = sides.1.remove(i);
        sides.1.insert(0, y);
    }
    let join = |list: &[String]| {
        let mut text = list[..list.len().min(NAMED)].join(", ");
        if list.len() > NAMED {
            text.push_str(&format!(" +{} more", list.len() - NAMED));
        }
        text
    };
    if fields.is_empty() {
        let s = b.scenario().text;
        return CompareLabels {
            a: format!("A: {s}"),
            b: format!("B: {s}"),
            text: format!("A and B have the same parameters ({s})"),
            fields,
        };
    }
    let (la, lb) = (
        format!("A: {}", join(&sides.0)),
        format!("B: {}", join(&sides.1)),
    );
    CompareLabels {
        text: format!("{la} · {lb}"),
        a: la,
        b: lb,
        fields,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_scenario_names_speed_flat_rail_and_track() {
        let s = Params::default().scenario();
        // Table 1 defaults: 80 km/h, one 1 mm flat, fe rails, even track.
        assert_eq!(s.text, "80 km/h, 1 mm flat, fe rail, even track");
        assert_eq!(s.slug, "80kmh-1mm-fe-even");
        let p = Params::preset("paper-rough").unwrap();
        assert_eq!(p.scenario().slug, "80kmh-1mm-paper-zone-german-low");
        let mut q = Params::default();
        q.flats.clear();
        q.simulation.speed_km_per_h = 62.5;
        assert_eq!(q.scenario().text, "62.5 km/h, no flat, fe rail, even track");
    }

    #[test]
    fn compare_labels_say_what_differs_in_display_units() {
        let a = Params::default();
        let mut b = Params::default();
        b.simulation.speed_km_per_h = 120.0;
        b.flats[0].depth_m = 0.002;
        let l = compare_labels(&a, &b);
        assert_eq!(l.text, "A: 80 km/h, 1 mm · B: 120 km/h, 2 mm");
        assert_eq!(l.fields, ["simulation.speed_km_per_h", "flats.0.depth_m"]);
        let mut c = b.clone();
        c.irregularity.seed = 7;
        c.track.rail_model = crate::params::RailModel::Local;
        c.flats.push(c.flats[0].clone());
        let l = compare_labels(&a, &c);
        assert_eq!(l.a, "A: 80 km/h, fe, 1 flat +2 more");
        assert_eq!(l.b, "B: 120 km/h, local, 2 flats +2 more");
        assert_eq!(l.fields.len(), 5);
        let same = compare_labels(&a, &a);
        assert!(same.text.starts_with("A and B have the same parameters"));
    }
}
