//! The model: nodes, elements, fixed DOFs and nodal loads.

use crate::{Element, FeError, NodeDof};

/// A node (m).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Node {
    /// Position along the track (m).
    pub x: f64,
    /// Lateral position (m), 0 in plane models.
    pub y: f64,
    /// Elevation (m), used for output geometry.
    pub z: f64,
}

/// A concentrated nodal load (N on a displacement DOF, N·m on a rotation).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct NodalLoad {
    /// Where it acts.
    pub dof: NodeDof,
    /// Its value, positive along the DOF (N or N·m).
    pub value: f64,
}

/// Everything that defines a structure: no equation numbers, no solver state.
#[derive(Debug, Default)]
pub struct Model {
    /// Nodes, indexed by [`crate::NodeId`].
    pub nodes: Vec<Node>,
    /// Elements, in assembly order.
    pub elements: Vec<Box<dyn Element>>,
    /// Fixed (eliminated) DOFs: homogeneous Dirichlet conditions.
    pub fixed: Vec<NodeDof>,
    /// Nodal loads (distributed loads arrive here as consistent nodal loads).
    pub loads: Vec<NodalLoad>,
    /// Linear constraints u_s = Σ c u_m, eliminated exactly ([`crate::constraint`]);
    /// after [`crate::constraint::apply`], each slave over retained DOFs only.
    pub constraints: Vec<crate::constraint::Constraint>,
}

impl Model {
    /// Adds a node and returns its id.
    pub fn add_node(&mut self, x: f64, z: f64) -> crate::NodeId {
        self.add_node_at(x, 0.0, z)
    }

    /// Adds a node at (x, y, z) and returns its id.
    pub fn add_node_at(&mut self, x: f64, y: f64, z: f64) -> crate::NodeId {
        self.nodes.push(Node { x, y, z });
        crate::NodeId(self.nodes.len() - 1)
    }

    /// Adds an element and returns its index.
    pub fn add_element(&mut self, e: Box<dyn Element>) -> usize {
        self.elements.push(e);
        self.elements.len() - 1
    }

    /// Checks that every element refers to existing nodes.
    pub fn check_nodes(&self) -> Result<(), FeError> {
        let n = self.nodes.len();
        for e in &self.elements {
            for d in e.dofs() {
                if d.node.0 >= n {
                    return Err(FeError::UnknownNode(d.node.0, n));
                }
            }
        }
        Ok(())
    }
}
