//! Classic fourth-order Runge–Kutta (Kutta 1901; Hairer, Nørsett & Wanner, *Solving Ordinary
//! Differential Equations I*, 1993, §II.1, Table 1.2 left).

use crate::SimError;
use crate::integrator::Rhs;

/// Stage buffers of [`rk4_step`], each of the state's length.
#[derive(Debug, Clone)]
pub(crate) struct Rk4Buffers {
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    tmp: Vec<f64>,
}

impl Rk4Buffers {
    pub(crate) fn new(len: usize) -> Self {
        Self { k2: vec![0.0; len], k3: vec![0.0; len], k4: vec![0.0; len], tmp: vec![0.0; len] }
    }
}

/// One RK4 step from t to t + Δt, `k1 = f(t, y)` given:
/// `y ← y + Δt/6·(k1 + 2k2 + 2k3 + k4)`.
pub(crate) fn rk4_step(
    f: &mut impl Rhs,
    t: f64,
    dt: f64,
    y: &mut [f64],
    k1: &[f64],
    b: &mut Rk4Buffers,
) -> Result<(), SimError> {
    let h2 = 0.5 * dt;
    for ((s, yi), k) in b.tmp.iter_mut().zip(y.iter()).zip(k1) {
        *s = yi + h2 * k;
    }
    f.eval(t + h2, &b.tmp, &mut b.k2)?;
    for ((s, yi), k) in b.tmp.iter_mut().zip(y.iter()).zip(&b.k2) {
        *s = yi + h2 * k;
    }
    f.eval(t + h2, &b.tmp, &mut b.k3)?;
    for ((s, yi), k) in b.tmp.iter_mut().zip(y.iter()).zip(&b.k3) {
        *s = yi + dt * k;
    }
    f.eval(t + dt, &b.tmp, &mut b.k4)?;
    let h6 = dt / 6.0;
    for i in 0..y.len() {
        y[i] += h6 * (k1[i] + 2.0 * (b.k2[i] + b.k3[i]) + b.k4[i]);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Oscillator;
    impl Rhs for Oscillator {
        fn eval(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), SimError> {
            dy[0] = y[1];
            dy[1] = -y[0];
            Ok(())
        }
    }

    #[test]
    fn fourth_order_on_harmonic_oscillator() {
        let err = |steps: usize| {
            let dt = 10.0 / steps as f64;
            let mut y = vec![1.0, 0.0];
            let mut k1 = vec![0.0; 2];
            let mut b = Rk4Buffers::new(2);
            for s in 0..steps {
                Oscillator.eval(s as f64 * dt, &y, &mut k1).unwrap();
                rk4_step(&mut Oscillator, s as f64 * dt, dt, &mut y, &k1, &mut b).unwrap();
            }
            (y[0] - 10.0f64.cos()).abs().max((y[1] + 10.0f64.sin()).abs())
        };
        let ratio = err(500) / err(1000);
        assert!((ratio - 16.0).abs() < 0.5, "ratio {ratio}");
    }
}
