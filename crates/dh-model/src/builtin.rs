//! Built-in robots, loadable by name with [`Robot::builtin`](crate::Robot::builtin).
//!
//! `puma560`, `stanford` and `panda` carry exactly the parameters of the reference files of the
//! same name (roboticstoolbox-python 1.5.0's DH models); `planar3` is the reference 3-link arm,
//! `planar<N>` the N-link planar arm of 1 m links (`planar20` is the seed's 20-link arm), and
//! `pendulum1`/`pendulum3` the seed's pendulums (the reference files `pendulum1_rotor` and
//! `pendulum3_rotor`).

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};

use crate::spec::{CoulombSpec, JointSpec, RobotSpec};
use crate::{Convention, ModelError, Robot, RotorModel};

/// Names accepted by [`Robot::builtin`](crate::Robot::builtin), besides any `planar<N>`.
pub const BUILTIN_NAMES: &[&str] = &["puma560", "stanford", "panda", "planar3", "planar20", "pendulum1", "pendulum3"];

/// The names of the built-in robots (besides any `planar<N>`, N ≥ 1).
#[must_use]
pub fn builtin_names() -> &'static [&'static str] {
    BUILTIN_NAMES
}

fn drive(mut j: JointSpec, motor_inertia: f64, gear_ratio: f64, viscous: f64, tc_pos: f64, tc_neg: f64) -> JointSpec {
    j.motor_inertia = motor_inertia;
    j.gear_ratio = gear_ratio;
    j.viscous = viscous;
    j.coulomb = CoulombSpec::Pair(vec![tc_pos, tc_neg]);
    j
}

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

/// Spec of an n-link planar arm.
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
    let spec = match name {
        "puma560" => puma560(),
        "stanford" => stanford(),
        "panda" => panda(),
        "pendulum1" => pendulum_spec(1),
        "pendulum3" => pendulum_spec(3),
        _ => match name.strip_prefix("planar").and_then(|n| n.parse::<usize>().ok()) {
            Some(n) if n >= 1 => planar_spec(n, PlanarParams::default()),
            _ => {
                return Err(ModelError::UnknownRobot {
                    name: name.to_string(),
                    known: format!("{}, planar<N>", BUILTIN_NAMES.join(", ")),
                });
            }
        },
    };
    Robot::new(&spec)
}

/// `puma560`: RTB models.DH.Puma560: standard DH, full dynamics including motor inertia, negative gear ratios on joints 1 and 3, viscous and asymmetric Coulomb friction. Link 1 has zero mass and inertia diag(0, 0.35, 0) (RTB's values; not a physically realizable inertia tensor).
pub(crate) fn puma560() -> RobotSpec {
    let joints = vec![
        drive(
            JointSpec::revolute(0.0, FRAC_PI_2, 0.6718299999999999)
                .with_inertia(0.0, [0.0, 0.0, 0.0], [[0.0, 0.0, 0.0], [0.0, 0.35, 0.0], [0.0, 0.0, 0.0]])
                .with_limits(-2.792526803190927, 2.792526803190927),
            0.0002,
            -62.6111,
            0.00148,
            0.395,
            -0.435,
        ),
        drive(
            JointSpec::revolute(0.4318, 0.0, 0.0)
                .with_inertia(17.4, [-0.3638, 0.006, 0.2275], [[0.13, 0.0, 0.0], [0.0, 0.524, 0.0], [0.0, 0.0, 0.539]])
                .with_limits(-FRAC_PI_4, 3.9269908169872414),
            0.0002,
            107.815,
            0.000817,
            0.126,
            -0.071,
        ),
        drive(
            JointSpec::revolute(0.0203, -FRAC_PI_2, 0.15005)
                .with_inertia(4.8, [-0.0203, -0.0141, 0.07], [[0.066, 0.0, 0.0], [0.0, 0.086, 0.0], [0.0, 0.0, 0.0125]])
                .with_limits(-3.9269908169872414, FRAC_PI_4),
            0.0002,
            -53.7063,
            0.00138,
            0.132,
            -0.105,
        ),
        drive(
            JointSpec::revolute(0.0, FRAC_PI_2, 0.4318)
                .with_inertia(0.82, [0.0, 0.019, 0.0], [[0.0018, 0.0, 0.0], [0.0, 0.0013, 0.0], [0.0, 0.0, 0.0018]])
                .with_limits(-1.9198621771937625, 2.9670597283903604),
            3.3e-05,
            76.0364,
            7.12e-05,
            0.0112,
            -0.0169,
        ),
        drive(
            JointSpec::revolute(0.0, -FRAC_PI_2, 0.0)
                .with_inertia(0.34, [0.0, 0.0, 0.0], [[0.0003, 0.0, 0.0], [0.0, 0.0004, 0.0], [0.0, 0.0, 0.0003]])
                .with_limits(-1.7453292519943295, 1.7453292519943295),
            3.3e-05,
            71.923,
            8.26e-05,
            0.00926,
            -0.0145,
        ),
        drive(
            JointSpec::revolute(0.0, 0.0, 0.0)
                .with_inertia(0.09, [0.0, 0.0, 0.032], [[0.00015, 0.0, 0.0], [0.0, 0.00015, 0.0], [0.0, 0.0, 4e-05]])
                .with_limits(-4.642575810304916, 4.642575810304916),
            3.3e-05,
            76.686,
            3.67e-05,
            0.00396,
            -0.0105,
        ),
    ];
    let mut spec = RobotSpec::new("puma560", Convention::Standard, joints);
    spec.gravity = vec![0.0, 0.0, -9.81];
    spec
}

