//! Checks of the parameter bindings shared by the in-page and the in-worker wasm suites
//! (`wasm_browser.rs`, `wasm_worker.rs`): each suite calls them from its own tests.

#[path = "../digest/mod.rs"]
mod digest;

use js_sys::{Array, Reflect};
use railvib::params::Params;
use railvib::wasm;
use wasm_bindgen::{JsCast, JsError, JsValue};

/// `obj[key]`, for chains of plain objects.
pub fn get(obj: &JsValue, path: &str) -> JsValue {
    path.split('.').fold(obj.clone(), |node, key| {
        Reflect::get(&node, &JsValue::from_str(key)).expect("an object")
    })
}

/// Sets `obj[path] = value` on a plain object tree (numeric keys index arrays).
pub fn set(obj: &JsValue, path: &str, value: JsValue) {
    let (parent, key) = path.rsplit_once('.').expect("a dotted path");
    Reflect::set(&get(obj, parent), &JsValue::from_str(key), &value).expect("settable");
}

/// The message of a JsError as JS sees it (`error.message`).
pub fn message(err: JsError) -> String {
    let value = JsValue::from(err);
    assert!(value.is_instance_of::<js_sys::Error>(), "a JS Error object");
    get(&value, "message")
        .as_string()
        .expect("a message string")
}

/// The violations `validate` gives for `params`, as (path, value, constraint).
pub fn violations(params: &JsValue) -> Vec<(String, String, String)> {
    let list: Array = wasm::validate(params.clone())
        .map_err(message)
        .unwrap()
        .into();
    list.iter()
        .map(|v| {
            let text = |k: &str| get(&v, k).as_string().expect("a string field");
            (text("path"), text("value"), text("constraint"))
        })
        .collect()
}

pub fn specs_reach_js_with_units_limits_and_sources() {
    let specs: Array = wasm::specs().map_err(message).unwrap().into();
    assert_eq!(specs.length() as usize, Params::specs().len());
    let mass = specs
        .iter()
        .find(|s| get(s, "path").as_string().as_deref() == Some("vehicle.body_mass_kg"))
        .expect("the car body mass spec");
    // Table 1 of Steišūnas, Bureika & Gorbunov (2019): M_k = 38 000 kg.
    assert_eq!(get(&mass, "default").as_f64(), Some(38_000.0));
    assert_eq!(get(&mass, "unit").as_string().as_deref(), Some("kg"));
    assert_eq!(get(&mass, "kind").as_string().as_deref(), Some("number"));
    assert_eq!(get(&mass, "min").as_f64(), Some(1_000.0));
    assert_eq!(
        get(&mass, "source").as_string().as_deref(),
        Some("Table 1 (Mk)")
    );
    assert_eq!(
        get(&mass, "group").as_string().as_deref(),
        Some("Vehicle masses and inertias")
    );
    let side = specs
        .iter()
        .find(|s| get(s, "path").as_string().as_deref() == Some("flats[].side"))
        .expect("the flat side spec");
    assert!(get(&side, "min").is_null(), "choices have no limits");
    let options: Array = get(&side, "options").into();
    assert_eq!(options.length(), 2);
}

pub fn defaults_round_trip_and_are_valid() {
    let js = wasm::defaults().map_err(message).unwrap();
    assert_eq!(get(&js, "vehicle.body_mass_kg").as_f64(), Some(38_000.0));
    assert_eq!(
        get(&js, "track.rail_model").as_string().as_deref(),
        Some("fe")
    );
    assert!(Array::is_array(&get(&js, "flats")));
    let back: Params = serde_wasm_bindgen::from_value(js.clone()).unwrap();
    assert_eq!(back, Params::default());
    assert!(violations(&js).is_empty(), "Table 1 is valid");
}

pub fn violations_arrive_as_js_values_with_path_value_and_range() {
    let js = wasm::defaults().map_err(message).unwrap();
    set(&js, "vehicle.body_mass_kg", JsValue::from_f64(-5.0));
    set(&js, "flats.0.depth_m", JsValue::from_f64(0.02));
    let v = violations(&js);
    assert_eq!(v.len(), 2, "{v:?}");
    assert_eq!(
        v[0],
        (
            "vehicle.body_mass_kg".into(),
            "-5".into(),
            "must be between 1000 and 200000 kg".into()
        )
    );
    assert_eq!(v[1].0, "flats.0.depth_m");
}

