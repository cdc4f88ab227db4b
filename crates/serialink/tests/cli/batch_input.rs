//! `serialink batch`: what its input table must be. Every state value finite (also in a block
//! no result reads), no state column named twice or past the robot's joints, quoted CSV names
//! and fields as R writes them, and a `.npy` of no columns named as such.

use super::*;

/// Writes `values` (in file order: row after row, or column after column when `fortran`) as
/// a `.npy` of `shape` and dtype `descr` (`<f8`, `>f8`, `<f4` …).
fn write_npy<T: npyz::Serialize + Copy>(path: &Path, descr: &str, fortran: bool, shape: [u64; 2], values: &[T]) {
    use npyz::WriterBuilder;
    let dtype = npyz::DType::Plain(descr.parse().unwrap());
    let order = if fortran { npyz::Order::Fortran } else { npyz::Order::C };
    let file = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
    let mut w = npyz::WriteOptions::new().dtype(dtype).shape(&shape).order(order).writer(file).begin_nd().unwrap();
    w.extend(values.iter().copied()).unwrap();
    w.finish().unwrap();
}

/// `batch planar3` of `input` with `--compute compute` is a user error naming `needles`, and
/// writes no output.
fn refused(dir: &Path, input: &Path, compute: &str, needles: &[&str]) {
    let out = dir.join("out.csv");
    user_error(&["batch", "planar3", "--input", s(input), "--compute", compute, "--output", s(&out)], needles);
    assert!(!out.exists(), "{}: nothing written after an error", input.display());
}

/// The header of planar3's four state blocks.
const STATES3: &str = "q1,q2,q3,qd1,qd2,qd3,qdd1,qdd2,qdd3,tau_in1,tau_in2,tau_in3";

#[test]
fn a_non_finite_value_in_a_state_block_no_result_reads_is_refused_naming_row_and_column() {
    let dir = fresh_dir("batch_input_non_finite");
    let input = dir.join("in.csv");
    let good = "0.1,0.2,0.3,0,0,0,0,0,0,0,0,0";
    // tau_in with --compute tau, q̇ and q̈ with --compute T: blocks the kernels never read
    for (bad, compute, needles) in [
        ("0.1,0.2,0.3,0,0,0,0,0,0,0,nan,0", "tau", ["row 1", "`tau_in[1]`", "NaN"]),
        ("0.1,0.2,0.3,0,0,-inf,0,0,0,0,0,0", "T", ["row 1", "`qd[2]`", "-inf"]),
        ("0.1,0.2,0.3,0,0,0,1e400,0,0,0,0,0", "T", ["row 1", "`qdd[0]`", "inf"]),
        ("0.1,0.2,0.3,0,0,0,0,0,0,inf,0,0", "tau,T,J,M", ["row 1", "`tau_in[0]`", "inf"]),
    ] {
        std::fs::write(&input, format!("{STATES3}\n{good}\n\n{bad}\n{good}\n")).unwrap();
        refused(&dir, &input, compute, &needles);
    }
    // .npy: float64 in C order (read as bytes), big-endian, Fortran order and float32
    let mut rows: Vec<f64> = (0..3 * 12).map(|k| f64::from(k % 5) * 0.1).collect();
    rows[12 + 10] = f64::NAN;
    let by_columns: Vec<f64> =
        (0..12).flat_map(|c| (0..3).map(move |r| (r, c))).map(|(r, c)| rows[r * 12 + c]).collect();
    let npy = dir.join("in.npy");
    for (descr, fortran) in [("<f8", false), (">f8", false), ("<f8", true)] {
        write_npy(&npy, descr, fortran, [3, 12], if fortran { &by_columns } else { &rows });
        refused(&dir, &npy, "tau", &["row 1", "`tau_in[1]`", "NaN"]);
    }
    let mut single: Vec<f32> = rows.iter().map(|&v| v as f32).collect();
    single[12 + 10] = 0.0;
    single[2 * 12 + 4] = f32::INFINITY;
    write_npy(&npy, "<f4", false, [3, 12], &single);
    refused(&dir, &npy, "T", &["row 2", "`qd[1]`", "inf"]);
}

