//! Adaptive Dormand–Prince 5(4) (Dormand & Prince, *A family of embedded Runge–Kutta
//! formulae*, J. Comput. Appl. Math. 6, 1980; Hairer, Nørsett & Wanner, *Solving Ordinary
//! Differential Equations I*, 1993, §II.5, Table 5.2, with the step-size control of §II.4).
//!
//! Seven stages, the last one evaluated at the new point and reused as the first of the next
//! step (FSAL); the 5th-order solution is propagated (local extrapolation) and the embedded
//! 4th-order one only estimates the error.

use crate::SimError;
use crate::integrator::{Dopri5Options, Rhs};

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
// error coefficients: 5th-order weights minus the embedded 4th-order ones
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

/// Stage buffers and the step size carried from one call to the next.
#[derive(Debug, Clone)]
pub(crate) struct Dopri5Buffers {
    k: [Vec<f64>; 7],
    tmp: Vec<f64>,
    y_new: Vec<f64>,
    /// Step size to try next (s); 0 before the first step.
    pub(crate) h: f64,
    /// Accepted and rejected internal steps so far.
    pub(crate) accepted: usize,
    pub(crate) rejected: usize,
}

impl Dopri5Buffers {
    pub(crate) fn new(len: usize) -> Self {
        Self {
            k: std::array::from_fn(|_| vec![0.0; len]),
            tmp: vec![0.0; len],
            y_new: vec![0.0; len],
            h: 0.0,
            accepted: 0,
            rejected: 0,
        }
    }
}

/// Integrates from `t` to `t_end` with as many adaptive steps as the tolerances need.
/// `k_first = f(t, y)` on entry; on exit `y = y(t_end)` and `k_first = f(t_end, y)` (FSAL).
pub(crate) fn dopri5_advance(
    f: &mut impl Rhs,
    t: f64,
    t_end: f64,
    y: &mut [f64],
    k_first: &mut [f64],
    b: &mut Dopri5Buffers,
    opts: &Dopri5Options,
) -> Result<(), SimError> {
    let len = y.len();
    let span = t_end - t;
    if b.h <= 0.0 {
        b.h = span;
    }
    let mut t = t;
    let mut last_rejected = false;
    b.k[0].copy_from_slice(k_first);
    while t < t_end {
        let remaining = t_end - t;
        let h_prop = b.h;
        let truncated = h_prop >= remaining * (1.0 - 1e-12);
        let h = if truncated { remaining } else { h_prop };
        if h < opts.h_min {
            return Err(SimError::StepSizeTooSmall { time: t, h, h_min: opts.h_min });
        }
        let [k1, k2, k3, k4, k5, k6, k7] = &mut b.k;
        let tmp = &mut b.tmp;
        for i in 0..len {
            tmp[i] = y[i] + h * A21 * k1[i];
        }
        f.eval(t + C2 * h, tmp, k2)?;
        for i in 0..len {
            tmp[i] = y[i] + h * (A31 * k1[i] + A32 * k2[i]);
        }
        f.eval(t + C3 * h, tmp, k3)?;
        for i in 0..len {
            tmp[i] = y[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
        }
        f.eval(t + C4 * h, tmp, k4)?;
        for i in 0..len {
            tmp[i] = y[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
        }
        f.eval(t + C5 * h, tmp, k5)?;
        for i in 0..len {
            tmp[i] = y[i] + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
        }
        f.eval(t + h, tmp, k6)?;
        let y_new = &mut b.y_new;
        for i in 0..len {
            y_new[i] = y[i] + h * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i]);
        }
        f.eval(t + h, y_new, k7)?;
        let mut sum = 0.0;
        for i in 0..len {
            let e = h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
            let sc = opts.atol + opts.rtol * y[i].abs().max(y_new[i].abs());
            sum += (e / sc) * (e / sc);
        }
        let err = (sum / len as f64).sqrt();
        // h_new = h·min(facmax, max(facmin, 0.9·err^(−1/5)))
        let fac = if err == 0.0 { 5.0 } else { (0.9 * err.powf(-0.2)).clamp(0.2, 5.0) };
        if err <= 1.0 {
            t = if truncated { t_end } else { t + h };
            y.copy_from_slice(y_new);
            b.k.swap(0, 6);
            let h_new = if last_rejected { h * fac.min(1.0) } else { h * fac };
            // a step shortened to end on t_end keeps the size proposed before
            b.h = if truncated { h_new.max(h_prop) } else { h_new };
            b.accepted += 1;
            last_rejected = false;
        } else if err.is_finite() {
            b.h = h * fac.min(1.0);
            b.rejected += 1;
            last_rejected = true;
        } else {
            b.h = h * 0.2;
            b.rejected += 1;
            last_rejected = true;
        }
    }
    k_first.copy_from_slice(&b.k[0]);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Oscillator(usize);
    impl Rhs for Oscillator {
        fn eval(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), SimError> {
            self.0 += 1;
            dy[0] = y[1];
            dy[1] = -y[0];
            Ok(())
        }
    }

    #[test]
    fn meets_tolerance_on_harmonic_oscillator() {
        for tol in [1e-6, 1e-9, 1e-12] {
            let opts = Dopri5Options { atol: tol, rtol: tol, h_min: 1e-14 };
            let mut f = Oscillator(0);
            let mut y = vec![1.0, 0.0];
            let mut k1 = vec![0.0, -1.0];
            let mut b = Dopri5Buffers::new(2);
            for s in 0..10 {
                dopri5_advance(&mut f, s as f64, s as f64 + 1.0, &mut y, &mut k1, &mut b, &opts).unwrap();
            }
            let err = (y[0] - 10.0f64.cos()).abs().max((y[1] + 10.0f64.sin()).abs());
            assert!(err < 100.0 * tol, "tol {tol}: err {err:e}");
            assert!(err > 1e-3 * tol || tol < 1e-11, "tol {tol}: suspiciously exact {err:e}");
            assert!(b.accepted > 10);
        }
    }

    #[test]
    fn tiny_minimum_step_is_reported() {
        struct Stiff;
        impl Rhs for Stiff {
            fn eval(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), SimError> {
                dy[0] = -1e12 * y[0] + 1e12 * (1e6 * y[0]).sin();
                Ok(())
            }
        }
        let opts = Dopri5Options { atol: 1e-12, rtol: 1e-12, h_min: 1e-6 };
        let mut y = vec![1.0];
        let mut k1 = vec![0.0];
        Stiff.eval(0.0, &y, &mut k1).unwrap();
        let mut b = Dopri5Buffers::new(1);
        let r = dopri5_advance(&mut Stiff, 0.0, 1.0, &mut y, &mut k1, &mut b, &opts);
        assert!(matches!(r, Err(SimError::StepSizeTooSmall { .. })), "{r:?}");
    }
}