pub fn unreadable_fields_are_violations_at_the_field() {
    let js = wasm::defaults().map_err(message).unwrap();
    set(&js, "vehicle.body_mass_kg", JsValue::from_f64(f64::NAN));
    set(&js, "vehicle.bogie_mass_kg", JsValue::NULL);
    set(&js, "flats.0.wheelset", JsValue::from_f64(2.5));
    set(&js, "flats.0.side", JsValue::from_str("middle"));
    let v = violations(&js);
    let find = |p: &str| {
        v.iter()
            .find(|x| x.0 == p)
            .unwrap_or_else(|| panic!("{p} in {v:?}"))
    };
    assert!(find("vehicle.body_mass_kg")
        .2
        .starts_with("must be a number between 1000"));
    assert_eq!(find("vehicle.bogie_mass_kg").1, "empty or not a number");
    assert!(find("flats.0.wheelset")
        .2
        .contains("whole number between 1 and 4"));
    assert_eq!(find("flats.0.side").2, "must be one of: left, right");
    assert_eq!(v.len(), 4, "{v:?}");
}

pub fn what_is_not_a_parameter_tree_is_a_js_error() {
    let e = wasm::validate(JsValue::from_str("fast")).unwrap_err();
    assert!(message(e).contains("object"));
    let js = wasm::defaults().map_err(message).unwrap();
    set(&js, "vehicle.body_mass", JsValue::from_f64(1.0));
    let e = wasm::validate(js).unwrap_err();
    assert!(message(e).contains("body_mass"), "names the unknown field");
}

/// The engine compiled to wasm32 gives the bits the native test pins (`tests/digest`): one
/// maths library (`libm`) on both, no fused multiply-add.
pub fn the_digest_run_gives_the_native_bits() {
    let d = digest::digest_run();
    assert_eq!(
        d,
        digest::EXPECTED,
        "wasm digest {d:#018x}, native {:#018x}",
        digest::EXPECTED
    );
}

/// Table 1 with a short run on the `local` rail (fast).
pub fn short_run_params() -> JsValue {
    let js = wasm::defaults().map_err(message).unwrap();
    set(&js, "simulation.duration_s", JsValue::from_f64(0.05));
    set(&js, "track.rail_model", JsValue::from_str("local"));
    js
}

pub fn a_short_run_returns_typed_channels_and_the_summary() {
    let fractions = std::rc::Rc::new(std::cell::RefCell::new(Vec::<f64>::new()));
    let seen = fractions.clone();
    let progress = wasm_bindgen::closure::Closure::<dyn FnMut(f64) -> bool>::new(move |f| {
        seen.borrow_mut().push(f);
        true
    });
    let out = wasm::run(short_run_params(), progress.as_ref().unchecked_ref())
        .map_err(message)
        .unwrap();
    let time: js_sys::Float64Array = get(&out, "time_s").dyn_into().expect("a Float64Array");
    assert!(time.length() > 10);
    assert!((time.get_index(time.length() - 1) - 0.05).abs() < 1e-6);
    let names: Array = get(&out, "names").into();
    let samples: Array = get(&out, "samples").into();
    assert_eq!(names.length(), samples.length());
    let body = names
        .iter()
        .position(|n| n.as_string().as_deref() == Some("body.accel_z"))
        .expect("body.accel_z");
    let body: js_sys::Float64Array = samples.get(body as u32).dyn_into().unwrap();
    assert_eq!(body.length(), time.length());
    let summary = get(&out, "summary");
    let loads: Array = get(&summary, "static.wheel_loads_n").into();
    assert_eq!(loads.length(), 8);
    assert!(
        loads.get(0).as_f64().unwrap() > 50e3,
        "Table 1 wheel load ≈ 61.6 kN"
    );
    let peaks = get(&summary, "peaks");
    assert!(js_sys::Reflect::has(&peaks, &JsValue::from_str("body.accel_z")).unwrap());
    assert!(get(&summary, "run_time_s").as_f64().unwrap() >= 0.0);
    assert!(!get(&summary, "sperling").is_undefined());
    let modes: Array = get(&summary, "modes_hz").into();
    assert_eq!(modes.length(), 9);
    let f = fractions.borrow();
    assert!(!f.is_empty() && f.windows(2).all(|w| w[0] <= w[1]), "{f:?}");
    assert!((f.last().unwrap() - 1.0).abs() < 1e-9);
}

