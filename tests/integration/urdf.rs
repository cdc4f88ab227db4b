//! URDF across crates: the URDF reference files (Pinocchio straight from the XML) through the
//! DH extraction, every quantity, both conventions; round trips DH → URDF → DH and
//! URDF → DH → URDF → DH; random URDF chains against a direct evaluation of the XML.

use dh_model::{Convention, ReferenceCase, Robot, RotorModel, UrdfOptions, load_reference};
use kinematics::{KinematicsWorkspace, forward_kinematics, jacobian};
use linalg::{DAffine3, DMat3, DVec3, affine_to_rows};
use proptest::prelude::*;
use proptest::test_runner::Config;
use rnea_dynamics::{
    DynamicsWorkspace, FdMethod, FdWorkspace, Motors, RneaOptions, crba, forward_dynamics, friction_torques,
};
use test_kit::max_rel_err as rel_diff;
use test_kit::quantity::{Checked, Evaluator, Tol, ways};
use test_kit::reference::reference_files;
use test_kit::urdf::{URDF_QUANTITIES, UrdfReference, urdf_dir, urdf_references};
use test_kit::{SplitMix64, random_configuration, random_vector};

const CONVENTIONS: [Convention; 2] = [Convention::Standard, Convention::Modified];

fn flat(m: linalg::MatRef<'_>) -> Vec<f64> {
    (0..m.nrows()).flat_map(|i| (0..m.ncols()).map(move |j| m[(i, j)])).collect()
}

/// The URDF reference file `r` loaded as the chain of its values.
fn load(r: &UrdfReference, convention: Convention) -> Robot {
    r.load(convention).unwrap_or_else(|e| panic!("{}: {e}", r.urdf.display())).robot
}

/// A case of the inputs only, for [`Evaluator::compute`].
fn inputs(q: Vec<f64>, qd: Vec<f64>, qdd: Vec<f64>, tau_in: Vec<f64>) -> ReferenceCase {
    ReferenceCase { q, qd, qdd, tau_in, values: Default::default() }
}

#[test]
fn urdf_reference_files_every_quantity_in_both_conventions() {
    let mut worst = vec![0.0f64; URDF_QUANTITIES.len()];
    let mut checked = 0;
    for r in urdf_references() {
        for convention in CONVENTIONS {
            let robot = load(&r, convention);
            let mut eval = Evaluator::new(&robot);
            let label = format!("{} {convention:?}", r.name);
            for case in r.cases(&label, &robot) {
                for (w, key) in worst.iter_mut().zip(URDF_QUANTITIES) {
                    let via = ways(key)[0];
                    match eval.check(&case, key, via, Tol::Rel(1e-10)) {
                        Checked::Passed(got) => {
                            *w = w.max(rel_diff(&got.values, &case.expected(key).unwrap().values));
                            checked += 1;
                        }
                        Checked::Absent => {}
                        Checked::Unsupported(why) => panic!("{}: {why}", case.at(key)),
                    }
                }
            }
        }
    }
    assert_eq!(checked, 5 * 2 * 12 * 8);
    for (key, w) in URDF_QUANTITIES.iter().zip(&worst) {
        eprintln!("URDF reference {key:>16}: worst rel. error {w:.1e}");
    }
}

/// Every quantity, rotors and friction included (friction itself is compared beside them).
const ALL_QUANTITIES: &[&str] =
    &["T", "J", "tau", "tau_rigid", "M", "M_rigid", "gravity_torque", "coriolis_torque", "kinetic_energy", "qdd_fd"];

fn friction(robot: &Robot, qd: &[f64]) -> Vec<f64> {
    let mut f = vec![0.0; robot.dof()];
    friction_torques(robot, qd, &mut f).unwrap();
    f
}

