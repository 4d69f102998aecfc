//! Charts of a map, drawn with plotters on a canvas (main thread) or as SVG text:
//!
//! - the **depot chart**: the permissible speed against the varied parameter, a step line
//!   (between two swept values the lower of the two), each point coloured by the limit that
//!   binds and the limit named along the line, with the rules in service as reference lines
//!   (a vertical line where a rule's band begins, a horizontal one at a speed it allows);
//! - a **heat map** of each quantity (peak force, dynamic factor, Sperling) over speed × the
//!   varied parameter, with the limit's contour and, on the force map, the wheel impact load
//!   detectors' thresholds; the permissible speed of each value marked.
//!
//! The data is the `result` of `mapAssemble` (the core's `MapResult`).

use super::chart::{curve_colour, decimals, draw_err, rgb, svg_document, tick, Surface, Theme};
use super::hook;
use crate::analysis::contour::contour_segments;
use crate::palette;
use crate::sweep::{
    BandKind, LimitKind, Limits, MapAxis, Metrics, RuleOnAxis, SpeedRow, VaryValue,
};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use serde::{Deserialize, Serialize};
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

const LIMIT: RGBColor = RGBColor(0xB3, 0x26, 0x1E);
const RAILVIB: RGBColor = RGBColor(0x00, 0x72, 0xB2);

/// One chart of a map.
#[derive(Clone, Copy, Serialize)]
struct MapChartDef {
    id: &'static str,
    /// What the chart shows (the page adds the varied field's label).
    title: &'static str,
    #[serde(skip)]
    heat: Option<Heat>,
}

#[derive(Clone, Copy)]
struct Heat {
    limit: LimitKind,
    /// Shown value = row value × scale.
    scale: f64,
    unit: &'static str,
    name: &'static str,
}

const CHARTS: [MapChartDef; 4] = [
    MapChartDef {
        id: "depot",
        title: "Depot chart: the permissible speed",
        heat: None,
    },
    MapChartDef {
        id: "heat-force",
        title: "Peak wheel–rail force of the flat wheel over speed",
        heat: Some(Heat {
            limit: LimitKind::WheelRailForce,
            scale: 1e-3,
            unit: "kN",
            name: "Peak force",
        }),
    },
    MapChartDef {
        id: "heat-dynamic-factor",
        title: "Dynamic factor (peak / static wheel load) over speed",
        heat: Some(Heat {
            limit: LimitKind::DynamicFactor,
            scale: 1.0,
            unit: "",
            name: "Dynamic factor",
        }),
    },
    MapChartDef {
        id: "heat-sperling",
        title: "Sperling's Wz of the car body over speed",
        heat: Some(Heat {
            limit: LimitKind::Sperling,
            scale: 1.0,
            unit: "",
            name: "Wz",
        }),
    },
];

/// The part of a map result the charts read (the rest of the object is ignored).
#[derive(Deserialize)]
struct Data {
    axes: Vec<MapAxis>,
    limits: Limits,
    points: Vec<PointData>,
    #[serde(default)]
    rules: Vec<RuleOnAxis>,
}

#[derive(Deserialize)]
struct PointData {
    values: Vec<VaryValue>,
    permissible_speed_km_per_h: Option<f64>,
    binding_limit: Option<LimitKind>,
    rows: Vec<SpeedRow>,
}

/// The map's charts, in page order: `[{id, title}]`.
#[wasm_bindgen(js_name = mapCharts)]
pub fn map_charts() -> Result<JsValue, JsError> {
    hook();
    super::to_js(&CHARTS.to_vec())
}

fn chart_def(id: &str) -> Result<MapChartDef, JsError> {
    CHARTS
        .iter()
        .find(|c| c.id == id)
        .copied()
        .ok_or_else(|| JsError::new(&format!("no map chart `{id}`")))
}

fn read(result: JsValue) -> Result<Data, JsError> {
    let d: Data = serde_wasm_bindgen::from_value(result)
        .map_err(|e| JsError::new(&format!("not a map result: {e}")))?;
    if d.axes.is_empty() || d.points.is_empty() {
        return Err(JsError::new("the map has no points"));
    }
    Ok(d)
}

