//! Maps of sweeps against the sweep itself: a map's rows equal single sweeps run at those
//! values with parameters set by hand (bitwise), each point's permissible speed is the one
//! the sweep decides, `map.csv` is the sweep's CSV of each point with the varied values and
//! the point's verdict around it, the rules are compared at the flat actually simulated, and
//! the command line refuses a bad `--vary` naming the field, writes map.json/map.csv, and
//! without `--vary` writes the sweep's files exactly as the library writes them. Short runs.
#![cfg(not(target_arch = "wasm32"))]

use railvib::params::{FlatShape, Params, RailModel};
use railvib::sweep::{
    assemble_map, decide, run_map, run_sweep, Limits, MapEvent, MapGrid, SweepEvent, SweepGrid,
    SweepResult, VaryValue,
};
use std::process::Command;

fn short(model: RailModel, duration_s: f64) -> Params {
    let mut p = Params::default();
    p.track.rail_model = model;
    p.simulation.duration_s = duration_s;
    p
}

fn quiet(_: SweepEvent) {}
fn quiet_map(_: MapEvent) {}

#[test]
fn map_rows_and_decisions_equal_single_sweeps_at_those_values() {
    // `fe` rail, 0.4 s: the flat strikes within the run at these speeds.
    let params = short(RailModel::Fe, 0.4);
    let grid = MapGrid::parse(&["flats.0.length_m=0.04,0.1"], "50:110:30", None).unwrap();
    let limits = Limits {
        dynamic_factor_limit: Some(2.5),
        ..Limits::default()
    };
    let map = run_map(&params, &grid, &limits, 2, &quiet_map).unwrap();
    assert_eq!(map.points.len(), 2);
    let sweep = SweepGrid::parse("50:110:30", None).unwrap();
    for (pt, length) in map.points.iter().zip([0.04, 0.1]) {
        // The point's parameters by hand: the haversine flat's length given, its depth
        // derived (0), everything else the defaults.
        let mut p = params.clone();
        p.flats[0].length_m = length;
        p.flats[0].depth_m = 0.0;
        let single = run_sweep(&p, &sweep, &limits, 1, &quiet).unwrap();
        assert_eq!(pt.values, vec![VaryValue::Number(length)]);
        assert_eq!(pt.rows, single.rows, "rows at {length} m, bit for bit");
        assert_eq!(pt.decision, single.decision, "the decision at {length} m");
        assert_eq!(pt.decision, decide(&pt.rows, &limits));
        // The flat as simulated: haversine, d = L²/(16R) (Wu & Thompson 2002), R = 0.4505 m.
        let used = &pt.flats[0];
        assert_eq!(used.length_m, length);
        assert!((used.depth_m - length * length / (16.0 * 0.4505)).abs() < 1e-15);
    }
    // A longer flat is no faster: the 100 mm flat's permissible speed is at most the 40 mm
    // one's (both computed; the trend of Steenbergen 2008 and Wu & Thompson 2002).
    let v = |k: usize| {
        map.points[k]
            .decision
            .permissible_speed_km_per_h
            .unwrap_or(0.0)
    };
    assert!(v(1) <= v(0), "{} then {}", v(0), v(1));
}

