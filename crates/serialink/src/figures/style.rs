//! What every figure shares: the drawing-error type, the palette and font, the file
//! [`Format`] and the [`Scale`] from SVG pixels to device pixels.

use std::path::Path;

use plotters::prelude::*;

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

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn format_follows_the_extension() {
        assert_eq!(Format::for_path(Path::new("a/b.png")), Format::Png);
        assert_eq!(Format::for_path(Path::new("B.PNG")), Format::Png);
        assert_eq!(Format::for_path(Path::new("b.svg")), Format::Svg);
        assert_eq!(Format::for_path(Path::new("noext")), Format::Svg);
    }
}
