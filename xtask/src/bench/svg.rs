//! A log-log line plot written as SVG by hand (a few dozen points need no plotting crate).

use std::fmt::Write as _;

/// One line of a plot.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// (x, y) points, both > 0; drawn in x order.
    pub points: Vec<(f64, f64)>,
    /// SVG colour.
    pub color: &'static str,
    /// Dashed line (used for the Pinocchio anchor).
    pub dashed: bool,
}

const WIDTH: f64 = 840.0;
const HEIGHT: f64 = 460.0;
const LEFT: f64 = 80.0;
const RIGHT: f64 = 300.0;
const TOP: f64 = 40.0;
const BOTTOM: f64 = 60.0;

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// A time in ns as a short label: `500 ns`, `2 µs`, `10 ms`.
#[must_use]
pub fn format_ns(ns: f64) -> String {
    let (v, unit) = if ns >= 1e9 {
        (ns / 1e9, "s")
    } else if ns >= 1e6 {
        (ns / 1e6, "ms")
    } else if ns >= 1e3 {
        (ns / 1e3, "µs")
    } else {
        (ns, "ns")
    };
    // three significant digits
    if v >= 100.0 || (v - v.round()).abs() < 1e-9 {
        format!("{v:.0} {unit}")
    } else if v >= 10.0 {
        format!("{v:.1} {unit}")
    } else {
        format!("{v:.2} {unit}")
    }
}

fn decades(lo: f64, hi: f64) -> (i32, i32) {
    let a = lo.log10().floor() as i32;
    let mut b = hi.log10().ceil() as i32;
    if b <= a {
        b = a + 1;
    }
    (a, b)
}

