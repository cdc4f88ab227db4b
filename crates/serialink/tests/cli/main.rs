//! The `serialink` binary, run as a user runs it, one module per area: every command's happy
//! path and `--json` against the reference data, user errors (exit code 2), output-path
//! safety, results that overflow, crashes and hangs, exit codes and messages, the
//! documentation's promises, PNG/GIF/SVG figures, URDF robots and `convert`, and a property
//! test over random argument vectors.

mod batch;
mod batch_input;
mod crashes;
mod demo_paths;
mod derivatives;
mod docs;
mod exit_codes;
mod figures;
mod fuzz;
mod happy_paths;
mod non_finite;
mod output_paths;
mod urdf;
mod user_errors;

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use serde_json::Value;

/// The binary under test.
const BIN: &str = env!("CARGO_BIN_EXE_serialink");

fn reference(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/reference").join(name)
}

/// A path in the shared scratch folder of these tests.
fn tmp(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("serialink-cli");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// A fresh, empty scratch folder of one test.
fn fresh_dir(name: &str) -> PathBuf {
    let dir = tmp(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// `path` as a `&str` argument.
fn s(path: &Path) -> &str {
    path.to_str().expect("test paths are UTF-8")
}

/// The exit code, stdout and stderr of a finished run; a run killed by a signal fails the test.
fn outcome(args: &[&str], out: &Output) -> (i32, String, String) {
    let code = out.status.code().unwrap_or_else(|| panic!("{} was killed by a signal: {:?}", shown(args), out.status));
    (code, String::from_utf8_lossy(&out.stdout).into_owned(), String::from_utf8_lossy(&out.stderr).into_owned())
}

/// Runs the binary in `dir` (the test's working folder when `None`); returns (exit code,
/// stdout, stderr).
fn run_in(dir: Option<&Path>, args: &[&str]) -> (i32, String, String) {
    let mut cmd = assert_cmd::Command::new(BIN);
    cmd.args(args);
    if let Some(d) = dir {
        cmd.current_dir(d);
    }
    outcome(args, &cmd.output().unwrap())
}

/// Runs the binary; returns (exit code, stdout, stderr).
fn run(args: &[&str]) -> (i32, String, String) {
    run_in(None, args)
}

/// `args` for a failure message, at most a few hundred characters.
fn shown(args: &[&str]) -> String {
    let full = format!("{args:?}");
    if full.chars().count() <= 300 { full } else { full.chars().take(300).collect::<String>() + " …]" }
}

/// Runs the binary, failing the test if it takes longer than `limit` (a hang). Both streams
/// are read while it runs, so a large output never blocks it.
fn run_within(limit: Duration, args: &[&str]) -> (i32, String, String) {
    let mut child = Command::new(BIN)
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let drain = |mut r: Box<dyn std::io::Read + Send>| {
        std::thread::spawn(move || {
            let mut buf = Vec::new();
            let _ = r.read_to_end(&mut buf);
            buf
        })
    };
    let out = drain(Box::new(child.stdout.take().unwrap()));
    let err = drain(Box::new(child.stderr.take().unwrap()));
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            panic!("{} still ran after {limit:?}", shown(args));
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let output = Output { status, stdout: out.join().unwrap(), stderr: err.join().unwrap() };
    outcome(args, &output)
}

fn ok(args: &[&str]) -> String {
    let (code, out, err) = run(args);
    assert_eq!(code, 0, "{args:?} failed: {err}");
    out
}

fn json(args: &[&str]) -> Value {
    serde_json::from_str(&ok(args)).unwrap()
}

/// A user error: exit code 2, nothing on stdout, an `error:` message on stderr that mentions
/// every `needle`, and no panic. Returns stderr.
fn user_error(args: &[&str], needles: &[&str]) -> String {
    user_error_in(None, args, needles)
}

/// [`user_error`] run in `dir`.
fn user_error_in(dir: Option<&Path>, args: &[&str], needles: &[&str]) -> String {
    let (code, out, err) = run_in(dir, args);
    assert_eq!(code, 2, "{args:?} should exit with 2; stderr: {err}");
    assert!(out.is_empty(), "{args:?}: nothing on stdout after a user error, got:\n{out}");
    assert!(!err.contains("panicked") && !err.contains("RUST_BACKTRACE"), "{err}");
    assert!(err.starts_with("error: ") || err.contains("\nerror: "), "{err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: stderr lacks `{n}`:\n{err}");
    }
    err
}

/// A run that did not succeed (exit code 1) with its result on stdout. Returns (stdout, stderr).
fn not_succeeded(args: &[&str]) -> (String, String) {
    let (code, out, err) = run(args);
    assert_eq!(code, 1, "{args:?} should exit with 1; stderr: {err}");
    assert!(!out.is_empty(), "{args:?}: the result is printed");
    assert!(!err.contains("panicked"), "{err}");
    (out, err)
}

/// Every number of a JSON document is finite and nothing is `null` (a NaN prints as `null`).
fn assert_finite_json(v: &Value, context: &str) {
    match v {
        Value::Null => panic!("{context}: null in the JSON output"),
        Value::Number(n) => assert!(n.as_f64().is_some_and(f64::is_finite), "{context}: {n} is not finite"),
        Value::Array(a) => a.iter().for_each(|x| assert_finite_json(x, context)),
        Value::Object(o) => o.values().for_each(|x| assert_finite_json(x, context)),
        Value::Bool(_) | Value::String(_) => {}
    }
}

fn vector(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

fn matrix(v: &Value) -> Vec<Vec<f64>> {
    v.as_array().unwrap().iter().map(vector).collect()
}

fn text(v: &[f64]) -> String {
    v.iter().map(|x| format!("{x:?}")).collect::<Vec<_>>().join(",")
}

/// max|a − b| / (1 + max|b|), the reference README's measure.
fn rel_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = 1.0 + b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / scale
}

/// The entries of a folder, sorted (to see that no temporary file was left behind).
fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> =
        std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    v.sort();
    v
}

/// A small robot file: two planar links of 1 m, 1 kg.
const TWO_LINK_TOML: &str = "name = \"two\"\n[[joints]]\na = 1.0\nmass = 1.0\ncom = [-0.5, 0.0, 0.0]\n\
                             inertia = [0.1, 0.1, 0.1]\n[[joints]]\na = 1.0\nmass = 1.0\n\
                             com = [-0.5, 0.0, 0.0]\ninertia = [0.1, 0.1, 0.1]\n";

/// The size of a PNG file, after checking its signature; the image must decode.
fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n"), "{} is no PNG", path.display());
    let mut reader = png::Decoder::new(std::io::Cursor::new(bytes)).read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    (info.width, info.height)
}

/// The number of frames of a GIF file, after checking its signature; every frame must decode.
fn gif_frames(path: &Path) -> usize {
    let bytes = std::fs::read(path).unwrap();
    assert!(bytes.starts_with(b"GIF89a"), "{} is no GIF", path.display());
    let mut d = gif::DecodeOptions::new().read_info(std::io::Cursor::new(bytes)).unwrap();
    let mut n = 0;
    while d.read_next_frame().unwrap().is_some() {
        n += 1;
    }
    n
}
