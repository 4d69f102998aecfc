//! The page's figures of the study, in the style of the paper's Figs. 5–11: which channels of
//! which case, over which time window, in which panels. Pure description (no drawing): the
//! page draws each panel with plotters (`wasm::series`), the binding returns the channels that
//! [`channels`] names for each case.
//!
//! Every panel comes twice, the paper's model (the presets `paper`, `paper-rough`,
//! `paper-local`) beside railvib's full model, with the same channels and window: the two
//! panels of a pair share [`FigurePanel::pair`], and their magnitudes differ too much (wheelset
//! 2: tenths of a m/s² against tens) for one axis.
//!
//! The paper's windows (3.0–4.0 s for the wheelsets, 6.0–7.0 s for the bogies, 8.0–8.4 s and
//! 4.0–10.0 s for the body) are kept when the runs are long enough; in a shortened study each
//! window keeps its length, ends at the end of the run and starts no earlier than the settling
//! time (the panel says so).

use super::options::{StudyCase, StudyModel, StudyOptions, StudyTrack};
use crate::palette::{Colour, BLUE, BLUISH_GREEN, ORANGE, REDDISH_PURPLE, VERMILLION};
use serde::Serialize;

/// One curve of a panel.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FigureCurve {
    /// The case whose run it shows.
    pub case: StudyCase,
    /// The channel (`wheelset1.accel_z`, …); for [`FigureCurve::sperling`] curves, the body
    /// channel whose per-window index is drawn.
    pub channel: String,
    /// Draw the Sperling index per window of `channel` (from the case result) instead of the
    /// time series.
    pub sperling: bool,
    /// Legend text.
    pub label: String,
    /// Colour `#rrggbb` (Okabe–Ito).
    pub colour: String,
    /// Factor from the channel's SI unit to the panel's unit (1000 for m → mm).
    pub scale: f64,
}

/// One panel: a chart with its own axes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FigurePanel {
    /// Stable identifier: `fig5a` for railvib's full model, `fig5a-paper` for the paper's.
    pub id: String,
    /// The pair it belongs to: the id of the full model's panel (`fig5a` for both).
    pub pair: String,
    /// The model whose runs it draws ([`StudyModel::Paper`] or [`StudyModel::Full`]).
    pub model: StudyModel,
    /// The paper's panel letter.
    pub letter: &'static str,
    /// Title drawn above the chart.
    pub title: String,
    /// Label of the y axis, with the unit.
    pub y_label: String,
    /// Time window (s).
    pub t0: f64,
    /// End of the time window (s).
    pub t1: f64,
    /// Whether the paper's window did not fit the run and was moved (see the module note).
    pub shifted: bool,
    /// Sperling panel: steps per window, Table 2 classes shaded.
    pub sperling: bool,
    /// The curves.
    pub curves: Vec<FigureCurve>,
}

/// One figure: the panels of one of the paper's figures.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Figure {
    /// Stable identifier, e.g. `fig5`.
    pub id: String,
    /// The paper's figure, e.g. `Fig. 5`.
    pub paper: &'static str,
    /// Title.
    pub title: String,
    /// What the figure shows and how it differs from the paper's.
    pub caption: String,
    /// The panels in the paper's order.
    pub panels: Vec<FigurePanel>,
}

const ACCEL: &str = "Acceleration (m/s²)";
const ROLL: &str = "Roll acceleration (rad/s²)";
const PITCH: &str = "Pitch acceleration (rad/s²)";
const IRREGULARITY: &str = "Irregularity (mm)";

fn curve(case: StudyCase, channel: &str, label: &str, colour: Colour) -> FigureCurve {
    FigureCurve {
        case,
        channel: channel.into(),
        sperling: false,
        label: label.into(),
        colour: colour.hex(),
        scale: 1.0,
    }
}

fn irregularities(case: StudyCase) -> Vec<FigureCurve> {
    vec![
        FigureCurve {
            scale: 1e3,
            ..curve(
                case,
                "irregularity.w1_left.disp_z",
                "left rail",
                BLUISH_GREEN,
            )
        },
        FigureCurve {
            scale: 1e3,
            ..curve(
                case,
                "irregularity.w1_right.disp_z",
                "right rail",
                REDDISH_PURPLE,
            )
        },
    ]
}

/// The paper's window [t0, t1] fitted to the runs of `o`.
fn window(t0: f64, t1: f64, o: &StudyOptions) -> (f64, f64, bool) {
    if t1 <= o.duration_s + 1e-9 {
        (t0, t1, false)
    } else {
        let end = o.duration_s;
        ((end - (t1 - t0)).max(o.settle_s), end, true)
    }
}

