//! `serialink batch`: the quantities `--compute` asks for at every state of a table, streamed
//! chunk by chunk through the batch kernels (all cores, SIMD across states).

use std::fs::File;
use std::io::{BufRead, BufReader, Read, Seek};
use std::path::Path;

use batch::BatchModel;

use crate::args::{require_dense_size, use_threads};
use crate::cli::BatchArgs;
use crate::error::CliError;
use crate::outfile::check_outputs;
use crate::table::{Format, STATE_BLOCKS, column_names, format_of, needed_blocks, parse_compute, write_table};

/// An error about the input file.
fn input_error(path: &Path, reason: impl Into<String>) -> CliError {
    CliError::InvalidValue { flag: "input", value: path.display().to_string(), reason: reason.into() }
}

/// The longest line a CSV input may have: a state row of a few hundred numbers is a few KiB,
/// and a file without line breaks would otherwise be read whole into memory.
const MAX_LINE: u64 = 16 << 20;

/// Reads the next line of a CSV input into `buf` (emptied first), newline included, and
/// returns its length (0 at the end of the file). `line` is the line's number (from 1), for
/// the error when it is longer than [`MAX_LINE`].
fn read_line(reader: &mut impl BufRead, buf: &mut Vec<u8>, path: &Path, line: usize) -> Result<usize, CliError> {
    buf.clear();
    let got = reader
        .take(MAX_LINE + 1)
        .read_until(b'\n', buf)
        .map_err(|e| input_error(path, format!("cannot be read ({e})")))?;
    if got as u64 > MAX_LINE && buf.last() != Some(&b'\n') {
        return Err(input_error(
            path,
            format!("line {line} is longer than {} MiB: is it a CSV table with a row per line?", MAX_LINE >> 20),
        ));
    }
    Ok(got)
}

/// Whether a CSV line is blank, and so no row: UTF-8 text of nothing but white space
/// (Unicode's, as `str::trim` takes it: also a vertical tab, a no-break space, U+3000 or NEL).
/// The one definition, used both where the rows are counted (a `.npy` output states its shape
/// first) and where they are read.
fn is_blank(line: &[u8]) -> bool {
    std::str::from_utf8(line).is_ok_and(|t| t.trim().is_empty())
}

/// `bytes` as text, or the error naming line `line`.
fn text_of<'a>(bytes: &'a [u8], path: &Path, line: usize) -> Result<&'a str, CliError> {
    std::str::from_utf8(bytes).map_err(|e| input_error(path, format!("line {line} is not UTF-8 text ({e})")))
}

/// A CSV name or field without the whitespace around it and one pair of double quotes around
/// that (R's `write.csv` quotes every name: `"q1"`).
fn unquoted(field: &str) -> &str {
    let field = field.trim();
    field.strip_prefix('"').and_then(|f| f.strip_suffix('"')).unwrap_or(field)
}

/// The state block (index into [`STATE_BLOCKS`]) and the joint number's text of a column
/// named a state prefix and an integer (`qd12`: block 1, `12`); `None` for another name
/// (`tau1`, `M1_1`, `qdd_fd1`), which the input may hold and batch ignores.
fn state_column(name: &str) -> Option<(usize, &str)> {
    // `qd1` is `qd` and `1`: the rest after `q` (`d1`) is no integer
    STATE_BLOCKS.iter().enumerate().find_map(|(b, prefix)| {
        let rest = name.strip_prefix(prefix)?;
        (!rest.is_empty() && rest.bytes().all(|c| c.is_ascii_digit())).then_some((b, rest))
    })
}

/// For every state block the header's column of each of the `n` joints (0-based, `None`
/// where absent), from the header's `names`.
///
/// # Errors
/// A state column named twice, or one whose joint the robot lacks (`q0`, `q7` of a 6-joint
/// robot: a table of another robot), naming the column.
fn state_columns(names: &[&str], n: usize, path: &Path) -> Result<[Vec<Option<usize>>; 4], CliError> {
    let mut columns: [Vec<Option<usize>>; 4] = std::array::from_fn(|_| vec![None; n]);
    for (c, name) in names.iter().enumerate() {
        let Some((b, digits)) = state_column(name) else { continue };
        let block = STATE_BLOCKS[b];
        let joint = digits.parse::<usize>().ok().filter(|j| (1..=n).contains(j)).ok_or_else(|| {
            input_error(
                path,
                format!(
                    "has column `{name}`, but the robot has {n} joints (`{block}1`..`{block}{n}`): is the table \
                     for another robot?"
                ),
            )
        })?;
        if digits.starts_with('0') {
            return Err(input_error(
                path,
                format!("has column `{name}`: name it `{block}{joint}`, without leading zeros"),
            ));
        }
        if let Some(first) = columns[b][joint - 1].replace(c) {
            return Err(input_error(
                path,
                format!(
                    "names column `{name}` twice (columns {} and {}): which one holds the states?",
                    first + 1,
                    c + 1
                ),
            ));
        }
    }
    Ok(columns)
}

