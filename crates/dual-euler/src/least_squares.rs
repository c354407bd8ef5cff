//! The shared numerics of the solvers: minimum-norm least squares, the joint lines and twist
//! Jacobian of a chain of screws, and the one Gauss–Newton polisher.
//!
//! # Minimum-norm least squares
//! `M x = r` with the SVD `M = U S V^T` (singular values sorted decreasingly):
//!
//! ```text
//! x = sum over s_i > cut of  v_i (u_i . r) / s_i
//! ```
//!
//! the least-squares solution of smallest norm when the singular values at or below the cut are
//! taken as zero (Golub & Van Loan, *Matrix Computations*, 4th ed., §5.5). The right singular
//! vector of the smallest singular value is the null direction when `M` is singular: adding
//! any multiple of it leaves `M x` unchanged to that singular value.
//!
//! # Joint lines and the twist Jacobian
//! For screws `S_L1(a1, d1) S_L2(a2, d2) S_L3(a3, d3)`, joint line `i` at the configuration runs
//! along `w_i` through `q_i`: `w_1 = n_1`, `q_1 = p_1`; `w_2 = R_1 n_2`, `q_2 = S_1 p_2`;
//! `w_3 = R_12 n_3`, `q_3 = S_12 p_3` (`S_1 = S_L1(a1, d1)`, `S_12 = S_1 S_L2(a2, d2)`). A rate
//! `a_i'` moves the body with the twist `(w_i, q_i x w_i) a_i'` and `d_i'` with `(0, w_i) d_i'`
//! (`v` taken at the space origin): the Jacobian `[[W, 0], [V, W]]`, `V = [q_i x w_i]` (Murray,
//! Li & Sastry, *A Mathematical Introduction to Robotic Manipulation*, §3.2).
//!
//! # The polisher
//! [`polish`] refines a solution by Gauss–Newton on all its variables with the step policy:
//! a minimum-norm least-squares step; its angle part capped at [`STEP_CAP`] (max-abs, the
//! direction kept: next to a singular Jacobian a raw step can be enormous); tried at full length,
//! then halved up to [`HALVINGS`] times; the first trial that lowers the residual is taken, and
//! the polish stops when none does or after the caller's budget of steps. A polish therefore
//! never returns a worse solution than its start.

use crate::angle::wrap;
use crate::rotation::{SVD_MAX_ITER, svd_input};
use crate::screw::{Line, Screw};
use nalgebra::{Isometry3, Matrix3, Matrix6, RealField, SMatrix, SVector, Vector3, Vector6};

/// The largest angle change of one polish step (an eighth of a turn): a polish corrects, it
/// does not jump.
pub(crate) const STEP_CAP: f64 = core::f64::consts::FRAC_PI_4;

/// How often a step that does not lower the residual is halved before the polish stops:
/// ill-conditioned steps may overshoot.
pub(crate) const HALVINGS: usize = 3;

/// The absolute singular-value cut of a polish step, in units of `eps`: the polishers' columns
/// are unit or equilibrated, so a singular value of `64 eps` is rounding, not a direction.
const STEP_CUT_ULPS: f64 = 64.0;

/// The cut of every polish step ([`STEP_CUT_ULPS`] times `eps`, absolute).
pub(crate) fn step_cut<T: RealField + Copy>() -> Cut<T> {
    Cut::Absolute(T::default_epsilon() * nalgebra::convert(STEP_CUT_ULPS))
}

/// Which singular values a minimum-norm solve treats as zero.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Cut<T> {
    /// At most this times the largest singular value (a rank decision, scale-free).
    Relative(T),
    /// At most this value (a step of a polish, whose columns are already scaled).
    Absolute(T),
}

/// A minimum-norm least-squares solution.
#[derive(Clone, Copy, Debug)]
pub(crate) struct MinNorm<T: RealField + Copy, const N: usize> {
    /// The solution.
    pub x: SVector<T, N>,
    /// The right singular vector of the smallest singular value.
    pub null: SVector<T, N>,
    /// Whether the smallest singular value was cut.
    pub singular: bool,
}

