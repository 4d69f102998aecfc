//! Signal analysis: spectra, ride comfort (Sperling, EN 12299), peaks and statistics.
//!
//! Plain Rust, independent of the engine: every function takes a sampled signal (time column
//! in s, values in SI units), checks it, and returns a typed [`AnalysisError`] rather than
//! panicking or producing NaN. Formulas, sources and conventions: `docs/ANALYSIS.md`.
//!
//! - [`error`]: the error type and the shared input checks;
//! - [`spectrum`]: one-sided amplitude spectrum and Welch PSD (`realfft`);
//! - [`sperling`](mod@sperling): Sperling's Wz, amplitude and filter forms, windowed, Table 2 rating;
//! - [`weighting`]: the Wb/Wc/Wd weightings (ISO 8041, EN 12299);
//! - [`comfort`]: weighted rms, Cc, N_MV and its scale (EN 12299);
//! - [`stats`]: max |x|, rms, crest factor, peak time, run-to-run ratios;
//! - [`csv`]: the command line's CSV column reader;
//! - [`envelope`]: signals reduced to a chart's pixel columns (min/max envelopes), the
//!   sample nearest a time.
//! - [`contour`]: iso-lines of a quantity on a grid (a map's limit).
// Transcendental functions from the `libm` crate only (clippy.toml lists std's), so that the
// engine's numbers are bit-identical natively and in wasm.
#![warn(clippy::disallowed_methods)]

pub mod comfort;
pub mod contour;
pub mod csv;
pub mod envelope;
pub mod error;
pub mod spectrum;
pub mod sperling;
pub mod stats;
pub mod weighting;

pub use comfort::{
    continuous_comfort, mean_comfort, weighted_rms, CcPoint, ComfortRating, MeanComfort,
};
pub use csv::read_csv_column;
pub use error::AnalysisError;
pub use spectrum::{amplitude_spectrum, welch_psd, Spectrum, WelchOptions, Window};
pub use sperling::{
    sperling, sperling_report, Direction, SperlingForm, SperlingOptions, SperlingRating,
    SperlingReport, WindowValue,
};
pub use stats::{channel_stats, compare, compare_runs, ChannelStats, RunRatio};
pub use weighting::{apply_weighting, Weighting};
