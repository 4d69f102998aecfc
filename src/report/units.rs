//! The units of a run's channels: the SI unit each is recorded and written in (the columns of
//! `channels.csv`), the unit engineers read it in on the page (kN for forces, mm for
//! displacements, the rest as recorded), and `channels.units.csv`, the sidecar that names the
//! unit of every column of `channels.csv` (whose header line stays the bare names scripts
//! read):
//!
//! ```text
//! column,unit
//! time_s,s
//! body.accel_z,m/s²
//! …
//! ```

use crate::params::display::factor;
use crate::results::RunResult;
use serde::Serialize;

/// How the page shows values recorded in one SI unit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DisplayUnit {
    /// The SI unit of the record (`N`).
    pub unit: &'static str,
    /// The unit shown (`kN`).
    pub display_unit: &'static str,
    /// display = SI × 10^`display_exponent` (−3 for N → kN).
    pub display_exponent: i32,
    /// 10^`display_exponent`.
    pub display_factor: f64,
}

/// SI units shown in another unit: forces in kN, lengths (displacements, deflections, rail
/// heights) in mm. Every other unit is shown as recorded.
const SHOWN_OTHERWISE: [(&str, &str, i32); 2] = [("N", "kN", -3), ("m", "mm", 3)];

/// How values recorded in `unit` are shown.
pub fn display_unit(unit: &'static str) -> DisplayUnit {
    let (display_unit, display_exponent) = SHOWN_OTHERWISE
        .iter()
        .find(|(u, _, _)| *u == unit)
        .map_or((unit, 0), |&(_, d, e)| (d, e));
    DisplayUnit {
        unit,
        display_unit,
        display_exponent,
        display_factor: factor(display_exponent),
    }
}

/// Every unit shown otherwise than recorded, for the page.
pub fn display_units() -> Vec<DisplayUnit> {
    SHOWN_OTHERWISE
        .iter()
        .map(|&(u, _, _)| display_unit(u))
        .collect()
}

/// `channels.units.csv` for the columns of `channels.csv` after `time_s`, given as
/// `(name, unit)`.
pub fn units_csv(columns: &[(&str, &str)]) -> String {
    let mut out = String::from("column,unit\ntime_s,s\n");
    for (name, unit) in columns {
        out.push_str(&format!("{name},{unit}\n"));
    }
    out
}

/// `channels.units.csv` of a run's channels.
pub fn run_units_csv(r: &RunResult) -> String {
    let columns: Vec<(&str, &str)> = r
        .channels
        .iter()
        .map(|c| (c.name.as_str(), c.unit))
        .collect();
    units_csv(&columns)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forces_show_in_kn_and_lengths_in_mm() {
        // Truth: 1 kN = 1000 N, 1 mm = 0.001 m.
        let n = display_unit("N");
        assert_eq!((n.display_unit, n.display_factor), ("kN", 0.001));
        let m = display_unit("m");
        assert_eq!((m.display_unit, m.display_factor), ("mm", 1000.0));
        let a = display_unit("m/s²");
        assert_eq!((a.display_unit, a.display_factor), ("m/s²", 1.0));
        assert_eq!(display_units().len(), 2);
    }

    #[test]
    fn the_sidecar_names_every_column_with_its_unit() {
        let text = units_csv(&[("body.accel_z", "m/s²"), ("contact.w1_left.force", "N")]);
        assert_eq!(
            text,
            "column,unit\ntime_s,s\nbody.accel_z,m/s²\ncontact.w1_left.force,N\n"
        );
    }
}
