//! Joint limits: every solution that leaves [`ThreeC::inverse`] carries its angles in the
//! user's joint range when a limit says so, and a family of solutions (a gimbal lock, a double
//! root) is intersected with the limits rather than judged by its representative.
//!
//! # The rules
//! - An angle is accepted when some `theta + 2 pi k` lies in its range; that value is reported
//!   (the smallest such). Without a limit angles are in `(-pi, pi]`.
//! - A slide is accepted when it lies in its range.
//! - A family: at a gimbal lock only `d1 + s d3` is determined, so the slides move along
//!   `(1, 0, -s)`; at a double root along `free_slides`; a regular or single answer moves its
//!   slides along the joint axes' near-null direction, which fixes them weakly next to either
//!   (next to a lock, `|z1 x z3| < NEAR_LOCK_SINE`, the other five variables are then polished
//!   with the slide put on its limit held there, since the angles move with it; far from a lock
//!   or fold only a move of rounding size composes back); when joint lines 1 and 3 coincide
//!   (`angle_free`) only `theta1 + s theta3` is determined as well. The member reported is the
//!   one within every limit nearest the representative: the free slide parameter is clipped to
//!   the interval the slide limits leave, and the free angle is tried at the representative and
//!   at the ends of the angle ranges (where the feasible set of a circle's intervals starts).
//!   That member is accepted only when it composes back to the pose ([`ThreeC::is_exact`]):
//!   next to (not at) a lock or a fold the family holds only to first order, and its members
//!   far from the representative do not solve the pose.
//! - A dropped solution carries the first limit its representative breaks, in the robot's units
//!   ([`ThreeC::with_degrees`]).

use super::*;

use crate::generalized_dual::{NEAR_LOCK_SINE, weak_slides};

impl<T: RealField + Copy> ThreeC<T> {
    /// Checks joint values against the limits; an accepted angle is moved into its range.
    pub fn check(&self, j: &Joints<T>) -> Checked<T> {
        let mut out = *j;
        for i in 0..3 {
            let lim = &self.limits[i];
            if let Some(r) = lim.angle {
                match angle_in_range(j.angles[i], r) {
                    Some(a) => out.angles[i] = a,
                    None => {
                        return Checked::Dropped {
                            joints: *j,
                            violation: self.violation(i, Variable::Angle, j.angles[i], r),
                        };
                    }
                }
            }
            if let Some(r) = lim.slide
                && !(r[0] <= j.slides[i] && j.slides[i] <= r[1])
            {
                return Checked::Dropped {
                    joints: *j,
                    violation: self.violation(i, Variable::Slide, j.slides[i], r),
                };
            }
        }
        Checked::Accepted(out)
    }

    /// Whether joint values are within every limit as they are (no angle moved by `2 pi`).
    pub fn within_limits(&self, j: &Joints<T>) -> bool {
        (0..3).all(|i| {
            let l = &self.limits[i];
            let inside = |v: T, r: Option<[T; 2]>| r.is_none_or(|r| r[0] <= v && v <= r[1]);
            inside(j.angles[i], l.angle) && inside(j.slides[i], l.slide)
        })
    }

