//! The frequency weightings of EN 12299 / ISO 2631 (Wb, Wc, Wd and ISO's Wb): the transfer
//! functions of ISO 8041 / ISO 2631-4 and their application to a sampled signal in the
//! frequency domain. Conventions are in `docs/ANALYSIS.md`.

use std::cell::RefCell;
use std::f64::consts::PI;
use std::str::FromStr;
use std::sync::Arc;

use realfft::num_complex::Complex;
use realfft::{ComplexToReal, RealFftPlanner, RealToComplex};
use serde::{Deserialize, Serialize};

use super::error::{check_positive, check_values, AnalysisError};

/// A frequency weighting of EN 12299 / ISO 2631.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Weighting {
    /// Vertical comfort, EN 12299 (Q4 = 0.63, Q5 = Q6 = 0.8): the one railvib's comfort
    /// values use.
    Wb,
    /// Vertical comfort as ISO 2631-4:2001 / ISO 8041:2005 define it (Q4 = 0.55, Q5 = 0.9,
    /// Q6 = 0.95), for comparison.
    WbIso,
    /// Seat back, longitudinal (ISO 2631-1).
    Wc,
    /// Horizontal comfort (EN 12299, ISO 2631-1).
    Wd,
}

impl FromStr for Weighting {
    type Err = AnalysisError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "wb" => Ok(Weighting::Wb),
            "wb-iso" | "wbiso" => Ok(Weighting::WbIso),
            "wc" => Ok(Weighting::Wc),
            "wd" => Ok(Weighting::Wd),
            _ => Err(AnalysisError::UnknownName {
                what: "weighting",
                given: s.to_string(),
                expected: "Wb, Wb-iso, Wc, Wd",
            }),
        }
    }
}

/// Parameters of H = Hh·Hl·Ht·Hs (ISO 8041:2005 Table 3 notation): frequencies in Hz.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct WeightingParams {
    /// High-pass band limit f1 (Q1 = 1/√2).
    pub f1: f64,
    /// Low-pass band limit f2 (Q2 = 1/√2).
    pub f2: f64,
    /// Acceleration–velocity transition numerator corner f3.
    pub f3: f64,
    /// Acceleration–velocity transition denominator corner f4.
    pub f4: f64,
    /// Quality factor Q4 of the transition.
    pub q4: f64,
    /// Upward step (f5, Q5, f6, Q6), if any.
    pub step: Option<(f64, f64, f64, f64)>,
    /// Gain K (applied with the monic upward step of ISO 8041).
    pub k: f64,
}

impl Weighting {
    /// The parameters: Wb of EN 12299 (as the EN 12299 implementations comfpy and pyridy
    /// give it: K = 0.4 on the step normalised to 1 at DC, i.e. 1.024 on the monic step
    /// here); ISO 8041:2005 Table 3 for the ISO Wb, Wc and Wd (docs/REFERENCES.md).
    pub fn params(self) -> WeightingParams {
        match self {
            Weighting::Wb => WeightingParams {
                f1: 0.4,
                f2: 100.0,
                f3: 16.0,
                f4: 16.0,
                q4: 0.63,
                step: Some((2.5, 0.8, 4.0, 0.8)),
                k: 1.024,
            },
            Weighting::WbIso => WeightingParams {
                f1: 0.4,
                f2: 100.0,
                f3: 16.0,
                f4: 16.0,
                q4: 0.55,
                step: Some((2.5, 0.9, 4.0, 0.95)),
                k: 1.024,
            },
            Weighting::Wc => WeightingParams {
                f1: 0.4,
                f2: 100.0,
                f3: 8.0,
                f4: 8.0,
                q4: 0.63,
                step: None,
                k: 1.0,
            },
            Weighting::Wd => WeightingParams {
                f1: 0.4,
                f2: 100.0,
                f3: 2.0,
                f4: 2.0,
                q4: 0.63,
                step: None,
                k: 1.0,
            },
        }
    }

