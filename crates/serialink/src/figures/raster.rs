//! Bitmaps into file bytes: the font that plotters sets text in, PNG images (`png`) and looping
//! GIF animations (`gif`), all encoded in memory so that the caller writes the file.
//!
//! Text is set in DejaVu Sans, bundled in `assets/fonts/` (source and licence in its README)
//! and registered with plotters' `ab_glyph` renderer: the figures look the same on every
//! machine, one without system fonts included, and no font is looked up through fontconfig.
//! GIF frames share one palette made for the figures' colours (white, black and the ten curve
//! colours, each blended with white in 23 steps); each frame after the first holds only the
//! rectangle that changed, and a frame that changes nothing lengthens the one before.

use std::borrow::Cow;
use std::sync::{Once, OnceLock};

use plotters::style::FontStyle;

use super::style::{FONT, PALETTE, PlotResult, perr};

/// DejaVu Sans 2.37, unmodified (`assets/fonts/README.md`).
static DEJAVU_SANS: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// Registers the bundled font as the figures' font family; every drawing calls this first
/// (plotters measures text with it for SVG too).
pub fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // a font that does not parse leaves the family unregistered, and drawing then fails
        // with plotters' "font unavailable", reported as a figure error naming the file
        let registered = plotters::style::register_font(FONT, FontStyle::Normal, DEJAVU_SANS).is_ok();
        debug_assert!(registered, "the bundled font parses");
    });
}

/// An 8-bit RGB image (`rgb`: `width`·`height`·3 bytes, rows top to bottom) as PNG bytes.
pub fn png(rgb: &[u8], width: u32, height: u32) -> PlotResult<Vec<u8>> {
    let mut out = Vec::new();
    let mut encoder = png::Encoder::new(&mut out, width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    // figures are mostly flat colour: the fast deflate loses little size and saves much time
    encoder.set_compression(png::Compression::Fast);
    let mut writer = encoder.write_header().map_err(perr)?;
    writer.write_image_data(rgb).map_err(perr)?;
    writer.finish().map_err(perr)?;
    Ok(out)
}

/// A looping GIF animation built frame by frame from RGB images of one size.
pub struct Gif {
    encoder: gif::Encoder<Vec<u8>>,
    width: usize,
    height: usize,
    /// The last frame pushed (RGB), to find what the next one changes.
    previous: Vec<u8>,
    /// The frame not yet written: its delay grows while the next frames change nothing.
    pending: Option<gif::Frame<'static>>,
    /// Palette index of each cell of the 5-bit RGB cube, [`UNKNOWN`] until a pixel needs it.
    lut: Vec<u16>,
}

/// A cell of [`Gif::lut`] not looked up yet.
const UNKNOWN: u16 = u16::MAX;

/// The palette index that leaves the previous frame's pixel in place.
const TRANSPARENT: u8 = 255;

impl std::fmt::Debug for Gif {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Gif").field("width", &self.width).field("height", &self.height).finish_non_exhaustive()
    }
}

impl Gif {
    /// An animation of `width` × `height` pixels (at most 65 535 each) that loops forever.
    pub fn new(width: u32, height: u32) -> PlotResult<Self> {
        let (w, h) = (u16::try_from(width).map_err(perr)?, u16::try_from(height).map_err(perr)?);
        let palette: Vec<u8> = palette().iter().flatten().copied().collect();
        let mut encoder = gif::Encoder::new(Vec::new(), w, h, &palette).map_err(perr)?;
        encoder.set_repeat(gif::Repeat::Infinite).map_err(perr)?;
        let lut = vec![UNKNOWN; 1 << 15];
        Ok(Self { encoder, width: width as usize, height: height as usize, previous: Vec::new(), pending: None, lut })
    }

    /// Adds a frame (`rgb`: width·height·3 bytes) shown for `delay` hundredths of a second.
    pub fn push(&mut self, rgb: &[u8], delay: u16) -> PlotResult<()> {
        if rgb.len() != self.width * self.height * 3 {
            return Err(format!("GIF frame of {} bytes, expected {}", rgb.len(), self.width * self.height * 3));
        }
        let rect = if self.previous.is_empty() {
            Some((0, 0, self.width, self.height))
        } else {
            changed_rect(&self.previous, rgb, self.width)
        };
        let Some((x, y, w, h)) = rect else {
            if let Some(p) = &mut self.pending {
                p.delay = p.delay.saturating_add(delay);
            }
            return Ok(());
        };
        self.flush()?;
        // inside the rectangle, a pixel that did not change is transparent: long runs of one
        // index, which LZW packs tightly
        let first = self.previous.is_empty();
        let mut indices = vec![TRANSPARENT; w * h];
        let mut i = 0;
        for row in y..y + h {
            let span = (row * self.width + x) * 3..(row * self.width + x + w) * 3;
            let line = &rgb[span.clone()];
            let before = if first { line } else { &self.previous[span] };
            for (p, q) in line.chunks_exact(3).zip(before.chunks_exact(3)) {
                if first || p != q {
                    let c = cell(p);
                    if self.lut[c] == UNKNOWN {
                        self.lut[c] = u16::from(nearest(c));
                    }
                    indices[i] = self.lut[c] as u8;
                }
                i += 1;
            }
        }
        // the rectangle lies inside a frame whose sides fit u16 (checked in `new`)
        let frame = gif::Frame {
            left: x as u16,
            top: y as u16,
            width: w as u16,
            height: h as u16,
            delay,
            dispose: gif::DisposalMethod::Keep,
            transparent: (!first).then_some(TRANSPARENT),
            buffer: Cow::Owned(indices),
            ..gif::Frame::default()
        };
        self.pending = Some(frame);
        self.previous.clear();
        self.previous.extend_from_slice(rgb);
        Ok(())
    }

