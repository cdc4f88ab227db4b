//! Bad input: wrong sizes, NaN/∞ with the row and the column, the lowest bad row first.

use batch::{BatchError, BatchModel};
use linalg::InputError;

use crate::support::{all_lanes, states};

fn puma() -> BatchModel {
    BatchModel::builtin("puma560").unwrap()
}

#[test]
fn a_nan_names_its_row_and_column() {
    let m = puma();
    let n = m.dof();
    let rows = 1500;
    let mut s = states(m.robot(), rows, 1);
    s.q[1234 * n + 2] = f64::NAN;
    let mut out = vec![0.0; rows * n];
    let e = batch::rnea(&m, &s.q, &s.qd, &s.qdd, &mut out).unwrap_err();
    assert!(
        matches!(e, BatchError::Input { row: 1234, source: InputError::NonFinite { what: "q", index: 2, .. } }),
        "{e:?}"
    );
    assert_eq!(e.to_string(), "row 1234: `q[2]` is not finite (NaN)");
    // every function checks every argument it reads
    let mut t = vec![0.0; rows * 16];
    assert_eq!(batch::fk(&m, &s.q, &mut t).unwrap_err().row(), Some(1234));
    let mut mm = vec![0.0; rows * n * n];
    assert_eq!(batch::mass_matrix(&m, &s.q, &mut mm).unwrap_err().row(), Some(1234));
    s.q[1234 * n + 2] = 0.0;
    s.qd[17 * n + 5] = f64::INFINITY;
    let e = batch::bias(&m, &s.q, &s.qd, &mut out).unwrap_err();
    assert_eq!(e.to_string(), "row 17: `qd[5]` is not finite (inf)");
    let e = batch::forward_dynamics(&m, &s.q, &s.qd, &s.tau, &mut out).unwrap_err();
    assert_eq!(e.row(), Some(17));
    s.qd[17 * n + 5] = 0.0;
    s.tau[3 * n] = f64::NAN;
    let e = batch::forward_dynamics(&m, &s.q, &s.qd, &s.tau, &mut out).unwrap_err();
    assert_eq!(e.to_string(), "row 3: `tau[0]` is not finite (NaN)");
    s.qdd[n - 1] = f64::NEG_INFINITY;
    let e = batch::rnea_rigid(&m, &s.q, &s.qd, &s.qdd, &mut out).unwrap_err();
    assert_eq!(e.to_string(), "row 0: `qdd[5]` is not finite (-inf)");
}

#[test]
fn the_lowest_bad_row_is_reported_whatever_the_threads() {
    let m = puma();
    let n = m.dof();
    let rows = 4096;
    let mut s = states(m.robot(), rows, 2);
    for row in [4000, 2500, 700, 701] {
        s.q[row * n] = f64::NAN;
    }
    let mut out = vec![0.0; rows * n];
    for _ in 0..5 {
        assert_eq!(batch::gravity(&m, &s.q, &mut out).unwrap_err().row(), Some(700));
    }
}

#[test]
fn wrong_sizes_are_typed_errors() {
    let m = puma();
    let n = m.dof();
    let s = states(m.robot(), 4, 3);
    let mut out = vec![0.0; 4 * n];
    let e = batch::gravity(&m, &s.q[..4 * n - 1], &mut out).unwrap_err();
    assert!(matches!(e, BatchError::Length { what: "q", width: 6, got: 23, rows: None }), "{e:?}");
    assert_eq!(e.to_string(), "`q` has 23 values, not a whole number of rows of 6");
    let e = batch::rnea(&m, &s.q, &s.qd[..3 * n], &s.qdd, &mut out).unwrap_err();
    assert!(matches!(e, BatchError::Length { what: "qd", got: 18, rows: Some(4), width: 6 }), "{e:?}");
    assert_eq!(e.to_string(), "`qd` has 18 values, expected 24 (4 rows of 6)");
    let mut poses = vec![0.0; 3 * 16];
    let e = batch::fk(&m, &s.q, &mut poses).unwrap_err();
    assert!(matches!(e, BatchError::Length { what: "poses", rows: Some(4), width: 16, .. }), "{e:?}");
    let mut poses = vec![0.0; 4 * 16];
    let mut jac = vec![0.0; 4 * 6 * n + 1];
    let e = batch::fk_jacobian(&m, &s.q, &mut poses, &mut jac).unwrap_err();
    assert!(matches!(e, BatchError::Length { what: "jac", .. }), "{e:?}");
    let mut mm = vec![0.0; 4 * n];
    let e = batch::mass_matrix(&m, &s.q, &mut mm).unwrap_err();
    assert!(matches!(e, BatchError::Length { what: "mass", rows: Some(4), width: 36, .. }), "{e:?}");
    assert!(BatchModel::builtin("no-such-robot").is_err());
}

#[test]
fn a_result_that_overflows_is_an_error_naming_its_row() {
    // finite inputs whose torques overflow: q̇ = 1e200 squares past f64::MAX
    for lanes in all_lanes() {
        let m = puma().with_lanes(lanes);
        let n = m.dof();
        let rows = 150;
        let mut s = states(m.robot(), rows, 2);
        s.qd[(rows - 11) * n + 1] = 1e200;
        s.qd[(rows - 3) * n + 1] = 1e200;
        let mut out = vec![0.0; rows * n];
        let e = batch::rnea(&m, &s.q, &s.qd, &s.qdd, &mut out).unwrap_err();
        assert!(matches!(e, BatchError::NonFinite { row, .. } if row == rows - 11), "{lanes:?}: {e:?}");
        assert!(e.to_string().starts_with(&format!("row {}: the result is not finite (entry ", rows - 11)), "{e}");
        assert!(e.to_string().ends_with("): the inputs overflow"), "{e}");
        let e = batch::forward_dynamics(&m, &s.q, &s.qd, &s.tau, &mut out).unwrap_err();
        assert_eq!(e.row(), Some(rows - 11), "{lanes:?}: {e}");
    }
}
