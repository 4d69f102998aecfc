//! What to sweep: the grid of speeds and irregularity seeds, parsed from the command line's
//! text (`10:160:10`, `40,60,80`; `1,2,3`, `1:5`) and checked, and the list of jobs it makes.

use super::error::SweepError;
use crate::params::spec::number_text;
use crate::params::Params;
use serde::{Deserialize, Serialize};

/// The default speeds: 10 to 160 km/h in steps of 10 km/h (16 runs; a chosen default,
/// docs/SWEEP.md).
pub const DEFAULT_SPEEDS: &str = "10:160:10";

/// Largest number of speeds in one sweep.
pub const MAX_SPEEDS: usize = 1000;

/// Largest number of seeds in one sweep.
pub const MAX_SEEDS: usize = 1000;

/// Largest number of runs (speeds × seeds) in one sweep.
pub const MAX_JOBS: usize = 10_000;

/// Speeds and seeds of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepGrid {
    /// Speeds (km/h), strictly increasing.
    pub speeds_km_per_h: Vec<f64>,
    /// Irregularity seeds (`irregularity.seed`), each speed is run once per seed; empty: one
    /// run per speed with the seed of the parameters.
    #[serde(default)]
    pub seeds: Vec<u64>,
}

impl Default for SweepGrid {
    /// 10–160 km/h in steps of 10 km/h, the seed of the parameters.
    fn default() -> Self {
        SweepGrid {
            speeds_km_per_h: parse_speeds(DEFAULT_SPEEDS).expect("the default speeds parse"),
            seeds: Vec::new(),
        }
    }
}

/// One run of a sweep: a speed and a seed. A browser worker pool hands these out one at a
/// time; `assemble` puts the answers back in order.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Job {
    /// Position in [`SweepGrid::jobs`] (0-based).
    pub index: usize,
    /// Position of the speed in [`SweepGrid::speeds_km_per_h`].
    pub speed_index: usize,
    /// Speed (km/h).
    pub speed_km_per_h: f64,
    /// Irregularity seed, or `None` for the seed of the parameters.
    pub seed: Option<u64>,
}

impl SweepGrid {
    /// Parses speeds (`start:stop:step`, a comma list or one value) and optional seeds (a
    /// comma list or `first:last`), and checks them.
    pub fn parse(speeds: &str, seeds: Option<&str>) -> Result<SweepGrid, SweepError> {
        let grid = SweepGrid {
            speeds_km_per_h: parse_speeds(speeds)?,
            seeds: match seeds {
                Some(s) => parse_seeds(s)?,
                None => Vec::new(),
            },
        };
        grid.validate()?;
        Ok(grid)
    }

    /// Checks the speeds (finite, within the parameter range of `simulation.speed_km_per_h`,
    /// strictly increasing, at most [`MAX_SPEEDS`]) and the seeds (distinct, at most
    /// [`MAX_SEEDS`], within the range of `irregularity.seed`).
    pub fn validate(&self) -> Result<(), SweepError> {
        let text = speeds_text(&self.speeds_km_per_h);
        let bad = |reason: String| SweepError::Speeds {
            text: text.clone(),
            reason,
        };
        if self.speeds_km_per_h.is_empty() {
            return Err(bad("no speeds".into()));
        }
        if self.speeds_km_per_h.len() > MAX_SPEEDS {
            return Err(bad(format!(
                "{} speeds; at most {MAX_SPEEDS}",
                self.speeds_km_per_h.len()
            )));
        }
        let (lo, hi) = speed_range();
        for &v in &self.speeds_km_per_h {
            if !v.is_finite() || v < lo || v > hi {
                return Err(bad(format!(
                    "speed {} km/h is outside {lo}–{hi} km/h (the range of simulation.speed_km_per_h)",
                    number_text(v)
                )));
            }
        }
        for w in self.speeds_km_per_h.windows(2) {
            if w[1] <= w[0] {
                return Err(bad(format!(
                    "speeds must be strictly increasing: {} km/h follows {} km/h",
                    w[1], w[0]
                )));
            }
        }
        let seeds_text = self
            .seeds
            .iter()
            .map(|s| s.to_string())
            .collect::<Vec<_>>()
            .join(",");
        let bad_seed = |reason: String| SweepError::Seeds {
            text: seeds_text.clone(),
            reason,
        };
        if self.seeds.len() > MAX_SEEDS {
            return Err(bad_seed(format!(
                "{} seeds; at most {MAX_SEEDS}",
                self.seeds.len()
            )));
        }
        let max_seed = seed_max();
        for (i, s) in self.seeds.iter().enumerate() {
            if *s > max_seed {
                return Err(bad_seed(format!(
                    "seed {s} exceeds {max_seed} (the range of irregularity.seed)"
                )));
            }
            if self.seeds[..i].contains(s) {
                return Err(bad_seed(format!("seed {s} appears twice")));
            }
        }
        let jobs = self.speeds_km_per_h.len() * self.seeds.len().max(1);
        if jobs > MAX_JOBS {
            return Err(bad(format!(
                "{jobs} runs (speeds × seeds); at most {MAX_JOBS}"
            )));
        }
        Ok(())
    }

