//! The study's items: each number of the paper's section 3 beside railvib's, with the ratio,
//! whether the direction of the paper's finding holds, and the most likely reason for a
//! difference. The paper's numbers are quoted from its text (figures are not read off).

use super::case::{CaseResult, FLAT_WHEEL_CHANNEL};
use super::checks::Check;
use super::error::StudyError;
use super::options::{StudyCase, StudyModel, StudyOptions, StudyTrack};
use super::report::{Agreement, StepPath, StudyItem, StudyReport, StudyStep};

/// How railvib's value is judged against the paper's statement.
#[derive(Clone, Copy)]
enum Claim {
    /// A plain value: no direction to judge.
    Value,
    /// A factor > 1 (an increase): agrees when railvib's factor exceeds 1.
    Increase,
    /// "Far smaller": agrees when railvib's ratio exceeds this factor.
    FarBelow(f64),
    /// An upper bound: agrees when railvib's value does not exceed it.
    AtMost(f64),
    /// A range of the index: agrees when railvib's value lies in it.
    Within(f64, f64),
}

struct ItemDef {
    id: &'static str,
    section: &'static str,
    description: &'static str,
    unit: &'static str,
    paper: Option<f64>,
    paper_says: &'static str,
    claim: Claim,
    note: &'static str,
}

const WS: &str = "3.1 wheelsets";
const BOGIE: &str = "3.2 bogies";
const BODY: &str = "3.3 body";

// Notes name what moves the value between the models and the most likely reason for what
// remains; the step column gives the factors; docs/VALIDATION.md discusses each at length.
const N_FLAT: &str = "the flat moves it most: the paper's 1 mm × 20 mm dip (a pair no round wheel can be cut to) strikes about twice as hard as the 1 mm haversine, 85 mm long; the rail less (the paper's zone is about twice as stiff as the fe rail under a wheel). a = ΔF/M_a: 240 m/s² needs ΔF ≈ 420 kN";
const N_ROUGH_SPECTRUM: &str = "neither assumption closes the gap: the irregularity spectrum and band are not stated in the paper; the German spectrum has little content below 1 m, where wheelset accelerations are made";
const N_WS2: &str = "the rail moves it: the paper's zone (1.8 m) ends in stiff supports before wheelset 2, which is then reached only through the bogie, and what reaches it is wheelset 1 passing the zone's sleepers (37 Hz, as large without a flat); the continuous fe rail carries the impact 2.5 m along the rail. Neither gives the paper's 6.4";
const N_WS2_ROLL: &str = "the rail moves it: through the bogie alone wheelset 2 barely rolls; on the fe rail the impact reaches wheelset 2's left wheel along the left rail";
const N_FLOOR: &str = "the rail moves it: with the paper's zone only the body connects the bogies; railvib's fe rail carries the impact 14.5–17 m to the other bogie and adds sleeper passing (37 Hz)";
const N_LOCAL: &str = "local stacks in both models: wheelset 2 is reached only through the bogie, and the 85 mm haversine passes more to it than the 20 mm dip; the paper's local track is not described beyond its Fig. 3 (where K_b attaches, its damping)";
const N_BOGIE: &str = "same suspension (Table 1) in both models: the flat's transmission through the primary stage agrees; on the paper's zone most of bogie 1's peak remains without a flat: it is wheelset 1 passing the zone's sleepers";
const N_BOGIE_ROUGH: &str = "neither assumption closes the gap: the bogie's response to roughness is set by the spectrum below ≈ 10 m wavelength, not stated in the paper";
const N_TRAILING: &str = "the rail moves it: with the paper's zone the trailing bogie is reached only through the body and is nearly still on the even track, so any roughness multiplies it; the fe rail and its sleepers give it a floor";
const N_SPERLING: &str =
    "amplitude form, 5 s windows (docs/ANALYSIS.md); the paper's window and band are not stated";