/// The rows of an input table, read chunk by chunk.
enum Rows {
    /// CSV: the reader after the header, the line being read (`bytes`, reused), for every
    /// column the state block and joint it fills (`None`: ignored), one row of values (4n) as
    /// they are parsed, the line number and the header's column count.
    Csv {
        reader: BufReader<File>,
        bytes: Vec<u8>,
        targets: Vec<Option<(usize, usize)>>,
        values: Vec<f64>,
        line: usize,
        width: usize,
    },
    /// `.npy` in C order (what numpy writes by default, and `sample` and `batch`): read as
    /// bytes, `raw` holding a row's first `row.len()` values, the rest of the row (`skip`
    /// bytes) skipped; `left` rows still to read.
    NpyC { file: BufReader<File>, scalar: Scalar, skip: i64, raw: Vec<u8>, row: Vec<f64>, left: u64 },
    /// `.npy` in Fortran order (column after column), read through one open file a block of
    /// rows at a time: for each of the `row.len()` columns kept, the block's stretch of that
    /// column (`raw`, reused) is read at its offset into `block` (column-major, `cap` rows a
    /// column). `data` is where the values start, `rows` the rows of the file, `first` the
    /// first row of the block, `have` its rows and `next` the next row of it to hand out.
    NpyFortran {
        file: File,
        scalar: Scalar,
        data: u64,
        rows: u64,
        raw: Vec<u8>,
        block: Vec<f64>,
        cap: usize,
        first: u64,
        have: usize,
        next: usize,
        row: Vec<f64>,
    },
}

/// The values a Fortran-order block holds at most (4 MiB of f64).
const FORTRAN_BLOCK_VALUES: usize = 1 << 19;

/// The kind of a plain `.npy` number.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Float,
    Int,
    Uint,
}

/// How one value of a `.npy` file is stored: its kind, its size in bytes and its byte order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Scalar {
    kind: Kind,
    size: usize,
    big_endian: bool,
}

impl Scalar {
    /// The scalar of a `.npy` dtype: float64 and float32, integers of 1 to 8 bytes, either
    /// byte order.
    ///
    /// # Errors
    /// The reason, for a structured dtype or another type.
    fn of(dtype: &npyz::DType) -> Result<Self, String> {
        use npyz::{DType, Endianness, TypeChar};
        let DType::Plain(ts) = dtype else {
            return Err("holds a structured or nested dtype; a plain number array is required".into());
        };
        let kind = match (ts.type_char(), ts.size_field()) {
            (TypeChar::Float, 4 | 8) => Kind::Float,
            (TypeChar::Int, 1 | 2 | 4 | 8) => Kind::Int,
            (TypeChar::Uint, 1 | 2 | 4 | 8) => Kind::Uint,
            _ => return Err(format!("holds `{ts}` values; float64, float32 or integer arrays are read")),
        };
        Ok(Self { kind, size: ts.size_field() as usize, big_endian: ts.endianness() == Endianness::Big })
    }

    /// The value stored in `bytes` (exactly [`Self::size`] of them) as f64.
    ///
    /// # Errors
    /// The reason, for a 64-bit integer that no float64 holds exactly.
    fn decode(self, bytes: &[u8]) -> Result<f64, String> {
        let mut le = [0u8; 8];
        for (i, &b) in bytes.iter().enumerate().take(self.size) {
            le[if self.big_endian { self.size - 1 - i } else { i }] = b;
        }
        let shift = 64 - 8 * self.size as u32;
        match (self.kind, self.size) {
            (Kind::Float, 8) => Ok(f64::from_le_bytes(le)),
            (Kind::Float, _) => Ok(f64::from(f32::from_le_bytes([le[0], le[1], le[2], le[3]]))),
            // sign-extended from the value's width
            (Kind::Int, 8) => exact(i64::from_le_bytes(le)),
            (Kind::Int, _) => Ok(((i64::from_le_bytes(le) << shift) >> shift) as f64),
            (Kind::Uint, 8) => exact(u64::from_le_bytes(le)),
            (Kind::Uint, _) => Ok(u64::from_le_bytes(le) as f64),
        }
    }
}

