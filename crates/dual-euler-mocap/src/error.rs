//! Why a capture, a map or a trial cannot be used: each error names the file or the
//! landmark, joint and label concerned.

use std::path::PathBuf;

/// An error of the mocap pipeline.
#[derive(Debug, thiserror::Error)]
pub enum MocapError {
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// A C3D file could not be parsed or written.
    #[error("{}: not a readable C3D file ({why})", path.display())]
    C3d {
        /// The file.
        path: PathBuf,
        /// What c3dio reported.
        why: String,
    },
    /// A capture's contents are inconsistent (shape, rate, unit, duplicate labels).
    #[error("{what}: {why}")]
    Capture {
        /// The file, or `"arrays"`.
        what: String,
        /// What is wrong.
        why: String,
    },
    /// A marker map is malformed.
    #[error("marker map {what}: {why}")]
    Map {
        /// The file, or `"text"`.
        what: String,
        /// What is wrong.
        why: String,
    },
    /// A landmark a requested joint needs is not in the map.
    #[error(
        "the marker map has no landmark {landmark} ([{section}]), which joint {joint} needs on the {side} side{why}"
    )]
    MissingLandmark {
        /// The landmark.
        landmark: String,
        /// The joint that reads it.
        joint: String,
        /// `"right"` or `"left"`.
        side: &'static str,
        /// Where it was looked for (`"right] or [body"`).
        section: String,
        /// More context (the regression that needs it), or empty.
        why: String,
    },
    /// A label of the map is not in the capture.
    #[error(
        "label {label:?} (landmark {landmark}, [{section}] of the marker map) is not in the capture (its labels: {have})"
    )]
    UnknownLabel {
        /// The label.
        label: String,
        /// The landmark it stands for.
        landmark: String,
        /// The map's section.
        section: String,
        /// The capture's labels.
        have: String,
    },
    /// A description file cannot be parsed.
    #[error("{}: not a description file ({why})", path.display())]
    DescriptionFile {
        /// The file.
        path: PathBuf,
        /// What the parser reported.
        why: String,
    },
    /// An argument is malformed (a side's name, an events file's line).
    #[error("{what}: {why}")]
    Argument {
        /// What it is.
        what: String,
        /// What is wrong.
        why: String,
    },
    /// A description or joint cannot be used.
    #[error("{0}")]
    Description(#[from] dual_euler::jcs::JcsError),
    /// The output could not be written.
    #[error("writing the table: {0}")]
    Csv(#[from] csv::Error),
}
