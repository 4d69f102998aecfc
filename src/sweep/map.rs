//! A map: the speed sweep repeated for every value of one varied parameter (or every pair of
//! two), the depot's chart of the permissible speed against flat size, load or any other
//! field. The grid, its points and jobs, the checks before anything runs, the answers put
//! back in order, and the whole native map on the crate's one job runner (`crate::jobs`).
//! A browser worker pool runs each [`MapJob`] with [`super::run_job`] on the point's
//! parameters ([`MapGrid::point_params`]) and calls [`assemble_map`] at the end.

use super::error::SweepError;
use super::grid::{Job, SweepGrid, MAX_JOBS};
use super::limits::Limits;
use super::map_result::MapResult;
use super::row::SpeedRow;
use super::run::{assemble, run_job, sweep_warnings, validate_sweep};
use super::vary::{params_for_point, parse_vary, Vary, VaryValue, MAX_VARY};
use crate::jobs::{self, Event, Stopped};
use crate::params::Params;
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// What a map runs: the varied parameters and the sweep's speeds and seeds (`spec` in
/// `map.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MapGrid {
    /// One or two varied parameters; the points are every value of the first, or every pair
    /// (first major, second minor).
    pub vary: Vec<Vary>,
    /// Speeds (km/h) of every point's sweep.
    pub speeds_km_per_h: Vec<f64>,
    /// Irregularity seeds of every point's sweep (empty: the parameters' seed).
    #[serde(default)]
    pub seeds: Vec<u64>,
}

/// One point of a map: the values of the varied parameters there.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapPoint {
    /// Position in [`MapGrid::points`].
    pub index: usize,
    /// One value per varied parameter, in the order of [`MapGrid::vary`].
    pub values: Vec<VaryValue>,
}

/// One run of a map: a point and one job of its sweep.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MapJob {
    /// Position in [`MapGrid::jobs`].
    pub index: usize,
    /// The point ([`MapPoint::index`]).
    pub point: usize,
    /// The job of that point's sweep ([`SweepGrid::jobs`]).
    pub job: Job,
}

impl MapGrid {
    /// Reads `--vary` texts (see [`parse_vary`]) and the sweep's speeds and seeds, and checks
    /// the grid ([`MapGrid::validate`]).
    pub fn parse(vary: &[&str], speeds: &str, seeds: Option<&str>) -> Result<MapGrid, SweepError> {
        let sweep = SweepGrid::parse(speeds, seeds)?;
        let grid = MapGrid {
            vary: vary
                .iter()
                .map(|t| parse_vary(t))
                .collect::<Result<_, _>>()?,
            speeds_km_per_h: sweep.speeds_km_per_h,
            seeds: sweep.seeds,
        };
        grid.validate()?;
        Ok(grid)
    }

    /// The sweep every point runs.
    pub fn sweep(&self) -> SweepGrid {
        SweepGrid {
            speeds_km_per_h: self.speeds_km_per_h.clone(),
            seeds: self.seeds.clone(),
        }
    }

    /// Checks the grid without the parameters: one or two varied parameters, distinct paths,
    /// the seed not varied when `--seeds` are given, at most [`MAX_JOBS`] runs in all, the
    /// sweep's speeds and seeds.
    pub fn validate(&self) -> Result<(), SweepError> {
        self.sweep().validate()?;
        let first = self.vary.first();
        let bad = |v: Option<&Vary>, reason: String| SweepError::Vary {
            path: v.map(|v| v.path.clone()).unwrap_or_default(),
            label: String::new(),
            unit: String::new(),
            value: String::new(),
            reason,
        };
        if self.vary.is_empty() || self.vary.len() > MAX_VARY {
            return Err(bad(
                first,
                format!(
                    "{} varied parameters; a map varies 1 or {MAX_VARY}",
                    self.vary.len()
                ),
            ));
        }
        if self.vary.len() == 2 && self.vary[0].path == self.vary[1].path {
            return Err(bad(
                first,
                "varied twice; vary two different parameters".into(),
            ));
        }
        for v in &self.vary {
            if v.values.is_empty() {
                return Err(bad(Some(v), "no values".into()));
            }
            if v.path == "irregularity.seed" && !self.seeds.is_empty() {
                return Err(bad(
                    Some(v),
                    "the seeds are given by --seeds already; vary one or the other".into(),
                ));
            }
        }
        let points: usize = self.vary.iter().map(|v| v.values.len()).product();
        let runs = points * self.speeds_km_per_h.len() * self.seeds.len().max(1);
        if runs > MAX_JOBS {
            return Err(bad(
                first,
                format!("{points} points × the sweep = {runs} runs; at most {MAX_JOBS}"),
            ));
        }
        Ok(())
    }

    /// Every point: the values of the first varied parameter, or every pair (the first
    /// major, the second minor).
    pub fn points(&self) -> Vec<MapPoint> {
        let mut combos: Vec<Vec<VaryValue>> = vec![Vec::new()];
        for v in &self.vary {
            combos = combos
                .into_iter()
                .flat_map(|c| {
                    v.values.iter().map(move |x| {
                        let mut c = c.clone();
                        c.push(x.clone());
                        c
                    })
                })
                .collect();
        }
        combos
            .into_iter()
            .enumerate()
            .map(|(index, values)| MapPoint { index, values })
            .collect()
    }

    /// Every run of the map, point by point, and within a point its sweep's jobs (speed by
    /// speed, seed by seed).
    pub fn jobs(&self) -> Vec<MapJob> {
        let sweep = self.sweep().jobs();
        let mut out = Vec::with_capacity(self.points().len() * sweep.len());
        for p in self.points() {
            for &job in &sweep {
                out.push(MapJob {
                    index: out.len(),
                    point: p.index,
                    job,
                });
            }
        }
        out
    }