/// A library's multi-line message (a parse error with a caret diagram under the text) as one
/// line: its first line, with the position (`--> 1:5`) and the expectation (`= expected …`)
/// of the lines below.
fn one_line(message: &str) -> String {
    let mut lines = message.lines().map(str::trim).filter(|l| !l.is_empty());
    let first = lines.next().unwrap_or_default();
    let (head, mut at) = match first.split_once("-->") {
        Some((head, at)) => (head.trim_end(), Some(at.trim())),
        None => (first, None),
    };
    let mut expected = None;
    for l in lines {
        if let Some(rest) = l.strip_prefix("-->") {
            at = Some(rest.trim());
        } else if let Some(rest) = l.strip_prefix('=') {
            expected = Some(rest.trim());
        }
    }
    let mut s = head.trim_end_matches(':').to_string();
    if let Some(at) = at {
        s.push_str(&format!(" at line:column {at}"));
    }
    if let Some(e) = expected {
        s.push_str(&format!(", {e}"));
    }
    s
}

/// `v` if it is exactly a float64 (an integer of magnitude at most 2^53).
fn exact<T: Copy + std::fmt::Display + TryInto<i128>>(v: T) -> Result<f64, String> {
    match v.try_into() {
        Ok(i) if i.unsigned_abs() <= 1 << 53 => Ok(i as f64),
        _ => Err(format!("is {v}, beyond the integers a float64 holds exactly (2^53)")),
    }
}

/// The number of values the `.npy` file `path` declares (the product of its shape), the bytes
/// of data it holds after its header and where they start, checked before the file is handed
/// to npyz: a corrupt or hostile shape (2^40 × 2^40, or one whose product wraps around) is
/// refused here instead of overflowing there. `None` for a file that is not recognisably `.npy` (npyz then
/// says why).
fn npy_declared(path: &Path) -> Result<Option<(u64, u64, u64)>, CliError> {
    let io = |e: std::io::Error| input_error(path, format!("cannot be read ({e})"));
    let mut file = File::open(path).map_err(io)?;
    let len = file.metadata().map_err(io)?.len();
    let mut prefix = [0u8; 12];
    if len < 12 || file.read_exact(&mut prefix).is_err() || &prefix[..6] != b"\x93NUMPY" {
        return Ok(None);
    }
    // format 1.0: a u16 header length after 10 bytes; 2.0 and 3.0: a u32 after 12
    let (start, header_len) = match prefix[6] {
        1 => (10, u64::from(u16::from_le_bytes([prefix[8], prefix[9]]))),
        2 | 3 => (12, u64::from(u32::from_le_bytes([prefix[8], prefix[9], prefix[10], prefix[11]]))),
        _ => return Ok(None),
    };
    if start + header_len > len || header_len > 1 << 20 {
        return Err(input_error(path, format!("has a header of {header_len} bytes in a file of {len}")));
    }
    let mut header = vec![0u8; header_len as usize];
    std::io::Seek::seek(&mut file, std::io::SeekFrom::Start(start)).map_err(io)?;
    file.read_exact(&mut header).map_err(io)?;
    let header = String::from_utf8_lossy(&header);
    let shape = header.split_once("'shape'").and_then(|(_, rest)| {
        let open = rest.find('(')?;
        let close = rest[open..].find(')')? + open;
        Some(rest[open + 1..close].to_string())
    });
    let Some(shape) = shape else { return Ok(None) };
    let data = len - start - header_len;
    let Ok(dims) =
        shape.split(',').map(str::trim).filter(|d| !d.is_empty()).map(str::parse::<u64>).collect::<Result<Vec<_>, _>>()
    else {
        return Ok(None);
    };
    // no values when a dimension is 0, whatever the others (5 rows of 0 columns)
    if dims.contains(&0) {
        return Ok(Some((0, data, start + header_len)));
    }
    let mut values = 1u64;
    for dim in dims {
        // at least a byte a value: a product past the data's bytes is refused before it can overflow
        values = values.checked_mul(dim).filter(|&v| v <= data).ok_or_else(|| {
            input_error(path, format!("declares the shape ({shape}), more values than its {data} bytes of data hold"))
        })?;
    }
    Ok(Some((values, data, start + header_len)))
}

