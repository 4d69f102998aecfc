//! The benchmark's reference case for profilers (`valgrind --tool=callgrind`, `perf record`)
//! and for comparing targets (run it as wasm32-wasip1 under node's WASI: pkg-scripts/wasi.mjs):
//! `cargo run --profile profiling --example engine_profile -- [fe|local] [duration_s] [parts]`.
//! Prints the engine time and the run's step count; with `parts`, also the time of 40 000
//! evaluations of each part of a step, best of ten blocks (track forces, whole accelerations, whole steps).

use railvib::model::excitation::Excitations;
use railvib::params::{IrregularityKind, Params, RailModel};
use railvib::solver::run::Stepper;
use railvib::solver::statics::solve_static;
use railvib::solver::system::{ContactState, System};
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut p = Params::default();
    p.irregularity.kind = IrregularityKind::GermanLow;
    if args.first().map(String::as_str) == Some("local") {
        p.track.rail_model = RailModel::Local;
    }
    if let Some(d) = args.get(1) {
        p.simulation.duration_s = d.parse().expect("a duration in s");
    }
    let t0 = Instant::now();
    let r = railvib::solver::simulate(&p, &mut |_| true).expect("the reference case runs");
    println!(
        "{} steps, {} DOF, {:.3} s",
        r.steps,
        r.dof,
        t0.elapsed().as_secs_f64()
    );
    if args.get(2).map(String::as_str) != Some("parts") {
        return;
    }
    let lap = |label: &str, t0: Instant| {
        println!("{label}: {:.1} ms", t0.elapsed().as_secs_f64() * 1e3);
        Instant::now()
    };
    let t = Instant::now();
    let ex = Excitations::from_params(&p).expect("excitations");
    let t = lap("excitations", t);
    let sys = System::new(&p, railvib::model::track::TrackModel::kind_for(&p), ex);
    let t = lap("system", t);
    std::hint::black_box(railvib::solver::stability::stable_time_step(&sys));
    let t = lap("stability limit", t);
    let st = solve_static(&sys, sys.car_x0).expect("statics");
    lap("statics", t);
    let n = sys.n;
    let v = vec![1e-3; n];
    let mut out = vec![0.0; n];
    let reps = 4_000;
    let time = |label: &str, f: &mut dyn FnMut()| {
        let best = (0..10)
            .map(|_| {
                let t0 = Instant::now();
                for _ in 0..reps {
                    f();
                }
                t0.elapsed().as_secs_f64()
            })
            .fold(f64::INFINITY, f64::min);
        println!(
            "{label}: {:.1} ns per call (best of 10 × {reps})",
            best / reps as f64 * 1e9
        );
    };
    time("track internal_accelerations", &mut || {
        sys.track.internal_accelerations(
            std::hint::black_box(&st.x[17..]),
            &v[17..],
            &sys.inv_mass[17..],
            &mut out[17..],
        )
    });
    let mut cs = ContactState::default();
    time("System::accelerations", &mut || {
        sys.accelerations(
            std::hint::black_box(&st.x),
            &v,
            0.01,
            sys.car_x0,
            &mut out,
            &mut cs,
        )
    });
    let mut s = Stepper::new(&sys, st.x.clone(), vec![0.0; n], p.simulation.time_step_s);
    time("Stepper::advance", &mut || s.advance());
    std::hint::black_box(&out);
}
