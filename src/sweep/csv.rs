//! `sweep.csv`: one line per speed, the columns of [`csv_header`]. The writer takes the rows
//! and their checks, so that other tables of rows (several sweeps side by side) can reuse it.

use super::decision::RowCheck;
use super::result::SweepResult;
use super::row::{Metrics, SpeedRow};
use std::io::{self, Write};

impl SweepResult {
    /// Writes `sweep.csv`: the header [`csv_header`], then one line per speed.
    pub fn write_csv<W: Write>(&self, out: &mut W) -> io::Result<()> {
        write_rows_csv(out, &self.rows, &self.decision.checks)
    }

    /// `sweep.csv` as a string.
    pub fn to_csv(&self) -> String {
        let mut v = Vec::new();
        self.write_csv(&mut v).expect("writing to memory");
        String::from_utf8(v).expect("CSV is UTF-8")
    }
}

/// Writes the header [`csv_header`], then one line per row with its check against the
/// limits (`checks[k]` of `rows[k]`).
pub fn write_rows_csv<W: Write>(
    out: &mut W,
    rows: &[SpeedRow],
    checks: &[RowCheck],
) -> io::Result<()> {
    writeln!(out, "{}", csv_header().join(","))?;
    for (row, check) in rows.iter().zip(checks) {
        writeln!(out, "{}", row_cells(row, check).join(","))?;
    }
    Ok(())
}

/// The cells of one line of `sweep.csv` (the columns of [`csv_header`]): one row with its
/// check against the limits. Other tables of rows (a map's `map.csv`) put their own columns
/// around these.
pub fn row_cells(row: &SpeedRow, check: &RowCheck) -> Vec<String> {
    let mut cells: Vec<String> = vec![
        num(row.speed_km_per_h),
        row.runs().to_string(),
        row.seeds
            .iter()
            .map(|s| s.to_string())
            .collect::<Vec<_>>()
            .join(";"),
        row.wheels.join(";"),
        row.peak_wheel.clone(),
        num(row.static_load_n),
    ];
    for (mean, max) in metric_values(&row.mean)
        .into_iter()
        .zip(metric_values(&row.max))
    {
        cells.push(mean.map(num).unwrap_or_default());
        cells.push(max.map(num).unwrap_or_default());
    }
    cells.push(check.within_limits.to_string());
    cells.push(
        check
            .exceedances
            .iter()
            .map(|e| e.limit.key())
            .collect::<Vec<_>>()
            .join(";"),
    );
    cells
}

pub(crate) fn num(v: f64) -> String {
    format!("{v}")
}

/// Names of the quantities of [`Metrics`] as CSV column stems, in order.
pub const METRIC_COLUMNS: [&str; 12] = [
    "peak_force_n",
    "dynamic_factor",
    "contact_loss_s",
    "contact_loss_events",
    "wheelset1_accel_z_m_s2",
    "wheelset2_accel_z_m_s2",
    "wheelset3_accel_z_m_s2",
    "wheelset4_accel_z_m_s2",
    "bogie1_accel_z_m_s2",
    "bogie2_accel_z_m_s2",
    "body_accel_z_m_s2",
    "body_sperling_z",
];

fn metric_values(m: &Metrics) -> [Option<f64>; 12] {
    let w = m.wheelset_accel_z_m_s2;
    let b = m.bogie_accel_z_m_s2;
    [
        Some(m.peak_force_n),
        Some(m.dynamic_factor),
        Some(m.contact_loss_s),
        Some(m.contact_loss_events),
        Some(w[0]),
        Some(w[1]),
        Some(w[2]),
        Some(w[3]),
        Some(b[0]),
        Some(b[1]),
        Some(m.body_accel_z_m_s2),
        m.body_sperling_z,
    ]
}

/// The columns of `sweep.csv`: `speed_km_per_h, runs, seeds, wheels, peak_wheel,
/// static_load_n`, then for each of [`METRIC_COLUMNS`] `<name>_mean, <name>_max`, then
/// `within_limits, failing_limits`. Lists inside a cell are separated by `;`; a quantity that
/// could not be computed is an empty cell.
pub fn csv_header() -> Vec<String> {
    let mut h: Vec<String> = [
        "speed_km_per_h",
        "runs",
        "seeds",
        "wheels",
        "peak_wheel",
        "static_load_n",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for c in METRIC_COLUMNS {
        h.push(format!("{c}_mean"));
        h.push(format!("{c}_max"));
    }
    h.push("within_limits".into());
    h.push("failing_limits".into());
    h
}
