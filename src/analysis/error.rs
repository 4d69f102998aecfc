//! The typed error of the analysis module and the input checks shared by every analysis:
//! non-empty, finite, uniformly sampled signals, long enough for one window and sampled fast
//! enough for the frequency band.

use thiserror::Error;

/// Relative tolerance on the time step: a step that differs from the mean step by more than
/// this fraction of it makes the time column non-uniform.
pub const TIME_STEP_TOLERANCE: f64 = 0.01;

/// Everything that can go wrong in an analysis; each variant carries the numbers that explain it.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum AnalysisError {
    /// No samples at all.
    #[error("empty input: the signal has no samples")]
    EmptyInput,
    /// The time and value columns differ in length.
    #[error("length mismatch: {time} time samples but {values} values")]
    LengthMismatch {
        /// Number of time samples.
        time: usize,
        /// Number of values.
        values: usize,
    },
    /// A NaN or infinite number in the input.
    #[error("non-finite {what} at sample {index}: {}", num(*.value))]
    NonFinite {
        /// Which input holds it (`time`, `values`, a parameter name).
        what: &'static str,
        /// Zero-based sample index.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// Time does not increase by a constant step.
    #[error(
        "non-uniform time at sample {index}: step {} s differs from the mean step {} s by more \
         than {}%",
        num(*.step_s),
        num(*.mean_step_s),
        TIME_STEP_TOLERANCE * 100.0
    )]
    NonUniformTime {
        /// Zero-based index of the sample that ends the bad step.
        index: usize,
        /// The step found there, s.
        step_s: f64,
        /// The mean step over the record, s.
        mean_step_s: f64,
    },
    /// The time column does not increase (a reversed or unordered record).
    #[error(
        "the time column (time_s) does not increase at sample {index}: {} s follows {} s (time must \
         increase by a constant step; is the record reversed or out of order?)",
        num(*.time_s),
        num(*.previous_s)
    )]
    TimeNotIncreasing {
        /// Zero-based index of the sample whose time is not above the one before.
        index: usize,
        /// Its time, s.
        time_s: f64,
        /// The time before it, s.
        previous_s: f64,
    },
    /// Every sample has the same time.
    #[error(
        "the time column (time_s) is constant ({} s in all {samples} samples): time must increase by a \
         constant step",
        num(*.time_s)
    )]
    TimeConstant {
        /// The one time, s.
        time_s: f64,
        /// Samples.
        samples: usize,
    },
    /// The signal is shorter than one analysis window.
    #[error(
        "signal too short: {samples} samples ({} s) but one window needs {window_samples} \
         samples ({} s)",
        num(*.duration_s),
        num(*.window_s)
    )]
    TooShort {
        /// Samples available.
        samples: usize,
        /// Duration of the record, s (number of samples × step).
        duration_s: f64,
        /// Samples one window needs.
        window_samples: usize,
        /// Window length asked for, s.
        window_s: f64,
    },
    /// The Nyquist frequency is below the top of the analysis band.
    #[error(
        "sampling too slow: fs = {} Hz gives a Nyquist frequency of {} Hz, below the band top \
         {} Hz",
        num(*.fs_hz),
        num(*.nyquist_hz),
        num(*.band_top_hz)
    )]
    SamplingTooSlow {
        /// Sampling frequency, Hz.
        fs_hz: f64,
        /// fs / 2, Hz.
        nyquist_hz: f64,
        /// Upper edge of the requested band, Hz.
        band_top_hz: f64,
    },
    /// No spectral line falls inside the band.
    #[error(
        "no spectral line in the band {}–{} Hz at a resolution of {} Hz",
        num(*.low_hz),
        num(*.high_hz),
        num(*.resolution_hz)
    )]
    NoLinesInBand {
        /// Lower band edge, Hz.
        low_hz: f64,
        /// Upper band edge, Hz.
        high_hz: f64,
        /// Line spacing, Hz.
        resolution_hz: f64,
    },
    /// An option outside its allowed range.
    #[error("invalid parameter {name} = {}: must be {constraint}", num(*.value))]
    InvalidParameter {
        /// Parameter name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The constraint it breaks.
        constraint: &'static str,
    },
    /// A name (direction, form, weighting) that is not known.
    #[error("unknown {what} '{given}': expected one of {expected}")]
    UnknownName {
        /// What kind of name.
        what: &'static str,
        /// The text given.
        given: String,
        /// The accepted names.
        expected: &'static str,
    },
    /// A CSV column that is not in the header.
    #[error("column '{column}' not found; available columns: {available}")]
    MissingColumn {
        /// The column asked for.
        column: String,
        /// The header's columns, comma separated.
        available: String,
    },
    /// A CSV cell that is not a number.
    #[error("bad number '{text}' in column '{column}' on line {line}")]
    BadNumber {
        /// One-based line number in the file.
        line: usize,
        /// Column name.
        column: String,
        /// The cell's text.
        text: String,
    },
    /// A CSV row with too few cells.
    #[error("line {line} has {found} cells, the header has {expected}")]
    RaggedRow {
        /// One-based line number in the file.
        line: usize,
        /// Cells in the header.
        expected: usize,
        /// Cells found on the line.
        found: usize,
    },
    /// The input is finite but so large that the result overflows.
    #[error("{what} is not finite: the input values are too large (overflow)")]
    ResultNotFinite {
        /// Which result.
        what: &'static str,
    },
    /// The FFT library refused a buffer (a bug, reported rather than panicking).
    #[error("internal FFT error: {0}")]
    Fft(String),
}

