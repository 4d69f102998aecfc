//! Iso-lines of a quantity sampled on a rectangular grid (marching squares with linear
//! interpolation along the cell edges): the boundary where a map's quantity crosses its
//! limit. Any grid in, segments out; cells with a missing value are skipped.

/// A segment of an iso-line, `((x0, y0), (x1, y1))`.
pub type Segment = ((f64, f64), (f64, f64));

/// The segments of the iso-line `z = level` of `z` sampled at `(xs[j], ys[i])` (`z[i][j]`,
/// one row per `ys`, `None` where the value is missing). Each cell of four known corners is
/// cut where its edges cross the level (a corner counts as above when `z ≥ level`), the
/// crossing placed by linear interpolation; a saddle cell (opposite corners above) is
/// resolved by the mean of its corners. Rows shorter than `xs` are read as far as they go.
pub fn contour_segments(
    xs: &[f64],
    ys: &[f64],
    z: &[Vec<Option<f64>>],
    level: f64,
) -> Vec<Segment> {
    let mut out = Vec::new();
    let at = |i: usize, j: usize| z.get(i).and_then(|r| r.get(j)).copied().flatten();
    for i in 0..ys.len().saturating_sub(1) {
        for j in 0..xs.len().saturating_sub(1) {
            let (Some(a), Some(b), Some(c), Some(d)) =
                (at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i + 1, j))
            else {
                continue;
            };
            if ![a, b, c, d].iter().all(|v| v.is_finite()) {
                continue;
            }
            let (x0, x1, y0, y1) = (xs[j], xs[j + 1], ys[i], ys[i + 1]);
            // Corners: a bottom-left, b bottom-right, c top-right, d top-left.
            let cross = |p: (f64, f64), zp: f64, q: (f64, f64), zq: f64| {
                let t = if zq == zp {
                    0.5
                } else {
                    (level - zp) / (zq - zp)
                };
                (p.0 + t * (q.0 - p.0), p.1 + t * (q.1 - p.1))
            };
            let up = |v: f64| v >= level;
            // Edges in order bottom, right, top, left, each with its crossing if any.
            let edges = [
                (up(a) != up(b)).then(|| cross((x0, y0), a, (x1, y0), b)),
                (up(b) != up(c)).then(|| cross((x1, y0), b, (x1, y1), c)),
                (up(c) != up(d)).then(|| cross((x1, y1), c, (x0, y1), d)),
                (up(d) != up(a)).then(|| cross((x0, y1), d, (x0, y0), a)),
            ];
            let crossed: Vec<(f64, f64)> = edges.iter().flatten().copied().collect();
            match crossed.len() {
                2 => out.push((crossed[0], crossed[1])),
                4 => {
                    let [bottom, right, top, left] = edges.map(|e| e.expect("four crossings"));
                    let centre_up = up(0.25 * (a + b + c + d));
                    // With the centre on the side of a and c, b and d are cut off alone.
                    if centre_up == up(a) {
                        out.push((bottom, right));
                        out.push((top, left));
                    } else {
                        out.push((bottom, left));
                        out.push((right, top));
                    }
                }
                _ => {}
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(n: usize, f: impl Fn(f64, f64) -> f64) -> (Vec<f64>, Vec<f64>, Vec<Vec<Option<f64>>>) {
        let xs: Vec<f64> = (0..n).map(|k| k as f64 / (n - 1) as f64).collect();
        let ys = xs.clone();
        let z = ys
            .iter()
            .map(|&y| xs.iter().map(|&x| Some(f(x, y))).collect())
            .collect();
        (xs, ys, z)
    }

    #[test]
    fn a_plane_is_cut_exactly_on_its_level_line() {
        // Truth: linear interpolation is exact for a linear field: every end point lies on
        // x + 2y = 1, and the segments join up from (1, 0) to (0, 0.5).
        let (xs, ys, z) = grid(9, |x, y| x + 2.0 * y);
        let segs = contour_segments(&xs, &ys, &z, 1.0);
        assert!(!segs.is_empty());
        for (p, q) in &segs {
            for (x, y) in [p, q] {
                assert!((x + 2.0 * y - 1.0).abs() < 1e-12, "({x}, {y})");
            }
        }
        let length: f64 = segs
            .iter()
            .map(|(p, q)| libm::hypot(q.0 - p.0, q.1 - p.1))
            .sum();
        assert!((length - libm::sqrt(1.25)).abs() < 1e-12, "{length}");
    }

    #[test]
    fn a_cone_gives_a_circle_and_gaps_are_skipped() {
        // Truth: the level r = 0.4 of the distance from (0.5, 0.5) is a circle of that radius;
        // on a 41-point grid the chords stay within 1e-3 of it.
        let (xs, ys, mut z) = grid(41, |x, y| libm::hypot(x - 0.5, y - 0.5));
        let segs = contour_segments(&xs, &ys, &z, 0.4);
        let r = |(x, y): (f64, f64)| libm::hypot(x - 0.5, y - 0.5);
        assert!(segs
            .iter()
            .all(|&(p, q)| (r(p) - 0.4).abs() < 1e-3 && (r(q) - 0.4).abs() < 1e-3));
        let n = segs.len();
        z[20][36] = None; // a missing value on the circle's right: its four cells go
        assert!(contour_segments(&xs, &ys, &z, 0.4).len() < n);
        assert!(
            contour_segments(&xs, &ys, &z, 5.0).is_empty(),
            "nothing reaches 5"
        );
    }
}
