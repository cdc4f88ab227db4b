//! serialink's URDF extension elements (format: [`SERIALINK_NS`]).

use std::collections::HashMap;

use quick_xml::NsReader;
use quick_xml::events::{BytesStart, Event};
use quick_xml::name::ResolveResult;

use super::UrdfError;
use crate::{Drive, RotorModel};

/// The XML namespace of serialink's URDF extension elements: what URDF has no element for,
/// written by [`Robot::to_urdf`](crate::Robot::to_urdf) and read back by the loader. Other URDF
/// loaders ignore elements of foreign namespaces.
///
/// ```xml
/// <robot name="puma560" xmlns:serialink="urn:serialink:urdf">
///   <serialink:model gravity="0 0 -9.81" rotor_model="full"/>
///   <joint name="q1" type="revolute"> …
///     <serialink:drive motor_inertia="0.0002" gear_ratio="-62.61" motor_mass="0"
///                      viscous="0.00148" coulomb="0.395 -0.435"/>
///   </joint>
/// ```
///
/// `<serialink:drive>` attributes, all optional (defaults: a direct drive without rotor and
/// without motor-side friction): `motor_inertia` (kg·m², motor side), `motor_mass` (kg),
/// `gear_ratio`, `viscous` (motor side), `coulomb` ("Tc⁺ Tc⁻", motor side), `link_coulomb`
/// ("Tc⁺ Tc⁻", link side: overrides `<dynamics friction>` when the levels differ), `qlim`
/// ("min max": written only where URDF's `<limit>` cannot say it, min = max).
/// `<serialink:model>`: `gravity` ("x y z", m/s², root frame; default 0 0 −9.81) and
/// `rotor_model` (`reflected` or `full`).
pub const SERIALINK_NS: &str = "urn:serialink:urdf";

/// `<serialink:drive>` of one joint: the motor side of its [`Drive`] (the link-side viscous
/// friction is URDF's `<dynamics damping>`), and what overrides URDF's own elements.
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct DriveExt {
    pub(crate) motor: Drive,
    pub(crate) link_coulomb: Option<[f64; 2]>,
    pub(crate) qlim: Option<[f64; 2]>,
}

/// `<serialink:model>`.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct ModelExt {
    pub(crate) gravity: Option<[f64; 3]>,
    pub(crate) rotor_model: Option<RotorModel>,
}

/// Every extension element of a document.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct Extensions {
    pub(crate) model: ModelExt,
    /// By joint name.
    pub(crate) drives: HashMap<String, DriveExt>,
}

fn numbers<const N: usize>(element: &str, attribute: &str, text: &str) -> Result<[f64; N], UrdfError> {
    let bad = |reason| UrdfError::Extension {
        element: element.to_string(),
        attribute: attribute.to_string(),
        value: text.to_string(),
        reason,
    };
    let mut out = [0.0; N];
    let mut it = text.split_whitespace();
    for o in &mut out {
        let v: f64 = it.next().ok_or_else(|| bad("too few numbers"))?.parse().map_err(|_| bad("not a number"))?;
        if !v.is_finite() {
            return Err(bad("not finite"));
        }
        *o = v;
    }
    if it.next().is_some() {
        return Err(bad("too many numbers"));
    }
    Ok(out)
}

/// The unprefixed attributes of an element (namespace declarations and prefixed names are
/// not the extension's), unescaped.
fn attributes(e: &BytesStart<'_>) -> Result<Vec<(String, String)>, UrdfError> {
    let bad = |e: &dyn std::fmt::Display| UrdfError::Parse { message: e.to_string() };
    let mut out = Vec::new();
    for a in e.attributes() {
        let a = a.map_err(|e| bad(&e))?;
        let key = std::str::from_utf8(a.key.as_ref()).map_err(|e| bad(&e))?;
        if !key.contains(':') && key != "xmlns" {
            out.push((key.to_string(), a.unescape_value().map_err(|e| bad(&e))?.into_owned()));
        }
    }
    Ok(out)
}

