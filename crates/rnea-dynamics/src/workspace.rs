use dh_model::{Convention, Robot};
use linalg::{DVec3, MatRef, V3};

use crate::aba::AbaBuffers;
use crate::spatial::generic::{JointTwist, Step};
use crate::spatial::{Body, rotor_axis, rotor_coupled};
use crate::{CrbaModel, RneaModel};
use crate::{DynamicsError, Motors};

/// Constant data of one joint, taken from the robot once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct JointData {
    pub revolute: bool,
    /// a_i (standard) or Craig's a_{i−1} (modified), m.
    pub a: f64,
    /// The twist α as the spatial layer applies it, its sine and cosine exact where the twist
    /// is special ([`JointTwist::exact`]).
    pub twist: JointTwist,
    /// The DH variable the joint does not move: d (revolute, m) or θ (prismatic, rad).
    pub fixed: f64,
    pub offset: f64,
    /// Gear ratio G.
    pub gear: f64,
    /// Rotor inertia Jm about its spin axis (kg·m², motor side).
    pub jm: f64,
    /// Reflected inertia G²·Jm.
    pub reflected: f64,
    /// Link-side viscous coefficient G²·B + B_link and Coulomb levels [Tc⁺, Tc⁻].
    pub viscous: f64,
    pub coulomb: [f64; 2],
    /// Spin axis of rotor i in the frame of the link carrying it (link i − 1): standard
    /// (0, 0, 1), modified (0, −sin α_i, cos α_i).
    pub rotor_axis: V3<f64>,
    /// Full rotor model and a rotor inertia on a moving link: the rotor's spin couples with
    /// link i − 1's rotation.
    pub rotor_coupled: bool,
}

/// Reusable buffers of the dynamics algorithms for one robot (Model/Data split: the
/// [`Robot`] is the model, this is the data). Built once by [`DynamicsWorkspace::new`];
/// no algorithm allocates afterwards.
///
/// The workspace keeps what it needs of the robot's DH table, link inertias, rotors and
/// friction (the link bodies with their rotors are precomputed here), so it must be used
/// with the robot it was built from; gravity and base are read from the robot on every call.
///
/// # Frames of the readable results
/// Every algorithm works in local link frames. The *joint frame* of joint i is the frame
/// whose z axis is the joint's axis: {i−1} in standard DH, {i} in modified DH. The joint
/// reactions ([`joint_forces`](Self::joint_forces), [`joint_moments`](Self::joint_moments))
/// are the force and moment that link i−1 exerts on link i through joint i (subtree i …
/// n, the end-effector wrench included), expressed in joint i's frame, the moment about
/// that frame's origin. Their z component is the link-side joint torque (revolute) or force
/// (prismatic) of the rigid links; rotor spin terms and friction are added to τ only.
#[derive(Debug, Clone)]
pub struct DynamicsWorkspace {
    pub(crate) n: usize,
    pub(crate) modified: bool,
    pub(crate) joints: Vec<JointData>,
    /// Some rotor adds more than the reflected diagonal: rotor masses on moving links or
    /// coupled full-model rotors.
    pub(crate) coupled: bool,
    /// Some rotor is coupled in the full model (spin terms in the recursion).
    pub(crate) any_rotor_coupled: bool,
    /// The recursive Newton–Euler algorithm's derived data of the robot.
    pub(crate) rnea: RneaModel,
    /// The CRBA's derived data of the robot, rigid links and with the rotors.
    pub(crate) crba_rigid: CrbaModel,
    pub(crate) crba_model: CrbaModel,
    /// DH steps at the last configuration.
    pub(crate) steps: Vec<Step<f64>>,
    /// The RNEA's link forces and moments of its forward pass, 6 per link.
    pub(crate) links: Vec<f64>,
    /// DH offsets d_i at the last configuration (m).
    pub(crate) d: Vec<f64>,
    /// Per link: net force and moment (about the link frame's origin, link frame) of the
    /// forward pass.
    pub(crate) link_force: Vec<V3<f64>>,
    pub(crate) link_moment: Vec<V3<f64>>,
    /// Joint reactions of the last backward pass (see the type's doc).
    pub(crate) joint_force: Vec<DVec3>,
    pub(crate) joint_moment: Vec<DVec3>,
    /// Result of the torque algorithms, length n.
    pub(crate) tau: Vec<f64>,
    /// Scratch joint vectors, length n each.
    pub(crate) zeros: Vec<f64>,
    pub(crate) scratch_a: Vec<f64>,
    pub(crate) scratch_b: Vec<f64>,
    /// DH angles θ of the last [`update_steps`](Self::update_steps) and their sines and
    /// cosines (one vectorised pass, [`linalg::fast_sin_cos_slice`]), length n each.
    pub(crate) theta: Vec<f64>,
    pub(crate) sin_theta: Vec<f64>,
    pub(crate) cos_theta: Vec<f64>,
    /// CRBA of long chains: the joint axes as Plücker lines in the base frame, one run of
    /// length n per coordinate (angular x, y, z, linear x, y, z), 6n.
    pub(crate) axis_lines: Vec<f64>,
    /// Mass matrix (n × n, column-major).
    pub(crate) mass: Vec<f64>,
    /// Coriolis matrix (n × n, column-major).
    pub(crate) coriolis: Vec<f64>,
    /// The articulated-body algorithm's joint frames, bodies and buffers, and its result q̈.
    pub(crate) aba: AbaBuffers,
}