    /// Complex transfer function H(j2πf):
    /// Hh = s²/(s² + ω1 s/Q1 + ω1²), Hl = ω2²/(s² + ω2 s/Q2 + ω2²),
    /// Ht = (1 + s/ω3)/(1 + s/(Q4 ω4) + s²/ω4²), Hs = (s² + ω5 s/Q5 + ω5²)/(s² + ω6 s/Q6 + ω6²),
    /// H = K·Hh·Hl·Ht·Hs.
    pub fn response(self, f_hz: f64) -> Complex<f64> {
        let p = self.params();
        let w = |f: f64| 2.0 * PI * f;
        let s = Complex::new(0.0, w(f_hz));
        let quad = |wn: f64, q: f64| s * s + s * (wn / q) + wn * wn;
        let q1 = std::f64::consts::FRAC_1_SQRT_2;
        let hh = s * s / quad(w(p.f1), q1);
        let hl = w(p.f2) * w(p.f2) / quad(w(p.f2), q1);
        let ht = (s / w(p.f3) + 1.0) * (w(p.f4) * w(p.f4)) / quad(w(p.f4), p.q4);
        let hs = match p.step {
            Some((f5, q5, f6, q6)) => quad(w(f5), q5) / quad(w(f6), q6),
            None => Complex::new(1.0, 0.0),
        };
        hh * hl * ht * hs * p.k
    }

    /// |H(j2πf)|.
    pub fn magnitude(self, f_hz: f64) -> f64 {
        let h = self.response(f_hz);
        libm::hypot(h.re, h.im)
    }
}

/// Applies a weighting to a signal sampled at `fs_hz`, in the frequency domain: mean removed,
/// zero-padded to at least 2N (so the filter acts as a causal filter started at rest, without
/// wrap-around; [`padded_length`]), multiplied by H(f) line by line, transformed back and cut
/// to N samples.
pub fn apply_weighting(
    values: &[f64],
    fs_hz: f64,
    weighting: Weighting,
) -> Result<Vec<f64>, AnalysisError> {
    check_values("values", values)?;
    check_positive("fs_hz", fs_hz)?;
    let n = values.len();
    let m = padded_length(n);
    let (r2c, c2r) = plans(m);
    let mean = values.iter().sum::<f64>() / n as f64;
    let mut buf = r2c.make_input_vec();
    for (b, v) in buf.iter_mut().zip(values) {
        *b = v - mean;
    }
    let mut spec = r2c.make_output_vec();
    r2c.process(&mut buf, &mut spec)?;
    let last = spec.len() - 1;
    for (k, x) in spec.iter_mut().enumerate() {
        *x *= Weighting::response(weighting, k as f64 * fs_hz / m as f64) / m as f64;
        if k == 0 || k == last {
            x.im = 0.0; // DC and Nyquist lines of a real signal are real
        }
    }
    c2r.process(&mut spec, &mut buf)?;
    buf.truncate(n);
    Ok(buf)
}

/// The transform length for `n` samples: the smallest even number ≥ 2n with no prime factor
/// above 5. A run's signal has 5·10⁴·T + 1 samples, and 2n then has a large prime factor
/// (10 s: 100 002 = 2·3·7·2381), whose transform needs Rader's algorithm, several times slower
/// than radix 2/3/5 passes; the longer padding only moves the periodic repetition of the
/// filter's impulse response further out (beyond N samples of lag, where it has decayed).
pub fn padded_length(n: usize) -> usize {
    let smooth = |m: usize| {
        let mut r = m;
        for p in [2, 3, 5] {
            while r % p == 0 {
                r /= p;
            }
        }
        r == 1
    };
    (2 * n.max(1)..)
        .step_by(2)
        .find(|&m| smooth(m))
        .expect("5-smooth numbers are unbounded")
}

/// The forward and inverse real FFT of length `m`.
type Plans = (Arc<dyn RealToComplex<f64>>, Arc<dyn ComplexToReal<f64>>);

thread_local! {
    /// The plans of the last length this thread transformed: a run's report weights several
    /// body channels, each several times, and a sweep's runs on one thread share one duration,
    /// all at one length, so the plan (its twiddle factors: a third of the instructions of the
    /// reference case's report) is made once instead of at every call. One length only, so
    /// that a long-lived worker keeps no plans of former runs. A plan does not depend on who
    /// made it: the numbers are the same.
    static LAST_PLANS: RefCell<Option<(usize, Plans)>> = const { RefCell::new(None) };
}

