//! Subsystems on moving contacts (trains on their rails) over a structure reduced to
//! its lowest modes.
//!
//! With u = Φ q (Φ the n × m mass-normalised shapes) the structure's equations are m
//! uncoupled q̈_j + 2ζ_jω_j q̇_j + ω_j² q_j = φ_jᵀ(f − Nᵀ P): the contacts act through
//! the rows r_c = N_c Φ (the rail displacement under contact c is r_c q). Each mode is
//! stepped by the generalized-α rule of the direct loop ([`crate::transient`]) together
//! with the subsystem: at the balance point t_{n+1−αf} the rail displacement under
//! contact c is w_c = w₀_c − Σ_d S_cd P_d with
//!
//!   w₀ = R (q̃_f + κ a_free),  S_cd = κ Σ_j r_cj r_dj / h_j,
//!   h_j = (1 − αm) + (1 − αf)γΔt · 2ζ_jω_j + κ ω_j²,  κ = (1 − αf)βΔt²,
//!
//! the flexibility of [`crate::coupled`] with the effective matrix diagonal. With every
//! mode and Rayleigh damping this is the direct loop's step in other coordinates; with
//! fewer, the truncation to the retained modes is the only difference (the omitted
//! modes' static share of the rail's flexibility under a wheel, ~ Σ_{j>m} r_j²/ω_j², is
//! left out). The run starts from the static equilibrium of the retained modes and the
//! subsystem under f(0), as the direct loop does with K.
//!
//! Modes beyond the first `coupled` estimate the truncation's error: they are stepped
//! under the same loads and contact forces without acting back on the contacts, and the
//! largest of their share, max_t ‖q_E‖ / max_t ‖q_U‖ for the displacements and the same
//! for the accelerations (mass-normalised coordinates: a mode's share at a point is
//! φ_j(p) q_j with comparable φ_j(p)), is the run's [`TruncationEstimate`].

use crate::coupled::{PointCoupling, Site};
use crate::eigen::Modes;
use crate::transient::{LoadHistory, StepObserver, TimeGrid, TransientError};
use crate::SolveError;
use faer::{Mat, MatRef};
use fe_core::AlphaParams;

/// The structure of a modal coupled run: its modes and the damping ratio of each.
#[derive(Copy, Clone, Debug)]
pub struct ModalStructure<'a> {
    /// Mass-normalised modes (each ω > 0: a structure held against rigid motion).
    pub modes: &'a Modes,
    /// Damping ratio ζ_j of each mode (≥ 0).
    pub zeta: &'a [f64],
    /// The modes that carry the response (the first ones, ≥ 1); the rest estimate the
    /// error of leaving them out.
    pub coupled: usize,
}

/// The share of the estimating modes beyond the coupled ones (see the module docs):
/// max_t ‖q_E‖ / max_t ‖q_U‖ and max_t ‖q̈_E‖ / max_t ‖q̈_U‖ (0 without such modes).
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct TruncationEstimate {
    /// Of the displacements.
    pub displacement: f64,
    /// Of the accelerations.
    pub acceleration: f64,
}

/// Integrates the structure reduced to `structure`'s modes with the subsystem `cp` on
/// it over `grid` by the generalized-α rule `p` (the subsystem prepared with the same
/// rule), from the static equilibrium under f(0); the observer receives u = Φq, v = Φq̇,
/// a = Φq̈ of the coupled modes. Returns the truncation's estimate.
pub fn integrate_modal_coupled(
    structure: ModalStructure,
    (p, grid): (AlphaParams, TimeGrid),
    loads: &mut dyn LoadHistory,
    cp: &mut dyn PointCoupling,
    obs: &mut dyn StepObserver,
) -> Result<TruncationEstimate, TransientError> {
    let mut run = ModalRun::new(structure, p, grid.dt, cp.contacts())?;
    run.start(loads, cp)?;
    run.observe(0, 0.0, obs)?;
    for step in 1..=grid.steps {
        let t = step as f64 * grid.dt;
        run.step(step, t, loads, cp)?;
        run.observe(step, t, obs)?;
    }
    let ratio = |e: f64, u: f64| if u > 0.0 { e / u } else { 0.0 };
    let [qu, qe, au, ae] = run.largest;
    Ok(TruncationEstimate {
        displacement: ratio(qe, qu),
        acceleration: ratio(ae, au),
    })
}

