//! `target/bench/report.json`, `report.md` and the SVG plots.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use super::anchors::{ANCHOR_BUILD, Anchor, pinocchio_algo};
use super::criterion::BenchRow;
use super::svg::{Series, format_ns, loglog_svg};
use crate::XtaskError;

/// The plot of mass-matrix time against N.
pub const MASS_MATRIX_SVG: &str = "mass_matrix.svg";
/// The plot of forward-dynamics time against N.
pub const FORWARD_DYNAMICS_SVG: &str = "forward_dynamics.svg";
/// The plot of the batch kernels' time per configuration against the states per call N.
pub const BATCH_STATES_SVG: &str = "batch_states.svg";
/// The plot of the batch kernels' time per configuration against the joint count n.
pub const BATCH_DOF_SVG: &str = "batch_dof.svg";
/// Every plot, in the report's order, with its section title.
pub const PLOTS: &[(&str, &str)] = &[
    (MASS_MATRIX_SVG, "Mass matrix against N"),
    (FORWARD_DYNAMICS_SVG, "Forward dynamics against N"),
    (BATCH_STATES_SVG, "Batch kernels: time per configuration against N"),
    (BATCH_DOF_SVG, "Batch kernels: time per configuration against n"),
];

/// Group prefix of the sweep over the states per call N (ids `batch_states/<algo>_<t1|t2>/<robot>/<N>`).
pub const BATCH_STATES: &str = "batch_states/";
/// Group prefix of the sweep over the joint count n (ids `batch_dof/<algo>_<scalar|t1>/planar<n>/<N>`).
pub const BATCH_DOF: &str = "batch_dof/";

/// Line colours of the batch plots, one per series in order.
const PALETTE: &[&str] =
    &["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"];

/// What was written.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Written {
    /// `report.json`.
    pub json: PathBuf,
    /// `report.md`.
    pub markdown: PathBuf,
    /// The SVG plots that had data.
    pub plots: Vec<PathBuf>,
}

/// `report.json`: one object per benchmark, `{"group", "robot", "dof", "ns_median", "ns_low", "ns_high"}`.
#[must_use]
pub fn to_json(rows: &[BenchRow]) -> String {
    serde_json::to_string_pretty(rows).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
}

fn find<'a>(rows: &'a [BenchRow], group: &str, robot: &str) -> Option<&'a BenchRow> {
    rows.iter().find(|r| r.group == group && r.robot == robot)
}

/// N of a `planar<N>` chain: the robots whose times are plotted against N.
fn planar_n(robot: &str) -> Option<usize> {
    robot.strip_prefix("planar")?.parse().ok()
}

fn ours(rows: &[BenchRow], group: &str, label: &str, color: &'static str) -> Series {
    let points = rows
        .iter()
        .filter(|r| r.group == group)
        .filter_map(|r| Some((planar_n(&r.robot)? as f64, r.ns_median)))
        .collect();
    Series { label: label.to_string(), points, color, dashed: false }
}

fn theirs(anchor: Option<&Anchor>, algo: &str, label: &str, color: &'static str) -> Series {
    let points = anchor
        .map(|a| {
            a.ns.iter()
                .filter(|((al, _), _)| al == algo)
                .filter_map(|((_, r), ns)| Some((planar_n(r)? as f64, *ns)))
                .collect()
        })
        .unwrap_or_default();
    Series { label: label.to_string(), points, color, dashed: true }
}

/// Whether a row belongs to one of the batch sweeps (reported in their own section).
fn is_sweep(r: &BenchRow) -> bool {
    r.group.starts_with(BATCH_STATES) || r.group.starts_with(BATCH_DOF)
}

/// The distinct values of `key` over `rows`, in the rows' order.
fn distinct<T: PartialEq>(rows: &[&BenchRow], key: impl Fn(&BenchRow) -> T) -> Vec<T> {
    rows.iter().fold(Vec::new(), |mut v, r| {
        let k = key(r);
        if !v.contains(&k) {
            v.push(k);
        }
        v
    })
}

