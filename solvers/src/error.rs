//! Solver failures.

/// Why a solve failed. Equation numbers refer to the DOF map of the model.
#[derive(Debug, thiserror::Error)]
pub enum SolveError {
    /// A zero pivot in LDLᵀ: the matrix is singular (for K: a mechanism, a DOF without
    /// support or stiffness).
    #[error("the matrix is singular: zero pivot at equation {equation} (a mechanism or an unsupported DOF)")]
    Singular {
        /// Equation number (original ordering) where the zero pivot appeared.
        equation: usize,
    },
    /// The structure is not positive definite where it must be.
    #[error("{0}")]
    NotPositiveDefinite(String),
    /// The eigen solver did not converge.
    #[error("eigen solver did not converge: {0}")]
    NoConvergence(String),
    /// A request that cannot be satisfied (e.g. more modes than DOFs).
    #[error("{0}")]
    BadRequest(String),
    /// Internal faer failure (out of memory, pattern).
    #[error("linear algebra failure: {0}")]
    LinAlg(String),
}
