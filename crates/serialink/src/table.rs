//! Tables of states and results for `batch` and `sample`: the `--compute` keys, the column
//! names, and the row sinks (CSV with a header, or `.npy`: a 2-D C-order float64 array of the
//! same columns), with a progress bar on stderr when it is a terminal.
//!
//! Columns: the state blocks present, `q1..qn`, `qd1..qdn`, `qdd1..qddn`, `tau_in1..tau_inn`,
//! then the computed ones named after the reference keys: `tau1..taun`, `M1_1..Mn_n`
//! (row-major), `T1_1..T4_4`, `J1_1..J6_n`, `qdd_fd1..qdd_fdn`, then the derivatives
//! `dtau_dq1_1..`, `dtau_dqd1_1..` (`dtau`) and `dqdd_dq1_1..`, `dqdd_dqd1_1..`,
//! `dqdd_dtau1_1..` (`dqdd`), each n × n row-major (row i the output's entry, column j the
//! input's).

use std::fs::File;
use std::io::{BufWriter, IsTerminal, Write};
use std::path::Path;

use batch::{BatchModel, ChunkResults, Input, Quantities, StateChunk, for_each_chunk};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::error::CliError;
use crate::outfile::AtomicFile;
use crate::output::diag;

/// The state blocks, in column order: the inputs' reference keys.
pub const STATE_BLOCKS: [&str; 4] = [Input::Q.key(), Input::Qd.key(), Input::Qdd.key(), Input::Tau.key()];

/// Rows per chunk of a stream, at most.
pub const CHUNK_ROWS: usize = 4096;

/// Values a chunk's buffers hold at most (64 MiB of f64): a wide table (the mass matrix or
/// the derivatives of a long chain: n² columns each) streams in chunks of fewer rows, where
/// 4096 rows of a 1000-joint M would be 33 GB.
const CHUNK_VALUES: usize = 8 << 20;

/// Rows per chunk for a table of `columns` columns: [`CHUNK_ROWS`], fewer for wide tables.
fn chunk_rows(columns: usize) -> usize {
    (CHUNK_VALUES / columns.max(1)).clamp(1, CHUNK_ROWS)
}

/// Parses `--compute`: comma-separated keys `tau`, `M`, `T`, `J`, `qdd`, `dtau` (∂τ/∂q and
/// ∂τ/∂q̇), `dqdd` (∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂τ): the batch crate's names of the quantities
/// ([`Quantities::parse`]).
///
/// # Errors
/// [`CliError::InvalidValue`] for an unknown or repeated key or an empty list.
pub fn parse_compute(text: &str) -> Result<Quantities, CliError> {
    Quantities::parse(text).map_err(|e| CliError::InvalidValue {
        flag: "compute",
        value: text.to_string(),
        reason: e.to_string(),
    })
}

/// The state blocks (q, q̇, q̈, τ_in) that computing `what` reads (q always).
#[must_use]
pub fn needed_blocks(what: Quantities) -> [bool; 4] {
    Input::ALL.map(|input| input == Input::Q || what.reads(input))
}

/// The column names of a table with the state blocks `blocks` and the results `what`, for a
/// robot of `n` joints: each block's and each result part's name (its reference key) with the
/// entry's 1-based index, `name{i}` for a vector, `name{r}_{c}` for a matrix (row-major).
#[must_use]
pub fn column_names(n: usize, blocks: [bool; 4], what: Quantities) -> Vec<String> {
    let mut names = Vec::new();
    let vector = |names: &mut Vec<String>, prefix: &str| names.extend((1..=n).map(|i| format!("{prefix}{i}")));
    for (b, on) in STATE_BLOCKS.iter().zip(blocks) {
        if on {
            vector(&mut names, b);
        }
    }
    for quantity in what.iter() {
        let shape = quantity.shape(n);
        for prefix in quantity.part_names() {
            match shape.dims() {
                [_] => vector(&mut names, prefix),
                dims => {
                    for r in 1..=dims[0] {
                        names.extend((1..=dims[1]).map(|c| format!("{prefix}{r}_{c}")));
                    }
                }
            }
        }
    }
    names
}