    /// Checks one solution of `outcome` (joint variables) against the limits, as a family when
    /// the outcome has one (module docs): the member within the limits nearest `set` that
    /// composes back to `pose` (the pose `set` solves), or `set` dropped with the first limit it
    /// breaks. Next to (not at) a lock or a fold a family is one only to first order: its
    /// members far from `set` do not compose back.
    pub(crate) fn check_solution(
        &self,
        outcome: &GeneralizedDual<T>,
        set: &[Screw<T>; 3],
        pose: &Isometry3<T>,
    ) -> Checked<T> {
        let j = Joints::from_screws(set);
        let plain = self.check(&j);
        if matches!(plain, Checked::Accepted(_)) {
            return plain;
        }
        // The joint axes at `j`, for a regular or single set (a family has its own direction).
        let axes = matches!(
            outcome,
            GeneralizedDual::Regular { .. } | GeneralizedDual::Single { .. }
        )
        .then(|| self.joint_axes(&j));
        let (slide_dir, angle_family) = match outcome {
            GeneralizedDual::GimbalLock(lock) => {
                let s: T = lock.rotation.combination.sign();
                (
                    Some([T::one(), T::zero(), -s]),
                    lock.angle_free.then_some((s, lock.rotation.value)),
                )
            }
            GeneralizedDual::DoubleRoot { free_slides, .. } => (Some(*free_slides), None),
            // Any set: its slides are fixed least along the joint axes' near-null direction,
            // weakly next to (not at) a lock or a fold (the split of d1 + s d3 only to about
            // eps / distance^2). The member moved along it into the limits is taken when it
            // still composes back (`slide_member` judges it): far from both only a move of
            // rounding size passes.
            GeneralizedDual::Regular { .. } | GeneralizedDual::Single { .. } => {
                (axes.as_ref().and_then(weak_slides), None)
            }
            GeneralizedDual::Unreachable { .. } => (None, None),
        };
        let Some(dir) = slide_dir else {
            return plain;
        };
        // The free angle: theta3 = s (v - theta1). Candidates (theta1, theta3) where a feasible
        // arc can start: the representative and the ends of the ranges, an end taken as it is
        // (recomputed from the other angle it could round outside its range).
        if let Some((s, v)) = angle_family {
            let mut starts = [(j.angles[0], j.angles[2]); 5];
            let [r1, r3] = [self.limits[0].angle, self.limits[2].angle];
            let mut n = 1;
            for a in r1.into_iter().flatten() {
                starts[n] = (a, wrap(s * (v - a)));
                n += 1;
            }
            for a in r3.into_iter().flatten() {
                starts[n] = (v - s * a, a);
                n += 1;
            }
            for (k, &(a1, a3)) in starts.iter().take(n).enumerate() {
                let mut m = j;
                if k > 0 {
                    m.angles[0] = a1;
                    m.angles[2] = a3;
                }
                if let Some(ok) = self.slide_member(&m, &dir, pose) {
                    return ok;
                }
            }
            return plain;
        }
        if let Some(ok) = self.slide_member(&j, &dir, pose) {
            return ok;
        }
        // Only a slide limit can be met by moving the slides.
        let slide_broken = matches!(
            plain,
            Checked::Dropped { violation, .. } if violation.variable == Variable::Slide
        );
        // A regular or single set next to a lock: |z1 x z3| (how far joint axes 1 and 3 are
        // from parallel) below the switch.
        let near_lock =
            axes.is_some_and(|w| w[0].cross(&w[2]).norm() < nalgebra::convert(NEAR_LOCK_SINE));
        if slide_broken && near_lock {
            return self.held_member(&j, &dir, pose).unwrap_or(plain);
        }
        plain
    }

    /// Next to a lock the weak slide direction holds only with the angles moved too: the member
    /// `j + lambda dir` in the slide limits (as [`ThreeC::slide_member`]), polished on the other
    /// five variables with the slide that `lambda` put on its limit held there
    /// ([`GeneralizedDualSolver::polish_holding`]; holding `d . dir` instead lets that slide
    /// drift past its limit by the polish's rounding), accepted when it is within every limit
    /// and composes back to `pose`.
    fn held_member(&self, j: &Joints<T>, dir: &[T; 3], pose: &Isometry3<T>) -> Option<Checked<T>> {
        let m = self.clipped_member(j, dir)?;
        // The slide on a limit that moves most along `dir` (none: nothing to hold).
        let on_limit = |i: usize| {
            self.limits[i]
                .slide
                .is_some_and(|r| m.slides[i] == r[0] || m.slides[i] == r[1])
        };
        let held_slide = (0..3)
            .filter(|&i| on_limit(i) && m.slides[i] != j.slides[i])
            .max_by(|&a, &b| {
                dir[a]
                    .abs()
                    .partial_cmp(&dir[b].abs())
                    .unwrap_or(core::cmp::Ordering::Equal)
            })?;
        let target = self.base_inv * pose * self.right;
        let mut v = Vector3::zeros();
        v[held_slide] = T::one();
        let held = self.solver.polish_holding(&target, self.dh_screws(&m), &v);
        self.accepted_exact(&Joints::from_screws(&self.without_offsets(held)), pose)
    }

