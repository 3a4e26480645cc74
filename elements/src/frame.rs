//! 2-node frame element in any direction: the spatial beam of [`Beam3d`] on its own
//! axes, rotated into the global ones, with end releases (hinges) and a plane form.
//!
//! **Local axes** ([`Axes`]): e₁ from node a to node b; e₃ the part of the orientation
//! vector v normal to e₁, e₃ = (v − (v·e₁)e₁)/|…|; e₂ = e₃ × e₁ (v lies in the local
//! x–z plane, as structural codes give it). Default v: global +z (up), or global +x for a
//! member within 10⁻⁹ rad of vertical. A member along +x with the default v has the
//! global axes as its own, so it is [`Beam3d`] bit for bit.
//!
//! **Rotations.** vbi's rotation DOFs are slopes in the planes of a line along x
//! ([`fe_core::Dof`]): R_x = θ_x, R_y = ∂w/∂x = −θ_y, R_z = ∂v/∂x = θ_z, with θ the
//! right-hand rotation vector. Locally the same holds on the member's axes. So with
//! S = diag(1, −1, 1) and R the rows e₁, e₂, e₃ (global components), a node's local DOFs
//! are u′ = R u and r′ = S R S r, and the element's matrices are K = Λᵀ K′ Λ,
//! M = Λᵀ M′ Λ with Λ = diag(R, SRS, R, SRS) (the congruence of any frame code,
//! Przemieniecki 1968, §6; McGuire, Gallagher and Ziemian 2000, §5.3).
//!
//! **Releases.** A released local DOF (a hinge for a moment, a slot for a force) is
//! condensed out of the member before the rotation: for each released r in turn,
//! K_ij ← K_ij − K_ir K_rj / K_rr and M ← Tᵀ M T with u_r = −Σ_j K_rj u_j / K_rr (the
//! static condensation, Guyan's for the mass; McGuire et al. 2000, §13.2); row and
//! column r are then zero, so the node's DOF takes no stiffness or mass from this member.
//!
//! **Plane form.** A member in a plane y = const whose local y is ±global y, with the DOFs
//! [u_x, u_z, r_y] per node: in-plane and out-of-plane actions decouple there, so the
//! plane element is the spatial one's in-plane rows and columns.

use crate::{Beam3d, MassKind, Section3d};
use faer::MatMut;
use fe_core::{Dof, Element, NodeDof, NodeId, RelativeDof, RigidMotion, ALL_DOFS};

/// A member's local axes: rows e₁ (along), e₂, e₃ in global components (module docs).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Axes {
    /// e₁, e₂, e₃.
    pub e: [[f64; 3]; 3],
    /// The member's length (m).
    pub length: f64,
}

/// Why a member's axes cannot be formed.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum AxesError {
    /// Its two ends coincide (within 10⁻¹² m).
    ZeroLength,
    /// The orientation vector is (nearly) parallel to the member.
    OrientationAlongMember,
}

impl std::fmt::Display for AxesError {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str(match self {
            AxesError::ZeroLength => "the member's two ends coincide",
            AxesError::OrientationAlongMember => {
                "the orientation vector is parallel to the member: give one in its local x–z plane"
            }
        })
    }
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn unit(a: [f64; 3]) -> ([f64; 3], f64) {
    let n = dot(a, a).sqrt();
    (a.map(|x| x / n), n)
}

impl Axes {
    /// The axes of a member from `a` to `b` (m) with the orientation vector `v` (module
    /// docs; `None` for the default).
    pub fn of_member(a: [f64; 3], b: [f64; 3], v: Option<[f64; 3]>) -> Result<Self, AxesError> {
        let (e1, length) = unit([b[0] - a[0], b[1] - a[1], b[2] - a[2]]);
        if length.is_nan() || length <= 1e-12 {
            return Err(AxesError::ZeroLength);
        }
        let vertical = (e1[0] * e1[0] + e1[1] * e1[1]).sqrt() < 1e-9;
        let v = v.unwrap_or(if vertical {
            [1.0, 0.0, 0.0]
        } else {
            [0.0, 0.0, 1.0]
        });
        let (v, nv) = unit(v);
        let along = dot(v, e1);
        let normal = [
            v[0] - along * e1[0],
            v[1] - along * e1[1],
            v[2] - along * e1[2],
        ];
        let (e3, n3) = unit(normal);
        if !(nv > 0.0 && n3 > 1e-9) {
            return Err(AxesError::OrientationAlongMember);
        }
        Ok(Self {
            e: [e1, cross(e3, e1), e3],
            length,
        })
    }