/// A table file format, from the path's extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Comma-separated values with a header line.
    Csv,
    /// NumPy's `.npy`: a 2-D C-order float64 array.
    Npy,
}

/// The format of `path` (`.csv` or `.npy`, any case); `flag` names the option in the error.
///
/// # Errors
/// [`CliError::InvalidValue`] for another extension.
pub fn format_of(flag: &'static str, path: &Path) -> Result<Format, CliError> {
    match path.extension().map(|e| e.to_string_lossy().to_ascii_lowercase()).as_deref() {
        Some("csv") => Ok(Format::Csv),
        Some("npy") => Ok(Format::Npy),
        _ => Err(CliError::InvalidValue {
            flag,
            value: path.display().to_string(),
            reason: "the file must end in .csv or .npy".into(),
        }),
    }
}

/// Where the rows of a table go.
pub enum Sink<'a> {
    /// CSV rows (the header is written by [`Sink::new`]).
    Csv(&'a mut BufWriter<File>),
    /// `.npy` values, row after row, as little-endian float64 bytes after the header
    /// [`npy_header`] wrote: `rows` rows still expected and a reused byte buffer.
    Npy { out: &'a mut BufWriter<File>, rows: u64, bytes: Vec<u8> },
}

impl std::fmt::Debug for Sink<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Sink::Csv(_) => "Sink::Csv",
            Sink::Npy { .. } => "Sink::Npy",
        })
    }
}

impl<'a> Sink<'a> {
    /// A sink of `rows` rows with the columns `names` on `out` in `format`.
    ///
    /// # Errors
    /// The write error.
    pub fn new(format: Format, out: &'a mut BufWriter<File>, names: &[String], rows: u64) -> std::io::Result<Self> {
        match format {
            Format::Csv => {
                writeln!(out, "{}", names.join(","))?;
                Ok(Sink::Csv(out))
            }
            Format::Npy => {
                out.write_all(&npy_header(rows, names.len()))?;
                Ok(Sink::Npy { out, rows, bytes: Vec::new() })
            }
        }
    }

    /// Finishes the table.
    ///
    /// # Errors
    /// The write error.
    pub fn finish(self) -> std::io::Result<()> {
        match self {
            Sink::Csv(out) => out.flush(),
            Sink::Npy { out, rows: 0, .. } => out.flush(),
            Sink::Npy { rows, .. } => Err(std::io::Error::new(
                std::io::ErrorKind::InvalidData,
                format!("{rows} rows of the .npy shape were not written"),
            )),
        }
    }
}

/// The header of a `.npy` file (format 1.0) of `rows` × `cols` little-endian float64 in C
/// order, as numpy writes it: the magic string, the version, the length of the text, and the
/// text padded with spaces to a multiple of 64 bytes, ending in a newline.
fn npy_header(rows: u64, cols: usize) -> Vec<u8> {
    let mut text = format!("{{'descr': '<f8', 'fortran_order': False, 'shape': ({rows}, {cols}), }}");
    let unpadded = 10 + text.len() + 1;
    text.extend(std::iter::repeat_n(' ', unpadded.next_multiple_of(64) - unpadded));
    text.push('\n');
    let mut header = b"\x93NUMPY\x01\x00".to_vec();
    // at most a few dozen bytes past 64: the length fits a u16
    header.extend_from_slice(&u16::try_from(text.len()).unwrap_or(u16::MAX).to_le_bytes());
    header.extend_from_slice(text.as_bytes());
    header
}

/// Rows a rayon task turns into CSV text (about 2 µs a row of panda's 91 columns).
const CSV_ROWS_PER_TASK: usize = 256;

/// Row `r` of a computed chunk in column order into `row` (cleared first): the state blocks
/// `blocks`, then the results.
fn gather_row(res: &ChunkResults<'_>, r: usize, n: usize, blocks: [bool; 4], row: &mut Vec<f64>) {
    let states = [res.states.q(), res.states.qd(), res.states.qdd(), res.states.tau()];
    let nn = n * n;
    let results: [(&[f64], usize); 10] = [
        (res.tau, n),
        (res.mass, nn),
        (res.poses, 16),
        (res.jacobian, 6 * n),
        (res.qdd, n),
        (res.dtau_dq, nn),
        (res.dtau_dqd, nn),
        (res.dqdd_dq, nn),
        (res.dqdd_dqd, nn),
        (res.dqdd_dtau, nn),
    ];
    row.clear();
    for (s, on) in states.iter().zip(blocks) {
        if on {
            row.extend_from_slice(&s[r * n..(r + 1) * n]);
        }
    }
    for (v, w) in results {
        if !v.is_empty() {
            row.extend_from_slice(&v[r * w..(r + 1) * w]);
        }
    }
}

