//! Tests named after what broke.

/// serde_json without `float_roundtrip` parsed 0.10300000000000001 as 0.103, which moved the
/// Panda tool by 1.4e-17 m and would break exact round trips of robot files.
#[test]
fn json_floats_round_trip_exactly() {
    let r = dh_model::Robot::builtin("panda").unwrap();
    assert_eq!(r.tool().translation.z, 0.10300000000000001);
    let file = dh_model::Robot::from_file(test_kit::reference::reference_dir().join("panda.json")).unwrap();
    assert_eq!(file.tool().translation.z.to_bits(), 0.10300000000000001f64.to_bits());
}

/// serde_json reports column 0 for an error at a newline (here a raw newline inside a string);
/// robot-file errors promise 1-based columns.
#[test]
fn json_error_at_a_newline_has_column_one() {
    let e = dh_model::Robot::from_json_str("{\"name\": \"two\nlines\", \"joints\": [{}]}").unwrap_err();
    match e {
        dh_model::ModelError::Parse { line: 2, column, .. } => assert_eq!(column, 1),
        other => panic!("{other:?}"),
    }
}

/// The toml crate's message for a repeated key is only "duplicate key": the error names it.
#[test]
fn toml_duplicate_key_is_named() {
    let e = dh_model::Robot::from_toml_str("[[joints]]\na = 1.0\na = 2.0\n").unwrap_err();
    assert_eq!(e.to_string(), "TOML error at line 3, column 1: duplicate key `a`");
}

/// FK once went through `f64::sin_cos`; `fast_sin_cos_slice` must give the same poses to
/// 1e-15 at the angles where its argument reduction is hardest (multiples of π/2).
#[test]
fn fast_trig_fk_at_multiples_of_half_pi() {
    use std::f64::consts::FRAC_PI_2;
    let puma = dh_model::Robot::builtin("puma560").unwrap();
    let mut ws = kinematics::KinematicsWorkspace::new(&puma);
    for k in -8..=8 {
        let q = [f64::from(k) * FRAC_PI_2; 6];
        let t = *kinematics::forward_kinematics(&puma, &mut ws, &q).unwrap();
        // the same chain with libm's sin/cos
        let mut want = *puma.base();
        for (j, &qi) in puma.joints().iter().zip(&q) {
            let (theta, d) = j.dh_variables(qi);
            want = kinematics::dh_compose(
                &want,
                puma.convention(),
                theta.sin_cos(),
                d,
                j.a(),
                (j.sin_alpha(), j.cos_alpha()),
            );
        }
        want *= *puma.tool();
        assert!(t.abs_diff_eq(want, 1e-15), "k = {k}");
    }
}

/// The mutation fuzz of robot files found that `gear_ratio = 1e308` loaded: every field was
/// finite, but G² overflowed and the link-side viscous coefficient became ∞·0 = NaN.
#[test]
fn huge_gear_ratio_is_rejected_not_nan() {
    let text = "[[joints]]\nmotor_inertia = 0.5\ngear_ratio = 1e308\n";
    let e = dh_model::Robot::from_toml_str(text).unwrap_err();
    assert!(matches!(e, dh_model::ModelError::InvalidParameter { field: "gear_ratio", .. }), "{e}");
    assert!(e.to_string().contains("joint 1"), "{e}");
    // a large but harmless ratio still loads
    assert!(dh_model::Robot::from_toml_str("[[joints]]\nmotor_inertia = 0.5\ngear_ratio = 1e100\n").is_ok());
}
