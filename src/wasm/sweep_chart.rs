//! Charts of a speed sweep, drawn with plotters on a canvas (main thread) or as SVG text: each
//! quantity of the rows against speed, its limit as a horizontal line, the permissible speed
//! as a vertical one, and the speeds where the limit fails marked; the force chart adds the
//! wheel impact load detectors' thresholds in service (`crate::sweep::rules`, each with its
//! confidence). The charts are listed by [`sweep_charts`]; their data is the `result` of
//! `sweepAssemble`.

use super::chart::{curve_colour, decimals, draw_mesh, svg_document, Surface, Theme};
use super::{hook, to_js};
use crate::sweep::rules::force_rules;
use crate::sweep::{LimitKind, Limits, Metrics, SpeedRow};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use serde::{Deserialize, Serialize};
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

const LIMIT: RGBColor = RGBColor(0xB3, 0x26, 0x1E);
const PERMISSIBLE: RGBColor = RGBColor(0x1B, 0x7F, 0x3B);

/// What one chart shows.
#[derive(Clone, Copy, Serialize)]
struct ChartDef {
    id: &'static str,
    title: &'static str,
    y_label: &'static str,
    /// Plotted value = row value × scale (N → kN, s → ms).
    #[serde(skip)]
    scale: f64,
    /// The limit drawn (`wheel_rail_force`, ...), if any.
    #[serde(serialize_with = "limit_key")]
    limit: Option<LimitKind>,
    #[serde(skip)]
    quantity: Quantity,
}

fn limit_key<S: serde::Serializer>(v: &Option<LimitKind>, s: S) -> Result<S::Ok, S::Error> {
    match v {
        Some(k) => s.serialize_str(k.key()),
        None => s.serialize_none(),
    }
}

#[derive(Clone, Copy)]
enum Quantity {
    Force,
    DynamicFactor,
    ContactLoss,
    Wheelsets,
    Bogies,
    Body,
    Sperling,
}

const CHARTS: [ChartDef; 7] = [
    ChartDef {
        id: "force",
        title: "Peak wheel–rail force of the flat wheel",
        y_label: "Force (kN)",
        scale: 1e-3,
        limit: Some(LimitKind::WheelRailForce),
        quantity: Quantity::Force,
    },
    ChartDef {
        id: "dynamic-factor",
        title: "Dynamic factor (peak / static wheel load)",
        y_label: "Dynamic factor",
        scale: 1.0,
        limit: Some(LimitKind::DynamicFactor),
        quantity: Quantity::DynamicFactor,
    },
    ChartDef {
        id: "contact-loss",
        title: "Time without wheel–rail contact (flat wheel)",
        y_label: "Contact lost (ms)",
        scale: 1e3,
        limit: Some(LimitKind::ContactLossTime),
        quantity: Quantity::ContactLoss,
    },
    ChartDef {
        id: "wheelsets",
        title: "Peak vertical acceleration of the wheelsets",
        y_label: "Acceleration (m/s²)",
        scale: 1.0,
        limit: None,
        quantity: Quantity::Wheelsets,
    },
    ChartDef {
        id: "bogies",
        title: "Peak vertical acceleration of the bogies",
        y_label: "Acceleration (m/s²)",
        scale: 1.0,
        limit: None,
        quantity: Quantity::Bogies,
    },
    ChartDef {
        id: "body",
        title: "Peak vertical acceleration of the car body",
        y_label: "Acceleration (m/s²)",
        scale: 1.0,
        limit: None,
        quantity: Quantity::Body,
    },
    ChartDef {
        id: "sperling",
        title: "Sperling's Wz of the car body (vertical)",
        y_label: "Wz",
        scale: 1.0,
        limit: Some(LimitKind::Sperling),
        quantity: Quantity::Sperling,
    },
];

