//! `railvib run`, `modes`, `irregularity` and `sperling`.

use super::args::ParamArgs;
use super::failure::{load_params, print_warnings, tenths, Failure, Use};
use super::io::{io_failure, print_stdout, OutDir, OutFile, CSV_MAX_BYTES};
use railvib::report::{write_csv_header, write_csv_rows, ReportOptions, RunReport, BODY_CHANNELS};
use railvib::results::Channel;
use railvib::solver::{channel_names, ChannelError, ChannelSelection};
use std::fs;
use std::io::{BufWriter, Write};
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::time::Instant;

pub fn run(p: &ParamArgs, out: &Path, channels: Option<&str>) -> Result<(), Failure> {
    let params = load_params(p, Use::Run)?;
    let selection = match channels {
        Some(text) => ChannelSelection::parse(text).map_err(channel_failure)?,
        None => ChannelSelection::All,
    };
    // Refused before the run (exit 2) with the list of the run's channels.
    selection
        .resolve(&channel_names(&params))
        .map_err(channel_failure)?;
    // Checked before any work: the outputs can be written. Both are written to temporary
    // names and renamed together at the end; a failure leaves neither (nor the directory,
    // if it was made here).
    let mut outputs = OutDir::prepare(out, &["summary.json", "channels.csv"])?;
    print_warnings(&railvib::model::warnings(&params));
    let start = Instant::now();
    let mut progress = tenths("railvib", " simulated");
    // The body channels are sampled besides the selection for the report's ride (Sperling,
    // EN 12299); channels.csv holds the selection alone.
    let sampled = selection.clone().with_names(&BODY_CHANNELS);
    let csv = out.join("channels.csv");
    let file = outputs.open("channels.csv")?;
    // channels.csv is written on a second thread while the run goes on: the time loop hands
    // over the rows sampled since its last report (200 times a run), the writer formats them;
    // a writer that fails stops the run. After the run this thread builds the report while
    // the writer finishes.
    let failed = AtomicBool::new(false);
    let (outcome, written) = std::thread::scope(|scope| {
        let (tx, rx) = mpsc::channel::<Block>();
        let writer = scope.spawn(|| {
            let written = write_blocks(file, &csv, rx);
            failed.store(written.is_err(), Ordering::Relaxed);
            written
        });
        let mut sent = 0;
        let mut columns: Vec<usize> = Vec::new();
        let mut sink = |time: &[f64], channels: &[Channel]| {
            if sent == 0 {
                columns = (0..channels.len())
                    .filter(|&i| selection.matches(&channels[i].name))
                    .collect();
                let names = columns.iter().map(|&i| channels[i].name.clone()).collect();
                // A send fails only once the writer has stopped on an error, which it returns.
                let _ = tx.send(Block::Header(names));
            }
            let mut rows = Vec::with_capacity((time.len() - sent) * (1 + columns.len()));
            for (i, t) in time.iter().enumerate().skip(sent) {
                rows.push(*t);
                rows.extend(columns.iter().map(|&c| channels[c].samples[i]));
            }
            sent = time.len();
            let _ = tx.send(Block::Rows(rows, 1 + columns.len()));
        };
        let mut progress = |f: f64| !failed.load(Ordering::Relaxed) && progress(f);
        let result =
            railvib::solver::simulate_streaming(&params, &sampled, &mut progress, &mut sink);
        drop(tx);
        let run_time = start.elapsed().as_secs_f64();
        let outcome = result.map(|result| {
            let mut report = RunReport::build(&params, &result, &ReportOptions::default());
            report.run_time_s = Some(run_time);
            (result, run_time, report)
        });
        let written = writer
            .join()
            .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
        (outcome, written)
    });
    // The writer's failure first: it is what stopped the run.
    let (result, run_time, report) = match (outcome, written) {
        (Ok(done), Ok(())) => done,
        (_, Err(e)) => return Err(e),
        (Err(e), Ok(())) => return Err(e.into()),
    };
    // The warnings the run itself found (its self-check), after those of the parameters.
    print_warnings(report.warnings.iter().skip(result.warnings.len()));
    outputs.write_text("summary.json", &report.summary_json())?;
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

/// What the time loop hands the writer of channels.csv.
enum Block {
    /// The names of the columns after `time_s`.
    Header(Vec<String>),
    /// Rows of the table, row by row the given number of values (the time first).
    Rows(Vec<f64>, usize),
}

/// Writes channels.csv (`file`, at `csv`) from the blocks as they come; stops at the first
/// error, which it returns.
fn write_blocks(file: fs::File, csv: &Path, blocks: mpsc::Receiver<Block>) -> Result<(), Failure> {
    let mut w = BufWriter::new(file);
    for block in blocks {
        match block {
            Block::Header(names) => {
                let names: Vec<&str> = names.iter().map(String::as_str).collect();
                write_csv_header(&mut w, &names)
            }
            Block::Rows(rows, width) => write_csv_rows(&mut w, &rows, width),
        }
        .map_err(|e| io_failure("write", csv, e))?;
    }
    w.flush().map_err(|e| io_failure("write", csv, e))
}

/// A channel selection that cannot be used is invalid input (exit 2).
fn channel_failure(e: ChannelError) -> Failure {
    Failure {
        code: 2,
        message: format!("--channels: {e}"),
    }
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
    use railvib::model::irregularity::IrregularityError;
    let csv = railvib::model::irregularity::profile_csv(&params, length_m).map_err(|e| {
        Failure::invalid(match e {
            // Here the profile is written over --length-m, not run over.
            IrregularityError::TooShort {
                first,
                last,
                need_from,
                need_to,
            } => format!(
                "irregularity.measured (--measured): the profile covers x = {} … {} m but --length-m asks for {} … {} m",
                railvib::params::spec::number_text(first),
                railvib::params::spec::number_text(last),
                railvib::params::spec::number_text(need_from),
                railvib::params::spec::number_text(need_to)
            ),
            e => e.to_string(),
        })
    })?;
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
