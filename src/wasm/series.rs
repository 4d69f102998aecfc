//! Time-series charts of a run (and of a kept run "A" overlaid), drawn with plotters on a
//! canvas or as SVG text, on the main thread. Each curve is decimated to the minimum and the
//! maximum of every pixel column of the time window before drawing, so that a 10 s record at
//! 5 kHz draws as fast as a short one and its peaks stay visible.

use super::chart::{decimals, draw_err, draw_mesh, svg_document, Surface, Theme};
use super::{hook, to_js};
use crate::analysis::envelope::envelope;
use js_sys::{Array, Float64Array, Reflect};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use serde::Serialize;
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

struct Curve {
    label: String,
    colour: RGBColor,
    dashed: bool,
    /// Line width in CSS pixels (default 1.3, dashed 1.0).
    width: Option<f64>,
    /// Opacity 0–1 (default 1): a kept run "A" drawn wide and light under B stays readable.
    alpha: f64,
    x: Vec<f64>,
    y: Vec<f64>,
}

/// Where the plot sits on the canvas and what it spans, for the page's cross-hair and zoom:
/// the plotting area in CSS pixels from the canvas's top left, and its data ranges.
#[derive(Serialize)]
pub(crate) struct Mapping {
    pub(crate) left: f64,
    pub(crate) top: f64,
    pub(crate) right: f64,
    pub(crate) bottom: f64,
    pub(crate) x0: f64,
    pub(crate) x1: f64,
    pub(crate) y0: f64,
    pub(crate) y1: f64,
    pub(crate) log_x: bool,
    pub(crate) log_y: bool,
}

impl Mapping {
    /// From a plotting area's backend pixel range and the data ranges.
    pub(crate) fn new(
        (px, py): (std::ops::Range<i32>, std::ops::Range<i32>),
        scale: f64,
        (x0, x1): (f64, f64),
        (y0, y1): (f64, f64),
        log: bool,
    ) -> Mapping {
        Mapping {
            left: px.start as f64 / scale,
            right: px.end as f64 / scale,
            top: py.start as f64 / scale,
            bottom: py.end as f64 / scale,
            x0,
            x1,
            y0,
            y1,
            log_x: log,
            log_y: log,
        }
    }
}

struct Band {
    lo: f64,
    hi: f64,
    colour: RGBColor,
    label: String,
}

struct ChartLayout {
    title: String,
    y_label: String,
    t0: f64,
    t1: f64,
    bands: Vec<Band>,
    /// Draw points joined by steps (Sperling per window) instead of decimated lines.
    steps: bool,
    /// Draw the legend inside the chart (SVG exports; the page shows its own beside the canvas).
    legend: bool,
}

fn field(obj: &JsValue, key: &str) -> JsValue {
    Reflect::get(obj, &JsValue::from_str(key)).unwrap_or(JsValue::UNDEFINED)
}

fn text(obj: &JsValue, key: &str) -> String {
    field(obj, key).as_string().unwrap_or_default()
}

fn colour(s: &str) -> RGBColor {
    let h = s.trim_start_matches('#');
    let p = |i: usize| u8::from_str_radix(h.get(i..i + 2).unwrap_or("00"), 16).unwrap_or(0);
    RGBColor(p(0), p(2), p(4))
}

fn array(obj: &JsValue, key: &str) -> Result<Vec<f64>, JsError> {
    let v = field(obj, key);
    if let Some(a) = v.dyn_ref::<Float64Array>() {
        Ok(a.to_vec())
    } else if Array::is_array(&v) {
        Ok(Array::from(&v)
            .iter()
            .map(|x| x.as_f64().unwrap_or(f64::NAN))
            .collect())
    } else {
        Err(JsError::new(&format!(
            "series.{key} must be a Float64Array or an array"
        )))
    }
}

