//! Reading criterion's results: `<criterion>/<group>/<function>/new/estimates.json` (and
//! `benchmark.json` beside it for the exact ids).

use std::path::{Path, PathBuf};
use std::time::SystemTime;

use serde::{Deserialize, Serialize};

use crate::XtaskError;

/// One benchmark of the report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BenchRow {
    /// Criterion group (the algorithm: `fk`, `mass_crba` …).
    pub group: String,
    /// Criterion function id (the robot: `puma560`, `planar20` …).
    pub robot: String,
    /// Degrees of freedom of the robot, if it is a built-in one.
    pub dof: Option<usize>,
    /// States per call N of a batch sweep (`batch_states/…`, `batch_dof/…`): criterion's
    /// parameter, the third part of the id `group/robot/N`; `None` for ids without one.
    pub states: Option<usize>,
    /// Median time per iteration (ns), criterion's point estimate.
    pub ns_median: f64,
    /// Lower bound of the median's 95 % confidence interval (ns).
    pub ns_low: f64,
    /// Upper bound of the median's 95 % confidence interval (ns).
    pub ns_high: f64,
}

#[cfg(test)]
impl BenchRow {
    /// A row of `group`/`robot` at `ns` ns, its interval ±5 %: for the reports' tests.
    pub(crate) fn sample(group: &str, robot: &str, ns: f64) -> Self {
        Self {
            group: group.into(),
            robot: robot.into(),
            dof: builtin_dof(robot),
            states: None,
            ns_median: ns,
            ns_low: ns * 0.95,
            ns_high: ns * 1.05,
        }
    }
}

#[derive(Deserialize)]
struct Interval {
    lower_bound: f64,
    upper_bound: f64,
}

#[derive(Deserialize)]
struct Estimate {
    confidence_interval: Interval,
    point_estimate: f64,
}

#[derive(Deserialize)]
struct Estimates {
    median: Estimate,
}

#[derive(Deserialize)]
struct BenchmarkId {
    group_id: String,
    function_id: Option<String>,
    value_str: Option<String>,
}

impl BenchRow {
    /// The criterion id: `group/robot`, or `group/robot/N` for a batch sweep.
    #[must_use]
    pub fn id(&self) -> String {
        match self.states {
            Some(n) => format!("{}/{}/{n}", self.group, self.robot),
            None => format!("{}/{}", self.group, self.robot),
        }
    }
}

fn read_json<T: for<'de> Deserialize<'de>>(path: &Path) -> Result<T, XtaskError> {
    let text = std::fs::read_to_string(path).map_err(|e| XtaskError::io(path, &e))?;
    serde_json::from_str(&text).map_err(|e| XtaskError::Json { path: path.to_path_buf(), message: e.to_string() })
}

/// The degrees of freedom of a built-in robot name (`planar<N>` included).
#[must_use]
pub fn builtin_dof(robot: &str) -> Option<usize> {
    dh_model::Robot::builtin(robot).ok().map(|r| r.dof())
}

/// Reads one benchmark's `new/` directory.
///
/// # Errors
/// [`XtaskError::Io`] or [`XtaskError::Json`] if `estimates.json` is unreadable.
pub fn read_benchmark(new_dir: &Path, criterion_dir: &Path) -> Result<BenchRow, XtaskError> {
    let est: Estimates = read_json(&new_dir.join("estimates.json"))?;
    let (group, robot, states) = match read_json::<BenchmarkId>(&new_dir.join("benchmark.json")) {
        Ok(BenchmarkId { group_id, function_id, value_str }) => {
            let states = value_str.as_deref().and_then(|v| v.parse().ok());
            (group_id, function_id.unwrap_or_default(), states)
        }
        // no benchmark.json: the directory names relative to the criterion directory
        Err(_) => {
            let rel = new_dir.parent().and_then(|d| d.strip_prefix(criterion_dir).ok()).unwrap_or(new_dir);
            let mut parts = rel.iter().map(|p| p.to_string_lossy().into_owned());
            let group = parts.next().unwrap_or_default();
            (group, parts.collect::<Vec<_>>().join("/"), None)
        }
    };
    Ok(BenchRow {
        dof: builtin_dof(&robot),
        states,
        group,
        robot,
        ns_median: est.median.point_estimate,
        ns_low: est.median.confidence_interval.lower_bound,
        ns_high: est.median.confidence_interval.upper_bound,
    })
}