impl Quantity {
    /// The curves of one set of metrics: label and value (`None`: not computed).
    fn values(self, m: &Metrics) -> Vec<(String, Option<f64>)> {
        let one = |label: &str, v: Option<f64>| vec![(label.to_string(), v)];
        match self {
            Quantity::Force => one("peak force", Some(m.peak_force_n)),
            Quantity::DynamicFactor => one("dynamic factor", Some(m.dynamic_factor)),
            Quantity::ContactLoss => one("contact lost", Some(m.contact_loss_s)),
            Quantity::Wheelsets => (0..4)
                .map(|i| {
                    (
                        format!("wheelset {}", i + 1),
                        Some(m.wheelset_accel_z_m_s2[i]),
                    )
                })
                .collect(),
            Quantity::Bogies => (0..2)
                .map(|i| (format!("bogie {}", i + 1), Some(m.bogie_accel_z_m_s2[i])))
                .collect(),
            Quantity::Body => one("body centre", Some(m.body_accel_z_m_s2)),
            Quantity::Sperling => one("Wz", m.body_sperling_z),
        }
    }
}

/// A curve: label, colour, dashed, points (a `None` value breaks the line).
type Curve = (String, RGBColor, bool, Vec<(f64, Option<f64>)>);

/// The part of a sweep result the charts read (the rest of the object is ignored).
#[derive(Deserialize)]
struct ChartData {
    rows: Vec<SpeedRow>,
    limits: Limits,
    permissible_speed_km_per_h: Option<f64>,
}

/// The sweep charts, in page order: `[{id, title, y_label, limit}]` (`limit` the key of the
/// limit drawn, or `null`).
#[wasm_bindgen(js_name = sweepCharts)]
pub fn sweep_charts() -> Result<JsValue, JsError> {
    hook();
    to_js(&CHARTS.to_vec())
}

fn chart_def(id: &str) -> Result<ChartDef, JsError> {
    CHARTS
        .iter()
        .find(|c| c.id == id)
        .copied()
        .ok_or_else(|| JsError::new(&format!("no sweep chart `{id}`")))
}

fn read(result: JsValue) -> Result<ChartData, JsError> {
    serde_wasm_bindgen::from_value(result)
        .map_err(|e| JsError::new(&format!("not a sweep result: {e}")))
}

fn draw_err<E: std::fmt::Display>(e: E) -> JsError {
    JsError::new(&format!("drawing the sweep chart failed: {e}"))
}

