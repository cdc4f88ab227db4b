//! The ROBOT argument rule that every interface shares (the command line, Python): which text
//! names a robot file rather than a built-in robot, and which robot file is a URDF.

use std::io::Read;
use std::path::Path;

/// Whether a ROBOT argument names a file: it contains a path separator or ends in `.toml`,
/// `.json` or `.urdf` (any case). Anything else is a built-in name, even when a file of that
/// name exists in the working folder (write `./panda` to read it).
#[must_use]
pub fn names_a_file(arg: &str) -> bool {
    let lower = arg.to_ascii_lowercase();
    arg.chars().any(std::path::is_separator) || [".toml", ".json", ".urdf"].iter().any(|e| lower.ends_with(e))
}

/// Whether the robot file at `path` is read as a URDF ([`read_spec`](crate::read_spec)'s
/// rule): its extension is `.urdf` (any case), or it is neither `.toml` nor `.json` and is a
/// regular file whose text starts with `<` after a UTF-8 byte-order mark and white space
/// (judged by its first 4 KiB). A file that is not a regular file or cannot be read is not
/// judged a URDF; reading it then says why.
#[must_use]
pub fn is_urdf_file(path: &Path) -> bool {
    match path.extension().map(|e| e.to_ascii_lowercase()) {
        Some(e) if e == "urdf" => true,
        Some(e) if e == "toml" || e == "json" => false,
        _ => starts_with_a_tag_on_disk(path),
    }
}

/// Whether `text` starts with `<` after a UTF-8 byte-order mark and white space.
pub(crate) fn starts_with_a_tag(text: &[u8]) -> bool {
    let text = String::from_utf8_lossy(text);
    text.strip_prefix('\u{feff}').unwrap_or(&text).trim_start().starts_with('<')
}

fn starts_with_a_tag_on_disk(path: &Path) -> bool {
    // metadata before opening: opening a FIFO would wait for a writer
    if !std::fs::metadata(path).is_ok_and(|m| m.is_file()) {
        return false;
    }
    let mut head = Vec::with_capacity(4096);
    std::fs::File::open(path).and_then(|f| f.take(4096).read_to_end(&mut head)).is_ok() && starts_with_a_tag(&head)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_separator_or_a_robot_file_extension_names_a_file() {
        for file in ["./panda", "arm.toml", "ARM.JSON", "x.Urdf", "dir/planar3", "/abs/robot"] {
            assert!(names_a_file(file), "{file}");
        }
        for name in ["panda", "planar3", "puma560", "tomljson", "panda.yaml", ""] {
            assert!(!names_a_file(name), "{name}");
        }
    }

    #[test]
    fn a_file_is_a_urdf_by_its_extension_or_else_by_its_first_character() {
        let dir = std::env::temp_dir().join(format!("dh-model-robot-arg-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let write = |name: &str, text: &str| {
            let p = dir.join(name);
            std::fs::write(&p, text).unwrap();
            p
        };
        assert!(is_urdf_file(&write("a", "\u{feff}\n  <robot/>")));
        assert!(is_urdf_file(&write("b.xml", "<robot/>")));
        assert!(!is_urdf_file(&write("c", "name = \"x\"")));
        assert!(!is_urdf_file(&write("d", "")));
        // the extension decides, whatever the text
        assert!(!is_urdf_file(&write("e.toml", "<robot/>")));
        assert!(is_urdf_file(&write("f.URDF", "name = \"x\"")));
        // a folder, or nothing at all, is no URDF
        assert!(!is_urdf_file(&dir));
        assert!(!is_urdf_file(&dir.join("missing")));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
