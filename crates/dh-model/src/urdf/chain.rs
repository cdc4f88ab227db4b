//! The serial chain root → tip of a URDF tree, and what rides on which of its bodies.

use linalg::DAffine3;

use super::parse::{Kind, Tree};
use super::{UrdfError, UrdfOptions};

/// The chain asked for and the placement of every link at q = 0.
#[derive(Debug, Clone)]
pub(crate) struct Chain {
    pub(crate) root: usize,
    pub(crate) tip: usize,
    /// Links of the chain, root → tip.
    pub(crate) links: Vec<usize>,
    /// The movable joints of the chain, root → tip: the DH joints.
    pub(crate) movable: Vec<usize>,
    /// The fixed joints of the chain (merged).
    pub(crate) fixed: Vec<usize>,
    /// Movable joints below the root that are not on the chain (locked at q = 0).
    pub(crate) locked: Vec<usize>,
    /// For each link: `Some(k)` when below the root, riding on body k (0 = fixed to the root,
    /// k ≥ 1 = moved by DH joints 1..=k); `None` when outside the root's subtree.
    pub(crate) body: Vec<Option<usize>>,
    /// Pose of each link frame in the root frame at q = 0 (identity outside the subtree).
    pub(crate) pose: Vec<DAffine3>,
}

fn link_names(tree: &Tree) -> String {
    let names: Vec<&str> = tree.links.iter().map(|l| l.name.as_str()).collect();
    if names.len() > 20 { format!("{}, … ({} links)", names[..20].join(", "), names.len()) } else { names.join(", ") }
}

fn find(tree: &Tree, role: &'static str, name: &str) -> Result<usize, UrdfError> {
    tree.link_index.get(name).copied().ok_or_else(|| UrdfError::UnknownLink {
        role,
        name: name.to_string(),
        known: link_names(tree),
    })
}

/// Selects the chain of `opts` (default root: the tree's root; default tip: the single leaf).
pub(crate) fn select(tree: &Tree, opts: &UrdfOptions) -> Result<Chain, UrdfError> {
    let root = match &opts.root {
        Some(r) => find(tree, "root", r)?,
        None => tree.root,
    };
    // poses and subtree membership, depth first from the root in file order
    let n_links = tree.links.len();
    let mut pose = vec![DAffine3::IDENTITY; n_links];
    let mut below = vec![false; n_links];
    let mut order = Vec::with_capacity(n_links);
    let mut stack = vec![root];
    below[root] = true;
    while let Some(l) = stack.pop() {
        order.push(l);
        for &j in tree.children[l].iter().rev() {
            let c = tree.joints[j].child;
            pose[c] = pose[l] * tree.joints[j].origin;
            below[c] = true;
            stack.push(c);
        }
    }
    let tip = match &opts.tip {
        Some(t) => find(tree, "tip", t)?,
        None => {
            let leaves: Vec<usize> = (0..n_links).filter(|&l| below[l] && tree.children[l].is_empty()).collect();
            match leaves.as_slice() {
                [t] => *t,
                _ => {
                    return Err(UrdfError::AmbiguousTip {
                        leaves: leaves.iter().map(|&l| tree.links[l].name.clone()).collect(),
                    });
                }
            }
        }
    };
    if !below[tip] {
        return Err(UrdfError::TipNotBelowRoot {
            root: tree.links[root].name.clone(),
            tip: tree.links[tip].name.clone(),
        });
    }
    // the path tip → root through the parent joints
    let mut on_chain = vec![false; tree.joints.len()];
    let mut links = vec![tip];
    let mut path = Vec::new();
    let mut l = tip;
    while l != root {
        let j = tree.parent[l].expect("a link below the root has a parent joint");
        on_chain[j] = true;
        path.push(j);
        l = tree.joints[j].parent;
        links.push(l);
    }
    links.reverse();
    path.reverse();
    let (mut movable, mut fixed) = (Vec::new(), Vec::new());
    for &j in &path {
        let jt = &tree.joints[j];
        match jt.kind {
            Kind::Fixed => fixed.push(j),
            k if k.is_dh_movable() => {
                if let Some(m) = &jt.mimic {
                    return Err(UrdfError::MimicOnChain { joint: jt.name.clone(), mimics: m.clone() });
                }
                movable.push(j);
            }
            k => return Err(UrdfError::UnsupportedJoint { joint: jt.name.clone(), kind: k.name() }),
        }
    }
    if movable.is_empty() {
        return Err(UrdfError::NoMovableJoints {
            root: tree.links[root].name.clone(),
            tip: tree.links[tip].name.clone(),
        });
    }
    // bodies: one more for every movable chain joint passed, in depth-first order
    let mut body = vec![None; n_links];
    body[root] = Some(0);
    for &l in &order {
        let b = body[l].expect("parents come first in depth-first order");
        for &j in &tree.children[l] {
            let jt = &tree.joints[j];
            let step = usize::from(on_chain[j] && jt.kind.is_dh_movable());
            body[jt.child] = Some(b + step);
        }
    }
    let locked = (0..tree.joints.len())
        .filter(|&j| {
            let jt = &tree.joints[j];
            below[jt.child] && !on_chain[j] && jt.kind != Kind::Fixed
        })
        .collect();
    Ok(Chain { root, tip, links, movable, fixed, locked, body, pose })
}
