//! Every quantity of every shared reference file (roboticstoolbox-python 1.5.0 and
//! pinocchio 4.1.0, rotor quantities cross-checked by Lagrange's equations), every case.

use dh_model::{ReferenceCase, ReferenceFile, load_reference};
use rnea_dynamics::{
    DynamicsWorkspace, Motors, RneaOptions, aba, aba_supports, coriolis_torques, crba, gravity_torques, kinetic_energy,
    mass_matrix_rnea, rnea,
};

const TOL: f64 = 1e-10;

fn files() -> Vec<(String, ReferenceFile)> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/reference");
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    v.sort();
    assert_eq!(v.len(), 8);
    v.into_iter()
        .map(|p| (p.file_stem().unwrap().to_string_lossy().into_owned(), load_reference(&p).unwrap()))
        .collect()
}

/// max|a − b| / (1 + max|b|)
fn rel(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / (1.0 + scale)
}

fn rows(m: linalg::MatRef<'_>) -> Vec<f64> {
    (0..m.nrows()).flat_map(|i| (0..m.ncols()).map(move |j| m[(i, j)])).collect()
}

fn check(name: &str, k: usize, what: &str, got: &[f64], want: &[f64]) {
    let e = rel(got, want);
    assert!(e < TOL, "{name} case {k} {what}: rel diff {e:e}\n got  {got:?}\n want {want:?}");
}

fn each_case(mut f: impl FnMut(&str, usize, &dh_model::Robot, &mut DynamicsWorkspace, &ReferenceCase)) {
    for (name, r) in files() {
        let mut ws = DynamicsWorkspace::new(&r.robot);
        for (k, c) in r.cases.iter().enumerate() {
            f(&name, k, &r.robot, &mut ws, c);
        }
    }
}

#[test]
fn tau_and_tau_rigid() {
    each_case(|name, k, robot, ws, c| {
        let t = rnea(robot, ws, &c.q, &c.qd, &c.qdd, RneaOptions::FULL).unwrap();
        check(name, k, "tau", t, c.vector("tau").unwrap());
        let t = rnea(robot, ws, &c.q, &c.qd, &c.qdd, RneaOptions::RIGID).unwrap();
        check(name, k, "tau_rigid", t, c.vector("tau_rigid").unwrap());
    });
}

#[test]
fn gravity_and_coriolis_torques() {
    each_case(|name, k, robot, ws, c| {
        let g = gravity_torques(robot, ws, &c.q, Motors::Model).unwrap();
        check(name, k, "gravity_torque", g, c.vector("gravity_torque").unwrap());
        let h = coriolis_torques(robot, ws, &c.q, &c.qd, Motors::Model).unwrap();
        check(name, k, "coriolis_torque", h, c.vector("coriolis_torque").unwrap());
    });
}

#[test]
fn mass_matrices_from_rnea_columns() {
    each_case(|name, k, robot, ws, c| {
        let m = rows(mass_matrix_rnea(robot, ws, &c.q, Motors::Model).unwrap());
        let want: Vec<f64> = c.matrix("M").unwrap().iter().flatten().copied().collect();
        check(name, k, "M", &m, &want);
        let m = rows(mass_matrix_rnea(robot, ws, &c.q, Motors::None).unwrap());
        let want: Vec<f64> = c.matrix("M_rigid").unwrap().iter().flatten().copied().collect();
        check(name, k, "M_rigid", &m, &want);
    });
}

#[test]
fn mass_matrices_by_crba() {
    each_case(|name, k, robot, ws, c| {
        let m = rows(crba(robot, ws, &c.q, Motors::Model).unwrap());
        let want: Vec<f64> = c.matrix("M").unwrap().iter().flatten().copied().collect();
        check(name, k, "M (crba)", &m, &want);
        let m = rows(crba(robot, ws, &c.q, Motors::None).unwrap());
        let want: Vec<f64> = c.matrix("M_rigid").unwrap().iter().flatten().copied().collect();
        check(name, k, "M_rigid (crba)", &m, &want);
    });
}

#[test]
fn kinetic_energy_where_present() {
    let mut seen = 0;
    each_case(|name, k, robot, ws, c| {
        if let Some(want) = c.scalar("kinetic_energy") {
            let t = kinetic_energy(robot, ws, &c.q, &c.qd, Motors::Model).unwrap();
            check(name, k, "kinetic_energy", &[t], &[want]);
            seen += 1;
        }
    });
    assert_eq!(seen, 60, "three rotor files of 20 cases");
}

#[test]
fn aba_matches_qdd_fd_and_qdd_fd_rigid() {
    let (mut full, mut refused) = (0, 0);
    each_case(|name, k, robot, ws, c| {
        for (opts, key) in [(RneaOptions::RIGID, "qdd_fd_rigid"), (RneaOptions::FULL, "qdd_fd")] {
            match aba(robot, ws, &c.q, &c.qd, &c.tau_in, opts) {
                Ok(qdd) => {
                    check(name, k, key, qdd, c.vector(key).unwrap());
                    full += usize::from(key == "qdd_fd");
                }
                Err(e) => {
                    assert!(!aba_supports(robot, opts), "{name} case {k} {key}: {e}");
                    refused += 1;
                }
            }
        }
    });
    assert!(full > 0 && refused > 0, "{full} {refused}");
}
