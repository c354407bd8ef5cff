//! Standard Euler angles: all 12 axis sequences, intrinsic and extrinsic (24 conventions).
//!
//! # Conventions
//! A convention is named as SciPy names it: three letters from `X`, `Y`, `Z`, no letter twice in a
//! row; upper case is intrinsic, lower case extrinsic.
//!
//! - intrinsic `"IJK"` with angles `[a, b, c]`: `R = R_I(a) R_J(b) R_K(c)` (rotations about the
//!   moving axes, first `a` about `I`);
//! - extrinsic `"ijk"` with angles `[a, b, c]`: `R = R_k(c) R_j(b) R_i(a)` (rotations about the
//!   fixed axes, first `a` about `i`).
//!
//! Proper Euler sequences repeat the first axis (`ZXZ`), Tait-Bryan sequences use three distinct
//! axes (`XYZ`). The primary set uses SciPy's ranges: first and third angle in `[-pi, pi]`, middle
//! angle in `[0, pi]` (proper) or `[-pi/2, pi/2]` (Tait-Bryan). The alternate set is
//! `[a + pi, -b, c + pi]` (proper) or `[a + pi, pi - b, c + pi]` (Tait-Bryan), wrapped to
//! `[-pi, pi]`.
//!
//! # Gimbal lock
//! When the middle angle is at a singular value (`0` or `pi` for proper sequences, `+-pi/2` for
//! Tait-Bryan) only `a + c` or `a - c` is determined. The result is then
//! [`EulerAngles::GimbalLock`], naming the combination and its value, with SciPy's representative
//! (third angle zero). The test is `sin(distance of the middle angle to the singular value) <=
//! Tolerances::gimbal_lock` (default `16 eps`; [`Tolerances::scipy`] gives SciPy's `1e-7`).
//! A looser threshold ([`Tolerances::scipy`]'s `1e-7`) calls rotations up to that far from the
//! lock a lock: the representative then composes back only to about twice the distance, which
//! the answer reports ([`GimbalLock::residual`], measured in `tests/singular_families.rs`).
//!
//! # Accuracy
//! From a matrix, the middle angle is `atan2` of a hypotenuse and a diagonal entry (never `acos`
//! or `asin`), the outer angles are `atan2` of off-diagonal pairs, and when `|sin b| < 1/2` the third
//! angle is taken from the combination `a +- c` given by the opposite 2x2 block, so that results
//! compose back to a few ulps also next to gimbal lock. From a quaternion the method is that of
//! Bernardes and Viollet (2022, "Quaternion to Euler angles conversion: A direct, general and
//! computationally efficient method", PLoS ONE 17(11)), which SciPy uses.
//!
//! # Example
//! ```
//! use dual_euler::euler::Convention;
//! use nalgebra::{Rotation3, Vector3};
//! let zxz: Convention = "ZXZ".parse()?;
//! let r = Rotation3::from_axis_angle(&Vector3::z_axis(), 0.1f64)
//!     * Rotation3::from_axis_angle(&Vector3::x_axis(), 0.2)
//!     * Rotation3::from_axis_angle(&Vector3::z_axis(), 0.3);
//! let [a, b, c] = zxz.decompose(&r).primary();
//! assert!((a - 0.1).abs() < 1e-15 && (b - 0.2).abs() < 1e-15 && (c - 0.3).abs() < 1e-15);
//! # Ok::<(), dual_euler::Error>(())
//! ```

pub(crate) use crate::angle::wrap;
use crate::angle::wrap_near;
use crate::angle::{Arctan, Scalar};
use crate::error::{ConventionName, Error, Result};
use crate::outcome::Kind;
pub use crate::outcome::{Combination, Frame, GimbalLock};
use crate::rotation::{check_rotation_named, check_unit_quaternion};
use crate::tolerance::Tolerances;
use nalgebra::{Matrix3, Quaternion, RealField, Rotation3, Unit, UnitQuaternion, Vector3};

mod matrix;
mod quaternion;
use matrix::from_matrix;
pub(crate) use matrix::{matrix_args, matrix_finish, regular_sets};
use quaternion::from_quaternion;
pub(crate) use quaternion::{quaternion_args, quaternion_finish, quaternion_lock};

/// A coordinate axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Axis {
    /// The x axis.
    X,
    /// The y axis.
    Y,
    /// The z axis.
    Z,
}

