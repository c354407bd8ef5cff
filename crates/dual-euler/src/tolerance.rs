//! Tolerances, with documented defaults and explicit variants, and the one exactness predicate.

use crate::error::{Error, Result};
use nalgebra::RealField;

/// The tolerances of the input checks and of the case distinctions a user may want to change,
/// and the exactness bound every returned solution meets. The other case distinctions are
/// numerical switches (where the closed form hands over to a refinement, refinement budgets):
/// named constants in their modules, each documented with the reason for its value; none of
/// them decides what kind an answer is.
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
/// | `rank`           | `sqrt(eps)`                    | `1.5e-8` | `3.5e-4` |
/// | `dual_gimbal_lock` | `sqrt(eps)`                  | `1.5e-8` | `3.5e-4` |
/// | `gimbal_lock`    | `16 eps`                       | `3.6e-15`| `1.9e-6` |
/// | `boundary`       | `16 eps`                       | `3.6e-15`| `1.9e-6` |
/// | `exact`          | `4096 eps`                     | `9.1e-13`| `4.9e-4` |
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
    /// Consecutive axes with `|n_a x n_b| <= parallel` (unit axes) are rejected as parallel
    /// ([`crate::Error::ParallelAxes`]); that is its only use.
    pub parallel: T,
    /// A 3x3 system whose columns are joint axes (the slides of screws about lines and of the
    /// 3C robot, the joint rates) is singular when its smallest singular value is at most
    /// `rank` times its largest: the joint axes are coplanar. Then the slides or rates are the
    /// minimum-norm least-squares ones and the free direction is reported. `sqrt(eps)` is where
    /// a solution along the near-null direction costs as much rounding (`eps / sigma`) as it
    /// saves in residual (`sigma`).
    pub rank: T,
    /// Dual ZXZ angles ([`crate::screw::dual_zxz`]) are at gimbal lock when `sin g` is at most
    /// `max(gimbal_lock, dual_gimbal_lock)`: below `sqrt(eps)` the exact slides (about
    /// `|t| / sin g`) compose back worse than the lock's representative (see the module docs of
    /// [`crate::screw`]).
    pub dual_gimbal_lock: T,
    /// Gimbal lock is reported when the sine of the middle angle's distance to its singular
    /// value (`sin gamma_1` in the paper's notation) is at most `gimbal_lock`. A value above
    /// rounding (SciPy's `1e-7`, [`Tolerances::scipy`]) accepts the family that far from the
    /// input: the answer is then the lock with its true residual, within
    /// [`Tolerances::is_lock_exact`], never unreachable.
    pub gimbal_lock: T,
    /// A rotation whose reachability margin `|n1 x n2||n2 x n3| - |n1.R n3 - (n1.n2)(n2.n3)|`,
    /// divided by `min(1, sin^2 g1)` (`sin g1 = |n1 x R n3|`), lies in `[-boundary, boundary]`
    /// is a double root; below `-boundary` it is unreachable. The division makes the test one
    /// on `sin^2 t1`, the closing angle of the spherical triangle: next to a gimbal lock the
    /// margin itself is quadratic in the distance to the lock, and would call a regular
    /// rotation a double root there.
    pub boundary: T,
    /// The exactness bound, relative to the problem's scale: an answer is exact when its
    /// residual is at most `exact * scale` ([`Tolerances::is_exact`], [`rotation_scale`],
    /// [`motion_scale`]). Every solver judges every solution it returns with it, and returns
    /// a solution as exact only when it passes.
    pub exact: T,
}

/// The scale of a rotation problem about axes whose consecutive pairs have sines at least
/// `min_sine` (`|n_a x n_b|`): `1 / min_sine`, the amplification of rounding by nearly
/// parallel axes (angles themselves have scale 1).
pub fn rotation_scale<T: RealField + Copy>(min_sine: T) -> T {
    T::one() / min_sine
}

/// The scale of a rigid-motion problem: `(1 + length) / min_sine`, with `length` the sum of the
/// largest absolute coordinates of every length the problem involves (the target's translation,
/// the lines' points; for the 3C robot also the link lengths, base, tool and slide offsets).
/// A slide about nearly parallel lines is about `length / min_sine` long and rounded to its own
/// ulp, hence the division. The answer's own slides do not enter: an answer whose slides are
/// much longer than the problem's lengths (the far root next to a lock) is not called exact
/// because of them.
pub fn motion_scale<T: RealField + Copy>(length: T, min_sine: T) -> T {
    (T::one() + length) / min_sine
}

