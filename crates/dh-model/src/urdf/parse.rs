//! URDF text → a checked kinematic tree: [`super::read`] or urdf-rs reads the text into
//! urdf-rs's types, this module checks every number and every reference and indexes links and
//! joints. Meshes (`<visual>`, `<collision>`) are never
//! looked at.

use std::collections::HashMap;

use linalg::{DAffine3, DMat3, DVec3};

use super::pose;
use super::{UrdfError, UrdfWarning};
use crate::symmetric_eigenvalues;

/// A URDF joint type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kind {
    Revolute,
    Continuous,
    Prismatic,
    Fixed,
    Floating,
    Planar,
    Spherical,
}

impl Kind {
    /// A one-degree-of-freedom joint a DH row can express.
    pub(crate) fn is_dh_movable(self) -> bool {
        matches!(self, Kind::Revolute | Kind::Continuous | Kind::Prismatic)
    }
    pub(crate) fn name(self) -> &'static str {
        match self {
            Kind::Revolute => "revolute",
            Kind::Continuous => "continuous",
            Kind::Prismatic => "prismatic",
            Kind::Fixed => "fixed",
            Kind::Floating => "floating",
            Kind::Planar => "planar",
            Kind::Spherical => "spherical",
        }
    }
}

/// Why a link's finite mass properties describe no rigid body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Unphysical {
    /// The mass (kg), < 0.
    NegativeMass(f64),
    /// The most negative principal moment (kg·m²), below −1e−12 of the largest entry.
    NegativeMoment(f64),
}

impl Unphysical {
    /// The refusal for a link that moves with the chain.
    pub(crate) fn error(self, link: &str) -> UrdfError {
        match self {
            Unphysical::NegativeMass(mass) => UrdfError::NegativeMass { link: link.to_string(), mass },
            Unphysical::NegativeMoment(eigenvalue) => {
                UrdfError::InertiaNotPositiveSemidefinite { link: link.to_string(), eigenvalue }
            }
        }
    }

    /// The warning for a link fixed to the root, whose mass properties take no part in the
    /// dynamics.
    pub(crate) fn warning(self, link: &str) -> UrdfWarning {
        match self {
            Unphysical::NegativeMass(mass) => UrdfWarning::StaticNegativeMass { link: link.to_string(), mass },
            Unphysical::NegativeMoment(eigenvalue) => {
                UrdfWarning::StaticInertiaNotPositiveSemidefinite { link: link.to_string(), eigenvalue }
            }
        }
    }
}

/// Mass properties of a URDF link: `<inertial>` (all zero when absent), every number finite.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Inertial {
    /// kg (< 0 only with `unphysical`).
    pub(crate) mass: f64,
    /// Pose of the inertial frame (COM at its origin) in the link frame.
    pub(crate) frame: DAffine3,
    /// Inertia about the COM in the inertial frame's axes, symmetric (PSD unless
    /// `unphysical`).
    pub(crate) inertia: DMat3,
    /// Why no rigid body has these mass properties (`None`: physical to rounding). The
    /// loader refuses such a link where it moves with the chain and warns where it does not.
    pub(crate) unphysical: Option<Unphysical>,
}

#[derive(Debug, Clone)]
pub(crate) struct Link {
    pub(crate) name: String,
    pub(crate) inertial: Inertial,
}

/// `<limit>` as read: `lower`/`upper` may be ±∞ (URDF 1.2: none), `effort`/`velocity` are
/// ≥ 0 or ∞.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Limit {
    pub(crate) lower: f64,
    pub(crate) upper: f64,
    pub(crate) effort: f64,
    pub(crate) velocity: f64,
}

#[derive(Debug, Clone)]
pub(crate) struct Joint {
    pub(crate) name: String,
    pub(crate) kind: Kind,
    /// `<origin>`: pose of the joint frame (= child link frame at q = 0) in the parent link frame.
    pub(crate) origin: DAffine3,
    /// Unit `<axis>` in the joint frame (only meaningful for movable joints).
    pub(crate) axis: DVec3,
    pub(crate) parent: usize,
    pub(crate) child: usize,
    pub(crate) limit: Limit,
    /// `<dynamics damping>` (N·m·s/rad or N·s/m), ≥ 0.
    pub(crate) damping: f64,
    /// `<dynamics friction>` (N·m or N), ≥ 0.
    pub(crate) friction: f64,
    /// The joint named in `<mimic>`, if any.
    pub(crate) mimic: Option<String>,
}

