//! Modal analysis: undamped natural frequencies and mode shapes.
//!
//! - Rigid track: the car body and bogies with the wheelsets held (9 DOF), K·φ = ω²·M·φ.
//! - Coupled: the car–track system linearised about static equilibrium, the Hertz springs
//!   replaced by their tangent stiffness k_H = 1.5·C_H^(2/3)·P₀^(1/3) at the static loads.
//!
//! M is diagonal, so the problem is reduced to the symmetric standard form
//! M^(−½)·K·M^(−½)·y = ω²·y and solved with nalgebra's symmetric eigen-decomposition, up to
//! [`DENSE_MAX_DOF`] coordinates. A larger coupled model (a long `fe` window, fine elements:
//! up to about 22 000 coordinates within the limits) has its lowest [`MAX_MODES`] modes found
//! by shift-invert Lanczos on the sparse, banded matrices and checked by a Sturm count
//! ([`crate::solver::eigs`]), with progress reported as it goes.

use crate::model::contact::hertz_stiffness;
use crate::model::excitation::Excitations;
use crate::model::track::TrackKind;
use crate::model::vehicle::{dof_name, NV, NWHEELS};
use crate::params::Params;
use crate::solver::eigs::{lowest_eigenpairs, EigsProgress};
use crate::solver::statics::{banded_track_stiffness, solve_static, track_matrices, StaticState};
use crate::solver::system::System;
use crate::solver::EngineError;
use crate::validation::Validate;
use nalgebra::{DMatrix, DVector};
use nalgebra_sparse::{CooMatrix, CscMatrix};
use serde::Serialize;

/// One natural mode.
#[derive(Debug, Clone, Serialize)]
pub struct Mode {
    /// Natural frequency (Hz).
    pub frequency_hz: f64,
    /// The coordinate with the largest share of the modal kinetic energy.
    pub dominant: String,
    /// Share of the modal kinetic energy in the vehicle coordinates (0–1).
    pub vehicle_energy_share: f64,
    /// Vehicle coordinates of the shape, normalised to a largest |value| of 1 over the
    /// vehicle (name, value).
    pub vehicle_shape: Vec<(String, f64)>,
}

/// The result of a modal analysis.
#[derive(Debug, Clone, Serialize)]
pub struct ModesReport {
    /// `rigid-track` or `coupled-fe` / `coupled-local`.
    pub system: String,
    /// Number of coordinates.
    pub dof: usize,
    /// All frequencies reported (Hz), ascending.
    pub frequencies_hz: Vec<f64>,
    /// The modes, ascending in frequency (at most [`MAX_MODES`]).
    pub modes: Vec<Mode>,
}

/// Largest number of modes listed in a report.
pub const MAX_MODES: usize = 60;

/// Largest coupled model solved by the dense eigen-decomposition (all its modes; 913
/// coordinates, an `fe` window with 12 m margins, take about 1.5 s; the default has 769). Larger models use the sparse
/// Lanczos method for the lowest [`MAX_MODES`] modes.
pub const DENSE_MAX_DOF: usize = 1200;

/// How far a modal analysis has come, for progress reports.
#[derive(Debug, Clone)]
pub enum ModalProgress {
    /// The method chosen for a model of this size.
    Start {
        /// Coordinates of the model.
        dof: usize,
        /// `dense` or `lanczos`.
        method: &'static str,
    },
    /// Lanczos: modes converged so far.
    Iteration(EigsProgress),
}

/// Frequencies (Hz) and mass-normalised shapes of K·φ = ω²·diag(m)·φ, ascending.
pub fn eigen(k: &DMatrix<f64>, m: &[f64]) -> (Vec<f64>, DMatrix<f64>) {
    let n = m.len();
    let s: Vec<f64> = m.iter().map(|mi| 1.0 / mi.sqrt()).collect();
    let mut a = k.clone();
    for i in 0..n {
        for j in 0..n {
            a[(i, j)] *= s[i] * s[j];
        }
    }
    // Symmetrise against round-off.
    let a = (&a + a.transpose()) * 0.5;
    let eig = a.symmetric_eigen();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let mut freqs = Vec::with_capacity(n);
    let mut shapes = DMatrix::zeros(n, n);
    for (c, &i) in order.iter().enumerate() {
        freqs.push(eig.eigenvalues[i].max(0.0).sqrt() / (2.0 * std::f64::consts::PI));
        for r in 0..n {
            shapes[(r, c)] = eig.eigenvectors[(r, i)] * s[r];
        }
    }
    (freqs, shapes)
}

