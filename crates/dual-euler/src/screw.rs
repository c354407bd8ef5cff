//! Lines, screws and the dual ZXZ Euler angles of a rigid motion (paper, Section 3).
//!
//! A screw about a line `L` is the rotation by `angle` about `L` together with the translation by
//! `slide` along it (the two commute). About the z and x axes:
//! `Z(theta, s) = R_z(theta) T_z(s)`, `X(gamma, a) = R_x(gamma) T_x(a)`.
//!
//! # Dual ZXZ Euler angles
//! [`dual_zxz`] solves `T = Z(b, sb) X(g, sg) Z(d, sd)` for a rigid motion `T = (R, t)`. The
//! angles are the ZXZ Euler angles of `R` (both sets, see [`crate::euler`]); the translation is
//! `t = sb z + sg u + sd R z` with `u = R_z(b) x = (z x R z) / sin g`, the common normal of the z
//! axis and its image `R z`, so `sg = u . t`, and projecting `t - sg u` on `z + R z` and `z - R z`
//! gives `(sb + sd)(1 + cos g)` and `(sb - sd)(1 - cos g)`. Next to parallel axes one of the two
//! combinations is ill-conditioned (error about `eps |t| / sin g`), but the motion depends on it
//! only through `sin g`, so the result still composes back to rounding.
//! When the z axis and its image are parallel the common normal is not unique: the result is then
//! [`DualZxz::GimbalLock`], which names the determined combinations (`b +- d` and `sb +- sd`) and
//! gives a representative that composes back. "Parallel" here means `sin g <=
//! max(gimbal_lock, dual_gimbal_lock)` of the [`Tolerances`] (`sqrt(eps)` by default), not only an exact
//! lock. Just above it the exact slides are about `|t| / sin g` long, and composing them back
//! costs `eps |t| / sin g` in the translation. The parallel representative costs about
//! `sin g |t|` instead. The two are equal at `sin g = sqrt(eps)`, so the worst composition
//! residual of a rigid motion is about `sqrt(eps) |t|`, next to parallel axes only.

use crate::angle::wrap;
use crate::error::{Error, Result};
use crate::euler::{Axis, Combination, Convention, EulerAngles, Frame};
use crate::outcome::Kind;
use crate::rotation::{check_finite, check_rotation_named, unit_axis};
use crate::to_f64;
use crate::tolerance::Tolerances;
use nalgebra::{
    Isometry3, Matrix3, Matrix4, RealField, Rotation3, Translation3, Unit, UnitQuaternion, Vector3,
};

/// A line in space: a unit direction and the point of the line nearest the origin.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Line<T: RealField + Copy> {
    direction: Unit<Vector3<T>>,
    point: Vector3<T>,
}

impl<T: RealField + Copy> Line<T> {
    /// The line through `point` along `direction` (any non-zero length). Fails on non-finite
    /// entries, a zero direction and a point farther than [`MAX_LENGTH`] in some coordinate.
    pub fn new(direction: Vector3<T>, point: Vector3<T>) -> Result<Self> {
        let direction = unit_axis(&direction, 0)?;
        check_finite(point.as_slice(), "line point")?;
        check_length(&point, "line point")?;
        let d = direction.into_inner();
        Ok(Self {
            direction,
            point: point - d * d.dot(&point),
        })
    }

    /// The z axis.
    pub fn z_axis() -> Self {
        Self {
            direction: Vector3::z_axis(),
            point: Vector3::zeros(),
        }
    }

    /// The unit direction.
    pub fn direction(&self) -> Unit<Vector3<T>> {
        self.direction
    }

    /// The point of the line nearest the origin.
    pub fn point(&self) -> Vector3<T> {
        self.point
    }

    /// Plucker coordinates `(d, m)`: the unit direction and the moment `m = p x d`.
    pub fn plucker(&self) -> (Vector3<T>, Vector3<T>) {
        let d = self.direction.into_inner();
        (d, self.point.cross(&d))
    }

    /// The screw motion about this line: rotation by `s.angle`, translation by `s.slide`.
    pub fn motion(&self, s: Screw<T>) -> Isometry3<T> {
        let d = self.direction.into_inner();
        let rot = UnitQuaternion::from_axis_angle(&self.direction, s.angle);
        // Rotation about the line through `point`: x -> R (x - p) + p, then slide along d.
        let t = self.point - rot * self.point + d * s.slide;
        Isometry3::from_parts(Translation3::from(t), rot)
    }
}

