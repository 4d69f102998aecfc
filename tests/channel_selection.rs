//! Channel selection (`simulate_selected`, `railvib run --channels`) and the numbers of
//! channels.csv. Truth throughout: the run that stores every channel. A selection changes
//! what is stored, never a number: the selected samples, the every-step peaks and a sweep's
//! row are bit-identical to that run's, and every number of channels.csv reads back as the
//! f64 it was written from.
#![cfg(not(target_arch = "wasm32"))]

use railvib::params::{IrregularityKind, Params};
use railvib::report::{write_run_csv, ReportOptions, RunReport};
use railvib::results::RunResult;
use railvib::solver::{
    channel_names, simulate, simulate_selected, simulate_streaming, ChannelError, ChannelSelection,
    EngineError,
};
use railvib::sweep::{row_from_result, run_speed};
use std::process::Command;

/// 0.3 s of the reference case (the flat strikes at about 0.17 s) on German low rails.
fn reference() -> Params {
    let mut p = Params::default();
    p.irregularity.kind = IrregularityKind::GermanLow;
    p.simulation.duration_s = 0.3;
    p
}

fn full(p: &Params) -> RunResult {
    simulate(p, &mut |_| true).expect("the reference case runs")
}

#[test]
fn a_selection_stores_the_selected_samples_bit_for_bit_and_keeps_every_step_peak() {
    let p = reference();
    let all = full(&p);
    let sel = ChannelSelection::parse("body.disp*,contact.w1_*,rail.w2_left.accel_z").unwrap();
    let r = simulate_selected(&p, &sel, &mut |_| true).unwrap();
    let names: Vec<&str> = r.channels.iter().map(|c| c.name.as_str()).collect();
    let expected: Vec<&str> = all
        .channels
        .iter()
        .map(|c| c.name.as_str())
        .filter(|n| {
            n.starts_with("body.disp")
                || n.starts_with("contact.w1_")
                || *n == "rail.w2_left.accel_z"
        })
        .collect();
    assert_eq!(names, expected, "the selected channels in the run's order");
    assert_eq!(r.time_s, all.time_s);
    for (c, sp) in r.channels.iter().zip(&r.step_peaks) {
        let i = all.channel_index(&c.name).unwrap();
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(
            bits(&c.samples),
            bits(&all.channels[i].samples),
            "{}",
            c.name
        );
        assert_eq!(*sp, all.step_peaks[i], "{}", c.name);
    }
    // Every channel tracked at every step keeps its peak, sampled or not.
    let tracked = all.step_peaks.iter().filter(|p| p.is_some()).count();
    let kept = r.step_peaks.iter().filter(|p| p.is_some()).count() + r.unsampled.len();
    assert_eq!(kept, tracked);
    for u in &r.unsampled {
        let i = all.channel_index(&u.name).unwrap();
        assert_eq!(Some(u.peak), all.step_peaks[i], "{}", u.name);
        assert_eq!(r.peak(&u.name), all.peak(&u.name), "{}", u.name);
    }
    assert!(r.unsampled.iter().any(|u| u.name == "wheelset1.accel_z"));
    // The report: the peaks of every stored and every tracked channel, as the full run's.
    let (a, b) = (
        RunReport::build(&p, &all, &ReportOptions::default()),
        RunReport::build(&p, &r, &ReportOptions::default()),
    );
    for c in &b.channels {
        assert_eq!(Some(c.peak), a.peak(&c.name), "{}", c.name);
    }
    assert_eq!(b.channels.len(), names.len() + r.unsampled.len());
    assert!(b.sperling.is_empty(), "no body acceleration was stored");
}

#[test]
fn a_sweep_row_from_the_rows_channels_equals_the_row_of_the_full_run() {
    let p = reference();
    let row = run_speed(&p, 80.0, None).unwrap();
    let from_full = row_from_result(&p, &full(&p)).unwrap();
    assert_eq!(row, from_full);
    assert!(row.mean.body_sperling_z.is_some());
}

#[test]
fn a_pattern_that_matches_nothing_is_refused_with_the_names() {
    let p = reference();
    let sel = ChannelSelection::parse("body.*,sleeper.w9*").unwrap();
    match simulate_selected(&p, &sel, &mut |_| true) {
        Err(EngineError::Channels(ChannelError::NoMatch { pattern, available })) => {
            assert_eq!(pattern, "sleeper.w9*");
            assert_eq!(available, channel_names(&p).join(", "));
        }
        other => panic!(
            "expected a refusal, got {:?}",
            other.map(|r| r.channels.len())
        ),
    }
}

#[test]
fn channels_csv_of_a_run_reads_back_bit_identical() {
    let p = reference();
    let r = full(&p);
    let mut text = Vec::new();
    write_run_csv(&mut text, &r).unwrap();
    let text = String::from_utf8(text).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header[0], "time_s");
    let names: Vec<&str> = r.channels.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(header[1..], names[..]);
    let mut rows = 0;
    for (i, line) in lines.enumerate() {
        let cells: Vec<f64> = line.split(',').map(|c| c.parse().unwrap()).collect();
        assert_eq!(cells.len(), 1 + names.len());
        assert_eq!(
            cells[0].to_bits(),
            r.time_s[i].to_bits(),
            "time at line {}",
            i + 2
        );
        for (c, v) in r.channels.iter().zip(&cells[1..]) {
            assert_eq!(
                v.to_bits(),
                c.samples[i].to_bits(),
                "{} at line {}",
                c.name,
                i + 2
            );
        }
        rows += 1;
    }
    assert_eq!(rows, r.time_s.len());
}