/// The position of value `v` of `axis` on a chart: the number in the display unit, or the
/// option's index for a choice.
fn position(axis: &MapAxis, v: &VaryValue) -> f64 {
    match v.as_f64() {
        Some(x) => x * axis.display_scale,
        None => axis.values.iter().position(|o| o == v).unwrap_or(0) as f64,
    }
}

fn is_choice(axis: &MapAxis) -> bool {
    axis.values.iter().any(|v| v.as_f64().is_none())
}

fn axis_title(axis: &MapAxis) -> String {
    if axis.display_unit.is_empty() {
        axis.label.clone()
    } else {
        format!("{} ({})", axis.label, axis.display_unit)
    }
}

/// The points of the first axis's slice: all of them for one varied parameter, those at the
/// second parameter's `k`-th value for two.
fn slice(d: &Data, k: usize) -> Vec<&PointData> {
    match d.axes.get(1) {
        None => d.points.iter().collect(),
        Some(second) => d
            .points
            .iter()
            .filter(|p| p.values.get(1) == second.values.get(k))
            .collect(),
    }
}

/// Ticks of a chart's axis: numbers with `decimals` digits, or the options of a choice axis.
fn axis_ticks(axis: &MapAxis, v: f64, decimals: usize) -> String {
    if is_choice(axis) {
        let k = v.round();
        if (v - k).abs() < 1e-6 && k >= 0.0 {
            return axis
                .values
                .get(k as usize)
                .map(VaryValue::text)
                .unwrap_or_default();
        }
        return String::new();
    }
    tick(v, decimals)
}

/// The range of the axis positions with a margin (half a category for a choice).
fn axis_range(axis: &MapAxis) -> (f64, f64) {
    if is_choice(axis) {
        return (-0.5, axis.values.len() as f64 - 0.5);
    }
    let xs: Vec<f64> = axis.values.iter().map(|v| position(axis, v)).collect();
    let (lo, hi) = (xs[0], *xs.last().unwrap_or(&xs[0]));
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        0.1 * lo.abs().max(1.0)
    };
    (lo - pad, hi + pad)
}

fn binding_colour(b: Option<LimitKind>) -> RGBColor {
    match b {
        Some(LimitKind::WheelRailForce) => rgb(palette::VERMILLION),
        Some(LimitKind::DynamicFactor) => rgb(palette::REDDISH_PURPLE),
        Some(LimitKind::Sperling) => rgb(palette::BLUISH_GREEN),
        Some(LimitKind::ContactLossTime) => rgb(palette::ORANGE),
        None => rgb(palette::BLACK),
    }
}

fn binding_name(b: Option<LimitKind>) -> &'static str {
    match b {
        Some(LimitKind::WheelRailForce) => "force",
        Some(LimitKind::DynamicFactor) => "dynamic factor",
        Some(LimitKind::Sperling) => "Sperling",
        Some(LimitKind::ContactLossTime) => "contact loss",
        None => "none binds",
    }
}

/// The colour of rule `k` of a chart (the railvib curve keeps the first).
fn rule_colour(k: usize) -> RGBColor {
    curve_colour(k % 7 + 1)
}

type Legend = Vec<(String, ShapeStyle, LegendMark)>;

#[derive(Clone, Copy, PartialEq)]
enum LegendMark {
    Line,
    Dashed,
    Dot,
    /// The heat maps' marker of the permissible speed (a white ring round a black dot).
    Ring,
    Text(u8),
    /// No mark: a note.
    Note,
}