/// Opens the input and finds its state blocks. Returns the rows, the blocks present and the
/// number of rows.
fn open(path: &Path, format: Format, n: usize) -> Result<(Rows, [bool; 4], u64), CliError> {
    let io = |e: std::io::Error| input_error(path, format!("cannot be read ({e})"));
    // a pipe would give its rows to the counting pass and none to the second one
    let kind = std::fs::metadata(path).map_err(io)?;
    if kind.is_dir() {
        return Err(input_error(path, "is a folder, not a file"));
    }
    if !kind.is_file() {
        return Err(input_error(
            path,
            "is not a regular file (a pipe or a device): batch reads its input twice, first to count \
             the rows; save it to a file first",
        ));
    }
    let file = File::open(path).map_err(io)?;
    match format {
        Format::Csv => {
            // one pass to count the rows (a .npy output states its shape first)
            let mut rows = 0u64;
            let mut counted = BufReader::with_capacity(1 << 20, File::open(path).map_err(io)?);
            let mut header = Vec::new();
            if read_line(&mut counted, &mut header, path, 1)? == 0 {
                return Err(input_error(path, "is empty (a header line is required)"));
            }
            let mut bytes = Vec::new();
            let mut line = 1;
            loop {
                line += 1;
                if read_line(&mut counted, &mut bytes, path, line)? == 0 {
                    break;
                }
                if !is_blank(&bytes) {
                    rows += 1;
                }
            }
            let header = text_of(&header, path, 1)?;
            // a spreadsheet's UTF-8 export may start with a byte-order mark
            let header = header.strip_prefix('\u{feff}').unwrap_or(header);
            let names: Vec<&str> = header.trim().split(',').map(unquoted).collect();
            let mut columns: [Option<Vec<usize>>; 4] = Default::default();
            for (b, (block, idx)) in STATE_BLOCKS.iter().zip(state_columns(&names, n, path)?).enumerate() {
                if idx.iter().all(Option::is_some) {
                    columns[b] = Some(idx.into_iter().flatten().collect());
                } else if let Some(i) = idx.iter().position(Option::is_some) {
                    let missing = idx.iter().position(Option::is_none).map_or(0, |m| m + 1);
                    return Err(input_error(
                        path,
                        format!(
                            "has column `{block}{}` but not `{block}{missing}`: a block needs all {n} columns",
                            i + 1
                        ),
                    ));
                }
            }
            let blocks = columns.each_ref().map(Option::is_some);
            let mut targets = vec![None; names.len()];
            for (b, cols) in columns.iter().enumerate() {
                for (i, &c) in cols.iter().flatten().enumerate() {
                    targets[c] = Some((b, i));
                }
            }
            let mut reader = BufReader::with_capacity(1 << 20, file);
            // the header again: the data follow it
            read_line(&mut reader, &mut bytes, path, 1)?;
            let rows_csv = Rows::Csv { reader, bytes, targets, values: vec![0.0; 4 * n], line: 1, width: names.len() };
            Ok((rows_csv, blocks, rows))
        }
        Format::Npy => {
            let declared = npy_declared(path)?;
            let npy = npyz::NpyFile::new(BufReader::new(file))
                .map_err(|e| input_error(path, format!("is not a .npy file ({})", one_line(&e.to_string()))))?;
            // a file cut short is refused before any row is read
            if let (Some((values, data, _)), Some(size)) = (declared, npy.dtype().num_bytes()) {
                let need = values.saturating_mul(size as u64);
                if need > data {
                    return Err(input_error(
                        path,
                        format!(
                            "holds {data} bytes of data where its shape {:?} of `{}` needs {need}",
                            npy.shape(),
                            npy.dtype().descr()
                        ),
                    ));
                }
            }
            let shape = npy.shape().to_vec();
            let fortran = npy.order() == npyz::Order::Fortran;
            let [rows, width] = shape[..] else {
                return Err(input_error(
                    path,
                    format!("has shape {shape:?}; a 2-D array (states × columns) is required"),
                ));
            };
            // n, 2n, 3n or 4n columns: the first state blocks; more: q, qd, qdd, tau_in first
            // (a table written by `sample` or `batch`), the rest ignored
            let w = usize::try_from(width).unwrap_or(usize::MAX);
            let blocks = match (w / n, w % n) {
                (k @ 1..=3, 0) => [0, 1, 2, 3].map(|b| b < k),
                (k, _) if k >= 4 => [true; 4],
                _ => {
                    return Err(input_error(
                        path,
                        format!(
                            "has {width} columns; robot has {n} joints: the columns are q, then optionally qd, qdd, \
                             tau_in ({n}, {}, {} or at least {} columns)",
                            2 * n,
                            3 * n,
                            4 * n
                        ),
                    ));
                }
            };
            let used = n * blocks.iter().filter(|&&b| b).count();
            let scalar = Scalar::of(&npy.dtype()).map_err(|reason| input_error(path, reason))?;
            let Some((_, _, data)) = declared else {
                return Err(input_error(path, "has a .npy header whose shape serialink cannot read"));
            };
            let mut file = File::open(path).map_err(io)?;
            if fortran {
                // one open file, whatever the number of columns: a block of rows of every
                // column kept, each column's stretch read at its offset
                let cap = usize::try_from(rows).unwrap_or(usize::MAX).min(FORTRAN_BLOCK_VALUES / used.max(1)).max(1);
                let rows_fortran = Rows::NpyFortran {
                    file,
                    scalar,
                    data,
                    rows,
                    raw: vec![0; cap * scalar.size],
                    block: vec![0.0; cap * used],
                    cap,
                    first: 0,
                    have: 0,
                    next: 0,
                    row: vec![0.0; used],
                };
                return Ok((rows_fortran, blocks, rows));
            }
            std::io::Seek::seek(&mut file, std::io::SeekFrom::Start(data)).map_err(io)?;
            let skip =
                i64::try_from((w - used) * scalar.size).map_err(|_| input_error(path, "has too many columns"))?;
            let file = BufReader::with_capacity(1 << 20, file);
            let rows_c =
                Rows::NpyC { file, scalar, skip, raw: vec![0; used * scalar.size], row: vec![0.0; used], left: rows };
            Ok((rows_c, blocks, rows))
        }
    }
}

