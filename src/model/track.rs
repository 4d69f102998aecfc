//! The track under both rails: `fe` (Euler–Bernoulli rails in finite elements on discrete
//! rail seats, in a window that moves with the car), `local` (an independent stack under each
//! wheelset) and a rigid track (for tests and rigid-track modes).
//!
//! Vertical displacements are positive downwards and measured from the track's equilibrium
//! under its own weight (the track is linear, so its self-weight is a constant preload that
//! does not enter the dynamics). Lateral positions: left rail seat at y = −g, right at +g.
//!
//! Layout of the track coordinates:
//! - `fe`: rail block, node-major `[w_L, w_R, θ_L, θ_R]` per node (4·n_nodes), then sleeper
//!   block `[z_s, φ_s, z_bL, z_bR]` per sleeper (sleeper bounce and roll, ballast under the
//!   left and right seat). Sleeper `s` sits under node `s·n_el`.
//! - `local`: per wheelset `[r_L, r_R, z_s, φ_s, z_bL, z_bR]`.
//! - `paper-zone`: one block per wheelset, the `local` stack except under the zone's
//!   wheelset, whose block is the paper's FE zone ([`paper_zone`]).
//!
//! The forces come from one kernel, [`TrackModel::internal_accelerations`] (forces times a
//! per-coordinate scale: the inverse masses in the time loop, ones for
//! [`TrackModel::add_internal_forces`], from which the statics and the step limit probe the
//! matrices). For `fe` it gathers the rail bending node by node (docs/MODEL.md, section 3.1)
//! on two-lane vectors: the left and right rail's w in one vector, their θ in another, the left
//! and right seats of a sleeper in a third; SSE2 natively and simd128 in wasm, the same
//! operations lane by lane.

use crate::params::{Params, RailModel, WindowEnds};
mod fe;
mod paper_zone;

pub use paper_zone::{paper_zone_warnings, zone_wheelset};
use paper_zone::{HELD, STACK_NAMES};

/// Rotary inertia of an interior lumped rail node as a fraction of ρA·l³ (each element lumps
/// ρA·l³/48 at each of its ends). Chosen by a dispersion and convergence study (docs/MODEL.md):
/// with 0.3 m elements the bending modes up to 1 kHz stay within 5 % of the exact
/// Euler–Bernoulli frequencies, the peak impact force within 0.6 % of a 0.075 m mesh, and
/// ω_max = 5.9e4 rad/s allows Δt up to 3.0e-5 s.
pub const ROTARY_LUMP: f64 = 1.0 / 24.0;

/// Which track model is in use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrackKind {
    /// Finite-element rails on discrete supports.
    Fe,
    /// Independent stack under each wheelset.
    Local,
    /// The paper's FE zone under one wheelset, independent stacks under the others.
    PaperZone,
    /// Rigid, immovable rails (no track coordinates).
    Rigid,
}

/// Where the rail displacement under a wheel comes from: up to four track coordinates and
/// their interpolation weights (Hermite shape functions for `fe`).
#[derive(Debug, Clone, Copy, Default)]
pub struct ContactMap {
    /// Track coordinate indices.
    pub idx: [usize; 4],
    /// Weights: rail displacement = `Σ w_k·x[idx_k]`.
    pub w: [f64; 4],
    /// Number of entries in use.
    pub n: usize,
}

impl ContactMap {
    /// `Σ w_k·x[idx_k]`.
    #[inline]
    pub fn eval(&self, x: &[f64]) -> f64 {
        let mut s = 0.0;
        for k in 0..self.n {
            s += self.w[k] * x[self.idx[k]];
        }
        s
    }
    /// Adds `w_k·force` to `f[idx_k]` (the consistent nodal load of a point force).
    #[inline]
    pub fn scatter(&self, force: f64, f: &mut [f64]) {
        for k in 0..self.n {
            f[self.idx[k]] += self.w[k] * force;
        }
    }
    /// Adds `scale[idx_k]·w_k·force` to `a[idx_k]`: the accelerations of that load when
    /// `scale` holds the inverse masses.
    #[inline]
    pub fn scatter_scaled(&self, force: f64, scale: &[f64], a: &mut [f64]) {
        for k in 0..self.n {
            let i = self.idx[k];
            a[i] += scale[i] * (self.w[k] * force);
        }
    }
    /// The mobility `Σ w_k²/m[idx_k]` (1/kg) of the contact point with the masses `mass`:
    /// the acceleration of the contact point per newton of a point force there.
    pub fn mobility(&self, mass: &[f64]) -> f64 {
        (0..self.n)
            .map(|k| self.w[k] * self.w[k] / mass[self.idx[k]])
            .sum()
    }
}