fn fmt_limit(kind: LimitKind, v: f64) -> String {
    match kind {
        LimitKind::WheelRailForce => format!("{} kN", v / 1e3),
        LimitKind::ContactLossTime => format!("{} ms", v * 1e3),
        _ => format!("{v}"),
    }
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    theme: Theme,
    def: &ChartDef,
    data: &ChartData,
) -> Result<(), JsError>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(draw_err)?;
    let rows = &data.rows;
    if rows.is_empty() {
        return Err(JsError::new("the sweep has no rows"));
    }
    let several = rows.iter().any(|r| r.runs() > 1);
    let limit = def
        .limit
        .and_then(|k| data.limits.get(k).map(|v| (k, v * def.scale)));
    let speeds: Vec<f64> = rows.iter().map(|r| r.speed_km_per_h).collect();
    // Curves: the maximum over the seeds (solid), and with several seeds the mean (dashed).
    let mut curves: Vec<Curve> = Vec::new();
    let names = def.quantity.values(&rows[0].max);
    for (k, (name, _)) in names.iter().enumerate() {
        let pick = |m: &Metrics| def.quantity.values(m)[k].1.map(|v| v * def.scale);
        let colour = curve_colour(k);
        let max: Vec<(f64, Option<f64>)> = rows
            .iter()
            .map(|r| (r.speed_km_per_h, pick(&r.max)))
            .collect();
        let label = if several {
            format!("{name}, max over seeds")
        } else {
            name.clone()
        };
        curves.push((label, colour, false, max));
        if several {
            let mean = rows
                .iter()
                .map(|r| (r.speed_km_per_h, pick(&r.mean)))
                .collect();
            curves.push((format!("{name}, mean"), colour, true, mean));
        }
    }

    let (lo, hi) = (speeds[0], *speeds.last().unwrap_or(&speeds[0]));
    let pad = if hi > lo { 0.04 * (hi - lo) } else { 5.0 };
    let (x0, x1) = (lo - pad, hi + pad);
    let mut ymax = curves
        .iter()
        .flat_map(|c| c.3.iter().filter_map(|p| p.1))
        .filter(|v| v.is_finite())
        .fold(0.0f64, f64::max);
    if let Some((_, l)) = limit {
        ymax = ymax.max(l);
    }
    // Legend entries: the permissible speed, the limit, the curves. The legend sits at the top
    // left of the plot; the y range leaves room for it above the data.
    let entries = curves.len()
        + usize::from(data.permissible_speed_km_per_h.is_some())
        + usize::from(limit.is_some())
        + if def.limit == Some(LimitKind::WheelRailForce) {
            force_rules().len()
        } else {
            0
        };
    let (w, h) = root.dim_in_pixel();
    let line_h = theme.px(15.0) as f64;
    let plot_h = (h as f64 - theme.px(120.0) as f64).max(1.0);
    let legend_share = ((entries as f64 * line_h + theme.px(10.0) as f64) / plot_h).min(0.5);
    let ymax = if ymax > 0.0 {
        1.04 * ymax / (1.0 - legend_share)
    } else {
        1.0
    };
    let x_labels = ((w as f64 / theme.scale / 70.0) as usize).clamp(3, 12);
    let (xd, yd) = (decimals(x1 - x0), decimals(ymax));
    let mut chart = ChartBuilder::on(&root)
        .caption(def.title, theme.font(14.0))
        .margin(theme.px(8.0))
        .x_label_area_size(theme.px(36.0))
        .y_label_area_size(theme.px(56.0))
        .build_cartesian_2d(x0..x1, 0.0..ymax)
        .map_err(draw_err)?;
    draw_mesh(
        &mut chart,
        &theme,
        ("Speed (km/h)", def.y_label),
        x_labels,
        (xd, yd),
    )?;

    let mut legend: Vec<(String, ShapeStyle, bool)> = Vec::new();
    if let Some(v) = data.permissible_speed_km_per_h {
        let style = PERMISSIBLE.stroke_width(theme.px(1.5));
        chart
            .draw_series(DashedLineSeries::new(
                [(v, 0.0), (v, ymax)],
                theme.px(6.0),
                theme.px(4.0),
                style,
            ))
            .map_err(draw_err)?;
        legend.push((format!("permissible speed {v} km/h"), style, true));
    }
    if let Some((kind, l)) = limit {
        let style = LIMIT.stroke_width(theme.px(1.5));
        chart
            .draw_series(DashedLineSeries::new(
                [(x0, l), (x1, l)],
                theme.px(8.0),
                theme.px(4.0),
                style,
            ))
            .map_err(draw_err)?;
        legend.push((
            format!("limit {}", fmt_limit(kind, l / def.scale)),
            style,
            true,
        ));
    }
    // The detectors' thresholds in service, where they fall inside the chart (force only).
    if def.limit == Some(LimitKind::WheelRailForce) {
        for (k, rule) in force_rules().iter().enumerate() {
            let colour = curve_colour(k + 3);
            let style = colour.stroke_width(theme.px(1.0));
            let mut shown = Vec::new();
            for b in rule.bands.iter().filter(|b| b.from > 0.0) {
                let y = b.from * def.scale;
                if y >= ymax {
                    continue;
                }
                chart
                    .draw_series(DashedLineSeries::new(
                        [(x0, y), (x1, y)],
                        theme.px(2.0),
                        theme.px(3.0),
                        style,
                    ))
                    .map_err(draw_err)?;
                shown.push(format!("{:.1}", y));
            }
            if !shown.is_empty() {
                legend.push((
                    format!(
                        "[{}] {} kN: {}",
                        rule.confidence,
                        shown.join(" / "),
                        rule.label
                    ),
                    style,
                    true,
                ));
            }
        }
    }
    let radius = theme.px(3.5) as i32;
    for (label, colour, dashed, points) in &curves {
        let style = colour.stroke_width(theme.px(if *dashed { 1.2 } else { 2.0 }));
        // A value that could not be computed breaks the line.
        let mut segments: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
        for &(x, y) in points {
            match y.filter(|v| v.is_finite()) {
                Some(y) => segments.last_mut().expect("a segment").push((x, y)),
                None => segments.push(Vec::new()),
            }
        }
        let mut first = true;
        for seg in segments.into_iter().filter(|s| !s.is_empty()) {
            if *dashed {
                chart
                    .draw_series(DashedLineSeries::new(
                        seg.clone(),
                        theme.px(5.0),
                        theme.px(3.0),
                        style,
                    ))
                    .map_err(draw_err)?;
            } else {
                chart
                    .draw_series(LineSeries::new(seg.clone(), style))
                    .map_err(draw_err)?;
            }
            if first {
                first = false;
                legend.push((label.clone(), style, *dashed));
            }
            if !*dashed {
                let fails = |y: f64| limit.is_some_and(|(_, l)| y > l);
                chart
                    .draw_series(seg.iter().map(|&(x, y)| {
                        if fails(y) {
                            Circle::new((x, y), radius + 1, LIMIT.filled())
                        } else {
                            Circle::new((x, y), radius, colour.filled())
                        }
                    }))
                    .map_err(draw_err)?;
            }
        }
    }
    draw_legend(
        &root,
        theme,
        chart.plotting_area().get_pixel_range(),
        &legend,
    )?;
    root.present().map_err(draw_err)?;
    Ok(())
}

