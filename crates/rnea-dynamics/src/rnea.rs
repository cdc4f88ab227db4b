//! Recursive Newton–Euler inverse dynamics in local DH link frames (Siciliano, Sciavicco,
//! Villani, Oriolo, *Robotics: Modelling, Planning and Control*, 2009, §7.5, with the
//! rotors of §7.5 and the ROTORS paragraph of the reference data).

use dh_model::Robot;
use linalg::{DMat3, DVec3};

use crate::{DynamicsError, DynamicsWorkspace, Motors, RneaOptions};

/// An external wrench at the end effector: what the end effector exerts **on the
/// environment** (Siciliano's f_{n+1}, μ_{n+1}), in the world frame, the moment about the
/// tool-frame origin. It adds `Jᵀ·[force; moment]` to the joint torques, J the geometric
/// Jacobian of the tool-frame origin in the world frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EndEffectorWrench {
    /// Force (N), world frame.
    pub force: DVec3,
    /// Moment (N·m) about the tool-frame origin, world frame.
    pub moment: DVec3,
}

/// Inverse dynamics τ = M(q)·q̈ + C(q,q̇)·q̇ + g(q) + τ_f(q̇) by the recursive Newton–Euler
/// algorithm (Siciliano et al. 2009, §7.5): a forward pass base → tip of link angular
/// velocities, angular accelerations and origin accelerations with ω₀ = ω̇₀ = 0 and
/// p̈₀ = −g (the robot's gravity, world frame, when `opts.gravity`), then a backward pass
/// tip → base of the forces and moments across the joints with zero end-effector wrench.
///
/// All quantities live in the local link frames; sin/cos of θ are taken once per joint.
/// Rotors (`opts.motors = Motors::Model`): the reflected inertia adds G²·Jm·q̈_i; rotor masses
/// are point masses on the carrying link i−1; in the full rotor model rotor i spins at
/// `s_i = z_mi·ω_{i−1} + G_i·q̇_i` and adds `Jm_i·(ṡ_i·z_mi + s_i·ω_{i−1} × z_mi)` to the
/// moment balance of link i−1 and `G_i·Jm_i·ṡ_i` to τ_i. Friction (`opts.friction`): the
/// joints' link-side law `(G²·B + B_link)·q̇ + Tc(q̇)`, added to τ.
///
/// `q` (rad or m), `qd` (rad/s or m/s), `qdd` (rad/s² or m/s²): length `robot.dof()`. The
/// result (N·m or N, length n) lands in the workspace ([`DynamicsWorkspace::tau`]); the
/// joint reactions of the backward pass are in [`DynamicsWorkspace::joint_forces`] and
/// [`DynamicsWorkspace::joint_moments`].
///
/// # Errors
/// [`DynamicsError::Input`] if a vector has the wrong length or a NaN/∞, or if `ws` was built
/// for another robot size.
pub fn rnea<'w>(
    robot: &Robot,
    ws: &'w mut DynamicsWorkspace,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    opts: RneaOptions,
) -> Result<&'w [f64], DynamicsError> {
    check3(robot, ws, q, qd, qdd)?;
    Ok(rnea_unchecked(robot, ws, q, qd, qdd, opts))
}

/// [`rnea`] without the input checks, for hot loops whose inputs are known to be valid.
/// Wrong lengths panic (index out of bounds); NaN propagates.
pub fn rnea_unchecked<'w>(
    robot: &Robot,
    ws: &'w mut DynamicsWorkspace,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    opts: RneaOptions,
) -> &'w [f64] {
    ws.update_steps(q);
    pass(robot, ws, qd, qdd, opts, None);
    &ws.tau
}

/// [`rnea`] with an external wrench at the end effector ([`EndEffectorWrench`]):
/// `τ = rnea(q, q̇, q̈) + Jᵀ·[force; moment]`.
///
/// # Errors
/// As [`rnea`]; [`DynamicsError::Input`] (`what = "wrench"`, index 0–5 in the order force,
/// moment) if the wrench has a NaN/∞.
pub fn rnea_with_wrench<'w>(
    robot: &Robot,
    ws: &'w mut DynamicsWorkspace,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    opts: RneaOptions,
    wrench: &EndEffectorWrench,
) -> Result<&'w [f64], DynamicsError> {
    check3(robot, ws, q, qd, qdd)?;
    let (fw, mw) = (wrench.force, wrench.moment);
    linalg::check_finite("wrench", &[fw.x, fw.y, fw.z, mw.x, mw.y, mw.z])?;
    ws.update_steps(q);
    // orientation of frame {n} in the world (composed from the workspace's DH steps) and the
    // tool origin in {n}
    let (rot, _) = frame_pose(robot, ws, ws.n);
    let rt = rot.transpose();
    let f = rt * wrench.force;
    let n = rt * wrench.moment + robot.tool().translation.cross(f);
    pass(robot, ws, qd, qdd, opts, Some((f, n)));
    Ok(&ws.tau)
}

