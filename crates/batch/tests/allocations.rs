//! No batch call allocates per configuration: workspaces and SoA buffers are built once per
//! rayon task running at a time and kept by the model, so a repeated call allocates nothing
//! from a pool thread, and from a thread outside any pool only the one job rayon boxes for
//! each other thread of the global pool (a binary of its own, with the counting allocator).

#[global_allocator]
static ALLOCATOR: test_kit::CountingAllocator = test_kit::CountingAllocator;

use batch::{BatchModel, Lanes};
use test_kit::{SplitMix64, random_configuration, random_vector};

#[test]
fn allocations_do_not_grow_with_the_number_of_configurations() {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    for lanes in [Lanes::Auto, Lanes::PerRow] {
        let m = BatchModel::builtin("panda").unwrap().with_lanes(lanes);
        let n = m.dof();
        let rows = 4096;
        let mut rng = SplitMix64::new(4);
        let q: Vec<f64> = (0..rows).flat_map(|_| random_configuration(m.robot(), &mut rng)).collect();
        let qd = random_vector(rows * n, -1.0, 1.0, &mut rng);
        let mut out = vec![0.0; rows * n * n];
        let mut poses = vec![0.0; rows * 16];
        let mut jac = vec![0.0; rows * 6 * n];
        let check = |name: &str, call: &mut (dyn FnMut() + Send)| {
            let ((), a) = pool.install(|| test_kit::count_allocations(&mut *call));
            // 128 chunks of 32 rows: a handful of workspaces, never one per configuration
            assert!(a.this_thread < 200, "{name} {lanes:?}: {} allocations for {rows} rows", a.this_thread);
            // the model keeps its workspaces: the same call again builds none
            let ((), a) = pool.install(|| test_kit::count_allocations(&mut *call));
            assert_eq!(a.this_thread, 0, "{name} {lanes:?}: allocations on the second call");
            // from this thread, outside any pool: the calling thread works beside the global
            // pool's threads: it allocates the list of the pullers' workspaces, and rayon
            // boxes the job it spawns for each other thread. The caller takes every puller's
            // workspace before it spawns, so the second call builds none on this thread
            // however the scheduler shares the blocks (when each job took its own, a job
            // that ran late or at once left the first call with one workspace, and under load
            // the second built another here)
            let ((), a) = test_kit::count_allocations(&mut *call);
            let ((), a2) = test_kit::count_allocations(call);
            let helpers = rayon::current_num_threads() - 1;
            assert!(a.this_thread < 200, "{name} {lanes:?}: {} allocations outside the pool", a.this_thread);
            assert!(a2.this_thread <= 1 + helpers, "{name} {lanes:?}: {} allocations outside the pool", a2.this_thread);
        };
        check("rnea", &mut || batch::rnea(&m, &q, &qd, &qd, &mut out[..rows * n]).unwrap());
        check("gravity", &mut || batch::gravity(&m, &q, &mut out[..rows * n]).unwrap());
        check("fk_jacobian", &mut || batch::fk_jacobian(&m, &q, &mut poses, &mut jac).unwrap());
        check("mass_matrix", &mut || batch::mass_matrix(&m, &q, &mut out).unwrap());
        check("forward_dynamics", &mut || batch::forward_dynamics(&m, &q, &qd, &qd, &mut out[..rows * n]).unwrap());
    }
}

#[test]
fn a_one_state_call_of_any_quantity_allocates_nothing_once_its_workspaces_are_kept() {
    for robot in ["panda", "pendulum3"] {
        let m = BatchModel::builtin(robot).unwrap();
        let n = m.dof();
        let mut rng = SplitMix64::new(5);
        let q = random_configuration(m.robot(), &mut rng);
        let x = random_vector(n, -1.0, 1.0, &mut rng);
        let states = batch::States { q: &q, qd: &x, qdd: &x, tau: &x };
        for quantity in batch::Quantity::ALL {
            let mut out = vec![0.0; quantity.width(n)];
            batch::compute_one(&m, quantity, states, &mut out).unwrap();
            let (r, a) = test_kit::count_allocations(|| batch::compute_one(&m, quantity, states, &mut out));
            r.unwrap();
            assert_eq!(a.this_thread, 0, "{robot} {quantity}: allocations on the second one-state call");
        }
    }
}
