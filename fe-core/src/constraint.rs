//! Linear multi-point constraints applied by exact elimination.
//!
//! A constraint makes one DOF, the slave, a fixed combination of others, its masters:
//! u_s = Σ_j c_j u_j. The model's displacements are then u = T û over the retained DOFs
//! û, and every element sees its own DOFs through T: K̂_e = T_eᵀ K_e T_e,
//! M̂_e = T_eᵀ M_e T_e, Ĉ_e = T_eᵀ C_e T_e, f̂_e = T_eᵀ f_e(T_e û) (Cook, Malkus, Plesha
//! and Witt 2002, §9.2, "transformation equations"; the master–slave elimination of
//! OpenSees' `Transformation` handler). Nothing is added as a penalty: the constrained
//! system is the exact one, with no stiffness to choose and no conditioning lost.
//!
//! [`apply`] resolves the constraints (a master that is itself a slave is replaced by its
//! own masters), checks them (a DOF made a slave twice, a slave that a support holds, a
//! cycle of constraints) and wraps each element that touches a slave in a
//! [`Constrained`] element over its masters. [`crate::DofMap`] then numbers the retained
//! DOFs and reads a slave's value through its masters ([`crate::DofMap::terms`]); a load
//! on a slave goes to its masters with the same weights (virtual work).
//!
//! Two constraints that all structural codes give:
//! * equal DOF ([`equal_dof`]): u_s = u_m on the named DOFs;
//! * rigid link ([`rigid_link`]): u_s = u_m + θ_m × (x_s − x_m), θ_s = θ_m, with the
//!   right-hand rotation vector θ = (R_x, −R_y, R_z) of vbi's DOFs ([`crate::Dof`]).

use crate::{Dof, Element, ElementState, FeError, Model, NodeDof, NodeId, MAX_LOCAL_DOFS};
use faer::MatMut;
use std::collections::HashMap;

/// One constraint u_s = Σ c_j u_j.
#[derive(Clone, Debug, PartialEq)]
pub struct Constraint {
    /// The slave DOF.
    pub slave: NodeDof,
    /// Its masters and their weights c_j.
    pub masters: Vec<(NodeDof, f64)>,
    /// What the constraint came from (an index the caller names in its errors).
    pub origin: usize,
}

/// u_s = u_m on each of `dofs` (equal-DOF constraint).
pub fn equal_dof(master: NodeId, slave: NodeId, dofs: &[Dof], origin: usize) -> Vec<Constraint> {
    dofs.iter()
        .map(|&d| Constraint {
            slave: NodeDof::new(slave, d),
            masters: vec![(NodeDof::new(master, d), 1.0)],
            origin,
        })
        .collect()
}

/// The signs that turn vbi's rotation DOFs (R_x, R_y, R_z) into the right-hand rotation
/// vector θ = (R_x, −R_y, R_z).
const ROTATION_SIGN: [f64; 3] = [1.0, -1.0, 1.0];
const TRANSLATIONS: [Dof; 3] = [Dof::Ux, Dof::Uy, Dof::Uz];
const ROTATIONS: [Dof; 3] = [Dof::Rx, Dof::Ry, Dof::Rz];

/// The rigid link from `master` (at x_m) to `slave` (at x_s) on the six DOFs (m):
/// u_s = u_m + θ_m × r with r = x_s − x_m, θ_s = θ_m (module docs). Terms with a zero
/// arm are left out, so a link in the x–z plane ties only u_x, u_z, r_y.
pub fn rigid_link(
    (master, xm): (NodeId, [f64; 3]),
    (slave, xs): (NodeId, [f64; 3]),
    origin: usize,
) -> Vec<Constraint> {
    let r = [xs[0] - xm[0], xs[1] - xm[1], xs[2] - xm[2]];
    let mut out = Vec::new();
    for (c, &d) in TRANSLATIONS.iter().enumerate() {
        let mut masters = vec![(NodeDof::new(master, d), 1.0)];
        // (θ × r)_c = θ_k r_m − θ_m r_k for (c, k, m) cyclic
        let (k, m) = ((c + 1) % 3, (c + 2) % 3);
        for (rot, arm) in [(k, r[m]), (m, -r[k])] {
            if arm != 0.0 {
                masters.push((
                    NodeDof::new(master, ROTATIONS[rot]),
                    ROTATION_SIGN[rot] * arm,
                ));
            }
        }
        out.push(Constraint {
            slave: NodeDof::new(slave, d),
            masters,
            origin,
        });
    }
    out.extend(equal_dof(master, slave, &ROTATIONS, origin));
    out
}

