//! Failures with their exit codes (2: invalid input, 1: anything else, 0 with no message: the
//! reader closed standard output), and reading the parameters the same way for every
//! command: every problem of the file, of the `--set`s and of the values, all at once.

use super::args::ParamArgs;
use super::io::{read_input, CSV_MAX_BYTES, PARAMS_MAX_BYTES};
use railvib::params::{ParamError, Params};
use railvib::solver::EngineError;
use railvib::validation::Validate;

/// A failure with its exit code.
pub struct Failure {
    /// Exit code.
    pub code: u8,
    /// What went wrong (empty: end quietly).
    pub message: String,
}

impl Failure {
    /// The end of a program whose standard output was closed by its reader: exit 0, nothing
    /// said.
    pub fn quiet() -> Failure {
        Failure {
            code: 0,
            message: String::new(),
        }
    }

    /// An invalid input: exit 2.
    pub fn invalid(message: impl Into<String>) -> Failure {
        Failure {
            code: 2,
            message: message.into(),
        }
    }
}

impl From<ParamError> for Failure {
    fn from(e: ParamError) -> Self {
        Failure::invalid(e.to_string())
    }
}

impl From<EngineError> for Failure {
    fn from(e: EngineError) -> Self {
        // Invalid parameters or channel patterns, a time step beyond the stability limit and
        // a static equilibrium that cannot be found are the input's fault.
        let code = match e {
            EngineError::Invalid(_)
            | EngineError::Channels(_)
            | EngineError::TimeStepTooLarge { .. }
            | EngineError::Static { .. } => 2,
            _ => 1,
        };
        Failure {
            code,
            message: e.to_string(),
        }
    }
}

/// How the parameters are used: checks against the run (a measured profile must cover the
/// distance run) only for a run.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Use {
    /// A simulation (`run`, `sweep`).
    Run,
    /// The model only (`modes`, `irregularity`): nothing is run.
    Model,
}

/// The parameters of `--params`, `--set` and `--measured`, checked: every problem of the
/// file (syntax, shape, types, keys), every `--set` that does not apply and every value out
/// of range or inconsistent, reported together (exit 2).
pub fn load_params(a: &ParamArgs, usage: Use) -> Result<Params, Failure> {
    let mut problems: Vec<String> = Vec::new();
    let mut p = match &a.params {
        Some(path) => {
            let text = read_input(path, "parameter file", PARAMS_MAX_BYTES)?;
            match Params::read_json(&text) {
                Ok((p, v)) => {
                    problems.extend(v.iter().map(|v| v.to_string()));
                    p
                }
                Err(e) => return Err(Failure::invalid(format!("{}: {e}", path.display()))),
            }
        }
        None => Params::default(),
    };
    for s in &a.set {
        match s.split_once('=') {
            None => problems.push(format!(
                "--set expects PATH=VALUE (e.g. simulation.speed_km_per_h=60), got `{}`",
                railvib::params::spec::shown(s)
            )),
            Some((path, value)) => {
                if let Err(e) = p.set_path(path.trim(), value.trim()) {
                    problems.push(e.to_string());
                }
            }
        }
    }
    if let Some(path) = &a.measured {
        let text = read_input(path, "measured profile", CSV_MAX_BYTES)?;
        match railvib::params::parse_measured_csv(&text) {
            Ok(mut m) => {
                m.source = Some(path.display().to_string());
                p.irregularity.measured = Some(m);
                p.irregularity.kind = railvib::params::IrregularityKind::Measured;
            }
            Err(e) => problems.push(format!("{}: {e}", path.display())),
        }
    }
    let violations = match usage {
        Use::Run => p.violations(),
        Use::Model => p.model_violations(),
    };
    problems.extend(violations.iter().map(|v| v.to_string()));
    if problems.is_empty() {
        Ok(p)
    } else {
        Err(Failure::invalid(format!(
            "{} invalid parameter(s):\n  {}",
            problems.len(),
            problems.join("\n  ")
        )))
    }
}

/// A progress callback for a fraction (0–1) that prints `<label>: NN % <what> (T s elapsed)`
/// on stderr at every tenth.
pub fn tenths(label: &'static str, what: &'static str) -> impl FnMut(f64) -> bool {
    let start = std::time::Instant::now();
    let mut last = -1i64;
    move |f: f64| {
        let pct = (f * 100.0) as i64;
        if pct / 10 != last / 10 {
            say!(
                "{label}: {pct:3} %{what} ({:.1} s elapsed)",
                start.elapsed().as_secs_f64()
            );
            last = pct;
        }
        true
    }
}

/// Prints warnings about a run, one `warning: …` line each on stderr.
pub fn print_warnings<'a>(warnings: impl IntoIterator<Item = &'a String>) {
    for w in warnings {
        say!("warning: {w}");
    }
}
