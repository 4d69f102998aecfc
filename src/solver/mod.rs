//! Static equilibrium, time integration and modal analysis of the coupled system.
// Transcendental functions from the `libm` crate only (clippy.toml lists std's), so that the
// engine's numbers are bit-identical natively and in wasm.
#![warn(clippy::disallowed_methods)]

mod channels;
pub mod eigs;
pub mod modal;
pub mod run;
pub mod stability;
pub mod statics;
pub mod system;

pub use channels::{channel_names, ChannelError, ChannelSelection};
pub use run::{
    simulate, simulate_selected, simulate_streaming, simulate_system, simulate_system_selected,
    SampleSink,
};

use crate::model::excitation::{ExcitationError, Excitations};
use crate::model::track::TrackKind;
use crate::params::{ParamError, Params, Violation};
use crate::validation::Validate;
use system::System;

/// What stops a run before it starts, as violations of the fields: the parameters' own
/// checks, then (when those pass) the time step against the stability limit of the
/// assembled track and car. Quick (milliseconds: no excitation is built, no step taken), so
/// the page calls it on every edit and marks the time step at its field.
pub fn preflight(params: &Params) -> Vec<Violation> {
    preflight_with_limit(params).0
}

/// The largest time step that is stable for the track and car of `params` (s), `None` when
/// the parameters themselves are invalid (the page's help at the time-step field).
pub fn stable_time_step(params: &Params) -> Option<f64> {
    preflight_with_limit(params).1
}

fn preflight_with_limit(params: &Params) -> (Vec<Violation>, Option<f64>) {
    let mut out = params.violations();
    let mut stable = None;
    if out.is_empty() {
        let sys = System::new(
            params,
            TrackKind::kind_for_params(params),
            Excitations::none(),
        );
        let limit = stability::stable_time_step(&sys);
        stable = Some(limit);
        let dt = params.simulation.time_step_s;
        if dt > limit {
            out.push(Violation {
                suggestion: Some(
                    format!("{:.3e}", stability::advised_step(limit))
                        .parse()
                        .unwrap_or(limit),
                ),
                path: "simulation.time_step_s".into(),
                value: format!("{dt}"),
                constraint: stability::limit_text(limit),
            });
        }
    }
    (out, stable)
}
use thiserror::Error;

/// Why a run could not be completed.
#[derive(Debug, Error)]
pub enum EngineError {
    /// The parameters failed validation.
    #[error("{0}")]
    Invalid(ParamError),
    /// An excitation could not be built (e.g. a bad measured profile).
    #[error("excitation: {0}")]
    Excitation(ExcitationError),
    /// The time step exceeds the stability limit of the explicit integration.
    #[error("simulation.time_step_s = {dt} s {}", stability::limit_text(*.limit))]
    TimeStepTooLarge {
        /// The time step asked for (s).
        dt: f64,
        /// The largest stable step (s).
        limit: f64,
    },
    /// The static equilibrium could not be found.
    #[error("static equilibrium: {reason}")]
    Static {
        /// What went wrong.
        reason: String,
    },
    /// The solution blew up.
    #[error("numerical instability at t = {time_s:.6} s in {location} (displaced {value:.3e}, beyond the blow-up bound of 1 m or 1 rad); reduce simulation.time_step_s or check the parameters")]
    Unstable {
        /// Simulated time of detection (s).
        time_s: f64,
        /// The coordinate that blew up.
        location: String,
        /// How far it moved (m or rad): from the start for the car, from unloaded for the track.
        value: f64,
    },
    /// The modal analysis of a large model failed (the eigen-solver did not converge).
    #[error("modal analysis: {reason}")]
    Modal {
        /// What went wrong.
        reason: String,
    },
    /// The channel selection names no channel of the run.
    #[error("{0}")]
    Channels(ChannelError),
    /// The run was cancelled by its caller.
    #[error("cancelled at t = {time_s:.4} s")]
    Cancelled {
        /// Simulated time reached (s).
        time_s: f64,
    },
}
