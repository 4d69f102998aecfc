//! The command line as scripts use it: outputs, names and exit codes.
#![cfg(not(target_arch = "wasm32"))]

use std::process::Command;

fn railvib() -> Command {
    Command::new(env!("CARGO_BIN_EXE_railvib"))
}

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("railvib-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn defaults_print_the_parameter_tree() {
    let out = railvib().arg("defaults").output().unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["vehicle"]["body_mass_kg"], 38000.0);
    assert_eq!(v["simulation"]["speed_km_per_h"], 80.0);
    assert_eq!(v["track"]["rail_model"], "fe");
}

#[test]
fn invalid_parameters_exit_2_list_every_violation_and_write_nothing() {
    let dir = tmp("invalid");
    let out = railvib()
        .args(["run", "--out"])
        .arg(&dir)
        .args([
            "--set",
            "vehicle.body_mass_kg=-1",
            "--set",
            "simulation.duration_s=0",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("vehicle.body_mass_kg (Car body mass) = -1"),
        "{err}"
    );
    assert!(
        err.contains("simulation.duration_s (Duration) = 0"),
        "{err}"
    );
    assert!(!dir.exists());
    let out = railvib()
        .args(["run", "--out"])
        .arg(&dir)
        .args(["--set", "nope.x=1"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn run_writes_summary_and_channels() {
    let dir = tmp("run");
    let params = dir.with_extension("json");
    std::fs::write(&params, r#"{"simulation": {"duration_s": 0.2}}"#).unwrap();
    let out = railvib()
        .args(["run", "--params"])
        .arg(&params)
        .arg("--out")
        .arg(&dir)
        .args([
            "--set",
            "flats.0.depth_m=0.002",
            "--set",
            "track.rail_model=local",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["params"]["flats"][0]["depth_m"], 0.002);
    assert_eq!(s["static"]["wheel_loads_n"].as_array().unwrap().len(), 8);
    assert_eq!(s["peaks"]["wheelset1.accel_z"]["unit"], "m/s²");
    assert!(
        s["peaks"]["contact.w1_left.force"]["max_abs"]
            .as_f64()
            .unwrap()
            > 61_000.0
    );
    assert!(s["sperling"]["body.accel_z"]["overall"].is_number());
    assert!(s["steps"].as_u64().unwrap() > 0 && s["run_time_s"].is_number());
    assert_eq!(
        s["warnings"],
        serde_json::json!([]),
        "always present, here empty"
    );
    assert!(!String::from_utf8_lossy(&out.stderr).contains("warning:"));
    let csv = std::fs::read_to_string(dir.join("channels.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(header.starts_with("time_s,body.accel_z,"));
    for name in [
        "wheelset1.accel_z",
        "bogie1.accel_pitch",
        "body.accel_z_over_bogie1",
        "contact.w1_left.force",
        "rail.w1_left.disp_z",
    ] {
        assert!(header.split(',').any(|c| c == name), "{name}");
    }
    // 0.2 s at 5 kHz: 1001 samples.
    assert_eq!(csv.lines().count(), 1 + 1001);
    // The Sperling command reads the same file.
    let out = railvib()
        .args(["sperling", "--csv"])
        .arg(dir.join("channels.csv"))
        .args(["--column", "body.accel_z", "--window-s", "0.2"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let r: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(r["overall"].is_number() && r["windows"].is_array() && r["rating"].is_string());
}

#[test]
fn modes_and_irregularity_commands() {
    let out = railvib().args(["modes", "--rigid-track"]).output().unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["frequencies_hz"].as_array().unwrap().len(), 9);
    let f = tmp("irr").with_extension("csv");
    let out = railvib()
        .args([
            "irregularity",
            "--set",
            "irregularity.kind=german-low",
            "--length-m",
            "50",
            "--out",
        ])
        .arg(&f)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&f).unwrap();
    assert_eq!(text.lines().next(), Some("x_m,left_m,right_m"));
    assert!(text.lines().count() > 100);
}

#[test]
fn the_papers_preset_is_printed_and_runs_with_its_warning() {
    // `railvib defaults --preset paper > p.json; railvib run --params p.json --out DIR`.
    let out = railvib()
        .args(["defaults", "--preset", "paper"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let file = tmp("preset").with_extension("json");
    std::fs::write(&file, &out.stdout).unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["track"]["rail_model"], "paper-zone");
    assert_eq!(v["flats"][0]["shape"], "equivalent-dip");
    assert_eq!(v["flats"][0]["length_m"], 0.02);
    let dir = tmp("preset-run");
    let out = railvib()
        .args(["run", "--params"])
        .arg(&file)
        .arg("--out")
        .arg(&dir)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(
        err.lines()
            .any(|l| l.contains("warning: flats.0:") && l.contains("0.111 mm")),
        "{err}"
    );
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    let w = s["warnings"].as_array().unwrap();
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(w[0]
        .as_str()
        .unwrap()
        .contains("cannot be cut into a round wheel"));
    assert_eq!(s["params"]["track"]["rail_model"], "paper-zone");
    assert_eq!(s["dof"], 17 + 20 + 18);
    // `table1` is the defaults; an unknown preset is refused with the list, exit code 2.
    let t1 = railvib()
        .args(["defaults", "--preset", "table1"])
        .output()
        .unwrap();
    let d = railvib().arg("defaults").output().unwrap();
    assert!(t1.status.success());
    assert_eq!(t1.stdout, d.stdout);
    let bad = railvib()
        .args(["defaults", "--preset", "nope"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(
        err.contains("nope")
            && err.contains("table1, table1-rough, paper, paper-rough, paper-local"),
        "{err}"
    );
    assert!(bad.stdout.is_empty());
}
