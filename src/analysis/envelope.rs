//! Signals reduced to what a chart of a given width can show: the smallest and the largest
//! value of every pixel column (a min/max envelope), on a linear axis (time histories) or a
//! logarithmic one (spectra), and the sample nearest a time (a cursor's read-out). A 120 s
//! record at 5 kHz (600 000 samples) draws as about 2 points per pixel column, and every peak
//! stays visible: the column that holds it keeps it.

/// The points of `(x, y)` (x ascending) within [x0, x1] (and the one just outside each end,
/// so that the curve reaches the edges), reduced to the minimum and the maximum of each of
/// `columns` equal columns of [x0, x1], in their order along x. Fewer than 2 points per
/// column are returned as they are.
pub fn envelope(x: &[f64], y: &[f64], x0: f64, x1: f64, columns: usize) -> Vec<(f64, f64)> {
    let n = x.len().min(y.len());
    let (x, y) = (&x[..n], &y[..n]);
    let lo = x.partition_point(|&t| t < x0).saturating_sub(1);
    let hi = (x.partition_point(|&t| t <= x1) + 1).min(n);
    if lo >= hi {
        return Vec::new();
    }
    let (x, y) = (&x[lo..hi], &y[lo..hi]);
    let columns = columns.max(1);
    if x.len() <= 2 * columns || x1.partial_cmp(&x0) != Some(std::cmp::Ordering::Greater) {
        return x.iter().copied().zip(y.iter().copied()).collect();
    }
    let width = (x1 - x0) / columns as f64;
    reduce(x.len(), |i| ((x[i] - x0) / width).floor(), |i| (x[i], y[i]))
}

/// Min and max of `y` over each run of samples with the same `column(i)`, in order.
fn reduce(
    n: usize,
    column: impl Fn(usize) -> f64,
    point: impl Fn(usize) -> (f64, f64),
) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < n {
        let col = column(i);
        let (mut jmin, mut jmax) = (i, i);
        let mut j = i;
        while j < n && column(j) == col {
            let v = point(j).1;
            if v < point(jmin).1 {
                jmin = j;
            }
            if v > point(jmax).1 {
                jmax = j;
            }
            j += 1;
        }
        let (a, b) = (jmin.min(jmax), jmin.max(jmax));
        out.push(point(a));
        if b != a {
            out.push(point(b));
        }
        i = j;
    }
    out
}

/// The lines of a spectrum (`f` ascending) with f in [f0, f1], f0 > 0, reduced to the min and
/// the max of each of `columns` columns equal on a logarithmic frequency axis.
pub fn log_envelope(f: &[f64], v: &[f64], f0: f64, f1: f64, columns: usize) -> Vec<(f64, f64)> {
    if !(f0 > 0.0 && f1 > f0) {
        return Vec::new();
    }
    let n = f.len().min(v.len());
    let lo = f[..n].partition_point(|&x| x < f0);
    let hi = f[..n].partition_point(|&x| x <= f1);
    let (f, v) = (&f[lo..hi], &v[lo..hi]);
    let columns = columns.max(1);
    if f.len() <= 2 * columns {
        return f.iter().copied().zip(v.iter().copied()).collect();
    }
    let span = libm::log(f1 / f0);
    let per = columns as f64 / span;
    reduce(
        f.len(),
        |i| (libm::log(f[i] / f0) * per).floor(),
        |i| (f[i], v[i]),
    )
}

/// The index of the sample of `x` (ascending) nearest `t`; `None` for an empty `x`.
pub fn nearest(x: &[f64], t: f64) -> Option<usize> {
    if x.is_empty() {
        return None;
    }
    let i = x.partition_point(|&s| s < t);
    Some(match i {
        0 => 0,
        i if i == x.len() => x.len() - 1,
        i if t - x[i - 1] <= x[i] - t => i - 1,
        i => i,
    })
}

#[cfg(test)]
#[allow(clippy::disallowed_methods)] // decade bounds from std
mod tests {
    use super::*;

    #[test]
    fn the_envelope_keeps_every_column_extreme() {
        // 10 000 samples of a sawtooth with one spike: 100 columns keep the spike and the
        // extremes of every column (truth: computed by brute force per column below).
        let x: Vec<f64> = (0..10_000).map(|i| i as f64 * 1e-3).collect();
        let mut y: Vec<f64> = x.iter().map(|t| (t * 7.0) % 1.0).collect();
        y[4321] = 50.0;
        let e = envelope(&x, &y, 0.0, 10.0, 100);
        assert!(e.len() <= 200 && e.len() >= 100, "{}", e.len());
        assert!(e.contains(&(x[4321], 50.0)));
        assert!(e.windows(2).all(|w| w[0].0 <= w[1].0), "in order along x");
        // Column c holds the samples with ⌊t/0.1⌋ = c (the width of 10 s / 100 columns).
        let col = |t: f64| (t / 0.1).floor() as i64;
        for c in 0..100 {
            let inside: Vec<f64> = x
                .iter()
                .zip(&y)
                .filter(|(t, _)| col(**t) == c)
                .map(|(_, v)| *v)
                .collect();
            let (lo, hi) = inside
                .iter()
                .fold((f64::MAX, f64::MIN), |(l, h), v| (l.min(*v), h.max(*v)));
            let mine: Vec<f64> = e.iter().filter(|p| col(p.0) == c).map(|p| p.1).collect();
            assert!(mine.contains(&lo) && mine.contains(&hi), "column {c}");
        }
        // A short window is returned as it is, with one sample beyond each end.
        let w = envelope(&x, &y, 1.0, 1.01, 100);
        assert_eq!(w.first().unwrap().0, x[999]);
        assert_eq!(w.last().unwrap().0, x[1011]);
        assert!(envelope(&x, &y, 20.0, 30.0, 100).len() <= 1);
    }

    #[test]
    fn the_log_envelope_spans_decades_evenly() {
        let f: Vec<f64> = (0..100_001).map(|k| k as f64 * 0.01).collect();
        let v: Vec<f64> = f.iter().map(|x| 1.0 / (1.0 + x)).collect();
        let e = log_envelope(&f, &v, 0.1, 1000.0, 40);
        // 40 columns, and the last line (f = f1) in a column of its own.
        assert!(e.len() <= 82, "{}", e.len());
        assert!(e.iter().all(|p| p.0 >= 0.1 && p.0 <= 1000.0));
        // Every decade (4 of them, 10 columns each) has points.
        for d in 0..4 {
            let (a, b) = (0.1 * 10f64.powi(d), 0.1 * 10f64.powi(d + 1));
            assert!(e.iter().any(|p| p.0 >= a && p.0 < b), "decade {d}");
        }
        assert!(log_envelope(&f, &v, 0.0, 10.0, 40).is_empty());
    }

    #[test]
    fn nearest_sample() {
        let x = [0.0, 1.0, 2.0, 4.0];
        assert_eq!(nearest(&x, -3.0), Some(0));
        assert_eq!(nearest(&x, 1.4), Some(1));
        assert_eq!(nearest(&x, 1.6), Some(2));
        assert_eq!(nearest(&x, 3.1), Some(3));
        assert_eq!(nearest(&x, 9.0), Some(3));
        assert_eq!(nearest(&[], 1.0), None);
    }
}
