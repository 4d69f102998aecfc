//! A shortened run of the paper's study (1.5 s per case, a few seconds in all) that checks the
//! directions of the paper's findings (section 3), so that a regression in the physics shows
//! up: rough > even for every wheelset and bogie peak; `fe` > `local` for wheelset 2; the
//! wheelsets and bogie of the trailing bogie far below those of the leading one on an even
//! track; Sperling rough > even. Also: the analytical checks pass, the report round-trips
//! through JSON, `assemble` is pure, progress and cancel work.
//!
//! And the study three ways: the paper's-model value of a row is the peak of a direct run of
//! the preset over the same window; the steps from the paper's model to the full model
//! multiply to the whole change and each path is a ratio of the named cases' values; the
//! agreement counts count what their line says.
#![cfg(not(target_arch = "wasm32"))]

use railvib::params::Params;
use railvib::report::RunReport;
use railvib::study::{
    assemble, case_params, render, report_options, run_case, run_study, run_study_parallel,
    StudyCase, StudyError, StudyModel, StudyOptions, StudyReport, StudyTrack,
};
use std::sync::OnceLock;

fn report() -> &'static StudyReport {
    static R: OnceLock<StudyReport> = OnceLock::new();
    R.get_or_init(|| {
        let mut last = 0.0;
        let r = run_study_parallel(&StudyOptions::shortened(), 2, &mut |p| {
            assert!(p.overall_fraction >= 0.0 && p.overall_fraction <= 1.0 + 1e-12);
            last = p.overall_fraction;
            true
        })
        .expect("shortened study runs");
        assert!(last > 0.99, "progress reached {last}");
        r
    })
}

fn peak(case: StudyCase, ch: &str) -> f64 {
    let c = report().cases.iter().find(|c| c.case == case).unwrap();
    let v = c.peak(ch);
    assert!(v.is_finite() && v > 0.0, "{case:?} {ch}: {v}");
    v
}

/// Equal JSON trees, numbers to 1e-14 relative (serde_json's float parsing is not exact to
/// the last bit without its `float_roundtrip` feature).
fn same_json(a: &serde_json::Value, b: &serde_json::Value, at: &str) {
    use serde_json::Value::*;
    match (a, b) {
        (Number(x), Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            assert!(
                (x - y).abs() <= 1e-14 * x.abs().max(y.abs()),
                "{at}: {x} vs {y}"
            );
        }
        (Array(x), Array(y)) => {
            assert_eq!(x.len(), y.len(), "{at}");
            for (i, (x, y)) in x.iter().zip(y).enumerate() {
                same_json(x, y, &format!("{at}[{i}]"));
            }
        }
        (Object(x), Object(y)) => {
            assert_eq!(x.len(), y.len(), "{at}");
            for (k, v) in x {
                same_json(v, &y[k], &format!("{at}.{k}"));
            }
        }
        _ => assert_eq!(a, b, "{at}"),
    }
}

#[test]
fn rough_track_raises_every_wheelset_and_bogie_peak_except_the_flat_impact() {
    // Paper §3.1–3.2: roughness raises the peaks of wheelsets 1 and 2 (×1.2, ×25) and of the
    // bogies (bogie 1 ×12, pitch ×7, roll ×3.5).
    //
    // In railvib this does NOT hold for wheelsets 1 and 2: their peaks are the flat's impact
    // (wheelset 2 gets it along the rail), 126 and 50 m/s², and the German spectrum (0.5–80 m)
    // moves them by only ±2 % (10 s study: ×1.02 both; this 1.5 s study: ×0.999 and ×0.988).
    // What is asserted for them is railvib's physics, not the paper's: roughness changes the
    // impact peak by less than 5 % (docs/VALIDATION.md, "Wheelsets 1 and 2 on rough track").
    for ch in ["wheelset1.accel_z", "wheelset2.accel_z"] {
        let f = peak(StudyCase::Rough, ch) / peak(StudyCase::Even, ch);
        eprintln!("{ch}: rough/even = {f:.4} (impact-dominated)");
        assert!((f - 1.0).abs() < 0.05, "{ch}: rough/even = {f}");
    }
    // Everywhere the flat does not dominate, the paper's direction holds.
    let mut factors = Vec::new();
    for ch in [
        "wheelset3.accel_z",
        "wheelset4.accel_z",
        "bogie1.accel_z",
        "bogie2.accel_z",
        "bogie1.accel_pitch",
        "bogie1.accel_roll",
    ] {
        let f = peak(StudyCase::Rough, ch) / peak(StudyCase::Even, ch);
        eprintln!("{ch}: rough/even = {f:.4}");
        factors.push((ch, f));
    }
    for (ch, f) in factors {
        assert!(f > 1.0, "{ch}: rough/even = {f}");
    }
}