#[test]
fn two_varied_parameters_give_every_pair_first_major() {
    let params = short(RailModel::Local, 0.2);
    let grid = MapGrid::parse(
        &[
            "vehicle.body_mass_kg=30000,45000",
            "track.rail_model=local,paper-zone",
        ],
        "60,90",
        None,
    )
    .unwrap();
    let pts = grid.points();
    let got: Vec<String> = pts.iter().map(|p| grid.describe(p)).collect();
    assert_eq!(
        got,
        [
            "vehicle.body_mass_kg = 30000 kg, track.rail_model = local",
            "vehicle.body_mass_kg = 30000 kg, track.rail_model = paper-zone",
            "vehicle.body_mass_kg = 45000 kg, track.rail_model = local",
            "vehicle.body_mass_kg = 45000 kg, track.rail_model = paper-zone",
        ]
    );
    let jobs = grid.jobs();
    assert_eq!(jobs.len(), 8);
    assert!(jobs.iter().enumerate().all(|(i, j)| j.index == i));
    let map = run_map(&params, &grid, &Limits::default(), 2, &quiet_map).unwrap();
    // Point 3's sweep equals a single sweep with both values set by hand.
    let mut p = params.clone();
    p.vehicle.body_mass_kg = 45_000.0;
    p.track.rail_model = RailModel::PaperZone;
    let single = run_sweep(&p, &grid.sweep(), &Limits::default(), 1, &quiet).unwrap();
    assert_eq!(map.points[3].rows, single.rows);
    // Static wheel load grows with the body mass: (M_k/8 + M_v/4 + M_a/2)·g per wheel.
    let q0 = |k: usize| map.points[k].rows[0].static_load_n;
    let g = 9.81;
    for (k, mk) in [(0, 30_000.0), (2, 45_000.0)] {
        let expected = (mk / 8.0 + 2_600.0 / 4.0 + 1_750.0 / 2.0) * g;
        assert!(
            (q0(k) - expected).abs() < 1e-6 * expected,
            "{} {expected}",
            q0(k)
        );
    }
    // Answers in any order are put back per point.
    let mut answers: Vec<_> = jobs
        .iter()
        .map(|j| (*j, map.points[j.point].rows[j.job.speed_index].clone()))
        .collect();
    answers.reverse();
    let rows = assemble_map(&grid, answers.clone()).unwrap();
    assert_eq!(rows[1], map.points[1].rows);
    answers.pop();
    assert!(assemble_map(&grid, answers).is_err(), "a missing answer");
}

#[test]
fn map_csv_is_each_points_sweep_csv_with_its_values_and_verdict() {
    let params = short(RailModel::Local, 0.2);
    let grid = MapGrid::parse(&["flats.0.depth_m=0.0005:0.0015:0.0005"], "40,80", None).unwrap();
    let limits = Limits::default();
    let map = run_map(&params, &grid, &limits, 2, &quiet_map).unwrap();
    let csv = map.to_csv();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 1 + 3 * 2);
    let sweep_header = railvib::sweep::csv_header().join(",");
    assert_eq!(
        lines[0],
        format!("flats.0.depth_m,flats.0.depth_used_m,flats.0.length_used_m,{sweep_header},permissible_speed_km_per_h,binding_limit")
    );
    for (k, pt) in map.points.iter().enumerate() {
        let mut p = params.clone();
        p.flats[0].depth_m = pt.values[0].as_f64().unwrap();
        p.flats[0].length_m = 0.0;
        let single = SweepResult::new(&p, &grid.sweep(), &limits, pt.rows.clone()).unwrap();
        let sweep_csv = single.to_csv();
        let flat = &pt.flats[0];
        for (j, sweep_line) in sweep_csv.lines().skip(1).enumerate() {
            let expected = format!(
                "{},{},{},{sweep_line},{},{}",
                pt.values[0],
                flat.depth_m,
                flat.length_m,
                single
                    .decision
                    .permissible_speed_km_per_h
                    .map(|v| v.to_string())
                    .unwrap_or_default(),
                single
                    .decision
                    .binding_limit
                    .map(|b| b.key())
                    .unwrap_or_default()
            );
            assert_eq!(lines[1 + 2 * k + j], expected);
        }
        // The haversine flat of that depth: L = 4·√(R·d) (Wu & Thompson 2002).
        let d = pt.values[0].as_f64().unwrap();
        assert!((flat.length_m - 4.0 * (0.4505 * d).sqrt()).abs() < 1e-12);
    }
    // map.json round-trips through the core's types.
    let back: railvib::sweep::MapResult = serde_json::from_str(&map.to_json_pretty()).unwrap();
    assert_eq!(back, map);
}

