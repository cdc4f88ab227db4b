//! Figures (plotters, SVG): curves over time or iterations, planar arm postures drawn to scale
//! with their iterate trails, and a self-playing SVG animation (SMIL) of an arm's motion.
//!
//! Every function returns the SVG text; the caller writes it (so write errors name the file).
//! Arm figures use equal scaling on both axes: one metre is as long across as up.

use std::fmt::Write as _;

use plotters::coord::Shift;
use plotters::coord::ranged1d::ValueFormatter;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

/// A drawing error (plotters' own message).
pub type PlotResult<T> = Result<T, String>;

fn perr<E: std::fmt::Debug>(e: E) -> String {
    format!("{e:?}")
}

/// Colours that stay distinguishable (the "tab10" palette).
pub const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// The i-th palette colour (cycling).
#[must_use]
pub fn color(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

const FONT: &str = "sans-serif";

/// One curve of a chart.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// (x, y) points in order.
    pub points: Vec<(f64, f64)>,
    /// Line colour.
    pub color: RGBColor,
    /// Dashed instead of solid.
    pub dashed: bool,
}

impl Series {
    /// A solid curve.
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>, color: RGBColor) -> Self {
        Self { label: label.into(), points, color, dashed: false }
    }
    /// The same curve, dashed.
    #[must_use]
    pub fn dashed(mut self) -> Self {
        self.dashed = true;
        self
    }
}

/// One chart of a figure: axes with labels (including units) and its curves.
#[derive(Debug, Clone)]
pub struct Panel {
    /// Panel heading.
    pub title: String,
    /// x-axis label with unit, e.g. `t (s)`.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// The curves.
    pub series: Vec<Series>,
    /// Dashed horizontal reference lines (value, legend text).
    pub hlines: Vec<(f64, String)>,
    /// Logarithmic y axis (only positive values are shown).
    pub log_y: bool,
}

impl Panel {
    /// A panel without reference lines.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
        series: Vec<Series>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series,
            hlines: Vec::new(),
            log_y: false,
        }
    }
}

/// Range [lo, hi] of `values`, padded by 5 % (a flat range is widened to stay visible).
fn padded_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let span = hi - lo;
    if span < 1e-12 * (1.0 + hi.abs()) {
        let w = if hi.abs() > 0.0 { 0.1 * hi.abs() } else { 1.0 };
        return (lo - w, hi + w);
    }
    (lo - 0.05 * span, hi + 0.05 * span)
}

fn draw_panel(area: &DrawingArea<SVGBackend<'_>, Shift>, panel: &Panel) -> PlotResult<()> {
    let xs = panel.series.iter().flat_map(|s| s.points.iter().map(|p| p.0));
    let (x0, x1) = {
        let (lo, hi) = padded_range(xs);
        // time and iteration axes start and end where the data do
        let first = panel.series.iter().filter_map(|s| s.points.first().map(|p| p.0)).fold(f64::INFINITY, f64::min);
        let last = panel.series.iter().filter_map(|s| s.points.last().map(|p| p.0)).fold(f64::NEG_INFINITY, f64::max);
        if first.is_finite() && last > first { (first, last) } else { (lo, hi) }
    };
    let ys = || panel.series.iter().flat_map(|s| s.points.iter().map(|p| p.1)).chain(panel.hlines.iter().map(|h| h.0));
    let mut builder = ChartBuilder::on(area);
    builder.caption(&panel.title, (FONT, 20)).margin(12).x_label_area_size(42).y_label_area_size(70);
    if panel.log_y {
        let lo = ys().filter(|v| *v > 0.0).fold(f64::INFINITY, f64::min);
        let hi = ys().fold(f64::NEG_INFINITY, f64::max);
        let (lo, hi) = if lo.is_finite() && hi > lo { (lo / 1.5, hi * 1.5) } else { (0.1, 10.0) };
        let chart = builder.build_cartesian_2d(x0..x1, (lo..hi).log_scale()).map_err(perr)?;
        fill_panel(chart, panel, x0, x1)
    } else {
        let (y0, y1) = padded_range(ys());
        let chart = builder.build_cartesian_2d(x0..x1, y0..y1).map_err(perr)?;
        fill_panel(chart, panel, x0, x1)
    }
}

