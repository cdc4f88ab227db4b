//! `cargo xtask bench` report generation from criterion output on disk, and the update of
//! `benches/RESULTS.md` (the criterion run itself is exercised by `cargo xtask bench --quick`,
//! not by the test suite).

use std::path::{Path, PathBuf};

use serde_json::{Value, json};
use xtask::bench::{
    BATCH_DOF_SVG, BATCH_STATES_SVG, BEGIN_MARKER, BenchPaths, CalibReading, END_MARKER, FORWARD_DYNAMICS_SVG,
    MASS_MATRIX_SVG, Machine, RESULTS_FILE, Report, ResultsUpdate, RunHeader, criterion_command, default_anchor_path,
    report_from, update_results,
};
use xtask::cli::BenchArgs;

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("xtask-bench-{name}-{}", std::process::id()));
    if dir.exists() {
        std::fs::remove_dir_all(&dir).unwrap();
    }
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The paths of a scratch run: criterion output in `criterion`, reports in `<root>/bench`, no
/// anchor, the results file `<root>/RESULTS.md`.
fn paths(root: &Path, criterion: PathBuf) -> BenchPaths {
    BenchPaths {
        criterion_dir: criterion,
        out_dir: root.join("bench"),
        anchor: None,
        results: root.join("RESULTS.md"),
        calib_source: root.join("cpu_calib.cpp"),
    }
}

/// What criterion 0.8 writes for one benchmark.
fn criterion_result(dir: &Path, group: &str, robot: &str, median: f64) {
    criterion_sweep_result(dir, group, robot, None, median);
}

/// What criterion 0.8 writes for one benchmark with a parameter (`BenchmarkId::new(robot, N)`):
/// `<group with / as _>/<robot>/<N>/new`.
fn criterion_sweep_result(dir: &Path, group: &str, robot: &str, states: Option<usize>, median: f64) {
    let full = states.map_or_else(|| format!("{group}/{robot}"), |n| format!("{group}/{robot}/{n}"));
    let mut new = dir.join(group.replace('/', "_")).join(robot);
    if let Some(n) = states {
        new = new.join(n.to_string());
    }
    let new = new.join("new");
    std::fs::create_dir_all(&new).unwrap();
    let estimate = |x: f64| {
        json!({"confidence_interval": {"confidence_level": 0.95, "lower_bound": x * 0.97, "upper_bound": x * 1.04},
               "point_estimate": x, "standard_error": x * 0.01})
    };
    let est = json!({"mean": estimate(median * 1.02), "median": estimate(median), "median_abs_dev": estimate(median * 0.05),
                     "slope": estimate(median), "std_dev": estimate(median * 0.1)});
    std::fs::write(new.join("estimates.json"), est.to_string()).unwrap();
    let id = json!({"group_id": group, "function_id": robot, "value_str": states.map(|n| n.to_string()),
                    "throughput": null, "full_id": full, "directory_name": full, "title": full});
    std::fs::write(new.join("benchmark.json"), id.to_string()).unwrap();
}

