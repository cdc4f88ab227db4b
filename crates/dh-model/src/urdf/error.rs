use thiserror::Error;

use crate::ModelError;
use crate::error::Shortest;

/// Names for a message: all of them up to 20, else the first 20 and the count.
fn listed(names: &[String]) -> String {
    if names.len() > 20 { format!("{}, … ({} links)", names[..20].join(", "), names.len()) } else { names.join(", ") }
}

/// Everything that can be wrong with a URDF, or with the serial chain asked of it.
///
/// Every variant names the element it is about (link, joint, attribute), so that the message
/// alone says what to fix.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum UrdfError {
    /// The file could not be read.
    #[error("cannot read URDF file {path}: {message}")]
    Io {
        /// The path.
        path: String,
        /// The OS error.
        message: String,
    },
    /// The text is not XML, or not a URDF the parser understands (a missing required
    /// attribute, a number that does not parse, a malformed vector).
    #[error("URDF parse error: {message}")]
    Parse {
        /// The parser's message.
        message: String,
    },
    /// Elements are nested deeper than [`MAX_DEPTH`](crate::urdf::MAX_DEPTH) levels: refused
    /// before any parser recurses into them.
    #[error("URDF nests elements more than {limit} levels deep (at byte {offset}): refused")]
    TooDeep {
        /// The deepest nesting accepted.
        limit: usize,
        /// Byte offset of the first element beyond it.
        offset: u64,
    },
    /// The document has more than [`MAX_ELEMENTS`](crate::urdf::MAX_ELEMENTS) elements.
    #[error("URDF has more than {limit} elements: refused")]
    TooManyElements {
        /// The most elements accepted.
        limit: usize,
    },
    /// An element has more than [`MAX_ATTRIBUTES`](crate::urdf::MAX_ATTRIBUTES) attributes.
    #[error("URDF has an element with more than {limit} attributes (at byte {offset}): refused")]
    TooManyAttributes {
        /// The most attributes accepted on one element.
        limit: usize,
        /// Byte offset just after that element's tag.
        offset: u64,
    },
    /// More than [`MAX_LINKS`](crate::urdf::MAX_LINKS) `<link>` (or `<joint>`) elements.
    #[error("URDF has more than {limit} <{element}> elements: refused")]
    TooManyLinks {
        /// `link` or `joint`.
        element: &'static str,
        /// The most accepted of each.
        limit: usize,
    },
    /// A document that only urdf-rs reads (URDF version 1.1 or later, a DOCTYPE with an
    /// internal subset, geometry left in, or an error for urdf-rs to word) is larger than
    /// [`MAX_FALLBACK_ELEMENTS`](crate::urdf::MAX_FALLBACK_ELEMENTS).
    #[error(
        "URDF of {elements} elements needs urdf-rs (URDF version 1.1 or later, a DOCTYPE with an internal subset, or an error to report), which is given at most {limit}: refused"
    )]
    TooLargeForUrdfRs {
        /// Elements in the document.
        elements: usize,
        /// The most elements urdf-rs is given.
        limit: usize,
    },
    /// A robot, link or joint name holds a control character (U+0000–U+001F, U+007F–U+009F),
    /// which no URDF or robot file written from it can keep.
    #[error("<{element} name=\"{}\">: the name contains the control character U+{code:04X}, which URDF cannot keep", name.escape_debug())]
    ControlCharacter {
        /// `robot`, `link` or `joint`.
        element: &'static str,
        /// The name as read.
        name: String,
        /// The first control character's code point.
        code: u32,
    },
    /// The URDF has no `<link>`.
    #[error("URDF has no <link>")]
    NoLinks,
    /// Two links or two joints share a name.
    #[error("URDF has two <{element}> named `{name}`")]
    DuplicateName {
        /// `link` or `joint`.
        element: &'static str,
        /// The name.
        name: String,
    },
    /// A joint names a parent or child link that does not exist.
    #[error("joint `{joint}`: its {role} link `{link}` does not exist")]
    MissingLink {
        /// The joint.
        joint: String,
        /// `parent` or `child`.
        role: &'static str,
        /// The link name.
        link: String,
    },
    /// A joint connects a link to itself.
    #[error("joint `{joint}` has link `{link}` as both parent and child (a cycle)")]
    SelfLoop {
        /// The joint.
        joint: String,
        /// The link.
        link: String,
    },
    /// A link is the child of two joints: the joints close a loop, URDF describes trees only.
    #[error("link `{link}` is the child of two joints (`{first}` and `{second}`): a closed loop, URDF describes trees")]
    TwoParents {
        /// The link.
        link: String,
        /// One joint.
        first: String,
        /// The other joint.
        second: String,
    },
    /// Every link is some joint's child, or some links cannot be reached from the root:
    /// the joints form a cycle.
    #[error("the joints form a cycle through links {}", listed(links))]
    Cycle {
        /// Links on or behind the cycle (unreachable from any root).
        links: Vec<String>,
    },
    /// More than one link has no parent joint: the URDF is not one tree.
    #[error("URDF has {} root links ({}): a robot is one tree with one root", roots.len(), listed(roots))]
    MultipleRoots {
        /// The links without a parent joint.
        roots: Vec<String>,
    },
    /// `UrdfOptions::root` or `UrdfOptions::tip` names a link the URDF does not have.
    #[error("the {role} link `{name}` does not exist (links: {known})")]
    UnknownLink {
        /// `root` or `tip`.
        role: &'static str,
        /// The name asked for.
        name: String,
        /// The links that exist.
        known: String,
    },
    /// The tip link does not hang below the root link.
    #[error("link `{tip}` is not below link `{root}`: no chain from root to tip")]
    TipNotBelowRoot {
        /// The root link.
        root: String,
        /// The tip link.
        tip: String,
    },
    /// No tip was given and the tree below the root has several leaves.
    #[error("the URDF tree has {} leaf links; choose the tip among: {} (with `--tip`; Python: `tip=`)", leaves.len(), listed(leaves))]
    AmbiguousTip {
        /// The leaf links below the root.
        leaves: Vec<String>,
    },
    /// The chain root → tip has no revolute, continuous or prismatic joint.
    #[error("the chain from `{root}` to `{tip}` has no movable joint")]
    NoMovableJoints {
        /// The root link.
        root: String,
        /// The tip link.
        tip: String,
    },
    /// A joint on the chain is of a type a DH row cannot express.
    #[error(
        "joint `{joint}` on the chain is `{kind}`: only revolute, continuous, prismatic and fixed joints can be on the chain"
    )]
    UnsupportedJoint {
        /// The joint.
        joint: String,
        /// Its type (`floating`, `planar`, `spherical`).
        kind: &'static str,
    },
    /// A joint on the chain mimics another joint: a DH chain has independent joints only.
    #[error(
        "joint `{joint}` on the chain mimics `{mimics}`: mimic joints are supported off the chain only (locked at 0)"
    )]
    MimicOnChain {
        /// The joint.
        joint: String,
        /// The joint it mimics.
        mimics: String,
    },
    /// A movable joint's `<axis xyz>` is the zero vector.
    #[error("joint `{joint}`: <axis xyz> is the zero vector")]
    ZeroAxis {
        /// The joint.
        joint: String,
    },
    /// A number is NaN or infinite where a finite value is required.
    #[error("{element}: not finite ({})", Shortest(*.value))]
    NonFinite {
        /// The element and attribute, e.g. ``joint `j3` <origin xyz>``.
        element: String,
        /// The offending value.
        value: f64,
    },
    /// A link's mass is negative.
    #[error("link `{link}`: <mass value> is negative ({} kg)", Shortest(*.mass))]
    NegativeMass {
        /// The link.
        link: String,
        /// The mass.
        mass: f64,
    },
    /// A link's inertia has a negative principal moment.
    #[error("link `{link}`: <inertia> has a negative principal moment ({eigenvalue:.6e} kg·m²)")]
    InertiaNotPositiveSemidefinite {
        /// The link.
        link: String,
        /// The most negative eigenvalue.
        eigenvalue: f64,
    },
    /// A value outside its physical range (negative damping, friction, limits …).
    #[error("{element} = {} is invalid: {reason}", Shortest(*.value))]
    InvalidValue {
        /// The element and attribute, e.g. ``joint `j3` <dynamics damping>``.
        element: String,
        /// The value.
        value: f64,
        /// What is required of it.
        reason: &'static str,
    },
    /// A `<serialink:…>` extension element has an attribute that does not parse.
    #[error("{element}: attribute `{attribute}` = \"{value}\" is invalid: {reason}")]
    Extension {
        /// The element, e.g. ``joint `q2` <serialink:drive>``.
        element: String,
        /// The attribute.
        attribute: String,
        /// Its text.
        value: String,
        /// What is required of it.
        reason: &'static str,
    },
    /// The joint axes are so close to parallel (but not parallel) that no DH table represents
    /// them to within 1e-8: the common normal lies absurdly far away.
    #[error(
        "joints `{joint}` and `{next}`: axes at {angle:e} rad are too close to parallel for an accurate DH table (error {error:e})"
    )]
    IllConditioned {
        /// The first joint of the nearly parallel pair.
        joint: String,
        /// The next joint (the one after it on the chain).
        next: String,
        /// The angle between their axes as lines, in [0, π/2] (rad).
        angle: f64,
        /// The deviation of the DH model from the URDF at q = 0.
        error: f64,
    },
    /// The robot built from the URDF fails dh-model's validation.
    #[error("the DH robot built from the URDF is invalid: {0}")]
    Model(#[from] ModelError),
}