fn read(layout: &JsValue, series: &Array) -> Result<(ChartLayout, Vec<Curve>), JsError> {
    let num = |k: &str| field(layout, k).as_f64().unwrap_or(f64::NAN);
    let mut bands = Vec::new();
    let b = field(layout, "bands");
    if Array::is_array(&b) {
        for x in Array::from(&b).iter() {
            bands.push(Band {
                lo: field(&x, "lo").as_f64().unwrap_or(0.0),
                hi: field(&x, "hi").as_f64().unwrap_or(0.0),
                colour: colour(&text(&x, "colour")),
                label: text(&x, "label"),
            });
        }
    }
    let s = ChartLayout {
        title: text(layout, "title"),
        y_label: text(layout, "y_label"),
        t0: num("t0"),
        t1: num("t1"),
        bands,
        steps: field(layout, "steps").as_bool().unwrap_or(false),
        legend: field(layout, "legend").as_bool().unwrap_or(false),
    };
    if !(s.t0.is_finite() && s.t1.is_finite() && s.t1 > s.t0) {
        return Err(JsError::new("the time window must have t1 > t0"));
    }
    let mut curves = Vec::new();
    for c in series.iter() {
        let x = array(&c, "x")?;
        let y = array(&c, "y")?;
        if x.len() != y.len() {
            return Err(JsError::new("series x and y differ in length"));
        }
        curves.push(Curve {
            label: text(&c, "label"),
            colour: colour(&text(&c, "colour")),
            dashed: field(&c, "dashed").as_bool().unwrap_or(false),
            width: field(&c, "width")
                .as_f64()
                .filter(|w| *w > 0.0 && *w < 20.0),
            alpha: field(&c, "alpha")
                .as_f64()
                .map_or(1.0, |a| a.clamp(0.05, 1.0)),
            x,
            y,
        });
    }
    Ok((s, curves))
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    theme: Theme,
    layout: &ChartLayout,
    curves: &[Curve],
) -> Result<Mapping, JsError>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(draw_err)?;
    let (w, _) = root.dim_in_pixel();
    let columns = w as usize;
    let data: Vec<Vec<(f64, f64)>> = curves
        .iter()
        .map(|c| {
            if layout.steps {
                c.x.iter().copied().zip(c.y.iter().copied()).collect()
            } else {
                envelope(&c.x, &c.y, layout.t0, layout.t1, columns)
            }
        })
        .collect();
    let (mut ymin, mut ymax) = (f64::INFINITY, f64::NEG_INFINITY);
    for pts in &data {
        for &(t, y) in pts {
            if t >= layout.t0 && t <= layout.t1 && y.is_finite() {
                ymin = ymin.min(y);
                ymax = ymax.max(y);
            }
        }
    }
    for b in &layout.bands {
        ymin = ymin.min(b.lo);
    }
    if !ymin.is_finite() || !ymax.is_finite() {
        ymin = -1.0;
        ymax = 1.0;
    }
    if !layout.bands.is_empty() {
        ymax = ymax.max(2.0) * 1.05;
    }
    if ymax - ymin < 1e-12 {
        let m = ymax.abs().max(1.0) * 0.1;
        ymin -= m;
        ymax += m;
    } else {
        let m = 0.05 * (ymax - ymin);
        ymin -= m;
        ymax += m;
    }
    let x_labels = ((w as f64 / theme.scale / 80.0) as usize).clamp(3, 10);
    let (xd, yd) = (decimals(layout.t1 - layout.t0), decimals(ymax - ymin));
    let area = theme.title(&root, &layout.title, 14.0)?;
    let mut chart = ChartBuilder::on(&area)
        .margin(theme.px(8.0))
        .x_label_area_size(theme.px(36.0))
        .y_label_area_size(theme.px(62.0))
        .build_cartesian_2d(layout.t0..layout.t1, ymin..ymax)
        .map_err(draw_err)?;
    for b in &layout.bands {
        let (lo, hi) = (b.lo.max(ymin), b.hi.min(ymax));
        if hi > lo {
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(layout.t0, lo), (layout.t1, hi)],
                    b.colour.mix(0.35).filled(),
                )))
                .map_err(draw_err)?;
            let style = theme
                .font(10.0)
                .color(&RGBColor(0x44, 0x44, 0x44))
                .pos(Pos::new(HPos::Right, VPos::Center));
            chart
                .draw_series(std::iter::once(Text::new(
                    b.label.clone(),
                    (layout.t1 - 0.01 * (layout.t1 - layout.t0), 0.5 * (lo + hi)),
                    style,
                )))
                .map_err(draw_err)?;
        }
    }
    draw_mesh(
        &mut chart,
        &theme,
        ("Time (s)", &layout.y_label),
        x_labels,
        (xd, yd),
    )?;
    let mut labelled = false;
    for (c, pts) in curves.iter().zip(data) {
        let width = c.width.unwrap_or(if c.dashed { 1.0 } else { 1.3 });
        let style = c.colour.mix(c.alpha).stroke_width(theme.px(width));
        let pts: Vec<(f64, f64)> = if layout.steps {
            let mut s = Vec::new();
            for (k, &(t, y)) in pts.iter().enumerate() {
                let end = pts.get(k + 1).map(|p| p.0).unwrap_or(layout.t1);
                s.push((t, y));
                s.push((end, y));
            }
            s
        } else {
            pts
        };
        let series = if c.dashed {
            chart
                .draw_series(DashedLineSeries::new(
                    pts,
                    theme.px(5.0),
                    theme.px(3.0),
                    style,
                ))
                .map_err(draw_err)?
        } else {
            chart
                .draw_series(LineSeries::new(pts, style))
                .map_err(draw_err)?
        };
        if layout.legend && !c.label.is_empty() {
            labelled = true;
            let len = theme.px(18.0) as i32;
            series
                .label(c.label.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + len, y)], style));
        }
    }
    if labelled {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .margin(theme.px(4.0))
            .label_font(theme.font(11.0))
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(0xb0, 0xb0, 0xb0))
            .draw()
            .map_err(draw_err)?;
    }
    let mapping = Mapping::new(
        chart.plotting_area().get_pixel_range(),
        theme.scale,
        (layout.t0, layout.t1),
        (ymin, ymax),
        false,
    );
    root.present().map_err(draw_err)?;
    Ok(mapping)
}

