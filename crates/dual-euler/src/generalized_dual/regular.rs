//! The regular solve: both angle sets of a regular orientation, each with its slides.
//!
//! Equation (6), `d_theta = -(A d_gamma) / b`, when `|b| >= 1/8` (`B_SWITCH`); otherwise the
//! space-frame system `[n1, R1 n2, R1 R2 n3] d = t - c(a)`, by LU when it is clearly regular and
//! by the minimum-norm SVD when it is not. Fallbacks: a set that does not compose back within the
//! bound is polished ([`super::refine`]); coplanar axes where the two roots merge are a double
//! root ([`super::degenerate`]); a set still inexact after polishing is dropped (the answer is
//! then single, or unreachable with the better set).

use super::*;

impl<T: RealField + Copy> GeneralizedDualSolver<T> {
    /// Both angle sets of a regular orientation, each with its slides, judged on its own (see
    /// the module docs): equation (6) when `|b| >= 1/8`, else the space-frame system, solved by
    /// LU when it is clearly regular and by the minimum-norm SVD otherwise, and refined on all
    /// six variables when that does not compose back (next to a lock the rotation alone fixes
    /// `a1` and `a3` only to `eps / sin g1`, the translation fixes them to rounding).
    pub(super) fn regular(
        &self,
        t: &Isometry3<T>,
        r: &Rotation3<T>,
        sets: [[T; 3]; 2],
        judge: &impl Judge<T>,
    ) -> GeneralizedDual<T> {
        // A_1 = C_3^-1 T^-1 C_1: rotation Q3^T R^T Q1, translation Q3^T (R^T (p1 - t) - p3).
        let p1 = self.lines[0].point();
        let p3 = self.lines[2].point();
        let rt = r.matrix().transpose();
        let a1_rot = self.q3.tr_mul(&(rt * self.q1));
        let a1_tr = self.q3.tr_mul(&(rt * (p1 - t.translation.vector) - p3));
        let z1 = self.first_triangle(&a1_rot, &a1_tr);
        let with = |a: &[T; 3], d: &[T; 3]| core::array::from_fn(|i| Screw::new(a[i], d[i]));
        let mut out = [[Screw::new(T::zero(), T::zero()); 3]; 2];
        let mut res = [T::zero(); 2];
        for (k, a) in sets.iter().enumerate() {
            // Computed once per set: the slides (transference or slide system) and the judge's
            // composition of the same angles use them; `None` once the angles are polished.
            let trig = a.map(|x| x.sin_cos());
            // `from6`: the slides are equation (6)'s, which the tail check below may solve again.
            let (set, trig, from6) = match self.transference(&z1, &trig) {
                Some(d) => (with(a, &d), Some(trig), true),
                None => {
                    let far_from_lock = z1.g1.0.abs() >= nalgebra::convert(B_SWITCH);
                    let quick = self.slide_system_trig(t, &trig);
                    let lu = solve_slides(&quick.m, &quick.r, self.tol.rank);
                    // Nearly parallel lines are polished whatever the closed form gives (below):
                    // they start from the composed system, as the accuracy figures of their
                    // long slides were measured with.
                    if let (d, _, false) = lu
                        && far_from_lock
                        && !self.rot.is_ill_conditioned()
                    {
                        (with(a, &[d.x, d.y, d.z]), Some(trig), false)
                    } else {
                        // The refining branches below start Gauss-Newton next to a rank cut,
                        // where a rounding difference in the system can change which
                        // directions a step keeps (a near-lock case, 1e-10 away, converged
                        // from one construction and not from the other): they keep the
                        // composed system the accuracy figures were measured with.
                        let sys = self.slide_system(t, a);
                        match solve_slides(&sys.m, &sys.r, self.tol.rank) {
                            // Next to a lock (sin g1 < 1/8) the rotation fixes a1 and a3 only to
                            // eps / sin g1: the LU slides carry that error along the near-null
                            // direction while composing back within the bound; refine to rounding.
                            (d, _, false) if !far_from_lock => (
                                self.polish(t, with(a, &[d.x, d.y, d.z]), POLISH_STEPS),
                                None,
                                false,
                            ),
                            (d, _, false) => (with(a, &[d.x, d.y, d.z]), None, false),
                            // Coplanar joint axes: where the two roots are about to merge, a
                            // double root.
                            (_, _, true)
                                if set_gap(&sets[0], &sets[1]) < nalgebra::convert(SET_GAP) =>
                            {
                                return self.singular(t, sets[k], judge);
                            }
                            // Otherwise two joint axes are nearly parallel: lines nearly parallel,
                            // where the long slides along the near-null direction are part of the
                            // answer (every singular value counts), or axes 1 and 3 next to a lock,
                            // where the rotation fixes a1 and a3 only to eps / sin g1 and the
                            // near-null direction would turn that error into slides of about
                            // eps / sin^2 g1 (there the truncated solve is the start). Both starts
                            // are refined on all six variables; the better one is kept.
                            (_, _, true) => {
                                let starts = [T::default_epsilon(), self.tol.rank].map(|cut| {
                                    let (d, _, _) = min_norm(&sys.m, &sys.r, cut);
                                    // Refined even when it already passes: along the near-null
                                    // direction a residual within the bound still allows a slide
                                    // error of the bound over sin g1, and refining to rounding
                                    // removes it.
                                    self.polish(t, with(a, &[d.x, d.y, d.z]), POLISH_STEPS)
                                });
                                let r = starts.map(|s| judge.residual(&s));
                                let best = usize::from(r[1] < r[0]);
                                (out[k], res[k]) = (starts[best], r[best]);
                                continue;
                            }
                        }
                    }
                }
            };
            let mut r = match &trig {
                Some(trig) => judge.residual_trig(&set, trig),
                None => judge.residual(&set),
            };
            // Equation (6) sums the dual parts of three triangles, each rounded on its own: a
            // set composing back above the rounding of composition gets its slides solved
            // again from the slide system (LU, backward stable), and the better one is kept.
            let mut set = set;
            if let Some(trig) = &trig
                && from6
                && !judge.is_rounding(r)
                && let (d, _, false) = {
                    let sys = self.slide_system_trig(t, trig);
                    solve_slides(&sys.m, &sys.r, self.tol.rank)
                }
            {
                let again = with(a, &[d.x, d.y, d.z]);
                let r_again = judge.residual_trig(&again, trig);
                if r_again < r {
                    (set, r) = (again, r_again);
                }
            }
            (out[k], res[k]) = if judge.certifies(&set, r) && !self.rot.is_ill_conditioned() {
                (set, r)
            } else {
                // Nearly parallel lines: long slides amplify the rounding of the closed form.
                let p = self.polish(t, set, POLISH_STEPS);
                (p, judge.residual(&p))
            };
        }
        let (out, res) = self.unmerge(t, &sets, out, res, judge);
        GeneralizedDual::pair(out, res, judge)
    }