#[test]
fn a_csv_header_naming_a_state_column_twice_is_refused() {
    let dir = fresh_dir("batch_input_twice");
    let input = dir.join("in.csv");
    std::fs::write(&input, "q1,q2,q3,q1\n0.1,0.2,0.3,0.4\n").unwrap();
    refused(&dir, &input, "T", &["`q1`", "twice", "columns 1 and 4"]);
    std::fs::write(&input, format!("{STATES3},\"qd2\"\n0,0,0,0,0,0,0,0,0,0,0,0,1\n")).unwrap();
    refused(&dir, &input, "tau", &["`qd2`", "twice", "columns 5 and 13"]);
}

#[test]
fn state_columns_past_the_robots_joints_are_refused_other_columns_ignored() {
    let dir = fresh_dir("batch_input_joints");
    let out = dir.join("out.csv");
    // a panda table (7 joints) given to the 6-joint puma560
    let panda = dir.join("panda.csv");
    ok(&["sample", "panda", "--n", "4", "--seed", "1", "--compute", "tau", "--output", s(&panda)]);
    user_error(
        &["batch", "puma560", "--input", s(&panda), "--compute", "T", "--output", s(&out)],
        &["`q7`", "6 joints"],
    );
    assert!(!out.exists());
    let input = dir.join("in.csv");
    for (header, column) in [("q0,q1,q2,q3", "`q0`"), ("q1,q2,q3,qd4", "`qd4`"), ("q1,q2,q3,tau_in12", "`tau_in12`")] {
        let row = vec!["0.5"; header.split(',').count()].join(",");
        std::fs::write(&input, format!("{header}\n{row}\n")).unwrap();
        refused(&dir, &input, "T", &[column, "3 joints"]);
    }
    std::fs::write(&input, "q1,q2,q3,q99999999999999999999999\n0,0,0,0\n").unwrap();
    refused(&dir, &input, "T", &["`q99999999999999999999999`", "3 joints"]);
    // other names stay ignored: an earlier batch output's results, near misses of a state name
    let table = dir.join("table.csv");
    ok(&["sample", "planar3", "--n", "4", "--seed", "1", "--compute", "tau,M,T,J,qdd", "--output", s(&table)]);
    ok(&["batch", "planar3", "--input", s(&table), "--compute", "T", "--output", s(&out)]);
    std::fs::write(&input, "q1,q2,q3,q,qd,qx1,q1a,tau1,qdd_fd4,Q4\n0,0,0,1,1,1,1,1,1,1\n").unwrap();
    ok(&["batch", "planar3", "--input", s(&input), "--compute", "T", "--output", s(&out)]);
}

#[test]
fn quoted_csv_names_and_fields_read_as_unquoted() {
    let dir = fresh_dir("batch_input_quoted");
    let plain = dir.join("plain.csv");
    let quoted = dir.join("quoted.csv");
    let rows = [[0.1, 0.2, 0.3, 1.0, -2.0, 0.5, 0.0, 1.5, -0.5], [-1.0, 2.0, 0.5, 0.0, 0.25, 3.0, 1.0, 2.0, 3.0]];
    let header = "q1,q2,q3,qd1,qd2,qd3,qdd1,qdd2,qdd3";
    let mut plain_text = format!("{header}\n");
    // R's write.csv: quoted names and a first column of quoted row names
    let names: Vec<String> = header.split(',').map(|c| format!("\"{c}\"")).collect();
    let mut quoted_text = format!("\"\",{}, {} ,{}\n", names[..2].join(","), names[2], names[3..].join(","));
    for (k, r) in rows.iter().enumerate() {
        plain_text += &format!("{}\n", text(r));
        quoted_text += &format!("\"{}\",{},\"{}\", \"{}\" ,{}\n", k + 1, r[0], r[1], r[2], text(&r[3..]));
    }
    std::fs::write(&plain, plain_text).unwrap();
    std::fs::write(&quoted, quoted_text).unwrap();
    let (a, b) = (dir.join("a.csv"), dir.join("b.csv"));
    ok(&["batch", "planar3", "--input", s(&plain), "--compute", "tau,T", "--output", s(&a)]);
    ok(&["batch", "planar3", "--input", s(&quoted), "--compute", "tau,T", "--output", s(&b)]);
    let (want, got) = (std::fs::read_to_string(&a).unwrap(), std::fs::read_to_string(&b).unwrap());
    assert_eq!(got, want);
    assert!(got.starts_with(&format!("{header},tau1,")), "{got}");
    let states: Vec<f64> = got.lines().nth(2).unwrap().split(',').take(9).map(|x| x.parse().unwrap()).collect();
    assert_eq!(states, rows[1], "the second row's states, read through the quotes");
}

