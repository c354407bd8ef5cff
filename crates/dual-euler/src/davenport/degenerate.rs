//! The degenerate cases: the double root (on the fold of the reachable set), the gimbal lock
//! (`R n3 = +-n1`) and the unreachable rotation with its nearest set.
//!
//! - Double root: the merged root or the polished least-squares set, whichever composes back
//!   better; returned only when exact. Fallback: polished again, else unreachable.
//! - Gimbal lock: `a2` from the lock condition, `a1` the rotation about `n1` closest to
//!   `R R_n2(-a2)` (`a3 = 0`); the representative must be exact. Fallback: polished and
//!   rebuilt as a lock; unreachable only when that still misses.
//! - Unreachable: IK-Geo's least-squares subproblems (module docs), then polished.

use super::*;

impl<T: RealField + Copy> DavenportSolver<T> {
    /// On the fold: the two roots merge, and rounding may put `R` just outside, where the closed
    /// triangle no longer exists. Keeps whichever of the merged root and the polished
    /// least-squares set of the unreachable case composes back better; a double root must be
    /// exact, else it is polished once more, and is unreachable if still inexact.
    pub(super) fn double_root(&self, m: &Matrix3<T>, merged: [T; 3], w: T) -> Davenport<T> {
        let ls = self.order(self.polish_steps(m, self.nearest(m, w), POLISH_STEPS_NEAREST));
        let res = |set: [T; 3]| residual(self.compose(set).matrix(), m);
        let (set, r) = if res(ls) < res(merged) {
            (ls, res(ls))
        } else {
            (merged, res(merged))
        };
        // Next to a lock with nearly proper axes the fold is flat to second order, so a margin
        // within rounding may still hide a real gap (or a root that the closed form misses).
        if self.is_exact(r) {
            return Davenport::DoubleRoot { set };
        }
        let polished = self.order(self.polish_steps(m, self.unorder(set), POLISH_STEPS_FOLD));
        let r = res(polished);
        if self.is_exact(r) {
            Davenport::DoubleRoot { set: polished }
        } else {
            Davenport::Unreachable {
                nearest: polished,
                residual: r,
            }
        }
    }

    pub(super) fn gimbal_lock(&self, m: &Matrix3<T>, c1: T, z2: (T, T)) -> Davenport<T> {
        // R = R_n1(a1) R_n2(a2) R_n3(a3) = R_n1(a1 + s a3) R_n2(a2) with R n3 = s n1:
        // a1 is the rotation about n1 closest to M = R R_n2(-a2) (a3 = 0).
        let a2 = unit(z2);
        let fwd = |v: &Vector3<T>| m * rotate(&self.n2, (a2.0, -a2.1), v);
        let a1 = arg(trace_fit(
            &self.x1,
            &self.y1,
            &fwd(&self.x1),
            &fwd(&self.y1),
        ));
        let combination = if c1 > T::zero() {
            Combination::Sum
        } else {
            Combination::Difference
        };
        let middle = arg(z2);
        // In the output order a3 comes last for intrinsic, first for extrinsic; reversing turns
        // a1 - a3 = v into a3 - a1 = v.
        let value = match (self.frame, combination) {
            (Frame::Extrinsic, Combination::Difference) => -a1,
            _ => a1,
        };
        let representative = [value, middle, T::zero()];
        let res = residual(self.compose_p(self.unorder(representative)).matrix(), m);
        let lock = GimbalLock {
            representative,
            combination,
            value,
            residual: res,
        };
        // With nearly parallel axes the lock's closed form can miss. Check the representative;
        // when it does not compose back, refine it, and rebuild the family from the refined set
        // (a lock stays a lock: moving along the family changes R by at most sin g1 times the
        // move, within rounding here).
        if self.is_exact(res) {
            return lock.into();
        }
        let rep = self.unorder(lock.representative);
        let polished = self.polish_steps(m, rep, POLISH_STEPS_NEAREST);
        let s: T = combination.sign();
        let value_p = wrap(polished[0] + s * polished[2]);
        let value_p = match (self.frame, combination) {
            (Frame::Extrinsic, Combination::Difference) => -value_p,
            _ => value_p,
        };
        let rebuilt = [value_p, polished[1], T::zero()];
        // The residual of the representative as reported: off the lock (a loosened threshold)
        // the members of the family compose to rotations that differ by about the distance.
        let res_p = residual(self.compose_p(self.unorder(rebuilt)).matrix(), m);
        let refined = GimbalLock {
            representative: rebuilt,
            combination,
            value: value_p,
            residual: res_p,
        };
        if self.is_exact(res_p) {
            return refined.into();
        }
        // A looser `gimbal_lock` than rounding is the caller's choice to accept the family
        // within it: the input is then up to about that far from the lock, and the better of
        // the two families is the answer with its true residual, within the lock's bound
        // (`Tolerances::is_lock_exact`). Only when no member is within it, unreachable.
        let better = if res_p < res { refined } else { lock };
        if self.tol.is_lock_exact(better.residual, self.scale()) {
            return better.into();
        }
        Davenport::Unreachable {
            nearest: self.order(polished),
            residual: residual(self.compose_p(polished).matrix(), m),
        }
    }

    /// The least-squares set of the module docs (product order).
    pub(super) fn nearest(&self, m: &Matrix3<T>, w: T) -> [T; 3] {
        // Subproblem 4 in least squares: n1 . R_n2(a2) n3 at its extreme nearest to c1,
        // that is Y = 0 in e^{i t2} ~ X2 + i Y.
        let a2c = unit(cmul((-w, T::zero()), self.rot_d2b3));
        // Subproblem 1 in least squares: rotate p = R_n2(a2) n3 about n1 towards q = R n3.
        let p = rotate(&self.n2, a2c, &self.n3);
        let q = m * self.n3;
        let k = &self.n1;
        let a1c = unit((p.dot(&q) - k.dot(&p) * k.dot(&q), k.dot(&p.cross(&q))));
        let a3c = self.fit_third(m, a1c, a2c);
        [arg(a1c), arg(a2c), arg(a3c)]
    }

    pub(super) fn unreachable(&self, m: &Matrix3<T>, w: T, margin: T) -> Davenport<T> {
        let mut angles = self.nearest(m, w);
        if margin > -half_digits::<T>() {
            // Just outside, maybe by rounding only (the fold of the boundary makes the
            // closed-form nearest set accurate to about sqrt(|margin|) alone): polish it, and
            // call it a double root when it then composes back to rounding.
            angles = self.polish_steps(m, angles, POLISH_STEPS_NEAREST);
            let res = residual(self.compose_p(angles).matrix(), m);
            if self.is_exact(res) {
                return Davenport::DoubleRoot {
                    set: self.order(angles),
                };
            }
        }
        Davenport::Unreachable {
            nearest: self.order(angles),
            residual: residual(self.compose_p(angles).matrix(), m),
        }
    }
}
