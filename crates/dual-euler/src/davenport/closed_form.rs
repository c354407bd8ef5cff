//! The closed form (module docs, "The method"): both regular sets as arguments of products of
//! complex numbers, written without branches so that the batch kernels run it on many
//! rotations at once and [`DavenportSolver::decompose`] runs the same code (the same bits).
//! The decision tree that decides when these sets are the answer is in `mod.rs`; the
//! degenerate cases in `degenerate`, the refinement in `refine`.

use super::*;

/// What one rotation gives the closed form and the decision tree
/// ([`DavenportSolver::primitives`]): evaluated once per rotation.
#[derive(Clone, Copy)]
pub(crate) struct Primitives<T> {
    /// `A_1[0][2]`, `A_1[1][2]`, `A_1[2][0]`, `A_1[2][1]`.
    pub a02: T,
    pub a12: T,
    pub a20: T,
    pub a21: T,
    /// `cos g1 = n1 . R n3`.
    pub c1: T,
    /// `sin^2 g1 = a02^2 + a12^2`.
    pub s1_sq: T,
    /// `W = cos g1 - (n1.n2)(n2.n3)`.
    pub w: T,
}

impl<T: RealField + Copy> DavenportSolver<T> {
    /// The closed form's two sets (output order) for the rotation with entries `at(row, col)`,
    /// and whether they are the answer: the regular case not so near a lock that the sets need
    /// polishing (`sin^2 g1 >= sqrt(eps)`; below `NEAR_LOCK_SIN_SQ` with `a3` refitted),
    /// beyond the fold's band (`margin / min(1, sin^2 g1) > boundary`), axes well conditioned.
    /// Everything else is the decision tree of [`Self::decompose`].
    ///
    /// Written without branches (every case is a select), so that the batch kernels run it on
    /// many rotations at once; [`Self::decompose`] runs the same code, so both give the same
    /// bits.
    ///
    /// Next to a lock (`lane.near_lock`) the answer needs `a3` refitted, which only `REFIT`
    /// computes: the kernels run the cheaper `REFIT = false` on every lane and `REFIT = true` on
    /// the few that need it.
    ///
    /// `p` are the rotation's [`Primitives`], evaluated once by the caller ([`Self::decompose`]
    /// reads them again for the degenerate cases).
    #[inline(always)]
    pub(crate) fn regular_lane<A: Arctan, const REFIT: bool>(
        &self,
        p: &Primitives<T>,
        at: impl Fn(usize, usize) -> T,
    ) -> ([[T; 3]; 2], Lane) {
        // `HALF_TURNS = false` for every axis triple: with half turns it forms the second set's
        // refit too, which `second_set` then ignores (the same bits, and one copy of the code).
        let (z, lane) = self.regular_args_from::<REFIT, false>(p, at);
        let arg = |z: (T, T)| A::atan2(z.1, z.0);
        let first = [arg(z[0][0]), arg(z[0][1]), arg(z[0][2])];
        let own = if self.half_turns {
            (T::zero(), T::zero())
        } else {
            (arg(z[1][0]), arg(z[1][2]))
        };
        let second = self.second_set(first, own);
        ([self.order(first), self.order(second)], lane)
    }

    /// Whether the second set is the first's half turns (`n1.n2 = n2.n3 = 0` exactly): its
    /// `a1`, `a3` then need no `atan2` ([`Self::second_set`]).
    #[inline(always)]
    pub(crate) fn has_half_turns(&self) -> bool {
        self.half_turns
    }

    /// The second set of [`Self::regular_args`] (product order) from the first's angles and,
    /// unless the axes have half turns, the `atan2` of its own `e^{i a1}`, `e^{i a3}` (`own`).
    ///
    /// `e^{i a2} = (X_2 +- i Y) e^{-i (delta_2 + beta_3)}`: the two sets' `a2` are mirrored
    /// about `arg e^{-i (delta_2 + beta_3)}`, so `a2' = mirror_a2 - a2`, wrapped. With
    /// `n1.n2 = n2.n3 = 0` exactly, `X_1 = X_3 = 0` and the second set's `e^{i a1}`, `e^{i a3}`
    /// are the first's negated (bit for bit): `a1' = a1 +- pi`, `a3' = a3 +- pi`, the sign that
    /// keeps them in `[-pi, pi]`. Each adds a rounding or two (about `2 eps` in all) to the
    /// first set's error. Every select is branch-free, so the batch kernels run it on their
    /// lanes.
    #[inline(always)]
    pub(crate) fn second_set(&self, [a1, a2, a3]: [T; 3], own: (T, T)) -> [T; 3] {
        let pi = T::pi();
        let half_turn = |a: T| if a > T::zero() { a - pi } else { a + pi };
        let b2 = self.mirror_a2 - a2;
        let b2 = if b2 > pi {
            b2 - T::two_pi()
        } else if b2 < -pi {
            b2 + T::two_pi()
        } else {
            b2
        };
        if self.half_turns {
            [half_turn(a1), b2, half_turn(a3)]
        } else {
            [own.0, b2, own.1]
        }
    }

