//! Exact DH extraction from the joint axes as lines in space at q = 0 (rules: the module
//! documentation of [`crate::urdf`]).
//!
//! The extraction walks the chain with a frame `G_k` whose z axis is joint k's axis (standard
//! DH frame {k−1}); one [`step`] finds the common normal to the next axis and returns the
//! (θ, d, a, α) that carry `G_k` to `G_{k+1}`. Standard and modified DH share the steps and
//! differ only in how the numbers are stored: standard row k = step k, modified row k =
//! (a, α of step k−1; θ, d of step k). Everything is computed in the local coordinates of
//! `G_k`, so that the frames are exactly the ones DH composition produces.

use std::f64::consts::PI;

use linalg::{DAffine3, DMat3, DVec3};

use super::pose::{dh_transform, rigid_inverse};
use crate::Convention;

/// Axes closer to parallel than this (sine of the angle) are treated as parallel. URDFs write
/// π/2 with 12 digits (xacro's `${pi/2}` → 1.57079632679), which leaves designed-parallel axes
/// 5e−12 apart per rotation; the exact common normal of two such lines lies 1/sin further away
/// than their offset, where rounding eats the DH numbers. The error of treating them as
/// parallel is at most this angle times the arm's size.
pub(crate) const PARALLEL_SIN: f64 = 1e-9;
/// Parallel axes closer than this (× (1 + distance from the frame origin), m) are coincident.
const COINCIDENT: f64 = 1e-13;
/// Skew axes closer than this (× (1 + distance), m) count as intersecting for the choice of
/// the normal's sign (the numbers stay exact either way).
const INTERSECTING: f64 = 1e-10;
/// Tolerances for recognising a URDF link frame as a DH frame (angles in rad, lengths
/// × (1 + distance)). They choose between equally exact tables, nothing more.
const MATCH_ANGLE: f64 = 1e-9;
const MATCH_LENGTH: f64 = 1e-9;

/// A joint axis at q = 0 in the root frame.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Axis {
    /// A point of the axis (the URDF joint frame's origin).
    pub(crate) point: DVec3,
    /// Unit direction (the URDF `<axis>`): the DH z axis and the sign of q.
    pub(crate) dir: DVec3,
}

/// θ, d, a, α of one step (θ and d at q = 0, offsets included).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Step {
    pub(crate) theta: f64,
    pub(crate) d: f64,
    pub(crate) a: f64,
    pub(crate) alpha: f64,
}

impl Step {
    fn transform(&self) -> DAffine3 {
        dh_transform(Convention::Standard, self.a, self.alpha, self.d, self.theta)
    }
}

/// One DH row at q = 0: θ and d include whatever offset the joint variable gets.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Row {
    pub(crate) a: f64,
    pub(crate) alpha: f64,
    pub(crate) d: f64,
    pub(crate) theta: f64,
}

/// The extracted model: rows, base, tool, and the DH frames {0}..{n} at q = 0 (root frame).
#[derive(Debug, Clone)]
pub(crate) struct Extraction {
    pub(crate) rows: Vec<Row>,
    pub(crate) base: DAffine3,
    pub(crate) tool: DAffine3,
    pub(crate) frames: Vec<DAffine3>,
}

/// A link frame's x axis lies on the common normal with direction ±`n` through `foot`.
fn x_on_line(p: &DAffine3, n: DVec3, foot: DVec3, scale: f64) -> bool {
    let x = p.matrix3.x_axis;
    x.cross(n).length() <= MATCH_ANGLE && (p.translation - foot).cross(n).length() <= MATCH_LENGTH * scale
}

/// The first of `candidates` that `on_normal` accepts and that is a DH frame of `convention`
/// (origin where the normal meets the current axis, modified, or the next axis, standard:
/// `dh_origin`), else the first that `on_normal` accepts. A URDF written by
/// [`Robot::to_urdf`](crate::Robot::to_urdf) in standard DH has two frames on such a normal
/// for parallel axes (the joint's turned frame {k−1} and frame {k}); frame {k} is the one its
/// table was made of.
fn preferred(
    candidates: &[DAffine3],
    convention: Convention,
    on_normal: impl Fn(&DAffine3) -> bool,
    dh_origin: impl Fn(&DAffine3, Convention) -> bool,
) -> Option<&DAffine3> {
    let mut matching = candidates.iter().filter(|c| on_normal(c));
    let first = matching.clone().next();
    matching.find(|c| dh_origin(c, convention)).or(first)
}

