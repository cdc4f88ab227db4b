//! The report the experiments write into: `report.md` as it grows, and every file written
//! beside it (figures in the chosen formats, animations, CSV).

use std::path::PathBuf;

use crate::cli::FigureFormats;
use crate::error::CliError;
use crate::figures::{Format, PlotResult, write_figure};
use crate::outfile::write_atomic;

/// Collects the report while the experiments run.
pub(super) struct Demo {
    /// The output folder.
    pub(super) out: PathBuf,
    /// `report.md` so far.
    pub(super) md: String,
    /// Every file written into `out`, in order.
    pub(super) files: Vec<String>,
    /// The figure formats asked for.
    pub(super) formats: FigureFormats,
}

impl Demo {
    pub(super) fn write(&mut self, name: &str, contents: &str) -> Result<(), CliError> {
        write_atomic(&self.out.join(name), contents.as_bytes())?;
        self.files.push(name.to_string());
        Ok(())
    }

    pub(super) fn png(&self) -> bool {
        matches!(self.formats, FigureFormats::Png | FigureFormats::Both)
    }

    pub(super) fn svg(&self) -> bool {
        matches!(self.formats, FigureFormats::Svg | FigureFormats::Both)
    }

    /// Draws figure `stem` in every chosen format: `stem.png`, `stem.svg`.
    pub(super) fn figure(&mut self, stem: &str, draw: impl Fn(Format) -> PlotResult<Vec<u8>>) -> Result<(), CliError> {
        let formats = [(self.png(), Format::Png), (self.svg(), Format::Svg)];
        for format in formats.into_iter().filter_map(|(on, f)| on.then_some(f)) {
            let name = format!("{stem}.{}", format.extension());
            write_figure(&self.out.join(&name), draw(format))?;
            self.files.push(name);
        }
        Ok(())
    }

    /// Writes animation `stem` in every chosen format: `stem.gif`, and `stem.svg` (SMIL).
    pub(super) fn animation(
        &mut self,
        stem: &str,
        gif: impl FnOnce() -> PlotResult<Vec<u8>>,
        svg: impl FnOnce() -> String,
    ) -> Result<(), CliError> {
        if self.png() {
            let name = format!("{stem}.gif");
            write_figure(&self.out.join(&name), gif())?;
            self.files.push(name);
        }
        if self.svg() {
            self.write(&format!("{stem}.svg"), &svg())?;
        }
        Ok(())
    }

    /// Markdown showing figure `stem`: the PNG (with a link to the SVG where there is one), or
    /// the SVG. With `animation`, the GIF in place of the PNG.
    pub(super) fn shows(&self, alt: &str, stem: &str, animation: bool) -> String {
        let bitmap = if animation { "gif" } else { "png" };
        match self.formats {
            FigureFormats::Png => format!("![{alt}]({stem}.{bitmap})"),
            FigureFormats::Svg => format!("![{alt}]({stem}.svg)"),
            FigureFormats::Both => format!("![{alt}]({stem}.{bitmap}) ([SVG]({stem}.svg))"),
        }
    }
}

/// `q` as `[a, b, c]`, three decimals each.
pub(super) fn fmt_q(q: &[f64]) -> String {
    let items: Vec<String> = q.iter().map(|v| format!("{v:.3}")).collect();
    format!("[{}]", items.join(", "))
}
