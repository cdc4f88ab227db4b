//! The layout shared by charts, arm figures and GIF animations: padded and equal-scale data
//! ranges, the frame around a plotting area, headings, tick labels, lines, and where a
//! legend goes ([`super::legend`]: a corner without data, or outside the plotting area).

use plotters::coord::Shift;
use plotters::coord::ranged1d::ValueFormatter;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::legend::{self, Corner, Entry, Spot, Stroke};
use super::style::{PlotResult, Scale, perr};

/// Range [lo, hi] of `values`, padded by 5 % (a flat range is widened to stay visible).
pub(super) fn padded_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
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

/// Sizes around a chart's plotting area, SVG pixels: margin, x-label band, y-label band.
#[derive(Debug, Clone, Copy)]
pub(super) struct Frame {
    margin: f64,
    x_labels: f64,
    y_labels: f64,
}

pub(super) const CHART_FRAME: Frame = Frame { margin: 12.0, x_labels: 42.0, y_labels: 70.0 };
pub(super) const ARM_FRAME: Frame = Frame { margin: 14.0, x_labels: 42.0, y_labels: 60.0 };

/// A chart builder on `area` with `frame` and `reserve` device pixels kept free on the right
/// (for an outside legend).
pub(super) fn builder<'a, 'b, DB: DrawingBackend>(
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
pub(super) fn plot_size<DB: DrawingBackend>(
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
pub(super) fn free_corners_for(
    legend: (u32, u32),
    plot: (u32, u32),
    paths: &[Vec<(f64, f64)>],
    k: Scale,
) -> Vec<Corner> {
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
pub(super) fn spot_for(legend: (u32, u32), plot: (u32, u32), paths: &[Vec<(f64, f64)>], k: Scale) -> Spot {
    legend::shared(&[free_corners_for(legend, plot, paths, k)])
}

/// Top-left corner (device pixels, absolute) of a legend of `size` at `spot` of the plotting
/// area spanning `plot` (absolute pixel ranges).
pub(super) fn legend_origin(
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
pub(super) fn draw_legend_at<DB: DrawingBackend>(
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
pub(super) fn titled<DB: DrawingBackend>(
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

/// A tick label: at most four decimals, trailing zeros dropped.
pub(super) fn tick(v: &f64) -> String {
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

/// The grid, tick labels and axis descriptions of a chart or an arm figure, in one style.
pub(super) fn draw_grid<'a, DB, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf64, Y>>,
    x_label: &str,
    y_label: &str,
    k: Scale,
) -> PlotResult<()>
where
    DB: DrawingBackend + 'a,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64> + 'a,
{
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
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
        .map_err(perr)
}

/// A line through `points`, solid or dashed as `stroke` says, in data coordinates.
pub(super) fn draw_line<'a, DB, Y>(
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

/// Widens one of the ranges `x`, `y` (about its centre) so that one unit spans as many pixels
/// across as up on a plotting area of `pixels` = (width, height).
pub(super) fn equal_scale(x: (f64, f64), y: (f64, f64), pixels: (u32, u32)) -> ((f64, f64), (f64, f64)) {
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
}
