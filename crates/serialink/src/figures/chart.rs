//! Charts: curves over time or iterations in stacked panels sharing the width, with
//! reference lines, logarithmic axes and one legend place for every panel.

use plotters::coord::Shift;
use plotters::coord::ranged1d::ValueFormatter;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use super::layout::{
    CHART_FRAME, builder, draw_grid, draw_legend_at, draw_line, free_corners_for, legend_origin, padded_range,
    plot_size, titled,
};
use super::legend::{self, Entry, Marker, Spot, Stroke};
use super::render::{Drawing, render};
use super::style::{Format, PlotResult, Scale, perr};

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
    draw_grid(&mut chart, &panel.x_label, &panel.y_label, k)?;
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
#[cfg(test)]
mod tests {
    use super::*;
    use crate::figures::layout::tick;
    use crate::figures::style::color;
    use crate::figures::testkit::{count, decode};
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
}
