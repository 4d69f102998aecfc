//! The `fe` track's kernels (docs/MODEL.md, section 3.1): the internal forces of the rails in
//! finite elements on their discrete seats, gathered node by node on two-lane vectors (SSE2
//! natively, simd128 in wasm), the one-bay shift of the moving window and the convected start
//! velocities.

use super::{TrackKind, TrackModel};
use wide::f64x2;

/// `s` as consecutive groups of four (a node's or a sleeper's coordinates); the remainder
/// (none in a track vector) is left out. (`slice::as_chunks` from Rust 1.88 on.)
#[inline(always)]
fn quads(s: &[f64]) -> &[[f64; 4]] {
    // SAFETY: [f64; 4] has the size of four f64 and the alignment of one; the new slice covers
    // the first 4·(len / 4) elements of `s` and borrows it for the same lifetime.
    unsafe { std::slice::from_raw_parts(s.as_ptr().cast::<[f64; 4]>(), s.len() / 4) }
}

/// [`quads`] of a mutable slice.
#[inline(always)]
fn quads_mut(s: &mut [f64]) -> &mut [[f64; 4]] {
    // SAFETY: as in `quads`; the mutable borrow of `s` is moved into the result.
    unsafe { std::slice::from_raw_parts_mut(s.as_mut_ptr().cast::<[f64; 4]>(), s.len() / 4) }
}

/// Lanes 0–1 (`k` = 0) or 2–3 (`k` = 1) of a group of four as one two-lane vector.
#[inline(always)]
fn half(q: &[f64; 4], k: usize) -> f64x2 {
    f64x2::new([q[2 * k], q[2 * k + 1]])
}

/// Writes two two-lane vectors into a group of four.
#[inline(always)]
fn put(o: &mut [f64; 4], lo: f64x2, hi: f64x2) {
    let ([a, b], [c, d]) = (lo.to_array(), hi.to_array());
    *o = [a, b, c, d];
}

impl TrackModel {
    pub(super) fn fe_accelerations(&self, x: &[f64], v: &[f64], scale: &[f64], out: &mut [f64]) {
        let l = self.element_m;
        let c = self.ei / (l * l * l);
        let (k1, k2, k3, k4) = (12.0 * c, 6.0 * l * c, 4.0 * l * l * c, 2.0 * l * l * c);
        let (n, nn) = (self.ndof, self.n_nodes);
        let nr = 4 * nn;
        let (xr, xs) = x[..n].split_at(nr);
        let (vr, vs) = v[..n].split_at(nr);
        let (sr, ss) = scale[..n].split_at(nr);
        let (or, os) = out[..n].split_at_mut(nr);
        // Nodes [w_L, w_R, θ_L, θ_R] and sleepers [z_s, φ_s, z_bL, z_bR] as arrays of four.
        let (xr, vr, sr) = (quads(xr), quads(vr), quads(sr));
        let (xs, vs, ss) = (quads(xs), quads(vs), quads(ss));
        let (or, os) = (quads_mut(or), quads_mut(os));
        // Rail bending, gathered node by node from the two elements at the node (the element
        // stiffness of docs/MODEL.md, section 3.1, summed at the shared node): with w⁻, θ⁻
        // and w⁺, θ⁺ the neighbours,
        //   F_w = k1·(w⁻ + w⁺) − 2k1·w + k2·(θ⁻ − θ⁺)
        //   F_θ = −k4·(θ⁻ + θ⁺) − 2k3·θ − k2·(w⁻ − w⁺),
        // with the left and right rail in the two lanes of one vector for w and of another for
        // θ. Every node is written once: no scatter, no branch, no shuffle, two lanes per
        // instruction (SSE2 natively, simd128 in wasm).
        let (k1v, m2k1) = (f64x2::splat(k1), f64x2::splat(-2.0 * k1));
        let (k2v, mk2) = (f64x2::splat(k2), f64x2::splat(-k2));
        let (mk4, m2k3) = (f64x2::splat(-k4), f64x2::splat(-2.0 * k3));
        let bend = |p: &[f64; 4], q: &[f64; 4], n: &[f64; 4], sc: &[f64; 4], o: &mut [f64; 4]| {
            let (wp, tp) = (half(p, 0), half(p, 1));
            let (w, t) = (half(q, 0), half(q, 1));
            let (wn, tn) = (half(n, 0), half(n, 1));
            let f_w = k1v * (wp + wn) + m2k1 * w + k2v * (tp - tn);
            let f_t = mk4 * (tp + tn) + m2k3 * t + mk2 * (wp - wn);
            put(o, half(sc, 0) * f_w, half(sc, 1) * f_t);
        };
        // Two nodes per pass (the same operations per node; fewer loop tests and, in wasm,
        // fewer interrupt checks), then the odd one left.
        let inner = nn - 2;
        let (o2, o1) = or[1..nn - 1].split_at_mut(inner - inner % 2);
        let (s2, s1) = sr[1..nn - 1].split_at(inner - inner % 2);
        for ((q, o), sc) in xr[..nn]
            .windows(4)
            .step_by(2)
            .zip(o2.chunks_exact_mut(2))
            .zip(s2.chunks_exact(2))
        {
            let (oa, ob) = o.split_at_mut(1);
            bend(&q[0], &q[1], &q[2], &sc[0], &mut oa[0]);
            bend(&q[1], &q[2], &q[3], &sc[1], &mut ob[0]);
        }
        if let ([o], [sc]) = (o1, s1) {
            bend(&xr[nn - 3], &xr[nn - 2], &xr[nn - 1], sc, o);
        }
        // The free ends over the first and last sleeper: one element each.
        for r in [0, 1] {
            let (q, qn) = (&xr[0], &xr[1]);
            let (w, t, wn, tn) = (q[r], q[r + 2], qn[r], qn[r + 2]);
            or[0][r] = sr[0][r] * (-k1 * (w - wn) - k2 * (t + tn));
            or[0][r + 2] = sr[0][r + 2] * (-k2 * (w - wn) - k3 * t - k4 * tn);
            let (qp, q) = (&xr[nn - 2], &xr[nn - 1]);
            let (wp, tp, w, t) = (qp[r], qp[r + 2], q[r], q[r + 2]);
            or[nn - 1][r] = sr[nn - 1][r] * (k1 * (wp - w) + k2 * (tp + t));
            or[nn - 1][r + 2] = sr[nn - 1][r + 2] * (-k2 * (wp - w) - k4 * tp - k3 * t);
        }
        // Pads, sleepers, ballast, sub-ballast: sleeper s under rail node s·n_el, its seats at
        // y = ∓g, the left and right seat in the two lanes (as the rails' w).
        let g = self.half_gauge_m;
        let side = f64x2::new([-g, g]);
        let (kp, cp, kb, cb) = (
            f64x2::splat(self.kpad),
            f64x2::splat(self.cpad),
            f64x2::splat(self.kbal),
            f64x2::splat(self.cbal),
        );
        let (k0, c0) = (f64x2::splat(self.ksub), f64x2::splat(self.csub));
        let every = self.n_el;
        for (s, (((xq, vq), sq), oq)) in xs.iter().zip(vs).zip(ss).zip(os).enumerate() {
            let node = s * every;
            let (xn, vn, sn) = (&xr[node], &vr[node], &sr[node]);
            let seat = f64x2::splat(xq[0]) + side * f64x2::splat(xq[1]);
            let vseat = f64x2::splat(vq[0]) + side * f64x2::splat(vq[1]);
            let (zb, vzb) = (half(xq, 1), half(vq, 1));
            let fp = kp * (half(xn, 0) - seat) + cp * (half(vn, 0) - vseat);
            let fb = kb * (seat - zb) + cb * (vseat - vzb);
            let [dl, dr] = (fp - fb).to_array();
            let fz = half(sq, 1) * (fb - k0 * zb - c0 * vzb);
            let [fzl, fzr] = fz.to_array();
            *oq = [sq[0] * (dl + dr), sq[1] * (g * (dr - dl)), fzl, fzr];
            let o = &mut or[node];
            let [ol, orr] = (half(o, 0) - half(sn, 0) * fp).to_array();
            o[0] = ol;
            o[1] = orr;
        }
    }

