//! The 17-DOF passenger car: body, two bogies and four wheelsets.
//!
//! Frame: x forward (direction of travel), y to the right, z **downwards**; rotations are
//! right-handed about these axes (roll φ about x: the right side goes down; pitch θ about y:
//! the nose goes up). The vertical displacement of a point of a body at forward offset `a` and
//! lateral offset `b` from its centre is `z + b·φ − a·θ`.
//!
//! Degrees of freedom (index: meaning): 0 body z, 1 body φ, 2 body θ, 3–5 bogie 1 (z, φ, θ),
//! 6–8 bogie 2, 9–10 wheelset 1 (z, φ), 11–12 wheelset 2, 13–14 wheelset 3, 15–16 wheelset 4.
//! Bogie 1 and wheelset 1 lead.

use crate::params::Params;
use nalgebra::{SMatrix, SVector};

/// Number of vehicle degrees of freedom.
pub const NV: usize = 17;
/// Number of wheels.
pub const NWHEELS: usize = 8;
/// Standard gravity (m/s²).
pub const GRAVITY: f64 = 9.81;

/// The static deflection (m) of the primary and secondary suspension of the symmetric linear
/// car, (primary, secondary): each of the 8 primary springs carries an eighth of the body and
/// the two bogies, (M_body + 2·M_bogie)·g/(8·K_p), each of the 4 secondary springs a quarter of
/// the body, M_body·g/(4·K_s). Exactly what the static equilibrium gives (docs/MODEL.md §5).
pub fn static_suspension_deflection_m(p: &Params) -> (f64, f64) {
    let v = &p.vehicle;
    let s = &p.suspension;
    let primary =
        (v.body_mass_kg + 2.0 * v.bogie_mass_kg) * GRAVITY / (8.0 * s.primary_stiffness_n_per_m);
    let secondary = v.body_mass_kg * GRAVITY / (4.0 * s.secondary_stiffness_n_per_m);
    (primary, secondary)
}

/// A 17×17 vehicle matrix.
pub type VMatrix = SMatrix<f64, NV, NV>;
/// A 17-vector of vehicle coordinates.
pub type VVector = SVector<f64, NV>;

/// Index of the bounce DOF of bogie `i` (0 or 1).
pub const fn bogie_dof(i: usize) -> usize {
    3 + 3 * i
}

/// Index of the bounce DOF of wheelset `j` (0..4).
pub const fn wheelset_dof(j: usize) -> usize {
    9 + 2 * j
}

/// Human-readable name of a vehicle DOF (for messages and mode shapes).
pub fn dof_name(i: usize) -> String {
    const R: [&str; 3] = ["bounce", "roll", "pitch"];
    match i {
        0..=2 => format!("body {}", R[i]),
        3..=8 => format!("bogie{} {}", (i - 3) / 3 + 1, R[(i - 3) % 3]),
        9..=16 => format!("wheelset{} {}", (i - 9) / 2 + 1, R[(i - 9) % 2]),
        _ => format!("vehicle dof {i}"),
    }
}

/// One bounce or roll motion of a pair of suspension springs and dampers (at ±b) as the time
/// stepping evaluates it: the relative displacement is `d·q = Σ coef_k·q[idx_k]` (at most
/// three nonzero coordinates), the force `k·d·q + c·d·q̇` acts on the coordinates as
/// `−dᵀ·force`. Built from the same rows as [`VehicleModel::stiffness`] and
/// [`VehicleModel::damping`] (K = Σ k·dᵀd, C = Σ c·dᵀd), so the two cannot disagree; the
/// 17×17 products cost 578 multiply-adds each, the 12 links 12 × 3.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Link {
    /// Coordinates of the nonzero entries of d (unused entries: coefficient 0 at index 0).
    pub idx: [usize; LINK_WIDTH],
    /// The nonzero entries of d.
    pub coef: [f64; LINK_WIDTH],
    /// Stiffness (N/m).
    pub k: f64,
    /// Damping (N·s/m).
    pub c: f64,
}

/// Nonzero coordinates of one suspension link at most: the bounce of a pair joins z and pitch
/// of the upper body with z of the lower, the roll the two rolls.
pub const LINK_WIDTH: usize = 3;

impl Link {
    fn new(d: Row, k: f64, c: f64) -> Self {
        let mut l = Link {
            idx: [0; LINK_WIDTH],
            coef: [0.0; LINK_WIDTH],
            k,
            c,
        };
        let mut n = 0;
        for (i, &v) in d.iter().enumerate() {
            if v != 0.0 {
                assert!(
                    n < LINK_WIDTH,
                    "a suspension link joins at most three coordinates"
                );
                l.idx[n] = i;
                l.coef[n] = v;
                n += 1;
            }
        }
        l
    }
}