/// A tick label: at most four decimals, trailing zeros dropped.
fn tick(v: &f64) -> String {
    if v.abs() < 1e-9 {
        return "0".into();
    }
    if v.abs() >= 1e5 || (v.abs() < 1e-3 && *v != 0.0) {
        return format!("{v:.0e}");
    }
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.to_string() }
}

fn fill_panel<'a, DB, Y>(
    mut chart: ChartContext<'a, DB, Cartesian2d<RangedCoordf64, Y>>,
    panel: &Panel,
    x0: f64,
    x1: f64,
) -> PlotResult<()>
where
    DB: DrawingBackend + 'a,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64> + 'a,
{
    chart
        .configure_mesh()
        .x_desc(&panel.x_label)
        .y_desc(&panel.y_label)
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 16))
        .light_line_style(RGBColor(235, 235, 235))
        .max_light_lines(4)
        .draw()
        .map_err(perr)?;
    for (value, label) in &panel.hlines {
        let style = ShapeStyle { color: BLACK.mix(0.6), filled: false, stroke_width: 1 };
        chart
            .draw_series(DashedLineSeries::new(vec![(x0, *value), (x1, *value)], 6, 4, style))
            .map_err(perr)?
            .label(label.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
    }
    for s in &panel.series {
        let style = ShapeStyle { color: s.color.to_rgba(), filled: false, stroke_width: 2 };
        let anno = if s.dashed {
            chart.draw_series(DashedLineSeries::new(s.points.clone(), 8, 5, style)).map_err(perr)?
        } else {
            chart.draw_series(LineSeries::new(s.points.clone(), style)).map_err(perr)?
        };
        if !s.label.is_empty() {
            anno.label(s.label.as_str()).legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
        }
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.4))
        .label_font((FONT, 14))
        .draw()
        .map_err(perr)?;
    Ok(())
}

/// A figure of stacked panels sharing the width, as SVG text.
pub fn chart_svg(title: &str, panels: &[Panel], width: u32, panel_height: u32) -> PlotResult<String> {
    let mut svg = String::new();
    {
        let height = panel_height * panels.len().max(1) as u32 + 40;
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(perr)?;
        let root = root.titled(title, (FONT, 24)).map_err(perr)?;
        let areas = root.split_evenly((panels.len().max(1), 1));
        for (area, panel) in areas.iter().zip(panels) {
            draw_panel(area, panel)?;
        }
        root.present().map_err(perr)?;
    }
    Ok(svg)
}

/// One arm posture: the points base → joints → end effector, in plot coordinates (m).
#[derive(Debug, Clone)]
pub struct Posture {
    /// Chain points, base first, end effector last.
    pub points: Vec<(f64, f64)>,
}

/// A planar arm figure: the final posture drawn to scale with its joints, faded intermediate
/// postures, the end-effector trail of the iterates and the target.
#[derive(Debug, Clone)]
pub struct ArmFigure {
    /// Heading.
    pub title: String,
    /// Second heading line (numbers).
    pub subtitle: String,
    /// Axis labels with units (e.g. `x (m)`, `y (m)`).
    pub axis_labels: (String, String),
    /// The final posture.
    pub posture: Posture,
    /// The start posture (drawn dashed), if any.
    pub start: Option<Posture>,
    /// Faded intermediate postures (legend: `ghost_label`).
    pub ghosts: Vec<Posture>,
    /// Legend text of the faded postures.
    pub ghost_label: String,
    /// End-effector positions of the iterates, in order.
    pub trail: Vec<(f64, f64)>,
    /// Target position and, for a planar task, the desired angle φ of the end-effector x axis.
    pub target: Option<(f64, f64, Option<f64>)>,
    /// End-effector x-axis direction at the final posture (angle, rad), drawn as an arrow.
    pub final_angle: Option<f64>,
}