#[test]
fn report_files_from_criterion_output() {
    let root = scratch("report");
    let criterion = root.join("criterion");
    for (group, base) in [
        ("fk", 30.0),
        ("fk_jacobian", 45.0),
        ("mass_rnea_columns", 400.0),
        ("mass_crba", 60.0),
        ("fd_aba", 120.0),
        ("fd_crba", 150.0),
        ("k_fk", 200.0),
        ("k_jacobian", 400.0),
    ] {
        for (robot, n) in [("puma560", 6.0), ("planar3", 3.0), ("planar20", 20.0), ("planar100", 100.0)] {
            criterion_result(&criterion, group, robot, base * n);
        }
    }
    let paths = BenchPaths { anchor: default_anchor_path(&xtask::workspace_root()), ..paths(&root, criterion) };
    let Report { rows, written, .. } = report_from(&paths, None, None, true, None).unwrap();
    assert_eq!(rows.len(), 32);

    let json: Value = serde_json::from_str(&std::fs::read_to_string(&written.json).unwrap()).unwrap();
    let rows = json.as_array().unwrap();
    assert_eq!(rows.len(), 32);
    let fk = rows.iter().find(|r| r["group"] == "fk" && r["robot"] == "puma560").unwrap();
    assert_eq!(fk["dof"], 6);
    assert!((fk["ns_median"].as_f64().unwrap() - 180.0).abs() < 1e-9);
    assert!(fk["ns_low"].as_f64().unwrap() < 180.0 && fk["ns_high"].as_f64().unwrap() > 180.0);

    let md = std::fs::read_to_string(&written.markdown).unwrap();
    // Pinocchio O3-march-native fk on puma560: 206.7 ns; 180 / 206.7 = 0.87
    assert!(md.contains("| fk | puma560 | 6 | 180 ns |") && md.contains("| 207 ns | 0.87 |"), "{md}");
    assert!(md.contains("## The `k` crate as a peer"), "{md}");
    assert!(md.contains("| puma560 | 180 ns | 1.20 µs | 6.67 |"), "{md}");
    assert!(md.contains(&format!("({MASS_MATRIX_SVG})")) && md.contains(&format!("({FORWARD_DYNAMICS_SVG})")));
    assert_eq!(written.plots.len(), 2);
    for plot in &written.plots {
        let svg = std::fs::read_to_string(plot).unwrap();
        assert!(svg.starts_with("<svg") && svg.contains("<polyline"));
    }
    // mass matrix: serialink's two methods on planar3/20/100, and Pinocchio's two dashed
    let mass = std::fs::read_to_string(paths.out_dir.join(MASS_MATRIX_SVG)).unwrap();
    assert_eq!(mass.matches("<polyline").count(), 4);
    assert_eq!(mass.matches("stroke-dasharray").count(), 4, "two dashed lines and their legend entries");
}

#[test]
fn batch_sweeps_in_the_report_and_plots() {
    let root = scratch("batch");
    let criterion = root.join("criterion");
    for n in [1, 8, 64, 512, 4096, 32768] {
        for (group, ns) in [("batch_states/fk_t1", 30.0), ("batch_states/fk_t2", 16.0), ("batch_states/rnea_t1", 60.0)]
        {
            criterion_sweep_result(&criterion, group, "panda", Some(n), ns * (1.0 + 100.0 / n as f64));
        }
    }
    for n in [2, 4, 7, 10, 14, 20] {
        for (group, ns) in [("batch_dof/fk_scalar", 15.0), ("batch_dof/fk_t1", 4.0)] {
            criterion_sweep_result(&criterion, group, &format!("planar{n}"), Some(4096), ns * n as f64);
        }
    }
    criterion_result(&criterion, "batch/rnea_t1", "panda", 61.0);
    let paths = paths(&root, criterion);
    let Report { rows, written, .. } = report_from(&paths, None, None, false, None).unwrap();
    assert_eq!(rows.len(), 18 + 12 + 1);
    assert_eq!(written.plots, [paths.out_dir.join(BATCH_STATES_SVG), paths.out_dir.join(BATCH_DOF_SVG)]);

    let json: Value = serde_json::from_str(&std::fs::read_to_string(&written.json).unwrap()).unwrap();
    let at = |group: &str, robot: &str, n: u64| {
        json.as_array()
            .unwrap()
            .iter()
            .find(|r| r["group"] == group && r["robot"] == robot && r["states"] == n)
            .cloned()
    };
    let r = at("batch_states/rnea_t1", "panda", 512).unwrap();
    assert_eq!(r["dof"], 7);
    assert!((r["ns_median"].as_f64().unwrap() - 60.0 * (1.0 + 100.0 / 512.0)).abs() < 1e-9);
    assert_eq!(at("batch_dof/fk_t1", "planar14", 4096).unwrap()["dof"], 14);

    let md = std::fs::read_to_string(&written.markdown).unwrap();
    assert!(md.contains("## Batch kernels against the states per call N"), "{md}");
    assert!(md.contains("| robot | N | fk_t1 | fk_t2 | rnea_t1 |"), "{md}");
    assert!(md.contains("| panda | 4096 | 30.7 ns | 16.4 ns | 61.5 ns |"), "{md}");
    assert!(md.contains("| planar10 | 10 | 4096 | 150 ns | 40 ns | 3.75 |"), "{md}");
    assert!(md.contains("| batch/rnea_t1 | panda | 7 | 61 ns |"), "{md}");
    assert!(md.contains(&format!("({BATCH_STATES_SVG})")) && md.contains(&format!("({BATCH_DOF_SVG})")));
    let states = std::fs::read_to_string(paths.out_dir.join(BATCH_STATES_SVG)).unwrap();
    assert_eq!(states.matches("<polyline").count(), 3);
    assert_eq!(states.matches("<circle").count(), 18);
    let dof = std::fs::read_to_string(paths.out_dir.join(BATCH_DOF_SVG)).unwrap();
    assert_eq!(dof.matches("<polyline").count(), 2);
    assert!(dof.contains("fk, scalar loop") && dof.contains("fk, 1 thread"), "{dof}");
}

