//! Output paths that would destroy data (issue 11, item 2): an output on the robot file read,
//! two outputs on one path, symbolic links, the demo's folder, and atomic writes.

use super::*;

#[test]
fn an_output_on_the_robot_file_read_is_refused() {
    let dir = fresh_dir("out_is_input");
    let arm = dir.join("arm.toml");
    std::fs::write(&arm, TWO_LINK_TOML).unwrap();
    let mine = dir.join("mine.json");
    std::fs::write(&mine, serde_json::to_string(&serde_json::json!({"joints": [{"a": 1.0, "mass": 1.0}]})).unwrap())
        .unwrap();
    let (a, m) = (s(&arm), s(&mine));
    for args in [
        vec!["ik", a, "--position", "1,0.2,0", "--trajectory", a],
        vec!["ik", a, "--position", "1,0.2,0", "--plot", a],
        vec!["simulate", m, "--duration", "0.1", "--dt", "0.01", "--csv", m],
        vec!["simulate", m, "--duration", "0.1", "--dt", "0.01", "--plot", m],
    ] {
        user_error(&args, &["would overwrite the robot file"]);
    }
    // the same file spelt another way, from the robot's folder
    user_error_in(
        Some(&dir),
        &["ik", "arm.toml", "--planar", "1,1,0", "--trajectory", "sub/../arm.toml"],
        &["--trajectory sub/../arm.toml", "robot file"],
    );
    user_error_in(Some(&dir), &["ik", "./arm.toml", "--planar", "1,1,0", "--plot", "arm.toml"], &["robot file"]);
    assert_eq!(std::fs::read_to_string(&arm).unwrap(), TWO_LINK_TOML, "the robot file is untouched");
    assert!(std::fs::read_to_string(&mine).unwrap().contains("\"joints\""));
    assert_eq!(entries(&dir), ["arm.toml", "mine.json"], "nothing else written");
}

#[test]
fn two_outputs_on_one_path_are_refused() {
    let dir = fresh_dir("same_output");
    let same = dir.join("same.out");
    user_error(
        &["simulate", "pendulum1", "--duration", "0.1", "--dt", "0.01", "--csv", s(&same), "--plot", s(&same)],
        &["`--csv` and `--plot` both write"],
    );
    // the second spelling of a file that does not exist yet: its folder is resolved
    user_error_in(
        Some(&dir),
        &["ik", "planar3", "--planar", "2,2,0", "--trajectory", "t.csv", "--plot", "./sub/../t.csv"],
        &["`--trajectory` and `--plot` both write"],
    );
    #[cfg(unix)]
    {
        // through a linked folder
        std::fs::create_dir(dir.join("real")).unwrap();
        std::os::unix::fs::symlink(dir.join("real"), dir.join("alias")).unwrap();
        user_error_in(
            Some(&dir),
            &["ik", "planar3", "--planar", "2,2,0", "--trajectory", "real/x.out", "--plot", "alias/x.out"],
            &["both write"],
        );
    }
    let left: Vec<String> = entries(&dir).into_iter().filter(|e| e != "real" && e != "alias").collect();
    assert!(left.is_empty(), "nothing written: {left:?}");
}

#[cfg(unix)]
#[test]
fn outputs_never_write_through_a_symbolic_link() {
    let dir = fresh_dir("symlink_output");
    let victim = dir.join("victim.txt");
    std::fs::write(&victim, "the user's data").unwrap();
    let link = dir.join("out.csv");
    std::os::unix::fs::symlink(&victim, &link).unwrap();
    user_error(&["simulate", "pendulum1", "--duration", "0.1", "--dt", "0.01", "--csv", s(&link)], &["symbolic link"]);
    let dangling = dir.join("dangling.svg");
    std::os::unix::fs::symlink(dir.join("nowhere"), &dangling).unwrap();
    user_error(&["ik", "planar3", "--planar", "2,2,0", "--plot", s(&dangling)], &["symbolic link"]);
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "the user's data");
    assert!(!dir.join("nowhere").exists());
    // devices are written in place
    ok(&["simulate", "pendulum1", "--duration", "0.1", "--dt", "0.01", "--csv", "/dev/null", "--plot", "/dev/stdout"]);
    user_error(&["ik", "planar3", "--planar", "2,2,0", "--plot", s(&dir)], &["is a folder"]);
}

