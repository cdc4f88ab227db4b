//! URDF in and out: any serial chain of a URDF as an exact DH robot, and any DH robot as a URDF.
//!
//! # Loading
//! [`Robot::from_urdf`] / [`Robot::from_urdf_str`] (or [`load_urdf_str`] for a report of what
//! was merged and locked) first scan the text once: nesting deeper than [`MAX_DEPTH`], more
//! than [`MAX_ELEMENTS`] elements, more than [`MAX_LINKS`] links or joints, or an element of
//! more than [`MAX_ATTRIBUTES`] attributes is refused ([`UrdfError::TooDeep`],
//! [`UrdfError::TooManyElements`], [`UrdfError::TooManyLinks`],
//! [`UrdfError::TooManyAttributes`]) before any parser recurses or builds a tree; every pass
//! is linear in the text. They then read the text into urdf-rs's types (comments, `<visual>` and
//! `<collision>` are dropped from the text first: meshes are never opened; a one-pass
//! quick-xml reader where it reads exactly what urdf-rs reads, urdf-rs itself otherwise, for
//! documents of at most [`MAX_FALLBACK_ELEMENTS`] elements), and
//! take the chain
//! root → tip of the kinematic tree ([`UrdfOptions`]: default root the tree's root, default tip
//! the single leaf, otherwise an error listing the leaves). Revolute, continuous and prismatic
//! joints on the chain become DH joints (q is the URDF joint variable: same zero, same sign);
//! fixed joints are merged; movable joints off the chain (fingers, a second arm, mimic joints)
//! are locked at q = 0 and their links ride rigidly on the chain link they hang from; links
//! that do not move with any DH joint (behind fixed joints at the root) drop out of the
//! dynamics. `floating`, `planar` and `spherical` joints and mimic joints on the chain are
//! errors naming the joint.
//!
//! # Exact DH extraction
//! The joint axes at q = 0 are lines in the root frame (the URDF joint frame's origin and its
//! normalised `<axis>`; a zero axis is an error). The DH z axis of joint k is that line with the
//! `<axis>` direction, in either convention; θ (revolute) or d (prismatic) offsets carry the
//! zero. Between consecutive axes the DH x axis is their common normal:
//! - **skew** axes: the unique common normal, directed so that a ≥ 0;
//! - **intersecting** axes: a = 0, x = ±z_k × z_{k+1}, the sign that keeps |θ| ≤ π/2;
//! - **parallel and anti-parallel** axes (sine of the angle ≤ 1e−9, α = 0 or π): the normal
//!   through the previous DH frame's origin, which makes d = 0;
//! - **coincident** axes: a = 0, d = 0, θ = 0 (x kept);
//! - **prismatic** joints: the axis line through the URDF joint frame's origin (any parallel line
//!   gives the same motion).
//!
//! Where the URDF has a link frame riding on the body between the two joints whose x axis lies
//! on a common normal (every DH frame is such a frame, in both conventions), that frame wins:
//! it fixes the normal's direction and, for parallel or coincident axes, which normal; of
//! several, the first that is a DH frame of the chosen convention (origin where the normal
//! meets joint k's axis, modified, or joint k+1's, standard), else the first. So a
//! URDF written by [`Robot::to_urdf`] loads back in its convention as the same DH table, base
//! and tool. Frame {0} is the last link frame before joint 1 whose z axis is joint 1's axis
//! (or, in modified DH, whose x axis meets it at a right angle: then a₀, α₀ ≠ 0), else the
//! root frame's origin and x axis projected onto that axis; frame {n} is the last link frame
//! on the chain after joint n (the tip excluded) that is a DH frame of joint n's axis in the
//! chosen convention, else frame {n} = the frame on joint n's axis that the steps reached
//! (θ_n = d_n = 0, and a_n = α_n = 0 in standard DH). The
//! **base** is frame {0} in the root frame and the **tool** is the tip link's frame in frame
//! {n}: `base·A_1(q_1)⋯A_n(q_n)·tool` is the tip link's frame in the root link's frame for
//! every q, to rounding, since both chains have the same joint screws at q = 0 (product of
//! exponentials, Lynch & Park 2017 §4.1) and the same pose there. Axes within 1e−9 rad of
//! parallel are taken as parallel (URDFs that write π/2 with 12 digits leave 5e−12 rad; the
//! error is that angle times the arm's size); axes between that and ~1e−7 rad have no
//! well-conditioned DH table (the common normal lies kilometres away): if the extracted axes
//! deviate from the URDF's by more than 1e−8 the load fails with [`UrdfError::IllConditioned`],
//! which names the consecutive joints where the deviation first appears along the chain (the
//! nearly parallel pair: its step puts a DH frame far out, or its second axis off its line
//! where the pair was snapped parallel) and the angle between their axes.
//!
//! # Inertia, limits, friction
//! Every link's `<inertial>` (mass, COM and inertia with the inertial origin's rpy) is
//! re-expressed in the DH frame of the body it rides on; links rigidly attached to one body
//! are combined by the parallel-axis theorem. Links without `<inertial>` are massless. Every
//! number must be finite ([`UrdfError::NonFinite`], naming the link). A negative mass or a
//! principal moment below −1e−12 of the inertia's largest entry is refused on a link that
//! moves with a DH joint ([`UrdfError::NegativeMass`],
//! [`UrdfError::InertiaNotPositiveSemidefinite`], naming the link) or lies outside the
//! root's subtree; on a link fixed to the root (merged into the base, or locked off the chain
//! without moving with any DH joint), whose mass properties take no part in the dynamics, it
//! is a [`UrdfWarning`] in [`UrdfReport::warnings`] and the robot loads (a mobile base's
//! 1 mg antenna with a moment of −3.5e−8 kg·m² does not refuse the arm).
//! `<limit lower upper>` → qlim (continuous joints, and lower = upper, which exporters write
//! for "unset", give none); `<limit velocity effort>` → the joint's velocity and effort limits
//! (0 or ∞: none). `<dynamics damping friction>` → link-side viscous and symmetric Coulomb
//! friction. Gravity is [0, 0, −9.81] m/s² in the root frame.
//!
//! # Export
//! [`Robot::to_urdf`] writes a root link `base_link` (the world frame of T), a fixed joint with
//! the base transform to `link0` (DH frame {0}), per DH joint a movable joint whose `<origin>`
//! is the constant part of the DH transform (modified: `A_k(0)`, joint axis z of the child
//! link `link{k}`; standard: the joint turns `link{k−1}` into `axis{k}` and a fixed joint
//! `A_k(0)` leads to `link{k}`), inertias in the DH frames, limits, link-side friction as
//! `<dynamics>`, and the tool as a fixed joint to `tool`. What URDF has no element for —
//! rotor inertia and mass, gear ratio, motor-side friction, asymmetric Coulomb levels, the
//! rotor model and gravity — goes into `<serialink:…>` elements in the namespace
//! [`SERIALINK_NS`] (the format is in its documentation), which other loaders ignore: they read the
//! rigid model and `<dynamics>`; our loader reads everything back.
//!
//! # Example
//! ```
//! use dh_model::{Convention, Robot, UrdfOptions};
//! let urdf = r#"<robot name="arm">
//!   <link name="base"/> <link name="upper"/> <link name="lower"/>
//!   <joint name="shoulder" type="revolute">
//!     <parent link="base"/> <child link="upper"/> <origin xyz="0 0 0.3"/> <axis xyz="0 1 0"/>
//!     <limit lower="-2" upper="2" effort="50" velocity="3"/>
//!   </joint>
//!   <joint name="elbow" type="continuous">
//!     <parent link="upper"/> <child link="lower"/> <origin xyz="0.5 0 0"/> <axis xyz="0 1 0"/>
//!   </joint>
//! </robot>"#;
//! let arm = Robot::from_urdf_str(urdf, &UrdfOptions::default())?;
//! assert_eq!(arm.dof(), 2);
//! assert_eq!(arm.convention(), Convention::Modified);
//! assert_eq!(arm.joints()[0].velocity_limit(), Some(3.0));
//! assert!((arm.joints()[1].a() - 0.5).abs() < 1e-15); // parallel axes 0.5 m apart
//!
//! let back = Robot::from_urdf_str(&arm.to_urdf(), &UrdfOptions::default())?;
//! assert_eq!(back.dof(), 2);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod chain;
mod error;
mod export;
mod ext;
mod extract;
mod inertia;
mod limits;
mod parse;
mod pose;
mod read;
mod warning;

