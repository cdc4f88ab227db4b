//! Figures (plotters): curves over time or iterations, planar arm postures drawn to scale with
//! their iterate trails, and animations of an arm's motion (a self-playing SVG, or a GIF).
//!
//! A figure is drawn once, generically over the plotters backend, and rendered in the
//! [`Format`] its file asks for: SVG text, or a PNG [`PNG_WIDTH`] pixels wide that is the same
//! layout scaled up, its text set in the bundled font ([`crate::raster`]). Every function
//! returns the file's bytes; the caller writes them (so write errors name the file). Arm figures
//! use equal scaling on both axes: one metre is as long across as up. Legends are serialink's
//! own ([`crate::legend`]): each sample is drawn like its curve, and the box goes into a corner
//! without data, or outside the plotting area when every corner has some.

use std::fmt::Write as _;
use std::path::Path;

use plotters::coord::Shift;
use plotters::coord::ranged1d::ValueFormatter;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::legend::{self, Corner, Entry, Marker, Spot, Stroke};
use crate::raster;

/// A drawing error (plotters' own message).
pub type PlotResult<T> = Result<T, String>;

pub(crate) fn perr<E: std::fmt::Debug>(e: E) -> String {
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

/// The font family of every figure: the bundled DejaVu Sans sets bitmap text and measures all
/// text; an SVG names it first, so a viewer that has it shows the same widths as the layout,
/// and any other viewer falls back to its own sans-serif font.
pub(crate) const FONT: &str = "DejaVu Sans, sans-serif";

/// Width of every PNG figure, pixels.
pub const PNG_WIDTH: u32 = 1600;

/// The file format of a figure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// SVG text.
    Svg,
    /// PNG, [`PNG_WIDTH`] pixels wide.
    Png,
}

impl Format {
    /// The format a file name asks for: PNG for a `.png` extension (any case), else SVG.
    #[must_use]
    pub fn for_path(path: &Path) -> Self {
        match path.extension().and_then(|e| e.to_str()) {
            Some(e) if e.eq_ignore_ascii_case("png") => Self::Png,
            _ => Self::Svg,
        }
    }

    /// The file extension, without the dot.
    #[must_use]
    pub fn extension(self) -> &'static str {
        match self {
            Self::Svg => "svg",
            Self::Png => "png",
        }
    }
}

/// Device pixels per SVG pixel: 1 in SVG, [`PNG_WIDTH`] / width in PNG. The drawing code
/// states every size (fonts, strokes, markers, margins) in SVG pixels and scales it by this.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scale(pub f64);

impl Scale {
    /// `v` SVG pixels in device pixels, at least 1.
    pub(crate) fn u(self, v: f64) -> u32 {
        (v * self.0).round().max(1.0) as u32
    }

    /// `v` SVG pixels in device pixels, signed.
    pub(crate) fn i(self, v: f64) -> i32 {
        (v * self.0).round() as i32
    }

    /// The figure font at `size` SVG pixels.
    pub(crate) fn font(self, size: f64) -> TextStyle<'static> {
        TextStyle::from((FONT, size * self.0))
    }
}

/// A figure that can be drawn on any plotters backend.
trait Drawing {
    /// Size in SVG pixels.
    fn size(&self) -> (u32, u32);
    /// Draws the whole figure on `root` at scale `k`.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, k: Scale) -> PlotResult<()>;
}

/// The bytes of `fig` as a file of `format`.
fn render(fig: &impl Drawing, format: Format) -> PlotResult<Vec<u8>> {
    raster::register_font();
    let (w, h) = fig.size();
    match format {
        Format::Svg => {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
                fig.draw(&root, Scale(1.0))?;
                root.present().map_err(perr)?;
            }
            Ok(svg.into_bytes())
        }
        Format::Png => {
            let k = f64::from(PNG_WIDTH) / f64::from(w.max(1));
            let ph = (f64::from(h) * k).round().max(1.0) as u32;
            let mut rgb = vec![255u8; PNG_WIDTH as usize * ph as usize * 3];
            {
                let root = BitMapBackend::with_buffer(&mut rgb, (PNG_WIDTH, ph)).into_drawing_area();
                fig.draw(&root, Scale(k))?;
                root.present().map_err(perr)?;
            }
            raster::png(&rgb, PNG_WIDTH, ph)
        }
    }
}

/// One curve of a chart.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend text (none: no legend entry).
    pub label: String,
    /// (x, y) points in order.
    pub points: Vec<(f64, f64)>,
    /// Line colour.
    pub color: RGBColor,
    /// Line width, SVG pixels.
    pub width: f64,
    /// (dash, gap) lengths in SVG pixels; `None` for a solid line.
    pub dash: Option<(f64, f64)>,
    /// Marker drawn on every `every`-th point from point `phase`: (marker, every, phase).
    pub marker: Option<(Marker, usize, usize)>,
}

impl Series {
    /// A solid curve, 2 px wide.
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>, color: RGBColor) -> Self {
        Self { label: label.into(), points, color, width: 2.0, dash: None, marker: None }
    }

    /// The same curve, dashed (8 px dashes, 5 px gaps).
    #[must_use]
    pub fn dashed(self) -> Self {
        self.with_dash(8.0, 5.0)
    }

    /// The same curve with dashes of `dash` px and gaps of `gap` px.
    #[must_use]
    pub fn with_dash(mut self, dash: f64, gap: f64) -> Self {
        self.dash = Some((dash, gap));
        self
    }

    /// The same curve, `width` px wide.
    #[must_use]
    pub fn with_width(mut self, width: f64) -> Self {
        self.width = width;
        self
    }

    /// The same curve with `marker` on every `every`-th point, starting at point `phase`.
    #[must_use]
    pub fn with_marker(mut self, marker: Marker, every: usize, phase: usize) -> Self {
        self.marker = Some((marker, every.max(1), phase));
        self
    }

    fn stroke(&self) -> Stroke {
        Stroke { color: self.color.to_rgba(), width: self.width, dash: self.dash }
    }

    fn entry(&self) -> Entry {
        let e = Entry::line(self.label.clone(), self.stroke());
        match self.marker {
            Some((m, ..)) => e.with_marker(m, self.color.to_rgba(), MARKER_RADIUS),
            None => e,
        }
    }
}

