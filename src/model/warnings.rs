//! Pre-run warnings: what a run of a valid parameter set will do that its user may not
//! expect (an input used as given although it is not physically consistent, an impact that
//! the time step barely resolves, a model that covers only part of what was asked). A run
//! carries them in its result ([`crate::results::RunResult::warnings`]) and `summary.json`;
//! the command line prints them. Refusals are [`crate::params::Params::violations`].

use crate::model::flat::{flat_warnings, resolve};
use crate::model::vehicle::static_suspension_deflection_m;
use crate::params::{FlatShape, Params, RailModel};

/// Fewest time steps a flat's passage over the contact (L/V) should take; below it the
/// impact is poorly resolved. From the time-step study of docs/MODEL.md: the paper's 20 mm
/// dip at 80 km/h takes 36 steps of 2.5e-5 s, where its impacts on the `fe` track are up to
/// 1.0 % off the converged values, at 72 steps (1.25e-5 s) 0.3 %; the default 85 mm
/// haversine flat takes 153 steps (0.1 %).
pub const MIN_STEPS_PER_FLAT: f64 = 50.0;

/// A primary static deflection above which a run warns (m): twice the ≈ 0.05 m a passenger
/// bogie's primary springs travel before their bump stops (Table 1's car: 0.048 m). The
/// linear model has no stops; above the refusal bound (`validation::plausibility`) the
/// parameters are refused.
pub const PRIMARY_DEFLECTION_WARN_M: f64 = 0.1;

/// A secondary static deflection above which a run warns (m): twice the ≈ 0.2 m of a coach's
/// secondary suspension before its stops (Table 1's car: 0.155 m).
pub const SECONDARY_DEFLECTION_WARN_M: f64 = 0.4;

/// The warnings of a parameter set, in a stable order (flats, then the track model). Never
/// fails: parts that do not validate are left to [`Params::violations`].
pub fn warnings(p: &Params) -> Vec<String> {
    let mut out = Vec::new();
    suspension_warnings(p, &mut out);
    flat_warnings(&p.flats, &p.vehicle, &mut out);
    let (v, dt) = (p.speed_m_per_s(), p.simulation.time_step_s);
    let r = p.vehicle.wheel_radius_m;
    if v > 0.0 && dt > 0.0 && r.is_finite() && r > 0.0 {
        for (i, f) in p.flats.iter().enumerate() {
            let Ok(g) = resolve(f, r) else { continue };
            let steps = g.length_m / v / dt;
            if steps < MIN_STEPS_PER_FLAT {
                out.push(format!(
                    "flats.{i}: the {:.1} mm {} passes the contact in {:.3} ms at {} km/h, only \
                     {steps:.0} time steps of {dt} s (fewer than {MIN_STEPS_PER_FLAT:.0}): the \
                     impact may not be resolved; halve simulation.time_step_s and compare",
                    g.length_m * 1e3,
                    if f.shape == FlatShape::EquivalentDip {
                        "dip"
                    } else {
                        "flat"
                    },
                    g.length_m / v * 1e3,
                    p.simulation.speed_km_per_h,
                ));
            }
        }
    }
    if p.track.rail_model == RailModel::PaperZone {
        crate::model::track::paper_zone_warnings(p, &mut out);
    }
    out
}

/// The suspension's static deflections beyond what a car has (below the refusal bounds).
fn suspension_warnings(p: &Params, out: &mut Vec<String>) {
    let (primary, secondary) = static_suspension_deflection_m(p);
    if primary.is_finite() && primary > PRIMARY_DEFLECTION_WARN_M {
        out.push(format!(
            "the primary suspension deflects {primary:.3} m under the car's weight \
             (suspension.primary_stiffness_n_per_m with vehicle.body_mass_kg and \
             vehicle.bogie_mass_kg), more than {PRIMARY_DEFLECTION_WARN_M} m, twice the travel \
             of a passenger bogie's primary before its bump stops (Table 1's car: 0.048 m): the \
             linear model has no stops, the run is of a car no bogie carries"
        ));
    }
    if secondary.is_finite() && secondary > SECONDARY_DEFLECTION_WARN_M {
        out.push(format!(
            "the secondary suspension deflects {secondary:.3} m under the body \
             (suspension.secondary_stiffness_n_per_m with vehicle.body_mass_kg), more than \
             {SECONDARY_DEFLECTION_WARN_M} m, twice the travel of a coach's secondary before its \
             stops (Table 1's car: 0.155 m): the linear model has no stops, the run is of a car \
             no bogie carries"
        ));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // Truth: δ_s = M_body·g/(4·K_s) (series-spring statics, docs/MODEL.md §5): Table 1's car
    // deflects 0.155 m, no warning; a 40 t body on 0.6 MN/m springs deflects 0.1635 m, a
    // 40 t body on 0.2 MN/m 0.4905 m, above the warning's 0.4 m and below the 1 m refusal.
    #[test]
    fn a_soft_secondary_warns_with_its_fields_and_table_1_does_not() {
        let p = Params::default();
        let mut w = Vec::new();
        suspension_warnings(&p, &mut w);
        assert!(w.is_empty(), "{w:?}");
        let mut q = Params::default();
        q.vehicle.body_mass_kg = 40_000.0;
        q.suspension.secondary_stiffness_n_per_m = 2.0e5;
        let w = warnings(&q);
        assert!(
            w.iter()
                .any(|s| s.contains("0.490 m")
                    && s.contains("suspension.secondary_stiffness_n_per_m")),
            "{w:?}"
        );
    }
}
