//! A single-pass reader of URDF text into urdf-rs's own types, for the documents it is sure
//! about; everything else goes to `urdf_rs::read_from_string`.
//!
//! Why: `urdf_rs::read_from_string` parses the text with RustyXML, writes the tree back to a
//! string and parses that again with serde-xml-rs. On the Panda URDF (15 kB; 9 kB once
//! comments, `<visual>` and `<collision>` are stripped) the three passes took 0.61 ms,
//! 0.20 ms and ~1 ms, so loading stayed near 0.9 ms however little our own code did (criterion,
//! `urdf_load/panda`). One pass of quick-xml (already in the tree as urdf-rs's own writer)
//! over the same text takes a few µs per element.
//!
//! The reader builds exactly what urdf-rs would build — `urdf_rs::Robot` with the same
//! defaults (absent `<inertial>`: massless, absent `<axis>`: x, absent `<limit>` attributes:
//! 0, URDF 1.0's limits) — and returns `None` wherever urdf-rs might see the document
//! otherwise: a `version` of 1.1 or later, a DOCTYPE with an internal subset, any XML error,
//! a missing or unparsable required attribute, a field given twice, `<visual>`/`<collision>`
//! left in, an element or attribute that collides with a field name. urdf-rs then reads the document (and words the
//! error). The checks on the values stay in [`super::parse`], for both paths. A test compares
//! the two readers on every URDF of the repository and on documents built to probe each
//! fallback. Elements no urdf-rs field is named after are checked as XML and dropped, so
//! memory follows the links and joints, not the size of the document.

use quick_xml::Reader;
use quick_xml::events::{BytesStart, Event};
use urdf_rs::{
    Axis, Calibration, Color, Dynamics, Inertia, Inertial, Joint, JointLimit, JointType, Link, LinkName, Mass,
    Material, Mimic, Pose, Robot, SafetyController, Texture, Vec3, Vec4,
};

/// One element: its local name, attributes (local name, unescaped value; `xmlns` declarations
/// dropped) and children (indices).
struct Node {
    name: String,
    attrs: Vec<(String, String)>,
    children: Vec<usize>,
}

/// The local part of a possibly prefixed name.
fn local(name: &str) -> &str {
    name.rsplit_once(':').map_or(name, |(_, l)| l)
}

fn node(e: &BytesStart<'_>) -> Option<Node> {
    let name = local(std::str::from_utf8(e.name().as_ref()).ok()?).to_string();
    let mut attrs: Vec<(String, String)> = Vec::new();
    for a in e.attributes() {
        let a = a.ok()?; // malformed or duplicate attributes
        let key = std::str::from_utf8(a.key.as_ref()).ok()?;
        if key == "xmlns" || key.starts_with("xmlns:") {
            continue;
        }
        let key = local(key);
        if attrs.iter().any(|(k, _)| k == key) {
            return None; // `name` and `x:name`: two keys for serde
        }
        attrs.push((key.to_string(), a.unescape_value().ok()?.into_owned()));
    }
    Some(Node { name, attrs, children: Vec::new() })
}

/// Every element or attribute name that any urdf-rs struct read here has a field for. Other
/// elements are never looked at (serde ignores them, and so does [`El::fields`]): the tree
/// keeps no node for them nor for anything inside them, so unknown markup costs no memory.
const FIELDS: &[&str] = &[
    "link",
    "joint",
    "material",
    "name",
    "version",
    "inertial",
    "visual",
    "collision",
    "origin",
    "mass",
    "inertia",
    "xyz",
    "rpy",
    "value",
    "ixx",
    "ixy",
    "ixz",
    "iyy",
    "iyz",
    "izz",
    "parent",
    "child",
    "axis",
    "limit",
    "calibration",
    "dynamics",
    "mimic",
    "safety_controller",
    "type",
    "lower",
    "upper",
    "effort",
    "velocity",
    "acceleration",
    "deceleration",
    "jerk",
    "rising",
    "falling",
    "multiplier",
    "offset",
    "soft_lower_limit",
    "soft_upper_limit",
    "k_position",
    "k_velocity",
    "color",
    "texture",
    "rgba",
    "filename",
];

