//! Built-in robots, loadable by name with [`Robot::builtin`](crate::Robot::builtin).
//!
//! The fixed robots are data: `puma560`, `stanford` and `panda` are robot files under
//! `crates/dh-model/robots/`, in the schema users write, compiled in with `include_str!`; they
//! make exactly the robots of the reference files of the same name (roboticstoolbox-python
//! 1.5.0's DH models), which the tests check number by number. The families are code:
//! [`planar_spec`] gives `planar<N>`, the N-link planar arm of 1 m links (1 ≤ N ≤
//! [`MAX_PLANAR_JOINTS`]; `planar3` is the reference 3-link arm, `planar20` the seed's 20-link
//! arm), and [`pendulum_spec`] the seed's pendulums `pendulum1`/`pendulum3` (the reference
//! files `pendulum1_rotor` and `pendulum3_rotor`, with the friction given link side).

use std::num::IntErrorKind;

use crate::spec::{CoulombSpec, JointSpec, RobotSpec};
use crate::{Convention, ModelError, Robot, RotorModel};

/// Names accepted by [`Robot::builtin`](crate::Robot::builtin), besides any `planar<N>`.
pub const BUILTIN_NAMES: &[&str] = &["puma560", "stanford", "panda", "planar3", "planar20", "pendulum1", "pendulum3"];

/// The names of the built-in robots (besides any `planar<N>`, N ≥ 1).
#[must_use]
pub fn builtin_names() -> &'static [&'static str] {
    BUILTIN_NAMES
}

/// The fixed built-in robots: name and robot-file text (TOML).
const ROBOT_FILES: &[(&str, &str)] = &[
    ("puma560", include_str!("../robots/puma560.toml")),
    ("stanford", include_str!("../robots/stanford.toml")),
    ("panda", include_str!("../robots/panda.toml")),
];

/// The most joints `planar<N>` accepts by name. Larger chains (which only stress memory) can
/// still be built in code with [`planar_spec`].
pub const MAX_PLANAR_JOINTS: usize = 10_000;

/// Parameters of a planar chain of identical revolute links in the x–y plane (standard DH,
/// α = d = 0), gravity along −y.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanarParams {
    /// Link length a (m).
    pub length: f64,
    /// Link mass (kg), centre of mass at the middle of the link.
    pub mass: f64,
    /// Principal moments (kg·m²), inertia diag(I, I, I) about the centre of mass.
    pub inertia: f64,
}

impl Default for PlanarParams {
    /// 1 m, 5 kg, 10 kg·m²: the reference `planar3` arm and the Pinocchio benchmark chains.
    fn default() -> Self {
        Self { length: 1.0, mass: 5.0, inertia: 10.0 }
    }
}

/// Spec of an n-link planar arm. `Robot::builtin("planar<N>")` bounds N by
/// [`MAX_PLANAR_JOINTS`]; here n is the caller's (the spec holds n joints).
#[must_use]
pub fn planar_spec(n: usize, p: PlanarParams) -> RobotSpec {
    let i = p.inertia;
    let joints = (0..n)
        .map(|_| {
            JointSpec::revolute(p.length, 0.0, 0.0).with_inertia(
                p.mass,
                [-p.length / 2.0, 0.0, 0.0],
                [[i, 0.0, 0.0], [0.0, i, 0.0], [0.0, 0.0, i]],
            )
        })
        .collect();
    let mut spec = RobotSpec::new(format!("planar{n}"), Convention::Standard, joints);
    spec.gravity = vec![0.0, -9.81, 0.0];
    spec
}

