//! Robot files: TOML and JSON with one schema ([`RobotSpec`]).

use std::io::Read;
use std::path::Path;

use linalg::{affine_to_rows, mat3_to_rows};

use crate::spec::{CoulombSpec, InertiaSpec, JointSpec, RobotSpec};
use crate::{ModelError, Robot};

fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rfind('\n').map_or(before.len(), |p| before.len() - p - 1) + 1;
    (line, col)
}

/// Parses TOML text into a spec (no validation beyond the schema). A leading UTF-8 byte-order
/// mark (U+FEFF) is skipped; lines and columns are counted without it.
///
/// # Errors
/// [`ModelError::Parse`] with the line, column and field path.
pub fn parse_toml(text: &str) -> Result<RobotSpec, ModelError> {
    let text = strip_bom(text);
    let parse_err = |e: &toml::de::Error, path: String| {
        let (line, column) = e.span().map_or((0, 0), |s| line_col(text, s.start));
        let mut message = e.message().trim().to_string();
        // toml says only "duplicate key": name it
        if let Some(key) = e.span().and_then(|s| text.get(s)).filter(|k| message == "duplicate key" && k.len() < 80) {
            message = format!("duplicate key `{}`", key.trim());
        }
        ModelError::Parse { format: "TOML", path, line, column, message }
    };
    let de = toml::Deserializer::parse(text).map_err(|e| parse_err(&e, String::new()))?;
    serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        parse_err(e.inner(), path)
    })
}

/// Parses JSON text into a spec (no validation beyond the schema). A leading UTF-8 byte-order
/// mark (U+FEFF) is skipped; lines and columns are counted without it.
///
/// # Errors
/// [`ModelError::Parse`] with the line, column and field path.
pub fn parse_json(text: &str) -> Result<RobotSpec, ModelError> {
    let text = strip_bom(text);
    let mut de = serde_json::Deserializer::from_str(text);
    let spec: RobotSpec = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        ModelError::Parse {
            format: "JSON",
            path,
            line: inner.line(),
            // serde_json says column 0 for an error at a newline: call it the line's first column
            column: inner.column().max(1),
            message: strip_position(&inner.to_string()),
        }
    })?;
    de.end().map_err(|e| ModelError::Parse {
        format: "JSON",
        path: String::new(),
        line: e.line(),
        column: e.column().max(1),
        message: strip_position(&e.to_string()),
    })?;
    Ok(spec)
}

/// serde_json appends " at line L column C"; the error carries them as fields already.
fn strip_position(msg: &str) -> String {
    match msg.rfind(" at line ") {
        Some(p) => msg[..p].to_string(),
        None => msg.to_string(),
    }
}

/// The text without a leading byte-order mark (editors on Windows write one; JSON forbids it,
/// TOML allows it).
fn strip_bom(text: &str) -> &str {
    text.strip_prefix('\u{feff}').unwrap_or(text)
}

/// The most a robot file may hold, 64 MiB: the largest robot file of the reference data is a
/// few kB, and a bound keeps a wrong path from filling memory.
pub(crate) const MAX_ROBOT_FILE_BYTES: u64 = 64 << 20;

/// What a robot file without a `.urdf`, `.toml` or `.json` extension is read as, by its first
/// character after a byte-order mark and whitespace: `<` URDF, `{` JSON, anything else TOML.
/// The format of [`ModelError::Parse`] then says so.
pub(crate) const TOML_BY_CONTENT: &str = "TOML (no .urdf, .toml or .json extension: read as TOML)";

