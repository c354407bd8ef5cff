//! Kappa goniometer angles: the `omega`, `kappa`, `phi` settings of a crystallographer's
//! kappa goniometer that orient a crystal by a given rotation.
//!
//! # The equation
//! The omega axis is `z`; the kappa axis is inclined by `alpha` to it, in the `yz` plane; the
//! phi axis is `z` when `kappa = 0` (it rides on kappa, which rides on omega):
//!
//! ```text
//! R = R_z(omega) R_k(kappa) R_z(phi),   k = (0, sin alpha, cos alpha)
//! ```
//!
//! (Davenport angles about `z, k, z`, [`crate::davenport`]; the kappa geometry as in the
//! Nonius/Bruker and Agilent goniometers, `alpha = 50` degrees, and
//! ITC Vol. F, Section 10.2, "Kappa geometry".)
//!
//! # What it returns
//! - Two settings ([`Kind::Regular`](crate::Kind::Regular)) when the phi axis's tilt
//!   `chi = angle(z, R z)` is below `2 alpha`: `kappa = +-2 asin(sin(chi / 2) / sin alpha)`.
//! - One ([`Kind::DoubleRoot`](crate::Kind::DoubleRoot)) at `chi = 2 alpha`, the kappa arm
//!   fully open.
//! - A gimbal lock at `chi = 0` (`kappa = 0`): the omega and phi axes coincide and only
//!   `omega + phi` is determined.
//! - [`Kind::Unreachable`](crate::Kind::Unreachable) beyond `2 alpha`: no setting orients the
//!   crystal so; the nearest setting and its residual are returned.
//!
//! ```
//! use dual_euler::kappa::KappaGoniometer;
//! use dual_euler::{Davenport, Kind};
//! let g = KappaGoniometer::new(50f64.to_radians())?;
//! let r = g.compose([0.3, 1.2, -0.4]);
//! let Davenport::Regular { sets } = g.decompose(&r) else { panic!() };
//! assert!(sets.iter().any(|s| (s[1] - 1.2).abs() < 1e-12));
//! // Tilted 120 degrees: beyond 2 alpha = 100, no setting reaches it.
//! let far = nalgebra::Rotation3::from_axis_angle(&nalgebra::Vector3::x_axis(), 120f64.to_radians());
//! assert_eq!(g.decompose(&far).kind(), Kind::Unreachable);
//! # Ok::<(), dual_euler::Error>(())
//! ```

use crate::davenport::{Davenport, DavenportSolver};
use crate::jacobian::{Jacobian, Perturbation};
use crate::outcome::Frame;
use crate::problem::{Input, InputKind, Problem, Set};
use crate::tolerance::Tolerances;
use crate::{Error, Result, to_f64};
use nalgebra::{RealField, Rotation3, Vector3};

/// A kappa goniometer: its kappa axis's inclination and the Davenport solver of its axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KappaGoniometer<T: RealField + Copy> {
    alpha: T,
    solver: DavenportSolver<T>,
}

/// A kappa goniometer as data.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct KappaDescription {
    /// The inclination of the kappa axis to the omega axis, radians, in `(0, pi)`.
    pub alpha: f64,
}

impl<T: RealField + Copy> KappaGoniometer<T> {
    /// The goniometer with kappa inclined by `alpha` (radians, in `(0, pi)`; 50 degrees on
    /// most instruments), default tolerances.
    pub fn new(alpha: T) -> Result<Self> {
        Self::with_tolerances(alpha, &Tolerances::default())
    }

    /// With explicit tolerances. Fails when `alpha` is not finite or not within `(0, pi)`
    /// ([`Error::OutOfRange`]: the kappa axis would be the omega axis).
    pub fn with_tolerances(alpha: T, tol: &Tolerances<T>) -> Result<Self> {
        if !(alpha > T::zero() && alpha < T::pi()) {
            return Err(Error::OutOfRange {
                what: "kappa alpha",
                value: to_f64(alpha),
                min: 0.0,
                max: core::f64::consts::PI,
            });
        }
        let kappa = Vector3::new(T::zero(), alpha.sin(), alpha.cos());
        let solver = DavenportSolver::with_tolerances(
            [Vector3::z(), kappa, Vector3::z()],
            Frame::Intrinsic,
            tol,
        )?;
        Ok(Self { alpha, solver })
    }

    /// The inclination `alpha`.
    pub fn alpha(&self) -> T {
        self.alpha
    }

    /// The Davenport solver of its axes `z, k, z`.
    pub fn solver(&self) -> &DavenportSolver<T> {
        &self.solver
    }

    /// The rotation of the settings `[omega, kappa, phi]`.
    pub fn compose(&self, settings: [T; 3]) -> Rotation3<T> {
        self.solver.compose(settings)
    }

    /// The settings that orient the crystal by `r` (see the module docs for the kinds).
    pub fn decompose(&self, r: &Rotation3<T>) -> Davenport<T> {
        self.solver.decompose(r)
    }
}

impl<T: RealField + Copy> Problem<T> for KappaGoniometer<T> {
    const NAME: &'static str = "kappa";
    const INPUT: InputKind = InputKind::Rotation;
    type Description = KappaDescription;
    type Answer = Davenport<T>;
    fn build(d: &KappaDescription, tol: &Tolerances<T>) -> Result<Self> {
        Self::with_tolerances(nalgebra::convert(d.alpha), tol)
    }
    fn decompose(&self, input: &Input<T>) -> Result<Davenport<T>> {
        Ok(KappaGoniometer::decompose(
            self,
            &input.rotation(Self::NAME)?,
        ))
    }
    fn compose(&self, set: &Set<T>) -> Input<T> {
        Input::Rotation(KappaGoniometer::compose(self, set.map(|s| s.angle)))
    }
    fn follow(&self, input: &Input<T>, previous: &Set<T>, answer: &Davenport<T>) -> Option<Set<T>> {
        Problem::follow(&self.solver, input, previous, answer)
    }
    fn jacobian(&self, input: &Input<T>, set: &Set<T>, p: Perturbation) -> Jacobian<T> {
        Problem::jacobian(&self.solver, input, set, p)
    }
}