/// Bias torques τ′ = C(q,q̇)·q̇ + g(q) (+ friction, per `opts`): [`rnea`] with q̈ = 0.
///
/// # Errors
/// As [`rnea`].
pub fn bias_torques<'w>(
    robot: &Robot,
    ws: &'w mut DynamicsWorkspace,
    q: &[f64],
    qd: &[f64],
    opts: RneaOptions,
) -> Result<&'w [f64], DynamicsError> {
    ws.check_robot(robot)?;
    robot.check_vector("q", q)?;
    robot.check_vector("qd", qd)?;
    Ok(bias_torques_unchecked(robot, ws, q, qd, opts))
}

/// [`bias_torques`] without the input checks.
pub fn bias_torques_unchecked<'w>(
    robot: &Robot,
    ws: &'w mut DynamicsWorkspace,
    q: &[f64],
    qd: &[f64],
    opts: RneaOptions,
) -> &'w [f64] {
    ws.update_steps(q);
    let zeros = std::mem::take(&mut ws.zeros);
    pass(robot, ws, qd, &zeros, opts, None);
    ws.zeros = zeros;
    &ws.tau
}

/// Gravity torques g(q) = τ(q, 0, 0) without friction (N·m or N, length n): what holds the
/// arm static, from the link masses and (`motors = Motors::Model`) the rotor masses.
///
/// # Errors
/// As [`rnea`].
pub fn gravity_torques<'w>(
    robot: &Robot,
    ws: &'w mut DynamicsWorkspace,
    q: &[f64],
    motors: Motors,
) -> Result<&'w [f64], DynamicsError> {
    ws.check_robot(robot)?;
    robot.check_vector("q", q)?;
    ws.update_steps(q);
    let zeros = std::mem::take(&mut ws.zeros);
    pass(robot, ws, &zeros, &zeros, RneaOptions { gravity: true, friction: false, motors }, None);
    ws.zeros = zeros;
    Ok(&ws.tau)
}

/// Coriolis and centrifugal torques C(q,q̇)·q̇ = τ(q, q̇, 0) without gravity and friction
/// (length n); with `Motors::Model` the rotor masses and, in the full rotor model, the rotor
/// gyroscopic terms are included.
///
/// # Errors
/// As [`rnea`].
pub fn coriolis_torques<'w>(
    robot: &Robot,
    ws: &'w mut DynamicsWorkspace,
    q: &[f64],
    qd: &[f64],
    motors: Motors,
) -> Result<&'w [f64], DynamicsError> {
    bias_torques(robot, ws, q, qd, RneaOptions { gravity: false, friction: false, motors })
}

/// Frame {k} in the world frame (rotation, origin) from the DH steps already in `ws.steps`,
/// base transform included (k = 0: the base).
fn frame_pose(robot: &Robot, ws: &DynamicsWorkspace, k: usize) -> (DMat3, DVec3) {
    let base = robot.base();
    let start = (base.matrix3, base.translation);
    let steps = &ws.steps[..k];
    if ws.modified {
        steps.iter().fold(start, |(rot, org), s| s.pose::<true>(&rot, org))
    } else {
        steps.iter().fold(start, |(rot, org), s| s.pose::<false>(&rot, org))
    }
}

fn check3(robot: &Robot, ws: &DynamicsWorkspace, q: &[f64], qd: &[f64], qdd: &[f64]) -> Result<(), DynamicsError> {
    ws.check_robot(robot)?;
    robot.check_vector("q", q)?;
    robot.check_vector("qd", qd)?;
    robot.check_vector("qdd", qdd)?;
    Ok(())
}

/// The recursion at the steps already in `ws.steps`; result in `ws.tau`.
pub(crate) fn pass(
    robot: &Robot,
    ws: &mut DynamicsWorkspace,
    qd: &[f64],
    qdd: &[f64],
    opts: RneaOptions,
    ext: Option<(DVec3, DVec3)>,
) {
    if ws.modified {
        pass_conv::<true>(robot, ws, qd, qdd, opts, ext);
    } else {
        pass_conv::<false>(robot, ws, qd, qdd, opts, ext);
    }
}