/// Reads a robot file into a spec: `.toml` as TOML, `.json` as JSON, `.urdf` as a URDF (the
/// chain of the default [`UrdfOptions`](crate::UrdfOptions): the single leaf as tip, modified
/// DH); a file with another extension or none is read by its content: URDF if its first
/// character (after a byte-order mark and whitespace) is `<`, JSON if it is `{`, TOML
/// otherwise. Extensions are matched in any case.
///
/// Only regular files are read (symlinks are followed): a directory, a FIFO, a device or a
/// socket is refused before it is opened, as is a file over 64 MiB. A leading UTF-8
/// byte-order mark is skipped.
///
/// # Errors
/// [`ModelError::NotRegularFile`], [`ModelError::FileTooLarge`], [`ModelError::Io`] (also
/// for text that is not UTF-8), [`ModelError::Parse`] (for a file read as TOML by its
/// content, its format says so and lists the extensions), [`ModelError::Urdf`].
pub fn read_spec(path: &Path) -> Result<RobotSpec, ModelError> {
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    let text = read_text(path)?;
    match ext.as_deref() {
        Some("toml") => parse_toml(&text),
        Some("json") => parse_json(&text),
        Some("urdf") => urdf_spec(&text),
        _ if crate::robot_arg::starts_with_a_tag(text.as_bytes()) => urdf_spec(&text),
        _ => match strip_bom(&text).trim_start().chars().next() {
            Some('{') => parse_json(&text),
            _ => parse_toml(&text).map_err(|e| match e {
                ModelError::Parse { path, line, column, message, .. } => {
                    ModelError::Parse { format: TOML_BY_CONTENT, path, line, column, message }
                }
                other => other,
            }),
        },
    }
}

/// The spec of the default chain of URDF text.
fn urdf_spec(text: &str) -> Result<RobotSpec, ModelError> {
    match crate::urdf::load_urdf_str(strip_bom(text), &crate::UrdfOptions::default()) {
        Ok(import) => Ok(import.robot.to_spec()),
        Err(crate::UrdfError::Model(e)) => Err(e),
        Err(e) => Err(ModelError::Urdf(Box::new(e))),
    }
}

/// The UTF-8 text of a regular file of at most [`MAX_ROBOT_FILE_BYTES`].
///
/// # Errors
/// [`ModelError::NotRegularFile`], [`ModelError::FileTooLarge`], [`ModelError::Io`].
pub(crate) fn read_text(path: &Path) -> Result<String, ModelError> {
    let shown = || path.display().to_string();
    let io = |e: std::io::Error| ModelError::Io { path: shown(), message: e.to_string() };
    // metadata of the target, before opening: opening a FIFO blocks until a writer comes
    let check = |meta: &std::fs::Metadata| {
        if !meta.is_file() {
            return Err(ModelError::NotRegularFile { path: shown(), kind: file_kind(&meta.file_type()) });
        }
        if meta.len() > MAX_ROBOT_FILE_BYTES {
            return Err(ModelError::FileTooLarge { path: shown(), limit: MAX_ROBOT_FILE_BYTES });
        }
        Ok(())
    };
    check(&std::fs::metadata(path).map_err(io)?)?;
    let file = std::fs::File::open(path).map_err(io)?;
    // the same checks on what was opened (the path may have changed in between)
    check(&file.metadata().map_err(io)?)?;
    let bytes = read_capped(file, MAX_ROBOT_FILE_BYTES)
        .map_err(io)?
        .ok_or_else(|| ModelError::FileTooLarge { path: shown(), limit: MAX_ROBOT_FILE_BYTES })?;
    String::from_utf8(bytes).map_err(|e| {
        let bytes = e.as_bytes();
        let message = if bytes.starts_with(&[0xFF, 0xFE]) || bytes.starts_with(&[0xFE, 0xFF]) {
            "the file is UTF-16 text: save it as UTF-8".to_string()
        } else {
            format!("the file is not UTF-8 text (invalid byte at offset {})", e.utf8_error().valid_up_to())
        };
        ModelError::Io { path: shown(), message }
    })
}

/// At most `cap` bytes of `reader`: `None` if there are more (a file that grew after its size
/// was checked, or one whose size says nothing, such as those in `/proc`).
fn read_capped(reader: impl Read, cap: u64) -> std::io::Result<Option<Vec<u8>>> {
    let mut bytes = Vec::new();
    reader.take(cap.saturating_add(1)).read_to_end(&mut bytes)?;
    Ok((bytes.len() as u64 <= cap).then_some(bytes))
}