impl DynamicsWorkspace {
    /// Buffers and precomputed link and rotor data for `robot`.
    #[must_use]
    pub fn new(robot: &Robot) -> Self {
        let n = robot.dof();
        let modified = robot.convention() == Convention::Modified;
        let joints: Vec<JointData> = robot
            .joints()
            .iter()
            .enumerate()
            .map(|(i, j)| {
                let d = j.drive();
                JointData {
                    revolute: j.is_revolute(),
                    a: j.a(),
                    twist: JointTwist::exact(j.sin_alpha(), j.cos_alpha()),
                    fixed: if j.is_revolute() { j.d() } else { j.theta() },
                    offset: j.offset(),
                    gear: d.gear_ratio,
                    jm: d.motor_inertia,
                    reflected: j.reflected_inertia(),
                    viscous: j.viscous_link_side(),
                    coulomb: j.coulomb_link_side(),
                    rotor_axis: V3::from_dvec3(rotor_axis(robot, i)),
                    rotor_coupled: rotor_coupled(robot, i),
                }
            })
            .collect();
        let aba = AbaBuffers::new(robot);
        let any_rotor_coupled = joints.iter().any(|j| j.rotor_coupled);
        let coupled = any_rotor_coupled || robot.joints().iter().skip(1).any(|j| j.drive().motor_mass > 0.0);
        Self {
            n,
            modified,
            joints,
            coupled,
            any_rotor_coupled,
            rnea: RneaModel::new(robot),
            crba_rigid: CrbaModel::new(robot, Motors::None),
            crba_model: CrbaModel::new(robot, Motors::Model),
            steps: vec![Step::IDENTITY; n],
            links: vec![0.0; 6 * n],
            d: vec![0.0; n],
            link_force: vec![V3::ZERO; n],
            link_moment: vec![V3::ZERO; n],
            joint_force: vec![DVec3::ZERO; n],
            joint_moment: vec![DVec3::ZERO; n],
            tau: vec![0.0; n],
            zeros: vec![0.0; n],
            scratch_a: vec![0.0; n],
            scratch_b: vec![0.0; n],
            theta: vec![0.0; n],
            sin_theta: vec![0.0; n],
            cos_theta: vec![0.0; n],
            axis_lines: vec![0.0; 6 * n],
            mass: vec![0.0; n * n],
            coriolis: vec![0.0; n * n],
            aba,
        }
    }

    /// Number of joints the workspace was built for.
    #[must_use]
    pub fn dof(&self) -> usize {
        self.n
    }

    /// `true` if the robot's rotors add more than the reflected diagonal G²·Jm (rotor masses
    /// on moving links, or the full rotor model): the rotor-coupled code paths run only then.
    #[must_use]
    pub fn has_rotor_coupling(&self) -> bool {
        self.coupled
    }

    /// Joint torques (N·m) or forces (N) of the last torque computation, length n.
    #[must_use]
    pub fn tau(&self) -> &[f64] {
        &self.tau
    }

    /// Force (N) that link i−1 exerts on link i through joint i, in joint i's frame, after the
    /// last call of the RNEA family ([`rnea`](crate::rnea), [`rnea_with_wrench`](crate::rnea_with_wrench),
    /// [`bias_torques`](crate::bias_torques), [`gravity_torques`](crate::gravity_torques),
    /// [`coriolis_torques`](crate::coriolis_torques); index i = 0..n, 0-based joints; see the
    /// type's doc for the frames).
    #[must_use]
    pub fn joint_forces(&self) -> &[DVec3] {
        &self.joint_force
    }