fn find_new_dirs(dir: &Path, depth: usize, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for entry in entries.flatten() {
        let path = entry.path();
        if !path.is_dir() {
            continue;
        }
        if path.file_name().is_some_and(|n| n == "new") && path.join("estimates.json").is_file() {
            out.push(path);
        } else if depth < 4 && path.file_name().is_some_and(|n| n != "report" && n != "base") {
            find_new_dirs(&path, depth + 1, out);
        }
    }
}

/// Every benchmark under `criterion_dir` whose `estimates.json` was written at or after
/// `since` (all of them for `None`) and whose id `group/robot[/N]` contains `filter`, sorted
/// by group, robot size, robot, then N.
///
/// # Errors
/// [`XtaskError::Io`] or [`XtaskError::Json`] for an unreadable result file.
pub fn collect(
    criterion_dir: &Path,
    since: Option<SystemTime>,
    filter: Option<&str>,
) -> Result<Vec<BenchRow>, XtaskError> {
    let mut dirs = Vec::new();
    find_new_dirs(criterion_dir, 0, &mut dirs);
    let mut rows = Vec::new();
    for dir in dirs {
        if let Some(since) = since {
            let modified = std::fs::metadata(dir.join("estimates.json")).and_then(|m| m.modified());
            if modified.is_ok_and(|m| m < since) {
                continue;
            }
        }
        let row = read_benchmark(&dir, criterion_dir)?;
        if filter.is_some_and(|f| !row.id().contains(f)) {
            continue;
        }
        rows.push(row);
    }
    rows.sort_by(|a, b| {
        (group_rank(&a.group), &a.group, a.dof.unwrap_or(usize::MAX), &a.robot, a.states).cmp(&(
            group_rank(&b.group),
            &b.group,
            b.dof.unwrap_or(usize::MAX),
            &b.robot,
            b.states,
        ))
    });
    Ok(rows)
}

/// Group order of the report: as in the issues, then the peers, then anything else.
pub const GROUP_ORDER: &[&str] = &[
    "fk",
    "fk_jacobian",
    "rnea",
    "mass_rnea_columns",
    "mass_crba",
    "bias",
    "fd_rnea_columns",
    "fd_crba",
    "fd_aba",
    "rnea_derivatives",
    "fd_derivatives",
    "ik_dls",
    "simulate_rk4_1s_1khz",
    "k_fk",
    "k_jacobian",
    // batch kernels (per configuration, N = 4096): scalar loop, 1 thread, 2 threads, one lane
    "batch/fk_scalar",
    "batch/fk_t1",
    "batch/fk_t2",
    "batch/fk_one_lane",
    "batch/fk_jacobian_scalar",
    "batch/fk_jacobian_t1",
    "batch/fk_jacobian_t2",
    "batch/fk_jacobian_one_lane",
    "batch/rnea_scalar",
    "batch/rnea_t1",
    "batch/rnea_t2",
    "batch/rnea_one_lane",
    "batch/mass_matrix_scalar",
    "batch/mass_matrix_t1",
    "batch/mass_matrix_t2",
    "batch/mass_matrix_one_lane",
    "batch/fd_scalar",
    "batch/fd_t1",
    "batch/fd_t2",
    "batch/fd_one_lane",
    "batch/rnea_derivatives_scalar",
    "batch/rnea_derivatives_t1",
    "batch/rnea_derivatives_t2",
    "batch/fd_derivatives_scalar",
    "batch/fd_derivatives_t1",
    "batch/fd_derivatives_t2",
    // batch sweeps (per configuration): against N states per call on panda, against n joints
    "batch_states/fk_t1",
    "batch_states/fk_t2",
    "batch_states/rnea_t1",
    "batch_states/rnea_t2",
    "batch_dof/fk_scalar",
    "batch_dof/fk_t1",
    "batch_dof/rnea_scalar",
    "batch_dof/rnea_t1",
    "batch_dof/mass_matrix_scalar",
    "batch_dof/mass_matrix_t1",
];

