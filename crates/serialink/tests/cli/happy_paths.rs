//! Every command's happy path and `--json` against the reference data.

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
    for (file, cases) in [("puma560.json", [1, 5]), ("puma560_rotor.json", [3, 11]), ("pendulum3_rotor.json", [2, 9])] {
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
    for name in ["ik_R", "ik_C", "ik_S", "ik_half_heart", "ik_E_secondary_off", "ik_F_secondary_on", "ik_convergence"] {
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
    // the linearisation table: every real part ≤ 0 hanging down, one > 0 upright
    assert!(report.contains("### Linearisation at rest and upright\n\n`rnea_dynamics::linearize` gives"), "{report}");
    for name in ["pendulum1", "pendulum3"] {
        for (point, stable) in [("at rest", true), ("upright", false)] {
            let start = format!("| {name} | {point} |");
            let row = report.lines().find(|l| l.starts_with(&start)).unwrap_or_else(|| panic!("no row {start}"));
            let cells: Vec<&str> = row.split('|').map(str::trim).collect();
            let max_re: f64 = cells[5].parse().unwrap_or_else(|e| panic!("{row}: {e}"));
            assert_eq!(cells[6], if stable { "yes" } else { "no" }, "{row}");
            assert!(if stable { max_re < 0.0 } else { max_re > 0.1 }, "{row}");
            // 2n eigenvalues: n pairs hanging down (shown once each), 2n real ones upright for n = 1
            assert!(cells[4].contains('i') == stable || name == "pendulum3", "{row}");
        }
    }
    // a folder that holds an earlier demo's output is rewritten without --force
    ok(&["demo", "--quick", "--out", out.to_str().unwrap()]);
    assert!(entries(&out).iter().all(|e| !e.contains("serialink-tmp")));
}