/// Draws a legend in `area`, one entry a line (label, stroke, mark).
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    theme: Theme,
    entries: &Legend,
) -> Result<(), JsError>
where
    DB::ErrorType: 'static,
{
    let line_h = theme.px(14.0) as i32;
    let pad = theme.px(6.0) as i32;
    let icon = theme.px(22.0) as i32;
    let style = theme
        .font(10.5)
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    for (k, (text, stroke, mark)) in entries.iter().enumerate() {
        let y = pad + line_h * k as i32 + line_h / 2;
        let x = theme.px(10.0) as i32;
        match mark {
            LegendMark::Line => area
                .draw(&PathElement::new(vec![(x, y), (x + icon, y)], *stroke))
                .map_err(draw_err)?,
            LegendMark::Dashed => {
                // On a grey ground, so that a white line shows.
                area.draw(&Rectangle::new(
                    [
                        (x - 2, y - line_h / 2 + 2),
                        (x + icon + 2, y + line_h / 2 - 2),
                    ],
                    RGBColor(0x9a, 0x9a, 0x9a).filled(),
                ))
                .map_err(draw_err)?;
                let d = icon / 3;
                area.draw(&PathElement::new(vec![(x, y), (x + d, y)], *stroke))
                    .map_err(draw_err)?;
                area.draw(&PathElement::new(
                    vec![(x + 2 * d, y), (x + icon, y)],
                    *stroke,
                ))
                .map_err(draw_err)?;
            }
            LegendMark::Dot => area
                .draw(&Circle::new(
                    (x + icon / 2, y),
                    theme.px(4.0) as i32,
                    stroke.color.filled(),
                ))
                .map_err(draw_err)?,
            LegendMark::Text(n) => area
                .draw(&Text::new(
                    format!("{n}"),
                    (x + icon / 2, y),
                    theme
                        .font(10.5)
                        .color(&stroke.color)
                        .pos(Pos::new(HPos::Center, VPos::Center)),
                ))
                .map_err(draw_err)?,
            LegendMark::Ring => {
                let c = (x + icon / 2, y);
                area.draw(&Circle::new(c, theme.px(5.0) as i32, BLACK.stroke_width(1)))
                    .map_err(draw_err)?;
                area.draw(&Circle::new(c, theme.px(2.0) as i32, BLACK.filled()))
                    .map_err(draw_err)?;
            }
            LegendMark::Note => {}
        }
        area.draw(&Text::new(text.clone(), (x + icon + pad, y), style.clone()))
            .map_err(draw_err)?;
    }
    Ok(())
}

/// The legend with every entry that is wider than `area` broken at spaces into lines, the
/// continuation lines without a mark (so that no text is cut at a phone's edge).
fn wrap_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    theme: Theme,
    entries: Legend,
) -> Legend {
    let (w, _) = area.dim_in_pixel();
    let room = w.saturating_sub(theme.px(10.0) + theme.px(22.0) + 2 * theme.px(6.0));
    // 0.6 em a character (a little wider than sans-serif's mean), the same on every backend.
    let em = theme.font(10.5).get_size();
    let width = |t: &str| (0.6 * em * t.chars().count() as f64) as u32;
    let mut out = Legend::new();
    for (text, stroke, mark) in entries {
        let mut line = String::new();
        let mut first = true;
        for word in text.split(' ') {
            let longer = if line.is_empty() {
                word.to_string()
            } else {
                format!("{line} {word}")
            };
            if !line.is_empty() && width(&longer) > room {
                let m = if first { mark } else { LegendMark::Note };
                out.push((std::mem::take(&mut line), stroke, m));
                first = false;
                line = format!("  {word}");
            } else {
                line = longer;
            }
        }
        out.push((line, stroke, if first { mark } else { LegendMark::Note }));
    }
    out
}

/// The height a legend of `n` entries takes, px.
fn legend_height(theme: Theme, n: usize) -> u32 {
    theme.px(14.0) * n as u32 + theme.px(12.0)
}

fn kmh(v: f64) -> String {
    let r = (v * 10.0).round() / 10.0;
    format!("{r} km/h")
}