/// `serialink batch`.
///
/// # Errors
/// Bad arguments, robot, input file or states (exit code 2, naming the row), a result that
/// overflows, a write error.
pub fn run(a: &BatchArgs) -> Result<(), CliError> {
    let robot = a.robot.load()?;
    let what = parse_compute(&a.compute)?;
    if what.mass || what.tau_derivatives || what.qdd_derivatives {
        require_dense_size("batch --compute M, dtau or dqdd", &robot)?;
    }
    let (input, output) = (Path::new(&a.input), Path::new(&a.output));
    let (in_format, out_format) = (format_of("input", input)?, format_of("output", output)?);
    check_outputs(a.robot.file(), &[("output", output)])?;
    if std::fs::canonicalize(input).ok().zip(crate::outfile::resolve(output).ok()).is_some_and(|(i, o)| i == o.path()) {
        return Err(CliError::Usage(format!(
            "`--output {}` would overwrite the input file; choose another output path",
            output.display()
        )));
    }
    let n = robot.dof();
    let (mut rows, blocks, total) = open(input, in_format, n)?;
    let needed = needed_blocks(what);
    for (b, (&need, &have)) in needed.iter().zip(&blocks).enumerate() {
        if need && !have {
            return Err(input_error(
                input,
                format!("lacks the columns {0}1..{0}{n}, which --compute {1} reads", STATE_BLOCKS[b], a.compute),
            ));
        }
    }
    let names = column_names(n, blocks, what);
    use_threads(a.threads)?;
    let model = BatchModel::new(&robot).map_err(|e| CliError::algorithm("batch", e))?;
    let mut row_no = 0u64;
    write_table(&model, what, output, out_format, &names, blocks, total, |chunk| {
        fill(&mut rows, chunk, blocks, n, input, &mut row_no)
    })
}

