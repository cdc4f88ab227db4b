//! Semi-implicit (symplectic) Euler: the seed's integration loop (Hairer, Lubich & Wanner,
//! *Geometric Numerical Integration*, 2006, §I.1.2, "symplectic Euler").

/// The seed's step for `y = (q, q̇, extra…)` with n joints: `q̇ ← q̇ + Δt·q̈`, then
/// `q ← q + Δt·q̇` with the **new** q̇; the extra components (energy accumulators) advance
/// explicitly, `y ← y + Δt·k1`. `k1 = f(t, y)` holds `(q̇, q̈, …)` at the start of the step.
pub(crate) fn semi_implicit_step(n: usize, y: &mut [f64], k1: &[f64], dt: f64) {
    let (q, rest) = y.split_at_mut(n);
    let (qd, extra) = rest.split_at_mut(n);
    for (v, a) in qd.iter_mut().zip(&k1[n..2 * n]) {
        *v += dt * a;
    }
    for (x, v) in q.iter_mut().zip(qd.iter()) {
        *x += dt * v;
    }
    for (e, de) in extra.iter_mut().zip(&k1[2 * n..]) {
        *e += dt * de;
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn harmonic_oscillator_energy_stays_bounded() {
        // q̈ = −q: explicit Euler gains energy every step, symplectic Euler keeps it within O(Δt)
        let dt = 0.1;
        let mut y = [1.0, 0.0];
        let mut max_dev = 0.0f64;
        for _ in 0..100_000 {
            let k = [y[1], -y[0]];
            super::semi_implicit_step(1, &mut y, &k, dt);
            let e = 0.5 * (y[0] * y[0] + y[1] * y[1]);
            max_dev = max_dev.max((e - 0.5).abs());
        }
        assert!(max_dev < 0.06, "energy deviation {max_dev}");
        assert!(max_dev > 1e-3, "a first-order method cannot conserve energy exactly");
    }
}