/// The element tree of `text` and its root, or `None` for anything but one well-formed
/// element tree without a DOCTYPE that defines anything. Elements outside [`FIELDS`] (and
/// their contents) are checked as XML but not kept.
fn elements(text: &str) -> Option<(Vec<Node>, usize)> {
    let mut reader = Reader::from_str(text);
    let mut nodes: Vec<Node> = Vec::new();
    // the open elements: their node, `None` for one that is not kept
    let mut stack: Vec<Option<usize>> = Vec::new();
    let mut root = None;
    loop {
        let (e, open) = match reader.read_event().ok()? {
            Event::Start(e) => (e, true),
            Event::Empty(e) => (e, false),
            Event::End(_) => {
                stack.pop()?;
                continue;
            }
            // `<!DOCTYPE robot>` or with an external ID: nothing defined, nothing read (for
            // urdf-rs too, which skips to the first `>`); an internal subset is urdf-rs's
            Event::DocType(d) if !d.iter().any(|c| matches!(c, b'[' | b'>')) => continue,
            Event::DocType(_) => return None,
            Event::Eof => break,
            _ => continue, // text, comments, CDATA, declarations, processing instructions
        };
        let n = node(&e)?;
        let next = nodes.len();
        let kept = match stack.last() {
            Some(&Some(p)) if FIELDS.contains(&n.name.as_str()) => {
                nodes[p].children.push(next);
                Some(next)
            }
            Some(_) => None,
            None if root.is_none() => {
                root = Some(next);
                Some(next)
            }
            None => return None, // a second root element
        };
        if kept.is_some() {
            nodes.push(n);
        }
        if open {
            stack.push(kept);
        }
    }
    if !stack.is_empty() {
        return None;
    }
    Some((nodes, root?))
}

/// A view of one element for reading a urdf-rs struct from it.
struct El<'t> {
    nodes: &'t [Node],
    node: &'t Node,
}

impl<'t> El<'t> {
    /// Checks the element against the struct's fields (`elements` read from children,
    /// `attributes` from attributes): serde sees attributes and children as one map, so a key
    /// of the wrong kind, or a field given twice, is a document urdf-rs may judge otherwise.
    /// At most 16 `elements`.
    fn fields(nodes: &'t [Node], node: &'t Node, elements: &[&str], attributes: &[&str]) -> Option<Self> {
        debug_assert!(elements.len() <= 16);
        let mut seen = [0u8; 16];
        for &c in &node.children {
            let name = nodes[c].name.as_str();
            if attributes.contains(&name) {
                return None;
            }
            if let Some(i) = elements.iter().position(|e| *e == name) {
                seen[i] += 1;
                if seen[i] > 1 {
                    return None;
                }
            }
        }
        if node.attrs.iter().any(|(k, _)| elements.contains(&k.as_str())) {
            return None;
        }
        Some(Self { nodes, node })
    }

    fn attr(&self, key: &str) -> Option<&'t str> {
        self.node.attrs.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
    }

    fn child(&self, name: &str) -> Option<&'t Node> {
        self.node.children.iter().map(|&c| &self.nodes[c]).find(|n| n.name == name)
    }

    /// A required number (urdf-rs's `de_f64`: trimmed, Rust's float syntax).
    fn f64(&self, key: &str) -> Option<f64> {
        self.attr(key)?.trim().parse().ok()
    }

    /// An optional number with a default; `None` if it is given and does not parse.
    fn f64_or(&self, key: &str, default: f64) -> Option<f64> {
        self.attr(key).map_or(Some(default), |v| v.trim().parse().ok())
    }

    /// An optional number (`de_opt_f64`): `Some(None)` when absent.
    fn opt_f64(&self, key: &str) -> Option<Option<f64>> {
        self.attr(key).map_or(Some(None), |v| v.trim().parse().ok().map(Some))
    }

    /// A required string.
    fn string(&self, key: &str) -> Option<String> {
        self.attr(key).map(str::to_string)
    }
}

/// urdf-rs's vector syntax: the whitespace-separated items that parse, exactly `N` of them.
fn numbers<const N: usize>(text: &str) -> Option<[f64; N]> {
    let mut out = [0.0; N];
    let mut k = 0;
    for v in text.split_whitespace().filter_map(|s| s.parse::<f64>().ok()) {
        *out.get_mut(k)? = v;
        k += 1;
    }
    (k == N).then_some(out)
}

fn vec3_or(e: &El<'_>, key: &str, default: [f64; 3]) -> Option<Vec3> {
    e.attr(key).map_or(Some(default), numbers::<3>).map(Vec3)
}

fn pose(nodes: &[Node], n: Option<&Node>) -> Option<Pose> {
    let Some(n) = n else { return Some(Pose::default()) };
    let e = El::fields(nodes, n, &[], &["xyz", "rpy"])?;
    Some(Pose { xyz: vec3_or(&e, "xyz", [0.0; 3])?, rpy: vec3_or(&e, "rpy", [0.0; 3])? })
}

