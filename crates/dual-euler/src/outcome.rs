//! The outcome vocabulary shared by every solver: what kind of answer a decomposition is
//! ([`Kind`], with the one name the CLI, the Python package and the docs use), the gimbal-lock
//! family ([`GimbalLock`], [`Combination`]) and the frame of a rotation sequence ([`Frame`]).
//!
//! Every result type has a `kind()`; [`Kind::name`] is the only place that names outcomes.
//! Every result type implements [`Outcome`], through which the batch outputs and the
//! followers read an answer whatever its kind.

use crate::angle::wrap;
use nalgebra::RealField;

/// The kind of one answer, the same for every solver.
///
/// | kind | exact solutions | what else the answer says |
/// |---|---|---|
/// | `regular` | two distinct sets | |
/// | `single` | one set | the other root of the orientation has no exact slides within the bound (screws and 3C next to a lock, where its slides grow like `1 / distance`): its nearest solution and residual |
/// | `double_root` | one set (the two roots coincide) | for screws and 3C, the free slide direction (coplanar joint axes) |
/// | `gimbal_lock` | a one-parameter family | which combination is fixed, its value; for screws the members that meet the translation and the free slides |
/// | `unreachable` | none | the nearest solution and its residual |
/// | `invalid` | none | batch entry points only: the item failed its check (not finite, not a rotation); its outputs are NaN |
/// | `outside_limits` | none within the joint limits | 3C with limits ([`crate::three_c::Inverse::kind`]): the pose has exact solutions and the limits drop every one (the reasons are in `checked`) |
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[repr(u8)]
pub enum Kind {
    /// Two distinct exact solutions.
    #[default]
    Regular = 0,
    /// The two solutions coincide (the reachability boundary); for screws the joint axes are
    /// coplanar and the slides are free along one direction.
    DoubleRoot = 1,
    /// A one-parameter family (joint axes 1 and 3 parallel).
    GimbalLock = 2,
    /// No exact solution; the nearest is returned.
    Unreachable = 3,
    /// One exact solution; the other root could not be met within the exactness bound.
    Single = 4,
    /// The input failed its check (non-finite, not a rotation, not a unit quaternion), so there
    /// is no answer: only the per-item batch entry points (`batch::*_each`) report it, with NaN
    /// outputs; the single-item entry points return the [`crate::Error`] instead.
    Invalid = 5,
    /// A robot with joint limits: the pose has exact solutions and the limits drop every one
    /// ([`crate::three_c::Inverse::kind`]; the decomposition's own kind is in its `outcome`).
    OutsideLimits = 6,
}

impl Kind {
    /// Every kind, in the order of their codes.
    pub const ALL: [Kind; 7] = [
        Kind::Regular,
        Kind::DoubleRoot,
        Kind::GimbalLock,
        Kind::Unreachable,
        Kind::Single,
        Kind::Invalid,
        Kind::OutsideLimits,
    ];

    /// The name used by the CLI, the Python package and the docs.
    pub const fn name(self) -> &'static str {
        match self {
            Kind::Regular => "regular",
            Kind::DoubleRoot => "double_root",
            Kind::GimbalLock => "gimbal_lock",
            Kind::Unreachable => "unreachable",
            Kind::Single => "single",
            Kind::Invalid => "invalid",
            Kind::OutsideLimits => "outside_limits",
        }
    }

    /// Whether the answer holds at least one exact solution.
    pub const fn is_exact(self) -> bool {
        !matches!(
            self,
            Kind::Unreachable | Kind::Invalid | Kind::OutsideLimits
        )
    }
}

impl core::fmt::Display for Kind {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

/// The kind of a rates answer ([`crate::rates::AngleRates`], [`crate::rates::JointRates`]):
/// the linear system of the joint axes is regular, or singular (a gimbal lock or coplanar
/// axes: minimum-norm rates with a free direction and a residual).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum RateKind {
    /// The unique rates.
    Regular,
    /// Minimum-norm rates.
    Singular,
}

impl RateKind {
    /// Both kinds.
    pub const ALL: [RateKind; 2] = [RateKind::Regular, RateKind::Singular];

    /// The name the CLI and the Python package use: `regular` (the same name as
    /// [`Kind::Regular`]) or `singular`.
    pub const fn name(self) -> &'static str {
        match self {
            RateKind::Regular => Kind::Regular.name(),
            RateKind::Singular => "singular",
        }
    }
}

/// Whether the rotations are about moving (intrinsic) or fixed (extrinsic) axes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Frame {
    /// About the moving axes, `R = R_1(a) R_2(b) R_3(c)`. Upper-case names (`"ZXZ"`).
    Intrinsic,
    /// About the fixed axes, `R = R_3(c) R_2(b) R_1(a)`. Lower-case names (`"zxz"`).
    Extrinsic,
}