/// The step from a frame whose z axis is the current joint axis to the next axis, given in
/// the frame's coordinates as the line `p + t·u` (u unit). `candidates`: poses (same
/// coordinates) of URDF link frames riding on the current body, whose x axes, where they lie
/// on a common normal, decide the normal's sign and, for parallel axes, which normal; a frame
/// that is a DH frame of `convention` wins over one that only lies on a normal ([`preferred`]).
pub(crate) fn step(convention: Convention, p: DVec3, u: DVec3, candidates: &[DAffine3]) -> Step {
    let scale = 1.0 + p.length();
    let s = u.x.hypot(u.y);
    if s <= PARALLEL_SIN {
        // parallel: every normal is a common normal; a URDF frame on one of them picks it,
        // otherwise the one through this frame's origin (d = 0)
        let alpha = if u.z > 0.0 { 0.0 } else { PI };
        let at_height = |h: f64| DVec3::new(p.x - (p.z - h) / u.z * u.x, p.y - (p.z - h) / u.z * u.y, 0.0);
        let on_normal = |c: &DAffine3| {
            let (x, o) = (c.matrix3.x_axis, c.translation);
            if x.z.abs() > MATCH_ANGLE {
                return false;
            }
            let meets_z = (o.x * x.y - o.y * x.x).abs() <= MATCH_LENGTH * scale;
            let r = at_height(o.z);
            let meets_next = ((r.x - o.x) * x.y - (r.y - o.y) * x.x).abs() <= MATCH_LENGTH * scale;
            meets_z && meets_next
        };
        let dh_origin = |c: &DAffine3, convention: Convention| {
            let o = c.translation;
            let at = match convention {
                Convention::Modified => DVec3::ZERO,
                Convention::Standard => at_height(o.z),
            };
            (o.x - at.x).hypot(o.y - at.y) <= MATCH_LENGTH * scale
        };
        let hit = preferred(candidates, convention, on_normal, dh_origin);
        let d = hit.map_or(0.0, |c| c.translation.z);
        let r = at_height(d);
        let rho = r.length();
        let hint = hit.map(|c| DVec3::new(c.matrix3.x_axis.x, c.matrix3.x_axis.y, 0.0).normalize());
        let x = if rho > COINCIDENT * scale {
            let x = r / rho;
            if hint.is_some_and(|h| h.dot(x) < 0.0) { -x } else { x }
        } else {
            hint.unwrap_or(DVec3::X)
        };
        return Step { theta: x.y.atan2(x.x), d, a: r.dot(x), alpha };
    }
    // not parallel: one common normal, direction ±(z × u), foot (0, 0, d) on the z axis
    let n = DVec3::new(-u.y / s, u.x / s, 0.0);
    let a = p.dot(n);
    let d = (p.z - u.z * p.dot(u)) / (s * s);
    let foot = DVec3::new(0.0, 0.0, d);
    let dh_origin = |c: &DAffine3, convention: Convention| {
        let at = match convention {
            Convention::Modified => foot,
            Convention::Standard => foot + n * a,
        };
        (c.translation - at).length() <= MATCH_LENGTH * scale
    };
    let sign = match preferred(candidates, convention, |c| x_on_line(c, n, foot, scale), dh_origin) {
        Some(c) => c.matrix3.x_axis.dot(n).signum(),
        None if a.abs() > INTERSECTING * scale => a.signum(),
        // intersecting axes: x along z × u or its opposite, whichever keeps |θ| ≤ π/2
        None if n.x > 0.0 || (n.x == 0.0 && n.y > 0.0) => 1.0,
        None => -1.0,
    };
    let x = n * sign;
    Step { theta: x.y.atan2(x.x), d, a: a * sign, alpha: (sign * s).atan2(u.z) }
}