/// The plans of length `m`, from this thread's last ones if they have that length.
fn plans(m: usize) -> Plans {
    LAST_PLANS.with(|last| {
        let mut last = last.borrow_mut();
        match &*last {
            Some((len, p)) if *len == m => p.clone(),
            _ => {
                let mut planner = RealFftPlanner::<f64>::new();
                let p = (planner.plan_fft_forward(m), planner.plan_fft_inverse(m));
                *last = Some((m, p.clone()));
                p
            }
        }
    })
}

#[cfg(test)]
#[allow(clippy::disallowed_methods)] // test signals from std
mod tests {
    use super::*;

    /// The published parameters (f1, f2, f3, f4, Q4, the step (f5, Q5, f6, Q6), K on the
    /// monic step), typed here from their sources rather than read from
    /// [`Weighting::params`]: EN 12299 (as comfpy `filters.py` and pyridy
    /// `ComfortProcessor.Wb` write it) for Wb, with K = 0.4 on the step normalised to 1 at DC,
    /// i.e. 0.4·(f6/f5)² on the monic step; ISO 8041:2005 Table 3 for the ISO Wb, Wc and Wd.
    #[allow(clippy::type_complexity)]
    fn published(wt: Weighting) -> (f64, f64, f64, f64, f64, Option<(f64, f64, f64, f64)>, f64) {
        let monic = |k_dc: f64, f5: f64, f6: f64| k_dc * (f6 / f5) * (f6 / f5);
        match wt {
            Weighting::Wb => (
                0.4,
                100.0,
                16.0,
                16.0,
                0.63,
                Some((2.5, 0.8, 4.0, 0.8)),
                monic(0.4, 2.5, 4.0),
            ),
            Weighting::WbIso => (
                0.4,
                100.0,
                16.0,
                16.0,
                0.55,
                Some((2.5, 0.9, 4.0, 0.95)),
                monic(0.4, 2.5, 4.0),
            ),
            Weighting::Wc => (0.4, 100.0, 8.0, 8.0, 0.63, None, 1.0),
            Weighting::Wd => (0.4, 100.0, 2.0, 2.0, 0.63, None, 1.0),
        }
    }

    /// |H| in real arithmetic from the standard formulas and the published parameters,
    /// written as magnitudes of second-order sections in f (an independent evaluation of
    /// ISO 8041's transfer functions).
    fn magnitude_independent(wt: Weighting, f: f64) -> f64 {
        let (f1, f2, f3, f4, q4, step, k) = published(wt);
        let sec = |fn_: f64, q: f64| ((fn_ * fn_ - f * f).powi(2) + (f * fn_ / q).powi(2)).sqrt();
        let q1 = 0.5f64.sqrt();
        let hh = f * f / sec(f1, q1);
        let hl = f2 * f2 / sec(f2, q1);
        let ht = (1.0 + (f / f3).powi(2)).sqrt() * f4 * f4 / sec(f4, q4);
        let hs = step.map_or(1.0, |(f5, q5, f6, q6)| sec(f5, q5) / sec(f6, q6));
        k * hh * hl * ht * hs
    }

    // Truth: ISO 8041 transfer functions evaluated independently (real arithmetic) at
    // 0.5–80 Hz.
    #[test]
    fn magnitudes_match_the_transfer_functions() {
        for wt in [
            Weighting::Wb,
            Weighting::WbIso,
            Weighting::Wc,
            Weighting::Wd,
        ] {
            for f in [0.5, 1.0, 2.0, 4.0, 6.3, 8.0, 16.0, 31.5, 80.0] {
                let (a, b) = (wt.magnitude(f), magnitude_independent(wt, f));
                assert!((a / b - 1.0).abs() < 1e-12, "{wt:?} {f} Hz: {a} vs {b}");
            }
        }
    }

