//! What a run records, as data: named output channels, the every-step peaks, static loads,
//! contact loss. What the run means (peaks with a settling window, Sperling, EN 12299, modes,
//! warnings) is built above the solver, by `crate::report`.
//!
//! Channel names are stable (scripts depend on them) and documented in `docs/MODEL.md`:
//! `body.accel_z`, `bogie1.accel_pitch`, `wheelset1.accel_roll`, `contact.w1_left.force`,
//! `rail.w1_left.disp_z`, ... Vertical displacements and accelerations are positive
//! downwards; contact forces are positive in compression.

use crate::params::Wheel;
use serde::Serialize;

/// One sampled output signal.
#[derive(Debug, Clone, Serialize)]
pub struct Channel {
    /// Stable name, e.g. `wheelset1.accel_z`.
    pub name: String,
    /// Unit, e.g. `m/s²`.
    pub unit: &'static str,
    /// Samples at the times of [`RunResult::time_s`].
    pub samples: Vec<f64>,
}

/// Loss of contact at one wheel during a run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct ContactLoss {
    /// Total time without contact (s).
    pub total_s: f64,
    /// Number of separate losses.
    pub events: u32,
    /// Time of the first loss (s), if any.
    pub first_s: Option<f64>,
}

/// Everything a run produces.
#[derive(Debug, Clone, Serialize)]
pub struct RunResult {
    /// Sample times (s).
    pub time_s: Vec<f64>,
    /// Output channels.
    pub channels: Vec<Channel>,
    /// Static wheel loads (N), by [`Wheel::index`].
    pub static_wheel_loads_n: [f64; Wheel::COUNT],
    /// Static compression of the suspension under the car's weight (m, positive compressed):
    /// the mean over the bogies of body minus bogie (secondary) and over the wheelsets of
    /// bogie minus wheelset (primary). A linear model holds any value; a real suspension
    /// travels some 0.05 m (primary) and 0.2 m (secondary) before its stops.
    pub static_deflection_m: StaticDeflection,
    /// Time steps taken.
    pub steps: u64,
    /// Integration time step (s).
    pub time_step_s: f64,
    /// Number of coordinates of the coupled system.
    pub dof: usize,
    /// Loss of contact per wheel.
    pub contact_loss: [ContactLoss; Wheel::COUNT],
    /// Per channel (same order), the peak over every time step where it is tracked (contact
    /// forces and vehicle accelerations); `None` where only the output samples are known.
    pub step_peaks: Vec<Option<Peak>>,
    /// The channels tracked at every time step that a channel selection left out of
    /// `channels` (`solver::simulate_selected`): their every-step peaks; empty when every
    /// channel is stored.
    pub unsampled: Vec<UnsampledChannel>,
    /// Warnings about the parameters of the run, found before it (inputs used as given
    /// although not physically consistent, and the like). Empty when there are none.
    pub warnings: Vec<String>,
}

/// A channel tracked at every time step whose samples were not stored.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UnsampledChannel {
    /// Stable name, e.g. `wheelset1.accel_z`.
    pub name: String,
    /// Unit.
    pub unit: &'static str,
    /// The peak over every time step of the run.
    pub peak: Peak,
}

/// Static compression of the primary and secondary suspension (m).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct StaticDeflection {
    /// Bogie frame below its wheelsets' axles, mean of the four wheelsets (m).
    pub primary: f64,
    /// Body below its bogies, mean of the two bogies (m).
    pub secondary: f64,
}

/// Peak statistics of one channel.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Peak {
    /// Largest absolute value.
    pub max_abs: f64,
    /// Time of that value (s).
    pub time_s: f64,
}

/// Where a peak comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum PeakSource {
    /// Found at every time step (contact forces and vehicle accelerations).
    Step,
    /// Found among the output samples.
    Output,
}

impl PeakSource {
    /// `step` or `output`, as in `summary.json` and the study's case results.
    pub fn as_str(self) -> &'static str {
        match self {
            PeakSource::Step => "step",
            PeakSource::Output => "output",
        }
    }
}

impl RunResult {
    /// The channel of that name.
    pub fn channel(&self, name: &str) -> Option<&Channel> {
        self.channels.iter().find(|c| c.name == name)
    }

    /// Position of the channel of that name.
    pub fn channel_index(&self, name: &str) -> Option<usize> {
        self.channels.iter().position(|c| c.name == name)
    }

    /// Simulated time of the last sample (s); 0 without samples.
    pub fn duration_s(&self) -> f64 {
        self.time_s.last().copied().unwrap_or(0.0)
    }

    /// Whether the peak of channel `i` is tracked at every time step.
    pub fn step_tracked(&self, i: usize) -> bool {
        self.step_peaks.get(i).copied().flatten().is_some()
    }

    /// Peak of the named channel over the whole record: over every time step where tracked
    /// (sampled or not), else over the samples.
    pub fn peak(&self, name: &str) -> Option<Peak> {
        match self.channel_index(name) {
            Some(i) => Some(self.peak_after(i, 0.0).0),
            None => self
                .unsampled
                .iter()
                .find(|c| c.name == name)
                .map(|c| c.peak),
        }
    }

    /// Peak of channel `i` over t ≥ `from_s`: the every-step peak where it is tracked, falls
    /// inside the interval and is at least the largest output sample there (it is then the
    /// true peak there), else the largest output sample inside the interval.
    pub fn peak_after(&self, i: usize, from_s: f64) -> (Peak, PeakSource) {
        let first = self.time_s.partition_point(|t| *t < from_s);
        let sampled = peak_of(&self.channels[i].samples[first..], &self.time_s[first..]);
        match self.step_peaks.get(i).copied().flatten() {
            Some(s) if s.time_s >= from_s && s.max_abs >= sampled.max_abs => (s, PeakSource::Step),
            _ => (sampled, PeakSource::Output),
        }
    }
}

/// Largest |x| and its time.
pub fn peak_of(samples: &[f64], time_s: &[f64]) -> Peak {
    let mut best = Peak {
        max_abs: 0.0,
        time_s: time_s.first().copied().unwrap_or(0.0),
    };
    for (x, t) in samples.iter().zip(time_s) {
        if x.abs() > best.max_abs {
            best = Peak {
                max_abs: x.abs(),
                time_s: *t,
            };
        }
    }
    best
}