/// Radius of curve markers, SVG pixels.
const MARKER_RADIUS: f64 = 4.0;

/// How reference lines are drawn: dashed black, over the curves (a curve that runs along one
/// shows through its gaps).
const REFERENCE: Stroke = Stroke { color: RGBAColor(0, 0, 0, 0.8), width: 1.5, dash: Some((9.0, 5.0)) };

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

    /// The x range: where the data start and end (time and iteration axes).
    fn x_range(&self) -> (f64, f64) {
        let xs = self.series.iter().flat_map(|s| s.points.iter().map(|p| p.0));
        let (lo, hi) = padded_range(xs);
        let first = self.series.iter().filter_map(|s| s.points.first().map(|p| p.0)).fold(f64::INFINITY, f64::min);
        let last = self.series.iter().filter_map(|s| s.points.last().map(|p| p.0)).fold(f64::NEG_INFINITY, f64::max);
        if first.is_finite() && last > first { (first, last) } else { (lo, hi) }
    }

    /// The y range: padded by 5 % (linear) or a factor 1.5 (logarithmic, positive values).
    fn y_range(&self) -> (f64, f64) {
        let ys =
            || self.series.iter().flat_map(|s| s.points.iter().map(|p| p.1)).chain(self.hlines.iter().map(|h| h.0));
        if self.log_y {
            let lo = ys().filter(|v| *v > 0.0).fold(f64::INFINITY, f64::min);
            let hi = ys().filter(|v| v.is_finite()).fold(f64::NEG_INFINITY, f64::max);
            if lo.is_finite() && hi > lo { (lo / 1.5, hi * 1.5) } else { (0.1, 10.0) }
        } else {
            padded_range(ys())
        }
    }

    /// Legend entries: the labelled curves, then the reference lines.
    fn entries(&self) -> Vec<Entry> {
        let curves = self.series.iter().filter(|s| !s.label.is_empty()).map(Series::entry);
        curves.chain(self.hlines.iter().map(|(_, l)| Entry::line(l.clone(), REFERENCE))).collect()
    }

    /// Every curve and reference line in normalised plot coordinates (0…1 across and up).
    fn normalised(&self, x: (f64, f64), y: (f64, f64)) -> Vec<Vec<(f64, f64)>> {
        let fx = |v: f64| (v - x.0) / (x.1 - x.0);
        let log = self.log_y;
        let fy = |v: f64| if log { (v.ln() - y.0.ln()) / (y.1.ln() - y.0.ln()) } else { (v - y.0) / (y.1 - y.0) };
        let mut paths: Vec<Vec<(f64, f64)>> = self
            .series
            .iter()
            .map(|s| s.points.iter().filter(|p| !log || p.1 > 0.0).map(|&(a, b)| (fx(a), fy(b))).collect())
            .collect();
        paths.extend(self.hlines.iter().map(|h| vec![(0.0, fy(h.0)), (1.0, fy(h.0))]));
        paths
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

/// Labelled (major) and grid-only (minor) ticks of a logarithmic axis over [lo, hi]: every
/// decade; where that gives fewer than four labels, also 2 and 5 times each decade, and where
/// that is still too few, every integer multiple. Minor ticks mark the remaining integer
/// multiples while the axis spans at most six decades. `lo` and `hi` are positive, lo < hi.
#[must_use]
pub fn log_ticks(lo: f64, hi: f64) -> (Vec<f64>, Vec<f64>) {
    if !(lo > 0.0 && hi > lo && hi.is_finite()) {
        return (Vec::new(), Vec::new());
    }
    let (e0, e1) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    let multiples = |ms: &[f64]| -> Vec<f64> {
        let mut v = Vec::new();
        for e in e0..=e1 {
            for m in ms {
                // 10^e computed as a power of ten so decades print exactly (0.1, 1, 10)
                let t = if e >= 0 { m * 10f64.powi(e) } else { m / 10f64.powi(-e) };
                if t >= lo * (1.0 - 1e-12) && t <= hi * (1.0 + 1e-12) {
                    v.push(t);
                }
            }
        }
        v
    };
    let all = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0];
    let mut major = multiples(&[1.0]);
    if major.len() < 4 {
        major = multiples(&[1.0, 2.0, 5.0]);
    }
    if major.len() < 4 {
        major = multiples(&all);
    }
    let decades = e1 - e0;
    let minor = if decades <= 6 {
        multiples(&all).into_iter().filter(|t| !major.iter().any(|m| (m - t).abs() <= 1e-9 * t)).collect()
    } else {
        Vec::new()
    };
    // many decades: label every other one
    if major.len() > 12 {
        major = major.into_iter().step_by(2).collect();
    }
    (major, minor)
}

/// Sizes around a chart's plotting area, SVG pixels: margin, x-label band, y-label band.
#[derive(Debug, Clone, Copy)]
struct Frame {
    margin: f64,
    x_labels: f64,
    y_labels: f64,
}

const CHART_FRAME: Frame = Frame { margin: 12.0, x_labels: 42.0, y_labels: 70.0 };
const ARM_FRAME: Frame = Frame { margin: 14.0, x_labels: 42.0, y_labels: 60.0 };

/// A chart builder on `area` with `frame` and `reserve` device pixels kept free on the right
/// (for an outside legend).
fn builder<'a, 'b, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    frame: Frame,
    reserve: u32,
    k: Scale,
) -> ChartBuilder<'a, 'b, DB> {
    let mut b = ChartBuilder::on(area);
    b.margin(k.u(frame.margin))
        .margin_right(k.u(frame.margin) + reserve)
        .x_label_area_size(k.u(frame.x_labels))
        .y_label_area_size(k.u(frame.y_labels));
    b
}

/// Size in device pixels of the plotting area that [`builder`] leaves on `area`.
fn plot_size<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    frame: Frame,
    reserve: u32,
    k: Scale,
) -> PlotResult<(u32, u32)> {
    // building draws nothing (there is no caption): this only lays out
    let chart = builder(area, frame, reserve, k).build_cartesian_2d(0.0..1.0, 0.0..1.0).map_err(perr)?;
    Ok(chart.plotting_area().dim_in_pixel())
}