    fn flush(&mut self) -> PlotResult<()> {
        if let Some(frame) = self.pending.take() {
            self.encoder.write_frame(&frame).map_err(perr)?;
        }
        Ok(())
    }

    /// The GIF file's bytes.
    pub fn finish(mut self) -> PlotResult<Vec<u8>> {
        self.flush()?;
        self.encoder.into_inner().map_err(perr)
    }
}

/// The smallest rectangle (x, y, width, height) in pixels outside which the RGB images `a` and
/// `b` (rows of `width` pixels) agree, or `None` if they are equal.
#[must_use]
pub fn changed_rect(a: &[u8], b: &[u8], width: usize) -> Option<(usize, usize, usize, usize)> {
    let stride = width * 3;
    let (mut top, mut bottom, mut left, mut right) = (usize::MAX, 0, usize::MAX, 0);
    for (y, (ra, rb)) in a.chunks_exact(stride).zip(b.chunks_exact(stride)).enumerate() {
        if let (Some(first), Some(last)) = (first_difference(ra, rb), last_difference(ra, rb)) {
            top = top.min(y);
            bottom = y;
            left = left.min(first / 3);
            right = right.max(last / 3);
        }
    }
    (top != usize::MAX).then(|| (left, top, right - left + 1, bottom - top + 1))
}

/// Bytes compared at once while looking for a difference (slice equality is a memcmp, fast
/// even in debug builds).
const BLOCK: usize = 64;

/// Index of the first byte where `a` and `b` differ.
fn first_difference(a: &[u8], b: &[u8]) -> Option<usize> {
    let mut start = 0;
    for (p, q) in a.chunks(BLOCK).zip(b.chunks(BLOCK)) {
        if p != q {
            return p.iter().zip(q).position(|(x, y)| x != y).map(|i| start + i);
        }
        start += p.len();
    }
    None
}

/// Index of the last byte where `a` and `b` differ.
fn last_difference(a: &[u8], b: &[u8]) -> Option<usize> {
    let mut end = a.len();
    for (p, q) in a.rchunks(BLOCK).zip(b.rchunks(BLOCK)) {
        let start = end - p.len();
        if p != q {
            return p.iter().zip(q).rposition(|(x, y)| x != y).map(|i| start + i);
        }
        end = start;
    }
    None
}

/// The GIF palette: white, then black and the ten curve colours each blended with white in 23
/// steps (anti-aliased edges and text fall on or near these), a grey, and last the
/// [`TRANSPARENT`] entry: 256 entries.
fn palette() -> Vec<[u8; 3]> {
    const STEPS: u32 = 23;
    let mut p = vec![[255u8; 3]];
    let inks = std::iter::once([0u8, 0, 0]).chain(PALETTE.iter().map(|c| [c.0, c.1, c.2]));
    for ink in inks {
        for s in 1..=STEPS {
            let blend = |c: u8| ((u32::from(c) * s + 255 * (STEPS - s) + STEPS / 2) / STEPS) as u8;
            p.push([blend(ink[0]), blend(ink[1]), blend(ink[2])]);
        }
    }
    while p.len() < usize::from(TRANSPARENT) {
        p.push([128; 3]);
    }
    p.truncate(usize::from(TRANSPARENT));
    p.push([255; 3]);
    p
}

/// The cell of an RGB pixel in the 32×32×32 lookup table.
fn cell(p: &[u8]) -> usize {
    (usize::from(p[0] >> 3) << 10) | (usize::from(p[1] >> 3) << 5) | usize::from(p[2] >> 3)
}