use std::path::Path;

use linalg::{DMat3, DVec3, affine_to_rows, mat3_to_rows};

pub use error::UrdfError;
pub use ext::SERIALINK_NS;
pub use limits::{MAX_ATTRIBUTES, MAX_DEPTH, MAX_ELEMENTS, MAX_FALLBACK_ELEMENTS, MAX_LINKS};
pub use warning::UrdfWarning;

use crate::spec::{CoulombSpec, InertiaSpec, JointSpec, RobotSpec};
use crate::{Convention, JointType, Robot};
use extract::Axis;
use inertia::Piece;
use parse::Kind;

/// Which chain of a URDF to load, and in which DH convention.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UrdfOptions {
    /// Root link of the chain (the frame of T and of gravity); `None`: the tree's root.
    pub root: Option<String>,
    /// Tip link of the chain (the end effector); `None`: the single leaf of the tree below
    /// the root (an error listing the leaves when there are several).
    pub tip: Option<String>,
    /// DH convention of the extracted table (default modified, which keeps each joint's frame
    /// on its own axis).
    pub convention: Convention,
}

impl Default for UrdfOptions {
    fn default() -> Self {
        Self { root: None, tip: None, convention: Convention::Modified }
    }
}

impl UrdfOptions {
    /// These options with the tip link `tip`.
    #[must_use]
    pub fn with_tip(mut self, tip: impl Into<String>) -> Self {
        self.tip = Some(tip.into());
        self
    }
    /// These options with the root link `root`.
    #[must_use]
    pub fn with_root(mut self, root: impl Into<String>) -> Self {
        self.root = Some(root.into());
        self
    }
    /// These options with another DH convention.
    #[must_use]
    pub fn with_convention(mut self, convention: Convention) -> Self {
        self.convention = convention;
        self
    }
}

