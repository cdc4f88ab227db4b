//! Legends of the figures, drawn by serialink rather than by plotters' series labels, so that
//! every sample is drawn exactly like its curve (same width, dash pattern and marker) and the
//! box goes where no data is: a free corner of the plotting area if there is one, else outside,
//! to the right of it. Where it goes is a pure function of the data ([`free_corners`], and
//! [`shared`] for the panels of one figure).

use plotters::coord::Shift;
use plotters::element::{DashedPathElement, Drawable, PointCollection};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters_backend::{BackendCoord, DrawingErrorKind};

use super::style::{PlotResult, Scale, perr};

/// Label font size, SVG pixels.
const FONT_SIZE: f64 = 13.0;
/// Padding inside the box, SVG pixels.
const PAD: f64 = 8.0;
/// Length of a line sample, SVG pixels.
const SAMPLE: f64 = 34.0;
/// Space between sample and label, SVG pixels.
const GAP: f64 = 8.0;
/// Height of one entry, SVG pixels.
const ROW: f64 = 20.0;
/// Gap between the plotting area's frame and an inside legend, or between the plotting area
/// and an outside legend, SVG pixels.
pub const INSET: f64 = 10.0;
/// Distance the box keeps from any data, SVG pixels.
pub const CLEARANCE: f64 = 6.0;

/// A line as drawn: colour, width and dash pattern.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stroke {
    /// Colour (with opacity).
    pub color: RGBAColor,
    /// Width, SVG pixels.
    pub width: f64,
    /// (dash, gap) lengths in SVG pixels; `None` for a solid line.
    pub dash: Option<(f64, f64)>,
}

impl Stroke {
    /// A solid line.
    #[must_use]
    pub fn solid(color: RGBAColor, width: f64) -> Self {
        Self { color, width, dash: None }
    }

    /// A dashed line.
    #[must_use]
    pub fn dashed(color: RGBAColor, width: f64, dash: f64, gap: f64) -> Self {
        Self { color, width, dash: Some((dash, gap)) }
    }

    /// The plotters style at scale `k`.
    pub(crate) fn style(&self, k: Scale) -> ShapeStyle {
        ShapeStyle { color: self.color, filled: false, stroke_width: k.u(self.width) }
    }
}

/// Point markers (on curves, in legends, the IK target).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marker {
    /// Filled disc.
    Circle,
    /// Ring with a white inside.
    HollowCircle,
    /// Filled square.
    Square,
    /// Square outline with a white inside.
    HollowSquare,
    /// Filled triangle, point up.
    Triangle,
    /// Filled diamond.
    Diamond,
    /// A joint of an arm: white disc with a black ring.
    Joint,
    /// The IK target: a ring with four ticks outside it (a point drawn inside stays visible).
    Target,
}

/// A marker of `radius` (SVG pixels) at `at`, in any coordinate system (data coordinates in a
/// chart, pixels on a drawing area).
pub(crate) fn marker<C>(at: C, m: Marker, color: RGBAColor, radius: f64, k: Scale) -> MarkerElement<C> {
    MarkerElement {
        at,
        marker: m,
        color,
        radius: k.i(radius).max(1),
        stroke: k.u(1.5),
        thick: k.u(2.0),
        thin: k.u(1.0),
    }
}

/// A plotters element that draws one [`Marker`] ([`marker`] builds it).
#[derive(Debug, Clone)]
pub(crate) struct MarkerElement<C> {
    at: C,
    marker: Marker,
    color: RGBAColor,
    /// Radius, device pixels.
    radius: i32,
    /// Outline widths, device pixels.
    stroke: u32,
    thick: u32,
    thin: u32,
}

impl<'a, C: 'a> PointCollection<'a, C> for &'a MarkerElement<C> {
    type Point = &'a C;
    type IntoIter = std::iter::Once<&'a C>;
    fn point_iter(self) -> Self::IntoIter {
        std::iter::once(&self.at)
    }
}