#[test]
fn rules_are_compared_at_the_flat_actually_simulated() {
    let params = short(RailModel::Local, 0.2);
    let grid = MapGrid::parse(&["flats.0.length_m=0.04,0.1"], "60", None).unwrap();
    let map = run_map(&params, &grid, &Limits::default(), 1, &quiet_map).unwrap();
    let cmp = |rule: &str, point: usize| {
        map.rule_comparisons
            .iter()
            .find(|c| c.rule == rule && c.point == point)
            .unwrap()
    };
    // Canada (passenger, more than 50.8 mm): 40 mm may run on, 100 mm may not.
    assert_eq!(
        cmp("ca-passenger-9-1-4", 0).rule_action,
        "may be placed or continued in service"
    );
    assert_eq!(
        cmp("ca-passenger-9-1-4", 1).rule_action,
        "not placed or continued in service"
    );
    // Russia (by depth): the 100 mm haversine flat is 100²/(16·450.5) = 1.387 mm deep, in the
    // band over 1 up to 2 mm: 100 km/h; the 40 mm one is 0.222 mm deep: 140 km/h.
    let ru = cmp("ru-pte-155", 1);
    assert!((ru.size_m - 0.1 * 0.1 / (16.0 * 0.4505)).abs() < 1e-15);
    assert_eq!(ru.rule_speed_km_per_h, Some(100.0));
    assert_eq!(cmp("ru-pte-155", 0).rule_speed_km_per_h, Some(140.0));
    assert_eq!(
        ru.difference_km_per_h,
        Some(map.points[1].decision.permissible_speed_km_per_h.unwrap() - 100.0)
    );
    // A chord flat of the same length is deeper: 1.000 mm at 60 mm (60²/(8·450.5) ≈ 0.999).
    let mut chord = params.clone();
    chord.flats[0].shape = FlatShape::Chord;
    let grid = MapGrid::parse(&["flats.0.length_m=0.06"], "60", None).unwrap();
    let map = run_map(&chord, &grid, &Limits::default(), 1, &quiet_map).unwrap();
    let d = map.points[0].flats[0].depth_m;
    assert!((d - 0.000_999_4).abs() < 1e-6, "{d}");
    assert!(map
        .rules
        .iter()
        .find(|r| r.id == "ru-pte-155")
        .unwrap()
        .conversion
        .contains("2·√(2Rd − d²)"));
    // The force thresholds are on every map: 200 kN, 350 kN, 80 and 90 kips.
    let thresholds: Vec<f64> = map
        .force_comparisons
        .iter()
        .map(|c| c.threshold_n)
        .collect();
    assert_eq!(thresholds.len(), 4);
    assert!(thresholds.contains(&200e3) && thresholds.contains(&350e3));
}

fn railvib() -> Command {
    Command::new(env!("CARGO_BIN_EXE_railvib"))
}