/// The track model with its constants.
#[derive(Debug, Clone)]
pub struct TrackModel {
    /// Model kind.
    pub kind: TrackKind,
    /// Number of track coordinates.
    pub ndof: usize,
    /// Diagonal mass of each track coordinate.
    pub mass: Vec<f64>,
    /// Sleeper spacing a (m).
    pub spacing_m: f64,
    /// Rail element length l (m), `fe` only.
    pub element_m: f64,
    /// Elements per sleeper bay, `fe` only.
    pub n_el: usize,
    /// Rail nodes per rail, `fe` only.
    pub n_nodes: usize,
    /// Sleepers in the window, `fe` only.
    pub n_sleepers: usize,
    /// Rail-seat half gauge g (m).
    pub half_gauge_m: f64,
    /// `fe`, absorbing ends: the rail nodes of the absorbing layers and their damping rates
    /// σ (1/s), outermost first at each end (empty with free ends and other kinds).
    pub absorbing: Vec<(usize, f64)>,
    ei: f64,
    kpad: f64,
    cpad: f64,
    kbal: f64,
    cbal: f64,
    ksub: f64,
    csub: f64,
    krail_local: f64,
    /// `paper-zone`: the wheelset (0-based, 0 leads) the FE zone is under.
    pub zone_wheelset: usize,
    /// `paper-zone`: whether the zone steps with its wheelset from sleeper to sleeper
    /// (`bay-steps`); otherwise the wheel stays at mid-span of the central element.
    pub zone_travels: bool,
    /// `paper-zone`: the rail elements' stiffness-proportional damping β (s), C_e = β·K_e.
    zone_rail_beta: f64,
    /// `paper-zone`: first track coordinate of each wheelset's block.
    block: [usize; 4],
    /// `paper-zone`: index of (rail, node, w | θ) in the track coordinates, [`HELD`] where
    /// a stiff support holds it.
    zone_idx: [[[usize; 2]; 4]; 2],
}

impl TrackModel {
    /// Builds the track for the parameters. `fe`: a window of whole bays long enough for the
    /// car plus `window_margin_m` ahead and behind, plus one bay of travel before it shifts.
    pub fn new(p: &Params, kind: TrackKind) -> Self {
        let t = &p.track;
        let a = t.sleeper_spacing_m;
        let mut m = TrackModel {
            kind,
            ndof: 0,
            mass: Vec::new(),
            spacing_m: a,
            element_m: a,
            n_el: 1,
            n_nodes: 0,
            n_sleepers: 0,
            half_gauge_m: t.rail_half_gauge_m,
            absorbing: Vec::new(),
            ei: t.rail_bending_stiffness_n_m2,
            kpad: t.pad_stiffness_n_per_m,
            cpad: t.pad_damping_n_s_per_m,
            kbal: t.ballast_stiffness_n_per_m,
            cbal: t.ballast_damping_n_s_per_m,
            ksub: t.subballast_stiffness_n_per_m,
            csub: t.subballast_damping_n_s_per_m,
            krail_local: t.rail_local_stiffness_n_per_m,
            zone_wheelset: 0,
            zone_travels: false,
            zone_rail_beta: 0.0,
            block: [0; 4],
            zone_idx: [[[HELD; 2]; 4]; 2],
        };
        match kind {
            TrackKind::Rigid => {}
            TrackKind::PaperZone => m.build_paper_zone(p),
            TrackKind::Local => {
                m.ndof = 24;
                // Rail mass of one stack: the rail over one sleeper bay (docs/MODEL.md).
                let mr = t.rail_mass_kg_per_m * a;
                for _ in 0..4 {
                    m.mass.extend_from_slice(&[
                        mr,
                        mr,
                        t.sleeper_mass_kg,
                        t.sleeper_roll_inertia_kg_m2,
                        t.ballast_mass_kg,
                        t.ballast_mass_kg,
                    ]);
                }
            }
            TrackKind::Fe => {
                let n_el = t.elements_per_bay as usize;
                let l = a / n_el as f64;
                let car = 2.0
                    * (p.vehicle.bogie_pivot_half_distance_m + p.vehicle.wheelset_half_distance_m);
                // Behind the car whole bays (the trailing wheelset starts over a sleeper,
                // whatever the margin), ahead of it the margin plus one bay of travel.
                let bays =
                    rear_bays(t.window_margin_m, a) + whole_bays(car + t.window_margin_m + a, a);
                let n_nodes = bays * n_el + 1;
                let n_sleepers = bays + 1;
                m.n_el = n_el;
                m.element_m = l;
                m.n_nodes = n_nodes;
                m.n_sleepers = n_sleepers;
                m.ndof = 4 * n_nodes + 4 * n_sleepers;
                let mr = t.rail_mass_kg_per_m * l;
                let jr = ROTARY_LUMP * t.rail_mass_kg_per_m * l * l * l;
                m.mass.reserve(m.ndof);
                for i in 0..n_nodes {
                    let f = if i == 0 || i + 1 == n_nodes { 0.5 } else { 1.0 };
                    m.mass.extend_from_slice(&[f * mr, f * mr, f * jr, f * jr]);
                }
                if t.window_ends == WindowEnds::Absorbing {
                    m.absorbing =
                        absorbing_layer(n_nodes, l, t.absorbing_length_m, t.absorbing_rate_per_s);
                }
                for _ in 0..n_sleepers {
                    m.mass.extend_from_slice(&[
                        t.sleeper_mass_kg,
                        t.sleeper_roll_inertia_kg_m2,
                        t.ballast_mass_kg,
                        t.ballast_mass_kg,
                    ]);
                }
            }
        }
        m
    }

