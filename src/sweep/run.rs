//! Running a sweep: the parameters of each run, one run reduced to its row, the checks
//! before anything runs, the answers put back in speed order, and the whole native sweep on
//! the crate's job runner (`crate::jobs`). A browser worker pool calls [`run_job`] per job and
//! [`assemble`] at the end instead of [`run_sweep`].

use super::error::SweepError;
use super::grid::{Job, SweepGrid};
use super::limits::Limits;
use super::result::SweepResult;
use super::row::{row_channels, row_from_result, SpeedRow};
use crate::jobs::{self, Event, Stopped};
use crate::params::{IrregularityKind, ParamError, Params, Violation};
use crate::solver::simulate_selected;
use crate::validation::Validate;
use std::time::Instant;

/// The parameters of one run of the sweep: `params` with the speed and (if given) the seed.
pub fn params_at(params: &Params, speed_km_per_h: f64, seed: Option<u64>) -> Params {
    let mut p = params.clone();
    p.simulation.speed_km_per_h = speed_km_per_h;
    if let Some(s) = seed {
        p.irregularity.seed = s;
    }
    p
}

/// Runs one speed (and seed) and reduces it to its row, storing only the samples the row
/// needs ([`row_channels`]). Pure and single-threaded: what a browser worker calls per speed. `progress` receives the simulated fraction (0–1) and may
/// return `false` to cancel.
pub fn run_speed_with_progress(
    params: &Params,
    speed_km_per_h: f64,
    seed: Option<u64>,
    progress: &mut dyn FnMut(f64) -> bool,
) -> Result<SpeedRow, SweepError> {
    let p = params_at(params, speed_km_per_h, seed);
    let r = simulate_selected(&p, &row_channels(), progress).map_err(|source| SweepError::Run {
        speed_km_per_h,
        seed,
        source,
    })?;
    row_from_result(&p, &r)
}

/// [`run_speed_with_progress`] without progress.
pub fn run_speed(
    params: &Params,
    speed_km_per_h: f64,
    seed: Option<u64>,
) -> Result<SpeedRow, SweepError> {
    run_speed_with_progress(params, speed_km_per_h, seed, &mut |_| true)
}

/// Runs one job of [`SweepGrid::jobs`].
pub fn run_job(
    params: &Params,
    job: &Job,
    progress: &mut dyn FnMut(f64) -> bool,
) -> Result<SpeedRow, SweepError> {
    run_speed_with_progress(params, job.speed_km_per_h, job.seed, progress)
}

/// Checks the sweep before any run: the grid, the limits, and the parameters at every speed
/// and seed. Parameter violations are all listed (each once) in one [`ParamError::Invalid`].
pub fn validate_sweep(
    params: &Params,
    grid: &SweepGrid,
    limits: &Limits,
) -> Result<(), SweepError> {
    grid.validate()?;
    limits.validate()?;
    let mut all: Vec<Violation> = Vec::new();
    let mut add = |v: Vec<Violation>| {
        for x in v {
            if !all
                .iter()
                .any(|y| y.path == x.path && y.value == x.value && y.constraint == x.constraint)
            {
                all.push(x);
            }
        }
    };
    add(params.violations());
    for job in grid.jobs() {
        add(params_at(params, job.speed_km_per_h, job.seed).violations());
    }
    if all.is_empty() {
        Ok(())
    } else {
        Err(SweepError::Params(ParamError::Invalid(all)))
    }
}

/// Puts job answers (in any order) back into one row per speed, in speed order, merging the
/// seeds of a speed. Every job of `grid` must be answered exactly once.
pub fn assemble(
    grid: &SweepGrid,
    answers: Vec<(Job, SpeedRow)>,
) -> Result<Vec<SpeedRow>, SweepError> {
    let jobs = grid.jobs();
    let mut slots: Vec<Option<SpeedRow>> = vec![None; jobs.len()];
    for (job, row) in answers {
        let expected = jobs.get(job.index).ok_or_else(|| {
            SweepError::Rows(format!("job {} is not part of the sweep", job.index))
        })?;
        if *expected != job || row.speed_km_per_h.to_bits() != job.speed_km_per_h.to_bits() {
            return Err(SweepError::Rows(format!(
                "answer for job {} does not match it ({} km/h expected)",
                job.index, expected.speed_km_per_h
            )));
        }
        if slots[job.index].replace(row).is_some() {
            return Err(SweepError::Rows(format!(
                "job {} ({} km/h) answered twice",
                job.index, job.speed_km_per_h
            )));
        }
    }
    if let Some(i) = slots.iter().position(Option::is_none) {
        return Err(SweepError::Rows(format!(
            "job {i} ({} km/h) has no answer",
            jobs[i].speed_km_per_h
        )));
    }
    let mut rows = Vec::with_capacity(grid.speeds_km_per_h.len());
    let mut slots = slots.into_iter().flatten();
    let per_speed = grid.seeds.len().max(1);
    for _ in &grid.speeds_km_per_h {
        let group: Vec<SpeedRow> = slots.by_ref().take(per_speed).collect();
        rows.push(SpeedRow::combine(&group)?);
    }
    Ok(rows)
}

