//! # elements: the finite elements of vbi
//!
//! * [`Beam2d`]: 2-node beam in bending, Euler–Bernoulli (cubic Hermite) or Timoshenko
//!   (interdependent interpolation, [`Bending`]), consistent or lumped (HRZ) mass.
//! * [`Beam3d`]: 2-node spatial beam (axial, torsion, bending in both planes) along x,
//!   each bending plane Euler–Bernoulli or Timoshenko.
//! * [`LineShape`] and [`LineElement`]: how a beam element answers for its
//!   interpolation, consistent loads and section forces (loads, probes, wheels, layers
//!   and output ask it rather than calling shape functions themselves).
//! * [`ElasticLayer`]: a distributed Winkler/Kelvin–Voigt layer (k, c per unit length)
//!   joining a segment of one beam to the facing segment of another, integrated with the
//!   two beams' own deflection functions.
//! * [`SpringDamper`]: discrete spring–dashpot, node–node or node–ground, on any DOF
//!   (translational or rotational).
//! * [`PointMass`]: a concentrated mass with optional rotary inertia.
//! * [`BeamRails`]: beam lines as the rails of a track ([`fe_core::coupling::Track`]).
//!
//! The plane elements use `Uz` (m, up) and `Ry` (rad, θ = dw/dx); the spatial beam and
//! the lateral and rocking layers add `Ux`, `Uy`, `Rx` and `Rz` (see [`fe_core::Dof`]).

pub mod beam2d;
pub mod beam3d;
pub mod bending;
pub mod hermite;
pub mod layer;
pub mod line;
pub mod point_mass;
pub mod rails;
pub mod spring_damper;

pub use beam2d::{Beam2d, MassKind};
pub use beam3d::{Beam3d, Section3d};
pub use bending::{Bending, Shear};
pub use layer::{ElasticLayer, LayerAction, LayerHandle, LayerOverlap};
pub use line::{LineElement, LineShape, Plane};
pub use point_mass::PointMass;
pub use rails::{BeamRails, PlaneEqs};
pub use spring_damper::SpringDamper;

#[cfg(test)]
pub(crate) mod test_util {
    use faer::Mat;
    use fe_core::Element;

    /// Dense copies of an element's K, M, C.
    pub fn matrices(e: &dyn Element) -> (Mat<f64>, Mat<f64>, Mat<f64>) {
        let n = e.dofs().len();
        let (mut k, mut m, mut c) = (Mat::zeros(n, n), Mat::zeros(n, n), Mat::zeros(n, n));
        e.stiffness(k.as_mut());
        e.mass(m.as_mut());
        e.damping(c.as_mut());
        (k, m, c)
    }

    /// max |A - Aᵀ| / max |A|.
    pub fn asymmetry(a: &Mat<f64>) -> f64 {
        let n = a.nrows();
        let mut d: f64 = 0.0;
        let mut s: f64 = 0.0;
        for i in 0..n {
            for j in 0..n {
                d = d.max((a[(i, j)] - a[(j, i)]).abs());
                s = s.max(a[(i, j)].abs());
            }
        }
        d / s
    }
}
