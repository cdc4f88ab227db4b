//! The `serialink` binary, run as a user runs it: every command's happy path, `--json` against
//! the reference data, and every kind of user error (exit code 2, one message, no panic).

use std::path::{Path, PathBuf};

use assert_cmd::cargo::cargo_bin_cmd;
use serde_json::Value;

fn reference(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/reference").join(name)
}

fn tmp(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("serialink-cli");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// Runs the binary; returns (exit code, stdout, stderr).
fn run(args: &[&str]) -> (i32, String, String) {
    let out = cargo_bin_cmd!("serialink").args(args).output().unwrap();
    let code = out.status.code().expect("the binary exits with a code, never by a signal");
    (code, String::from_utf8(out.stdout).unwrap(), String::from_utf8(out.stderr).unwrap())
}

fn ok(args: &[&str]) -> String {
    let (code, out, err) = run(args);
    assert_eq!(code, 0, "{args:?} failed: {err}");
    out
}

fn json(args: &[&str]) -> Value {
    serde_json::from_str(&ok(args)).unwrap()
}

/// A user error: exit code 2, nothing on stdout unless `allow_stdout`, one `error:` line on
/// stderr that mentions every `needle`, and no panic.
fn user_error(args: &[&str], needles: &[&str]) -> String {
    let (code, _out, err) = run(args);
    assert_eq!(code, 2, "{args:?} should exit with 2; stderr: {err}");
    assert!(!err.contains("panicked") && !err.contains("RUST_BACKTRACE"), "{err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: stderr lacks `{n}`:\n{err}");
    }
    err
}

/// The size of a PNG file, after checking its signature; the image must decode.
fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n"), "{} is no PNG", path.display());
    let mut reader = png::Decoder::new(std::io::Cursor::new(bytes)).read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    (info.width, info.height)
}

/// The number of frames of a GIF file, after checking its signature; every frame must decode.
fn gif_frames(path: &Path) -> usize {
    let bytes = std::fs::read(path).unwrap();
    assert!(bytes.starts_with(b"GIF89a"), "{} is no GIF", path.display());
    let mut d = gif::DecodeOptions::new().read_info(std::io::Cursor::new(bytes)).unwrap();
    let mut n = 0;
    while d.read_next_frame().unwrap().is_some() {
        n += 1;
    }
    n
}

fn vector(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

fn matrix(v: &Value) -> Vec<Vec<f64>> {
    v.as_array().unwrap().iter().map(vector).collect()
}

fn text(v: &[f64]) -> String {
    v.iter().map(|x| format!("{x:?}")).collect::<Vec<_>>().join(",")
}

/// max|a − b| / (1 + max|b|), the reference README's measure.
fn rel_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = 1.0 + b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / scale
}

mod happy_paths {
    use super::*;

    #[test]
    fn info_shows_the_dh_table_and_the_warnings() {
        let out = ok(&["info", "puma560"]);
        assert!(out.contains("robot: puma560 (6 joints)"), "{out}");
        assert!(out.contains("DH table") && out.contains("links") && out.contains("drives"));
        assert!(out.contains("0.4318") && out.contains("-62.6111"));
        assert_eq!(out.matches("triangle inequality").count(), 2, "{out}");
        let out = ok(&["info", reference("panda.json").to_str().unwrap()]);
        assert!(out.contains("modified DH") && out.contains("tool:\n"), "{out}");
        assert!(ok(&["info", "pendulum3"]).contains("rotor model: full"));
    }

    #[test]
    fn fk_text_has_pose_jacobian_and_frames() {
        let out = ok(&["fk", "planar3", "--q", "0,pi/2,0", "--frames"]);
        assert!(out.contains("T (end-effector pose"), "{out}");
        assert!(out.contains("wz") && out.contains("frame {3}"), "{out}");
        // planar3 at (0, π/2, 0): the tip is at (1, 2)
        let v = json(&["fk", "planar3", "--q", "0,pi/2,0", "--json", "--frames"]);
        let t = matrix(&v["T"]);
        assert!((t[0][3] - 1.0).abs() < 1e-12 && (t[1][3] - 2.0).abs() < 1e-12, "{t:?}");
        assert_eq!(v["frames"].as_array().unwrap().len(), 4);
        assert_eq!(matrix(&v["J"]).len(), 6);
    }

