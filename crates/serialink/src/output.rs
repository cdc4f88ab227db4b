//! Text and JSON output: matrix formatting, reference-data key names, stdout handling.

use std::borrow::Cow;
use std::fmt::Write as _;
use std::io::Write as _;

use ik_solver::{IkResult, IkStatus};
use linalg::{DAffine3, MatRef, affine_to_rows};
use serde_json::Value;

use crate::error::CliError;

/// Writes `text` to stdout. A closed pipe (e.g. `| head`) is not an error: the rest of the
/// output is dropped and the command still ends with its own exit code.
///
/// # Errors
/// [`CliError::Write`] for any other write failure (e.g. a full disk).
pub fn emit(text: &str) -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(CliError::Write { path: "<stdout>".into(), message: e.to_string() }),
    }
}

/// Writes what `fill` writes to stdout through a buffer, as [`emit`] writes its text: for an
/// output too large to be made as one string first (the n × n matrices of a long chain),
/// which goes out row by row.
///
/// # Errors
/// As [`emit`].
pub fn emit_with(fill: impl FnOnce(&mut dyn std::io::Write) -> std::io::Result<()>) -> Result<(), CliError> {
    let mut out = std::io::BufWriter::with_capacity(1 << 16, std::io::stdout().lock());
    match fill(&mut out).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(CliError::Write { path: "<stdout>".into(), message: crate::outfile::os_words(&e) }),
    }
}

/// A dense matrix, row-major, in one allocation made fallibly: a result too large for the
/// memory is an error, not an abort.
#[derive(Debug, Clone, PartialEq)]
pub struct Matrix {
    /// Number of columns.
    cols: usize,
    /// The entries, row after row.
    data: Vec<f64>,
}

impl Matrix {
    /// A copy of `m`, checked finite: `quantity` names it in the errors.
    ///
    /// # Errors
    /// [`CliError::OutOfMemory`] when its memory cannot be had, [`CliError::Overflow`]
    /// naming the first entry that is not finite (`M[row][col]`, 1-based).
    pub fn of(quantity: &str, m: MatRef<'_>, inputs: &'static str) -> Result<Self, CliError> {
        let (rows, cols) = (m.nrows(), m.ncols());
        let len = rows.saturating_mul(cols);
        let mut data = Vec::new();
        data.try_reserve_exact(len).map_err(|_| CliError::OutOfMemory {
            what: format!("{quantity} ({rows}×{cols})"),
            bytes: len as u128 * 8,
        })?;
        for i in 0..rows {
            for j in 0..cols {
                let v = m[(i, j)];
                if !v.is_finite() {
                    return Err(CliError::Overflow {
                        quantity: format!("{quantity}[{}][{}]", i + 1, j + 1),
                        value: v,
                        inputs,
                    });
                }
                data.push(v);
            }
        }
        Ok(Self { cols, data })
    }

    /// The rows, first to last.
    pub fn rows(&self) -> impl Iterator<Item = &[f64]> {
        // a matrix of no columns has no entries, and so no rows to show
        self.data.chunks_exact(self.cols.max(1))
    }
}

