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
    /// [`matrix_lane`] and [`quaternion_lane`] are specialized on.
    pub(crate) fn lane_parameters(&self) -> (usize, usize, bool) {
        let [p, q, _] = self.product_axes();
        (p, q, !self.is_proper())
    }

    /// Regular angles of the product order as `[primary, alternate]` in the name's order,
    /// without branches (a select per angle; see [`matrix_lane`]).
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

/// Decomposes `m = R_i(a) R_j(b) R_k(c)` (`k = i` proper, else Tait-Bryan).
fn from_matrix<T: RealField + Copy>(
    m: &Matrix3<T>,
    i: usize,
    j: usize,
    tait_bryan: bool,
    lock_tol: T,
) -> Raw<T> {
    // Monomorphize the index arithmetic: the six (i, j) pairs.
    match (i, j) {
        (0, 1) => from_matrix_ij::<T, 0, 1>(m, tait_bryan, lock_tol),
        (0, 2) => from_matrix_ij::<T, 0, 2>(m, tait_bryan, lock_tol),
        (1, 0) => from_matrix_ij::<T, 1, 0>(m, tait_bryan, lock_tol),
        (1, 2) => from_matrix_ij::<T, 1, 2>(m, tait_bryan, lock_tol),
        (2, 0) => from_matrix_ij::<T, 2, 0>(m, tait_bryan, lock_tol),
        _ => from_matrix_ij::<T, 2, 1>(m, tait_bryan, lock_tol),
    }
}

#[inline(always)]
fn from_matrix_ij<T: RealField + Copy, const I: usize, const J: usize>(
    r: &Matrix3<T>,
    tait_bryan: bool,
    lock_tol: T,
) -> Raw<T> {
    let at = |row: usize, col: usize| r[(row, col)];
    let (angles, lock) = if tait_bryan {
        matrix_lane::<Scalar, T, I, J, true>(at, lock_tol)
    } else {
        matrix_lane::<Scalar, T, I, J, false>(at, lock_tol)
    };
    if !lock {
        return Raw { angles, lock: None };
    }
    let l = 3 - I - J;
    let e: T = parity(I, J);
    let m = |row, col| reduced::<T, I, J>(at, tait_bryan, row, col);
    let cb = m(I, I);
    let (comb, v) = if cb > T::zero() {
        let sum = Scalar::atan2(e * (m(l, J) - m(J, l)), m(J, J) + m(l, l));
        (Combination::Sum, sum)
    } else {
        let diff = Scalar::atan2(e * (m(l, J) + m(J, l)), m(J, J) - m(l, l));
        (Combination::Difference, diff)
    };
    // Undo the Tait-Bryan reduction (see `matrix_lane`): a lock's combination flips when e = +1.
    let comb = if tait_bryan && e > T::zero() {
        comb.flipped()
    } else {
        comb
    };
    Raw {
        angles: [v, angles[1], T::zero()],
        lock: Some((comb, v)),
    }
}

/// Entry `(row, col)` of the matrix whose proper `IJI` decomposition gives the Tait-Bryan `IJK`
/// one: with `R_J(pi/2) e_K = e e_I`, `R R_J(pi/2) = R_I(a) R_J(b + pi/2) R_I(-e c)`. Only
/// columns move (`l = K`: column `l` becomes `e` column `I`, column `I` becomes `-e` column
/// `l`), so this is exact.
#[inline(always)]
fn reduced<T: RealField + Copy, const I: usize, const J: usize>(
    at: impl Fn(usize, usize) -> T,
    tait_bryan: bool,
    row: usize,
    col: usize,
) -> T {
    let l = 3 - I - J;
    let e: T = parity(I, J);
    if !tait_bryan {
        at(row, col)
    } else if col == l {
        at(row, I) * e
    } else if col == I {
        at(row, l) * -e
    } else {
        at(row, col)
    }
}

