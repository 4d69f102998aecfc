//! The spectrum of a channel (amplitude or Welch PSD, computed in the worker by
//! `StoredRun::spectrum`), drawn with plotters on logarithmic axes on a canvas or as SVG
//! text, with the frequency weightings of the ride indices over it on a second axis: Sperling's
//! B(f) of the filter form (vertical) and EN 12299's Wb, both from `crate::analysis`.

use super::chart::{draw_err, rgb, svg_document, Surface, Theme};
use super::series::Mapping;
use super::{hook, to_js};
use crate::analysis::sperling::{weighting_b, Direction};
use crate::analysis::Weighting;
use crate::palette;
use js_sys::{Array, Float64Array, Reflect};
use plotters::coord::Shift;
use plotters::prelude::*;
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

struct Line {
    label: String,
    colour: RGBColor,
    width: f64,
    alpha: f64,
    f: Vec<f64>,
    v: Vec<f64>,
}

struct Layout {
    title: String,
    y_label: String,
    weightings: bool,
    legend: bool,
}

/// A weighting drawn over the spectrum: legend, colour, gain at f (Hz).
type Gain = (&'static str, palette::Colour, fn(f64) -> f64);

/// Range of the weighting axis (gain, dimensionless).
const GAIN: std::ops::Range<f64> = 0.01..10.0;

fn field(obj: &JsValue, key: &str) -> JsValue {
    Reflect::get(obj, &JsValue::from_str(key)).unwrap_or(JsValue::UNDEFINED)
}

fn numbers(obj: &JsValue, key: &str) -> Result<Vec<f64>, JsError> {
    field(obj, key)
        .dyn_ref::<Float64Array>()
        .map(|a| a.to_vec())
        .ok_or_else(|| JsError::new(&format!("series.{key} must be a Float64Array")))
}

fn colour(s: &str) -> RGBColor {
    let h = s.trim_start_matches('#');
    let p = |i: usize| u8::from_str_radix(h.get(i..i + 2).unwrap_or("00"), 16).unwrap_or(0);
    RGBColor(p(0), p(2), p(4))
}

fn read(layout: &JsValue, series: &Array) -> Result<(Layout, Vec<Line>), JsError> {
    let text = |o: &JsValue, k: &str| field(o, k).as_string().unwrap_or_default();
    let l = Layout {
        title: text(layout, "title"),
        y_label: text(layout, "y_label"),
        weightings: field(layout, "weightings").as_bool().unwrap_or(true),
        legend: field(layout, "legend").as_bool().unwrap_or(false),
    };
    let mut lines = Vec::new();
    for s in series.iter() {
        let (f, v) = (numbers(&s, "x")?, numbers(&s, "y")?);
        if f.len() != v.len() {
            return Err(JsError::new("series x and y differ in length"));
        }
        lines.push(Line {
            label: text(&s, "label"),
            colour: colour(&text(&s, "colour")),
            width: field(&s, "width").as_f64().unwrap_or(1.3),
            alpha: field(&s, "alpha")
                .as_f64()
                .map_or(1.0, |a| a.clamp(0.05, 1.0)),
            f,
            v,
        });
    }
    Ok((l, lines))
}

/// A tick of a logarithmic axis: 3 significant digits, plain where short.
fn log_tick(v: f64) -> String {
    let r: f64 = format!("{v:.2e}").parse().unwrap_or(v);
    crate::params::display::number_text(r)
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    theme: Theme,
    layout: &Layout,
    lines: &[Line],
) -> Result<Mapping, JsError>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(draw_err)?;
    let positive = |l: &Line| {
        l.f.iter()
            .zip(&l.v)
            .filter(|(f, v)| **f > 0.0 && **v > 0.0 && v.is_finite())
            .map(|(f, v)| (*f, *v))
            .collect::<Vec<_>>()
    };
    let data: Vec<Vec<(f64, f64)>> = lines.iter().map(positive).collect();
    let all = data.iter().flatten();
    let (mut f0, mut f1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(f, v) in all {
        f0 = f0.min(f);
        f1 = f1.max(f);
        y0 = y0.min(v);
        y1 = y1.max(v);
    }
    if f1 <= f0 {
        (f0, f1) = (0.1, 100.0);
    }
    if y1 <= 0.0 {
        (y0, y1) = (1e-6, 1.0);
    }
    // Eight decades below the top at most: the floor of a spectrum is not its story.
    y0 = y0.max(y1 * 1e-8);
    let (y0, y1) = (y0 / 1.5, y1 * 1.5);
    let x_labels = ((root.dim_in_pixel().0 as f64 / theme.scale / 90.0) as usize).clamp(3, 10);
    let area = theme.title(&root, &layout.title, 14.0)?;
    let mut chart = ChartBuilder::on(&area)
        .margin(theme.px(8.0))
        .x_label_area_size(theme.px(36.0))
        .y_label_area_size(theme.px(62.0))
        .right_y_label_area_size(theme.px(if layout.weightings { 48.0 } else { 0.0 }))
        .build_cartesian_2d((f0..f1).log_scale(), (y0..y1).log_scale())
        .map_err(draw_err)?
        .set_secondary_coord((f0..f1).log_scale(), GAIN.log_scale());
    chart
        .configure_mesh()
        .x_desc("Frequency (Hz)")
        .y_desc(layout.y_label.as_str())
        .label_style(theme.font(11.0))
        .axis_desc_style(theme.font(11.0))
        .x_labels(x_labels)
        .y_labels(6)
        .x_label_formatter(&|v| log_tick(*v))
        .y_label_formatter(&|v| log_tick(*v))
        .light_line_style(RGBColor(0xf0, 0xf0, 0xf0))
        .bold_line_style(RGBColor(0xd8, 0xd8, 0xd8))
        .draw()
        .map_err(draw_err)?;
    let mut labelled = false;
    for (l, pts) in lines.iter().zip(data) {
        let style = l.colour.mix(l.alpha).stroke_width(theme.px(l.width));
        let s = chart
            .draw_series(LineSeries::new(pts, style))
            .map_err(draw_err)?;
        if layout.legend && !l.label.is_empty() {
            labelled = true;
            let len = theme.px(18.0) as i32;
            s.label(l.label.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + len, y)], style));
        }
    }
    if layout.weightings {
        chart
            .configure_secondary_axes()
            .y_desc("Weighting gain")
            .label_style(theme.font(11.0))
            .axis_desc_style(theme.font(11.0))
            .y_labels(4)
            .y_label_formatter(&|v| log_tick(*v))
            .draw()
            .map_err(draw_err)?;
        let grid: Vec<f64> = (0..=400)
            .map(|k| f0 * libm::pow(f1 / f0, k as f64 / 400.0))
            .collect();
        let curves: [Gain; 2] = [
            (
                "Sperling B(f), vertical (right axis)",
                palette::BLACK,
                |f| weighting_b(Direction::Vertical, f),
            ),
            ("EN 12299 Wb |H(f)| (right axis)", palette::OLIVE, |f| {
                Weighting::Wb.magnitude(f)
            }),
        ];
        for (label, c, gain) in curves {
            let style = rgb(c).mix(0.9).stroke_width(theme.px(1.5));
            let pts: Vec<(f64, f64)> = grid
                .iter()
                .map(|&f| (f, gain(f).clamp(GAIN.start, GAIN.end)))
                .collect();
            let s = chart
                .draw_secondary_series(DashedLineSeries::new(
                    pts,
                    theme.px(6.0),
                    theme.px(3.0),
                    style,
                ))
                .map_err(draw_err)?;
            if layout.legend {
                labelled = true;
                let len = theme.px(18.0) as i32;
                s.label(label)
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + len, y)], style));
            }
        }
    }
    if labelled {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::LowerLeft)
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
        (f0, f1),
        (y0, y1),
        true,
    );
    root.present().map_err(draw_err)?;
    Ok(mapping)
}