    /// The kind that the parameters select.
    pub fn kind_for(p: &Params) -> TrackKind {
        match p.track.rail_model {
            RailModel::Fe => TrackKind::Fe,
            RailModel::Local => TrackKind::Local,
            RailModel::PaperZone => TrackKind::PaperZone,
        }
    }

    /// Window position of the car centre at t = 0: `fe` puts the car `window_margin_m` into
    /// its window; `paper-zone` puts the zone's wheelset at mid-span of the central element
    /// (x = a/2 from the rear sleeper), as `fe` starts wheelset 1 mid-bay; 0 otherwise.
    pub fn initial_car_x(&self, p: &Params, wheel_offset_m: &[f64]) -> f64 {
        match self.kind {
            TrackKind::Fe => {
                rear_bays(p.track.window_margin_m, self.spacing_m) as f64 * self.spacing_m
                    + p.vehicle.bogie_pivot_half_distance_m
                    + p.vehicle.wheelset_half_distance_m
            }
            TrackKind::PaperZone => 0.5 * self.spacing_m - wheel_offset_m[2 * self.zone_wheelset],
            _ => 0.0,
        }
    }

    /// Length of the `fe` window (m).
    pub fn window_length_m(&self) -> f64 {
        (self.n_nodes.saturating_sub(1)) as f64 * self.element_m
    }

    /// Index of the vertical displacement (`rotation` false) or the rotation of rail `side`
    /// (0 left, 1 right) at rail node `node` in the `fe` track coordinates.
    #[inline]
    pub fn rail_dof(&self, node: usize, side: usize, rotation: bool) -> usize {
        4 * node + side + if rotation { 2 } else { 0 }
    }

    /// First index of the sleeper block (`fe`).
    #[inline]
    fn sleeper_base(&self) -> usize {
        4 * self.n_nodes
    }

    /// Adds the internal forces −(K·x + C·v) of the track to `f` (all slices of length ndof).
    /// The same kernel as the time stepping ([`TrackModel::internal_accelerations`] with unit
    /// scale), so that matrices probed from it cannot disagree with the dynamics. Allocates a
    /// scratch vector: for assembly and checks, not for the time loop.
    pub fn add_internal_forces(&self, x: &[f64], v: &[f64], f: &mut [f64]) {
        let ones = vec![1.0; self.ndof];
        let mut own = vec![0.0; self.ndof];
        self.internal_accelerations(x, v, &ones, &mut own);
        for (fi, oi) in f.iter_mut().zip(&own) {
            *fi += oi;
        }
    }

    /// Writes `out = scale ⊙ (−K·x − C·v)`: the internal forces of the track, each multiplied
    /// by its coordinate's `scale` (the inverse masses give the accelerations). Overwrites
    /// `out`; allocation-free, no branch per coordinate (the hot loop of the time stepping).
    #[inline]
    pub fn internal_accelerations(&self, x: &[f64], v: &[f64], scale: &[f64], out: &mut [f64]) {
        match self.kind {
            TrackKind::Rigid => {}
            TrackKind::Local => self.local_accelerations(x, v, scale, out),
            TrackKind::Fe => self.fe_accelerations(x, v, scale, out),
            TrackKind::PaperZone => self.zone_accelerations(x, v, scale, out),
        }
    }