fn pass_conv<const MODIFIED: bool>(
    robot: &Robot,
    ws: &mut DynamicsWorkspace,
    qd: &[f64],
    qdd: &[f64],
    opts: RneaOptions,
    ext: Option<(DVec3, DVec3)>,
) {
    let n = ws.n;
    let model = opts.motors == Motors::Model;
    let spin = model && ws.any_rotor_coupled;
    let DynamicsWorkspace {
        joints,
        rigid,
        with_rotors,
        steps,
        link_force,
        link_moment,
        joint_force,
        joint_moment,
        tau,
        ..
    } = ws;
    let bodies = if model { &with_rotors[..n] } else { &rigid[..n] };
    let (joints, steps, qd, qdd, tau) = (&joints[..n], &steps[..n], &qd[..n], &qdd[..n], &mut tau[..n]);
    let (link_force, link_moment) = (&mut link_force[..n], &mut link_moment[..n]);

    // joint-local terms: reflected rotor inertia and friction
    match (model, opts.friction) {
        (false, false) => tau.fill(0.0),
        (true, false) => {
            for ((t, j), &a) in tau.iter_mut().zip(joints).zip(qdd) {
                *t = j.reflected * a;
            }
        }
        (m, true) => {
            for ((t, j), (&v, &a)) in tau.iter_mut().zip(joints).zip(qd.iter().zip(qdd)) {
                let r = if m { j.reflected * a } else { 0.0 };
                // Tc⁺ for q̇ > 0, Tc⁻ for q̇ < 0, 0 at rest; branch-free (random signs would
                // defeat the branch predictor), exactly the value of the branching form
                let c = f64::from(u8::from(v > 0.0)) * j.coulomb[0] + f64::from(u8::from(v < 0.0)) * j.coulomb[1];
                *t = r + (j.viscous * v + c);
            }
        }
    }

    // forward pass (products with the zeros of e_z written out): ω, ω̇ of link i and the acceleration of the origin of {i}, in frame {i}
    let mut w = DVec3::ZERO;
    let mut dw = DVec3::ZERO;
    let mut acc = if opts.gravity { -(robot.base().matrix3.transpose() * robot.gravity()) } else { DVec3::ZERO };
    for i in 0..n {
        let (s, j, b) = (&steps[i], &joints[i], &bodies[i]);
        let (v, a) = (qd[i], qdd[i]);
        if MODIFIED {
            let r = s.r;
            let ap = acc + dw.cross(r) + w.cross(w.cross(r));
            let wr = s.rot_t::<true>(w);
            dw = s.rot_t::<true>(dw);
            acc = s.rot_t::<true>(ap);
            if j.revolute {
                w = DVec3::new(wr.x, wr.y, wr.z + v);
                dw += DVec3::new(wr.y * v, -wr.x * v, a);
            } else {
                w = wr;
                let v2 = 2.0 * v;
                acc = DVec3::new(acc.x + w.y * v2, acc.y - w.x * v2, acc.z + a);
            }
        } else {
            let r = s.r;
            if j.revolute {
                let wp = DVec3::new(w.x, w.y, w.z + v);
                let dwp = DVec3::new(dw.x + w.y * v, dw.y - w.x * v, dw.z + a);
                w = s.rot_t::<false>(wp);
                dw = s.rot_t::<false>(dwp);
                acc = s.rot_t::<false>(acc) + dw.cross(r) + w.cross(w.cross(r));
            } else {
                w = s.rot_t::<false>(w);
                dw = s.rot_t::<false>(dw);
                let zi = DVec3::new(0.0, s.sa, s.ca);
                acc = s.rot_t::<false>(DVec3::new(acc.x, acc.y, acc.z + a))
                    + dw.cross(r)
                    + w.cross(w.cross(r))
                    + w.cross(zi) * (2.0 * v);
            }
        }
        // Newton–Euler of body i about the origin of {i}
        let wh = w.cross(b.h);
        let mut nm = b.i_o * dw + w.cross(b.i_o * w) + b.h.cross(acc);
        link_force[i] = acc * b.m + dw.cross(b.h) + w.cross(wh);
        if spin && i + 1 < n {
            let jn = &joints[i + 1];
            if jn.rotor_coupled {
                // rotor i+1 on link i: spin terms beyond its rigid inertia Jm·z·zᵀ (in body i)
                let z = jn.rotor_axis;
                let (vn, an) = (qd[i + 1], qdd[i + 1]);
                let gj = jn.gear * jn.jm;
                nm += (z * an + w.cross(z) * vn) * gj;
                tau[i + 1] += gj * z.dot(dw);
            }
        }
        link_moment[i] = nm;
    }

    // backward pass: wrench of subtree i across joint i
    let (mut fc, mut nc) = ext.unwrap_or((DVec3::ZERO, DVec3::ZERO));
    let (joint_force, joint_moment) = (&mut joint_force[..n], &mut joint_moment[..n]);
    for i in (0..n).rev() {
        let s = &steps[i];
        let f = link_force[i] + fc;
        let m = link_moment[i] + nc;
        if MODIFIED {
            tau[i] += if joints[i].revolute { m.z } else { f.z };
            joint_force[i] = f;
            joint_moment[i] = m;
            (fc, nc) = s.wrench_to_parent::<true>(f, m);
        } else {
            (fc, nc) = s.wrench_to_parent::<false>(f, m);
            tau[i] += if joints[i].revolute { nc.z } else { fc.z };
            joint_force[i] = fc;
            joint_moment[i] = nc;
        }
    }
}