/// Frame {0} and, in modified DH, Craig's a₀, α₀ (zero in standard DH, whose frame {0} lies on
/// joint 1's axis). Frame {0} is the last URDF link frame before joint 1 that is a DH frame {0}:
/// z on joint 1's axis (both conventions) or, in modified DH, x meeting that axis at a right
/// angle; nudged by rounding's worth so that the axis is met exactly. Otherwise the root
/// frame's origin and x axis projected onto the axis (the y axis where x is within 26° of it).
/// Returns frame {0}, the frame `G_1` on joint 1's axis, a₀ and α₀.
fn base_frame(convention: Convention, axis: &Axis, before: &[DAffine3]) -> (DAffine3, DAffine3, f64, f64) {
    let (p, u) = (axis.point, axis.dir);
    let on_axis = |o: DVec3| p + u * (o - p).dot(u);
    // the frame at `o` on the axis with z = u and x the hint projected ⊥ u
    let frame = |o: DVec3, x_hint: DVec3| {
        let x = (x_hint - u * u.dot(x_hint)).normalize();
        DAffine3::from_mat3_translation(DMat3::from_cols(x, u.cross(x), u), on_axis(o))
    };
    for f in before.iter().rev() {
        let scale = 1.0 + f.translation.length();
        let (x, z, o) = (f.matrix3.x_axis, f.matrix3.z_axis, f.translation);
        if (z - u).length() <= MATCH_ANGLE && (o - on_axis(o)).length() <= MATCH_LENGTH * scale {
            let g = frame(o, x);
            return (g, g, 0.0, 0.0);
        }
        if convention == Convention::Modified && x.dot(u).abs() <= MATCH_ANGLE {
            // the x axis meets the joint axis where the axis is closest to it
            let local = rigid_inverse(f);
            let (lp, lu) = (local.transform_point3(p), (local.matrix3 * u).normalize());
            let s = lu.y.hypot(lu.z);
            let t = -(lp.y * lu.y + lp.z * lu.z) / (s * s);
            let meet = lp + lu * t;
            if s > 0.5 && meet.y.hypot(meet.z) <= MATCH_LENGTH * scale {
                let g = frame(f.transform_point3(meet), x);
                let (a0, alpha0) = (meet.x, (-lu.y).atan2(lu.z));
                let f0 = g * DAffine3::from_rotation_x(-alpha0) * DAffine3::from_translation(DVec3::new(-a0, 0.0, 0.0));
                return (f0, g, a0, alpha0);
            }
        }
    }
    let g = frame(DVec3::ZERO, if u.x.abs() < 0.9 { DVec3::X } else { DVec3::Y });
    (g, g, 0.0, 0.0)
}

/// The last row (joint n): what frame {n} is, given `g` (standard frame {n−1}, z on joint n's
/// axis) and the URDF link frames riding on the last body before the tip (local coordinates).
/// The last of them that is a DH frame of this convention becomes frame {n}; otherwise
/// frame {n} = `g` at q = 0.
fn end_step(convention: Convention, candidates: &[DAffine3]) -> Step {
    for c in candidates.iter().rev() {
        let (x, z, o) = (c.matrix3.x_axis, c.matrix3.z_axis, c.translation);
        let scale = 1.0 + o.length();
        match convention {
            Convention::Modified => {
                if (z - DVec3::Z).length() <= MATCH_ANGLE && o.x.hypot(o.y) <= MATCH_LENGTH * scale {
                    return Step { theta: x.y.atan2(x.x), d: o.z, a: 0.0, alpha: 0.0 };
                }
            }
            Convention::Standard => {
                if x.z.abs() <= MATCH_ANGLE && (o.x * x.y - o.y * x.x).abs() <= MATCH_LENGTH * scale {
                    let theta = x.y.atan2(x.x);
                    let (st, ct) = theta.sin_cos();
                    // z in the frame turned by θ about z: Rx(α)·ẑ = (0, −sin α, cos α)
                    let zl = DVec3::new(ct * z.x + st * z.y, -st * z.x + ct * z.y, z.z);
                    return Step { theta, d: o.z, a: o.x * ct + o.y * st, alpha: (-zl.y).atan2(zl.z) };
                }
            }
        }
    }
    Step::default()
}