    /// The first half of [`Self::regular_lane`]: each set's angles as the arguments of complex
    /// numbers `(re, im)`, product order. The kernels take their `atan2` in a loop of their own.
    ///
    /// `HALF_TURNS = true` (only for axes with [`Self::has_half_turns`]) skips the second set's
    /// refit, which [`Self::second_set`] does not use for them; `false` is right for every axis
    /// triple. The kernels branch on it outside their lane loops: a select on the field inside
    /// formed the refit on every lane.
    #[inline(always)]
    pub(crate) fn regular_args<const REFIT: bool, const HALF_TURNS: bool>(
        &self,
        at: impl Fn(usize, usize) -> T,
    ) -> ([[(T, T); 3]; 2], Lane) {
        self.regular_args_from::<REFIT, HALF_TURNS>(&self.primitives(&at), at)
    }

    /// What the closed form and the decision tree read off the rotation with entries
    /// `at(row, col)`: four entries of `A_1 = C_3^T R^T C_1`, `cos g1 = n1 . R n3`,
    /// `sin^2 g1` and `W = cos g1 - (n1.n2)(n2.n3)`. Branch-free, for the lanes.
    #[inline(always)]
    pub(crate) fn primitives(&self, at: &impl Fn(usize, usize) -> T) -> Primitives<T> {
        // R v and R^T v, entry by entry.
        let mv = |v: &Vector3<T>| {
            let row = |r| at(r, 0) * v.x + at(r, 1) * v.y + at(r, 2) * v.z;
            [row(0), row(1), row(2)]
        };
        let mtv = |v: &Vector3<T>| {
            let col = |c| at(0, c) * v.x + at(1, c) * v.y + at(2, c) * v.z;
            [col(0), col(1), col(2)]
        };
        let dot = |a: &[T; 3], b: &Vector3<T>| a[0] * b.x + a[1] * b.y + a[2] * b.z;
        let rt_n1 = mtv(&self.n1);
        let r_n3 = mv(&self.n3);
        let a02 = dot(&rt_n1, &self.x3);
        let a12 = dot(&rt_n1, &self.y3);
        let a20 = dot(&r_n3, &self.x1);
        let a21 = dot(&r_n3, &self.y1);
        let c1 = dot(&r_n3, &self.n1);
        Primitives {
            a02,
            a12,
            a20,
            a21,
            c1,
            s1_sq: a02 * a02 + a12 * a12,
            w: c1 - self.c2c3,
        }
    }

    /// [`Self::regular_args`] from the rotation's [`Primitives`].
    #[inline(always)]
    pub(crate) fn regular_args_from<const REFIT: bool, const HALF_TURNS: bool>(
        &self,
        p: &Primitives<T>,
        at: impl Fn(usize, usize) -> T,
    ) -> ([[(T, T); 3]; 2], Lane) {
        let Primitives {
            a02,
            a12,
            a20,
            a21,
            c1,
            s1_sq,
            w,
        } = *p;
        let margin = self.s2s3 - w.abs();
        let near_lock = s1_sq < nalgebra::convert(NEAR_LOCK_SIN_SQ);
        // The rewritten terms where they are the more accurate (`closure_terms`): next to a
        // lock, and `sin^2 g1` below `|n1 x n2||n2 x n3| + |W|` (their errors' sizes). Only the
        // refitted sets are the answer next to a lock, so only `REFIT` forms them (the kernels'
        // first pass over every lane does not).
        let rewrite = REFIT & near_lock & (s1_sq < self.s2s3 + w.abs());
        let (d, x1, x3) = self.closure_terms(c1, s1_sq, w, margin, rewrite);
        let y = (if d > T::zero() { d } else { T::zero() }).sqrt();
        let x2 = -w;
        let q1 = cmul((a21, -a20), self.rot_b2);
        let q3 = cmul(self.rot_d3, (-a12, -a02));
        let one = T::one();
        let fold = margin / (if s1_sq < one { s1_sq } else { one });
        let regular = !self.ill_conditioned & (s1_sq >= half_digits()) & (fold > self.tol.boundary);
        let x = [x1, x2, x3];
        let refit = REFIT & near_lock;
        (
            [
                self.lane_args(&at, x, self.first_y * y, q1, q3, refit),
                // With half turns the second set's a3 is the first's plus a half turn, refit or
                // not (`second_set`): its own refit is not needed.
                self.lane_args(&at, x, -(self.first_y * y), q1, q3, refit & !HALF_TURNS),
            ],
            Lane { regular, near_lock },
        )
    }