    /// The 3×3 rotation blocks of a node: translations R, rotations S R S.
    fn blocks(&self) -> [[[f64; 3]; 3]; 2] {
        let s = [1.0, -1.0, 1.0];
        let rot = std::array::from_fn(|i| std::array::from_fn(|j| s[i] * self.e[i][j] * s[j]));
        [self.e, rot]
    }

    /// Whether every axis is a signed global axis (entries 0 or ±1).
    fn is_aligned(&self) -> bool {
        self.e.iter().flatten().all(|&x| x == 0.0 || x.abs() == 1.0)
    }
}

/// The local DOFs a member may release at one end: indices in [u, v, w, φ, ψ_y, ψ_z].
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub struct Releases {
    /// Released at node a (local DOF order [u, v, w, φ, ψ_y, ψ_z]).
    pub a: [bool; 6],
    /// Released at node b.
    pub b: [bool; 6],
}

impl Releases {
    fn local(&self) -> impl Iterator<Item = usize> + '_ {
        (0..12).filter(|&i| if i < 6 { self.a[i] } else { self.b[i - 6] })
    }
}

/// A frame member in any direction (module docs).
#[derive(Clone, Debug)]
pub struct Frame3d {
    dofs: Vec<NodeDof>,
    /// The same member on its own axes.
    local: Beam3d,
    /// Its axes.
    pub axes: Axes,
    /// Its end releases.
    pub releases: Releases,
}

/// The in-plane global DOFs of a node in the x–z plane, as indices in [`ALL_DOFS`].
const PLANE: [usize; 3] = [0, 2, 4];

type Mat12 = [[f64; 12]; 12];

impl Frame3d {
    /// A spatial member from node `a` to node `b` on the given axes (6 DOFs per node in
    /// [`ALL_DOFS`] order).
    pub fn new(ends: [NodeId; 2], axes: Axes, section: Section3d, mass: MassKind) -> Self {
        let dofs = (0..12)
            .map(|i| NodeDof::new(ends[i / 6], ALL_DOFS[i % 6]))
            .collect();
        Self {
            dofs,
            local: Beam3d::new(ends[0], ends[1], axes.length, section, mass),
            axes,
            releases: Releases::default(),
        }
    }

    /// The plane member (x–z plane, DOFs [u_x, u_z, r_y] per node); `None` when the
    /// member's local y is not ±global y (within 10⁻⁹). The axes are made exactly
    /// in-plane: e₂ = ±y, e₁ without its y part, e₃ = e₁ × e₂.
    pub fn plane(
        ends: [NodeId; 2],
        axes: Axes,
        section: Section3d,
        mass: MassKind,
    ) -> Option<Self> {
        let y = axes.e[1][1];
        if (y.abs() - 1.0).abs() > 1e-9 {
            return None;
        }
        let (e1, _) = unit([axes.e[0][0], 0.0, axes.e[0][2]]);
        let e2 = [0.0, y.signum(), 0.0];
        let axes = Axes {
            e: [e1, e2, cross(e1, e2)],
            length: axes.length,
        };
        let mut f = Self::new(ends, axes, section, mass);
        f.dofs = (0..12)
            .filter(|i| PLANE.contains(&(i % 6)))
            .map(|i| NodeDof::new(ends[i / 6], ALL_DOFS[i % 6]))
            .collect();
        Some(f)
    }

    /// The member with these end releases.
    pub fn with_releases(mut self, releases: Releases) -> Self {
        self.releases = releases;
        self
    }