/// A value of a JSON object written by [`write_json_object`].
#[derive(Debug, Clone, Copy)]
pub enum JsonItem<'a> {
    /// Written compact.
    Value(&'a Value),
    /// Written one row per line.
    Matrix(&'a Matrix),
}

/// Writes the JSON object of `entries` as [`json_text`] writes it (one key per line, a
/// matrix one row per line, format characters escaped), in the order given, without making
/// the matrices JSON values or the whole text a string first.
///
/// # Errors
/// The write error.
pub fn write_json_object(w: &mut dyn std::io::Write, entries: &[(&str, JsonItem<'_>)]) -> std::io::Result<()> {
    let compact = |v: &Value| escape_json_text(serde_json::to_string(v).unwrap_or_default());
    w.write_all(b"{\n")?;
    for (i, (key, item)) in entries.iter().enumerate() {
        write!(w, "  {}: ", compact(&Value::String((*key).to_string())))?;
        match item {
            JsonItem::Value(v) => w.write_all(compact(v).as_bytes())?,
            JsonItem::Matrix(m) => {
                let mut rows = m.rows().peekable();
                if rows.peek().is_none() {
                    w.write_all(b"[]")?;
                } else {
                    w.write_all(b"[\n")?;
                    while let Some(r) = rows.next() {
                        w.write_all(b"    ")?;
                        serde_json::to_writer(&mut *w, r)?;
                        w.write_all(if rows.peek().is_some() { b",\n" } else { b"\n" })?;
                    }
                    w.write_all(b"  ]")?;
                }
            }
        }
        w.write_all(if i + 1 < entries.len() { b",\n" } else { b"\n" })?;
    }
    w.write_all(b"}\n")
}

/// Writes a named section as [`section`] makes it (without row labels): `title:` then the
/// rows, row by row.
///
/// # Errors
/// The write error.
pub fn write_section<'a>(
    w: &mut dyn std::io::Write,
    title: &str,
    rows: impl Iterator<Item = &'a [f64]>,
) -> std::io::Result<()> {
    writeln!(w, "{title}:")?;
    let mut line = String::new();
    for row in rows {
        line.clear();
        line.push_str("  ");
        for &x in row {
            line.push_str(&num(x));
        }
        line.push('\n');
        w.write_all(line.as_bytes())?;
    }
    Ok(())
}

/// Writes one diagnostic line (a progress note, a warning, an error) to stderr, control
/// characters escaped. Failures are ignored: a closed or full stderr never stops a command.
pub fn diag(line: &str) {
    let mut err = std::io::stderr().lock();
    let _ = writeln!(err, "{}", escape_control(line, true));
    let _ = err.flush();
}

/// Whether `c` must not reach a terminal raw: a control character (C0, DEL, C1 such as NEL), a
/// line or paragraph separator, or an invisible format character (Unicode category Cf): the
/// bidirectional embeddings, overrides and isolates (U+202A–U+202E, U+2066–U+2069), the marks
/// U+200E, U+200F and U+061C, zero-width characters, the byte-order mark, soft hyphen, tags.
/// Such characters in a robot's names could reorder or hide the text around them.
#[must_use]
pub fn is_unsafe_char(c: char) -> bool {
    c.is_control() || is_format_char(c)
}

/// The invisible format characters and separators of [`is_unsafe_char`] (not the control
/// characters).
#[must_use]
fn is_format_char(c: char) -> bool {
    matches!(
        c,
        '\u{ad}'
            | '\u{600}'..='\u{605}'
            | '\u{61c}'
            | '\u{6dd}'
            | '\u{70f}'
            | '\u{890}'..='\u{891}'
            | '\u{8e2}'
            | '\u{180e}'
            | '\u{200b}'..='\u{200f}'
            | '\u{2028}'..='\u{202e}'
            | '\u{2060}'..='\u{2064}'
            | '\u{2066}'..='\u{206f}'
            | '\u{feff}'
            | '\u{fff9}'..='\u{fffb}'
            | '\u{110bd}'
            | '\u{110cd}'
            | '\u{13430}'..='\u{1343f}'
            | '\u{1bca0}'..='\u{1bca3}'
            | '\u{1d173}'..='\u{1d17a}'
            | '\u{e0001}'
            | '\u{e0020}'..='\u{e007f}'
    )
}

/// `s` with its control and format characters ([`is_unsafe_char`]) escaped (`\u{1b}`, `\n`,
/// `\u{202e}` …) so that a name read from a file cannot move the cursor, recolour the
/// terminal or reverse the text after it; with `keep_newlines`, line breaks stay.
#[must_use]
pub fn escape_control(s: &str, keep_newlines: bool) -> Cow<'_, str> {
    let escaped = |c: char| is_unsafe_char(c) && !(keep_newlines && c == '\n');
    if !s.chars().any(escaped) {
        return Cow::Borrowed(s);
    }
    let mut out = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        if escaped(c) {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    Cow::Owned(out)
}

/// JSON text with every format character and line separator ([`is_unsafe_char`] but the
/// control characters, which serde_json escapes itself) written as a `\uXXXX` escape: the same JSON value,
/// shown safely in a terminal. Such characters only occur inside strings, where the escape
/// means the character itself.
#[must_use]
pub fn escape_json_text(s: String) -> String {
    if !s.chars().any(is_format_char) {
        return s;
    }
    let mut out = String::with_capacity(s.len() + 16);
    for c in s.chars() {
        if is_format_char(c) {
            let mut units = [0u16; 2];
            for u in c.encode_utf16(&mut units) {
                let _ = write!(out, "\\u{u:04x}");
            }
        } else {
            out.push(c);
        }
    }
    out
}

/// A number in its shortest exact form, in exponent form from 1e9 on and below 1e-5 (never
/// hundreds of digits): `0.002`, `1e300`, `-2.5e-7`.
#[must_use]
pub fn g(x: f64) -> String {
    let a = x.abs();
    if a != 0.0 && a.is_finite() && !(1e-5..1e9).contains(&a) { format!("{x:e}") } else { format!("{x}") }
}

/// A number with `prec` decimals, in exponent form (with `prec` decimals) from 1e9 on.
#[must_use]
pub fn fixed(x: f64, prec: usize) -> String {
    if x.abs() >= 1e9 && x.is_finite() { format!("{x:.prec$e}") } else { format!("{x:.prec$}") }
}

/// Checks that every value of a result is finite; `quantity` names it in the error, with the
/// 1-based entry for a vector.
///
/// # Errors
/// [`CliError::Overflow`] naming the quantity and the entry, saying which `inputs` overflow.
pub fn check_finite(quantity: &str, values: &[f64], inputs: &'static str) -> Result<(), CliError> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => {
            let quantity = if values.len() == 1 { quantity.to_string() } else { format!("{quantity}[{}]", i + 1) };
            Err(CliError::Overflow { quantity, value: values[i], inputs })
        }
    }
}