/// The workspace of a modal coupled run (allocated once).
struct ModalRun<'a> {
    phi: MatRef<'a, f64>,
    /// Per mode: 2ζω, ω², the effective h.
    c: Vec<f64>,
    k: Vec<f64>,
    h: Vec<f64>,
    p: AlphaParams,
    dt: f64,
    /// κ/h_j per mode (κ = (1 − αf)βΔt²): the rail's flexibility through mode j.
    g: Vec<f64>,
    /// Modal state and the modal loads φᵀf at the step's start and end.
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    load_old: Vec<f64>,
    load_new: Vec<f64>,
    /// The step's balance (becomes h a_{n+1}) and the predictors q̃_f, q̇̃_f.
    rhs: Vec<f64>,
    q_f: Vec<f64>,
    qd_f: Vec<f64>,
    /// Loads over the structure's equations, and the expanded state.
    f: Vec<f64>,
    u: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    /// The modes coupled to the contacts (the first ones).
    coupled: usize,
    /// max_t ‖q‖ and ‖q̈‖ of the coupled and of the estimating modes: [q_U, q_E, q̈_U, q̈_E].
    largest: [f64; 4],
    /// The contacts' rows, w₀, S and P.
    contacts: ModalContacts,
}

/// The contacts of a modal run: the rows R (contacts × modes), w₀, S and P.
struct ModalContacts {
    rows: Mat<f64>,
    w0: Vec<f64>,
    s: Mat<f64>,
    forces: Vec<f64>,
}

impl<'a> ModalRun<'a> {
    fn new(st: ModalStructure<'a>, p: AlphaParams, dt: f64, nc: usize) -> Result<Self, SolveError> {
        let (n, nm) = (st.modes.shapes.nrows(), st.modes.len());
        let omega = st.modes.omega();
        if st.zeta.len() != nm || st.zeta.iter().any(|z| !(z.is_finite() && *z >= 0.0)) {
            return Err(SolveError::BadRequest(
                "modal damping ratios must be given per mode, each ≥ 0".into(),
            ));
        }
        if omega.iter().any(|&w| w <= 0.0 || w.is_nan()) {
            return Err(SolveError::BadRequest("a structure carrying trains by its modes must be held against rigid motion: a mode has ω = 0".into()));
        }
        if !(1..=nm).contains(&st.coupled) {
            return Err(SolveError::BadRequest(format!(
                "{} coupled modes of {nm}",
                st.coupled
            )));
        }
        if !(dt.is_finite() && dt > 0.0) {
            return Err(SolveError::BadRequest(format!(
                "time step must be positive, found {dt}"
            )));
        }
        let (cc, kappa) = (
            (1.0 - p.alpha_f) * p.gamma * dt,
            (1.0 - p.alpha_f) * p.beta * dt * dt,
        );
        let c: Vec<f64> = omega
            .iter()
            .zip(st.zeta)
            .map(|(w, z)| 2.0 * z * w)
            .collect();
        let k: Vec<f64> = omega.iter().map(|w| w * w).collect();
        let h: Vec<f64> = c
            .iter()
            .zip(&k)
            .map(|(ci, ki)| (1.0 - p.alpha_m) + cc * ci + kappa * ki)
            .collect();
        let g = h.iter().map(|hj| kappa / hj).collect();
        let zeros = |len| vec![0.0; len];
        Ok(Self {
            phi: st.modes.shapes.as_ref(),
            c,
            k,
            h,
            p,
            dt,
            g,
            q: zeros(nm),
            qd: zeros(nm),
            qdd: zeros(nm),
            load_old: zeros(nm),
            load_new: zeros(nm),
            rhs: zeros(nm),
            q_f: zeros(nm),
            qd_f: zeros(nm),
            f: zeros(n),
            u: zeros(n),
            v: zeros(n),
            a: zeros(n),
            coupled: st.coupled,
            largest: [0.0; 4],
            contacts: ModalContacts {
                rows: Mat::zeros(nc, nm),
                w0: zeros(nc),
                s: Mat::zeros(nc, nc),
                forces: zeros(nc),
            },
        })
    }