/// Widens one of the ranges `x`, `y` (about its centre) so that one unit spans as many pixels
/// across as up on a plotting area of `pixels` = (width, height).
fn equal_scale(x: (f64, f64), y: (f64, f64), pixels: (u32, u32)) -> ((f64, f64), (f64, f64)) {
    let (pw, ph) = (f64::from(pixels.0.max(1)), f64::from(pixels.1.max(1)));
    let (sx, sy) = ((x.1 - x.0) / pw, (y.1 - y.0) / ph);
    if sx > sy {
        let extra = (sx * ph - (y.1 - y.0)) / 2.0;
        (x, (y.0 - extra, y.1 + extra))
    } else {
        let extra = (sy * pw - (x.1 - x.0)) / 2.0;
        ((x.0 - extra, x.1 + extra), y)
    }
}

/// The arm figure as SVG text, `width` × `height` pixels, equal scale on both axes.
pub fn arm_svg(fig: &ArmFigure, width: u32, height: u32) -> PlotResult<String> {
    let mut pts: Vec<(f64, f64)> = fig.posture.points.clone();
    pts.extend(fig.ghosts.iter().flat_map(|g| g.points.iter().copied()));
    if let Some(s) = &fig.start {
        pts.extend(s.points.iter().copied());
    }
    pts.extend(fig.trail.iter().copied());
    if let Some((x, y, _)) = fig.target {
        pts.push((x, y));
    }
    let (mut x0, mut x1) = padded_range(pts.iter().map(|p| p.0));
    let (mut y0, mut y1) = padded_range(pts.iter().map(|p| p.1));
    let span = (x1 - x0).max(y1 - y0);
    let arrow = 0.07 * span;

    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(perr)?;
        let root = root.titled(&fig.title, (FONT, 22)).map_err(perr)?;
        let root = if fig.subtitle.is_empty() { root } else { root.titled(&fig.subtitle, (FONT, 15)).map_err(perr)? };
        let build = |xr: std::ops::Range<f64>, yr: std::ops::Range<f64>| {
            ChartBuilder::on(&root).margin(14).x_label_area_size(42).y_label_area_size(60).build_cartesian_2d(xr, yr)
        };
        // equal scaling: widen the range whose metres per pixel are smaller
        let (pw, ph) = build(0.0..1.0, 0.0..1.0).map_err(perr)?.plotting_area().dim_in_pixel();
        ((x0, x1), (y0, y1)) = equal_scale((x0, x1), (y0, y1), (pw, ph));
        let mut chart = build(x0..x1, y0..y1).map_err(perr)?;
        chart
            .configure_mesh()
            .x_desc(&fig.axis_labels.0)
            .y_desc(&fig.axis_labels.1)
            .x_label_formatter(&tick)
            .y_label_formatter(&tick)
            .label_style((FONT, 14))
            .axis_desc_style((FONT, 16))
            .light_line_style(RGBColor(238, 238, 238))
            .max_light_lines(4)
            .draw()
            .map_err(perr)?;

        let ghost_style = ShapeStyle { color: RGBColor(150, 150, 150).mix(0.45), filled: false, stroke_width: 1 };
        for (i, g) in fig.ghosts.iter().enumerate() {
            let a = chart.draw_series(LineSeries::new(g.points.clone(), ghost_style)).map_err(perr)?;
            if i == 0 {
                a.label(fig.ghost_label.as_str())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], ghost_style));
            }
        }
        if let Some(s) = &fig.start {
            let style = ShapeStyle { color: BLACK.mix(0.5), filled: false, stroke_width: 1 };
            chart
                .draw_series(DashedLineSeries::new(s.points.clone(), 6, 4, style))
                .map_err(perr)?
                .label("start posture")
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
        }
        if !fig.trail.is_empty() {
            let c = color(1);
            chart
                .draw_series(LineSeries::new(
                    fig.trail.clone(),
                    ShapeStyle { color: c.to_rgba(), filled: false, stroke_width: 2 },
                ))
                .map_err(perr)?
                .label("end-effector trail (one dot per iterate)")
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
            chart.draw_series(fig.trail.iter().map(|&p| Circle::new(p, 2, c.filled()))).map_err(perr)?;
        }
        let arm = color(0);
        chart
            .draw_series(LineSeries::new(fig.posture.points.clone(), arm.stroke_width(4)))
            .map_err(perr)?
            .label("final posture (links, joints)")
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], arm.stroke_width(4)));
        let n = fig.posture.points.len();
        for (i, &p) in fig.posture.points.iter().enumerate() {
            if i + 1 == n {
                chart.draw_series(std::iter::once(Circle::new(p, 5, color(3).filled()))).map_err(perr)?;
            } else {
                chart.draw_series(std::iter::once(Circle::new(p, 4, WHITE.filled()))).map_err(perr)?;
                chart.draw_series(std::iter::once(Circle::new(p, 4, BLACK.stroke_width(1)))).map_err(perr)?;
            }
        }
        if let Some(&(bx, by)) = fig.posture.points.first() {
            let d = 0.015 * span;
            chart
                .draw_series(std::iter::once(Polygon::new(
                    vec![(bx - d, by - 1.6 * d), (bx + d, by - 1.6 * d), (bx, by)],
                    BLACK.filled(),
                )))
                .map_err(perr)?;
        }
        if let (Some(phi), Some(&(ex, ey))) = (fig.final_angle, fig.posture.points.last()) {
            let tip = (ex + arrow * phi.cos(), ey + arrow * phi.sin());
            chart.draw_series(LineSeries::new(vec![(ex, ey), tip], color(3).stroke_width(2))).map_err(perr)?;
        }
        if let Some((tx, ty, phi)) = fig.target {
            let g = color(2);
            let d = 0.02 * span;
            chart
                .draw_series(LineSeries::new(vec![(tx - d, ty - d), (tx + d, ty + d)], g.stroke_width(3)))
                .map_err(perr)?
                .label(if phi.is_some() { "target (x, y) and direction φ" } else { "target" })
                .legend(move |(x, y)| Cross::new((x + 10, y), 5, g.stroke_width(3)));
            chart
                .draw_series(LineSeries::new(vec![(tx - d, ty + d), (tx + d, ty - d)], g.stroke_width(3)))
                .map_err(perr)?;
            if let Some(phi) = phi {
                let style = ShapeStyle { color: g.to_rgba(), filled: false, stroke_width: 2 };
                chart
                    .draw_series(DashedLineSeries::new(
                        vec![(tx, ty), (tx + 1.6 * arrow * phi.cos(), ty + 1.6 * arrow * phi.sin())],
                        5,
                        3,
                        style,
                    ))
                    .map_err(perr)?;
            }
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::LowerRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.4))
            .label_font((FONT, 13))
            .draw()
            .map_err(perr)?;
        root.present().map_err(perr)?;
    }
    Ok(svg)
}