    /// The rows of the 12 global DOFs this element keeps (all, or the plane's six).
    fn kept(&self) -> impl Iterator<Item = usize> + '_ {
        (0..12).filter(move |i| self.dofs.len() == 12 || PLANE.contains(&(i % 6)))
    }

    /// The member's local K′ and M′ (12×12) after its releases (module docs).
    fn local_matrices(&self) -> (Mat12, Mat12) {
        let mut k = [[0.0; 12]; 12];
        let mut m = [[0.0; 12]; 12];
        write12(&mut k, |out| self.local.stiffness(out));
        write12(&mut m, |out| self.local.mass(out));
        for r in self.releases.local() {
            condense(&mut k, &mut m, r);
        }
        (k, m)
    }

    /// Λ = diag(R, SRS, R, SRS) (module docs).
    fn lambda(&self) -> Mat12 {
        let b = self.axes.blocks();
        let mut lam = [[0.0; 12]; 12];
        for (blk, at) in (0..4).map(|n| (b[n % 2], 3 * n)) {
            for (i, row) in blk.iter().enumerate() {
                lam[at + i][at..at + 3].copy_from_slice(row);
            }
        }
        lam
    }

    /// Λᵀ A Λ on the kept DOFs (module docs), into `out`.
    fn to_global(&self, a: &Mat12, mut out: MatMut<'_, f64>) {
        let lam = self.lambda();
        let al = product(a, &lam, false);
        let g = product(&lam, &al, true);
        for (p, i) in self.kept().enumerate() {
            for (q, j) in self.kept().enumerate() {
                out[(p, q)] = g[i][j];
            }
        }
    }

    /// The section forces at the two ends in local axes, from the element's displacements
    /// `u` (its DOF order): [N, V_y, V_z, T, M_y, M_z] at a, then at b, on the face whose
    /// outward normal is +e₁ (the part beyond the cut acting on the part before it),
    /// moments right-handed about the local axes: at b the member's end forces K′ u′ at b,
    /// at a their negatives (N > 0 in tension). N, N·m.
    pub fn section_forces(&self, u: &[f64]) -> [[f64; 6]; 2] {
        let mut full = [0.0; 12];
        for (p, i) in self.kept().enumerate() {
            full[i] = u[p];
        }
        let lam = self.lambda();
        let local: [f64; 12] =
            std::array::from_fn(|i| lam[i].iter().zip(&full).map(|(a, b)| a * b).sum());
        let (k, _) = self.local_matrices();
        let f: [f64; 12] = std::array::from_fn(|i| (0..12).map(|j| k[i][j] * local[j]).sum());
        // ψ_y is −θ_y: its conjugate force is −M_y
        let face = |end: usize, sign: f64| -> [f64; 6] {
            std::array::from_fn(|c| {
                let v = f[6 * end + c];
                sign * if c == 4 { -v } else { v }
            })
        };
        [face(0, -1.0), face(1, 1.0)]
    }
}

/// A B, or Aᵀ B with `transpose_a`.
fn product(a: &Mat12, b: &Mat12, transpose_a: bool) -> Mat12 {
    let at = |i: usize, k: usize| if transpose_a { a[k][i] } else { a[i][k] };
    std::array::from_fn(|i| std::array::from_fn(|j| (0..12).map(|k| at(i, k) * b[k][j]).sum()))
}