fn get<'a>(attrs: &'a [(String, String)], key: &str) -> Option<&'a str> {
    attrs.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
}

fn drive(element: &str, attrs: &[(String, String)]) -> Result<DriveExt, UrdfError> {
    let mut d = DriveExt::default();
    let get = |a: &str| get(attrs, a);
    let one = |a: &str| get(a).map(|t| numbers::<1>(element, a, t).map(|v| v[0])).transpose();
    let two = |a: &str| get(a).map(|t| numbers::<2>(element, a, t)).transpose();
    if let Some(v) = one("motor_inertia")? {
        d.motor.motor_inertia = v;
    }
    if let Some(v) = one("motor_mass")? {
        d.motor.motor_mass = v;
    }
    if let Some(v) = one("gear_ratio")? {
        d.motor.gear_ratio = v;
    }
    if let Some(v) = one("viscous")? {
        d.motor.viscous = v;
    }
    if let Some(v) = two("coulomb")? {
        d.motor.coulomb = v;
    }
    d.link_coulomb = two("link_coulomb")?;
    d.qlim = two("qlim")?;
    Ok(d)
}

fn model(out: &mut ModelExt, attrs: &[(String, String)]) -> Result<(), UrdfError> {
    if let Some(g) = get(attrs, "gravity") {
        out.gravity = Some(numbers::<3>("<serialink:model>", "gravity", g)?);
    }
    if let Some(r) = get(attrs, "rotor_model") {
        out.rotor_model = Some(match r.trim() {
            "reflected" => RotorModel::Reflected,
            "full" => RotorModel::Full,
            _ => {
                return Err(UrdfError::Extension {
                    element: "<serialink:model>".into(),
                    attribute: "rotor_model".into(),
                    value: r.to_string(),
                    reason: "expected `reflected` or `full`",
                });
            }
        });
    }
    Ok(())
}

/// Reads the extension elements of a URDF document: `<serialink:model>` children of the root
/// element and the first `<serialink:drive>` child of each `<joint>` child of the root, in one
/// streaming pass (memory: the open elements). Documents that never mention the namespace
/// are not read a second time.
pub(crate) fn read(text: &str) -> Result<Extensions, UrdfError> {
    let mut out = Extensions::default();
    if !text.contains(SERIALINK_NS) {
        return Ok(out);
    }
    let mut reader = NsReader::from_str(text);
    let mut depth = 0usize;
    // the `<joint>` child of the root being read: its name, and whether its drive was read
    let mut joint: Option<(String, bool)> = None;
    loop {
        let (ns, event) = reader.read_resolved_event().map_err(|e| UrdfError::Parse { message: e.to_string() })?;
        let ours = matches!(ns, ResolveResult::Bound(n) if n.as_ref() == SERIALINK_NS.as_bytes());
        let (e, open) = match event {
            Event::Start(e) => (e, true),
            Event::Empty(e) => (e, false),
            Event::End(_) => {
                if depth == 2 {
                    joint = None;
                }
                depth = depth.saturating_sub(1);
                continue;
            }
            Event::Eof => return Ok(out),
            _ => continue,
        };
        let level = depth + 1;
        let name = e.local_name();
        match (level, name.as_ref()) {
            (2, b"model") if ours => model(&mut out.model, &attributes(&e)?)?,
            (2, b"joint") if !ours => {
                let name = get(&attributes(&e)?, "name").unwrap_or_default().to_string();
                joint = open.then_some((name, false));
            }
            (3, b"drive") if ours => {
                if let Some((name, read @ false)) = &mut joint {
                    let element = format!("joint `{name}` <serialink:drive>");
                    out.drives.insert(name.clone(), drive(&element, &attributes(&e)?)?);
                    *read = true;
                }
            }
            _ => {}
        }
        if open {
            depth = level;
        }
    }
}