impl<T: RealField + Copy, const N: usize> MinNorm<T, N> {
    /// The answer for a failed SVD (non-finite input), where the caller needs one: zero, and
    /// singular, so never mistaken for a regular solve.
    pub fn failed() -> Self {
        let mut null = SVector::zeros();
        null[N - 1] = T::one();
        Self {
            x: SVector::zeros(),
            null,
            singular: true,
        }
    }
}

/// The sum over kept singular values, shared by both sizes.
fn apply<T: RealField + Copy, const N: usize>(
    u: &SMatrix<T, N, N>,
    s: &SVector<T, N>,
    v_t: &SMatrix<T, N, N>,
    r: &SVector<T, N>,
    cut: Cut<T>,
) -> MinNorm<T, N> {
    let cut = match cut {
        Cut::Relative(c) => c * s[0],
        Cut::Absolute(c) => c,
    };
    let mut x = SVector::zeros();
    for i in 0..N {
        if s[i] > cut {
            x += v_t.row(i).transpose() * (u.column(i).dot(r) / s[i]);
        }
    }
    MinNorm {
        x,
        null: v_t.row(N - 1).transpose(),
        singular: s[N - 1] <= cut || !s[N - 1].is_finite(),
    }
}

/// Minimum-norm least-squares solution of a 3x3 system (module docs); `None` when the SVD
/// fails (non-finite entries).
pub(crate) fn min_norm3<T: RealField + Copy>(
    m: &Matrix3<T>,
    r: &Vector3<T>,
    cut: Cut<T>,
) -> Option<MinNorm<T, 3>> {
    let svd = svd_input(m)?.try_svd(true, true, crate::rotation::svd_eps(), SVD_MAX_ITER)?;
    Some(apply(&svd.u?, &svd.singular_values, &svd.v_t?, r, cut))
}

/// The largest condition a polish step solves directly: with `|M|_F` bounding `s1` and
/// `2 |det M| / |M|_F^2` bounding `s3` from below (`s1 s2 <= |M|_F^2 / 2`), a step whose bound
/// on `s3 / s1` is at least `1e-6` has no singular value near any cut, so its minimum-norm
/// solution is `M^-1 r`, and cofactors give it (forward error about `1e6 eps` of the step at
/// worst, far below what the polish removes).
const DIRECT_SOLVE_CONDITION: f64 = 1e-6;

/// The minimum-norm least-squares solution of [`min_norm3`] for a polish step: `M^-1 r` by
/// cofactors when `M` is far from singular ([`DIRECT_SOLVE_CONDITION`]; 40 operations against
/// the SVD's thousands of instructions), the SVD otherwise; `None` when the SVD fails.
pub(crate) fn step3<T: RealField + Copy>(
    m: &Matrix3<T>,
    r: &Vector3<T>,
    cut: Cut<T>,
) -> Option<Vector3<T>> {
    let (c0, c1, c2) = (m.column(0), m.column(1), m.column(2));
    let (x12, x20, x01) = (c1.cross(&c2), c2.cross(&c0), c0.cross(&c1));
    let det = c0.dot(&x12);
    let f2 = m.norm_squared();
    let f = f2.sqrt();
    let two: T = nalgebra::convert(2.0);
    // A lower bound on s3, and what it must clear.
    let s3_at_least = two * det.abs() / f2;
    let cut_at_most = match cut {
        Cut::Relative(c) => c * f,
        Cut::Absolute(c) => c,
    };
    if s3_at_least >= nalgebra::convert::<f64, T>(DIRECT_SOLVE_CONDITION) * f
        && s3_at_least > cut_at_most
    {
        // The rows of M^-1 are the columns' cross products over det.
        return Some(Vector3::new(x12.dot(r), x20.dot(r), x01.dot(r)) / det);
    }
    min_norm3(m, r, cut).map(|sol| sol.x)
}