/// The constraints of a set of homogeneous relations Σ_j a_ij u_j = 0 (a skewed support
/// holding one direction, a bearing fixed in its own axes): Gaussian elimination with
/// the largest pivot among the DOFs that `may_be_slave` allows makes one DOF of each
/// relation its slave. `None` when a relation has no admissible pivot left (it names
/// only protected DOFs, or repeats the others).
pub fn from_relations(
    relations: &[Vec<(NodeDof, f64)>],
    may_be_slave: impl Fn(NodeDof) -> bool,
    origin: usize,
) -> Option<Vec<Constraint>> {
    let mut rows: Vec<HashMap<NodeDof, f64>> = relations
        .iter()
        .map(|r| {
            let mut m = HashMap::new();
            for &(d, a) in r {
                *m.entry(d).or_insert(0.0) += a;
            }
            m
        })
        .collect();
    let mut pivots = Vec::new();
    for i in 0..rows.len() {
        let scale = rows[i].values().fold(0.0f64, |s, a| s.max(a.abs()));
        let (&slave, &p) = rows[i]
            .iter()
            .filter(|(d, a)| may_be_slave(**d) && a.abs() > 1e-12 * scale)
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()).then(b.0.cmp(a.0)))?;
        let pivot_row = rows[i].clone();
        for row in rows.iter_mut().skip(i + 1) {
            if let Some(f) = row.get(&slave).copied() {
                for (d, a) in &pivot_row {
                    *row.entry(*d).or_insert(0.0) -= f / p * a;
                }
                row.remove(&slave);
            }
        }
        pivots.push((slave, p, pivot_row));
    }
    // back-substitution is left to `apply`: a slave among a later row's masters is
    // resolved there like any chain of constraints
    let mut out: Vec<Constraint> = pivots
        .into_iter()
        .map(|(slave, p, row)| {
            let mut masters: Vec<(NodeDof, f64)> = row
                .into_iter()
                .filter(|(d, _)| *d != slave)
                .map(|(d, a)| (d, -a / p))
                .filter(|(_, c)| *c != 0.0)
                .collect();
            masters.sort_by_key(|a| a.0);
            Constraint {
                slave,
                masters,
                origin,
            }
        })
        .collect();
    out.sort_by_key(|a| a.slave);
    Some(out)
}

/// Why a model's constraints cannot be applied.
#[derive(Clone, Debug, PartialEq)]
pub enum ConstraintError {
    /// The DOF is the slave of two constraints (their origins).
    SlaveTwice(NodeDof, usize, usize),
    /// A support holds the slave of this constraint.
    SlaveHeld(NodeDof, usize),
    /// The constraints form a cycle through this DOF (an origin on it).
    Cycle(NodeDof, usize),
    /// The element would reach more DOFs than an element may have.
    TooManyDofs(usize),
}

impl std::fmt::Display for ConstraintError {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self {
            Self::SlaveTwice(d, a, b) => {
                write!(f, "{d:?} is the slave of constraints {a} and {b}")
            }
            Self::SlaveHeld(d, o) => write!(
                f,
                "{d:?} is held by a support and the slave of constraint {o}"
            ),
            Self::Cycle(d, o) => write!(f, "constraint {o} makes {d:?} depend on itself"),
            Self::TooManyDofs(e) => write!(
                f,
                "element {e} reaches more than {} DOFs through its constraints",
                MAX_LOCAL_DOFS
            ),
        }
    }
}

impl From<ConstraintError> for FeError {
    fn from(e: ConstraintError) -> Self {
        FeError::BadParameter(e.to_string())
    }
}

