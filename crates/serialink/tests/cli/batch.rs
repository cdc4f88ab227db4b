//! `serialink batch` and `serialink sample` (issue 14): the columns, CSV and .npy, values
//! equal to the scalar kernels, streaming across chunks, and bad input naming the row.

use super::*;

/// The header and the rows of a CSV table.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(str::to_string).collect();
    let rows = lines.map(|l| l.split(',').map(|x| x.parse().unwrap()).collect()).collect();
    (header, rows)
}

fn read_npy(path: &Path) -> (Vec<u64>, Vec<f64>) {
    let npy = npyz::NpyFile::new(std::fs::File::open(path).unwrap()).unwrap();
    let shape = npy.shape().to_vec();
    (shape, npy.into_vec::<f64>().unwrap())
}

fn names(prefix: &str, n: usize) -> Vec<String> {
    (1..=n).map(|i| format!("{prefix}{i}")).collect()
}

fn matrix_names(prefix: &str, rows: usize, cols: usize) -> Vec<String> {
    (1..=rows).flat_map(|r| (1..=cols).map(move |c| format!("{prefix}{r}_{c}"))).collect()
}

#[test]
fn sample_writes_the_documented_columns_and_the_scalar_kernels_values() {
    let dir = fresh_dir("batch_sample");
    let out = dir.join("s.csv");
    // 5000 rows: more than one chunk of the stream
    ok(&["sample", "puma560", "--n", "5000", "--seed", "3", "--compute", "tau,M,T,J,qdd", "--output", s(&out)]);
    let (header, rows) = read_csv(&out);
    let n = 6;
    let mut want: Vec<String> = Vec::new();
    for p in ["q", "qd", "qdd", "tau_in", "tau"] {
        want.extend(names(p, n));
    }
    want.extend(matrix_names("M", n, n));
    want.extend(matrix_names("T", 4, 4));
    want.extend(matrix_names("J", 6, n));
    want.extend(names("qdd_fd", n));
    assert_eq!(header, want);
    assert_eq!(rows.len(), 5000);
    let robot = dh_model::Robot::builtin("puma560").unwrap();
    let mut ws = rnea_dynamics::DynamicsWorkspace::new(&robot);
    let mut kin = kinematics::KinematicsWorkspace::new(&robot);
    for row in rows.iter().step_by(499) {
        let (q, qd, qdd, tau_in) = (&row[0..n], &row[n..2 * n], &row[2 * n..3 * n], &row[3 * n..4 * n]);
        assert!(robot.within_limits(q));
        assert!(qd.iter().chain(qdd).chain(tau_in).all(|x| (-1.0..=1.0).contains(x)));
        let tau = rnea_dynamics::rnea(&robot, &mut ws, q, qd, qdd, rnea_dynamics::RneaOptions::FULL).unwrap();
        assert!(rel_diff(&row[4 * n..5 * n], tau) < 1e-14);
        let m = rnea_dynamics::crba(&robot, &mut ws, q, rnea_dynamics::Motors::Model).unwrap();
        let mut m_rows = vec![0.0; n * n];
        linalg::mat_to_rows(m.as_ref(), &mut m_rows);
        assert!(rel_diff(&row[5 * n..5 * n + n * n], &m_rows) < 1e-14);
        let t = kinematics::forward_kinematics(&robot, &mut kin, q).unwrap();
        let t = linalg::affine_to_rows(t).concat();
        let k = 5 * n + n * n;
        assert!(rel_diff(&row[k..k + 16], &t) < 1e-14);
        let mut fd = rnea_dynamics::FdWorkspace::new(&robot);
        let qdd_fd = rnea_dynamics::forward_dynamics(
            &robot,
            &mut fd,
            fdyn_sim::FdMethod::Auto,
            q,
            qd,
            tau_in,
            rnea_dynamics::RneaOptions::FULL,
        )
        .unwrap();
        assert!(rel_diff(&row[row.len() - n..], qdd_fd) < 1e-12);
    }
    // the same seed gives the same file; the states do not depend on what is computed
    let again = dir.join("again.csv");
    ok(&["sample", "puma560", "--n", "5000", "--seed", "3", "--compute", "tau,M,T,J,qdd", "--output", s(&again)]);
    assert_eq!(std::fs::read(&out).unwrap(), std::fs::read(&again).unwrap());
    let t_only = dir.join("t.csv");
    ok(&["sample", "puma560", "--n", "5000", "--seed", "3", "--compute", "T", "--output", s(&t_only)]);
    let (h, t_rows) = read_csv(&t_only);
    assert_eq!(h.len(), 4 * n + 16, "the four state blocks and T: {h:?}");
    assert_eq!(t_rows[4321][..n], rows[4321][..n]);
}