pub fn run_errors_are_js_errors_with_the_engine_message() {
    let progress = wasm_bindgen::closure::Closure::<dyn FnMut(f64) -> bool>::new(|_| true);
    let js = short_run_params();
    set(&js, "vehicle.body_mass_kg", JsValue::from_f64(-1.0));
    let e = wasm::run(js, progress.as_ref().unchecked_ref()).unwrap_err();
    assert!(message(e).contains("vehicle.body_mass_kg"));
    // A progress callback that answers false cancels the run.
    let stop = wasm_bindgen::closure::Closure::<dyn FnMut(f64) -> bool>::new(|_| false);
    let e = wasm::run(short_run_params(), stop.as_ref().unchecked_ref()).unwrap_err();
    assert!(!message(e).is_empty());
    let e = wasm::run::parse_measured("x_m,left_m,right_m\n0,0,0\nzero,1,1\n").unwrap_err();
    assert!(message(e).contains("measured profile"));
}

/// `value` as a plain JS value, as the page passes options between threads.
fn js<T: serde::Serialize>(value: &T) -> JsValue {
    value
        .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .expect("serializable")
}

/// One case through `runStudyCase`: its result and the channels handed over for the figures.
fn study_case_through_the_binding(
    case: railvib::study::StudyCase,
    options: &railvib::study::StudyOptions,
) -> (railvib::study::CaseResult, JsValue) {
    let progress = wasm_bindgen::closure::Closure::<dyn FnMut(f64) -> bool>::new(|_| true);
    let out =
        wasm::study::run_study_case(case.id(), js(options), progress.as_ref().unchecked_ref())
            .map_err(message)
            .unwrap();
    let result = serde_wasm_bindgen::from_value(get(&out, "result")).expect("a case result");
    (result, out)
}

pub fn a_shortened_case_through_the_binding_gives_the_cores_values() {
    use railvib::study::{figures, run_case, StudyCase, StudyOptions};
    // Truth: the core's own run of the same case (StudyOptions::shortened, local rail: fast).
    let o = StudyOptions::shortened();
    let case = StudyCase::EvenLocal;
    let (binding, out) = study_case_through_the_binding(case, &o);
    let core = run_case(case, &o, &mut |_| true).unwrap();
    assert_eq!(binding, core);
    assert!(core.peak("wheelset1.accel_z") > 50.0, "the flat strikes");
    let time: js_sys::Float64Array = get(&out, "time_s").dyn_into().expect("a Float64Array");
    assert!((time.get_index(time.length() - 1) - 1.5).abs() < 1e-6);
    let names: Vec<String> = Array::from(&get(&out, "names"))
        .iter()
        .map(|n| n.as_string().unwrap())
        .collect();
    assert_eq!(names, figures::channels(case, &o));
    for s in Array::from(&get(&out, "samples")).iter() {
        let s: js_sys::Float64Array = s.dyn_into().expect("a Float64Array");
        assert_eq!(s.length(), time.length());
    }
}

