//! The bounds every URDF document is held to before any reader builds anything from it.
//!
//! One streaming quick-xml pass (no tree, memory bounded by the nesting depth) counts the
//! elements and follows the nesting. A document nested deeper than [`MAX_DEPTH`], with more
//! than [`MAX_ELEMENTS`] elements or with an element of more than [`MAX_ATTRIBUTES`]
//! attributes, or with more than [`MAX_LINKS`] links or joints, is refused with
//! [`UrdfError::TooDeep`], [`UrdfError::TooManyElements`], [`UrdfError::TooManyAttributes`]
//! or [`UrdfError::TooManyLinks`]; one that urdf-rs would have to read (see [`super::read`])
//! is held to [`MAX_FALLBACK_ELEMENTS`] ([`UrdfError::TooLargeForUrdfRs`]). urdf-rs's readers recurse once per nesting level and
//! keep several copies of the tree, so without these bounds a deep document overflows the
//! stack and a large one takes gigabytes. Every later pass is linear in the text.

use quick_xml::Reader;
use quick_xml::events::Event;

use super::UrdfError;

/// The deepest nesting of elements accepted (the root element is depth 1). URDFs nest a few
/// levels (`robot/link/visual/geometry/mesh` is 5); xacro output with plugin blocks stays
/// far below this.
pub const MAX_DEPTH: usize = 64;

/// The most elements a URDF may have: `Robot::to_urdf` of a 10 000-joint arm writes about a
/// fifth of this.
pub const MAX_ELEMENTS: usize = 1_000_000;

/// The most elements of a document that serialink's one-pass reader leaves to urdf-rs (a
/// URDF version ≥ 1.1, a DOCTYPE with an internal subset, geometry left in, or an error for
/// urdf-rs to word): urdf-rs keeps about 1 kB per element.
pub const MAX_FALLBACK_ELEMENTS: usize = 100_000;

/// The most attributes one element may have: the readers check each attribute name against
/// those before it, which is quadratic in their number. URDF elements have a few.
pub const MAX_ATTRIBUTES: usize = 256;

/// The most `<link>` and the most `<joint>` elements a URDF may have (each): every one is
/// kept in several forms while the tree is checked (about 0.6 kB a link), and a 10 000-joint
/// arm as `Robot::to_urdf` writes it has about 20 000 of each.
pub const MAX_LINKS: usize = 100_000;

/// What the scan saw.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Shape {
    /// Number of elements.
    pub(crate) elements: usize,
    /// Deepest nesting (the root element is depth 1).
    pub(crate) depth: usize,
}

/// Scans `text` once: its element count and nesting depth, or the bound it breaks.
///
/// # Errors
/// [`UrdfError::TooDeep`] at the first element nested deeper than [`MAX_DEPTH`],
/// [`UrdfError::TooManyElements`] at element [`MAX_ELEMENTS`] + 1,
/// [`UrdfError::TooManyAttributes`] at an element with more than [`MAX_ATTRIBUTES`],
/// [`UrdfError::TooManyLinks`] at `<link>` or `<joint>` [`MAX_LINKS`] + 1, and
/// [`UrdfError::Parse`]
/// for text that is not XML (with quick-xml's message and the byte offset).
pub(crate) fn scan(text: &str) -> Result<Shape, UrdfError> {
    let mut reader = Reader::from_str(text);
    // the depth is followed here; mismatched end tags are the readers' to word
    reader.config_mut().check_end_names = false;
    let mut shape = Shape { elements: 0, depth: 0 };
    let mut depth = 0usize;
    let (mut links, mut joints) = (0usize, 0usize);
    loop {
        let event = reader
            .read_event()
            .map_err(|e| UrdfError::Parse { message: format!("{e} (at byte {})", reader.error_position()) })?;
        let (e, open) = match event {
            Event::Start(e) => (e, true),
            Event::Empty(e) => (e, false),
            Event::End(_) => {
                depth = depth.saturating_sub(1);
                continue;
            }
            Event::Eof => return Ok(shape),
            _ => continue,
        };
        shape.elements += 1;
        if shape.elements > MAX_ELEMENTS {
            return Err(UrdfError::TooManyElements { limit: MAX_ELEMENTS });
        }
        let level = depth + 1;
        if level > MAX_DEPTH {
            return Err(UrdfError::TooDeep { limit: MAX_DEPTH, offset: reader.buffer_position() });
        }
        // without the duplicate check: linear; malformed attributes are the readers' to word
        if e.attributes().with_checks(false).count() > MAX_ATTRIBUTES {
            return Err(UrdfError::TooManyAttributes { limit: MAX_ATTRIBUTES, offset: reader.buffer_position() });
        }
        if level == 2 {
            let count = match e.local_name().as_ref() {
                b"link" => Some(("link", &mut links)),
                b"joint" => Some(("joint", &mut joints)),
                _ => None,
            };
            if let Some((element, count)) = count {
                *count += 1;
                if *count > MAX_LINKS {
                    return Err(UrdfError::TooManyLinks { element, limit: MAX_LINKS });
                }
            }
        }
        shape.depth = shape.depth.max(level);
        if open {
            depth = level;
        }
    }
}