#[test]
fn derivative_columns_are_the_scalar_kernels_and_batch_recomputes_them() {
    let dir = fresh_dir("batch_derivatives");
    let out = dir.join("d.csv");
    ok(&["sample", "panda", "--n", "300", "--seed", "5", "--compute", "dtau,dqdd,tau", "--output", s(&out)]);
    let (header, rows) = read_csv(&out);
    let n = 7;
    let mut want: Vec<String> = Vec::new();
    for p in ["q", "qd", "qdd", "tau_in", "tau"] {
        want.extend(names(p, n));
    }
    for p in ["dtau_dq", "dtau_dqd", "dqdd_dq", "dqdd_dqd", "dqdd_dtau"] {
        want.extend(matrix_names(p, n, n));
    }
    assert_eq!(header, want);
    assert_eq!(rows.len(), 300);
    let robot = dh_model::Robot::builtin("panda").unwrap();
    let mut ws = rnea_dynamics::DerivativesWorkspace::new(&robot);
    let rows_of = |m: linalg::MatRef<'_>| {
        let mut v = vec![0.0; n * n];
        linalg::mat_to_rows(m, &mut v);
        v
    };
    let full = rnea_dynamics::RneaOptions::FULL;
    for row in rows.iter().step_by(37) {
        let (q, qd, qdd, tau_in) = (&row[0..n], &row[n..2 * n], &row[2 * n..3 * n], &row[3 * n..4 * n]);
        let d = rnea_dynamics::rnea_derivatives(&robot, &mut ws, q, qd, qdd, full).unwrap();
        let mut got = [d.dtau_dq, d.dtau_dqd].map(rows_of).concat();
        let d = rnea_dynamics::forward_dynamics_derivatives(&robot, &mut ws, q, qd, tau_in, full).unwrap();
        got.extend([d.dqdd_dq, d.dqdd_dqd, d.dqdd_dtau].map(rows_of).concat());
        // shortest round-trip text: the very values
        assert_eq!(&row[5 * n..], &got[..]);
    }
    // batch reads the sampled table and writes the same derivative columns
    let again = dir.join("again.npy");
    ok(&["batch", "panda", "--input", s(&out), "--compute", "dtau,dqdd,tau", "--output", s(&again)]);
    let (shape, values) = read_npy(&again);
    assert_eq!(shape, [300, header.len() as u64]);
    assert_eq!(values, rows.concat());
    // the forward derivatives read tau_in (a table of q, qd, qdd lacks it)
    let no_tau = dir.join("no_tau.csv");
    let header: Vec<String> = ["q", "qd", "qdd"].iter().flat_map(|p| names(p, 7)).collect();
    std::fs::write(&no_tau, format!("{}\n{}\n", header.join(","), vec!["0.1"; 21].join(","))).unwrap();
    user_error(
        &["batch", "panda", "--input", s(&no_tau), "--compute", "dqdd", "--output", s(&dir.join("x.csv"))],
        &["tau_in1..tau_in7"],
    );
}

#[test]
fn batch_recomputes_a_sampled_table_in_csv_and_npy() {
    let dir = fresh_dir("batch_roundtrip");
    let csv = dir.join("s.csv");
    let npy = dir.join("s.npy");
    let args = ["--n", "301", "--seed", "9", "--compute", "tau,J,qdd"];
    ok(&[&["sample", "panda"][..], &args, &["--output", s(&csv)]].concat());
    ok(&[&["sample", "panda"][..], &args, &["--output", s(&npy)]].concat());
    let (header, rows) = read_csv(&csv);
    let (shape, flat) = read_npy(&npy);
    assert_eq!(shape, [301, header.len() as u64]);
    // numpy's layout: format 1.0, the data 64-byte aligned after the header
    let bytes = std::fs::read(&npy).unwrap();
    assert_eq!(&bytes[..8], b"\x93NUMPY\x01\x00");
    let data = 10 + usize::from(u16::from_le_bytes([bytes[8], bytes[9]]));
    assert_eq!(data % 64, 0);
    assert_eq!(bytes.len(), data + 301 * header.len() * 8);
    assert_eq!(flat, rows.concat(), "the .npy holds the CSV's columns");
    // batch over the CSV and the .npy, into both formats
    for (input, output) in [(&csv, "b1.csv"), (&npy, "b2.npy"), (&csv, "b3.npy"), (&npy, "b4.csv")] {
        let out = dir.join(output);
        ok(&["batch", "panda", "--input", s(input), "--compute", "tau,J,qdd", "--output", s(&out)]);
        let got = if output.ends_with(".csv") {
            let (h, r) = read_csv(&out);
            assert_eq!(h, header);
            r.concat()
        } else {
            read_npy(&out).1
        };
        assert_eq!(got, flat, "{output}");
    }
    // fewer state columns in than the table holds: q only for T
    let out = dir.join("t.csv");
    ok(&["batch", "panda", "--input", s(&csv), "--compute", "T", "--output", s(&out)]);
    let (h, r) = read_csv(&out);
    assert_eq!(h.len(), 4 * 7 + 16, "every state column present in the input is kept");
    assert_eq!(r.len(), 301);
}

