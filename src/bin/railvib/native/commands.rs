//! `railvib run`, `modes`, `irregularity` and `sperling`.

use super::args::ParamArgs;
use super::failure::{load_params, print_warnings, tenths, Failure, Use};
use super::io::{print_stdout, OutDir, OutFile, CSV_MAX_BYTES};
use railvib::report::{write_run_csv, ReportOptions, RunReport};
use std::path::Path;
use std::time::Instant;

pub fn run(p: &ParamArgs, out: &Path) -> Result<(), Failure> {
    let params = load_params(p, Use::Run)?;
    // Checked before any work: the outputs can be written.
    let mut outputs = OutDir::prepare(out, &["summary.json", "channels.csv"])?;
    print_warnings(&railvib::model::warnings(&params));
    let start = Instant::now();
    let mut progress = tenths("railvib", " simulated");
    let result = railvib::solver::simulate(&params, &mut progress)?;
    let run_time = start.elapsed().as_secs_f64();
    let mut report = RunReport::build(&params, &result, &ReportOptions::default());
    report.run_time_s = Some(run_time);
    // The warnings the run itself found (its self-check), after those of the parameters.
    print_warnings(report.warnings.iter().skip(result.warnings.len()));
    outputs.write_text("summary.json", &report.summary_json())?;
    outputs.write("channels.csv", |mut w| write_run_csv(&mut w, &result))?;
    let dir = outputs.dir().to_path_buf();
    outputs.commit()?;
    say!(
        "railvib: {} steps of {} s, {} DOF, {:.2} s; wrote {} and {}",
        result.steps,
        result.time_step_s,
        result.dof,
        run_time,
        dir.join("summary.json").display(),
        dir.join("channels.csv").display()
    );
    Ok(())
}

pub fn modes(p: &ParamArgs, rigid: bool) -> Result<(), Failure> {
    use railvib::solver::modal::{modes_with_progress, ModalProgress};
    let params = load_params(p, Use::Model)?;
    let start = Instant::now();
    let (mut last, mut said) = (usize::MAX, 0.0);
    let report = modes_with_progress(&params, rigid, &mut |p| match p {
        ModalProgress::Start { dof, method } if *method != "dense" => {
            say!("railvib: modes of {dof} coordinates ({method})")
        }
        ModalProgress::Iteration(it)
            if it.converged != last || start.elapsed().as_secs_f64() > said + 2.0 =>
        {
            last = it.converged;
            said = start.elapsed().as_secs_f64();
            say!(
                "railvib: {}/{} modes converged after {} restart(s) ({:.1} s elapsed)",
                it.converged,
                it.wanted,
                it.restarts,
                start.elapsed().as_secs_f64()
            );
        }
        _ => {}
    })?;
    print_stdout(&serde_json::to_string_pretty(&report).expect("modes serialize"))
}

/// Longest profile `irregularity` writes (m).
const LENGTH_MAX_M: f64 = 1.0e5;

pub fn irregularity(p: &ParamArgs, length_m: f64, out: &Path) -> Result<(), Failure> {
    let params = load_params(p, Use::Model)?;
    if !(length_m.is_finite() && length_m > 0.0 && length_m <= LENGTH_MAX_M) {
        return Err(Failure::invalid(format!(
            "--length-m = {}: must be a number above 0 and at most {LENGTH_MAX_M} m",
            railvib::params::spec::number_text(length_m)
        )));
    }
    let file = OutFile::prepare(out)?;
    let csv = railvib::model::irregularity::profile_csv(&params, length_m)
        .map_err(|e| Failure::invalid(e.to_string()))?;
    let path = file.write_text(&csv)?;
    say!(
        "railvib: {} over {length_m} m written to {}",
        railvib::model::irregularity::describe_irregularity(&params),
        path.display()
    );
    Ok(())
}

pub fn sperling(
    csv: &Path,
    column: &str,
    direction: railvib::analysis::Direction,
    window_s: f64,
    form: railvib::analysis::SperlingForm,
) -> Result<(), Failure> {
    let text = super::io::read_input(csv, "CSV", CSV_MAX_BYTES)?;
    let fail =
        |e: railvib::analysis::AnalysisError| Failure::invalid(format!("{}: {e}", csv.display()));
    let (t, x) = railvib::analysis::read_csv_column(&text, column).map_err(fail)?;
    drop(text);
    let r = railvib::analysis::sperling_report(&t, &x, direction, window_s, form).map_err(fail)?;
    print_stdout(&serde_json::to_string_pretty(&r).expect("report serializes"))
}