fn item_defs() -> Vec<(ItemDef, Quantity)> {
    use Quantity::*;
    let s = |id, section, description, unit, paper, paper_says, claim, note| ItemDef {
        id,
        section,
        description,
        unit,
        paper,
        paper_says,
        claim,
        note,
    };
    vec![
        (s("ws1.even.peak_z", WS, "Wheelset 1 peak vertical acceleration, even track", "m/s²", Some(240.0), "up to 240", Claim::Value, N_FLAT), Peak(StudyTrack::Even, "wheelset1.accel_z")),
        (s("ws1.rough.peak_z", WS, "Wheelset 1 peak vertical acceleration, rough track", "m/s²", Some(288.0), "240 × 1.2 (implied)", Claim::Value, N_FLAT), Peak(StudyTrack::Rough, "wheelset1.accel_z")),
        (s("ws1.rough_factor", WS, "Wheelset 1 peak vertical acceleration, rough / even", "×", Some(1.2), "× 1.2", Claim::Increase, "neither assumption moves it: the flat's impact dominates wheelset 1 on both tracks; the spectrum (not stated in the paper) has little content below 1 m, where wheelset accelerations are made"), Factor(StudyTrack::Rough, StudyTrack::Even, "wheelset1.accel_z")),
        (s("ws2.even.peak_z", WS, "Wheelset 2 peak vertical acceleration, even track (FE rail)", "m/s²", Some(6.4), "6.4", Claim::Value, N_WS2), Peak(StudyTrack::Even, "wheelset2.accel_z")),
        (s("ws2.rough.peak_z", WS, "Wheelset 2 peak vertical acceleration, rough track", "m/s²", Some(169.0), "up to 169", Claim::Value, N_ROUGH_SPECTRUM), Peak(StudyTrack::Rough, "wheelset2.accel_z")),
        (s("ws2.rough_factor", WS, "Wheelset 2 peak vertical acceleration, rough / even", "×", Some(25.0), "× 25", Claim::Increase, "the rail moves it: on the paper's zone wheelset 2 is small on the even track (no rail path) and roughness adds to it, as in the paper; on the fe rail the impact along the rail dominates both tracks"), Factor(StudyTrack::Rough, StudyTrack::Even, "wheelset2.accel_z")),
        (s("ws2.local.peak_z", WS, "Wheelset 2 peak vertical acceleration, even track, local rail", "m/s²", Some(1.1), "1.1", Claim::Value, N_LOCAL), Peak(StudyTrack::EvenLocal, "wheelset2.accel_z")),
        (s("ws2.fe_over_local", WS, "Wheelset 2 peak vertical acceleration, FE rail / local (even track)", "×", Some(6.0), "× 6 (6.4 vs 1.1)", Claim::Increase, "the rail moves it: the paper's model, its zone against its local stacks, is within ×2 of the paper's ×6; the continuous fe rail carries the impact to wheelset 2"), Factor(StudyTrack::Even, StudyTrack::EvenLocal, "wheelset2.accel_z")),
        (s("ws1_over_ws3.even", WS, "Wheelset 1 / wheelset 3 peak vertical acceleration, even track (FE rail)", "×", Some(6.0e5), "≈ 6·10⁵", Claim::FarBelow(10.0), N_FLOOR), Ratio(StudyTrack::Even, "wheelset1.accel_z", StudyTrack::Even, "wheelset3.accel_z")),
        (s("ws1_over_ws4.even", WS, "Wheelset 1 / wheelset 4 peak vertical acceleration, even track (FE rail)", "×", Some(6.0e5), "≈ 6·10⁵", Claim::FarBelow(10.0), N_FLOOR), Ratio(StudyTrack::Even, "wheelset1.accel_z", StudyTrack::Even, "wheelset4.accel_z")),
        (s("ws1_over_ws3.local", WS, "Wheelset 1 / wheelset 3 peak vertical acceleration, even track, local rail", "×", Some(6.0e5), "≈ 6·10⁵ (rail model not stated)", Claim::FarBelow(10.0), "local stacks in both models: only the body connects the bogies"), Ratio(StudyTrack::EvenLocal, "wheelset1.accel_z", StudyTrack::EvenLocal, "wheelset3.accel_z")),
        (s("ws1.even.peak_roll", WS, "Wheelset 1 peak roll acceleration, even track", "rad/s²", Some(80.0), "≈ 100 × wheelset 2's 0.8 (implied)", Claim::Value, "a one-sided impact rolls the wheelset, ΔF·g/J_ax: it follows the vertical (the flat moves it most); the paper's own 240 m/s² implies ≈ 750 rad/s², its \"100 × wheelset 2's 0.8\" only 80"), Peak(StudyTrack::Even, "wheelset1.accel_roll")),
        (s("ws2.even.peak_roll", WS, "Wheelset 2 peak roll acceleration, even track (FE rail)", "rad/s²", Some(0.8), "≤ 0.8 (printed as m/s²)", Claim::AtMost(0.8), N_WS2_ROLL), Peak(StudyTrack::Even, "wheelset2.accel_roll")),
        (s("ws1_over_ws2.even.roll", WS, "Wheelset 1 / wheelset 2 peak roll acceleration, even track", "×", Some(100.0), "≈ 100", Claim::FarBelow(10.0), N_WS2_ROLL), Ratio(StudyTrack::Even, "wheelset1.accel_roll", StudyTrack::Even, "wheelset2.accel_roll")),
        (s("ws2.rough_factor.roll", WS, "Wheelset 2 peak roll acceleration, rough / even", "×", Some(35.0), "up to × 35", Claim::Increase, "as for the vertical: on the paper's zone wheelset 2 barely rolls on the even track, so roughness multiplies it; on the fe rail the impact along the rail dominates both tracks"), Factor(StudyTrack::Rough, StudyTrack::Even, "wheelset2.accel_roll")),
        (s("ws3.rough_factor", WS, "Wheelset 3 peak vertical acceleration, rough / even", "×", None, "(roughness raises every wheelset)", Claim::Increase, N_TRAILING), Factor(StudyTrack::Rough, StudyTrack::Even, "wheelset3.accel_z")),
        (s("ws4.rough_factor", WS, "Wheelset 4 peak vertical acceleration, rough / even", "×", None, "(roughness raises every wheelset)", Claim::Increase, N_TRAILING), Factor(StudyTrack::Rough, StudyTrack::Even, "wheelset4.accel_z")),
        (s("bogie1.even.peak_z", BOGIE, "Bogie 1 peak vertical acceleration, even track", "m/s²", Some(0.8), "up to 0.8", Claim::Value, N_BOGIE), Peak(StudyTrack::Even, "bogie1.accel_z")),
        (s("bogie2.even.peak_z", BOGIE, "Bogie 2 peak vertical acceleration, even track", "m/s²", Some(1.1e-2), "1.1·10⁻²", Claim::Value, "the rail moves it: through the body alone bogie 2 barely moves; the paper's 1.1·10⁻² is near the fe rail's, which adds the rail path"), Peak(StudyTrack::Even, "bogie2.accel_z")),
        (s("bogie1_over_bogie2.even", BOGIE, "Bogie 1 / bogie 2 peak vertical acceleration, even track", "×", Some(0.8 / 1.1e-2), "0.8 / 1.1·10⁻² (implied)", Claim::FarBelow(10.0), "the rail moves it, through bogie 2 (see above)"), Ratio(StudyTrack::Even, "bogie1.accel_z", StudyTrack::Even, "bogie2.accel_z")),
        (s("bogie1.rough.peak_z", BOGIE, "Bogie 1 peak vertical acceleration, rough track", "m/s²", Some(9.7), "9.7", Claim::Value, N_BOGIE_ROUGH), Peak(StudyTrack::Rough, "bogie1.accel_z")),
        (s("bogie1.rough_factor", BOGIE, "Bogie 1 peak vertical acceleration, rough / even", "×", Some(12.0), "× 12", Claim::Increase, N_BOGIE_ROUGH), Factor(StudyTrack::Rough, StudyTrack::Even, "bogie1.accel_z")),
        (s("bogie2.rough_factor", BOGIE, "Bogie 2 peak vertical acceleration, rough / even", "×", None, "\"increased significantly\"", Claim::Increase, N_TRAILING), Factor(StudyTrack::Rough, StudyTrack::Even, "bogie2.accel_z")),
        (s("bogie1.rough_factor.pitch", BOGIE, "Bogie 1 peak pitch acceleration, rough / even", "×", Some(7.0), "× 7", Claim::Increase, N_BOGIE_ROUGH), Factor(StudyTrack::Rough, StudyTrack::Even, "bogie1.accel_pitch")),
        (s("bogie1.rough_factor.roll", BOGIE, "Bogie 1 peak roll acceleration, rough / even", "×", Some(3.5), "× 3.5", Claim::Increase, N_BOGIE_ROUGH), Factor(StudyTrack::Rough, StudyTrack::Even, "bogie1.accel_roll")),
        (s("bogie2.even.peak_pitch", BOGIE, "Bogie 2 peak pitch acceleration, even track", "rad/s²", Some(2.0e-3), "< 2·10⁻³", Claim::AtMost(2.0e-3), "the paper's model: zero by symmetry (wheelsets 3 and 4 on identical stacks, moved only through the body); on the fe rail sleeper passing excites bogie 2 pitch through wheelsets 3 and 4 (4.17 bays apart)"), Peak(StudyTrack::Even, "bogie2.accel_pitch")),
        (s("bogie2.even.peak_roll", BOGIE, "Bogie 2 peak roll acceleration, even track", "rad/s²", Some(2.0e-3), "< 2·10⁻³", Claim::AtMost(2.0e-3), "the rail moves it: the one-sided flat's roll reaches bogie 2 along the rails of the fe track; through the body alone it stays below the bound"), Peak(StudyTrack::Even, "bogie2.accel_roll")),
        (s("body.even.peak_z", BODY, "Body peak vertical acceleration (centre), even track", "m/s²", None, "(Fig. 10a, no value in the text)", Claim::Value, "the flat barely reaches the body in either model"), Peak(StudyTrack::Even, "body.accel_z")),
        (s("body.rough.peak_z", BODY, "Body peak vertical acceleration (centre), rough track", "m/s²", None, "(Fig. 10b, no value in the text)", Claim::Value, "the body follows the roughness in both models (paper: \"accurately repeat\")"), Peak(StudyTrack::Rough, "body.accel_z")),
        (s("body.rough_factor", BODY, "Body peak vertical acceleration, rough / even", "×", None, "(the flat's oscillations \"disappear\" in the track's)", Claim::Increase, ""), Factor(StudyTrack::Rough, StudyTrack::Even, "body.accel_z")),
        (s("body.even.sperling", BODY, "Sperling's index Wz, body centre, even track", "", None, "\"very good\" (< 2)", Claim::Within(0.0, 2.0), N_SPERLING), Sperling(StudyTrack::Even)),
        (s("body.rough.sperling", BODY, "Sperling's index Wz, body centre, rough track", "", None, "approaching the passenger-car limits (2.5–3)", Claim::Within(2.0, 3.25), "the track's index in both models (the assumptions move it by < 1 %); the spectrum (not stated in the paper) would have to be rougher at 2–20 m wavelengths"), Sperling(StudyTrack::Rough)),
        (s("body.sperling_factor", BODY, "Sperling's index, rough / even", "×", Some(3.0), "nearly × 3", Claim::Increase, "set by the even-track index, which the rail and the flat move (the rough one is the track's)"), SperlingFactor),
    ]
}