    /// The static equilibrium at t = 0 of the retained modes with the subsystem under
    /// f(0): q = Ω⁻²(φᵀf − Rᵀ P), with P from the subsystem's equilibrium against the
    /// rail at w₀ = R Ω⁻² φᵀ f and the flexibility R Ω⁻² Rᵀ; q̈ from the equation.
    fn start(
        &mut self,
        loads: &mut dyn LoadHistory,
        cp: &mut dyn PointCoupling,
    ) -> Result<(), TransientError> {
        loads.load_into(0.0, &mut self.f);
        project(self.phi, &self.f, &mut self.load_old);
        self.contacts.rows_at(cp, self.phi, 0.0);
        let compliance: Vec<f64> = self.k.iter().map(|k| 1.0 / k).collect();
        let q: Vec<f64> = self
            .load_old
            .iter()
            .zip(&compliance)
            .map(|(l, g)| l * g)
            .collect();
        let k = &mut self.contacts;
        k.flexibility(self.coupled, &q, &compliance);
        cp.equilibrate(&k.w0, k.s.as_ref(), &mut k.forces)
            .map_err(SolveError::BadRequest)?;
        let mut net = self.load_old.clone();
        self.contacts.subtract_from(&mut net);
        for j in 0..self.q.len() {
            self.q[j] = net[j] * compliance[j];
            self.qdd[j] = net[j] - self.k[j] * self.q[j];
        }
        cp.prepare(self.p, self.dt)
            .map_err(SolveError::BadRequest)?;
        Ok(())
    }

    /// Step `step` to time t: the balance at t_f = t − αfΔt, the subsystem's try against
    /// the modal flexibility, a_{n+1}, the Newmark updates and the subsystem's commit.
    fn step(
        &mut self,
        step: usize,
        t: f64,
        loads: &mut dyn LoadHistory,
        cp: &mut dyn PointCoupling,
    ) -> Result<(), TransientError> {
        let (p, dt) = (self.p, self.dt);
        let t_f = t - p.alpha_f * dt;
        loads.load_into(t, &mut self.f);
        project(self.phi, &self.f, &mut self.load_new);
        for j in 0..self.q.len() {
            (self.q_f[j], self.qd_f[j]) =
                p.predict_balance(dt, (self.q[j], self.qd[j], self.qdd[j]));
            let load = (1.0 - p.alpha_f) * self.load_new[j] + p.alpha_f * self.load_old[j];
            self.rhs[j] =
                load - p.alpha_m * self.qdd[j] - self.c[j] * self.qd_f[j] - self.k[j] * self.q_f[j];
        }
        self.contacts.rows_at(cp, self.phi, t_f);
        // the free state at the balance point, q̃_f + κ h⁻¹ rhs, into q_f
        for j in 0..self.q.len() {
            self.q_f[j] += self.g[j] * self.rhs[j];
        }
        let k = &mut self.contacts;
        k.flexibility(self.coupled, &self.q_f, &self.g);
        let coupling = |m: String| TransientError::Coupling {
            step,
            time: t,
            message: m,
        };
        cp.try_step(step, t_f, &k.w0, k.s.as_ref(), &mut k.forces)
            .map_err(coupling)?;
        k.subtract_from(&mut self.rhs);
        for j in 0..self.q.len() {
            let a1 = self.rhs[j] / self.h[j];
            let (du, dv) = p.increments(dt, (self.qd[j], self.qdd[j], a1));
            self.q[j] += du;
            self.qd[j] += dv;
            self.qdd[j] = a1;
        }
        if !self
            .q
            .iter()
            .chain(&self.qd)
            .chain(&self.qdd)
            .all(|x| x.is_finite())
        {
            return Err(TransientError::NotFinite { step, time: t });
        }
        self.track_largest();
        cp.commit(step).map_err(coupling)?;
        std::mem::swap(&mut self.load_old, &mut self.load_new);
        Ok(())
    }

