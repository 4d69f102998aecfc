//! A measured vertical profile of each rail: the data type of `irregularity.measured`, its
//! CSV format `x_m,left_m,right_m` and its checks. Parameter data, not physics: the rail
//! profile the engine rolls over is built from it by `crate::model::irregularity`.

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Why a measured profile's data cannot be used.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MeasuredError {
    /// A line of the CSV text is malformed.
    #[error("measured profile, line {line}: {reason}")]
    Csv {
        /// Line number (1-based).
        line: usize,
        /// What is wrong.
        reason: String,
    },
    /// x does not increase strictly.
    #[error("measured profile, {at}: x = {x} m does not increase (previous x = {previous} m)")]
    NotIncreasing {
        /// Where ("line 7" or "row 5").
        at: String,
        /// The offending x.
        x: f64,
        /// The x before it.
        previous: f64,
    },
    /// A number is NaN or infinite.
    #[error("measured profile, {at}: {column} = {value} is not a finite number")]
    NotFinite {
        /// Where.
        at: String,
        /// Column name.
        column: &'static str,
        /// The value.
        value: f64,
    },
    /// Fewer than two rows, or columns of different lengths.
    #[error("measured profile: {0}")]
    Shape(String),
}

/// A measured vertical profile of each rail (m, positive downwards), at increasing `x_m`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeasuredProfile {
    /// Track positions (m), strictly increasing, any spacing.
    pub x_m: Vec<f64>,
    /// Left rail deviation (m).
    pub left_m: Vec<f64>,
    /// Right rail deviation (m).
    pub right_m: Vec<f64>,
    /// Where the profile was read from (a file name), if known: named in the reference that
    /// `summary.json` and `sweep.json` keep instead of the data ([`MeasuredProfile::reference`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<String>,
}

/// What `summary.json` and `sweep.json` keep of a measured profile instead of its data (a
/// profile of millions of rows is not copied into every output): where it came from, its
/// size, a hash of its numbers and their statistics.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MeasuredReference {
    /// The file it was read from, where known.
    pub source: Option<String>,
    /// Data rows.
    pub rows: usize,
    /// FNV-1a (64 bit) over the little-endian bits of every x, left and right value, row by
    /// row, as 16 hex digits: the same numbers give the same hash on every platform.
    pub fnv1a64: String,
    /// First and last x (m).
    pub x_first_m: f64,
    /// Last x (m).
    pub x_last_m: f64,
    /// Root mean square of the left rail's deviation over the rows (m).
    pub left_rms_m: f64,
    /// Root mean square of the right rail's deviation (m).
    pub right_rms_m: f64,
    /// Largest |deviation| of the left rail (m).
    pub left_max_abs_m: f64,
    /// Largest |deviation| of the right rail (m).
    pub right_max_abs_m: f64,
}

impl MeasuredProfile {
    /// The reference kept in the outputs instead of the data.
    pub fn reference(&self) -> MeasuredReference {
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        let n = self
            .x_m
            .len()
            .min(self.left_m.len())
            .min(self.right_m.len());
        for i in 0..n {
            for v in [self.x_m[i], self.left_m[i], self.right_m[i]] {
                for b in v.to_bits().to_le_bytes() {
                    h ^= u64::from(b);
                    h = h.wrapping_mul(0x0000_0100_0000_01b3);
                }
            }
        }
        let rms = |v: &[f64]| {
            if v.is_empty() {
                0.0
            } else {
                (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
            }
        };
        MeasuredReference {
            source: self.source.clone(),
            rows: n,
            fnv1a64: format!("{h:016x}"),
            x_first_m: self.x_m.first().copied().unwrap_or(0.0),
            x_last_m: self.x_m.last().copied().unwrap_or(0.0),
            left_rms_m: rms(&self.left_m),
            right_rms_m: rms(&self.right_m),
            left_max_abs_m: max_abs(&self.left_m),
            right_max_abs_m: max_abs(&self.right_m),
        }
    }

    /// The largest |deviation| of either rail (m), 0 without data.
    pub fn max_abs_m(&self) -> f64 {
        max_abs(&self.left_m).max(max_abs(&self.right_m))
    }

    /// Checks lengths, finiteness and strict increase of x (`row` numbers are 1-based).
    pub fn validate(&self) -> Result<(), MeasuredError> {
        let (n, l, r) = (self.x_m.len(), self.left_m.len(), self.right_m.len());
        if n != l || n != r {
            return Err(MeasuredError::Shape(format!(
                "x_m, left_m and right_m have different lengths ({n}, {l}, {r})"
            )));
        }
        if n < 2 {
            return Err(MeasuredError::Shape(format!(
                "{n} data rows; at least 2 are needed"
            )));
        }
        for i in 0..n {
            let at = || format!("row {}", i + 1);
            for (column, value) in [
                ("x_m", self.x_m[i]),
                ("left_m", self.left_m[i]),
                ("right_m", self.right_m[i]),
            ] {
                if !value.is_finite() {
                    return Err(MeasuredError::NotFinite {
                        at: at(),
                        column,
                        value,
                    });
                }
            }
            if i > 0 && self.x_m[i] <= self.x_m[i - 1] {
                return Err(MeasuredError::NotIncreasing {
                    at: at(),
                    x: self.x_m[i],
                    previous: self.x_m[i - 1],
                });
            }
        }
        Ok(())
    }
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// Parses CSV text `x_m,left_m,right_m` (an optional header line of exactly those names, blank
/// lines and `#` comments allowed; any spacing of x, strictly increasing).
pub fn parse_measured_csv(text: &str) -> Result<MeasuredProfile, MeasuredError> {
    // A UTF-8 byte-order mark (as some editors and spreadsheets write) is not content.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut m = MeasuredProfile {
        x_m: Vec::new(),
        left_m: Vec::new(),
        right_m: Vec::new(),
        source: None,
    };
    let mut header_allowed = true;
    for (k, raw) in text.lines().enumerate() {
        let line = k + 1;
        let t = raw.trim();
        if t.is_empty() || t.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = t.split(',').map(str::trim).collect();
        if header_allowed && fields.iter().any(|f| f.parse::<f64>().is_err()) {
            header_allowed = false;
            if fields != ["x_m", "left_m", "right_m"] {
                return Err(MeasuredError::Csv {
                    line,
                    reason: format!(
                        "expected the header `x_m,left_m,right_m` or numbers, found `{t}`"
                    ),
                });
            }
            continue;
        }
        header_allowed = false;
        if fields.len() != 3 {
            return Err(MeasuredError::Csv {
                line,
                reason: format!(
                    "expected 3 fields x_m,left_m,right_m, found {}",
                    fields.len()
                ),
            });
        }
        let mut v = [0.0; 3];
        for (j, (f, column)) in fields.iter().zip(["x_m", "left_m", "right_m"]).enumerate() {
            v[j] = f.parse::<f64>().map_err(|_| MeasuredError::Csv {
                line,
                reason: format!("{column} = `{f}` is not a number"),
            })?;
            if !v[j].is_finite() {
                return Err(MeasuredError::NotFinite {
                    at: format!("line {line}"),
                    column,
                    value: v[j],
                });
            }
        }
        if let Some(&prev) = m.x_m.last() {
            if v[0] <= prev {
                return Err(MeasuredError::NotIncreasing {
                    at: format!("line {line}"),
                    x: v[0],
                    previous: prev,
                });
            }
        }
        m.x_m.push(v[0]);
        m.left_m.push(v[1]);
        m.right_m.push(v[2]);
    }
    m.validate()?;
    Ok(m)
}
