//! The degenerate cases: the double root (coplanar joint axes), the gimbal lock (joint axes 1
//! and 3 parallel) and the unreachable orientation.
//!
//! - Double root: the slide system is singular; the minimum-norm slides after a polish of all
//!   six variables, with the free slide direction. Fallback: unreachable with that set when the
//!   translation is off the plane of the axes.
//! - Gimbal lock: `P cos a1 + Q sin a1 = C` (module docs) fixes the angle split; least squares in
//!   `(d1 + s d3, d2)` gives the slides. Fallback: unreachable with the nearest member when
//!   `|C| > sqrt(P^2 + Q^2)`.
//! - Unreachable orientation: the nearest angles with least-squares slides.

use super::regular::min_norm;
use super::*;

impl<T: RealField + Copy> GeneralizedDualSolver<T> {
    /// The minimum-norm least-squares slides at the angles `a` (rank cut
    /// [`Tolerances::rank`]), and the free slide direction.
    fn min_norm_slides(&self, t: &Isometry3<T>, a: &[T; 3]) -> ([Screw<T>; 3], Vector3<T>) {
        let sys = self.slide_system(t, a);
        let (d, free, _) = min_norm(&sys.m, &sys.r, self.tol.rank);
        (core::array::from_fn(|i| Screw::new(a[i], d[i])), free)
    }

    /// Coplanar joint axes at the angles `a` (a double root).
    pub(super) fn singular(
        &self,
        t: &Isometry3<T>,
        a: [T; 3],
        judge: &impl Judge<T>,
    ) -> GeneralizedDual<T> {
        let (set, u) = self.min_norm_slides(t, &a);
        // At a double root the angles along the null direction of the rotation are known only to
        // about sqrt(eps) from the orientation, but the translation pins them: refine all six
        // variables together, then take the minimum-norm slides again.
        let polished = self.polish(t, set, POLISH_STEPS_FOLD);
        let (set, free) = self.min_norm_slides(t, &polished.map(|s| s.angle));
        let free_slides = [free.x, free.y, free.z];
        let res = judge.residual(&set);
        // The translation must be met to rounding of the problem: a looser test would accept
        // the polish's trade of a little rotation error for an off-plane translation.
        // Just off the fold (inside the band float64 cannot decide) the slide system is nearly
        // but not exactly singular: the rank cut drops the direction whose long slide the pose
        // needs, while the polished set keeps it. Then the polished set is the answer.
        let res_p = judge.residual(&polished);
        match judge.exact_pair(&[set, polished], [res, res_p]) {
            [true, _] => GeneralizedDual::DoubleRoot { set, free_slides },
            [false, true] => GeneralizedDual::DoubleRoot {
                set: polished,
                free_slides,
            },
            [false, false] => self
                .split_fold(t, &a, &u, judge)
                .unwrap_or(GeneralizedDual::nearest([(set, res), (polished, res_p)])),
        }
    }

    /// Just off the fold the pose has two roots on either side of the orientation's double
    /// root `a`, along the null direction `u` of the joint axes, but a polish started at `a`
    /// (where the Jacobian is singular) can slide along the flat valley away from both. Starts
    /// at `a +- h u` for each `h` of `FOLD_STARTS` are polished; the first `h` from which a
    /// start is certified exact ([`Judge::certifies`]) gives the answer: both exact are
    /// [`GeneralizedDual::Regular`], one is
    /// [`GeneralizedDual::Single`] (roots off the fold have no free slide direction). `None`
    /// when no start gets exact.
    fn split_fold(
        &self,
        t: &Isometry3<T>,
        a: &[T; 3],
        u: &Vector3<T>,
        judge: &impl Judge<T>,
    ) -> Option<GeneralizedDual<T>> {
        // FOLD_STARTS, then on in half decades to FOLD_REACH times the orientation's own
        // uncertainty at the fold: with nearly parallel joint axes (a 3C robot with two tiny
        // twists) the roots the translation fixes lie up to about `0.02` from the double root
        // the orientation reads (`DavenportSolver::fold_uncertainty`).
        // Only for ill-conditioned axes: elsewhere FOLD_STARTS reach the band (ACCURACY.md),
        // and in f32 the uncertainty (`3.5e-3` at sines of 0.1) would reach roots that meet
        // only f32's loose bound, with long slides, for poses f64 calls unreachable.
        let reach = if self.rot.is_ill_conditioned() {
            (self.rot.fold_uncertainty() * nalgebra::convert(FOLD_REACH))
                .min(nalgebra::convert(FOLD_REACH_MAX))
        } else {
            T::zero()
        };
        let half_decade = nalgebra::convert::<f64, T>(10.0).sqrt();
        let last: T = nalgebra::convert(FOLD_STARTS[FOLD_STARTS.len() - 1]);
        let further = core::iter::successors(Some(last * half_decade), |h| Some(*h * half_decade))
            .take_while(|h| *h <= reach);
        let starts = FOLD_STARTS.iter().map(|h| nalgebra::convert::<f64, T>(*h));
        for h in starts.chain(further) {
            let sets = [h, -h].map(|h| {
                let (start, _) =
                    self.min_norm_slides(t, &core::array::from_fn(|i| a[i] + h * u[i]));
                self.polish(t, start, POLISH_STEPS_FOLD)
            });
            let r = sets.map(|s| judge.residual(&s));
            // Certified only: from a start off the fold the polish can also run out along the
            // valley to slides of `length / h` and more, whose residual computed in float64
            // passes the bound while the true one does not (the reachability boundary of an
            // unreachable pose is approached that way).
            if (0..2).any(|k| judge.certifies(&sets[k], r[k])) {
                return Some(GeneralizedDual::pair(sets, r, judge));
            }
        }
        None
    }