/// Extracts the DH model of a chain.
///
/// `axes`: joints 1..=n at q = 0 (root frame). `bodies[k]` (k = 0..=n): poses at q = 0 (root
/// frame) of the chain's link frames riding on body k, root → tip, the tip excluded.
/// `tip`: the tip link's pose at q = 0.
pub(crate) fn extract(convention: Convention, axes: &[Axis], bodies: &[Vec<DAffine3>], tip: &DAffine3) -> Extraction {
    let n = axes.len();
    debug_assert!(n >= 1 && bodies.len() == n + 1);
    let (base, mut g, a0, alpha0) = base_frame(convention, &axes[0], &bodies[0]);
    let mut steps = Vec::with_capacity(n);
    for k in 0..n {
        let inv = rigid_inverse(&g);
        let local: Vec<DAffine3> = bodies[k + 1].iter().map(|b| inv * *b).collect();
        let st = if k + 1 < n {
            let next = &axes[k + 1];
            let u = (inv.matrix3 * next.dir).normalize();
            step(convention, inv.transform_point3(next.point), u, &local)
        } else {
            end_step(convention, &local)
        };
        g *= st.transform();
        steps.push(st);
    }
    let rows: Vec<Row> = (0..n)
        .map(|k| match convention {
            Convention::Standard => Row { a: steps[k].a, alpha: steps[k].alpha, d: steps[k].d, theta: steps[k].theta },
            Convention::Modified => {
                let (a, alpha) = if k == 0 { (a0, alpha0) } else { (steps[k - 1].a, steps[k - 1].alpha) };
                Row { a, alpha, d: steps[k].d, theta: steps[k].theta }
            }
        })
        .collect();
    let mut frames = Vec::with_capacity(n + 1);
    frames.push(base);
    for r in &rows {
        let last = frames[frames.len() - 1];
        frames.push(last * dh_transform(convention, r.a, r.alpha, r.d, r.theta));
    }
    let tool = rigid_inverse(&frames[n]) * *tip;
    Extraction { rows, base, tool, frames }
}

/// How far an extracted model's joint axes lie from the URDF's at q = 0 ([`axis_error`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct AxisError {
    /// The largest deviation (rad, and m per m from the root).
    pub(crate) error: f64,
    /// The consecutive joints (`pair`, `pair + 1`) (0-based) the deviation is first seen at
    /// beyond the tolerance: the pair whose step put a DH frame far out (nearly parallel
    /// axes), or whose second axis ended up off its line (axes snapped parallel); with no
    /// deviation beyond it, the pair of the largest. 0 for a single joint.
    pub(crate) pair: usize,
}