/// A checked URDF tree: every number finite, every link reference resolved, one root, no cycle.
#[derive(Debug, Clone)]
pub(crate) struct Tree {
    pub(crate) name: String,
    pub(crate) links: Vec<Link>,
    pub(crate) joints: Vec<Joint>,
    /// The parent joint of each link (`None` for the root).
    pub(crate) parent: Vec<Option<usize>>,
    /// The child joints of each link, in file order.
    pub(crate) children: Vec<Vec<usize>>,
    /// The root link (the one link without a parent joint).
    pub(crate) root: usize,
    pub(crate) link_index: HashMap<String, usize>,
}

fn finite(element: impl FnOnce() -> String, v: f64) -> Result<f64, UrdfError> {
    if v.is_finite() { Ok(v) } else { Err(UrdfError::NonFinite { element: element(), value: v }) }
}

fn finite3(element: impl Fn() -> String, v: [f64; 3]) -> Result<[f64; 3], UrdfError> {
    for x in v {
        finite(&element, x)?;
    }
    Ok(v)
}

fn not_nan(element: impl FnOnce() -> String, v: f64) -> Result<f64, UrdfError> {
    if v.is_nan() { Err(UrdfError::NonFinite { element: element(), value: v }) } else { Ok(v) }
}

fn non_negative(element: impl FnOnce() -> String, v: f64, reason: &'static str) -> Result<f64, UrdfError> {
    if v < 0.0 { Err(UrdfError::InvalidValue { element: element(), value: v, reason }) } else { Ok(v) }
}

fn pose_of(what: impl Fn(&str) -> String, p: &urdf_rs::Pose) -> Result<DAffine3, UrdfError> {
    let xyz = finite3(|| what("xyz"), *p.xyz)?;
    let rpy = finite3(|| what("rpy"), *p.rpy)?;
    Ok(pose::origin(xyz, rpy))
}

fn inertial(link: &urdf_rs::Link) -> Result<Inertial, UrdfError> {
    let name = &link.name;
    let i = &link.inertial;
    let frame = pose_of(|a| format!("link `{name}` <inertial><origin {a}>"), &i.origin)?;
    let mass = finite(|| format!("link `{name}` <mass value>"), i.mass.value)?;
    let mut unphysical = (mass < 0.0).then_some(Unphysical::NegativeMass(mass));
    let t = &i.inertia;
    let at = |a: &str| format!("link `{name}` <inertia {a}>");
    let (xx, xy, xz) = (finite(|| at("ixx"), t.ixx)?, finite(|| at("ixy"), t.ixy)?, finite(|| at("ixz"), t.ixz)?);
    let (yy, yz, zz) = (finite(|| at("iyy"), t.iyy)?, finite(|| at("iyz"), t.iyz)?, finite(|| at("izz"), t.izz)?);
    let inertia = DMat3::from_cols(DVec3::new(xx, xy, xz), DVec3::new(xy, yy, yz), DVec3::new(xz, yz, zz));
    let scale = inertia.to_cols_array().iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if scale > 0.0 {
        let ev = symmetric_eigenvalues(&(inertia * (1.0 / scale)))[0] * scale;
        if ev < -1e-12 * scale && unphysical.is_none() {
            unphysical = Some(Unphysical::NegativeMoment(ev));
        }
    }
    Ok(Inertial { mass, frame, inertia, unphysical })
}

