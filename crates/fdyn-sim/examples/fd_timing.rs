//! Quick min-of-batches timing of the three forward-dynamics methods (a noise-robust companion
//! of `cargo bench --bench forward_dynamics`): `cargo run --release -p fdyn-sim --example fd_timing`.
use dh_model::Robot;
use fdyn_sim::{Motors, RneaOptions};
use rnea_dynamics::{DynamicsWorkspace, FdMethod, FdWorkspace, aba_unchecked, forward_dynamics_unchecked};
use std::hint::black_box;
use std::time::Instant;
use test_kit::{SplitMix64, random_configuration, random_vector};

const OPTS: RneaOptions = RneaOptions { gravity: true, friction: false, motors: Motors::Model };

fn time(mut f: impl FnMut(usize)) -> (f64, f64) {
    let batch = 2000;
    let mut v: Vec<f64> = (0..31)
        .map(|r| {
            let t = Instant::now();
            for k in 0..batch {
                f(r * batch + k);
            }
            t.elapsed().as_nanos() as f64 / batch as f64
        })
        .collect();
    v.sort_by(f64::total_cmp);
    (v[0], v[v.len() / 2])
}

fn main() {
    let names: Vec<String> = std::env::args().skip(1).collect();
    let names = if names.is_empty() {
        ["puma560", "panda", "planar3", "planar7", "planar20", "planar50", "planar100"].map(String::from).to_vec()
    } else {
        names
    };
    println!(
        "{:<11} {:>22} {:>22} {:>22}   (ns per call: min / median of 31 batches)",
        "robot", "fd_rnea_columns", "fd_crba", "fd_aba"
    );
    for name in names {
        let r = Robot::builtin(&name).unwrap();
        let n = r.dof();
        let mut rng = SplitMix64::new(1);
        let qs: Vec<Vec<f64>> = (0..1000).map(|_| random_configuration(&r, &mut rng)).collect();
        let vs: Vec<Vec<f64>> = (0..1000).map(|_| random_vector(n, -2.0, 2.0, &mut rng)).collect();
        let ts: Vec<Vec<f64>> = (0..1000).map(|_| random_vector(n, -2.0, 2.0, &mut rng)).collect();
        let mut ws = FdWorkspace::new(&r);
        let mut aw = DynamicsWorkspace::new(&r);
        let cols = time(|k| {
            let k = k % 1000;
            black_box(forward_dynamics_unchecked(
                &r,
                &mut ws,
                FdMethod::RneaColumns,
                black_box(&qs[k]),
                &vs[k],
                &ts[k],
                OPTS,
            ));
        });
        let crba = time(|k| {
            let k = k % 1000;
            black_box(forward_dynamics_unchecked(&r, &mut ws, FdMethod::Crba, black_box(&qs[k]), &vs[k], &ts[k], OPTS));
        });
        let aba = time(|k| {
            let k = k % 1000;
            black_box(aba_unchecked(&r, &mut aw, black_box(&qs[k]), &vs[k], &ts[k], OPTS));
        });
        println!(
            "{name:<11} {:>10.0} / {:>9.0} {:>10.0} / {:>9.0} {:>10.0} / {:>9.0}",
            cols.0, cols.1, crba.0, crba.1, aba.0, aba.1
        );
        if std::env::var_os("FD_PARTS").is_some() {
            // the parts of CRBA + Cholesky: CRBA alone, bias (RNEA with q̈ = 0) alone
            let mut dw = DynamicsWorkspace::new(&r);
            let m = time(|k| {
                black_box(rnea_dynamics::crba_unchecked(&r, &mut dw, black_box(&qs[k % 1000]), Motors::Model));
            });
            let b = time(|k| {
                let k = k % 1000;
                black_box(rnea_dynamics::bias_torques_unchecked(&r, &mut dw, black_box(&qs[k]), &vs[k], OPTS));
            });
            println!("{:<11} parts: crba {:.0} ns, bias {:.0} ns (min)", "", m.0, b.0);
        }
    }
}
