//! Two runs side by side (the page's "Keep as A"): each run is reduced to a [`RunDigest`]
//! (per channel peak, rms and crest factor; per body channel Sperling's index and N_MV's
//! vertical part) and [`compare_digests`] gives every ratio B/A with
//! `analysis::stats::compare`: a missing or zero denominator gives no ratio, never an
//! infinity or a NaN.

use super::RunReport;
use crate::analysis::stats::{compare, ratio, ChannelStats, RunRatio};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// What comparing a run with another needs of it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunDigest {
    /// Per channel: the report's peak (`max_abs`, `peak_time_s`), the rms over the record and
    /// the crest factor peak / rms.
    pub channels: BTreeMap<String, ChannelStats>,
    /// Per body channel: Sperling's overall index (`None` where it could not be computed).
    pub sperling: BTreeMap<String, Option<f64>>,
    /// Per body channel: N_MV's vertical part 6·aZP95 (`None` where it could not be computed).
    pub n_mv_vertical_part: BTreeMap<String, Option<f64>>,
    /// Static wheel loads (N), by wheel index.
    #[serde(default)]
    pub static_loads_n: Vec<f64>,
    /// Static compression of the primary and the secondary suspension (m).
    #[serde(default)]
    pub deflection_m: Vec<f64>,
    /// Natural frequencies on a rigid track (Hz), ascending.
    #[serde(default)]
    pub modes_hz: Vec<f64>,
}

/// The ratios B/A of two digests, for every name present in both.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Comparison {
    /// Per channel: peak, rms and crest factor of B over those of A.
    pub channels: BTreeMap<String, RunRatio>,
    /// Per body channel: Sperling's index of B over that of A.
    pub sperling: BTreeMap<String, Option<f64>>,
    /// Per body channel: N_MV's vertical part of B over that of A.
    pub n_mv_vertical_part: BTreeMap<String, Option<f64>>,
    /// Per wheel (by index): static load of B over that of A.
    pub static_loads: Vec<Option<f64>>,
    /// Primary, secondary: static compression of B over that of A.
    pub deflection: Vec<Option<f64>>,
    /// Per mode (in ascending order): frequency of B over that of A.
    pub modes_hz: Vec<Option<f64>>,
}

impl RunReport {
    /// The digest of this run, for [`compare_digests`].
    pub fn digest(&self) -> RunDigest {
        RunDigest {
            channels: self
                .channels
                .iter()
                .filter_map(|c| {
                    // Sampled channels only: the others have no rms.
                    let rms = c.rms?;
                    let stats = ChannelStats {
                        max_abs: c.peak.max_abs,
                        rms,
                        crest_factor: ratio(c.peak.max_abs, rms),
                        peak_time_s: c.peak.time_s,
                    };
                    Some((c.name.clone(), stats))
                })
                .collect(),
            sperling: self
                .sperling
                .iter()
                .map(|s| (s.channel.clone(), s.value.as_ref().ok().map(|r| r.overall)))
                .collect(),
            n_mv_vertical_part: self
                .comfort
                .iter()
                .map(|c| {
                    let n = c.blocks.as_ref().ok().map(|b| b.mean.n_mv_vertical_part);
                    (c.channel.clone(), n)
                })
                .collect(),
            static_loads_n: self.statics.wheel_loads_n.to_vec(),
            deflection_m: vec![
                self.statics.deflection.primary,
                self.statics.deflection.secondary,
            ],
            modes_hz: self
                .modes
                .as_ref()
                .map_or_else(Vec::new, |m| m.frequencies_hz.clone()),
        }
    }
}

/// B/A of two lists, item by item, as long as the shorter.
fn pairwise(a: &[f64], b: &[f64]) -> Vec<Option<f64>> {
    a.iter().zip(b).map(|(x, y)| ratio(*y, *x)).collect()
}

fn ratios(
    a: &BTreeMap<String, Option<f64>>,
    b: &BTreeMap<String, Option<f64>>,
) -> BTreeMap<String, Option<f64>> {
    a.iter()
        .filter_map(|(name, va)| {
            let vb = b.get(name)?;
            Some((name.clone(), va.zip(*vb).and_then(|(x, y)| ratio(y, x))))
        })
        .collect()
}

/// The ratios B/A of run `b` over run `a`.
pub fn compare_digests(a: &RunDigest, b: &RunDigest) -> Comparison {
    Comparison {
        channels: a
            .channels
            .iter()
            .filter_map(|(name, sa)| {
                b.channels
                    .get(name)
                    .map(|sb| (name.clone(), compare(sa, sb)))
            })
            .collect(),
        sperling: ratios(&a.sperling, &b.sperling),
        n_mv_vertical_part: ratios(&a.n_mv_vertical_part, &b.n_mv_vertical_part),
        static_loads: pairwise(&a.static_loads_n, &b.static_loads_n),
        deflection: pairwise(&a.deflection_m, &b.deflection_m),
        modes_hz: pairwise(&a.modes_hz, &b.modes_hz),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stats(max_abs: f64, rms: f64) -> ChannelStats {
        ChannelStats {
            max_abs,
            rms,
            crest_factor: ratio(max_abs, rms),
            peak_time_s: 0.1,
        }
    }

    #[test]
    fn ratios_are_b_over_a_and_missing_where_a_is_zero() {
        // Truth: the definition B/A, typed out.
        let one = |v: Option<f64>| BTreeMap::from([("body.accel_z".to_string(), v)]);
        let a = RunDigest {
            channels: BTreeMap::from([
                ("x".to_string(), stats(2.0, 1.0)),
                ("zero".to_string(), stats(0.0, 0.0)),
            ]),
            sperling: one(Some(2.0)),
            n_mv_vertical_part: one(None),
            static_loads_n: vec![60e3, 0.0],
            deflection_m: vec![0.05, 0.15],
            modes_hz: vec![1.0, 2.0, 3.0],
        };
        let b = RunDigest {
            channels: BTreeMap::from([
                ("x".to_string(), stats(3.0, 0.5)),
                ("zero".to_string(), stats(1.0, 1.0)),
            ]),
            sperling: one(Some(3.0)),
            n_mv_vertical_part: one(Some(1.0)),
            static_loads_n: vec![66e3, 1.0],
            deflection_m: vec![0.05, 0.3],
            modes_hz: vec![1.5, 2.0],
        };
        let c = compare_digests(&a, &b);
        assert_eq!(c.channels["x"].max_abs, Some(1.5));
        assert_eq!(c.channels["x"].rms, Some(0.5));
        assert_eq!(c.channels["x"].crest_factor, Some(3.0));
        assert_eq!(c.channels["zero"].max_abs, None);
        assert_eq!(c.sperling["body.accel_z"], Some(1.5));
        assert_eq!(c.n_mv_vertical_part["body.accel_z"], None);
        assert_eq!(c.static_loads, [Some(1.1), None]);
        assert_eq!(c.deflection, [Some(1.0), Some(2.0)]);
        assert_eq!(c.modes_hz, [Some(1.5), Some(1.0)]);
    }
}
