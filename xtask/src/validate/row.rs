//! Rows of the validation report and the error measure they carry.

use serde::Serialize;

/// Outcome of one row.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "UPPERCASE")]
pub enum Status {
    /// Every case within tolerance.
    Pass,
    /// A case out of tolerance, a non-finite result, a shape mismatch, an error of the
    /// algorithm, or a file that could not be read.
    Fail,
    /// The workspace cannot compute this quantity or check (yet), or does not know the key.
    /// Never a pass.
    Missing,
}

impl Status {
    /// `PASS`, `FAIL` or `MISSING`.
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Status::Pass => "PASS",
            Status::Fail => "FAIL",
            Status::Missing => "MISSING",
        }
    }
}

/// One row: a robot (reference file stem, built-in or random robot) × a quantity or check.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Row {
    /// Reference file stem (`puma560_rotor`) or robot name (`panda`, `random-std-7`).
    pub robot: String,
    /// Reference quantity (`tau`, `M` …), `check:<name>` for a cross-crate check, or `file`
    /// for a file that could not be read.
    pub quantity: String,
    /// Cases (configurations) compared.
    pub cases: usize,
    /// Largest max|a − b| over the cases; `None` when nothing was compared.
    pub max_abs: Option<f64>,
    /// Largest max|a − b| / (1 + max|b|) over the cases, b the reference side.
    pub max_rel: Option<f64>,
    /// Tolerance on `max_rel`.
    pub tolerance: Option<f64>,
    /// PASS, FAIL or MISSING.
    pub status: Status,
    /// Worst case, the reason of a FAIL or MISSING, or what the check compares.
    pub note: String,
}

impl Row {
    /// A MISSING row.
    #[must_use]
    pub fn missing(robot: &str, quantity: &str, why: impl Into<String>) -> Self {
        Self {
            robot: robot.to_string(),
            quantity: quantity.to_string(),
            cases: 0,
            max_abs: None,
            max_rel: None,
            tolerance: None,
            status: Status::Missing,
            note: why.into(),
        }
    }

    /// A FAIL row with a reason and no error figures.
    #[must_use]
    pub fn failed(robot: &str, quantity: &str, why: impl Into<String>) -> Self {
        Self { status: Status::Fail, ..Self::missing(robot, quantity, why) }
    }
}

/// Error statistics of one quantity over many cases: the measure of the reference data's
/// README, max|a − b| / (1 + max|b|) per case, b the reference (trusted) side.
#[derive(Debug, Clone, PartialEq)]
pub struct ErrorStats {
    /// Relative tolerance.
    pub tolerance: f64,
    /// Cases compared.
    pub cases: usize,
    /// Largest absolute error.
    pub max_abs: f64,
    /// Largest relative error.
    pub max_rel: f64,
    /// Case of the largest relative error.
    pub worst_case: Option<usize>,
    /// First failure that is not a number: shape mismatch or an algorithm's error.
    pub error: Option<String>,
}

impl ErrorStats {
    /// Empty statistics with a tolerance.
    #[must_use]
    pub fn new(tolerance: f64) -> Self {
        Self { tolerance, cases: 0, max_abs: 0.0, max_rel: 0.0, worst_case: None, error: None }
    }

    /// Adds one case: `computed` against `reference`, flattened in the same order.
    /// A NaN or ∞ in `computed` counts as an infinite error.
    pub fn add(&mut self, case: usize, computed: &[f64], reference: &[f64]) {
        self.cases += 1;
        if computed.len() != reference.len() {
            self.fail(
                case,
                format!("case {case}: {} values computed, {} in the reference", computed.len(), reference.len()),
            );
            return;
        }
        // the test kit's measure: a NaN difference is an infinite error
        let abs = test_kit::max_abs_diff(computed, reference);
        let rel = test_kit::max_rel_err(computed, reference);
        self.max_abs = self.max_abs.max(abs);
        if self.worst_case.is_none() || rel > self.max_rel {
            self.max_rel = rel;
            self.worst_case = Some(case);
        }
    }

    /// Adds one scalar case.
    pub fn add_scalar(&mut self, case: usize, computed: f64, reference: f64) {
        self.add(case, &[computed], &[reference]);
    }

    /// Records a case whose computation failed.
    pub fn fail(&mut self, case: usize, why: impl Into<String>) {
        if self.error.is_none() {
            self.error = Some(why.into());
        }
        self.worst_case.get_or_insert(case);
    }

