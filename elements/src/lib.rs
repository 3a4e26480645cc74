//! # elements: the finite elements of vbi
//!
//! * [`BeamEB2d`]: 2-node Euler–Bernoulli beam in bending (cubic Hermite), consistent or
//!   lumped (HRZ) mass.
//! * [`BeamEB3d`]: 2-node spatial Euler–Bernoulli beam (axial, torsion, bending in both
//!   planes) along x.
//! * [`ElasticLayer`]: a distributed Winkler/Kelvin–Voigt layer (k, c per unit length)
//!   joining a segment of one beam to the facing segment of another, integrated with the
//!   beams' Hermite shape functions.
//! * [`SpringDamper`]: discrete spring–dashpot, node–node or node–ground, on any DOF
//!   (translational or rotational).
//! * [`PointMass`]: a concentrated mass with optional rotary inertia.
//!
//! The plane elements use `Uz` (m, up) and `Ry` (rad, θ = dw/dx); the spatial beam and
//! the lateral and rocking layers add `Ux`, `Uy`, `Rx` and `Rz` (see [`fe_core::Dof`]).

pub mod beam_eb2d;
pub mod beam_eb3d;
pub mod hermite;
pub mod layer;
pub mod point_mass;
pub mod spring_damper;

pub use beam_eb2d::{BeamEB2d, MassKind};
pub use beam_eb3d::{BeamEB3d, Section3d};
pub use layer::{ElasticLayer, LayerAction};
pub use point_mass::PointMass;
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
