//! The native command line: arguments, commands, failures, input and output.

/// A line on standard error; a closed or full standard error is not a reason to fail.
macro_rules! say {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($t)*);
    }};
}

mod args;
mod commands;
mod failure;
mod io;
mod map;
mod study;
mod sweep;

use args::{Cli, Command};
use clap::Parser;
use commands::{irregularity, modes, run, sperling};
use failure::Failure;
use railvib::params::Params;
use std::process::ExitCode;
use study::study;
use sweep::{sweep, SweepArgs};

pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let r = match cli.command {
        Command::Defaults { preset } => match preset {
            None => io::print_stdout(&Params::default().to_json_pretty()),
            Some(name) => Params::preset(&name)
                .map_err(Failure::from)
                .and_then(|p| io::print_stdout(&p.to_json_pretty())),
        },
        Command::Specs => io::print_stdout(
            &serde_json::to_string_pretty(&Params::specs()).expect("specs serialize"),
        ),
        Command::Run { p, out, channels } => run(&p, &out, channels.as_deref()),
        Command::Modes { p, rigid_track } => modes(&p, rigid_track),
        Command::Study {
            out,
            duration_s,
            threads,
        } => study(&out, duration_s, threads),
        Command::Irregularity { p, length_m, out } => irregularity(&p, length_m, &out),
        Command::Sperling {
            csv,
            column,
            direction,
            window_s,
            form,
        } => sperling(&csv, &column, direction, window_s, form),
        Command::Sweep {
            p,
            speeds,
            seeds,
            out,
            force_limit_n,
            dynamic_factor_limit,
            sperling_limit,
            contact_loss_limit_s,
            jobs,
            vary,
        } => sweep(SweepArgs {
            p: &p,
            speeds: &speeds,
            seeds: seeds.as_deref(),
            out: &out,
            limits: [
                ("force-limit-n", &force_limit_n),
                ("dynamic-factor-limit", &dynamic_factor_limit),
                ("sperling-limit", &sperling_limit),
                ("contact-loss-limit-s", &contact_loss_limit_s),
            ],
            jobs,
            vary: &vary,
        }),
    };
    match r {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            if !f.message.is_empty() {
                say!("railvib: {}", f.message);
            }
            ExitCode::from(f.code)
        }
    }
}