#[test]
fn bad_tables_are_user_errors_naming_the_row() {
    let dir = fresh_dir("batch_errors");
    let input = dir.join("in.csv");
    let mut text = String::from("q1,q2,q3\n");
    for k in 0..10 {
        text += &if k == 7 { "0.1,nan,0.3\n".to_string() } else { format!("0.1,{k},0.3\n") };
    }
    std::fs::write(&input, &text).unwrap();
    let out = dir.join("out.csv");
    user_error(&["batch", "planar3", "--input", s(&input), "--compute", "T", "--output", s(&out)], &["row 7", "q[1]"]);
    assert!(!out.exists(), "nothing written after an error");
    user_error(&["batch", "planar3", "--input", s(&input), "--compute", "tau", "--output", s(&out)], &["qd1..qd3"]);
    user_error(
        &["batch", "planar3", "--input", s(&input), "--compute", "T,X", "--output", s(&out)],
        &["unknown key `X`"],
    );
    user_error(
        &["batch", "planar3", "--input", s(&input), "--compute", "T", "--output", s(&dir.join("o.txt"))],
        &[".csv or .npy"],
    );
    user_error(&["batch", "planar3", "--input", s(&input), "--compute", "T", "--output", s(&input)], &["input file"]);
    assert_eq!(std::fs::read_to_string(&input).unwrap(), text, "the input is untouched");
    std::fs::write(&input, "q1,q2,q3\n0.1,abc,0.3\n").unwrap();
    user_error(&["batch", "planar3", "--input", s(&input), "--compute", "T", "--output", s(&out)], &["line 2", "`q2`"]);
    std::fs::write(&input, "q1,q2\n0.1,0.2\n").unwrap();
    user_error(&["batch", "planar3", "--input", s(&input), "--compute", "T", "--output", s(&out)], &["q3"]);
    user_error(
        &["batch", "planar3", "--input", s(&dir.join("none.csv")), "--compute", "T", "--output", s(&out)],
        &["cannot be read"],
    );
    // a state so large that the torques overflow: an error naming the row, nothing written
    std::fs::write(&input, "q1,q2,q3,qd1,qd2,qd3,qdd1,qdd2,qdd3\n0,0,0,0,0,0,0,0,0\n0,0,0,1e300,1e300,0,0,0,0\n")
        .unwrap();
    user_error(&["batch", "planar3", "--input", s(&input), "--compute", "tau", "--output", s(&out)], &["row 1"]);
    assert!(!out.exists());
    assert_eq!(entries(&dir), ["in.csv"], "no temporary file left behind");
}

/// A `.npy` file (format 1.0) by hand, as NumPy writes it: `descr` such as `<f8`, the layout,
/// the shape and the data bytes in file order.
fn npy_bytes(descr: &str, fortran: bool, shape: [usize; 2], data: &[u8]) -> Vec<u8> {
    let py = if fortran { "True" } else { "False" };
    let mut header = format!("{{'descr': '{descr}', 'fortran_order': {py}, 'shape': ({}, {}), }}", shape[0], shape[1]);
    // magic (6) + version (2) + length (2) + header, a multiple of 64 ending in a newline
    while (10 + header.len() + 1) % 64 != 0 {
        header.push(' ');
    }
    header.push('\n');
    let mut out = b"\x93NUMPY\x01\x00".to_vec();
    out.extend_from_slice(&(header.len() as u16).to_le_bytes());
    out.extend_from_slice(header.as_bytes());
    out.extend_from_slice(data);
    out
}