fn joint(j: &urdf_rs::Joint, link_index: &HashMap<String, usize>) -> Result<Joint, UrdfError> {
    let name = &j.name;
    let kind = match j.joint_type {
        urdf_rs::JointType::Revolute => Kind::Revolute,
        urdf_rs::JointType::Continuous => Kind::Continuous,
        urdf_rs::JointType::Prismatic => Kind::Prismatic,
        urdf_rs::JointType::Fixed => Kind::Fixed,
        urdf_rs::JointType::Floating => Kind::Floating,
        urdf_rs::JointType::Planar => Kind::Planar,
        urdf_rs::JointType::Spherical => Kind::Spherical,
    };
    let at = |e: &str| format!("joint `{name}` <{e}>");
    let origin = pose_of(|a| at(&format!("origin {a}")), &j.origin)?;
    let raw_axis = DVec3::from_array(finite3(|| at("axis xyz"), *j.axis.xyz)?);
    let axis = if kind.is_dh_movable() {
        let len = raw_axis.length();
        if len > 0.0 && len.is_finite() {
            raw_axis / len
        } else if raw_axis == DVec3::ZERO {
            return Err(UrdfError::ZeroAxis { joint: name.clone() });
        } else {
            // components so large that the length overflows: scale first
            (raw_axis / raw_axis.abs().max_element()).normalize()
        }
    } else {
        DVec3::Z
    };
    let find = |role: &'static str, link: &str| {
        link_index.get(link).copied().ok_or_else(|| UrdfError::MissingLink {
            joint: name.clone(),
            role,
            link: link.to_string(),
        })
    };
    let parent = find("parent", &j.parent.link)?;
    let child = find("child", &j.child.link)?;
    if parent == child {
        return Err(UrdfError::SelfLoop { joint: name.clone(), link: j.child.link.clone() });
    }
    let l = &j.limit;
    let limit = Limit {
        lower: not_nan(|| at("limit lower"), l.lower)?,
        upper: not_nan(|| at("limit upper"), l.upper)?,
        effort: non_negative(|| at("limit effort"), not_nan(|| at("limit effort"), l.effort)?, "must be >= 0")?,
        velocity: non_negative(|| at("limit velocity"), not_nan(|| at("limit velocity"), l.velocity)?, "must be >= 0")?,
    };
    if kind != Kind::Continuous && limit.lower.is_finite() && limit.upper.is_finite() && limit.lower > limit.upper {
        return Err(UrdfError::InvalidValue {
            element: at("limit lower"),
            value: limit.lower,
            reason: "greater than <limit upper>",
        });
    }
    let (damping, friction) = match &j.dynamics {
        None => (0.0, 0.0),
        Some(d) => (
            non_negative(|| at("dynamics damping"), finite(|| at("dynamics damping"), d.damping)?, "must be >= 0")?,
            non_negative(|| at("dynamics friction"), finite(|| at("dynamics friction"), d.friction)?, "must be >= 0")?,
        ),
    };
    Ok(Joint {
        name: name.clone(),
        kind,
        origin,
        axis,
        parent,
        child,
        limit,
        damping,
        friction,
        mimic: j.mimic.as_ref().map(|m| m.joint.clone()),
    })
}

/// End (exclusive) of the markup starting at `i` that ends with `end`, or `None`.
fn skip_to(b: &[u8], i: usize, end: &[u8]) -> Option<usize> {
    b[i..].windows(end.len()).position(|w| w == end).map(|p| i + p + end.len())
}

/// End (exclusive) of the tag starting at `i` (`<…>`, quotes respected) and whether it is
/// self-closing.
fn tag_end(b: &[u8], i: usize) -> Option<(usize, bool)> {
    let mut quote = None;
    for k in i + 1..b.len() {
        match (quote, b[k]) {
            (Some(q), c) if c == q => quote = None,
            (Some(_), _) => {}
            (None, c @ (b'"' | b'\'')) => quote = Some(c),
            (None, b'>') => return Some((k + 1, b[k - 1] == b'/')),
            (None, b'<') => return None,
            _ => {}
        }
    }
    None
}

/// The name of the element whose start tag begins at `i`, if it is `<visual` or `<collision`.
fn ignored_element(b: &[u8], i: usize) -> Option<&'static [u8]> {
    [&b"visual"[..], &b"collision"[..]].into_iter().find(|name| {
        b[i + 1..].starts_with(name)
            && b.get(i + 1 + name.len()).is_some_and(|c| c.is_ascii_whitespace() || *c == b'>' || *c == b'/')
    })
}