fn inertial(nodes: &[Node], n: &Node) -> Option<Inertial> {
    let e = El::fields(nodes, n, &["origin", "mass", "inertia"], &[])?;
    let m = El::fields(nodes, e.child("mass")?, &[], &["value"])?;
    let keys = ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"];
    let i = El::fields(nodes, e.child("inertia")?, &[], &keys)?;
    Some(Inertial {
        origin: pose(nodes, e.child("origin"))?,
        mass: Mass { value: m.f64("value")? },
        inertia: Inertia {
            ixx: i.f64("ixx")?,
            ixy: i.f64("ixy")?,
            ixz: i.f64("ixz")?,
            iyy: i.f64("iyy")?,
            iyz: i.f64("iyz")?,
            izz: i.f64("izz")?,
        },
    })
}

fn link(nodes: &[Node], n: &Node) -> Option<Link> {
    let e = El::fields(nodes, n, &["inertial", "visual", "collision"], &["name"])?;
    if e.child("visual").is_some() || e.child("collision").is_some() {
        return None; // geometry: urdf-rs's to read
    }
    let inertial = match e.child("inertial") {
        Some(i) => inertial(nodes, i)?,
        None => Inertial::default(),
    };
    Some(Link { name: e.string("name")?, inertial, visual: Vec::new(), collision: Vec::new() })
}

fn link_name(nodes: &[Node], n: Option<&Node>) -> Option<LinkName> {
    let e = El::fields(nodes, n?, &[], &["link"])?;
    Some(LinkName { link: e.string("link")? })
}

fn joint_type(text: &str) -> Option<JointType> {
    Some(match text {
        "revolute" => JointType::Revolute,
        "continuous" => JointType::Continuous,
        "prismatic" => JointType::Prismatic,
        "fixed" => JointType::Fixed,
        "floating" => JointType::Floating,
        "planar" => JointType::Planar,
        "spherical" => JointType::Spherical,
        _ => return None,
    })
}

fn joint(nodes: &[Node], n: &Node) -> Option<Joint> {
    const ELEMENTS: &[&str] =
        &["origin", "parent", "child", "axis", "limit", "calibration", "dynamics", "mimic", "safety_controller"];
    let e = El::fields(nodes, n, ELEMENTS, &["name", "type"])?;
    let axis = match e.child("axis") {
        Some(a) => Axis { xyz: Vec3(numbers::<3>(El::fields(nodes, a, &[], &["xyz"])?.attr("xyz")?)?) },
        None => Axis::default(),
    };
    // URDF 1.0: acceleration, deceleration and jerk are ignored (infinite)
    let limit = match e.child("limit") {
        Some(l) => {
            let attrs = ["lower", "upper", "effort", "velocity", "acceleration", "deceleration", "jerk"];
            let l = El::fields(nodes, l, &[], &attrs)?;
            JointLimit {
                lower: l.f64_or("lower", 0.0)?,
                upper: l.f64_or("upper", 0.0)?,
                effort: l.f64_or("effort", 0.0)?,
                velocity: l.f64("velocity")?,
                ..JointLimit::default()
            }
        }
        None => JointLimit::default(),
    };
    let calibration = match e.child("calibration") {
        Some(c) => {
            let c = El::fields(nodes, c, &[], &["rising", "falling"])?;
            Some(Calibration { rising: c.opt_f64("rising")?, falling: c.opt_f64("falling")? })
        }
        None => None,
    };
    let dynamics = match e.child("dynamics") {
        Some(d) => {
            let d = El::fields(nodes, d, &[], &["damping", "friction"])?;
            Some(Dynamics { damping: d.f64_or("damping", 0.0)?, friction: d.f64_or("friction", 0.0)? })
        }
        None => None,
    };
    let mimic = match e.child("mimic") {
        Some(m) => {
            let m = El::fields(nodes, m, &[], &["joint", "multiplier", "offset"])?;
            Some(Mimic {
                joint: m.string("joint")?,
                multiplier: m.opt_f64("multiplier")?,
                offset: m.opt_f64("offset")?,
            })
        }
        None => None,
    };
    let safety_controller = match e.child("safety_controller") {
        Some(s) => {
            let keys = ["soft_lower_limit", "soft_upper_limit", "k_position", "k_velocity"];
            let s = El::fields(nodes, s, &[], &keys)?;
            Some(SafetyController {
                soft_lower_limit: s.f64_or("soft_lower_limit", 0.0)?,
                soft_upper_limit: s.f64_or("soft_upper_limit", 0.0)?,
                k_position: s.f64_or("k_position", 0.0)?,
                k_velocity: s.f64("k_velocity")?,
            })
        }
        None => None,
    };
    Some(Joint {
        name: e.string("name")?,
        joint_type: joint_type(e.attr("type")?)?,
        origin: pose(nodes, e.child("origin"))?,
        parent: link_name(nodes, e.child("parent"))?,
        child: link_name(nodes, e.child("child"))?,
        axis,
        limit,
        calibration,
        dynamics,
        mimic,
        safety_controller,
    })
}