fn draw_depot<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    theme: Theme,
    d: &Data,
) -> Result<(), JsError>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(draw_err)?;
    let axis = &d.axes[0];
    let rules: Vec<&RuleOnAxis> = d.rules.iter().filter(|r| r.axis == axis.path).collect();
    let series = d.axes.get(1).map_or(1, |a| a.values.len());
    let top = d
        .points
        .iter()
        .flat_map(|p| p.rows.last().map(|r| r.speed_km_per_h))
        .fold(0.0, f64::max);
    let (x0, x1) = axis_range(axis);
    let rule_top = rules
        .iter()
        .flat_map(|r| r.bands.iter().filter_map(|b| b.max_speed_km_per_h))
        .fold(0.0, f64::max);
    let ymax = 1.15 * top.max(rule_top).max(10.0);

    // The legend: railvib's line, the binding limits that occur, each rule.
    let mut legend: Legend = Vec::new();
    let line = RAILVIB.stroke_width(theme.px(2.5));
    if series == 1 {
        legend.push((
            "railvib: permissible speed (between swept values the lower of the two)".into(),
            line,
            LegendMark::Line,
        ));
        let mut seen: Vec<Option<LimitKind>> = Vec::new();
        for p in &d.points {
            if !seen.contains(&p.binding_limit) {
                seen.push(p.binding_limit);
            }
        }
        for b in seen {
            let text = match b {
                Some(k) => format!("{} binds first ({})", k.label(), binding_name(Some(k))),
                None => "no limit binds in the sweep (a lower bound)".into(),
            };
            legend.push((text, binding_colour(b).stroke_width(1), LegendMark::Dot));
        }
    } else if let Some(second) = d.axes.get(1) {
        for (k, v) in second.values.iter().enumerate() {
            let shown = match v.as_f64() {
                Some(x) => format!(
                    "{} {}",
                    (x * second.display_scale * 1e9).round() / 1e9,
                    second.display_unit
                ),
                None => v.text(),
            };
            legend.push((
                format!("railvib at {} = {shown}", second.label),
                curve_colour(k).stroke_width(theme.px(2.5)),
                LegendMark::Line,
            ));
        }
    }
    for (k, r) in rules.iter().enumerate() {
        let placed = if r.quantity.noun() == "depth" && axis.path.ends_with("length_m")
            || r.quantity.noun() == "length" && axis.path.ends_with("depth_m")
        {
            format!(" — {} placed by the flat's shape", r.quantity.noun())
        } else {
            String::new()
        };
        legend.push((
            format!("[{}] {}{placed}", r.confidence, r.label),
            rule_colour(k).stroke_width(theme.px(1.5)),
            LegendMark::Text((k + 1) as u8),
        ));
    }
    let legend = wrap_legend(&root, theme, legend);
    let (_, h) = root.dim_in_pixel();
    let lh = legend_height(theme, legend.len()).min(h / 2);
    let (plot, legend_area) = root.split_vertically(h - lh);

    let xd = decimals(x1 - x0);
    let mut chart = ChartBuilder::on(&plot)
        .caption(
            format!("Permissible speed against {}", axis.label.to_lowercase()),
            theme.font(14.0),
        )
        .margin(theme.px(8.0))
        .x_label_area_size(theme.px(36.0))
        .y_label_area_size(theme.px(48.0))
        .build_cartesian_2d(x0..x1, 0.0..ymax)
        .map_err(draw_err)?;
    chart
        .configure_mesh()
        .x_desc(axis_title(axis))
        .y_desc("Permissible speed (km/h)")
        .label_style(theme.font(11.0))
        .axis_desc_style(theme.font(11.0))
        .x_labels(if is_choice(axis) {
            axis.values.len() * 2 + 1
        } else {
            8
        })
        .y_labels(8)
        .x_label_formatter(&|v| axis_ticks(axis, *v, xd))
        .y_label_formatter(&|v| tick(*v, 0))
        .max_light_lines(1)
        .light_line_style(RGBColor(0xf0, 0xf0, 0xf0))
        .bold_line_style(RGBColor(0xd8, 0xd8, 0xd8))
        .draw()
        .map_err(draw_err)?;

    // The rules: a line where each band begins, a segment at each speed a band allows.
    let tag_style = |c: RGBColor| {
        theme
            .font(10.0)
            .color(&c)
            .pos(Pos::new(HPos::Left, VPos::Top))
    };
    for (k, r) in rules.iter().enumerate() {
        let c = rule_colour(k);
        let style = c.stroke_width(theme.px(1.5));
        for (i, b) in r.bands.iter().enumerate() {
            let from = b.from_on_axis * axis.display_scale;
            let to = r
                .bands
                .get(i + 1)
                .map_or(x1, |n| n.from_on_axis * axis.display_scale)
                .min(x1);
            if !from.is_finite() {
                continue;
            }
            if b.from > 0.0 && from > x0 && from < x1 {
                chart
                    .draw_series(DashedLineSeries::new(
                        [(from, 0.0), (from, ymax)],
                        theme.px(5.0),
                        theme.px(4.0),
                        style,
                    ))
                    .map_err(draw_err)?;
                chart
                    .draw_series(std::iter::once(Text::new(
                        format!("{}", k + 1),
                        (from, ymax * (0.985 - 0.045 * (k % 4) as f64)),
                        tag_style(c),
                    )))
                    .map_err(draw_err)?;
            }
            let speed = match b.kind {
                BandKind::SpeedLimit => b.max_speed_km_per_h,
                BandKind::DoNotMove => Some(0.0),
                _ => None,
            };
            if let Some(v) = speed {
                let (a, z) = (from.max(x0), to);
                if z > a {
                    chart
                        .draw_series(DashedLineSeries::new(
                            [(a, v), (z, v)],
                            theme.px(7.0),
                            theme.px(3.0),
                            c.stroke_width(theme.px(2.0)),
                        ))
                        .map_err(draw_err)?;
                    chart
                        .draw_series(std::iter::once(Text::new(
                            format!("{}", k + 1),
                            (a, v + 0.012 * ymax),
                            theme
                                .font(10.0)
                                .color(&c)
                                .pos(Pos::new(HPos::Left, VPos::Bottom)),
                        )))
                        .map_err(draw_err)?;
                }
            }
        }
    }

    // railvib: the step line, its points coloured by the binding limit, the limit named.
    for s in 0..series {
        let pts = slice(d, s);
        let xy: Vec<(f64, Option<f64>, Option<LimitKind>)> = pts
            .iter()
            .map(|p| {
                (
                    position(axis, &p.values[0]),
                    p.permissible_speed_km_per_h,
                    p.binding_limit,
                )
            })
            .collect();
        let level = |v: Option<f64>| v.unwrap_or(0.0);
        let mut path: Vec<(f64, f64)> = Vec::new();
        for (i, &(x, v, _)) in xy.iter().enumerate() {
            if i == 0 {
                path.push((x, level(v)));
                continue;
            }
            let (px, pv, _) = xy[i - 1];
            let low = level(pv).min(level(v));
            path.push((px, low));
            path.push((x, low));
            path.push((x, level(v)));
        }
        let colour = if series == 1 {
            RAILVIB
        } else {
            curve_colour(s)
        };
        chart
            .draw_series(LineSeries::new(path, colour.stroke_width(theme.px(2.5))))
            .map_err(draw_err)?;
        let r = theme.px(4.5) as i32;
        for &(x, v, b) in &xy {
            let c = if series == 1 {
                binding_colour(b)
            } else {
                colour
            };
            match v {
                Some(v) => chart
                    .draw_series(std::iter::once(Circle::new((x, v), r, c.filled())))
                    .map_err(draw_err)?,
                None => chart
                    .draw_series(std::iter::once(Circle::new((x, 0.0), r, c.stroke_width(2))))
                    .map_err(draw_err)?,
            };
        }
        // The binding limit along the line: once per run of the same limit, at its middle.
        if series == 1 {
            let mut start = 0;
            for i in 1..=xy.len() {
                if i == xy.len() || xy[i].2 != xy[start].2 {
                    let mid = (xy[start].0 + xy[i - 1].0) / 2.0;
                    // Just above the line where the label stands: a lone point's own level,
                    // else the step line's at the middle of the run.
                    let v = if i - start == 1 {
                        level(xy[start].1)
                    } else {
                        xy[start..i]
                            .windows(2)
                            .find(|w| w[0].0 <= mid && mid <= w[1].0)
                            .map_or(level(xy[start].1), |w| level(w[0].1).min(level(w[1].1)))
                    };
                    let text = match xy[start].2 {
                        Some(k) => format!("{} binds", binding_name(Some(k))),
                        None => "no limit binds".into(),
                    };
                    // Near an end of the axis the label runs inwards, so that no edge cuts it.
                    let at = (mid - x0) / (x1 - x0);
                    let hpos = if at < 0.2 {
                        HPos::Left
                    } else if at > 0.8 {
                        HPos::Right
                    } else {
                        HPos::Center
                    };
                    chart
                        .draw_series(std::iter::once(Text::new(
                            text,
                            (mid, v + 0.04 * ymax),
                            theme
                                .font(11.0)
                                .color(&binding_colour(xy[start].2))
                                .pos(Pos::new(hpos, VPos::Bottom)),
                        )))
                        .map_err(draw_err)?;
                    start = i;
                }
            }
        }
        // The speed at each point.
        for &(x, v, _) in &xy {
            if let Some(v) = v {
                chart
                    .draw_series(std::iter::once(Text::new(
                        kmh(v),
                        (x, v - 0.015 * ymax),
                        theme
                            .font(9.5)
                            .color(&RGBColor(0x40, 0x40, 0x40))
                            .pos(Pos::new(HPos::Center, VPos::Top)),
                    )))
                    .map_err(draw_err)?;
            }
        }
    }
    draw_legend(&legend_area, theme, &legend)?;
    root.present().map_err(draw_err)?;
    Ok(())
}

