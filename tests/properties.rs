//! Property-based tests (proptest) of the inputs every front end reads: the parameter tree
//! and its path setter, the measured-profile CSV parser and the analysis CSV reader.
//!
//! Truth: the documented formats. A tree of the right types parses, and serializes and parses
//! back to the same tree; `set_path` applies a value or refuses it naming the path, and never
//! panics; CSV texts written in the format parse back to exactly the numbers written (Rust's
//! `{}` of an f64 is its shortest round-trip form), and no text at all makes a reader panic.
#![cfg(not(target_arch = "wasm32"))]

use proptest::prelude::*;
use railvib::analysis::read_csv_column;
use railvib::params::parse_measured_csv;
use railvib::params::{Kind, Params};
use serde_json::{json, Map, Value};

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 256,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// A value of the right JSON type for a leaf of the given spec (any finite number, any
/// integer of the field's type, any of the options), not necessarily inside its limits.
fn leaf_value(kind: Kind, path: &str, options: Vec<&'static str>) -> BoxedStrategy<Value> {
    match kind {
        Kind::Number => prop_oneof![
            any::<f64>().prop_filter("finite", |x| x.is_finite()),
            -1.0e6..1.0e6f64,
        ]
        .prop_map(|x| json!(x))
        .boxed(),
        Kind::Integer if path == "irregularity.seed" => any::<u64>().prop_map(|x| json!(x)).boxed(),
        Kind::Integer => any::<u32>().prop_map(|x| json!(x)).boxed(),
        Kind::Choice => prop::sample::select(options)
            .prop_filter("a measured kind needs a profile", |o| *o != "measured")
            .prop_map(|o| json!(o))
            .boxed(),
    }
}

/// A random parameter tree: every leaf present or left out, flats a list of 0–4 items.
fn tree() -> impl Strategy<Value = Value> {
    let specs = Params::specs();
    let top: Vec<_> = specs
        .iter()
        .filter(|s| !s.path.starts_with("flats[]"))
        .cloned()
        .collect();
    let flat: Vec<_> = specs
        .iter()
        .filter(|s| s.path.starts_with("flats[]"))
        .cloned()
        .collect();
    let leaves: Vec<_> = top
        .iter()
        .map(|s| prop::option::of(leaf_value(s.kind, &s.path, s.options.clone())))
        .collect();
    let flat_leaves: Vec<_> = flat
        .iter()
        .map(|s| prop::option::of(leaf_value(s.kind, &s.path, s.options.clone())))
        .collect();
    let flats = prop::option::of(prop::collection::vec(flat_leaves, 0..4));
    (leaves, flats).prop_map(move |(values, flats)| {
        let mut root = Map::new();
        for (s, v) in top.iter().zip(values) {
            if let Some(v) = v {
                let (group, field) = s.path.split_once('.').unwrap();
                root.entry(group)
                    .or_insert_with(|| json!({}))
                    .as_object_mut()
                    .unwrap()
                    .insert(field.to_string(), v);
            }
        }
        if let Some(items) = flats {
            let list = items
                .into_iter()
                .map(|item| {
                    let mut m = Map::new();
                    for (s, v) in flat.iter().zip(item) {
                        if let Some(v) = v {
                            m.insert(s.path["flats[].".len()..].to_string(), v);
                        }
                    }
                    Value::Object(m)
                })
                .collect();
            root.insert("flats".into(), Value::Array(list));
        }
        Value::Object(root)
    })
}

/// The node at a dotted path of a JSON tree.
fn lookup<'a>(tree: &'a Value, path: &str) -> Option<&'a Value> {
    path.split('.').try_fold(tree, |node, part| match node {
        Value::Object(m) => m.get(part),
        Value::Array(a) => a.get(part.parse::<usize>().ok()?),
        _ => None,
    })
}

fn same_number_or_value(a: &Value, b: &Value) -> bool {
    match (a.as_f64(), b.as_f64()) {
        (Some(x), Some(y)) => x == y,
        _ => a == b,
    }
}

