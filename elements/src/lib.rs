//! # elements: the finite elements of vbi
//!
//! * [`Beam2d`]: 2-node beam in bending, Euler–Bernoulli (cubic Hermite) or Timoshenko
//!   (interdependent interpolation, [`Bending`]), consistent or lumped (HRZ) mass.
//! * [`Beam3d`]: 2-node spatial beam (axial, torsion, bending in both planes) along x,
//!   each bending plane Euler–Bernoulli or Timoshenko.
//! * [`Frame3d`]: the spatial beam in any direction (local axes from an orientation
//!   vector, [`Axes`]), with end releases ([`Releases`]) and a plane (x–z) form.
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
pub mod frame;
pub mod hermite;
pub mod layer;
pub mod line;
pub mod point_mass;
pub mod rails;
pub mod spring_damper;

pub use beam2d::{Beam2d, MassKind};
pub use beam3d::{Beam3d, Section3d};
pub use bending::{Bending, Shear};
pub use frame::{Axes, AxesError, Frame3d, Releases};
pub use layer::{ElasticLayer, LayerAction, LayerHandle, LayerOverlap};
pub use line::{LineElement, LineShape, Plane};
pub use point_mass::PointMass;
pub use rails::{BeamRails, PlaneEqs};
pub use spring_damper::SpringDamper;

#[cfg(test)]
pub(crate) mod test_util {
    use faer::Mat;
    use fe_core::Element;

    /// The spatial section of the beam and frame tests: EA, EI of each plane, GJ, ρA,
    /// ρI_p (Euler–Bernoulli planes).
    pub const SECTION_3D: crate::Section3d = crate::Section3d {
        ea: 1.6e9,
        vertical: crate::Bending {
            ei: 6.4e6,
            shear: None,
        },
        lateral: crate::Bending {
            ei: 1.0e6,
            shear: None,
        },
        gj: 2.0e5,
        mass_per_length: 60.0,
        polar_inertia: 0.05,
    };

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

#[cfg(test)]
mod deformation_forces {
    //! The beams' stiffness forces from their deformations (fe_core::DeformationForces)
    //! against the assembled product (issue 26).
    use super::*;
    use fe_core::{Assembler, Coeffs, DeformationForces, DofMap, Model, NodeDof};

    /// A plane chain of 40 elements of 1/128 m (every other one Timoshenko) held in w at
    /// its middle, and a spatial chain of 3 elements of 1/4 m.
    fn models() -> Vec<Model> {
        // dyadic lengths: a rigid motion with dyadic values is then exact at the nodes
        let (h, ei) = (1.0 / 128.0, 4e6);
        let mut plane = Model::default();
        let nodes: Vec<_> = (0..=40)
            .map(|i| plane.add_node(i as f64 * h, 0.0))
            .collect();
        for (i, w) in nodes.windows(2).enumerate() {
            let shear = (i % 2 == 1).then_some(Shear {
                gas: 1e9,
                rotary_inertia: 0.1,
            });
            let b = Bending { ei, shear };
            plane.add_element(Box::new(Beam2d::new(
                w[0],
                w[1],
                h,
                b,
                100.0,
                MassKind::Consistent,
            )));
        }
        plane.fixed.push(NodeDof::new(nodes[20], fe_core::Dof::Uz));
        let mut space = Model::default();
        let nodes: Vec<_> = (0..4)
            .map(|i| space.add_node(i as f64 * 0.25, 0.0))
            .collect();
        let section = Section3d {
            ea: 1.6e9,
            vertical: Bending::euler_bernoulli(6.4e6),
            lateral: Bending::euler_bernoulli(1e6),
            gj: 2e5,
            mass_per_length: 60.0,
            polar_inertia: 0.05,
        };
        for w in nodes.windows(2) {
            space.add_element(Box::new(Beam3d::new(
                w[0],
                w[1],
                0.25,
                section,
                MassKind::Consistent,
            )));
        }
        vec![plane, space]
    }

    #[test]
    fn the_forces_from_deformations_are_k_u_and_exactly_zero_for_a_rigid_motion() {
        for model in models() {
            let dofs = DofMap::build(&model).unwrap();
            let asm = Assembler::new(&model, &dofs).unwrap();
            let k = asm.assemble(&model, Coeffs::STIFFNESS);
            let forces = DeformationForces::new(&model, &asm);
            assert_eq!(forces.members().len(), model.elements.len());
            let rest =
                asm.assemble_without_stiffness_of(&model, Coeffs::STIFFNESS, forces.members());
            assert!(
                rest.val().iter().all(|v| *v == 0.0),
                "every element is a member"
            );
            let n = dofs.n_eq();
            let product = |x: &[f64]| {
                let mut y = vec![0.0; n];
                assembled_product(&k, x, &mut y);
                y
            };
            let elementwise = |x: &[f64]| {
                let mut y = vec![0.0; n];
                forces.add((x, x, 0.0), 1.0, &mut y);
                y
            };
            let misfit = |a: &[f64], b: &[f64]| {
                a.iter()
                    .zip(b)
                    .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
            };
            // values of order one: both are K u to the product's round-off
            let u: Vec<f64> = (0..n)
                .map(|i| ((i * 7919) % 1009) as f64 / 1009.0 - 0.5)
                .collect();
            let size = k.val().iter().fold(0.0f64, |m, v| m.max(v.abs()));
            assert!(misfit(&product(&u), &elementwise(&u)) < 1e-13 * size);
            // a rigid motion (w = (x − x_held)/16 through the held node, v = x/16, both
            // slopes 1/16, a translation along x, a twist) with exact values: the forces
            // from the deformations are exactly zero (the assembled product's are its
            // round-off ε Σ|K_ij||u_j|, unless K's entries are exact too, as here)
            let held = model.nodes[model.fixed.first().map_or(0, |d| d.node.0)].x;
            let rigid: Vec<f64> = dofs
                .dofs()
                .iter()
                .map(|nd| match nd.dof {
                    fe_core::Dof::Uz => (model.nodes[nd.node.0].x - held) / 16.0,
                    fe_core::Dof::Uy => model.nodes[nd.node.0].x / 16.0,
                    _ => 1.0 / 16.0,
                })
                .collect();
            assert!(elementwise(&rigid).iter().all(|f| *f == 0.0));
        }
    }

    /// y += K x.
    fn assembled_product(k: &fe_core::SpMat, x: &[f64], y: &mut [f64]) {
        let pat = k.symbolic();
        let (cp, ri) = (pat.col_ptr(), pat.row_idx());
        for j in 0..pat.ncols() {
            for p in cp[j]..cp[j + 1] {
                y[ri[p]] += k.val()[p] * x[j];
            }
        }
    }
}