/// Largest rel. difference of every quantity between two robots at random states.
fn compare(a: &Robot, b: &Robot, seed: u64) -> f64 {
    assert_eq!(a.dof(), b.dof());
    let n = a.dof();
    let (mut ea, mut eb) = (Evaluator::new(a), Evaluator::new(b));
    let mut rng = SplitMix64::new(seed);
    let mut worst = 0.0f64;
    for _ in 0..6 {
        let q = random_configuration(a, &mut rng);
        let qd = random_vector(n, -2.0, 2.0, &mut rng);
        let qdd = random_vector(n, -2.0, 2.0, &mut rng);
        let tau = random_vector(n, -5.0, 5.0, &mut rng);
        let case = inputs(q, qd, qdd, tau);
        for key in ALL_QUANTITIES {
            if key.starts_with("qdd_fd") && a.joints().iter().all(|j| j.link().mass == 0.0) {
                continue;
            }
            let value = |eval: &mut Evaluator<'_>| {
                eval.compute(key, &case).unwrap_or_else(|e| panic!("{} {key}: {e}", eval.robot().name())).values
            };
            let e = rel_diff(&value(&mut eb), &value(&mut ea));
            assert!(e < 1e-10, "{} {key}: {e:e}", a.name());
            worst = worst.max(e);
        }
        let e = rel_diff(&friction(b, &case.qd), &friction(a, &case.qd));
        assert!(e < 1e-10, "{} friction: {e:e}", a.name());
        worst = worst.max(e);
    }
    worst
}

fn dh_robots() -> Vec<Robot> {
    let mut v: Vec<Robot> = dh_model::BUILTIN_NAMES.iter().map(|n| Robot::builtin(n).unwrap()).collect();
    v.extend(reference_files().iter().map(|p| load_reference(p).unwrap().robot));
    // and random ones: both conventions, prismatic joints, rotors of both models, friction,
    // base and tool
    v.extend(test_kit::random_robots(24));
    v
}

#[test]
fn dh_to_urdf_to_dh_gives_identical_quantities_rotors_included() {
    let (mut worst, mut same_tables, mut total) = (0.0f64, 0, 0);
    for robot in dh_robots() {
        for convention in CONVENTIONS {
            let opts = UrdfOptions::default().with_convention(convention);
            let back =
                Robot::from_urdf_str(&robot.to_urdf(), &opts).unwrap_or_else(|e| panic!("{}: {e}", robot.name()));
            assert_eq!(back.name(), robot.name());
            assert_eq!(back.rotor_model(), robot.rotor_model());
            assert_eq!(back.gravity(), robot.gravity());
            worst = worst.max(compare(&robot, &back, 5));
            for (j, k) in robot.joints().iter().zip(back.joints()) {
                assert_eq!((j.name(), j.kind(), j.qlim()), (k.name(), k.kind(), k.qlim()));
                assert_eq!((j.velocity_limit(), j.effort_limit()), (k.velocity_limit(), k.effort_limit()));
                assert_eq!(j.drive(), k.drive(), "{}", robot.name());
            }
            if convention == robot.convention() {
                total += 1;
                let close = |x: f64, y: f64| (x - y).abs() < 1e-12;
                let same = robot.joints().iter().zip(back.joints()).all(|(j, k)| {
                    close(j.a(), k.a())
                        && close(j.alpha(), k.alpha())
                        && close(j.d(), k.d())
                        && close(j.theta(), k.theta())
                        && close(j.offset(), k.offset())
                });
                same_tables += usize::from(same);
                let near = |x: &DAffine3, y: &DAffine3| pose_diff(x, y) < 1e-12;
                assert!(near(robot.base(), back.base()) && near(robot.tool(), back.tool()), "{}", robot.name());
            }
        }
    }
    eprintln!("DH → URDF → DH: worst rel. difference {worst:.1e}; {same_tables}/{total} tables came back equal");
    // the extraction prefers the URDF's own DH frames: a table comes back as it was written
    assert_eq!(same_tables, total);
}

#[test]
fn urdf_to_dh_to_urdf_to_dh_gives_identical_quantities() {
    let mut worst = 0.0f64;
    for r in urdf_references() {
        for first in CONVENTIONS {
            let a = load(&r, first);
            for second in CONVENTIONS {
                let b = Robot::from_urdf_str(&a.to_urdf(), &UrdfOptions::default().with_convention(second)).unwrap();
                worst = worst.max(compare(&a, &b, 6));
                if first == second {
                    for (j, k) in a.joints().iter().zip(b.joints()) {
                        let close = |x: f64, y: f64| (x - y).abs() < 1e-12;
                        assert!(close(j.d(), k.d()) && close(j.offset(), k.offset()), "{}: {j:?} vs {k:?}", a.name());
                    }
                }
            }
        }
    }
    eprintln!("URDF → DH → URDF → DH: worst rel. difference {worst:.1e}");
}

