//! The library half of the `dual-euler` command-line tool: the JSON request/answer protocol
//! (`docs/batch-protocol.md`), shared by the binary's subcommands and the fuzz targets, the CSV
//! series, the SVG drawings (plots of a series, pictures of a 3C robot), and the one place where
//! angles change unit ([`units`]).
pub mod plot;
pub mod protocol;
pub mod render;
pub mod series;
pub mod units;
