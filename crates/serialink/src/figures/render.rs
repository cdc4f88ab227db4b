//! One figure drawn once, generically over the plotters backend, and rendered as the bytes
//! of a file of its [`Format`]: SVG text, or a PNG [`PNG_WIDTH`] pixels wide that is the same
//! layout scaled up, its text set in the bundled font ([`super::raster`]).

use plotters::coord::Shift;
use plotters::prelude::*;

use super::raster;
use super::style::{Format, PNG_WIDTH, PlotResult, Scale, perr};

pub(super) trait Drawing {
    /// Size in SVG pixels.
    fn size(&self) -> (u32, u32);
    /// Draws the whole figure on `root` at scale `k`.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, k: Scale) -> PlotResult<()>;
}

/// The bytes of `fig` as a file of `format`.
pub(super) fn render(fig: &impl Drawing, format: Format) -> PlotResult<Vec<u8>> {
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
