//! One module per subcommand, each with its own clap `Args` and `run`.

pub mod args;
pub mod batch;
pub mod completions;
pub mod compose;
pub mod davenport;
pub mod decompose;
pub mod dual_zxz;
pub mod euler;
pub mod fk3c;
pub mod ik3c;
pub mod joints;
pub mod kappa;
pub mod man;
pub mod paper;
pub mod render;
pub mod screw;
pub mod series;