/// The regular closed form of `M = R_I(a) R_J(b) R_K(c)` (`K = I` proper, else Tait-Bryan,
/// `TB`), entries read through `at(row, col)`: the angles in product order, and whether
/// `sin b <= lock_tol` (a gimbal lock, where the angles are not the answer).
///
/// Written without branches (every case is a select) so that the batch kernels run it on many
/// rotations at once; the scalar path runs the same code, so both give the same bits. The
/// kernels run its halves ([`matrix_args`], the three `atan2`, [`matrix_finish`]) as separate
/// loops, which keeps each loop's registers few.
#[inline(always)]
pub(crate) fn matrix_lane<
    A: Arctan,
    T: RealField + Copy,
    const I: usize,
    const J: usize,
    const TB: bool,
>(
    at: impl Fn(usize, usize) -> T,
    lock_tol: T,
) -> ([T; 3], bool) {
    let g = matrix_args::<T, I, J, TB>(at, lock_tol);
    let [(y0, x0), (y1, x1), (y2, x2)] = g.yx;
    let t = [A::atan2(y0, x0), A::atan2(y1, x1), A::atan2(y2, x2)];
    (
        matrix_finish::<T, I, J, TB>(t, g.direct, g.positive),
        g.lock,
    )
}

/// The first half of [`matrix_lane`]: the arguments `(y, x)` of its three `atan2` (of `b`, `a`
/// and `t`, from which `c` follows), the case of `c`, and the lock test.
pub(crate) struct MatrixArgs<T> {
    pub yx: [(T, T); 3],
    pub direct: bool,
    pub positive: bool,
    pub lock: bool,
}

#[inline(always)]
pub(crate) fn matrix_args<T: RealField + Copy, const I: usize, const J: usize, const TB: bool>(
    at: impl Fn(usize, usize) -> T,
    lock_tol: T,
) -> MatrixArgs<T> {
    let l = 3 - I - J;
    let e: T = parity(I, J);
    let m = |row, col| reduced::<T, I, J>(&at, TB, row, col);
    // Entries of a rotation are at most 1 in size: no overflow, and a sum of squares that
    // underflows is far inside the lock tolerance, so `sqrt` does what `hypot` would, cheaper.
    let (p, q) = (m(I, J), m(I, l));
    let sb = (p * p + q * q).sqrt();
    let cb = m(I, I);
    // Far from b = 0 and pi, c comes from row I; near them only a + c (cb > 0) or a - c is well
    // conditioned: then it is taken from the opposite 2x2 block.
    let half: T = nalgebra::convert(0.5);
    let direct = sb >= half;
    let positive = cb > T::zero();
    let (y, x) = if direct {
        (m(I, J), e * m(I, l))
    } else if positive {
        (e * (m(l, J) - m(J, l)), m(J, J) + m(l, l))
    } else {
        (e * (m(l, J) + m(J, l)), m(J, J) - m(l, l))
    };
    MatrixArgs {
        yx: [(sb, cb), (m(J, I), -e * m(l, I)), (y, x)],
        direct,
        positive,
        lock: sb <= lock_tol,
    }
}

/// [`Convention::regular_sets`] for a convention whose angles are stored in reverse product order
/// (`EXTRINSIC`) and whose axes are proper (`PROPER`).
#[inline(always)]
pub(crate) fn regular_sets<T: RealField + Copy, const EXTRINSIC: bool, const PROPER: bool>(
    angles: [T; 3],
) -> [[T; 3]; 2] {
    let [a, b, c] = if EXTRINSIC {
        [angles[2], angles[1], angles[0]]
    } else {
        angles
    };
    let pi = T::pi();
    let middle = if PROPER { -b } else { wrap_near(pi - b) };
    [[a, b, c], [wrap_near(a + pi), middle, wrap_near(c + pi)]]
}

/// The second half of [`matrix_lane`]: the angles from the three `atan2` `[b, a, t]`.
#[inline(always)]
pub(crate) fn matrix_finish<T: RealField + Copy, const I: usize, const J: usize, const TB: bool>(
    [b, a, t]: [T; 3],
    direct: bool,
    positive: bool,
) -> [T; 3] {
    let e: T = parity(I, J);
    let c = if direct {
        t
    } else if positive {
        wrap_near(t - a)
    } else {
        wrap_near(a - t)
    };
    if TB {
        // Undo the reduction: b = b' - pi/2, c = -e c'.
        [a, b - T::frac_pi_2(), -e * c]
    } else {
        [a, b, c]
    }
}