/// Which combination of the outer angles a gimbal lock determines.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Combination {
    /// `angles[0] + angles[2]` is determined.
    Sum,
    /// `angles[0] - angles[2]` is determined.
    Difference,
}

impl Combination {
    /// `+1` for [`Combination::Sum`], `-1` for [`Combination::Difference`].
    pub fn sign<T: RealField>(self) -> T {
        match self {
            Combination::Sum => T::one(),
            Combination::Difference => -T::one(),
        }
    }

    pub(crate) fn flipped(self) -> Self {
        match self {
            Combination::Sum => Combination::Difference,
            Combination::Difference => Combination::Sum,
        }
    }
}

/// A one-parameter family of angle sets at gimbal lock: every `[a, b, c]` with
/// `a + s c = value` (`s` the sign of [`Combination`]) and the middle angle `b` of
/// `representative` gives the same rotation, the one `representative` composes to.
///
/// A lock is reported when the middle angle's sine is within [`crate::Tolerances::gimbal_lock`]
/// of its singular value. With the default (`16 eps`) that is a lock to rounding and
/// `residual` is rounding; a looser threshold (such as [`crate::Tolerances::scipy`]'s `1e-7`)
/// is the caller's choice to accept the family within it, and `residual` then says how far the
/// family is from the input: about the distance to the lock, within
/// [`crate::Tolerances::is_lock_exact`]'s bound.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct GimbalLock<T> {
    /// The member with the third angle zero (SciPy's choice).
    pub representative: [T; 3],
    /// Which combination of the outer angles is determined.
    pub combination: Combination,
    /// Its value, in `[-pi, pi]`.
    pub value: T,
    /// `max_ij |R - compose(representative)|_ij`: how far the family is from the input
    /// (every member composes to the same rotation).
    pub residual: T,
}

impl<T: RealField + Copy> GimbalLock<T> {
    /// The member of the family whose third angle is `third`.
    pub fn member(&self, third: T) -> [T; 3] {
        let s: T = self.combination.sign();
        [
            wrap(self.value - s * third),
            self.representative[1],
            wrap(third),
        ]
    }
}

/// One answer of a decomposition, whatever its kind: what the layers above the solvers (the
/// batch outputs, the followers, the CLI and the Python package) read of it, in one place per
/// result type.
///
/// ```
/// use dual_euler::outcome::Outcome;
/// use dual_euler::{Convention, Kind};
/// let zxz = Convention::parse("ZXZ")?;
/// let locked = zxz.decompose(&zxz.compose([0.3f64, 0.0, 0.2]));
/// assert_eq!(Outcome::kind(&locked), Kind::GimbalLock);
/// assert_eq!(locked.exact_count(), 1);
/// let [first, second] = locked.slots(); // a single solution is stored in both slots
/// assert_eq!(first, second);
/// assert!((locked.lock().unwrap().1 - 0.5).abs() < 1e-15); // a + c
/// # Ok::<(), dual_euler::Error>(())
/// ```
pub trait Outcome {
    /// The scalar type.
    type Scalar: RealField + Copy;
    /// One solution: three angles, or three screws.
    type Set: Copy;
    /// The kind of the answer.
    fn kind(&self) -> Kind;
    /// The solutions in two slots, as the batch outputs store them: both sets when regular; a
    /// single solution (a double root, a lock's representative, a `single` answer's exact set,
    /// an unreachable input's nearest) in both; a screw lock's two members.
    fn slots(&self) -> [Self::Set; 2];
    /// How many of the slots hold exact solutions: 2 regular (and a screw lock's members), 1
    /// double root, rotation lock, single; 0 unreachable.
    fn exact_count(&self) -> usize;
    /// The residual the answer reports: an unreachable answer's nearest solution's, a lock's;
    /// `None` for the others (exact to rounding).
    fn residual(&self) -> Option<Self::Scalar>;
    /// A lock's determined combination of the first and third angles and its value.
    fn lock(&self) -> Option<(Combination, Self::Scalar)>;
    /// The unit direction in slide space along which the slides are free (a screw double root
    /// or lock).
    fn free_slides(&self) -> Option<[Self::Scalar; 3]> {
        None
    }
    /// A `single` answer's other root and its residual.
    fn other(&self) -> Option<(Self::Set, Self::Scalar)> {
        None
    }
    /// Whether a screw lock's angles are free too (joint lines 1 and 3 coincide).
    fn angle_free(&self) -> bool {
        false
    }
    /// The slots, the kind and the residual (zero for an exact answer without one): the batch
    /// outputs' record.
    fn stored(&self) -> ([Self::Set; 2], Kind, Self::Scalar) {
        (
            self.slots(),
            self.kind(),
            self.residual().unwrap_or_else(zero_of::<Self::Scalar>),
        )
    }
}

fn zero_of<T: RealField>() -> T {
    T::zero()
}