/// `algo_mode` → "algo, 1 thread" / "algo, 2 threads" / "algo, scalar loop".
fn mode_label(kernel: &str) -> String {
    let (algo, mode) = kernel.rsplit_once('_').unwrap_or((kernel, ""));
    match mode.strip_prefix('t').and_then(|k| k.parse::<usize>().ok()) {
        Some(1) => format!("{algo}, 1 thread"),
        Some(k) => format!("{algo}, {k} threads"),
        None if mode == "scalar" => format!("{algo}, scalar loop"),
        None => kernel.to_string(),
    }
}

/// Time per configuration against the states per call N (log-log), one line per kernel and
/// robot of the `batch_states` sweep; `None` without such rows.
fn batch_states_plot(rows: &[BenchRow]) -> Option<String> {
    let sweep: Vec<&BenchRow> =
        rows.iter().filter(|r| r.group.starts_with(BATCH_STATES) && r.states.is_some()).collect();
    let lines = distinct(&sweep, |r| (r.group.clone(), r.robot.clone()));
    let series: Vec<Series> = lines
        .iter()
        .enumerate()
        .map(|(k, (group, robot))| Series {
            label: format!("{} ({robot})", mode_label(&group[BATCH_STATES.len()..])),
            points: sweep
                .iter()
                .filter(|r| &r.group == group && &r.robot == robot)
                .filter_map(|r| Some((r.states? as f64, r.ns_median)))
                .collect(),
            color: PALETTE[k % PALETTE.len()],
            dashed: false,
        })
        .collect();
    loglog_svg(
        "Batch kernels: time per configuration against the states per call",
        "states per call N",
        "time per configuration",
        &series,
    )
}

/// Time per configuration against the joint count n (log-log), one line per kernel of the
/// `batch_dof` sweep (the scalar loop dashed); `None` without such rows.
fn batch_dof_plot(rows: &[BenchRow]) -> Option<String> {
    let sweep: Vec<&BenchRow> = rows.iter().filter(|r| r.group.starts_with(BATCH_DOF) && r.dof.is_some()).collect();
    let groups = distinct(&sweep, |r| r.group.clone());
    let states = distinct(&sweep, |r| r.states);
    let title = match states.as_slice() {
        [Some(n)] => format!("Batch kernels: time per configuration against n (planar chains, N = {n})"),
        _ => "Batch kernels: time per configuration against n (planar chains)".to_string(),
    };
    let series: Vec<Series> = groups
        .iter()
        .enumerate()
        .map(|(k, group)| Series {
            label: mode_label(&group[BATCH_DOF.len()..]),
            points: sweep
                .iter()
                .filter(|r| &r.group == group)
                .filter_map(|r| Some((r.dof? as f64, r.ns_median)))
                .collect(),
            color: PALETTE[k % PALETTE.len()],
            dashed: group.ends_with("_scalar"),
        })
        .collect();
    loglog_svg(&title, "joints n", "time per configuration", &series)
}

/// Every plot of [`PLOTS`] with its SVG text, `None` without data: mass matrix by RNEA
/// columns and by CRBA, and forward dynamics by ABA and by CRBA + Cholesky, on the planar
/// chains, with the Pinocchio anchor dashed; the batch kernels against N and against n.
#[must_use]
pub fn plots(rows: &[BenchRow], anchor: Option<&Anchor>) -> Vec<(&'static str, Option<String>)> {
    let (mass, fd) = algorithm_plots(rows, anchor);
    vec![
        (MASS_MATRIX_SVG, mass),
        (FORWARD_DYNAMICS_SVG, fd),
        (BATCH_STATES_SVG, batch_states_plot(rows)),
        (BATCH_DOF_SVG, batch_dof_plot(rows)),
    ]
}

/// A plot of time against N over the planar chains: its title, serialink's series (criterion
/// group, label, colour) and Pinocchio's (anchor algorithm, label, colour).
type PlanarPlot = (
    &'static str,
    &'static [(&'static str, &'static str, &'static str)],
    &'static [(&'static str, &'static str, &'static str)],
);

