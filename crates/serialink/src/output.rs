//! Text and JSON output: matrix formatting, reference-data key names, stdout handling.

use std::fmt::Write as _;
use std::io::Write as _;

use ik_solver::{IkResult, IkStatus};
use linalg::{DAffine3, MatRef, affine_to_rows};
use serde_json::Value;

use crate::error::CliError;

/// Writes `text` to stdout; a closed pipe (e.g. `| head`) ends the command quietly.
pub fn emit(text: &str) -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Err(CliError::BrokenPipe),
        Err(e) => Err(CliError::Write { path: "<stdout>".into(), message: e.to_string() }),
    }
}

/// JSON text of `value` with a trailing newline: one top-level key per line, a matrix one row
/// per line, everything else compact (floats round-trip exactly).
pub fn json_text(value: &Value) -> String {
    let compact = |v: &Value| serde_json::to_string(v).unwrap_or_default();
    let Value::Object(map) = value else { return compact(value) + "\n" };
    let mut s = String::from("{\n");
    for (i, (k, v)) in map.iter().enumerate() {
        let _ = write!(s, "  {}: ", compact(&Value::String(k.clone())));
        match v {
            Value::Array(rows) if !rows.is_empty() && rows.iter().all(Value::is_array) => {
                s.push_str("[\n");
                for (j, r) in rows.iter().enumerate() {
                    let _ = writeln!(s, "    {}{}", compact(r), if j + 1 < rows.len() { "," } else { "" });
                }
                s.push_str("  ]");
            }
            _ => s.push_str(&compact(v)),
        }
        s.push_str(if i + 1 < map.len() { ",\n" } else { "\n" });
    }
    s.push_str("}\n");
    s
}

/// Rows of a 4×4 homogeneous transform.
pub fn transform_rows(t: &DAffine3) -> Vec<Vec<f64>> {
    affine_to_rows(t).iter().map(|r| r.to_vec()).collect()
}

/// Rows of a dense matrix.
pub fn matrix_rows(m: MatRef<'_>) -> Vec<Vec<f64>> {
    (0..m.nrows()).map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect()).collect()
}

/// `robot: NAME (N joints)`, the first line of every command's text output.
pub fn robot_line(robot: &dh_model::Robot) -> String {
    let n = robot.dof();
    format!("robot: {} ({n} joint{})", robot.name(), if n == 1 { "" } else { "s" })
}

/// A value for display: round-off noise below 1e-12 in magnitude and −0 become 0.
pub fn clean(x: f64) -> f64 {
    if x.abs() < 1e-12 { 0.0 } else { x }
}

/// One number in the fixed-width text format.
pub fn num(x: f64) -> String {
    let x = clean(x);
    // the leading space keeps columns apart even when a number outgrows its width
    if x != 0.0 && (x.abs() >= 1e5 || x.abs() < 1e-4) { format!(" {x:>11.4e}") } else { format!(" {x:>11.6}") }
}

/// A matrix as aligned text, one row per line, optionally with row labels.
pub fn matrix_text(rows: &[Vec<f64>], labels: Option<&[&str]>, indent: usize) -> String {
    let mut s = String::new();
    for (i, row) in rows.iter().enumerate() {
        let _ = write!(s, "{:indent$}", "");
        if let Some(l) = labels {
            let _ = write!(s, "{:<3}", l.get(i).copied().unwrap_or(""));
        }
        for &x in row {
            s.push_str(&num(x));
        }
        s.push('\n');
    }
    s
}

/// A vector as one aligned line.
pub fn vector_text(v: &[f64]) -> String {
    v.iter().map(|&x| num(x)).collect()
}

/// A named section: `name (unit):` then the matrix.
pub fn section(out: &mut String, title: &str, rows: &[Vec<f64>], labels: Option<&[&str]>) {
    let _ = writeln!(out, "{title}:");
    out.push_str(&matrix_text(rows, labels, 2));
}

/// Row labels of the geometric Jacobian, in the reference data's order.
pub const JACOBIAN_ROWS: [&str; 6] = ["vx", "vy", "vz", "wx", "wy", "wz"];

/// An IK result's status in words (text output and figure captions).
pub fn ik_status_text(r: &IkResult) -> String {
    match r.status {
        IkStatus::Converged { iterations } => format!("converged after {iterations} iterations"),
        IkStatus::IterationLimit { error } => {
            format!("iteration limit reached after {} iterations, best ‖e‖ = {error:.6}", r.iterations)
        }
        IkStatus::Stalled { error } => format!("stalled after {} iterations, best ‖e‖ = {error:.6}", r.iterations),
        IkStatus::NonFinite { iterations } => format!("iterate became non-finite after {iterations} iterations"),
        _ => format!("ended after {} iterations without converging", r.iterations),
    }
}

/// Writes a text file, naming the path on failure; creates missing parent folders.
pub fn write_file(path: &std::path::Path, contents: &[u8]) -> Result<(), CliError> {
    let err = |e: std::io::Error| CliError::Write { path: path.display().to_string(), message: e.to_string() };
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(err)?;
    }
    std::fs::write(path, contents).map_err(err)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_aligned_and_clean() {
        assert_eq!(num(-0.0), "    0.000000");
        assert_eq!(num(1e-14), "    0.000000");
        assert_eq!(num(1.5), "    1.500000");
        assert_eq!(num(-2.5e-6).trim(), "-2.5000e-6");
        assert_eq!(num(1.0).len(), num(-123.25).len());
        assert!(num(12197.940883).starts_with(' ') && num(-1.5e9).starts_with(' '));
    }

    #[test]
    fn json_is_valid_with_matrices_row_by_row() {
        let v = serde_json::json!({ "M": [[1.0, 0.5], [0.5, 2.0]], "tau": [0.1, -3.0], "n": 2, "frames": [[[1.0]], [[2.0]]] });
        let text = json_text(&v);
        assert!(text.contains("    [1.0,0.5],\n"), "{text}");
        let back: Value = serde_json::from_str(&text).unwrap();
        assert_eq!(back, v);
    }

    #[test]
    fn matrix_text_has_labels() {
        let t = matrix_text(&[vec![1.0, 2.0], vec![3.0, 4.0]], Some(&["a", "b"]), 2);
        assert!(t.starts_with("  a  "));
        assert_eq!(t.lines().count(), 2);
    }
}
