//! Parameter specifications: the one source of truth for every field's default, unit,
//! limits, label, help text and source.
//!
//! Each group of the parameter tree is declared once with
//! [`param_group!`](crate::param_group); the macro generates the struct, its `Default`, the
//! list of [`ParamSpec`]s that the page builds its form from, and the per-field range checks
//! of `Params::field_violations`. No number is typed twice.

use serde::Serialize;
use serde_json::Value;
use std::fmt;

/// What kind of input a field takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Kind {
    /// A real number.
    Number,
    /// A whole number.
    Integer,
    /// One of a fixed set of strings.
    Choice,
}

/// The specification of one leaf field of the parameter tree.
#[derive(Debug, Clone, Serialize)]
pub struct ParamSpec {
    /// Dotted path, e.g. `vehicle.body_mass_kg`; list items use `[]`, e.g. `flats[].depth_m`.
    pub path: String,
    /// Group label as users think of it ("Vehicle masses and inertias", ...).
    pub group: &'static str,
    /// Short label for the form.
    pub label: &'static str,
    /// Unit in SI notation ("kg", "N/m", ... or "" for dimensionless): the unit of the
    /// tree, the link and every file.
    pub unit: &'static str,
    /// Unit in which the page shows and takes the value ("mm" for a flat's depth), the same
    /// as `unit` where engineers use the SI unit.
    pub display_unit: &'static str,
    /// Power of ten from `unit` to `display_unit`: display = SI × 10^`display_exponent` (3 for
    /// m → mm). A power of ten, so that the conversion is a shift of the decimal point and
    /// exact both ways ([`crate::params::display`]).
    pub display_exponent: i32,
    /// 10^`display_exponent`, the factor display = SI × factor, for readers that want it.
    pub display_factor: f64,
    /// Input kind.
    pub kind: Kind,
    /// The default value.
    pub default: Value,
    /// Smallest allowed value (numbers).
    pub min: Option<f64>,
    /// Largest allowed value (numbers).
    pub max: Option<f64>,
    /// Allowed values (choices).
    pub options: Vec<&'static str>,
    /// Help text: what the field means.
    pub help: &'static str,
    /// Where the default comes from.
    pub source: &'static str,
    /// The largest value the field's type holds (whole numbers: `u32::MAX`, `u64::MAX`),
    /// so that a reader refuses a number its field cannot hold before its range is checked.
    #[serde(skip)]
    pub type_max: Option<f64>,
}

/// One violated constraint: the field, the value given and what is allowed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Violation {
    /// Dotted path of the field (list items by index, e.g. `flats.0.depth_m`).
    pub path: String,
    /// The offending value as text.
    pub value: String,
    /// The constraint, e.g. `must be between 100 and 1000000 kg`.
    pub constraint: String,
    /// A value of the field that would satisfy the constraint, where one follows from it
    /// (the largest stable time step); the page offers it as a button.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub suggestion: Option<f64>,
}

impl fmt::Display for Violation {
    /// `path (label) = value: constraint`, the label where the path is a field's, the value
    /// shortened ([`shown`]).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", shown_path(&self.path))?;
        if let Some(spec) = crate::params::Params::spec_of(&self.path) {
            write!(f, " ({})", spec.label)?;
        }
        if !self.value.is_empty() {
            write!(f, " = {}", shown(&self.value))?;
        }
        write!(f, ": {}", self.constraint)
    }
}

/// A field type that can appear in a parameter group.
pub trait SpecValue: Sized {
    /// Input kind of this type.
    const KIND: Kind;
    /// The largest value of the type (whole numbers), `None` for the others.
    const TYPE_MAX: Option<f64> = None;
    /// Allowed values for choice types.
    fn options() -> Vec<&'static str> {
        Vec::new()
    }
    /// JSON form of a value.
    fn to_json(&self) -> Value;
    /// The constraint text when the value is outside the numeric limits, else `None`.
    fn range_violation(&self, min: f64, max: f64, unit: &str) -> Option<String>;
    /// Text form of the value for messages.
    fn describe(&self) -> String {
        self.to_json().to_string()
    }
}