/// `rows` (row-major, `cols` a row) in file order for a C or Fortran layout, each value as
/// `bytes` makes it.
fn layout<T: Copy>(rows: &[T], cols: usize, fortran: bool, bytes: impl Fn(T) -> Vec<u8>) -> Vec<u8> {
    let n = rows.len() / cols;
    let order: Vec<usize> = if fortran {
        (0..cols).flat_map(|c| (0..n).map(move |r| r * cols + c)).collect()
    } else {
        (0..rows.len()).collect()
    };
    order.into_iter().flat_map(|i| bytes(rows[i])).collect()
}

#[test]
fn npy_inputs_of_either_layout_byte_order_and_number_type_give_the_same_table() {
    let dir = fresh_dir("batch_npy_kinds");
    let csv = dir.join("s.csv");
    // q, qd, qdd, tau_in of 37 states of a 3-joint arm: 12 columns
    ok(&["sample", "planar3", "--n", "37", "--seed", "4", "--compute", "tau,qdd", "--output", s(&csv)]);
    let (header, states) = read_csv(&csv);
    assert_eq!(header.len(), 12 + 6, "q, qd, qdd, tau_in, tau, qdd_fd");
    let flat: Vec<f64> = states.iter().flat_map(|r| r[..12].to_vec()).collect();
    let want_out = dir.join("want.csv");
    ok(&["batch", "planar3", "--input", s(&csv), "--compute", "tau,T", "--output", s(&want_out)]);
    let (_, want) = read_csv(&want_out);
    let batch_npy = |name: &str, bytes: Vec<u8>, compute: &str| {
        let input = dir.join(name);
        std::fs::write(&input, bytes).unwrap();
        let out = dir.join(format!("out-{name}"));
        ok(&["batch", "planar3", "--input", s(&input), "--compute", compute, "--output", s(&out)]);
        read_npy(&out)
    };
    for fortran in [false, true] {
        for (descr, bytes) in [("<f8", f64::to_le_bytes as fn(f64) -> [u8; 8]), (">f8", f64::to_be_bytes)] {
            let data = layout(&flat, 12, fortran, |v| bytes(v).to_vec());
            let (shape, got) = batch_npy(
                &format!("{descr}-{fortran}.npy").replace(['<', '>'], "_"),
                npy_bytes(descr, fortran, [37, 12], &data),
                "tau,T",
            );
            assert_eq!(shape, [37, 12 + 3 + 16], "{descr} fortran={fortran}");
            assert_eq!(got, want.concat(), "{descr} fortran={fortran}: the CSV's table");
        }
        // float32: the states as float32 rounds them, read exactly
        let data = layout(&flat, 12, fortran, |v| (v as f32).to_le_bytes().to_vec());
        let (_, got) = batch_npy(&format!("f4-{fortran}.npy"), npy_bytes("<f4", fortran, [37, 12], &data), "tau,T");
        let rounded: Vec<f64> = flat.iter().map(|&v| f64::from(v as f32)).collect();
        for (r, row) in got.chunks(31).enumerate() {
            assert_eq!(row[..12], rounded[r * 12..(r + 1) * 12], "float32 row {r}, fortran={fortran}");
        }
        // integers (q only): as the same numbers in a CSV
        let ints: Vec<i16> = (0..37 * 3).map(|k| (k % 7) as i16 - 3).collect();
        let data = layout(&ints, 3, fortran, |v| v.to_le_bytes().to_vec());
        let (_, got) = batch_npy(&format!("i2-{fortran}.npy"), npy_bytes("<i2", fortran, [37, 3], &data), "T");
        let int_csv = dir.join("ints.csv");
        let text: String = ints.chunks(3).map(|r| format!("{},{},{}\n", r[0], r[1], r[2])).collect::<String>();
        std::fs::write(&int_csv, format!("q1,q2,q3\n{text}")).unwrap();
        let int_out = dir.join("ints-out.csv");
        ok(&["batch", "planar3", "--input", s(&int_csv), "--compute", "T", "--output", s(&int_out)]);
        assert_eq!(got, read_csv(&int_out).1.concat(), "int16, fortran={fortran}");
    }
    // a 64-bit integer past 2^53 is not exactly a float64; booleans are no numbers
    let big =
        npy_bytes("<u8", false, [1, 3], &[0u64, 1 << 60, 2].iter().flat_map(|v| v.to_le_bytes()).collect::<Vec<_>>());
    let input = dir.join("big.npy");
    std::fs::write(&input, big).unwrap();
    let out = dir.join("bad.npy");
    user_error(
        &["batch", "planar3", "--input", s(&input), "--compute", "T", "--output", s(&out)],
        &["row 0: column 1 is 1152921504606846976", "2^53"],
    );
    std::fs::write(&input, npy_bytes("|b1", false, [1, 3], &[0, 1, 0])).unwrap();
    user_error(&["batch", "planar3", "--input", s(&input), "--compute", "T", "--output", s(&out)], &["|b1", "float32"]);
    assert!(!out.exists());
}

