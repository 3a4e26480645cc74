//! # fe-core: the finite-element core of vbi
//!
//! Nodes, degrees of freedom (DOFs) and their numbering, the [`Element`] trait that every
//! element implements, sparse assembly into faer matrices with a pattern built once
//! ([`Assembler`]), boundary conditions (fixed DOFs eliminated), linear constraints
//! eliminated exactly ([`constraint`]) and nodal loads.
//!
//! Conventions (whole project): x along the track, y lateral (left), z up. Plane models
//! live in the x–z plane with DOFs `Ux`, `Uz` (m) and `Ry` (rad, θ = dw/dx); spatial
//! beams add `Uy` (m), `Rx` (twist, rad) and `Rz` (rad, dv/dx).
//! SI units throughout: N, m, kg, s.

mod alpha;
mod assembly;
pub mod constraint;
pub mod coupling;
mod deformation;
mod dof;
mod dof_map;
mod element;
mod error;
mod model;
pub mod reactions;
mod state;

pub use alpha::AlphaParams;
pub use assembly::{Assembler, Coeffs, SpMat};
pub use deformation::DeformationForces;
pub use dof::{Dof, NodeDof, NodeId, ALL_DOFS};
pub use dof_map::{DofMap, Terms};
pub use element::{
    linear_internal_force, Element, ElementState, RelativeDof, RigidMotion, MAX_LOCAL_DOFS,
};
pub use error::FeError;
pub use model::{Model, NodalLoad, Node};
pub use state::{Snapshot, StateReader, StateWriter};