#[test]
fn an_npy_of_no_columns_says_so_and_which_column_counts_are_read() {
    let dir = fresh_dir("batch_input_no_columns");
    let npy = dir.join("in.npy");
    write_npy::<f64>(&npy, "<f8", false, [5, 0], &[]);
    refused(&dir, &npy, "T", &["has 0 columns", "3 joints", "3, 6, 9 or at least 12 columns"]);
}

#[cfg(unix)]
#[test]
fn a_fortran_order_npy_is_read_through_one_open_file() {
    // one stream per column opened the file 100 times: "Too many open files" under a low
    // RLIMIT_NOFILE (issue 28, item 8)
    let dir = fresh_dir("batch_input_fortran_fds");
    let (rows, cols) = (5usize, 100usize);
    let values: Vec<f64> = (0..rows * cols).map(|k| ((k * 7) % 13) as f64 * 0.1 - 0.6).collect();
    let by_columns: Vec<f64> =
        (0..cols).flat_map(|c| (0..rows).map(move |r| (r, c))).map(|(r, c)| values[r * cols + c]).collect();
    let (fortran, c_order) = (dir.join("f.npy"), dir.join("c.npy"));
    write_npy(&fortran, "<f8", true, [rows as u64, cols as u64], &by_columns);
    write_npy(&c_order, "<f8", false, [rows as u64, cols as u64], &values);
    let (from_f, from_c) = (dir.join("from_f.csv"), dir.join("from_c.csv"));
    let script = "ulimit -n 64 && exec \"$0\" \"$@\"";
    let args =
        ["-c", script, BIN, "batch", "planar100", "--input", s(&fortran), "--compute", "T", "--output", s(&from_f)];
    let out = Command::new("sh").args(args).output().unwrap();
    let (code, _, err) = outcome(&args, &out);
    assert_eq!(code, 0, "{err}");
    ok(&["batch", "planar100", "--input", s(&c_order), "--compute", "T", "--output", s(&from_c)]);
    let (a, b) = (std::fs::read_to_string(&from_f).unwrap(), std::fs::read_to_string(&from_c).unwrap());
    assert_eq!(a.lines().count(), rows + 1);
    assert_eq!(a, b, "the same table in either order");
}

#[test]
fn a_line_of_unicode_white_space_is_blank_for_the_row_count_and_the_reading_alike() {
    // VT, NBSP, U+3000 and NEL: counted as a row, skipped when read: "1 rows of the .npy shape
    // were not written" (issue 28, item 9)
    let dir = fresh_dir("batch_input_blank");
    let input = dir.join("in.csv");
    for blank in ["\u{b}", "\u{a0}", "\u{3000}", "\u{85}", " \u{a0}\t\u{3000} \r"] {
        std::fs::write(&input, format!("q1,q2,q3\n0.1,0.2,0.3\n{blank}\n-0.1,0.5,1\n{blank}\n")).unwrap();
        let (csv, npy) = (dir.join("o.csv"), dir.join("o.npy"));
        ok(&["batch", "planar3", "--input", s(&input), "--compute", "T", "--output", s(&csv)]);
        ok(&["batch", "planar3", "--input", s(&input), "--compute", "T", "--output", s(&npy)]);
        assert_eq!(std::fs::read_to_string(&csv).unwrap().lines().count(), 3, "{blank:?}: header and two rows");
        let header = String::from_utf8_lossy(&std::fs::read(&npy).unwrap()[..128]).into_owned();
        assert!(header.contains("'shape': (2, 19)"), "{blank:?}: {header}");
    }
}

#[test]
fn a_malformed_npy_header_is_one_line() {
    // a parse error with a caret diagram took 6 lines (issue 28, item 17)
    let dir = fresh_dir("batch_input_bad_header");
    let npy = dir.join("bad.npy");
    let mut text = "{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), ".to_string();
    while !(10 + text.len() + 1).is_multiple_of(64) {
        text.push(' ');
    }
    text.push('\n');
    let mut bytes = b"\x93NUMPY\x01\x00".to_vec();
    bytes.extend_from_slice(&(text.len() as u16).to_le_bytes());
    bytes.extend_from_slice(text.as_bytes());
    bytes.extend_from_slice(&[0; 48]);
    std::fs::write(&npy, bytes).unwrap();
    let err = user_error(
        &["batch", "planar3", "--input", s(&npy), "--compute", "T", "--output", s(&dir.join("o.csv"))],
        &["is not a .npy file"],
    );
    assert_eq!(err.lines().count(), 1, "{err}");
}