#[test]
fn files_are_replaced_atomically_and_a_failed_run_keeps_the_old_one() {
    let dir = fresh_dir("atomic");
    let csv = dir.join("p.csv");
    let svg = dir.join("p.svg");
    let sim = |extra: &[&str]| {
        let mut a =
            vec!["simulate", "pendulum1", "--duration", "0.2", "--dt", "0.01", "--csv", s(&csv), "--plot", s(&svg)];
        a.extend_from_slice(extra);
        run(&a)
    };
    assert_eq!(sim(&[]).0, 0);
    let good = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(good.lines().count(), 22, "header and 21 samples, streamed");
    let figure = std::fs::read_to_string(&svg).unwrap();
    // a run whose inputs overflow ends before anything replaces the good files
    let (code, _, err) = sim(&["--torque", "constant=1e160"]);
    assert_eq!(code, 2, "{err}");
    assert_eq!(std::fs::read_to_string(&csv).unwrap(), good);
    assert_eq!(std::fs::read_to_string(&svg).unwrap(), figure);
    assert_eq!(entries(&dir), ["p.csv", "p.svg"], "no temporary file left behind");
    // a new run replaces both
    assert_eq!(sim(&["--torque", "constant=1"]).0, 0);
    assert_ne!(std::fs::read_to_string(&csv).unwrap(), good);
    assert_eq!(entries(&dir), ["p.csv", "p.svg"]);
}

#[test]
fn demo_writes_only_into_a_new_empty_or_earlier_demo_folder() {
    let root = fresh_dir("demo_folders");
    let user = root.join("user");
    std::fs::create_dir(&user).unwrap();
    std::fs::write(user.join("thesis.tex"), "years of work").unwrap();
    std::fs::write(user.join("report.md"), "my own report").unwrap();
    user_error(&["demo", "--quick", "--out", s(&user)], &["is not empty", "--force"]);
    assert_eq!(std::fs::read_to_string(user.join("report.md")).unwrap(), "my own report");
    assert_eq!(entries(&user), ["report.md", "thesis.tex"]);
    // a file is no folder
    user_error(&["demo", "--quick", "--out", s(&user.join("thesis.tex"))], &["not a folder"]);
    #[cfg(unix)]
    {
        // with --force, a folder holding a link is still refused: nothing is written through it
        let victim = root.join("victim.txt");
        std::fs::write(&victim, "keep").unwrap();
        let linked = root.join("linked");
        std::fs::create_dir(&linked).unwrap();
        std::os::unix::fs::symlink(&victim, linked.join("ik_R.svg")).unwrap();
        user_error(&["demo", "--quick", "--force", "--out", s(&linked)], &["symbolic link"]);
        assert_eq!(std::fs::read_to_string(&victim).unwrap(), "keep");
    }
    // --force writes beside the user's files and replaces only the demo's own
    ok(&["demo", "--quick", "--force", "--out", s(&user)]);
    assert_eq!(std::fs::read_to_string(user.join("thesis.tex")).unwrap(), "years of work");
    let report = std::fs::read_to_string(user.join("report.md")).unwrap();
    assert!(report.starts_with("# serialink demo"), "{}", &report[..40]);
    assert!(user.join("ik_R.svg").exists() && user.join("pendulum1.csv").exists());
    assert!(entries(&user).iter().all(|e| !e.contains("serialink-tmp")), "{:?}", entries(&user));
}

/// The name of the first file in `dir` that ends in `.serialink-tmp` and holds at least
/// `bytes` bytes.
fn temporary_of_size(dir: &Path, bytes: u64) -> Option<String> {
    std::fs::read_dir(dir).ok()?.flatten().find_map(|e| {
        let name = e.file_name().to_string_lossy().into_owned();
        let len = e.metadata().ok()?.len();
        (name.ends_with(".serialink-tmp") && len >= bytes).then_some(name)
    })
}

/// What each thread of process `pid` is doing, for a run that does not end: its name, state
/// (R running, S sleeping, D in uninterruptible I/O) and the kernel function it waits in
/// (Linux; empty elsewhere).
#[cfg(unix)]
fn thread_states(pid: u32) -> String {
    let Ok(tasks) = std::fs::read_dir(format!("/proc/{pid}/task")) else { return String::new() };
    let read = |p: std::path::PathBuf| std::fs::read_to_string(p).unwrap_or_default();
    let states: Vec<String> = tasks
        .flatten()
        .map(|t| {
            let stat = read(t.path().join("stat"));
            // `pid (name) state …`: the state follows the name's closing parenthesis
            let state = stat.rsplit_once(") ").map_or("?", |(_, rest)| &rest[..1.min(rest.len())]);
            format!("{} {state} {}", read(t.path().join("comm")).trim(), read(t.path().join("wchan")).trim())
        })
        .collect();
    states.join("; ")
}

