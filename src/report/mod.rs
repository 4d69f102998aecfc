//! What a run means, built once: [`RunReport::build`] turns a run's [`RunResult`] and its
//! parameters into one typed report — peaks (over an optional settling window), Sperling's
//! index and EN 12299 comfort of the body channels, the car's natural frequencies on a rigid
//! track, statics, contact loss, counts, run time and warnings — and every front end uses it:
//! the command line and the page write `summary.json` with [`RunReport::summary_json`] and
//! `channels.csv` with [`write_channels_csv`]; a sweep row and a study case read their peaks
//! and Sperling values from it.
//!
//! - [`ride`]: Sperling's index and EN 12299 comfort of the body channels;
//! - [`summary`]: the `summary.json` document;
//! - [`csv`](mod@csv): the `channels.csv` table;
//! - [`compare`]: statistics of a run for comparing two runs (B/A), as the page does;
//! - [`units`]: the channels' units as recorded and as shown (kN, mm), and the sidecar
//!   `channels.units.csv`.
//! - [`quality`]: the run's self-check (a half-step re-run, the impact factor, contact loss).

pub mod compare;
pub mod csv;
pub mod quality;
pub mod ride;
pub mod summary;
pub mod units;

pub use compare::{compare_digests, Comparison, RunDigest};
pub use csv::{channels_csv, write_channels_csv, write_csv_header, write_csv_rows, write_run_csv};
pub use quality::Quality;
pub use ride::{BodyComfort, BodySperling, ComfortBlocks};

use crate::params::{Params, Wheel};
use crate::results::{ContactLoss, Peak, PeakSource, RunResult, StaticDeflection};
use crate::solver::modal;

/// The body channels whose ride is rated (vertical): the centre and the points over the
/// bogie pivots.
pub const BODY_CHANNELS: [&str; 3] = [
    "body.accel_z",
    "body.accel_z_over_bogie1",
    "body.accel_z_over_bogie2",
];

/// Default Sperling window (s), as usual in practice and in the paper's Fig. 11.
pub const SPERLING_WINDOW_S: f64 = 5.0;

/// How a run is reduced to its report.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReportOptions {
    /// Peaks are taken over t ≥ `settle_s` (the first instants hold the start-up transient
    /// of the `fe` track, docs/MODEL.md §3.1); `None`: over the whole record.
    pub settle_s: Option<f64>,
    /// Sperling window (s); a record shorter than it is rated over one window of the whole
    /// record.
    pub sperling_window_s: f64,
    /// Whether to compute EN 12299 comfort (about 90 ms for a 10 s record at 5 kHz, 8 % of
    /// the run): `summary.json` has it; a sweep row or a study case reads none of it.
    pub comfort: bool,
    /// Whether to run the self-check ([`Quality::check`]: a re-run of the first
    /// [`quality::HALF_STEP_MIN_WINDOW_S`]–5 % of the run at its step and at half of it, 3 % of
    /// a default run): `summary.json` has it; a sweep row or a study case reads none of it.
    pub quality: bool,
}

impl Default for ReportOptions {
    /// Peaks over the whole record, 5 s Sperling windows, comfort, the self-check: what
    /// `railvib run` reports.
    fn default() -> Self {
        ReportOptions {
            settle_s: None,
            sperling_window_s: SPERLING_WINDOW_S,
            comfort: true,
            quality: true,
        }
    }
}

/// Peak and rms of one channel.
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelSummary {
    /// Channel name.
    pub name: String,
    /// Unit.
    pub unit: &'static str,
    /// Largest |value| over the evaluation interval, with its time.
    pub peak: Peak,
    /// Where that peak comes from.
    pub source: PeakSource,
    /// Whether the channel's peak is tracked at every time step (contact forces and vehicle
    /// accelerations): `resolution: step` in `summary.json`.
    pub step_tracked: bool,
    /// Root mean square over the whole record; `None` for a channel whose samples a channel
    /// selection left out (only its every-step peak is known).
    pub rms: Option<f64>,
}

/// The car's natural frequencies on a rigid track (wheelsets held), ascending.
#[derive(Debug, Clone, PartialEq)]
pub struct RigidTrackModes {
    /// Frequencies (Hz).
    pub frequencies_hz: Vec<f64>,
    /// The coordinate with the largest share of each mode's kinetic energy.
    pub dominant: Vec<String>,
}

/// The car at rest on the track, before the run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Statics {
    /// Static wheel loads (N), by [`Wheel::index`].
    pub wheel_loads_n: [f64; Wheel::COUNT],
    /// Static compression of the primary and secondary suspension (m).
    pub deflection: StaticDeflection,
}