pub fn a_study_assembled_through_the_binding_is_the_cores_report() {
    use railvib::study::{assemble, render, run_case, Check, StudyOptions, StudyReport};
    // Short runs (0.3 s) keep the ten cases quick; each through the binding must equal the
    // core's `run_case`.
    let o = StudyOptions {
        duration_s: 0.3,
        settle_s: 0.1,
        ..StudyOptions::shortened()
    };
    let listed: Array = wasm::study::study_cases(js(&o))
        .map_err(message)
        .unwrap()
        .into();
    let ids: Vec<String> = listed
        .iter()
        .map(|c| get(&c, "id").as_string().unwrap())
        .collect();
    // Every case of the shortened study (no sensitivity case): railvib's full model, the
    // paper's model (presets paper, paper-rough, paper-local) and the two between them.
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
    // The page's pool runs `studyJobs`: the same cases, then the checks, each with the cost
    // the core weighs its progress by.
    let jobs: Array = wasm::study::study_jobs(js(&o))
        .map_err(message)
        .unwrap()
        .into();
    assert_eq!(jobs.length() as usize, ids.len() + 1);
    for (k, case) in o.cases().into_iter().enumerate() {
        let j = jobs.get(k as u32);
        assert_eq!(get(&j, "id").as_string().as_deref(), Some(case.id()));
        assert_eq!(get(&j, "cost").as_f64(), Some(case.cost()));
    }
    assert_eq!(
        get(&jobs.get(ids.len() as u32), "kind")
            .as_string()
            .as_deref(),
        Some("checks")
    );
    let results = Array::new();
    let mut core_results = Vec::new();
    for case in o.cases() {
        let (binding, out) = study_case_through_the_binding(case, &o);
        let core = run_case(case, &o, &mut |_| true).unwrap();
        assert_eq!(binding, core, "{}", case.id());
        results.push(&get(&out, "result"));
        core_results.push(core);
    }
    let checks_js = wasm::study::study_checks().map_err(message).unwrap();
    let checks: Vec<Check> = serde_wasm_bindgen::from_value(checks_js.clone()).unwrap();
    assert!(
        checks.len() >= 9 && checks.iter().all(|c| c.passes),
        "{checks:?}"
    );
    let report_js = wasm::study::assemble_study(js(&o), results.into(), checks_js, Some(2.5))
        .map_err(message)
        .unwrap();
    let report: StudyReport = serde_wasm_bindgen::from_value(report_js.clone()).unwrap();
    let mut core = assemble(&o, &core_results, checks).unwrap();
    core.wall_time_s = Some(2.5);
    assert_eq!(report, core);
    // The page's tables are the core's table model of that report.
    let tables = wasm::study::study_tables(report_js)
        .map_err(message)
        .unwrap();
    let model = render::tables(&core);
    assert_eq!(
        Array::from(&get(&tables, "study.1.rows")).length() as usize,
        model.study[1].rows.len()
    );
    assert_eq!(
        get(&tables, "checks.rows.0.key").as_string().as_deref(),
        Some(model.checks.rows[0].key.as_str())
    );
    let figures: Array = wasm::study::study_figures(js(&o))
        .map_err(message)
        .unwrap()
        .into();
    assert_eq!(figures.length(), 7, "Figs. 5-11");
}

/// Sweep settings as the page's inputs hold them (text).
fn sweep_settings(speeds: &str, seeds: &str) -> JsValue {
    let s = js_sys::Object::new();
    Reflect::set(&s, &"speeds".into(), &speeds.into()).unwrap();
    Reflect::set(&s, &"seeds".into(), &seeds.into()).unwrap();
    let limits = js_sys::Object::new();
    Reflect::set(&limits, &"dynamic_factor_limit".into(), &"1.2".into()).unwrap();
    Reflect::set(&s, &"limits".into(), &limits).unwrap();
    s.into()
}

/// The peak force and static load of the flat wheel (w1_left) from a plain run's summary.
fn plain_run_at(speed_km_per_h: f64) -> (f64, f64, f64, Option<f64>) {
    let js = short_run_params();
    set(&js, "simulation.speed_km_per_h", speed_km_per_h.into());
    let progress = wasm_bindgen::closure::Closure::<dyn FnMut(f64) -> bool>::new(|_| true);
    let out = wasm::run(js, progress.as_ref().unchecked_ref())
        .map_err(message)
        .unwrap();
    let summary = get(&out, "summary");
    let peaks = get(&summary, "peaks");
    let peak = |name: &str| {
        get(
            &Reflect::get(&peaks, &JsValue::from_str(name)).unwrap(),
            "max_abs",
        )
        .as_f64()
        .unwrap()
    };
    let loads: Array = get(&summary, "static.wheel_loads_n").into();
    let sperling = Reflect::get(&get(&summary, "sperling"), &"body.accel_z".into()).unwrap();
    (
        peak("contact.w1_left.force"),
        loads.get(0).as_f64().unwrap(),
        peak("body.accel_z"),
        get(&sperling, "overall").as_f64(),
    )
}