/// The assembled linear vehicle model.
#[derive(Debug, Clone)]
pub struct VehicleModel {
    /// Diagonal mass matrix (kg or kg·m²).
    pub mass: [f64; NV],
    /// Stiffness matrix of the suspension (N/m, N·m/rad).
    pub stiffness: VMatrix,
    /// Damping matrix of the suspension (N·s/m, ...).
    pub damping: VMatrix,
    /// The bounce and roll of the suspension's spring–damper pairs (4 primary and 2 secondary
    /// pairs), whose sums are `stiffness` and `damping`.
    pub links: Vec<Link>,
    /// Gravity load on each DOF (N; zero on rotations), positive downwards.
    pub gravity: VVector,
    /// Forward offset of each wheel's contact point from the car centre (m).
    pub wheel_offset_m: [f64; NWHEELS],
    /// Lateral position of each wheel's contact point (m, right positive).
    pub wheel_lateral_m: [f64; NWHEELS],
    /// Forward offset of each bogie pivot from the car centre (m).
    pub bogie_offset_m: [f64; 2],
}

/// Row vector giving the vertical displacement of one point from the 17 coordinates.
type Row = SVector<f64, NV>;

fn body_point(a: f64, b: f64) -> Row {
    let mut r = Row::zeros();
    r[0] = 1.0;
    r[1] = b;
    r[2] = -a;
    r
}

fn bogie_point(i: usize, a: f64, b: f64) -> Row {
    let mut r = Row::zeros();
    let d = bogie_dof(i);
    r[d] = 1.0;
    r[d + 1] = b;
    r[d + 2] = -a;
    r
}

fn wheelset_point(j: usize, b: f64) -> Row {
    let mut r = Row::zeros();
    let d = wheelset_dof(j);
    r[d] = 1.0;
    r[d + 1] = b;
    r
}

impl VehicleModel {
    /// Builds the model from the parameters. Wheel `w` = 2·wheelset + side (0 left, 1 right).
    pub fn new(p: &Params) -> Self {
        let v = &p.vehicle;
        let s = &p.suspension;
        let lk = v.bogie_pivot_half_distance_m;
        let lv = v.wheelset_half_distance_m;
        let g = p.track.rail_half_gauge_m;
        let mut mass = [0.0; NV];
        mass[0] = v.body_mass_kg;
        mass[1] = v.body_roll_inertia_kg_m2;
        mass[2] = v.body_pitch_inertia_kg_m2;
        for i in 0..2 {
            let d = bogie_dof(i);
            mass[d] = v.bogie_mass_kg;
            mass[d + 1] = v.bogie_roll_inertia_kg_m2;
            mass[d + 2] = v.bogie_pitch_inertia_kg_m2;
        }
        for j in 0..4 {
            let d = wheelset_dof(j);
            mass[d] = v.wheelset_mass_kg;
            mass[d + 1] = v.wheelset_roll_inertia_kg_m2;
        }
        let mut gravity = VVector::zeros();
        for (i, m) in mass.iter().enumerate() {
            if matches!(i, 0 | 3 | 6 | 9 | 11 | 13 | 15) {
                gravity[i] = m * GRAVITY;
            }
        }

        let mut k = VMatrix::zeros();
        let mut c = VMatrix::zeros();
        let mut links = Vec::with_capacity(12);
        // One spring and damper at each of the lateral positions ±b: K gets k·dᵀd of both;
        // the links are the pair's bounce and roll, d± = d0 ± d1 with d0 = (d₊ + d₋)/2 and
        // d1 = (d₊ − d₋)/2, k·(d₊ᵀd₊ + d₋ᵀd₋) = 2k·(d0ᵀd0 + d1ᵀd1): half the nonzeros
        // (three and two), exact in floating point (the entries are ±1, ±b and −a).
        let mut add = |row: &dyn Fn(f64) -> Row, b: f64, ks: f64, cs: f64| {
            let (dp, dm) = (row(b), row(-b));
            for d in [dm, dp] {
                let dd = d * d.transpose();
                k += dd * ks;
                c += dd * cs;
            }
            links.push(Link::new((dp + dm) * 0.5, 2.0 * ks, 2.0 * cs));
            links.push(Link::new((dp - dm) * 0.5, 2.0 * ks, 2.0 * cs));
        };
        let bogie_offset_m = [lk, -lk];
        let ls = s.secondary_lateral_half_distance_m;
        let lp = s.primary_lateral_half_distance_m;
        for (i, &ab) in bogie_offset_m.iter().enumerate() {
            add(
                &|b| bogie_point(i, 0.0, b) - body_point(ab, b),
                ls,
                s.secondary_stiffness_n_per_m,
                s.secondary_damping_n_s_per_m,
            );
            for (n, aw) in [lv, -lv].into_iter().enumerate() {
                let j = 2 * i + n;
                add(
                    &|b| wheelset_point(j, b) - bogie_point(i, aw, b),
                    lp,
                    s.primary_stiffness_n_per_m,
                    s.primary_damping_n_s_per_m,
                );
            }
        }
        let mut wheel_offset_m = [0.0; NWHEELS];
        let mut wheel_lateral_m = [0.0; NWHEELS];
        for j in 0..4 {
            let a = bogie_offset_m[j / 2] + if j % 2 == 0 { lv } else { -lv };
            for side in 0..2 {
                wheel_offset_m[2 * j + side] = a;
                wheel_lateral_m[2 * j + side] = if side == 0 { -g } else { g };
            }
        }
        VehicleModel {
            mass,
            stiffness: k,
            damping: c,
            links,
            gravity,
            wheel_offset_m,
            wheel_lateral_m,
            bogie_offset_m,
        }
    }

