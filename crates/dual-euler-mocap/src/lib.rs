//! Joint angles from motion capture (issue 28): one reader and one pipeline shared by the
//! `dual-euler joints` command and the Python package.
//!
//! - [`capture`]: a trial's marker trajectories, read from a C3D file (through `c3dio`) or
//!   given as `(frames, markers, 3)` arrays, with labels, rate, length unit and events;
//! - [`markers`]: the lab's marker map (TOML) from labels to the descriptions' landmarks,
//!   checked against the joints asked for and the capture's labels before any frame is
//!   decomposed, and the Harrington et al. 2007 hip-centre regression;
//! - [`trial`]: every requested joint and side over all frames through
//!   [`dual_euler::jcs::Joint::trajectory`], as one table (`frame`, `time`, then per joint and
//!   side its angles in degrees, translations and status) written as CSV in one place.
//!
//! No joint mathematics lives here beyond the hip-centre regression: the segment frames, the
//! decomposition, the follower and the mirroring are the library's ([`dual_euler::jcs`]).

pub mod capture;
pub mod error;
pub mod gait;
pub mod markers;
pub mod synthetic;
pub mod trial;

pub use capture::{Capture, Event};
pub use error::MocapError;
pub use markers::{Landmarks, MarkerMap};
pub use trial::{JointSeries, Trial, descriptions, isb, parse_side};

/// The example marker map (`maps/example.toml`): the labels, completed for the foot.
pub const EXAMPLE_MAP_TOML: &str = include_str!("../maps/example.toml");