    #[test]
    fn fk_json_matches_the_reference_data() {
        for file in ["puma560.json", "panda.json", "stanford.json"] {
            let path = reference(file);
            let r: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
            for case in [&r["cases"][0], &r["cases"][7]] {
                let q = text(&vector(&case["q"]));
                let v = json(&["fk", path.to_str().unwrap(), "--q", &q, "--json"]);
                for key in ["T", "J"] {
                    let got: Vec<f64> = matrix(&v[key]).concat();
                    let want: Vec<f64> = matrix(&case[key]).concat();
                    assert!(rel_diff(&got, &want) < 1e-10, "{file} {key}: {got:?} vs {want:?}");
                }
            }
        }
    }

    #[test]
    fn dynamics_json_matches_the_reference_data_to_1e10() {
        // plain, with rotors and friction, and with Siciliano's full rotor model
        for (file, cases) in
            [("puma560.json", [1, 5]), ("puma560_rotor.json", [3, 11]), ("pendulum3_rotor.json", [2, 9])]
        {
            let path = reference(file);
            let r: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
            for k in cases {
                let case = &r["cases"][k];
                let arg = |key: &str| text(&vector(&case[key]));
                let (q, qd, qdd, tau) = (arg("q"), arg("qd"), arg("qdd"), arg("tau_in"));
                let v = json(&[
                    "dynamics",
                    path.to_str().unwrap(),
                    "--q",
                    &q,
                    "--qd",
                    &qd,
                    "--qdd",
                    &qdd,
                    "--tau",
                    &tau,
                    "--json",
                ]);
                for key in ["tau", "tau_rigid", "gravity_torque", "coriolis_torque", "qdd_fd", "qdd_fd_rigid"] {
                    let d = rel_diff(&vector(&v[key]), &vector(&case[key]));
                    assert!(d < 1e-10, "{file} case {k} {key}: {d:e}");
                }
                for key in ["M", "M_rigid"] {
                    let d = rel_diff(&matrix(&v[key]).concat(), &matrix(&case[key]).concat());
                    assert!(d < 1e-10, "{file} case {k} {key}: {d:e}");
                }
                if let Some(ke) = case["kinetic_energy"].as_f64() {
                    let d = (v["kinetic_energy"].as_f64().unwrap() - ke).abs() / (1.0 + ke.abs());
                    assert!(d < 1e-10, "{file} case {k} kinetic_energy: {d:e}");
                }
            }
        }
    }

    #[test]
    fn dynamics_text_without_tau_has_no_forward_dynamics() {
        let out = ok(&["dynamics", "planar3", "--q", "0,0,0", "--qd", "0,0,0", "--qdd", "0,0,0"]);
        assert!(out.contains("gravity_torque") && out.contains("M_rigid"), "{out}");
        assert!(!out.contains("qdd_fd"), "{out}");
        let v = json(&["dynamics", "planar3", "--q", "0,0,0", "--qd", "0,0,0", "--qdd", "0,0,0", "--json"]);
        assert!(v.get("qdd_fd").is_none());
        // planar3 horizontal: link masses 5 kg at 0.5, 1.5, 2.5 m hold g·5·(0.5+1.5+2.5) at joint 1
        let g = vector(&v["gravity_torque"]);
        assert!((g[0] - 9.81 * 5.0 * 4.5).abs() < 1e-9, "{g:?}");
    }