/// Decomposes the rotation of `q` as `R_i(a) R_j(b) R_k(c)` by Bernardes and Viollet (2022).
fn from_quaternion<T: RealField + Copy>(
    q: &Quaternion<T>,
    i: usize,
    j: usize,
    tait_bryan: bool,
    lock_tol: T,
) -> Raw<T> {
    // Monomorphize the index arithmetic, as for matrices.
    let wxyz = [q.w, q.i, q.j, q.k];
    match (i, j, tait_bryan) {
        (0, 1, false) => from_quaternion_ij::<T, 0, 1, false>(wxyz, lock_tol),
        (0, 2, false) => from_quaternion_ij::<T, 0, 2, false>(wxyz, lock_tol),
        (1, 0, false) => from_quaternion_ij::<T, 1, 0, false>(wxyz, lock_tol),
        (1, 2, false) => from_quaternion_ij::<T, 1, 2, false>(wxyz, lock_tol),
        (2, 0, false) => from_quaternion_ij::<T, 2, 0, false>(wxyz, lock_tol),
        (2, 1, false) => from_quaternion_ij::<T, 2, 1, false>(wxyz, lock_tol),
        (0, 1, true) => from_quaternion_ij::<T, 0, 1, true>(wxyz, lock_tol),
        (0, 2, true) => from_quaternion_ij::<T, 0, 2, true>(wxyz, lock_tol),
        (1, 0, true) => from_quaternion_ij::<T, 1, 0, true>(wxyz, lock_tol),
        (1, 2, true) => from_quaternion_ij::<T, 1, 2, true>(wxyz, lock_tol),
        (2, 0, true) => from_quaternion_ij::<T, 2, 0, true>(wxyz, lock_tol),
        _ => from_quaternion_ij::<T, 2, 1, true>(wxyz, lock_tol),
    }
}

#[inline(always)]
fn from_quaternion_ij<T: RealField + Copy, const I: usize, const J: usize, const TB: bool>(
    wxyz: [T; 4],
    lock_tol: T,
) -> Raw<T> {
    let (angles, lock) = quaternion_lane::<Scalar, T, I, J, TB>(wxyz, lock_tol);
    if !lock {
        return Raw { angles, lock: None };
    }
    let QuaternionParts {
        plus,
        minus,
        mid,
        sign,
    } = quaternion_parts::<Scalar, T, I, J, TB>(wxyz);
    let two: T = nalgebra::convert(2.0);
    let lock = if mid < T::frac_pi_2() {
        (Combination::Sum, wrap(two * plus))
    } else {
        (Combination::Difference, wrap(two * minus))
    };
    // a was scaled by `sign` (Tait-Bryan): a +- c = v becomes a -+ c = -v when sign = -1.
    let lock = if TB && sign < T::zero() {
        (lock.0.flipped(), -lock.1)
    } else {
        lock
    };
    Raw {
        angles,
        lock: Some(lock),
    }
}

/// The half-angle sums of Bernardes and Viollet, before the Tait-Bryan shift.
struct QuaternionParts<T> {
    plus: T,
    minus: T,
    /// The middle angle of the proper sequence.
    mid: T,
    /// The parity of the extrinsic axes (`+-1`).
    sign: T,
}

#[inline(always)]
fn quaternion_terms<T: RealField + Copy, const I: usize, const J: usize, const TB: bool>(
    [w, x, y, z]: [T; 4],
) -> ((T, T, T, T), T) {
    let (i, j, tait_bryan) = (I, J, TB);
    // Bernardes-Viollet is stated for the extrinsic sequence (first rotation rightmost):
    // R = R_i(a) R_j(b) R_k(c) is extrinsic k, j, i with angles (c, b, a).
    let (ei, ej) = if tait_bryan { (3 - i - j, j) } else { (i, j) };
    let ek = if tait_bryan { i } else { 3 - ei - ej };
    let v = [x, y, z];
    let sign: T = parity(ei, ej);
    let terms = if tait_bryan {
        (
            w - v[ej],
            v[ei] + v[ek] * sign,
            v[ej] + w,
            v[ek] * sign - v[ei],
        )
    } else {
        (w, v[ei], v[ej], v[ek] * sign)
    };
    (terms, sign)
}