#[test]
fn a_csv_that_starts_with_a_byte_order_mark_reads_as_without() {
    let dir = fresh_dir("batch_bom");
    let plain = dir.join("plain.csv");
    let bom = dir.join("bom.csv");
    std::fs::write(&plain, "q1,q2,q3\n0.1,0.2,0.3\n-1,2,0.5\n").unwrap();
    std::fs::write(&bom, "\u{feff}q1,q2,q3\n0.1,0.2,0.3\n-1,2,0.5\n").unwrap();
    let (a, b) = (dir.join("a.csv"), dir.join("b.csv"));
    ok(&["batch", "planar3", "--input", s(&plain), "--compute", "T", "--output", s(&a)]);
    ok(&["batch", "planar3", "--input", s(&bom), "--compute", "T", "--output", s(&b)]);
    assert_eq!(std::fs::read_to_string(&a).unwrap(), std::fs::read_to_string(&b).unwrap());
}

#[test]
fn threads_sets_the_pool_and_leaves_the_table_as_it_was() {
    let dir = fresh_dir("batch_threads");
    let table = |k: &str| {
        let out = dir.join(format!("t{k}.csv"));
        ok(&[
            "sample",
            "panda",
            "--n",
            "5000",
            "--seed",
            "2",
            "--compute",
            "tau,M,qdd",
            "--output",
            s(&out),
            "--threads",
            k,
        ]);
        let again = dir.join(format!("b{k}.csv"));
        ok(&["batch", "panda", "--input", s(&out), "--compute", "tau,M,qdd", "--output", s(&again), "--threads", k]);
        assert_eq!(std::fs::read(&out).unwrap(), std::fs::read(&again).unwrap());
        std::fs::read(out).unwrap()
    };
    assert_eq!(table("1"), table("3"), "the same bytes on 1 and 3 threads");
    for bad in ["0", "-1", "x", "5000"] {
        let (code, _, err) = run(&[
            "sample",
            "panda",
            "--n",
            "5",
            "--compute",
            "tau",
            "--output",
            s(&dir.join("z.csv")),
            "--threads",
            bad,
        ]);
        assert_eq!(code, 2, "{bad}: {err}");
        // clap reads `-1` as a flag of its own
        assert!(err.contains(if bad == "-1" { "-1" } else { "--threads" }), "{err}");
    }
    // while a long run works: its pool has the threads asked for
    #[cfg(target_os = "linux")]
    {
        let out = dir.join("long.csv");
        let mut child = Command::new(BIN)
            .args(["sample", "panda", "--n", "10000000", "--compute", "tau", "--output", s(&out), "--threads", "3"])
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        let tasks = Path::new("/proc").join(child.id().to_string()).join("task");
        let named = || {
            std::fs::read_dir(&tasks)
                .map(|d| {
                    d.flatten()
                        .filter(|t| {
                            std::fs::read_to_string(t.path().join("comm")).is_ok_and(|c| c.starts_with("batch-"))
                        })
                        .count()
                })
                .unwrap_or(0)
        };
        let start = Instant::now();
        while named() < 3 && start.elapsed() < Duration::from_secs(30) {
            std::thread::sleep(Duration::from_millis(10));
        }
        let seen = named();
        let _ = child.kill();
        let _ = child.wait();
        assert_eq!(seen, 3, "threads named batch-0..2 in {tasks:?}");
    }
}

