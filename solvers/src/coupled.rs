//! Structures carrying subsystems through moving point contacts (trains on their rails).
//!
//! The structure is linear, so within a step its acceleration is a₀ + H⁻¹ Nᵀ f_c for
//! contact loads f_c at the sites N (the shape functions of the rail element under each
//! contact). The rail displacement under contact j at the balance point is then
//! w_j = w₀_j − Σ_k S_jk P_k with S = (1 − αf)βΔt² N H⁻¹ Nᵀ, and the subsystem solves
//! its own step together with the contact laws given w₀ and S: the coupled step is
//! monolithic, and H is never refactored. The columns H⁻¹ e_d for the rail DOFs d under
//! the contacts are computed once each (one substitution) and kept while memory allows.
//!
//! A structure with nonlinear elements is linearised by its Newton iterations: each
//! correction is the same coupled step on the tangent H (its columns recomputed,
//! [`Influence::clear`]) with the subsystem tried again ([`PointCoupling::try_step`]) from
//! the state of its last committed step.

use crate::{SolveError, SymmetricFactor};
use faer::{Mat, MatMut};
pub use fe_core::coupling::{PointCoupling, Site, Track};
pub use pencil::coupled_pencil;
use std::collections::HashMap;

mod pencil;

/// Columns A⁻¹ e_d of a factored matrix, computed on demand, least recently used
/// dropped beyond a memory budget. Columns live in slots; the slots of the current
/// sites are looked up once per step ([`Influence::ensure`]), so the flexibility reads
/// them by index.
pub struct Influence {
    /// Slot of each cached equation.
    index: HashMap<usize, usize>,
    /// Column values, equation and last use of each slot.
    slots: Vec<(Vec<f64>, usize, u64)>,
    clock: u64,
    budget: usize,
    n: usize,
    /// The slots of each site's entries in this step.
    site_slots: Vec<[usize; 4]>,
    /// Slots holding columns of the present matrix (the rest are spare, see
    /// [`Influence::clear`]).
    used: usize,
    /// Columns computed so far (substitutions made).
    pub computed: usize,
}

impl Influence {
    /// A cache for n equations holding at most `bytes` of columns (at least 64 columns).
    pub fn new(n: usize, bytes: usize) -> Self {
        Self {
            index: HashMap::new(),
            slots: Vec::new(),
            clock: 0,
            budget: (bytes / (8 * n.max(1))).max(64),
            n,
            site_slots: Vec::new(),
            used: 0,
            computed: 0,
        }
    }

    /// Forgets every column (the matrix was refactored with other values, a Newton
    /// tangent); their storage is kept for the next ones.
    pub fn clear(&mut self) {
        self.index.clear();
        self.used = 0;
    }

    /// Makes sure the columns of every equation of `sites` are present and notes their
    /// slots (allocation-free once the cache and the site count are settled).
    pub fn ensure(&mut self, fac: &mut SymmetricFactor, sites: &[Site]) {
        self.clock += 1;
        self.site_slots.resize(sites.len(), [0; 4]);
        for (j, s) in sites.iter().enumerate() {
            for (i, (eq, _)) in s.entries().enumerate() {
                let slot = match self.index.get(&eq) {
                    Some(&k) => k,
                    None => self.fill(fac, eq),
                };
                self.slots[slot].2 = self.clock;
                self.site_slots[j][i] = slot;
            }
        }
    }

    /// Computes the column of `eq` into a new slot, or into the least recently used one
    /// not needed in this step when the budget is spent; returns the slot.
    fn fill(&mut self, fac: &mut SymmetricFactor, eq: usize) -> usize {
        let slot = if self.used < self.slots.len() {
            self.used += 1;
            self.used - 1
        } else if self.slots.len() < self.budget {
            self.slots.push((vec![0.0; self.n], eq, 0));
            self.used += 1;
            self.slots.len() - 1
        } else {
            let (k, _) = self
                .slots
                .iter()
                .enumerate()
                .filter(|(_, c)| c.2 < self.clock)
                .min_by_key(|(_, c)| c.2)
                .expect("a column not used in this step");
            self.index.remove(&self.slots[k].1);
            k
        };
        self.slots[slot].1 = eq;
        let col = &mut self.slots[slot].0;
        col.fill(0.0);
        col[eq] = 1.0;
        fac.solve_in_place(MatMut::from_column_major_slice_mut(col, self.n, 1));
        self.computed += 1;
        self.index.insert(eq, slot);
        slot
    }

    /// `w₀_j = Σ_i w_ji (x[e_ji] + c·a[e_ji])` with a = A⁻¹ r the free solution (solved by
    /// the caller: one substitution is cheaper than a dot product with every site's
    /// column), and S_jk = c Σ_i Σ_l w_ji w_kl (A⁻¹)[e_ji, e_kl] for the sites of the last
    /// [`Influence::ensure`] (symmetric: the upper triangle is computed and mirrored).
    pub fn flexibility(
        &self,
        sites: &[Site],
        x: &[f64],
        a: &[f64],
        c: f64,
        w0: &mut [f64],
        mut s: MatMut<'_, f64>,
    ) {
        for (j, sj) in sites.iter().enumerate() {
            w0[j] = sj.entries().map(|(e, w)| w * (x[e] + c * a[e])).sum();
            for (k, sk) in sites.iter().enumerate().skip(j) {
                let v = c * sk
                    .entries()
                    .zip(&self.site_slots[k])
                    .map(|((_, wl), &slot)| {
                        let col = &self.slots[slot].0;
                        wl * sj.entries().map(|(d, wi)| wi * col[d]).sum::<f64>()
                    })
                    .sum::<f64>();
                s[(j, k)] = v;
                s[(k, j)] = v;
            }
        }
    }

    /// The cached column of `eq` (ensured).
    fn col(&self, eq: usize) -> &[f64] {
        &self.slots[self.index[&eq]].0
    }
}

/// Static state of a structure with the coupled subsystem standing on it at t = 0:
/// u = K⁻¹(f − Nᵀ P) with P from the subsystem's equilibrium; also returns P.
pub fn static_state(
    k: &fe_core::SpMat,
    f: &[f64],
    cp: &mut dyn PointCoupling,
) -> Result<(Vec<f64>, Vec<f64>), SolveError> {
    let n = f.len();
    let nc = cp.contacts();
    let mut fac = SymmetricFactor::analyze(k.symbolic())?;
    fac.factor(k.as_ref())?;
    let mut u = f.to_vec();
    fac.solve_in_place(MatMut::from_column_major_slice_mut(&mut u, n, 1));
    let sites: Vec<Site> = (0..nc).map(|j| cp.site(j, 0.0)).collect();
    let mut infl = Influence::new(n, usize::MAX / 2);
    infl.ensure(&mut fac, &sites);
    let mut w0 = vec![0.0; nc];
    let mut s = Mat::<f64>::zeros(nc, nc);
    let zeros = vec![0.0; n];
    infl.flexibility(&sites, &u, &zeros, 1.0, &mut w0, s.as_mut());
    let mut p = vec![0.0; nc];
    cp.equilibrate(&w0, s.as_ref(), &mut p)
        .map_err(SolveError::BadRequest)?;
    for (sj, pj) in sites.iter().zip(&p) {
        for (e, w) in sj.entries() {
            for (ui, ci) in u.iter_mut().zip(infl.col(e)) {
                *ui -= w * pj * ci;
            }
        }
    }
    Ok((u, p))
}