/// Edges of cells centred on sorted `centres` (midway between neighbours, half a spacing
/// beyond the ends).
fn edges(centres: &[f64]) -> Vec<f64> {
    let n = centres.len();
    if n == 1 {
        let w = 0.5 * centres[0].abs().max(1.0) * 0.1;
        return vec![centres[0] - w, centres[0] + w];
    }
    let mut e = Vec::with_capacity(n + 1);
    e.push(centres[0] - 0.5 * (centres[1] - centres[0]));
    for w in centres.windows(2) {
        e.push(0.5 * (w[0] + w[1]));
    }
    e.push(centres[n - 1] + 0.5 * (centres[n - 1] - centres[n - 2]));
    e
}

fn heat_value(h: &Heat, m: &Metrics) -> Option<f64> {
    h.limit
        .value(m)
        .map(|v| v * h.scale)
        .filter(|v| v.is_finite())
}

fn draw_heat<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    theme: Theme,
    d: &Data,
    def: &MapChartDef,
    h: &Heat,
) -> Result<(), JsError>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(draw_err)?;
    let axis = &d.axes[0];
    let pts = slice(d, 0);
    let speeds: Vec<f64> = pts[0].rows.iter().map(|r| r.speed_km_per_h).collect();
    let ys: Vec<f64> = pts.iter().map(|p| position(axis, &p.values[0])).collect();
    let z: Vec<Vec<Option<f64>>> = pts
        .iter()
        .map(|p| p.rows.iter().map(|r| heat_value(h, &r.max)).collect())
        .collect();
    let finite: Vec<f64> = z.iter().flatten().flatten().copied().collect();
    let (mut lo, mut hi) = finite
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    if !(lo.is_finite() && hi.is_finite()) {
        (lo, hi) = (0.0, 1.0);
    }
    if hi <= lo {
        hi = lo + 1.0;
    }
    let limit = d.limits.get(h.limit).map(|v| v * h.scale);
    let force_rules: Vec<&RuleOnAxis> = if h.limit == LimitKind::WheelRailForce {
        d.rules
            .iter()
            .filter(|r| r.axis == "peak_force_n")
            .collect()
    } else {
        Vec::new()
    };

    let mut legend: Legend = Vec::new();
    let limit_style = LIMIT.stroke_width(theme.px(3.0));
    if let Some(l) = limit {
        legend.push((
            format!(
                "the {} limit, {} (its contour: above it to the upper right)",
                h.limit.label(),
                if h.unit.is_empty() {
                    format!("{l}")
                } else {
                    format!("{l} {}", h.unit)
                }
            ),
            limit_style,
            LegendMark::Line,
        ));
    }
    legend.push((
        "railvib's permissible speed at each value".into(),
        BLACK.stroke_width(1),
        LegendMark::Ring,
    ));
    let mut thresholds: Vec<(f64, RGBColor, String)> = Vec::new();
    for (k, r) in force_rules.iter().enumerate() {
        let c = [
            RGBColor(0x00, 0x00, 0x00),
            RGBColor(0xff, 0xff, 0xff),
            rgb(palette::REDDISH_PURPLE),
        ][k % 3];
        let levels: Vec<_> = r.bands.iter().filter(|b| b.from > 0.0).collect();
        for b in &levels {
            let v = b.from * h.scale;
            thresholds.push((v, c, format!("{v:.0} kN")));
            let action = if levels.len() > 1 {
                format!(": {}", b.action)
            } else {
                String::new()
            };
            legend.push((
                format!("[{}] {:.1} kN — {}{action}", r.confidence, v, r.label),
                c.stroke_width(theme.px(2.0)),
                LegendMark::Dashed,
            ));
        }
    }
    if !force_rules.is_empty() {
        legend.push((
            "detector readings are filtered and averaged; the model's peak is not: indicative"
                .into(),
            WHITE.stroke_width(0),
            LegendMark::Note,
        ));
    }
    let legend = wrap_legend(&root, theme, legend);
    let (w, hgt) = root.dim_in_pixel();
    let lh = legend_height(theme, legend.len()).min(hgt / 2);
    let (top, legend_area) = root.split_vertically(hgt - lh);
    let bar_w = theme.px(96.0);
    let (plot, bar) = top.split_horizontally(w.saturating_sub(bar_w));

    let xe = edges(&speeds);
    let ye = if is_choice(axis) {
        (0..=ys.len()).map(|k| k as f64 - 0.5).collect()
    } else {
        edges(&ys)
    };
    let (x0, x1) = (xe[0], *xe.last().unwrap_or(&xe[0]));
    let (y0, y1) = (ye[0], *ye.last().unwrap_or(&ye[0]));
    let title = if h.unit.is_empty() {
        def.title.to_string()
    } else {
        format!("{} ({})", def.title, h.unit)
    };
    let mut chart = ChartBuilder::on(&plot)
        .caption(title, theme.font(14.0))
        .margin(theme.px(8.0))
        .x_label_area_size(theme.px(36.0))
        .y_label_area_size(theme.px(if is_choice(axis) { 80.0 } else { 52.0 }))
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(draw_err)?;
    let yd = decimals(y1 - y0);
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("Speed (km/h)")
        .y_desc(axis_title(axis))
        .label_style(theme.font(11.0))
        .axis_desc_style(theme.font(11.0))
        .x_labels(10)
        .y_labels(if is_choice(axis) { ys.len() * 2 + 1 } else { 8 })
        .x_label_formatter(&|v| tick(*v, 0))
        .y_label_formatter(&|v| axis_ticks(axis, *v, yd))
        .draw()
        .map_err(draw_err)?;
    let missing = RGBColor(0xcc, 0xcc, 0xcc);
    for (i, row) in z.iter().enumerate() {
        for (j, v) in row.iter().enumerate() {
            let fill = match v {
                Some(v) => rgb(palette::sequential((v - lo) / (hi - lo))),
                None => missing,
            };
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(xe[j], ye[i]), (xe[j + 1], ye[i + 1])],
                    fill.filled(),
                )))
                .map_err(draw_err)?;
        }
    }
    let mut draw_contour = |level: f64, style: ShapeStyle| -> Result<(), JsError> {
        for (p, q) in contour_segments(&speeds, &ys, &z, level) {
            chart
                .draw_series(std::iter::once(PathElement::new(vec![p, q], style)))
                .map_err(draw_err)?;
        }
        Ok(())
    };
    for (v, c, _) in &thresholds {
        draw_contour(*v, c.stroke_width(theme.px(2.0)))?;
    }
    if let Some(l) = limit {
        draw_contour(l, limit_style)?;
    }
    for (p, &y) in pts.iter().zip(&ys) {
        if let Some(v) = p.permissible_speed_km_per_h {
            chart
                .draw_series(std::iter::once(Circle::new(
                    (v, y),
                    theme.px(5.0) as i32,
                    WHITE.stroke_width(theme.px(2.0)),
                )))
                .map_err(draw_err)?;
            chart
                .draw_series(std::iter::once(Circle::new(
                    (v, y),
                    theme.px(2.0) as i32,
                    BLACK.filled(),
                )))
                .map_err(draw_err)?;
        }
    }
    draw_colour_bar(&bar, theme, lo, hi, h, limit)?;
    draw_legend(&legend_area, theme, &legend)?;
    root.present().map_err(draw_err)?;
    Ok(())
}

