//! Jacobians of the decompositions and first-order covariance propagation.
//!
//! # The equations
//! Notation of Sola, Deray and Atchuthan, "A micro Lie theory for state estimation in robotics"
//! (2018): a rotation `R` perturbed on the right, `R Exp(d)` (`d` in the body frame), or on the
//! left, `Exp(d) R` (space frame); a rigid motion `T` likewise with a twist `d = [omega, v]`
//! (`v` the velocity of the body point at the space origin for the left perturbation).
//!
//! For three rotations about the joint axes `w_i` at the solution (space frame, the columns of
//! `W`; [`crate::rates::axes_at`]), the angle rates give the space angular velocity
//! `omega = W a'`, so
//!
//! ```text
//! d angles / d_left = W^-1,         d angles / d_right = W^-1 R
//! ```
//!
//! For three screws about the joint lines `(w_i, q_i)` at the solution the space twist is
//! `J [theta'; d'] `, `J = [[W, 0], [V, W]]`, `V = [q_i x w_i]` (Murray, Li and Sastry 1994,
//! Section 3.2), so `d [theta; d] / d_left = J^-1` and `d / d_right = J^-1 Ad_T`,
//! `Ad_T = [[R, 0], [[t]x R, R]]`.
//!
//! # Singular configurations
//! `W` is singular at a gimbal lock (its first and third columns parallel) and at the fold
//! (all three coplanar); `J` exactly when `W` is (`det J = det(W)^2`). There the Jacobian does
//! not exist: the answer is the minimum-norm one (the pseudo-inverse), which is the Jacobian of
//! what is determined (every combination of the variables orthogonal to `free`: at a lock the
//! middle angle and `a1 +- a3`), with the free direction. `conditioning` is the smallest
//! singular value of `W` (its columns are unit: 1 for orthogonal axes, about the distance to
//! the singularity near it) for every answer, so a singularity is seen coming; the answer is
//! singular when it is at most [`crate::Tolerances::rank`].
//!
//! # When first order is not enough
//! A first-order propagation `J S J^T` is adequate while the input's uncertainty is small
//! against the distance to the singularity: [`first_order_adequate`] asks
//! `sqrt(lambda_max(S_rot)) <= ADEQUATE_FRACTION * conditioning`, `S_rot` the rotational block
//! of the input covariance (radians squared).

use crate::rotation::{SVD_MAX_ITER, svd_eps, svd_input};
use nalgebra::{
    Isometry3, Matrix3, Matrix3x4, Matrix6, RealField, Rotation3, SMatrix, UnitQuaternion, Vector3,
};

/// Which side a perturbation of the input is applied on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum Perturbation {
    /// `R Exp(d)`: `d` in the body frame (as most estimators keep their covariance).
    #[default]
    Right,
    /// `Exp(d) R`: `d` in the space frame.
    Left,
}

/// The fraction of the distance to the singularity (the conditioning) that the input's
/// standard deviation may reach for a first-order propagation to be adequate: at a tenth the
/// neglected second-order terms are about a tenth of the first-order ones.
pub const ADEQUATE_FRACTION: f64 = 0.1;

/// The Jacobian of one solution: rows its variables (three angles, then three slides for a
/// rigid motion), columns the perturbation's (`omega`, then `v`). Only the leading
/// `size x size` block is used (`size` 3 for rotations, 6 for rigid motions).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jacobian<T: RealField + Copy> {
    /// The Jacobian; at a singular configuration the minimum-norm one.
    pub matrix: Matrix6<T>,
    /// 3 or 6.
    pub size: usize,
    /// The smallest singular value of `W` (module docs).
    pub conditioning: T,
    /// At a singular configuration the unit direction of the variables that moves nothing
    /// (the first `size` entries); `None` when the Jacobian exists.
    pub free: Option<[T; 6]>,
}

impl<T: RealField + Copy> Jacobian<T> {
    /// Whether the Jacobian exists (the configuration is not singular).
    pub fn is_regular(&self) -> bool {
        self.free.is_none()
    }