    /// Two polished sets that ran to one root: closer than `SET_GAP` while their orientation
    /// sets are not. The polish of all six variables can carry one set's angles to the other's
    /// root, away from its own exact orientation, and the answer then held one root twice and
    /// lost the other. Before this check: next to the reachability boundary 6 of 816 regular
    /// answers in 2000 cases built as ACCURACY.md's boundary family (1e-8 to 3e-8 from the fold;
    /// `tests/generalized_dual.rs` finds them up to 4e-7), next to a lock 209 of the 30000 screw
    /// and 3C cases of `examples/near_lock`, and with nearly parallel lines 94 of 3000 (the lost
    /// root the far one, with slides of 1e6 to 3.5e8). The set that moved farther from its own
    /// orientation gets that orientation back, with the slide system's full solve (every
    /// singular value), unpolished, and is judged like every other: exact, the answer is
    /// regular with both roots; not, it is single with that set as the other root.
    fn unmerge(
        &self,
        t: &Isometry3<T>,
        sets: &[[T; 3]; 2],
        mut out: [[Screw<T>; 3]; 2],
        mut res: [T; 2],
        judge: &impl Judge<T>,
    ) -> ([[Screw<T>; 3]; 2], [T; 2]) {
        // Merged: the two answers one root (closer than `SET_GAP`, where the solver takes two
        // sets for one) while their orientations are not. Not a fraction of the orientations'
        // gap: next to a lock the translation moves `a1` and `a3` far along the lock's family
        // (1.5 rad of the orientations' pi), and both roots are exact and distinct there.
        let angles = |s: &[Screw<T>; 3]| s.map(|x| x.angle);
        let one_root = |x: &[T; 3], y: &[T; 3]| set_gap(x, y) < nalgebra::convert(SET_GAP);
        let (first, second) = (angles(&out[0]), angles(&out[1]));
        if !one_root(&first, &second) || one_root(&sets[0], &sets[1]) {
            return (out, res);
        }
        let k = usize::from(set_gap(&second, &sets[1]) > set_gap(&first, &sets[0]));
        let sys = self.slide_system(t, &sets[k]);
        let (d, _, _) = min_norm(&sys.m, &sys.r, T::default_epsilon());
        out[k] = core::array::from_fn(|i| Screw::new(sets[k][i], d[i]));
        res[k] = judge.residual(&out[k]);
        (out, res)
    }