fn draw_colour_bar<DB: DrawingBackend>(
    bar: &DrawingArea<DB, Shift>,
    theme: Theme,
    lo: f64,
    hi: f64,
    h: &Heat,
    limit: Option<f64>,
) -> Result<(), JsError>
where
    DB::ErrorType: 'static,
{
    let (_, bh) = bar.dim_in_pixel();
    let (top, bottom) = (theme.px(40.0) as i32, bh as i32 - theme.px(44.0) as i32);
    if bottom <= top {
        return Ok(());
    }
    let (x0, x1) = (theme.px(6.0) as i32, theme.px(20.0) as i32);
    let steps = 64;
    for k in 0..steps {
        let t0 = k as f64 / steps as f64;
        let y_hi = bottom - ((bottom - top) as f64 * (k + 1) as f64 / steps as f64) as i32;
        let y_lo = bottom - ((bottom - top) as f64 * t0) as i32;
        bar.draw(&Rectangle::new(
            [(x0, y_hi), (x1, y_lo)],
            rgb(palette::sequential(t0 + 0.5 / steps as f64)).filled(),
        ))
        .map_err(draw_err)?;
    }
    let style = theme
        .font(10.0)
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    let dec = decimals(hi - lo);
    for k in 0..=4 {
        let v = lo + (hi - lo) * k as f64 / 4.0;
        let y = bottom - ((bottom - top) as f64 * k as f64 / 4.0) as i32;
        bar.draw(&Text::new(
            tick(v, dec),
            (x1 + theme.px(4.0) as i32, y),
            style.clone(),
        ))
        .map_err(draw_err)?;
    }
    if let Some(l) = limit.filter(|l| *l >= lo && *l <= hi) {
        let y = bottom - ((bottom - top) as f64 * (l - lo) / (hi - lo)) as i32;
        bar.draw(&PathElement::new(
            vec![(x0 - 2, y), (x1 + 2, y)],
            LIMIT.stroke_width(theme.px(3.0)),
        ))
        .map_err(draw_err)?;
    }
    bar.draw(&Text::new(
        if h.unit.is_empty() {
            h.name.to_string()
        } else {
            format!("{} ({})", h.name, h.unit)
        },
        (x0, top - theme.px(8.0) as i32),
        theme
            .font(10.0)
            .color(&BLACK)
            .pos(Pos::new(HPos::Left, VPos::Bottom)),
    ))
    .map_err(draw_err)?;
    Ok(())
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    theme: Theme,
    def: &MapChartDef,
    d: &Data,
) -> Result<(), JsError>
where
    DB::ErrorType: 'static,
{
    match &def.heat {
        None => draw_depot(root, theme, d),
        Some(h) => draw_heat(root, theme, d, def, h),
    }
}

/// Draws map chart `id` (one of [`map_charts`]) of `result` (the `result` of `mapAssemble`)
/// on `canvas`, sized to its CSS box times `devicePixelRatio`.
#[wasm_bindgen(js_name = drawMapChart)]
pub fn draw_map_chart(canvas: HtmlCanvasElement, result: JsValue, id: &str) -> Result<(), JsError> {
    hook();
    let def = chart_def(id)?;
    let data = read(result)?;
    let Surface { backend, theme } = Surface::prepare(canvas)?;
    draw(backend.into_drawing_area(), theme, &def, &data)
}

/// The same chart as [`draw_map_chart`] as an SVG document of `width` × `height` pixels.
#[wasm_bindgen(js_name = mapChartSvg)]
pub fn map_chart_svg(
    width: u32,
    height: u32,
    result: JsValue,
    id: &str,
) -> Result<String, JsError> {
    hook();
    let def = chart_def(id)?;
    let data = read(result)?;
    svg_document(width, height, |area, theme| draw(area, theme, &def, &data))
}
