//! The `k` crate (openrr/k, nalgebra) as a peer: `k_fk/<robot>` and `k_jacobian/<robot>` on the
//! robots of `fk`/`fk_jacobian`, each built as a `k` chain from the same DH parameters.
//!
//! A DH row becomes a `k` node whose origin is the constant part of the row and whose joint
//! turns (or slides) about the node's own z axis, since
//! `Rz(q+o)·Tz(d)·Tx(a)·Rx(α) = Rz(q)·[Rz(o)·Tz(d)·Tx(a)·Rx(α)]` (standard DH: the constant
//! part is the next node's origin) and `Tx(a)·Rx(α)·Rz(q+o)·Tz(d) = [Tx(a)·Rx(α)·Rz(o)·Tz(d)]·Rz(q)`
//! (modified DH: this node's origin); prismatic rows alike with Tz(q). Base and tool are the
//! first origin's prefix and a fixed last node.
//!
//! Before anything is timed, every chain's end-effector pose and Jacobian are compared with
//! serialink's at random configurations: they must agree to 1e-12, else the bench panics
//! (a peer that computes something else is no comparison). `cargo test --bench k_peer` runs
//! that check and each benchmark once.

use criterion::{Criterion, criterion_group, criterion_main};
use dh_model::{Convention, JointType, Robot};
use k::nalgebra::{Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use k::{Isometry3, NodeBuilder, SerialChain};
use kinematics::{KinematicsWorkspace, forward_kinematics, jacobian};
use linalg::DAffine3;
use serialink_benches::{BENCH_ROBOTS, robot, states};
use std::hint::black_box;

fn rz(angle: f64) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::identity(), UnitQuaternion::from_axis_angle(&Vector3::z_axis(), angle))
}
fn rx(angle: f64) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::identity(), UnitQuaternion::from_axis_angle(&Vector3::x_axis(), angle))
}
fn tz(d: f64) -> Isometry3<f64> {
    Isometry3::translation(0.0, 0.0, d)
}
fn tx(a: f64) -> Isometry3<f64> {
    Isometry3::translation(a, 0.0, 0.0)
}

fn isometry(t: &DAffine3) -> Isometry3<f64> {
    let m = t.matrix3;
    let r = Matrix3::new(
        m.x_axis.x, m.y_axis.x, m.z_axis.x, m.x_axis.y, m.y_axis.y, m.z_axis.y, m.x_axis.z, m.y_axis.z, m.z_axis.z,
    );
    let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r));
    Isometry3::from_parts(Translation3::new(t.translation.x, t.translation.y, t.translation.z), q)
}

/// The robot as a `k` serial chain: one movable node per joint and a fixed tool node at the end.
fn k_chain(robot: &Robot) -> SerialChain<f64> {
    let mut carry = isometry(robot.base());
    let mut nodes = Vec::with_capacity(robot.dof() + 1);
    for (i, j) in robot.joints().iter().enumerate() {
        // the fixed parts of θ and d: the offset goes to whichever the joint moves
        let (theta0, d0) = match j.kind() {
            JointType::Revolute => (j.offset(), j.d()),
            JointType::Prismatic => (j.theta(), j.offset()),
        };
        let fixed = match robot.convention() {
            Convention::Standard => rz(theta0) * tz(d0) * tx(j.a()) * rx(j.alpha()),
            Convention::Modified => tx(j.a()) * rx(j.alpha()) * rz(theta0) * tz(d0),
        };
        let origin = match robot.convention() {
            Convention::Standard => std::mem::replace(&mut carry, fixed),
            Convention::Modified => std::mem::replace(&mut carry, Isometry3::identity()) * fixed,
        };
        let joint_type = match j.kind() {
            JointType::Revolute => k::JointType::Rotational { axis: Vector3::z_axis() },
            JointType::Prismatic => k::JointType::Linear { axis: Vector3::z_axis() },
        };
        let node = NodeBuilder::new().name(&format!("j{i}")).joint_type(joint_type).origin(origin).into_node();
        if let Some(parent) = nodes.last() {
            node.set_parent(parent);
        }
        nodes.push(node);
    }
    let tool = NodeBuilder::new().name("tool").origin(carry * isometry(robot.tool())).into_node();
    tool.set_parent(nodes.last().expect("a robot has joints"));
    SerialChain::from_end(&tool)
}

fn max_abs_diff(a: impl IntoIterator<Item = f64>, b: impl IntoIterator<Item = f64>) -> f64 {
    a.into_iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

/// Panics unless the `k` chain reproduces serialink's end-effector pose and Jacobian to 1e-12.
fn assert_same_kinematics(name: &str, robot: &Robot, chain: &SerialChain<f64>) {
    let mut ws = KinematicsWorkspace::new(robot);
    for q in states(robot, 99).q.iter().take(20) {
        chain.set_joint_positions_unchecked(q);
        chain.update_transforms();
        let kt = chain.end_transform().to_homogeneous();
        let t = *forward_kinematics(robot, &mut ws, q).expect("valid q");
        let ours = linalg::affine_to_rows(&t);
        let pose =
            max_abs_diff((0..4).flat_map(|r| (0..4).map(move |c| (r, c))).map(|(r, c)| kt[(r, c)]), ours.concat());
        let kj = k::jacobian(chain);
        let j = jacobian(robot, &mut ws, q).expect("valid q");
        let n = robot.dof();
        let jac = max_abs_diff(
            (0..6).flat_map(|r| (0..n).map(move |c| (r, c))).map(|(r, c)| kj[(r, c)]),
            (0..6).flat_map(|r| (0..n).map(move |c| j[(r, c)])),
        );
        assert!(
            pose <= 1e-12 && jac <= 1e-12,
            "{name}: the k chain disagrees with serialink (pose {pose:e}, Jacobian {jac:e}): the comparison would be meaningless"
        );
    }
}

fn bench(c: &mut Criterion) {
    let chains: Vec<_> = BENCH_ROBOTS
        .iter()
        .map(|name| {
            let r = robot(name);
            let chain = k_chain(&r);
            assert_same_kinematics(name, &r, &chain);
            (*name, r, chain)
        })
        .collect();

    let mut fk = c.benchmark_group("k_fk");
    for (name, r, chain) in &chains {
        let s = states(r, 1);
        let mut i = 0;
        fk.bench_function(*name, |b| {
            b.iter(|| {
                i = (i + 1) % s.q.len();
                chain.set_joint_positions_unchecked(black_box(&s.q[i]));
                black_box(chain.update_transforms());
            });
        });
    }
    fk.finish();

    let mut fj = c.benchmark_group("k_jacobian");
    for (name, r, chain) in &chains {
        let s = states(r, 1);
        let mut i = 0;
        fj.bench_function(*name, |b| {
            b.iter(|| {
                i = (i + 1) % s.q.len();
                chain.set_joint_positions_unchecked(black_box(&s.q[i]));
                black_box(k::jacobian(chain));
            });
        });
    }
    fj.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