/// Deviation of the extracted model's joint axes from the URDF's at q = 0: direction (rad)
/// and, for revolute joints, distance of the URDF axis point from the DH axis (m per m from
/// the root); at least the rounding that DH numbers of this size (nearly parallel axes:
/// kilometres) leave in FK away from q = 0. Row k's numbers and frame come from the step
/// between joints k and k+1, joint k's axis from the steps before it: they are charged to
/// pairs (k, k+1) and (k−1, k), and the first pair in the chain over `tolerance` is named.
pub(crate) fn axis_error(
    convention: Convention,
    ex: &Extraction,
    axes: &[Axis],
    revolute: &[bool],
    tolerance: f64,
) -> AxisError {
    let size = axes.iter().fold(1.0f64, |m, a| m.max(a.point.length()));
    let last_pair = axes.len().saturating_sub(2);
    let mut worst = AxisError { error: 0.0, pair: 0 };
    let mut first_over: Option<usize> = None;
    let mut charge = |pair: usize, e: f64| {
        let pair = pair.min(last_pair);
        if e > worst.error || (e.is_nan() && !worst.error.is_nan()) {
            worst = AxisError { error: e, pair };
        }
        if e > tolerance || e.is_nan() {
            first_over = Some(first_over.map_or(pair, |p| p.min(pair)));
        }
    };
    for (k, r) in ex.rows.iter().enumerate() {
        charge(k, 8.0 * f64::EPSILON * r.a.abs().max(r.d.abs()).max(ex.frames[k + 1].translation.length()) / size);
    }
    for (k, ax) in axes.iter().enumerate() {
        let f = match convention {
            Convention::Standard => &ex.frames[k],
            Convention::Modified => &ex.frames[k + 1],
        };
        let z = f.matrix3.z_axis;
        let mut e = (z - ax.dir).length();
        if revolute[k] {
            let v = ax.point - f.translation;
            e = e.max((v - z * v.dot(z)).length() / (1.0 + ax.point.length()));
        }
        charge(k.saturating_sub(1), e);
    }
    AxisError { pair: first_over.unwrap_or(worst.pair), ..worst }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line_close(f: &DAffine3, a: &Axis) -> bool {
        let z = f.matrix3.z_axis;
        let v = a.point - f.translation;
        (z - a.dir).length() < 1e-14 && (v - z * v.dot(z)).length() < 1e-14
    }

    #[test]
    fn step_puts_the_next_z_on_the_line() {
        let cases = [
            (DVec3::new(0.3, -0.2, 0.5), DVec3::new(0.2, 0.5, 0.7)), // skew
            (DVec3::new(0.0, 0.0, 0.5), DVec3::new(1.0, 0.0, 0.0)),  // intersecting
            (DVec3::new(0.4, 0.3, 0.5), DVec3::new(0.0, 0.0, 1.0)),  // parallel
            (DVec3::new(0.4, 0.3, 0.5), DVec3::new(0.0, 0.0, -1.0)), // anti-parallel
            (DVec3::new(0.0, 0.0, 0.7), DVec3::new(0.0, 0.0, -1.0)), // coincident, opposite
            (DVec3::new(0.0, 0.0, -0.2), DVec3::new(0.0, 0.0, 1.0)), // coincident
        ];
        for (p, u) in cases {
            let u = u.normalize();
            let s = step(Convention::Standard, p, u, &[]);
            let g = s.transform();
            assert!(line_close(&g, &Axis { point: p, dir: u }), "{p} {u}: {s:?}");
            assert!(s.a >= 0.0, "{s:?}");
        }
        // parallel: d = 0; intersecting: a = 0, α in (0, π)
        let par = step(Convention::Modified, DVec3::new(0.4, 0.3, 0.5), DVec3::Z, &[]);
        assert_eq!(par.d, 0.0);
        assert!((par.a - 0.5).abs() < 1e-15);
        let int = step(Convention::Modified, DVec3::new(0.0, 0.0, 0.5), DVec3::X, &[]);
        assert!(int.a.abs() < 1e-15 && (int.d - 0.5).abs() < 1e-15);
        assert!(int.theta.abs() <= PI / 2.0, "{int:?}");
    }

    #[test]
    fn a_urdf_frame_on_a_common_normal_decides_sign_and_position() {
        // parallel axes: a frame on the normal at height 0.25 moves the normal there
        let p = DVec3::new(0.4, 0.0, 0.5);
        let c = DAffine3::from_translation(DVec3::new(0.1, 0.0, 0.25));
        let s = step(Convention::Modified, p, DVec3::Z, &[c]);
        assert_eq!(s.d, 0.25);
        // the same frame turned by π about z: the normal's sign flips, a becomes negative
        let flipped = c * DAffine3::from_rotation_z(PI);
        let s = step(Convention::Modified, p, DVec3::Z, &[flipped]);
        assert!((s.a + 0.4).abs() < 1e-15 && (s.theta.abs() - PI).abs() < 1e-15, "{s:?}");
        assert!(line_close(&s.transform(), &Axis { point: p, dir: DVec3::Z }));
    }

    #[test]
    fn a_dh_frame_of_the_convention_wins_over_another_frame_on_a_normal() {
        // parallel axes 0.3 m apart along −x: the frame at the origin (x = +X, a modified DH
        // frame) and a standard DH frame {k} on the next axis at height 0.1 (x = −X) both
        // lie on a common normal
        let p = DVec3::new(-0.3, 0.0, 0.5);
        let here = DAffine3::IDENTITY;
        let there = DAffine3::from_translation(DVec3::new(-0.3, 0.0, 0.1)) * DAffine3::from_rotation_z(PI);
        let standard = step(Convention::Standard, p, DVec3::Z, &[here, there]);
        assert_eq!(standard.d, 0.1);
        assert!((standard.a - 0.3).abs() < 1e-15 && (standard.theta.abs() - PI).abs() < 1e-15, "{standard:?}");
        let modified = step(Convention::Modified, p, DVec3::Z, &[here, there]);
        assert_eq!((modified.d, modified.theta), (0.0, 0.0));
        assert!((modified.a + 0.3).abs() < 1e-15, "{modified:?}");
        // with only the other kind of frame, that frame still decides
        let only = step(Convention::Modified, p, DVec3::Z, &[there]);
        assert_eq!(only.d, 0.1);
    }
}