    /// Moment (N·m) that link i−1 exerts on link i through joint i, about the origin of
    /// joint i's frame, in that frame, after the last call of the RNEA family (as
    /// [`joint_forces`](Self::joint_forces)).
    #[must_use]
    pub fn joint_moments(&self) -> &[DVec3] {
        &self.joint_moment
    }

    /// The mass matrix of the last [`crba`](crate::crba) or
    /// [`mass_matrix_rnea`](crate::mass_matrix_rnea) call (n × n).
    #[must_use]
    pub fn mass_matrix(&self) -> MatRef<'_> {
        MatRef::from_column_major_slice(&self.mass, self.n, self.n)
    }

    /// The Coriolis matrix of the last [`coriolis_matrix`](crate::coriolis_matrix) call.
    #[must_use]
    pub fn coriolis(&self) -> MatRef<'_> {
        MatRef::from_column_major_slice(&self.coriolis, self.n, self.n)
    }

    /// Joint accelerations (rad/s² or m/s²) of the last [`aba`](crate::aba) or
    /// [`aba_unchecked`](crate::aba_unchecked) call, length n.
    #[must_use]
    pub fn qdd(&self) -> &[f64] {
        &self.aba.qdd
    }

    /// The link bodies, link i in frame {i} about its origin: rigid (`Motors::None`) or with
    /// the rotors they carry (`Motors::Model`), derived once in [`RneaModel`].
    pub(crate) fn bodies(&self, motors: Motors) -> &[Body] {
        self.rnea.bodies(motors)
    }

    #[inline]
    pub(crate) fn check_robot(&self, robot: &Robot) -> Result<(), DynamicsError> {
        Ok(linalg::check_workspace(self.n, robot.dof())?)
    }

    /// The checks of every checked algorithm: the workspace serves `robot`, then each named
    /// joint vector in turn has the robot's length and finite entries.
    ///
    /// # Errors
    /// [`DynamicsError::Input`]: the workspace's size, else the first bad vector's.
    #[inline]
    pub(crate) fn check<const K: usize>(
        &self,
        robot: &Robot,
        vectors: [(&'static str, &[f64]); K],
    ) -> Result<(), DynamicsError> {
        self.check_robot(robot)?;
        for (what, v) in vectors {
            robot.check_vector(what, v)?;
        }
        Ok(())
    }

    /// The DH variables at configuration `q`: θ_i, d_i and the sines and cosines of every θ_i,
    /// from one pass of [`linalg::fast_sin_cos_slice`] (bit for bit [`linalg::fast_sin_cos`],
    /// vectorised): what the generic kernels (RNEA, CRBA, ABA) read.
    #[inline]
    pub(crate) fn update_dh(&mut self, q: &[f64]) {
        let Self { joints, theta, sin_theta, cos_theta, d: dv, .. } = self;
        let n = joints.len().min(q.len());
        let (joints, q, theta, dv) = (&joints[..n], &q[..n], &mut theta[..n], &mut dv[..n]);
        for (((t, d), j), &qi) in theta.iter_mut().zip(dv.iter_mut()).zip(joints).zip(q) {
            (*t, *d) = if j.revolute { (qi + j.offset, j.fixed) } else { (j.fixed, qi + j.offset) };
        }
        let (sin_theta, cos_theta) = (&mut sin_theta[..n], &mut cos_theta[..n]);
        linalg::fast_sin_cos_slice(theta, sin_theta, cos_theta);
    }

    /// [`update_dh`](Self::update_dh) and the DH steps (sin/cos of θ, link offsets) at
    /// configuration `q`, for the algorithms on the `f64` spatial layer.
    #[inline]
    pub(crate) fn update_steps(&mut self, q: &[f64]) {
        self.update_dh(q);
        let modified = self.modified;
        let Self { joints, steps, sin_theta, cos_theta, d: dv, .. } = self;
        let n = steps.len().min(q.len());
        for ((((s, &d), j), &st), &ct) in
            steps[..n].iter_mut().zip(&dv[..n]).zip(&joints[..n]).zip(&*sin_theta).zip(&*cos_theta)
        {
            let (sa, ca) = (j.twist.sa, j.twist.ca);
            let r = if modified { V3::new(j.a, -d * sa, d * ca) } else { V3::new(j.a, d * sa, d * ca) };
            *s = Step::new((), st, ct, &j.twist, r);
        }
    }
}