/// The factor of [`Tolerances::gimbal_lock`] a lock answer's residual may reach
/// ([`Tolerances::is_lock_exact`]): twice the measured largest, `1.98` (Euler angles).
pub const LOCK_SLACK: f64 = 4.0;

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
            rank: eps.sqrt(),
            dual_gimbal_lock: eps.sqrt(),
            gimbal_lock: sixteen * eps,
            boundary: sixteen * eps,
            exact: eps * nalgebra::convert(4096.0),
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

    /// Whether a residual is exact for a problem of the given scale: `residual <= exact * scale`.
    /// The one exactness predicate of the crate. A NaN residual is never exact.
    pub fn is_exact(&self, residual: T, scale: T) -> bool {
        residual <= self.exact * scale
    }

    /// Whether a gimbal-lock answer's residual is within the bound of a lock:
    /// `residual <= (exact + LOCK_SLACK gimbal_lock) * scale`, [`LOCK_SLACK`] = 4.
    ///
    /// A lock is decided on the middle angle's sine, `sin g1 <= gimbal_lock`; the input is then
    /// up to about `sin g1` (in the angles, times the scale's `1 / min |n_a x n_b|`) from the
    /// family, and its representative composes back within about twice that (the outer angle
    /// moved into the other; `DUAL_EULER_FAMILY_N=10000 cargo test --release -p dual-euler
    /// --test singular_families`: at most `1.98 gimbal_lock * scale` for Euler angles, `0.94`
    /// Davenport, `0.40` screws, `0.79` the 3C robot). A loosened `gimbal_lock` is a choice to accept the family within
    /// it: such an answer is the lock with its true residual ([`crate::GimbalLock::residual`]),
    /// never unreachable. With the default (`16 eps`) the bound adds `64 eps` to
    /// [`Tolerances::exact`]'s `4096 eps`.
    pub fn is_lock_exact(&self, residual: T, scale: T) -> bool {
        let slack: T = nalgebra::convert(LOCK_SLACK);
        residual <= (self.exact + slack * self.gimbal_lock) * scale
    }

    /// Every field's name, in declaration order: the one list the Python package and the
    /// docs take the fields from ([`Tolerances::fields`], [`Tolerances::field_mut`]).
    pub const FIELDS: [&'static str; 9] = [
        "orthonormality",
        "determinant",
        "unit_norm",
        "parallel",
        "rank",
        "dual_gimbal_lock",
        "gimbal_lock",
        "boundary",
        "exact",
    ];

    /// Every field's value, in the order of [`Tolerances::FIELDS`].
    pub fn fields(&self) -> [T; 9] {
        [
            self.orthonormality,
            self.determinant,
            self.unit_norm,
            self.parallel,
            self.rank,
            self.dual_gimbal_lock,
            self.gimbal_lock,
            self.boundary,
            self.exact,
        ]
    }

    /// The field named `name` ([`Tolerances::FIELDS`]), `None` for another name.
    pub fn field_mut(&mut self, name: &str) -> Option<&mut T> {
        Some(match name {
            "orthonormality" => &mut self.orthonormality,
            "determinant" => &mut self.determinant,
            "unit_norm" => &mut self.unit_norm,
            "parallel" => &mut self.parallel,
            "rank" => &mut self.rank,
            "dual_gimbal_lock" => &mut self.dual_gimbal_lock,
            "gimbal_lock" => &mut self.gimbal_lock,
            "boundary" => &mut self.boundary,
            "exact" => &mut self.exact,
            _ => return None,
        })
    }

    /// Checks that every tolerance is finite and non-negative.
    pub fn validate(&self) -> Result<Self> {
        for (what, value) in Self::FIELDS.into_iter().zip(self.fields()) {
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

#[cfg(test)]
mod tests {
    use super::*;

    /// `FIELDS`, `fields` and `field_mut` name and order the same fields: each field set
    /// through `field_mut` reads back in its own place only.
    #[test]
    fn field_list_is_one() {
        for (k, name) in Tolerances::<f64>::FIELDS.iter().enumerate() {
            let mut t = Tolerances::<f64>::default();
            let before = t.fields();
            *t.field_mut(name).unwrap() = 123.0;
            let after = t.fields();
            for j in 0..9 {
                assert_eq!(after[j] == 123.0, j == k, "{name}");
                if j != k {
                    assert_eq!(after[j], before[j]);
                }
            }
        }
        assert!(Tolerances::<f64>::default().field_mut("nope").is_none());
    }
}