/// The two models the figures draw, in the order of a pair.
const MODELS: [StudyModel; 2] = [StudyModel::Paper, StudyModel::Full];

struct Builder<'a> {
    figure: &'a str,
    options: &'a StudyOptions,
    model: StudyModel,
}

impl Builder<'_> {
    /// The case of this model on `track` (the full model's for the sensitivity track).
    fn on(&self, track: StudyTrack) -> StudyCase {
        StudyCase::of(self.model, track)
            .or_else(|| StudyCase::of(StudyModel::Full, track))
            .expect("the full model runs every track")
    }

    /// The rail of this model's even-track case, for legends.
    fn rail(&self) -> &'static str {
        match self.model {
            StudyModel::Paper | StudyModel::PaperHaversine => "paper-zone",
            _ => "fe",
        }
    }

    fn panel(
        &self,
        letter: &'static str,
        title: &str,
        y_label: &str,
        (t0, t1): (f64, f64),
        curves: Vec<FigureCurve>,
    ) -> FigurePanel {
        let (t0, t1, shifted) = window(t0, t1, self.options);
        let pair = format!("{}{letter}", self.figure);
        FigurePanel {
            id: match self.model {
                StudyModel::Full => pair.clone(),
                m => format!("{pair}-{}", m.id()),
            },
            pair,
            model: self.model,
            letter,
            title: format!("({letter}) {title} — {}", self.model.label()),
            y_label: y_label.into(),
            t0,
            t1,
            shifted,
            sperling: false,
            curves,
        }
    }
}

/// The panels of one figure for one model, in the paper's order.
fn panels_of(fig: &str, b: &Builder) -> Vec<FigurePanel> {
    use StudyTrack::{Even, EvenLocal, Rough};
    let ws12 = |track| {
        vec![
            curve(b.on(track), "wheelset1.accel_z", "wheelset 1", BLUE),
            curve(b.on(track), "wheelset2.accel_z", "wheelset 2", VERMILLION),
        ]
    };
    let one = |track, ch: &str, label: &str, colour| vec![curve(b.on(track), ch, label, colour)];
    let wheelsets = (3.0, 4.0);
    let bogies = (6.0, 7.0);
    match fig {
        "fig5" => vec![
            b.panel("a", "even track", ACCEL, wheelsets, ws12(Even)),
            b.panel(
                "b",
                "rail irregularities under wheelset 1, rough track",
                IRREGULARITY,
                wheelsets,
                irregularities(b.on(Rough)),
            ),
            b.panel("c", "rough track", ACCEL, wheelsets, ws12(Rough)),
        ],
        "fig6" => vec![
            b.panel(
                "a",
                "local rail",
                ACCEL,
                wheelsets,
                one(
                    EvenLocal,
                    "wheelset2.accel_z",
                    "wheelset 2, local rail",
                    BLUISH_GREEN,
                ),
            ),
            b.panel(
                "b",
                &format!("{} rail", b.rail()),
                ACCEL,
                wheelsets,
                one(
                    Even,
                    "wheelset2.accel_z",
                    &format!("wheelset 2, {} rail", b.rail()),
                    VERMILLION,
                ),
            ),
        ],
        "fig7" => vec![
            b.panel(
                "a",
                "wheelset 1, even track",
                ROLL,
                wheelsets,
                one(Even, "wheelset1.accel_roll", "wheelset 1", BLUE),
            ),
            b.panel(
                "b",
                "wheelset 1, rough track",
                ROLL,
                wheelsets,
                one(Rough, "wheelset1.accel_roll", "wheelset 1", BLUE),
            ),
            b.panel(
                "c",
                "wheelset 2, even track",
                ROLL,
                wheelsets,
                one(Even, "wheelset2.accel_roll", "wheelset 2", VERMILLION),
            ),
            b.panel(
                "d",
                "wheelset 2, rough track",
                ROLL,
                wheelsets,
                one(Rough, "wheelset2.accel_roll", "wheelset 2", VERMILLION),
            ),
        ],
        "fig8" => vec![
            b.panel(
                "a",
                "bogie 1, even track",
                ACCEL,
                bogies,
                one(Even, "bogie1.accel_z", "bogie 1", BLUE),
            ),
            b.panel(
                "b",
                "bogie 2, even track",
                ACCEL,
                bogies,
                one(Even, "bogie2.accel_z", "bogie 2", VERMILLION),
            ),
            b.panel(
                "c",
                "rail irregularities under wheelset 1, rough track",
                IRREGULARITY,
                bogies,
                irregularities(b.on(Rough)),
            ),
            b.panel(
                "d",
                "bogie 1, rough track",
                ACCEL,
                bogies,
                one(Rough, "bogie1.accel_z", "bogie 1", BLUE),
            ),
        ],
        "fig9" => vec![
            b.panel(
                "a",
                "roll, even track",
                ROLL,
                bogies,
                one(Even, "bogie1.accel_roll", "bogie 1 roll", BLUE),
            ),
            b.panel(
                "b",
                "roll, rough track",
                ROLL,
                bogies,
                one(Rough, "bogie1.accel_roll", "bogie 1 roll", BLUE),
            ),
            b.panel(
                "c",
                "pitch, even track",
                PITCH,
                bogies,
                one(Even, "bogie1.accel_pitch", "bogie 1 pitch", VERMILLION),
            ),
            b.panel(
                "d",
                "pitch, rough track",
                PITCH,
                bogies,
                one(Rough, "bogie1.accel_pitch", "bogie 1 pitch", VERMILLION),
            ),
        ],
        "fig10" => vec![
            b.panel(
                "a",
                "even track",
                ACCEL,
                (8.0, 8.4),
                one(Even, "body.accel_z", "body", BLUE),
            ),
            b.panel(
                "b",
                "rough track",
                ACCEL,
                (4.0, 10.0),
                one(Rough, "body.accel_z", "body", VERMILLION),
            ),
            b.panel(
                "c",
                "rail irregularities under wheelset 1, rough track",
                IRREGULARITY,
                (4.0, 10.0),
                irregularities(b.on(Rough)),
            ),
        ],
        _ => {
            let sperling_curve = |case: StudyCase, label: &str, colour: Colour| FigureCurve {
                sperling: true,
                ..curve(case, "body.accel_z", label, colour)
            };
            let mut sp = vec![
                sperling_curve(b.on(Even), "even track", BLUE),
                sperling_curve(b.on(Rough), "rough track", VERMILLION),
                sperling_curve(b.on(EvenLocal), "even track, local rail", BLUISH_GREEN),
            ];
            if let (Some(k), StudyModel::Full) = (b.options.sensitivity, b.model) {
                sp.push(sperling_curve(
                    StudyCase::RoughSensitivity,
                    &format!("rough track, {k}"),
                    ORANGE,
                ));
            }
            let mut p = b.panel(
                "a",
                "Sperling's index Wz, body centre",
                "Wz",
                (0.0, b.options.duration_s),
                sp,
            );
            p.sperling = true;
            vec![p]
        }
    }
}