    // Truth: published values at the reference frequency 100 rad/s (15.915 Hz) per ISO 8041
    // (ZETLAB's table of the weightings: Wb 0.8126, Wc 0.5145, Wd 0.1261) and ISO 2631-1
    // Table 3 factors for Wd (0.5 Hz 0.853, 1 Hz 1.011, 2 Hz 0.890, 4 Hz 0.512, 8 Hz 0.253).
    #[test]
    fn magnitudes_match_published_values() {
        let f_ref = 100.0 / (2.0 * PI);
        for (wt, v) in [
            (Weighting::WbIso, 0.8126),
            (Weighting::Wc, 0.5145),
            (Weighting::Wd, 0.1261),
        ] {
            assert!(
                (wt.magnitude(f_ref) - v).abs() < 6e-5,
                "{wt:?}: {}",
                wt.magnitude(f_ref)
            );
        }
        for (f, v) in [
            (0.5, 0.853),
            (1.0, 1.011),
            (2.0, 0.890),
            (4.0, 0.512),
            (8.0, 0.253),
        ] {
            let m = Weighting::Wd.magnitude(f);
            assert!((m - v).abs() < 6e-4, "Wd {f} Hz: {m}");
        }
        // Both Wb: the plateau of the vertical weighting lies in 4–8 Hz, within 0.95–1.1, and
        // the step makes it 0.4 at low frequency (K·(f5/f6)² = 1.024·0.390625 = 0.4).
        for wt in [Weighting::Wb, Weighting::WbIso] {
            for f in [5.0, 6.3, 8.0] {
                let m = wt.magnitude(f);
                assert!((0.95..1.1).contains(&m), "{wt:?} {f} Hz: {m}");
            }
            assert!((wt.magnitude(1.5) - 0.4).abs() < 0.03);
            assert_eq!(wt.magnitude(0.0), 0.0);
        }
    }

    /// EN 12299's Wb in the form the EN 12299 implementations write it (comfpy
    /// `filters.py` `Wb`, pyridy `ComfortProcessor.Wb`): numerator and denominator
    /// polynomials in s, the step normalised to 1 at DC with K = 0.4 on its numerator,
    /// multiplied out and evaluated as complex polynomials.
    fn en12299_wb_polynomial_form(f: f64) -> f64 {
        let w = |f: f64| 2.0 * PI * f;
        let (w1, w2, w3, w4, w5, w6) = (w(0.4), w(100.0), w(16.0), w(16.0), w(2.5), w(4.0));
        let (q1, q2, q3, q4, k) = (0.5f64.sqrt(), 0.63, 0.8, 0.8, 0.4);
        let poly = |c: [f64; 3], s: Complex<f64>| c[0] * s * s + c[1] * s + c[2];
        let s = Complex::new(0.0, w(f));
        let num = poly([0.0, 0.0, w2 * w2], s)
            * poly([1.0, 0.0, 0.0], s)
            * poly([0.0, w4 * w4 / w3, w4 * w4], s)
            * poly([k / (w5 * w5), k / (q3 * w5), k], s);
        let den = poly([1.0, w2 / q1, w2 * w2], s)
            * poly([1.0, w1 / q1, w1 * w1], s)
            * poly([1.0, w4 / q2, w4 * w4], s)
            * poly([1.0 / (w6 * w6), 1.0 / (q4 * w6), 1.0], s);
        (num / den).norm()
    }

    // Truth: EN 12299's Wb as its implementations write it (above), and the size of its
    // difference from the ISO 8041 Wb (13 % more at 16 Hz, 8 % less at 4 Hz).
    #[test]
    fn en12299_wb_matches_its_polynomial_form() {
        for f in [0.5, 1.0, 2.0, 4.0, 6.3, 8.0, 16.0, 31.5, 80.0] {
            let (a, b) = (Weighting::Wb.magnitude(f), en12299_wb_polynomial_form(f));
            assert!((a / b - 1.0).abs() < 1e-9, "{f} Hz: {a} vs {b}");
        }
        let ratio = |f: f64| Weighting::Wb.magnitude(f) / Weighting::WbIso.magnitude(f);
        assert!((ratio(16.0) - 1.13).abs() < 0.01, "{}", ratio(16.0));
        assert!((ratio(4.0) - 0.924).abs() < 0.01, "{}", ratio(4.0));
    }