impl From<realfft::FftError> for AnalysisError {
    fn from(e: realfft::FftError) -> Self {
        AnalysisError::Fft(e.to_string())
    }
}

/// A number for a message: as `{}` writes it where that is short, in exponent form beyond
/// (`1e308`, not 309 digits).
fn num(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || !x.is_finite() || (1e-5..1e16).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// Checks that every value is finite and that there is at least one.
pub fn check_values(what: &'static str, values: &[f64]) -> Result<(), AnalysisError> {
    if values.is_empty() {
        return Err(AnalysisError::EmptyInput);
    }
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(AnalysisError::NonFinite {
            what,
            index,
            value: values[index],
        }),
        None => Ok(()),
    }
}

/// Checks a positive finite parameter.
pub fn check_positive(name: &'static str, value: f64) -> Result<f64, AnalysisError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(AnalysisError::InvalidParameter {
            name,
            value,
            constraint: "finite and > 0",
        })
    }
}

/// Checks that a time column and a value column are finite and of equal length.
pub fn check_pair(time_s: &[f64], values: &[f64]) -> Result<(), AnalysisError> {
    check_values("time", time_s)?;
    check_values("values", values)?;
    if time_s.len() != values.len() {
        return Err(AnalysisError::LengthMismatch {
            time: time_s.len(),
            values: values.len(),
        });
    }
    Ok(())
}

/// Checks a time column and a value column together and returns the sampling frequency in Hz.
///
/// Requires equal lengths, at least two samples, finite numbers, and a constant step: every
/// step within [`TIME_STEP_TOLERANCE`] of the mean step (which must be positive).
pub fn check_signal(time_s: &[f64], values: &[f64]) -> Result<f64, AnalysisError> {
    check_pair(time_s, values)?;
    let n = time_s.len();
    if n < 2 {
        return Err(AnalysisError::TooShort {
            samples: n,
            duration_s: 0.0,
            window_samples: 2,
            window_s: 0.0,
        });
    }
    if time_s.iter().all(|t| *t == time_s[0]) {
        return Err(AnalysisError::TimeConstant {
            time_s: time_s[0],
            samples: n,
        });
    }
    if let Some(i) = time_s.windows(2).position(|w| w[1] <= w[0]) {
        return Err(AnalysisError::TimeNotIncreasing {
            index: i + 1,
            time_s: time_s[i + 1],
            previous_s: time_s[i],
        });
    }
    let mean_step_s = (time_s[n - 1] - time_s[0]) / (n - 1) as f64;
    for (i, w) in time_s.windows(2).enumerate() {
        let step_s = w[1] - w[0];
        if mean_step_s <= 0.0 || (step_s - mean_step_s).abs() > TIME_STEP_TOLERANCE * mean_step_s {
            return Err(AnalysisError::NonUniformTime {
                index: i + 1,
                step_s,
                mean_step_s,
            });
        }
    }
    Ok(1.0 / mean_step_s)
}