/// Minimum-norm least-squares solution of a 6x6 system (module docs); `None` when the SVD
/// fails (non-finite entries).
pub(crate) fn min_norm6<T: RealField + Copy>(
    m: &Matrix6<T>,
    r: &Vector6<T>,
    cut: Cut<T>,
) -> Option<MinNorm<T, 6>> {
    let svd = svd_input(m)?.try_svd(true, true, crate::rotation::svd_eps(), SVD_MAX_ITER)?;
    Some(apply(&svd.u?, &svd.singular_values, &svd.v_t?, r, cut))
}

/// The joint lines of three screws at a configuration and the motion they compose to.
#[derive(Clone, Copy, Debug)]
pub(crate) struct JointLines<T: RealField + Copy> {
    /// The directions `w_i` (unit), space frame.
    pub w: [Vector3<T>; 3],
    /// A point `q_i` of each line, space frame.
    pub q: [Vector3<T>; 3],
    /// `S_L1(s_1) S_L2(s_2) S_L3(s_3)`.
    pub end: Isometry3<T>,
}

/// The joint lines of `lines` at the screws `s` (module docs).
pub(crate) fn joint_lines<T: RealField + Copy>(
    lines: &[Line<T>; 3],
    s: &[Screw<T>; 3],
) -> JointLines<T> {
    let [l1, l2, l3] = lines;
    let s1 = l1.motion(s[0]);
    let s12 = s1 * l2.motion(s[1]);
    JointLines {
        w: [
            l1.direction().into_inner(),
            s1.rotation * l2.direction().into_inner(),
            s12.rotation * l3.direction().into_inner(),
        ],
        q: [
            l1.point(),
            s1.transform_point(&l2.point().into()).coords,
            s12.transform_point(&l3.point().into()).coords,
        ],
        end: s12 * l3.motion(s[2]),
    }
}

/// The twist Jacobian `[[W, 0], [V, W]]` of joint lines (columns: angle rates, then slide
/// rates; rows: `omega`, then `v` at the point `at`, the space origin for `at = 0`:
/// `v_at = v_0 + omega x at`).
pub(crate) fn twist_jacobian<T: RealField + Copy>(
    w: &[Vector3<T>; 3],
    q: &[Vector3<T>; 3],
    at: &Vector3<T>,
) -> Matrix6<T> {
    let mut jac = Matrix6::zeros();
    for i in 0..3 {
        // q x w + w x at = w x (at - q).
        let v = w[i].cross(&(at - q[i]));
        for k in 0..3 {
            jac[(k, i)] = w[i][k];
            jac[(k + 3, i)] = v[k];
            jac[(k + 3, i + 3)] = w[i][k];
        }
    }
    jac
}

/// The one Gauss–Newton polisher (step policy in the module docs): from `x`, at most `steps`
/// steps `step(x)` (`None` stops), each accepted only when it lowers `residual`. The first
/// `angles` variables are angles: they are wrapped, and the step's cap applies to them.
pub(crate) fn polish<T: RealField + Copy, const N: usize>(
    x: SVector<T, N>,
    angles: usize,
    steps: usize,
    residual: impl Fn(&SVector<T, N>) -> T,
    step: impl Fn(&SVector<T, N>) -> Option<SVector<T, N>>,
) -> SVector<T, N> {
    let (mut best, mut best_res) = (x, residual(&x));
    let half: T = nalgebra::convert(0.5);
    let cap: T = nalgebra::convert(STEP_CAP);
    'steps: for _ in 0..steps {
        let Some(mut dx) = step(&best) else {
            break;
        };
        let big = (0..angles).fold(T::zero(), |acc, i| acc.max(dx[i].abs()));
        if big > cap {
            dx *= cap / big;
        }
        let mut scale = T::one();
        for _ in 0..=HALVINGS {
            let mut next = best + dx * scale;
            for i in 0..angles {
                next[i] = wrap(next[i]);
            }
            let res = residual(&next);
            if res < best_res {
                (best, best_res) = (next, res);
                continue 'steps;
            }
            scale *= half;
        }
        break;
    }
    best
}