/// The corners where a legend of `legend` device pixels fits without touching `paths` in a
/// plotting area of `plot` device pixels ([`legend::free_corners`]).
fn free_corners_for(legend: (u32, u32), plot: (u32, u32), paths: &[Vec<(f64, f64)>], k: Scale) -> Vec<Corner> {
    let (pw, ph) = (f64::from(plot.0.max(1)), f64::from(plot.1.max(1)));
    let frac = |v: f64, of: f64| v / of;
    legend::free_corners(
        (frac(f64::from(legend.0), pw), frac(f64::from(legend.1), ph)),
        (frac(k.0 * legend::INSET, pw), frac(k.0 * legend::INSET, ph)),
        (frac(k.0 * legend::CLEARANCE, pw), frac(k.0 * legend::CLEARANCE, ph)),
        paths,
    )
}

/// Where a legend of `legend` device pixels goes in a plotting area of `plot` device pixels.
fn spot_for(legend: (u32, u32), plot: (u32, u32), paths: &[Vec<(f64, f64)>], k: Scale) -> Spot {
    legend::shared(&[free_corners_for(legend, plot, paths, k)])
}

/// Top-left corner (device pixels, absolute) of a legend of `size` at `spot` of the plotting
/// area spanning `plot` (absolute pixel ranges).
fn legend_origin(
    spot: Spot,
    plot: &(std::ops::Range<i32>, std::ops::Range<i32>),
    size: (u32, u32),
    k: Scale,
) -> (i32, i32) {
    use legend::Corner::{LowerLeft, LowerRight, UpperLeft, UpperRight};
    let (xr, yr) = plot;
    let inset = k.i(legend::INSET);
    let (w, h) = (size.0 as i32, size.1 as i32);
    match spot {
        Spot::Inside(UpperRight) => (xr.end - inset - w, yr.start + inset),
        Spot::Inside(UpperLeft) => (xr.start + inset, yr.start + inset),
        Spot::Inside(LowerRight) => (xr.end - inset - w, yr.end - inset - h),
        Spot::Inside(LowerLeft) => (xr.start + inset, yr.end - inset - h),
        Spot::Outside => (xr.end + inset, yr.start),
    }
}

/// Draws `entries` at `origin` (absolute device pixels) on `area`.
fn draw_legend_at<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    origin: (i32, i32),
    entries: &[Entry],
    k: Scale,
) -> PlotResult<()> {
    let base = area.get_base_pixel();
    legend::draw(area, (origin.0 - base.0, origin.1 - base.1), entries, k)
}

/// A heading of `size` SVG pixels centred at the top of `area` (drawn, or with `draw` false
/// only measured); the rest of the area. (plotters' own `titled` pads by at most 5 pixels,
/// which clips large bitmap text: glyphs rise above their anchor.)
fn titled<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    size: f64,
    k: Scale,
    draw: bool,
) -> PlotResult<DrawingArea<DB, Shift>> {
    let style = k.font(size);
    let (_, h) = area.estimate_text_size(text, &style).map_err(perr)?;
    let (above, below) = (k.i(0.4 * size), k.i(0.25 * size));
    if draw {
        let (w, _) = area.dim_in_pixel();
        area.draw_text(text, &style.pos(Pos::new(HPos::Center, VPos::Top)), (w as i32 / 2, above)).map_err(perr)?;
    }
    Ok(area.margin(above + h as i32 + below, 0, 0, 0))
}

/// A figure of stacked panels sharing the width.
struct Chart<'a> {
    title: &'a str,
    panels: &'a [Panel],
    width: u32,
    panel_height: u32,
}

impl Drawing for Chart<'_> {
    fn size(&self) -> (u32, u32) {
        (self.width, self.panel_height * self.panels.len().max(1) as u32 + 40)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, k: Scale) -> PlotResult<()> {
        root.fill(&WHITE).map_err(perr)?;
        let root = titled(root, self.title, 24.0, k, true)?;
        let areas = root.split_evenly((self.panels.len().max(1), 1));
        let mut layout = Vec::new();
        let mut free = Vec::new();
        for (area, panel) in areas.iter().zip(self.panels) {
            let body = titled(area, &panel.title, 20.0, k, false)?;
            let entries = panel.entries();
            let size = legend::size(area, &entries, k)?;
            if !entries.is_empty() {
                let paths = panel.normalised(panel.x_range(), panel.y_range());
                free.push(free_corners_for(size, plot_size(&body, CHART_FRAME, 0, k)?, &paths, k));
            }
            layout.push((entries, size));
        }
        // every panel's legend in the same place: the first corner free in all of them, else
        // to the right of every plot, which then keeps that room free in every panel so that
        // the panels' time axes stay aligned
        let spot = legend::shared(&free);
        let reserve = if spot == Spot::Outside {
            layout.iter().map(|l| l.1.0).max().unwrap_or(0) + k.u(2.0 * legend::INSET)
        } else {
            0
        };
        for ((area, panel), (entries, size)) in areas.iter().zip(self.panels).zip(&layout) {
            let body = titled(area, &panel.title, 20.0, k, true)?;
            let plot = draw_panel(&body, panel, reserve, k)?;
            draw_legend_at(area, legend_origin(spot, &plot, *size, k), entries, k)?;
        }
        Ok(())
    }
}

