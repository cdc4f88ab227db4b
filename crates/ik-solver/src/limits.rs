//! Joint limits: the projection onto the box `qlim` and the random restarts drawn inside it.

use dh_model::{JointType, Robot};
use linalg::SplitMix64;
use std::f64::consts::{PI, TAU};

/// The joint-limit box of a robot, for projection and for drawing restart configurations.
#[derive(Debug, Clone)]
pub(crate) struct JointBox {
    /// Lower bounds of the projection (−∞ where a joint has no limit).
    lo: Vec<f64>,
    /// Upper bounds of the projection (+∞ where a joint has no limit).
    hi: Vec<f64>,
    /// Lower bounds of the restart draws (finite: qlim, else −π rad or 0 m).
    draw_lo: Vec<f64>,
    /// Upper bounds of the restart draws (finite: qlim, else π rad or 1 m).
    draw_hi: Vec<f64>,
    /// Revolute joint with limits: a value outside them may be brought back by ±2π turns
    /// (the same joint angle) before it is clamped.
    turns: Vec<bool>,
}

impl JointBox {
    pub(crate) fn new(robot: &Robot) -> Self {
        let mut b = Self { lo: vec![], hi: vec![], draw_lo: vec![], draw_hi: vec![], turns: vec![] };
        for j in robot.joints() {
            let (lo, hi) = match j.qlim() {
                Some([lo, hi]) => (lo, hi),
                None => (f64::NEG_INFINITY, f64::INFINITY),
            };
            let (dlo, dhi) = match (j.qlim(), j.kind()) {
                (Some([lo, hi]), _) => (lo, hi),
                (None, JointType::Revolute) => (-PI, PI),
                (None, JointType::Prismatic) => (0.0, 1.0),
            };
            b.lo.push(lo);
            b.hi.push(hi);
            b.draw_lo.push(dlo);
            b.draw_hi.push(dhi);
            b.turns.push(j.is_revolute() && j.qlim().is_some());
        }
        b
    }

    /// Projects `q` onto the box (in place). A revolute angle outside its limits is first
    /// moved by whole turns (2π, the same physical angle) if that brings it inside.
    #[inline]
    pub(crate) fn project(&self, q: &mut [f64]) {
        for k in 0..q.len() {
            q[k] = self.project_one(k, q[k]);
        }
    }

    #[inline]
    fn project_one(&self, k: usize, x: f64) -> f64 {
        let (lo, hi) = (self.lo[k], self.hi[k]);
        if x >= lo && x <= hi {
            return x;
        }
        if self.turns[k] {
            let turned = if x > hi { x - TAU * ((x - hi) / TAU).ceil() } else { x + TAU * ((lo - x) / TAU).ceil() };
            if turned >= lo && turned <= hi {
                return turned;
            }
        }
        x.clamp(lo, hi)
    }

    /// Whether joint k sits on a bound at `x` and the step `dx` pushes it out of the box with
    /// no whole turn bringing it back: the joint is then held fixed for the step.
    #[inline]
    pub(crate) fn blocks(&self, k: usize, x: f64, dx: f64) -> bool {
        let (lo, hi) = (self.lo[k], self.hi[k]);
        let pushes_out = (x >= hi && dx > 0.0) || (x <= lo && dx < 0.0);
        pushes_out && {
            let y = self.project_one(k, x + dx);
            y == lo || y == hi
        }
    }

    /// Writes a configuration drawn uniformly inside the restart box into `q`.
    pub(crate) fn draw(&self, rng: &mut SplitMix64, q: &mut [f64]) {
        for ((x, &lo), &hi) in q.iter_mut().zip(&self.draw_lo).zip(&self.draw_hi) {
            *x = rng.uniform(lo, hi);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn projection_and_draws_stay_inside() {
        let robot = Robot::builtin("panda").unwrap();
        let b = JointBox::new(&robot);
        let mut rng = SplitMix64::new(1);
        let mut q = vec![3.0, -10.0, 0.0, 5.0, -5.0, 0.1, 100.0];
        b.project(&mut q);
        assert!(robot.within_limits(&q));
        assert_eq!(q[2], 0.0);
        assert_eq!(q[0], 2.8973);
        // a whole turn brings 3.5 rad of joint 1 (±2.8973) back to 3.5 − 2π
        let mut q2 = vec![3.5, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0];
        b.project(&mut q2);
        assert!((q2[0] - (3.5 - TAU)).abs() < 1e-15);
        assert!(b.blocks(1, 1.7628, 0.1) && !b.blocks(1, 1.7628, -0.1) && !b.blocks(1, 0.0, 0.1));
        for _ in 0..100 {
            b.draw(&mut rng, &mut q);
            assert!(robot.within_limits(&q));
        }
        // no limits: projection is the identity, draws in [−π, π]
        let planar = Robot::builtin("planar3").unwrap();
        let b = JointBox::new(&planar);
        let mut q = vec![7.0, -7.0, 0.5];
        b.project(&mut q);
        assert_eq!(q, [7.0, -7.0, 0.5]);
        b.draw(&mut rng, &mut q);
        assert!(q.iter().all(|x| x.abs() <= PI));
    }
}