/// What a URDF load did, for tools that show it (`info`): the chain, what was merged,
/// locked and ignored, and the warnings.
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfReport {
    /// The root link.
    pub root: String,
    /// The tip link.
    pub tip: String,
    /// The URDF joints that became DH joints 1..n, in order.
    pub joints: Vec<String>,
    /// Fixed joints on the chain, merged into the DH links.
    pub merged_fixed_joints: Vec<String>,
    /// Movable joints off the chain, locked at q = 0.
    pub locked_joints: Vec<String>,
    /// Every link below the root with the 0-based DH joint whose link it rides on (`None`:
    /// fixed to the root, it does not move).
    pub links: Vec<(String, Option<usize>)>,
    /// Links outside the root's subtree (ignored).
    pub ignored_links: Vec<String>,
    /// What was accepted but should be known (non-physical mass properties of links fixed
    /// to the root), in link order.
    pub warnings: Vec<UrdfWarning>,
}

/// A robot loaded from a URDF and the report of the load.
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfImport {
    /// The DH robot.
    pub robot: Robot,
    /// What was merged, locked and ignored, and what was accepted with a warning.
    pub report: UrdfReport,
}

/// Largest deviation of the extracted DH axes from the URDF's accepted (rad, and m per m of
/// distance from the root): above the snapping of [`extract::PARALLEL_SIN`], below what the
/// ill-conditioned window between it and ~1e−7 rad produces.
const AXIS_TOLERANCE: f64 = 1e-8;

/// Loads the chain of `opts` from URDF text, with a report of the load.
///
/// # Errors
/// Every [`UrdfError`]: the text is not a URDF, the tree is not a tree, the chain does not
/// exist or has a joint DH cannot express, a number is not finite or out of range.
pub fn load_urdf_str(text: &str, opts: &UrdfOptions) -> Result<UrdfImport, UrdfError> {
    let tree = parse::parse(text)?;
    let ext = ext::read(text)?;
    build(&tree, &ext, opts)
}

/// Loads the chain of `opts` from a URDF file, with a report of the load.
///
/// The file is read as robot files are: only a regular file (a directory, a FIFO or a device
/// is refused before it is opened, since reading it may block or never end) of at most
/// 64 MiB, UTF-8 text.
///
/// # Errors
/// [`UrdfError::Io`], then as [`load_urdf_str`].
pub fn load_urdf(path: impl AsRef<Path>, opts: &UrdfOptions) -> Result<UrdfImport, UrdfError> {
    let path = path.as_ref();
    let shown = path.display().to_string();
    let text = crate::file::read_text(path).map_err(|e| match e {
        crate::ModelError::Io { path, message } => UrdfError::Io { path, message },
        crate::ModelError::NotRegularFile { kind, .. } => {
            UrdfError::Io { path: shown.clone(), message: format!("not a regular file ({kind})") }
        }
        crate::ModelError::FileTooLarge { limit, .. } => {
            UrdfError::Io { path: shown.clone(), message: format!("larger than the {} MiB limit", limit >> 20) }
        }
        other => UrdfError::Io { path: shown.clone(), message: other.to_string() },
    })?;
    load_urdf_str(&text, opts)
}