#[test]
fn the_impact_travelling_along_the_rail_raises_wheelset_2() {
    // Paper §3.1, Fig. 6: wheelset 2 reaches 6.4 m/s² with the fe rail, 1.1 m/s² with the
    // local stacks (×6). railvib's factor is far larger (≈ 600): its continuous rail carries
    // the impact all the way; require at least the paper's ×6.
    let f = peak(StudyCase::Even, "wheelset2.accel_z")
        / peak(StudyCase::EvenLocal, "wheelset2.accel_z");
    eprintln!("wheelset 2 fe/local = {f:.1}");
    assert!(f > 6.0, "{f}");
}

#[test]
fn the_trailing_bogie_is_far_below_the_leading_one_on_an_even_track() {
    // Paper §3.1–3.2: wheelsets 3–4 ≈ 6·10⁵ times below wheelset 1, bogie 2 (1.1·10⁻² m/s²)
    // ≈ 70 times below bogie 1 (0.8). railvib's ratios are ≈ 100–200 (wheelsets) and ≈ 100
    // (bogies): the fe rail carries the impact 14.5–17 m along the rail (decaying ≈ 3 dB/m)
    // and adds sleeper passing. Factor 20 (26 dB): well below railvib's values so that
    // parameter changes within reason keep it, high enough to catch a bogie-to-bogie coupling
    // error (a secondary-suspension or body-pitch fault, undamped rail waves) that would
    // bring the trailing bogie within an order of magnitude of the leading one.
    const FAR: f64 = 20.0;
    let ws1 = peak(StudyCase::Even, "wheelset1.accel_z");
    for ch in ["wheelset3.accel_z", "wheelset4.accel_z"] {
        let r = ws1 / peak(StudyCase::Even, ch);
        eprintln!("wheelset 1 / {ch} = {r:.1}");
        assert!(r > FAR, "{ch}: {r}");
    }
    let r = peak(StudyCase::Even, "bogie1.accel_z") / peak(StudyCase::Even, "bogie2.accel_z");
    eprintln!("bogie 1 / bogie 2 = {r:.1}");
    assert!(r > FAR, "bogies: {r}");
}

#[test]
fn roughness_worsens_the_ride() {
    // Paper §3.3, Fig. 11: Sperling's index "very good" on the even track, nearly ×3 with
    // roughness. Require rough > even and the even track rated very good (< 2).
    let even = report()
        .cases
        .iter()
        .find(|c| c.case == StudyCase::Even)
        .unwrap();
    let rough = report()
        .cases
        .iter()
        .find(|c| c.case == StudyCase::Rough)
        .unwrap();
    let (e, r) = (even.sperling_body(), rough.sperling_body());
    eprintln!("Sperling even {e:.3}, rough {r:.3}");
    assert!(e < 2.0, "{e}");
    assert!(r > e, "{r} vs {e}");
}

#[test]
fn analytical_checks_pass() {
    for c in &report().checks {
        assert!(
            c.passes,
            "{}: expected {} got {} ({})",
            c.id, c.expected, c.railvib, c.source
        );
    }
    assert!(report().checks.len() >= 10);
}

#[test]
fn report_round_trips_and_assemble_is_pure() {
    let r = report();
    assert!(r.shortened);
    let json = serde_json::to_string(r).unwrap();
    let back: StudyReport = serde_json::from_str(&json).unwrap();
    same_json(
        &serde_json::to_value(&back).unwrap(),
        &serde_json::to_value(r).unwrap(),
        "",
    );
    // The page runs cases one by one and assembles: the same items from the same results.
    let live: Vec<_> = r
        .checks
        .iter()
        .filter(|c| !c.id.starts_with("flat.impact") && !c.id.starts_with("flat.first"))
        .cloned()
        .collect();
    let again = assemble(&r.options, &r.cases, live).unwrap();
    assert_eq!(again.items, r.items);
    assert_eq!(again.checks, r.checks);
    // Every item has its fields; the table names every item.
    let md = render::markdown(r);
    for i in &r.items {
        assert!(i.railvib.is_finite(), "{}", i.id);
        assert!(md.contains(&i.id), "{}", i.id);
        if let (Some(p), Some(q)) = (i.paper, i.ratio) {
            assert!((q - i.railvib / p).abs() <= 1e-12 * q.abs());
        }
    }
    assert!(render::checks_markdown(&r.checks).lines().count() == r.checks.len() + 2);
    // A missing case is an error, not a panic.
    let partial: Vec<_> = r
        .cases
        .iter()
        .filter(|c| c.case != StudyCase::EvenLocal)
        .cloned()
        .collect();
    assert!(matches!(
        assemble(&r.options, &partial, vec![]),
        Err(StudyError::MissingCase("even-local"))
    ));
}