#[test]
fn corrupt_npy_headers_are_user_errors_not_crashes() {
    let dir = fresh_dir("batch_npy_corrupt");
    let out = dir.join("out.npy");
    let case = |name: &str, bytes: Vec<u8>, needles: &[&str]| {
        let input = dir.join(name);
        std::fs::write(&input, bytes).unwrap();
        user_error(&["batch", "planar3", "--input", s(&input), "--compute", "T", "--output", s(&out)], needles);
        assert!(!out.exists(), "{name}");
    };
    // shapes whose product overflows (and, in a release build, wrapped to 0 rows: exit 0, an empty table)
    case("huge.npy", npy_bytes("<f8", false, [1 << 40, 1 << 40], &[]), &["more values than its 0 bytes"]);
    let wraps = npy_bytes("<f8", false, [1 << 62, 24], &[0; 64]);
    case("wraps.npy", wraps, &["more values than its 64 bytes"]);
    // cut short: 10 rows declared, 2 present
    case("short.npy", npy_bytes("<f8", false, [10, 3], &[0; 48]), &["48 bytes of data", "needs 240"]);
    // a header longer than the file
    let mut long = npy_bytes("<f8", false, [1, 3], &[0; 24]);
    long[8] = 0xff;
    long[9] = 0xff;
    case("long_header.npy", long, &["header of 65535 bytes"]);
    assert_eq!(entries(&dir).iter().filter(|e| e.ends_with(".serialink-tmp")).count(), 0);
}

#[cfg(unix)]
#[test]
fn a_pipe_or_folder_as_input_is_refused_not_read_as_empty() {
    let dir = fresh_dir("batch_pipe");
    let out = dir.join("out.csv");
    // a named pipe: the counting pass would take its rows and the table would be empty
    let pipe = dir.join("states.csv");
    assert!(Command::new("mkfifo").arg(&pipe).status().unwrap().success());
    user_error(
        &["batch", "planar3", "--input", s(&pipe), "--compute", "T", "--output", s(&out)],
        &["not a regular file"],
    );
    let folder = dir.join("folder.csv");
    std::fs::create_dir(&folder).unwrap();
    user_error(&["batch", "planar3", "--input", s(&folder), "--compute", "T", "--output", s(&out)], &["is a folder"]);
    assert!(!out.exists());
}

#[test]
fn csv_text_made_in_parallel_keeps_row_order_and_names_the_lowest_bad_row() {
    let dir = fresh_dir("batch_csv_parallel");
    // 1000 rows: four formatting tasks of 256 rows; rows 700 and 900 overflow the torques
    let mut text = String::from("q1,q2,q3,qd1,qd2,qd3,qdd1,qdd2,qdd3\n");
    for k in 0..1000 {
        let qd = if k == 700 || k == 900 { "1e300" } else { "0.5" };
        text += &format!("{},{},0.3,{qd},{qd},0,0.1,0.2,0.3\n", k as f64 * 1e-3, -(k as f64) * 1e-3);
    }
    let input = dir.join("in.csv");
    std::fs::write(&input, &text).unwrap();
    let out = dir.join("out.csv");
    user_error(
        &["batch", "planar3", "--input", s(&input), "--compute", "tau", "--output", s(&out)],
        &["row 700: `tau`"],
    );
    assert!(!out.exists());
    // without the bad rows: the rows in order, each value read back exactly as .npy holds it
    std::fs::write(&input, text.replace("1e300", "0.5")).unwrap();
    let npy = dir.join("out.npy");
    ok(&["batch", "planar3", "--input", s(&input), "--compute", "tau,T", "--output", s(&out)]);
    ok(&["batch", "planar3", "--input", s(&input), "--compute", "tau,T", "--output", s(&npy)]);
    let (_, rows) = read_csv(&out);
    assert_eq!(rows.len(), 1000);
    assert_eq!(rows.concat(), read_npy(&npy).1);
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row[0], k as f64 * 1e-3, "row {k} in its place");
    }
    // a state column no result reads is copied to the output, so it must be finite too
    std::fs::write(&input, "q1,q2,q3,qd1,qd2,qd3\n0.1,0.2,0.3,nan,0,0\n").unwrap();
    let out = dir.join("nan.csv");
    user_error(&["batch", "planar3", "--input", s(&input), "--compute", "T", "--output", s(&out)], &["row 0", "qd"]);
    assert!(!out.exists());
}