/// The palette entry nearest the centre of a cell of the 5-bit RGB cube ([`cell`]).
fn nearest(cell: usize) -> u8 {
    static PALETTE_RGB: OnceLock<Vec<[u8; 3]>> = OnceLock::new();
    let pal = PALETTE_RGB.get_or_init(palette);
    let pal = &pal[..usize::from(TRANSPARENT)];
    // a cell's centre, except at the top of the range, whose exact colours (white) sit at its end
    let centre =
        [(cell >> 10) & 31, (cell >> 5) & 31, cell & 31].map(|c| if c == 31 { 255 } else { (c * 8 + 4) as i32 });
    let d = |q: &[u8; 3]| -> i32 { (0..3).map(|j| (i32::from(q[j]) - centre[j]).pow(2)).sum() };
    pal.iter().enumerate().min_by_key(|(_, q)| d(q)).map_or(0, |(j, _)| j as u8)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bundled_font_registers_and_sets_text() {
        register_font();
        let (w, h) = plotters::prelude::FontDesc::from((FONT, 20.0)).box_size("‖e‖ = 0.4996 −π/2 φ").unwrap();
        assert!(w > 100 && h > 10, "{w}×{h}");
    }

    #[test]
    fn png_has_the_signature_and_size() {
        let rgb = vec![200u8; 7 * 3 * 3];
        let bytes = png(&rgb, 7, 3).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        let decoder = ::png::Decoder::new(std::io::Cursor::new(bytes));
        let reader = decoder.read_info().unwrap();
        assert_eq!((reader.info().width, reader.info().height), (7, 3));
    }

    #[test]
    fn changed_rect_bounds_every_difference() {
        let (w, h) = (40usize, 9usize);
        let a = vec![255u8; w * h * 3];
        assert_eq!(changed_rect(&a, &a, w), None);
        for (x0, y0, x1, y1) in [(0, 0, 0, 0), (39, 8, 39, 8), (3, 2, 35, 6), (17, 4, 17, 5), (15, 1, 16, 1)] {
            let mut b = a.clone();
            for (x, y) in [(x0, y0), (x1, y1)] {
                b[(y * w + x) * 3 + 1] = 0;
            }
            assert_eq!(changed_rect(&a, &b, w), Some((x0, y0, x1 - x0 + 1, y1 - y0 + 1)), "{x0},{y0}–{x1},{y1}");
        }
    }

    #[test]
    fn palette_holds_the_figure_colours_exactly() {
        let pal = palette();
        assert_eq!(pal.len(), 256);
        for c in PALETTE.iter().map(|c| [c.0, c.1, c.2]).chain([[0, 0, 0], [255, 255, 255]]) {
            assert!(pal.contains(&c), "{c:?}");
            let got = pal[usize::from(nearest(cell(&c)))];
            let err: i32 = (0..3).map(|j| (i32::from(got[j]) - i32::from(c[j])).abs()).max().unwrap();
            assert!(err <= 8, "{c:?} → {got:?}");
        }
        assert_eq!(nearest(cell(&[255, 255, 255])), 0, "white is the first entry, never the transparent one");
    }

    #[test]
    fn gif_frames_hold_only_what_changed_and_repeats_lengthen_the_previous_frame() {
        let (w, h) = (20usize, 10usize);
        let blank = vec![255u8; w * h * 3];
        // two dots with an unchanged pixel between them
        let mut dots = blank.clone();
        for x in [7, 9] {
            dots[(5 * w + x) * 3..(5 * w + x + 1) * 3].copy_from_slice(&[31, 119, 180]);
        }
        let mut g = Gif::new(w as u32, h as u32).unwrap();
        g.push(&blank, 5).unwrap();
        g.push(&dots, 5).unwrap();
        g.push(&dots, 5).unwrap();
        g.push(&blank, 5).unwrap();
        let bytes = g.finish().unwrap();
        assert_eq!(&bytes[..6], b"GIF89a");
        let mut options = gif::DecodeOptions::new();
        options.set_color_output(gif::ColorOutput::Indexed);
        let mut d = options.read_info(std::io::Cursor::new(bytes)).unwrap();
        let mut frames = Vec::new();
        while let Some(f) = d.read_next_frame().unwrap() {
            frames.push(((f.left, f.top, f.width, f.height, f.delay), f.transparent, f.buffer.to_vec()));
        }
        let blue = nearest(cell(&[31, 119, 180]));
        assert_eq!(frames[0].0, (0, 0, 20, 10, 5));
        assert_eq!(frames[0].1, None, "the first frame is opaque");
        assert!(frames[0].2.iter().all(|&i| i == 0), "white");
        assert_eq!(frames[1], ((7, 5, 3, 1, 10), Some(TRANSPARENT), vec![blue, TRANSPARENT, blue]));
        assert_eq!(frames[2], ((7, 5, 3, 1, 5), Some(TRANSPARENT), vec![0, TRANSPARENT, 0]));
        assert_eq!(frames.len(), 3);
    }
}