const MASS_PLOT: PlanarPlot = (
    "Mass matrix M(q), planar chains",
    &[("mass_rnea_columns", "serialink: N RNEA columns", "#d62728"), ("mass_crba", "serialink: CRBA", "#1f77b4")],
    &[("mass_by_n_rnea", "Pinocchio: N RNEA calls", "#ff9896"), ("crba_sym", "Pinocchio: CRBA", "#aec7e8")],
);

const FD_PLOT: PlanarPlot = (
    "Forward dynamics q̈(q, q̇, τ), planar chains",
    &[
        ("fd_aba", "serialink: ABA", "#2ca02c"),
        ("fd_crba", "serialink: CRBA + Cholesky", "#9467bd"),
        ("fd_rnea_columns", "serialink: RNEA columns + Cholesky", "#8c564b"),
    ],
    &[("aba", "Pinocchio: ABA", "#98df8a"), ("fd_crba_chol", "Pinocchio: CRBA + Cholesky", "#c5b0d5")],
);

/// `plot` as SVG, if some planar chain of one of its groups was measured.
fn planar_plot(rows: &[BenchRow], anchor: Option<&Anchor>, plot: &PlanarPlot) -> Option<String> {
    let (title, mine, peer) = plot;
    let has = |g: &str| rows.iter().any(|r| r.group == g && planar_n(&r.robot).is_some());
    if !mine.iter().any(|(g, _, _)| has(g)) {
        return None;
    }
    let mut series: Vec<Series> = mine.iter().map(|(g, label, color)| ours(rows, g, label, color)).collect();
    series.extend(peer.iter().map(|(a, label, color)| theirs(anchor, a, label, color)));
    loglog_svg(title, "joints N", "time per call", &series)
}

fn algorithm_plots(rows: &[BenchRow], anchor: Option<&Anchor>) -> (Option<String>, Option<String>) {
    (planar_plot(rows, anchor, &MASS_PLOT), planar_plot(rows, anchor, &FD_PLOT))
}

/// `report.md`: `header` (the run's date, machine, command and calibration, Markdown, may be
/// empty) under the title, the table of every benchmark (median, 95 % interval, Pinocchio and
/// ratio), the `k` peer table, the batch sweeps, and links to the plots that exist.
#[must_use]
pub fn to_markdown(rows: &[BenchRow], anchor: Option<&Anchor>, plots: &[&str], quick: bool, header: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# serialink benchmarks\n");
    if !header.is_empty() {
        let _ = writeln!(s, "{}\n", header.trim_end());
    }
    let _ = writeln!(
        s,
        "Criterion medians per call with the 95 % confidence interval of the median{}.",
        if quick { " (**--quick run: short measurement times, smoke figures only**)" } else { "" }
    );
    match anchor {
        Some(a) => {
            let _ = writeln!(
                s,
                "Pinocchio: {} `{ANCHOR_BUILD}` medians from `{}` (see `benches/anchors/README.md` for where \
                 that run was made: ratios mean most when it ran side by side with this one). \
                 ratio = serialink / Pinocchio: below 1 is faster.",
                if a.lib.is_empty() { "pinocchio" } else { &a.lib },
                a.source.strip_prefix(crate::workspace_root()).unwrap_or(&a.source).display()
            );
        }
        None => {
            let _ = writeln!(s, "No Pinocchio anchor file was found: the Pinocchio column is empty.");
        }
    }
    let _ = writeln!(s, "\n| group | robot | dof | median | 95 % interval | Pinocchio | ratio |");
    let _ = writeln!(s, "|---|---|---:|---:|---:|---:|---:|");
    for r in rows.iter().filter(|r| !is_sweep(r)) {
        let pin = anchor.and_then(|a| a.for_group(&r.group, &r.robot));
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} – {} | {} | {} |",
            r.group,
            r.robot,
            r.dof.map_or_else(|| "-".to_string(), |d| d.to_string()),
            format_ns(r.ns_median),
            format_ns(r.ns_low),
            format_ns(r.ns_high),
            pin.map_or_else(|| "-".to_string(), format_ns),
            pin.map_or_else(
                || if pinocchio_algo(&r.group).is_some() { "n/a".into() } else { "-".into() },
                |p| { format!("{:.2}", r.ns_median / p) }
            ),
        );
    }

    peer_table(&mut s, rows, "##");
    batch_sweep_tables(&mut s, rows, "##");

    for (file, title) in PLOTS {
        if plots.contains(file) {
            let _ = writeln!(s, "\n## {title}\n\n![{title}]({file})");
        }
    }
    s
}

