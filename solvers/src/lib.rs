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

/// The parallelism of the sparse factorisations ([`SymmetricFactor`]): faer's global
/// setting as vbi first finds it (rayon on every thread by default). From then on faer's
/// global setting is `Par::Seq`, so that faer's implicit operations — the dense
/// decompositions of small models — give the same bits on any thread count and whatever
/// runs beside them.
pub fn factor_parallelism() -> faer::Par {
    static PAR: std::sync::OnceLock<faer::Par> = std::sync::OnceLock::new();
    *PAR.get_or_init(|| {
        let configured = faer::get_global_parallelism();
        faer::set_global_parallelism(faer::Par::Seq);
        configured
    })
}
pub use linear::{Inertia, SymmetricFactor};
