//! The refinement: Gauss-Newton on the three angles ([`crate::least_squares::polish`]) with the
//! space-frame rates `w = [n1, R1 n2, R1 R2 n3]` against the rotation error. It never returns a
//! worse set than its start.

use super::*;

impl<T: RealField + Copy> DavenportSolver<T> {
    /// Gauss-Newton steps on all three angles: with the space-frame rates
    /// `w = [n1, R1 n2, R1 R2 n3]` and the small rotation `e` of `R R(a)^T`, solve `w da = e` in
    /// the least-squares, minimum-norm sense (the system is nearly rank two next to a lock).
    /// Only used next to a lock or on the boundary, where the closed form loses digits.
    pub(super) fn polish(&self, m: &Matrix3<T>, a: [T; 3]) -> [T; 3] {
        self.polish_steps(m, a, POLISH_STEPS)
    }

    /// [`Self::decompose`], with the regular sets next to a lock (`sqrt(eps) <= sin^2 g1 <
    /// PRECISE_SIN_SQ`) polished too. Refitted, those compose back within 8 eps, but their
    /// angles are about twice as far from the exact ones as polished (`eps / sin g1` either way:
    /// the problem's conditioning); the generalized dual Euler angles' slide system amplifies
    /// that (its accuracy study's random family: largest residual 2.3e-12 from the refitted
    /// sets, 1.1e-12 polished), so the orientation of a motion is decomposed this way.
    pub(crate) fn decompose_precise(&self, r: &Rotation3<T>) -> Davenport<T> {
        let d = self.decompose(r);
        let Davenport::Regular { sets } = d else {
            return d;
        };
        let m = r.matrix();
        let rt_n1 = m.tr_mul(&self.n1);
        let (a02, a12) = (self.x3.dot(&rt_n1), self.y3.dot(&rt_n1));
        let s1_sq = a02 * a02 + a12 * a12;
        // Below sqrt(eps), and for ill-conditioned axes, `decompose` has polished them already.
        let band = s1_sq >= half_digits() && s1_sq < nalgebra::convert(PRECISE_SIN_SQ);
        if !band || self.ill_conditioned {
            return d;
        }
        Davenport::Regular {
            sets: sets.map(|set| self.order(self.polish(m, self.unorder(set)))),
        }
    }

    /// Up to `steps` steps of the polish ([`crate::least_squares::polish`]). At a double root
    /// the Jacobian is singular and the steps converge only linearly, hence the larger budgets
    /// there.
    pub(super) fn polish_steps(&self, m: &Matrix3<T>, a: [T; 3], steps: usize) -> [T; 3] {
        let x = least_squares::polish(
            Vector3::from(a),
            3,
            steps,
            |x| residual(self.compose_p([x.x, x.y, x.z]).matrix(), m),
            |x| self.gauss_newton(m, [x.x, x.y, x.z]),
        );
        [x.x, x.y, x.z]
    }

    /// Composition in product order.
    pub(super) fn compose_p(&self, a: [T; 3]) -> Rotation3<T> {
        let r = |n: &Vector3<T>, t: T| Rotation3::from_axis_angle(&Unit::new_unchecked(*n), t);
        r(&self.n1, a[0]) * r(&self.n2, a[1]) * r(&self.n3, a[2])
    }

    /// One Gauss-Newton step: `w da = e` with the space-frame rates `w` and the rotation error
    /// `e` ([`crate::least_squares::rotation_error`]), minimum-norm ([`least_squares::step3`]).
    pub(super) fn gauss_newton(&self, m: &Matrix3<T>, a: [T; 3]) -> Option<Vector3<T>> {
        let r1 = Rotation3::from_axis_angle(&Unit::new_unchecked(self.n1), a[0]);
        let r2 = Rotation3::from_axis_angle(&Unit::new_unchecked(self.n2), a[1]);
        let r3 = Rotation3::from_axis_angle(&Unit::new_unchecked(self.n3), a[2]);
        let r12 = r1 * r2;
        let err = least_squares::rotation_error(m, (r12 * r3).matrix());
        let w = Matrix3::from_columns(&[self.n1, r1 * self.n2, r12 * self.n3]);
        let cut = least_squares::step_cut();
        least_squares::step3(&w, &err, cut)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::angle::wrap;

    /// Rotations built from known angles about SciPy's axes, `sin^2 g1` from `1e-7` to `0.01` of
    /// the lock: `decompose_precise` answers as `decompose` does (regular, composing back to
    /// rounding), with angles closer to the known ones (the polish `decompose` no longer does).
    #[test]
    fn precise_sets_are_closer_to_the_known_angles_next_to_a_lock() {
        let solver = DavenportSolver::new([Vector3::x(), Vector3::y(), Vector3::z()]).unwrap();
        let (mut plain, mut precise) = (0.0f64, 0.0f64);
        for case in 0..2000 {
            // A fixed low-discrepancy walk: the angles and the distance differ from case to case.
            let u = |k: f64| ((case as f64 + 1.0) * k).fract();
            let sin_sq = 10f64.powf(-7.0 + 5.0 * u(0.618_034));
            let a2 = core::f64::consts::FRAC_PI_2 - sin_sq.sqrt().asin();
            let known = [6.0 * u(0.414_214) - 3.0, a2, 6.0 * u(0.732_051) - 3.0];
            let r = solver.compose(known);
            let (Davenport::Regular { sets: a }, Davenport::Regular { sets: b }) =
                (solver.decompose(&r), solver.decompose_precise(&r))
            else {
                panic!("case {case}: not regular");
            };
            for set in a.iter().chain(&b) {
                let res = residual(solver.compose(*set).matrix(), r.matrix());
                assert!(res < 8.0 * f64::EPSILON, "case {case}: {res:e}");
            }
            let error = |sets: &[[f64; 3]; 2]| {
                let off = |s: &[f64; 3]| {
                    (0..3)
                        .map(|i| wrap(s[i] - known[i]).abs())
                        .fold(0.0, f64::max)
                };
                off(&sets[0]).min(off(&sets[1]))
            };
            plain += error(&a);
            precise += error(&b);
        }
        assert!(
            precise < 0.8 * plain,
            "precise {precise:e}, plain {plain:e}"
        );
    }
}