/// Draws spectra on `canvas` (sized to its CSS box times `devicePixelRatio`), both axes
/// logarithmic, lines with f ≤ 0 or a value ≤ 0 left out.
///
/// `layout`: `{title, y_label, weightings?: bool (default true: Sperling's B(f) and EN 12299's
/// Wb on a right axis), legend?: bool}`; `series`: `[{label, colour, width?, alpha?, x: Hz
/// (Float64Array), y: Float64Array}]`. Returns the plot's mapping as `drawSeries` does, with
/// `log_x` and `log_y` true.
#[wasm_bindgen(js_name = drawSpectrum)]
pub fn draw_spectrum(
    canvas: HtmlCanvasElement,
    layout: JsValue,
    series: Array,
) -> Result<JsValue, JsError> {
    hook();
    let (layout, lines) = read(&layout, &series)?;
    let Surface { backend, theme } = Surface::prepare(canvas)?;
    to_js(&draw(backend.into_drawing_area(), theme, &layout, &lines)?)
}

/// The same chart as [`draw_spectrum`] as an SVG document of `width` × `height` pixels.
#[wasm_bindgen(js_name = spectrumSvg)]
pub fn spectrum_svg(
    width: u32,
    height: u32,
    layout: JsValue,
    series: Array,
) -> Result<String, JsError> {
    hook();
    let (layout, lines) = read(&layout, &series)?;
    svg_document(width, height, |area, theme| {
        draw(area, theme, &layout, &lines)
    })
}