/// Runs `serialink args…` (under `nohup`, which ignores SIGHUP, where `nohup`) until its
/// temporary output in `dir` holds a megabyte, sends `signals` one after another (20 ms
/// apart), and returns its exit status and stderr (killed after 120 s: a process ends only
/// once each of its threads leaves the kernel, and a writer the kernel holds back while the
/// machine's dirty pages are written out, as after a build that wrote gigabytes, can wait
/// there for seconds).
#[cfg(unix)]
fn run_and_signal(dir: &Path, nohup: bool, args: &[&str], signals: &[&str]) -> (std::process::ExitStatus, String) {
    let mut command = Command::new(if nohup { "nohup" } else { BIN });
    if nohup {
        command.arg(BIN);
    }
    let mut child =
        command.args(args).stdin(Stdio::null()).stdout(Stdio::null()).stderr(Stdio::piped()).spawn().unwrap();
    let start = Instant::now();
    while temporary_of_size(dir, 1 << 20).is_none() {
        assert!(start.elapsed() < Duration::from_secs(60), "{signals:?}: no growing temporary file in {dir:?}");
        assert!(child.try_wait().unwrap().is_none(), "{signals:?}: the run ended before it was signalled");
        std::thread::sleep(Duration::from_millis(10));
    }
    for signal in signals {
        let sent = Command::new("kill").args([format!("-{signal}"), child.id().to_string()]).status().unwrap();
        assert!(sent.success());
        std::thread::sleep(Duration::from_millis(20));
    }
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if start.elapsed() > Duration::from_secs(120) {
            let threads = thread_states(child.id());
            let _ = child.kill();
            panic!("{signals:?}: still running 120 s after the signals; its threads (state, wait channel): {threads}");
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let mut err = String::new();
    std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut err).unwrap();
    (status, err)
}

#[cfg(target_os = "linux")]
#[test]
fn under_nohup_a_hangup_is_ignored_and_a_termination_still_removes_the_unfinished_output() {
    // ctrlc installs all three handlers or none, and refuses where nohup made SIGHUP ignored:
    // before, SIGTERM then killed the run and left its temporary file
    let dir = fresh_dir("nohup_term");
    let out = dir.join("big.csv");
    let args = ["sample", "puma560", "--n", "10000000", "--seed", "1", "--compute", "tau", "--output", s(&out)];
    let (status, err) = run_and_signal(&dir, true, &args, &["HUP", "TERM"]);
    assert_eq!(status.code(), Some(1), "{status:?}, stderr: {err}");
    assert!(err.contains("interrupted") && err.contains("1 unfinished output file removed"), "{err}");
    assert!(entries(&dir).is_empty(), "{:?}", entries(&dir));
}

#[cfg(unix)]
#[test]
fn an_interrupted_run_removes_its_unfinished_output_and_keeps_the_old_one() {
    // INT on a new output, TERM and HUP on one that replaces a file
    for (signal, earlier) in [("INT", None), ("TERM", Some("keep me")), ("HUP", Some("keep me too"))] {
        let dir = fresh_dir(&format!("interrupt_{signal}"));
        let out = dir.join("big.csv");
        if let Some(text) = earlier {
            std::fs::write(&out, text).unwrap();
        }
        // 10^7 states: seconds of output (gigabytes), stopped after the first megabyte
        let args = ["sample", "puma560", "--n", "10000000", "--seed", "1", "--compute", "tau,M", "--output", s(&out)];
        let (status, err) = run_and_signal(&dir, false, &args, &[signal]);
        assert_eq!(status.code(), Some(1), "{signal}: {status:?}, stderr: {err}");
        assert!(err.contains("interrupted") && err.contains("1 unfinished output file removed"), "{signal}: {err}");
        match earlier {
            None => assert!(entries(&dir).is_empty(), "{signal}: {:?}", entries(&dir)),
            Some(text) => {
                assert_eq!(entries(&dir), ["big.csv"], "{signal}: the temporary file is gone");
                assert_eq!(std::fs::read_to_string(&out).unwrap(), text, "{signal}: the file it replaces is untouched");
            }
        }
    }
}

