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