/// What an item measures, on the study's tracks (the model picks the cases).
enum Quantity {
    Peak(StudyTrack, &'static str),
    /// Peak on track a / peak on track b, same channel.
    Factor(StudyTrack, StudyTrack, &'static str),
    /// Peak of channel 1 on track a / peak of channel 2 on track b.
    Ratio(StudyTrack, &'static str, StudyTrack, &'static str),
    Sperling(StudyTrack),
    SperlingFactor,
}

fn div(a: f64, b: f64) -> f64 {
    if b == 0.0 {
        f64::INFINITY
    } else {
        a / b
    }
}

impl Quantity {
    /// The tracks it reads.
    fn tracks(&self) -> Vec<StudyTrack> {
        match *self {
            Quantity::Peak(t, _) | Quantity::Sperling(t) => vec![t],
            Quantity::Factor(a, b, _) | Quantity::Ratio(a, _, b, _) => vec![a, b],
            Quantity::SperlingFactor => vec![StudyTrack::Rough, StudyTrack::Even],
        }
    }

    fn uses_rough(&self) -> bool {
        self.tracks().contains(&StudyTrack::Rough)
    }

    /// The value, with `get` giving the result on each track (`None` when one is missing).
    fn eval<'a>(&self, get: &dyn Fn(StudyTrack) -> Option<&'a CaseResult>) -> Option<f64> {
        Some(match *self {
            Quantity::Peak(t, ch) => get(t)?.peak(ch),
            Quantity::Factor(a, b, ch) => div(get(a)?.peak(ch), get(b)?.peak(ch)),
            Quantity::Ratio(a, c1, b, c2) => div(get(a)?.peak(c1), get(b)?.peak(c2)),
            Quantity::Sperling(t) => get(t)?.sperling_body(),
            Quantity::SperlingFactor => div(
                get(StudyTrack::Rough)?.sperling_body(),
                get(StudyTrack::Even)?.sperling_body(),
            ),
        })
    }

    /// The cases `model` runs for it.
    fn cases(&self, model: StudyModel) -> Option<Vec<StudyCase>> {
        self.tracks()
            .into_iter()
            .map(|t| StudyCase::of(model, t))
            .collect()
    }
}

fn agrees(claim: Claim, v: f64) -> Option<bool> {
    match claim {
        Claim::Value => None,
        Claim::Increase => Some(v > 1.0),
        Claim::FarBelow(f) => Some(v > f),
        Claim::AtMost(b) => Some(v <= b),
        Claim::Within(lo, hi) => Some(v >= lo && v < hi),
    }
}

/// The steps from the paper's model to the full model: each replaces one assumption, along
/// the two pairs of models that differ only in it (with the other assumption the paper's,
/// then railvib's).
/// A step: its id, the replacement in words, the two pairs of models it separates.
type StepDef = (&'static str, &'static str, [(StudyModel, StudyModel); 2]);

const STEPS: [StepDef; 2] = {
    use StudyModel::*;
    [
        (
            "rail",
            "rail: the paper's FE zone (paper-zone) → the continuous FE rail (fe)",
            [(Paper, PaperFe), (PaperHaversine, Full)],
        ),
        (
            "flat",
            "flat: the paper's 1 mm × 20 mm equivalent dip → the 1 mm haversine (Wu & Thompson), 85 mm",
            [(Paper, PaperHaversine), (PaperFe, Full)],
        ),
    ]
};

/// The steps of one item ([`StudyStep`]); empty when a case is missing or a value is not a
/// positive number (a factor would be meaningless).
fn steps_of(q: &Quantity, value: &dyn Fn(StudyModel) -> Option<f64>) -> Vec<StudyStep> {
    let mut steps = Vec::new();
    for (id, assumption, pairs) in STEPS {
        let mut paths: Vec<(Vec<StudyCase>, Vec<StudyCase>, StepPath)> = Vec::new();
        for (a, b) in pairs {
            let (Some(ca), Some(cb)) = (q.cases(a), q.cases(b)) else {
                return Vec::new();
            };
            if ca == cb || paths.iter().any(|(x, y, _)| *x == ca && *y == cb) {
                continue; // the assumption does not enter this item's cases, or seen
            }
            let (Some(from), Some(to)) = (value(a), value(b)) else {
                return Vec::new();
            };
            let factor = to / from;
            if !(from > 0.0 && to > 0.0 && factor.is_finite()) {
                return Vec::new();
            }
            let path = StepPath {
                from_model: a,
                to_model: b,
                from,
                to,
                factor,
            };
            paths.push((ca, cb, path));
        }
        if paths.is_empty() {
            continue;
        }
        let mean_ln = paths.iter().map(|(_, _, p)| p.factor.ln()).sum::<f64>() / paths.len() as f64;
        steps.push(StudyStep {
            id: id.into(),
            assumption: assumption.into(),
            factor: mean_ln.exp(),
            largest: false,
            paths: paths.into_iter().map(|(_, _, p)| p).collect(),
        });
    }
    let size = |s: &StudyStep| s.factor.ln().abs();
    if let Some(k) = (0..steps.len()).max_by(|&i, &j| size(&steps[i]).total_cmp(&size(&steps[j]))) {
        steps[k].largest = true;
    }
    steps
}

/// Whether `ratio` (railvib / paper) lies within ×`f` of 1: 1/f ≤ ratio ≤ f.
pub(crate) fn within(ratio: f64, f: f64) -> bool {
    ratio.is_finite() && ratio >= 1.0 / f && ratio <= f
}

/// The agreement counts of one column, from (value, paper) pairs of the items that have both.
fn agreement(column: &str, label: String, pairs: &[(f64, f64)]) -> Agreement {
    let count = |f: f64| pairs.iter().filter(|(v, p)| within(v / p, f)).count();
    Agreement {
        column: column.into(),
        label,
        compared: pairs.len(),
        within_1_5: count(1.5),
        within_2: count(2.0),
    }
}

/// The study's items from the case results (any order; the sensitivity case is optional,
/// every other case of `options` is needed), plus the flat-impact checks derived from the
/// even run. Pure: no simulation.
pub fn assemble(
    options: &StudyOptions,
    cases: &[CaseResult],
    mut checks: Vec<Check>,
) -> Result<StudyReport, StudyError> {
    let find = |c: StudyCase| cases.iter().find(|r| r.case == c);
    for c in options.cases() {
        if c != StudyCase::RoughSensitivity && find(c).is_none() {
            return Err(StudyError::MissingCase(c.id()));
        }
    }
    let on = |m: StudyModel, t: StudyTrack| StudyCase::of(m, t).and_then(find);
    let full = |t: StudyTrack| on(StudyModel::Full, t);
    let sens = find(StudyCase::RoughSensitivity);
    let mut items = Vec::new();
    for (def, q) in item_defs() {
        let v = q
            .eval(&full)
            .ok_or(StudyError::MissingCase(StudyCase::Even.id()))?;
        let vs = match sens {
            Some(s) if q.uses_rough() => q.eval(&|t| {
                if t == StudyTrack::Rough {
                    Some(s)
                } else {
                    full(t)
                }
            }),
            _ => None,
        };
        let value = |m: StudyModel| q.eval(&|t| on(m, t));
        let vp = value(StudyModel::Paper);
        let mut note = def.note.to_string();
        if def.id == "ws1.even.peak_z" {
            let e = full(StudyTrack::Even).expect("checked above");
            note = format!(
                "{note}; railvib's peak force {:.0} kN on a static {:.1} kN; flat wheel's contact point {:.0} m/s²",
                e.peak("contact.w1_left.force") / 1e3,
                e.static_load_w1_left_n / 1e3,
                e.peak(FLAT_WHEEL_CHANNEL)
            );
            if let Some(p) = on(StudyModel::Paper, StudyTrack::Even) {
                note = format!(
                    "{note}; the paper's model: peak force {:.0} kN",
                    p.peak("contact.w1_left.force") / 1e3
                );
            }
        }
        items.push(StudyItem {
            id: def.id.into(),
            section: def.section.into(),
            description: def.description.into(),
            railvib: v,
            paper_model: vp,
            paper_model_ratio: vp.zip(def.paper).map(|(v, p)| v / p),
            paper_model_agrees: vp.and_then(|v| agrees(def.claim, v)),
            steps: steps_of(&q, &value),
            railvib_sensitivity: vs,
            paper: def.paper,
            paper_says: def.paper_says.into(),
            ratio: def.paper.map(|p| v / p),
            unit: def.unit.into(),
            agrees: agrees(def.claim, v),
            note,
        });
    }
    let pairs = |value: &dyn Fn(&StudyItem) -> Option<f64>| -> Vec<(f64, f64)> {
        items.iter().filter_map(|i| value(i).zip(i.paper)).collect()
    };
    let mut agreement_counts = vec![
        agreement(
            "paper_model",
            "railvib with the paper's assumptions (presets paper, paper-rough, paper-local)".into(),
            &pairs(&|i| i.paper_model),
        ),
        agreement(
            "railvib",
            "railvib's full model".into(),
            &pairs(&|i| Some(i.railvib)),
        ),
    ];
    if let (Some(k), Some(_)) = (options.sensitivity, sens) {
        agreement_counts.push(agreement(
            "railvib_sensitivity",
            format!("railvib's full model on the {k} track (the rough-track items)"),
            &pairs(&|i| i.railvib_sensitivity),
        ));
    }
    agreement_counts.retain(|a| a.compared > 0);
    checks.extend(super::checks::impact_checks(
        full(StudyTrack::Even).expect("checked above"),
    ));
    let mut ordered: Vec<CaseResult> = Vec::new();
    for c in options.cases() {
        if let Some(r) = find(c) {
            ordered.push(r.clone());
        }
    }
    Ok(StudyReport {
        version: env!("CARGO_PKG_VERSION").to_string(),
        options: options.clone(),
        shortened: options.is_shortened(),
        cases: ordered,
        items,
        checks,
        agreement: agreement_counts,
        wall_time_s: None,
    })
}