/// The plot, or `None` when no series has a point. Non-positive or non-finite points are
/// dropped (they have no place on a log axis).
#[must_use]
pub fn loglog_svg(title: &str, x_label: &str, y_label: &str, series: &[Series]) -> Option<String> {
    let clean: Vec<Series> = series
        .iter()
        .map(|s| {
            let mut points: Vec<(f64, f64)> = s
                .points
                .iter()
                .copied()
                .filter(|&(x, y)| x > 0.0 && y > 0.0 && x.is_finite() && y.is_finite())
                .collect();
            points.sort_by(|a, b| a.0.total_cmp(&b.0));
            Series { points, ..s.clone() }
        })
        .filter(|s| !s.points.is_empty())
        .collect();
    let all: Vec<(f64, f64)> = clean.iter().flat_map(|s| s.points.iter().copied()).collect();
    if all.is_empty() {
        return None;
    }
    let (x0, x1) =
        decades(all.iter().map(|p| p.0).fold(f64::INFINITY, f64::min), all.iter().map(|p| p.0).fold(0.0, f64::max));
    let (y0, y1) =
        decades(all.iter().map(|p| p.1).fold(f64::INFINITY, f64::min), all.iter().map(|p| p.1).fold(0.0, f64::max));
    let (pw, ph) = (WIDTH - LEFT - RIGHT, HEIGHT - TOP - BOTTOM);
    let px = |x: f64| LEFT + (x.log10() - f64::from(x0)) / f64::from(x1 - x0) * pw;
    let py = |y: f64| TOP + ph - (y.log10() - f64::from(y0)) / f64::from(y1 - y0) * ph;

    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{HEIGHT}" viewBox="0 0 {WIDTH} {HEIGHT}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        s,
        r#"<text x="{}" y="22" font-size="15" text-anchor="middle">{}</text>"#,
        LEFT + pw / 2.0,
        escape(title)
    );
    // grid and ticks
    for d in x0..=x1 {
        for m in 1..10 {
            let x = f64::from(m) * 10f64.powi(d);
            if d == x1 && m > 1 {
                break;
            }
            let xp = px(x);
            let (stroke, width) = if m == 1 { ("#bbb", 1.0) } else { ("#eee", 0.7) };
            let _ = writeln!(
                s,
                r#"<line x1="{xp:.1}" y1="{TOP}" x2="{xp:.1}" y2="{:.1}" stroke="{stroke}" stroke-width="{width}"/>"#,
                TOP + ph
            );
            if m == 1 {
                let _ = writeln!(
                    s,
                    r#"<text x="{xp:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
                    TOP + ph + 18.0,
                    10f64.powi(d)
                );
            }
        }
    }
    for d in y0..=y1 {
        for m in 1..10 {
            let y = f64::from(m) * 10f64.powi(d);
            if d == y1 && m > 1 {
                break;
            }
            let yp = py(y);
            let (stroke, width) = if m == 1 { ("#bbb", 1.0) } else { ("#eee", 0.7) };
            let _ = writeln!(
                s,
                r#"<line x1="{LEFT}" y1="{yp:.1}" x2="{:.1}" y2="{yp:.1}" stroke="{stroke}" stroke-width="{width}"/>"#,
                LEFT + pw
            );
            if m == 1 {
                let _ = writeln!(
                    s,
                    r#"<text x="{:.1}" y="{:.1}" text-anchor="end">{}</text>"#,
                    LEFT - 6.0,
                    yp + 4.0,
                    format_ns(y)
                );
            }
        }
    }
    let _ = writeln!(s, r##"<rect x="{LEFT}" y="{TOP}" width="{pw}" height="{ph}" fill="none" stroke="#333"/>"##);
    let _ = writeln!(
        s,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
        LEFT + pw / 2.0,
        HEIGHT - 16.0,
        escape(x_label)
    );
    let _ = writeln!(
        s,
        r#"<text x="18" y="{:.1}" text-anchor="middle" transform="rotate(-90 18 {:.1})">{}</text>"#,
        TOP + ph / 2.0,
        TOP + ph / 2.0,
        escape(y_label)
    );
    // series and legend
    for (k, series) in clean.iter().enumerate() {
        let dash = if series.dashed { r#" stroke-dasharray="6 4""# } else { "" };
        let path: Vec<String> = series.points.iter().map(|&(x, y)| format!("{:.1},{:.1}", px(x), py(y))).collect();
        let _ = writeln!(
            s,
            r#"<polyline points="{}" fill="none" stroke="{}" stroke-width="2"{dash}/>"#,
            path.join(" "),
            series.color
        );
        for &(x, y) in &series.points {
            let _ = writeln!(s, r#"<circle cx="{:.1}" cy="{:.1}" r="3" fill="{}"/>"#, px(x), py(y), series.color);
        }
        let ly = TOP + 14.0 + 20.0 * k as f64;
        let lx = LEFT + pw + 16.0;
        let _ = writeln!(
            s,
            r#"<line x1="{lx:.1}" y1="{ly:.1}" x2="{:.1}" y2="{ly:.1}" stroke="{}" stroke-width="2"{dash}/>"#,
            lx + 28.0,
            series.color
        );
        let _ = writeln!(s, r#"<text x="{:.1}" y="{:.1}">{}</text>"#, lx + 34.0, ly + 4.0, escape(&series.label));
    }
    s.push_str("</svg>\n");
    Some(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_every_series_and_point() {
        let series = [
            Series {
                label: "crba <N>".into(),
                points: vec![(3.0, 100.0), (100.0, 20_000.0)],
                color: "#1f77b4",
                dashed: false,
            },
            Series { label: "pinocchio".into(), points: vec![(3.0, 90.0), (0.0, 5.0)], color: "#ff7f0e", dashed: true },
        ];
        let svg = loglog_svg("M(q)", "N", "time", &series).unwrap();
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        assert_eq!(svg.matches("<polyline").count(), 2);
        assert_eq!(svg.matches("<circle").count(), 3, "the point at x = 0 is dropped");
        assert!(svg.contains("crba &lt;N&gt;") && svg.contains("stroke-dasharray"));
        assert!(loglog_svg("empty", "x", "y", &[]).is_none());
    }

    #[test]
    fn formats_times() {
        assert_eq!(format_ns(100.0), "100 ns");
        assert_eq!(format_ns(1e3), "1 µs");
        assert_eq!(format_ns(2.5e6), "2.50 ms");
        assert_eq!(format_ns(90.85), "90.8 ns");
    }
}