#[test]
fn cases_use_the_defaults_and_cancel_stops() {
    let o = StudyOptions::shortened();
    let even = case_params(StudyCase::Even, &o);
    let mut expected = railvib::params::Params::default();
    expected.simulation.duration_s = o.duration_s;
    assert_eq!(
        even, expected,
        "the even case is Params::default() with the duration"
    );
    assert_eq!(
        case_params(StudyCase::Rough, &o).irregularity.kind,
        railvib::params::IrregularityKind::GermanLow
    );
    let r = run_case(StudyCase::EvenLocal, &o, &mut |_| false);
    assert!(matches!(r, Err(StudyError::Cancelled)));
    let r = run_study(&o, &mut |_| false);
    assert!(matches!(r, Err(StudyError::Cancelled)));
    let bad = StudyOptions { settle_s: 5.0, ..o };
    assert!(matches!(
        run_study(&bad, &mut |_| true),
        Err(StudyError::Invalid(_))
    ));
}

fn item(id: &str) -> &'static railvib::study::StudyItem {
    report()
        .items
        .iter()
        .find(|i| i.id == id)
        .unwrap_or_else(|| panic!("no item {id}"))
}

/// The peak of `channel` in a run of preset `name` made here, outside the study, with the
/// study's duration, reported over the study's window (the same report options).
fn direct_peak(name: &str, channel: &str) -> f64 {
    let o = &report().options;
    let mut p = Params::preset(name).unwrap();
    p.simulation.duration_s = o.duration_s;
    let run = railvib::solver::simulate(&p, &mut |_| true).expect("the preset runs");
    let rep = RunReport::build(&p, &run, &report_options(o));
    rep.channel(channel)
        .expect("a channel of the run")
        .peak
        .max_abs
}

#[test]
fn the_shortened_study_runs_every_case_but_the_sensitivity() {
    let ids: Vec<&str> = report().cases.iter().map(|c| c.case.id()).collect();
    assert_eq!(
        ids,
        [
            "even",
            "rough",
            "even-local",
            "paper",
            "paper-rough",
            "paper-local",
            "paper-fe",
            "paper-rough-fe",
            "paper-haversine",
            "paper-rough-haversine"
        ]
    );
}

#[test]
fn the_papers_model_column_is_a_direct_run_of_its_preset() {
    // Truth: the presets run directly (Params::preset, simulate, RunReport over the study's
    // window), not through the study. Even-track rows come from `paper`, rough-track rows
    // from `paper-rough`, the rows without the rail path from `paper-local`; the full model's
    // column from `table1` (Params::default()).
    let rows = [
        ("ws1.even.peak_z", "paper", "wheelset1.accel_z"),
        ("ws2.even.peak_z", "paper", "wheelset2.accel_z"),
        ("bogie1.even.peak_z", "paper", "bogie1.accel_z"),
        ("ws2.rough.peak_z", "paper-rough", "wheelset2.accel_z"),
        ("bogie1.rough.peak_z", "paper-rough", "bogie1.accel_z"),
        ("ws2.local.peak_z", "paper-local", "wheelset2.accel_z"),
    ];
    for (id, preset, channel) in rows {
        let direct = direct_peak(preset, channel);
        let row = item(id).paper_model.expect("a paper's-model value");
        eprintln!("{id}: study {row}, direct run of {preset} {direct}");
        assert_eq!(row, direct, "{id}");
    }
    assert_eq!(
        item("ws1.even.peak_z").railvib,
        direct_peak("table1", "wheelset1.accel_z")
    );
    // And the ratio column is that value over the paper's.
    let i = item("ws1.even.peak_z");
    assert_eq!(i.paper_model_ratio, Some(i.paper_model.unwrap() / 240.0));
}

