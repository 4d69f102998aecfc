//! Charts drawn with plotters on an HTML `<canvas>`, on the main thread.
//!
//! Each chart is one exported function taking the canvas and the data it shows. The canvas
//! keeps the size the page's CSS gives it; [`Surface::prepare`] sets its backing store to that
//! size times `devicePixelRatio`, and [`Theme`] scales fonts and strokes by the same factor, so
//! charts stay crisp on high-DPI screens. New charts reuse both.

use super::{hook, to_js, valid_params};
use crate::model::excitation::{Excitations, WheelProfile};
use crate::model::flat::resolve;
use crate::palette::{self, Colour};
use crate::params::{Side, Wheel};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters_canvas::CanvasBackend;
use serde::Serialize;
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

/// The plotters colour of a palette colour.
pub(crate) fn rgb(c: Colour) -> RGBColor {
    RGBColor(c.r, c.g, c.b)
}

/// The colour of curve `k` of a chart (the wheels by [`Wheel::index`]).
pub(crate) fn curve_colour(k: usize) -> RGBColor {
    rgb(palette::CURVES[k % palette::CURVES.len()])
}

/// A canvas sized for the screen it is shown on.
pub(crate) struct Surface {
    pub(crate) backend: CanvasBackend,
    pub(crate) theme: Theme,
}

impl Surface {
    /// Sizes the backing store of `canvas` to its CSS box times `devicePixelRatio`.
    pub(crate) fn prepare(canvas: HtmlCanvasElement) -> Result<Surface, JsError> {
        let window = web_sys::window().ok_or_else(|| {
            JsError::new("charts are drawn on the main thread: this context has no window")
        })?;
        let scale = window.device_pixel_ratio().clamp(1.0, 4.0);
        let (w, h) = (canvas.client_width(), canvas.client_height());
        if w <= 0 || h <= 0 {
            return Err(JsError::new(
                "the chart canvas has no size on the page (hidden or not laid out)",
            ));
        }
        canvas.set_width((w as f64 * scale).round() as u32);
        canvas.set_height((h as f64 * scale).round() as u32);
        let backend = CanvasBackend::with_canvas_object(canvas)
            .ok_or_else(|| JsError::new("this browser gives no 2D context for the canvas"))?;
        Ok(Surface {
            backend,
            theme: Theme { scale },
        })
    }
}

/// Fonts, strokes and spacing in CSS pixels, scaled to device pixels.
#[derive(Clone, Copy)]
pub(crate) struct Theme {
    pub(crate) scale: f64,
}

impl Theme {
    pub(crate) fn px(&self, css_px: f64) -> u32 {
        (css_px * self.scale).round().max(1.0) as u32
    }
    pub(crate) fn font(&self, css_px: f64) -> FontDesc<'static> {
        ("sans-serif", css_px * self.scale).into_font()
    }
    /// Draws a chart's title centred at the top of `root` and returns the area below it. A
    /// title wider than the chart (a long scenario on a phone) is broken after its ` — ` into
    /// two lines, and its font made smaller (down to 9 CSS px) until each line fits. Widths
    /// are estimated at 0.55 em per character (a sans-serif's mean advance).
    pub(crate) fn title<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        text: &str,
        css_px: f64,
    ) -> Result<DrawingArea<DB, Shift>, JsError>
    where
        DB::ErrorType: 'static,
    {
        let (w, _) = root.dim_in_pixel();
        let room = w as f64 / self.scale - 16.0;
        let wide = |t: &str| 0.55 * t.chars().count() as f64;
        let lines: Vec<&str> = match text.split_once(" — ") {
            Some((a, b)) if wide(text) * css_px > room => vec![a, b],
            _ => vec![text],
        };
        let longest = lines.iter().map(|l| wide(l)).fold(0.0, f64::max);
        let size = if longest * css_px > room && longest > 0.0 {
            (room / longest).max(9.0)
        } else {
            css_px
        };
        let line_px = (size * 1.3 * self.scale).round() as i32;
        let top = self.px(8.0) as i32;
        let style = TextStyle::from(self.font(size))
            .pos(Pos::new(HPos::Center, VPos::Top))
            .color(&BLACK);
        for (k, line) in lines.iter().enumerate() {
            root.draw(&Text::new(
                line.to_string(),
                (w as i32 / 2, top + k as i32 * line_px),
                style.clone(),
            ))
            .map_err(draw_err)?;
        }
        let used = top + lines.len() as i32 * line_px;
        Ok(root.clone().margin(used.max(0) as u32, 0, 0, 0))
    }
    fn stroke(&self, colour: RGBColor) -> ShapeStyle {
        colour.stroke_width(self.px(2.0))
    }
}

/// Decimals for tick labels about a sixth of `span` apart.
pub(crate) fn decimals(span: f64) -> usize {
    let step = (span / 6.0).abs();
    if step > 0.0 && step.is_finite() {
        (-step.log10()).ceil().clamp(0.0, 6.0) as usize
    } else {
        0
    }
}

/// A tick label with `decimals` decimals, never "-0".
pub(crate) fn tick(v: f64, decimals: usize) -> String {
    let text = format!("{v:.decimals$}");
    if text
        .trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        text.trim_start_matches('-').to_string()
    } else {
        text
    }
}