    /// [`GeneralizedDualSolver::member_toward`] in joint variables: the member of `j` whose
    /// slides' split along the joint axes' weak direction is `prev`'s, when `j` is next to a
    /// lock. Angles wrapped; the caller judges it against the pose.
    pub(crate) fn member_toward(
        &self,
        pose: &Isometry3<T>,
        j: &Joints<T>,
        prev: &Joints<T>,
    ) -> Option<Joints<T>> {
        let target = self.base_inv * pose * self.right;
        let length = self.scale(pose) / self.solver.rotation_solver().scale();
        let prev = self.dh_screws(prev).map(|s| s.slide);
        let m = self
            .solver
            .member_toward(&target, &self.dh_screws(j), &prev, length)?;
        Some(Joints::from_screws(&self.without_offsets(m)))
    }

    /// `m` checked against the limits, kept when accepted and composing back to `pose`
    /// ([`ThreeC::is_exact`]).
    fn accepted_exact(&self, m: &Joints<T>, pose: &Isometry3<T>) -> Option<Checked<T>> {
        match self.check(m) {
            Checked::Accepted(ok) => {
                let residual = crate::screw::motion_residual(&self.forward(&ok), pose);
                self.is_exact(residual, pose)
                    .then_some(Checked::Accepted(ok))
            }
            Checked::Dropped { .. } => None,
        }
    }

    /// The joint axes `[z1, z2, z3]` at `j` (unit, the base's frame).
    fn joint_axes(&self, j: &Joints<T>) -> [Vector3<T>; 3] {
        crate::least_squares::joint_lines(&self.solver.lines(), &self.dh_screws(j)).w
    }

    /// The member `j + lambda dir` within every limit with the smallest `|lambda|`, if any and
    /// if it composes back to `pose` ([`ThreeC::is_exact`]).
    fn slide_member(&self, j: &Joints<T>, dir: &[T; 3], pose: &Isometry3<T>) -> Option<Checked<T>> {
        self.accepted_exact(&self.clipped_member(j, dir)?, pose)
    }

    /// `j + lambda dir` with the smallest `|lambda|` that puts every slide in its range, if
    /// any (the angles as in `j`).
    fn clipped_member(&self, j: &Joints<T>, dir: &[T; 3]) -> Option<Joints<T>> {
        let (mut lo, mut hi) = (T::min_value()?, T::max_value()?);
        // Directions shorter than this do not move a slide (a unit direction's zero entries).
        let tiny = T::default_epsilon();
        for (i, &v) in dir.iter().enumerate() {
            let Some(r) = self.limits[i].slide else {
                continue;
            };
            let d = j.slides[i];
            if v.abs() <= tiny {
                if !(r[0] <= d && d <= r[1]) {
                    return None;
                }
                continue;
            }
            let (a, b) = ((r[0] - d) / v, (r[1] - d) / v);
            lo = lo.max(a.min(b));
            hi = hi.min(a.max(b));
        }
        if lo > hi {
            return None;
        }
        let lambda = T::zero().max(lo).min(hi);
        // Clipped at an end of the interval, a slide can land one rounding outside its range:
        // it is put on the end (a move of that rounding, within what the judge allows).
        Some(Joints {
            angles: j.angles,
            slides: core::array::from_fn(|i| {
                let d = j.slides[i] + dir[i] * lambda;
                match self.limits[i].slide {
                    Some(r) => d.max(r[0]).min(r[1]),
                    None => d,
                }
            }),
        })
    }

    /// The violation of `v` outside `r`, in the robot's units.
    fn violation(&self, joint: usize, variable: Variable, v: T, r: [T; 2]) -> LimitViolation {
        let k = if self.degrees && variable == Variable::Angle {
            180.0 / core::f64::consts::PI
        } else {
            1.0
        };
        LimitViolation {
            joint,
            variable,
            value: to_f64(v) * k,
            range: r.map(|x| to_f64(x) * k),
            degrees: self.degrees && variable == Variable::Angle,
        }
    }
}

/// `a + 2 pi k` in `[r0, r1]` for the smallest such value, if any.
pub(super) fn angle_in_range<T: RealField + Copy>(a: T, r: [T; 2]) -> Option<T> {
    let tau = T::two_pi();
    // The smallest a + 2 pi k >= r0.
    let k = ((r[0] - a) / tau).ceil();
    let v = a + k * tau;
    (v <= r[1]).then_some(v)
}
