//! Test helpers of the figure tests: decoding a PNG and counting its pixels of one colour.

use plotters::style::RGBColor;

/// Decodes a PNG: (width, height, RGB bytes).
pub(super) fn decode(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
    let mut reader = png::Decoder::new(std::io::Cursor::new(bytes)).read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

pub(super) fn count(rgb: &[u8], c: RGBColor) -> usize {
    rgb.chunks_exact(3).filter(|p| p[0] == c.0 && p[1] == c.1 && p[2] == c.2).count()
}
