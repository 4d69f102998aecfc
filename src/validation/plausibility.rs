//! Plausibility bounds of a parameter set: what no car or track can be, refused although
//! every field is inside its own range, each with the fields that cause it and its bound
//! (docs/MODEL.md, section 5, gives the sources and derivations).
//!
//! - The suspension's static deflection, exact for the symmetric linear car (each spring
//!   carries an equal share): primary δ_p = (M_body + 2·M_bogie)·g/(8·K_p), secondary
//!   δ_s = M_body·g/(4·K_s). Refused above [`PRIMARY_DEFLECTION_MAX_M`] (the wheel radius)
//!   and [`SECONDARY_DEFLECTION_MAX_M`].
//! - A measured rail profile higher than [`PROFILE_MAX_M`] (times `irregularity.scale`).
//!
//! The warnings of the band between what is usual and what is impossible are
//! [`crate::model::warnings`]'s.

use crate::model::vehicle::GRAVITY;
use crate::params::spec::number_text;
use crate::params::{IrregularityKind, Params, Violation};

/// Largest static deflection of the secondary suspension (m): a linear spring deflected δ by
/// its static load has the bounce frequency f = √(g/δ)/2π of that load, so δ_s above 0.994 m
/// puts the body's bounce on its secondary springs below 0.5 Hz, inside the band of ISO
/// 2631-1 (1997, Annex D) where vertical oscillation causes motion sickness (0.1–0.5 Hz):
/// no passenger car body is sprung there (their bounce is about 1 Hz).
pub const SECONDARY_DEFLECTION_MAX_M: f64 = 1.0;

/// Largest static deflection of the primary suspension, as a fraction of the wheel radius R:
/// a primary spring stands on an axle box, at the wheel centre's height, under the side
/// member of the bogie frame, which runs between the wheels below their tops: the spring's
/// whole length is less than R, and a spring cannot be compressed by more than its length.
/// A geometric bound, not a standard's figure (a passenger bogie's primary deflects some tens
/// of millimetres: Table 1's 48 mm).
pub const PRIMARY_DEFLECTION_MAX_RADII: f64 = 1.0;

/// [`PRIMARY_DEFLECTION_MAX_RADII`] with Table 1's wheel (m), for the documentation.
pub const PRIMARY_DEFLECTION_MAX_M: f64 = 0.4505;

/// Largest |deviation| of a measured rail profile (m), after `irregularity.scale`: track
/// geometry standards (EN 13848-5) set the limits of the longitudinal level in tens of
/// millimetres; a profile ten centimetres high is not an irregularity of a track in service
/// but a level with its gradient or a wrong unit (mm read as m), and the model's contact
/// point under the wheel centre, its straight run and its blow-up bound of 1 m do not hold
/// for it.
pub const PROFILE_MAX_M: f64 = 0.1;

/// The static deflection of the primary and secondary suspension (m)
/// ([`crate::model::vehicle::static_suspension_deflection_m`]).
pub fn static_deflections_m(p: &Params) -> (f64, f64) {
    crate::model::vehicle::static_suspension_deflection_m(p)
}