/// The seed's N-link pendulum: links of L = 2 m, m = 5 kg, I = 10 kg·m² (diagonal) about the
/// centre of mass at the middle, link-side viscous friction 0.05 N·m·s/rad and Coulomb 0.9 N·m,
/// rotors with I_m = 0.005 kg·m², m_m = 5 kg, k_r = 100 in Siciliano's full rotor model,
/// gravity [0, −9.81, 0].
#[must_use]
pub fn pendulum_spec(n: usize) -> RobotSpec {
    let mut spec = planar_spec(n, PlanarParams { length: 2.0, mass: 5.0, inertia: 10.0 });
    spec.name = format!("pendulum{n}");
    spec.rotor_model = RotorModel::Full;
    for j in &mut spec.joints {
        j.motor_inertia = 0.005;
        j.motor_mass = 5.0;
        j.gear_ratio = 100.0;
        j.link_viscous = 0.05;
        j.link_coulomb = CoulombSpec::Symmetric(0.9);
    }
    spec
}

pub(crate) fn by_name(name: &str) -> Result<Robot, ModelError> {
    if let Some((_, text)) = ROBOT_FILES.iter().find(|(n, _)| *n == name) {
        return Robot::from_toml_str(text);
    }
    let spec = match name {
        "pendulum1" => pendulum_spec(1),
        "pendulum3" => pendulum_spec(3),
        _ => match name.strip_prefix("planar").map(str::parse::<usize>) {
            Some(Ok(n @ 1..=MAX_PLANAR_JOINTS)) => planar_spec(n, PlanarParams::default()),
            Some(Ok(0)) | None => return Err(unknown(name)),
            Some(Err(e)) if *e.kind() != IntErrorKind::PosOverflow => return Err(unknown(name)),
            Some(_) => {
                return Err(ModelError::TooManyJoints { name: name.to_string(), max: MAX_PLANAR_JOINTS });
            }
        },
    };
    Robot::new(&spec)
}

fn unknown(name: &str) -> ModelError {
    ModelError::UnknownRobot { name: name.to_string(), known: format!("{}, planar<N>", BUILTIN_NAMES.join(", ")) }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reference(name: &str) -> Robot {
        let path = format!("{}/../../tests/data/reference/{name}.json", env!("CARGO_MANIFEST_DIR"));
        Robot::from_file(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
    }

    /// Every number of a built-in robot file is the reference file's, and nothing else differs:
    /// the robots are equal, and so are their specs with every default filled in.
    #[test]
    fn robot_files_are_the_reference_robots() {
        for (name, text) in ROBOT_FILES {
            let builtin = Robot::builtin(name).unwrap();
            assert_eq!(builtin, Robot::from_toml_str(text).unwrap(), "{name}");
            let file = reference(name);
            assert_eq!(builtin.to_spec(), file.to_spec(), "{name}");
            assert_eq!(builtin, file, "{name}");
            assert!(BUILTIN_NAMES.contains(name), "{name}");
        }
    }

    /// Each file in `robots/` is a built-in, and the robot it names.
    #[test]
    fn every_robot_file_is_listed() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/robots");
        let mut files: Vec<String> =
            std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
        files.sort();
        let mut listed: Vec<String> = ROBOT_FILES.iter().map(|(n, _)| format!("{n}.toml")).collect();
        listed.sort();
        assert_eq!(files, listed);
        for (name, _) in ROBOT_FILES {
            assert_eq!(Robot::builtin(name).unwrap().name(), *name);
        }
    }

    #[test]
    fn planar_count_is_bounded() {
        assert_eq!(Robot::builtin("planar10000").unwrap().dof(), MAX_PLANAR_JOINTS);
        for name in ["planar10001", "planar100000000", "planar18446744073709551615", "planar99999999999999999999999"] {
            let e = Robot::builtin(name).unwrap_err();
            assert_eq!(e, ModelError::TooManyJoints { name: name.to_string(), max: MAX_PLANAR_JOINTS }, "{name}");
            assert!(e.to_string().contains("10000"), "{e}");
        }
        for name in ["planar0", "planar", "planar-3", "planarx"] {
            assert!(matches!(Robot::builtin(name), Err(ModelError::UnknownRobot { .. })), "{name}");
        }
    }
}
