//! Time integration of the coupled system by Zhai's explicit two-step method.
//!
//! ```text
//!   x(n+1) = x(n) + v(n)·Δt + (½ + ψ)·a(n)·Δt² − ψ·a(n−1)·Δt²
//!   v(n+1) = v(n) + (1 + φ)·a(n)·Δt − φ·a(n−1)·Δt
//!   a(n+1) = M⁻¹·F(x(n+1), v(n+1), t(n+1))
//! ```
//!
//! with ψ = φ = 0 on the first step and ½ after (Zhai 1996), computed in its equivalent
//! central-difference form (see [`Stepper::advance`]). The mass
//! matrix is diagonal, so a step is one evaluation of the accelerations
//! ([`System::accelerations`]): no matrix is factorised and nothing is allocated in the loop.
//! The `fe` track window moves one sleeper bay forward whenever the car has advanced one bay.

use crate::model::excitation::Excitations;
use crate::model::track::TrackKind;
use crate::model::vehicle::{bogie_dof, wheelset_dof, NV, NWHEELS};
use crate::params::Params;
use crate::results::{Channel, ContactLoss, Peak, RunResult, StaticDeflection, UnsampledChannel};
use crate::solver::channels::{channel_list, channel_names, record, ChannelSelection, Probe};
use crate::solver::statics::solve_static;
use crate::solver::system::{ContactState, System};
use crate::solver::EngineError;
use crate::validation::Validate;
use wide::f64x2;

/// Displacements or rotations beyond this (m or rad) are taken as numerical blow-up: for the
/// car's coordinates measured from where the run started (its static equilibrium, which a soft
/// suspension under a heavy body may put well below its unloaded height), for the track's
/// from the unloaded track.
const BLOWUP_LIMIT: f64 = 1.0;

/// Time (s) the car runs on the `fe` track without excitations before t = 0, so that the run
/// starts in the state the track and the car have under the moving car (docs/MODEL.md §3.1):
/// the transient of a start from the static state (bogie pitch, wheelset and rail
/// accelerations up to 15× their steady values on an even track at 80 km/h) has decayed to
/// within 2 % of the steady sleeper-passing response by then, but for the body's lightly
/// damped modes (test: tests/engine_stability.rs). Costs 5 % of a default 10 s run.
pub const SETTLE_S: f64 = 0.5;

/// Runs the parameters as given (validated first), with the excitations they describe.
/// `progress` receives the simulated fraction (0–1) about 200 times and may return `false`
/// to cancel.
pub fn simulate(
    params: &Params,
    progress: &mut dyn FnMut(f64) -> bool,
) -> Result<RunResult, EngineError> {
    simulate_selected(params, &ChannelSelection::All, progress)
}

/// [`simulate`] storing only the selected channels ([`RunResult::channels`]); the others
/// are neither sampled nor stored, and those tracked at every time step keep their peaks
/// ([`RunResult::unsampled`]). A pattern that matches no channel of the run is refused
/// before anything is built ([`EngineError::Channels`]).
pub fn simulate_selected(
    params: &Params,
    channels: &ChannelSelection,
    progress: &mut dyn FnMut(f64) -> bool,
) -> Result<RunResult, EngineError> {
    params.validate().map_err(EngineError::Invalid)?;
    channels
        .resolve(&channel_names(params))
        .map_err(EngineError::Channels)?;
    let ex = Excitations::from_params(params).map_err(EngineError::Excitation)?;
    let sys = System::new(params, TrackKind::kind_for_params(params), ex);
    simulate_system_selected(&sys, channels, progress)
}

/// What [`simulate_streaming`] hands out while it runs: the sample times so far and the
/// sampled channels, each exactly as long as the times.
pub type SampleSink<'a> = dyn FnMut(&[f64], &[Channel]) + 'a;

/// [`simulate_selected`] that also hands the samples so far to `samples` at every progress
/// report (200 times a run) and once at the end, so that a caller can write them out while
/// the run goes on. The result is the same, bit for bit.
pub fn simulate_streaming(
    params: &Params,
    channels: &ChannelSelection,
    progress: &mut dyn FnMut(f64) -> bool,
    samples: &mut SampleSink<'_>,
) -> Result<RunResult, EngineError> {
    params.validate().map_err(EngineError::Invalid)?;
    channels
        .resolve(&channel_names(params))
        .map_err(EngineError::Channels)?;
    let ex = Excitations::from_params(params).map_err(EngineError::Excitation)?;
    let sys = System::new(params, TrackKind::kind_for_params(params), ex);
    run_system(&sys, channels, progress, Some(samples), settle_time(&sys))
}