    /// Row of the kinematic matrix B: displacement of wheel `w`'s contact point (downwards).
    pub fn wheel_row(&self, w: usize) -> Row {
        wheelset_point(w / 2, self.wheel_lateral_m[w])
    }

    /// Vertical displacement of wheel `w` (its centre above the contact point) from the 17
    /// coordinates `q`.
    #[inline]
    pub fn wheel_disp(&self, q: &[f64], w: usize) -> f64 {
        let d = wheelset_dof(w / 2);
        q[d] + self.wheel_lateral_m[w] * q[d + 1]
    }

    /// Writes the car's forces without the contact: `f = F_g − K·q − C·q̇`, link by link
    /// (allocation-free; `q`, `qd` and `f` have at least [`NV`] entries).
    #[inline]
    pub fn suspension_forces(&self, q: &[f64], qd: &[f64], f: &mut [f64]) {
        let (q, qd, f) = (&q[..NV], &qd[..NV], &mut f[..NV]);
        f.copy_from_slice(self.gravity.as_slice());
        for l in &self.links {
            let (mut r, mut rv) = (0.0, 0.0);
            for (&i, &d) in l.idx.iter().zip(&l.coef) {
                r += d * q[i];
                rv += d * qd[i];
            }
            let s = l.k * r + l.c * rv;
            for (&i, &d) in l.idx.iter().zip(&l.coef) {
                f[i] -= d * s;
            }
        }
    }

    /// Total weight of the car (N).
    pub fn weight_n(&self) -> f64 {
        self.gravity.sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stiffness_is_symmetric_with_three_rigid_modes() {
        // Truth (kinematics): a free-floating car has exactly five zero-energy motions: rigid
        // bounce, roll and pitch of the whole vehicle, plus the pitch of each bogie together
        // with its wheelsets about its pivot (the secondary springs sit at the pivot, a = 0).
        // K is symmetric positive semi-definite.
        let m = VehicleModel::new(&Params::default());
        let k = m.stiffness;
        assert!((k - k.transpose()).abs().max() < 1e-6);
        let eig = k.symmetric_eigen();
        let scale = eig.eigenvalues.abs().max();
        let zeros = eig
            .eigenvalues
            .iter()
            .filter(|e| e.abs() < 1e-9 * scale)
            .count();
        assert_eq!(zeros, 5);
        assert!(eig.eigenvalues.iter().all(|e| *e > -1e-9 * scale));
        // Rigid bounce: all z equal, rotations zero.
        let mut q = VVector::zeros();
        for i in [0, 3, 6, 9, 11, 13, 15] {
            q[i] = 1.0;
        }
        assert!((k * q).abs().max() < 1e-6);
    }

    #[test]
    fn the_links_give_the_forces_of_the_assembled_matrices() {
        // Truth: the dense products F_g − K·q − C·q̇ with the 17×17 matrices.
        let m = VehicleModel::new(&Params::default());
        assert_eq!(m.links.len(), 12);
        let q = VVector::from_fn(|i, _| 1e-3 * ((i * 7 % 5) as f64 - 2.0) + 1e-4 * i as f64);
        let qd = VVector::from_fn(|i, _| 0.02 * ((i * 3 % 7) as f64 - 3.0));
        let dense = m.gravity - m.stiffness * q - m.damping * qd;
        let mut f = [0.0; NV];
        m.suspension_forces(q.as_slice(), qd.as_slice(), &mut f);
        for i in 0..NV {
            let scale = m.gravity.amax();
            assert!(
                (f[i] - dense[i]).abs() < 1e-12 * scale,
                "{i}: {} vs {}",
                f[i],
                dense[i]
            );
        }
    }

    #[test]
    fn weight_is_the_sum_of_masses() {
        let p = Params::default();
        let m = VehicleModel::new(&p);
        let expect = (38_000.0 + 2.0 * 2_600.0 + 4.0 * 1_750.0) * GRAVITY;
        assert!((m.weight_n() - expect).abs() < 1e-9 * expect);
        assert_eq!(
            m.wheel_offset_m,
            [9.75, 9.75, 7.25, 7.25, -7.25, -7.25, -9.75, -9.75]
        );
    }
}