pub fn a_sweep_job_row_equals_the_plain_run_at_that_speed() {
    let params = short_run_params();
    let plan = wasm::sweep::sweep_plan(params.clone(), sweep_settings("40,70", ""))
        .map_err(message)
        .unwrap();
    let jobs: Array = get(&plan, "jobs").into();
    assert_eq!(jobs.length(), 2);
    let progress = wasm_bindgen::closure::Closure::<dyn FnMut(f64) -> bool>::new(|_| true);
    let answers = Array::new();
    for job in jobs.iter() {
        let row = wasm::sweep::sweep_job(
            params.clone(),
            job.clone(),
            progress.as_ref().unchecked_ref(),
        )
        .map_err(message)
        .unwrap();
        let speed = get(&job, "speed_km_per_h").as_f64().unwrap();
        assert_eq!(get(&row, "speed_km_per_h").as_f64(), Some(speed));
        // Independent path: the page's plain run binding at that speed, its summary peaks.
        let (force, load, body, wz) = plain_run_at(speed);
        let max = get(&row, "max");
        assert_eq!(
            get(&max, "peak_force_n").as_f64(),
            Some(force),
            "{speed} km/h"
        );
        assert_eq!(get(&row, "static_load_n").as_f64(), Some(load));
        assert_eq!(get(&max, "dynamic_factor").as_f64(), Some(force / load));
        assert_eq!(get(&max, "body_accel_z_m_s2").as_f64(), Some(body));
        assert_eq!(get(&max, "body_sperling_z").as_f64(), wz);
        let answer = js_sys::Object::new();
        Reflect::set(&answer, &"job".into(), &job).unwrap();
        Reflect::set(&answer, &"row".into(), &row).unwrap();
        answers.unshift(&answer); // out of order on purpose
    }
    let out = wasm::sweep::sweep_assemble(params, plan, answers.into(), 1.0, 2)
        .map_err(message)
        .unwrap();
    let csv = get(&out, "csv").as_string().unwrap();
    assert_eq!(
        csv.lines().next().unwrap(),
        railvib::sweep::csv_header().join(",")
    );
    let speeds: Vec<&str> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(speeds, ["40", "70"], "speed order");
    let doc: serde_json::Value =
        serde_json::from_str(&get(&out, "json").as_string().unwrap()).unwrap();
    assert_eq!(doc["threads"], 2);
    assert_eq!(doc["limits"]["dynamic_factor_limit"], 1.2);
    let result = get(&out, "result");
    assert!(get(&result, "verdict").as_string().unwrap().len() > 10);
}

pub fn bad_sweep_settings_are_named_at_their_keys() {
    let problems: Array = wasm::sweep::sweep_check(sweep_settings("10:25:10", "2,2"))
        .map_err(message)
        .unwrap()
        .into();
    let keys: Vec<String> = problems
        .iter()
        .map(|p| get(&p, "key").as_string().unwrap())
        .collect();
    assert_eq!(keys, ["sweep.speeds", "sweep.seeds"]);
    assert!(get(&problems.get(0), "message")
        .as_string()
        .unwrap()
        .contains("use stop 20 or 30"));
    let e =
        wasm::sweep::sweep_plan(short_run_params(), sweep_settings("10:500:10", "")).unwrap_err();
    assert!(message(e).contains("outside"));
    let fields = wasm::sweep::sweep_fields().map_err(message).unwrap();
    assert_eq!(
        get(&fields, "speeds.default").as_string().as_deref(),
        Some("10:160:10")
    );
    let limits: Array = get(&fields, "limits").into();
    assert_eq!(
        get(&limits.get(0), "default_value").as_f64(),
        Some(350_000.0)
    );
    assert!(
        get(&limits.get(3), "default_value").is_null(),
        "contact loss off"
    );
}