/// The figures of a study run with `options` (curves of cases it does not run are left out):
/// each panel for the paper's model, then the same panel for the full model.
pub fn figures(options: &StudyOptions) -> Vec<Figure> {
    let head = |id: &str, paper: &'static str, title: &str, caption: &str| {
        Figure {
        id: id.into(),
        paper,
        title: title.into(),
        caption: format!("{caption} Left or above: the paper's model (presets paper, paper-rough, paper-local: its 1 mm × 20 mm dip, its FE zone); right or below: railvib's full model (the 1 mm haversine flat, the continuous fe rail)."),
        panels: Vec::new(),
    }
    };
    let mut figs = vec![
        head("fig5", "Fig. 5", "Vertical accelerations of the wheelsets of bogie 1", "As the paper's Fig. 5 (3.0–4.0 s): the flat on the left wheel of wheelset 1 strikes once a revolution; wheelset 2 feels it through the bogie (and, on the fe rail, along the rail). The rough track's irregularity under wheelset 1 in (b)."),
        head("fig6", "Fig. 6", "Vertical acceleration of wheelset 2, even track: without and with the rail between the wheelsets", "As the paper's Fig. 6: (a) the local rail (separate stacks, wheelset 2 reached only through the bogie), (b) the rail model of the FE track (the paper's zone ends in stiff supports before wheelset 2; railvib's fe rail carries the impact along). The paper gives no window; 3.0–4.0 s as in its Fig. 5."),
        head("fig7", "Fig. 7", "Roll accelerations of wheelsets 1 and 2", "As the paper's Fig. 7: the one-sided flat rolls wheelset 1; on the fe rail wheelset 2's roll comes along the left rail. The paper gives no window; 3.0–4.0 s as in its Fig. 5."),
        head("fig8", "Fig. 8", "Vertical accelerations of the bogies", "As the paper's Fig. 8 (6.0–7.0 s): bogie 1 carries the flat's wheelset; bogie 2 is reached through the body (and, on the fe rail, along the rails)."),
        head("fig9", "Fig. 9", "Roll and pitch accelerations of bogie 1", "As the paper's Fig. 9. The paper gives no window; 6.0–7.0 s as in its Fig. 8."),
        head("fig10", "Fig. 10", "Vertical acceleration of the car body (centre)", "As the paper's Fig. 10: (a) even track, 8.0–8.4 s; (b) rough track and (c) its irregularities, 4.0–10.0 s. On the rough track the body follows the track; the flat's oscillations disappear in it."),
        head("fig11", "Fig. 11", "Sperling's index of the body per window", &format!(
            "As the paper's Fig. 11: Wz of the body centre (vertical, amplitude form) per {} s window, the paper's Table 2 classes shaded.",
            super::render::num(options.sperling_window_s.min(options.duration_s))
        )),
    ];
    let cases = options.cases();
    for f in &mut figs {
        let per_model: Vec<Vec<FigurePanel>> = MODELS
            .iter()
            .map(|&model| {
                let b = Builder {
                    figure: &f.id,
                    options,
                    model,
                };
                panels_of(&f.id, &b)
            })
            .collect();
        for k in 0..per_model[0].len() {
            for panels in &per_model {
                let mut p = panels[k].clone();
                p.curves.retain(|c| cases.contains(&c.case));
                f.panels.push(p);
            }
        }
    }
    figs
}

