//! The paper's study (section 3 of Steišūnas, Bureika & Gorbunov 2019) re-run by railvib, set
//! beside the paper's numbers, plus the analytical checks of the engine, the excitations and
//! the comfort analysis. Discussion of every difference: `docs/VALIDATION.md`.
//!
//! The study is built from pure pieces so that the command line and the page can compose
//! them as they need (the page runs one case at a time in a worker):
//!
//! - [`StudyOptions`]: duration (full 10 s or [`StudyOptions::shortened`]), roughness;
//! - [`StudyCase`] and [`case_params`]: the parameters of each case — a [`StudyModel`] (the
//!   paper's model, railvib's full model, or one of the two between them that replace one
//!   of the paper's assumptions) on a [`StudyTrack`];
//! - [`run_case`]: one simulation, summarised from its report into a serializable
//!   [`CaseResult`] ([`summarize_case`] does the summary of a run made elsewhere);
//! - [`checks::analytical_checks`]: fast checks against closed forms;
//! - [`assemble`]: the [`StudyItem`]s from the case results — every comparison three ways
//!   (the paper's number, railvib with the paper's assumptions, railvib's full model), the
//!   [`StudyStep`]s that say which assumption moves it, and the [`Agreement`] counts;
//! - [`run_study`] (one thread) and [`run_study_parallel`] (native threads, the crate's job
//!   runner), [`StudyOptions::jobs`] for a browser's pool;
//! - [`render::tables`]: the tables as a model, rendered to the Markdown of `study.md` and
//!   `docs/VALIDATION.md` ([`render::document`]) and to the page's HTML;
//! - [`figures::figures`]: the figures of the page in the style of the paper's Figs. 5–11.

pub mod case;
pub mod checks;
pub mod error;
pub mod figures;
mod items;
pub mod options;
pub mod render;
pub mod report;
pub mod run;

pub use case::{
    report_options, run_case, simulate_case, summarize_case, CasePeak, CaseResult, CaseSperling,
    StudyWindow, FLAT_WHEEL_CHANNEL, STUDY_CHANNELS,
};
pub use checks::{analytical_checks, Check};
pub use error::StudyError;
pub use items::assemble;
pub use options::{case_params, StudyCase, StudyModel, StudyOptions, StudyTrack};
pub use report::{Agreement, StepPath, StudyItem, StudyReport, StudyStep};
pub use run::{run_study, run_study_parallel, StudyJob, StudyProgress, CHECKS_COST};
