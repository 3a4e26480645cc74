//! # solvers: linear, static and eigen solvers of vbi
//!
//! * [`SymmetricFactor`]: sparse LDLᵀ of a symmetric matrix on faer, with the symbolic
//!   analysis (AMD ordering, elimination tree) done once and numeric refactorisation on
//!   the same pattern; its inertia gives Sturm counts.
//! * [`statics`]: K u = f.
//! * [`eigen`]: the generalized symmetric eigenproblem K φ = ω² M φ, dense (Cholesky
//!   reduction) for small models and shift-invert Lanczos in the M-inner product for
//!   large ones, with a Sturm-sequence check that no mode was missed.

pub mod analytical;
pub mod control;
pub mod coupled;
pub mod eigen;
pub mod en1991;
pub mod energy;
mod error;
pub mod filter;
pub mod frequency;
mod linear;
pub mod modal_superposition;
pub mod statics;
pub mod transient;

pub use error::SolveError;
pub use linear::{Inertia, SymmetricFactor};