/// Refuses a document with more elements than urdf-rs may be given.
///
/// # Errors
/// [`UrdfError::TooLargeForUrdfRs`].
pub(crate) fn check_fallback(shape: Shape) -> Result<(), UrdfError> {
    if shape.elements > MAX_FALLBACK_ELEMENTS {
        return Err(UrdfError::TooLargeForUrdfRs { elements: shape.elements, limit: MAX_FALLBACK_ELEMENTS });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn nested(n: usize) -> String {
        format!("<robot>{}{}</robot>", "<x>".repeat(n), "</x>".repeat(n))
    }

    #[test]
    fn depth_and_count_are_measured() {
        assert_eq!(scan("<robot><a/><b><c/></b></robot>").unwrap(), Shape { elements: 4, depth: 3 });
        assert_eq!(scan(&nested(MAX_DEPTH - 1)).unwrap().depth, MAX_DEPTH);
    }

    #[test]
    fn too_deep_is_refused_at_the_first_level_beyond_the_limit() {
        let e = scan(&nested(MAX_DEPTH)).unwrap_err();
        assert!(matches!(e, UrdfError::TooDeep { limit: MAX_DEPTH, .. }), "{e}");
        // unclosed elements count as nested
        let e = scan(&"<a>".repeat(100_000)).unwrap_err();
        assert!(matches!(e, UrdfError::TooDeep { limit: MAX_DEPTH, .. }), "{e}");
        assert!(e.to_string().contains("64"), "{e}");
    }

    #[test]
    fn too_many_elements_are_refused() {
        let many = format!("<robot>{}</robot>", "<x/>".repeat(MAX_ELEMENTS));
        let e = scan(&many).unwrap_err();
        assert_eq!(e, UrdfError::TooManyElements { limit: MAX_ELEMENTS });
        let fallback = Shape { elements: MAX_FALLBACK_ELEMENTS + 1, depth: 2 };
        let e = check_fallback(fallback).unwrap_err();
        assert_eq!(
            e,
            UrdfError::TooLargeForUrdfRs { elements: MAX_FALLBACK_ELEMENTS + 1, limit: MAX_FALLBACK_ELEMENTS }
        );
        assert!(check_fallback(Shape { elements: MAX_FALLBACK_ELEMENTS, depth: 2 }).is_ok());
    }

    #[test]
    fn too_many_links_or_joints_are_refused() {
        let links = format!("<robot>{}</robot>", "<link name=\"a\"/>".repeat(MAX_LINKS));
        assert!(scan(&links).is_ok());
        let e = scan(&links.replace("</robot>", "<link/></robot>")).unwrap_err();
        assert_eq!(e, UrdfError::TooManyLinks { element: "link", limit: MAX_LINKS });
        let e = scan(&links.replace("link", "joint").replace("</robot>", "<joint/></robot>")).unwrap_err();
        assert_eq!(e, UrdfError::TooManyLinks { element: "joint", limit: MAX_LINKS });
        // deeper ones are other elements (`<parent link>` is an attribute anyway)
        assert!(scan(&format!("<robot><x>{}</x></robot>", "<link/>".repeat(MAX_LINKS + 1))).is_ok());
    }

    #[test]
    fn an_element_with_too_many_attributes_is_refused() {
        let attrs = |n: usize| (0..n).map(|i| format!(" a{i}=\"1\"")).collect::<String>();
        assert!(scan(&format!("<robot{}/>", attrs(MAX_ATTRIBUTES))).is_ok());
        let e = scan(&format!("<robot><link{}/></robot>", attrs(MAX_ATTRIBUTES + 1))).unwrap_err();
        assert!(matches!(e, UrdfError::TooManyAttributes { limit: MAX_ATTRIBUTES, .. }), "{e}");
    }
}