    /// Every run of the sweep, speed by speed and, within a speed, seed by seed.
    pub fn jobs(&self) -> Vec<Job> {
        let seeds: Vec<Option<u64>> = if self.seeds.is_empty() {
            vec![None]
        } else {
            self.seeds.iter().copied().map(Some).collect()
        };
        let mut out = Vec::with_capacity(self.speeds_km_per_h.len() * seeds.len());
        for (speed_index, &speed) in self.speeds_km_per_h.iter().enumerate() {
            for &seed in &seeds {
                out.push(Job {
                    index: out.len(),
                    speed_index,
                    speed_km_per_h: speed,
                    seed,
                });
            }
        }
        out
    }
}

/// The allowed range of `simulation.speed_km_per_h` (km/h), from the parameter specs.
pub fn speed_range() -> (f64, f64) {
    let s = Params::spec_of("simulation.speed_km_per_h");
    (
        s.as_ref().and_then(|s| s.min).unwrap_or(0.0),
        s.as_ref().and_then(|s| s.max).unwrap_or(400.0),
    )
}

fn seed_max() -> u64 {
    Params::spec_of("irregularity.seed")
        .and_then(|s| s.max)
        .map_or(u64::MAX, |m| m as u64)
}

fn speeds_text(v: &[f64]) -> String {
    let mut s = v
        .iter()
        .take(8)
        .map(|x| x.to_string())
        .collect::<Vec<_>>()
        .join(",");
    if v.len() > 8 {
        s.push_str(",…");
    }
    s
}

fn number(given: &str, part: &str, what: &str) -> Result<f64, SweepError> {
    let v: f64 = part.trim().parse().map_err(|_| SweepError::Speeds {
        text: given.into(),
        reason: format!("{what} `{}` is not a number (km/h)", part.trim()),
    })?;
    if !v.is_finite() {
        return Err(SweepError::Speeds {
            text: given.into(),
            reason: format!("{what} `{}` is not finite", part.trim()),
        });
    }
    Ok(v)
}

/// Rounds to the nearest nanometre per hour, so that `0.5:1:0.1` gives 0.8, not
/// 0.8000000000000002.
fn tidy(v: f64) -> f64 {
    (v * 1e9).round() / 1e9
}

