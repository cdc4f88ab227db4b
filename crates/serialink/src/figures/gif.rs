//! GIF animations of an arm's motion: a looping GIF played in real time, drawn to scale,
//! with a time bar and the time.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::layout::{ARM_FRAME, builder, equal_scale, padded_range, plot_size, tick, titled};
use super::legend::{self, Marker};
use super::raster;
use super::style::{PlotResult, Scale, color, perr};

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
/// to scale like [`super::animation_svg`], with a time bar and the time; the last frame stays for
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

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn gif_delays_keep_real_time() {
        let t: Vec<f64> = (0..7).map(|i| f64::from(i) * 0.05).collect();
        assert_eq!(gif_delays(&t, 1.0), vec![5, 5, 5, 5, 5, 5, 100]);
        assert_eq!(gif_delays(&[0.0, 0.033, 0.066, 0.1], 0.0), vec![3, 4, 3, 3]);
        assert!(gif_delays(&[], 1.0).is_empty());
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
