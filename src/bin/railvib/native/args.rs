//! The command line's arguments (clap).

use clap::{Parser, Subcommand};
use railvib::sweep::{format_limit, LimitKind, Limits};
use std::path::PathBuf;

/// The help of a limit flag: what it bounds, its default and the default's source (the
/// core's, so that no number is typed twice).
fn limit_help(kind: LimitKind) -> String {
    format!(
        "{} A number, or `off` (empty is off too) [default: {}; {}].",
        kind.help(),
        format_limit(Limits::default().get(kind)),
        kind.source()
    )
}

#[derive(Parser)]
#[command(
    name = "railvib",
    version,
    about = "Vertical dynamics of a railway passenger car on a flexible track"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(clap::Args)]
pub struct ParamArgs {
    /// Parameter file (JSON; fields left out take their defaults). Without it: the defaults.
    #[arg(long)]
    pub params: Option<PathBuf>,
    /// Override one field by its dotted path, e.g. `--set flats.0.depth_m=0.002` (repeatable).
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub set: Vec<String>,
    /// A measured rail profile (CSV `x_m,left_m,right_m`); sets `irregularity.kind = measured`.
    #[arg(long, value_name = "CSV")]
    pub measured: Option<PathBuf>,
}

#[derive(Subcommand)]
pub enum Command {
    /// Print the default parameters as JSON, or those of a preset.
    Defaults {
        /// A named parameter set: `table1` (the defaults), `paper` (the paper's model as
        /// published), `paper-rough`, `paper-local`.
        #[arg(long)]
        preset: Option<String>,
    },
    /// Print the parameter specifications (label, unit, default, limits, source) as JSON.
    Specs,
    /// Run a simulation: writes DIR/summary.json and DIR/channels.csv.
    Run {
        #[command(flatten)]
        p: ParamArgs,
        /// Output directory (created if missing).
        #[arg(long)]
        out: PathBuf,
        /// Only these channels in channels.csv, neither sampled nor stored otherwise:
        /// comma-separated names or patterns (`*` any characters, `?` one), e.g.
        /// `body.*,contact.*`. summary.json keeps the peaks of every channel tracked at every
        /// time step and the ride of the body [default: every channel].
        #[arg(long, value_name = "PATTERNS")]
        channels: Option<String>,
    },
    /// Write the rail irregularity profiles the parameters generate, as CSV `x_m,left_m,right_m`.
    Irregularity {
        #[command(flatten)]
        p: ParamArgs,
        /// Length of track to write, from x = 0 (m).
        #[arg(long, allow_negative_numbers = true)]
        length_m: f64,
        /// Output CSV file.
        #[arg(long)]
        out: PathBuf,
    },
    /// Sperling's ride index of one column of a CSV file (with a `time_s` column), as JSON.
    Sperling {
        /// CSV file, e.g. a `channels.csv` written by `railvib run`.
        #[arg(long)]
        csv: PathBuf,
        /// Column to rate, e.g. `body.accel_z` (m/s²).
        #[arg(long)]
        column: String,
        /// `vertical` or `lateral`.
        #[arg(long, default_value = "vertical")]
        direction: railvib::analysis::Direction,
        /// Window length (s).
        #[arg(long, default_value_t = 5.0, allow_negative_numbers = true)]
        window_s: f64,
        /// `amplitude` (the paper's Fourier-amplitude form) or `filter` (weighting filter B(f)).
        #[arg(long, default_value = "amplitude")]
        form: railvib::analysis::SperlingForm,
    },
    /// Speed sweep: the parameters run at each speed (and seed) on several threads, the
    /// permissible speed against limits; writes DIR/sweep.json and DIR/sweep.csv; with
    /// `--vary`, a map of sweeps, DIR/map.json and DIR/map.csv (docs/SWEEP.md).
    Sweep {
        #[command(flatten)]
        p: ParamArgs,
        /// Speeds (km/h): `start:stop:step` (both ends included), a list `40,60,80`, or one.
        #[arg(long, default_value = railvib::sweep::DEFAULT_SPEEDS, allow_hyphen_values = true)]
        speeds: String,
        /// Irregularity seeds (`irregularity.seed`), each speed is run once per seed and the
        /// mean and maximum reported: a list `1,2,3` or a range `1:10`. Default: the seed of
        /// the parameters.
        #[arg(long, allow_hyphen_values = true)]
        seeds: Option<String>,
        /// Output directory (created if missing).
        #[arg(long)]
        out: PathBuf,
        #[arg(long, allow_hyphen_values = true, value_name = "N|off", help = limit_help(LimitKind::WheelRailForce))]
        force_limit_n: Option<String>,
        #[arg(long, allow_hyphen_values = true, value_name = "X|off", help = limit_help(LimitKind::DynamicFactor))]
        dynamic_factor_limit: Option<String>,
        #[arg(long, allow_hyphen_values = true, value_name = "WZ|off", help = limit_help(LimitKind::Sperling))]
        sperling_limit: Option<String>,
        #[arg(long, allow_hyphen_values = true, value_name = "S|off", help = limit_help(LimitKind::ContactLossTime))]
        contact_loss_limit_s: Option<String>,
        /// Worker threads [default: the machine's cores].
        #[arg(long)]
        jobs: Option<usize>,
        /// A map: vary one parameter, `PATH=start:stop:step` (both ends included) or
        /// `PATH=a,b,c`, in the field's own unit (a choice: a list of its options), e.g.
        /// `flats.0.length_m=0.02:0.12:0.02`; repeat once more for every pair of two. The
        /// speed sweep runs at every value; writes DIR/map.json and DIR/map.csv instead of
        /// sweep.json and sweep.csv. A varied flat length (depth) leads: the other size is
        /// derived from it by the flat's shape (docs/SWEEP.md).
        #[arg(long, value_name = "PATH=VALUES")]
        vary: Vec<String>,
    },
    /// Re-run the paper's study (section 3) beside its numbers, with the analytical checks:
    /// writes DIR/study.json and DIR/study.md.
    Study {
        /// Output directory (created if missing).
        #[arg(long)]
        out: PathBuf,
        /// Simulated time of every case (s); the paper's runs are 10 s.
        #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
        duration_s: f64,
        /// Cases run at once (threads).
        #[arg(long, default_value_t = 2)]
        threads: usize,
    },
    /// Natural frequencies (Hz) and mode shapes as JSON.
    Modes {
        #[command(flatten)]
        p: ParamArgs,
        /// The car alone on a rigid track (wheelsets held).
        #[arg(long)]
        rigid_track: bool,
    },
}