/// Parses speeds in km/h: `start:stop:step` (inclusive of both ends; stop − start must be a
/// whole number of steps), a comma list `40,60,80` (strictly increasing) or one value `80`.
/// Range checks are done by [`SweepGrid::validate`].
pub fn parse_speeds(text: &str) -> Result<Vec<f64>, SweepError> {
    let given = text.trim();
    let bad = |reason: String| SweepError::Speeds {
        text: given.into(),
        reason,
    };
    if given.is_empty() {
        return Err(bad(
            "empty; expected start:stop:step (e.g. 10:160:10), a list (40,60,80) or one speed"
                .into(),
        ));
    }
    if given.contains(':') {
        let parts: Vec<&str> = given.split(':').collect();
        if parts.len() != 3 {
            return Err(bad(format!(
                "expected start:stop:step with three numbers (e.g. 10:160:10), got {} part(s)",
                parts.len()
            )));
        }
        let start = number(given, parts[0], "start")?;
        let stop = number(given, parts[1], "stop")?;
        let step = number(given, parts[2], "step")?;
        if step <= 0.0 {
            return Err(bad(format!(
                "step {} km/h must be positive",
                number_text(step)
            )));
        }
        if stop < start {
            return Err(bad(format!(
                "stop {} km/h is below start {} km/h",
                number_text(stop),
                number_text(start)
            )));
        }
        let n = (stop - start) / step;
        if n > MAX_SPEEDS as f64 {
            return Err(bad(format!(
                "{} speeds; at most {MAX_SPEEDS}",
                number_text(n.floor() + 1.0)
            )));
        }
        let k = n.round();
        if (n - k).abs() > 1e-9 * k.max(1.0) {
            let lower = tidy(start + n.floor() * step);
            let upper = tidy(start + n.ceil() * step);
            return Err(bad(format!(
                "stop − start = {} km/h is not a whole number of {step} km/h steps; use stop {lower} or {upper}",
                tidy(stop - start)
            )));
        }
        let k = k as usize;
        Ok((0..=k)
            .map(|i| {
                if i == k {
                    stop
                } else {
                    tidy(start + i as f64 * step)
                }
            })
            .collect())
    } else {
        let v = given
            .split(',')
            .map(|p| number(given, p, "speed"))
            .collect::<Result<Vec<f64>, _>>()?;
        if v.len() > MAX_SPEEDS {
            return Err(bad(format!("{} speeds; at most {MAX_SPEEDS}", v.len())));
        }
        for w in v.windows(2) {
            if w[1] <= w[0] {
                return Err(bad(format!(
                    "a list of speeds must be strictly increasing: {} km/h follows {} km/h",
                    w[1], w[0]
                )));
            }
        }
        Ok(v)
    }
}

/// Parses irregularity seeds: a comma list `1,2,3` (distinct) or an inclusive range `1:10`.
pub fn parse_seeds(text: &str) -> Result<Vec<u64>, SweepError> {
    let given = text.trim();
    let bad = |reason: String| SweepError::Seeds {
        text: given.into(),
        reason,
    };
    let int = |p: &str| -> Result<u64, SweepError> {
        p.trim().parse::<u64>().map_err(|_| {
            bad(format!(
                "`{}` is not a whole number ≥ 0 (seeds are integers)",
                p.trim()
            ))
        })
    };
    if given.is_empty() {
        return Err(bad(
            "empty; expected a list (1,2,3) or a range (1:10)".into()
        ));
    }
    let seeds: Vec<u64> = if given.contains(':') {
        let parts: Vec<&str> = given.split(':').collect();
        if parts.len() != 2 {
            return Err(bad("a range of seeds is first:last (e.g. 1:10)".into()));
        }
        let (a, b) = (int(parts[0])?, int(parts[1])?);
        if b < a {
            return Err(bad(format!("last seed {b} is below first seed {a}")));
        }
        if b - a >= MAX_SEEDS as u64 {
            return Err(bad(format!(
                "{} seeds; at most {MAX_SEEDS}",
                (b - a).saturating_add(1)
            )));
        }
        (a..=b).collect()
    } else {
        given.split(',').map(int).collect::<Result<_, _>>()?
    };
    for (i, s) in seeds.iter().enumerate() {
        if seeds[..i].contains(s) {
            return Err(bad(format!("seed {s} appears twice")));
        }
    }
    if seeds.len() > MAX_SEEDS {
        return Err(bad(format!("{} seeds; at most {MAX_SEEDS}", seeds.len())));
    }
    Ok(seeds)
}