fn group_rank(group: &str) -> usize {
    GROUP_ORDER.iter().position(|g| *g == group).unwrap_or(GROUP_ORDER.len())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write_result(dir: &Path, group: &str, robot: &str, median: f64) {
        write_sweep_result(dir, group, robot, None, median);
    }

    /// As criterion writes it: `<group>/<robot>[/<N>]/new`, `/` in the group written `_`.
    fn write_sweep_result(dir: &Path, group: &str, robot: &str, states: Option<usize>, median: f64) {
        let mut new = dir.join(group.replace('/', "_")).join(robot);
        if let Some(n) = states {
            new = new.join(n.to_string());
        }
        let new = new.join("new");
        std::fs::create_dir_all(&new).unwrap();
        let est = serde_json::json!({
            "mean": {"confidence_interval": {"confidence_level": 0.95, "lower_bound": 1.0, "upper_bound": 2.0}, "point_estimate": 1.5, "standard_error": 0.1},
            "median": {"confidence_interval": {"confidence_level": 0.95, "lower_bound": median * 0.9, "upper_bound": median * 1.1}, "point_estimate": median, "standard_error": 0.1}
        });
        std::fs::write(new.join("estimates.json"), est.to_string()).unwrap();
        let full = states.map_or_else(|| format!("{group}/{robot}"), |n| format!("{group}/{robot}/{n}"));
        let id = serde_json::json!({"group_id": group, "function_id": robot, "value_str": states.map(|n| n.to_string()),
            "throughput": null, "full_id": full, "directory_name": full, "title": full});
        std::fs::write(new.join("benchmark.json"), id.to_string()).unwrap();
    }

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("xtask-criterion-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn reads_medians_and_bounds_sorted_by_group_and_size() {
        let d = scratch("read");
        write_result(&d, "mass_crba", "planar20", 900.0);
        write_result(&d, "mass_crba", "planar3", 100.0);
        write_result(&d, "fk", "puma560", 150.0);
        // criterion's own baseline copies are not results
        std::fs::create_dir_all(d.join("fk/puma560/base")).unwrap();
        let rows = collect(&d, None, None).unwrap();
        let ids: Vec<String> = rows.iter().map(|r| format!("{}/{}", r.group, r.robot)).collect();
        assert_eq!(ids, ["fk/puma560", "mass_crba/planar3", "mass_crba/planar20"]);
        assert_eq!(rows[0].dof, Some(6));
        assert!((rows[2].ns_low - 810.0).abs() < 1e-9 && (rows[2].ns_high - 990.0).abs() < 1e-9);
        let only = collect(&d, None, Some("planar2")).unwrap();
        assert_eq!(only.len(), 1);
        let later = collect(&d, Some(SystemTime::now() + std::time::Duration::from_secs(3600)), None).unwrap();
        assert!(later.is_empty());
    }

    #[test]
    fn batch_sweeps_carry_their_state_count() {
        let d = scratch("sweep");
        for (n, ns) in [(4096, 60.0), (1, 900.0), (512, 70.0)] {
            write_sweep_result(&d, "batch_states/rnea_t1", "panda", Some(n), ns);
        }
        write_sweep_result(&d, "batch_dof/rnea_t1", "planar14", Some(4096), 200.0);
        write_sweep_result(&d, "batch_dof/rnea_t1", "planar4", Some(4096), 50.0);
        write_result(&d, "batch/rnea_t1", "panda", 61.0);
        let rows = collect(&d, None, None).unwrap();
        let ids: Vec<String> = rows.iter().map(BenchRow::id).collect();
        assert_eq!(
            ids,
            [
                "batch/rnea_t1/panda",
                "batch_states/rnea_t1/panda/1",
                "batch_states/rnea_t1/panda/512",
                "batch_states/rnea_t1/panda/4096",
                "batch_dof/rnea_t1/planar4/4096",
                "batch_dof/rnea_t1/planar14/4096",
            ]
        );
        assert_eq!(rows[0].states, None);
        assert_eq!((rows[1].states, rows[1].dof, rows[1].ns_median), (Some(1), Some(7), 900.0));
        assert_eq!((rows[5].states, rows[5].dof), (Some(4096), Some(14)));
        // the filter sees the whole id, N included
        let only = collect(&d, None, Some("panda/512")).unwrap();
        assert_eq!(only.len(), 1);
        assert_eq!(only[0].states, Some(512));
    }

    #[test]
    fn unreadable_estimates_are_an_error() {
        let d = scratch("bad");
        let new = d.join("fk/puma560/new");
        std::fs::create_dir_all(&new).unwrap();
        std::fs::write(new.join("estimates.json"), "{").unwrap();
        assert!(matches!(collect(&d, None, None), Err(XtaskError::Json { .. })));
    }
}