    fn local_accelerations(&self, x: &[f64], v: &[f64], scale: &[f64], out: &mut [f64]) {
        let (x, v, scale, out) = (&x[..24], &v[..24], &scale[..24], &mut out[..24]);
        for (((xs, vs), ss), os) in x
            .chunks_exact(6)
            .zip(v.chunks_exact(6))
            .zip(scale.chunks_exact(6))
            .zip(out.chunks_exact_mut(6))
        {
            for ((o, fk), sk) in os.iter_mut().zip(self.stack_forces(xs, vs)).zip(ss) {
                *o = sk * fk;
            }
        }
    }

    /// Internal forces of one stack `[r_L, r_R, z_s, φ_s, z_bL, z_bR]` (seats at y = ∓g):
    /// the rail's flexural support Kb, the pads, the ballast and the sub-ballast.
    #[inline(always)]
    fn stack_forces(&self, xs: &[f64], vs: &[f64]) -> [f64; 6] {
        let g = self.half_gauge_m;
        let mut f = [0.0; 6];
        for (side, b) in [(0, -g), (1, g)] {
            let (r, zb) = (side, 4 + side);
            // Rail pad between the rail mass and the sleeper seat.
            let fp = self.kpad * (xs[r] - (xs[2] + b * xs[3]))
                + self.cpad * (vs[r] - (vs[2] + b * vs[3]));
            // Ballast between the seat and the ballast mass.
            let fb =
                self.kbal * (xs[2] + b * xs[3] - xs[zb]) + self.cbal * (vs[2] + b * vs[3] - vs[zb]);
            // Rail flexural support to the rigid neighbouring sleepers (Kb).
            f[r] = -self.krail_local * xs[r] - fp;
            f[2] += fp - fb;
            f[3] += b * (fp - fb);
            f[zb] = fb - self.ksub * xs[zb] - self.csub * vs[zb];
        }
        f
    }

    /// Where wheel `side` (0 left, 1 right) of wheelset `ws` at window position `x_m` (`fe`)
    /// meets its rail.
    #[inline]
    pub fn contact_map(&self, ws: usize, side: usize, x_m: f64) -> ContactMap {
        match self.kind {
            TrackKind::Rigid => ContactMap::default(),
            TrackKind::Local => ContactMap {
                idx: [6 * ws + side, 0, 0, 0],
                w: [1.0, 0.0, 0.0, 0.0],
                n: 1,
            },
            TrackKind::PaperZone => self.zone_contact_map(ws, side, x_m),
            TrackKind::Fe => {
                let l = self.element_m;
                let ne = self.n_nodes - 1;
                let s = (x_m / l).clamp(0.0, ne as f64);
                // s ≥ 0, so the truncation is the floor (without a call on x86-64).
                let e = (s as usize).min(ne - 1);
                let xi = s - e as f64;
                let (x2, x3) = (xi * xi, xi * xi * xi);
                ContactMap {
                    // w and θ of the element's two nodes, in the order of the weights.
                    idx: [
                        self.rail_dof(e, side, false),
                        self.rail_dof(e, side, true),
                        self.rail_dof(e + 1, side, false),
                        self.rail_dof(e + 1, side, true),
                    ],
                    w: [
                        1.0 - 3.0 * x2 + 2.0 * x3,
                        l * (xi - 2.0 * x2 + x3),
                        3.0 * x2 - 2.0 * x3,
                        l * (x3 - x2),
                    ],
                    n: 4,
                }
            }
        }
    }

    /// Indices of the sleeper bounce/roll and of the ballast mass under rail `side` nearest
    /// to window position `x_m` (or under wheelset `ws` for `local`).
    pub fn nearest_support(
        &self,
        ws: usize,
        side: usize,
        x_m: f64,
    ) -> Option<(usize, usize, usize)> {
        match self.kind {
            TrackKind::Rigid => None,
            TrackKind::Local => Some((6 * ws + 2, 6 * ws + 3, 6 * ws + 4 + side)),
            TrackKind::PaperZone => Some(self.zone_nearest_support(ws, side, x_m)),
            TrackKind::Fe => {
                let s = ((x_m / self.spacing_m).round() as usize).min(self.n_sleepers - 1);
                let o = self.sleeper_base() + 4 * s;
                Some((o, o + 1, o + 2 + side))
            }
        }
    }

    /// The lightest rail coordinate a wheel can bear on (kg): the rails' vertical
    /// displacements (infinite on a rigid track).
    pub fn lightest_rail_mass(&self) -> f64 {
        let rail = |i: usize| match self.kind {
            TrackKind::Rigid => false,
            TrackKind::Local => i % 6 < 2,
            TrackKind::Fe => i < self.sleeper_base() && i % 4 < 2,
            TrackKind::PaperZone => self.zone_is_rail(i),
        };
        (0..self.ndof)
            .filter(|&i| rail(i))
            .map(|i| self.mass[i])
            .fold(f64::INFINITY, f64::min)
    }