#[test]
fn the_steps_multiply_to_the_change_from_the_papers_model_to_the_full_model() {
    let r = report();
    let case = |c: StudyCase| r.cases.iter().find(|x| x.case == c).unwrap();
    let mut with_steps = 0;
    for i in &r.items {
        let (Some(pm), full) = (i.paper_model, i.railvib) else {
            panic!("{}: no paper's-model value", i.id)
        };
        if i.steps.is_empty() {
            // Only where a factor has no meaning: a value of zero (bogie 2's pitch on the
            // paper's model, symmetric wheelsets 3 and 4 on even stacks).
            assert!(
                pm == 0.0 || full == 0.0,
                "{}: no steps for {pm} → {full}",
                i.id
            );
            continue;
        }
        with_steps += 1;
        // Truth: the product of the steps' factors is the whole change, a telescoping
        // product of ratios (each step's factor the geometric mean of its two paths).
        let product: f64 = i.steps.iter().map(|s| s.factor).product();
        let total = full / pm;
        assert!(
            (product / total - 1.0).abs() < 1e-12,
            "{}: steps multiply to {product}, the change is {total}",
            i.id
        );
        for s in &i.steps {
            for p in &s.paths {
                assert!((p.factor - p.to / p.from).abs() <= 1e-15 * p.factor.abs());
                if p.from_model == StudyModel::Paper {
                    assert_eq!(p.from, pm, "{} {}", i.id, s.id);
                }
                if p.to_model == StudyModel::Full {
                    assert_eq!(p.to, full, "{} {}", i.id, s.id);
                }
            }
            let gm =
                (s.paths.iter().map(|p| p.factor.ln()).sum::<f64>() / s.paths.len() as f64).exp();
            assert!((s.factor / gm - 1.0).abs() < 1e-12, "{} {}", i.id, s.id);
        }
        let largest: Vec<_> = i.steps.iter().filter(|s| s.largest).collect();
        assert_eq!(largest.len(), 1, "{}", i.id);
        for s in &i.steps {
            assert!(
                s.factor.ln().abs() <= largest[0].factor.ln().abs(),
                "{}",
                i.id
            );
        }
    }
    assert!(with_steps >= 30, "{with_steps}");
    // The paths are ratios of the named cases: ws1 even, the rail replaced with the paper's
    // flat is `paper` → `paper-fe`; the flat replaced on the fe rail is `paper-fe` → `even`.
    let ws1 = item("ws1.even.peak_z");
    let ch = "wheelset1.accel_z";
    let rail = ws1.steps.iter().find(|s| s.id == "rail").unwrap();
    assert_eq!(rail.paths[0].from, case(StudyCase::Paper).peak(ch));
    assert_eq!(rail.paths[0].to, case(StudyCase::PaperFe).peak(ch));
    assert_eq!(rail.paths[1].from, case(StudyCase::PaperHaversine).peak(ch));
    assert_eq!(rail.paths[1].to, case(StudyCase::Even).peak(ch));
    let flat = ws1.steps.iter().find(|s| s.id == "flat").unwrap();
    assert_eq!(flat.paths[1].from, case(StudyCase::PaperFe).peak(ch));
    // On the local track only the flat changes, in one step: `paper-local` → `even-local`.
    let local = item("ws2.local.peak_z");
    assert_eq!(local.steps.len(), 1);
    assert_eq!(local.steps[0].id, "flat");
    assert_eq!(local.steps[0].paths.len(), 1);
    let ch = "wheelset2.accel_z";
    assert_eq!(
        local.steps[0].factor,
        case(StudyCase::EvenLocal).peak(ch) / case(StudyCase::PaperLocal).peak(ch)
    );
    assert_eq!(
        StudyCase::of(StudyModel::PaperFe, StudyTrack::EvenLocal),
        Some(StudyCase::PaperLocal)
    );
}

/// A column of railvib's values.
type Column = dyn Fn(&railvib::study::StudyItem) -> Option<f64>;

#[test]
fn the_agreement_counts_count_what_their_line_says() {
    let r = report();
    // The paper's section 3 gives or implies 25 numbers that the study compares.
    const NUMERIC: usize = 25;
    // Counted here afresh: |log(value / paper)| ≤ log(f).
    let count = |value: &Column, f: f64| {
        r.items
            .iter()
            .filter_map(|i| Some((value(i)?, i.paper?)))
            .filter(|(v, p)| (v / p).ln().abs() <= f.ln() + 1e-15)
            .count()
    };
    let lines = render::tables(r).summary;
    assert_eq!(lines.len(), r.agreement.len());
    let columns: [(&str, &Column); 2] = [
        ("paper_model", &|i| i.paper_model),
        ("railvib", &|i| Some(i.railvib)),
    ];
    for (k, (column, value)) in columns.into_iter().enumerate() {
        let a = &r.agreement[k];
        assert_eq!(a.column, column);
        assert_eq!(a.compared, NUMERIC, "{column}");
        assert_eq!(a.within_1_5, count(value, 1.5), "{column}");
        assert_eq!(a.within_2, count(value, 2.0), "{column}");
        assert!(a.within_1_5 <= a.within_2);
        let text: String = lines[k]
            .iter()
            .map(|s| match s {
                render::Span::Text(t) | render::Span::Code(t) | render::Span::Strong(t) => {
                    t.clone()
                }
                render::Span::Break => " ".into(),
            })
            .collect();
        let says = format!(
            ": {} of the {NUMERIC} numeric comparisons within ×1.5 of the paper, {} within ×2.",
            a.within_1_5, a.within_2
        );
        assert!(text.ends_with(&says), "{text}");
        eprintln!("{text}");
    }
    // The Markdown carries the same lines.
    let md = render::markdown(r);
    assert!(md.contains("numeric comparisons within ×1.5 of the paper"));
}