/// What the native sweep reports while it runs (on the calling thread).
#[derive(Debug, Clone, Copy)]
pub enum SweepEvent<'a> {
    /// Overall progress: the mean simulated fraction over all jobs (0–1).
    Progress {
        /// Overall fraction done.
        fraction: f64,
        /// Jobs finished.
        done: usize,
        /// Jobs in all.
        total: usize,
    },
    /// A job finished.
    Done {
        /// The job.
        job: &'a Job,
        /// Its row.
        row: &'a SpeedRow,
        /// Wall time of the job (s).
        seconds: f64,
        /// Jobs finished.
        done: usize,
        /// Jobs in all.
        total: usize,
    },
}

/// Runs `jobs` on `threads` native threads (at least 1, at most the number of jobs) with
/// `eval` and returns each job with its row, in job order. The first error stops the pool:
/// jobs not started are skipped, running ones are cancelled through their progress callback.
/// Native only (the crate's job runner uses std threads and clocks).
pub fn run_jobs<F>(
    jobs: &[Job],
    threads: usize,
    eval: F,
    on_event: &dyn Fn(SweepEvent),
) -> Result<Vec<(Job, SpeedRow)>, SweepError>
where
    F: Fn(&Job, &mut dyn FnMut(f64) -> bool) -> Result<SpeedRow, SweepError> + Sync,
{
    let timed = |job: &Job, progress: &mut dyn FnMut(f64) -> bool| {
        let start = Instant::now();
        eval(job, progress).map(|row| (row, start.elapsed().as_secs_f64()))
    };
    let answers = jobs::run(jobs, threads, |_| 1.0, timed, &mut |e| {
        match e {
            Event::Progress {
                fraction,
                done,
                total,
                ..
            } => on_event(SweepEvent::Progress {
                fraction,
                done,
                total,
            }),
            Event::Done {
                job,
                answer: (row, seconds),
                done,
                total,
                ..
            } => on_event(SweepEvent::Done {
                job,
                row,
                seconds: *seconds,
                done,
                total,
            }),
        }
        true
    });
    match answers {
        Ok(rows) => Ok(jobs
            .iter()
            .copied()
            .zip(rows.into_iter().map(|(r, _)| r))
            .collect()),
        Err(Stopped::Failed(e)) => Err(e),
        Err(Stopped::Cancelled) => Err(SweepError::Rows("the sweep was cancelled".into())),
    }
}

/// The whole native sweep: checks everything first ([`validate_sweep`]: nothing runs when
/// any input is invalid), runs every job on `threads` threads, assembles the rows in speed
/// order and decides.
pub fn run_sweep(
    params: &Params,
    grid: &SweepGrid,
    limits: &Limits,
    threads: usize,
    on_event: &dyn Fn(SweepEvent),
) -> Result<SweepResult, SweepError> {
    validate_sweep(params, grid, limits)?;
    let jobs = grid.jobs();
    let answers = run_jobs(
        &jobs,
        threads,
        |job, progress| run_job(params, job, progress),
        on_event,
    )?;
    let rows = assemble(grid, answers)?;
    SweepResult::new(params, grid, limits, rows)
}

/// What the reader of a sweep should know before it runs, each a sentence, each once (the
/// command line prints them, the page shows them, `sweep.json` lists them): seeds that cannot
/// differ, then the pre-run warnings of every run's parameters in job order
/// ([`crate::model::warnings`]).
pub fn sweep_warnings(params: &Params, grid: &SweepGrid) -> Vec<String> {
    let mut out = Vec::new();
    if grid.seeds.len() > 1 && params.irregularity.kind == IrregularityKind::None {
        out.push(format!(
            "irregularity.kind is `none`, so the {} seeds give identical runs; choose a random irregularity for seeds to matter",
            grid.seeds.len()
        ));
    }
    for job in grid.jobs() {
        for w in crate::model::warnings(&params_at(params, job.speed_km_per_h, job.seed)) {
            if !out.contains(&w) {
                out.push(w);
            }
        }
    }
    out
}