/// The `k` peer table: per robot, serialink's `fk` and `fk_jacobian` beside `k`'s and their
/// ratio; nothing without `k_fk`/`k_jacobian` rows. `heading`: the Markdown heading marks.
pub(super) fn peer_table(s: &mut String, rows: &[BenchRow], heading: &str) {
    let peer_robots: Vec<&str> = rows
        .iter()
        .filter(|r| r.group == "k_fk" || r.group == "k_jacobian")
        .map(|r| r.robot.as_str())
        .fold(Vec::new(), |mut v, r| {
            if !v.contains(&r) {
                v.push(r);
            }
            v
        });
    if !peer_robots.is_empty() {
        let _ = writeln!(s, "\n{heading} The `k` crate as a peer\n");
        let _ = writeln!(
            s,
            "Same robots built as `k` chains from the same DH rows (poses and Jacobians checked equal to 1e-12 \
             before timing). ratio = k / serialink: above 1 means serialink is faster.\n"
        );
        let _ = writeln!(s, "| robot | fk | k_fk | ratio | fk_jacobian | k_jacobian | ratio |");
        let _ = writeln!(s, "|---|---:|---:|---:|---:|---:|---:|");
        for robot in peer_robots {
            let cell = |g: &str| find(rows, g, robot).map(|r| r.ns_median);
            let ratio = |k: Option<f64>, o: Option<f64>| match (k, o) {
                (Some(k), Some(o)) if o > 0.0 => format!("{:.2}", k / o),
                _ => "-".into(),
            };
            let t = |x: Option<f64>| x.map_or_else(|| "-".to_string(), format_ns);
            let (fk, kfk, fj, kfj) = (cell("fk"), cell("k_fk"), cell("fk_jacobian"), cell("k_jacobian"));
            let _ = writeln!(
                s,
                "| {robot} | {} | {} | {} | {} | {} | {} |",
                t(fk),
                t(kfk),
                ratio(kfk, fk),
                t(fj),
                t(kfj),
                ratio(kfj, fj)
            );
        }
    }
}