#[test]
fn a_rotor_robot_keeps_its_rotor_model_and_gravity_through_urdf() {
    let robot = Robot::builtin("pendulum3").unwrap();
    let spec = {
        let mut s = robot.to_spec();
        s.rotor_model = RotorModel::Full;
        s.gravity = vec![0.0, -9.81, 0.0];
        s
    };
    let robot = Robot::new(&spec).unwrap();
    let text = robot.to_urdf();
    assert!(text.contains("<serialink:model gravity=\"0.0 -9.81 0.0\" rotor_model=\"full\"/>"), "{text}");
    let back = Robot::from_urdf_str(&text, &UrdfOptions::default()).unwrap();
    assert_eq!(back.rotor_model(), RotorModel::Full);
    compare(&robot, &back, 9);
}

/// A kinematics-only URDF loads; forward dynamics then says the mass matrix is singular.
#[test]
fn a_urdf_without_inertials_loads_and_forward_dynamics_says_singular() {
    let text = std::fs::read_to_string(urdf_dir().join("ur5.urdf")).unwrap();
    let bare: String = {
        // drop every <inertial>…</inertial>
        let mut out = String::new();
        let mut rest = text.as_str();
        while let Some(s) = rest.find("<inertial>") {
            out.push_str(&rest[..s]);
            let e = rest[s..].find("</inertial>").unwrap() + s + "</inertial>".len();
            rest = &rest[e..];
        }
        out.push_str(rest);
        out
    };
    let robot = Robot::from_urdf_str(&bare, &UrdfOptions::default().with_tip("tool0")).unwrap();
    assert!(robot.joints().iter().all(|j| j.link().mass == 0.0));
    let mut fd = FdWorkspace::new(&robot);
    let z = vec![0.0; robot.dof()];
    for method in [FdMethod::Auto, FdMethod::Crba, FdMethod::Aba] {
        let r = forward_dynamics(&robot, &mut fd, method, &z, &z, &z, RneaOptions::RIGID);
        let e = r.expect_err("a massless arm has no forward dynamics");
        assert!(!e.to_string().is_empty());
    }
}

