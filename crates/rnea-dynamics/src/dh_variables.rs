//! The DH variables of one or many states, as every kernel reads them.

use linalg::{Real, soa_index};

/// sin θ_i, cos θ_i and d_i of joint i (`Joint::dh_variables` at the state's q) at
/// `i·stride + g·LANES` for lane group g: one state (`stride` 1, g 0) or a chunk of states
/// (`stride` the chunk's states per quantity). The kernels' other per-joint inputs (q̇, q̈,
/// τ) share the layout.
#[derive(Debug, Clone, Copy)]
pub struct DhVariables<'a> {
    /// sin θ_i.
    pub sin: &'a [f64],
    /// cos θ_i.
    pub cos: &'a [f64],
    /// d_i.
    pub d: &'a [f64],
    /// States per quantity.
    pub stride: usize,
}

impl DhVariables<'_> {
    /// Where joint i's values of lane group g start in every per-joint buffer.
    #[inline(always)]
    #[must_use]
    pub fn index<T: Real>(&self, i: usize, g: usize) -> usize {
        soa_index::<T>(i, g, self.stride)
    }

    /// (sin θ_i, cos θ_i, d_i) of lane group g.
    #[inline(always)]
    pub fn load<T: Real>(&self, s: T::Simd, i: usize, g: usize) -> (T, T, T) {
        let k = self.index::<T>(i, g);
        (T::load(s, self.sin, k), T::load(s, self.cos, k), T::load(s, self.d, k))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn joint_i_of_a_state_is_at_i_stride() {
        let (sin, cos, d) = ([0.0, 0.1, 0.2, 0.3], [1.0, 1.1, 1.2, 1.3], [2.0, 2.1, 2.2, 2.3]);
        let one = DhVariables { sin: &sin, cos: &cos, d: &d, stride: 1 };
        assert_eq!(one.load::<f64>((), 2, 0), (0.2, 1.2, 2.2));
        // two states per quantity: joint 1 of state 1 at 1·2 + 1
        let two = DhVariables { stride: 2, ..one };
        assert_eq!((two.index::<f64>(1, 1), two.load::<f64>((), 1, 1)), (3, (0.3, 1.3, 2.3)));
    }
}
