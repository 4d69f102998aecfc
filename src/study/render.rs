//! The tables of a [`StudyReport`] — the cases, the items (railvib, paper, ratio), Sperling per
//! window, and the analytical checks — built once as a [`StudyTables`] model and rendered from
//! it: as Markdown here (`study.md` and the generated parts of `docs/VALIDATION.md`), as HTML
//! by the page (`www/validation.js`, through `wasm::study::study_tables`). The page and the
//! document therefore show the same cells.

use super::checks::Check;
use super::options::StudyModel;
use super::report::{Agreement, StudyItem, StudyReport, StudyStep};
use serde::Serialize;
use std::fmt::Write;

/// A number with three significant digits; scientific notation outside 0.01 … 10⁴.
pub fn num(v: f64) -> String {
    if v.is_nan() {
        return "–".into();
    }
    if v.is_infinite() {
        return if v > 0.0 {
            "∞".into()
        } else {
            "−∞".into()
        };
    }
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(0.01..1e4).contains(&a) {
        return format!("{v:.2e}");
    }
    let digits = (2 - a.log10().floor() as i32).max(0) as usize;
    format!("{v:.digits$}")
}

fn opt(v: Option<f64>) -> String {
    v.map_or_else(|| "–".into(), num)
}

/// A piece of a cell or a paragraph.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", content = "text", rename_all = "lowercase")]
pub enum Span {
    /// Plain text.
    Text(String),
    /// An identifier (case, channel, item id, roughness).
    Code(String),
    /// Emphasised text (a finding that differs, the shortened-study warning).
    Strong(String),
    /// A line break inside a cell.
    Break,
}

/// A cell (or a paragraph): a run of spans.
pub type Cell = Vec<Span>;

fn text(s: impl Into<String>) -> Cell {
    vec![Span::Text(s.into())]
}

fn code(s: impl Into<String>) -> Cell {
    vec![Span::Code(s.into())]
}

/// One row: a stable key (case id, item id, check id) and its cells; the first cell heads the
/// row.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Row {
    /// Stable key of the row (`even`, `ws1.even.peak_z`, `engine.static_loads`, …).
    pub key: String,
    /// The cells, one per column.
    pub cells: Vec<Cell>,
}

/// One table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Table {
    /// Stable identifier: `cases`, `items`, `sperling`, `checks`.
    pub id: &'static str,
    /// What the table shows (the page's `<caption>`).
    pub caption: String,
    /// Whether the Markdown prints the caption as a lead line (`caption:`) before the table.
    pub caption_in_markdown: bool,
    /// Column headings.
    pub columns: Vec<Cell>,
    /// The rows.
    pub rows: Vec<Row>,
}

/// Every table of a report, with the paragraphs around them.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StudyTables {
    /// The study's set-up in one paragraph (durations, roughness, version, shortened or not).
    pub intro: Cell,
    /// The agreement with the paper's numbers, one line per column of railvib's values
    /// ([`StudyReport::agreement`]).
    pub summary: Vec<Cell>,
    /// Cases, items, Sperling per window.
    pub study: Vec<Table>,
    /// The wall time of the study, when it was measured.
    pub footer: Option<Cell>,
    /// The analytical checks.
    pub checks: Table,
}