/// Draws `panel` on `body` (below its caption); the plotting area's absolute pixel ranges.
fn draw_panel<DB: DrawingBackend>(
    body: &DrawingArea<DB, Shift>,
    panel: &Panel,
    reserve: u32,
    k: Scale,
) -> PlotResult<(std::ops::Range<i32>, std::ops::Range<i32>)> {
    let (x0, x1) = panel.x_range();
    let (y0, y1) = panel.y_range();
    let mut b = builder(body, CHART_FRAME, reserve, k);
    if panel.log_y {
        let (major, minor) = log_ticks(y0, y1);
        let ys = (y0..y1).log_scale().with_key_points(major).with_light_points(minor);
        let chart = b.build_cartesian_2d(x0..x1, ys).map_err(perr)?;
        fill_panel(chart, panel, x0, x1, k)
    } else {
        let chart = b.build_cartesian_2d(x0..x1, y0..y1).map_err(perr)?;
        fill_panel(chart, panel, x0, x1, k)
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

/// A line through `points`, solid or dashed as `stroke` says, in data coordinates.
fn draw_line<'a, DB, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf64, Y>>,
    points: Vec<(f64, f64)>,
    stroke: &Stroke,
    k: Scale,
) -> PlotResult<()>
where
    DB: DrawingBackend + 'a,
    Y: Ranged<ValueType = f64> + 'a,
{
    let style = stroke.style(k);
    match stroke.dash {
        Some((dash, gap)) => chart.draw_series(DashedLineSeries::new(points, k.u(dash), k.u(gap), style)),
        None => chart.draw_series(LineSeries::new(points, style)),
    }
    .map(|_| ())
    .map_err(perr)
}

fn fill_panel<'a, DB, Y>(
    mut chart: ChartContext<'a, DB, Cartesian2d<RangedCoordf64, Y>>,
    panel: &Panel,
    x0: f64,
    x1: f64,
    k: Scale,
) -> PlotResult<(std::ops::Range<i32>, std::ops::Range<i32>)>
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
        .label_style(k.font(14.0))
        .axis_desc_style(k.font(16.0))
        .bold_line_style(RGBColor(215, 215, 215).stroke_width(k.u(1.0)))
        .light_line_style(RGBColor(238, 238, 238).stroke_width(k.u(1.0)))
        .axis_style(BLACK.stroke_width(k.u(1.0)))
        .set_all_tick_mark_size(k.i(5.0))
        .max_light_lines(4)
        .draw()
        .map_err(perr)?;
    let log = panel.log_y;
    for s in &panel.series {
        let points: Vec<(f64, f64)> = s.points.iter().copied().filter(|p| !log || p.1 > 0.0).collect();
        if let Some((m, every, phase)) = s.marker {
            let c = s.color.to_rgba();
            let marks: Vec<(f64, f64)> = points.iter().copied().skip(phase).step_by(every).collect();
            draw_line(&mut chart, points, &s.stroke(), k)?;
            chart.draw_series(marks.into_iter().map(|p| legend::marker(p, m, c, MARKER_RADIUS, k))).map_err(perr)?;
        } else {
            draw_line(&mut chart, points, &s.stroke(), k)?;
        }
    }
    // reference lines last, so that a curve resting on one does not hide it
    for (value, _) in &panel.hlines {
        draw_line(&mut chart, vec![(x0, *value), (x1, *value)], &REFERENCE, k)?;
    }
    Ok(chart.plotting_area().get_pixel_range())
}

/// A figure of stacked panels sharing the width, `width` × (`panel_height` per panel + 40)
/// SVG pixels, as a file of `format`.
pub fn chart(title: &str, panels: &[Panel], width: u32, panel_height: u32, format: Format) -> PlotResult<Vec<u8>> {
    render(&Chart { title, panels, width, panel_height }, format)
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

/// Styles of the arm figure.
const GHOST: Stroke = Stroke { color: RGBAColor(150, 150, 150, 0.45), width: 1.0, dash: None };
const START: Stroke = Stroke { color: RGBAColor(0, 0, 0, 0.55), width: 1.5, dash: Some((6.0, 4.0)) };
/// Radius of the end-effector dot, SVG pixels.
const EE_RADIUS: f64 = 5.0;
/// Radius of the target ring (its ticks reach 1.7 times as far), SVG pixels.
const TARGET_RADIUS: f64 = 9.0;

impl ArmFigure {
    fn trail_stroke() -> Stroke {
        Stroke::solid(color(1).to_rgba(), 2.0)
    }

    fn arm_stroke() -> Stroke {
        Stroke::solid(color(0).to_rgba(), 4.0)
    }

    fn ee_axis_stroke() -> Stroke {
        Stroke::solid(color(3).to_rgba(), 2.0)
    }

    fn target_dir_stroke() -> Stroke {
        Stroke::dashed(color(2).to_rgba(), 2.0, 5.0, 3.0)
    }

    /// Legend entries, in drawing order.
    fn entries(&self) -> Vec<Entry> {
        let mut v = Vec::new();
        if !self.ghosts.is_empty() {
            v.push(Entry::line(self.ghost_label.clone(), GHOST));
        }
        if self.start.is_some() {
            v.push(Entry::line("start posture", START));
        }
        if !self.trail.is_empty() {
            v.push(Entry::line("end-effector trail (one dot per iterate)", Self::trail_stroke()).with_marker(
                Marker::Circle,
                color(1).to_rgba(),
                2.5,
            ));
        }
        v.push(Entry::line("final posture (links, joints)", Self::arm_stroke()).with_marker(
            Marker::Joint,
            BLACK.to_rgba(),
            4.0,
        ));
        // the red stub from the end effector is the direction of its x axis (planar targets)
        v.push(Entry {
            label: if self.final_angle.is_some() { "end effector and its x axis" } else { "end effector" }.into(),
            line: self.final_angle.map(|_| Self::ee_axis_stroke()),
            marker: Some((Marker::Circle, color(3).to_rgba(), EE_RADIUS)),
        });
        if let Some((_, _, phi)) = self.target {
            let target =
                Entry { label: String::new(), line: None, marker: Some((Marker::Target, color(2).to_rgba(), 6.0)) };
            v.push(match phi {
                Some(_) => Entry {
                    label: "target (x, y) and direction φ".into(),
                    line: Some(Self::target_dir_stroke()),
                    ..target
                },
                None => Entry { label: "target".into(), ..target },
            });
        }
        v
    }

    /// The length (m) of the direction arrows, from the data's extent.
    fn arrow(&self, span: f64) -> f64 {
        0.07 * span
    }

    /// The data ranges before equal scaling, and their larger extent.
    fn ranges(&self) -> ((f64, f64), (f64, f64), f64) {
        let mut pts: Vec<(f64, f64)> = self.posture.points.clone();
        pts.extend(self.ghosts.iter().flat_map(|g| g.points.iter().copied()));
        if let Some(s) = &self.start {
            pts.extend(s.points.iter().copied());
        }
        pts.extend(self.trail.iter().copied());
        if let Some((x, y, _)) = self.target {
            pts.push((x, y));
        }
        let x = padded_range(pts.iter().map(|p| p.0));
        let y = padded_range(pts.iter().map(|p| p.1));
        (x, y, (x.1 - x.0).max(y.1 - y.0))
    }

    /// Every drawn line and marker in normalised plot coordinates for the ranges `x`, `y` on a
    /// plotting area of `plot` device pixels; markers as squares of their size.
    fn normalised(&self, x: (f64, f64), y: (f64, f64), span: f64, plot: (u32, u32), k: Scale) -> Vec<Vec<(f64, f64)>> {
        let n = |p: &(f64, f64)| ((p.0 - x.0) / (x.1 - x.0), (p.1 - y.0) / (y.1 - y.0));
        let mut paths: Vec<Vec<(f64, f64)>> = Vec::new();
        for g in self.ghosts.iter().chain(&self.start).chain(std::iter::once(&self.posture)) {
            paths.push(g.points.iter().map(n).collect());
        }
        paths.push(self.trail.iter().map(n).collect());
        let square = |c: (f64, f64), r_px: f64| {
            let (rx, ry) = (r_px * k.0 / f64::from(plot.0.max(1)), r_px * k.0 / f64::from(plot.1.max(1)));
            vec![
                (c.0 - rx, c.1 - ry),
                (c.0 + rx, c.1 - ry),
                (c.0 + rx, c.1 + ry),
                (c.0 - rx, c.1 + ry),
                (c.0 - rx, c.1 - ry),
            ]
        };
        let arrow = self.arrow(span);
        if let (Some(phi), Some(&(ex, ey))) = (self.final_angle, self.posture.points.last()) {
            paths.push(vec![n(&(ex, ey)), n(&(ex + arrow * phi.cos(), ey + arrow * phi.sin()))]);
        }
        if let Some(&e) = self.posture.points.last() {
            paths.push(square(n(&e), EE_RADIUS));
        }
        if let Some((tx, ty, phi)) = self.target {
            paths.push(square(n(&(tx, ty)), 1.7 * TARGET_RADIUS));
            if let Some(phi) = phi {
                paths.push(vec![n(&(tx, ty)), n(&(tx + 1.6 * arrow * phi.cos(), ty + 1.6 * arrow * phi.sin()))]);
            }
        }
        paths
    }
}

/// An arm figure of a given size (SVG pixels).
struct Arm<'a> {
    fig: &'a ArmFigure,
    width: u32,
    height: u32,
}

