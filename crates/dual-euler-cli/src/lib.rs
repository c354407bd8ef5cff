//! The library half of the `dual-euler` command-line tool: the JSON request/answer protocol
//! (`docs/batch-protocol.md`), shared by the binary's subcommands and the fuzz targets.
pub mod protocol;
