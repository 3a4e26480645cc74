//! # vbi: vehicle–track–bridge dynamics by finite elements
//!
//! The root package wires the workspace together: [`deck`] reads TOML model decks,
//! [`analysis`] builds the FE model and runs each analysis with the `solvers` crate, and
//! [`output`] writes `summary.json`, CSV files and the stdout table. The `vbi` binary
//! (`src/main.rs`) is the command-line front end.

pub mod analysis;
pub mod batch;
pub mod bench;
pub mod checkpoint;
pub mod control;
pub mod deck;
pub mod diagnostics;
pub mod envelope;
pub mod export;
pub mod files;
pub mod interrupt;
pub mod lateral;
pub mod output;
pub mod plot;
pub mod reactions;
pub mod report;
pub mod run;
pub mod spectrum;
pub mod stream;
pub mod study;
pub mod sweep;
pub mod train;
pub mod transient;
pub mod verify;
pub mod vtk;