#[test]
fn csv_line_endings_blank_lines_and_a_last_line_without_newline_read_alike() {
    let dir = fresh_dir("batch_line_endings");
    let plain = "q1,q2,q3\n0.1,0.2,0.3\n-1,2,0.5\n";
    let variants = ["q1,q2,q3\r\n0.1,0.2,0.3\r\n\r\n-1,2,0.5\r\n", "q1,q2,q3\n\n0.1, 0.2 ,0.3\n  \n-1,2,0.5", plain];
    let out = |name: &str, text: &str| {
        let input = dir.join(format!("{name}.csv"));
        std::fs::write(&input, text).unwrap();
        let out = dir.join(format!("{name}-out.csv"));
        ok(&["batch", "planar3", "--input", s(&input), "--compute", "T", "--output", s(&out)]);
        std::fs::read_to_string(out).unwrap()
    };
    let want = out("plain", plain);
    assert_eq!(want.lines().count(), 3);
    for (k, text) in variants.iter().enumerate() {
        assert_eq!(out(&format!("v{k}"), text), want, "variant {k}");
    }
}

#[test]
fn a_csv_line_longer_than_the_limit_is_refused_not_read_into_memory() {
    let dir = fresh_dir("batch_long_line");
    let out = dir.join("out.csv");
    let input = dir.join("in.csv");
    // 17 MiB of digits and no line break after the header: one "number" of 17 million digits
    let mut text = b"q1,q2,q3\n".to_vec();
    text.resize(text.len() + (17 << 20), b'1');
    std::fs::write(&input, &text).unwrap();
    user_error(
        &["batch", "planar3", "--input", s(&input), "--compute", "T", "--output", s(&out)],
        &["line 2", "16 MiB"],
    );
    // a header without a line break: the same limit on line 1
    std::fs::write(&input, &text[9..]).unwrap();
    user_error(
        &["batch", "planar3", "--input", s(&input), "--compute", "T", "--output", s(&out)],
        &["line 1", "16 MiB"],
    );
    // a long line within the limit reads as before: extra columns of a wide table
    let mut wide = String::from("q1,q2,q3");
    let mut row = String::from("0.1,0.2,0.3");
    for k in 0..200_000 {
        wide += &format!(",extra{k}");
        row += ",12345.678";
    }
    std::fs::write(&input, format!("{wide}\n{row}\n")).unwrap();
    ok(&["batch", "planar3", "--input", s(&input), "--compute", "T", "--output", s(&out)]);
    assert_eq!(read_csv(&out).1.len(), 1);
    // text that is not UTF-8 is named by its line
    std::fs::write(&input, b"q1,q2,q3\n0.1,0.2,0.3\n0.1,\xff,0.3\n").unwrap();
    user_error(
        &["batch", "planar3", "--input", s(&input), "--compute", "T", "--output", s(&out)],
        &["line 3", "UTF-8"],
    );
    assert_eq!(read_csv(&out).1.len(), 1, "the earlier run's table is untouched");
}

#[test]
fn every_sampled_npy_table_reads_back_as_the_states_it_holds() {
    // a .npy has no names: batch reads 4n columns or more as q, qd, qdd, tau_in first, so
    // sample writes all four blocks whatever it computes (it wrote q, qd, tau_in, qdd_fd
    // for qdd, and batch took tau_in for qdd; q and M made 4n columns for planar3)
    let dir = fresh_dir("batch_npy_blocks");
    for compute in ["qdd", "M", "T", "tau"] {
        let sampled = dir.join(format!("{compute}.npy"));
        ok(&["sample", "planar3", "--n", "40", "--seed", "5", "--compute", compute, "--output", s(&sampled)]);
        let (shape, flat) = read_npy(&sampled);
        let again = dir.join(format!("{compute}_again.npy"));
        ok(&["batch", "planar3", "--input", s(&sampled), "--compute", compute, "--output", s(&again)]);
        assert_eq!(read_npy(&again), (shape.clone(), flat.clone()), "{compute}: the same states, the same results");
        let csv = dir.join(format!("{compute}.csv"));
        ok(&["sample", "planar3", "--n", "40", "--seed", "5", "--compute", compute, "--output", s(&csv)]);
        let (header, rows) = read_csv(&csv);
        let want: Vec<String> = ["q", "qd", "qdd", "tau_in"].iter().flat_map(|p| names(p, 3)).collect();
        assert_eq!(header[..12], want[..], "{compute}");
        assert_eq!(rows.concat(), flat, "{compute}: the CSV holds the .npy's columns");
    }
}

