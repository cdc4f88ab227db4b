//! The streaming form equals the batch functions on the whole buffers, with stream rows in
//! its errors.

use batch::{
    BatchError, BatchModel, ChunkResults, ForwardDynamicsDerivativesOut, Quantities, RneaDerivativesOut, RneaOptions,
    StateChunk, StateRowMut, for_each_chunk,
};

use crate::support::{States, assert_rows_close, states};

/// Pushes the rows of `s` from row `next` on into the chunk, until it or `s` is full.
fn push_states(c: &mut StateChunk, s: &States, n: usize, next: &mut usize) {
    while *next < s.q.len() / n {
        let Some(r) = c.push() else { break };
        let i = *next * n..(*next + 1) * n;
        r.q.copy_from_slice(&s.q[i.clone()]);
        r.qd.copy_from_slice(&s.qd[i.clone()]);
        r.qdd.copy_from_slice(&s.qdd[i.clone()]);
        r.tau.copy_from_slice(&s.tau[i]);
        *next += 1;
    }
}

fn all() -> Quantities {
    Quantities {
        tau: true,
        mass: true,
        pose: true,
        jacobian: true,
        qdd: true,
        tau_derivatives: true,
        qdd_derivatives: true,
    }
}

#[test]
fn chunks_equal_the_whole_batch() {
    let m = BatchModel::builtin("panda").unwrap();
    let n = m.dof();
    let rows = 150;
    let s = states(m.robot(), rows, 5);
    let (mut tau, mut mm, mut t, mut j, mut qdd) = (
        vec![0.0; rows * n],
        vec![0.0; rows * n * n],
        vec![0.0; rows * 16],
        vec![0.0; rows * 6 * n],
        vec![0.0; rows * n],
    );
    batch::rnea(&m, &s.q, &s.qd, &s.qdd, &mut tau).unwrap();
    batch::mass_matrix(&m, &s.q, &mut mm).unwrap();
    batch::fk_jacobian(&m, &s.q, &mut t, &mut j).unwrap();
    batch::forward_dynamics(&m, &s.q, &s.qd, &s.tau, &mut qdd).unwrap();
    // the derivatives' matrices (their τ, q̈ and kink flags are not streamed)
    let mut d: [Vec<f64>; 5] = std::array::from_fn(|_| vec![0.0; rows * n * n]);
    let (mut v, mut kink) = (vec![0.0; rows * n], vec![false; rows * n]);
    let [a, b, c, e, f] = &mut d;
    let out = RneaDerivativesOut { tau: &mut v, dtau_dq: a, dtau_dqd: b, coulomb_kink: &mut kink };
    batch::rnea_derivatives(&m, &s.q, &s.qd, &s.qdd, RneaOptions::FULL, out).unwrap();
    let out =
        ForwardDynamicsDerivativesOut { qdd: &mut v, dqdd_dq: c, dqdd_dqd: e, dqdd_dtau: f, coulomb_kink: &mut kink };
    batch::forward_dynamics_derivatives(&m, &s.q, &s.qd, &s.tau, RneaOptions::FULL, out).unwrap();
    for chunk in [1, 7, 64, 1000] {
        let mut next = 0;
        let mut got: [Vec<f64>; 10] = Default::default();
        let mut firsts = Vec::new();
        let streamed = for_each_chunk::<BatchError, _, _>(
            &m,
            all(),
            chunk,
            |c| {
                push_states(c, &s, n, &mut next);
                Ok(())
            },
            |res| {
                firsts.push(res.first_row);
                assert_eq!(res.states.len(), res.rows());
                let derivatives = [res.dtau_dq, res.dtau_dqd, res.dqdd_dq, res.dqdd_dqd, res.dqdd_dtau];
                for (g, v) in got
                    .iter_mut()
                    .zip([res.tau, res.mass, res.poses, res.jacobian, res.qdd].into_iter().chain(derivatives))
                {
                    g.extend_from_slice(v);
                }
                Ok(())
            },
        )
        .unwrap();
        assert_eq!(streamed, rows);
        assert_eq!(firsts, (0..rows).step_by(chunk).collect::<Vec<_>>());
        for ((g, w), width) in got.iter().zip([&tau, &mm, &t, &j, &qdd]).zip([n, n * n, 16, 6 * n, n]) {
            assert_rows_close(&format!("chunk {chunk}"), g, w, width);
        }
        for (k, (g, w)) in got[5..].iter().zip(&d).enumerate() {
            assert_eq!(g, w, "chunk {chunk}: derivative {k}");
        }
    }
}