/// The tables of `r`.
pub fn tables(r: &StudyReport) -> StudyTables {
    let o = &r.options;
    let mut intro = text(format!("Runs of {} s", num(o.duration_s)));
    if r.shortened {
        intro.push(Span::Text(" (".into()));
        intro.push(Span::Strong("shortened study".into()));
        intro.push(Span::Text(", not the paper's 10 s)".into()));
    }
    intro.push(Span::Text(format!(
        ", peaks over {}–{} s (every time step where tracked); Table 1 car at 80 km/h; rough track ",
        num(o.settle_s),
        num(o.duration_s)
    )));
    intro.push(Span::Code(o.rough.to_string()));
    intro.push(Span::Text(format!(" (seed {})", o.seed)));
    if let Some(k) = o.sensitivity {
        intro.push(Span::Text(", sensitivity ".into()));
        intro.push(Span::Code(k.to_string()));
    }
    intro.push(Span::Text(
        ". Every comparison three ways: the paper's number; railvib with the paper's assumptions (the presets "
            .into(),
    ));
    for (k, name) in ["paper", "paper-rough", "paper-local"].iter().enumerate() {
        if k > 0 {
            intro.push(Span::Text(", ".into()));
        }
        intro.push(Span::Code((*name).into()));
    }
    intro.push(Span::Text(format!(
        "); railvib's full model; and what each of the two assumptions that separate them (the rail, the flat) does to the value. railvib {}.",
        r.version
    )));

    let summary = r.agreement.iter().map(agreement_line).collect();

    let cases = Table {
        id: "cases",
        caption: "The cases: Table 1 car, 80 km/h, 1 mm flat on wheelset 1 left; the paper's model, railvib's full model and the two models between them".into(),
        caption_in_markdown: false,
        columns: ["case", "model", "track", "flat", "Sperling Wz (body)", "rating"]
            .map(text)
            .to_vec(),
        rows: r
            .cases
            .iter()
            .map(|c| {
                let sp = c.sperling.get("body.accel_z");
                Row {
                    key: c.case.id().into(),
                    cells: vec![
                        code(c.case.id()),
                        text(c.case.model().label()),
                        text(&c.track),
                        text(&c.flat),
                        text(sp.map_or("–".into(), |x| num(x.overall))),
                        text(sp.map_or("–", |x| x.rating.as_str())),
                    ],
                }
            })
            .collect(),
    };

    let sens_label = o.sensitivity.map_or_else(
        || text("sensitivity"),
        |k| vec![Span::Text("railvib, ".into()), Span::Code(k.to_string())],
    );
    let mut columns: Vec<Cell> = [
        "§",
        "item",
        "unit",
        "paper",
        "paper says",
        "railvib, paper's model",
        "ratio",
        "railvib, full model",
        "ratio",
        "paper's model → full model: factor of each assumption",
    ]
    .map(text)
    .to_vec();
    columns.push(sens_label);
    columns.extend(["direction (paper's model / full)", "note"].map(text));
    let items = Table {
        id: "items",
        caption: "The paper's numbers (section 3) beside railvib with the paper's assumptions and railvib's full model: the ratios to the paper, what replacing each assumption does, the most likely reason for a difference".into(),
        caption_in_markdown: false,
        columns,
        rows: r.items.iter().map(item_row).collect(),
    };

    let mut sperling_rows = Vec::new();
    for c in &r.cases {
        for (ch, sp) in &c.sperling {
            let w: Vec<String> = sp
                .windows
                .iter()
                .map(|w| {
                    format!(
                        "{}–{} s: {}",
                        num(w.start_s),
                        num(w.start_s + sp.window_s),
                        num(w.value)
                    )
                })
                .collect();
            sperling_rows.push(Row {
                key: format!("{}/{ch}", c.case.id()),
                cells: vec![
                    code(c.case.id()),
                    code(ch),
                    text(num(sp.window_s)),
                    text(w.join("; ")),
                    text(num(sp.overall)),
                ],
            });
        }
    }
    let sperling = Table {
        id: "sperling",
        caption: "Sperling's index of the body per window (amplitude form, vertical)".into(),
        caption_in_markdown: true,
        columns: ["case", "channel", "window (s)", "Wz per window", "overall"]
            .map(text)
            .to_vec(),
        rows: sperling_rows,
    };

    StudyTables {
        intro,
        summary,
        study: vec![cases, items, sperling],
        footer: r
            .wall_time_s
            .map(|t| text(format!("Wall time of the study: {t:.1} s."))),
        checks: checks_table(&r.checks),
    }
}

/// Whether the direction of a finding holds, as a cell's spans.
fn direction(a: Option<bool>) -> Vec<Span> {
    match a {
        Some(true) => vec![Span::Text("holds".into())],
        Some(false) => vec![Span::Strong("differs".into())],
        None => vec![Span::Text("–".into())],
    }
}

/// What the other assumption is along a path of a step (`with the dip`, `on fe`, …).
fn path_context(step: &str, from: StudyModel) -> &'static str {
    match (step, from) {
        ("rail", StudyModel::Paper) => "with the dip",
        ("rail", _) => "with the haversine",
        (_, StudyModel::Paper) => "on paper-zone",
        _ => "on fe",
    }
}

/// The steps of an item: `rail × f (× a with the dip, × b with the haversine); flat × …`,
/// the largest in bold.
fn steps_cell(steps: &[StudyStep]) -> Cell {
    let mut cell = Vec::new();
    for (k, s) in steps.iter().enumerate() {
        if k > 0 {
            cell.push(Span::Text("; ".into()));
        }
        let head = format!("{} × {}", s.id, num(s.factor));
        cell.push(if s.largest && steps.len() > 1 {
            Span::Strong(head)
        } else {
            Span::Text(head)
        });
        if s.paths.len() > 1 {
            let paths: Vec<String> = s
                .paths
                .iter()
                .map(|p| format!("× {} {}", num(p.factor), path_context(&s.id, p.from_model)))
                .collect();
            cell.push(Span::Text(format!(" ({})", paths.join(", "))));
        }
    }
    if cell.is_empty() {
        cell.push(Span::Text("–".into()));
    }
    cell
}

