#![doc = include_str!("../README.md")]
#![cfg_attr(not(feature = "std"), no_std)]
// `deny`, not `forbid`: `batch::dispatch` holds the one `unsafe` (its module docs say why it is sound).
#![deny(unsafe_code)]
#![warn(missing_docs)]

#[cfg(feature = "std")]
extern crate alloc;

pub mod angle;
pub mod batch;
pub mod continuity;
pub mod davenport;
pub mod elementary;
pub mod error;
pub mod euler;
pub mod generalized_dual;
pub mod jacobian;
#[cfg(feature = "std")]
pub mod jcs;
pub mod kappa;
mod least_squares;
pub mod nearest;
pub mod outcome;
pub mod problem;
pub mod rates;
pub mod rotation;
pub mod screw;
pub mod three_c;
pub mod tolerance;

pub use davenport::{Davenport, DavenportSolver};
pub use error::{Error, Result};
pub use euler::{Convention, EulerAngles};
pub use generalized_dual::{GeneralizedDual, GeneralizedDualSolver};
pub use nearest::{PoseFit, PoseMetric};
pub use outcome::{Combination, Frame, GimbalLock, Kind, RateKind};
pub use three_c::ThreeC;
pub use tolerance::Tolerances;

/// A scalar as `f64`, for error messages (NaN if it has no `f64` value).
pub(crate) fn to_f64<T: nalgebra::RealField + Copy>(x: T) -> f64 {
    x.to_subset().unwrap_or(f64::NAN)
}