/// Draws time series on `canvas` (sized to its CSS box times `devicePixelRatio`).
///
/// `layout`: `{title, y_label, t0, t1, bands?: [{lo, hi, colour, label}], steps?: bool,
/// legend?: bool}`;
/// `series`: `[{label, colour: "#rrggbb", dashed?: bool, width?: CSS px, alpha?: 0–1,
/// x: Float64Array, y: Float64Array}]` (curves longer than two points per pixel column are
/// reduced to their min/max envelope first).
///
/// Returns where the plot is, `{left, top, right, bottom}` in CSS pixels of the canvas, and
/// what it spans, `{x0, x1, y0, y1, log_x, log_y}`: the page's cross-hair and zoom map the
/// pointer to time and value with it.
#[wasm_bindgen(js_name = drawSeries)]
pub fn draw_series(
    canvas: HtmlCanvasElement,
    layout: JsValue,
    series: Array,
) -> Result<JsValue, JsError> {
    hook();
    let (layout, curves) = read(&layout, &series)?;
    let Surface { backend, theme } = Surface::prepare(canvas)?;
    to_js(&draw(backend.into_drawing_area(), theme, &layout, &curves)?)
}

/// The same chart as [`draw_series`] as an SVG document of `width` × `height` pixels.
#[wasm_bindgen(js_name = seriesSvg)]
pub fn series_svg(
    width: u32,
    height: u32,
    layout: JsValue,
    series: Array,
) -> Result<String, JsError> {
    hook();
    let (layout, curves) = read(&layout, &series)?;
    svg_document(width, height, |area, theme| {
        draw(area, theme, &layout, &curves)
    })
}
