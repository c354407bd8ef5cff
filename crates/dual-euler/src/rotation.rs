//! Checked conversion of matrices and quaternions to rotations, the nearest rotation to a
//! matrix, and unit axes from arbitrary vectors.

use crate::error::{AxisIndex, Error, Result};
use crate::to_f64;
use crate::tolerance::Tolerances;
use nalgebra::{Matrix3, Quaternion, RealField, Rotation3, SMatrix, Unit, UnitQuaternion, Vector3};

/// `max_ij |(M^T M - I)_ij|`, the orthonormality deviation that [`check_rotation`] measures.
pub fn orthonormality_deviation<T: RealField + Copy>(m: &Matrix3<T>) -> T {
    // M^T M is symmetric: its six distinct entries are the dot products of the columns.
    let (c0, c1, c2) = (m.column(0), m.column(1), m.column(2));
    let one = T::one();
    let d = [
        c0.dot(&c0) - one,
        c1.dot(&c1) - one,
        c2.dot(&c2) - one,
        c0.dot(&c1),
        c0.dot(&c2),
        c1.dot(&c2),
    ];
    d.iter().fold(T::zero(), |acc, x| acc.max(x.abs()))
}

/// Checks that `m` is a rotation matrix and returns it as a [`Rotation3`].
///
/// `m` is accepted when every entry is finite, `max_ij |(M^T M - I)_ij| <= tol.orthonormality`
/// and `|det M - 1| <= tol.determinant`. A matrix orthonormal to rounding (`1024 eps`) is
/// returned unchanged; one that is accepted but less orthonormal is replaced by its
/// [`nearest_rotation`], so every decomposition of it composes back to within about its
/// distance from the rotations. Use [`nearest_rotation`] directly for a matrix that fails the
/// check.
pub fn check_rotation<T: RealField + Copy>(
    m: &Matrix3<T>,
    tol: &Tolerances<T>,
) -> Result<Rotation3<T>> {
    check_rotation_named(m, "rotation matrix", &tol.validate()?)
}

pub(crate) fn check_rotation_named<T: RealField + Copy>(
    m: &Matrix3<T>,
    what: &'static str,
    tol: &Tolerances<T>,
) -> Result<Rotation3<T>> {
    // One product per entry decides finiteness (inf * 0 and NaN * 0 are NaN); the index of the
    // offending entry is looked up only on failure.
    let zero = m.iter().fold(T::zero(), |acc, x| acc + *x * T::zero());
    if zero != T::zero() {
        check_finite(m.transpose().as_slice(), what)?;
    }
    let deviation = orthonormality_deviation(m);
    if deviation > tol.orthonormality {
        return Err(Error::NotOrthonormal {
            what,
            deviation: to_f64(deviation),
            tolerance: to_f64(tol.orthonormality),
        });
    }
    let det = m.determinant();
    if (det - T::one()).abs() > tol.determinant {
        return Err(Error::NotProperRotation {
            what,
            determinant: to_f64(det),
            tolerance: to_f64(tol.determinant),
        });
    }
    // Accepted but not orthonormal to rounding: decompose its nearest rotation, so that answers
    // do not depend on which entries a formula reads (next to ill-conditioned axes they would,
    // amplified). The SVD runs only for such inputs.
    if deviation > orthonormal_to_rounding() {
        return nearest_rotation(m);
    }
    Ok(Rotation3::from_matrix_unchecked(*m))
}

/// Checks that `q` (`w + x i + y j + z k`) is a unit quaternion, within `tol.unit_norm`.
pub fn check_unit_quaternion<T: RealField + Copy>(
    q: &Quaternion<T>,
    tol: &Tolerances<T>,
) -> Result<UnitQuaternion<T>> {
    check_unit_quaternion_named(q, "quaternion", tol)
}

/// [`check_unit_quaternion`] naming the argument `what` in the error.
pub(crate) fn check_unit_quaternion_named<T: RealField + Copy>(
    q: &Quaternion<T>,
    what: &'static str,
    tol: &Tolerances<T>,
) -> Result<UnitQuaternion<T>> {
    let tol = tol.validate()?;
    check_finite(&[q.w, q.i, q.j, q.k], what)?;
    let norm = q.norm();
    if (norm - T::one()).abs() > tol.unit_norm {
        return Err(Error::NotUnitQuaternion {
            what,
            norm: to_f64(norm),
            tolerance: to_f64(tol.unit_norm),
        });
    }
    Ok(UnitQuaternion::new_unchecked(*q))
}

/// The rotation nearest to `m` in the Frobenius norm (the orthogonal Procrustes solution).
///
/// With the SVD `M = U S V^T`, the answer is `U diag(1, 1, det(U V^T)) V^T` (Higham 1989). It is
/// unique unless `M` has rank at most one, which is returned as [`Error::NoNearestRotation`].
pub fn nearest_rotation<T: RealField + Copy>(m: &Matrix3<T>) -> Result<Rotation3<T>> {
    let what = "matrix";
    check_finite(m.transpose().as_slice(), what)?;
    // Scale first so that the SVD neither overflows nor underflows.
    let scale = m.iter().fold(T::zero(), |acc, x| acc.max(x.abs()));
    if scale == T::zero() {
        return Err(Error::NoNearestRotation {
            what,
            smallest_singular_value: 0.0,
        });
    }
    let svd = svd_input(&(m / scale))
        .and_then(|m| m.try_svd(true, true, crate::rotation::svd_eps(), SVD_MAX_ITER));
    let Some((Some(u), Some(v_t), s)) = svd.map(|svd| (svd.u, svd.v_t, svd.singular_values)) else {
        return Err(Error::NoNearestRotation {
            what,
            smallest_singular_value: f64::NAN,
        });
    };
    // `try_svd` sorts the singular values in decreasing order.
    // Also catches NaN from a failed SVD.
    if s[1].partial_cmp(&(T::default_epsilon() * s[0])) != Some(core::cmp::Ordering::Greater) {
        return Err(Error::NoNearestRotation {
            what,
            smallest_singular_value: to_f64(s[2] * scale),
        });
    }
    let mut fix = Matrix3::identity();
    if (u * v_t).determinant() < T::zero() {
        // Flip the direction of the smallest singular value.
        fix[(2, 2)] = -T::one();
    }
    let r = u * fix * v_t;
    Ok(Rotation3::from_matrix_unchecked(r))
}