    /// `D = |n1 x n2|^2 |n2 x n3|^2 - W^2` (`= Y^2`) and `X_1`, `X_3` (module docs), for
    /// `c1 = n1.R n3`, `sin^2 g1`, `W = c1 - c2 c3` and the `margin` `|n1 x n2||n2 x n3| - |W|`;
    /// `rewrite` forms them from `sin^2 g1` (below).
    ///
    /// Formed as written, `D = margin (|n1 x n2||n2 x n3| + |W|)` carries an error of about
    /// `eps (|n1 x n2||n2 x n3| + |W|)`; next to a lock that is large against `D ~ sin^2 g1`,
    /// and `a2 = arg(X_2 + i Y)` gets an error of about `eps / sin g1` that no refit of `a3`
    /// removes (random rotations with `sin^2 g1` in `[0.001, 0.01]` composed back to 130 eps).
    /// Rewritten with `1 -+ c1 = sin^2 g1 / (1 +- c1)`, `sin^2 g1` measured directly and
    /// `c2 -+ c3 = n2.(n1 -+ n3)`, the error is about `eps sin^2 g1`:
    /// `D = sin^2 g1 - (c2 -+ c3)^2 -+ 2 c2 c3 (1 -+ c1)`, `X_1 = +-(c2 -+ c3) -+ c2 (1 -+ c1)`,
    /// `X_3 = -(c2 -+ c3) -+ c3 (1 -+ c1)` (upper signs for `c1 > 0`). Every case is a select,
    /// for the lanes.
    #[inline(always)]
    pub(super) fn closure_terms(
        &self,
        c1: T,
        s1_sq: T,
        w: T,
        margin: T,
        rewrite: bool,
    ) -> (T, T, T) {
        if rewrite {
            let positive = c1 > T::zero();
            let one = T::one();
            // 1 - |c1|, and the sign of c1 as a factor.
            let t = s1_sq / (one + c1.abs());
            let sign = if positive { one } else { -one };
            let diff = if positive { self.dm } else { self.dp };
            let two: T = nalgebra::convert(2.0);
            (
                s1_sq - diff * diff - two * self.c2c3 * t * sign,
                diff * sign - self.c2 * t * sign,
                -diff - self.c3 * t * sign,
            )
        } else {
            (
                margin * (self.s2s3 + w.abs()),
                c1 * self.c2 - self.c3,
                self.c3 * c1 - self.c2,
            )
        }
    }

    /// One set of [`Self::regular_args`]; next to a lock (`near_lock`) `a3` is refitted from the
    /// whole matrix (see [`Self::fit_third`]). A function, not a closure: closures cannot be
    /// marked `inline(always)`, and a call in the lane loop would stop its vectorization.
    #[inline(always)]
    pub(super) fn lane_args(
        &self,
        at: &impl Fn(usize, usize) -> T,
        [x1, x2, x3]: [T; 3],
        y: T,
        q1: (T, T),
        q3: (T, T),
        near_lock: bool,
    ) -> [(T, T); 3] {
        let z1 = cmul((x1, y), q1);
        let z2 = cmul((x2, y), self.rot_d2b3);
        let z3 = cmul((x3, y), q3);
        let third = if near_lock {
            unit_lane(self.fit_third_lane(at, unit_lane(z1), unit_lane(z2)))
        } else {
            z3
        };
        [z1, z2, third]
    }

    /// [`Self::fit_third`] with the entries read through `at` and every product written out, so
    /// that it inlines into the lane loop.
    #[inline(always)]
    pub(super) fn fit_third_lane(
        &self,
        at: &impl Fn(usize, usize) -> T,
        a1: (T, T),
        a2: (T, T),
    ) -> (T, T) {
        let mv = |v: &Vector3<T>| {
            let row = |r| at(r, 0) * v.x + at(r, 1) * v.y + at(r, 2) * v.z;
            Vector3::new(row(0), row(1), row(2))
        };
        let back = |v: Vector3<T>| {
            let v = rotate_lane(&self.n1, (a1.0, -a1.1), &v);
            rotate_lane(&self.n2, (a2.0, -a2.1), &v)
        };
        let (mx, my) = (back(mv(&self.x3)), back(mv(&self.y3)));
        let dot = |a: &Vector3<T>, b: &Vector3<T>| a.x * b.x + a.y * b.y + a.z * b.z;
        (
            dot(&self.x3, &mx) + dot(&self.y3, &my),
            dot(&self.y3, &mx) - dot(&self.x3, &my),
        )
    }

    /// The `a3` (as unnormalized `e^{i a3}`) minimizing `|R - R_n1(a1) R_n2(a2) R_n3(a3)|_F`:
    /// with `M = R_n2(-a2) R_n1(-a1) R`, the rotation about `n3` closest to `M`.
    pub(super) fn fit_third(&self, m: &Matrix3<T>, a1: (T, T), a2: (T, T)) -> (T, T) {
        let back = |v: Vector3<T>| {
            let v = rotate(&self.n1, (a1.0, -a1.1), &v);
            rotate(&self.n2, (a2.0, -a2.1), &v)
        };
        trace_fit(&self.x3, &self.y3, &back(m * self.x3), &back(m * self.y3))
    }
}