/// Checks that the Nyquist frequency reaches the top of the band.
pub fn check_band(fs_hz: f64, low_hz: f64, high_hz: f64) -> Result<(), AnalysisError> {
    if !(low_hz.is_finite() && low_hz >= 0.0) {
        return Err(AnalysisError::InvalidParameter {
            name: "band_low_hz",
            value: low_hz,
            constraint: "finite and >= 0",
        });
    }
    if !(high_hz.is_finite() && high_hz > low_hz) {
        return Err(AnalysisError::InvalidParameter {
            name: "band_high_hz",
            value: high_hz,
            constraint: "finite and above the lower band edge",
        });
    }
    let nyquist_hz = fs_hz / 2.0;
    if nyquist_hz < high_hz {
        return Err(AnalysisError::SamplingTooSlow {
            fs_hz,
            nyquist_hz,
            band_top_hz: high_hz,
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    // Truth: the definitions of the checks above (a uniform grid passes, each defect is named).
    #[test]
    fn uniform_signal_gives_its_rate() {
        let t: Vec<f64> = (0..11).map(|i| i as f64 * 0.01).collect();
        let fs = check_signal(&t, &[0.0; 11]).unwrap();
        assert!((fs - 100.0).abs() < 1e-9);
    }

    #[test]
    fn empty_input_is_an_error() {
        assert_eq!(check_signal(&[], &[]), Err(AnalysisError::EmptyInput));
    }

    #[test]
    fn nan_and_inf_are_errors_with_their_index() {
        let t = [0.0, 0.1, 0.2];
        match check_signal(&t, &[0.0, f64::NAN, 1.0]) {
            Err(AnalysisError::NonFinite { what, index, .. }) => {
                assert_eq!((what, index), ("values", 1))
            }
            other => panic!("{other:?}"),
        }
        match check_signal(&[0.0, 0.1, f64::INFINITY], &[0.0; 3]) {
            Err(AnalysisError::NonFinite { what, index, .. }) => {
                assert_eq!((what, index), ("time", 2))
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn non_uniform_and_decreasing_time_are_errors() {
        match check_signal(&[0.0, 0.1, 0.25, 0.3], &[0.0; 4]) {
            Err(AnalysisError::NonUniformTime { index, .. }) => assert_eq!(index, 2),
            other => panic!("{other:?}"),
        }
        // A reversed column is described as such, a constant one too.
        assert!(matches!(
            check_signal(&[0.3, 0.2, 0.1], &[0.0; 3]),
            Err(AnalysisError::TimeNotIncreasing { index: 1, .. })
        ));
        let e = check_signal(&[0.0, 0.1, 0.1, 0.2], &[0.0; 4]).unwrap_err();
        assert!(
            e.to_string().contains("does not increase at sample 2"),
            "{e}"
        );
        let e = check_signal(&[0.5; 4], &[0.0; 4]).unwrap_err();
        assert!(
            matches!(e, AnalysisError::TimeConstant { samples: 4, .. }),
            "{e}"
        );
        assert!(e.to_string().contains("constant"));
        assert!(matches!(
            check_signal(&[0.0, 0.1], &[0.0; 3]),
            Err(AnalysisError::LengthMismatch { time: 2, values: 3 })
        ));
    }

    #[test]
    fn slow_sampling_is_an_error() {
        let e = check_band(50.0, 0.5, 40.0).unwrap_err();
        assert!(matches!(e, AnalysisError::SamplingTooSlow { .. }));
        assert!(e.to_string().contains("25"));
    }
}