fn describe(shape: &DVector<f64>, m: &[f64], name: &dyn Fn(usize) -> String, f: f64) -> Mode {
    let energy: Vec<f64> = shape.iter().zip(m).map(|(x, mi)| mi * x * x).collect();
    let total: f64 = energy.iter().sum();
    let (dom, _) = energy
        .iter()
        .enumerate()
        .fold((0, -1.0), |b, (i, e)| if *e > b.1 { (i, *e) } else { b });
    let nv = NV.min(m.len());
    let veh: f64 = energy[..nv].iter().sum();
    let vmax = shape.rows(0, nv).amax().max(1e-300);
    Mode {
        frequency_hz: f,
        dominant: name(dom),
        vehicle_energy_share: if total > 0.0 { veh / total } else { 0.0 },
        vehicle_shape: (0..nv).map(|i| (dof_name(i), shape[i] / vmax)).collect(),
    }
}

/// Modes of the car on a rigid track (wheelsets held) or of the coupled car–track system.
pub fn modes(params: &Params, rigid_track: bool) -> Result<ModesReport, EngineError> {
    modes_with_progress(params, rigid_track, &mut |_| {})
}

/// [`modes`], reporting the method and, for a large model, the modes converged so far.
pub fn modes_with_progress(
    params: &Params,
    rigid_track: bool,
    progress: &mut dyn FnMut(&ModalProgress),
) -> Result<ModesReport, EngineError> {
    // Nothing is run: a measured profile need not cover a run's distance.
    params.validate_model().map_err(EngineError::Invalid)?;
    if rigid_track {
        let v = crate::model::vehicle::VehicleModel::new(params);
        let n = 9;
        let k = DMatrix::from_fn(n, n, |i, j| v.stiffness[(i, j)]);
        let m = &v.mass[..n];
        let (freqs, shapes) = eigen(&k, m);
        let modes = (0..n)
            .map(|c| describe(&shapes.column(c).into_owned(), m, &dof_name, freqs[c]))
            .collect();
        return Ok(ModesReport {
            system: "rigid-track".into(),
            dof: n,
            frequencies_hz: freqs,
            modes,
        });
    }
    let kind = TrackKind::kind_for_params(params);
    let sys = System::new(params, kind, Excitations::none());
    let name = |i: usize| sys.dof_name(i);
    let system = format!("coupled-{}", params.track.rail_model);
    if sys.n <= DENSE_MAX_DOF {
        progress(&ModalProgress::Start {
            dof: sys.n,
            method: "dense",
        });
        let k = coupled_stiffness(&sys)?;
        let (freqs, shapes) = eigen(&k, &sys.mass);
        let modes = (0..sys.n.min(MAX_MODES))
            .map(|c| describe(&shapes.column(c).into_owned(), &sys.mass, &name, freqs[c]))
            .collect();
        return Ok(ModesReport {
            system,
            dof: sys.n,
            frequencies_hz: freqs.into_iter().take(MAX_MODES).collect(),
            modes,
        });
    }
    progress(&ModalProgress::Start {
        dof: sys.n,
        method: "lanczos",
    });
    let (freqs, shapes) = lowest_modes_sparse(&sys, MAX_MODES, &mut |p| {
        progress(&ModalProgress::Iteration(*p))
    })?;
    let modes = shapes
        .iter()
        .zip(&freqs)
        .map(|(s, f)| describe(s, &sys.mass, &name, *f))
        .collect();
    Ok(ModesReport {
        system,
        dof: sys.n,
        frequencies_hz: freqs,
        modes,
    })
}

/// The `count` lowest frequencies (Hz) and mass-normalised shapes (in the system's coordinate
/// order) of the coupled system, by shift-invert Lanczos on the sparse stiffness with a Sturm
/// check ([`crate::solver::eigs`]), whatever the size of the model.
pub fn lowest_modes_sparse(
    sys: &System,
    count: usize,
    progress: &mut dyn FnMut(&EigsProgress),
) -> Result<(Vec<f64>, Vec<DVector<f64>>), EngineError> {
    let SparseCoupled {
        stiffness,
        mass,
        order,
    } = coupled_stiffness_sparse(sys)?;
    let r = lowest_eigenpairs(&stiffness, &mass, count, progress).map_err(|reason| {
        EngineError::Modal {
            reason: format!("{} coordinates: {reason}", sys.n),
        }
    })?;
    let freqs = r
        .eigenvalues
        .iter()
        .map(|l| l.max(0.0).sqrt() / (2.0 * std::f64::consts::PI))
        .collect();
    let shapes = r
        .vectors
        .iter()
        .map(|v| {
            let mut s = DVector::zeros(sys.n);
            for (p, &g) in order.iter().enumerate() {
                s[g] = v[p];
            }
            s
        })
        .collect();
    Ok((freqs, shapes))
}