/// The spec path of a concrete path: `flats.3.depth_m` → `flats[].depth_m`.
fn spec_path(path: &str) -> String {
    let parts: Vec<&str> = path.splitn(3, '.').collect();
    match parts.as_slice() {
        ["flats", i, rest] if i.parse::<usize>().is_ok() => format!("flats[].{rest}"),
        _ => path.to_string(),
    }
}

/// Paths as users type them: real leaves (flats by index 0–3), groups, and garbled ones.
fn path() -> impl Strategy<Value = String> {
    let leaves: Vec<String> = Params::specs().iter().map(|s| s.path.clone()).collect();
    prop_oneof![
        4 => (prop::sample::select(leaves), 0..4usize)
            .prop_map(|(p, i)| p.replace("[]", &format!(".{i}"))),
        1 => prop::sample::select(vec!["vehicle", "flats", "flats.0", "simulation", "track", ""])
            .prop_map(String::from),
        2 => "[a-z_]{0,12}(\\.[a-z0-9_]{0,12}){0,3}",
        1 => any::<String>(),
    ]
}

/// Values as users type them: numbers, words, JSON of every shape, anything.
fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        any::<f64>().prop_map(|x| x.to_string()),
        any::<i64>().prop_map(|x| x.to_string()),
        prop::sample::select(vec![
            "fe",
            "local",
            "left",
            "chord",
            "none",
            "german-low",
            "NaN",
            "inf",
            "1e309",
            "",
            "null",
            "true",
            "[]",
            "[1,2]",
            "{}",
            "{\"depth_m\":0.002}",
            "\"fe\"",
            "1e308",
        ])
        .prop_map(String::from),
        any::<String>(),
    ]
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn a_tree_of_the_right_types_parses_and_round_trips(t in tree()) {
        let text = t.to_string();
        let p = Params::from_json(&text).map_err(|e| TestCaseError::fail(format!("{e}: {text}")))?;
        let back = Params::from_json(&p.to_json_pretty()).unwrap();
        prop_assert_eq!(&back, &p);
        // Every leaf given is the one read.
        let written = serde_json::to_value(&p).unwrap();
        for s in Params::specs() {
            let paths: Vec<String> = if s.path.starts_with("flats[]") {
                (0..p.flats.len()).map(|i| s.path.replace("[]", &format!(".{i}"))).collect()
            } else {
                vec![s.path.clone()]
            };
            for path in paths {
                if let Some(given) = lookup(&t, &path) {
                    let read = lookup(&written, &path).unwrap();
                    prop_assert!(same_number_or_value(given, read), "{}: {} read as {}", path, given, read);
                }
            }
        }
    }

    #[test]
    fn set_path_applies_a_value_or_names_the_path(path in path(), value in value()) {
        let mut p = Params::default();
        match p.set_path(&path, &value) {
            // The path named, a long one shortened (railvib::params::spec::shown_path).
            Err(e) => prop_assert!(
                e.to_string().contains(&railvib::params::spec::shown_path(&path)),
                "`{}` not in `{}`",
                path,
                e
            ),
            Ok(()) => {
                // A leaf holds what was given: the JSON value, else the bare string.
                let leaf = Params::specs().iter().any(|s| s.path == spec_path(&path));
                if leaf {
                    let given: Value = serde_json::from_str(&value).unwrap_or(Value::String(value.clone()));
                    let tree = serde_json::to_value(&p).unwrap();
                    let read = lookup(&tree, &path).unwrap();
                    prop_assert!(same_number_or_value(&given, read), "{} = {} read as {}", path, value, read);
                }
                prop_assert_eq!(Params::from_json(&p.to_json_pretty()).unwrap(), p);
            }
        }
    }

    #[test]
    fn no_text_makes_the_measured_parser_panic(text in any::<String>(),
                                               lines in prop::collection::vec("[-0-9.,e#x_mlefrigh NaN\t]{0,24}", 0..12)) {
        for t in [text, lines.join("\n")] {
            if let Ok(m) = parse_measured_csv(&t) {
                prop_assert!(m.validate().is_ok());
                prop_assert_eq!(m.x_m.len(), m.left_m.len());
            }
        }
    }

    #[test]
    fn a_written_profile_parses_back_exactly(
        steps in prop::collection::vec((1e-6..10.0f64, any::<f64>(), -1.0..1.0f64), 2..40),
        x0 in -100.0..100.0f64,
        header in any::<bool>(),
        crlf in any::<bool>(),
        bom in any::<bool>(),
        comment in any::<bool>(),
    ) {
        let mut x = x0;
        let mut rows = Vec::new();
        for (dx, l, r) in steps {
            let l = if l.is_finite() { l } else { 0.0 };
            rows.push((x, l, r));
            x += dx;
        }
        let nl = if crlf { "\r\n" } else { "\n" };
        let mut text = String::new();
        if bom { text.push('\u{feff}'); }
        if comment { text.push_str(&format!("# measured{nl}{nl}")); }
        if header { text.push_str(&format!(" x_m , left_m,right_m{nl}")); }
        for (x, l, r) in &rows {
            text.push_str(&format!("{x},{l:e}, {r}{nl}"));
        }
        let m = parse_measured_csv(&text).map_err(|e| TestCaseError::fail(format!("{e}")))?;
        prop_assert_eq!(m.x_m, rows.iter().map(|r| r.0).collect::<Vec<_>>());
        prop_assert_eq!(m.left_m, rows.iter().map(|r| r.1).collect::<Vec<_>>());
        prop_assert_eq!(m.right_m, rows.iter().map(|r| r.2).collect::<Vec<_>>());
    }

    #[test]
    fn no_text_makes_the_analysis_reader_panic(text in any::<String>(),
                                               lines in prop::collection::vec("[-0-9.,e#time_sa\" NaN]{0,24}", 0..12)) {
        for t in [text, format!("time_s,a\n{}", lines.join("\n"))] {
            if let Ok((time, values)) = read_csv_column(&t, "a") {
                prop_assert_eq!(time.len(), values.len());
                prop_assert!(time.iter().chain(&values).all(|v| v.is_finite()));
            }
        }
    }

    #[test]
    fn a_written_table_reads_back_exactly(
        columns in prop::collection::vec("[a-z][a-z_.]{0,10}", 1..5),
        rows in prop::collection::vec(prop::collection::vec(-1.0e12..1.0e12f64, 6), 1..30),
        time_at in 0..5usize,
        quoted in any::<bool>(),
        bom in any::<bool>(),
    ) {
        let mut names: Vec<String> = Vec::new();
        for c in columns {
            if c != "time_s" && !names.contains(&c) { names.push(c); }
        }
        let time_at = time_at.min(names.len());
        names.insert(time_at, "time_s".into());
        let q = |s: &str| if quoted { format!("\"{s}\"") } else { s.to_string() };
        let mut text = String::new();
        if bom { text.push('\u{feff}'); }
        text.push_str(&names.iter().map(|n| q(n)).collect::<Vec<_>>().join(","));
        text.push('\n');
        for r in &rows {
            let cells: Vec<String> = (0..names.len()).map(|c| format!("{}", r[c])).collect();
            text.push_str(&cells.join(" , "));
            text.push('\n');
        }
        for (c, name) in names.iter().enumerate() {
            let (t, v) = read_csv_column(&text, name).map_err(|e| TestCaseError::fail(format!("{e}")))?;
            prop_assert_eq!(t, rows.iter().map(|r| r[time_at]).collect::<Vec<_>>());
            prop_assert_eq!(v, rows.iter().map(|r| r[c]).collect::<Vec<_>>());
        }
    }
}

// Truth: a UTF-8 byte-order mark is an encoding marker, not content (Unicode §23.8): every
// reader takes a file that starts with one as it takes the same file without it.
#[test]
fn a_byte_order_mark_is_not_content() {
    let p = Params::from_json("\u{feff}{\"simulation\": {\"speed_km_per_h\": 60}}").unwrap();
    assert_eq!(p.simulation.speed_km_per_h, 60.0);
    let m = parse_measured_csv("\u{feff}x_m,left_m,right_m\n0,0,0\n1,0.001,0\n").unwrap();
    assert_eq!(m.left_m, vec![0.0, 0.001]);
    let (t, v) = read_csv_column("\u{feff}time_s,a\n0,1\n0.1,2\n", "a").unwrap();
    assert_eq!((t, v), (vec![0.0, 0.1], vec![1.0, 2.0]));
}
