//! Tests named after what broke.

/// serde_json without `float_roundtrip` parsed 0.10300000000000001 as 0.103, which moved the
/// Panda tool by 1.4e-17 m and would break exact round trips of robot files.
#[test]
fn json_floats_round_trip_exactly() {
    let r = dh_model::Robot::builtin("panda").unwrap();
    assert_eq!(r.tool().translation.z, 0.10300000000000001);
    let file = dh_model::Robot::from_file(serialink_tests::reference_dir().join("panda.json")).unwrap();
    assert_eq!(file.tool().translation.z.to_bits(), 0.10300000000000001f64.to_bits());
}