/// The integrator state: positions, velocities, accelerations (current and previous), the
/// window position and the contact state. Every buffer is allocated once in [`Stepper::new`].
pub struct Stepper<'a> {
    sys: &'a System,
    /// Positions (m, rad).
    pub x: Vec<f64>,
    /// Velocities at the current step (derived from the position increments at every step,
    /// see [`Stepper::advance`]: an output, not part of the state).
    pub v: Vec<f64>,
    /// Accelerations at the current step.
    pub a: Vec<f64>,
    /// Position increments x(n) − x(n−1) (the state with `x` and `a`).
    dx: Vec<f64>,
    /// Contact forces and compressions at the current step.
    pub contact: ContactState,
    /// Steps taken.
    pub step: u64,
    /// Time step (s).
    pub dt: f64,
    /// Window position of the car centre.
    pub car_x: f64,
    shifts: u64,
    /// Steps run before t = 0 (the settling run on the `fe` track): the car's travel counts
    /// them, the excitations' time does not.
    pre_steps: u64,
    /// The car's coordinates at the start (the blow-up check measures from them).
    car_start: [f64; NV],
    /// `fe`, absorbing ends: the first coordinate of each rail node of the layers and the
    /// factor exp(−σ·Δt) by which its increments decay at every step.
    decay: Vec<(usize, f64)>,
}

/// One step of the update of [`Stepper::advance`] over every coordinate:
/// `Δx ← Δx + Δt²·a;  x ← x + Δx;  v ← Δx/Δt + ½Δt·a`. Eight coordinates at a time as four
/// two-lane vectors (each lane the same operations in the same order as one coordinate alone,
/// so the bits do not depend on the grouping): one loop test, one pointer step and, in wasm,
/// one interrupt check per eight coordinates instead of per two.
#[inline(always)]
fn zhai_update(x: &mut [f64], v: &mut [f64], a: &[f64], dx: &mut [f64], dt: f64) {
    let (dt2, inv_dt, half_dt) = (dt * dt, 1.0 / dt, 0.5 * dt);
    let n = x.len();
    debug_assert!(v.len() == n && a.len() == n && dx.len() == n);
    let n = n.min(v.len()).min(a.len()).min(dx.len());
    let (x, v, a, dx) = (&mut x[..n], &mut v[..n], &a[..n], &mut dx[..n]);
    let (x8, xr) = x.split_at_mut(n - n % 8);
    let (v8, vr) = v.split_at_mut(n - n % 8);
    let (a8, ar) = a.split_at(n - n % 8);
    let (d8, dr) = dx.split_at_mut(n - n % 8);
    let (dt2v, inv_dtv, half_dtv) = (
        f64x2::splat(dt2),
        f64x2::splat(inv_dt),
        f64x2::splat(half_dt),
    );
    for (((xc, vc), ac), dc) in x8
        .chunks_exact_mut(8)
        .zip(v8.chunks_exact_mut(8))
        .zip(a8.chunks_exact(8))
        .zip(d8.chunks_exact_mut(8))
    {
        for k in 0..4 {
            let j = 2 * k;
            let ai = f64x2::new([ac[j], ac[j + 1]]);
            let d = f64x2::new([dc[j], dc[j + 1]]) + dt2v * ai;
            let xi = f64x2::new([xc[j], xc[j + 1]]) + d;
            let vi = inv_dtv * d + half_dtv * ai;
            [dc[j], dc[j + 1]] = d.to_array();
            [xc[j], xc[j + 1]] = xi.to_array();
            [vc[j], vc[j + 1]] = vi.to_array();
        }
    }
    for (((xi, vi), ai), di) in xr.iter_mut().zip(vr.iter_mut()).zip(ar).zip(dr.iter_mut()) {
        let d = *di + dt2 * ai;
        *di = d;
        *xi += d;
        *vi = inv_dt * d + half_dt * ai;
    }
}