fn material(nodes: &[Node], n: &Node) -> Option<Material> {
    let e = El::fields(nodes, n, &["color", "texture"], &["name"])?;
    let color = match e.child("color") {
        Some(c) => Some(Color { rgba: Vec4(numbers::<4>(El::fields(nodes, c, &[], &["rgba"])?.attr("rgba")?)?) }),
        None => None,
    };
    let texture = match e.child("texture") {
        Some(t) => Some(Texture { filename: El::fields(nodes, t, &[], &["filename"])?.string("filename")? }),
        None => None,
    };
    Some(Material { name: e.string("name")?, color, texture })
}

/// Whether urdf-rs reads a document with this `version` attribute as URDF 1.0, the rules
/// this reader follows: as urdfdom, a version before 1.1 or one that does not parse
/// (`major.minor`, trimmed) is 1.0. From 1.1 on, `quat_xyzw` and the 1.2 limits are urdf-rs's.
fn is_version_1_0(v: &str) -> bool {
    let parsed = v
        .trim()
        .split_once('.')
        .and_then(|(major, minor)| Some((major.parse::<u32>().ok()?, minor.parse::<u32>().ok()?)));
    parsed.is_none_or(|version| version < (1, 1))
}

/// The robot urdf-rs would read from `text`, or `None` where the document is left to urdf-rs
/// (see the module documentation).
pub(crate) fn read(text: &str) -> Option<Robot> {
    let (nodes, root) = elements(text)?;
    let r = &nodes[root];
    if r.name != "robot" {
        return None;
    }
    // `link`, `joint` and `material` are sequences: any number of them
    let e = El::fields(&nodes, r, &[], &["name", "version"])?;
    if e.attr("version").is_some_and(|v| !is_version_1_0(v))
        || r.attrs.iter().any(|(k, _)| ["link", "joint", "material"].contains(&k.as_str()))
    {
        return None;
    }
    let mut robot = Robot {
        name: e.attr("name").unwrap_or_default().to_string(),
        version: e.string("version"),
        links: Vec::new(),
        joints: Vec::new(),
        materials: Vec::new(),
    };
    for &c in &r.children {
        let n = &nodes[c];
        match n.name.as_str() {
            "link" => robot.links.push(link(&nodes, n)?),
            "joint" => robot.joints.push(joint(&nodes, n)?),
            "material" => robot.materials.push(material(&nodes, n)?),
            _ => {}
        }
    }
    Some(robot)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What urdf-rs reads, and what this reader reads, as text (urdf-rs's types have no
    /// `PartialEq`; their `Debug` shows every field).
    fn both(text: &str) -> (Option<String>, Option<String>) {
        let theirs = urdf_rs::read_from_string(text).ok().map(|r| format!("{r:?}"));
        (theirs, read(text).map(|r| format!("{r:?}")))
    }

    fn agrees(text: &str) {
        let (theirs, ours) = both(text);
        assert!(ours.is_some(), "the fast reader refused:\n{text}");
        assert_eq!(ours, theirs, "{text}");
    }

    fn falls_back(text: &str) {
        assert!(read(text).is_none(), "the fast reader should leave this to urdf-rs:\n{text}");
    }

    #[test]
    fn the_repository_urdfs_read_as_urdf_rs_reads_them() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/urdf");
        let mut n = 0;
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "urdf") {
                let text = std::fs::read_to_string(&path).unwrap();
                // with visuals the reader leaves them to urdf-rs; stripped, it reads them
                if text.contains("<visual") || text.contains("<collision") {
                    falls_back(&text);
                } else {
                    agrees(&text);
                }
                agrees(&super::super::parse::strip_ignored(&text));
                n += 1;
            }
        }
        assert_eq!(n, 5);
        // and every URDF serialink writes, extension elements included
        for name in crate::BUILTIN_NAMES {
            agrees(&crate::Robot::builtin(name).unwrap().to_urdf());
        }
    }

    const J: &str = r#"<joint name="j" type="revolute"><parent link="a"/><child link="b"/>"#;

    #[test]
    fn defaults_and_odd_values_read_as_urdf_rs_reads_them() {
        agrees(r#"<robot><link name="a"/></robot>"#);
        agrees(&format!(r#"<robot name="r"><link name="a"/><link name="b"/>{J}</joint></robot>"#));
        agrees(&format!(
            r#"<?xml version="1.0"?><!-- c --><robot name="r&amp;s"><link name="b"/>
            {J}<origin xyz=" 1 2 3 " rpy="0 x 0.5 1"/><axis xyz="0 0 -2"/>
            <limit lower="-1.5" upper="1e0" velocity="3"/><dynamics friction="0.5"/>
            <mimic joint="k" multiplier="2"/><safety_controller k_velocity="1"/><calibration rising="0.1"/>
            <anything else="1"/>text</joint><link name="a"><inertial><mass value=" 2"/>
            <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial><other/></link>
            <material name="m"><color rgba="1 0 0 1"/></material><gazebo><x/></gazebo></robot>"#
        ));
    }

    #[test]
    fn urdf_1_0_versions_and_simple_doctypes_are_read_here() {
        for version in ["1.0", " 1.0 ", "0.9", "1", "x", ""] {
            agrees(&format!(r#"<robot name="r" version="{version}"><link name="a"/></robot>"#));
        }
        agrees(r#"<?xml version="1.0"?><!DOCTYPE robot><robot><link name="a"/></robot>"#);
        agrees(r#"<!DOCTYPE robot SYSTEM "robot.dtd"><robot><link name="a"/></robot>"#);
    }

    #[test]
    fn unknown_elements_are_not_kept() {
        let unknown = "<gazebo><plugin><x/><y/></plugin></gazebo><x/>".repeat(100);
        let text = format!(r#"<robot name="r"><link name="a"><other><x/></other></link>{unknown}</robot>"#);
        agrees(&text);
        let (nodes, _) = elements(&text).unwrap();
        assert_eq!(nodes.len(), 2); // robot and link
        // malformed unknown markup is still refused
        falls_back(r#"<robot><link name="a"/><x a="1" a="2"/></robot>"#);
        falls_back(r#"<robot><link name="a"/><x a="&unknown;"/></robot>"#);
    }

    #[test]
    fn anything_urdf_rs_may_read_otherwise_is_left_to_it() {
        let two = |body: &str| format!(r#"<robot name="r"><link name="a"/><link name="b"/>{J}{body}</joint></robot>"#);
        for text in [
            "not xml".to_string(),
            "<robot><link name=\"a\"></robot>".into(),
            r#"<robot version="1.1"><link name="a"/></robot>"#.into(),
            r#"<robot version=" 2.0 "><link name="a"/></robot>"#.into(),
            r#"<!DOCTYPE robot [<!ENTITY x "1">]><robot><link name="a"/></robot>"#.into(),
            r#"<!DOCTYPE robot SYSTEM "a>b"><robot><link name="a"/></robot>"#.into(),
            r#"<robot><link/></robot>"#.into(),
            r#"<robot link="x"><link name="a"/></robot>"#.into(),
            r#"<robot><link name="a"><visual><geometry><box size="1 1 1"/></geometry></visual></link></robot>"#.into(),
            r#"<robot><link name="a"><inertial><mass value="1"/></inertial></link></robot>"#.into(),
            r#"<robot><link name="a" name="b"/></robot>"#.into(),
            r#"<robot><link name="a"/></robot><robot/>"#.into(),
            r#"<urdf><link name="a"/></urdf>"#.into(),
            two(r#"<origin xyz="1 2"/>"#),
            two(r#"<origin xyz="0 0 0"/><origin xyz="0 0 0"/>"#),
            two(r#"<limit lower="-1" upper="1"/>"#),
            two(r#"<limit lower="a" velocity="1"/>"#),
            two(r#"<axis/>"#),
            two(r#"<mimic multiplier="2"/>"#),
            two(r#"<safety_controller k_position="1"/>"#),
            two(r#"<name>x</name>"#),
            format!(r#"<robot><link name="a"/><link name="b"/>{}</joint></robot>"#, J.replace("revolute", "hinge")),
            format!(r#"<robot><link name="a"/>{}</joint></robot>"#, J.replace(r#"<child link="b"/>"#, "")),
        ] {
            falls_back(&text);
        }
    }
}