impl Axis {
    /// `0`, `1` or `2`.
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The unit vector along this axis.
    pub fn unit<T: RealField + Copy>(self) -> Unit<Vector3<T>> {
        match self {
            Axis::X => Vector3::x_axis(),
            Axis::Y => Vector3::y_axis(),
            Axis::Z => Vector3::z_axis(),
        }
    }

    const fn from_index(i: usize) -> Self {
        match i {
            0 => Axis::X,
            1 => Axis::Y,
            _ => Axis::Z,
        }
    }
}

/// Euler angles of a rotation in one convention.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum EulerAngles<T> {
    /// Two distinct sets, both exact.
    Regular {
        /// The set in SciPy's ranges.
        primary: [T; 3],
        /// The other set.
        alternate: [T; 3],
    },
    /// The middle angle is singular; see [`GimbalLock`].
    GimbalLock(GimbalLock<T>),
}

impl<T: RealField + Copy> EulerAngles<T> {
    /// The set in SciPy's ranges (at gimbal lock, the representative with third angle zero).
    pub fn primary(&self) -> [T; 3] {
        match self {
            EulerAngles::Regular { primary, .. } => *primary,
            EulerAngles::GimbalLock(lock) => lock.representative,
        }
    }

    /// The second set, if the solution is regular.
    pub fn alternate(&self) -> Option<[T; 3]> {
        match self {
            EulerAngles::Regular { alternate, .. } => Some(*alternate),
            EulerAngles::GimbalLock(_) => None,
        }
    }

    /// The residual an answer reports: a lock's ([`GimbalLock::residual`]); `None` for a
    /// regular answer (exact to rounding).
    pub fn residual(&self) -> Option<T> {
        match self {
            EulerAngles::Regular { .. } => None,
            EulerAngles::GimbalLock(lock) => Some(lock.residual),
        }
    }

    /// Whether the rotation is at gimbal lock.
    pub fn is_gimbal_lock(&self) -> bool {
        matches!(self, EulerAngles::GimbalLock(_))
    }

    /// The kind of the answer: [`Kind::Regular`] or [`Kind::GimbalLock`] (every rotation has
    /// standard Euler angles).
    pub fn kind(&self) -> Kind {
        match self {
            EulerAngles::Regular { .. } => Kind::Regular,
            EulerAngles::GimbalLock(_) => Kind::GimbalLock,
        }
    }
}

impl<T: RealField + Copy> crate::outcome::Outcome for EulerAngles<T> {
    type Scalar = T;
    type Set = [T; 3];
    fn kind(&self) -> Kind {
        EulerAngles::kind(self)
    }
    fn slots(&self) -> [[T; 3]; 2] {
        match self {
            EulerAngles::Regular { primary, alternate } => [*primary, *alternate],
            EulerAngles::GimbalLock(l) => [l.representative; 2],
        }
    }
    fn exact_count(&self) -> usize {
        match self {
            EulerAngles::Regular { .. } => 2,
            EulerAngles::GimbalLock(_) => 1,
        }
    }
    fn residual(&self) -> Option<T> {
        EulerAngles::residual(self)
    }
    fn lock(&self) -> Option<(Combination, T)> {
        match self {
            EulerAngles::Regular { .. } => None,
            EulerAngles::GimbalLock(l) => Some((l.combination, l.value)),
        }
    }
}

/// One of the 24 Euler-angle conventions.
///
/// Each convention composes elementary rotations as its name says; for instance intrinsic `XYZ`
/// is `R_x(a) R_y(b) R_z(c)` and extrinsic `xyz` is `R_z(c) R_y(b) R_x(a)`:
/// ```
/// use dual_euler::euler::Convention;
/// use nalgebra::{Rotation3, Vector3};
/// let (a, b, c) = (0.3, -0.4, 1.2);
/// let rx = Rotation3::from_axis_angle(&Vector3::x_axis(), a);
/// let ry = Rotation3::from_axis_angle(&Vector3::y_axis(), b);
/// let rz = Rotation3::from_axis_angle(&Vector3::z_axis(), c);
/// let intrinsic = Convention::parse("XYZ")?.compose([a, b, c]);
/// let extrinsic = Convention::parse("xyz")?.compose([a, b, c]);
/// assert!((intrinsic.matrix() - (rx * ry * rz).matrix()).abs().max() < 1e-15);
/// assert!((extrinsic.matrix() - (rz * ry * rx).matrix()).abs().max() < 1e-15);
/// # Ok::<(), dual_euler::Error>(())
/// ```
/// Every one of the 24 is pinned the same way in the doctest of [`Convention::all`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Convention {
    axes: [Axis; 3],
    frame: Frame,
}