    /// The weighting of `x` by real FFTs of length `m` planned afresh, written out as
    /// [`apply_weighting`]'s definition: the independent reference of the tests below.
    fn weighted_fresh(x: &[f64], fs: f64, wt: Weighting, m: usize) -> Vec<f64> {
        let n = x.len();
        let mut planner = RealFftPlanner::<f64>::new();
        let (r2c, c2r) = (planner.plan_fft_forward(m), planner.plan_fft_inverse(m));
        let mean = x.iter().sum::<f64>() / n as f64;
        let mut buf = r2c.make_input_vec();
        for (b, v) in buf.iter_mut().zip(x) {
            *b = v - mean;
        }
        let mut spec = r2c.make_output_vec();
        r2c.process(&mut buf, &mut spec).unwrap();
        let last = spec.len() - 1;
        for (k, s) in spec.iter_mut().enumerate() {
            *s *= wt.response(k as f64 * fs / m as f64) / m as f64;
            if k == 0 || k == last {
                s.im = 0.0;
            }
        }
        c2r.process(&mut spec, &mut buf).unwrap();
        buf.truncate(n);
        buf
    }

    /// The plans kept from the last call change no number: a weighting after one of another
    /// length (the plans replaced) and a repeated one (the plans reused) give the bits of the
    /// same weighting computed with plans made afresh, in-line here.
    #[test]
    fn kept_plans_give_the_same_bits_as_fresh_ones() {
        let signal = |n: usize| -> Vec<f64> {
            (0..n)
                .map(|i| (0.37 * i as f64).sin() + 0.1 * (2.9 * i as f64).cos())
                .collect()
        };
        let fresh =
            |x: &[f64], fs: f64| weighted_fresh(x, fs, Weighting::Wb, padded_length(x.len()));
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        let (a, b) = (signal(3000), signal(1234));
        for x in [&a, &a, &b, &a, &b, &b] {
            let y = apply_weighting(x, 200.0, Weighting::Wb).unwrap();
            assert_eq!(bits(&y), bits(&fresh(x, 200.0)));
        }
    }

    /// Truth: the definition — the least even number ≥ 2n whose only prime factors are 2, 3
    /// and 5 — by brute force.
    #[test]
    fn padded_length_is_the_least_even_5_smooth_length() {
        let smooth = |mut m: usize| {
            for p in [2, 3, 5] {
                while m % p == 0 {
                    m /= p;
                }
            }
            m == 1
        };
        for n in 1..3000 {
            let m = padded_length(n);
            assert!(m >= 2 * n && m % 2 == 0 && smooth(m), "{n}: {m}");
            assert!(
                (2 * n..m).step_by(2).all(|k| !smooth(k)),
                "{n}: {m} not the least"
            );
        }
        // A 10 s run at 5 kHz: 50 001 samples, 2n = 100 002 = 2·3·7·2381.
        assert_eq!(padded_length(50_001), 101_250);
    }

    /// Truth: the weighting is a causal filter started at rest; padding to 2N or to the longer
    /// smooth length differs only by the filter's impulse response beyond N samples of lag
    /// (where Wb and Wd have decayed), so the two agree to far below any reported digit.
    #[test]
    fn smooth_padding_gives_the_filter_of_padding_to_2n() {
        let fs = 5000.0;
        let n = 50_001;
        let x: Vec<f64> = (0..n)
            .map(|i| {
                let t = i as f64 / fs;
                (2.0 * PI * 1.1 * t).sin()
                    + 0.3 * (2.0 * PI * 7.3 * t).sin()
                    + 0.05 * (37.0 * t).cos()
            })
            .collect();
        for wt in [Weighting::Wb, Weighting::Wd] {
            let buf = weighted_fresh(&x, fs, wt, 2 * n);
            let y = apply_weighting(&x, fs, wt).unwrap();
            let rms = (buf.iter().map(|v| v * v).sum::<f64>() / n as f64).sqrt();
            let worst = y
                .iter()
                .zip(&buf)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            println!(
                "{wt:?}: largest difference {:.3e} of an rms {rms:.3e}",
                worst
            );
            assert!(
                worst < 1e-6 * rms,
                "{wt:?}: {worst} against an rms of {rms}"
            );
        }
    }
}