impl Drawing for Arm<'_> {
    fn size(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, k: Scale) -> PlotResult<()> {
        let fig = self.fig;
        root.fill(&WHITE).map_err(perr)?;
        let root = titled(root, &fig.title, 22.0, k, true)?;
        let root = if fig.subtitle.is_empty() { root } else { titled(&root, &fig.subtitle, 15.0, k, true)? };
        let entries = fig.entries();
        let lsize = legend::size(&root, &entries, k)?;
        let (x, y, span) = fig.ranges();
        let arrow = fig.arrow(span);
        // equal scaling: widen the range whose metres per pixel are smaller
        let px = plot_size(&root, ARM_FRAME, 0, k)?;
        let (mut xr, mut yr) = equal_scale(x, y, px);
        let mut reserve = 0;
        let spot = spot_for(lsize, px, &fig.normalised(xr, yr, span, px, k), k);
        if spot == Spot::Outside {
            reserve = lsize.0 + k.u(2.0 * legend::INSET);
            (xr, yr) = equal_scale(x, y, plot_size(&root, ARM_FRAME, reserve, k)?);
        }
        let mut chart =
            builder(&root, ARM_FRAME, reserve, k).build_cartesian_2d(xr.0..xr.1, yr.0..yr.1).map_err(perr)?;
        chart
            .configure_mesh()
            .x_desc(&fig.axis_labels.0)
            .y_desc(&fig.axis_labels.1)
            .x_label_formatter(&tick)
            .y_label_formatter(&tick)
            .label_style(k.font(14.0))
            .axis_desc_style(k.font(16.0))
            .bold_line_style(RGBColor(220, 220, 220).stroke_width(k.u(1.0)))
            .light_line_style(RGBColor(240, 240, 240).stroke_width(k.u(1.0)))
            .axis_style(BLACK.stroke_width(k.u(1.0)))
            .set_all_tick_mark_size(k.i(5.0))
            .max_light_lines(4)
            .draw()
            .map_err(perr)?;

        for g in &fig.ghosts {
            draw_line(&mut chart, g.points.clone(), &GHOST, k)?;
        }
        if let Some(s) = &fig.start {
            draw_line(&mut chart, s.points.clone(), &START, k)?;
        }
        // the target under everything of the arm, so that the end-effector dot stays visible
        // inside its ring when the arm reaches it
        if let Some((tx, ty, phi)) = fig.target {
            let g = color(2).to_rgba();
            if let Some(phi) = phi {
                let tip = (tx + 1.6 * arrow * phi.cos(), ty + 1.6 * arrow * phi.sin());
                draw_line(&mut chart, vec![(tx, ty), tip], &ArmFigure::target_dir_stroke(), k)?;
            }
            chart
                .draw_series(std::iter::once(legend::marker((tx, ty), Marker::Target, g, TARGET_RADIUS, k)))
                .map_err(perr)?;
        }
        if !fig.trail.is_empty() {
            let c = color(1).to_rgba();
            draw_line(&mut chart, fig.trail.clone(), &ArmFigure::trail_stroke(), k)?;
            chart.draw_series(fig.trail.iter().map(|&p| legend::marker(p, Marker::Circle, c, 2.0, k))).map_err(perr)?;
        }
        draw_line(&mut chart, fig.posture.points.clone(), &ArmFigure::arm_stroke(), k)?;
        let n = fig.posture.points.len();
        let joints = fig.posture.points.iter().take(n.saturating_sub(1));
        chart.draw_series(joints.map(|&p| legend::marker(p, Marker::Joint, BLACK.to_rgba(), 4.0, k))).map_err(perr)?;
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
            draw_line(&mut chart, vec![(ex, ey), tip], &ArmFigure::ee_axis_stroke(), k)?;
        }
        if let Some(&e) = fig.posture.points.last() {
            chart
                .draw_series(std::iter::once(legend::marker(e, Marker::Circle, color(3).to_rgba(), EE_RADIUS, k)))
                .map_err(perr)?;
        }
        let plot = chart.plotting_area().get_pixel_range();
        draw_legend_at(&root, legend_origin(spot, &plot, lsize, k), &entries, k)
    }
}