/// Appends row `row_no` (0-based, of the whole input) to `chunk`: its state blocks `blocks`
/// from `values` (block b at b·n). False when the chunk is full.
///
/// # Errors
/// A NaN or ∞ in any of its state blocks, also one that no result reads (it would be copied
/// to the output), named as the kernels name it: ``row 3: `qd[1]` is not finite (NaN)``.
fn push_row(
    chunk: &mut batch::StateChunk,
    blocks: [bool; 4],
    n: usize,
    values: &[f64],
    row_no: u64,
) -> Result<bool, CliError> {
    for (b, block) in STATE_BLOCKS.iter().enumerate().filter(|&(b, _)| blocks[b]) {
        linalg::check_finite(block, &values[b * n..(b + 1) * n]).map_err(|source| {
            CliError::from(batch::BatchError::Input { row: usize::try_from(row_no).unwrap_or(usize::MAX), source })
        })?;
    }
    let Some(r) = chunk.push() else { return Ok(false) };
    for (b, slot) in [r.q, r.qd, r.qdd, r.tau].into_iter().enumerate() {
        if blocks[b] {
            slot.copy_from_slice(&values[b * n..(b + 1) * n]);
        }
    }
    Ok(true)
}

/// Fills `chunk` from the input, up to its capacity.
fn fill(
    rows: &mut Rows,
    chunk: &mut batch::StateChunk,
    blocks: [bool; 4],
    n: usize,
    path: &Path,
    row_no: &mut u64,
) -> Result<(), CliError> {
    while !chunk.is_full() {
        match rows {
            Rows::Csv { reader, bytes, targets, values, line, width } => {
                *line += 1;
                if read_line(reader, bytes, path, *line)? == 0 {
                    return Ok(());
                }
                if is_blank(bytes) {
                    continue;
                }
                let text = text_of(bytes, path, *line)?;
                let mut fields = 0;
                for (c, field) in text.split(',').enumerate() {
                    fields += 1;
                    let Some(&Some((b, i))) = targets.get(c) else { continue };
                    let field = unquoted(field);
                    values[b * n + i] = field.parse::<f64>().map_err(|_| {
                        let block = STATE_BLOCKS[b];
                        input_error(path, format!("line {line}: `{block}{}` = `{field}` is not a number", i + 1))
                    })?;
                }
                if fields != *width {
                    return Err(input_error(path, format!("line {line}: {fields} fields, the header has {width}")));
                }
                if !push_row(chunk, blocks, n, values, *row_no)? {
                    return Ok(());
                }
            }
            Rows::NpyC { file, scalar, skip, raw, row, left } => {
                if *left == 0 {
                    return Ok(());
                }
                let ended = |e: std::io::Error| input_error(path, format!("row {}: cannot be read ({e})", *row_no));
                file.read_exact(raw).map_err(ended)?;
                if *skip > 0 {
                    file.seek_relative(*skip).map_err(ended)?;
                }
                for (c, (v, b)) in row.iter_mut().zip(raw.chunks_exact(scalar.size)).enumerate() {
                    *v = scalar.decode(b).map_err(|e| input_error(path, format!("row {}: column {c} {e}", *row_no)))?;
                }
                *left -= 1;
                if !push_row(chunk, blocks, n, row, *row_no)? {
                    return Ok(());
                }
            }
            Rows::NpyFortran { file, scalar, data, rows, raw, block, cap, first, have, next, row } => {
                if *next == *have {
                    *first += *have as u64;
                    if *first >= *rows {
                        return Ok(());
                    }
                    *have = usize::try_from(*rows - *first).unwrap_or(usize::MAX).min(*cap);
                    *next = 0;
                    let bytes = &mut raw[..*have * scalar.size];
                    for (c, column) in block.chunks_exact_mut(*cap).enumerate() {
                        let ended = |e: std::io::Error| input_error(path, format!("column {c}: cannot be read ({e})"));
                        // the product is below the file's size, checked when it was opened
                        let at = *data + (c as u64 * *rows + *first) * scalar.size as u64;
                        file.seek(std::io::SeekFrom::Start(at)).map_err(ended)?;
                        file.read_exact(bytes).map_err(ended)?;
                        for (k, (v, b)) in column.iter_mut().zip(bytes.chunks_exact(scalar.size)).enumerate() {
                            *v = scalar
                                .decode(b)
                                .map_err(|e| input_error(path, format!("row {}: column {c} {e}", *first + k as u64)))?;
                        }
                    }
                }
                for (c, v) in row.iter_mut().enumerate() {
                    *v = block[c * *cap + *next];
                }
                *next += 1;
                if !push_row(chunk, blocks, n, row, *row_no)? {
                    return Ok(());
                }
            }
        }
        *row_no += 1;
    }
    Ok(())
}