/// Normalizes `v` into a unit axis, robustly for huge and tiny norms.
///
/// Fails with [`Error::NonFinite`] or [`Error::ZeroAxis`]; `axis` names the argument (`0` for
/// `n1`).
pub fn unit_axis<T: RealField + Copy>(v: &Vector3<T>, axis: AxisIndex) -> Result<Unit<Vector3<T>>> {
    check_finite(v.as_slice(), AXIS_NAMES[axis.min(2)])?;
    let scale = v.iter().fold(T::zero(), |acc, x| acc.max(x.abs()));
    if scale == T::zero() {
        return Err(Error::ZeroAxis {
            axis,
            magnitude: to_f64(scale),
        });
    }
    let w = v / scale;
    Ok(Unit::new_normalize(w))
}

/// A matrix whose orthonormality deviation is at most this many `eps` is a rotation to rounding
/// and is decomposed as given; beyond it (but within the tolerance) as its nearest rotation.
const ORTHONORMAL_ULPS: f64 = 1024.0;

/// `ORTHONORMAL_ULPS eps`: the deviation up to which a matrix is decomposed as given.
pub(crate) fn orthonormal_to_rounding<T: RealField + Copy>() -> T {
    T::default_epsilon() * nalgebra::convert(ORTHONORMAL_ULPS)
}

/// The iteration cap of every SVD in the crate: a non-finite or pathological matrix makes the
/// SVD fail (an answer of the caller's kind) instead of iterating forever.
pub(crate) const SVD_MAX_ITER: usize = 256;

/// The convergence threshold of every SVD in the crate: `5 eps`, what nalgebra's own `svd()`
/// uses. With `eps` itself nalgebra 0.35 can stop on a wrong decomposition (a 6x6 Jacobian
/// recomposed with error 0.22; nalgebra issues #1072 and #1172; the regression test is in
/// `least_squares`).
pub(crate) fn svd_eps<T: RealField + Copy>() -> T {
    T::default_epsilon() * nalgebra::convert(5.0)
}

/// The matrix every SVD of the crate is taken of: `None` for a non-finite one, else `m` with
/// the entries below `eps^2` times its largest set to zero. nalgebra 0.35's SVD turns a finite
/// matrix that mixes subnormal and normal entries into NaN singular values and then panics
/// sorting them ("Singular value was NaN": a 6x6 polish Jacobian with entries of `1e-319`
/// and `1e-160` next to `0.7`, from a motion with subnormal entries; fuzz finding 4,
/// `fuzz/regressions/screw/crash-fe169ea5...`). Such entries move no singular value by more
/// than `eps^2` of the largest, far below the SVD's own rounding.
pub(crate) fn svd_input<T: RealField + Copy, const R: usize, const C: usize>(
    m: &SMatrix<T, R, C>,
) -> Option<SMatrix<T, R, C>> {
    if !m.iter().all(|x| x.is_finite()) {
        return None;
    }
    let largest = m.iter().fold(T::zero(), |acc, x| acc.max(x.abs()));
    let eps = T::default_epsilon();
    let negligible = largest * eps * eps;
    Some(m.map(|x| if x.abs() < negligible { T::zero() } else { x }))
}

const AXIS_NAMES: [&str; 3] = ["axis n1", "axis n2", "axis n3"];

pub(crate) fn check_finite<T: RealField + Copy>(values: &[T], what: &'static str) -> Result<()> {
    match values.iter().position(|x| !x.is_finite()) {
        Some(index) => Err(Error::NonFinite { what, index }),
        None => Ok(()),
    }
}

/// The largest absolute entry of `a - b`: the composition residual used throughout the crate's
/// tests and docs.
pub fn residual<T: RealField + Copy>(a: &Matrix3<T>, b: &Matrix3<T>) -> T {
    (a - b).iter().fold(T::zero(), |acc, x| acc.max(x.abs()))
}

/// A right-handed orthonormal basis `(x, y, n)` completing the unit vector `n`, without
/// trigonometry or branches on near-zero values (Duff et al. 2017, "Building an Orthonormal
/// Basis, Revisited"). The matrix with these columns is a rotation `C` with `C z = n`.
pub(crate) fn complete_basis<T: RealField + Copy>(n: &Vector3<T>) -> (Vector3<T>, Vector3<T>) {
    let sign = T::one().copysign(n.z);
    let a = -T::one() / (sign + n.z);
    let b = n.x * n.y * a;
    let x = Vector3::new(T::one() + sign * n.x * n.x * a, sign * b, -sign * n.x);
    let y = Vector3::new(b, sign + n.y * n.y * a, -n.y);
    (x, y)
}
