//! Every kind of user error: exit code 2, one message naming what and where, no panic.

use super::*;

#[test]
fn unknown_robot_lists_the_built_in_names() {
    user_error(&["info", "puma561"], &["unknown robot `puma561`", "puma560", "planar<N>"]);
    user_error(&["fk", "nosuch", "--q", "0"], &["unknown robot"]);
}

#[test]
fn bad_robot_file_names_file_line_and_field() {
    let path = tmp("typo.toml");
    std::fs::write(&path, "name = \"typo\"\n[[joints]]\na = 1.0\nmasss = 2.0\n").unwrap();
    let p = path.to_str().unwrap();
    user_error(&["info", p], &[p, "line 4", "masss"]);
    let path = tmp("nan_mass.toml");
    std::fs::write(&path, "[[joints]]\na = 1.0\n[[joints]]\nmass = nan\n").unwrap();
    user_error(&["fk", path.to_str().unwrap(), "--q", "0,0"], &["joint 2", "`mass`", "not finite"]);
    let path = tmp("broken.json");
    std::fs::write(&path, "{\"joints\": [ {\"a\": 1.0,, } ]}").unwrap();
    user_error(&["info", path.to_str().unwrap()], &["JSON", "line 1", "column"]);
    user_error(&["info", "does/not/exist.toml"], &["does/not/exist.toml"]);
}

#[test]
fn wrong_vector_length_names_flag_and_robot() {
    user_error(&["fk", "puma560", "--q", "0,0,0"], &["`--q` has 3 values", "puma560", "6 joints"]);
    user_error(
        &["dynamics", "planar3", "--q", "0,0,0", "--qd", "0,0", "--qdd", "0,0,0"],
        &["`--qd` has 2 values", "3 joints"],
    );
    user_error(&["ik", "planar3", "--planar", "1,2"], &["`--planar` takes 3 values"]);
}

#[test]
fn nan_and_garbage_name_the_entry() {
    user_error(&["fk", "planar3", "--q", "0,NaN,0"], &["`--q`", "entry 2 is NaN"]);
    user_error(&["dynamics", "planar3", "--q", "0,0,0", "--qd", "0,0,inf", "--qdd", "0,0,0"], &["`--qd`", "entry 3"]);
    user_error(&["fk", "planar3", "--q", "0,zero,0"], &["entry 2 (`zero`) is not a number"]);
    user_error(&["ik", "planar3", "--position", "nan,0,0"], &["`--position`", "NaN"]);
}

#[test]
fn massless_arm_has_no_forward_dynamics() {
    let path = tmp("massless.toml");
    std::fs::write(&path, "[[joints]]\na = 1.0\n").unwrap();
    let p = path.to_str().unwrap();
    ok(&["dynamics", p, "--q", "0", "--qd", "0", "--qdd", "0"]);
    user_error(&["dynamics", p, "--q", "0", "--qd", "0", "--qdd", "0", "--tau", "1"], &["forward dynamics", "mass"]);
}

#[test]
fn invalid_simulation_settings() {
    user_error(&["simulate", "planar3", "--duration", "-1", "--dt", "0.01"], &["`--duration`", "positive"]);
    user_error(&["simulate", "planar3", "--duration", "1", "--dt", "0"], &["`--dt`"]);
    user_error(
        &["simulate", "planar3", "--duration", "1", "--dt", "0.01", "--torque", "spin"],
        &["`--torque`", "pd=Q"],
    );
    user_error(
        &["simulate", "planar3", "--duration", "1", "--dt", "0.01", "--torque", "pd=0,0"],
        &["`--torque` has 2 values"],
    );
}

#[test]
fn clap_usage_errors_exit_2() {
    user_error(&["fk", "puma560"], &["--q"]);
    user_error(&["ik", "planar3"], &["required"]);
    user_error(&["ik", "planar3", "--planar", "1,1,0", "--position", "1,1,0"], &["cannot be used with"]);
    user_error(&["nosuchcommand"], &["unrecognized subcommand"]);
    user_error(
        &["simulate", "planar3", "--duration", "1", "--dt", "0.1", "--integrator", "leapfrog"],
        &["invalid value"],
    );
    let (code, out, _) = run(&["--help"]);
    assert_eq!(code, 0);
    for c in ["info", "fk", "dynamics", "ik", "simulate", "demo"] {
        assert!(out.contains(c), "{out}");
    }
}

#[test]
fn a_figure_with_an_unknown_extension_is_refused_naming_the_accepted_ones() {
    // `--plot f.jpg` wrote an SVG into f.jpg (issue 28, item 28)
    let dir = fresh_dir("plot_extension");
    for name in ["f.jpg", "f", "f.svg.gz", "f.PDF"] {
        let plot = dir.join(name);
        for args in [
            vec!["ik", "planar3", "--planar", "2,2,0", "--plot", s(&plot)],
            vec!["simulate", "pendulum1", "--duration", "0.1", "--dt", "0.01", "--plot", s(&plot)],
        ] {
            user_error(&args, &["`--plot`", name, ".svg", ".png"]);
        }
    }
    assert!(entries(&dir).is_empty(), "{:?}", entries(&dir));
    // any case of the two, and a device without an extension (an SVG)
    ok(&["ik", "planar3", "--planar", "2,2,0", "--plot", s(&dir.join("f.SVG"))]);
    ok(&["ik", "planar3", "--planar", "2,2,0", "--plot", s(&dir.join("f.Png"))]);
    assert!(ok(&["ik", "planar3", "--planar", "2,2,0", "--plot", "/dev/stdout"]).contains("<svg"));
}

#[test]
fn a_robot_file_without_an_extension_is_read_when_written_with_a_path() {
    // docs/cli.md's "write `./panda` for a file called `panda`" (issue 28, item 23): the ROBOT
    // rule sends `./panda` to the file, which dh-model reads by its content
    let dir = fresh_dir("extensionless_robot");
    std::fs::write(dir.join("panda"), TWO_LINK_TOML).unwrap();
    let (code, out, err) = run_in(Some(&dir), &["info", "./panda"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.starts_with("robot: two (2 joints)"), "{out}");
    // without the path it is the built-in, as docs/cli.md says
    assert!(ok(&["info", "panda"]).starts_with("robot: panda"));
}