    /// The largest mobility bᵀ·M⁻¹·b (1/kg) of a contact point over every position a wheel
    /// can take, b the contact map's weights: a contact spring k between a wheel and the rail
    /// adds at most 2k·bᵀM⁻¹b to the track's largest ω² (Weyl; `solver::stability`). With a
    /// rail mass under the wheel it is 1/m; between the nodes of a lumped beam element the
    /// rotations add to it (1.25/(ρA·l) at mid-element with the rotary inertia
    /// [`ROTARY_LUMP`]). 0 on a rigid track.
    pub fn contact_mobility_max(&self) -> f64 {
        // Positions along an element: ξ = k/64, k = 0..=64 (ξ = ½, where the rotations weigh
        // most, among them).
        let along = |ws: usize, x0: f64, l: f64| -> f64 {
            (0..=64)
                .flat_map(|k| (0..2).map(move |side| (side, x0 + l * k as f64 / 64.0)))
                .map(|(side, x)| self.contact_map(ws, side, x).mobility(&self.mass))
                .fold(0.0, f64::max)
        };
        match self.kind {
            TrackKind::Rigid => 0.0,
            TrackKind::Local => 1.0 / self.lightest_rail_mass(),
            TrackKind::Fe => {
                // An interior element: every wheel runs on interior elements.
                let e = (self.n_nodes / 2) as f64;
                along(0, e * self.element_m, self.element_m)
            }
            TrackKind::PaperZone => self.zone_mobility_max(along),
        }
    }

    /// Name of track coordinate `i` for messages.
    pub fn dof_name(&self, i: usize) -> String {
        const SIDE: [&str; 2] = ["left", "right"];
        match self.kind {
            TrackKind::Rigid => format!("track dof {i}"),
            TrackKind::Local => format!("wheelset{} {}", i / 6 + 1, STACK_NAMES[i % 6]),
            TrackKind::PaperZone => self.zone_dof_name(i),
            TrackKind::Fe => {
                if i < self.sleeper_base() {
                    let node = i / 4;
                    let q = if i % 4 < 2 {
                        "displacement"
                    } else {
                        "rotation"
                    };
                    format!(
                        "{} rail node {} (x = {:.2} m in the track window) {}",
                        SIDE[i % 2],
                        node,
                        node as f64 * self.element_m,
                        q
                    )
                } else {
                    let j = i - self.sleeper_base();
                    let what = ["bounce", "roll", "ballast left", "ballast right"];
                    format!("sleeper {} {}", j / 4, what[j % 4])
                }
            }
        }
    }
}

/// `x / a` rounded up to whole bays, a quotient within 1e-9 of a whole number taken as that
/// number (12 m / 0.6 m is 20 bays, not 21).
fn whole_bays(x: f64, a: f64) -> usize {
    let q = x / a;
    let r = q.round();
    if (q - r).abs() < 1e-9 {
        r as usize
    } else {
        q.ceil() as usize
    }
}

/// Bays of the `fe` window behind the trailing wheelset at t = 0: the margin in whole bays,
/// so that the car stands in the same place relative to the sleepers whatever the margin (a
/// margin that moved the wheels along the sleeper bay would move where a flat strikes).
fn rear_bays(margin_m: f64, a: f64) -> usize {
    whole_bays(margin_m, a)
}

/// The absorbing layer at both ends of a window of `n_nodes` rail nodes `l` apart: the nodes
/// within `length_m` of an end, each with the damping rate σ = `rate`·(d/length)², d its
/// distance from the layer's inner edge (the end node d = length), outermost first.
fn absorbing_layer(n_nodes: usize, l: f64, length_m: f64, rate: f64) -> Vec<(usize, f64)> {
    let nl = ((length_m / l).round() as usize).clamp(1, n_nodes / 2);
    let mut out = Vec::with_capacity(2 * nl);
    for k in 0..nl {
        let r = (nl - k) as f64 / nl as f64;
        let sigma = rate * r * r;
        out.push((k, sigma));
        out.push((n_nodes - 1 - k, sigma));
    }
    out
}

impl TrackKind {
    /// The track kind the parameters select ([`TrackModel::kind_for`]).
    pub fn kind_for_params(p: &Params) -> TrackKind {
        TrackModel::kind_for(p)
    }
}
