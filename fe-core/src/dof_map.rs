//! DOF numbering: which nodal DOFs are unknowns, and their equation numbers.

use crate::dof::ALL_DOFS;
use crate::{FeError, Model, NodeDof, NodeId};

const DOFS_PER_NODE: usize = ALL_DOFS.len();

/// Equation numbers of the free DOFs.
///
/// A DOF exists only if some element uses it; a fixed DOF is eliminated (homogeneous
/// Dirichlet condition); the slave of a constraint is eliminated by its masters
/// ([`crate::constraint`]: its value is Σ c u_m, [`DofMap::terms`]). Equations are numbered node by node in model order, and within a
/// node in the order Ux, Uy, Uz, Rx, Ry, Rz, so a mesh numbered along the track gives a banded matrix.
#[derive(Clone, Debug)]
pub struct DofMap {
    /// eq[node * 6 + dof.index()] = equation number, or usize::MAX when absent/fixed.
    eq: Vec<usize>,
    /// Which DOFs are used by elements (before elimination).
    used: Vec<bool>,
    /// The DOF of each equation.
    dofs: Vec<NodeDof>,
    /// slave[node * 6 + dof.index()] = index into `slave_terms`, or `u32::MAX`.
    slave: Vec<u32>,
    /// Each slave's (equation, weight) terms (fixed masters dropped).
    slave_terms: Vec<Vec<(usize, f64)>>,
}

/// The (equation, weight) terms of one DOF's value: one term of weight 1 for a free DOF,
/// its masters' for a slave, none for a fixed or unused DOF.
#[derive(Clone, Debug)]
pub enum Terms<'a> {
    /// A free DOF's equation (or none).
    One(Option<usize>),
    /// A slave's masters.
    Many(std::slice::Iter<'a, (usize, f64)>),
}

impl Iterator for Terms<'_> {
    type Item = (usize, f64);
    fn next(&mut self) -> Option<(usize, f64)> {
        match self {
            Terms::One(e) => e.take().map(|e| (e, 1.0)),
            Terms::Many(it) => it.next().copied(),
        }
    }
}

impl DofMap {
    /// Numbers the DOFs used by the model's elements, eliminating `model.fixed` and the
    /// slaves of `model.constraints` (which [`crate::constraint::apply`] has resolved).
    pub fn build(model: &Model) -> Result<Self, FeError> {
        model.check_nodes()?;
        let nn = model.nodes.len();
        let mut used = vec![false; nn * DOFS_PER_NODE];
        for e in &model.elements {
            for d in e.dofs() {
                used[d.node.0 * DOFS_PER_NODE + d.dof.index()] = true;
            }
        }
        let mut free = used.clone();
        for d in &model.fixed {
            if d.node.0 >= nn {
                return Err(FeError::UnknownNode(d.node.0, nn));
            }
            free[d.node.0 * DOFS_PER_NODE + d.dof.index()] = false;
        }
        let mut eq = vec![usize::MAX; nn * DOFS_PER_NODE];
        let mut dofs = Vec::new();
        for node in 0..nn {
            for dof in ALL_DOFS {
                let slot = node * DOFS_PER_NODE + dof.index();
                if free[slot] {
                    eq[slot] = dofs.len();
                    dofs.push(NodeDof::new(NodeId(node), dof));
                }
            }
        }
        if dofs.is_empty() {
            return Err(FeError::NoFreeDof);
        }
        let mut map = Self {
            eq,
            used,
            dofs,
            slave: vec![u32::MAX; nn * DOFS_PER_NODE],
            slave_terms: Vec::new(),
        };
        map.add_slaves(model)?;
        Ok(map)
    }

    /// Records each constraint's slave with its masters' equations; a master no element
    /// uses is an error (its value would be taken as 0).
    fn add_slaves(&mut self, model: &Model) -> Result<(), FeError> {
        for c in &model.constraints {
            let mut terms = Vec::with_capacity(c.masters.len());
            for &(m, w) in &c.masters {
                if !self.is_used(m) {
                    return Err(FeError::UnusedDof(m));
                }
                terms.extend(self.eq(m).map(|e| (e, w)));
            }
            let slot = c.slave.node.0 * DOFS_PER_NODE + c.slave.dof.index();
            if slot >= self.slave.len() {
                return Err(FeError::UnknownNode(c.slave.node.0, self.slave.len() / 6));
            }
            self.slave[slot] = self.slave_terms.len() as u32;
            self.used[slot] = true;
            self.slave_terms.push(terms);
        }
        Ok(())
    }

    /// The (equation, weight) terms of a DOF's value ([`Terms`]).
    pub fn terms(&self, d: NodeDof) -> Terms<'_> {
        let slot = d.node.0 * DOFS_PER_NODE + d.dof.index();
        match self.slave.get(slot) {
            Some(&k) if k != u32::MAX => Terms::Many(self.slave_terms[k as usize].iter()),
            _ => Terms::One(self.eq(d)),
        }
    }

    /// Whether the DOF is the slave of a constraint.
    pub fn is_slave(&self, d: NodeDof) -> bool {
        let slot = d.node.0 * DOFS_PER_NODE + d.dof.index();
        self.slave.get(slot).is_some_and(|&k| k != u32::MAX)
    }

    /// Adds a nodal force on `d` to the vector over equations `f`: on a slave, to its
    /// masters with the constraint's weights (virtual work, T ᵀ f).
    pub fn add_force(&self, f: &mut [f64], d: NodeDof, value: f64) {
        for (e, w) in self.terms(d) {
            f[e] += w * value;
        }
    }

    /// Equation number of a DOF, `None` if it is fixed, unused or a slave (read a slave
    /// through [`Self::terms`] or [`Self::value`]).
    pub fn eq(&self, d: NodeDof) -> Option<usize> {
        match self.eq.get(d.node.0 * DOFS_PER_NODE + d.dof.index()) {
            Some(&e) if e != usize::MAX => Some(e),
            _ => None,
        }
    }

    /// Whether some element uses the DOF (fixed or not), or it is a slave.
    pub fn is_used(&self, d: NodeDof) -> bool {
        self.used
            .get(d.node.0 * DOFS_PER_NODE + d.dof.index())
            .copied()
            .unwrap_or(false)
    }

    /// Number of equations (free DOFs).
    pub fn n_eq(&self) -> usize {
        self.dofs.len()
    }

    /// The DOF of each equation, in equation order.
    pub fn dofs(&self) -> &[NodeDof] {
        &self.dofs
    }

    /// Expands a vector over equations into a nodal value (0 for fixed or unused DOFs,
    /// Σ c x_m for a slave).
    pub fn value(&self, x: &[f64], d: NodeDof) -> f64 {
        self.terms(d).map(|(e, w)| w * x[e]).sum()
    }
}