/// The text without comments and without `<visual>`/`<collision>` elements, which the loader
/// ignores (their meshes are never opened): urdf-rs's two XML passes then read a third less of
/// a typical URDF. Everything else is kept byte for byte, a DOCTYPE without an internal subset
/// included; at anything unusual (a DOCTYPE with a subset, an unterminated tag or comment) the
/// text is returned unchanged, for the parser to judge.
pub(crate) fn strip_ignored(text: &str) -> std::borrow::Cow<'_, str> {
    let b = text.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let (mut i, mut copied) = (0, 0);
    while i < b.len() {
        if b[i] != b'<' {
            i += 1;
            continue;
        }
        let rest = &b[i..];
        let drop_end = if rest.starts_with(b"<!--") {
            Some(skip_to(b, i + 4, b"-->"))
        } else if rest.starts_with(b"<![CDATA[") {
            match skip_to(b, i, b"]]>") {
                Some(e) => i = e,
                None => return text.into(),
            }
            continue;
        } else if rest.starts_with(b"<!DOCTYPE") {
            // a DOCTYPE without an internal subset defines nothing and ends at its first `>`
            // (for RustyXML too); one with a subset may hide anything: leave it all to the parser
            match skip_to(b, i, b">") {
                Some(e) if !b[i..e].contains(&b'[') => i = e,
                _ => return text.into(),
            }
            continue;
        } else if rest.starts_with(b"<!") {
            return text.into(); // anything else unusual: leave it all to the parser
        } else {
            ignored_element(b, i).map(|name| element_end(b, i, name))
        };
        match drop_end {
            Some(Some(e)) => {
                out.extend_from_slice(&b[copied..i]);
                i = e;
                copied = e;
            }
            Some(None) => return text.into(),
            None => i += 1,
        }
    }
    if copied == 0 {
        return text.into();
    }
    out.extend_from_slice(&b[copied..]);
    // only whole ASCII-delimited markup was removed, so the rest is still UTF-8
    String::from_utf8(out).map_or(text.into(), Into::into)
}

/// End (exclusive) of the element `name` whose start tag begins at `i`, nested elements of the
/// same name, comments and CDATA sections inside it respected.
fn element_end(b: &[u8], i: usize, name: &[u8]) -> Option<usize> {
    let (mut k, self_closing) = tag_end(b, i)?;
    if self_closing {
        return Some(k);
    }
    let mut depth = 1;
    while k < b.len() {
        if b[k] != b'<' {
            k += 1;
            continue;
        }
        let rest = &b[k..];
        if rest.starts_with(b"<!--") {
            k = skip_to(b, k + 4, b"-->")?;
        } else if rest.starts_with(b"<![CDATA[") {
            k = skip_to(b, k, b"]]>")?;
        } else if rest.starts_with(b"</") && rest[2..].starts_with(name) {
            let after = k + 2 + name.len();
            let close = after + b[after..].iter().take_while(|c| c.is_ascii_whitespace()).count();
            if b.get(close) == Some(&b'>') {
                depth -= 1;
                k = close + 1;
                if depth == 0 {
                    return Some(k);
                }
            } else {
                k += 1;
            }
        } else if rest[1..].starts_with(name) && ignored_element(b, k).is_some() {
            let (e, sc) = tag_end(b, k)?;
            depth += usize::from(!sc);
            k = e;
        } else {
            k += 1;
        }
    }
    None
}

/// Parses URDF text into urdf-rs's types and checks it into a [`Tree`]: first held to the
/// bounds of [`super::limits`], then read in one pass by [`super::read`] where that reader is
/// sure to read what urdf-rs reads, else by urdf-rs itself (which also words every error).
pub(crate) fn parse(text: &str) -> Result<Tree, UrdfError> {
    let shape = super::limits::scan(text)?;
    let text = strip_ignored(text);
    let text = text.as_ref();
    if let Some(robot) = super::read::read(text) {
        return tree(&robot);
    }
    super::limits::check_fallback(shape)?;
    // urdf-rs re-serialises the document through RustyXML, whose formatter `expect`s on
    // namespace prefixes it cannot find; a malformed document must be an error, not a panic
    let parsed = std::panic::catch_unwind(|| urdf_rs::read_from_string(text)).map_err(|_| UrdfError::Parse {
        message: "the XML parser gave up on this document (malformed namespaces?)".into(),
    })?;
    let robot = parsed.map_err(|e| UrdfError::Parse { message: e.to_string() })?;
    tree(&robot)
}

