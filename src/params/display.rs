//! Numbers as people read and type them: the display unit of each field (its spec's
//! `display_unit`, a power of ten from the SI unit: a flat's depth in mm), exact conversions
//! both ways, number texts without 17-digit or 300-digit echoes, and a violation told with the
//! field's label in its display unit.
//!
//! The tree, the link and every file stay in SI; only the page's fields and messages use the
//! display units. A conversion by a power of ten is a shift of the decimal point of the
//! shortest text that reads back as the number, so that SI → display → SI gives the same bits:
//! a depth of 0.0221 m shows as 22.1 mm and reads back as 0.0221 m, not 0.022099999999999998.

use super::spec::{ParamSpec, Violation};
use super::Params;
use serde::Serialize;

/// 10^`exponent`, exactly as the decimal literal `1e<exponent>` reads.
pub fn factor(exponent: i32) -> f64 {
    format!("1e{exponent}").parse().unwrap_or(f64::NAN)
}

/// Plain decimals within this range of magnitudes, exponent form (`2.5e-5`, `1e300`) outside.
const PLAIN: std::ops::Range<i32> = -4..9;

/// The digits and the decimal exponent of the shortest text that reads back as `x` (finite,
/// not zero): `x = ±d₁.d₂d₃… × 10^e`.
fn digits(x: f64) -> (bool, String, i32) {
    let text = format!("{:e}", x.abs());
    let (mantissa, exponent) = text.split_once('e').expect("{:e} has an exponent");
    let e: i32 = exponent.parse().expect("{:e} writes an integer exponent");
    (x < 0.0, mantissa.replace('.', ""), e)
}

/// `±d₁.d₂… × 10^e` as text: plain decimals for e in [`PLAIN`], else `d₁.d₂…e<e>`.
fn render(negative: bool, digits: &str, e: i32) -> String {
    let sign = if negative { "-" } else { "" };
    let n = digits.len() as i32;
    let body = if !PLAIN.contains(&e) {
        match digits.split_at(1) {
            (first, "") => format!("{first}e{e}"),
            (first, rest) => format!("{first}.{rest}e{e}"),
        }
    } else if e >= 0 {
        if n > e + 1 {
            let (int, frac) = digits.split_at((e + 1) as usize);
            format!("{int}.{frac}")
        } else {
            format!("{digits}{}", "0".repeat((e + 1 - n) as usize))
        }
    } else {
        format!("0.{}{digits}", "0".repeat((-e - 1) as usize))
    };
    format!("{sign}{body}")
}

/// `x` as the shortest text that reads back as it, in plain decimals for ordinary magnitudes
/// (1e-4 up to 1e9) and in exponent form beyond (`2.5e-5`, `1e300`); `NaN`, `inf`, `-inf`.
pub fn number_text(x: f64) -> String {
    to_display_text(x, 0)
}

/// The SI value `si` in a display unit 10^`exponent` times smaller (3: m → mm), as text
/// ([`number_text`]'s form): the decimal point of its shortest text moved, so that
/// [`from_display_text`] gives `si` back bit for bit.
pub fn to_display_text(si: f64, exponent: i32) -> String {
    if si.is_nan() {
        return "NaN".into();
    }
    if si.is_infinite() {
        return if si > 0.0 { "inf" } else { "-inf" }.into();
    }
    if si == 0.0 {
        return "0".into();
    }
    let (negative, d, e) = digits(si);
    render(negative, &d, e + exponent)
}

/// The SI value of a number typed in a display unit 10^`exponent` times smaller: the text
/// read as a decimal with its exponent lowered by `exponent` (exact: the nearest f64 to the
/// decimal typed). `None` for a text that is not a finite number.
pub fn from_display_text(text: &str, exponent: i32) -> Option<f64> {
    let t = text.trim();
    let typed: f64 = t.parse().ok()?;
    if !typed.is_finite() || t.contains(['x', 'X', '_']) {
        return None;
    }
    let (mantissa, e) = match t.split_once(['e', 'E']) {
        Some((m, e)) => (m, e.parse::<i32>().ok()?),
        None => (t, 0),
    };
    let si: f64 = format!("{mantissa}e{}", e.checked_sub(exponent)?)
        .parse()
        .ok()?;
    si.is_finite().then_some(si)
}

/// A violation as the page tells it: the field's label (a flat's with its number), the value
/// and the constraint in the field's display unit where the constraint is the field's own
/// range.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Explained {
    /// Dotted path of the field (`flats.0.depth_m`), for the link to it.
    pub path: String,
    /// The field's label as the form shows it: `Flat 1: Depth (0 = from length)`, `Wheel
    /// flats` for the list.
    pub label: String,
    /// The value given, in the display unit with the unit: `20 mm`; as the core gave it where
    /// it is not a number.
    pub value: String,
    /// The constraint: the field's range in its display unit (`must be between 0 and 10 mm`),
    /// else the core's text.
    pub constraint: String,
    /// A value that would do (the largest stable time step), in the display unit.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub suggestion: Option<String>,
}

fn with_unit(text: String, unit: &str) -> String {
    if unit.is_empty() {
        text
    } else {
        format!("{text} {unit}")
    }
}

/// The label of the field at `path` as the form shows it, with the flat's number for a flat.
pub fn field_label(path: &str, spec: &ParamSpec) -> String {
    match path.strip_prefix("flats.").and_then(|r| r.split_once('.')) {
        Some((index, _)) => match index.parse::<usize>() {
            Ok(i) => format!("Flat {}: {}", i + 1, spec.label),
            Err(_) => spec.label.to_string(),
        },
        None => spec.label.to_string(),
    }
}