/// The legend at the top left of the plot, drawn by hand: plotters' own series labels place
/// their icons by an estimate of the line height that the canvas does not keep, so icon and
/// text drift apart on high-DPI screens. Each entry: label, stroke, dashed.
fn draw_legend<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    theme: Theme,
    (xs, ys): (std::ops::Range<i32>, std::ops::Range<i32>),
    entries: &[(String, ShapeStyle, bool)],
) -> Result<(), JsError>
where
    DB::ErrorType: 'static,
{
    if entries.is_empty() {
        return Ok(());
    }
    let line_h = theme.px(15.0) as i32;
    let pad = theme.px(5.0) as i32;
    let icon = theme.px(22.0) as i32;
    let font = theme.font(10.5);
    let text_style = font
        .clone()
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    let text_w = entries
        .iter()
        .filter_map(|(t, _, _)| root.estimate_text_size(t, &text_style).ok())
        .map(|(w, _)| w as i32)
        .max()
        .unwrap_or(0);
    let (x0, y0) = (
        xs.start + theme.px(6.0) as i32,
        ys.start + theme.px(4.0) as i32,
    );
    let box_w = pad * 3 + icon + text_w;
    let box_h = pad * 2 + line_h * entries.len() as i32;
    root.draw(&Rectangle::new(
        [(x0, y0), (x0 + box_w, y0 + box_h)],
        WHITE.mix(0.85).filled(),
    ))
    .map_err(draw_err)?;
    root.draw(&Rectangle::new(
        [(x0, y0), (x0 + box_w, y0 + box_h)],
        RGBColor(0xb0, 0xb0, 0xb0).stroke_width(1),
    ))
    .map_err(draw_err)?;
    for (k, (text, style, dashed)) in entries.iter().enumerate() {
        let y = y0 + pad + line_h * k as i32 + line_h / 2;
        let x = x0 + pad;
        if *dashed {
            let dash = icon / 3;
            root.draw(&PathElement::new(vec![(x, y), (x + dash, y)], *style))
                .map_err(draw_err)?;
            root.draw(&PathElement::new(
                vec![(x + 2 * dash, y), (x + icon, y)],
                *style,
            ))
            .map_err(draw_err)?;
        } else {
            root.draw(&PathElement::new(vec![(x, y), (x + icon, y)], *style))
                .map_err(draw_err)?;
        }
        root.draw(&Text::new(
            text.clone(),
            (x + icon + pad, y),
            text_style.clone(),
        ))
        .map_err(draw_err)?;
    }
    Ok(())
}

/// Draws sweep chart `id` (one of [`sweep_charts`]) of `result` (the `result` of
/// `sweepAssemble`) on `canvas`, sized to its CSS box times `devicePixelRatio`.
#[wasm_bindgen(js_name = drawSweepChart)]
pub fn draw_sweep_chart(
    canvas: HtmlCanvasElement,
    result: JsValue,
    id: &str,
) -> Result<(), JsError> {
    hook();
    let def = chart_def(id)?;
    let data = read(result)?;
    let Surface { backend, theme } = Surface::prepare(canvas)?;
    draw(backend.into_drawing_area(), theme, &def, &data)
}

/// The same chart as [`draw_sweep_chart`] as an SVG document of `width` × `height` pixels.
#[wasm_bindgen(js_name = sweepChartSvg)]
pub fn sweep_chart_svg(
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
