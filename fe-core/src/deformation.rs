//! Stiffness forces formed element by element from deformations, so that their
//! round-off does not grow with the conditioning of the assembled K (issue 26).
//!
//! The assembled product (K u)_i = Σ_j K_ij u_j carries the round-off ε Σ_j |K_ij| |u_j|:
//! on a beam of elements of length h the entries are of order EI/h³ while K u, the
//! load the deflection balances, is of order EI u/L⁴, so each product loses
//! (L/h)⁴ ∝ κ(K) of its digits, and in a time step that error acts as a load on the low
//! modes. Formed per element as K_e (u_e − r_e), with r_e a rigid-body motion of the
//! element that [`Element::remove_rigid_motion`] subtracts by exact differences, the
//! values multiplied are of the size of the element's deformation (h²w″ for a beam),
//! and the round-off is that of the deformation, of relative size ε L/h — the same
//! as a perturbation of the state by a few units in its last place (the analysis is in
//! docs/time-integration.md). This is the element-level form of OpenSees' basic system
//! (elements give their forces from basic deformations).

use crate::{Assembler, Model, RigidMotion, MAX_LOCAL_DOFS};
use faer::MatMut;

/// The elements with rigid modes ([`crate::Element::rigid_motion`]), each with its
/// equations, its deformations and the columns of K_e that read them (copied once),
/// grouped by shape: K u of those elements as Σ_e A_e K_e d_e without allocation and
/// without calls into the elements.
#[derive(Clone, Debug, Default)]
pub struct DeformationForces {
    /// Indices of the member elements in the model, sorted.
    members: Vec<usize>,
    /// The members by (DOFs, deformations).
    groups: Vec<Group>,
}

/// d_t = (x_t − x_r) − a x_ρ in local indices ([`crate::RelativeDof`]).
#[derive(Copy, Clone, Debug)]
struct Op {
    t: usize,
    r: usize,
    rho: usize,
    arm: f64,
}

/// Members with n DOFs and l deformations each.
#[derive(Clone, Debug)]
struct Group {
    n: usize,
    l: usize,
    /// Equation of each local DOF (`usize::MAX` when eliminated), n per member.
    eqs: Vec<usize>,
    /// The deformations, l per member.
    ops: Vec<Op>,
    /// The columns of K_e at the deformed DOFs, column-major, n·l per member.
    k: Vec<f64>,
}

impl DeformationForces {
    /// The model's elements with rigid modes, their equations (from `asm`), their
    /// deformations and K_e.
    pub fn new(model: &Model, asm: &Assembler) -> Self {
        Self::selected(model, asm, |_, _| true)
    }

    /// [`DeformationForces::new`] of the elements with rigid modes that `select` takes,
    /// given each one's equations (`usize::MAX` where eliminated) and K_e (n × n).
    pub fn selected(
        model: &Model,
        asm: &Assembler,
        mut select: impl FnMut(&[usize], faer::MatRef<'_, f64>) -> bool,
    ) -> Self {
        let mut f = Self::default();
        let mut ke = [0.0; MAX_LOCAL_DOFS * MAX_LOCAL_DOFS];
        for (ie, e) in model.elements.iter().enumerate() {
            let n = e.dofs().len();
            let Some(RigidMotion { relative }) = e.rigid_motion().filter(|_| n <= MAX_LOCAL_DOFS)
            else {
                continue;
            };
            let k = &mut ke[..n * n];
            k.fill(0.0);
            e.stiffness(MatMut::from_column_major_slice_mut(k, n, n));
            if !select(
                asm.element_eqs(ie),
                faer::MatRef::from_column_major_slice(k, n, n),
            ) {
                continue;
            }
            f.members.push(ie);
            let l = relative.len();
            let g = match f.groups.iter().position(|g| (g.n, g.l) == (n, l)) {
                Some(g) => &mut f.groups[g],
                None => {
                    f.groups.push(Group {
                        n,
                        l,
                        eqs: Vec::new(),
                        ops: Vec::new(),
                        k: Vec::new(),
                    });
                    f.groups.last_mut().expect("just pushed")
                }
            };
            g.eqs.extend_from_slice(asm.element_eqs(ie));
            for d in relative {
                let (rho, arm) = d.arm.unwrap_or((d.reference, 0.0));
                g.ops.push(Op {
                    t: d.dof,
                    r: d.reference,
                    rho,
                    arm,
                });
                g.k.extend_from_slice(&k[d.dof * n..(d.dof + 1) * n]);
            }
        }
        f
    }

    /// Indices of the member elements, sorted (their stiffness is formed here, not in K).
    pub fn members(&self) -> &[usize] {
        &self.members
    }

    /// out += s · Σ_e A_e K_e d_e, d_e the deformations of x = u + a₁ v (`v` read only
    /// when a₁ ≠ 0: the members' share of stiffness-proportional damping a₁ K v).
    pub fn add(&self, x: (&[f64], &[f64], f64), s: f64, out: &mut [f64]) {
        for g in &self.groups {
            match (g.n, g.l) {
                (4, 2) => g.add::<4, 2>(x, s, out),
                (12, 6) => g.add::<12, 6>(x, s, out),
                _ => g.add::<MAX_LOCAL_DOFS, MAX_LOCAL_DOFS>(x, s, out),
            }
        }
    }
}

impl Group {
    /// [`DeformationForces::add`] for this group, with N ≥ n and L ≥ l (unrolled where
    /// equal).
    fn add<const N: usize, const L: usize>(
        &self,
        (u, v, a1): (&[f64], &[f64], f64),
        s: f64,
        out: &mut [f64],
    ) {
        let (n, l) = (self.n, self.l);
        let blocks = self.ops.chunks_exact(l).zip(self.k.chunks_exact(n * l));
        for (eqs, (ops, ke)) in self.eqs.chunks_exact(n).zip(blocks) {
            let mut x = [0.0; N];
            for (xk, &q) in x.iter_mut().zip(eqs) {
                if q != usize::MAX {
                    *xk = if a1 == 0.0 { u[q] } else { u[q] + a1 * v[q] };
                }
            }
            let mut f = [0.0; N];
            for (op, col) in ops.iter().zip(ke.chunks_exact(n)) {
                let d = (x[op.t] - x[op.r]) - op.arm * x[op.rho];
                for (fi, kij) in f.iter_mut().zip(col) {
                    *fi += kij * d;
                }
            }
            for (&q, fi) in eqs.iter().zip(&f) {
                if q != usize::MAX {
                    out[q] += s * fi;
                }
            }
        }
    }
}