#[test]
fn a_sample_that_cannot_fit_on_its_disk_is_refused_before_a_byte_is_written() {
    let dir = fresh_dir("batch_sample_room");
    let out = dir.join("deep/er/s.csv");
    for n in ["1000000000000000000", "18446744073709551615"] {
        let start = Instant::now();
        user_error(
            &["sample", "planar3", "--n", n, "--compute", "tau", "--output", s(&out)],
            &["takes at least", "free"],
        );
        assert!(start.elapsed() < Duration::from_secs(20), "refused at once");
        // nothing left behind: no file, no temporary file, not the folders made for it
        assert!(entries(&dir).is_empty(), "{:?}", entries(&dir));
    }
}

#[test]
fn rayon_num_threads_beyond_the_limit_is_refused_like_threads() {
    let dir = fresh_dir("batch_rayon_threads");
    let out = dir.join("s.csv");
    let args = ["sample", "planar3", "--n", "10", "--compute", "tau", "--output", s(&out)];
    let run_with = |v: &str| {
        let start = Instant::now();
        let o = Command::new(BIN).args(args).env("RAYON_NUM_THREADS", v).output().unwrap();
        (outcome(&args, &o), start.elapsed())
    };
    let ((code, stdout, err), took) = run_with("100000");
    assert_eq!(code, 2, "{err}");
    assert!(stdout.is_empty() && err.contains("RAYON_NUM_THREADS=100000") && err.contains("4096"), "{err}");
    assert!(took < Duration::from_secs(20), "refused before starting the threads: {took:?}");
    assert!(!out.exists());
    let ((code, _, err), _) = run_with("2");
    assert_eq!(code, 0, "{err}");
    assert_eq!(read_csv(&out).1.len(), 10);
}

#[test]
fn a_failed_run_removes_the_folders_it_made_for_its_output() {
    let dir = fresh_dir("batch_made_folders");
    let bad = dir.join("bad.csv");
    std::fs::write(&bad, "q1,q2,q3\n1,2,x\n").unwrap();
    let out = dir.join("new/sub/out.csv");
    user_error(&["batch", "planar3", "--input", s(&bad), "--compute", "T", "--output", s(&out)], &["line 2"]);
    assert_eq!(entries(&dir), ["bad.csv"]);
    // a folder that was there stays, and a successful run keeps what it made
    std::fs::create_dir(dir.join("kept")).unwrap();
    let out = dir.join("kept/a/out.csv");
    user_error(&["batch", "planar3", "--input", s(&bad), "--compute", "T", "--output", s(&out)], &["line 2"]);
    assert!(dir.join("kept").is_dir() && !dir.join("kept/a").exists());
    std::fs::write(&bad, "q1,q2,q3\n1,2,3\n").unwrap();
    ok(&["batch", "planar3", "--input", s(&bad), "--compute", "T", "--output", s(&out)]);
    assert_eq!(read_csv(&out).1.len(), 1);
}

#[test]
fn sample_and_batch_end_with_one_summary_line_on_stderr_and_nothing_on_stdout() {
    // both printed nothing on success (issue 28, item 29)
    let dir = fresh_dir("summary_line");
    let table = dir.join("t.csv");
    let (code, out, err) = run(&["sample", "planar3", "--n", "10", "--compute", "tau", "--output", s(&table)]);
    assert_eq!((code, out.as_str()), (0, ""), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    let want = format!("wrote 10 rows × 15 columns to `{}` in ", s(&table));
    assert!(err.starts_with(&want) && err.trim_end().ends_with(" s"), "{err}");
    let npy = dir.join("o.npy");
    let (code, out, err) = run(&["batch", "planar3", "--input", s(&table), "--compute", "T", "--output", s(&npy)]);
    assert_eq!((code, out.as_str()), (0, ""), "{err}");
    assert!(err.starts_with(&format!("wrote 10 rows × 28 columns to `{}` in ", s(&npy))), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    // the table on stdout (through a link to it), the summary on stderr only
    #[cfg(unix)]
    {
        let stdout = dir.join("stdout.csv");
        std::os::unix::fs::symlink("/dev/stdout", &stdout).unwrap();
        let (code, out, err) = run(&["sample", "planar3", "--n", "2", "--compute", "tau", "--output", s(&stdout)]);
        assert_eq!(code, 0, "{err}");
        assert!(out.starts_with("q1,q2,q3,") && out.lines().count() == 3, "{out}");
        assert!(err.starts_with("wrote 2 rows × 15 columns") && err.lines().count() == 1, "{err}");
    }
}