/// The suspension's static deflections against their bounds.
pub fn statics(p: &Params, out: &mut Vec<Violation>) {
    let v = &p.vehicle;
    let s = &p.suspension;
    let finite = [
        v.body_mass_kg,
        v.bogie_mass_kg,
        v.wheel_radius_m,
        s.primary_stiffness_n_per_m,
        s.secondary_stiffness_n_per_m,
    ]
    .iter()
    .all(|x| x.is_finite() && *x > 0.0);
    if !finite {
        return; // The range checks report these.
    }
    let (primary, secondary) = static_deflections_m(p);
    let primary_max = PRIMARY_DEFLECTION_MAX_RADII * v.wheel_radius_m;
    if primary > primary_max {
        let need = (v.body_mass_kg + 2.0 * v.bogie_mass_kg) * GRAVITY / (8.0 * primary_max);
        out.push(Violation {
            suggestion: Some(round_up(need)),
            path: "suspension.primary_stiffness_n_per_m".into(),
            value: number_text(s.primary_stiffness_n_per_m),
            constraint: format!(
                "with vehicle.body_mass_kg = {} kg and vehicle.bogie_mass_kg = {} kg the primary \
                 springs deflect {:.3} m under the car's weight ((M_body + 2·M_bogie)·g/(8·K_p)), \
                 more than the wheel radius vehicle.wheel_radius_m = {} m, the height a primary \
                 spring has between its axle box and the bogie frame (a spring cannot be \
                 compressed by more than its length); a stiffness of at least {} N/m (or lighter \
                 masses) keeps it below (a passenger bogie's primary deflects some tens of \
                 millimetres)",
                number_text(v.body_mass_kg),
                number_text(v.bogie_mass_kg),
                primary,
                number_text(v.wheel_radius_m),
                number_text(round_up(need)),
            ),
        });
    }
    if secondary > SECONDARY_DEFLECTION_MAX_M {
        let need = v.body_mass_kg * GRAVITY / (4.0 * SECONDARY_DEFLECTION_MAX_M);
        out.push(Violation {
            suggestion: Some(round_up(need)),
            path: "suspension.secondary_stiffness_n_per_m".into(),
            value: number_text(s.secondary_stiffness_n_per_m),
            constraint: format!(
                "with vehicle.body_mass_kg = {} kg the secondary springs deflect {:.3} m under \
                 the body (M_body·g/(4·K_s)), more than {SECONDARY_DEFLECTION_MAX_M} m: the body \
                 would bounce on them at {:.2} Hz, below 0.5 Hz, in the motion-sickness band of \
                 ISO 2631-1 (0.1–0.5 Hz) where no passenger car is sprung; a stiffness of at \
                 least {} N/m (or a lighter body) keeps it above",
                number_text(v.body_mass_kg),
                secondary,
                bounce_hz(secondary),
                number_text(round_up(need)),
            ),
        });
    }
}

/// The bounce frequency (Hz) of a load on a linear spring that it deflects by `delta_m`.
pub fn bounce_hz(delta_m: f64) -> f64 {
    libm::sqrt(GRAVITY / delta_m) / (2.0 * std::f64::consts::PI)
}

/// `x` rounded up to three significant digits (a value to type).
fn round_up(x: f64) -> f64 {
    if !(x.is_finite() && x > 0.0) {
        return x;
    }
    let scale = libm::pow(10.0, libm::floor(libm::log10(x)) - 2.0);
    let r = libm::ceil(x / scale) * scale;
    format!("{r:.3e}").parse().unwrap_or(r)
}

