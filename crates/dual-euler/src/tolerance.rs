//! Tolerances, with documented defaults and explicit variants.

use crate::error::{Error, Result};
use nalgebra::RealField;

/// The tolerances every check and every case distinction of the crate uses.
///
/// [`Tolerances::default`] gives values that depend only on the scalar type's machine epsilon
/// `eps` (`2.2e-16` for `f64`, `1.2e-7` for `f32`):
///
/// | field            | default                        | `f64`    | `f32`    |
/// |------------------|--------------------------------|----------|----------|
/// | `orthonormality` | `max(1e-6, 1024 eps)`          | `1e-6`   | `1.2e-4` |
/// | `determinant`    | `max(1e-6, 1024 eps)`          | `1e-6`   | `1.2e-4` |
/// | `unit_norm`      | `max(1e-6, 1024 eps)`          | `1e-6`   | `1.2e-4` |
/// | `parallel`       | `sqrt(eps)`                    | `1.5e-8` | `3.5e-4` |
/// | `gimbal_lock`    | `16 eps`                       | `3.6e-15`| `1.9e-6` |
/// | `boundary`       | `16 eps`                       | `3.6e-15`| `1.9e-6` |
///
/// So a matrix whose entries are off by up to about `5e-7` is accepted as a rotation in `f64`
/// (and decomposed as its nearest rotation, see [`crate::rotation::check_rotation`]), and a gimbal lock
/// is reported only when it holds to rounding: near (not at) a lock the decomposition is regular
/// and composes back to rounding, see the module docs of [`crate::euler`] and
/// [`crate::davenport`]. [`Tolerances::scipy`] uses SciPy's gimbal-lock threshold instead.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Tolerances<T> {
    /// A matrix `M` is a rotation only if `max_ij |(M^T M - I)_ij| <= orthonormality`.
    pub orthonormality: T,
    /// ... and if `|det M - 1| <= determinant`.
    pub determinant: T,
    /// A quaternion is a unit quaternion only if `| |q| - 1 | <= unit_norm`.
    pub unit_norm: T,
    /// Consecutive axes with `|n_a x n_b| <= parallel` (unit axes) are rejected as parallel.
    pub parallel: T,
    /// Gimbal lock is reported when the sine of the middle angle's distance to its singular
    /// value (`sin gamma_1` in the paper's notation) is at most `gimbal_lock`.
    pub gimbal_lock: T,
    /// A rotation whose reachability margin `|n1 x n2||n2 x n3| - |n1.R n3 - (n1.n2)(n2.n3)|`
    /// lies in `[-boundary, boundary]` is a double root; below `-boundary` it is unreachable.
    pub boundary: T,
}

impl<T: RealField + Copy> Default for Tolerances<T> {
    fn default() -> Self {
        let eps = T::default_epsilon();
        let loose = nalgebra::convert::<f64, T>(1e-6).max(eps * nalgebra::convert(1024.0));
        let sixteen: T = nalgebra::convert(16.0);
        Self {
            orthonormality: loose,
            determinant: loose,
            unit_norm: loose,
            parallel: eps.sqrt(),
            gimbal_lock: sixteen * eps,
            boundary: sixteen * eps,
        }
    }
}

impl<T: RealField + Copy> Tolerances<T> {
    /// The defaults, but with SciPy's gimbal-lock threshold (`1e-7` radians on the middle
    /// angle), so that results near a lock match `scipy.spatial.transform.Rotation.as_euler`
    /// (which then sets the third angle to zero).
    pub fn scipy() -> Self {
        Self {
            gimbal_lock: nalgebra::convert::<f64, T>(1e-7).sin(),
            ..Self::default()
        }
    }

    /// Checks that every tolerance is finite and non-negative.
    pub fn validate(&self) -> Result<Self> {
        let fields = [
            ("orthonormality", self.orthonormality),
            ("determinant", self.determinant),
            ("unit_norm", self.unit_norm),
            ("parallel", self.parallel),
            ("gimbal_lock", self.gimbal_lock),
            ("boundary", self.boundary),
        ];
        for (what, value) in fields {
            if !value.is_finite() || value < T::zero() {
                return Err(Error::BadTolerance {
                    what,
                    value: crate::to_f64(value),
                });
            }
        }
        Ok(*self)
    }
}