/// The tables of the batch sweeps: time per configuration, one row per N (per robot) and one
/// row per joint count, a column per kernel, and the scalar loop / batch ratio per algorithm.
/// `heading`: the Markdown heading marks of the two tables' titles.
pub(super) fn batch_sweep_tables(s: &mut String, rows: &[BenchRow], heading: &str) {
    let t = |x: Option<f64>| x.map_or_else(|| "-".to_string(), format_ns);
    let states: Vec<&BenchRow> = rows.iter().filter(|r| r.group.starts_with(BATCH_STATES)).collect();
    if !states.is_empty() {
        let groups = distinct(&states, |r| r.group.clone());
        let _ = writeln!(s, "\n{heading} Batch kernels against the states per call N\n");
        let _ = writeln!(s, "Time per configuration (criterion median of one call over N states, divided by N).\n");
        let names: Vec<&str> = groups.iter().map(|g| &g[BATCH_STATES.len()..]).collect();
        let _ = writeln!(s, "| robot | N | {} |", names.join(" | "));
        let _ = writeln!(s, "|---|---:|{}", "---:|".repeat(groups.len()));
        for (robot, n) in distinct(&states, |r| (r.robot.clone(), r.states)) {
            let cells: Vec<String> = groups
                .iter()
                .map(|g| {
                    t(states.iter().find(|r| &r.group == g && r.robot == robot && r.states == n).map(|r| r.ns_median))
                })
                .collect();
            let n = n.map_or_else(|| "-".to_string(), |n| n.to_string());
            let _ = writeln!(s, "| {robot} | {n} | {} |", cells.join(" | "));
        }
    }
    let dof: Vec<&BenchRow> = rows.iter().filter(|r| r.group.starts_with(BATCH_DOF)).collect();
    if !dof.is_empty() {
        let groups = distinct(&dof, |r| r.group.clone());
        let names: Vec<&str> = groups.iter().map(|g| &g[BATCH_DOF.len()..]).collect();
        // algorithms with both a scalar loop and a one-thread batch: their ratio
        let speedups: Vec<&str> = names
            .iter()
            .filter_map(|k| k.strip_suffix("_scalar"))
            .filter(|a| names.contains(&format!("{a}_t1").as_str()))
            .collect();
        let _ = writeln!(s, "\n{heading} Batch kernels against the joint count n\n");
        let _ = writeln!(
            s,
            "Time per configuration on planar chains; `<algo> scalar/t1` = scalar loop / one-thread batch \
             (above 1: the batch kernel is faster).\n"
        );
        let extra: Vec<String> = speedups.iter().map(|a| format!("{a} scalar/t1")).collect();
        let header: Vec<&str> = names.iter().copied().chain(extra.iter().map(String::as_str)).collect();
        let _ = writeln!(s, "| robot | n | N | {} |", header.join(" | "));
        let _ = writeln!(s, "|---|---:|---:|{}", "---:|".repeat(header.len()));
        for (robot, joints, n) in distinct(&dof, |r| (r.robot.clone(), r.dof, r.states)) {
            let at = |kernel: &str| {
                dof.iter()
                    .find(|r| r.group[BATCH_DOF.len()..] == *kernel && r.robot == robot && r.states == n)
                    .map(|r| r.ns_median)
            };
            let mut cells: Vec<String> = names.iter().map(|k| t(at(k))).collect();
            for a in &speedups {
                cells.push(match (at(&format!("{a}_scalar")), at(&format!("{a}_t1"))) {
                    (Some(x), Some(y)) if y > 0.0 => format!("{:.2}", x / y),
                    _ => "-".into(),
                });
            }
            let joints = joints.map_or_else(|| "-".to_string(), |d| d.to_string());
            let n = n.map_or_else(|| "-".to_string(), |n| n.to_string());
            let _ = writeln!(s, "| {robot} | {joints} | {n} | {} |", cells.join(" | "));
        }
    }
}

