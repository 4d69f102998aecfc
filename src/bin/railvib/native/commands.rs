//! `railvib run`, `modes`, `irregularity` and `sperling`.

use super::args::ParamArgs;
use super::failure::{io_fail, load_params, print_warnings, tenths, write_file, Failure};
use railvib::report::{write_channels_csv, ReportOptions, RunReport, BODY_CHANNELS};
use railvib::solver::{channel_names, ChannelError, ChannelSelection};
use std::fs;
use std::io::{BufWriter, Write};
use std::path::Path;
use std::time::Instant;

pub fn run(p: &ParamArgs, out: &Path, channels: Option<&str>) -> Result<(), Failure> {
    let params = load_params(p)?;
    let selection = match channels {
        Some(text) => ChannelSelection::parse(text).map_err(channel_failure)?,
        None => ChannelSelection::All,
    };
    // Refused before the run (exit 2) with the list of the run's channels.
    selection
        .resolve(&channel_names(&params))
        .map_err(channel_failure)?;
    print_warnings(&railvib::model::warnings(&params));
    let start = Instant::now();
    let mut progress = tenths("railvib", " simulated");
    // The body channels are sampled besides the selection for the report's ride (Sperling,
    // EN 12299); channels.csv holds the selection alone.
    let sampled = selection.clone().with_names(&BODY_CHANNELS);
    let result = railvib::solver::simulate_selected(&params, &sampled, &mut progress)?;
    let run_time = start.elapsed().as_secs_f64();
    fs::create_dir_all(out).map_err(|e| io_fail("create", out, e))?;
    let csv = out.join("channels.csv");
    let file = fs::File::create(&csv).map_err(|e| io_fail("create", &csv, e))?;
    let columns: Vec<(&str, &[f64])> = result
        .channels
        .iter()
        .filter(|c| selection.matches(&c.name))
        .map(|c| (c.name.as_str(), c.samples.as_slice()))
        .collect();
    // channels.csv is written on a second thread while this one builds the report (the ride's
    // weighted spectra) and writes summary.json: the two take similar times.
    let (summary, written) = std::thread::scope(|s| {
        let writer = s.spawn(|| {
            let mut w = BufWriter::new(file);
            write_channels_csv(&mut w, &result.time_s, &columns).and_then(|_| w.flush())
        });
        let mut report = RunReport::build(&params, &result, &ReportOptions::default());
        report.run_time_s = Some(run_time);
        let summary = write_file(&out.join("summary.json"), &report.summary_json());
        let written = writer
            .join()
            .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
        (summary, written)
    });
    summary?;
    written.map_err(|e| io_fail("write", &csv, e))?;
    eprintln!(
        "railvib: {} steps of {} s, {} DOF, {:.2} s; wrote {} and {}",
        result.steps,
        result.time_step_s,
        result.dof,
        run_time,
        out.join("summary.json").display(),
        csv.display()
    );
    Ok(())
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
    let params = load_params(p)?;
    let start = Instant::now();
    let (mut last, mut said) = (usize::MAX, 0.0);
    let report = modes_with_progress(&params, rigid, &mut |p| match p {
        ModalProgress::Start { dof, method } if *method != "dense" => {
            eprintln!("railvib: modes of {dof} coordinates ({method})")
        }
        ModalProgress::Iteration(it)
            if it.converged != last || start.elapsed().as_secs_f64() > said + 2.0 =>
        {
            last = it.converged;
            said = start.elapsed().as_secs_f64();
            eprintln!(
                "railvib: {}/{} modes converged after {} restart(s) ({:.1} s elapsed)",
                it.converged,
                it.wanted,
                it.restarts,
                start.elapsed().as_secs_f64()
            );
        }
        _ => {}
    })?;
    println!(
        "{}",
        serde_json::to_string_pretty(&report).expect("modes serialize")
    );
    Ok(())
}

pub fn irregularity(p: &ParamArgs, length_m: f64, out: &Path) -> Result<(), Failure> {
    let params = load_params(p)?;
    if !(length_m.is_finite() && length_m > 0.0 && length_m <= 1.0e5) {
        return Err(Failure {
            code: 2,
            message: format!("--length-m = {length_m}: must be between 0 and 100000 m"),
        });
    }
    let csv =
        railvib::model::irregularity::profile_csv(&params, length_m).map_err(|e| Failure {
            code: 2,
            message: e.to_string(),
        })?;
    write_file(out, &csv)?;
    eprintln!(
        "railvib: {} over {length_m} m written to {}",
        railvib::model::irregularity::describe_irregularity(&params),
        out.display()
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
    let text = fs::read_to_string(csv).map_err(|e| io_fail("read", csv, e))?;
    let fail = |e: railvib::analysis::AnalysisError| Failure {
        code: 2,
        message: format!("{}: {e}", csv.display()),
    };
    let (t, x) = railvib::analysis::read_csv_column(&text, column).map_err(fail)?;
    let r = railvib::analysis::sperling_report(&t, &x, direction, window_s, form).map_err(fail)?;
    println!(
        "{}",
        serde_json::to_string_pretty(&r).expect("report serializes")
    );
    Ok(())
}