    /// What the transference needs of the dual ZXZ angles `(beta_1, gamma_1, delta_1)` of
    /// `A_1 = (rotation, translation)`, read from its entries without inverse trigonometry
    /// (`A_1 = Z(beta) X(gamma) Z(delta)`: row 3 is `sin g (sin d, cos d, cos g)`, column 3
    /// `(sin b sin g, -cos b sin g, cos g)`).
    fn first_triangle(&self, rot: &Matrix3<T>, tr: &Vector3<T>) -> FirstTriangle<T> {
        let (m20, m21) = (rot[(2, 0)], rot[(2, 1)]);
        let sin_g = (m20 * m20 + m21 * m21).sqrt();
        // Below B_SWITCH, |b| = |sin g1 sin g2 sin t1| is too: equation (6) is not used, and
        // A_1 may be at its own lock, where beta_1 and delta_1 are not defined.
        let far = (sin_g >= nalgebra::convert(B_SWITCH)).then(|| {
            let (u, slides) = zxz_slides(&rot.column(2).into_owned(), tr);
            let delta1 = (m20 / sin_g, m21 / sin_g);
            let beta1 = (u.y, u.x);
            Far {
                delta1_beta2: add_angles(delta1, self.beta2),
                delta3_beta1: add_angles(self.delta3, beta1),
                slides,
            }
        });
        FirstTriangle {
            g1: (sin_g, rot[(2, 2)]),
            far,
        }
    }

    /// Equation (6), or `None` when `|b|` is too small to divide by. `trig` are the sines and
    /// cosines of the angle set: `t_i` is the set's angle plus a constant, so its sine and
    /// cosine follow by the addition theorem.
    pub(super) fn transference(&self, z1: &FirstTriangle<T>, trig: &Trig<T>) -> Option<[T; 3]> {
        let far = z1.far.as_ref()?;
        let (z2, z3) = (&self.z2, &self.z3);
        let (s1, c1) = z1.g1;
        let (s2, c2) = self.g2;
        let (s3, c3) = self.g3;
        let (st1, ct1) = add_angles(trig[0], far.delta1_beta2);
        let (st2, ct2) = add_angles(trig[1], self.delta2_beta3);
        let (st3, ct3) = add_angles(trig[2], far.delta3_beta1);
        let b = [s1 * s2 * st1, s3 * s2 * st2, s3 * s1 * st3];
        let switch: T = nalgebra::convert(B_SWITCH);
        if b.iter().any(|x| x.abs() < switch) {
            return None;
        }
        let [sb1, sg1, sd1] = far.slides;
        let dg = [sg1, z2[1].slide, z3[1].slide];
        let row = [
            [-s1 * c2 - c1 * s2 * ct1, -c1 * s2 - s1 * c2 * ct1, s3],
            [s1, -c3 * s2 - s3 * c2 * ct2, -s3 * c2 - c3 * s2 * ct2],
            [-c3 * s1 - s3 * c1 * ct3, s2, -s3 * c1 - c3 * s1 * ct3],
        ];
        let dt: [T; 3] = core::array::from_fn(|i| {
            -(row[i][0] * dg[0] + row[i][1] * dg[1] + row[i][2] * dg[2]) / b[i]
        });
        Some([
            dt[0] - sd1 - z2[0].slide,
            dt[1] - z2[2].slide - z3[0].slide,
            dt[2] - z3[2].slide - sb1,
        ])
    }

    /// The slide system at angles `a`, by composing the rotations and motions about the lines.
    pub(super) fn slide_system(&self, t: &Isometry3<T>, a: &[T; 3]) -> SlideSystem<T> {
        let [l1, l2, l3] = &self.lines;
        let r1 = Rotation3::from_axis_angle(&l1.direction(), a[0]);
        let r12 = r1 * Rotation3::from_axis_angle(&l2.direction(), a[1]);
        let m = Matrix3::from_columns(&[
            l1.direction().into_inner(),
            r1 * l2.direction().into_inner(),
            r12 * l3.direction().into_inner(),
        ]);
        let zero = self.compose(core::array::from_fn(|i| Screw::new(a[i], T::zero())));
        SlideSystem {
            m,
            r: t.translation.vector - zero.translation.vector,
        }
    }

