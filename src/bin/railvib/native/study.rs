//! `railvib study`: the paper's study beside its numbers (docs/VALIDATION.md).

use super::failure::{print_warnings, tenths, Failure};
use super::io::OutDir;
use railvib::params::spec::number_text;
use std::path::Path;
use std::time::Instant;

/// Shortest study (s): every check needs the flat's first strikes, the first after half a
/// turn (πR/V = 0.064 s at 80 km/h), and the ride indices a record of some length.
pub const STUDY_MIN_S: f64 = 0.5;

/// Longest study (s): the range of `simulation.duration_s`.
pub const STUDY_MAX_S: f64 = 120.0;

pub fn study(out: &Path, duration_s: f64, threads: usize) -> Result<(), Failure> {
    use railvib::study::{render, run_study_parallel, StudyError, StudyOptions};
    if !(duration_s.is_finite() && (STUDY_MIN_S..=STUDY_MAX_S).contains(&duration_s)) {
        return Err(Failure::invalid(format!(
            "--duration-s = {}: must be between {STUDY_MIN_S} and {STUDY_MAX_S} s (the study's \
             checks need the flat's first impacts and a ride record; the paper's runs are 10 s)",
            number_text(duration_s)
        )));
    }
    if threads == 0 {
        return Err(Failure::invalid("--threads = 0: must be at least 1"));
    }
    let mut options = StudyOptions {
        duration_s,
        ..StudyOptions::default()
    };
    options.settle_s = options.settle_s.min(0.2 * duration_s);
    let mut outputs = OutDir::prepare(out, &["study.json", "study.md"])?;
    let start = Instant::now();
    let mut tenth = tenths("railvib study", "");
    let mut progress = |p: &railvib::study::StudyProgress| tenth(p.overall_fraction);
    let mut report = run_study_parallel(&options, threads, &mut progress).map_err(|e| Failure {
        code: if matches!(e, StudyError::Invalid(_)) {
            2
        } else {
            1
        },
        message: e.to_string(),
    })?;
    report.wall_time_s = Some(start.elapsed().as_secs_f64());
    for case in &report.cases {
        let id = case.case.id();
        print_warnings(
            &case
                .warnings
                .iter()
                .map(|w| format!("case {id}: {w}"))
                .collect::<Vec<_>>(),
        );
    }
    outputs.write_text(
        "study.json",
        &serde_json::to_string_pretty(&report).expect("report serializes"),
    )?;
    outputs.write_text("study.md", &render::document(&report))?;
    let dir = outputs.dir().to_path_buf();
    outputs.commit()?;
    say!(
        "railvib study: {} cases in {:.1} s; wrote {} and {}",
        report.cases.len(),
        report.wall_time_s.unwrap_or(0.0),
        dir.join("study.json").display(),
        dir.join("study.md").display()
    );
    Ok(())
}