/// The allowed range of a field, `between 1000 and 200000 kg` (the limits as Rust's `{}`
/// writes them).
pub fn range_text(min: f64, max: f64, unit: &str) -> String {
    let u = if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    };
    format!("must be between {min} and {max}{u}")
}

/// Longest piece of a given value that a message repeats: a longer one is cut (a 10 MB
/// string or a 400-digit number is not echoed whole).
pub const SHOWN_MAX: usize = 40;

/// A number for a message: as Rust's `{}` writes it where that is short (0, and magnitudes
/// from 1e-5 to below 1e16), else in exponent form (`1e308`, not 309 digits).
pub fn number_text(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || !x.is_finite() || (1e-5..1e16).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// A given text for a message: whole up to [`SHOWN_MAX`] characters, else its start and its
/// length (`7777777777…` (100000 characters)).
pub fn shown(text: &str) -> String {
    let n = text.chars().count();
    if n <= SHOWN_MAX {
        return text.to_string();
    }
    // Runs of one character are cut shorter still, so that no message holds a long run.
    let head: String = text.chars().take(SHOWN_MAX / 2).collect();
    let head = collapse_runs(&head);
    format!("{head}… ({n} characters)")
}

/// A dotted path for a message: whole where it is a field's or a flat's (some are longer than
/// [`SHOWN_MAX`]), else as [`shown`] cuts a given text.
pub fn shown_path(path: &str) -> String {
    let known = crate::params::Params::spec_of(path).is_some()
        || path
            .strip_prefix("flats.")
            .is_some_and(|i| i.parse::<usize>().is_ok());
    if known {
        path.to_string()
    } else {
        shown(path)
    }
}

/// `text` with every run of one character longer than eight cut to eight.
fn collapse_runs(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let (mut last, mut run) = (None, 0);
    for c in text.chars() {
        run = if Some(c) == last { run + 1 } else { 1 };
        last = Some(c);
        if run <= 8 {
            out.push(c);
        }
    }
    out
}

impl SpecValue for f64 {
    const KIND: Kind = Kind::Number;
    fn to_json(&self) -> Value {
        serde_json::Number::from_f64(*self)
            .map(Value::Number)
            .unwrap_or(Value::Null)
    }
    fn range_violation(&self, min: f64, max: f64, unit: &str) -> Option<String> {
        if !self.is_finite() {
            return Some(format!(
                "must be a finite number; {}",
                range_text(min, max, unit)
            ));
        }
        if *self < min || *self > max {
            return Some(range_text(min, max, unit));
        }
        None
    }
    fn describe(&self) -> String {
        super::display::number_text(*self)
    }
}

macro_rules! int_spec {
    ($($t:ty),*) => {$(
        impl SpecValue for $t {
            const KIND: Kind = Kind::Integer;
            const TYPE_MAX: Option<f64> = Some(<$t>::MAX as f64);
            fn to_json(&self) -> Value {
                Value::from(*self)
            }
            fn range_violation(&self, min: f64, max: f64, unit: &str) -> Option<String> {
                let v = *self as f64;
                if v < min || v > max {
                    return Some(range_text(min, max, unit));
                }
                None
            }
        }
    )*};
}
int_spec!(u32, u64, usize);

/// Declares a string-valued choice enum with its spelling, serde and [`SpecValue`].
///
/// Usage: `choice_enum! { /// doc
/// pub enum RailModel { /// doc
/// Fe = "fe", /// doc
/// Local = "local" } }`; the first variant is the default.
#[macro_export]
macro_rules! choice_enum {
    (
        $(#[$meta:meta])*
        pub enum $name:ident {
            $( $(#[$vmeta:meta])* $variant:ident = $text:literal ),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
        pub enum $name {
            $( $(#[$vmeta])* #[serde(rename = $text)] $variant ),+
        }

        impl $name {
            /// Every variant, in declaration order.
            pub const ALL: &'static [$name] = &[$($name::$variant),+];
            /// The spelling used in JSON, the URL and the command line.
            pub fn as_str(&self) -> &'static str {
                match self { $($name::$variant => $text),+ }
            }
        }

        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.as_str())
            }
        }

        impl $crate::params::spec::SpecValue for $name {
            const KIND: $crate::params::spec::Kind = $crate::params::spec::Kind::Choice;
            fn options() -> Vec<&'static str> {
                vec![$($text),+]
            }
            fn to_json(&self) -> serde_json::Value {
                serde_json::Value::from(self.as_str())
            }
            fn range_violation(&self, _min: f64, _max: f64, _unit: &str) -> Option<String> {
                None
            }
        }
    };
}

/// Declares one group of the parameter tree.
///
/// Every field carries its default, unit (optionally the unit the page shows it in,
/// `display "mm" 3`: the display unit and the power of ten from the unit to it), limits,
/// label, help and source; the macro emits the
/// struct (serde, `deny_unknown_fields`), `Default`, `specs(prefix)` and
/// `push_range_violations(prefix, out)`.
/// Fields listed under `extra` are serialized but have no form spec (e.g. imported data).
#[macro_export]
macro_rules! param_group {
    (@first $x:expr $(, $rest:expr)* $(,)?) => { $x };
    (
        $(#[$meta:meta])*
        pub struct $name:ident [$group:literal] {
            $(
                $(#[doc = $doc:literal])*
                $field:ident : $ty:ty = $default:expr ,
                    label $label:literal , unit $unit:literal ,
                    $( display $dunit:literal $dexp:literal , )?
                    range [$min:expr , $max:expr] ,
                    source $source:literal ;
            )*
        }
        $( extra {
            $( $(#[$xmeta:meta])* $xfield:ident : $xty:ty = $xdefault:expr ; )*
        } )?
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
        #[serde(deny_unknown_fields, default)]
        pub struct $name {
            $( $(#[doc = $doc])* pub $field: $ty, )*
            $( $( $(#[$xmeta])* pub $xfield: $xty, )* )?
        }

        impl Default for $name {
            fn default() -> Self {
                Self {
                    $( $field: $default, )*
                    $( $( $xfield: $xdefault, )* )?
                }
            }
        }

        impl $name {
            /// Group label shown in the form.
            pub const GROUP: &'static str = $group;

            /// Specifications of the fields, with paths under `prefix`.
            pub fn specs(prefix: &str) -> Vec<$crate::params::spec::ParamSpec> {
                use $crate::params::spec::SpecValue;
                let d = Self::default();
                vec![$(
                    $crate::params::spec::ParamSpec {
                        path: format!("{}.{}", prefix, stringify!($field)),
                        group: $group,
                        label: $label,
                        unit: $unit,
                        display_unit: $crate::param_group!(@first $($dunit,)? $unit),
                        display_exponent: $crate::param_group!(@first $($dexp,)? 0),
                        display_factor: $crate::params::display::factor($crate::param_group!(@first $($dexp,)? 0)),
                        kind: <$ty as SpecValue>::KIND,
                        default: d.$field.to_json(),
                        min: match <$ty as SpecValue>::KIND {
                            $crate::params::spec::Kind::Choice => None,
                            _ => Some(($min) as f64),
                        },
                        max: match <$ty as SpecValue>::KIND {
                            $crate::params::spec::Kind::Choice => None,
                            _ => Some(($max) as f64),
                        },
                        options: <$ty as SpecValue>::options(),
                        help: concat!($($doc, " ",)*).trim_ascii(),
                        source: $source,
                        type_max: <$ty as SpecValue>::TYPE_MAX,
                    },
                )*]
            }

            /// The range violations of every field, appended to `out` with paths under
            /// `prefix`.
            pub fn push_range_violations(&self, prefix: &str, out: &mut Vec<$crate::params::spec::Violation>) {
                use $crate::params::spec::SpecValue;
                $(
                    if let Some(c) = self.$field.range_violation(($min) as f64, ($max) as f64, $unit) {
                        out.push($crate::params::spec::Violation {
                            suggestion: None,
                            path: format!("{}.{}", prefix, stringify!($field)),
                            value: self.$field.describe(),
                            constraint: c,
                        });
                    }
                )*
            }
        }
    };
}