/// A name without control characters ([`UrdfError::ControlCharacter`]).
fn plain_name(element: &'static str, name: &str) -> Result<(), UrdfError> {
    match name.chars().find(|c| c.is_control()) {
        Some(c) => Err(UrdfError::ControlCharacter { element, name: name.to_string(), code: c.into() }),
        None => Ok(()),
    }
}

/// Checks a parsed urdf-rs robot into a [`Tree`].
pub(crate) fn tree(robot: &urdf_rs::Robot) -> Result<Tree, UrdfError> {
    if robot.links.is_empty() {
        return Err(UrdfError::NoLinks);
    }
    plain_name("robot", &robot.name)?;
    for l in &robot.links {
        plain_name("link", &l.name)?;
    }
    for j in &robot.joints {
        plain_name("joint", &j.name)?;
    }
    let mut link_index = HashMap::with_capacity(robot.links.len());
    let mut links = Vec::with_capacity(robot.links.len());
    for (i, l) in robot.links.iter().enumerate() {
        if link_index.insert(l.name.clone(), i).is_some() {
            return Err(UrdfError::DuplicateName { element: "link", name: l.name.clone() });
        }
        links.push(Link { name: l.name.clone(), inertial: inertial(l)? });
    }
    let mut joint_names = HashMap::with_capacity(robot.joints.len());
    let mut joints = Vec::with_capacity(robot.joints.len());
    let mut parent: Vec<Option<usize>> = vec![None; links.len()];
    let mut children = vec![Vec::new(); links.len()];
    for (k, j) in robot.joints.iter().enumerate() {
        if joint_names.insert(j.name.clone(), k).is_some() {
            return Err(UrdfError::DuplicateName { element: "joint", name: j.name.clone() });
        }
        let jt = joint(j, &link_index)?;
        if let Some(other) = parent[jt.child] {
            return Err(UrdfError::TwoParents {
                link: links[jt.child].name.clone(),
                first: robot.joints[other].name.clone(),
                second: j.name.clone(),
            });
        }
        parent[jt.child] = Some(k);
        children[jt.parent].push(k);
        joints.push(jt);
    }
    let roots: Vec<usize> = (0..links.len()).filter(|&i| parent[i].is_none()).collect();
    let root = match roots.as_slice() {
        [r] => *r,
        [] => return Err(UrdfError::Cycle { links: links.iter().map(|l| l.name.clone()).collect() }),
        _ => return Err(UrdfError::MultipleRoots { roots: roots.iter().map(|&i| links[i].name.clone()).collect() }),
    };
    // every link reachable from the root: otherwise a cycle hangs apart from the tree
    let mut seen = vec![false; links.len()];
    let mut stack = vec![root];
    while let Some(l) = stack.pop() {
        seen[l] = true;
        stack.extend(children[l].iter().map(|&j| joints[j].child).filter(|&c| !seen[c]));
    }
    if seen.iter().any(|s| !s) {
        let links = (0..links.len()).filter(|&i| !seen[i]).map(|i| links[i].name.clone()).collect();
        return Err(UrdfError::Cycle { links });
    }
    Ok(Tree { name: robot.name.clone(), links, joints, parent, children, root, link_index })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(text: &str) -> UrdfError {
        parse(text).unwrap_err()
    }

    const TWO: &str = r#"<robot name="r"><link name="a"/><link name="b"/>
        <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 2"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#;

    #[test]
    fn visuals_collisions_and_comments_are_dropped_before_parsing() {
        let t = "<robot><!-- <visual> --><link name=\"a\"><visual name='x>y'><geometry><mesh filename=\"m.stl\"/></geometry>\
                 <!-- </visual> --></visual ><inertial/><collision/><visualize/></link><![CDATA[<visual>]]></robot>";
        assert_eq!(
            strip_ignored(t),
            "<robot><link name=\"a\"><inertial/><visualize/></link><![CDATA[<visual>]]></robot>"
        );
        // unterminated or unusual: unchanged
        for t in [
            "<robot><visual>",
            "<robot><!-- ",
            "<!DOCTYPE r [<!ENTITY x \"y\">]><robot/>",
            "<robot><visual a=\"</robot>",
        ] {
            assert_eq!(strip_ignored(t), t);
        }
        assert_eq!(strip_ignored("<!DOCTYPE r><robot><visual/></robot>"), "<!DOCTYPE r><robot></robot>");
        let real = include_str!("../../../../tests/data/urdf/panda.urdf");
        let stripped = strip_ignored(real);
        assert!(stripped.len() < real.len() * 2 / 3 && !stripped.contains("<visual") && !stripped.contains("mesh"));
        assert!(stripped.contains("<inertial>") && stripped.contains("panda_finger_joint2"));
    }

    #[test]
    fn a_two_link_tree() {
        let t = parse(TWO).unwrap();
        assert_eq!(t.root, 0);
        assert_eq!(t.joints[0].axis, DVec3::Z); // normalised
        assert_eq!(t.children[0], vec![0]);
    }

    #[test]
    fn structural_errors_name_the_element() {
        assert!(matches!(err("not xml at all"), UrdfError::Parse { .. }));
        assert!(matches!(err("<robot name=\"r\"></robot>"), UrdfError::NoLinks));
        let e = err(&TWO.replace("0 0 2", "0 0 0"));
        assert_eq!(e, UrdfError::ZeroAxis { joint: "j".into() });
        let e = err(&TWO.replace("<child link=\"b\"/>", "<child link=\"c\"/>"));
        assert!(matches!(e, UrdfError::MissingLink { role: "child", .. }), "{e}");
        let e = err(&TWO.replace("<child link=\"b\"/>", "<child link=\"a\"/>"));
        assert!(matches!(e, UrdfError::SelfLoop { .. }), "{e}");
        let e = err(&TWO.replace("<link name=\"b\"/>", "<link name=\"b\"/><link name=\"c\"/>"));
        assert!(matches!(e, UrdfError::MultipleRoots { .. }), "{e}");
        assert!(e.to_string().contains("a, c"), "{e}");
        let cyc = TWO.replace(
            "</robot>",
            "<joint name=\"k\" type=\"fixed\"><parent link=\"b\"/><child link=\"a\"/></joint></robot>",
        );
        assert!(matches!(err(&cyc), UrdfError::Cycle { .. }), "{}", err(&cyc));
        let e = err(&TWO.replace("<link name=\"b\"/>", "<link name=\"b\"/><link name=\"b\"/>"));
        assert!(matches!(e, UrdfError::DuplicateName { element: "link", .. }), "{e}");
        let e = err(&TWO.replace("lower=\"-1\"", "lower=\"NaN\""));
        assert!(matches!(e, UrdfError::NonFinite { .. } | UrdfError::Parse { .. }), "{e}");
        let nan_origin = TWO.replace("<axis", "<origin xyz=\"0 nan 0\"/><axis");
        let e = err(&nan_origin);
        assert!(e.to_string().contains("joint `j` <origin xyz>"), "{e}");
        let neg = TWO.replace(
            "<link name=\"b\"/>",
            "<link name=\"b\"><inertial><mass value=\"-1\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>",
        );
        // mass properties are checked where the chain is known (link b moves with joint j)
        let load = |text: &str| super::super::load_urdf_str(text, &super::super::UrdfOptions::default()).unwrap_err();
        assert_eq!(parse(&neg).unwrap().links[1].inertial.unphysical, Some(Unphysical::NegativeMass(-1.0)));
        assert_eq!(load(&neg), UrdfError::NegativeMass { link: "b".into(), mass: -1.0 });
        let bad_inertia = neg.replace("\"-1\"", "\"1\"").replace("ixy=\"0\"", "ixy=\"5\"");
        assert!(matches!(load(&bad_inertia), UrdfError::InertiaNotPositiveSemidefinite { .. }));
        let damping = TWO.replace("</joint>", "<dynamics damping=\"-0.1\"/></joint>");
        assert!(err(&damping).to_string().contains("<dynamics damping>"), "{}", err(&damping));
    }

    #[test]
    fn namespaced_extension_elements_do_not_disturb_urdf_rs() {
        let ext = TWO
            .replace(
                "<robot name=\"r\">",
                "<robot name=\"r\" xmlns:serialink=\"urn:serialink:urdf\"><serialink:model gravity=\"0 0 -1\"/>",
            )
            .replace("</joint>", "<serialink:drive gear_ratio=\"2\"/></joint>");
        let t = parse(&ext).unwrap();
        assert_eq!(t.joints.len(), 1);
        assert_eq!(t.links.len(), 2);
    }
}
