//! The one error type of the crate.
//!
//! Every fallible entry point returns [`Error`]; none panics. Measured quantities are carried as
//! `f64` whatever the scalar type, so that the error type does not depend on it.

/// Which of the three axes (or lines) an error refers to: `0`, `1` or `2` for `n1`, `n2`, `n3`.
pub type AxisIndex = usize;

/// What was wrong with an input.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// An input holds NaN or an infinity.
    #[error("{what} has a non-finite entry at index {index}")]
    NonFinite {
        /// The argument, e.g. `"rotation matrix"` or `"axis n2"`.
        what: &'static str,
        /// Row-major index of the first offending entry.
        index: usize,
    },
    /// An axis is the zero vector (or underflows to it), so it has no direction.
    #[error("axis n{} is zero (largest component magnitude {magnitude:e})", axis + 1)]
    ZeroAxis {
        /// Which axis (`0` for `n1`).
        axis: AxisIndex,
        /// Largest absolute component of the given vector.
        magnitude: f64,
    },
    /// Two consecutive axes are parallel, `|n_a x n_b| <= tolerance`: then no decomposition exists
    /// for a general rotation (paper, Section 2: `sin gamma_2 = 0` or `sin gamma_3 = 0`).
    #[error(
        "axes n{} and n{} are parallel: |n{} x n{}| = {sine:e} <= tolerance {tolerance:e}",
        first + 1, first + 2, first + 1, first + 2
    )]
    ParallelAxes {
        /// `0` for the pair `(n1, n2)`, `1` for `(n2, n3)`.
        first: AxisIndex,
        /// The measured `|n_a x n_b|` of the normalized axes.
        sine: f64,
        /// The tolerance it was compared with.
        tolerance: f64,
    },
    /// A matrix is not orthonormal: `max |(M^T M - I)_ij| > tolerance`.
    #[error("{what} is not orthonormal: max |M^T M - I| = {deviation:e} > tolerance {tolerance:e}")]
    NotOrthonormal {
        /// The argument.
        what: &'static str,
        /// The measured deviation `max_ij |(M^T M - I)_ij|`.
        deviation: f64,
        /// The tolerance it was compared with.
        tolerance: f64,
    },
    /// A matrix is orthonormal but is not a proper rotation: `|det M - 1| > tolerance`
    /// (a reflection has determinant -1).
    #[error(
        "{what} is not a rotation: determinant {determinant} differs from +1 by more than {tolerance:e}"
    )]
    NotProperRotation {
        /// The argument.
        what: &'static str,
        /// The measured determinant.
        determinant: f64,
        /// The tolerance it was compared with.
        tolerance: f64,
    },
    /// A quaternion is not of unit norm: `| |q| - 1 | > tolerance`.
    #[error(
        "{what} is not a unit quaternion: norm {norm} differs from 1 by more than {tolerance:e}"
    )]
    NotUnitQuaternion {
        /// The argument.
        what: &'static str,
        /// The measured norm.
        norm: f64,
        /// The tolerance it was compared with.
        tolerance: f64,
    },
    /// The nearest rotation to a matrix is not unique (the matrix is rank deficient or its SVD
    /// did not converge).
    #[error(
        "{what} has no unique nearest rotation (rank deficient, smallest singular value {smallest_singular_value:e})"
    )]
    NoNearestRotation {
        /// The argument.
        what: &'static str,
        /// The smallest singular value found (NaN when the SVD did not converge).
        smallest_singular_value: f64,
    },
    /// A 4x4 matrix is not a homogeneous rigid motion: its last row differs from `0 0 0 1`.
    #[error(
        "{what} is not a homogeneous transform: last row differs from (0, 0, 0, 1) by {deviation:e}"
    )]
    NotHomogeneous {
        /// The argument.
        what: &'static str,
        /// `max_j |row3_j - (0, 0, 0, 1)_j|`.
        deviation: f64,
    },
    /// A convention name is not one of the 24 (`"ZXZ"`, `"xyz"`, ...).
    #[error(
        "convention {name:?} is not one of the 24: give three of X, Y, Z (upper case: intrinsic, lower case: extrinsic) with no axis repeated twice in a row"
    )]
    UnknownConvention {
        /// The name as given (up to 8 bytes kept).
        name: ConventionName,
    },
    /// A length (a translation or a line's point) beyond what the screw solvers accept.
    #[error("{what} has an entry of size {value:e}, beyond the accepted {max:e}")]
    LengthOutOfRange {
        /// Which argument.
        what: &'static str,
        /// Its largest entry in size.
        value: f64,
        /// The largest accepted, [`crate::screw::MAX_LENGTH`].
        max: f64,
    },
    /// An output slice of a batch call does not have the input's length.
    #[error("batch output {what} has length {got}, expected {expected}")]
    LengthMismatch {
        /// Which output.
        what: &'static str,
        /// The input's length.
        expected: usize,
        /// The output's length.
        got: usize,
    },
    /// A joint limit `[min, max]` with `min > max`.
    #[error("joint limit [{min}, {max}] is empty: min > max")]
    BadLimit {
        /// The lower bound.
        min: f64,
        /// The upper bound.
        max: f64,
    },
    /// A problem of the registry ([`crate::problem`]) was given the other kind of input.
    #[error("{problem} decomposes {expected}, not {got}")]
    WrongInput {
        /// The problem's name.
        problem: &'static str,
        /// What it decomposes.
        expected: &'static str,
        /// What it was given.
        got: &'static str,
    },
    /// A parameter outside its admitted range (or not finite).
    #[error("{what} = {value} is outside ({min}, {max})")]
    OutOfRange {
        /// Which parameter.
        what: &'static str,
        /// Its value.
        value: f64,
        /// The open range's lower end.
        min: f64,
        /// Its upper end.
        max: f64,
    },
    /// A tolerance is negative or not finite.
    #[error("tolerance {what} = {value} must be finite and non-negative")]
    BadTolerance {
        /// Which tolerance.
        what: &'static str,
        /// Its value.
        value: f64,
    },
}

/// A convention name as given by the user, kept without allocation (first 8 bytes).
#[derive(Clone, Copy, PartialEq, Eq)]
pub struct ConventionName {
    bytes: [u8; 8],
    len: u8,
    truncated: bool,
}

impl ConventionName {
    pub(crate) fn new(s: &str) -> Self {
        let mut bytes = [0u8; 8];
        // Cut at a char boundary so the stored prefix stays valid UTF-8.
        let mut len = s.len().min(8);
        while !s.is_char_boundary(len) {
            len -= 1;
        }
        bytes[..len].copy_from_slice(&s.as_bytes()[..len]);
        Self {
            bytes,
            len: len as u8,
            truncated: len < s.len(),
        }
    }

    /// The stored prefix of the name.
    pub fn as_str(&self) -> &str {
        core::str::from_utf8(&self.bytes[..self.len as usize]).unwrap_or("")
    }
}

impl core::fmt::Debug for ConventionName {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        if self.truncated {
            write!(f, "\"{}...\"", self.as_str().escape_debug())
        } else {
            write!(f, "\"{}\"", self.as_str().escape_debug())
        }
    }
}

/// `Result` with the crate's [`Error`].
pub type Result<T, E = Error> = core::result::Result<T, E>;