/// The URDFs dh-model writes, read by another library's loader (the `k` crate over urdf-rs 0.9):
/// the same tool pose and Jacobian. k ignores the `<serialink:…>` elements.
#[test]
fn exported_urdfs_read_by_the_k_crate_give_the_same_pose_and_jacobian() {
    let dir = std::env::temp_dir().join(format!("serialink-urdf-k-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut worst = 0.0f64;
    let mut rng = SplitMix64::new(21);
    for (i, robot) in dh_robots().iter().enumerate() {
        let path = dir.join(format!("robot{i}.urdf"));
        std::fs::write(&path, robot.to_urdf()).unwrap();
        let chain = k::Chain::<f64>::from_urdf_file(&path).unwrap_or_else(|e| panic!("{}: {e}", robot.name()));
        let arm = k::SerialChain::from_end(chain.find_link("tool").unwrap());
        assert_eq!(arm.dof(), robot.dof(), "{}", robot.name());
        let mut kin = KinematicsWorkspace::new(robot);
        for _ in 0..5 {
            let q = random_configuration(robot, &mut rng);
            arm.set_joint_positions_unchecked(&q);
            let t = arm.end_transform();
            let ours = forward_kinematics(robot, &mut kin, &q).unwrap();
            let m = t.to_homogeneous();
            let theirs: Vec<f64> = (0..4).flat_map(|r| (0..4).map(move |c| m[(r, c)])).collect();
            let e = rel_diff(&theirs, &affine_to_rows(ours).concat());
            assert!(e < 1e-12, "{} T: {e:e}", robot.name());
            let jk = k::jacobian(&arm);
            let theirs: Vec<f64> =
                (0..6).flat_map(|r| (0..robot.dof()).map(move |c| (r, c))).map(|(r, c)| jk[(r, c)]).collect();
            let e2 = rel_diff(&theirs, &flat(jacobian(robot, &mut kin, &q).unwrap()));
            assert!(e2 < 1e-12, "{} J: {e2:e}", robot.name());
            worst = worst.max(e).max(e2);
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    eprintln!("exported URDFs through k: worst rel. difference of T and J {worst:.1e}");
}

// ---------------------------------------------------------------------------------------
// random URDF chains against a direct evaluation of the URDF

#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Revolute,
    Continuous,
    Prismatic,
    Fixed,
}

#[derive(Debug, Clone)]
struct RJoint {
    kind: Kind,
    xyz: [f64; 3],
    rpy: [f64; 3],
    /// As written (not unit).
    axis: [f64; 3],
    parent: usize,
    child: usize,
    /// On the chain root → tip (off-chain movable joints are locked at 0).
    on_chain: bool,
}

#[derive(Debug, Clone)]
struct RInertial {
    mass: f64,
    xyz: [f64; 3],
    rpy: [f64; 3],
    /// ixx ixy ixz iyy iyz izz
    i: [f64; 6],
}

#[derive(Debug, Clone)]
struct RandomUrdf {
    links: Vec<Option<RInertial>>,
    joints: Vec<RJoint>,
    tip: usize,
}

fn rot(rpy: [f64; 3]) -> DMat3 {
    DMat3::from_rotation_z(rpy[2]) * DMat3::from_rotation_y(rpy[1]) * DMat3::from_rotation_x(rpy[0])
}

fn origin(xyz: [f64; 3], rpy: [f64; 3]) -> DAffine3 {
    DAffine3::from_mat3_translation(rot(rpy), DVec3::from_array(xyz))
}

fn rpy_of(m: &DMat3) -> [f64; 3] {
    // any decomposition will do: the text is the truth, not this matrix
    let pitch = (-m.x_axis.z).clamp(-1.0, 1.0).asin();
    [m.y_axis.z.atan2(m.z_axis.z), pitch, m.x_axis.y.atan2(m.x_axis.x)]
}

fn random_rotation(rng: &mut SplitMix64) -> DMat3 {
    rot([rng.uniform(-3.2, 3.2), rng.uniform(-1.6, 1.6), rng.uniform(-3.2, 3.2)])
}

fn random_unit(rng: &mut SplitMix64) -> DVec3 {
    loop {
        let v = DVec3::new(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
        if v.length() > 0.2 && v.length() <= 1.0 {
            return v.normalize();
        }
    }
}

fn random_inertial(rng: &mut SplitMix64) -> Option<RInertial> {
    if rng.unit() < 0.2 {
        return None;
    }
    // principal moments from a random box (physical), in a random frame
    let (a, b, c) = (rng.uniform(0.05, 0.5), rng.uniform(0.05, 0.5), rng.uniform(0.05, 0.5));
    let mass = rng.uniform(0.1, 3.0);
    let d = DVec3::new(b * b + c * c, a * a + c * c, a * a + b * b) * (mass / 12.0);
    let r = random_rotation(rng);
    let m = r * DMat3::from_diagonal(d) * r.transpose();
    let sym = |x: f64, y: f64| 0.5 * (x + y);
    Some(RInertial {
        mass,
        xyz: [rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2)],
        rpy: [rng.uniform(-3.0, 3.0), rng.uniform(-1.5, 1.5), rng.uniform(-3.0, 3.0)],
        i: [
            m.x_axis.x,
            sym(m.y_axis.x, m.x_axis.y),
            sym(m.z_axis.x, m.x_axis.z),
            m.y_axis.y,
            sym(m.z_axis.y, m.y_axis.z),
            m.z_axis.z,
        ],
    })
}

/// A random chain of `n` movable joints: every axis relation (general, parallel,
/// anti-parallel, intersecting, coincident), rpy origins, non-unit axes, fixed joints between
/// movable ones, prismatic and continuous joints, random inertials, an off-chain branch with
/// a locked joint, a fixed tool.
fn random_urdf(seed: u64, n: usize) -> RandomUrdf {
    let mut rng = SplitMix64::new(seed);
    let mut links = vec![random_inertial(&mut rng)];
    let mut joints: Vec<RJoint> = Vec::new();
    // world pose of each link at q = 0 (to place axes in relation to the previous one)
    let mut world = vec![DAffine3::IDENTITY];
    let mut prev: Option<(DVec3, DVec3)> = None;
    let add = |links: &mut Vec<Option<RInertial>>,
               world: &mut Vec<DAffine3>,
               joints: &mut Vec<RJoint>,
               rng: &mut SplitMix64,
               parent: usize,
               target: DAffine3,
               kind: Kind,
               axis_world: DVec3,
               on_chain: bool| {
        // the origin as text-exact numbers, and the axis in the joint frame, scaled
        let rel = world[parent].inverse() * target;
        let (xyz, rpy) = (rel.translation.to_array(), rpy_of(&rel.matrix3));
        let frame = world[parent] * origin(xyz, rpy);
        let scale = rng.uniform(0.3, 3.0);
        let axis = (frame.matrix3.transpose() * axis_world * scale).to_array();
        links.push(random_inertial(rng));
        world.push(frame);
        joints.push(RJoint { kind, xyz, rpy, axis, parent, child: links.len() - 1, on_chain });
        links.len() - 1
    };
    let mut last = 0;
    for _ in 0..n {
        // sometimes fixed joints first
        while rng.unit() < 0.3 {
            let t = DAffine3::from_mat3_translation(
                random_rotation(&mut rng),
                world[last].translation + random_unit(&mut rng) * rng.uniform(0.0, 0.3),
            );
            last = add(&mut links, &mut world, &mut joints, &mut rng, last, t, Kind::Fixed, DVec3::Z, true);
        }
        let kind = match rng.unit() {
            x if x < 0.25 => Kind::Prismatic,
            x if x < 0.45 => Kind::Continuous,
            _ => Kind::Revolute,
        };
        let (mut p, mut u) =
            (world[last].translation + random_unit(&mut rng) * rng.uniform(0.0, 0.4), random_unit(&mut rng));
        if let Some((pp, pu)) = prev {
            match rng.next_u64() % 7 {
                0 => u = pu,                               // parallel
                1 => u = -pu,                              // anti-parallel
                2 => p = pp + pu * rng.uniform(-0.5, 0.5), // intersecting
                3 => {
                    p = pp + pu * rng.uniform(-0.5, 0.5); // coincident
                    u = if rng.unit() < 0.5 { pu } else { -pu };
                }
                4 => {
                    p = pp + pu * rng.uniform(-0.5, 0.5); // perpendicular, intersecting
                    u = pu.any_orthonormal_vector();
                }
                _ => {} // general
            }
        }
        // the joint frame: random rotation (the URDF axis is not z in general) or axis = z
        let r = if rng.unit() < 0.3 {
            let z = u;
            let x = z.any_orthonormal_vector();
            DMat3::from_cols(x, z.cross(x), z)
        } else {
            random_rotation(&mut rng)
        };
        last = add(
            &mut links,
            &mut world,
            &mut joints,
            &mut rng,
            last,
            DAffine3::from_mat3_translation(r, p),
            kind,
            u,
            true,
        );
        prev = Some((p, u));
        // off-chain branch, locked
        if rng.unit() < 0.2 {
            let t = DAffine3::from_mat3_translation(random_rotation(&mut rng), p + random_unit(&mut rng) * 0.2);
            let axis = random_unit(&mut rng);
            add(&mut links, &mut world, &mut joints, &mut rng, last, t, Kind::Revolute, axis, false);
        }
    }
    let t = DAffine3::from_mat3_translation(
        random_rotation(&mut rng),
        world[last].translation + random_unit(&mut rng) * 0.1,
    );
    let tip = add(&mut links, &mut world, &mut joints, &mut rng, last, t, Kind::Fixed, DVec3::Z, true);
    RandomUrdf { links, joints, tip }
}

fn text(u: &RandomUrdf) -> String {
    use std::fmt::Write;
    let v = |a: &[f64]| a.iter().map(|x| format!("{x:?}")).collect::<Vec<_>>().join(" ");
    let mut s = String::from("<?xml version=\"1.0\"?>\n<robot name=\"random\">\n");
    for (i, l) in u.links.iter().enumerate() {
        match l {
            None => writeln!(s, "<link name=\"l{i}\"/>").unwrap(),
            Some(r) => writeln!(
                s,
                "<link name=\"l{i}\"><inertial><origin xyz=\"{}\" rpy=\"{}\"/><mass value=\"{:?}\"/>\
                 <inertia ixx=\"{:?}\" ixy=\"{:?}\" ixz=\"{:?}\" iyy=\"{:?}\" iyz=\"{:?}\" izz=\"{:?}\"/></inertial></link>",
                v(&r.xyz),
                v(&r.rpy),
                r.mass,
                r.i[0],
                r.i[1],
                r.i[2],
                r.i[3],
                r.i[4],
                r.i[5]
            )
            .unwrap(),
        }
    }
    for (k, j) in u.joints.iter().enumerate() {
        let kind = match j.kind {
            Kind::Revolute => "revolute",
            Kind::Continuous => "continuous",
            Kind::Prismatic => "prismatic",
            Kind::Fixed => "fixed",
        };
        writeln!(
            s,
            "<joint name=\"j{k}\" type=\"{kind}\"><parent link=\"l{}\"/><child link=\"l{}\"/>\
             <origin xyz=\"{}\" rpy=\"{}\"/><axis xyz=\"{}\"/><limit lower=\"-2\" upper=\"2\" effort=\"10\" velocity=\"1\"/></joint>",
            j.parent,
            j.child,
            v(&j.xyz),
            v(&j.rpy),
            v(&j.axis)
        )
        .unwrap();
    }
    s.push_str("</robot>\n");
    s
}

/// Direct evaluation of the URDF at q: link poses by composing `<origin>` and joint motions
/// (off-chain joints at 0), and for each link the chain joints that move it.
struct Direct {
    pose: Vec<DAffine3>,
    /// Per chain joint (DH order): world axis, point, prismatic?
    axes: Vec<(DVec3, DVec3, bool)>,
    /// Per link: the DH joints that move it.
    movers: Vec<Vec<usize>>,
}

fn direct(u: &RandomUrdf, q: &[f64]) -> Direct {
    let mut pose = vec![DAffine3::IDENTITY; u.links.len()];
    let mut movers: Vec<Vec<usize>> = vec![Vec::new(); u.links.len()];
    let mut axes = Vec::new();
    // joints are written parent before child
    for j in &u.joints {
        let frame = pose[j.parent] * origin(j.xyz, j.rpy);
        let axis = DVec3::from_array(j.axis).normalize();
        let mut m = movers[j.parent].clone();
        let motion = if j.on_chain && j.kind != Kind::Fixed {
            let k = axes.len();
            axes.push((frame.matrix3 * axis, frame.translation, j.kind == Kind::Prismatic));
            m.push(k);
            match j.kind {
                Kind::Prismatic => DAffine3::from_translation(axis * q[k]),
                _ => DAffine3::from_axis_angle(axis, q[k]),
            }
        } else {
            DAffine3::IDENTITY
        };
        pose[j.child] = frame * motion;
        movers[j.child] = m;
    }
    Direct { pose, axes, movers }
}

/// M = Σ m·Jvᵀ·Jv + Jωᵀ·R·I·Rᵀ·Jω over every URDF link.
fn direct_mass_matrix(u: &RandomUrdf, q: &[f64]) -> Vec<f64> {
    let n = q.len();
    let d = direct(u, q);
    let mut m = vec![0.0; n * n];
    for (l, inertial) in u.links.iter().enumerate() {
        let Some(i) = inertial else { continue };
        let f = d.pose[l] * origin(i.xyz, i.rpy);
        let c = f.translation;
        let inertia = DMat3::from_cols(
            DVec3::new(i.i[0], i.i[1], i.i[2]),
            DVec3::new(i.i[1], i.i[3], i.i[4]),
            DVec3::new(i.i[2], i.i[4], i.i[5]),
        );
        let world_inertia = f.matrix3 * inertia * f.matrix3.transpose();
        let cols: Vec<(usize, DVec3, DVec3)> = d.movers[l]
            .iter()
            .map(|&k| {
                let (z, p, prismatic) = d.axes[k];
                if prismatic { (k, z, DVec3::ZERO) } else { (k, z.cross(c - p), z) }
            })
            .collect();
        for &(a, va, wa) in &cols {
            for &(b, vb, wb) in &cols {
                m[a * n + b] += i.mass * va.dot(vb) + wa.dot(world_inertia * wb);
            }
        }
    }
    m
}

fn pose_diff(a: &DAffine3, b: &DAffine3) -> f64 {
    let r = (a.matrix3 - b.matrix3).to_cols_array().iter().fold(0.0f64, |m, v| m.max(v.abs()));
    r.max((a.translation - b.translation).abs().max_element())
}

proptest! {
    #![proptest_config(Config {
        cases: 2000,
        failure_persistence: None,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x7572_6466),
        ..Config::default()
    })]

    /// 2000 random URDF chains of 1 to 8 joints, both conventions: FK of the extracted DH
    /// model vs composing the URDF to 1e-12, M(q) vs Σ over the URDF links to 1e-11.
    #[test]
    fn random_urdf_chains_match_a_direct_evaluation(seed in any::<u64>(), n in 1usize..9) {
        let u = random_urdf(seed, n);
        let xml = text(&u);
        let mut rng = SplitMix64::new(seed ^ 0xabc);
        for convention in CONVENTIONS {
            let opts = UrdfOptions::default().with_tip(format!("l{}", u.tip)).with_convention(convention);
            let robot = Robot::from_urdf_str(&xml, &opts).map_err(|e| TestCaseError::fail(format!("{e}\n{xml}")))?;
            prop_assert_eq!(robot.dof(), n);
            let mut kin = KinematicsWorkspace::new(&robot);
            let mut dynamics = DynamicsWorkspace::new(&robot);
            for _ in 0..3 {
                let q = random_vector(n, -3.0, 3.0, &mut rng);
                let d = direct(&u, &q);
                let t = forward_kinematics(&robot, &mut kin, &q).unwrap();
                let e = pose_diff(t, &d.pose[u.tip]);
                prop_assert!(e < 1e-12, "{:?} FK error {:e}\n{}", convention, e, xml);
                let m = flat(crba(&robot, &mut dynamics, &q, Motors::None).unwrap());
                let e = rel_diff(&m, &direct_mass_matrix(&u, &q));
                prop_assert!(e < 1e-11, "{:?} M error {:e}\n{}", convention, e, xml);
            }
        }
    }
}