impl<'a> Stepper<'a> {
    /// Starts from positions `x0` and velocities `v0` at t = 0.
    pub fn new(sys: &'a System, x0: Vec<f64>, v0: Vec<f64>, dt: f64) -> Self {
        let n = sys.n;
        let mut car_start = [0.0; NV];
        car_start.copy_from_slice(&x0[..NV]);
        let mut s = Stepper {
            sys,
            car_start,
            x: x0,
            v: v0,
            a: vec![0.0; n],
            dx: vec![0.0; n],
            contact: ContactState::default(),
            step: 0,
            dt,
            car_x: sys.car_x0,
            shifts: 0,
            pre_steps: 0,
            decay: sys
                .track
                .absorbing
                .iter()
                .map(|&(node, sigma)| (NV + 4 * node, libm::exp(-sigma * dt)))
                .collect(),
        };
        s.evaluate(0.0);
        // The increment before the first step that makes the central-difference update below
        // give the first step of Zhai's method (ψ = φ = 0): x(1) = x(0) + Δt·v(0) + ½Δt²·a(0).
        let (dt2, dt) = (0.5 * dt * dt, dt);
        for ((d, v), a) in s.dx.iter_mut().zip(&s.v).zip(&s.a) {
            *d = dt * v - dt2 * a;
        }
        s
    }

    /// Current time (s).
    pub fn time(&self) -> f64 {
        self.step as f64 * self.dt
    }

    fn evaluate(&mut self, t: f64) {
        self.sys.accelerations(
            &self.x,
            &self.v,
            t,
            self.car_x,
            &mut self.a,
            &mut self.contact,
        );
    }

    /// One step of Zhai's method (allocation-free).
    pub fn advance(&mut self) {
        let sys = self.sys;
        let dt = self.dt;
        let t1 = (self.step + 1) as f64 * dt;
        if sys.track.kind == TrackKind::Fe {
            let bay = sys.track.spacing_m;
            let travel = sys.distance((self.step + self.pre_steps + 1) as f64 * dt);
            let ahead = travel - self.shifts as f64 * bay;
            if ahead > bay {
                for buf in [&mut self.x, &mut self.v, &mut self.a, &mut self.dx] {
                    sys.track.shift_bay(&mut buf[NV..]);
                }
                self.shifts += 1;
            }
            self.car_x = sys.car_x0 + travel - self.shifts as f64 * bay;
        } else if sys.track.kind == TrackKind::PaperZone && sys.track.zone_travels {
            self.zone_advance(t1);
        }
        // Zhai's method with ψ = φ = ½ is, for the positions, exactly the central difference
        // x(n+1) − 2x(n) + x(n−1) = Δt²·a(n) (eliminate v from two consecutive steps), and its
        // velocity v(n+1) = v(n) + Δt·(3/2·a(n) − ½·a(n−1)) is, by the same identity,
        // v(n+1) = Δx(n+1)/Δt + ½Δt·a(n) with Δx(n+1) = x(n+1) − x(n). So one step is
        //   Δx ← Δx + Δt²·a;  x ← x + Δx;  v ← Δx/Δt + ½Δt·a
        // (six operations per coordinate instead of ten, no a(n−1)); the first step (ψ = φ = 0)
        // is the same update from the increment set in `new`.
        // The absorbing layers (docs/MODEL.md, section 3.1): x'' = −σ·x' over one step makes
        // the increment decay by exp(−σ·Δt), exactly and at any step; applied before the
        // update, so Δx(n+1) = exp(−σΔt)·Δx(n) + Δt²·a(n) there.
        for &(i, g) in &self.decay {
            for d in &mut self.dx[i..i + 4] {
                *d *= g;
            }
        }
        zhai_update(&mut self.x, &mut self.v, &self.a, &mut self.dx, dt);
        self.step += 1;
        self.evaluate(t1);
    }

    /// `paper-zone`, `bay-steps`: the zone steps one bay forward (`TrackModel::shift_zone`)
    /// once the state to be advanced, at t1 − Δt, has its wheel at the front sleeper (ξ = 1,
    /// to within a rounding tolerance), so that the mirror about the wheel is exact whenever
    /// a sleeper is reached at a time step, and otherwise off by less than one step's travel.
    fn zone_advance(&mut self, t1: f64) {
        let sys = self.sys;
        let bay = sys.track.spacing_m;
        let t = t1 - self.dt;
        // The wheel starts at ξ = ½ (`TrackModel::initial_car_x`).
        while sys.distance(t) - self.shifts as f64 * bay >= (0.5 - 1e-9) * bay {
            for buf in [&mut self.x, &mut self.v, &mut self.a, &mut self.dx] {
                sys.track.shift_zone(&mut buf[NV..]);
            }
            self.shifts += 1;
        }
        self.car_x = sys.car_x0 + sys.distance(t1) - self.shifts as f64 * bay;
    }

