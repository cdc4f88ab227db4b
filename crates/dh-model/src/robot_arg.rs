//! The ROBOT argument rule that every interface shares (the command line, Python): which text
//! names a robot file rather than a built-in robot, which robot file is a URDF ([`RobotArg`]),
//! and how each is loaded.

use std::io::Read;
use std::path::Path;

use crate::{ModelError, Robot, UrdfOptions, UrdfReport};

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

/// What a ROBOT argument names, by the rule every interface shares ([`names_a_file`],
/// [`is_urdf_file`]): a built-in robot, a DH robot file, or a URDF file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RobotArg<'a> {
    /// A built-in name ([`Robot::builtin`]).
    Builtin(&'a str),
    /// A DH robot file (TOML or JSON, [`Robot::from_file`]).
    File(&'a Path),
    /// A URDF file ([`load_urdf`](crate::load_urdf)).
    Urdf(&'a Path),
}

impl<'a> RobotArg<'a> {
    /// What `arg` names.
    #[must_use]
    pub fn parse(arg: &'a str) -> Self {
        if !names_a_file(arg) {
            return Self::Builtin(arg);
        }
        let path = Path::new(arg);
        if is_urdf_file(path) { Self::Urdf(path) } else { Self::File(path) }
    }

    /// Loads the robot, a URDF with `urdf`'s chain and convention, and for a URDF the report
    /// of what the load merged and locked.
    ///
    /// # Errors
    /// The [`ModelError`] of [`Robot::builtin`], [`Robot::from_file`] or
    /// [`load_urdf`](crate::load_urdf) (a URDF's as [`ModelError::Urdf`]).
    pub fn load(self, urdf: &UrdfOptions) -> Result<(Robot, Option<UrdfReport>), ModelError> {
        match self {
            Self::Builtin(name) => Ok((Robot::builtin(name)?, None)),
            Self::File(path) => Ok((Robot::from_file(path)?, None)),
            Self::Urdf(path) => {
                let import = crate::load_urdf(path, urdf).map_err(|e| ModelError::Urdf(Box::new(e)))?;
                Ok((import.robot, Some(import.report)))
            }
        }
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
        // what a ROBOT argument names, and its load
        let arm = write("g.urdf", "<robot name=\"r\"><link name=\"a\"/></robot>");
        let arm = arm.to_str().unwrap();
        assert!(matches!(RobotArg::parse(arm), RobotArg::Urdf(_)));
        assert!(matches!(RobotArg::parse("planar3"), RobotArg::Builtin("planar3")));
        let toml = dir.join("c");
        assert!(matches!(RobotArg::parse(toml.to_str().unwrap()), RobotArg::File(_)));
        let (planar, report) = RobotArg::parse("planar3").load(&UrdfOptions::default()).unwrap();
        assert!(planar.dof() == 3 && report.is_none());
        assert!(matches!(RobotArg::parse(arm).load(&UrdfOptions::default()), Err(ModelError::Urdf(_))));
        assert!(matches!(
            RobotArg::parse("nosuchrobot").load(&UrdfOptions::default()),
            Err(ModelError::UnknownRobot { .. })
        ));
        // a folder, or nothing at all, is no URDF
        assert!(!is_urdf_file(&dir));
        assert!(!is_urdf_file(&dir.join("missing")));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
