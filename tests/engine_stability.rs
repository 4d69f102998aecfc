//! The explicit method's step limit against independent truths: the run itself (refused
//! above the limit, bounded at it, blowing up beyond it), Rayleigh's quotient for the car's
//! damping, and the dense eigen-decomposition for the power iterations the limit uses; and
//! the preflight that marks the time step at its field. Each test names its truth.
#![cfg(not(target_arch = "wasm32"))]

use railvib::model::excitation::Excitations;
use railvib::model::track::TrackKind;
use railvib::model::vehicle::NV;
use railvib::params::{Params, RailModel};
use railvib::solver::run::Stepper;
use railvib::solver::statics::{solve_static, track_matrices};
use railvib::solver::system::System;
use railvib::solver::{simulate, EngineError};

fn run(p: &Params) -> railvib::results::RunResult {
    simulate(p, &mut |_| true).expect("run succeeds")
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn too_large_a_time_step_is_refused_with_the_limit() {
    let mut p = Params::default();
    p.simulation.time_step_s = 1e-4;
    p.simulation.output_rate_hz = 1000.0;
    match simulate(&p, &mut |_| true) {
        Err(EngineError::TimeStepTooLarge { dt, limit }) => {
            assert_eq!(dt, 1e-4);
            assert!(limit > 1e-5 && limit < 1e-4);
        }
        other => panic!("expected TimeStepTooLarge, got {other:?}"),
    }
}

#[test]
fn stiff_pad_damping_lowers_the_limit_to_where_the_run_stays_stable() {
    // Truth: the run itself. With pads damped at 1 MN·s/m the explicit damping term, not the
    // stiffness, sets the limit: the default step is refused with a limit below the undamped
    // 0.9·2/ω_max, a run at that limit stays bounded, and one at 1.5 times it blows up.
    use railvib::solver::stability::{stable_time_step, track_omega_max, SAFETY};
    let mut p = Params::default();
    p.track.pad_damping_n_s_per_m = 1.0e6;
    p.simulation.duration_s = 0.05;
    p.simulation.output_rate_hz = 1000.0;
    let limit = match simulate(&p, &mut |_| true) {
        Err(EngineError::TimeStepTooLarge { limit, .. }) => limit,
        other => panic!("expected TimeStepTooLarge, got {other:?}"),
    };
    let sys = System::new(&p, TrackKind::kind_for_params(&p), Excitations::none());
    assert_eq!(limit, stable_time_step(&sys));
    assert!(
        limit < 0.5 * SAFETY * 2.0 / track_omega_max(&sys),
        "{limit}"
    );
    p.simulation.time_step_s = limit;
    run(&p);
    let st = solve_static(&sys, sys.car_x0).unwrap();
    let mut s = Stepper::new(&sys, st.x.clone(), vec![0.0; sys.n], 1.5 * limit);
    let blew_up = (0..20_000).any(|_| {
        s.advance();
        s.check().is_err()
    });
    assert!(blew_up, "1.5 times the limit should be unstable");
}

#[test]
fn a_light_bogie_on_strong_dampers_sets_the_limit_and_is_stable_at_it() {
    // Truth: Rayleigh's quotient and the run itself. The car's fastest damping rate is at
    // least that of the bogie pitching alone, r ≥ C_θθ/J = 4·c_p·l_v²/J (four primary
    // dampers at ±l_v); with a 30 kg·m² bogie on 400 kN·s/m dampers (r ≈ 8e4 1/s) that, not
    // the track, sets the step limit: the default step is refused, a run at the limit stays
    // bounded, and one at twice it blows up in the bogie.
    use railvib::solver::stability::{
        track_damping_rate_max, track_omega_max, vehicle_extremes, zhai_limit, SAFETY,
    };
    let mut p = Params::default();
    p.vehicle.bogie_pitch_inertia_kg_m2 = 30.0;
    p.suspension.primary_damping_n_s_per_m = 4.0e5;
    p.simulation.duration_s = 0.05;
    p.simulation.output_rate_hz = 1000.0;
    let sys = System::new(&p, TrackKind::kind_for_params(&p), Excitations::none());
    let (w, r) = vehicle_extremes(&sys, 0.0);
    let l = p.vehicle.wheelset_half_distance_m;
    let rate = 4.0 * 4.0e5 * l * l / 30.0;
    assert!(r >= rate * (1.0 - 1e-9), "{r} < {rate}");
    let limit = match simulate(&p, &mut |_| true) {
        Err(EngineError::TimeStepTooLarge { limit, .. }) => limit,
        other => panic!("expected TimeStepTooLarge, got {other:?}"),
    };
    // The car, not the track, sets it: below the track's own limit.
    let track = SAFETY * zhai_limit(track_omega_max(&sys), track_damping_rate_max(&sys));
    assert!(limit < 0.5 * track, "{limit} vs the track's {track}");
    assert!(w > 0.0);
    p.simulation.time_step_s = limit;
    run(&p);
    let st = solve_static(&sys, sys.car_x0).unwrap();
    let mut s = Stepper::new(&sys, st.x.clone(), vec![0.0; sys.n], 2.0 * limit);
    let error = (0..20_000).find_map(|_| {
        s.advance();
        s.check().err()
    });
    match error {
        Some(EngineError::Unstable { location, .. }) => {
            assert!(location.contains("bogie"), "{location}")
        }
        other => panic!("twice the limit should blow up the bogie, got {other:?}"),
    }
}

#[test]
fn the_power_iterations_find_the_largest_eigenvalues_of_the_track() {
    // Truth: the dense symmetric eigen-decomposition (nalgebra) of M^(−½)·K·M^(−½) and
    // M^(−½)·C·M^(−½) of the assembled track, against the power iterations the step limit
    // uses, for the default mesh, heavy pad damping and damping in the ballast only.
    use railvib::solver::stability::{track_damping_rate_max, track_omega_max};
    let mut cases = Vec::new();
    for model in [RailModel::Fe, RailModel::Local, RailModel::PaperZone] {
        let mut p = Params::default();
        p.track.rail_model = model;
        cases.push(p.clone());
        p.track.pad_damping_n_s_per_m = 1.0e6;
        cases.push(p.clone());
        p.track.pad_damping_n_s_per_m = 0.0;
        p.track.subballast_damping_n_s_per_m = 0.0;
        cases.push(p);
    }
    for p in cases {
        let sys = System::new(&p, TrackKind::kind_for_params(&p), Excitations::none());
        let (k, c) = track_matrices(&sys);
        let m = &sys.mass[NV..];
        let scaled = |a: &nalgebra::DMatrix<f64>| {
            nalgebra::DMatrix::from_fn(a.nrows(), a.ncols(), |i, j| {
                a[(i, j)] / (m[i] * m[j]).sqrt()
            })
        };
        let largest = |a: nalgebra::DMatrix<f64>| a.symmetric_eigenvalues().max();
        let (w2, r) = (largest(scaled(&k)), largest(scaled(&c)));
        let what = format!(
            "{} pads {}",
            p.track.rail_model, p.track.pad_damping_n_s_per_m
        );
        assert!(
            rel(track_omega_max(&sys).powi(2), w2) < 1e-3,
            "{what}: ω² {w2}"
        );
        assert!(rel(track_damping_rate_max(&sys), r) < 1e-3, "{what}: r {r}");
    }
}

#[test]
fn a_stiff_local_track_is_stable_at_its_limit() {
    // Truth: the run itself. On the `local` rail with stiff pads and rail springs under a light
    // rail, the rail mass is held by pad, rail spring and contact at once, so the coupled
    // frequency exceeds each part's. The bound on the coupled system holds even without the
    // 0.9 safety factor (stable at limit/0.9), while the largest of the parts' own limits,
    // the earlier estimate (7.4e-5 s undamped here), blows up.
    use railvib::solver::stability::{stable_time_step, SAFETY};
    let mut p = Params::default();
    p.track.rail_model = RailModel::Local;
    p.track.pad_stiffness_n_per_m = 2.0e9;
    p.track.rail_local_stiffness_n_per_m = 1.0e9;
    p.track.rail_mass_kg_per_m = 20.0;
    p.track.sleeper_spacing_m = 0.4;
    p.simulation.duration_s = 0.3;
    p.simulation.output_rate_hz = 1000.0;
    let ex = Excitations::from_params(&p).unwrap();
    let sys = System::new(&p, TrackKind::kind_for_params(&p), ex);
    let limit = stable_time_step(&sys);
    p.simulation.time_step_s = limit;
    run(&p);
    let st = solve_static(&sys, sys.car_x0).unwrap();
    let blows_up = |dt: f64| {
        let mut s = Stepper::new(&sys, st.x.clone(), vec![0.0; sys.n], dt);
        (0..(0.5 / dt) as usize).any(|_| {
            s.advance();
            s.check().is_err()
        })
    };
    assert!(!blows_up(limit / SAFETY), "the bound itself is stable");
    assert!(blows_up(7.4e-5), "the largest of the parts' limits is not");
}

#[test]
fn preflight_marks_the_time_step_with_the_limit_the_run_uses() {
    // Truth: the run's own refusal. The preflight names simulation.time_step_s exactly when
    // the run would refuse it, with the same limit, and the step it advises runs.
    use railvib::solver::preflight;
    use railvib::solver::stability::advised_step;
    let mut p = Params::default();
    assert!(preflight(&p).is_empty(), "the defaults are fine");
    p.track.pad_damping_n_s_per_m = 5.0e5;
    p.simulation.duration_s = 0.02;
    p.simulation.output_rate_hz = 1000.0;
    let limit = match simulate(&p, &mut |_| true) {
        Err(EngineError::TimeStepTooLarge { limit, .. }) => limit,
        other => panic!("expected TimeStepTooLarge, got {other:?}"),
    };
    let v = preflight(&p);
    assert_eq!(v.len(), 1, "{v:?}");
    assert_eq!(v[0].path, "simulation.time_step_s");
    let advised = advised_step(limit);
    assert!(
        v[0].constraint
            .contains(&format!("use at most {advised:.3e} s")),
        "{}",
        v[0]
    );
    let typed: f64 = format!("{advised:.3e}").parse().unwrap();
    assert_eq!(
        v[0].suggestion,
        Some(typed),
        "the step offered is the one named"
    );
    p.simulation.time_step_s = typed;
    assert!(preflight(&p).is_empty());
    run(&p);
    // A field out of range is reported alone (the system is not built from bad fields).
    p.vehicle.body_mass_kg = 5.0;
    assert!(preflight(&p)
        .iter()
        .all(|v| v.path != "simulation.time_step_s"));
}

// Truth: on an even track without a flat a steadily moving car has a periodic response (the
// sleeper passing); a run that starts in the state it has under the moving car has no peak in
// its first 0.5 s above the envelope of the rest. Held to 3 % above the later envelope;
// channels that are zero in exact arithmetic (roll on a symmetric car and track, round-off
// of 1e-12 and below; the even profile) to an absolute 1e-9. The body's modes (about 1 Hz,
// a few % of critical damping) keep for seconds what the settling run leaves of its own
// start: its channels, whose steady envelope is 1e-4 m/s² (a thousandth of what Sperling's
// index rates), are held to 1.5×. From the static state the bogie pitch peaked at 15×.
#[test]
fn an_even_track_run_has_no_start_up_transient() {
    let mut p = Params::default();
    p.flats.clear();
    p.simulation.duration_s = 2.0;
    let r = run(&p);
    let split = r.time_s.partition_point(|t| *t < 0.5);
    let mut bad = Vec::new();
    for c in &r.channels {
        let peak = |s: &[f64]| s.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let (early, late) = (peak(&c.samples[..split]), peak(&c.samples[split..]));
        let factor = if c.name.starts_with("body.") {
            1.5
        } else {
            1.03
        };
        if early > factor * late + 1e-9 {
            bad.push(format!("{} {:.2}×", c.name, early / late));
        }
    }
    assert!(
        bad.is_empty(),
        "peaks above the later envelope in the first 0.5 s: {bad:?}"
    );
}
