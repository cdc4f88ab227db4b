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

/// The two plots (SVG text), each `None` without data: mass matrix by RNEA columns and by
/// CRBA, and forward dynamics by ABA and by CRBA + Cholesky, on the planar chains, with the
/// Pinocchio anchor dashed.
#[must_use]
pub fn plots(rows: &[BenchRow], anchor: Option<&Anchor>) -> (Option<String>, Option<String>) {
    let has = |g: &str| rows.iter().any(|r| r.group == g && planar_n(&r.robot).is_some());
    let mass = (has("mass_rnea_columns") || has("mass_crba")).then(|| {
        loglog_svg(
            "Mass matrix M(q), planar chains",
            "joints N",
            "time per call",
            &[
                ours(rows, "mass_rnea_columns", "serialink: N RNEA columns", "#d62728"),
                ours(rows, "mass_crba", "serialink: CRBA", "#1f77b4"),
                theirs(anchor, "mass_by_n_rnea", "Pinocchio: N RNEA calls", "#ff9896"),
                theirs(anchor, "crba_sym", "Pinocchio: CRBA", "#aec7e8"),
            ],
        )
    });
    let fd = (has("fd_aba") || has("fd_crba") || has("fd_rnea_columns")).then(|| {
        loglog_svg(
            "Forward dynamics q̈(q, q̇, τ), planar chains",
            "joints N",
            "time per call",
            &[
                ours(rows, "fd_aba", "serialink: ABA", "#2ca02c"),
                ours(rows, "fd_crba", "serialink: CRBA + Cholesky", "#9467bd"),
                ours(rows, "fd_rnea_columns", "serialink: RNEA columns + Cholesky", "#8c564b"),
                theirs(anchor, "aba", "Pinocchio: ABA", "#98df8a"),
                theirs(anchor, "fd_crba_chol", "Pinocchio: CRBA + Cholesky", "#c5b0d5"),
            ],
        )
    });
    (mass.flatten(), fd.flatten())
}

/// `report.md`: the table of every benchmark (median, 95 % interval, Pinocchio and ratio),
/// the `k` peer table, and links to the plots that exist.
#[must_use]
pub fn to_markdown(rows: &[BenchRow], anchor: Option<&Anchor>, plots: &[&str], quick: bool) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# serialink benchmarks\n");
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
    for r in rows {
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
        let _ = writeln!(s, "\n## The `k` crate as a peer\n");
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

    for (file, title) in
        [(MASS_MATRIX_SVG, "Mass matrix against N"), (FORWARD_DYNAMICS_SVG, "Forward dynamics against N")]
    {
        if plots.contains(&file) {
            let _ = writeln!(s, "\n## {title}\n\n![{title}]({file})");
        }
    }
    s
}

/// Writes `report.json`, `report.md` and the plots into `out_dir` (created if needed).
///
/// # Errors
/// [`XtaskError::Io`] if a file cannot be written.
pub fn write(out_dir: &Path, rows: &[BenchRow], anchor: Option<&Anchor>, quick: bool) -> Result<Written, XtaskError> {
    std::fs::create_dir_all(out_dir).map_err(|e| XtaskError::io(out_dir, &e))?;
    let put = |name: &str, text: &str| -> Result<PathBuf, XtaskError> {
        let path = out_dir.join(name);
        std::fs::write(&path, text).map_err(|e| XtaskError::io(&path, &e))?;
        Ok(path)
    };
    let (mass, fd) = plots(rows, anchor);
    let mut plot_paths = Vec::new();
    let mut plot_names = Vec::new();
    for (name, svg) in [(MASS_MATRIX_SVG, mass), (FORWARD_DYNAMICS_SVG, fd)] {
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
    let markdown = put("report.md", &to_markdown(rows, anchor, &plot_names, quick))?;
    Ok(Written { json, markdown, plots: plot_paths })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(group: &str, robot: &str, ns: f64) -> BenchRow {
        BenchRow {
            group: group.into(),
            robot: robot.into(),
            dof: super::super::criterion::builtin_dof(robot),
            ns_median: ns,
            ns_low: ns * 0.95,
            ns_high: ns * 1.05,
        }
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
        assert_eq!(keys, ["dof", "group", "ns_high", "ns_low", "ns_median", "robot"]);
        assert_eq!(v[0]["dof"], 6);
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
        let (mass, fd) = plots(&rows, Some(&a));
        assert!(mass.unwrap().matches("<polyline").count() == 2, "serialink CRBA and Pinocchio CRBA");
        assert!(fd.is_none());
        let md = to_markdown(&rows, Some(&a), &[MASS_MATRIX_SVG], true);
        assert!(md.contains("| fk | puma560 | 6 | 150 ns | 142 ns – 158 ns | 200 ns | 0.75 |"), "{md}");
        assert!(md.contains("| mass_crba | planar3 | 3 | 100 ns |") && md.contains("| 2.00 |"), "{md}");
        assert!(md.contains("| puma560 | 150 ns | 600 ns | 4.00 | 300 ns | 1.50 µs | 5.00 |"), "{md}");
        assert!(md.contains("![Mass matrix against N](mass_matrix.svg)"));
        assert!(!md.contains("forward_dynamics.svg"));
        assert!(md.contains("--quick"));
    }

    #[test]
    fn write_creates_the_files_and_drops_stale_plots() {
        let dir = std::env::temp_dir().join(format!("xtask-report-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join(FORWARD_DYNAMICS_SVG), "old").unwrap();
        let w = write(&dir, &[row("mass_rnea_columns", "planar7", 700.0)], None, false).unwrap();
        assert!(w.json.is_file() && w.markdown.is_file());
        assert_eq!(w.plots, [dir.join(MASS_MATRIX_SVG)]);
        assert!(!dir.join(FORWARD_DYNAMICS_SVG).exists());
    }
}