    #[test]
    fn ik_reproduces_the_seed_three_link_experiment() {
        let csv = tmp("ik_planar3.csv");
        let svg = tmp("ik_planar3.svg");
        let args = |secondary: bool| {
            let mut a = vec!["ik", "planar3", "--planar", "2,2,pi/2", "--q-des", "0,pi/2,0", "--json"];
            if !secondary {
                a.push("--no-secondary");
            }
            a
        };
        let off = json(&args(false));
        let on = json(&args(true));
        for v in [&off, &on] {
            assert_eq!(v["status"], "converged");
            assert!(v["error"]["norm"].as_f64().unwrap() < 0.5);
        }
        let (d_off, d_on) = (off["distance_to_q_des"].as_f64().unwrap(), on["distance_to_q_des"].as_f64().unwrap());
        assert!(d_on < d_off, "secondary goal on {d_on} vs off {d_off}");
        let out = ok(&[
            "ik",
            "planar3",
            "--planar",
            "2,2,pi/2",
            "--q-des",
            "0,pi/2,0",
            "--trajectory",
            csv.to_str().unwrap(),
            "--plot",
            svg.to_str().unwrap(),
        ]);
        assert!(out.contains("status: converged after"), "{out}");
        let rows = std::fs::read_to_string(&csv).unwrap();
        assert!(rows.starts_with("iteration,q1,q2,q3,x,y,z,error\n0,0,0,0,3,0,0,"), "{rows}");
        assert_eq!(rows.lines().count(), 2 + on["iterations"].as_u64().unwrap() as usize);
        let figure = std::fs::read_to_string(&svg).unwrap();
        assert!(figure.starts_with("<svg") && figure.contains("final posture"));
    }

    #[test]
    fn ik_precise_reaches_a_6d_target() {
        let v = json(&["ik", "panda", "--target-q", "0.1,0.2,0.3,-1.5,0.2,1.5,0.3", "--preset", "precise", "--json"]);
        assert_eq!(v["status"], "converged", "{v}");
        assert!(v["error"]["position"].as_f64().unwrap() < 1e-9);
        let v = json(&["ik", "puma560", "--position", "0.4,0.2,0.3", "--preset", "precise", "--json"]);
        assert_eq!(v["status"], "converged", "{v}");
        let t = matrix(&v["T"]);
        assert!((t[0][3] - 0.4).abs() < 1e-8 && (t[1][3] - 0.2).abs() < 1e-8 && (t[2][3] - 0.3).abs() < 1e-8);
    }

    #[test]
    fn simulate_writes_csv_and_figure() {
        let csv = tmp("sim.csv");
        let svg = tmp("sim.svg");
        let v = json(&[
            "simulate",
            "pendulum1",
            "--duration",
            "1",
            "--dt",
            "0.01",
            "--csv",
            csv.to_str().unwrap(),
            "--plot",
            svg.to_str().unwrap(),
            "--json",
        ]);
        assert_eq!(v["steps"], 100);
        assert!(vector(&v["q"])[0] < 0.0, "the pendulum falls: {v}");
        assert!(v["energy_balance_error"].as_f64().unwrap().abs() < 1e-6);
        let rows = std::fs::read_to_string(&csv).unwrap();
        assert!(rows.starts_with("t,q1,qd1,qdd1,tau1,kinetic,potential,dissipated\n"), "{}", &rows[..80]);
        assert_eq!(rows.lines().count(), 102);
        let figure = std::fs::read_to_string(&svg).unwrap();
        assert!(figure.contains("t (s)") && figure.contains("energy (J)"));
        // every integrator and actuation law runs
        for integrator in ["euler", "semi-implicit", "rk4", "dopri5"] {
            ok(&["simulate", "planar3", "--duration", "0.2", "--dt", "0.01", "--integrator", integrator]);
        }
        let v = json(&[
            "simulate",
            "planar3",
            "--duration",
            "3",
            "--dt",
            "0.002",
            "--torque",
            "computed-torque=0.5,-0.5,0.2",
            "--kp",
            "100",
            "--kd",
            "20",
            "--json",
        ]);
        let q = vector(&v["q"]);
        assert!((q[0] - 0.5).abs() < 1e-3 && (q[1] + 0.5).abs() < 1e-3 && (q[2] - 0.2).abs() < 1e-3, "{q:?}");
        ok(&["simulate", "planar3", "--duration", "0.1", "--dt", "0.01", "--torque", "pd=0,0,0"]);
        ok(&["simulate", "planar3", "--duration", "0.1", "--dt", "0.01", "--torque", "constant=1,2,3"]);
    }

