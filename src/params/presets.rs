//! Named starting points of the parameters, the one source of truth for the command line
//! (`railvib defaults --preset NAME`) and the page's list of presets.
//!
//! - `table1`: [`Params::default`], railvib's full model with Table 1 of the paper;
//! - `table1-rough`: the same on the rough track of the study (German low interference,
//!   seed 1);
//! - `paper`: the paper's model as published: Table 1, the paper's flat as its equivalent
//!   dip of 1 mm over 20 mm on the left wheel of wheelset 1, its FE zone (`paper-zone`),
//!   80 km/h, even track;
//! - `paper-rough`, `paper-local`: the same on the rough track of the study (German low
//!   interference, seed 1) and with `local` stacks under every wheelset (the paper's Fig. 6a,
//!   "mechanical impact, transmitted by track, was not evaluated").

use super::{FlatShape, IrregularityKind, ParamError, Params, RailModel};
use serde::Serialize;

/// A named parameter set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Preset {
    /// Name used by `--preset` and in links.
    pub name: &'static str,
    /// Label for a list.
    pub label: &'static str,
    /// What it holds.
    pub description: &'static str,
}

/// Every preset, in the order a list shows them.
pub const PRESETS: [Preset; 5] = [
    Preset {
        name: "table1",
        label: "Table 1 (railvib's full model)",
        description: "Table 1 of the paper with railvib's full model: FE rails along the whole \
                      car, a 1 mm haversine flat (Wu & Thompson 2002) on wheelset 1 left, \
                      80 km/h, even track",
    },
    Preset {
        name: "table1-rough",
        label: "Table 1 on a rough track",
        description: "Table 1 with railvib's full model (preset table1) on the rough track of \
                      the study: German low-interference spectrum, seed 1",
    },
    Preset {
        name: "paper",
        label: "The paper's model (as published)",
        description: "Table 1, the paper's flat as its equivalent dip 1 mm deep over 20 mm on \
                      wheelset 1 left (not a shape a wheel can be cut to: a warning says so), the \
                      paper's FE zone under the flat wheelset (paper-zone), 80 km/h, even track; \
                      time step 1.25e-5 s, converged for the 20 mm dip",
    },
    Preset {
        name: "paper-rough",
        label: "The paper's model on a rough track",
        description: "The paper's model (preset paper) on the rough track of the study: German \
                      low-interference spectrum, seed 1",
    },
    Preset {
        name: "paper-local",
        label: "The paper's model without the FE zone",
        description: "The paper's model (preset paper) with local stacks under every wheelset: \
                      the impact reaches wheelset 2 only through the bogie (the paper's Fig. 6a)",
    },
];

/// Time step of the paper's presets (s): the 20 mm dip's impacts are within 0.3 % of the
/// converged values with it, against up to 1.0 % with the default 2.5e-5 s (docs/MODEL.md).
pub const PAPER_TIME_STEP_S: f64 = 1.25e-5;

impl Params {
    /// The parameters of preset `name` ([`PRESETS`]); an unknown name is refused with the
    /// list of names.
    pub fn preset(name: &str) -> Result<Params, ParamError> {
        let mut p = Params::default();
        match name {
            "table1" => {}
            "table1-rough" => {
                p.irregularity.kind = IrregularityKind::GermanLow;
                p.irregularity.seed = 1;
            }
            "paper" | "paper-rough" | "paper-local" => {
                let f = &mut p.flats[0];
                f.shape = FlatShape::EquivalentDip;
                f.depth_m = 0.001;
                f.length_m = 0.020;
                p.track.rail_model = RailModel::PaperZone;
                p.irregularity.kind = IrregularityKind::None;
                p.simulation.speed_km_per_h = 80.0;
                p.simulation.time_step_s = PAPER_TIME_STEP_S;
                match name {
                    "paper-rough" => {
                        p.irregularity.kind = IrregularityKind::GermanLow;
                        p.irregularity.seed = 1;
                    }
                    "paper-local" => p.track.rail_model = RailModel::Local,
                    _ => {}
                }
            }
            _ => {
                return Err(ParamError::UnknownPreset {
                    name: name.to_string(),
                    known: PRESETS.map(|p| p.name).join(", "),
                })
            }
        }
        Ok(p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_presets_are_the_papers_and_unknown_names_list_them() {
        // Their validity is checked in `crate::validation` (the parameters know no checks
        // against the model).
        assert_eq!(Params::preset("table1").unwrap(), Params::default());
        // The paper's text: "1 mm depth and a 20 mm flat length" on the first wheelset,
        // 80 km/h (section 3.1).
        let p = Params::preset("paper").unwrap();
        assert_eq!(p.flats.len(), 1);
        assert_eq!((p.flats[0].depth_m, p.flats[0].length_m), (0.001, 0.020));
        assert_eq!(p.flats[0].wheelset, 1);
        assert_eq!(p.track.rail_model, RailModel::PaperZone);
        assert_eq!(p.simulation.speed_km_per_h, 80.0);
        let e = Params::preset("paper2").unwrap_err().to_string();
        assert!(
            e.contains("paper2")
                && e.contains("table1, table1-rough, paper, paper-rough, paper-local")
        );
        let r = Params::preset("table1-rough").unwrap();
        assert_eq!(r.irregularity.kind, IrregularityKind::GermanLow);
        assert_eq!(
            (r.irregularity.seed, r.flats.clone()),
            (1, Params::default().flats)
        );
    }
}