/// The channels of `case` that [`figures`] draws as time series (the binding returns these).
pub fn channels(case: StudyCase, options: &StudyOptions) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for f in figures(options) {
        for p in f.panels {
            for c in p.curves {
                if c.case == case && !c.sperling && !out.contains(&c.channel) {
                    out.push(c.channel);
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_papers_windows_are_kept_in_the_full_study_and_fitted_in_the_shortened_one() {
        let full = figures(&StudyOptions::default());
        let fig5a = &full[0].panels[0];
        assert_eq!((fig5a.t0, fig5a.t1, fig5a.shifted), (3.0, 4.0, false));
        let short = StudyOptions::shortened();
        for f in figures(&short) {
            for p in f.panels {
                assert!(p.t1 <= short.duration_s + 1e-12, "{}", p.id);
                assert!(p.t0 >= 0.0 && p.t0 < p.t1, "{}", p.id);
                assert!(!p.curves.is_empty(), "{}", p.id);
            }
        }
        let f10a = &figures(&short)[5].panels[0];
        assert!(f10a.shifted);
        assert!((f10a.t0 - 1.1).abs() < 1e-12 && f10a.t1 == 1.5, "{f10a:?}");
    }

    #[test]
    fn every_channel_drawn_is_an_output_channel_of_the_run() {
        let mut p = crate::params::Params::default();
        p.simulation.duration_s = 0.01;
        p.track.rail_model = crate::params::RailModel::Local;
        let run = crate::solver::simulate(&p, &mut |_| true).expect("a short run");
        let names: Vec<String> = run.channels.iter().map(|c| c.name.clone()).collect();
        let o = StudyOptions::default();
        for case in o.cases() {
            for ch in channels(case, &o) {
                assert!(names.contains(&ch), "{ch}");
            }
        }
        assert!(channels(StudyCase::RoughSensitivity, &StudyOptions::shortened()).is_empty());
    }

    #[test]
    fn every_panel_of_the_full_model_has_the_papers_model_beside_it() {
        for o in [StudyOptions::default(), StudyOptions::shortened()] {
            for f in figures(&o) {
                assert_eq!(f.panels.len() % 2, 0, "{}", f.id);
                for pair in f.panels.chunks(2) {
                    let (paper, full) = (&pair[0], &pair[1]);
                    assert_eq!(
                        (paper.model, full.model),
                        (StudyModel::Paper, StudyModel::Full)
                    );
                    assert_eq!(paper.pair, full.id, "{}", paper.id);
                    assert_eq!(paper.id, format!("{}-paper", full.id));
                    assert_eq!(
                        (paper.t0, paper.t1, paper.sperling),
                        (full.t0, full.t1, full.sperling)
                    );
                    let channels = |p: &FigurePanel| -> Vec<String> {
                        p.curves
                            .iter()
                            .filter(|c| c.case != StudyCase::RoughSensitivity)
                            .map(|c| c.channel.clone())
                            .collect()
                    };
                    assert_eq!(channels(paper), channels(full), "{}", paper.id);
                    for c in &paper.curves {
                        assert_eq!(c.case.model(), StudyModel::Paper, "{}", paper.id);
                    }
                    for c in &full.curves {
                        assert_eq!(c.case.model(), StudyModel::Full, "{}", full.id);
                    }
                }
            }
        }
        let fig6 = &figures(&StudyOptions::default())[1];
        assert_eq!(fig6.panels[2].curves[0].case, StudyCase::Paper);
        assert_eq!(
            fig6.panels[2].curves[0].label,
            "wheelset 2, paper-zone rail"
        );
        assert_eq!(fig6.panels[0].curves[0].case, StudyCase::PaperLocal);
    }
}
