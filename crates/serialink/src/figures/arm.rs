//! Planar arm figures: the final posture drawn to scale (one metre as long across as up)
//! with its joints, faded intermediate postures, the end-effector trail and the target.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::layout::{
    ARM_FRAME, builder, draw_grid, draw_legend_at, draw_line, equal_scale, legend_origin, padded_range, plot_size,
    spot_for, titled,
};
use super::legend::{self, Entry, Marker, Spot, Stroke};
use super::render::{Drawing, render};
use super::style::{Format, PlotResult, Scale, color, perr};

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
        draw_grid(&mut chart, &fig.axis_labels.0, &fig.axis_labels.1, k)?;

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
#[cfg(test)]
mod tests {
    use super::*;
    use crate::figures::style::PNG_WIDTH;
    use crate::figures::testkit::{count, decode};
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
}