/// [`check_finite`] of a matrix given by rows: the entry is named `M[row][col]`, 1-based.
///
/// # Errors
/// As [`check_finite`].
pub fn check_finite_rows(quantity: &str, rows: &[Vec<f64>], inputs: &'static str) -> Result<(), CliError> {
    for (i, row) in rows.iter().enumerate() {
        if let Some(j) = row.iter().position(|v| !v.is_finite()) {
            return Err(CliError::Overflow {
                quantity: format!("{quantity}[{}][{}]", i + 1, j + 1),
                value: row[j],
                inputs,
            });
        }
    }
    Ok(())
}

/// JSON text of `value` with a trailing newline: one top-level key per line, a matrix one row
/// per line, everything else compact (floats round-trip exactly).
pub fn json_text(value: &Value) -> String {
    let compact = |v: &Value| serde_json::to_string(v).unwrap_or_default();
    let Value::Object(map) = value else { return escape_json_text(compact(value) + "\n") };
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
    escape_json_text(s)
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
    format!("robot: {} ({n} joint{})", escape_control(robot.name(), false), if n == 1 { "" } else { "s" })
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
            format!("iteration limit reached after {} iterations, best ‖e‖ = {error:.6e}", r.iterations)
        }
        IkStatus::Stalled { error } => format!("stalled after {} iterations, best ‖e‖ = {error:.6e}", r.iterations),
        IkStatus::NonFinite { iterations } => format!("iterate became non-finite after {iterations} iterations"),
        _ => format!("ended after {} iterations without converging", r.iterations),
    }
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
    fn long_numbers_use_exponents_and_names_are_escaped() {
        assert_eq!(g(0.002), "0.002");
        assert_eq!(g(1e300), "1e300");
        assert_eq!(g(-2.5e-7), "-2.5e-7");
        assert_eq!(g(0.0), "0");
        assert_eq!(fixed(1e300, 3), "1.000e300");
        assert_eq!(fixed(2.5, 3), "2.500");
        assert_eq!(escape_control("arm\u{1b}[31m\n", false), "arm\\u{1b}[31m\\n");
        assert_eq!(escape_control("a\nb\r", true), "a\nb\\r");
        assert!(matches!(escape_control("plain π", false), Cow::Borrowed(_)));
        // bidirectional overrides, isolates and marks, zero-width and NEL are escaped too
        assert_eq!(
            escape_control("a\u{202e}b\u{2066}c\u{200f}\u{61c}\u{200b}\u{85}", false),
            "a\\u{202e}b\\u{2066}c\\u{200f}\\u{61c}\\u{200b}\\u{85}"
        );
        let v = serde_json::json!({ "robot": "arm\u{202e}x\u{e0041}" });
        let text = json_text(&v);
        assert!(text.contains("arm\\u202ex\\udb40\\udc41") && !text.contains('\u{202e}'), "{text}");
        assert_eq!(serde_json::from_str::<Value>(&text).unwrap(), v);
    }

    #[test]
    fn non_finite_results_name_the_entry() {
        let e = check_finite("tau", &[1.0, f64::NAN], "q").unwrap_err().to_string();
        assert!(e.starts_with("tau[2] is NaN, not a finite number"), "{e}");
        let e = check_finite_rows("M", &[vec![1.0], vec![f64::INFINITY]], "q").unwrap_err().to_string();
        assert!(e.starts_with("M[2][1] is inf"), "{e}");
        assert!(
            check_finite("kinetic_energy", &[f64::NAN], "q")
                .unwrap_err()
                .to_string()
                .starts_with("kinetic_energy is NaN")
        );
    }

    #[test]
    fn streamed_json_and_sections_are_the_text_of_the_values() {
        let m = linalg::Mat::from_fn(2, 2, |i, j| [[1.0, 0.5], [0.5, 2.0]][i][j]);
        let big = Matrix::of("M", m.as_ref(), "q").unwrap();
        let rows = vec![vec![1.0, 0.5], vec![0.5, 2.0]];
        let name = Value::String("arm\u{202e}".into());
        let tau = serde_json::json!([0.1, -3.0]);
        let mut streamed = Vec::new();
        let entries =
            [("M", JsonItem::Matrix(&big)), ("robot", JsonItem::Value(&name)), ("tau", JsonItem::Value(&tau))];
        write_json_object(&mut streamed, &entries).unwrap();
        let whole = json_text(&serde_json::json!({ "M": rows, "robot": name, "tau": tau }));
        assert_eq!(String::from_utf8(streamed).unwrap(), whole);
        let mut text = Vec::new();
        write_section(&mut text, "M", big.rows()).unwrap();
        let mut want = String::new();
        section(&mut want, "M", &rows, None);
        assert_eq!(String::from_utf8(text).unwrap(), want);
        let bad = linalg::Mat::from_fn(1, 2, |_, j| [1.0, f64::NAN][j]);
        let e = Matrix::of("dtau_dq", bad.as_ref(), "q").unwrap_err().to_string();
        assert!(e.starts_with("dtau_dq[1][2] is NaN"), "{e}");
    }

    #[test]
    fn matrix_text_has_labels() {
        let t = matrix_text(&[vec![1.0, 2.0], vec![3.0, 4.0]], Some(&["a", "b"]), 2);
        assert!(t.starts_with("  a  "));
        assert_eq!(t.lines().count(), 2);
    }
}