/// What a file that is not a regular file is, for [`ModelError::NotRegularFile`].
fn file_kind(t: &std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "FIFO";
        }
        if t.is_char_device() {
            return "character device";
        }
        if t.is_block_device() {
            return "block device";
        }
        if t.is_socket() {
            return "socket";
        }
    }
    if t.is_dir() { "directory" } else { "neither a file nor a directory" }
}

pub(crate) fn to_spec(robot: &Robot) -> RobotSpec {
    let rows4 = |t| affine_to_rows(t).iter().map(|r| r.to_vec()).collect::<Vec<_>>();
    let identity = linalg::DAffine3::IDENTITY;
    let joints = robot
        .joints()
        .iter()
        .map(|j| {
            let d = j.drive();
            JointSpec {
                name: Some(j.name().to_string()),
                kind: j.kind(),
                a: j.a(),
                alpha: j.alpha(),
                d: j.d(),
                theta: j.theta(),
                offset: j.offset(),
                qlim: j.qlim().map(|l| l.to_vec()),
                velocity_limit: j.velocity_limit(),
                effort_limit: j.effort_limit(),
                mass: j.link().mass,
                com: j.link().com.to_array().to_vec(),
                inertia: InertiaSpec::Matrix(mat3_to_rows(&j.link().inertia).iter().map(|r| r.to_vec()).collect()),
                motor_inertia: d.motor_inertia,
                motor_mass: d.motor_mass,
                gear_ratio: d.gear_ratio,
                viscous: d.viscous,
                coulomb: CoulombSpec::Pair(d.coulomb.to_vec()),
                link_viscous: d.link_viscous,
                link_coulomb: CoulombSpec::Pair(d.link_coulomb.to_vec()),
            }
        })
        .collect();
    let mut spec = RobotSpec::new(robot.name(), robot.convention(), joints);
    spec.rotor_model = robot.rotor_model();
    spec.gravity = robot.gravity().to_array().to_vec();
    spec.base = (*robot.base() != identity).then(|| rows4(robot.base()));
    spec.tool = (*robot.tool() != identity).then(|| rows4(robot.tool()));
    spec
}

impl RobotSpec {
    /// The spec as TOML text (a robot file) a person can edit: one key per line, vectors
    /// inline, matrices one row per line, numbers in the shortest form that reads back as the
    /// same `f64` (−0.0 as 0.0). Loading it gives this spec again.
    ///
    /// # Panics
    /// Never: every spec serialises (the schema has no maps and no `None` inside arrays).
    #[must_use]
    pub fn to_toml_string(&self) -> String {
        crate::toml_text::to_toml(self).expect("a robot spec always serialises")
    }

    /// The spec as pretty JSON text (a robot file).
    #[must_use]
    pub fn to_json_string(&self) -> String {
        serde_json::to_string_pretty(self).expect("a robot spec always serialises")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reading_stops_after_the_cap() {
        // an endless reader (like /dev/zero) ends at cap + 1 bytes
        assert_eq!(read_capped(std::io::repeat(0), 10).unwrap(), None);
        assert_eq!(read_capped(&[7u8; 10][..], 10).unwrap(), Some(vec![7; 10]));
        assert_eq!(read_capped(&[7u8; 11][..], 10).unwrap(), None);
        assert_eq!(read_capped(&[][..], 0).unwrap(), Some(vec![]));
    }

    #[test]
    fn a_byte_order_mark_is_skipped_once() {
        assert_eq!(strip_bom("\u{feff}{}"), "{}");
        assert_eq!(strip_bom("\u{feff}\u{feff}x"), "\u{feff}x");
        assert_eq!(strip_bom("x\u{feff}"), "x\u{feff}");
    }
}