/// The Hertz springs of the linearised contact: for each wheel its tangent stiffness and the
/// row d of the compression δ = d·x (+B on the vehicle, −N on the track), as (coordinate, d).
fn contact_springs(sys: &System, st: &StaticState) -> Vec<(f64, Vec<(usize, f64)>)> {
    (0..NWHEELS)
        .map(|w| {
            let kh = hertz_stiffness(sys.ch, st.wheel_loads_n[w]);
            let mut idx: Vec<(usize, f64)> = Vec::with_capacity(6);
            let bw = sys.vehicle.wheel_row(w);
            for (i, b) in bw.iter().enumerate() {
                if *b != 0.0 {
                    idx.push((i, *b));
                }
            }
            let map = sys.contact_map(w, sys.car_x0);
            for c in 0..map.n {
                idx.push((NV + map.idx[c], -map.w[c]));
            }
            (kh, idx)
        })
        .collect()
}

/// The linearised coupled system as sparse matrices in a banded order.
#[derive(Debug, Clone)]
pub struct SparseCoupled {
    /// The stiffness of [`coupled_stiffness`], both triangles stored.
    pub stiffness: CscMatrix<f64>,
    /// The (diagonal) masses, in the same order.
    pub mass: Vec<f64>,
    /// `order[p]` = the system coordinate at position p.
    pub order: Vec<usize>,
}

/// The coupled stiffness of [`coupled_stiffness`] as a sparse matrix in a banded order: the
/// track coordinates by their position along the track, then the car's, so that the Cholesky
/// and LDLᵀ factors keep a narrow profile.
pub fn coupled_stiffness_sparse(sys: &System) -> Result<SparseCoupled, EngineError> {
    let st = solve_static(sys, sys.car_x0)?;
    let nt = sys.track.ndof;
    let n = sys.n;
    let mut order: Vec<usize> = Vec::with_capacity(n);
    let mut coo = CooMatrix::new(n, n);
    if nt > 0 {
        let (kt, perm) = banded_track_stiffness(sys);
        order.extend(perm.iter().map(|i| NV + i));
        for (i, j, v) in kt.triplet_iter() {
            coo.push(i, j, *v);
        }
    }
    order.extend(0..NV);
    let mut pos = vec![0; n];
    for (p, &g) in order.iter().enumerate() {
        pos[g] = p;
    }
    for i in 0..NV {
        for j in 0..NV {
            let v = sys.vehicle.stiffness[(i, j)];
            if v != 0.0 {
                coo.push(pos[i], pos[j], v);
            }
        }
    }
    for (kh, idx) in contact_springs(sys, &st) {
        for &(i, di) in &idx {
            for &(j, dj) in &idx {
                coo.push(pos[i], pos[j], kh * di * dj);
            }
        }
    }
    let mass = order.iter().map(|&g| sys.mass[g]).collect();
    Ok(SparseCoupled {
        stiffness: CscMatrix::from(&coo),
        mass,
        order,
    })
}

/// Stiffness matrix of the coupled system linearised about static equilibrium.
pub fn coupled_stiffness(sys: &System) -> Result<DMatrix<f64>, EngineError> {
    let st = solve_static(sys, sys.car_x0)?;
    let n = sys.n;
    let mut k = DMatrix::zeros(n, n);
    for i in 0..NV {
        for j in 0..NV {
            k[(i, j)] = sys.vehicle.stiffness[(i, j)];
        }
    }
    if sys.track.ndof > 0 {
        let (kt, _) = track_matrices(sys);
        k.view_mut((NV, NV), (sys.track.ndof, sys.track.ndof))
            .copy_from(&kt);
    }
    for (kh, idx) in contact_springs(sys, &st) {
        for &(i, di) in &idx {
            for &(j, dj) in &idx {
                k[(i, j)] += kh * di * dj;
            }
        }
    }
    Ok(k)
}