impl Robot {
    /// The chain of `opts` of the URDF file at `path`, as an exact DH robot (rules: the
    /// [`urdf`](crate::urdf) module documentation).
    ///
    /// # Errors
    /// As [`load_urdf`].
    pub fn from_urdf(path: impl AsRef<Path>, opts: &UrdfOptions) -> Result<Self, UrdfError> {
        load_urdf(path, opts).map(|i| i.robot)
    }

    /// The chain of `opts` of URDF text, as an exact DH robot.
    ///
    /// # Errors
    /// As [`load_urdf_str`].
    pub fn from_urdf_str(text: &str, opts: &UrdfOptions) -> Result<Self, UrdfError> {
        load_urdf_str(text, opts).map(|i| i.robot)
    }

    /// This robot as URDF text: links are the DH frames, drive data URDF lacks goes into
    /// `<serialink:drive>` elements (see the [`urdf`](crate::urdf) module). Loading it back
    /// with [`Robot::from_urdf_str`] gives the same kinematics and dynamics, rotors included;
    /// other loaders read the rigid model and `<dynamics>` friction.
    #[must_use]
    pub fn to_urdf(&self) -> String {
        export::to_urdf(self)
    }
}

fn rows3(m: &DMat3) -> Vec<Vec<f64>> {
    mat3_to_rows(m).iter().map(|r| r.to_vec()).collect()
}

/// Limits as the joint keeps them: `[lower, upper]` when both are finite and differ.
fn qlim(kind: Kind, l: &parse::Limit) -> Option<Vec<f64>> {
    let usable = kind != Kind::Continuous && l.lower.is_finite() && l.upper.is_finite() && l.lower < l.upper;
    usable.then(|| vec![l.lower, l.upper])
}

/// The angle between two lines of unit directions `u` and `v`, in [0, π/2] (rad): 0 for
/// parallel and anti-parallel lines, exact for small angles (no acos).
fn line_angle(u: DVec3, v: DVec3) -> f64 {
    u.cross(v).length().atan2(u.dot(v).abs())
}

fn positive(v: f64) -> Option<f64> {
    (v.is_finite() && v > 0.0).then_some(v)
}

/// Refuses a link whose mass properties no rigid body has where they can enter the
/// dynamics (a link that moves with a DH joint, or one outside the root's subtree, which is
/// checked as before), and returns a warning for each such link fixed to the root (body 0:
/// its mass properties are dropped, [`UrdfWarning`]).
fn check_mass_properties(tree: &parse::Tree, chain: &chain::Chain) -> Result<Vec<UrdfWarning>, UrdfError> {
    let mut warnings = Vec::new();
    for (l, link) in tree.links.iter().enumerate() {
        if let Some(u) = link.inertial.unphysical {
            match chain.body[l] {
                Some(0) => warnings.push(u.warning(&link.name)),
                _ => return Err(u.error(&link.name)),
            }
        }
    }
    Ok(warnings)
}