const NAMES: [&str; 24] = [
    "XYX", "XYZ", "XZX", "XZY", "YXY", "YXZ", "YZX", "YZY", "ZXY", "ZXZ", "ZYX", "ZYZ", "xyx",
    "xyz", "xzx", "xzy", "yxy", "yxz", "yzx", "yzy", "zxy", "zxz", "zyx", "zyz",
];

impl Convention {
    /// A convention from its three axes, or `None` when an axis repeats twice in a row.
    pub const fn new(axes: [Axis; 3], frame: Frame) -> Option<Self> {
        if axes[0] as usize == axes[1] as usize || axes[1] as usize == axes[2] as usize {
            None
        } else {
            Some(Self { axes, frame })
        }
    }

    /// Parses a SciPy-style name: `"ZXZ"` (intrinsic) or `"zxz"` (extrinsic).
    pub fn parse(name: &str) -> Result<Self> {
        let err = || Error::UnknownConvention {
            name: ConventionName::new(name),
        };
        let b = name.as_bytes();
        if b.len() != 3 {
            return Err(err());
        }
        let upper = b.iter().all(|c| matches!(c, b'X' | b'Y' | b'Z'));
        let lower = b.iter().all(|c| matches!(c, b'x' | b'y' | b'z'));
        if !(upper || lower) {
            return Err(err());
        }
        let ax = |c: u8| Axis::from_index((c.to_ascii_lowercase() - b'x') as usize);
        let frame = if upper {
            Frame::Intrinsic
        } else {
            Frame::Extrinsic
        };
        Self::new([ax(b[0]), ax(b[1]), ax(b[2])], frame).ok_or_else(err)
    }

    /// All 24 conventions, intrinsic first, each in alphabetical order.
    ///
    /// Each one composes its elementary rotations as its name says:
    /// ```
    /// use dual_euler::euler::{Convention, Frame};
    /// use nalgebra::Rotation3;
    /// let angles = [0.7, -1.1, 2.9];
    /// for conv in Convention::all() {
    ///     let [i, j, k] = conv.axes();
    ///     let r = |axis: dual_euler::euler::Axis, t: f64| Rotation3::from_axis_angle(&axis.unit(), t);
    ///     let expected = match conv.frame() {
    ///         Frame::Intrinsic => r(i, angles[0]) * r(j, angles[1]) * r(k, angles[2]),
    ///         Frame::Extrinsic => r(k, angles[2]) * r(j, angles[1]) * r(i, angles[0]),
    ///     };
    ///     assert!((conv.compose(angles).matrix() - expected.matrix()).abs().max() < 1e-15);
    ///     // and the decomposition gives back a set that composes to the same rotation
    ///     let back = conv.compose(conv.decompose(&expected).primary());
    ///     assert!((back.matrix() - expected.matrix()).abs().max() < 1e-15, "{conv}");
    /// }
    /// ```
    pub fn all() -> [Self; 24] {
        let mut out = [Self {
            axes: [Axis::X, Axis::Y, Axis::X],
            frame: Frame::Intrinsic,
        }; 24];
        for (slot, name) in out.iter_mut().zip(NAMES) {
            if let Ok(c) = Self::parse(name) {
                *slot = c;
            }
        }
        out
    }

    /// The three axes in the order of the name.
    pub const fn axes(&self) -> [Axis; 3] {
        self.axes
    }

    /// Intrinsic or extrinsic.
    pub const fn frame(&self) -> Frame {
        self.frame
    }

    /// Whether the first and third axes coincide (`ZXZ`), as opposed to Tait-Bryan (`XYZ`).
    pub const fn is_proper(&self) -> bool {
        self.axes[0] as usize == self.axes[2] as usize
    }