    /// The first-order covariance of the variables, `J S J^T`, for a covariance `s` of the
    /// perturbation (its leading `size x size` block is used, the rest of the answer zero).
    pub fn propagate(&self, s: &Matrix6<T>) -> Matrix6<T> {
        // Fixed-size products (no allocation): the block past `size` of `s` masked, and `J`'s
        // is zero already.
        let n = self.size;
        let s = Matrix6::from_fn(|r, c| if r < n && c < n { s[(r, c)] } else { T::zero() });
        self.matrix * s * self.matrix.transpose()
    }
}

/// `pseudo_inverse3`, `pseudo_inverse6`: the pseudo-inverse of a square matrix with singular
/// values at most `cut` treated as zero, its smallest singular value, and the right singular
/// vector of that one when it was cut; `None` when the SVD fails (non-finite input).
macro_rules! pseudo_inverse {
    ($name:ident, $n:literal) => {
        fn $name<T: RealField + Copy>(
            m: &SMatrix<T, $n, $n>,
            cut: T,
        ) -> Option<(SMatrix<T, $n, $n>, T, Option<[T; $n]>)> {
            let svd = svd_input(m)?.try_svd(true, true, svd_eps(), SVD_MAX_ITER)?;
            let (u, vt, s) = (svd.u?, svd.v_t?, svd.singular_values);
            let mut inv = SMatrix::<T, $n, $n>::zeros();
            let (mut smallest, mut k_min) = (s[0], 0);
            for k in 0..$n {
                if s[k] < smallest {
                    smallest = s[k];
                    k_min = k;
                }
                if s[k] > cut {
                    inv += vt.row(k).transpose() * u.column(k).transpose() / s[k];
                }
            }
            let free = (smallest <= cut).then(|| core::array::from_fn(|i| vt[(k_min, i)]));
            Some((inv, smallest, free))
        }
    };
}

pseudo_inverse!(pseudo_inverse3, 3);
pseudo_inverse!(pseudo_inverse6, 6);

/// What an answer says where the SVD failed (a non-finite input): no Jacobian, conditioning 0.
fn failed<T: RealField + Copy, const N: usize>() -> (SMatrix<T, N, N>, T, Option<[T; N]>) {
    let nan = T::zero() / T::zero();
    (SMatrix::repeat(nan), T::zero(), Some([nan; N]))
}

/// The Jacobian of three angles about the joint axes `w` (space frame at the solution,
/// [`crate::rates::axes_at`]) of the rotation `r`; singular when the conditioning is at most
/// `rank` ([`crate::Tolerances::rank`]; `W`'s columns are unit, so the cut is absolute).
pub fn rotation_jacobian<T: RealField + Copy>(
    w: &[Vector3<T>; 3],
    r: &Rotation3<T>,
    perturbation: Perturbation,
    rank: T,
) -> Jacobian<T> {
    let (inv, conditioning, free) =
        pseudo_inverse3(&Matrix3::from_columns(w), rank).unwrap_or_else(failed);
    let j = match perturbation {
        Perturbation::Left => inv,
        Perturbation::Right => inv * r.matrix(),
    };
    let mut matrix = Matrix6::zeros();
    matrix.fixed_view_mut::<3, 3>(0, 0).copy_from(&j);
    Jacobian {
        matrix,
        size: 3,
        conditioning,
        free: free.map(|f| [f[0], f[1], f[2], T::zero(), T::zero(), T::zero()]),
    }
}

/// The adjoint of a rigid motion on twists `[omega, v]`: `[[R, 0], [[t]x R, R]]`.
pub fn adjoint<T: RealField + Copy>(t: &Isometry3<T>) -> Matrix6<T> {
    let r = t.rotation.to_rotation_matrix().into_inner();
    let tx = t.translation.vector.cross_matrix() * r;
    let mut a = Matrix6::zeros();
    a.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
    a.fixed_view_mut::<3, 3>(3, 0).copy_from(&tx);
    a.fixed_view_mut::<3, 3>(3, 3).copy_from(&r);
    a
}

