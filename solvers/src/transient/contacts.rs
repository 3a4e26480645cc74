//! The workspace of a step on moving contacts: the sites, the influence columns, and the
//! subsystem's try against the structure's flexibility.

use crate::coupled::{Influence, PointCoupling, Site};
use crate::SymmetricFactor;
use faer::MatMut;

/// The contact workspace of a coupled run (allocated once): the influence columns, the
/// sites, the free rail displacements w₀, the flexibility S, the contact forces P and
/// the free solution H⁻¹ r of a step.
pub(super) struct Contacts {
    pub(super) influence: Influence,
    pub(super) sites: Vec<Site>,
    w0: Vec<f64>,
    s: faer::Mat<f64>,
    pub(super) p: Vec<f64>,
    free: Vec<f64>,
}

impl Contacts {
    /// The workspace of `nc` contacts on n equations (empty without a coupling).
    pub(super) fn new(n: usize, nc: usize, coupled: bool) -> Self {
        Self {
            influence: Influence::new(n, 1 << 30),
            sites: vec![Site::default(); nc],
            w0: vec![0.0; nc],
            s: faer::Mat::<f64>::zeros(nc, nc),
            p: vec![0.0; nc],
            free: vec![0.0; if coupled { n } else { 0 }],
        }
    }

    /// The coupled part of a step: the sites at the balance point t_f, the free rail
    /// displacements and the flexibility from the step's rhs and ũ_f (`u_tilde`), the
    /// subsystem's step giving P, and the contact loads −Nᵀ P into rhs.
    pub(super) fn step(
        &mut self,
        cp: &mut dyn PointCoupling,
        fac: &mut SymmetricFactor,
        (rhs, u_tilde): (&mut [f64], &[f64]),
        ck: f64,
        (step, t_f): (usize, f64),
    ) -> Result<(), String> {
        let n = rhs.len();
        for (j, site) in self.sites.iter_mut().enumerate() {
            *site = cp.site(j, t_f);
        }
        self.influence.ensure(fac, &self.sites);
        self.free.copy_from_slice(rhs);
        fac.solve_in_place(MatMut::from_column_major_slice_mut(&mut self.free, n, 1));
        self.influence.flexibility(
            &self.sites,
            u_tilde,
            &self.free,
            ck,
            &mut self.w0,
            self.s.as_mut(),
        );
        cp.try_step(step, t_f, &self.w0, self.s.as_ref(), &mut self.p)?;
        self.add_loads(rhs, -1.0);
        Ok(())
    }

    /// s · Nᵀ P added into `f` (s = −1: the contact loads on the structure, −Nᵀ P).
    pub(super) fn add_loads(&self, f: &mut [f64], s: f64) {
        for (site, pj) in self.sites.iter().zip(self.p.iter()) {
            for (e, w) in site.entries() {
                f[e] += s * w * pj;
            }
        }
    }

    /// The work of the contact forces on the structure over a step of displacement
    /// increments `du`: −Σ_j P_j N_j·Δu (J), 0 without contacts.
    pub(super) fn work(&self, du: &[f64]) -> f64 {
        self.sites
            .iter()
            .zip(&self.p)
            .map(|(site, pj)| pj * site.entries().map(|(e, w)| w * du[e]).sum::<f64>())
            .sum::<f64>()
    }
}