/// `stanford`: RTB models.DH.Stanford: standard DH, joint 3 prismatic, motor inertia with G=1, no friction.
pub(crate) fn stanford() -> RobotSpec {
    let joints = vec![
        drive(
            JointSpec::revolute(0.0, -FRAC_PI_2, 0.412)
                .with_inertia(9.29, [0.0, 0.0175, -0.1105], [[0.276, 0.0, 0.0], [0.0, 0.255, 0.0], [0.0, 0.0, 0.071]])
                .with_limits(-2.9670597283903604, 2.9670597283903604),
            0.953,
            1.0,
            0.0,
            0.0,
            0.0,
        ),
        drive(
            JointSpec::revolute(0.0, FRAC_PI_2, 0.154)
                .with_inertia(5.01, [0.0, -1.054, 0.0], [[0.108, 0.0, 0.0], [0.0, 0.018, 0.0], [0.0, 0.0, 0.1]])
                .with_limits(-2.9670597283903604, 2.9670597283903604),
            2.193,
            1.0,
            0.0,
            0.0,
            0.0,
        ),
        drive(
            JointSpec::prismatic(0.0203, 0.0, -FRAC_PI_2)
                .with_inertia(4.25, [0.0, 0.0, -6.447], [[2.51, 0.0, 0.0], [0.0, 2.51, 0.0], [0.0, 0.0, 0.006]])
                .with_limits(0.30479999999999996, 1.27),
            0.782,
            1.0,
            0.0,
            0.0,
            0.0,
        ),
        drive(
            JointSpec::revolute(0.0, -FRAC_PI_2, 0.0)
                .with_inertia(1.08, [0.0, 0.092, -0.054], [[0.002, 0.0, 0.0], [0.0, 0.001, 0.0], [0.0, 0.0, 0.001]])
                .with_limits(-2.9670597283903604, 2.9670597283903604),
            0.106,
            1.0,
            0.0,
            0.0,
            0.0,
        ),
        drive(
            JointSpec::revolute(0.0, FRAC_PI_2, 0.0)
                .with_inertia(0.63, [0.0, 0.566, 0.003], [[0.003, 0.0, 0.0], [0.0, 0.0004, 0.0], [0.0, 0.0, 0.0]])
                .with_limits(-FRAC_PI_2, FRAC_PI_2),
            0.097,
            1.0,
            0.0,
            0.0,
            0.0,
        ),
        drive(
            JointSpec::revolute(0.0, 0.0, 0.0)
                .with_inertia(0.51, [0.0, 0.0, 1.554], [[0.013, 0.0, 0.0], [0.0, 0.013, 0.0], [0.0, 0.0, 0.0003]])
                .with_limits(-2.9670597283903604, 2.9670597283903604),
            0.02,
            1.0,
            0.0,
            0.0,
            0.0,
        ),
    ];
    let mut spec = RobotSpec::new("stanford", Convention::Standard, joints);
    spec.gravity = vec![0.0, 0.0, -9.81];
    spec
}