    pub(super) fn unreachable(
        &self,
        t: &Isometry3<T>,
        a: [T; 3],
        judge: &impl Judge<T>,
    ) -> GeneralizedDual<T> {
        let (nearest, _) = self.min_norm_slides(t, &a);
        GeneralizedDual::Unreachable {
            nearest,
            residual: judge.residual(&nearest),
        }
    }

    pub(super) fn gimbal_lock(
        &self,
        t: &Isometry3<T>,
        r: &Rotation3<T>,
        lock: GimbalLock<T>,
        judge: &impl Judge<T>,
    ) -> GeneralizedDual<T> {
        let [l1, l2, l3] = &self.lines;
        let (n1, n2) = (l1.direction(), l2.direction());
        let (p1, p2, p3) = (l1.point(), l2.point(), l3.point());
        let s: T = lock.combination.sign();
        let a2 = lock.representative[1];
        let m = n1.cross(&n2);
        let k = t.translation.vector - p1 + r * p3;
        let w = Rotation3::from_axis_angle(&n2, a2) * (p3 - p2) + p2 - p1;
        // (R_n1(a1) m) . k = cos a1 (m . k) + sin a1 ((n1 x m) . k), as n1 . m = 0.
        let pc = m.dot(&k);
        let qs = n1.cross(&m).dot(&k);
        let c = m.dot(&w);
        let rho = pc.hypot(qs);
        // Zero to the rounding of the problem: joint lines 1 and 3 coincide.
        let tiny = self.tol.exact * self.scale(t);
        let member = |a1: T| {
            let a3 = wrap(s * (lock.value - a1));
            [wrap(a1), a2, a3]
        };
        let (roots, angle_free) = if rho <= tiny {
            (None, c.abs() <= tiny)
        } else {
            let phi = qs.atan2(pc);
            let ratio = c / rho;
            if ratio.abs() <= T::one() {
                let half = ratio.acos();
                (Some([phi - half, phi + half]), false)
            } else if ratio.abs() <= T::one() + tangent_window::<T>() {
                // Tangent within rounding: one double root. A tangent root is known only to the
                // square root of the rounding in `ratio`, hence the window; the member is then
                // judged by its residual like every other.
                let x = if ratio > T::zero() {
                    phi
                } else {
                    phi + T::pi()
                };
                (Some([x, x]), false)
            } else {
                let best = if ratio > T::zero() {
                    phi
                } else {
                    phi + T::pi()
                };
                return self.lock_unreachable(t, member(best), judge);
            }
        };
        let angles = match roots {
            Some(r) => r.map(member),
            None if angle_free => [lock.representative; 2],
            None => return self.lock_unreachable(t, lock.representative, judge),
        };
        let mut sets = [[Screw::new(T::zero(), T::zero()); 3]; 2];
        for (k, a) in angles.iter().enumerate() {
            sets[k] = self.lock_slides(t, a);
        }
        let half: T = nalgebra::convert(core::f64::consts::FRAC_1_SQRT_2);
        // Each member judged on its own: an inexact one is replaced by the exact one. With
        // none exact, a loosened `gimbal_lock` accepts the members within the lock's bound
        // (`Judge::is_lock_exact`: the pose is up to about that far from the lock); with none
        // within it, the better is the nearest solution.
        let r = sets.map(|s| judge.residual(&s));
        let mut ok = judge.exact_pair(&sets, r);
        if ok == [false, false] {
            ok = r.map(|r| judge.is_lock_exact(r));
        }
        let keep = match ok {
            [true, true] => [0, 1],
            [true, false] => [0, 0],
            [false, true] => [1, 1],
            [false, false] => {
                return GeneralizedDual::nearest([(sets[0], r[0]), (sets[1], r[1])]);
            }
        };
        GeneralizedDual::GimbalLock(DualGimbalLock {
            rotation: lock,
            sets: keep.map(|k| sets[k]),
            free_slides: [half, T::zero(), -s * half],
            angle_free,
            residual: r[keep[0]].max(r[keep[1]]),
        })
    }

    /// Slides at a lock: least squares in `(d1 + s d3, d2)` over the columns `n1`, `R1 n2`,
    /// with `d3 = 0`.
    pub(super) fn lock_slides(&self, t: &Isometry3<T>, a: &[T; 3]) -> [Screw<T>; 3] {
        let sys = self.slide_system(t, a);
        let u = sys.m.column(0).into_owned();
        let v = sys.m.column(1).into_owned();
        let cuv = u.dot(&v);
        // 1 - cuv^2 as |u x v|^2: exact where the subtraction would cancel to zero.
        let det = u
            .cross(&v)
            .norm_squared()
            .max(T::min_value().unwrap_or(T::default_epsilon()));
        let (ur, vr) = (u.dot(&sys.r), v.dot(&sys.r));
        let e = (ur - cuv * vr) / det;
        let d2 = (vr - cuv * ur) / det;
        [
            Screw::new(a[0], e),
            Screw::new(a[1], d2),
            Screw::new(a[2], T::zero()),
        ]
    }

    pub(super) fn lock_unreachable(
        &self,
        t: &Isometry3<T>,
        a: [T; 3],
        judge: &impl Judge<T>,
    ) -> GeneralizedDual<T> {
        let nearest = self.lock_slides(t, &a);
        GeneralizedDual::Unreachable {
            residual: judge.residual(&nearest),
            nearest,
        }
    }
}