/// Truth: the run's result. The samples handed out while the run goes on are, at every
/// hand-over, the first samples of the finished run, bit for bit, growing to all of them at
/// the last; and the result is the one `simulate_selected` gives.
#[test]
fn the_samples_handed_out_during_a_run_are_those_of_its_result() {
    let p = reference();
    let sel = ChannelSelection::parse("body.*,contact.*").unwrap();
    let mut seen: Vec<(Vec<f64>, Vec<Vec<f64>>)> = Vec::new();
    let r = simulate_streaming(&p, &sel, &mut |_| true, &mut |t, c| {
        seen.push((t.to_vec(), c.iter().map(|c| c.samples.clone()).collect()))
    })
    .unwrap();
    let plain = simulate_selected(&p, &sel, &mut |_| true).unwrap();
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&r.time_s), bits(&plain.time_s));
    for (a, b) in r.channels.iter().zip(&plain.channels) {
        assert_eq!((&a.name, bits(&a.samples)), (&b.name, bits(&b.samples)));
    }
    assert!(seen.len() > 100, "{} hand-overs", seen.len());
    let mut before = 0;
    for (t, cs) in &seen {
        assert!(t.len() >= before);
        before = t.len();
        assert_eq!(bits(t), bits(&r.time_s[..t.len()]));
        assert_eq!(cs.len(), r.channels.len());
        for (s, c) in cs.iter().zip(&r.channels) {
            assert_eq!(bits(s), bits(&c.samples[..t.len()]), "{}", c.name);
        }
    }
    assert_eq!(
        before,
        r.time_s.len(),
        "the last hand-over has every sample"
    );
}

/// Truth: the library's writer of a whole run. `railvib run` writes channels.csv while the
/// run goes on; the file is the text `write_run_csv` makes of the finished run.
#[test]
fn run_writes_during_the_run_the_text_of_the_whole_run() {
    let dir = tmp("streamed");
    let mut p = reference();
    p.simulation.duration_s = 0.2;
    let out = railvib()
        .args(["run", "--out"])
        .arg(&dir)
        .args(["--set", "irregularity.kind=german-low"])
        .args(["--set", "simulation.duration_s=0.2"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut expected = Vec::new();
    write_run_csv(&mut expected, &full(&p)).unwrap();
    let written = std::fs::read(dir.join("channels.csv")).unwrap();
    assert!(
        written == expected,
        "channels.csv differs from write_run_csv"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Truth: the device that is always full (`/dev/full`, every write fails with ENOSPC).
/// channels.csv pointing there makes the writer fail at its first block: the run stops at
/// once instead of running its 10 s to the end, exits non-zero naming the file, and leaves
/// no file behind: no summary.json, no temporary file, and the link the user made is left as
/// it was (a device is written in place, never replaced or removed).
#[cfg(target_os = "linux")]
#[test]
fn a_writer_that_fails_stops_the_run_and_leaves_no_file() {
    let dir = tmp("full");
    std::fs::create_dir_all(&dir).unwrap();
    std::os::unix::fs::symlink("/dev/full", dir.join("channels.csv")).unwrap();
    let start = std::time::Instant::now();
    let out = railvib()
        .args(["run", "--out"])
        .arg(&dir)
        .args(["--set", "irregularity.kind=german-low"])
        .output()
        .unwrap();
    let took = start.elapsed().as_secs_f64();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("channels.csv") && err.contains("No space left"),
        "{err}"
    );
    assert!(
        !err.contains("100 % simulated"),
        "the run was not stopped: {err}"
    );
    let link = std::fs::symlink_metadata(dir.join("channels.csv")).unwrap();
    assert!(link.file_type().is_symlink());
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(left, ["channels.csv"], "files left behind");
    assert!(took < 30.0, "{took} s");
    let _ = std::fs::remove_dir_all(&dir);
}

fn railvib() -> Command {
    Command::new(env!("CARGO_BIN_EXE_railvib"))
}

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("railvib-channels-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn run_channels_writes_only_the_selected_columns() {
    let dir = tmp("run");
    let out = railvib()
        .args(["run", "--channels", "contact.*,wheelset1.accel_z", "--out"])
        .arg(&dir)
        .args(["--set", "simulation.duration_s=0.05"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = std::fs::read_to_string(dir.join("channels.csv")).unwrap();
    let mut expected = vec!["time_s", "wheelset1.accel_z"];
    let contacts: Vec<String> = railvib::params::Wheel::ALL
        .iter()
        .map(|w| format!("contact.{}.force", w.label()))
        .collect();
    expected.extend(contacts.iter().map(String::as_str));
    assert_eq!(csv.lines().next().unwrap(), expected.join(","));
    assert_eq!(csv.lines().count(), 1 + 251);
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    // Tracked at every step, so in the peaks though not selected; the body's ride is kept.
    assert_eq!(s["peaks"]["bogie1.accel_z"]["resolution"], "step");
    assert!(s["peaks"].get("rail.w1_left.disp_z").is_none());
    assert!(s["sperling"]["body.accel_z"]["overall"].is_number());
    assert!(s["comfort"]["body.accel_z"].is_object());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn run_channels_refuses_an_unknown_pattern_with_exit_2_and_the_names() {
    let dir = tmp("unknown");
    let out = railvib()
        .args(["run", "--channels", "body.*,bogie3.*", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("`bogie3.*` matches no channel"), "{err}");
    assert!(
        err.contains("bogie2.disp_pitch, wheelset1.accel_z"),
        "{err}"
    );
    assert!(!dir.exists(), "nothing written");
    for bad in ["", "body.*,", " , "] {
        let out = railvib()
            .args(["run", "--channels", bad, "--out"])
            .arg(&dir)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "`{bad}`");
    }
}