/// A self-playing SVG animation (SMIL, loops) of planar arm postures sampled at `times`
/// (s), played in real time, drawn to scale, with a time bar. Opens in any browser.
pub fn animation_svg(title: &str, frames: &[Vec<(f64, f64)>], times: &[f64], axis: (&str, &str)) -> String {
    let (margin, top, size): (f64, f64, f64) = (50.0, 70.0, 540.0);
    let (w, h) = (size + 2.0 * margin, top + size + 80.0);
    let all = frames.iter().flatten();
    let (mut x0, mut x1) = padded_range(all.clone().map(|p| p.0));
    let (mut y0, mut y1) = padded_range(all.map(|p| p.1));
    let side = (x1 - x0).max(y1 - y0);
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    (x0, x1, y0, y1) = (cx - side / 2.0, cx + side / 2.0, cy - side / 2.0, cy + side / 2.0);
    let px = |x: f64| margin + (x - x0) / (x1 - x0) * size;
    let py = |y: f64| top + (y1 - y) / (y1 - y0) * size;
    let duration = times.last().copied().unwrap_or(1.0) - times.first().copied().unwrap_or(0.0);
    let duration = if duration > 0.0 { duration } else { 1.0 };
    let key_times: Vec<String> =
        times.iter().map(|t| format!("{:.5}", ((t - times[0]) / duration).clamp(0.0, 1.0))).collect();
    let key_times = key_times.join(";");

    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif">"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(s, r#"<text x="{}" y="28" font-size="20" text-anchor="middle">{}</text>"#, w / 2.0, xml(title));
    // grid with 1 m (or a suitable step) spacing and axis labels
    let step = nice_step(side / 6.0);
    let mut g = (x0 / step).ceil() * step;
    while g <= x1 {
        let _ = writeln!(
            s,
            r##"<line x1="{0:.1}" y1="{1:.1}" x2="{0:.1}" y2="{2:.1}" stroke="#e6e6e6"/><text x="{0:.1}" y="{3:.1}" font-size="12" text-anchor="middle">{4}</text>"##,
            px(g),
            py(y1),
            py(y0),
            py(y0) + 16.0,
            trim(g)
        );
        g += step;
    }
    let mut g = (y0 / step).ceil() * step;
    while g <= y1 {
        let _ = writeln!(
            s,
            r##"<line x1="{1:.1}" y1="{0:.1}" x2="{2:.1}" y2="{0:.1}" stroke="#e6e6e6"/><text x="{3:.1}" y="{4:.1}" font-size="12" text-anchor="end">{5}</text>"##,
            py(g),
            px(x0),
            px(x1),
            px(x0) - 6.0,
            py(g) + 4.0,
            trim(g)
        );
        g += step;
    }
    let _ = writeln!(s, r##"<rect x="{margin}" y="{top}" width="{size}" height="{size}" fill="none" stroke="#999"/>"##);
    let _ = writeln!(
        s,
        r#"<text x="{}" y="{}" font-size="14" text-anchor="middle">{}</text>"#,
        margin + size / 2.0,
        top + size + 34.0,
        xml(axis.0)
    );
    let _ = writeln!(
        s,
        r#"<text x="14" y="{}" font-size="14" text-anchor="middle" transform="rotate(-90 14 {})">{}</text>"#,
        top + size / 2.0,
        top + size / 2.0,
        xml(axis.1)
    );
    let dur = format!("{duration:.3}s");
    let values = |f: &FrameText<'_>| frames.iter().map(|fr| f(fr)).collect::<Vec<_>>().join(";");
    let poly =
        values(&|fr| fr.iter().map(|&(x, y)| format!("{:.1},{:.1}", px(x), py(y))).collect::<Vec<_>>().join(" "));
    let first = poly.split(';').next().unwrap_or("").to_string();
    let _ = writeln!(
        s,
        r##"<polyline points="{first}" fill="none" stroke="#1f77b4" stroke-width="6" stroke-linecap="round" stroke-linejoin="round"><animate attributeName="points" dur="{dur}" repeatCount="indefinite" calcMode="linear" keyTimes="{key_times}" values="{poly}"/></polyline>"##
    );
    let joints = frames.first().map_or(0, Vec::len);
    for k in 0..joints {
        let xs = values(&|fr| format!("{:.1}", px(fr.get(k).map_or(0.0, |p| p.0))));
        let ys = values(&|fr| format!("{:.1}", py(fr.get(k).map_or(0.0, |p| p.1))));
        let (fill, r) = if k + 1 == joints { ("#d62728", 6) } else { ("white", 5) };
        let x_first = xs.split(';').next().unwrap_or("0");
        let y_first = ys.split(';').next().unwrap_or("0");
        let _ = writeln!(
            s,
            r#"<circle cx="{x_first}" cy="{y_first}" r="{r}" fill="{fill}" stroke="black"><animate attributeName="cx" dur="{dur}" repeatCount="indefinite" keyTimes="{key_times}" values="{xs}"/><animate attributeName="cy" dur="{dur}" repeatCount="indefinite" keyTimes="{key_times}" values="{ys}"/></circle>"#
        );
    }
    // time bar
    let bar_y = top + size + 48.0;
    let _ = writeln!(
        s,
        r##"<rect x="{margin}" y="{bar_y}" width="{size}" height="6" fill="#eee"/><rect x="{margin}" y="{bar_y}" width="0" height="6" fill="#ff7f0e"><animate attributeName="width" dur="{dur}" repeatCount="indefinite" values="0;{size}"/></rect>"##
    );
    let _ = writeln!(
        s,
        r#"<text x="{}" y="{}" font-size="12" text-anchor="end">time 0 … {} s (real time, loops)</text>"#,
        margin + size,
        bar_y + 22.0,
        trim(duration)
    );
    s.push_str("</svg>\n");
    s
}

/// Formats one frame (its chain points) as the text of one SMIL value.
type FrameText<'a> = dyn Fn(&[(f64, f64)]) -> String + 'a;

fn nice_step(raw: f64) -> f64 {
    let p = 10f64.powf(raw.log10().floor());
    let m = raw / p;
    p * if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    }
}

fn trim(x: f64) -> String {
    let s = format!("{x:.2}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.to_string() }
}

fn xml(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_are_padded_and_never_empty() {
        assert_eq!(padded_range([0.0, 10.0].into_iter()), (-0.5, 10.5));
        let (lo, hi) = padded_range([2.0, 2.0].into_iter());
        assert!(lo < 2.0 && hi > 2.0);
        assert_eq!(padded_range(std::iter::empty()), (0.0, 1.0));
    }

    #[test]
    fn equal_scale_gives_square_metres() {
        for (x, y, px) in [((0.0, 20.0), (0.0, 5.0), (700, 500)), ((-1.0, 1.0), (0.0, 30.0), (800, 600))] {
            let ((x0, x1), (y0, y1)) = equal_scale(x, y, px);
            let (per_x, per_y) = ((x1 - x0) / f64::from(px.0), (y1 - y0) / f64::from(px.1));
            assert!((per_x - per_y).abs() < 1e-12 * per_x, "{per_x} vs {per_y}");
            assert!(x0 <= x.0 && x1 >= x.1 && y0 <= y.0 && y1 >= y.1, "the data stays inside");
        }
    }

    #[test]
    fn chart_has_labels_and_legend() {
        let p = Panel::new("q", "t (s)", "q (rad)", vec![Series::new("q1", vec![(0.0, 0.0), (1.0, -1.5)], color(0))]);
        let svg = chart_svg("title", &[p], 600, 300).unwrap();
        assert!(svg.contains("t (s)") && svg.contains("q (rad)") && svg.contains("q1"));
    }

    #[test]
    fn arm_figure_is_drawn_to_scale() {
        let fig = ArmFigure {
            title: "arm".into(),
            subtitle: String::new(),
            axis_labels: ("x (m)".into(), "y (m)".into()),
            posture: Posture { points: vec![(0.0, 0.0), (4.0, 0.0), (4.0, 1.0)] },
            start: None,
            ghosts: vec![],
            ghost_label: String::new(),
            trail: vec![(3.0, 0.0), (4.0, 1.0)],
            target: Some((4.0, 1.0, Some(0.5))),
            final_angle: Some(0.5),
        };
        let svg = arm_svg(&fig, 700, 500).unwrap();
        assert!(svg.contains("x (m)") && svg.contains("final posture"));
    }

    #[test]
    fn animation_has_one_value_per_frame() {
        let frames = vec![vec![(0.0, 0.0), (1.0, 0.0)], vec![(0.0, 0.0), (0.0, -1.0)], vec![(0.0, 0.0), (-1.0, 0.0)]];
        let svg = animation_svg("pendulum", &frames, &[0.0, 0.5, 1.0], ("x (m)", "y (m)"));
        assert!(svg.contains(r#"keyTimes="0.00000;0.50000;1.00000""#));
        assert_eq!(svg.matches("<animate attributeName=\"cx\"").count(), 2);
    }
}