    /// Moves the `fe` window one bay forward: drops the rearmost bay of every block, appends
    /// an undisturbed bay ahead. `buf` is any per-coordinate state vector.
    pub fn shift_bay(&self, buf: &mut [f64]) {
        if self.kind != TrackKind::Fe {
            return;
        }
        let rail = 4 * self.n_nodes;
        let d = 4 * self.n_el;
        buf.copy_within(d..rail, 0);
        buf[rail - d..rail].fill(0.0);
        let sl = &mut buf[rail..];
        sl.copy_within(4.., 0);
        let n = sl.len();
        sl[n - 4..].fill(0.0);
    }

    /// Velocities of the static deflection shape convected at `speed` (m/s): for a load moving
    /// steadily in +x, u(x − V·t) gives u̇ = −V·∂u/∂x. Starting a run from these velocities
    /// instead of rest removes most of the start-up transient of the `fe` track.
    pub fn convected_velocity(&self, x: &[f64], speed: f64, v: &mut [f64]) {
        if self.kind != TrackKind::Fe {
            return;
        }
        let nn = self.n_nodes;
        let l = self.element_m;
        let d = |a: f64, b: f64, h: f64| (b - a) / h;
        for i in 0..nn {
            let (lo, hi) = (i.saturating_sub(1), (i + 1).min(nn - 1));
            let h = (hi - lo) as f64 * l;
            for r in [0, 1] {
                // The rotation DOF is ∂w/∂x itself.
                v[4 * i + r] = -speed * x[4 * i + r + 2];
                v[4 * i + r + 2] = -speed * d(x[4 * lo + r + 2], x[4 * hi + r + 2], h);
            }
        }
        let ns = self.n_sleepers;
        let base = 4 * nn;
        for s in 0..ns {
            let (lo, hi) = (s.saturating_sub(1), (s + 1).min(ns - 1));
            let h = (hi - lo) as f64 * self.spacing_m;
            for k in 0..4 {
                v[base + 4 * s + k] = -speed * d(x[base + 4 * lo + k], x[base + 4 * hi + k], h);
            }
        }
    }
}
