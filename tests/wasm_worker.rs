//! The parameter bindings inside a dedicated worker, where the page runs them (`www/worker.js`).
//! Run by `wasm-pack test --headless --chrome -- --test wasm_worker` (pkg-scripts/test.sh).
#![cfg(target_arch = "wasm32")]

mod wasm_common;

use wasm_bindgen::JsValue;
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_dedicated_worker);

#[wasm_bindgen_test]
fn runs_in_a_worker() {
    let global = js_sys::global();
    assert!(
        js_sys::Reflect::get(&global, &JsValue::from_str("document"))
            .unwrap()
            .is_undefined(),
        "a worker has no document"
    );
}

#[wasm_bindgen_test]
fn specs_reach_js_with_units_limits_and_sources() {
    wasm_common::specs_reach_js_with_units_limits_and_sources();
}

#[wasm_bindgen_test]
fn the_digest_run_gives_the_native_bits() {
    wasm_common::the_digest_run_gives_the_native_bits();
}

#[wasm_bindgen_test]
fn defaults_round_trip_and_are_valid() {
    wasm_common::defaults_round_trip_and_are_valid();
}

#[wasm_bindgen_test]
fn violations_arrive_as_js_values_with_path_value_and_range() {
    wasm_common::violations_arrive_as_js_values_with_path_value_and_range();
}

#[wasm_bindgen_test]
fn unreadable_fields_are_violations_at_the_field() {
    wasm_common::unreadable_fields_are_violations_at_the_field();
}

#[wasm_bindgen_test]
fn what_is_not_a_parameter_tree_is_a_js_error() {
    wasm_common::what_is_not_a_parameter_tree_is_a_js_error();
}

#[wasm_bindgen_test]
fn a_short_run_returns_typed_channels_and_the_summary() {
    wasm_common::a_short_run_returns_typed_channels_and_the_summary();
}

#[wasm_bindgen_test]
fn run_errors_are_js_errors_with_the_engine_message() {
    wasm_common::run_errors_are_js_errors_with_the_engine_message();
}

#[wasm_bindgen_test]
fn a_shortened_case_through_the_binding_gives_the_cores_values() {
    wasm_common::a_shortened_case_through_the_binding_gives_the_cores_values();
}

#[wasm_bindgen_test]
fn a_study_assembled_through_the_binding_is_the_cores_report() {
    wasm_common::a_study_assembled_through_the_binding_is_the_cores_report();
}

#[wasm_bindgen_test]
fn a_sweep_job_row_equals_the_plain_run_at_that_speed() {
    wasm_common::a_sweep_job_row_equals_the_plain_run_at_that_speed();
}

#[wasm_bindgen_test]
fn bad_sweep_settings_are_named_at_their_keys() {
    wasm_common::bad_sweep_settings_are_named_at_their_keys();
}

/// A run kept in the worker (`wasm::store`) answers the page from the same samples as the
/// whole run: the min/max envelope keeps each channel's extreme samples exactly (scaled to
/// the unit shown, N → kN), a read-out gives the sample at its time, and the CSV has every
/// sample. Truth: the same run's full channels from `wasm::run` (the engine is deterministic).
#[wasm_bindgen_test]
fn a_stored_run_answers_envelopes_and_read_outs_from_its_samples() {
    use js_sys::{Array, Float64Array, Reflect};
    use wasm_bindgen::JsCast;
    let progress = wasm_bindgen::closure::Closure::<dyn FnMut(f64) -> bool>::new(|_| true);
    let f = progress.as_ref().unchecked_ref();
    let whole = railvib::wasm::run(wasm_common::short_run_params(), f)
        .map_err(wasm_common::message)
        .unwrap();
    let kept = railvib::wasm::store::run_stored(wasm_common::short_run_params(), f)
        .map_err(wasm_common::message)
        .unwrap();
    let get = |o: &JsValue, k: &str| Reflect::get(o, &JsValue::from_str(k)).unwrap();
    let names: Array = get(&whole, "names").into();
    let samples: Array = get(&whole, "samples").into();
    let time: Float64Array = get(&whole, "time_s").dyn_into().unwrap();
    let name = "contact.w1_left.force";
    let i = names
        .iter()
        .position(|n| n.as_string().as_deref() == Some(name))
        .unwrap();
    let x: Float64Array = samples.get(i as u32).dyn_into().unwrap();
    let x = x.to_vec();
    let (lo, hi) = x
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(*v), b.max(*v)));

    let asked = Array::of1(&JsValue::from_str(name));
    let t1 = time.get_index(time.length() - 1);
    let env = kept
        .envelope(asked.clone(), 0.0, t1, 20)
        .map_err(wasm_common::message)
        .unwrap();
    let c = env.get(0);
    assert_eq!(get(&c, "unit").as_string().as_deref(), Some("kN"));
    let y = get(&c, "y").dyn_into::<Float64Array>().unwrap().to_vec();
    assert!(y.len() <= 2 * 20 + 2, "{} points for 20 columns", y.len());
    let (elo, ehi) = y
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(*v), b.max(*v)));
    assert_eq!(
        (elo, ehi),
        (lo * 1e-3, hi * 1e-3),
        "the extremes kept exactly"
    );

    let k = (x.len() / 3) as u32;
    let at = kept
        .values_at(asked, time.get_index(k))
        .map_err(wasm_common::message)
        .unwrap();
    assert_eq!(get(&at, "time_s").as_f64(), Some(time.get_index(k)));
    let v: Array = get(&at, "values").into();
    assert_eq!(v.get(0).as_f64(), Some(x[k as usize] * 1e-3));

    let csv = kept.channels_csv().map_err(wasm_common::message).unwrap();
    assert_eq!(csv.lines().count(), time.length() as usize + 1);
    assert!(kept.units_csv().contains("\ncontact.w1_left.force,N\n"));
}
