//! `urdf_load/<robot>`: parsing a URDF and extracting its DH model (modified convention), the
//! file read outside the timed loop: `Robot::from_urdf_str` on the text of
//! `tests/data/urdf/<robot>.urdf`, tip as in its reference file.

use criterion::{Criterion, criterion_group, criterion_main};
use dh_model::{Robot, UrdfOptions};
use std::hint::black_box;

const URDFS: &[(&str, &str)] = &[("panda", "panda_hand"), ("ur5", "tool0")];

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("urdf_load");
    for (name, tip) in URDFS {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../tests/data/urdf/{name}.urdf"));
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let opts = UrdfOptions::default().with_tip(*tip);
        assert_eq!(Robot::from_urdf_str(&text, &opts).unwrap().dof(), if *name == "panda" { 7 } else { 6 });
        g.bench_function(*name, |b| b.iter(|| black_box(Robot::from_urdf_str(black_box(&text), &opts).unwrap())));
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