/// The small rotation `e` with `R_target ~ (I + [e]x) R_now`: the axial part of
/// `R_target R_now^T`, the rotation error a polish step removes.
pub(crate) fn rotation_error<T: RealField + Copy>(
    target: &Matrix3<T>,
    now: &Matrix3<T>,
) -> Vector3<T> {
    let e = target * now.transpose();
    let half: T = nalgebra::convert(0.5);
    Vector3::new(
        e[(2, 1)] - e[(1, 2)],
        e[(0, 2)] - e[(2, 0)],
        e[(1, 0)] - e[(0, 1)],
    ) * half
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A well-conditioned 6x6 twist Jacobian on which nalgebra 0.35's SVD with a convergence
    /// threshold of `eps` stops on a wrong decomposition (recomposition error 0.22): the solve
    /// must reproduce its right-hand side to rounding.
    #[test]
    fn min_norm6_solves_a_jacobian_that_trips_the_svd_at_eps() {
        let j = Matrix6::from_column_slice(&[
            -0.25390238540453386,
            -0.8586858969993829,
            -0.4451877233036111,
            -0.912402300228178,
            -0.10033700578834895,
            0.7138990490026857,
            -0.8964360575548117,
            0.07404713510632333,
            0.4369432646215433,
            -0.2931709021622443,
            0.28780434604469873,
            -0.6502447297498863,
            0.17810540678560238,
            0.9534602442754789,
            0.24329411554716954,
            5.921178132293624,
            -0.6886213237520062,
            -1.6359655203707963,
            0.0,
            0.0,
            0.0,
            -0.25390238540453386,
            -0.8586858969993829,
            -0.4451877233036111,
            0.0,
            0.0,
            0.0,
            -0.8964360575548117,
            0.07404713510632333,
            0.4369432646215433,
            0.0,
            0.0,
            0.0,
            0.17810540678560238,
            0.9534602442754789,
            0.24329411554716954,
        ]);
        let x = Vector6::new(0.3, -1.2, 0.7, 2.0, -0.4, 1.1);
        let r = j * x;
        let sol = min_norm6(&j, &r, Cut::Relative(1e-8)).expect("finite");
        assert!(!sol.singular);
        assert!(
            (j * sol.x - r).amax() < 1e-12,
            "{:e}",
            (j * sol.x - r).amax()
        );
        assert!((sol.x - x).amax() < 1e-10, "{:e}", (sol.x - x).amax());
    }

    /// Fuzz finding 4: a polish Jacobian of a motion with subnormal entries, on which
    /// nalgebra 0.35's SVD makes a NaN singular value and panics sorting it. The solve must
    /// answer (a step that composes back), not panic.
    #[test]
    fn min_norm6_answers_a_jacobian_with_subnormal_entries() {
        let j = Matrix6::from_column_slice(&[
            -1.0,
            0.0,
            0.0,
            0.0,
            0.0,
            -0.0,
            0.0,
            0.7471045260685192,
            0.6647065722015494,
            0.0,
            9.5236e-320,
            -1.0704e-319,
            -0.7070959908524171,
            0.5282907380226627,
            0.4700256969995456,
            9.446638636573498e-161,
            7.057411089990435e-161,
            6.279051150888768e-161,
            0.0,
            0.0,
            0.0,
            -1.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.7471045260685192,
            0.6647065722015494,
            0.0,
            0.0,
            0.0,
            -0.7070959908524171,
            0.5282907380226627,
            0.4700256969995456,
        ]);
        let r = Vector6::new(0.1, -0.2, 0.3, 0.05, 0.02, -0.04);
        let sol = min_norm6(&j, &r, step_cut()).expect("finite");
        assert!(sol.x.iter().all(|x: &f64| x.is_finite()), "{:?}", sol.x);
        // Whatever the rank decision, the step is a least-squares one: its residual is
        // orthogonal to the columns.
        let normal = j.transpose() * (j * sol.x - r);
        assert!(normal.amax() < 1e-12, "{normal:?}");
    }
}
