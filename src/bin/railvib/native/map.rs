//! `railvib sweep --vary …`: a map, the speed sweep at every value of one or two varied
//! parameters (docs/SWEEP.md), on the crate's one job runner; writes map.json and map.csv.

use super::failure::{load_params, print_warnings, Failure, Use};
use super::io::OutDir;
use super::sweep::{limit_arg, SweepArgs};
use railvib::sweep::{map_warnings, run_map, validate_map, LimitKind, Limits, MapEvent, MapGrid};
use std::sync::atomic::{AtomicI64, Ordering};
use std::time::Instant;

pub fn map(a: SweepArgs) -> Result<(), Failure> {
    let params = load_params(a.p, Use::Run)?;
    let vary: Vec<&str> = a.vary.iter().map(String::as_str).collect();
    let grid = MapGrid::parse(&vary, a.speeds, a.seeds)?;
    let mut limits = Limits::default();
    for ((flag, text), kind) in a.limits.iter().zip(LimitKind::ALL) {
        limit_arg(&mut limits, kind, flag, text)?;
    }
    // Everything is checked before anything runs or is written: every point at every speed.
    validate_map(&params, &grid, &limits)?;
    let mut outputs = OutDir::prepare(a.out, &["map.json", "map.csv"])?;
    print_warnings(&map_warnings(&params, &grid));
    let points = grid.points();
    let njobs = grid.jobs().len();
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let threads = a.jobs.unwrap_or(cores).max(1);
    let varied: Vec<String> = grid
        .vary
        .iter()
        .map(|v| format!("{} ({} values)", v.path, v.values.len()))
        .collect();
    say!(
        "railvib: map of {} × sweep of {} speed(s) × {} seed(s) = {njobs} run(s) on {} thread(s); varied: {}",
        points.len(),
        grid.speeds_km_per_h.len(),
        grid.seeds.len().max(1),
        threads.min(njobs),
        varied.join(", ")
    );
    for v in &grid.vary {
        if let Some(d) = railvib::sweep::vary::derived_size(
            &params,
            &v.path,
            &grid
                .vary
                .iter()
                .map(|x| x.path.as_str())
                .collect::<Vec<_>>(),
        ) {
            say!("railvib: {} leads: {}", v.path, d.rule);
        }
    }
    let start = Instant::now();
    let last = AtomicI64::new(-1);
    let on_event = |e: MapEvent| match e {
        MapEvent::Progress { fraction, .. } => {
            let pct = (fraction * 100.0) as i64 / 10 * 10;
            if last.fetch_max(pct, Ordering::Relaxed) < pct {
                say!(
                    "railvib: {pct:3} % of the map ({:.1} s elapsed)",
                    start.elapsed().as_secs_f64()
                );
            }
        }
        MapEvent::Done {
            job,
            row,
            seconds,
            done,
            total,
        } => {
            let seed = job
                .job
                .seed
                .map(|s| format!(" seed {s}"))
                .unwrap_or_default();
            say!(
                "railvib: [{done}/{total}] {}, {} km/h{seed}: peak force {:.1} kN, dynamic factor {:.2} ({seconds:.1} s)",
                grid.describe(&points[job.point]),
                job.job.speed_km_per_h,
                row.max.peak_force_n / 1e3,
                row.max.dynamic_factor,
            );
        }
    };
    let result = run_map(&params, &grid, &limits, threads, &on_event)?;
    let run_time = start.elapsed().as_secs_f64();
    let json_path = a.out.join("map.json");
    outputs.write_text(
        "map.json",
        &result.to_json_document(run_time, threads.min(njobs)),
    )?;
    let csv_path = a.out.join("map.csv");
    outputs.write_text("map.csv", &result.to_csv())?;
    outputs.commit()?;
    for line in result.summary_lines() {
        say!("railvib: {line}");
    }
    say!(
        "railvib: {njobs} run(s) in {run_time:.2} s; wrote {} and {}",
        json_path.display(),
        csv_path.display()
    );
    Ok(())
}
