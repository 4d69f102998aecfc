//! Failures with their exit codes (2: invalid input, 1: anything else), and reading the
//! parameters and writing files the same way for every command.

use super::args::ParamArgs;
use railvib::params::{ParamError, Params};
use railvib::solver::EngineError;
use railvib::validation::Validate;
use std::fs;
use std::path::Path;

/// A failure with its exit code.
pub struct Failure {
    /// Exit code.
    pub code: u8,
    /// What went wrong.
    pub message: String,
}

impl From<ParamError> for Failure {
    fn from(e: ParamError) -> Self {
        Failure {
            code: 2,
            message: e.to_string(),
        }
    }
}

impl From<EngineError> for Failure {
    fn from(e: EngineError) -> Self {
        let code = if matches!(e, EngineError::Invalid(_) | EngineError::Channels(_)) {
            2
        } else {
            1
        };
        Failure {
            code,
            message: e.to_string(),
        }
    }
}

pub fn io_fail(what: &str, path: &Path, e: std::io::Error) -> Failure {
    Failure {
        code: 1,
        message: format!("cannot {what} {}: {e}", path.display()),
    }
}

pub fn load_params(a: &ParamArgs) -> Result<Params, Failure> {
    let mut p = match &a.params {
        Some(path) => {
            let text = fs::read_to_string(path).map_err(|e| io_fail("read", path, e))?;
            Params::from_json(&text)?
        }
        None => Params::default(),
    };
    for s in &a.set {
        let (path, value) = s.split_once('=').ok_or_else(|| Failure {
            code: 2,
            message: format!("--set expects PATH=VALUE, got `{s}`"),
        })?;
        p.set_path(path.trim(), value.trim())?;
    }
    if let Some(path) = &a.measured {
        let text = fs::read_to_string(path).map_err(|e| io_fail("read", path, e))?;
        let m = railvib::params::parse_measured_csv(&text).map_err(|e| Failure {
            code: 2,
            message: format!("{}: {e}", path.display()),
        })?;
        p.irregularity.measured = Some(m);
        p.irregularity.kind = railvib::params::IrregularityKind::Measured;
    }
    p.validate()?;
    Ok(p)
}

/// A progress callback for a fraction (0–1) that prints `<label>: NN % <what> (T s elapsed)`
/// on stderr at every tenth.
pub fn tenths(label: &'static str, what: &'static str) -> impl FnMut(f64) -> bool {
    let start = std::time::Instant::now();
    let mut last = -1i64;
    move |f: f64| {
        let pct = (f * 100.0) as i64;
        if pct / 10 != last / 10 {
            eprintln!(
                "{label}: {pct:3} %{what} ({:.1} s elapsed)",
                start.elapsed().as_secs_f64()
            );
            last = pct;
        }
        true
    }
}

pub fn write_file(path: &Path, text: &str) -> Result<(), Failure> {
    fs::write(path, text).map_err(|e| io_fail("write", path, e))
}

/// Prints warnings about a run, one `warning: …` line each on stderr.
pub fn print_warnings<'a>(warnings: impl IntoIterator<Item = &'a String>) {
    for w in warnings {
        eprintln!("warning: {w}");
    }
}