impl<C, DB: DrawingBackend> Drawable<DB> for MarkerElement<C> {
    fn draw<I: Iterator<Item = BackendCoord>>(
        &self,
        mut pos: I,
        backend: &mut DB,
        _: (u32, u32),
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        let Some((x, y)) = pos.next() else { return Ok(()) };
        let r = self.radius;
        let ru = r.unsigned_abs();
        let fill = self.color.filled();
        let paper = WHITE.filled();
        let outline = |w: u32| ShapeStyle { color: self.color, filled: false, stroke_width: w };
        let at = |dx: i32, dy: i32| (x + dx, y + dy);
        match self.marker {
            Marker::Circle => backend.draw_circle((x, y), ru, &fill, true),
            Marker::HollowCircle => {
                backend.draw_circle((x, y), ru, &paper, true)?;
                backend.draw_circle((x, y), ru, &outline(self.stroke), false)
            }
            Marker::Square => backend.draw_rect(at(-r, -r), at(r, r), &fill, true),
            Marker::HollowSquare => {
                backend.draw_rect(at(-r, -r), at(r, r), &paper, true)?;
                backend.draw_rect(at(-r, -r), at(r, r), &outline(self.stroke), false)
            }
            Marker::Triangle => {
                let h = (f64::from(r) * 1.15).round() as i32;
                backend.fill_polygon([at(0, -h), at(h, h * 3 / 4), at(-h, h * 3 / 4)], &fill)
            }
            Marker::Diamond => {
                let h = (f64::from(r) * 1.3).round() as i32;
                backend.fill_polygon([at(0, -h), at(h, 0), at(0, h), at(-h, 0)], &fill)
            }
            Marker::Joint => {
                backend.draw_circle((x, y), ru, &paper, true)?;
                let ring = ShapeStyle { color: BLACK.to_rgba(), filled: false, stroke_width: self.thin };
                backend.draw_circle((x, y), ru, &ring, false)
            }
            Marker::Target => {
                let style = outline(self.thick);
                backend.draw_circle((x, y), ru, &style, false)?;
                let out = (f64::from(r) * 1.7).round() as i32;
                for (a, b) in [((r, 0), (out, 0)), ((-r, 0), (-out, 0)), ((0, r), (0, out)), ((0, -r), (0, -out))] {
                    backend.draw_line(at(a.0, a.1), at(b.0, b.1), &style)?;
                }
                Ok(())
            }
        }
    }
}

/// A line in pixel coordinates of `area`, solid or dashed as `stroke` says.
pub(crate) fn line<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    points: Vec<(i32, i32)>,
    stroke: &Stroke,
    k: Scale,
) -> PlotResult<()> {
    let style = stroke.style(k);
    match stroke.dash {
        Some((dash, gap)) => area.draw(&DashedPathElement::new(points, k.u(dash), k.u(gap), style)),
        None => area.draw(&PathElement::new(points, style)),
    }
    .map_err(perr)
}

/// One legend entry: its text and how its sample is drawn (a line, a marker, or both).
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    /// Text.
    pub label: String,
    /// The line sample, if any.
    pub line: Option<Stroke>,
    /// The marker sample (shape, colour, radius in SVG pixels), drawn over the line's middle.
    pub marker: Option<(Marker, RGBAColor, f64)>,
}

impl Entry {
    /// An entry with a line sample.
    pub fn line(label: impl Into<String>, stroke: Stroke) -> Self {
        Self { label: label.into(), line: Some(stroke), marker: None }
    }

    /// The same entry with a marker on its sample.
    #[must_use]
    pub fn with_marker(mut self, m: Marker, color: RGBAColor, radius: f64) -> Self {
        self.marker = Some((m, color, radius));
        self
    }
}

/// Size (width, height) in pixels of the legend of `entries` at scale `k`.
pub(crate) fn size<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
    k: Scale,
) -> PlotResult<(u32, u32)> {
    let font = k.font(FONT_SIZE);
    let mut text = 0;
    for e in entries {
        text = text.max(area.estimate_text_size(&e.label, &font).map_err(perr)?.0);
    }
    let n = entries.len() as f64;
    Ok((k.u(2.0 * PAD + SAMPLE + GAP) + text, k.u(2.0 * PAD + n * ROW)))
}

/// Draws the legend with its top-left corner at `at` (pixels relative to `area`).
pub(crate) fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    at: (i32, i32),
    entries: &[Entry],
    k: Scale,
) -> PlotResult<()> {
    if entries.is_empty() {
        return Ok(());
    }
    let (w, h) = size(area, entries, k)?;
    let corner = (at.0 + w as i32, at.1 + h as i32);
    area.draw(&Rectangle::new([at, corner], WHITE.filled())).map_err(perr)?;
    area.draw(&Rectangle::new([at, corner], BLACK.mix(0.4).stroke_width(1))).map_err(perr)?;
    let font = k.font(FONT_SIZE).pos(Pos::new(HPos::Left, VPos::Center));
    for (i, e) in entries.iter().enumerate() {
        let y = at.1 + k.i(PAD + ROW * (i as f64 + 0.5));
        let (x0, x1) = (at.0 + k.i(PAD), at.0 + k.i(PAD + SAMPLE));
        if let Some(s) = &e.line {
            line(area, vec![(x0, y), (x1, y)], s, k)?;
        }
        if let Some((m, c, r)) = e.marker {
            area.draw(&marker(((x0 + x1) / 2, y), m, c, r, k)).map_err(perr)?;
        }
        area.draw_text(&e.label, &font, (x1 + k.i(GAP), y)).map_err(perr)?;
    }
    Ok(())
}

