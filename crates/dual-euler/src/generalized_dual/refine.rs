//! The refinement: Gauss-Newton on all six variables ([`crate::least_squares::polish`]), with
//! the twist Jacobian of the joint lines, equilibrated when its columns span more than
//! `EQUILIBRATE_SPREAD`. It never returns a worse set than its start.

use super::*;

impl<T: RealField + Copy> GeneralizedDualSolver<T> {
    /// The polish ([`least_squares::polish`]) on all six variables, `steps` steps at most. At a
    /// double root the Jacobian is singular and the steps converge only linearly (about halving
    /// the error), hence the callers' budgets.
    pub(super) fn polish(
        &self,
        t: &Isometry3<T>,
        set: [Screw<T>; 3],
        steps: usize,
    ) -> [Screw<T>; 3] {
        self.polish_with(t, set, steps, None)
    }

    /// The polish with the slides held along `hold` (a unit vector of slide space): every
    /// step's slide part is orthogonal to it, so `d . hold` keeps its start value. Next to a
    /// lock the pose fixes the split of `d1 + s d3` only weakly: a set whose split is moved (to
    /// meet a slide limit) is brought back onto the pose by the other five variables, when
    /// they can (the caller judges the result).
    pub(crate) fn polish_holding(
        &self,
        t: &Isometry3<T>,
        set: [Screw<T>; 3],
        hold: &Vector3<T>,
    ) -> [Screw<T>; 3] {
        self.polish_with(t, set, POLISH_STEPS, Some(hold))
    }

    /// The member of `set` nearest `prev` along the joint axes' weak slide direction, when
    /// `set` is next to a lock (`|z1 x z3| < NEAR_LOCK_SINE`): the slides moved along that
    /// direction towards `prev`'s projection, by at most what the pose leaves undetermined,
    /// then the other five variables polished with it held ([`Self::polish_holding`]).
    ///
    /// At a sine `sigma = |z1 x z3|` the pose fixes the split only to about
    /// `eps length / sigma^2` (`length`: `1 +` the problem's lengths; moving the split by `x`,
    /// the other five variables following, changes the pose by about `sigma^2 x`): 0.26 and
    /// more at `1e-8` from a lock, where several members compose back to rounding and a
    /// follower takes the one nearest the previous frame; `1e-4` at `5e-6`, where the solver's
    /// own split is the answer (and the weak direction, tilted by about `sigma length` from
    /// `(1, 0, -s)`, would move `d1 + s d3` too). `None` away
    /// from a lock or when the SVD fails; the caller judges the member against the pose.
    pub(crate) fn member_toward(
        &self,
        t: &Isometry3<T>,
        set: &[Screw<T>; 3],
        prev: &[T; 3],
        length: T,
    ) -> Option<[Screw<T>; 3]> {
        let w = least_squares::joint_lines(&self.lines, set).w;
        let sine = w[0].cross(&w[2]).norm();
        // A NaN sine (non-finite set) is not next to a lock.
        let near: T = nalgebra::convert(NEAR_LOCK_SINE);
        if sine.partial_cmp(&near) != Some(core::cmp::Ordering::Less) {
            return None;
        }
        let v = Vector3::from(weak_slides(&w)?);
        let d = Vector3::from(set.map(|s| s.slide));
        let free = T::default_epsilon() * length / (sine * sine);
        let lambda = v.dot(&(Vector3::from(*prev) - d)).max(-free).min(free);
        let moved = d + v * lambda;
        let start = core::array::from_fn(|i| Screw::new(set[i].angle, moved[i]));
        Some(self.polish_holding(t, start, &v))
    }

    /// [`Self::polish`], the steps' slide part orthogonal to `hold` when given.
    fn polish_with(
        &self,
        t: &Isometry3<T>,
        set: [Screw<T>; 3],
        steps: usize,
        hold: Option<&Vector3<T>>,
    ) -> [Screw<T>; 3] {
        let to_set = |x: &Vector6<T>| core::array::from_fn(|i| Screw::new(x[i], x[i + 3]));
        let x = Vector6::from_fn(|i, _| {
            if i < 3 {
                set[i].angle
            } else {
                set[i - 3].slide
            }
        });
        let x = least_squares::polish(
            x,
            3,
            steps,
            |x| motion_residual(&self.compose(to_set(x)), t),
            |x| self.gauss_newton(t, &to_set(x), hold),
        );
        to_set(&x)
    }

    /// One Gauss-Newton step (the change of angles, then slides): the twist Jacobian of the
    /// joint lines at the configuration ([`least_squares::twist_jacobian`], `v` at the current
    /// end point), against the rotation error and the translation error.
    /// With `hold`, the step's slide part is made orthogonal to it ([`Self::polish_holding`]).
    pub(super) fn gauss_newton(
        &self,
        t: &Isometry3<T>,
        set: &[Screw<T>; 3],
        hold: Option<&Vector3<T>>,
    ) -> Option<Vector6<T>> {
        let lines = least_squares::joint_lines(&self.lines, set);
        let tx = lines.end.translation.vector;
        let mut jac = least_squares::twist_jacobian(&lines.w, &lines.q, &tx);
        let e = least_squares::rotation_error(
            t.rotation.to_rotation_matrix().matrix(),
            lines.end.rotation.to_rotation_matrix().matrix(),
        );
        let dt = t.translation.vector - tx;
        let err = Vector6::new(e.x, e.y, e.z, dt.x, dt.y, dt.z);
        if let Some(v) = hold {
            // The slide columns times (I - v v^T), before any equilibration: no slide change
            // along v enters the fit.
            let block = jac.fixed_view::<6, 3>(0, 3) * (Matrix3::identity() - v * v.transpose());
            jac.fixed_view_mut::<6, 3>(0, 3).copy_from(&block);
        }
        // With long slides the moment columns are many orders of magnitude longer than the
        // others, and a cut relative to the largest singular value would drop the rotation's
        // directions altogether: then the columns are equilibrated first. Only then, since at
        // an ordinary double root the unscaled minimum-norm steps converge better (measured in
        // ACCURACY.md's boundary family).
        let norms = Vector6::from_fn(|j, _| jac.column(j).amax());
        let (lo, hi) = norms.iter().fold(
            (T::max_value().unwrap_or(T::one()), T::zero()),
            |(lo, hi), n| (if *n > T::zero() { lo.min(*n) } else { lo }, hi.max(*n)),
        );
        let spread: T = nalgebra::convert(EQUILIBRATE_SPREAD);
        let scale = norms.map(|n| {
            if hi > spread * lo && n > T::zero() {
                T::one() / n
            } else {
                T::one()
            }
        });
        for j in 0..6 {
            let f = scale[j];
            jac.column_mut(j).scale_mut(f);
        }
        let cut = least_squares::step_cut();
        least_squares::min_norm6(&jac, &err, cut).map(|sol| {
            let mut dx = sol.x.component_mul(&scale);
            if let Some(v) = hold {
                // Equilibration can tilt the step: held exactly.
                let ds = dx.fixed_rows::<3>(3).into_owned();
                dx.fixed_rows_mut::<3>(3).copy_from(&(ds - v * v.dot(&ds)));
            }
            dx
        })
    }
}