fn item_row(i: &StudyItem) -> Row {
    let mut dir = direction(i.paper_model_agrees);
    dir.push(Span::Text(" / ".into()));
    dir.extend(direction(i.agrees));
    if i.agrees.is_none() && i.paper_model_agrees.is_none() {
        dir = text("");
    }
    Row {
        key: i.id.clone(),
        cells: vec![
            text(i.section.split(' ').next().unwrap_or("")),
            vec![
                Span::Text(i.description.clone()),
                Span::Break,
                Span::Code(i.id.clone()),
            ],
            text(&i.unit),
            text(opt(i.paper)),
            text(&i.paper_says),
            text(opt(i.paper_model)),
            text(opt(i.paper_model_ratio)),
            text(num(i.railvib)),
            text(opt(i.ratio)),
            steps_cell(&i.steps),
            text(opt(i.railvib_sensitivity)),
            dir,
            text(&i.note),
        ],
    }
}

/// One line of the agreement summary: `label: n of the N numeric comparisons within ×1.5 of
/// the paper, m within ×2.`
pub fn agreement_line(a: &Agreement) -> Cell {
    vec![
        Span::Strong(a.label.clone()),
        Span::Text(format!(
            ": {} of the {} numeric comparisons within ×1.5 of the paper, {} within ×2.",
            a.within_1_5, a.compared, a.within_2
        )),
    ]
}

/// The analytical checks as a table.
pub fn checks_table(checks: &[Check]) -> Table {
    Table {
        id: "checks",
        caption: "Analytical checks of the engine, the excitations and the comfort analysis: case, expected, railvib, error, source".into(),
        caption_in_markdown: false,
        columns: [
            "group", "case", "expected", "railvib", "error", "accepted", "unit", "source", "test",
        ]
        .map(text)
        .to_vec(),
        rows: checks
            .iter()
            .map(|c| Row {
                key: c.id.clone(),
                cells: vec![
                    text(&c.group),
                    text(&c.case),
                    text(num(c.expected)),
                    text(num(c.railvib)),
                    text(format!(
                        "{:+.2e} {}",
                        c.error,
                        if c.passes { "✓" } else { "✗" }
                    )),
                    text(format!("±{}", num(c.tolerance))),
                    text(&c.unit),
                    text(&c.source),
                    text(&c.test),
                ],
            })
            .collect(),
    }
}

/// Markdown of a run of spans (inside a table cell: `|` escaped).
fn md_spans(spans: &[Span]) -> String {
    let mut s = String::new();
    for span in spans {
        match span {
            Span::Text(t) => s.push_str(&t.replace('|', "\\|")),
            Span::Code(t) => {
                let _ = write!(s, "`{t}`");
            }
            Span::Strong(t) => {
                let _ = write!(s, "**{t}**");
            }
            Span::Break => s.push_str(" <br>"),
        }
    }
    s
}

/// A table in Markdown (without its caption).
fn md_table(t: &Table) -> String {
    let mut s = String::new();
    let head: Vec<String> = t.columns.iter().map(|c| md_spans(c)).collect();
    let _ = writeln!(s, "| {} |", head.join(" | "));
    let _ = writeln!(s, "|{}", "---|".repeat(t.columns.len()));
    for r in &t.rows {
        let cells: Vec<String> = r.cells.iter().map(|c| md_spans(c)).collect();
        let _ = writeln!(s, "| {} |", cells.join(" | "));
    }
    s
}

/// The study part in Markdown: cases, items, Sperling per window.
pub fn markdown(r: &StudyReport) -> String {
    let t = tables(r);
    let mut s = String::new();
    let _ = writeln!(s, "{}\n", md_spans(&t.intro));
    if !t.summary.is_empty() {
        for line in &t.summary {
            let _ = writeln!(s, "- {}", md_spans(line));
        }
        s.push('\n');
    }
    for (k, table) in t.study.iter().enumerate() {
        if k > 0 {
            s.push('\n');
        }
        if table.caption_in_markdown {
            let _ = writeln!(s, "{}:\n", table.caption);
        }
        s.push_str(&md_table(table));
    }
    if let Some(f) = &t.footer {
        let _ = writeln!(s, "\n{}", md_spans(f));
    }
    s
}

/// The analytical checks as a Markdown table.
pub fn checks_markdown(checks: &[Check]) -> String {
    md_table(&checks_table(checks))
}

/// `study.md`: the study part and the checks, each between the markers that
/// `pkg-scripts/validation.sh` replaces in `docs/VALIDATION.md`
/// (`<!-- study:begin -->` … `<!-- study:end -->`, `<!-- checks:begin -->` … `<!-- checks:end -->`).
pub fn document(r: &StudyReport) -> String {
    format!(
        "<!-- study:begin -->\n{}<!-- study:end -->\n\n<!-- checks:begin -->\n{}<!-- checks:end -->\n",
        markdown(r),
        checks_markdown(&r.checks)
    )
}