/// Writes a local matrix through `fill` into a 12×12 array.
fn write12(a: &mut Mat12, fill: impl FnOnce(MatMut<'_, f64>)) {
    let mut buf = [0.0; 144];
    fill(MatMut::from_column_major_slice_mut(&mut buf, 12, 12));
    for (j, col) in buf.chunks(12).enumerate() {
        for (i, v) in col.iter().enumerate() {
            a[i][j] = *v;
        }
    }
}

/// Condenses local DOF r out of K and (by the same static mode) M (module docs); a DOF
/// with no stiffness left (a second release of the same action) is only cleared.
fn condense(k: &mut Mat12, m: &mut Mat12, r: usize) {
    let krr = k[r][r];
    if krr > 0.0 {
        let t: [f64; 12] = std::array::from_fn(|j| if j == r { 0.0 } else { -k[r][j] / krr });
        let m0 = *m;
        let k0 = *k;
        for i in 0..12 {
            for j in 0..12 {
                k[i][j] = k0[i][j] - k0[i][r] * k0[r][j] / krr;
                m[i][j] = m0[i][j] + m0[i][r] * t[j] + t[i] * m0[r][j] + t[i] * t[j] * m0[r][r];
            }
        }
    }
    for i in 0..12 {
        (k[i][r], k[r][i], m[i][r], m[r][i]) = (0.0, 0.0, 0.0, 0.0);
    }
}

impl Element for Frame3d {
    fn kind(&self) -> &'static str {
        "frame"
    }

    fn dofs(&self) -> &[NodeDof] {
        &self.dofs
    }

    fn stiffness(&self, out: MatMut<'_, f64>) {
        let (k, _) = self.local_matrices();
        self.to_global(&k, out);
    }

    fn mass(&self, out: MatMut<'_, f64>) {
        let (_, m) = self.local_matrices();
        self.to_global(&m, out);
    }

    /// The rigid motion u_b = u_a + θ_a × L e₁, θ_b = θ_a of a member along a global axis
    /// (each translation then has one arm); `None` for a skew member (its products are
    /// assembled).
    fn rigid_motion(&self) -> Option<RigidMotion> {
        if !self.axes.is_aligned() {
            return None;
        }
        let local = |d: Dof| {
            self.dofs
                .iter()
                .position(|x| x.dof == d && x.node == self.dofs[0].node)
        };
        let remote = |d: Dof| {
            let b = self.dofs.last().expect("two nodes").node;
            self.dofs.iter().position(|x| x.dof == d && x.node == b)
        };
        let l = self.axes.length;
        let e1 = self.axes.e[0];
        // (θ × e₁)_c with θ = (R_x, −R_y, R_z): the one rotation and its arm per component
        let theta = [(Dof::Rx, 1.0), (Dof::Ry, -1.0), (Dof::Rz, 1.0)];
        let mut relative = Vec::new();
        for (c, d) in [Dof::Ux, Dof::Uy, Dof::Uz].into_iter().enumerate() {
            let (Some(t), Some(r)) = (remote(d), local(d)) else {
                continue;
            };
            // ε_ckm for the third index m of (c, k)
            let arm = (0..3).filter(|&k| k != c).find_map(|k| {
                let m = 3 - c - k;
                let eps = if matches!((c, k), (0, 1) | (1, 2) | (2, 0)) {
                    1.0
                } else {
                    -1.0
                };
                let a = eps * e1[m] * theta[k].1 * l;
                (a != 0.0).then(|| local(theta[k].0).map(|rho| (rho, a)))
            });
            relative.push(RelativeDof {
                dof: t,
                reference: r,
                arm: arm.flatten(),
            });
        }
        for (d, _) in theta {
            if let (Some(t), Some(r)) = (remote(d), local(d)) {
                relative.push(RelativeDof {
                    dof: t,
                    reference: r,
                    arm: None,
                });
            }
        }
        Some(RigidMotion { relative })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_util::{asymmetry, matrices};
    use crate::{Bending, Shear};
    use faer::Mat;

    /// The beam tests' section with a Timoshenko lateral plane.
    const SEC: Section3d = Section3d {
        lateral: Bending {
            ei: 1.0e6,
            shear: Some(Shear {
                gas: 3.0e8,
                rotary_inertia: 0.4,
            }),
        },
        ..crate::test_util::SECTION_3D
    };
    const ENDS: [NodeId; 2] = [NodeId(0), NodeId(1)];

    fn member(a: [f64; 3], b: [f64; 3], v: Option<[f64; 3]>) -> Frame3d {
        let axes = Axes::of_member(a, b, v).unwrap();
        Frame3d::new(ENDS, axes, SEC, MassKind::Consistent)
    }

    /// A skew member 2.1 m long with a skew orientation.
    fn skew() -> Frame3d {
        member([1.0, 2.0, 3.0], [2.2, 0.9, 4.3], Some([0.3, 1.0, 0.2]))
    }

    /// The rigid motion of translation t and rotation θ (right-hand) about node a, in
    /// vbi DOFs at the member's nodes a = 0 and b = L e₁.
    fn rigid(f: &Frame3d, t: [f64; 3], th: [f64; 3]) -> Vec<f64> {
        let arm = f.axes.e[0].map(|x| x * f.axes.length);
        let ub = cross(th, arm);
        let r = [th[0], -th[1], th[2]];
        let full: Vec<f64> = (0..12)
            .map(|i| match (i / 6, i % 6) {
                (0, c) if c < 3 => t[c],
                (1, c) if c < 3 => t[c] + ub[c],
                (_, c) => r[c - 3],
            })
            .collect();
        f.kept().map(|i| full[i]).collect()
    }

    fn times(k: &Mat<f64>, u: &[f64]) -> Vec<f64> {
        (0..u.len())
            .map(|i| (0..u.len()).map(|j| k[(i, j)] * u[j]).sum())
            .collect()
    }

    #[test]
    fn a_member_along_x_is_the_spatial_beam_bit_for_bit() {
        // the default axes of a member along +x are the global ones: K and M of Beam3d
        let f = member([0.0, 0.0, 0.0], [0.6, 0.0, 0.0], None);
        let b = Beam3d::new(ENDS[0], ENDS[1], 0.6, SEC, MassKind::Consistent);
        let (kf, mf, _) = matrices(&f);
        let (kb, mb, _) = matrices(&b);
        assert_eq!(kf, kb);
        assert_eq!(mf, mb);
    }

    #[test]
    fn a_skew_member_stores_no_energy_in_rigid_motion_and_keeps_its_mass() {
        // any rigid motion: K r = 0 (1e-9 of EA); translation: rᵀ M r = ρA L (1e-12)
        let f = skew();
        let (k, m, _) = matrices(&f);
        assert!(asymmetry(&k) < 1e-15 && asymmetry(&m) < 1e-15);
        for (t, th) in [
            ([1.0, 0.0, 0.0], [0.0; 3]),
            ([0.0, 1.0, 0.0], [0.0; 3]),
            ([0.0, 0.0, 1.0], [0.0; 3]),
            ([0.0; 3], [1.0, 0.0, 0.0]),
            ([0.0; 3], [0.0, 1.0, 0.0]),
            ([0.0; 3], [0.0, 0.0, 1.0]),
        ] {
            let r = rigid(&f, t, th);
            assert!(times(&k, &r).iter().all(|x| x.abs() < 1e-9 * SEC.ea));
            if th == [0.0; 3] {
                let e: f64 = r.iter().zip(times(&m, &r)).map(|(a, b)| a * b).sum();
                let exact = SEC.mass_per_length * f.axes.length;
                assert!((e - exact).abs() < 1e-12 * exact, "{e}");
            }
        }
    }

    #[test]
    fn a_skew_cantilever_gives_the_exact_tip_response_on_its_own_axes() {
        // source: Timoshenko and Gere, tip load P on a cantilever: δ = PL³/3EI (+ PL/κGA in
        // the Timoshenko plane), axial PL/EA, twist TL/GJ; here along e₁, e₂, e₃ of a skew
        // member, each exact for one element (1e-10)
        let f = skew();
        let (k, _, _) = matrices(&f);
        let kb = Mat::<f64>::from_fn(6, 6, |i, j| k[(i + 6, j + 6)]);
        let lu = kb.partial_piv_lu();
        let l = f.axes.length;
        let e = f.axes.e;
        let cases = [
            (e[0], [0.0; 3], 0, l / SEC.ea),
            (
                e[1],
                [0.0; 3],
                1,
                l.powi(3) / (3.0 * SEC.lateral.ei) + l / 3.0e8,
            ),
            (e[2], [0.0; 3], 2, l.powi(3) / (3.0 * SEC.vertical.ei)),
            ([0.0; 3], e[0], 0, l / SEC.gj),
        ];
        for (force, moment, axis, flexibility) in cases {
            // a moment enters as the force conjugate to the slope DOFs: (M_x, −M_y, M_z)
            let rhs = Mat::<f64>::from_fn(6, 1, |i, _| match i {
                0..=2 => force[i],
                4 => -moment[1],
                _ => moment[i - 3],
            });
            let x = faer::linalg::solvers::Solve::solve(&lu, &rhs);
            let (u, th) = if moment == [0.0; 3] {
                ([x[(0, 0)], x[(1, 0)], x[(2, 0)]], false)
            } else {
                ([x[(3, 0)], -x[(4, 0)], x[(5, 0)]], true)
            };
            let along = dot(u, if th { e[0] } else { e[axis] });
            assert!(
                (along - flexibility).abs() < 1e-10 * flexibility,
                "{axis} {along}"
            );
        }
    }

    #[test]
    fn a_hinge_leaves_the_propped_cantilevers_end_stiffness() {
        // a member clamped at a with its moment about local y released at b: the lateral
        // end stiffness in local z is 3EI/L³ (fixed–pinned, Przemieniecki 1968, §5.6),
        // the released rotation takes nothing, and rigid motions still store nothing
        let mut rel = Releases::default();
        rel.b[4] = true;
        let f = member([0.0, 0.0, 0.0], [0.0, 0.0, 2.0], None).with_releases(rel);
        let (k, m, _) = matrices(&f);
        let (ei, l) = (SEC.vertical.ei, 2.0f64);
        // local z of a vertical member is +x by default: u_x at b
        assert!((k[(6, 6)] - 3.0 * ei / l.powi(3)).abs() < 1e-12 * k[(6, 6)]);
        // local ψ_y at b is −θ_y′ and θ_y′ = θ·e₂ = θ·(−y) = R_y: the global R_y of b
        assert!((0..12).all(|j| k[(10, j)] == 0.0 && m[(10, j)] == 0.0));
        for th in [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]] {
            let r = rigid(&f, [0.3, -0.2, 0.1], th);
            assert!(times(&k, &r).iter().all(|x| x.abs() < 1e-9 * SEC.ea));
        }
    }

    #[test]
    fn aligned_members_give_their_forces_from_deformations() {
        // K u = K d, d the deformations of RigidMotion (the rest zero): every aligned
        // direction, spatial and plane (1e-9 of the largest term)
        let cases = [
            member([0.0; 3], [0.0, 0.0, 3.0], None),
            member([0.0; 3], [0.0, -1.5, 0.0], None),
            member([0.0; 3], [-2.0, 0.0, 0.0], Some([0.0, 1.0, 0.0])),
            Frame3d::plane(
                ENDS,
                Axes::of_member([0.0; 3], [0.0, 0.0, 3.0], None).unwrap(),
                SEC,
                MassKind::Consistent,
            )
            .unwrap(),
        ];
        for f in cases {
            let (k, _, _) = matrices(&f);
            let n = f.dofs().len();
            let u: Vec<f64> = (0..n)
                .map(|i| ((i * 7 + 3) % 11) as f64 / 10.0 - 0.5)
                .collect();
            let mut d = vec![0.0; n];
            for r in f.rigid_motion().unwrap().relative {
                let arm = r.arm.map_or(0.0, |(rho, a)| a * u[rho]);
                d[r.dof] = u[r.dof] - u[r.reference] - arm;
            }
            let (ku, kd) = (times(&k, &u), times(&k, &d));
            let scale = ku.iter().fold(0.0f64, |s, x| s.max(x.abs()));
            for (a, b) in ku.iter().zip(&kd) {
                assert!(
                    (a - b).abs() < 1e-9 * scale,
                    "{:?}: {a} against {b}",
                    f.axes.e[0]
                );
            }
        }
        assert!(skew().rigid_motion().is_none());
    }

    #[test]
    fn section_forces_of_a_cantilever_are_its_statics() {
        // a vertical cantilever (clamped at a) pushed by H along +x at its top: at the base
        // the shear is H and the moment H·L; at the top both are zero up to the load
        let f = member([0.0; 3], [0.0, 0.0, 4.0], None);
        let (k, _, _) = matrices(&f);
        let kb = Mat::<f64>::from_fn(6, 6, |i, j| k[(i + 6, j + 6)]);
        let h = 1.0e4;
        let rhs = Mat::<f64>::from_fn(6, 1, |i, _| if i == 0 { h } else { 0.0 });
        let x = faer::linalg::solvers::Solve::solve(&kb.partial_piv_lu(), &rhs);
        let mut u = [0.0; 12];
        for i in 0..6 {
            u[i + 6] = x[(i, 0)];
        }
        let [a, b] = f.section_forces(&u);
        // local z = +x: V_z = H at both faces, M_y = −H (L − s) with s from a
        assert!((a[2] - h).abs() < 1e-9 * h && (b[2] - h).abs() < 1e-9 * h);
        assert!((a[4].abs() - h * 4.0).abs() < 1e-9 * h * 4.0);
        assert!(b[4].abs() < 1e-9 * h * 4.0 && a[0].abs() < 1e-9 * h);
    }
}
