//! `demo --out DIR` never writes through a symbolic link (issue 28, item 6): not when DIR is
//! a link to a folder (with or without `--force`, with or without a trailing slash), nor
//! through a link inside DIR.

use super::*;

/// The heading an earlier demo's `report.md` starts with.
const EARLIER_REPORT: &str = "# serialink demo: the seed report's experiments\n";

#[cfg(unix)]
#[test]
fn demo_refuses_an_out_folder_that_is_a_symbolic_link() {
    let dir = fresh_dir("demo_linked_out");
    let (real, link) = (dir.join("real"), dir.join("o"));
    std::fs::create_dir(&real).unwrap();
    std::os::unix::fs::symlink(&real, &link).unwrap();
    let shown = s(&link).to_string();
    let spellings = [shown.clone(), format!("{shown}/"), format!("{shown}//"), format!("{shown}/.")];
    // an empty folder, a folder of someone else's files, and one with an earlier demo's report
    // (which the demo rewrites without --force when it is not behind a link)
    let contents: [&[(&str, &str)]; 3] =
        [&[], &[("notes.txt", "user data")], &[("report.md", EARLIER_REPORT), ("notes.txt", "user data")]];
    for files in contents {
        for (name, text) in files {
            std::fs::write(real.join(name), text).unwrap();
        }
        let before = entries(&real);
        for out in &spellings {
            for force in [false, true] {
                let mut args = vec!["demo", "--quick", "--format", "svg", "--out", out.as_str()];
                if force {
                    args.push("--force");
                }
                user_error(&args, &["symbolic link", out.as_str()]);
                assert_eq!(entries(&real), before, "{args:?} wrote through the link");
            }
        }
    }
    // a dangling link, with a trailing slash too: not followed to make a folder
    let dangling = dir.join("dangling");
    std::os::unix::fs::symlink(dir.join("nowhere"), &dangling).unwrap();
    for out in [s(&dangling).to_string(), format!("{}/", s(&dangling))] {
        user_error(&["demo", "--quick", "--out", &out], &["symbolic link"]);
        assert!(!dir.join("nowhere").exists(), "--out {out} made the link's target");
    }
}

#[cfg(unix)]
#[test]
fn demo_refuses_a_folder_holding_a_symbolic_link() {
    let dir = fresh_dir("demo_link_inside");
    let victim = dir.join("victim.png");
    std::fs::write(&victim, "keep").unwrap();
    let out = dir.join("out");
    std::fs::create_dir(&out).unwrap();
    std::fs::write(out.join("report.md"), EARLIER_REPORT).unwrap();
    // a file the demo writes, as a link to a file outside the folder
    std::os::unix::fs::symlink(&victim, out.join("ik_R.png")).unwrap();
    for force in [false, true] {
        let mut args = vec!["demo", "--quick", "--format", "png", "--out", s(&out)];
        if force {
            args.push("--force");
        }
        user_error(&args, &["ik_R.png", "symbolic link"]);
        assert_eq!(std::fs::read_to_string(&victim).unwrap(), "keep");
        assert_eq!(entries(&out), ["ik_R.png", "report.md"], "{args:?} wrote into the folder");
    }
    // the report itself as a link: not taken for an earlier demo, and refused with --force
    std::fs::remove_file(out.join("ik_R.png")).unwrap();
    std::fs::remove_file(out.join("report.md")).unwrap();
    let elsewhere = dir.join("elsewhere.md");
    std::fs::write(&elsewhere, EARLIER_REPORT).unwrap();
    std::os::unix::fs::symlink(&elsewhere, out.join("report.md")).unwrap();
    user_error(&["demo", "--quick", "--out", s(&out)], &["not empty"]);
    user_error(&["demo", "--quick", "--out", s(&out), "--force"], &["report.md", "symbolic link"]);
    assert_eq!(std::fs::read_to_string(&elsewhere).unwrap(), EARLIER_REPORT);
}