    /// `fe`: runs the car for `steps` steps on `quiet` (the same car and track without
    /// excitations) and makes the state reached the state at t = 0 of the system the stepper
    /// was made for, the window where it is.
    fn settle(&mut self, quiet: &'a System, steps: u64) -> Result<(), EngineError> {
        let sys = self.sys;
        self.sys = quiet;
        for k in 1..=steps {
            self.advance();
            if k % 256 == 0 || k == steps {
                self.check()?;
            }
        }
        self.sys = sys;
        self.pre_steps = self.step;
        self.step = 0;
        self.evaluate(0.0);
        Ok(())
    }

    /// Errors if any coordinate is not finite or beyond the blow-up limit.
    pub fn check(&self) -> Result<(), EngineError> {
        check_finite(self.sys, &self.x, &self.car_start, self.time())
    }
}

/// A channel whose peak is tracked at every step.
struct FastPeak {
    ch: usize,
    i0: usize,
    c0: f64,
    i1: usize,
    c1: f64,
    max_abs: f64,
    time_s: f64,
}

/// Runs an assembled system from its static equilibrium (on the `fe` track after a settling
/// run of [`SETTLE_S`], or of five times the run's duration where that is shorter).
pub fn simulate_system(
    sys: &System,
    progress: &mut dyn FnMut(f64) -> bool,
) -> Result<RunResult, EngineError> {
    simulate_system_selected(sys, &ChannelSelection::All, progress)
}

/// Longest settling run as a multiple of the run's own duration.
const SETTLE_RUN_LENGTHS: f64 = 5.0;

/// The settling run of a system: [`SETTLE_S`], but for a run shorter than 0.1 s (a look at
/// the first instants, not at steady peaks) five times its own length at most, so that its
/// cost stays within 6× its steps.
fn settle_time(sys: &System) -> f64 {
    SETTLE_S.min(SETTLE_RUN_LENGTHS * sys.params.simulation.duration_s)
}

/// [`simulate_system`] with a settling run of `settle_s` on the `fe` track (0: none, the run
/// starts from the static state with the convected velocities).
pub fn simulate_system_settled(
    sys: &System,
    settle_s: f64,
    progress: &mut dyn FnMut(f64) -> bool,
) -> Result<RunResult, EngineError> {
    run_system(sys, &ChannelSelection::All, progress, None, settle_s)
}

/// [`simulate_system`] storing only the selected channels (see [`simulate_selected`]).
pub fn simulate_system_selected(
    sys: &System,
    selection: &ChannelSelection,
    progress: &mut dyn FnMut(f64) -> bool,
) -> Result<RunResult, EngineError> {
    run_system(sys, selection, progress, None, settle_time(sys))
}