/// A corner of the plotting area.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Corner {
    /// Top right.
    UpperRight,
    /// Top left.
    UpperLeft,
    /// Bottom right.
    LowerRight,
    /// Bottom left.
    LowerLeft,
}

/// Where a legend goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Spot {
    /// Inside the plotting area, in this corner (no data under it).
    Inside(Corner),
    /// Outside the plotting area, to its right (every corner holds data).
    Outside,
}

/// The corners in the order a legend takes them.
const CORNERS: [Corner; 4] = [Corner::UpperRight, Corner::UpperLeft, Corner::LowerRight, Corner::LowerLeft];

/// Where the legends of the panels of one figure go, given the [`free_corners`] of each
/// panel's legend: all in the first corner that is free in every panel, else all outside.
/// Every panel then shows its legend in the same place.
#[must_use]
pub fn shared(free: &[Vec<Corner>]) -> Spot {
    CORNERS.into_iter().find(|c| free.iter().all(|f| f.contains(c))).map_or(Spot::Outside, Spot::Inside)
}

/// The corners, in the order upper right, upper left, lower right, lower left, where a legend
/// of `size`, `inset` away from the frame and grown by `clearance`, touches none of the
/// `paths`.
///
/// Everything is in normalised plot coordinates: 0…1 across the plotting area from the left,
/// 0…1 up from the bottom (so sizes are fractions of the plot's width and height). `paths` are
/// the polylines of the data, a single point being a path of one point; parts outside 0…1 are
/// off the plot and count only where they cross it.
#[must_use]
pub fn free_corners(
    size: (f64, f64),
    inset: (f64, f64),
    clearance: (f64, f64),
    paths: &[Vec<(f64, f64)>],
) -> Vec<Corner> {
    let (w, h) = size;
    if w + 2.0 * inset.0 > 1.0 || h + 2.0 * inset.1 > 1.0 {
        return Vec::new();
    }
    let mut free = Vec::new();
    for corner in CORNERS {
        let x0 = match corner {
            Corner::UpperRight | Corner::LowerRight => 1.0 - inset.0 - w,
            Corner::UpperLeft | Corner::LowerLeft => inset.0,
        };
        let y0 = match corner {
            Corner::UpperRight | Corner::UpperLeft => 1.0 - inset.1 - h,
            Corner::LowerRight | Corner::LowerLeft => inset.1,
        };
        let rect =
            Rect { x0: x0 - clearance.0, y0: y0 - clearance.1, x1: x0 + w + clearance.0, y1: y0 + h + clearance.1 };
        if !paths.iter().any(|p| rect.meets_path(p)) {
            free.push(corner);
        }
    }
    free
}

/// An axis-aligned rectangle in normalised plot coordinates.
#[derive(Debug, Clone, Copy)]
struct Rect {
    x0: f64,
    y0: f64,
    x1: f64,
    y1: f64,
}

impl Rect {
    fn contains(&self, p: (f64, f64)) -> bool {
        p.0 >= self.x0 && p.0 <= self.x1 && p.1 >= self.y0 && p.1 <= self.y1
    }

    fn meets_path(&self, path: &[(f64, f64)]) -> bool {
        match path {
            [] => false,
            [p] => self.contains(*p),
            _ => path.windows(2).any(|s| self.meets_segment(s[0], s[1])),
        }
    }

