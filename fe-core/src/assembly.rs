//! Sparse assembly: the pattern is built once; later assemblies only re-scatter values.

use crate::{DofMap, FeError, Model, MAX_LOCAL_DOFS};
use faer::sparse::{Pair, SparseColMat, SymbolicSparseColMat};
use faer::MatMut;

/// The global sparse matrix type (compressed sparse columns, both triangles stored).
pub type SpMat = SparseColMat<usize, f64>;

/// Coefficients of the combination H = m·M + c·C + k·K that an analysis asks for
/// (K alone is `Coeffs { m: 0, c: 0, k: 1 }`; a Newmark effective matrix is
/// `Coeffs { m: 1/(βΔt²), c: γ/(βΔt), k: 1 }`).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Coeffs {
    /// Factor on the mass matrix.
    pub m: f64,
    /// Factor on the damping matrix.
    pub c: f64,
    /// Factor on the stiffness matrix.
    pub k: f64,
}

impl Coeffs {
    /// K only.
    pub const STIFFNESS: Coeffs = Coeffs {
        m: 0.0,
        c: 0.0,
        k: 1.0,
    };
    /// M only.
    pub const MASS: Coeffs = Coeffs {
        m: 1.0,
        c: 0.0,
        k: 0.0,
    };
    /// C only.
    pub const DAMPING: Coeffs = Coeffs {
        m: 0.0,
        c: 1.0,
        k: 0.0,
    };
}

/// Stack buffers of one element's local matrices during an assembly.
struct ElementWork {
    local: [f64; MAX_LOCAL_DOFS * MAX_LOCAL_DOFS],
    scratch: [f64; MAX_LOCAL_DOFS * MAX_LOCAL_DOFS],
}

impl ElementWork {
    fn new() -> Self {
        Self {
            local: [0.0; MAX_LOCAL_DOFS * MAX_LOCAL_DOFS],
            scratch: [0.0; MAX_LOCAL_DOFS * MAX_LOCAL_DOFS],
        }
    }
}