/// The time loop of every `simulate_*`, handing the samples to `samples` if given, after a
/// settling run of `settle_s` on the `fe` track.
fn run_system(
    sys: &System,
    selection: &ChannelSelection,
    progress: &mut dyn FnMut(f64) -> bool,
    mut samples: Option<&mut SampleSink<'_>>,
    settle_s: f64,
) -> Result<RunResult, EngineError> {
    let sim = &sys.params.simulation;
    let dt = sim.time_step_s;
    let limit = crate::solver::stability::stable_time_step(sys);
    if dt > limit {
        return Err(EngineError::TimeStepTooLarge { dt, limit });
    }
    let n = sys.n;
    let nsteps = (sim.duration_s / dt).round().max(1.0) as u64;
    let out_every = ((1.0 / (sim.output_rate_hz * dt)).round() as u64).max(1);
    let nsamples = (nsteps / out_every + 1) as usize;

    let st = solve_static(sys, sys.car_x0)?;
    let mut v0 = vec![0.0; n];
    sys.track
        .convected_velocity(&st.x[NV..], sys.speed, &mut v0[NV..]);
    let quiet = System::new(&sys.params, sys.track.kind, Excitations::none());
    let mut s = Stepper::new(sys, st.x.clone(), v0, dt);
    if sys.track.kind == TrackKind::Fe && sys.speed > 0.0 && settle_s > 0.0 {
        s.settle(&quiet, (settle_s / dt).round() as u64)?;
    }

    let all = channel_list(sys);
    let names: Vec<&str> = all.iter().map(|(name, _, _)| name.as_str()).collect();
    let wanted = selection.resolve(&names).map_err(EngineError::Channels)?;
    let probes: Vec<_> = all
        .iter()
        .zip(&wanted)
        .filter(|(_, w)| **w)
        .map(|(p, _)| p.clone())
        .collect();
    let mut channels: Vec<Channel> = probes
        .iter()
        .map(|(name, unit, _)| Channel {
            name: name.clone(),
            unit,
            samples: Vec::with_capacity(nsamples),
        })
        .collect();
    let mut time_s = Vec::with_capacity(nsamples);
    let mut loss = [ContactLoss::default(); NWHEELS];
    let mut in_contact = [true; NWHEELS];
    let report_every = (nsteps / 200).max(1);
    // Channels whose peak is tracked at every step, not only at the output samples: the
    // impact lasts about a millisecond, so a 5 kHz output alone would miss its top by a few %.
    // Each as a linear form c0·src[i0] + c1·src[i1] of src = [a(0..17), P(0..8)], so that the
    // per-step loop has no match and no branch but the comparison. Selected or not (`ch`
    // indexes `all`), from the state at t = 0 on, so that a peak is the same whether the
    // channel is sampled or not.
    let mut fast: Vec<FastPeak> = all
        .iter()
        .enumerate()
        .filter_map(|(ch, (_, _, pr))| {
            let (i0, c0, i1, c1) = match *pr {
                Probe::Accel(d) => (d, 1.0, d, 0.0),
                Probe::BodyPointAccel(off) => (0, 1.0, 2, -off),
                Probe::Force(w) => (NV + w, 1.0, NV + w, 0.0),
                _ => return None,
            };
            Some(FastPeak {
                ch,
                i0,
                c0,
                i1,
                c1,
                max_abs: 0.0,
                time_s: 0.0,
            })
        })
        .collect();
    let mut src = [0.0; NV + NWHEELS];
    src[..NV].copy_from_slice(&s.a[..NV]);
    src[NV..].copy_from_slice(&s.contact.force);
    for f in fast.iter_mut() {
        f.max_abs = (f.c0 * src[f.i0] + f.c1 * src[f.i1]).abs();
    }
    // Most of them are one entry of src itself (c1 = 0, c0 = 1: a coordinate's acceleration,
    // a contact force), whose value |1·s + 0·s| is |s| to the bit: their peaks are kept per
    // entry of src in one fixed-size pass (no gather, no bounds check), and given back to
    // their channels after the run; only the body's points (two entries each) keep their own.
    let single = |f: &FastPeak| f.c0 == 1.0 && f.c1 == 0.0 && f.i1 == f.i0;
    let mut src_max = src.map(f64::abs);
    let mut src_time = [0.0; NV + NWHEELS];
    let (mut by_src, mut points): (Vec<FastPeak>, Vec<FastPeak>) =
        fast.into_iter().partition(|f| single(f));
    record(sys, &probes, &mut channels, &s, 0.0);
    time_s.push(0.0);
    for step in 1..=nsteps {
        s.advance();
        let t = s.time();
        for w in 0..NWHEELS {
            let c = s.contact.force[w] > 0.0;
            if !c {
                loss[w].total_s += dt;
                if in_contact[w] {
                    loss[w].events += 1;
                    loss[w].first_s.get_or_insert(t);
                }
            }
            in_contact[w] = c;
        }
        src[..NV].copy_from_slice(&s.a[..NV]);
        src[NV..].copy_from_slice(&s.contact.force);
        for ((m, tm), v) in src_max.iter_mut().zip(src_time.iter_mut()).zip(&src) {
            let val = v.abs();
            if val > *m {
                *m = val;
                *tm = t;
            }
        }
        for f in points.iter_mut() {
            let val = (f.c0 * src[f.i0] + f.c1 * src[f.i1]).abs();
            if val > f.max_abs {
                f.max_abs = val;
                f.time_s = t;
            }
        }
        if step % out_every == 0 {
            s.check()?;
            record(sys, &probes, &mut channels, &s, t);
            time_s.push(t);
        }
        if step % report_every == 0 {
            if let Some(sink) = samples.as_mut() {
                sink(&time_s, &channels);
            }
            if !progress(step as f64 / nsteps as f64) {
                return Err(EngineError::Cancelled { time_s: t });
            }
        }
    }
    if let Some(sink) = samples.as_mut() {
        sink(&time_s, &channels);
    }
    for f in by_src.iter_mut() {
        (f.max_abs, f.time_s) = (src_max[f.i0], src_time[f.i0]);
    }
    by_src.append(&mut points);
    let (step_peaks, unsampled) = every_step_peaks(&all, &wanted, &by_src);
    Ok(RunResult {
        time_s,
        channels,
        static_wheel_loads_n: st.wheel_loads_n,
        static_deflection_m: static_deflection(&st.x),
        steps: nsteps,
        time_step_s: dt,
        dof: n,
        contact_loss: loss,
        step_peaks,
        unsampled,
        warnings: crate::model::warnings(&sys.params),
    })
}