/// Writes the rows of one computed chunk: the state blocks `blocks`, then the results (the
/// batch kernels checked them finite: a non-finite result is their error naming the row and
/// the quantity, never written). CSV text is made on the thread pool, [`CSV_ROWS_PER_TASK`] rows a task, each
/// number in its shortest round-trip form (`zmij`), and written in row order.
///
/// # Errors
/// [`CliError::Write`] (through `io_err`) for a write error.
pub fn write_chunk(
    sink: &mut Sink<'_>,
    res: &ChunkResults<'_>,
    n: usize,
    blocks: [bool; 4],
    names: &[String],
    row_buf: &mut Vec<f64>,
    io_err: &dyn Fn(std::io::Error) -> CliError,
) -> Result<(), CliError> {
    let rows = res.rows();
    match sink {
        Sink::Csv(out) => {
            use rayon::prelude::*;
            let text = |task: usize| {
                let mut row = Vec::with_capacity(names.len());
                let mut text = Vec::with_capacity(CSV_ROWS_PER_TASK * names.len() * 20);
                let mut number = zmij::Buffer::new();
                for r in task * CSV_ROWS_PER_TASK..rows.min((task + 1) * CSV_ROWS_PER_TASK) {
                    gather_row(res, r, n, blocks, &mut row);
                    for (k, &v) in row.iter().enumerate() {
                        if k > 0 {
                            text.push(b',');
                        }
                        // every value is finite: the states were checked as they were read, the
                        // results by the batch kernels
                        text.extend_from_slice(number.format(v).as_bytes());
                    }
                    text.push(b'\n');
                }
                Ok::<_, CliError>(text)
            };
            let texts: Vec<_> = (0..rows.div_ceil(CSV_ROWS_PER_TASK)).into_par_iter().map(text).collect();
            for t in texts {
                out.write_all(&t?).map_err(io_err)?;
            }
        }
        Sink::Npy { out, rows: left, bytes } => {
            bytes.clear();
            for r in 0..rows {
                gather_row(res, r, n, blocks, row_buf);
                for v in row_buf.iter() {
                    bytes.extend_from_slice(&v.to_le_bytes());
                }
            }
            // never past the shape the header states
            *left = left.checked_sub(rows as u64).ok_or_else(|| {
                io_err(std::io::Error::new(std::io::ErrorKind::InvalidData, "more rows than the .npy shape"))
            })?;
            out.write_all(bytes).map_err(io_err)?;
        }
    }
    Ok(())
}

/// Streams states through the batch kernels into the table at `output` (columns `names`: the
/// state blocks `blocks`, then what `what` computes): `fill` puts the next states into each
/// chunk (as in [`batch::for_each_chunk`]), every result row is checked and written by
/// [`write_chunk`], a progress bar counts `total` rows, and the file is committed atomically
/// at the end (nothing is left at `output` on an error). On success one line on stderr says
/// what was written (`wrote 1000 rows × 91 columns to `o.csv` in 0.42 s`): stdout may be the
/// table itself (`--output /dev/stdout`).
///
/// # Errors
/// Those of `fill`, of the kernels (naming the row) and of [`write_chunk`]; a file that cannot
/// be created or written.
pub fn write_table(
    model: &BatchModel,
    what: Quantities,
    output: &Path,
    format: Format,
    names: &[String],
    blocks: [bool; 4],
    total: u64,
    fill: impl FnMut(&mut StateChunk) -> Result<(), CliError>,
) -> Result<(), CliError> {
    let n = model.dof();
    let start = std::time::Instant::now();
    let mut file = AtomicFile::create(output)?;
    let shown = output.display().to_string();
    let io_err = |e: std::io::Error| CliError::Write { path: shown.clone(), message: e.to_string() };
    let bar = progress(total);
    {
        let mut sink = Sink::new(format, file.writer(), names, total).map_err(io_err)?;
        let mut row_buf = Vec::with_capacity(names.len());
        for_each_chunk::<CliError, _, _>(model, what, chunk_rows(names.len()), fill, |res| {
            write_chunk(&mut sink, res, n, blocks, names, &mut row_buf, &io_err)?;
            bar.inc(res.rows() as u64);
            Ok(())
        })?;
        sink.finish().map_err(io_err)?;
    }
    bar.finish_and_clear();
    file.commit()?;
    diag(&summary(total, names.len(), output, start.elapsed()));
    Ok(())
}