    /// Whether every case is within the tolerance.
    #[must_use]
    pub fn passed(&self) -> bool {
        self.error.is_none() && self.cases > 0 && self.max_rel <= self.tolerance
    }

    /// The row of these statistics; `what` goes into the note of a passing row.
    #[must_use]
    pub fn into_row(self, robot: &str, quantity: &str, what: &str) -> Row {
        let status = if self.passed() { Status::Pass } else { Status::Fail };
        let note = match (&self.error, self.cases) {
            (Some(e), _) => e.clone(),
            (None, 0) => "no case compared".to_string(),
            (None, _) => {
                let worst = self.worst_case.map(|c| format!("worst case {c}")).unwrap_or_default();
                match (what.is_empty(), worst.is_empty()) {
                    (true, _) => worst,
                    (false, true) => what.to_string(),
                    (false, false) => format!("{what}; {worst}"),
                }
            }
        };
        Row {
            robot: robot.to_string(),
            quantity: quantity.to_string(),
            cases: self.cases,
            max_abs: (self.cases > 0).then_some(self.max_abs),
            max_rel: (self.cases > 0).then_some(self.max_rel),
            tolerance: Some(self.tolerance),
            status,
            note,
        }
    }
}

fn sci(x: Option<f64>) -> String {
    x.map_or_else(|| "-".to_string(), |v| format!("{v:.2e}"))
}

/// The rows as one aligned text table.
#[must_use]
pub fn table(rows: &[Row]) -> String {
    // the tolerance applies to the relative error: say so in its column's name
    let header = ["robot", "quantity", "cases", "max abs", "max rel", "tol (max rel)", "status", "note"];
    let cells: Vec<[String; 8]> = rows
        .iter()
        .map(|r| {
            [
                r.robot.clone(),
                r.quantity.clone(),
                r.cases.to_string(),
                sci(r.max_abs),
                sci(r.max_rel),
                sci(r.tolerance),
                r.status.label().to_string(),
                r.note.clone(),
            ]
        })
        .collect();
    let mut width = header.map(str::len);
    for c in &cells {
        for (w, s) in width.iter_mut().zip(c) {
            *w = (*w).max(s.chars().count());
        }
    }
    let line = |c: &[String]| {
        let mut s = String::new();
        for (i, (cell, w)) in c.iter().zip(width).enumerate() {
            if i + 1 == c.len() {
                s.push_str(cell);
            } else {
                s.push_str(cell);
                s.push_str(&" ".repeat(w - cell.chars().count() + 2));
            }
        }
        s.trim_end().to_string()
    };
    let mut out = line(&header.map(String::from));
    out.push('\n');
    out.push_str(&"-".repeat(width.iter().sum::<usize>() + 2 * (width.len() - 1)));
    out.push('\n');
    for c in &cells {
        out.push_str(&line(c));
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_error_is_scaled_by_the_reference() {
        let mut s = ErrorStats::new(1e-10);
        s.add(0, &[1.0, 2.0], &[1.0, 2.0]);
        assert!(s.passed());
        s.add(1, &[100.0 + 1e-6, 0.0], &[100.0, 0.0]);
        assert!((s.max_rel - 1e-6 / 101.0).abs() < 1e-15);
        assert_eq!(s.worst_case, Some(1));
        assert!(!s.passed());
    }

    #[test]
    fn nan_and_shape_mismatch_fail() {
        let mut s = ErrorStats::new(1.0);
        s.add(0, &[f64::NAN], &[0.0]);
        assert!(!s.passed());
        let mut s = ErrorStats::new(1.0);
        s.add(3, &[0.0], &[0.0, 0.0]);
        let row = s.into_row("r", "tau", "");
        assert_eq!(row.status, Status::Fail);
        assert!(row.note.contains("case 3"), "{}", row.note);
    }

    #[test]
    fn no_case_is_not_a_pass() {
        assert_eq!(ErrorStats::new(1.0).into_row("r", "q", "").status, Status::Fail);
    }

    #[test]
    fn table_has_a_line_per_row() {
        let rows = vec![Row::missing("panda", "tau", "needs rnea-dynamics"), Row::failed("x", "file", "bad")];
        let t = table(&rows);
        assert_eq!(t.lines().count(), 4);
        assert!(t.contains("MISSING") && t.contains("FAIL"));
        // a row `max abs 1.15e-6 … tol 1.00e-6 PASS` must not read as a failure: the header
        // says the tolerance is on the relative error
        assert!(t.lines().next().unwrap().contains("max rel  tol (max rel)"), "{t}");
    }
}