/// `panda`: RTB models.DH.Panda: modified DH, RTB's link masses/centres of mass/inertias, no motor inertia or friction, tool = Tz(0.103)*Rz(-pi/4) (included in T and J).
// The tool rotation is written exactly as the reference file has it (cos and sin of π/4 as
// computed there), not as the nearest constant.
#[allow(clippy::approx_constant)]
pub(crate) fn panda() -> RobotSpec {
    let joints = vec![
        drive(
            JointSpec::revolute(0.0, 0.0, 0.333)
                .with_inertia(
                    4.970684,
                    [0.003875, 0.002081, 0.0],
                    [[0.70337, -0.000139, 0.006772], [-0.000139, 0.70661, 0.019169], [0.006772, 0.019169, 0.009117]],
                )
                .with_limits(-2.8973, 2.8973),
            0.0,
            1.0,
            0.0,
            0.0,
            0.0,
        ),
        drive(
            JointSpec::revolute(0.0, -FRAC_PI_2, 0.0)
                .with_inertia(
                    0.646926,
                    [-0.003141, -0.02872, 0.003495],
                    [[0.007962, -0.003925, 0.010254], [-0.003925, 0.02811, 0.000704], [0.010254, 0.000704, 0.025995]],
                )
                .with_limits(-1.7628, 1.7628),
            0.0,
            1.0,
            0.0,
            0.0,
            0.0,
        ),
        drive(
            JointSpec::revolute(0.0, FRAC_PI_2, 0.316)
                .with_inertia(
                    3.228604,
                    [0.027518, 0.039252, -0.066502],
                    [
                        [0.037242, -0.004761, -0.011396],
                        [-0.004761, 0.036155, -0.012805],
                        [-0.011396, -0.012805, 0.01083],
                    ],
                )
                .with_limits(-2.8973, 2.8973),
            0.0,
            1.0,
            0.0,
            0.0,
            0.0,
        ),
        drive(
            JointSpec::revolute(0.0825, FRAC_PI_2, 0.0)
                .with_inertia(
                    3.587895,
                    [-0.05317, 0.104419, 0.027454],
                    [[0.025853, 0.007796, -0.001332], [0.007796, 0.019552, 0.008641], [-0.001332, 0.008641, 0.028323]],
                )
                .with_limits(-3.0718, -0.0698),
            0.0,
            1.0,
            0.0,
            0.0,
            0.0,
        ),
        drive(
            JointSpec::revolute(-0.0825, -FRAC_PI_2, 0.384)
                .with_inertia(
                    1.225946,
                    [-0.011953, 0.041065, -0.038437],
                    [
                        [0.035549, -0.002117, -0.004037],
                        [-0.002117, 0.029474, 0.000229],
                        [-0.004037, 0.000229, 0.008627],
                    ],
                )
                .with_limits(-2.8973, 2.8973),
            0.0,
            1.0,
            0.0,
            0.0,
            0.0,
        ),
        drive(
            JointSpec::revolute(0.0, FRAC_PI_2, 0.0)
                .with_inertia(
                    1.666555,
                    [0.060149, -0.014117, -0.010517],
                    [[0.001964, 0.000109, -0.001158], [0.000109, 0.004354, 0.000341], [-0.001158, 0.000341, 0.005433]],
                )
                .with_limits(-0.0175, 3.7525),
            0.0,
            1.0,
            0.0,
            0.0,
            0.0,
        ),
        drive(
            JointSpec::revolute(0.088, FRAC_PI_2, 0.107)
                .with_inertia(
                    0.735522,
                    [0.010517, -0.004252, -0.045403],
                    [
                        [0.012516, -0.000428, -0.001196],
                        [-0.000428, 0.010027, -0.000741],
                        [-0.001196, -0.000741, 0.004815],
                    ],
                )
                .with_limits(-2.8973, 2.8973),
            0.0,
            1.0,
            0.0,
            0.0,
            0.0,
        ),
    ];
    let mut spec = RobotSpec::new("panda", Convention::Modified, joints);
    spec.gravity = vec![0.0, 0.0, -9.81];
    spec.tool = Some(vec![
        vec![0.7071067811865476, 0.7071067811865475, 0.0, 0.0],
        vec![-0.7071067811865475, 0.7071067811865476, 0.0, 0.0],
        vec![0.0, 0.0, 1.0, 0.10300000000000001],
        vec![0.0, 0.0, 0.0, 1.0],
    ]);
    spec
}