/// The line `batch` and `sample` end with: rows, columns, file and time.
fn summary(rows: u64, columns: usize, output: &Path, took: std::time::Duration) -> String {
    let plural = |k: u64, one: &str, many: &str| format!("{k} {}", if k == 1 { one } else { many });
    format!(
        "wrote {} × {} to `{}` in {:.2} s",
        plural(rows, "row", "rows"),
        plural(columns as u64, "column", "columns"),
        output.display(),
        took.as_secs_f64()
    )
}

impl From<batch::BatchError> for CliError {
    /// A batch kernel's error, which names the row: `states: row 12: `q[2]` is not finite (NaN)`.
    fn from(e: batch::BatchError) -> Self {
        CliError::Algorithm { what: "states", message: e.to_string() }
    }
}

/// A progress bar of `total` rows on stderr when stderr is a terminal, hidden otherwise.
#[must_use]
pub fn progress(total: u64) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
    if let Ok(style) = ProgressStyle::with_template("{bar:40} {pos}/{len} rows, {per_sec}, {eta} left") {
        bar.set_style(style);
    }
    bar
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wide_tables_stream_in_chunks_of_at_most_64_mib() {
        // panda with every key: a few hundred columns, full chunks
        let all = parse_compute("tau,M,T,J,qdd,dtau,dqdd").unwrap();
        let names = column_names(7, [true; 4], all);
        assert_eq!(names.len(), 4 * 7 + 7 + 49 + 16 + 42 + 7 + 5 * 49);
        assert_eq!(chunk_rows(names.len()), CHUNK_ROWS);
        // the derivatives of 1000 joints: 5 million columns, one row a chunk
        let wide = column_names(1000, [true; 4], all).len();
        assert_eq!(chunk_rows(wide), 1);
        for columns in [1, 500, 2048, 2049, 100_000, 1 << 23, usize::MAX] {
            let rows = chunk_rows(columns);
            assert!((1..=CHUNK_ROWS).contains(&rows));
            assert!(rows == 1 || rows * columns <= CHUNK_VALUES, "{columns}: {rows}");
        }
    }

    #[test]
    fn the_summary_says_rows_columns_file_and_time() {
        let line = summary(1, 91, Path::new("o.csv"), std::time::Duration::from_millis(1234));
        assert_eq!(line, "wrote 1 row × 91 columns to `o.csv` in 1.23 s");
    }

    #[test]
    fn derivative_keys_name_their_columns_after_the_reference_keys() {
        let what = parse_compute("dqdd, dtau").unwrap();
        assert!(what.tau_derivatives && what.qdd_derivatives && !what.tau);
        assert_eq!(needed_blocks(what), [true; 4]);
        let names = column_names(2, [true, true, true, false], parse_compute("dtau").unwrap());
        let want = "q1 q2 qd1 qd2 qdd1 qdd2 dtau_dq1_1 dtau_dq1_2 dtau_dq2_1 dtau_dq2_2 \
                    dtau_dqd1_1 dtau_dqd1_2 dtau_dqd2_1 dtau_dqd2_2";
        assert_eq!(names.join(" "), want);
        let e = parse_compute("dtau,dtau").unwrap_err().to_string();
        assert!(e.contains("given twice"), "{e}");
        let e = parse_compute("dM").unwrap_err().to_string();
        assert!(e.contains("dtau, dqdd"), "{e}");
    }
}