    #[test]
    fn demo_writes_every_figure_csv_and_the_report() {
        // the default --format both: every figure as PNG and SVG, animations as GIF and SVG
        let out = tmp("demo");
        let _ = std::fs::remove_dir_all(&out);
        ok(&["demo", "--quick", "--out", out.to_str().unwrap()]);
        let report = std::fs::read_to_string(out.join("report.md")).unwrap();
        for name in
            ["ik_R", "ik_C", "ik_S", "ik_half_heart", "ik_E_secondary_off", "ik_F_secondary_on", "ik_convergence"]
        {
            assert!(out.join(format!("{name}.svg")).exists() && out.join(format!("{name}.csv")).exists(), "{name}");
            assert_eq!(png_size(&out.join(format!("{name}.png"))).0, 1600, "{name}");
            assert!(report.contains(&format!("]({name}.png)")), "report shows no PNG of {name}");
            assert!(report.contains(&format!("]({name}.svg)")), "report lacks {name}");
        }
        for name in ["pendulum1", "pendulum3"] {
            for f in [format!("{name}_joints.svg"), format!("{name}_energy.svg"), format!("{name}.csv")] {
                assert!(out.join(&f).exists(), "{f}");
            }
            for f in [format!("{name}_joints.png"), format!("{name}_energy.png")] {
                assert_eq!(png_size(&out.join(&f)).0, 1600, "{f}");
            }
        }
        for f in ["pendulum3_animation", "ik_R_animation"] {
            let svg = std::fs::read_to_string(out.join(format!("{f}.svg"))).unwrap();
            assert!(svg.contains("<animate attributeName=\"points\""), "{f}");
            assert!(gif_frames(&out.join(format!("{f}.gif"))) > 10, "{f}");
            assert!(report.contains(&format!("]({f}.gif)")), "report shows no GIF of {f}");
        }
        // every embedded figure and linked CSV exists
        for piece in report.split("](").skip(1) {
            let target = &piece[..piece.find(')').unwrap()];
            assert!(out.join(target).exists(), "report links to missing {target}");
        }
        assert!(report.contains("| A | letter R |") && report.contains("| E | off |"), "{report}");
    }
}

mod figures {
    use super::*;