/// Resolves the constraints, each slave over retained DOFs only, and wraps the elements
/// that touch a slave (module docs). `model.constraints` then holds the resolved ones,
/// which [`crate::DofMap::build`] reads. Idempotent: a model applied twice is unchanged.
pub fn apply(model: &mut Model) -> Result<(), ConstraintError> {
    let fixed: std::collections::HashSet<NodeDof> = model.fixed.iter().copied().collect();
    check(&model.constraints, &fixed)?;
    let by_slave = slaves_of(&model.constraints)?;
    let mut resolved: Vec<Option<Vec<(NodeDof, f64)>>> = vec![None; model.constraints.len()];
    for i in 0..model.constraints.len() {
        resolve(
            &model.constraints,
            &by_slave,
            i,
            &mut resolved,
            &mut Vec::new(),
        )?;
    }
    for (c, r) in model.constraints.iter_mut().zip(resolved) {
        c.masters = r.expect("every constraint resolved");
    }
    // a slave that no element uses constrains nothing (a rigid link's out-of-plane rows
    // in a plane model)
    let used: std::collections::HashSet<NodeDof> = model
        .elements
        .iter()
        .flat_map(|e| e.dofs().iter().copied())
        .collect();
    model.constraints.retain(|c| used.contains(&c.slave));
    let slaves: HashMap<NodeDof, &[(NodeDof, f64)]> = model
        .constraints
        .iter()
        .map(|c| (c.slave, c.masters.as_slice()))
        .collect();
    let elements = std::mem::take(&mut model.elements);
    for (ie, e) in elements.into_iter().enumerate() {
        if e.dofs().iter().any(|d| slaves.contains_key(d)) {
            let c = Constrained::new(e, &slaves);
            if c.dofs.len() > MAX_LOCAL_DOFS {
                return Err(ConstraintError::TooManyDofs(ie));
            }
            model.elements.push(Box::new(c));
        } else {
            model.elements.push(e);
        }
    }
    Ok(())
}

/// Checks a set of constraints against each other and the `fixed` DOFs: no DOF the slave
/// of two, no slave held, no cycle.
pub fn check(
    constraints: &[Constraint],
    fixed: &std::collections::HashSet<NodeDof>,
) -> Result<(), ConstraintError> {
    let by_slave = slaves_of(constraints)?;
    if let Some(c) = constraints.iter().find(|c| fixed.contains(&c.slave)) {
        return Err(ConstraintError::SlaveHeld(c.slave, c.origin));
    }
    let mut resolved = vec![None; constraints.len()];
    for i in 0..constraints.len() {
        resolve(constraints, &by_slave, i, &mut resolved, &mut Vec::new())?;
    }
    Ok(())
}

/// The constraint of each slave; a DOF that is the slave of two is an error.
fn slaves_of(constraints: &[Constraint]) -> Result<HashMap<NodeDof, usize>, ConstraintError> {
    let mut by_slave: HashMap<NodeDof, usize> = HashMap::new();
    for (i, c) in constraints.iter().enumerate() {
        if let Some(&j) = by_slave.get(&c.slave) {
            let o = &constraints[j];
            return Err(ConstraintError::SlaveTwice(c.slave, o.origin, c.origin));
        }
        by_slave.insert(c.slave, i);
    }
    Ok(by_slave)
}

/// The masters of constraint `i` over retained DOFs, substituting masters that are
/// slaves (depth first; `path` holds the constraints being resolved).
fn resolve(
    cs: &[Constraint],
    by_slave: &HashMap<NodeDof, usize>,
    i: usize,
    done: &mut [Option<Vec<(NodeDof, f64)>>],
    path: &mut Vec<usize>,
) -> Result<(), ConstraintError> {
    if done[i].is_some() {
        return Ok(());
    }
    if path.contains(&i) {
        return Err(ConstraintError::Cycle(cs[i].slave, cs[i].origin));
    }
    path.push(i);
    let mut terms: Vec<(NodeDof, f64)> = Vec::new();
    for &(m, c) in &cs[i].masters {
        match by_slave.get(&m) {
            Some(&j) => {
                resolve(cs, by_slave, j, done, path)?;
                let sub = done[j].clone().expect("resolved above");
                terms.extend(sub.into_iter().map(|(d, w)| (d, c * w)));
            }
            None => terms.push((m, c)),
        }
    }
    path.pop();
    terms.sort_by_key(|a| a.0);
    let mut merged: Vec<(NodeDof, f64)> = Vec::new();
    for (d, w) in terms {
        match merged.last_mut() {
            Some(last) if last.0 == d => last.1 += w,
            _ => merged.push((d, w)),
        }
    }
    done[i] = Some(merged);
    Ok(())
}