#[inline(always)]
fn quaternion_parts<
    A: Arctan,
    T: RealField + Copy,
    const I: usize,
    const J: usize,
    const TB: bool,
>(
    wxyz: [T; 4],
) -> QuaternionParts<T> {
    let ([(y0, x0), (y1, x1), (y2, x2)], _) = quaternion_args::<T, I, J, TB>(wxyz);
    let (_, sign) = quaternion_terms::<T, I, J, TB>(wxyz);
    let two: T = nalgebra::convert(2.0);
    QuaternionParts {
        plus: A::atan2(y0, x0),
        minus: A::atan2(y1, x1),
        mid: two * A::atan2(y2, x2),
        sign,
    }
}

/// The first half of [`quaternion_lane`]: the arguments `(y, x)` of its three `atan2` (the
/// half-angle sums `plus`, `minus` and half the middle angle) and the middle angle's sine.
#[inline(always)]
pub(crate) fn quaternion_args<
    T: RealField + Copy,
    const I: usize,
    const J: usize,
    const TB: bool,
>(
    wxyz: [T; 4],
) -> ([(T, T); 3], T) {
    let ((a, b, c, d), _) = quaternion_terms::<T, I, J, TB>(wxyz);
    // |a|, |b|, |c|, |d| <= 2: as for matrices, `sqrt` of the sum of squares is safe here.
    let h_cd = (c * c + d * d).sqrt();
    let h_ab = (a * a + b * b).sqrt();
    let two: T = nalgebra::convert(2.0);
    // sin(mid) = 2 sin(mid/2) cos(mid/2).
    let sin_mid = two * h_cd * h_ab / (h_cd * h_cd + h_ab * h_ab);
    ([(b, a), (d, c), (h_cd, h_ab)], sin_mid)
}

/// Whether a middle angle's sine is a lock: written `!(>)` so that NaN counts as one (the
/// scalar path's test before the lanes).
#[inline(always)]
#[allow(clippy::neg_cmp_op_on_partial_ord)]
pub(crate) fn quaternion_lock<T: RealField + Copy>(sin_mid: T, lock_tol: T) -> bool {
    !(sin_mid > lock_tol)
}

/// The second half of [`quaternion_lane`]: the angles in product order from the three `atan2`.
#[inline(always)]
pub(crate) fn quaternion_finish<
    T: RealField + Copy,
    const I: usize,
    const J: usize,
    const TB: bool,
>(
    [plus, minus, half_mid]: [T; 3],
) -> [T; 3] {
    let two: T = nalgebra::convert(2.0);
    let mut mid = two * half_mid;
    // Product order: a = theta_3 = plus + minus, c = theta_1 = plus - minus.
    let (mut a, c) = (plus + minus, plus - minus);
    if TB {
        // The parity of the extrinsic axes of the reduction (see `quaternion_terms`).
        let (ei, ej) = (3 - I - J, J);
        let sign: T = parity(ei, ej);
        a *= sign;
        mid -= T::frac_pi_2();
    }
    [wrap_near(a), mid, wrap_near(c)]
}

/// The regular case of [`from_quaternion`] for one quaternion `[w, x, y, z]`, without branches
/// (see [`matrix_lane`]): the angles in product order and whether the middle angle's sine is at
/// most `lock_tol` (a lock, where the angles are not the answer). The kernels run its halves
/// ([`quaternion_args`], the `atan2`, [`quaternion_finish`]) as separate loops.
#[inline(always)]
pub(crate) fn quaternion_lane<
    A: Arctan,
    T: RealField + Copy,
    const I: usize,
    const J: usize,
    const TB: bool,
>(
    wxyz: [T; 4],
    lock_tol: T,
) -> ([T; 3], bool) {
    let ([(y0, x0), (y1, x1), (y2, x2)], sin_mid) = quaternion_args::<T, I, J, TB>(wxyz);
    let t = [A::atan2(y0, x0), A::atan2(y1, x1), A::atan2(y2, x2)];
    (
        quaternion_finish::<T, I, J, TB>(t),
        quaternion_lock(sin_mid, lock_tol),
    )
}
