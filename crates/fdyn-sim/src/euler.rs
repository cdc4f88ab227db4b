//! Explicit (forward) Euler (Euler 1768; Hairer, Nørsett & Wanner 1993, §I.7).

/// `y ← y + Δt·k1`, with `k1 = f(t, y)` already evaluated.
pub(crate) fn euler_step(y: &mut [f64], k1: &[f64], dt: f64) {
    for (yi, ki) in y.iter_mut().zip(k1) {
        *yi += dt * ki;
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn first_order_on_exponential_decay() {
        // y' = −y: the error at t = 1 halves when Δt halves
        let err = |steps: usize| {
            let dt = 1.0 / steps as f64;
            let mut y = [1.0];
            for _ in 0..steps {
                let k = [-y[0]];
                super::euler_step(&mut y, &k, dt);
            }
            (y[0] - (-1.0f64).exp()).abs()
        };
        let ratio = err(200) / err(400);
        assert!((ratio - 2.0).abs() < 0.05, "ratio {ratio}");
    }
}