#[test]
fn random_urdf_worst_errors() {
    // the same check over fixed seeds, reporting the worst errors measured
    let (mut fk, mut mm) = (0.0f64, 0.0f64);
    let mut rng = SplitMix64::new(77);
    for seed in 0..300u64 {
        let n = 1 + (seed as usize % 8);
        let u = random_urdf(seed, n);
        let xml = text(&u);
        for convention in CONVENTIONS {
            let opts = UrdfOptions::default().with_tip(format!("l{}", u.tip)).with_convention(convention);
            let robot = Robot::from_urdf_str(&xml, &opts).unwrap();
            let mut kin = KinematicsWorkspace::new(&robot);
            let mut dynamics = DynamicsWorkspace::new(&robot);
            let q = random_vector(n, -3.0, 3.0, &mut rng);
            fk = fk.max(pose_diff(forward_kinematics(&robot, &mut kin, &q).unwrap(), &direct(&u, &q).pose[u.tip]));
            mm = mm.max(rel_diff(
                &flat(crba(&robot, &mut dynamics, &q, Motors::None).unwrap()),
                &direct_mass_matrix(&u, &q),
            ));
        }
    }
    eprintln!("random URDF chains: worst FK error {fk:.1e}, worst M rel. error {mm:.1e}");
    assert!(fk < 1e-12 && mm < 1e-11);
}