    /// The norms of the coupled and the estimating modes' q and q̈ into `largest`.
    fn track_largest(&mut self) {
        let c = self.coupled;
        let norm = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>().sqrt();
        let now = [
            norm(&self.q[..c]),
            norm(&self.q[c..]),
            norm(&self.qdd[..c]),
            norm(&self.qdd[c..]),
        ];
        for (l, n) in self.largest.iter_mut().zip(now) {
            *l = l.max(n);
        }
    }

    /// u = Φq, v = Φq̇, a = Φq̈ of the coupled modes to the observer.
    fn observe(
        &mut self,
        step: usize,
        t: f64,
        obs: &mut dyn StepObserver,
    ) -> Result<(), TransientError> {
        for (x, y) in [
            (&mut self.u, &self.q),
            (&mut self.v, &self.qd),
            (&mut self.a, &self.qdd),
        ] {
            x.fill(0.0);
            for (j, yj) in y[..self.coupled].iter().enumerate() {
                x.iter_mut()
                    .zip(column(self.phi, j))
                    .for_each(|(xi, pij)| *xi += pij * yj);
            }
        }
        obs.observe(step, t, &self.u, &self.v, &self.a)
            .map_err(|message| TransientError::Output {
                step,
                time: t,
                message,
            })
    }
}

impl ModalContacts {
    /// The rows r_c = N_c Φ at time t.
    fn rows_at(&mut self, cp: &dyn PointCoupling, phi: MatRef<'_, f64>, t: f64) {
        for c in 0..self.rows.nrows() {
            let site: Site = cp.site(c, t);
            for j in 0..self.rows.ncols() {
                self.rows[(c, j)] = site.entries().map(|(e, w)| w * phi[(e, j)]).sum();
            }
        }
    }

    /// w₀_c = r_c x and S_cd = Σ_j r_cj r_dj g_j (symmetric) over the first `coupled`
    /// modes.
    fn flexibility(&mut self, coupled: usize, x: &[f64], g: &[f64]) {
        let rows = &self.rows;
        for c in 0..rows.nrows() {
            self.w0[c] = (0..coupled).map(|j| rows[(c, j)] * x[j]).sum();
            for d in c..rows.nrows() {
                let v = (0..coupled)
                    .map(|j| rows[(c, j)] * rows[(d, j)] * g[j])
                    .sum();
                self.s[(c, d)] = v;
                self.s[(d, c)] = v;
            }
        }
    }

    /// `out_j −= Σ_c r_cj P_c`: the contact loads in modal space.
    fn subtract_from(&self, out: &mut [f64]) {
        for (c, pc) in self.forces.iter().enumerate() {
            for (j, o) in out.iter_mut().enumerate() {
                *o -= self.rows[(c, j)] * pc;
            }
        }
    }
}

/// Column j of Φ (column-major, as [`Modes`] holds it).
fn column(phi: MatRef<'_, f64>, j: usize) -> &[f64] {
    phi.col(j)
        .try_as_col_major()
        .expect("mode shapes are stored by column")
        .as_slice()
}

/// The modal loads φ_jᵀ f into `out`.
fn project(phi: MatRef<'_, f64>, f: &[f64], out: &mut [f64]) {
    for (j, pj) in out.iter_mut().enumerate() {
        *pj = column(phi, j).iter().zip(f).map(|(a, b)| a * b).sum();
    }
}