/// The largest length (entry of a translation or a line's point) the screw solvers accept:
/// beyond it the slides, about a length over the sine of an angle between axes, could overflow.
pub const MAX_LENGTH: f64 = 1e100;

fn check_length<T: RealField + Copy>(v: &Vector3<T>, what: &'static str) -> Result<()> {
    let size = to_f64(v.amax());
    if size > MAX_LENGTH {
        return Err(Error::LengthOutOfRange {
            what,
            value: size,
            max: MAX_LENGTH,
        });
    }
    Ok(())
}

/// Checks a rigid motion given as an isometry, as [`check_rigid`] checks a matrix: finite,
/// a unit quaternion within `tol.unit_norm`, and a translation within [`MAX_LENGTH`]. `what`
/// names the argument in the error.
pub fn check_motion<T: RealField + Copy>(
    t: &Isometry3<T>,
    what: &'static str,
    tol: &Tolerances<T>,
) -> Result<Isometry3<T>> {
    crate::rotation::check_unit_quaternion_named(t.rotation.quaternion(), what, tol)?;
    check_finite(t.translation.vector.as_slice(), what)?;
    check_length(&t.translation.vector, what)?;
    Ok(*t)
}

/// A screw displacement (dual angle `angle + eps slide`): rotation angle and slide along a line.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Screw<T> {
    /// Rotation angle (radians).
    pub angle: T,
    /// Translation along the line.
    pub slide: T,
}

impl<T> Screw<T> {
    /// A screw from its angle and slide.
    pub const fn new(angle: T, slide: T) -> Self {
        Self { angle, slide }
    }
}

/// Checks a 4x4 homogeneous matrix: finite, last row `0 0 0 1` (within `tol.orthonormality`),
/// a rotation block (see [`crate::rotation::check_rotation`]) and a translation within
/// [`MAX_LENGTH`]. Fails on invalid tolerances ([`Tolerances::validate`]).
pub fn check_rigid<T: RealField + Copy>(
    m: &Matrix4<T>,
    tol: &Tolerances<T>,
) -> Result<Isometry3<T>> {
    let what = "transform";
    let tol = &tol.validate()?;
    check_finite(m.transpose().as_slice(), what)?;
    let expected = [T::zero(), T::zero(), T::zero(), T::one()];
    let deviation = (0..4).fold(T::zero(), |acc, j| acc.max((m[(3, j)] - expected[j]).abs()));
    if deviation > tol.orthonormality {
        return Err(Error::NotHomogeneous {
            what,
            deviation: to_f64(deviation),
        });
    }
    let r = check_rotation_named(
        &m.fixed_view::<3, 3>(0, 0).into_owned(),
        "rotation part of transform",
        tol,
    )?;
    let t = Vector3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)]);
    check_length(&t, "translation of transform")?;
    Ok(Isometry3::from_parts(
        Translation3::from(t),
        UnitQuaternion::from_rotation_matrix(&r),
    ))
}

/// `Z(b, sb) X(g, sg) Z(d, sd)`.
pub fn compose_dual_zxz<T: RealField + Copy>(s: [Screw<T>; 3]) -> Isometry3<T> {
    let z = |sc: Screw<T>| {
        Isometry3::from_parts(
            Translation3::new(T::zero(), T::zero(), sc.slide),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), sc.angle),
        )
    };
    let x = Isometry3::from_parts(
        Translation3::new(s[1].slide, T::zero(), T::zero()),
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), s[1].angle),
    );
    z(s[0]) * x * z(s[2])
}

/// The family of dual ZXZ angles at gimbal lock: the z axis and its image are parallel.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DualZxzLock<T> {
    /// A member that composes back: `d = 0`, `sd = 0`.
    pub representative: [Screw<T>; 3],
    /// `Sum` when `R z = z` (`b + d` and `sb + sd` determined), `Difference` when `R z = -z`.
    pub combination: Combination,
    /// The value of `b +- d`.
    pub angle_value: T,
    /// The value of `sb +- sd`.
    pub slide_value: T,
    /// `true` when the two axes coincide (the lines are the same): then the common normal, and
    /// so `b` itself, is free too (`sg = 0`); otherwise `b` is fixed by the direction from the
    /// z axis to its image (up to `b + pi` with `sg -> -sg`, `g -> -g`).
    pub coaxial: bool,
}

/// Dual ZXZ Euler angles of a rigid motion.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum DualZxz<T> {
    /// Two sets `[Z(b, sb), X(g, sg), Z(d, sd)]`: the first with `g` in `[0, pi]`.
    Regular {
        /// The two sets.
        sets: [[Screw<T>; 3]; 2],
    },
    /// The z axis and its image are parallel: a gimbal lock; see [`DualZxzLock`].
    GimbalLock(DualZxzLock<T>),
}

