//! Figures as PNG (1600 px wide), GIF animations and SVG: `--plot FILE.png|FILE.svg` and
//! `demo --format png|svg|both`.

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
    ok(&["ik", "planar3", "--planar", "2,2,pi/2", "--q-des", "0,pi/2,0", "--plot", s(&png)]);
    let (w, h) = png_size(&png);
    assert_eq!(w, 1600);
    assert!(h > 1000, "{h}: drawn to the SVG's proportions");
    // the same figure as SVG still is SVG text
    let svg = tmp("ik_planar3_again.svg");
    ok(&["ik", "planar3", "--planar", "2,2,pi/2", "--plot", s(&svg)]);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg") && text.contains("final posture") && text.contains("‖e‖ = "), "{text:.200}");
}

#[test]
fn simulate_plot_png_is_1600_px_wide() {
    let png = tmp("sim.PNG");
    let _ = std::fs::remove_file(&png);
    ok(&["simulate", "pendulum3", "--duration", "1", "--dt", "0.01", "--plot", s(&png)]);
    assert_eq!(png_size(&png).0, 1600);
}

#[test]
fn demo_format_png_writes_pngs_and_gifs_only() {
    let out = tmp("demo_png");
    let _ = std::fs::remove_dir_all(&out);
    ok(&["demo", "--quick", "--format", "png", "--out", s(&out)]);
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
    ok(&["demo", "--quick", "--format", "svg", "--out", s(&out)]);
    assert_eq!(files_with(&out, "svg").len(), 13);
    assert!(files_with(&out, "png").is_empty() && files_with(&out, "gif").is_empty());
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("](ik_R.svg)") && !report.contains(".png") && !report.contains(".gif"));
}

#[test]
fn unknown_figure_format_is_a_usage_error() {
    let (code, _, err) = run(&["demo", "--format", "jpeg", "--out", s(&tmp("demo_jpeg"))]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("png") && err.contains("svg") && err.contains("both"), "{err}");
}

#[test]
fn demo_captions_and_legends_say_what_the_figures_show() {
    let out = tmp("demo_captions");
    let _ = std::fs::remove_dir_all(&out);
    ok(&["demo", "--quick", "--format", "svg", "--out", s(&out)]);
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    // the joint-angle captions: "the other joints" only where there are other joints
    let caption = |name: &str| {
        let start = report.find(&format!("*{name}: joint coordinates")).unwrap();
        report[start..].lines().next().unwrap().to_string()
    };
    assert!(!caption("pendulum1").contains("other joints"), "{}", caption("pendulum1"));
    assert!(caption("pendulum3").contains("the other joints straight"), "{}", caption("pendulum3"));
    // the red stub at the end effector is in the legend of every planar IK figure
    for stem in ["ik_R", "ik_C", "ik_S", "ik_half_heart", "ik_E_secondary_off", "ik_F_secondary_on"] {
        let svg = std::fs::read_to_string(out.join(format!("{stem}.svg"))).unwrap();
        assert!(svg.contains("end effector and its x axis"), "{stem}.svg");
    }
    // the energy figures draw the total black, 3 px wide, and say so
    for name in ["pendulum1", "pendulum3"] {
        let svg = std::fs::read_to_string(out.join(format!("{name}_energy.svg"))).unwrap();
        assert!(svg.contains(r##"stroke="#000000" stroke-width="3""##), "{name}_energy.svg");
    }
    assert!(report.contains("(black, dashed, drawn over the other curves)"));
    // the two panels of pendulum3's joint figure put their legends in the same place
    let svg = std::fs::read_to_string(out.join("pendulum3_joints.svg")).unwrap();
    let xs: Vec<&str> = svg
        .lines()
        .filter(|l| l.starts_with("<rect") && l.contains(r#"opacity="0.4" fill="none""#))
        .map(|l| l.split(" x=\"").nth(1).unwrap().split('"').next().unwrap())
        .collect();
    assert_eq!(xs.len(), 2, "{xs:?}");
    assert_eq!(xs[0], xs[1], "the legends of pendulum3_joints.svg");
}
