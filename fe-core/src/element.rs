//! The element trait: local physics only, no equation numbers and no global state.

use crate::NodeDof;
use faer::{MatMut, MatRef};

/// Largest number of DOFs of one element for which the default methods use stack scratch.
pub const MAX_LOCAL_DOFS: usize = 16;

/// The state of one element's DOFs, in the element's own DOF order.
#[derive(Copy, Clone, Debug)]
pub struct ElementState<'a> {
    /// Displacements (m, rad).
    pub u: &'a [f64],
    /// Velocities (m/s, rad/s).
    pub v: &'a [f64],
    /// Time (s).
    pub t: f64,
}

/// A finite element. `stiffness`, `mass` and `damping` write into an n×n buffer that the
/// caller has zeroed (n = `dofs().len()`), in the order of `dofs()`.
///
/// Equation of motion of the assembled system (for linear elements):
/// M ü + C u̇ + K u = f(t). Nonlinear elements override [`Element::internal_force`]
/// and [`Element::tangent`] and return `false` from [`Element::is_linear`].
pub trait Element: Send + Sync + std::fmt::Debug {
    /// A short name of the element type, used in output ("beam", "layer", ...).
    fn kind(&self) -> &'static str;
    /// The element's DOFs; the row/column order of its matrices.
    fn dofs(&self) -> &[NodeDof];
    /// Linear (initial) stiffness matrix K_e.
    fn stiffness(&self, out: MatMut<'_, f64>);
    /// Mass matrix M_e (default: massless).
    fn mass(&self, _out: MatMut<'_, f64>) {}
    /// Viscous damping matrix C_e (default: none).
    fn damping(&self, _out: MatMut<'_, f64>) {}
    /// Internal force f_int(u, v) (default: K_e u + C_e v).
    fn internal_force(&self, s: &ElementState, out: &mut [f64]) {
        linear_internal_force(self, s, out);
    }
    /// Tangent stiffness ∂f_int/∂u at the state (default: K_e).
    fn tangent(&self, _s: &ElementState, out: MatMut<'_, f64>) {
        self.stiffness(out);
    }
    /// Whether K, C and M are constant, so the assembled matrices can be cached.
    fn is_linear(&self) -> bool {
        true
    }
    /// The element's rigid-body motions as its DOFs see them, when K_e annihilates them
    /// (`None`, the default: a spring to ground, a mass, or an element whose stiffness is
    /// far below a fine beam's EI/h³ and needs no such care).
    ///
    /// K_e u is unchanged when a rigid motion is subtracted from u, but formed from what
    /// is left — values of the size of the element's deformation — it no longer cancels
    /// terms of the size of the motion: the round-off of the assembled product K u,
    /// ε Σ|K_ij||u_j|, grows like ε κ(K) ∝ (L/h)⁴ on a beam, that of
    /// [`crate::DeformationForces`] does not (docs/time-integration.md).
    fn rigid_motion(&self) -> Option<RigidMotion> {
        None
    }
}

/// A rigid-body motion of an element in its DOFs' terms: the deformation of each
/// `relative` DOF is its value less that of a reference DOF of the same direction at the
/// element's first node, less the arm term of a reference rotation,
/// d_t = (x_t − x_r) − a x_ρ; every other DOF's deformation is zero (the references'
/// by definition, any DOF left out because the element's K_e does not read it).
/// Differences of nearby values are taken first, so that d is exact or rounds at its own
/// size.
#[derive(Clone, Debug, PartialEq)]
pub struct RigidMotion {
    /// The DOFs with a deformation, by local index.
    pub relative: Vec<RelativeDof>,
}

/// One DOF's deformation d_t = (x_t − x_r) − a x_ρ (local indices; a = 0 without a
/// rotation: then ρ = r).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct RelativeDof {
    /// The DOF t.
    pub dof: usize,
    /// Its reference r (same direction, first node).
    pub reference: usize,
    /// The reference rotation ρ whose arm a (m) moves t: (ρ, a).
    pub arm: Option<(usize, f64)>,
}

/// f = K_e u + C_e v for a linear element, with stack scratch (no allocation for
/// elements with up to [`MAX_LOCAL_DOFS`] DOFs).
pub fn linear_internal_force<E: Element + ?Sized>(e: &E, s: &ElementState, out: &mut [f64]) {
    let n = e.dofs().len();
    let mut stack_buf = [0.0f64; MAX_LOCAL_DOFS * MAX_LOCAL_DOFS];
    let mut heap_buf = Vec::new();
    let buf: &mut [f64] = if n <= MAX_LOCAL_DOFS {
        &mut stack_buf[..n * n]
    } else {
        heap_buf.resize(n * n, 0.0);
        &mut heap_buf
    };
    out[..n].fill(0.0);
    for (pass, x) in [s.u, s.v].into_iter().enumerate() {
        buf.fill(0.0);
        let m = MatMut::from_column_major_slice_mut(buf, n, n);
        if pass == 0 {
            e.stiffness(m);
        } else {
            e.damping(m);
        }
        let m: MatRef<'_, f64> = MatRef::from_column_major_slice(buf, n, n);
        for (i, o) in out[..n].iter_mut().enumerate() {
            *o += (0..n).map(|j| m[(i, j)] * x[j]).sum::<f64>();
        }
    }
}