/// The Jacobian of three screws about the joint lines `(w_i, q_i)` (space frame at the
/// solution) of the rigid motion `pose`: rows `[theta; d]`, columns `[omega; v]`.
pub fn motion_jacobian<T: RealField + Copy>(
    w: &[Vector3<T>; 3],
    q: &[Vector3<T>; 3],
    pose: &Isometry3<T>,
    perturbation: Perturbation,
    rank: T,
) -> Jacobian<T> {
    let conditioning = pseudo_inverse3(&Matrix3::from_columns(w), rank).map_or(T::zero(), |p| p.1);
    let jac = crate::least_squares::twist_jacobian(w, q, &Vector3::zeros());
    // The 6x6 mixes lengths and angles: its rank is decided by W's conditioning (det J =
    // det(W)^2); when singular, its pseudo-inverse cuts relative to its size.
    let regular = conditioning > rank;
    let cut = if regular {
        T::zero()
    } else {
        rank * jac.norm()
    };
    let (inv, _, free) = pseudo_inverse6(&jac, cut).unwrap_or_else(failed);
    let free =
        if regular {
            None
        } else {
            Some(free.unwrap_or_else(|| {
                core::array::from_fn(|i| if i == 2 { T::one() } else { T::zero() })
            }))
        };
    let matrix = match perturbation {
        Perturbation::Left => inv,
        Perturbation::Right => inv * adjoint(pose),
    };
    Jacobian {
        matrix,
        size: 6,
        conditioning,
        free,
    }
}

/// The first-order map from a change `dq` of the unit quaternion `q` (`[x, y, z, w]`, SciPy's
/// order) to the tangent: right `d = 2 Im(q^* dq)`, left `d = 2 Im(dq q^*)`.
pub fn quaternion_tangent<T: RealField + Copy>(
    q: &UnitQuaternion<T>,
    perturbation: Perturbation,
) -> Matrix3x4<T> {
    let (x, y, z, w) = (q.i, q.j, q.k, q.w);
    let two: T = nalgebra::convert(2.0);
    // Im(a b) as a linear map of b = dq with a = q^* (right), or of a = dq with b = q^* (left).
    #[rustfmt::skip]
    let p = match perturbation {
        Perturbation::Right => Matrix3x4::new(
             w,  z, -y, -x,
            -z,  w,  x, -y,
             y, -x,  w, -z,
        ),
        Perturbation::Left => Matrix3x4::new(
             w, -z,  y, -x,
             z,  w, -x, -y,
            -y,  x,  w, -z,
        ),
    };
    p * two
}

/// A unit-quaternion covariance `s` (4x4, `[x, y, z, w]` order as SciPy's) projected onto the
/// tangent space of `q`: `P s P^T` with `P` the [`quaternion_tangent`] map.
pub fn quaternion_tangent_covariance<T: RealField + Copy>(
    q: &UnitQuaternion<T>,
    s: &SMatrix<T, 4, 4>,
    perturbation: Perturbation,
) -> Matrix3<T> {
    let p = quaternion_tangent(q, perturbation);
    p * s * p.transpose()
}

/// Whether a first-order propagation of the covariance `s` (its rotational block, radians
/// squared) through a Jacobian of conditioning `conditioning` is adequate (module docs).
pub fn first_order_adequate<T: RealField + Copy>(s: &Matrix6<T>, conditioning: T) -> bool {
    let rot = s.fixed_view::<3, 3>(0, 0).into_owned();
    let largest = rot
        .symmetric_eigenvalues()
        .iter()
        .fold(T::zero(), |m, &e| if e > m { e } else { m });
    largest.sqrt() <= nalgebra::convert::<f64, T>(ADEQUATE_FRACTION) * conditioning
}