/// A measured profile against [`PROFILE_MAX_M`].
pub fn profile(p: &Params, out: &mut Vec<Violation>) {
    let i = &p.irregularity;
    if i.kind != IrregularityKind::Measured || !(i.scale.is_finite() && i.scale >= 0.0) {
        return;
    }
    let Some(m) = &i.measured else { return };
    let peak = m.max_abs_m() * i.scale;
    if peak.is_finite() && peak > PROFILE_MAX_M {
        let scaled = if i.scale == 1.0 {
            String::new()
        } else {
            format!(
                " ({} m in the file times irregularity.scale = {})",
                number_text(m.max_abs_m()),
                number_text(i.scale)
            )
        };
        out.push(Violation {
            suggestion: None,
            path: if i.scale > 1.0 && m.max_abs_m() <= PROFILE_MAX_M {
                "irregularity.scale".into()
            } else {
                "irregularity.measured".into()
            },
            value: if i.scale > 1.0 && m.max_abs_m() <= PROFILE_MAX_M {
                number_text(i.scale)
            } else {
                format!("{} rows", m.x_m.len())
            },
            constraint: format!(
                "the rail profile reaches {:.3} m{scaled}, more than {PROFILE_MAX_M} m: an \
                 irregularity of a track in service is some millimetres to a few centimetres \
                 (EN 13848-5 limits the longitudinal level in tens of millimetres); a profile this \
                 high is a level with its gradient or in the wrong unit (give metres, detrended), \
                 and the model's contact under the wheel centre does not hold for it",
                peak
            ),
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::validation::Validate;

    // Truth: Table 1 (Steišūnas et al. 2019) gives 48.16 mm and 155.3 mm by the series-spring
    // statics (docs/MODEL.md §5), far inside both bounds; the corners are far outside.
    #[test]
    fn table_1_is_plausible_and_the_absurd_corners_are_refused() {
        let p = Params::default();
        let (dp, ds) = static_deflections_m(&p);
        assert!(
            (dp - 0.048_16).abs() < 1e-4 && (ds - 0.155_3).abs() < 1e-3,
            "{dp} {ds}"
        );
        assert!(p.validate().is_ok());
        // 200 t body on 10 kN/m secondary springs: 49 m.
        let mut q = Params::default();
        q.suspension.secondary_stiffness_n_per_m = 10_000.0;
        q.vehicle.body_mass_kg = 200_000.0;
        let v = q.violations();
        let s = v
            .iter()
            .find(|v| v.path == "suspension.secondary_stiffness_n_per_m")
            .expect("refused");
        let text = s.to_string();
        assert!(
            text.contains("vehicle.body_mass_kg") && text.contains("49.050 m"),
            "{text}"
        );
        // The suggestion satisfies the bound.
        q.suspension.secondary_stiffness_n_per_m = s.suggestion.unwrap();
        assert!(static_deflections_m(&q).1 <= SECONDARY_DEFLECTION_MAX_M);
        // A soft primary under a heavy bogie.
        let mut r = Params::default();
        r.suspension.primary_stiffness_n_per_m = 1.0e4;
        r.vehicle.bogie_mass_kg = 20_000.0;
        let v = r.violations();
        let t = v
            .iter()
            .find(|v| v.path == "suspension.primary_stiffness_n_per_m")
            .expect("refused")
            .to_string();
        assert!(
            t.contains("vehicle.bogie_mass_kg") && t.contains("wheel radius"),
            "{t}"
        );
    }

    // Truth: f = √(g/δ)/2π, the bounce frequency of a mass on the spring it deflects by δ
    // (0.248 m ↔ 1 Hz).
    #[test]
    fn the_bounce_frequency_of_a_static_deflection() {
        assert!((bounce_hz(GRAVITY / (4.0 * std::f64::consts::PI.powi(2))) - 1.0).abs() < 1e-12);
        assert!(bounce_hz(SECONDARY_DEFLECTION_MAX_M) < 0.5);
        assert!(bounce_hz(0.994) > 0.4995);
    }

    #[test]
    fn a_profile_a_metre_high_is_refused_at_its_cause() {
        let mut p = Params::default();
        p.irregularity.kind = IrregularityKind::Measured;
        p.irregularity.measured = Some(crate::params::MeasuredProfile {
            x_m: vec![0.0, 100.0, 300.0],
            left_m: vec![0.0, 1.0, 0.0],
            right_m: vec![0.0, 0.0, 0.0],
            source: None,
        });
        let v = p.violations();
        let m = v
            .iter()
            .find(|v| v.path == "irregularity.measured")
            .unwrap();
        assert!(m.constraint.contains("1.000 m"), "{m}");
        // 0.05 m read with scale 10: the scale is named.
        p.irregularity.measured.as_mut().unwrap().left_m[1] = 0.05;
        p.irregularity.scale = 10.0;
        let v = p.violations();
        assert!(v.iter().any(|v| v.path == "irregularity.scale"), "{v:?}");
        p.irregularity.scale = 1.0;
        assert!(!p
            .violations()
            .iter()
            .any(|v| v.path.starts_with("irregularity.")));
    }
}