/// The arm figure, `width` × `height` SVG pixels with equal scale on both axes, as a file of
/// `format`.
pub fn arm(fig: &ArmFigure, width: u32, height: u32, format: Format) -> PlotResult<Vec<u8>> {
    render(&Arm { fig, width, height }, format)
}

/// Size of the GIF animations, pixels.
const GIF_SIZE: (u32, u32) = (600, 640);

/// Linear map from data coordinates to device pixels.
#[derive(Debug, Clone)]
struct PixelMap {
    x: (f64, f64),
    y: (f64, f64),
    px: std::ops::Range<i32>,
    py: std::ops::Range<i32>,
}

impl PixelMap {
    fn apply(&self, p: (f64, f64)) -> (i32, i32) {
        let fx = (p.0 - self.x.0) / (self.x.1 - self.x.0);
        let fy = (p.1 - self.y.0) / (self.y.1 - self.y.0);
        let w = f64::from(self.px.end - self.px.start);
        let h = f64::from(self.py.end - self.py.start);
        ((f64::from(self.px.start) + fx * w).round() as i32, (f64::from(self.py.end) - fy * h).round() as i32)
    }
}

/// Frame delays in hundredths of a second for frames shown at `times` (s), the last one for
/// `hold` s (or one step where `hold` is 0): rounded on the running total, so that the GIF
/// keeps real time, and at least 2 (browsers slow shorter delays down to 10).
#[must_use]
pub fn gif_delays(times: &[f64], hold: f64) -> Vec<u16> {
    let t0 = times.first().copied().unwrap_or(0.0);
    let cs = |t: f64| (100.0 * (t - t0)).round();
    let mut v: Vec<u16> = times.windows(2).map(|w| (cs(w[1]) - cs(w[0])).clamp(2.0, 65_535.0) as u16).collect();
    if !times.is_empty() {
        let last = if hold > 0.0 {
            (100.0 * hold).round().clamp(2.0, 65_535.0) as u16
        } else {
            v.last().copied().unwrap_or(10)
        };
        v.push(last);
    }
    v
}