impl<T> DualZxz<T> {
    /// The kind of the answer: [`Kind::Regular`] or [`Kind::GimbalLock`] (every rigid motion
    /// has dual ZXZ angles).
    pub fn kind(&self) -> Kind {
        match self {
            DualZxz::Regular { .. } => Kind::Regular,
            DualZxz::GimbalLock(_) => Kind::GimbalLock,
        }
    }
}

/// Dual ZXZ angles read as any answer: a lock's determined combination is `b +- d` (its slide
/// combination `sb +- sd` is the free direction's complement), the slides are free along
/// `(1, 0, -+1) / sqrt 2`, the angles too when the axes coincide.
impl<T: RealField + Copy> crate::outcome::Outcome for DualZxz<T> {
    type Scalar = T;
    type Set = [Screw<T>; 3];
    fn kind(&self) -> Kind {
        DualZxz::kind(self)
    }
    fn slots(&self) -> [[Screw<T>; 3]; 2] {
        match self {
            DualZxz::Regular { sets } => *sets,
            DualZxz::GimbalLock(l) => [l.representative; 2],
        }
    }
    fn exact_count(&self) -> usize {
        match self {
            DualZxz::Regular { .. } => 2,
            DualZxz::GimbalLock(_) => 1,
        }
    }
    fn residual(&self) -> Option<T> {
        None
    }
    fn lock(&self) -> Option<(Combination, T)> {
        match self {
            DualZxz::Regular { .. } => None,
            DualZxz::GimbalLock(l) => Some((l.combination, l.angle_value)),
        }
    }
    fn free_slides(&self) -> Option<[T; 3]> {
        match self {
            DualZxz::Regular { .. } => None,
            DualZxz::GimbalLock(l) => {
                let h = T::one() / (T::one() + T::one()).sqrt();
                Some([h, T::zero(), -l.combination.sign::<T>() * h])
            }
        }
    }
    fn angle_free(&self) -> bool {
        matches!(self, DualZxz::GimbalLock(l) if l.coaxial)
    }
}

/// Dual ZXZ Euler angles of `t` (see the module docs), with the default tolerances.
pub fn dual_zxz<T: RealField + Copy>(t: &Isometry3<T>) -> DualZxz<T> {
    dual_zxz_with(t, &Tolerances::default())
}

/// Dual ZXZ Euler angles with explicit tolerances (`gimbal_lock` decides parallel axes).
pub fn dual_zxz_with<T: RealField + Copy>(t: &Isometry3<T>, tol: &Tolerances<T>) -> DualZxz<T> {
    dual_zxz_parts(&t.rotation.to_rotation_matrix(), &t.translation.vector, tol)
}

/// The dual parts `(s_beta, s_gamma, s_delta)` of the dual ZXZ angles of a motion `(R, t)` away
/// from a lock, from `w = R z` and `t` alone, and the unit common normal
/// `u = R_z(beta) x = (cos beta, sin beta, 0)`.
pub(crate) fn zxz_slides<T: RealField + Copy>(
    rz: &Vector3<T>,
    tr: &Vector3<T>,
) -> (Vector3<T>, [T; 3]) {
    // u = R_z(b) x = (z x w) / sin g is the unit common normal (w = R z), the same entries the
    // Euler angle b was read from.
    let s_sq = rz.x * rz.x + rz.y * rz.y;
    let sin_g = s_sq.sqrt();
    let u = Vector3::new(-rz.y / sin_g, rz.x / sin_g, T::zero());
    let sg = u.dot(tr);
    let rest = tr - u * sg; // = sb z + sd w
    // Project on z + w and z - w (orthogonal): (sb + sd)(1 + cos g) and (sb - sd)(1 - cos g).
    // The small one of 1 -+ cos g is formed as sin^2 g / (1 +- cos g), so the ill-conditioned
    // combination carries the error, which the motion barely feels.
    let wz = rz.z;
    let (minus, plus) = if wz >= T::zero() {
        (s_sq / (T::one() + wz), T::one() + wz)
    } else {
        (T::one() - wz, s_sq / (T::one() - wz))
    };
    let sum = (rz.x * rest.x + rz.y * rest.y + plus * rest.z) / plus;
    let diff = (-rz.x * rest.x - rz.y * rest.y + minus * rest.z) / minus;
    let half: T = nalgebra::convert(0.5);
    (u, [(sum + diff) * half, sg, (sum - diff) * half])
}

