//! Self-playing SVG animations (SMIL) of an arm's motion, written as SVG text directly.

use std::fmt::Write as _;

use super::layout::padded_range;

/// (s), played in real time, drawn to scale, with a time bar. Opens in any browser.
pub fn animation_svg(title: &str, frames: &[Vec<(f64, f64)>], times: &[f64], axis: (&str, &str)) -> String {
    let (margin, top, size): (f64, f64, f64) = (50.0, 70.0, 540.0);
    let (w, h) = (size + 2.0 * margin, top + size + 80.0);
    let all = frames.iter().flatten();
    let (mut x0, mut x1) = padded_range(all.clone().map(|p| p.0));
    let (mut y0, mut y1) = padded_range(all.map(|p| p.1));
    let side = (x1 - x0).max(y1 - y0);
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    (x0, x1, y0, y1) = (cx - side / 2.0, cx + side / 2.0, cy - side / 2.0, cy + side / 2.0);
    let px = |x: f64| margin + (x - x0) / (x1 - x0) * size;
    let py = |y: f64| top + (y1 - y) / (y1 - y0) * size;
    let duration = times.last().copied().unwrap_or(1.0) - times.first().copied().unwrap_or(0.0);
    let duration = if duration > 0.0 { duration } else { 1.0 };
    let key_times: Vec<String> =
        times.iter().map(|t| format!("{:.5}", ((t - times[0]) / duration).clamp(0.0, 1.0))).collect();
    let key_times = key_times.join(";");

    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif">"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(s, r#"<text x="{}" y="28" font-size="20" text-anchor="middle">{}</text>"#, w / 2.0, xml(title));
    // grid with 1 m (or a suitable step) spacing and axis labels
    let step = nice_step(side / 6.0);
    // vertical lines at x = g labelled below the plot, horizontal ones at y = g labelled left
    for (vertical, lo, hi) in [(true, x0, x1), (false, y0, y1)] {
        let mut g = (lo / step).ceil() * step;
        while g <= hi {
            let ((ax, ay, bx, by), (tx, ty), anchor) = if vertical {
                ((px(g), py(y1), px(g), py(y0)), (px(g), py(y0) + 16.0), "middle")
            } else {
                ((px(x0), py(g), px(x1), py(g)), (px(x0) - 6.0, py(g) + 4.0), "end")
            };
            let _ = writeln!(
                s,
                r##"<line x1="{ax:.1}" y1="{ay:.1}" x2="{bx:.1}" y2="{by:.1}" stroke="#e6e6e6"/><text x="{tx:.1}" y="{ty:.1}" font-size="12" text-anchor="{anchor}">{}</text>"##,
                trim(g)
            );
            g += step;
        }
    }
    let _ = writeln!(s, r##"<rect x="{margin}" y="{top}" width="{size}" height="{size}" fill="none" stroke="#999"/>"##);
    let _ = writeln!(
        s,
        r#"<text x="{}" y="{}" font-size="14" text-anchor="middle">{}</text>"#,
        margin + size / 2.0,
        top + size + 34.0,
        xml(axis.0)
    );
    let _ = writeln!(
        s,
        r#"<text x="14" y="{}" font-size="14" text-anchor="middle" transform="rotate(-90 14 {})">{}</text>"#,
        top + size / 2.0,
        top + size / 2.0,
        xml(axis.1)
    );
    let dur = format!("{duration:.3}s");
    let values = |f: &FrameText<'_>| frames.iter().map(|fr| f(fr)).collect::<Vec<_>>().join(";");
    let poly =
        values(&|fr| fr.iter().map(|&(x, y)| format!("{:.1},{:.1}", px(x), py(y))).collect::<Vec<_>>().join(" "));
    let first = poly.split(';').next().unwrap_or("").to_string();
    let _ = writeln!(
        s,
        r##"<polyline points="{first}" fill="none" stroke="#1f77b4" stroke-width="6" stroke-linecap="round" stroke-linejoin="round"><animate attributeName="points" dur="{dur}" repeatCount="indefinite" calcMode="linear" keyTimes="{key_times}" values="{poly}"/></polyline>"##
    );
    let joints = frames.first().map_or(0, Vec::len);
    for k in 0..joints {
        let xs = values(&|fr| format!("{:.1}", px(fr.get(k).map_or(0.0, |p| p.0))));
        let ys = values(&|fr| format!("{:.1}", py(fr.get(k).map_or(0.0, |p| p.1))));
        let (fill, r) = if k + 1 == joints { ("#d62728", 6) } else { ("white", 5) };
        let x_first = xs.split(';').next().unwrap_or("0");
        let y_first = ys.split(';').next().unwrap_or("0");
        let _ = writeln!(
            s,
            r#"<circle cx="{x_first}" cy="{y_first}" r="{r}" fill="{fill}" stroke="black"><animate attributeName="cx" dur="{dur}" repeatCount="indefinite" keyTimes="{key_times}" values="{xs}"/><animate attributeName="cy" dur="{dur}" repeatCount="indefinite" keyTimes="{key_times}" values="{ys}"/></circle>"#
        );
    }
    // time bar
    let bar_y = top + size + 48.0;
    let _ = writeln!(
        s,
        r##"<rect x="{margin}" y="{bar_y}" width="{size}" height="6" fill="#eee"/><rect x="{margin}" y="{bar_y}" width="0" height="6" fill="#ff7f0e"><animate attributeName="width" dur="{dur}" repeatCount="indefinite" values="0;{size}"/></rect>"##
    );
    let _ = writeln!(
        s,
        r#"<text x="{}" y="{}" font-size="12" text-anchor="end">time 0 … {} s (real time, loops)</text>"#,
        margin + size,
        bar_y + 22.0,
        trim(duration)
    );
    s.push_str("</svg>\n");
    s
}

/// Formats one frame (its chain points) as the text of one SMIL value.
type FrameText<'a> = dyn Fn(&[(f64, f64)]) -> String + 'a;

fn nice_step(raw: f64) -> f64 {
    let p = 10f64.powf(raw.log10().floor());
    let m = raw / p;
    p * if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    }
}

fn trim(x: f64) -> String {
    let s = format!("{x:.2}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.to_string() }
}

fn xml(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}
#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn animation_svg_has_one_value_per_frame() {
        let frames = vec![vec![(0.0, 0.0), (1.0, 0.0)], vec![(0.0, 0.0), (0.0, -1.0)], vec![(0.0, 0.0), (-1.0, 0.0)]];
        let svg = animation_svg("pendulum", &frames, &[0.0, 0.5, 1.0], ("x (m)", "y (m)"));
        assert!(svg.contains(r#"keyTimes="0.00000;0.50000;1.00000""#));
        assert_eq!(svg.matches("<animate attributeName=\"cx\"").count(), 2);
    }
}