/// A looping GIF of planar arm postures sampled at `times` (s), played in real time and drawn
/// to scale like [`animation_svg`], with a time bar and the time; the last frame stays for
/// `hold` s.
pub fn animation_gif(
    title: &str,
    frames: &[Vec<(f64, f64)>],
    times: &[f64],
    axis: (&str, &str),
    hold: f64,
) -> PlotResult<Vec<u8>> {
    raster::register_font();
    let k = Scale(1.0);
    let (w, h) = GIF_SIZE;
    let all = frames.iter().flatten();
    let x = padded_range(all.clone().map(|p| p.0));
    let y = padded_range(all.map(|p| p.1));
    let mut background = vec![255u8; w as usize * h as usize * 3];
    let (map, bar) = {
        let root = BitMapBackend::with_buffer(&mut background, (w, h)).into_drawing_area();
        let top = titled(&root, title, 17.0, k, true)?;
        let (body, strip) = top.split_vertically(top.dim_in_pixel().1.saturating_sub(50));
        let px = plot_size(&body, ARM_FRAME, 0, k)?;
        let (xr, yr) = equal_scale(x, y, px);
        let mut chart = builder(&body, ARM_FRAME, 0, k).build_cartesian_2d(xr.0..xr.1, yr.0..yr.1).map_err(perr)?;
        chart
            .configure_mesh()
            .x_desc(axis.0)
            .y_desc(axis.1)
            .x_label_formatter(&tick)
            .y_label_formatter(&tick)
            .label_style(k.font(13.0))
            .axis_desc_style(k.font(14.0))
            .bold_line_style(RGBColor(225, 225, 225))
            .light_line_style(RGBColor(242, 242, 242))
            .max_light_lines(4)
            .draw()
            .map_err(perr)?;
        let (px, py) = chart.plotting_area().get_pixel_range();
        let top_of_strip = strip.get_base_pixel().1;
        let bar = (px.start, top_of_strip + 8, px.end, top_of_strip + 14);
        root.draw(&Rectangle::new([(bar.0, bar.1), (bar.2, bar.3)], RGBColor(232, 232, 232).filled())).map_err(perr)?;
        root.present().map_err(perr)?;
        (PixelMap { x: xr, y: yr, px, py }, bar)
    };
    let t0 = times.first().copied().unwrap_or(0.0);
    let total = times.last().map_or(0.0, |t| t - t0);
    let delays = gif_delays(times, hold);
    let text = k.font(13.0).pos(Pos::new(HPos::Right, VPos::Top));
    let mut gif = raster::Gif::new(w, h)?;
    let mut rgb = background.clone();
    for (i, f) in frames.iter().enumerate() {
        rgb.copy_from_slice(&background);
        {
            let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
            let pts: Vec<(i32, i32)> = f.iter().map(|&p| map.apply(p)).collect();
            root.draw(&PathElement::new(pts.clone(), color(0).stroke_width(6))).map_err(perr)?;
            for (j, &p) in pts.iter().enumerate() {
                let m = if j + 1 == pts.len() {
                    legend::marker(p, Marker::Circle, color(3).to_rgba(), 6.0, k)
                } else {
                    legend::marker(p, Marker::Joint, BLACK.to_rgba(), 5.0, k)
                };
                root.draw(&m).map_err(perr)?;
            }
            let t = times.get(i).map_or(0.0, |t| t - t0);
            let frac = if total > 0.0 { (t / total).clamp(0.0, 1.0) } else { 1.0 };
            let filled = bar.0 + (frac * f64::from(bar.2 - bar.0)).round() as i32;
            root.draw(&Rectangle::new([(bar.0, bar.1), (filled, bar.3)], color(1).filled())).map_err(perr)?;
            root.draw_text(&format!("t = {t:.2} s of {total:.2} s"), &text, (bar.2, bar.3 + 6)).map_err(perr)?;
            root.present().map_err(perr)?;
        }
        gif.push(&rgb, delays.get(i).copied().unwrap_or(10))?;
    }
    gif.finish()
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

    /// Decodes a PNG: (width, height, RGB bytes).
    fn decode(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
        let mut reader = png::Decoder::new(std::io::Cursor::new(bytes)).read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!(info.color_type, png::ColorType::Rgb);
        buf.truncate(info.buffer_size());
        (info.width, info.height, buf)
    }

    fn count(rgb: &[u8], c: RGBColor) -> usize {
        rgb.chunks_exact(3).filter(|p| p[0] == c.0 && p[1] == c.1 && p[2] == c.2).count()
    }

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
    fn format_follows_the_extension() {
        assert_eq!(Format::for_path(Path::new("a/b.png")), Format::Png);
        assert_eq!(Format::for_path(Path::new("B.PNG")), Format::Png);
        assert_eq!(Format::for_path(Path::new("b.svg")), Format::Svg);
        assert_eq!(Format::for_path(Path::new("noext")), Format::Svg);
    }

    #[test]
    fn log_axis_labels_sensible_ticks() {
        // the convergence plot's range: every 1-2-5 step, not only 1 and 10
        let (major, minor) = log_ticks(0.3, 20.0);
        assert_eq!(major, vec![0.5, 1.0, 2.0, 5.0, 10.0, 20.0]);
        assert!(minor.contains(&3.0) && minor.contains(&0.4) && !minor.contains(&2.0), "{minor:?}");
        // many decades: every decade
        let (major, _) = log_ticks(1e-9, 20.0);
        assert_eq!(major.len(), 11);
        assert!((major[0] - 1e-9).abs() < 1e-24 && major[10] == 10.0, "{major:?}");
        // less than a decade: every integer multiple
        let (major, _) = log_ticks(0.25, 0.95);
        assert_eq!(major.len(), 7, "{major:?}");
        assert_eq!(log_ticks(-1.0, 1.0), (vec![], vec![]));
        // labels print as plain numbers
        assert_eq!(log_ticks(0.3, 20.0).0.iter().map(tick).collect::<Vec<_>>(), ["0.5", "1", "2", "5", "10", "20"]);
    }

    #[test]
    fn legend_samples_are_drawn_like_their_curves() {
        let total = Series::new("total", vec![(0.0, 1.0), (1.0, 1.0)], color(7)).dashed();
        let marked = Series::new("C", vec![(0.0, 1.0), (1.0, 2.0)], color(2)).with_marker(Marker::Triangle, 3, 1);
        let mut p = Panel::new("e", "t (s)", "E (J)", vec![total.clone(), marked.clone()]);
        p.hlines.push((0.5, "reference".into()));
        let e = p.entries();
        assert_eq!(e[0].line, Some(total.stroke()));
        assert_eq!(e[0].line.unwrap().dash, Some((8.0, 5.0)));
        assert_eq!(e[1].marker.map(|m| m.0), Some(Marker::Triangle));
        assert_eq!(e[2].line, Some(REFERENCE));
    }

    #[test]
    fn chart_has_labels_and_legend() {
        let p = Panel::new("q", "t (s)", "q (rad)", vec![Series::new("q1", vec![(0.0, 0.0), (1.0, -1.5)], color(0))]);
        let svg = String::from_utf8(chart("title", &[p], 600, 300, Format::Svg).unwrap()).unwrap();
        assert!(svg.starts_with("<svg") && svg.contains("t (s)") && svg.contains("q (rad)") && svg.contains("q1"));
        // the SVG names the font its layout was measured with, then a fallback
        assert!(svg.contains(r#"font-family="DejaVu Sans, sans-serif""#), "{svg:.400}");
    }

    #[test]
    fn png_chart_is_1600_wide_and_draws_the_reference_line_over_a_curve_on_it() {
        // q1 rests exactly on the reference line: the line must still show (black dashes)
        let rest = Series::new("q1", vec![(0.0, 0.0), (1.0, -1.5), (3.0, -1.5)], color(0));
        let mut p = Panel::new("q", "t (s)", "q (rad)", vec![rest]);
        p.hlines.push((-1.5, "−π/2 (hanging down)".into()));
        let (w, h, rgb) = decode(&chart("title", &[p], 800, 300, Format::Png).unwrap());
        assert_eq!((w, h), (1600, 680));
        // mostly white, with the curve colour present
        assert!(count(&rgb, RGBColor(255, 255, 255)) > rgb.len() / 3 / 2);
        assert!(count(&rgb, color(0)) > 1000);
        let dark = rgb.chunks_exact(3).filter(|p| p[0] < 90 && p[1] < 90 && p[2] < 90).count();
        assert!(dark > 2000, "{dark} dark pixels: the reference line is hidden");
    }

    fn reaching_arm() -> ArmFigure {
        ArmFigure {
            title: "arm".into(),
            subtitle: "converged; ‖e‖ = 0.4996 < 0.5".into(),
            axis_labels: ("x (m)".into(), "y (m)".into()),
            posture: Posture { points: vec![(0.0, 0.0), (4.0, 0.0), (4.0, 1.0)] },
            start: Some(Posture { points: vec![(0.0, 0.0), (4.0, 0.0), (5.0, 0.0)] }),
            ghosts: vec![],
            ghost_label: String::new(),
            trail: vec![(5.0, 0.0), (4.5, 0.6), (4.0, 1.0)],
            target: Some((4.0, 1.0, Some(0.5))),
            final_angle: None,
        }
    }

    #[test]
    fn arm_figure_is_drawn_to_scale() {
        let svg = String::from_utf8(arm(&reaching_arm(), 700, 500, Format::Svg).unwrap()).unwrap();
        assert!(svg.contains("x (m)") && svg.contains("final posture") && svg.contains("start posture"));
    }

    #[test]
    fn end_effector_dot_stays_visible_on_the_target() {
        // the arm ends exactly on the target: the red dot (radius 5 SVG px, 1600/700 times as
        // large in the PNG) must not be covered by the target marker
        let (w, _, rgb) = decode(&arm(&reaching_arm(), 700, 500, Format::Png).unwrap());
        assert_eq!(w, 1600);
        let r = EE_RADIUS * f64::from(PNG_WIDTH) / 700.0;
        let red = count(&rgb, color(3));
        // the dot in the plot and the legend's sample dot (both red; no arrow in this figure)
        assert!(red as f64 > 0.7 * std::f64::consts::PI * r * r, "{red} red pixels for a dot of radius {r:.1}");
    }

    #[test]
    fn the_legend_names_the_end_effector_axis_where_it_is_drawn() {
        let plain = reaching_arm();
        let ee = |fig: &ArmFigure| fig.entries().into_iter().find(|e| e.label.starts_with("end effector")).unwrap();
        assert_eq!((ee(&plain).label.as_str(), ee(&plain).line), ("end effector", None));
        // a planar target: the red stub along the end effector's x axis is drawn, and named
        let fig = ArmFigure { final_angle: Some(1.2), ..reaching_arm() };
        let entry = ee(&fig);
        assert_eq!(entry.label, "end effector and its x axis");
        assert_eq!(entry.line, Some(ArmFigure::ee_axis_stroke()));
        assert_eq!(entry.line.unwrap().color, color(3).to_rgba(), "the stub's red");
        let svg = String::from_utf8(arm(&fig, 700, 500, Format::Svg).unwrap()).unwrap();
        assert!(svg.contains("end effector and its x axis"), "{svg:.300}");
    }

    /// The x and y of every legend frame in an SVG chart (its outline: no fill, 0.4 opaque).
    fn legend_frames(svg: &str) -> Vec<(i64, i64)> {
        let attr = |tag: &str, name: &str| -> i64 {
            let start = tag.find(&format!(" {name}=\"")).unwrap() + name.len() + 3;
            tag[start..].split('"').next().unwrap().parse().unwrap()
        };
        svg.lines()
            .filter(|l| l.starts_with("<rect") && l.contains(r#"opacity="0.4" fill="none""#))
            .map(|l| (attr(l, "x"), attr(l, "y")))
            .collect()
    }

    #[test]
    fn the_panels_of_a_chart_put_their_legends_in_the_same_place() {
        // pendulum3's figure: the upper panel's curves leave no corner free, the lower panel's
        // leave the upper right one free; both legends go outside, at the same x
        let curve = |f: &dyn Fn(f64) -> f64| (0..=100).map(|i| f64::from(i) / 10.0).map(|t| (t, f(t))).collect();
        let full = Panel::new(
            "everywhere",
            "t (s)",
            "q (rad)",
            vec![Series::new("up", curve(&|t| t), color(0)), Series::new("down", curve(&|t| 10.0 - t), color(1))],
        );
        let low = Panel::new("low", "t (s)", "q (rad)", vec![Series::new("flat", curve(&|t| -t / 10.0), color(0))]);
        for panels in [vec![full.clone(), low.clone()], vec![low.clone(), full.clone()]] {
            let svg = String::from_utf8(chart("t", &panels, 900, 400, Format::Svg).unwrap()).unwrap();
            let frames = legend_frames(&svg);
            assert_eq!(frames.len(), 2, "{frames:?}");
            assert_eq!(frames[0].0, frames[1].0, "legends at different places: {frames:?}");
        }
        // two panels with the same free corner keep their legends inside it, where a chart of
        // one such panel has it
        let svg = |panels: &[Panel]| String::from_utf8(chart("t", panels, 900, 400, Format::Svg).unwrap()).unwrap();
        let alone = legend_frames(&svg(std::slice::from_ref(&low)));
        let frames = legend_frames(&svg(&[low.clone(), low]));
        assert_eq!(frames.len(), 2);
        assert_eq!((frames[0].0, frames[1].0), (alone[0].0, alone[0].0), "{frames:?} against {alone:?}");
    }

    #[test]
    fn gif_delays_keep_real_time() {
        let t: Vec<f64> = (0..7).map(|i| f64::from(i) * 0.05).collect();
        assert_eq!(gif_delays(&t, 1.0), vec![5, 5, 5, 5, 5, 5, 100]);
        assert_eq!(gif_delays(&[0.0, 0.033, 0.066, 0.1], 0.0), vec![3, 4, 3, 3]);
        assert!(gif_delays(&[], 1.0).is_empty());
    }

    #[test]
    fn animation_svg_has_one_value_per_frame() {
        let frames = vec![vec![(0.0, 0.0), (1.0, 0.0)], vec![(0.0, 0.0), (0.0, -1.0)], vec![(0.0, 0.0), (-1.0, 0.0)]];
        let svg = animation_svg("pendulum", &frames, &[0.0, 0.5, 1.0], ("x (m)", "y (m)"));
        assert!(svg.contains(r#"keyTimes="0.00000;0.50000;1.00000""#));
        assert_eq!(svg.matches("<animate attributeName=\"cx\"").count(), 2);
    }

    #[test]
    fn animation_gif_has_a_frame_per_posture() {
        let frames = vec![vec![(0.0, 0.0), (1.0, 0.0)], vec![(0.0, 0.0), (0.0, -1.0)], vec![(0.0, 0.0), (-1.0, 0.0)]];
        let bytes = animation_gif("pendulum", &frames, &[0.0, 0.5, 1.0], ("x (m)", "y (m)"), 0.0).unwrap();
        assert_eq!(&bytes[..6], b"GIF89a");
        let mut d = gif::DecodeOptions::new().read_info(std::io::Cursor::new(bytes)).unwrap();
        assert_eq!((d.width(), d.height()), (u16::try_from(GIF_SIZE.0).unwrap(), u16::try_from(GIF_SIZE.1).unwrap()));
        let mut delays = Vec::new();
        while let Some(f) = d.read_next_frame().unwrap() {
            delays.push(f.delay);
        }
        assert_eq!(delays, vec![50, 50, 50]);
    }
}
