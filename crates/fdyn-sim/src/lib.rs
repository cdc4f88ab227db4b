//! Forward dynamics and time integration of DH serial robots.
#![warn(missing_docs)]

mod aba;
mod error;
mod shim;

pub use aba::{AbaWorkspace, aba, aba_supports, aba_unchecked};
pub use error::SimError;
pub use shim::{Motors, RneaOptions};

#[cfg(test)]
mod tests {
    use super::*;
    use dh_model::load_reference;

    fn ref_dir() -> std::path::PathBuf {
        std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/reference")
    }

    #[test]
    fn aba_matches_reference() {
        for entry in std::fs::read_dir(ref_dir()).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_none_or(|e| e != "json") {
                continue;
            }
            let r = load_reference(&path).unwrap();
            let robot = &r.robot;
            let mut ws = AbaWorkspace::new(robot);
            for (k, case) in r.cases.iter().enumerate() {
                let qdd = aba(robot, &mut ws, &case.q, &case.qd, &case.tau_in, RneaOptions::RIGID).unwrap();
                let want = case.vector("qdd_fd_rigid").unwrap();
                let scale = 1.0 + want.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                let err = qdd.iter().zip(want).fold(0.0f64, |m, (a, b)| m.max((a - b).abs())) / scale;
                assert!(err < 1e-10, "{} case {k} rigid: {err:e} {qdd:?} vs {want:?}", path.display());
                if aba_supports(robot, RneaOptions::FULL) && !robot.has_rotor_coupling() {
                    let qdd = aba(robot, &mut ws, &case.q, &case.qd, &case.tau_in, RneaOptions::FULL).unwrap();
                    let want = case.vector("qdd_fd").unwrap();
                    let scale = 1.0 + want.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                    let err = qdd.iter().zip(want).fold(0.0f64, |m, (a, b)| m.max((a - b).abs())) / scale;
                    assert!(err < 1e-10, "{} case {k} full: {err:e}", path.display());
                }
            }
        }
    }
}
