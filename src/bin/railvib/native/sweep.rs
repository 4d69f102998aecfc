//! `railvib sweep`: the permissible speed with a wheel flat (docs/SWEEP.md).

use super::args::ParamArgs;
use super::failure::{load_params, print_warnings, Failure, Use};
use super::io::OutDir;
use railvib::sweep::{
    run_sweep, sweep_warnings, validate_sweep, LimitKind, Limits, SweepError, SweepEvent, SweepGrid,
};
use std::path::Path;
use std::sync::atomic::{AtomicI64, Ordering};
use std::time::Instant;

impl From<SweepError> for Failure {
    fn from(e: SweepError) -> Self {
        Failure {
            code: if e.is_invalid_input() { 2 } else { 1 },
            message: e.to_string(),
        }
    }
}

/// A limit from the command line, read by the core as the page reads it (a number, or
/// `off`, `none` or empty for off); absent keeps the default.
pub(super) fn limit_arg(
    limits: &mut Limits,
    kind: LimitKind,
    flag: &str,
    text: &Option<String>,
) -> Result<(), Failure> {
    if let Some(t) = text {
        let v = kind.parse(t).map_err(|e| Failure {
            code: 2,
            message: format!("--{flag}: {e}"),
        })?;
        limits.set(kind, v);
    }
    Ok(())
}

/// The command line's options of a sweep.
pub struct SweepArgs<'a> {
    pub p: &'a ParamArgs,
    pub speeds: &'a str,
    pub seeds: Option<&'a str>,
    pub out: &'a Path,
    pub limits: [(&'a str, &'a Option<String>); 4],
    pub jobs: Option<usize>,
    /// `--vary` texts: empty for a plain sweep, else a map (`super::map`).
    pub vary: &'a [String],
}

pub fn sweep(a: SweepArgs) -> Result<(), Failure> {
    if !a.vary.is_empty() {
        return super::map::map(a);
    }
    let params = load_params(a.p, Use::Run)?;
    let grid = SweepGrid::parse(a.speeds, a.seeds)?;
    let mut limits = Limits::default();
    for ((flag, text), kind) in a.limits.iter().zip(LimitKind::ALL) {
        limit_arg(&mut limits, kind, flag, text)?;
    }
    // Everything is checked before anything runs or is written.
    validate_sweep(&params, &grid, &limits)?;
    let mut outputs = OutDir::prepare(a.out, &["sweep.json", "sweep.csv"])?;
    print_warnings(&sweep_warnings(&params, &grid));
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let threads = a.jobs.unwrap_or(cores).max(1);
    let njobs = grid.jobs().len();
    say!(
        "railvib: sweep of {} speed(s) × {} seed(s) = {njobs} run(s) on {} thread(s)",
        grid.speeds_km_per_h.len(),
        grid.seeds.len().max(1),
        threads.min(njobs)
    );
    let start = Instant::now();
    let last = AtomicI64::new(-1);
    let on_event = |e: SweepEvent| match e {
        SweepEvent::Progress { fraction, .. } => {
            let pct = (fraction * 100.0) as i64 / 10 * 10;
            if last.fetch_max(pct, Ordering::Relaxed) < pct {
                say!(
                    "railvib: {pct:3} % of the sweep ({:.1} s elapsed)",
                    start.elapsed().as_secs_f64()
                );
            }
        }
        SweepEvent::Done {
            job,
            row,
            seconds,
            done,
            total,
        } => {
            let seed = job.seed.map(|s| format!(" seed {s}")).unwrap_or_default();
            let wz = row
                .max
                .body_sperling_z
                .map_or("n/a".to_string(), |w| format!("{w:.2}"));
            say!(
            "railvib: [{done}/{total}] {} km/h{seed}: peak force {:.1} kN on {}, dynamic factor {:.2}, body Sperling {wz} ({seconds:.1} s)",
            job.speed_km_per_h,
            row.max.peak_force_n / 1e3,
            row.peak_wheel,
            row.max.dynamic_factor,
        );
        }
    };
    let result = run_sweep(&params, &grid, &limits, threads, &on_event)?;
    let run_time = start.elapsed().as_secs_f64();
    let json_path = a.out.join("sweep.json");
    outputs.write_text(
        "sweep.json",
        &result.to_json_document(run_time, threads.min(njobs)),
    )?;
    let csv_path = a.out.join("sweep.csv");
    outputs.write_text("sweep.csv", &result.to_csv())?;
    outputs.commit()?;
    say!("railvib: {}", result.decision.verdict);
    say!(
        "railvib: {njobs} run(s) in {run_time:.2} s; wrote {} and {}",
        json_path.display(),
        csv_path.display()
    );
    Ok(())
}