/// The every-step peaks: per sampled channel (in the order of the samples) its peak where it
/// is tracked, and the tracked channels that were not sampled with theirs.
fn every_step_peaks(
    all: &[(String, &'static str, Probe)],
    wanted: &[bool],
    fast: &[FastPeak],
) -> (Vec<Option<Peak>>, Vec<UnsampledChannel>) {
    let mut peaks: Vec<Option<Peak>> = vec![None; all.len()];
    for f in fast {
        peaks[f.ch] = Some(Peak {
            max_abs: f.max_abs,
            time_s: f.time_s,
        });
    }
    let mut step_peaks = Vec::new();
    let mut unsampled = Vec::new();
    for (((name, unit, _), w), peak) in all.iter().zip(wanted).zip(peaks) {
        match (w, peak) {
            (true, p) => step_peaks.push(p),
            (false, Some(peak)) => unsampled.push(UnsampledChannel {
                name: name.clone(),
                unit,
                peak,
            }),
            (false, None) => {}
        }
    }
    (step_peaks, unsampled)
}

/// The suspension's static compression from the equilibrium coordinates (z down): body minus
/// bogie and bogie minus wheelset, averaged over the two bogies and the two wheelsets of each,
/// so that any pitch (±l_k, ±l_v) cancels out of the mean.
fn static_deflection(x: &[f64]) -> StaticDeflection {
    let (mut primary, mut secondary) = (0.0, 0.0);
    for i in 0..2 {
        let bogie = x[bogie_dof(i)];
        secondary += 0.5 * (x[0] - bogie);
        for j in 0..2 {
            primary += 0.25 * (bogie - x[wheelset_dof(2 * i + j)]);
        }
    }
    StaticDeflection { primary, secondary }
}

fn check_finite(sys: &System, x: &[f64], car_start: &[f64; NV], t: f64) -> Result<(), EngineError> {
    // A quick screen without a branch per coordinate: the sum of the squared displacements
    // bounds each one, and is NaN if any is NaN or infinite. Only a state that fails it is
    // searched for the coordinate to name.
    let (car, track) = x.split_at(NV.min(x.len()));
    let mut sum = 0.0f64;
    for (xi, from) in car.iter().zip(car_start) {
        sum += (xi - from) * (xi - from);
    }
    let mut lanes = f64x2::ZERO;
    let pairs = track.chunks_exact(2);
    let rest: f64 = pairs.remainder().iter().map(|v| v * v).sum();
    for p in pairs {
        let v = f64x2::new([p[0], p[1]]);
        lanes += v * v;
    }
    let [l0, l1] = lanes.to_array();
    sum += l0 + l1 + rest;
    if sum <= BLOWUP_LIMIT * BLOWUP_LIMIT {
        return Ok(());
    }
    let mut worst = 0.0f64;
    let mut at = usize::MAX;
    for (i, xi) in x.iter().enumerate() {
        let from = car_start.get(i).copied().unwrap_or(0.0);
        let m = if xi.is_finite() {
            (xi - from).abs()
        } else {
            f64::INFINITY
        };
        if m > worst {
            worst = m;
            at = i;
        }
    }
    if worst > BLOWUP_LIMIT {
        return Err(EngineError::Unstable {
            time_s: t,
            location: sys.dof_name(at),
            value: x[at] - car_start.get(at).copied().unwrap_or(0.0),
        });
    }
    Ok(())
}