#[test]
fn no_results_is_an_error() {
    let root = scratch("none");
    let paths = paths(&root, root.join("criterion"));
    let err = report_from(&paths, None, Some("fk"), false, None).unwrap_err();
    assert!(err.to_string().contains("no criterion results"), "{err}");
}

#[test]
fn a_full_run_on_the_committed_results_file_keeps_everything_outside_the_markers() {
    let root = scratch("results");
    let criterion = root.join("criterion");
    criterion_result(&criterion, "fk", "puma560", 180.0);
    criterion_result(&criterion, "batch/fk_t1", "panda", 16.0);
    criterion_result(&criterion, "batch/fk_t2", "panda", 9.0);
    let committed = std::fs::read_to_string(xtask::workspace_root().join(RESULTS_FILE)).unwrap();
    let paths = BenchPaths { anchor: default_anchor_path(&xtask::workspace_root()), ..paths(&root, criterion) };
    std::fs::write(&paths.results, &committed).unwrap();
    let header = RunHeader {
        date: "2027-01-04 10:22 UTC".into(),
        machine: Machine { cpu: "AMD EPYC".into(), logical_cpus: 2, lanes: 4 },
        command: "cargo xtask bench".into(),
        criterion_command: Some(criterion_command(false, None)),
        before: CalibReading::NotMeasured("no g++".into()),
        after: CalibReading::NotMeasured("no g++".into()),
    };
    let report = report_from(&paths, None, None, false, Some(&header)).unwrap();
    let md = std::fs::read_to_string(&report.written.markdown).unwrap();
    assert!(md.contains("| calibration (`cpu_calib`) | not measured: no g++ |"), "{md}");

    let quick = BenchArgs { quick: true, ..BenchArgs::default() };
    let update = update_results(&paths.results, &quick, &header, &report.rows, report.anchor.as_ref()).unwrap();
    assert!(matches!(update, ResultsUpdate::Skipped(_)));
    assert_eq!(std::fs::read_to_string(&paths.results).unwrap(), committed);

    let full = BenchArgs::default();
    update_results(&paths.results, &full, &header, &report.rows, report.anchor.as_ref()).unwrap();
    let text = std::fs::read_to_string(&paths.results).unwrap();
    let outside = |t: &str| {
        let (head, rest) = t.split_once(BEGIN_MARKER).unwrap();
        let (_, tail) = rest.split_once(END_MARKER).unwrap();
        (head.to_string(), tail.to_string())
    };
    assert_eq!(outside(&text), outside(&committed));
    assert!(text.contains("| `fk` | 180 ns (0.87×) |"), "{text}");
    assert!(text.contains("| `fk` | panda | 16 ns | 9 ns | 1.78× |"), "{text}");
    assert!(text.contains("## Change records"), "{text}");
}