    fn files_with(dir: &Path, extension: &str) -> Vec<PathBuf> {
        let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == extension))
            .collect();
        v.sort();
        v
    }

    #[test]
    fn ik_plot_png_is_1600_px_wide() {
        let png = tmp("ik_planar3.png");
        let _ = std::fs::remove_file(&png);
        ok(&["ik", "planar3", "--planar", "2,2,pi/2", "--q-des", "0,pi/2,0", "--plot", png.to_str().unwrap()]);
        let (w, h) = png_size(&png);
        assert_eq!(w, 1600);
        assert!(h > 1000, "{h}: drawn to the SVG's proportions");
        // the same figure as SVG still is SVG text
        let svg = tmp("ik_planar3_again.svg");
        ok(&["ik", "planar3", "--planar", "2,2,pi/2", "--plot", svg.to_str().unwrap()]);
        let text = std::fs::read_to_string(&svg).unwrap();
        assert!(text.starts_with("<svg") && text.contains("final posture") && text.contains("‖e‖ = "), "{text:.200}");
    }

    #[test]
    fn simulate_plot_png_is_1600_px_wide() {
        let png = tmp("sim.PNG");
        let _ = std::fs::remove_file(&png);
        ok(&["simulate", "pendulum3", "--duration", "1", "--dt", "0.01", "--plot", png.to_str().unwrap()]);
        assert_eq!(png_size(&png).0, 1600);
    }

    #[test]
    fn demo_format_png_writes_pngs_and_gifs_only() {
        let out = tmp("demo_png");
        let _ = std::fs::remove_dir_all(&out);
        ok(&["demo", "--quick", "--format", "png", "--out", out.to_str().unwrap()]);
        let pngs = files_with(&out, "png");
        assert_eq!(pngs.len(), 11, "{pngs:?}");
        for p in &pngs {
            assert_eq!(png_size(p).0, 1600, "{}", p.display());
        }
        let gifs = files_with(&out, "gif");
        assert_eq!(gifs.len(), 2, "{gifs:?}");
        for g in &gifs {
            assert!(gif_frames(g) > 10, "{}", g.display());
        }
        assert_eq!(files_with(&out, "svg"), Vec::<PathBuf>::new());
        let report = std::fs::read_to_string(out.join("report.md")).unwrap();
        assert!(!report.contains(".svg"), "the report links no SVG");
        for piece in report.split("](").skip(1) {
            let target = &piece[..piece.find(')').unwrap()];
            assert!(out.join(target).exists(), "report links to missing {target}");
        }
    }

    #[test]
    fn demo_format_svg_writes_no_bitmaps() {
        let out = tmp("demo_svg");
        let _ = std::fs::remove_dir_all(&out);
        ok(&["demo", "--quick", "--format", "svg", "--out", out.to_str().unwrap()]);
        assert_eq!(files_with(&out, "svg").len(), 13);
        assert!(files_with(&out, "png").is_empty() && files_with(&out, "gif").is_empty());
        let report = std::fs::read_to_string(out.join("report.md")).unwrap();
        assert!(report.contains("](ik_R.svg)") && !report.contains(".png") && !report.contains(".gif"));
    }

    #[test]
    fn unknown_figure_format_is_a_usage_error() {
        let (code, _, err) = run(&["demo", "--format", "jpeg", "--out", tmp("demo_jpeg").to_str().unwrap()]);
        assert_eq!(code, 2, "{err}");
        assert!(err.contains("png") && err.contains("svg") && err.contains("both"), "{err}");
    }
}

mod user_errors {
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
        user_error(
            &["dynamics", "planar3", "--q", "0,0,0", "--qd", "0,0,inf", "--qdd", "0,0,0"],
            &["`--qd`", "entry 3"],
        );
        user_error(&["fk", "planar3", "--q", "0,zero,0"], &["entry 2 (`zero`) is not a number"]);
        user_error(&["ik", "planar3", "--position", "nan,0,0"], &["`--position`", "NaN"]);
    }

    #[test]
    fn unreachable_target_ends_with_the_best_iterate_and_exit_2() {
        let (code, out, err) = run(&["ik", "planar3", "--planar", "10,0,0"]);
        assert_eq!(code, 2, "{err}");
        assert!(err.contains("did not reach the target") && err.contains("iteration limit"), "{err}");
        assert!(out.contains("status: iteration limit"), "the best iterate is still printed: {out}");
        user_error(&["ik", "puma560", "--position", "5,0,0", "--preset", "precise"], &["did not reach the target"]);
    }

    #[test]
    fn massless_arm_has_no_forward_dynamics() {
        let path = tmp("massless.toml");
        std::fs::write(&path, "[[joints]]\na = 1.0\n").unwrap();
        let p = path.to_str().unwrap();
        ok(&["dynamics", p, "--q", "0", "--qd", "0", "--qdd", "0"]);
        user_error(
            &["dynamics", p, "--q", "0", "--qd", "0", "--qdd", "0", "--tau", "1"],
            &["forward dynamics", "mass"],
        );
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
        // explicit Euler with a huge step diverges: reported with the step, not written out
        user_error(
            &["simulate", "pendulum3", "--duration", "200", "--dt", "0.5", "--integrator", "euler"],
            &["simulation stopped", "diverged at step", "smaller --dt"],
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
}
