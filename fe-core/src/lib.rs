//! # fe-core: the finite-element core of vbi
//!
//! Nodes, degrees of freedom (DOFs) and their numbering, the [`Element`] trait that every
//! element implements, sparse assembly into faer matrices with a pattern built once
//! ([`Assembler`]), boundary conditions (fixed DOFs eliminated) and nodal loads.
//!
//! Conventions (whole project): 2D structures in the x–z plane, x along the track, z up.
//! DOFs per node: `Ux` (m), `Uz` (m), `Ry` (rad, positive from z towards x, i.e. θ = dw/dx).
//! SI units throughout: N, m, kg, s.

mod alpha;
mod assembly;
mod dof;
mod dof_map;
mod element;
mod error;
mod model;
mod state;

pub use alpha::AlphaParams;
pub use assembly::{Assembler, Coeffs, SpMat};
pub use dof::{Dof, NodeDof, NodeId};
pub use dof_map::DofMap;
pub use element::{linear_internal_force, Element, ElementState, MAX_LOCAL_DOFS};
pub use error::FeError;
pub use model::{Model, NodalLoad, Node};
pub use state::{Snapshot, StateReader, StateWriter};