/// Writes `report.json`, `report.md` (with `header`, as [`to_markdown`]) and the plots into
/// `out_dir` (created if needed).
///
/// # Errors
/// [`XtaskError::Io`] if a file cannot be written.
pub fn write(
    out_dir: &Path,
    rows: &[BenchRow],
    anchor: Option<&Anchor>,
    quick: bool,
    header: &str,
) -> Result<Written, XtaskError> {
    std::fs::create_dir_all(out_dir).map_err(|e| XtaskError::io(out_dir, &e))?;
    let put = |name: &str, text: &str| -> Result<PathBuf, XtaskError> {
        let path = out_dir.join(name);
        std::fs::write(&path, text).map_err(|e| XtaskError::io(&path, &e))?;
        Ok(path)
    };
    let mut plot_paths = Vec::new();
    let mut plot_names = Vec::new();
    for (name, svg) in plots(rows, anchor) {
        let stale = out_dir.join(name);
        match svg {
            Some(svg) => {
                plot_paths.push(put(name, &svg)?);
                plot_names.push(name);
            }
            // no data this run: a plot from an earlier run must not be mistaken for this one
            None if stale.exists() => std::fs::remove_file(&stale).map_err(|e| XtaskError::io(&stale, &e))?,
            None => {}
        }
    }
    let json = put("report.json", &to_json(rows))?;
    let markdown = put("report.md", &to_markdown(rows, anchor, &plot_names, quick, header))?;
    Ok(Written { json, markdown, plots: plot_paths })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(group: &str, robot: &str, ns: f64) -> BenchRow {
        BenchRow::sample(group, robot, ns)
    }

    fn anchor() -> Anchor {
        let mut a = Anchor { lib: "pinocchio-4.1.0".into(), ..Anchor::default() };
        a.ns.insert(("fk".into(), "puma560".into()), 200.0);
        a.ns.insert(("crba_sym".into(), "planar3".into()), 50.0);
        a.ns.insert(("crba_sym".into(), "planar20".into()), 900.0);
        a
    }

    #[test]
    fn json_rows_have_the_issue_fields() {
        let v: serde_json::Value = serde_json::from_str(&to_json(&[row("fk", "puma560", 150.0)])).unwrap();
        let o = v[0].as_object().unwrap();
        let mut keys: Vec<&str> = o.keys().map(String::as_str).collect();
        keys.sort_unstable();
        assert_eq!(keys, ["dof", "group", "ns_high", "ns_low", "ns_median", "robot", "states"]);
        assert_eq!(v[0]["dof"], 6);
        assert!(v[0]["states"].is_null());
    }

    #[test]
    fn markdown_has_ratios_peer_table_and_plots() {
        let rows = [
            row("fk", "puma560", 150.0),
            row("fk_jacobian", "puma560", 300.0),
            row("mass_crba", "planar3", 100.0),
            row("mass_crba", "planar20", 1800.0),
            row("k_fk", "puma560", 600.0),
            row("k_jacobian", "puma560", 1500.0),
            row("ik_dls", "puma560", 9000.0),
        ];
        let a = anchor();
        let drawn = plots(&rows, Some(&a));
        let svg = |name: &str| drawn.iter().find(|(n, _)| *n == name).and_then(|(_, s)| s.clone());
        assert!(svg(MASS_MATRIX_SVG).unwrap().matches("<polyline").count() == 2, "serialink CRBA and Pinocchio CRBA");
        assert!(svg(FORWARD_DYNAMICS_SVG).is_none());
        assert!(svg(BATCH_STATES_SVG).is_none() && svg(BATCH_DOF_SVG).is_none(), "no batch sweep rows");
        let md = to_markdown(&rows, Some(&a), &[MASS_MATRIX_SVG], true, "");
        assert!(md.contains("| fk | puma560 | 6 | 150 ns | 142 ns – 158 ns | 200 ns | 0.75 |"), "{md}");
        assert!(md.contains("| mass_crba | planar3 | 3 | 100 ns |") && md.contains("| 2.00 |"), "{md}");
        assert!(md.contains("| puma560 | 150 ns | 600 ns | 4.00 | 300 ns | 1.50 µs | 5.00 |"), "{md}");
        assert!(md.contains("![Mass matrix against N](mass_matrix.svg)"));
        assert!(!md.contains("forward_dynamics.svg"));
        assert!(md.contains("--quick"));
    }

    fn sweep(group: &str, robot: &str, states: usize, ns: f64) -> BenchRow {
        BenchRow { states: Some(states), ..row(group, robot, ns) }
    }

    /// The two batch sweeps as `cargo bench --bench batch` writes them (times in ns per
    /// configuration), and one row of the fixed-N groups.
    fn sweep_rows() -> Vec<BenchRow> {
        let mut rows = vec![row("batch/rnea_t1", "panda", 61.0)];
        for (k, n) in [1, 8, 64, 512, 4096, 32768].into_iter().enumerate() {
            let ns = 50.0 + 1000.0 / (k as f64 + 1.0);
            rows.push(sweep("batch_states/fk_t1", "panda", n, ns / 3.0));
            rows.push(sweep("batch_states/rnea_t1", "panda", n, ns));
            rows.push(sweep("batch_states/rnea_t2", "panda", n, ns / 1.9));
        }
        for n in [2, 4, 7, 10, 14, 20] {
            let name = format!("planar{n}");
            rows.push(sweep("batch_dof/rnea_scalar", &name, 4096, 40.0 * n as f64));
            rows.push(sweep("batch_dof/rnea_t1", &name, 4096, 10.0 * n as f64));
        }
        rows
    }

    #[test]
    fn batch_sweeps_have_their_tables_and_plots() {
        let rows = sweep_rows();
        let drawn = plots(&rows, None);
        let svg = |name: &str| drawn.iter().find(|(n, _)| *n == name).and_then(|(_, s)| s.clone()).unwrap();
        let states = svg(BATCH_STATES_SVG);
        assert_eq!(states.matches("<polyline").count(), 3, "fk t1, rnea t1, rnea t2 on panda");
        assert_eq!(states.matches("<circle").count(), 18, "six N each");
        assert!(states.contains("rnea, 2 threads (panda)") && states.contains("states per call N"), "{states}");
        assert!(states.contains(">10000<"), "the N axis reaches 32768: {states}");
        let dof = svg(BATCH_DOF_SVG);
        assert_eq!(dof.matches("<polyline").count(), 2);
        assert_eq!(dof.matches("<circle").count(), 12);
        assert!(dof.contains("rnea, scalar loop") && dof.contains("N = 4096") && dof.contains("joints n"), "{dof}");
        assert_eq!(dof.matches("stroke-dasharray").count(), 2, "the scalar loop dashed, in the legend too");

        let md = to_markdown(&rows, None, &[BATCH_STATES_SVG, BATCH_DOF_SVG], false, "");
        // the fixed-N group stays in the main table, the sweeps move to their own tables
        assert!(md.contains("| batch/rnea_t1 | panda | 7 | 61 ns |"), "{md}");
        assert!(!md.contains("| batch_states/rnea_t1 |"), "{md}");
        assert!(md.contains("| robot | N | fk_t1 | rnea_t1 | rnea_t2 |"), "{md}");
        assert!(md.contains("| panda | 1 | 350 ns | 1.05 µs | 553 ns |"), "{md}");
        assert!(md.contains("| panda | 32768 | 72.2 ns | 217 ns | 114 ns |"), "{md}");
        assert!(md.contains("| robot | n | N | rnea_scalar | rnea_t1 | rnea scalar/t1 |"), "{md}");
        assert!(md.contains("| planar14 | 14 | 4096 | 560 ns | 140 ns | 4.00 |"), "{md}");
        assert!(md.contains("![Batch kernels: time per configuration against N](batch_states.svg)"));
        assert!(md.contains("![Batch kernels: time per configuration against n](batch_dof.svg)"));
    }

    #[test]
    fn write_creates_the_files_and_drops_stale_plots() {
        let dir = std::env::temp_dir().join(format!("xtask-report-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join(FORWARD_DYNAMICS_SVG), "old").unwrap();
        std::fs::write(dir.join(BATCH_DOF_SVG), "old").unwrap();
        let w = write(&dir, &[row("mass_rnea_columns", "planar7", 700.0)], None, false, "").unwrap();
        assert!(w.json.is_file() && w.markdown.is_file());
        assert_eq!(w.plots, [dir.join(MASS_MATRIX_SVG)]);
        assert!(!dir.join(FORWARD_DYNAMICS_SVG).exists() && !dir.join(BATCH_DOF_SVG).exists());
        let w = write(&dir, &sweep_rows(), None, false, "").unwrap();
        assert_eq!(w.plots, [dir.join(BATCH_STATES_SVG), dir.join(BATCH_DOF_SVG)]);
        assert!(!dir.join(MASS_MATRIX_SVG).exists());
        assert!(std::fs::read_to_string(dir.join(BATCH_DOF_SVG)).unwrap().starts_with("<svg"));
    }
}