    /// Whether the segment a–b touches the rectangle (Liang–Barsky clipping).
    fn meets_segment(&self, a: (f64, f64), b: (f64, f64)) -> bool {
        if !(a.0.is_finite() && a.1.is_finite() && b.0.is_finite() && b.1.is_finite()) {
            return false;
        }
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for (p, q) in [(-dx, a.0 - self.x0), (dx, self.x1 - a.0), (-dy, a.1 - self.y0), (dy, self.y1 - a.1)] {
            if p == 0.0 {
                if q < 0.0 {
                    return false;
                }
            } else {
                let t = q / p;
                if p < 0.0 {
                    t0 = t0.max(t);
                } else {
                    t1 = t1.min(t);
                }
                if t0 > t1 {
                    return false;
                }
            }
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SIZE: (f64, f64) = (0.3, 0.2);
    const INSET: (f64, f64) = (0.02, 0.02);
    const CLEAR: (f64, f64) = (0.01, 0.01);

    /// Where one legend goes: its first free corner, else outside.
    fn place(size: (f64, f64), inset: (f64, f64), clearance: (f64, f64), paths: &[Vec<(f64, f64)>]) -> Spot {
        shared(&[free_corners(size, inset, clearance, paths)])
    }

    fn curve(f: impl Fn(f64) -> f64) -> Vec<(f64, f64)> {
        (0..=200).map(|i| f64::from(i) / 200.0).map(|x| (x, f(x))).collect()
    }

    #[test]
    fn empty_plot_takes_the_upper_right_corner() {
        assert_eq!(place(SIZE, INSET, CLEAR, &[]), Spot::Inside(Corner::UpperRight));
    }

    #[test]
    fn a_falling_curve_leaves_the_upper_right_corner_free() {
        // a decaying error from the top left to the bottom right
        let p = curve(|x| (1.0 - x).powi(3));
        assert_eq!(place(SIZE, INSET, CLEAR, &[p]), Spot::Inside(Corner::UpperRight));
    }

    #[test]
    fn a_rising_curve_and_a_plateau_push_the_legend_down() {
        // the dissipated energy rises to a plateau near the top: both upper corners are taken
        let rising = curve(|x| 0.95 * (1.0 - (-8.0 * x).exp()));
        let top_left = vec![(0.0, 0.95), (0.4, 0.95)];
        assert_eq!(place(SIZE, INSET, CLEAR, &[rising, top_left]), Spot::Inside(Corner::LowerRight));
    }

    #[test]
    fn a_reference_line_counts_as_data() {
        // a horizontal line across the whole plot at the height of the lower legends and
        // another across the upper ones: no corner is free
        let lines = vec![vec![(0.0, 0.1), (1.0, 0.1)], vec![(0.0, 0.9), (1.0, 0.9)]];
        assert_eq!(place(SIZE, INSET, CLEAR, &lines), Spot::Outside);
        // lines that pass below the upper boxes leave them free
        let lines = vec![vec![(0.0, 0.5), (1.0, 0.5)]];
        assert_eq!(place(SIZE, INSET, CLEAR, &lines), Spot::Inside(Corner::UpperRight));
    }

    #[test]
    fn curves_through_every_corner_put_it_outside() {
        let diagonal = curve(|x| x);
        let anti = curve(|x| 1.0 - x);
        assert_eq!(place(SIZE, INSET, CLEAR, &[diagonal, anti]), Spot::Outside);
    }

    #[test]
    fn a_single_point_in_a_corner_is_avoided() {
        let point = vec![vec![(0.9, 0.9)]];
        assert_eq!(place(SIZE, INSET, CLEAR, &point), Spot::Inside(Corner::UpperLeft));
    }

    #[test]
    fn a_segment_crossing_the_box_without_a_vertex_inside_counts() {
        // from below the plot to above it, through the upper-right box, no vertex in it
        let crossing = vec![vec![(0.85, -1.0), (0.85, 2.0)]];
        assert_ne!(place(SIZE, INSET, CLEAR, &crossing), Spot::Inside(Corner::UpperRight));
    }

    #[test]
    fn a_legend_larger_than_the_plot_goes_outside() {
        assert_eq!(place((0.99, 0.2), INSET, CLEAR, &[]), Spot::Outside);
    }

    #[test]
    fn the_panels_of_a_figure_share_the_first_corner_free_in_all() {
        use Corner::{LowerLeft, LowerRight, UpperLeft, UpperRight};
        assert_eq!(shared(&[vec![UpperRight, LowerLeft], vec![UpperLeft, LowerLeft]]), Spot::Inside(LowerLeft));
        assert_eq!(shared(&[vec![UpperRight, UpperLeft], vec![UpperLeft]]), Spot::Inside(UpperLeft));
        // one panel without a free corner puts every legend outside, not only its own
        assert_eq!(shared(&[vec![UpperRight], vec![]]), Spot::Outside);
        assert_eq!(shared(&[vec![LowerRight]]), Spot::Inside(LowerRight));
        assert_eq!(shared(&[]), Spot::Inside(UpperRight));
        // the corners come in the order the legends take them
        let p = curve(|x| x);
        assert_eq!(free_corners(SIZE, INSET, CLEAR, &[p]), vec![UpperLeft, LowerRight]);
    }

    #[test]
    fn non_finite_points_are_ignored() {
        let p = vec![vec![(f64::NAN, 0.9), (f64::INFINITY, 0.9), (0.9, f64::NEG_INFINITY)]];
        assert_eq!(place(SIZE, INSET, CLEAR, &p), Spot::Inside(Corner::UpperRight));
    }
}
