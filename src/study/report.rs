//! The study's report: the cases, the paper's numbers beside railvib's, the analytical checks
//! (what `study.json` holds, and the source of `study.md` and docs/VALIDATION.md).

use super::case::CaseResult;
use super::checks::Check;
use super::options::{StudyModel, StudyOptions};
use serde::{Deserialize, Serialize};

/// The study's report: every case, every item, the analytical checks.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyReport {
    /// railvib's version.
    pub version: String,
    /// The options it was run with.
    pub options: StudyOptions,
    /// Whether the runs are shorter than the paper's 10 s.
    pub shortened: bool,
    /// One result per case, in [`StudyOptions::cases`] order.
    pub cases: Vec<CaseResult>,
    /// railvib beside the paper.
    pub items: Vec<StudyItem>,
    /// Checks against closed forms.
    pub checks: Vec<Check>,
    /// How many of the numeric comparisons fall within ×1.5 and ×2 of the paper, per column
    /// of railvib's values (the paper's model, the full model, its sensitivity).
    #[serde(default)]
    pub agreement: Vec<Agreement>,
    /// Wall time of the whole study (s), when the caller measured it (not on wasm).
    pub wall_time_s: Option<f64>,
}

/// One number of the paper set beside railvib's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyItem {
    /// Stable identifier, e.g. `ws2.rough_factor`.
    pub id: String,
    /// Paper section (`3.1 wheelsets`, `3.2 bogies`, `3.3 body`).
    pub section: String,
    /// What is compared.
    pub description: String,
    /// railvib's value: its full model ([`StudyModel::Full`]).
    pub railvib: f64,
    /// railvib's value with the paper's assumptions ([`StudyModel::Paper`]: the presets
    /// `paper`, `paper-rough`, `paper-local`); `None` when those cases were not run.
    #[serde(default)]
    pub paper_model: Option<f64>,
    /// `paper_model` / paper.
    #[serde(default)]
    pub paper_model_ratio: Option<f64>,
    /// Whether the paper's model reproduces the direction or bound of the finding (as
    /// `agrees`).
    #[serde(default)]
    pub paper_model_agrees: Option<bool>,
    /// From the paper's model to the full model, one assumption replaced at a time: what each
    /// replacement does to the value. The factors multiply to `railvib / paper_model`. Empty
    /// when the intermediate cases were not run.
    #[serde(default)]
    pub steps: Vec<StudyStep>,
    /// railvib's value with the sensitivity roughness, for items that depend on the rough
    /// track (`None` otherwise or when not run).
    pub railvib_sensitivity: Option<f64>,
    /// The paper's value, where it gives (or implies) one.
    pub paper: Option<f64>,
    /// What the paper says, as it says it (bounds, "up to", implied values).
    pub paper_says: String,
    /// railvib / paper.
    pub ratio: Option<f64>,
    /// Unit (`m/s²`, `rad/s²`, `×` for factors, `` for indices).
    pub unit: String,
    /// Whether railvib reproduces the direction or bound of the paper's finding (`None` for
    /// plain values).
    pub agrees: Option<bool>,
    /// The most likely reason for a difference (details in docs/VALIDATION.md).
    pub note: String,
}

/// One of the paper's assumptions replaced by railvib's, and what it does to an item's value.
///
/// Two assumptions separate the models (the flat, the rail), so each is replaced along two
/// paths: with the other one still the paper's, and with it already railvib's
/// ([`StepPath`]). `factor` is the geometric mean of the two paths' factors, so that the
/// factors of the steps multiply to the whole change from the paper's model to the full
/// model (the Shapley decomposition of the log-ratio; with one path, its factor).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyStep {
    /// `rail` (`paper-zone` → `fe`) or `flat` (equivalent dip → haversine).
    pub id: String,
    /// The replacement in words.
    pub assumption: String,
    /// Value after / value before, the mean over the paths.
    pub factor: f64,
    /// Whether this step changes the value most of the item's steps.
    pub largest: bool,
    /// The paths, each a pair of models that differ only in this assumption (one path when
    /// both give the same cases, as on the `local` track).
    pub paths: Vec<StepPath>,
}

/// One replacement of an assumption between two models.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StepPath {
    /// The model before.
    pub from_model: StudyModel,
    /// The model after.
    pub to_model: StudyModel,
    /// The value before.
    pub from: f64,
    /// The value after.
    pub to: f64,
    /// to / from.
    pub factor: f64,
}

/// How many of the numeric comparisons (items with a paper value) fall within ×1.5 and
/// within ×2 of the paper for one column of railvib's values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Agreement {
    /// The column: `paper_model`, `railvib` or `railvib_sensitivity` (the item's field).
    pub column: String,
    /// The column in words.
    pub label: String,
    /// Items with a paper value and a value in this column.
    pub compared: usize,
    /// Of those, how many have 1/1.5 ≤ value / paper ≤ 1.5.
    pub within_1_5: usize,
    /// Of those, how many have 1/2 ≤ value / paper ≤ 2.
    pub within_2: usize,
}