    /// The SciPy-style name.
    pub fn name(&self) -> &'static str {
        let [i, j, k] = self.axes.map(Axis::index);
        let mut idx = 0;
        for (n, name) in NAMES.iter().enumerate() {
            let b = name.as_bytes();
            let ax = |c: u8| (c.to_ascii_lowercase() - b'x') as usize;
            let frame_ok = b[0].is_ascii_uppercase() == (self.frame == Frame::Intrinsic);
            if frame_ok && ax(b[0]) == i && ax(b[1]) == j && ax(b[2]) == k {
                idx = n;
            }
        }
        NAMES[idx]
    }

    /// The axes in the order the rotations multiply, left to right: `(I, J, K)` for intrinsic
    /// `IJK`, `(k, j, i)` for extrinsic `ijk`.
    fn product_axes(&self) -> [usize; 3] {
        let [i, j, k] = self.axes.map(Axis::index);
        match self.frame {
            Frame::Intrinsic => [i, j, k],
            Frame::Extrinsic => [k, j, i],
        }
    }

    /// The rotation with these Euler angles (see the type's docs for the product).
    pub fn compose<T: RealField + Copy>(&self, angles: [T; 3]) -> Rotation3<T> {
        let [i, j, k] = self.axes;
        let r = |axis: Axis, t: T| Rotation3::from_axis_angle(&axis.unit(), t);
        match self.frame {
            Frame::Intrinsic => r(i, angles[0]) * r(j, angles[1]) * r(k, angles[2]),
            Frame::Extrinsic => r(k, angles[2]) * r(j, angles[1]) * r(i, angles[0]),
        }
    }

    /// The unit quaternion with these Euler angles.
    pub fn compose_quaternion<T: RealField + Copy>(&self, angles: [T; 3]) -> UnitQuaternion<T> {
        let [i, j, k] = self.axes;
        let q = |axis: Axis, t: T| UnitQuaternion::from_axis_angle(&axis.unit(), t);
        match self.frame {
            Frame::Intrinsic => q(i, angles[0]) * q(j, angles[1]) * q(k, angles[2]),
            Frame::Extrinsic => q(k, angles[2]) * q(j, angles[1]) * q(i, angles[0]),
        }
    }

    /// Euler angles of a rotation, with the default [`Tolerances`].
    pub fn decompose<T: RealField + Copy>(&self, r: &Rotation3<T>) -> EulerAngles<T> {
        self.decompose_with(r, &Tolerances::default())
    }

    /// Euler angles of a rotation, with explicit tolerances (only `gimbal_lock` is used).
    pub fn decompose_with<T: RealField + Copy>(
        &self,
        r: &Rotation3<T>,
        tol: &Tolerances<T>,
    ) -> EulerAngles<T> {
        let [p, q, _] = self.product_axes();
        let raw = from_matrix(r.matrix(), p, q, !self.is_proper(), tol.gimbal_lock);
        self.finish(raw, || *r.matrix())
    }

    /// Euler angles of a matrix, checked to be a rotation first (see
    /// [`crate::rotation::check_rotation`]).
    pub fn decompose_matrix<T: RealField + Copy>(
        &self,
        m: &Matrix3<T>,
        tol: &Tolerances<T>,
    ) -> Result<EulerAngles<T>> {
        let tol = &tol.validate()?;
        let r = check_rotation_named(m, "rotation matrix", tol)?;
        Ok(self.decompose_with(&r, tol))
    }

    /// Euler angles of a unit quaternion, with the default [`Tolerances`].
    pub fn decompose_quaternion<T: RealField + Copy>(
        &self,
        q: &UnitQuaternion<T>,
    ) -> EulerAngles<T> {
        self.decompose_quaternion_with(q, &Tolerances::default())
    }

    /// Euler angles of a unit quaternion (Bernardes and Viollet 2022, as in SciPy).
    pub fn decompose_quaternion_with<T: RealField + Copy>(
        &self,
        q: &UnitQuaternion<T>,
        tol: &Tolerances<T>,
    ) -> EulerAngles<T> {
        let [p, m, _] = self.product_axes();
        let raw = from_quaternion(q.quaternion(), p, m, !self.is_proper(), tol.gimbal_lock);
        self.finish(raw, || *q.to_rotation_matrix().matrix())
    }

    /// Euler angles of a quaternion `[w, x, y, z]`, checked to be of unit norm first.
    pub fn decompose_quaternion_checked<T: RealField + Copy>(
        &self,
        q: &Quaternion<T>,
        tol: &Tolerances<T>,
    ) -> Result<EulerAngles<T>> {
        let q = check_unit_quaternion(q, tol)?;
        Ok(self.decompose_quaternion_with(&q, tol))
    }

    /// The product axes `(i, j)` and whether the sequence is Tait-Bryan: what the closed forms
    /// [`matrix::matrix_lane`] and [`quaternion::quaternion_lane`] are specialized on.
    pub(crate) fn lane_parameters(&self) -> (usize, usize, bool) {
        let [p, q, _] = self.product_axes();
        (p, q, !self.is_proper())
    }

    /// Regular angles of the product order as `[primary, alternate]` in the name's order,
    /// without branches (a select per angle; see [`matrix::matrix_lane`]).
    #[inline(always)]
    pub(crate) fn regular_sets<T: RealField + Copy>(&self, angles: [T; 3]) -> [[T; 3]; 2] {
        match (self.frame == Frame::Extrinsic, self.is_proper()) {
            (false, false) => regular_sets::<T, false, false>(angles),
            (false, true) => regular_sets::<T, false, true>(angles),
            (true, false) => regular_sets::<T, true, false>(angles),
            (true, true) => regular_sets::<T, true, true>(angles),
        }
    }

    /// Whether the angles are stored in reverse product order, and whether the axes are proper
    /// (the first repeated): the two parameters of [`regular_sets`], for a vector loop to take
    /// them as constants.
    #[inline(always)]
    pub(crate) fn set_parameters(&self) -> (bool, bool) {
        (self.frame == Frame::Extrinsic, self.is_proper())
    }

    /// Turns angles of the product order into angles of the name's order, adds the alternate set;
    /// a lock's residual is measured against the input's matrix (`input`, formed only then).
    fn finish<T: RealField + Copy>(
        &self,
        raw: Raw<T>,
        input: impl FnOnce() -> Matrix3<T>,
    ) -> EulerAngles<T> {
        let extrinsic = self.frame == Frame::Extrinsic;
        match raw.lock {
            None => {
                let [primary, alternate] = self.regular_sets(raw.angles);
                EulerAngles::Regular { primary, alternate }
            }
            Some((combination, value)) => {
                // Reversing the order turns a - c = v into c - a = v, i.e. a - c = -v.
                let value = match (extrinsic, combination) {
                    (true, Combination::Difference) => -value,
                    _ => value,
                };
                let value = wrap(value);
                let representative = [value, raw.angles[1], T::zero()];
                // Rounding at the default threshold; with a looser one (SciPy's), about the
                // distance to the lock: the answer says which.
                let residual =
                    crate::rotation::residual(self.compose(representative).matrix(), &input());
                EulerAngles::GimbalLock(GimbalLock {
                    representative,
                    combination,
                    value,
                    residual,
                })
            }
        }
    }
}