/// What a run means: built by [`RunReport::build`], serialized by [`RunReport::summary_json`].
#[derive(Debug, Clone, PartialEq)]
pub struct RunReport {
    /// The parameters of the run.
    pub params: Params,
    /// The options the report was built with.
    pub options: ReportOptions,
    /// Simulated time of the last sample (s).
    pub duration_s: f64,
    /// Output samples per channel.
    pub samples: usize,
    /// Time steps taken.
    pub steps: u64,
    /// Integration time step (s).
    pub time_step_s: f64,
    /// Coordinates of the coupled system.
    pub dof: usize,
    /// Wall time of the run (s), where the caller measured it.
    pub run_time_s: Option<f64>,
    /// Every channel, in the run's order.
    pub channels: Vec<ChannelSummary>,
    /// Sperling's index of each of [`BODY_CHANNELS`] the run has.
    pub sperling: Vec<BodySperling>,
    /// EN 12299 comfort of each of [`BODY_CHANNELS`] the run has (none unless
    /// [`ReportOptions::comfort`]).
    pub comfort: Vec<BodyComfort>,
    /// Natural frequencies on a rigid track; `None` (with a warning) when they could not be
    /// computed.
    pub modes: Option<RigidTrackModes>,
    /// Static loads and deflections.
    pub statics: Statics,
    /// Loss of contact, by [`Wheel::index`].
    pub contact_loss: [ContactLoss; Wheel::COUNT],
    /// The run's self-check (none unless [`ReportOptions::quality`]).
    pub quality: Option<Quality>,
    /// Everything the reader should know about the run that is not a number: each a
    /// sentence. Add with [`RunReport::push_warning`].
    pub warnings: Vec<String>,
}

impl RunReport {
    /// The report of run `result` of `params`.
    pub fn build(params: &Params, result: &RunResult, options: &ReportOptions) -> RunReport {
        let from_s = options.settle_s.unwrap_or(0.0);
        let mut channels: Vec<ChannelSummary> = result
            .channels
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let (peak, source) = result.peak_after(i, from_s);
                ChannelSummary {
                    name: c.name.clone(),
                    unit: c.unit,
                    peak,
                    source,
                    step_tracked: result.step_tracked(i),
                    rms: Some(crate::analysis::comfort::rms(&c.samples)),
                }
            })
            .collect();
        // The channels a selection left unsampled: their every-step peaks, where they fall
        // inside the evaluation interval (otherwise the peak inside it is not known).
        let inside = result.unsampled.iter().filter(|c| c.peak.time_s >= from_s);
        channels.extend(inside.map(|c| ChannelSummary {
            name: c.name.clone(),
            unit: c.unit,
            peak: c.peak,
            source: PeakSource::Step,
            step_tracked: true,
            rms: None,
        }));
        // The run's own warnings (found before it, from the parameters) first.
        let mut warnings = result.warnings.clone();
        let modes = match modal::modes(params, true) {
            Ok(m) => Some(RigidTrackModes {
                frequencies_hz: m.frequencies_hz,
                dominant: m.modes.into_iter().map(|x| x.dominant).collect(),
            }),
            Err(e) => {
                warnings.push(format!(
                    "the natural frequencies of the car on a rigid track could not be computed: {e}"
                ));
                None
            }
        };
        let quality = options.quality.then(|| Quality::check(params, result));
        if let Some(q) = &quality {
            warnings.extend(q.warnings(params));
        }
        RunReport {
            quality,
            params: params.clone(),
            options: *options,
            duration_s: result.duration_s(),
            samples: result.time_s.len(),
            steps: result.steps,
            time_step_s: result.time_step_s,
            dof: result.dof,
            run_time_s: None,
            channels,
            sperling: ride::sperling_of_body(result, options.sperling_window_s),
            comfort: if options.comfort {
                ride::comfort_of_body(result)
            } else {
                Vec::new()
            },
            modes,
            statics: Statics {
                wheel_loads_n: result.static_wheel_loads_n,
                deflection: result.static_deflection_m,
            },
            contact_loss: result.contact_loss,
            warnings,
        }
    }

    /// Adds a warning (a sentence, e.g. about the flat's geometry or the run's plausibility).
    pub fn push_warning(&mut self, text: impl Into<String>) {
        self.warnings.push(text.into());
    }

    /// The summary of the named channel.
    pub fn channel(&self, name: &str) -> Option<&ChannelSummary> {
        self.channels.iter().find(|c| c.name == name)
    }

    /// The peak of the named channel over the evaluation interval.
    pub fn peak(&self, name: &str) -> Option<Peak> {
        self.channel(name).map(|c| c.peak)
    }

    /// Sperling's index of the named body channel.
    pub fn sperling(&self, name: &str) -> Option<&BodySperling> {
        self.sperling.iter().find(|s| s.channel == name)
    }

    /// The static load of a wheel (N).
    pub fn static_load_n(&self, wheel: Wheel) -> f64 {
        self.statics.wheel_loads_n[wheel.index()]
    }

    /// The contact loss of a wheel.
    pub fn contact_loss_of(&self, wheel: Wheel) -> ContactLoss {
        self.contact_loss[wheel.index()]
    }
}