/// An element seen through the constraints: its DOFs are its own retained DOFs and the
/// masters of its slaves, u_e = T û_e (module docs).
#[derive(Debug)]
pub struct Constrained {
    inner: Box<dyn Element>,
    dofs: Vec<NodeDof>,
    /// T (n_inner × n) by rows: row i lists (column, weight).
    t: Vec<Vec<(usize, f64)>>,
}

impl Constrained {
    fn new(inner: Box<dyn Element>, slaves: &HashMap<NodeDof, &[(NodeDof, f64)]>) -> Self {
        let mut dofs: Vec<NodeDof> = Vec::new();
        let col = |d: NodeDof, dofs: &mut Vec<NodeDof>| match dofs.iter().position(|x| *x == d) {
            Some(j) => j,
            None => {
                dofs.push(d);
                dofs.len() - 1
            }
        };
        let t = inner
            .dofs()
            .iter()
            .map(|d| match slaves.get(d) {
                Some(ms) => ms.iter().map(|&(m, w)| (col(m, &mut dofs), w)).collect(),
                None => vec![(col(*d, &mut dofs), 1.0)],
            })
            .collect();
        Self { inner, dofs, t }
    }

    /// The element inside.
    pub fn inner(&self) -> &dyn Element {
        self.inner.as_ref()
    }

    /// Tᵀ A T of an inner matrix written by `fill` (stack scratch).
    fn congruence(&self, fill: impl FnOnce(MatMut<'_, f64>), mut out: MatMut<'_, f64>) {
        let ni = self.t.len();
        let mut a = [0.0; MAX_LOCAL_DOFS * MAX_LOCAL_DOFS];
        fill(MatMut::from_column_major_slice_mut(
            &mut a[..ni * ni],
            ni,
            ni,
        ));
        for (i, ti) in self.t.iter().enumerate() {
            for (j, tj) in self.t.iter().enumerate() {
                let v = a[i + j * ni];
                if v == 0.0 {
                    continue;
                }
                for &(p, wp) in ti {
                    for &(q, wq) in tj {
                        out[(p, q)] += wp * v * wq;
                    }
                }
            }
        }
    }

    /// u_e = T û of the element's own DOFs (stack scratch).
    fn expand(&self, x: &[f64]) -> [f64; MAX_LOCAL_DOFS] {
        let mut out = [0.0; MAX_LOCAL_DOFS];
        for (o, row) in out.iter_mut().zip(&self.t) {
            *o = row.iter().map(|&(j, w)| w * x[j]).sum();
        }
        out
    }
}

impl Element for Constrained {
    fn kind(&self) -> &'static str {
        self.inner.kind()
    }
    fn dofs(&self) -> &[NodeDof] {
        &self.dofs
    }
    fn stiffness(&self, out: MatMut<'_, f64>) {
        self.congruence(|m| self.inner.stiffness(m), out);
    }
    fn mass(&self, out: MatMut<'_, f64>) {
        self.congruence(|m| self.inner.mass(m), out);
    }
    fn damping(&self, out: MatMut<'_, f64>) {
        self.congruence(|m| self.inner.damping(m), out);
    }
    fn internal_force(&self, s: &ElementState, out: &mut [f64]) {
        let (u, v) = (self.expand(s.u), self.expand(s.v));
        let ni = self.t.len();
        let mut f = [0.0; MAX_LOCAL_DOFS];
        let inner = ElementState {
            u: &u[..ni],
            v: &v[..ni],
            t: s.t,
        };
        self.inner.internal_force(&inner, &mut f[..ni]);
        out[..self.dofs.len()].fill(0.0);
        for (row, fi) in self.t.iter().zip(&f) {
            for &(j, w) in row {
                out[j] += w * fi;
            }
        }
    }
    fn tangent(&self, s: &ElementState, out: MatMut<'_, f64>) {
        let (u, v) = (self.expand(s.u), self.expand(s.v));
        let ni = self.t.len();
        let inner = ElementState {
            u: &u[..ni],
            v: &v[..ni],
            t: s.t,
        };
        self.congruence(|m| self.inner.tangent(&inner, m), out);
    }
    fn is_linear(&self) -> bool {
        self.inner.is_linear()
    }
}