/// [`dual_zxz_with`] of the motion `x -> r x + tr`.
pub(crate) fn dual_zxz_parts<T: RealField + Copy>(
    r: &Rotation3<T>,
    tr: &Vector3<T>,
    tol: &Tolerances<T>,
) -> DualZxz<T> {
    let zxz = ZXZ.unwrap_or_else(unreachable_zxz);
    let tr = *tr;
    let z = Vector3::z();
    let rz = r * z;
    // Parallel axes up to sqrt(eps), not 16 eps: see the module docs.
    let lock_tol = Tolerances {
        gimbal_lock: tol.gimbal_lock.max(tol.dual_gimbal_lock),
        ..*tol
    };
    match zxz.decompose_with(r, &lock_tol) {
        EulerAngles::Regular { primary, alternate } => {
            let [b, g, d] = primary;
            let (_, [sb, sg, sd]) = zxz_slides(&rz, &tr);
            let [b2, g2, d2] = alternate;
            DualZxz::Regular {
                sets: [
                    [Screw::new(b, sb), Screw::new(g, sg), Screw::new(d, sd)],
                    [Screw::new(b2, sb), Screw::new(g2, -sg), Screw::new(d2, sd)],
                ],
            }
        }
        EulerAngles::GimbalLock(lock) => {
            let sign: T = lock.combination.sign();
            let g = lock.representative[1];
            // The image of the z axis is parallel to it at distance |t_perp|; the common normal
            // points along t_perp.
            let perp = Vector3::new(tr.x, tr.y, T::zero());
            let dist = perp.norm();
            let coaxial = dist <= lock_tol.gimbal_lock * (T::one() + tr.norm());
            let b = if coaxial {
                lock.value
            } else {
                perp.y.atan2(perp.x)
            };
            let sg = if coaxial { T::zero() } else { dist };
            let d = wrap(sign * (lock.value - b));
            // Z(b, sb) X(g, sg) Z(d, 0): the z slide of the product is sb (+z) and t . z.
            let slide_value = tr.z;
            let representative = [
                Screw::new(b, slide_value),
                Screw::new(g, sg),
                Screw::new(d, T::zero()),
            ];
            DualZxz::GimbalLock(DualZxzLock {
                representative,
                combination: lock.combination,
                angle_value: lock.value,
                slide_value,
                coaxial,
            })
        }
    }
}

/// The convention of dual ZXZ angles, built at compile time.
const ZXZ: Option<Convention> = Convention::new([Axis::Z, Axis::X, Axis::Z], Frame::Intrinsic);

#[cold]
fn unreachable_zxz() -> Convention {
    // "ZXZ" always parses; this keeps the function total without a panic path.
    Convention::all()[9]
}

/// The largest absolute entry of the difference of the two motions' 3x4 matrices `[R | t]`.
pub fn motion_residual<T: RealField + Copy>(a: &Isometry3<T>, b: &Isometry3<T>) -> T {
    parts_residual(
        (
            &a.rotation.to_rotation_matrix().into_inner(),
            &a.translation.vector,
        ),
        (
            &b.rotation.to_rotation_matrix().into_inner(),
            &b.translation.vector,
        ),
    )
}

/// [`motion_residual`] of two motions given as rotation matrices and translations. NaN or
/// infinite when either has a non-finite entry: a non-finite motion is never within a bound.
pub(crate) fn parts_residual<T: RealField + Copy>(
    a: (&Matrix3<T>, &Vector3<T>),
    b: (&Matrix3<T>, &Vector3<T>),
) -> T {
    let (dr, dt) = (a.0 - b.0, a.1 - b.1);
    let d: [T; 12] = core::array::from_fn(|i| if i < 9 { dr[i] } else { dt[i - 9] });
    max_abs(&d)
}

/// The largest absolute value of `d`, or a non-finite one (the last) when there is one.
pub(crate) fn max_abs<T: RealField + Copy, const N: usize>(d: &[T; N]) -> T {
    // The common case without a branch per entry: the sum of the sizes is finite exactly when
    // every entry is (or it overflowed, and the careful fold below answers).
    let (mut big, mut sum) = (T::zero(), T::zero());
    for x in d {
        let a = x.abs();
        big = if a > big { a } else { big };
        sum += a;
    }
    if sum.is_finite() {
        return big;
    }
    d.iter().fold(T::zero(), |acc, x| {
        // `max` would drop a NaN: a non-finite entry is kept, and stays (NaN > x is false).
        if x.abs() > acc || !x.is_finite() {
            x.abs()
        } else {
            acc
        }
    })
}
