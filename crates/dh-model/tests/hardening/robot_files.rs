//! Items 4 and 5: robot files that are not regular files or too large are refused at once;
//! a UTF-8 byte-order mark is skipped in TOML and JSON, in files and in strings.

use std::path::Path;

use dh_model::{ModelError, Robot};

use crate::{load_within_10s, robot_text, temp_dir};

const DIAGONAL: [[f64; 3]; 3] = [[0.1, 0.0, 0.0], [0.0, 0.2, 0.0], [0.0, 0.0, 0.25]];

fn expect_not_regular(path: &Path, kind: &'static str) {
    let e = load_within_10s(path).unwrap_err();
    assert_eq!(e, ModelError::NotRegularFile { path: path.display().to_string(), kind });
    assert_eq!(e.to_string(), format!("robot file {}: not a regular file ({kind})", path.display()));
    // the same through the name-or-path entry point of the command-line tools
    assert!(matches!(Robot::load(path.to_str().unwrap()), Err(ModelError::NotRegularFile { .. })));
}

#[cfg(unix)]
#[test]
fn fifo_robot_file_is_refused_not_read_forever() {
    let dir = temp_dir("fifo");
    let fifo = dir.join("robot.toml");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status().expect("mkfifo runs");
    assert!(made.success());
    expect_not_regular(&fifo, "FIFO");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[cfg(unix)]
#[test]
fn symlink_to_dev_zero_is_refused_not_read_forever() {
    let dir = temp_dir("dev-zero");
    let link = dir.join("zero.json");
    std::os::unix::fs::symlink("/dev/zero", &link).unwrap();
    expect_not_regular(&link, "character device");
    // a symlink to a regular file is followed
    let target = dir.join("real.toml");
    std::fs::write(&target, robot_text(false, &DIAGONAL)).unwrap();
    let link = dir.join("link.toml");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    assert_eq!(load_within_10s(&link).unwrap(), Robot::from_file(&target).unwrap());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn directory_named_like_a_robot_file_is_refused() {
    let dir = temp_dir("directory");
    let sub = dir.join("robot.toml");
    std::fs::create_dir(&sub).unwrap();
    expect_not_regular(&sub, "directory");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn robot_file_over_64_mib_is_refused_unread() {
    let dir = temp_dir("large");
    let path = dir.join("huge.json");
    // sparse: no disk space, and the size alone refuses it
    std::fs::File::create(&path).unwrap().set_len((64 << 20) + 1).unwrap();
    let e = load_within_10s(&path).unwrap_err();
    assert_eq!(e, ModelError::FileTooLarge { path: path.display().to_string(), limit: 64 << 20 });
    assert_eq!(e.to_string(), format!("robot file {}: larger than 64 MiB, the limit for robot files", path.display()));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn text_that_is_not_utf8_says_so() {
    let dir = temp_dir("encoding");
    let utf16 = dir.join("utf16.toml");
    let text: Vec<u8> =
        [0xFF, 0xFE].into_iter().chain("[[joints]]\n".encode_utf16().flat_map(u16::to_le_bytes)).collect();
    std::fs::write(&utf16, text).unwrap();
    match Robot::from_file(&utf16) {
        Err(ModelError::Io { message, .. }) => assert!(message.contains("UTF-16"), "{message}"),
        other => panic!("{other:?}"),
    }
    let latin1 = dir.join("latin1.toml");
    std::fs::write(&latin1, b"name = \"caf\xE9\"\n").unwrap();
    match Robot::from_file(&latin1) {
        Err(ModelError::Io { message, .. }) => {
            assert!(message.contains("not UTF-8 text (invalid byte at offset 11)"), "{message}")
        }
        other => panic!("{other:?}"),
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn byte_order_mark_is_skipped_in_json_and_toml() {
    let dir = temp_dir("bom");
    for json in [false, true] {
        let text = robot_text(json, &DIAGONAL);
        let plain = if json { Robot::from_json_str(&text) } else { Robot::from_toml_str(&text) }.unwrap();
        let with_bom = format!("\u{feff}{text}");
        let from_str = if json { Robot::from_json_str(&with_bom) } else { Robot::from_toml_str(&with_bom) };
        assert_eq!(from_str.unwrap(), plain, "json = {json}");
        let path = dir.join(if json { "bom.json" } else { "bom.toml" });
        std::fs::write(&path, with_bom.as_bytes()).unwrap();
        assert_eq!(&std::fs::read(&path).unwrap()[..3], [0xEF, 0xBB, 0xBF]);
        assert_eq!(Robot::from_file(&path).unwrap(), plain, "{}", path.display());
    }
    // errors point where an editor (which hides the mark) shows them
    let bad_json = "{\"joints\": [{\"masss\": 1.0}]}";
    let bad_toml = "[[joints]]\nmasss = 1.0\n";
    for (json, bad) in [(true, bad_json), (false, bad_toml)] {
        let parse = |t: &str| if json { Robot::from_json_str(t) } else { Robot::from_toml_str(t) };
        let plain = parse(bad).unwrap_err();
        assert!(matches!(plain, ModelError::Parse { .. }), "{plain:?}");
        assert_eq!(parse(&format!("\u{feff}{bad}")).unwrap_err(), plain);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