fn build(tree: &parse::Tree, ext: &ext::Extensions, opts: &UrdfOptions) -> Result<UrdfImport, UrdfError> {
    let chain = chain::select(tree, opts)?;
    let warnings = check_mass_properties(tree, &chain)?;
    let n = chain.movable.len();
    let axes: Vec<Axis> = chain
        .movable
        .iter()
        .map(|&j| {
            let jt = &tree.joints[j];
            let f = chain.pose[jt.child]; // the joint frame at q = 0
            Axis { point: f.translation, dir: (f.matrix3 * jt.axis).normalize() }
        })
        .collect();
    let mut bodies = vec![Vec::new(); n + 1];
    for &l in &chain.links {
        if l != chain.tip {
            let b = chain.body[l].expect("chain links are below the root");
            bodies[b].push(chain.pose[l]);
        }
    }
    let ex = extract::extract(opts.convention, &axes, &bodies, &chain.pose[chain.tip]);
    let revolute: Vec<bool> = chain.movable.iter().map(|&j| tree.joints[j].kind != Kind::Prismatic).collect();
    let deviation = extract::axis_error(opts.convention, &ex, &axes, &revolute, AXIS_TOLERANCE);
    if deviation.error > AXIS_TOLERANCE || !deviation.error.is_finite() {
        let (a, b) = (deviation.pair, (deviation.pair + 1).min(n - 1));
        return Err(UrdfError::IllConditioned {
            joint: tree.joints[chain.movable[a]].name.clone(),
            next: tree.joints[chain.movable[b]].name.clone(),
            angle: line_angle(axes[a].dir, axes[b].dir),
            error: deviation.error,
        });
    }
    // mass properties, in the DH frame of the body each link rides on
    let mut pieces = vec![Vec::new(); n + 1];
    for (l, link) in tree.links.iter().enumerate() {
        let i = &link.inertial;
        match chain.body[l] {
            Some(b) if b > 0 && (i.mass != 0.0 || i.inertia != DMat3::ZERO) => {
                let frame = pose::rigid_inverse(&ex.frames[b]) * chain.pose[l] * i.frame;
                pieces[b].push(Piece::new(i.mass, &i.inertia, &frame));
            }
            _ => {}
        }
    }
    let mut joints = Vec::with_capacity(n);
    for (k, &j) in chain.movable.iter().enumerate() {
        let jt = &tree.joints[j];
        let row = ex.rows[k];
        let body = inertia::combine(&pieces[k + 1]);
        let drive = ext.drives.get(&jt.name).cloned().unwrap_or_default();
        let mut s = JointSpec {
            name: Some(jt.name.clone()),
            a: row.a,
            alpha: row.alpha,
            qlim: drive.qlim.map(|q| q.to_vec()).or_else(|| qlim(jt.kind, &jt.limit)),
            velocity_limit: positive(jt.limit.velocity),
            effort_limit: positive(jt.limit.effort),
            mass: body.mass,
            com: body.com.to_array().to_vec(),
            inertia: InertiaSpec::Matrix(rows3(&body.inertia)),
            motor_inertia: drive.motor.motor_inertia,
            motor_mass: drive.motor.motor_mass,
            gear_ratio: drive.motor.gear_ratio,
            viscous: drive.motor.viscous,
            coulomb: CoulombSpec::Pair(drive.motor.coulomb.to_vec()),
            link_viscous: jt.damping,
            link_coulomb: CoulombSpec::Pair(drive.link_coulomb.unwrap_or([jt.friction, -jt.friction]).to_vec()),
            ..JointSpec::default()
        };
        if jt.kind == Kind::Prismatic {
            s.kind = JointType::Prismatic;
            s.theta = row.theta;
            s.offset = row.d;
        } else {
            s.d = row.d;
            s.offset = row.theta;
        }
        joints.push(s);
    }
    let mut spec = RobotSpec::new(tree.name.clone(), opts.convention, joints);
    if let Some(g) = ext.model.gravity {
        spec.gravity = g.to_vec();
    }
    if let Some(r) = ext.model.rotor_model {
        spec.rotor_model = r;
    }
    let rows4 = |t: &linalg::DAffine3| affine_to_rows(t).iter().map(|r| r.to_vec()).collect::<Vec<_>>();
    spec.base = Some(rows4(&ex.base));
    spec.tool = Some(rows4(&ex.tool));
    let robot = Robot::new(&spec)?;
    let name = |l: usize| tree.links[l].name.clone();
    let report = UrdfReport {
        root: name(chain.root),
        tip: name(chain.tip),
        joints: chain.movable.iter().map(|&j| tree.joints[j].name.clone()).collect(),
        merged_fixed_joints: chain.fixed.iter().map(|&j| tree.joints[j].name.clone()).collect(),
        locked_joints: chain.locked.iter().map(|&j| tree.joints[j].name.clone()).collect(),
        links: (0..tree.links.len()).filter_map(|l| chain.body[l].map(|b| (name(l), b.checked_sub(1)))).collect(),
        ignored_links: (0..tree.links.len()).filter(|&l| chain.body[l].is_none()).map(name).collect(),
        warnings,
    };
    Ok(UrdfImport { robot, report })
}