/// Labels of the paths a violation can name that are not fields of the specs.
const OTHER_LABELS: [(&str, &str); 2] = [
    ("irregularity.measured", "Measured profile (CSV)"),
    ("flats", "Wheel flats"),
];

impl Params {
    /// `v` told in the field's label and display unit ([`Explained`]).
    pub fn explain(v: &Violation) -> Explained {
        let Some(spec) = Params::spec_of(&v.path) else {
            let label = OTHER_LABELS
                .iter()
                .find(|(p, _)| *p == v.path)
                .map_or(v.path.as_str(), |(_, l)| l);
            return Explained {
                path: v.path.clone(),
                label: label.to_string(),
                value: v.value.clone(),
                constraint: v.constraint.clone(),
                suggestion: v.suggestion.map(number_text),
            };
        };
        let exponent = spec.display_exponent;
        let shown = |x: f64| with_unit(to_display_text(x, exponent), spec.display_unit);
        let value = match v.value.trim().parse::<f64>() {
            Ok(x) => shown(x),
            Err(_) => v.value.clone(),
        };
        // The field's own range, as the core words it in SI, is told in the display unit.
        let constraint = match (spec.min, spec.max) {
            (Some(lo), Some(hi)) if v.constraint == super::spec::range_text(lo, hi, spec.unit) => {
                format!(
                    "must be between {} and {}",
                    to_display_text(lo, exponent),
                    shown(hi)
                )
            }
            _ => v.constraint.clone(),
        };
        Explained {
            label: field_label(&v.path, &spec),
            path: v.path.clone(),
            value,
            constraint,
            suggestion: v.suggestion.map(|x| to_display_text(x, exponent)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conversions_are_shifts_of_the_decimal_point_and_exact_both_ways() {
        // Truth: the decimal texts, typed out.
        assert_eq!(to_display_text(0.001, 3), "1");
        assert_eq!(to_display_text(0.0221, 3), "22.1");
        assert_eq!(
            to_display_text(0.022525000000000003, 3),
            "22.525000000000003"
        );
        assert_eq!(to_display_text(0.3, 3), "300");
        assert_eq!(to_display_text(-0.00015, 3), "-0.15");
        assert_eq!(to_display_text(0.0, 3), "0");
        assert_eq!(from_display_text("22.1", 3), Some(0.0221));
        assert_eq!(from_display_text(" 2.21e1 ", 3), Some(0.0221));
        assert_eq!(from_display_text("1", 3), Some(0.001));
        assert_eq!(from_display_text("-0.15", 3), Some(-0.00015));
        for bad in ["", "mm", "1,5", "inf", "NaN", "1e999", "0x10"] {
            assert_eq!(from_display_text(bad, 3), None, "{bad}");
        }
        // SI → display → SI gives the same bits, where multiplying by 1e3 and dividing
        // would not (0.0221 · 1e3 = 22.099999999999998).
        for &x in &[
            0.0221,
            0.001,
            0.0845,
            1.0 / 3.0,
            0.1 + 0.2,
            7.3e-5,
            123.456,
            1e-9,
        ] {
            for exp in [-3, 0, 3, 6] {
                let back = from_display_text(&to_display_text(x, exp), exp).unwrap();
                assert_eq!(back.to_bits(), x.to_bits(), "{x} at 10^{exp}");
            }
        }
        assert_eq!(factor(3), 1000.0);
        assert_eq!(factor(-3), 0.001);
    }

    #[test]
    fn numbers_read_without_long_echoes() {
        assert_eq!(number_text(1e300), "1e300");
        assert_eq!(number_text(2.5e-5), "2.5e-5");
        assert_eq!(number_text(38000.0), "38000");
        assert_eq!(number_text(0.4505), "0.4505");
        assert_eq!(number_text(1.2e7), "12000000");
        assert_eq!(number_text(-3.0), "-3");
        assert_eq!(number_text(f64::NAN), "NaN");
    }

    #[test]
    fn a_violation_is_told_with_the_label_in_the_display_unit() {
        let mut p = Params::default();
        p.flats[0].depth_m = 0.02;
        let v = p
            .field_violations()
            .into_iter()
            .find(|v| v.path == "flats.0.depth_m")
            .unwrap();
        let e = Params::explain(&v);
        assert_eq!(e.label, "Flat 1: Depth (0 = from length)");
        assert_eq!(e.value, "20 mm");
        assert_eq!(e.constraint, "must be between 0 and 10 mm");
        let s = Params::explain(&Violation {
            path: "simulation.speed_km_per_h".into(),
            value: "1e300".into(),
            constraint: "must be between 0 and 400 km/h".into(),
            suggestion: None,
        });
        assert_eq!(
            (s.label.as_str(), s.value.as_str()),
            ("Speed", "1e300 km/h")
        );
        let o = Params::explain(&Violation {
            path: "flats".into(),
            value: "33 flats".into(),
            constraint: "at most 32 flats".into(),
            suggestion: None,
        });
        assert_eq!(
            (o.label.as_str(), o.value.as_str()),
            ("Wheel flats", "33 flats")
        );
    }

    #[test]
    fn display_units_are_powers_of_ten_of_the_si_unit() {
        // The fields engineers read in mm: a flat's depth, length and edge radius.
        for s in Params::specs() {
            assert_eq!(s.display_factor, factor(s.display_exponent), "{}", s.path);
            let mm = [
                "flats[].depth_m",
                "flats[].length_m",
                "flats[].edge_radius_m",
            ];
            if mm.contains(&s.path.as_str()) {
                assert_eq!((s.unit, s.display_unit, s.display_exponent), ("m", "mm", 3));
            } else {
                assert_eq!(
                    (s.display_unit, s.display_exponent),
                    (s.unit, 0),
                    "{}",
                    s.path
                );
            }
        }
    }
}