    /// The same system at angles with sines and cosines `trig`, without trigonometry: the
    /// rotations about the lines by Rodrigues' formula, `c(a)` as `S_L1(S_L2(S_L3(0)))` with
    /// `S_L(x) = R (x - p) + p`.
    pub(super) fn slide_system_trig(&self, t: &Isometry3<T>, trig: &Trig<T>) -> SlideSystem<T> {
        let n = self.lines.map(|l| l.direction().into_inner());
        let p = self.lines.map(|l| l.point());
        let rot = |i: usize, v: &Vector3<T>| {
            let (s, c) = trig[i];
            v * c + n[i].cross(v) * s + n[i] * (n[i].dot(v) * (T::one() - c))
        };
        let m = Matrix3::from_columns(&[n[0], rot(0, &n[1]), rot(0, &rot(1, &n[2]))]);
        let c3 = p[2] - rot(2, &p[2]);
        let c23 = rot(1, &(c3 - p[1])) + p[1];
        let c = rot(0, &(c23 - p[0])) + p[0];
        SlideSystem {
            m,
            r: t.translation.vector - c,
        }
    }
}

/// The first triangle's part of the transference ([`GeneralizedDualSolver::first_triangle`]).
pub(super) struct FirstTriangle<T> {
    /// `(sin, cos)` of `gamma_1`.
    g1: (T, T),
    /// The rest, only when `sin gamma_1 >= B_SWITCH`.
    far: Option<Far<T>>,
}

struct Far<T> {
    /// `(sin, cos)` of `delta_1 + beta_2` and `delta_3 + beta_1`: `t1 - a1` and `t3 - a3`.
    delta1_beta2: (T, T),
    delta3_beta1: (T, T),
    /// The dual parts `(s_beta_1, s_gamma_1, s_delta_1)`.
    slides: [T; 3],
}

/// The largest angle distance between two angle sets.
pub(super) fn set_gap<T: RealField + Copy>(a: &[T; 3], b: &[T; 3]) -> T {
    (0..3).fold(T::zero(), |acc, i| acc.max(wrap(a[i] - b[i]).abs()))
}

/// How far above the rank cut the cheap estimate of the smallest singular value must be for the
/// LU solve: the estimate `|det M| / max |column cross product|` can be off by a factor of a few
/// (at most 3 for unit columns), and 64 leaves room for rounding on top.
const LU_MARGIN: f64 = 64.0;

/// `M d = r` by LU with partial pivoting (backward stable) when `M` is clearly regular, judged by
/// the cheap estimate `|det M| / max |column cross product|` of its smallest singular value
/// (unit columns); otherwise [`min_norm`]. The second value is the null direction only when the
/// third is `true` (singular).
pub(super) fn solve_slides<T: RealField + Copy>(
    m: &Matrix3<T>,
    r: &Vector3<T>,
    tol: T,
) -> (Vector3<T>, Vector3<T>, bool) {
    let (c0, c1, c2) = (m.column(0), m.column(1), m.column(2));
    let x0 = c1.cross(&c2);
    let big = x0
        .norm()
        .max(c2.cross(&c0).norm())
        .max(c0.cross(&c1).norm());
    let det = c0.dot(&x0);
    let margin: T = nalgebra::convert(LU_MARGIN);
    if det.abs() > margin * tol * big
        && let Some(d) = m.lu().solve(r)
    {
        return (d, Vector3::zeros(), false);
    }
    min_norm(m, r, tol)
}

/// [`least_squares::min_norm3`] of a slide system with a relative cut; on a failed SVD
/// (non-finite entries) zero slides, reported singular.
pub(super) fn min_norm<T: RealField + Copy>(
    m: &Matrix3<T>,
    r: &Vector3<T>,
    tol: T,
) -> (Vector3<T>, Vector3<T>, bool) {
    let sol = least_squares::min_norm3(m, r, Cut::Relative(tol)).unwrap_or_else(MinNorm::failed);
    (sol.x, sol.null, sol.singular)
}
