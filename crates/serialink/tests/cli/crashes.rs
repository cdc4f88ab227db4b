//! Crashes and hangs (issue 11, item 4): runs that allocated the whole trajectory up front,
//! step counts that never end, large robots, and diagnostics to a closed or full stderr.

use std::io::{BufRead, BufReader};

use super::*;

/// Resident memory of a process in kB (Linux), `None` where `/proc` does not tell.
fn resident_kb(pid: u32) -> Option<u64> {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    let line = status.lines().find(|l| l.starts_with("VmRSS:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

#[test]
fn a_billion_steps_run_in_constant_memory() {
    // used to abort at once allocating 72 GB for every step, even with --record-every 1000000
    let dir = fresh_dir("long_run");
    let csv = dir.join("long.csv");
    for extra in [vec!["--record-every", "1000000"], vec!["--csv", s(&csv)]] {
        let mut args = vec!["simulate", "pendulum1", "--duration", "100000", "--dt", "0.0001"];
        args.extend(extra);
        let mut child = Command::new(BIN).args(&args).stdout(Stdio::null()).stderr(Stdio::null()).spawn().unwrap();
        std::thread::sleep(Duration::from_millis(1500));
        let running = child.try_wait().unwrap().is_none();
        let rss = resident_kb(child.id());
        let _ = child.kill();
        let _ = child.wait();
        assert!(running, "{args:?} ended within 1.5 s instead of simulating");
        if let Some(kb) = rss {
            assert!(kb < 200_000, "{args:?}: {kb} kB resident after 1.5 s");
        }
    }
    // the interrupted run left its temporary file at most, never a half-written long.csv
    assert!(!csv.exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn step_counts_that_never_end_or_never_start_are_refused_at_once() {
    let limit = Duration::from_secs(20);
    for (duration, dt, needle) in
        [("1", "1e-320", "2^53"), ("1e300", "1e-300", "2^53"), ("1e20", "1", "2^53"), ("1e-300", "0.1", "no step")]
    {
        let args = ["simulate", "pendulum1", "--duration", duration, "--dt", dt];
        let (code, out, err) = run_within(limit, &args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(out.is_empty() && err.contains(needle), "{args:?}: {err}");
    }
}

#[test]
fn vector_lengths_are_checked_before_large_workspaces_are_built() {
    let limit = Duration::from_secs(20);
    let (code, _, err) =
        run_within(limit, &["dynamics", "planar10000", "--q", "0,0,0", "--qd", "0,0,0", "--qdd", "0,0,0"]);
    assert_eq!(code, 2);
    assert!(err.contains("`--q` has 3 values") && err.contains("10000 joints"), "{err}");
    // a robot whose n×n matrices would not fit is refused by name and size, not by an abort
    let zeros = vec!["0"; 2500].join(",");
    let (code, _, err) = run_within(limit, &["dynamics", "planar2500", "--q", &zeros, "--qd", &zeros, "--qdd", &zeros]);
    assert_eq!(code, 2);
    assert!(err.contains("2500 joints") && err.contains("at most 2000"), "{err}");
    let (code, _, err) = run_within(limit, &["simulate", "planar5000", "--duration", "1", "--dt", "0.1"]);
    assert_eq!(code, 2);
    assert!(err.contains("at most 2000"), "{err}");
    // O(n) commands take the largest built-in
    let (code, _, err) = run_within(limit, &["fk", "planar10000", "--q", &vec!["0"; 10000].join(","), "--json"]);
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = run_within(limit, &["info", "planar18446744073709551615"]);
    assert_eq!(code, 2, "{err}");
}

#[cfg(unix)]
#[test]
fn a_full_stderr_never_aborts() {
    for args in [&["fk", "planar3", "--q", "0"][..], &["nosuchcommand"], &["ik", "planar3", "--planar", "9,0,0"]] {
        let full = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
        let out = Command::new(BIN).args(args).stdout(Stdio::null()).stderr(full).output().unwrap();
        let code = out.status.code();
        assert!(matches!(code, Some(1 | 2)), "{args:?}: {:?}", out.status);
    }
}

#[test]
fn a_closed_stderr_does_not_stop_the_demo() {
    // `demo --out d 2>&1 >/dev/null | head -1`: the reader goes away after one line
    let dir = fresh_dir("demo_closed_stderr");
    let out = dir.join("d");
    let mut child = Command::new(BIN)
        .args(["demo", "--quick", "--out", s(&out)])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = String::new();
    BufReader::new(child.stderr.take().unwrap()).read_line(&mut first).unwrap();
    // the reader is dropped here: the demo's later progress lines meet a broken pipe
    let status = child.wait().unwrap();
    assert!(first.starts_with("demo: "), "{first}");
    assert_eq!(status.code(), Some(0), "{status:?}");
    assert!(out.join("report.md").exists(), "report.md written");
}