fn temp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("railvib-map-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

const SHORT: [&str; 4] = [
    "--set",
    "track.rail_model=local",
    "--set",
    "simulation.duration_s=0.2",
];

#[test]
fn command_line_writes_map_json_and_csv() {
    let dir = temp("cli");
    let out = railvib()
        .args(["sweep", "--speeds", "40,80", "--jobs", "2"])
        .args(SHORT)
        .args(["--vary", "flats.0.length_m=0.03,0.09"])
        .arg("--out")
        .arg(&dir)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(
        stderr.contains("[4/4]") && stderr.contains("flats.0.length_m = 30 mm: permissible speed"),
        "{stderr}"
    );
    assert!(
        stderr.contains("flats.0.length_m leads: depth from the length"),
        "{stderr}"
    );
    assert!(!dir.join("sweep.json").exists());
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("map.json")).unwrap()).unwrap();
    assert_eq!(json["format_version"], 1);
    assert_eq!(json["threads"], 2);
    assert_eq!(json["spec"]["vary"][0]["path"], "flats.0.length_m");
    assert_eq!(json["axes"][0]["derived"]["path"], "flats.0.depth_m");
    assert_eq!(json["points"].as_array().unwrap().len(), 2);
    assert!(json["points"][1]
        .get("permissible_speed_km_per_h")
        .is_some());
    assert!(json["rules"].as_array().unwrap().len() >= 8);
    // The same map from the library: the same CSV, byte for byte.
    let mut p = Params::default();
    p.track.rail_model = RailModel::Local;
    p.simulation.duration_s = 0.2;
    let grid = MapGrid::parse(&["flats.0.length_m=0.03,0.09"], "40,80", None).unwrap();
    let map = run_map(&p, &grid, &Limits::default(), 1, &quiet_map).unwrap();
    assert_eq!(
        std::fs::read_to_string(dir.join("map.csv")).unwrap(),
        map.to_csv()
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn without_vary_the_sweep_writes_exactly_what_the_library_writes() {
    let dir = temp("plain");
    let out = railvib()
        .args(["sweep", "--speeds", "40,80", "--jobs", "2"])
        .args(SHORT)
        .arg("--out")
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(!dir.join("map.json").exists() && !dir.join("map.csv").exists());
    let mut p = Params::default();
    p.track.rail_model = RailModel::Local;
    p.simulation.duration_s = 0.2;
    let grid = SweepGrid::parse("40,80", None).unwrap();
    let res = run_sweep(&p, &grid, &Limits::default(), 1, &quiet).unwrap();
    assert_eq!(
        std::fs::read_to_string(dir.join("sweep.csv")).unwrap(),
        res.to_csv()
    );
    let written = std::fs::read_to_string(dir.join("sweep.json")).unwrap();
    let run_time = serde_json::from_str::<serde_json::Value>(&written).unwrap()["run_time_s"]
        .as_f64()
        .unwrap();
    assert_eq!(written, res.to_json_document(run_time, 2));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn command_line_refuses_a_bad_vary_naming_the_field_with_code_2() {
    let dir = temp("bad");
    let cases: [(&[&str], &str); 7] = [
        (
            &["--vary", "flats.0.length_m=0.1:0.5:0.2"],
            "vary flats.0.length_m (Length (0 = from depth), m) = 0.5 m: outside the field's range, 0 to 0.3 m",
        ),
        (&["--vary", "vehicle.mass_kg=1,2"], "vary vehicle.mass_kg: not a parameter"),
        (
            &["--vary", "flats.1.depth_m=0.001"],
            "vary flats.1.depth_m (Depth (0 = from length), m): flat 1 does not exist: the parameters have 1 flat (flats.0)",
        ),
        (
            &["--vary", "track.rail_model=fe,steel"],
            "vary track.rail_model (Rail model) = steel: must be one of fe, local, paper-zone",
        ),
        (
            &["--vary", "simulation.speed_km_per_h=40,60"],
            "the speed is the sweep's own axis (--speeds)",
        ),
        (
            &["--vary", "irregularity.seed=1,2", "--seeds", "3,4"],
            "the seeds are given by --seeds already",
        ),
        // Valid parameters, a point that is not: a rounded-edge flat with edge radius 0.3 m
        // needs r + d < R (docs/EXCITATIONS.md), which a 0.2 m wheel breaks.
        (
            &[
                "--set",
                "flats.0.shape=rounded-edge",
                "--set",
                "flats.0.edge_radius_m=0.3",
                "--vary",
                "vehicle.wheel_radius_m=0.2,0.45",
            ],
            "at vehicle.wheel_radius_m = 0.2 m:",
        ),
    ];
    for (args, expected) in cases {
        let out = railvib()
            .args(["sweep", "--speeds", "40"])
            .args(SHORT)
            .args(args)
            .arg("--out")
            .arg(&dir)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(expected), "{args:?}: {stderr}");
        assert!(!dir.exists(), "{args:?} wrote {}", dir.display());
    }
}