#[cfg(unix)]
#[test]
fn a_trailing_slash_gets_past_neither_the_link_nor_the_force_check() {
    // `l.toml/` resolved through the dangling link `l.toml` and `Path` dropped the slash:
    // the output then replaced the link (issue 28, item 7)
    let dir = fresh_dir("trailing_slash");
    let input = dir.join("in.csv");
    std::fs::write(&input, "q1,q2,q3\n0.1,0.2,0.3\n").unwrap();
    let kept = dir.join("kept.toml");
    std::fs::write(&kept, "the user's file").unwrap();
    let names = ["l.toml", "l2.csv", "l.png", "l.svg", "t.csv", "l3.csv", "l4.npy"];
    for name in names {
        std::os::unix::fs::symlink(dir.join("nowhere"), dir.join(name)).unwrap();
    }
    for suffix in ["/", "/.", "//"] {
        let p = |name: &str| format!("{}{suffix}", s(&dir.join(name)));
        let sim = ["simulate", "pendulum1", "--duration", "0.1", "--dt", "0.01"];
        let cases: Vec<Vec<String>> = vec![
            vec!["convert".into(), "puma560".into(), p("l.toml")],
            vec!["convert".into(), "puma560".into(), p("kept.toml")],
            sim.iter().map(|a| a.to_string()).chain(["--csv".into(), p("l2.csv")]).collect(),
            sim.iter().map(|a| a.to_string()).chain(["--plot".into(), p("l.png")]).collect(),
            vec!["ik".into(), "planar3".into(), "--planar".into(), "2,2,0".into(), "--plot".into(), p("l.svg")],
            vec!["ik".into(), "planar3".into(), "--planar".into(), "2,2,0".into(), "--trajectory".into(), p("t.csv")],
            ["sample", "planar3", "--n", "5", "--compute", "tau", "--output"]
                .iter()
                .map(|a| a.to_string())
                .chain([p("l3.csv")])
                .collect(),
            ["batch", "planar3", "--input", s(&input), "--compute", "T", "--output"]
                .iter()
                .map(|a| a.to_string())
                .chain([p("l4.npy")])
                .collect(),
        ];
        for args in &cases {
            let args: Vec<&str> = args.iter().map(String::as_str).collect();
            user_error(&args, &["names a folder"]);
        }
    }
    for name in names {
        let m = std::fs::symlink_metadata(dir.join(name)).unwrap();
        assert!(m.file_type().is_symlink(), "{name} is still the link");
    }
    assert_eq!(std::fs::read_to_string(&kept).unwrap(), "the user's file");
    assert!(!dir.join("nowhere").exists());
    let mut want: Vec<String> =
        names.iter().map(|n| n.to_string()).chain(["in.csv".into(), "kept.toml".into()]).collect();
    want.sort();
    assert_eq!(entries(&dir), want, "nothing else written");
}

#[test]
fn an_output_inside_a_file_says_so_in_a_sentence() {
    // was "output `f/o.toml` Not a directory (os error 20)" (issue 28, item 19)
    let dir = fresh_dir("inside_a_file");
    std::fs::write(dir.join("f"), "a file").unwrap();
    for args in [
        vec!["convert", "puma560", "f/o.toml"],
        vec!["convert", "puma560", "f/sub/o.toml"],
        vec!["ik", "planar3", "--planar", "2,2,0", "--trajectory", "f/t.csv"],
        vec!["sample", "planar3", "--n", "5", "--compute", "tau", "--output", "f/o.csv"],
    ] {
        let err = user_error_in(Some(&dir), &args, &["is inside `f`, which is a file, not a folder"]);
        assert!(!err.contains("os error") && err.lines().count() == 1, "{err}");
    }
    assert_eq!(entries(&dir), ["f"]);
}

#[cfg(target_os = "linux")]
#[test]
fn a_sample_into_a_virtual_file_system_or_a_device_is_not_judged_by_its_free_space() {
    // /proc has no blocks: "0 bytes free" before (issue 28, item 19)
    if std::path::Path::new("/proc/self").exists() {
        let err = user_error(
            &["sample", "planar3", "--n", "5", "--compute", "tau", "--output", "/proc/serialink-test.csv"],
            &["/proc", "virtual"],
        );
        assert!(!err.contains("0 bytes free"), "{err}");
    }
    // a link to /dev/null is written in place, with its summary line
    let dir = fresh_dir("sample_to_null");
    let null = dir.join("null.csv");
    std::os::unix::fs::symlink("/dev/null", &null).unwrap();
    let (code, out, err) = run(&["sample", "planar3", "--n", "50", "--compute", "tau", "--output", s(&null)]);
    assert_eq!((code, out.as_str()), (0, ""), "{err}");
    assert!(std::fs::symlink_metadata(&null).unwrap().file_type().is_symlink());
}