impl core::str::FromStr for Convention {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        Self::parse(s)
    }
}

impl core::fmt::Display for Convention {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(feature = "serde")]
impl serde::Serialize for Convention {
    fn serialize<S: serde::Serializer>(&self, s: S) -> core::result::Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

#[cfg(feature = "serde")]
impl<'de> serde::Deserialize<'de> for Convention {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> core::result::Result<Self, D::Error> {
        struct Visitor;
        impl serde::de::Visitor<'_> for Visitor {
            type Value = Convention;
            fn expecting(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                f.write_str("a convention name such as \"ZXZ\" or \"xyz\"")
            }
            fn visit_str<E: serde::de::Error>(
                self,
                v: &str,
            ) -> core::result::Result<Convention, E> {
                Convention::parse(v).map_err(E::custom)
            }
        }
        d.deserialize_str(Visitor)
    }
}

/// Angles in product order (`R = R_p(a0) R_q(a1) R_r(a2)`) and, at a lock, the combination of
/// `a0 +- a2` and its value (then only the middle angle of `angles` is used).
struct Raw<T> {
    angles: [T; 3],
    lock: Option<(Combination, T)>,
}

/// `+1` when `(i, j, (i+j) third)` is a cyclic permutation of `(0, 1, 2)`.
fn parity<T: RealField>(i: usize, j: usize) -> T {
    if j == (i + 1) % 3 {
        T::one()
    } else {
        -T::one()
    }
}