/// The error of a stream of 100 rows in chunks of 10 (row k set by `set(k, row)`), whose
/// chunks' results `check` sees.
fn error_of_100_rows(
    m: &BatchModel,
    what: Quantities,
    mut set: impl FnMut(usize, StateRowMut<'_>),
    check: impl FnMut(&ChunkResults<'_>) -> Result<(), BatchError>,
) -> BatchError {
    let mut next = 0usize;
    let fill = |c: &mut StateChunk| {
        while next < 100 {
            let Some(r) = c.push() else { break };
            set(next, r);
            next += 1;
        }
        Ok(())
    };
    for_each_chunk::<BatchError, _, _>(m, what, 10, fill, check).unwrap_err()
}

#[test]
fn only_the_quantities_asked_for_are_computed_and_errors_count_stream_rows() {
    let m = BatchModel::builtin("puma560").unwrap();
    let what = Quantities { pose: true, ..Quantities::default() };
    let set = |k: usize, r: StateRowMut<'_>| {
        r.q[1] = if k == 42 { f64::NAN } else { 0.1 };
        // q̇ is not read for poses: a NaN there is no error
        r.qd[0] = f64::NAN;
    };
    let e = error_of_100_rows(&m, what, set, |res| {
        assert!(res.tau.is_empty() && res.mass.is_empty() && res.jacobian.is_empty() && res.qdd.is_empty());
        let derivatives = [res.dtau_dq, res.dtau_dqd, res.dqdd_dq, res.dqdd_dqd, res.dqdd_dtau];
        assert!(derivatives.iter().all(|d| d.is_empty()));
        assert_eq!(res.poses.len(), res.rows() * 16);
        Ok(())
    });
    assert_eq!(e.to_string(), "row 42: `q[1]` is not finite (NaN)");
}

#[test]
fn a_result_that_overflows_is_named_by_its_quantity_and_stream_row() {
    // q̇ = 1e200 at stream row 57 (the sixth chunk of 10): q̇² overflows τ and q̈
    let m = BatchModel::builtin("puma560").unwrap();
    for (what, quantity) in [
        (Quantities { tau: true, qdd: true, ..Quantities::default() }, "tau"),
        (Quantities { qdd: true, ..Quantities::default() }, "qdd_fd"),
        (Quantities { tau_derivatives: true, ..Quantities::default() }, "dtau"),
    ] {
        let set = |k: usize, r: StateRowMut<'_>| {
            r.q.fill(0.3);
            r.qd.fill(if k == 57 { 1e200 } else { 0.5 });
            r.qdd.fill(0.1);
            r.tau.fill(1.0);
        };
        let e = error_of_100_rows(&m, what, set, |_| Ok(()));
        assert!(
            matches!(e, BatchError::NonFinite { quantity: Some(q), row: 57, .. } if q == quantity),
            "{quantity}: {e:?}"
        );
        assert!(e.to_string().starts_with(&format!("row 57: `{quantity}` is not finite")), "{e}");
    }
}

#[test]
fn one_family_of_derivatives_alone_leaves_the_other_empty() {
    let m = BatchModel::builtin("panda").unwrap();
    let n = m.dof();
    let s = states(m.robot(), 20, 6);
    for (inverse, forward) in [(true, false), (false, true)] {
        let what = Quantities { tau_derivatives: inverse, qdd_derivatives: forward, ..Quantities::default() };
        assert_eq!((what.needs_qd(), what.needs_qdd(), what.needs_tau_in()), (true, inverse, forward));
        let mut next = 0;
        for_each_chunk::<BatchError, _, _>(
            &m,
            what,
            8,
            |c| {
                push_states(c, &s, n, &mut next);
                Ok(())
            },
            |res| {
                let len = |on: bool| if on { res.rows() * n * n } else { 0 };
                assert_eq!([res.dtau_dq.len(), res.dtau_dqd.len()], [len(inverse); 2]);
                assert_eq!([res.dqdd_dq.len(), res.dqdd_dqd.len(), res.dqdd_dtau.len()], [len(forward); 3]);
                assert!(res.tau.is_empty() && res.qdd.is_empty() && res.mass.is_empty());
                Ok(())
            },
        )
        .unwrap();
    }
}