/// A chart as an SVG document of `width` × `height` pixels (at least 50 × 50), drawn by
/// `draw` at scale 1: the export twin of every canvas chart.
pub(crate) fn svg_document<T>(
    width: u32,
    height: u32,
    draw: impl FnOnce(DrawingArea<SVGBackend<'_>, Shift>, Theme) -> Result<T, JsError>,
) -> Result<String, JsError> {
    let mut out = String::new();
    {
        let backend = SVGBackend::with_string(&mut out, (width.max(50), height.max(50)));
        draw(backend.into_drawing_area(), Theme { scale: 1.0 })?;
    }
    Ok(out)
}

pub(crate) fn draw_err<E: std::fmt::Display>(e: E) -> JsError {
    JsError::new(&format!("drawing the chart failed: {e}"))
}

/// The grid, ticks and axis titles of the result charts (time series and charts against
/// speed): 11 px labels, `x_labels` and 6 ticks with `decimals` (x, y) digits, light lines.
pub(crate) fn draw_mesh<DB: DrawingBackend>(
    chart: &mut ChartContext<
        '_,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    theme: &Theme,
    (x_desc, y_desc): (&str, &str),
    x_labels: usize,
    (xd, yd): (usize, usize),
) -> Result<(), JsError> {
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .label_style(theme.font(11.0))
        .axis_desc_style(theme.font(11.0))
        .x_labels(x_labels)
        .y_labels(6)
        .x_label_formatter(&|v| tick(*v, xd))
        .y_label_formatter(&|v| tick(*v, yd))
        .max_light_lines(1)
        .light_line_style(RGBColor(0xf0, 0xf0, 0xf0))
        .bold_line_style(RGBColor(0xd8, 0xd8, 0xd8))
        .draw()
        .map_err(draw_err)
}

/// One flat as the chart shows it (its length resolved by the core when given as 0).
#[derive(Serialize)]
struct FlatSummary {
    wheelset: u32,
    side: Side,
    depth_mm: f64,
    length_mm: f64,
    angle_deg: f64,
    /// How the core obtained depth and length (e.g. the length derived from the depth).
    note: String,
    /// The curve's colour as `#rrggbb`.
    colour: String,
}

/// Draws the wheel-flat profiles of `params` on `canvas`: above, the radius change of every
/// wheel that carries a flat over one revolution; below, each flat along the tread around its
/// centre. The profiles are the core's (`Excitations::from_params`), the same the engine
/// rolls over the rail.
///
/// Returns the flats drawn, `[{wheelset, side, depth_mm, length_mm, angle_deg, note, colour}]`.
/// Fails with the list of violations when the parameters are invalid.
#[wasm_bindgen(js_name = drawFlatProfile)]
pub fn draw_flat_profile(canvas: HtmlCanvasElement, params: JsValue) -> Result<JsValue, JsError> {
    hook();
    let p = valid_params(params)?;
    let excitations = Excitations::from_params(&p).map_err(|e| JsError::new(&e.to_string()))?;
    let radius = p.vehicle.wheel_radius_m;
    let mut flats = Vec::new();
    for f in &p.flats {
        let geometry = resolve(f, radius).map_err(|e| JsError::new(&e.to_string()))?;
        let wheel = Wheel::of(f.wheelset, f.side)
            .ok_or_else(|| JsError::new(&format!("no wheelset {}", f.wheelset)))?;
        flats.push((wheel.index(), f, geometry));
    }
    let Surface { backend, theme } = Surface::prepare(canvas)?;
    let root = backend.into_drawing_area();
    root.fill(&WHITE).map_err(draw_err)?;
    if flats.is_empty() {
        let style = theme.font(15.0).color(&BLACK);
        root.draw(&Text::new(
            "No wheel flats: all eight wheels are round.",
            (theme.px(16.0) as i32, theme.px(24.0) as i32),
            style,
        ))
        .map_err(draw_err)?;
        root.present().map_err(draw_err)?;
        return to_js(&Vec::<FlatSummary>::new());
    }

    let deepest_mm = flats
        .iter()
        .map(|(_, _, g)| g.depth_m * 1e3)
        .fold(0.0, f64::max)
        .max(1e-3);
    let y_range = -1.15 * deepest_mm..0.2 * deepest_mm;
    let (top, bottom) = root.split_vertically(root.dim_in_pixel().1 / 2);

    // Over one revolution: one curve per wheel that carries a flat.
    let mut wheels: Vec<usize> = flats.iter().map(|(w, _, _)| *w).collect();
    wheels.sort_unstable();
    wheels.dedup();
    let mut revolution = Vec::new();
    for &w in &wheels {
        let mut angles: Vec<f64> = (0..=3600).map(|k| k as f64 * 0.1).collect();
        for (_, _, g) in flats.iter().filter(|(i, _, _)| *i == w) {
            let centre = g.angle_rad.to_degrees().rem_euclid(360.0);
            let half = g.half_angle_rad.to_degrees();
            angles.extend([centre - half, centre, centre + half]);
        }
        angles.retain(|a| (0.0..=360.0).contains(a));
        angles.sort_by(f64::total_cmp);
        let profile = &excitations.wheels[w];
        let points: Vec<(f64, f64)> = angles
            .iter()
            .map(|&a| (a, -1e3 * profile.deviation_m(a.to_radians())))
            .collect();
        revolution.push((curve_colour(w), points));
    }
    line_panel(
        &top,
        theme,
        "Tread over one revolution",
        "Wheel angle from the contact point at t = 0 (°)",
        0.0..360.0,
        y_range.clone(),
        revolution
            .into_iter()
            .map(|(c, pts)| (c, None, pts))
            .collect(),
    )?;

    // Around each flat, along the tread.
    let half_window_mm = flats
        .iter()
        .map(|(_, _, g)| 1.25 * g.length_m * 1e3)
        .fold(1.0, f64::max);
    let mut around = Vec::new();
    let mut summary = Vec::new();
    for (w, f, g) in &flats {
        let profile: &dyn WheelProfile = excitations.wheels[*w].as_ref();
        let points: Vec<(f64, f64)> = (-300..=300)
            .map(|k| {
                let s_mm = half_window_mm * k as f64 / 300.0;
                let angle = g.angle_rad + s_mm * 1e-3 / radius;
                (s_mm, -1e3 * profile.deviation_m(angle))
            })
            .collect();
        let name = Wheel::of(f.wheelset, f.side).map_or_else(String::new, |w| w.to_string());
        let label = if flats.iter().filter(|(i, _, _)| i == w).count() > 1 {
            format!("{name} at {}°", f.angle_deg)
        } else {
            name
        };
        around.push((curve_colour(*w), label, points));
        summary.push(FlatSummary {
            wheelset: f.wheelset,
            side: f.side,
            depth_mm: g.depth_m * 1e3,
            length_mm: g.length_m * 1e3,
            angle_deg: g.angle_rad.to_degrees(),
            note: g.note.clone(),
            colour: palette::CURVES[*w].hex(),
        });
    }
    // One flat: the caption names its wheel; several: a legend does.
    let (caption, around): (String, Vec<Curve>) = if around.len() == 1 {
        let (colour, label, points) = around.remove(0);
        (
            format!("Around the flat ({label})"),
            vec![(colour, None, points)],
        )
    } else {
        let curves = around
            .into_iter()
            .map(|(c, l, p)| (c, Some(l), p))
            .collect();
        ("Around each flat".to_string(), curves)
    };
    line_panel(
        &bottom,
        theme,
        &caption,
        "Distance along the tread from the flat centre (mm)",
        -half_window_mm..half_window_mm,
        y_range,
        around,
    )?;
    root.present().map_err(draw_err)?;
    to_js(&summary)
}

/// A curve of a line panel: colour, legend label (if any) and points.
type Curve = (RGBColor, Option<String>, Vec<(f64, f64)>);

/// One captioned x–y panel of line curves, the y axis the radius change in mm.
fn line_panel(
    area: &DrawingArea<CanvasBackend, Shift>,
    theme: Theme,
    caption: &str,
    x_desc: &str,
    x_range: std::ops::Range<f64>,
    y_range: std::ops::Range<f64>,
    curves: Vec<Curve>,
) -> Result<(), JsError> {
    let x_decimals = decimals(x_range.end - x_range.start);
    let y_decimals = decimals(y_range.end - y_range.start);
    // About one x label per 80 CSS pixels, so that narrow (phone) charts do not crowd.
    let x_labels = ((area.dim_in_pixel().0 as f64 / theme.scale / 80.0) as usize).clamp(3, 10);
    let mut chart = ChartBuilder::on(area)
        .caption(caption, theme.font(15.0))
        .margin(theme.px(8.0))
        .x_label_area_size(theme.px(40.0))
        .y_label_area_size(theme.px(52.0))
        .build_cartesian_2d(x_range, y_range)
        .map_err(draw_err)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc("Radius change (mm)")
        .label_style(theme.font(12.0))
        .axis_desc_style(theme.font(12.0))
        .x_labels(x_labels)
        .y_labels(6)
        .x_label_formatter(&|v| tick(*v, x_decimals))
        .y_label_formatter(&|v| tick(*v, y_decimals))
        .max_light_lines(1)
        .light_line_style(RGBColor(0xf0, 0xf0, 0xf0))
        .bold_line_style(RGBColor(0xd0, 0xd0, 0xd0))
        .draw()
        .map_err(draw_err)?;
    let mut labelled = false;
    for (colour, label, points) in curves {
        let series = chart
            .draw_series(LineSeries::new(points, theme.stroke(colour)))
            .map_err(draw_err)?;
        if let Some(label) = label {
            labelled = true;
            let len = theme.px(18.0) as i32;
            let style = theme.stroke(colour);
            series
                .label(label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + len, y)], style));
        }
    }
    if labelled {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::LowerRight)
            .margin(theme.px(6.0))
            .label_font(theme.font(12.0))
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(0xb0, 0xb0, 0xb0))
            .draw()
            .map_err(draw_err)?;
    }
    Ok(())
}