/// Writes one of an element's local matrices (K, M or C).
type LocalMatrix = fn(&dyn crate::Element, MatMut<'_, f64>);

/// Sparsity pattern of the assembled matrices plus, for every element, the position of
/// each local entry in the CSC value array (`usize::MAX` for an eliminated DOF).
///
/// Built once from the elements' DOF lists (`new`); [`Assembler::assemble_into`] then
/// zeroes the values and scatter-adds element matrices by those positions: no triplets,
/// no sorting and no allocation per assembly.
#[derive(Clone, Debug)]
pub struct Assembler {
    pattern: SymbolicSparseColMat<usize>,
    /// Local → value-array position, element after element (n_e² entries each).
    slots: Vec<usize>,
    /// Start of each element's block in `slots`.
    offsets: Vec<usize>,
    /// Equation of each local DOF (`usize::MAX` when eliminated), element after element.
    eqs: Vec<usize>,
    /// Start of each element's block in `eqs`.
    eq_offsets: Vec<usize>,
    /// Indices of the nonlinear elements (`Element::is_linear() == false`).
    nonlinear: Vec<usize>,
}

impl Assembler {
    /// Builds the pattern (union of all element blocks over free DOFs).
    pub fn new(model: &Model, dofs: &DofMap) -> Result<Self, FeError> {
        let n = dofs.n_eq();
        let mut pairs = Vec::new();
        let mut eqs = Vec::new();
        for e in &model.elements {
            eqs.clear();
            eqs.extend(e.dofs().iter().map(|d| dofs.eq(*d)));
            for &c in eqs.iter().flatten() {
                for &r in eqs.iter().flatten() {
                    pairs.push(Pair::new(r, c));
                }
            }
        }
        // Every free DOF gets its diagonal so that the pattern never lacks a pivot slot.
        pairs.extend((0..n).map(|i| Pair::new(i, i)));
        let (pattern, _) = SymbolicSparseColMat::try_new_from_indices(n, n, &pairs)
            .map_err(|e| FeError::Pattern(format!("{e:?}")))?;
        let col_ptr = pattern.col_ptr();
        let row_idx = pattern.row_idx();
        let mut slots = Vec::new();
        let mut offsets = Vec::with_capacity(model.elements.len() + 1);
        for e in &model.elements {
            offsets.push(slots.len());
            eqs.clear();
            eqs.extend(e.dofs().iter().map(|d| dofs.eq(*d)));
            for c in &eqs {
                for r in &eqs {
                    slots.push(match (r, c) {
                        (Some(r), Some(c)) => {
                            let col = &row_idx[col_ptr[*c]..col_ptr[*c + 1]];
                            col_ptr[*c] + col.binary_search(r).expect("entry is in the pattern")
                        }
                        _ => usize::MAX,
                    });
                }
            }
        }
        offsets.push(slots.len());
        let mut all_eqs = Vec::new();
        let mut eq_offsets = Vec::with_capacity(model.elements.len() + 1);
        for e in &model.elements {
            eq_offsets.push(all_eqs.len());
            all_eqs.extend(e.dofs().iter().map(|d| dofs.eq(*d).unwrap_or(usize::MAX)));
        }
        eq_offsets.push(all_eqs.len());
        let nonlinear = (0..model.elements.len())
            .filter(|&i| !model.elements[i].is_linear())
            .collect();
        Ok(Self {
            pattern,
            slots,
            offsets,
            eqs: all_eqs,
            eq_offsets,
            nonlinear,
        })
    }

    /// Copies element `ie`'s displacements and velocities from the global vectors into
    /// `ul`, `vl` (0 at eliminated DOFs); returns its equation numbers.
    fn gather(&self, ie: usize, u: &[f64], v: &[f64], ul: &mut [f64], vl: &mut [f64]) -> &[usize] {
        let eqs = self.element_eqs(ie);
        for (k, &q) in eqs.iter().enumerate() {
            (ul[k], vl[k]) = if q == usize::MAX {
                (0.0, 0.0)
            } else {
                (u[q], v[q])
            };
        }
        eqs
    }

    /// The equation of each of element `ie`'s DOFs (`usize::MAX` when eliminated).
    pub fn element_eqs(&self, ie: usize) -> &[usize] {
        &self.eqs[self.eq_offsets[ie]..self.eq_offsets[ie + 1]]
    }

    /// Whether the model has nonlinear elements.
    pub fn has_nonlinear(&self) -> bool {
        !self.nonlinear.is_empty()
    }

    /// Adds, for the nonlinear elements, f_int(u, v) − (K_e u + C_e v) to `out` (over the
    /// equations; eliminated DOFs are zero): what their internal force adds to the linear
    /// part that the assembled K and C already hold. Stack buffers only: no allocation.
    pub fn add_nonlinear_force_change(
        &self,
        model: &Model,
        t: f64,
        u: &[f64],
        v: &[f64],
        out: &mut [f64],
    ) {
        let (mut ul, mut vl, mut fl) = (
            [0.0; MAX_LOCAL_DOFS],
            [0.0; MAX_LOCAL_DOFS],
            [0.0; MAX_LOCAL_DOFS],
        );
        let mut gl = [0.0; MAX_LOCAL_DOFS];
        for &ie in &self.nonlinear {
            let eqs = self.gather(ie, u, v, &mut ul, &mut vl);
            let n = eqs.len();
            fl[..n].fill(0.0);
            let state = crate::ElementState {
                u: &ul[..n],
                v: &vl[..n],
                t,
            };
            model.elements[ie].internal_force(&state, &mut fl[..n]);
            crate::linear_internal_force(model.elements[ie].as_ref(), &state, &mut gl[..n]);
            for (k, &q) in eqs.iter().enumerate() {
                if q != usize::MAX {
                    out[q] += fl[k] - gl[k];
                }
            }
        }
    }

    /// Adds `scale`·K_t(u, v) − `scale`·K_e of the nonlinear elements to `out` (same
    /// pattern): the change of the tangent from the initial stiffness that the assembled
    /// K already holds.
    pub fn add_nonlinear_tangent_change(
        &self,
        model: &Model,
        t: f64,
        u: &[f64],
        v: &[f64],
        scale: f64,
        out: &mut SpMat,
    ) {
        let vals = out.val_mut();
        let (mut ul, mut vl) = ([0.0; MAX_LOCAL_DOFS], [0.0; MAX_LOCAL_DOFS]);
        let (mut kt, mut k0) = (
            [0.0; MAX_LOCAL_DOFS * MAX_LOCAL_DOFS],
            [0.0; MAX_LOCAL_DOFS * MAX_LOCAL_DOFS],
        );
        for &ie in &self.nonlinear {
            let eqs = self.gather(ie, u, v, &mut ul, &mut vl);
            let n = eqs.len();
            let (kt, k0) = (&mut kt[..n * n], &mut k0[..n * n]);
            kt.fill(0.0);
            k0.fill(0.0);
            let e = &model.elements[ie];
            e.tangent(
                &crate::ElementState {
                    u: &ul[..n],
                    v: &vl[..n],
                    t,
                },
                MatMut::from_column_major_slice_mut(kt, n, n),
            );
            e.stiffness(MatMut::from_column_major_slice_mut(k0, n, n));
            let slots = &self.slots[self.offsets[ie]..self.offsets[ie + 1]];
            for ((&s, a), b) in slots.iter().zip(kt.iter()).zip(k0.iter()) {
                if s != usize::MAX {
                    vals[s] += scale * (a - b);
                }
            }
        }
    }

    /// Number of equations.
    pub fn n_eq(&self) -> usize {
        self.pattern.nrows()
    }

    /// Number of stored non-zeros (both triangles).
    pub fn nnz(&self) -> usize {
        self.pattern.row_idx().len()
    }

    /// A matrix with this pattern and zero values.
    pub fn new_matrix(&self) -> SpMat {
        SpMat::new(self.pattern.clone(), vec![0.0; self.nnz()])
    }

    /// Assembles H = m·M + c·C + k·K into `out`, which must come from [`Self::new_matrix`].
    pub fn assemble_into(&self, model: &Model, coeffs: Coeffs, out: &mut SpMat) {
        let vals = out.val_mut();
        vals.fill(0.0);
        let mut work = ElementWork::new();
        for (ie, e) in model.elements.iter().enumerate() {
            self.add_element(ie, e.as_ref(), coeffs, vals, &mut work);
        }
    }

    /// Assembles H = m·M + c·C + k·K of the model's elements `elements` (indices) only
    /// into `out` (from [`Self::new_matrix`]): their part of the matrices, on the whole
    /// pattern.
    pub fn assemble_elements_into(
        &self,
        model: &Model,
        elements: impl Iterator<Item = usize>,
        coeffs: Coeffs,
        out: &mut SpMat,
    ) {
        let vals = out.val_mut();
        vals.fill(0.0);
        let mut work = ElementWork::new();
        for ie in elements {
            self.add_element(ie, model.elements[ie].as_ref(), coeffs, vals, &mut work);
        }
    }

    /// Assembles m·M + c·C of every element and k·K of those not in `members` (sorted
    /// indices): the matrices that the time loop multiplies when the members' stiffness
    /// is formed element by element ([`crate::DeformationForces`]).
    pub fn assemble_without_stiffness_of(
        &self,
        model: &Model,
        coeffs: Coeffs,
        members: &[usize],
    ) -> SpMat {
        let mut out = self.new_matrix();
        let vals = out.val_mut();
        let mut work = ElementWork::new();
        let own = Coeffs { k: 0.0, ..coeffs };
        for (ie, e) in model.elements.iter().enumerate() {
            let member = members.binary_search(&ie).is_ok();
            let c = if member { own } else { coeffs };
            self.add_element(ie, e.as_ref(), c, vals, &mut work);
        }
        out
    }

    /// Scatter-adds element `ie`'s m·M + c·C + k·K into the values `vals`.
    #[inline]
    fn add_element(
        &self,
        ie: usize,
        e: &dyn crate::Element,
        coeffs: Coeffs,
        vals: &mut [f64],
        work: &mut ElementWork,
    ) {
        let n = e.dofs().len();
        assert!(
            n <= MAX_LOCAL_DOFS,
            "element with more than {MAX_LOCAL_DOFS} DOFs"
        );
        let local = &mut work.local[..n * n];
        local.fill(0.0);
        let parts: [(f64, LocalMatrix); 3] = [
            (coeffs.k, |e, m| e.stiffness(m)),
            (coeffs.m, |e, m| e.mass(m)),
            (coeffs.c, |e, m| e.damping(m)),
        ];
        for (f, write) in parts {
            if f == 0.0 {
                continue;
            }
            let s = &mut work.scratch[..n * n];
            s.fill(0.0);
            write(e, MatMut::from_column_major_slice_mut(s, n, n));
            for (l, v) in local.iter_mut().zip(s.iter()) {
                *l += f * v;
            }
        }
        let slots = &self.slots[self.offsets[ie]..self.offsets[ie + 1]];
        for (&s, &v) in slots.iter().zip(local.iter()) {
            if s != usize::MAX {
                vals[s] += v;
            }
        }
    }

    /// Assembles and returns H = m·M + c·C + k·K.
    pub fn assemble(&self, model: &Model, coeffs: Coeffs) -> SpMat {
        let mut m = self.new_matrix();
        self.assemble_into(model, coeffs, &mut m);
        m
    }

    /// The global load vector of the model's nodal loads (loads on fixed DOFs are reactions
    /// and dropped; a load on a slave goes to its masters; loads on DOFs that no element
    /// uses are an error).
    pub fn load_vector(&self, model: &Model, dofs: &DofMap) -> Result<Vec<f64>, FeError> {
        let mut f = vec![0.0; self.n_eq()];
        for l in &model.loads {
            if !dofs.is_used(l.dof) {
                return Err(FeError::UnusedDof(l.dof));
            }
            dofs.add_force(&mut f, l.dof, l.value);
        }
        Ok(f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Dof, Element, NodeDof, NodeId};

    /// A 1-DOF-per-node bar spring k(u_b - u_a), for testing the assembler alone.
    #[derive(Debug)]
    struct Spring {
        dofs: [NodeDof; 2],
        k: f64,
    }
    impl Element for Spring {
        fn kind(&self) -> &'static str {
            "spring"
        }
        fn dofs(&self) -> &[NodeDof] {
            &self.dofs
        }
        fn stiffness(&self, mut out: MatMut<'_, f64>) {
            out[(0, 0)] = self.k;
            out[(1, 1)] = self.k;
            out[(0, 1)] = -self.k;
            out[(1, 0)] = -self.k;
        }
        fn mass(&self, mut out: MatMut<'_, f64>) {
            out[(0, 0)] = 1.0;
            out[(1, 1)] = 1.0;
        }
    }

    fn chain(n: usize) -> Model {
        let mut m = Model::default();
        for i in 0..=n {
            m.add_node(i as f64, 0.0);
        }
        for i in 0..n {
            let d = |j| NodeDof::new(NodeId(j), Dof::Ux);
            m.add_element(Box::new(Spring {
                dofs: [d(i), d(i + 1)],
                k: (i + 1) as f64,
            }));
        }
        m.fixed.push(NodeDof::new(NodeId(0), Dof::Ux));
        m
    }

    #[test]
    fn chain_assembles_the_tridiagonal_and_reassembles_values_only() {
        let model = chain(4);
        let dofs = DofMap::build(&model).unwrap();
        assert_eq!(dofs.n_eq(), 4);
        let asm = Assembler::new(&model, &dofs).unwrap();
        assert_eq!(asm.nnz(), 4 + 2 * 3);
        let k = asm.assemble(&model, Coeffs::STIFFNESS).to_dense();
        // springs k_i = i (i = 1..4); node 0 fixed: diag = k_i + k_{i+1}
        let expect = [
            [3.0, -2.0, 0.0, 0.0],
            [-2.0, 5.0, -3.0, 0.0],
            [0.0, -3.0, 7.0, -4.0],
            [0.0, 0.0, -4.0, 4.0],
        ];
        for (i, row) in expect.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                assert_eq!(k[(i, j)], *v);
            }
        }
        let mut h = asm.new_matrix();
        let ptr_before = h.symbolic().col_ptr().as_ptr();
        asm.assemble_into(
            &model,
            Coeffs {
                m: 2.0,
                c: 0.0,
                k: 1.0,
            },
            &mut h,
        );
        assert_eq!(h.symbolic().col_ptr().as_ptr(), ptr_before);
        // node 1 carries unit mass from each of its two springs: 3 + 2·(1 + 1) = 7
        assert_eq!(h.to_dense()[(0, 0)], 7.0);
    }

    #[test]
    fn loads_on_unused_dofs_are_rejected() {
        let mut model = chain(2);
        model.loads.push(crate::NodalLoad {
            dof: NodeDof::new(NodeId(1), Dof::Uz),
            value: 1.0,
        });
        let dofs = DofMap::build(&model).unwrap();
        let asm = Assembler::new(&model, &dofs).unwrap();
        assert!(matches!(
            asm.load_vector(&model, &dofs),
            Err(FeError::UnusedDof(_))
        ));
    }
}