    /// The parameters of `point` ([`params_for_point`]: the varied values set, a varied flat
    /// size leading).
    pub fn point_params(&self, params: &Params, point: &MapPoint) -> Result<Params, SweepError> {
        params_for_point(params, &self.vary, &point.values)
    }

    /// `path = value, path = value` of a point, for messages.
    pub fn describe(&self, point: &MapPoint) -> String {
        self.vary
            .iter()
            .zip(&point.values)
            .map(|(v, x)| {
                let unit = v.spec().map(|s| s.unit).unwrap_or("");
                if unit.is_empty() || x.as_f64().is_none() {
                    format!("{} = {x}", v.path)
                } else {
                    format!("{} = {x} {unit}", v.path)
                }
            })
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// Checks the map before any run: the grid, every varied path and value against the
/// parameters ([`Vary::check_in`]), and the parameters of every point at every speed and seed
/// ([`validate_sweep`]). Every point that fails is listed with its errors.
pub fn validate_map(params: &Params, grid: &MapGrid, limits: &Limits) -> Result<(), SweepError> {
    grid.validate()?;
    limits.validate()?;
    for v in &grid.vary {
        v.check_in(params)?;
    }
    let sweep = grid.sweep();
    let mut failures = Vec::new();
    for point in grid.points() {
        let result = grid
            .point_params(params, &point)
            .and_then(|p| validate_sweep(&p, &sweep, limits));
        if let Err(e) = result {
            failures.push((grid.describe(&point), e));
        }
    }
    if failures.is_empty() {
        Ok(())
    } else {
        Err(SweepError::Points(failures))
    }
}

/// What the reader of a map should know before it runs, each once: the sweep's warnings at
/// every point ([`sweep_warnings`]), in point order.
pub fn map_warnings(params: &Params, grid: &MapGrid) -> Vec<String> {
    let sweep = grid.sweep();
    let mut out: Vec<String> = Vec::new();
    for point in grid.points() {
        if let Ok(p) = grid.point_params(params, &point) {
            for w in sweep_warnings(&p, &sweep) {
                if !out.contains(&w) {
                    out.push(w);
                }
            }
        }
    }
    out
}

/// Puts the answers of a map's jobs (in any order; every job of `grid` exactly once) back
/// into one sweep's rows per point, in point order, each in speed order with its seeds merged
/// ([`assemble`] per point).
pub fn assemble_map(
    grid: &MapGrid,
    answers: Vec<(MapJob, SpeedRow)>,
) -> Result<Vec<Vec<SpeedRow>>, SweepError> {
    let jobs = grid.jobs();
    let points = grid.points().len();
    let mut per_point: Vec<Vec<(Job, SpeedRow)>> = vec![Vec::new(); points];
    let mut seen = vec![false; jobs.len()];
    for (job, row) in answers {
        let expected = jobs.get(job.index).ok_or_else(|| {
            SweepError::Rows(format!("map job {} is not part of the map", job.index))
        })?;
        if *expected != job {
            return Err(SweepError::Rows(format!(
                "answer for map job {} does not match it (point {}, {} km/h expected)",
                job.index, expected.point, expected.job.speed_km_per_h
            )));
        }
        if std::mem::replace(&mut seen[job.index], true) {
            return Err(SweepError::Rows(format!(
                "map job {} answered twice",
                job.index
            )));
        }
        per_point[job.point].push((job.job, row));
    }
    if let Some(i) = seen.iter().position(|s| !s) {
        return Err(SweepError::Rows(format!(
            "map job {i} (point {}, {} km/h) has no answer",
            jobs[i].point, jobs[i].job.speed_km_per_h
        )));
    }
    let sweep = grid.sweep();
    per_point
        .into_iter()
        .map(|answers| assemble(&sweep, answers))
        .collect()
}

/// What the native map reports while it runs (on the calling thread).
#[derive(Debug, Clone, Copy)]
pub enum MapEvent<'a> {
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
        job: &'a MapJob,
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

/// The whole native map: checks everything first ([`validate_map`]: nothing runs when any
/// input is invalid), runs every job of every point on `threads` threads of the crate's one
/// job runner (one pool for the whole map, so that no core idles between points), puts the
/// rows back per point and decides each point's sweep ([`MapResult::new`]).
pub fn run_map(
    params: &Params,
    grid: &MapGrid,
    limits: &Limits,
    threads: usize,
    on_event: &dyn Fn(MapEvent),
) -> Result<MapResult, SweepError> {
    validate_map(params, grid, limits)?;
    let point_params: Vec<Params> = grid
        .points()
        .iter()
        .map(|p| grid.point_params(params, p))
        .collect::<Result<_, _>>()?;
    let jobs = grid.jobs();
    let eval = |job: &MapJob, progress: &mut dyn FnMut(f64) -> bool| {
        let start = Instant::now();
        run_job(&point_params[job.point], &job.job, progress)
            .map(|row| (row, start.elapsed().as_secs_f64()))
    };
    let answers = jobs::run(&jobs, threads, |_| 1.0, eval, &mut |e| {
        match e {
            Event::Progress {
                fraction,
                done,
                total,
                ..
            } => on_event(MapEvent::Progress {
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
            } => on_event(MapEvent::Done {
                job,
                row,
                seconds: *seconds,
                done,
                total,
            }),
        }
        true
    });
    let answers = match answers {
        Ok(rows) => jobs
            .iter()
            .copied()
            .zip(rows.into_iter().map(|(r, _)| r))
            .collect(),
        Err(Stopped::Failed(e)) => return Err(e),
        Err(Stopped::Cancelled) => return Err(SweepError::Rows("the map was cancelled".into())),
    };
    let rows = assemble_map(grid, answers)?;
    MapResult::new(params, grid, limits, rows)
}
