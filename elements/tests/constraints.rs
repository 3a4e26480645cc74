//! Constraints by exact elimination (fe_core::constraint) on beams and frames: equal DOFs
//! against one continuous beam, rigid links against the statics of an offset system,
//! relations of a skewed support, and the errors of contradictory constraints.

use elements::{Axes, Beam2d, Bending, Frame3d, MassKind, PointMass, Section3d};
use faer::Mat;
use fe_core::constraint::{self, equal_dof, from_relations, rigid_link, ConstraintError};
use fe_core::{Assembler, Coeffs, Dof, DofMap, Model, NodalLoad, NodeDof, NodeId};

const EI: f64 = 2.0e7;

fn beam(m: &mut Model, a: NodeId, b: NodeId, l: f64) {
    let bend = Bending::euler_bernoulli(EI);
    m.add_element(Box::new(Beam2d::new(
        a,
        b,
        l,
        bend,
        0.0,
        MassKind::Consistent,
    )));
}

/// Solves K u = f of a constrained model; returns the map and u.
fn statics(mut m: Model) -> (DofMap, Vec<f64>) {
    constraint::apply(&mut m).unwrap();
    let dofs = DofMap::build(&m).unwrap();
    let asm = Assembler::new(&m, &dofs).unwrap();
    let k = asm.assemble(&m, Coeffs::STIFFNESS).to_dense();
    let f = asm.load_vector(&m, &dofs).unwrap();
    let rhs = Mat::<f64>::from_fn(f.len(), 1, |i, _| f[i]);
    let x = faer::linalg::solvers::Solve::solve(&k.partial_piv_lu(), &rhs);
    (dofs, (0..f.len()).map(|i| x[(i, 0)]).collect())
}

fn load(m: &mut Model, node: NodeId, dof: Dof, value: f64) {
    m.loads.push(NodalLoad {
        dof: NodeDof::new(node, dof),
        value,
    });
}

#[test]
fn equal_dofs_join_two_beams_into_the_continuous_one() {
    // a two-span beam (4 m + 6 m, simply supported at 0, 4, 10 m) with a load of 10 kN at
    // 7 m: one line of nodes, and two lines meeting at 4 m with separate nodes tied by
    // u_z, r_y equal; the same deflections to 1e-12
    let build = |split: bool| {
        let mut m = Model::default();
        let xs = [0.0, 2.0, 4.0, 7.0, 10.0];
        let mut nodes: Vec<NodeId> = xs.iter().map(|&x| m.add_node(x, 0.0)).collect();
        let tied = split.then(|| m.add_node(4.0, 0.0));
        for i in 0..4 {
            let a = if i == 2 {
                tied.unwrap_or(nodes[2])
            } else {
                nodes[i]
            };
            beam(&mut m, a, nodes[i + 1], xs[i + 1] - xs[i]);
        }
        if let Some(t) = tied {
            m.constraints = equal_dof(nodes[2], t, &[Dof::Uz, Dof::Ry], 0);
            nodes.push(t);
        }
        for n in [0, 2, 4] {
            m.fixed.push(NodeDof::new(nodes[n], Dof::Uz));
        }
        load(&mut m, nodes[3], Dof::Uz, -1.0e4);
        (m, nodes)
    };
    let (one, n1) = build(false);
    let (two, n2) = build(true);
    let (d1, u1) = statics(one);
    let (d2, u2) = statics(two);
    for (a, b) in n1.iter().zip(&n2) {
        for dof in [Dof::Uz, Dof::Ry] {
            let (x, y) = (
                d1.value(&u1, NodeDof::new(*a, dof)),
                d2.value(&u2, NodeDof::new(*b, dof)),
            );
            assert!((x - y).abs() < 1e-12 * u1.iter().fold(0.0f64, |s, v| s.max(v.abs())));
        }
    }
    // the tied node reads its master's values
    let t = n2[5];
    assert!(d2.is_slave(NodeDof::new(t, Dof::Ry)));
    assert_eq!(
        d2.value(&u2, NodeDof::new(t, Dof::Ry)),
        d2.value(&u2, NodeDof::new(n2[2], Dof::Ry))
    );
}

#[test]
fn a_rigid_extension_of_a_cantilever_gives_the_offset_flexibility() {
    // a massless cantilever (EI, L = 3 m) and a rigid link of a = 1.2 m along its axis to
    // a point carrying mass m: δ/P = (L³/3 + aL² + a²L)/EI at the point (tip shear P,
    // moment Pa; Timoshenko and Gere), and the mass seen by the tip is m[1, a; a, a²]
    // (T ᵀ M T); 1e-12
    let (l, a, mass) = (3.0, 1.2, 500.0);
    let mut m = Model::default();
    let base = m.add_node(0.0, 0.0);
    let tip = m.add_node(l, 0.0);
    let point = m.add_node(l + a, 0.0);
    beam(&mut m, base, tip, l);
    m.add_element(Box::new(PointMass::new(point, mass, 1.0)));
    m.fixed
        .extend([Dof::Uz, Dof::Ry].map(|d| NodeDof::new(base, d)));
    m.constraints = rigid_link((tip, [l, 0.0, 0.0]), (point, [l + a, 0.0, 0.0]), 0);
    load(&mut m, point, Dof::Uz, 1.0);
    let (dofs, u) = statics(m);
    let exact = (l.powi(3) / 3.0 + a * l * l + a * a * l) / EI;
    let got = dofs.value(&u, NodeDof::new(point, Dof::Uz));
    assert!((got - exact).abs() < 1e-12 * exact, "{got} against {exact}");
    // the wrapped mass: M on [uz, ry] of the tip = m [1, a; a, a²] + J on ry
    let mut mm = Model::default();
    let t = mm.add_node(0.0, 0.0);
    let p = mm.add_node(a, 0.0);
    mm.add_element(Box::new(PointMass::new(p, mass, 1.0)));
    mm.constraints = rigid_link((t, [0.0; 3]), (p, [a, 0.0, 0.0]), 0);
    constraint::apply(&mut mm).unwrap();
    let e = &mm.elements[0];
    let n = e.dofs().len();
    let mut mass_matrix = Mat::<f64>::zeros(n, n);
    e.mass(mass_matrix.as_mut());
    let at = |d: Dof| {
        e.dofs()
            .iter()
            .position(|x| *x == NodeDof::new(t, d))
            .unwrap()
    };
    let (z, r) = (at(Dof::Uz), at(Dof::Ry));
    assert!((mass_matrix[(z, z)] - mass).abs() < 1e-12 * mass);
    assert!((mass_matrix[(z, r)] - mass * a).abs() < 1e-12 * mass);
    assert!((mass_matrix[(r, r)] - (mass * a * a + 1.0)).abs() < 1e-12 * mass);
}

fn pier_section() -> Section3d {
    Section3d {
        ea: 3.0e10,
        vertical: Bending::euler_bernoulli(8.0e9),
        lateral: Bending::euler_bernoulli(5.0e9),
        gj: 4.0e9,
        mass_per_length: 0.0,
        polar_inertia: 0.0,
    }
}

#[test]
fn a_load_on_a_deck_point_offset_from_a_pier_twists_and_bends_the_pier() {
    // a vertical pier (height H = 8 m, clamped at its base) and a deck point linked
    // rigidly to its top at an offset a = 2.5 m along x: a lateral force F (along y) at
    // the point bends the pier about x and twists it by F·a, so the point moves
    // δ_y = F H³/(3 EI_x) + F a² H / GJ; a vertical force P at the point only shortens the
    // pier (P H/EA) and tilts its top (moment P a): δ_z = P H/EA + P a² H/EI_y
    // (Timoshenko and Gere; 1e-12)
    let (h, a) = (8.0, 2.5);
    let sec = pier_section();
    let run = |dof: Dof| {
        let mut m = Model::default();
        let base = m.add_node_at(0.0, 0.0, 0.0);
        let top = m.add_node_at(0.0, 0.0, h);
        let point = m.add_node_at(a, 0.0, h);
        let axes = Axes::of_member([0.0; 3], [0.0, 0.0, h], None).unwrap();
        m.add_element(Box::new(Frame3d::new(
            [base, top],
            axes,
            sec,
            MassKind::Consistent,
        )));
        // the point carries a mass, so that it is an element's node
        m.add_element(Box::new(PointMass::spatial(point, 1.0, [0.0; 3])));
        m.fixed
            .extend(fe_core::ALL_DOFS.map(|d| NodeDof::new(base, d)));
        m.constraints = rigid_link((top, [0.0, 0.0, h]), (point, [a, 0.0, h]), 0);
        load(&mut m, point, dof, 1.0);
        let (dofs, u) = statics(m);
        dofs.value(&u, NodeDof::new(point, dof))
    };
    // vertical member, default local z = +x: bending about local y (EI_y, "vertical")
    // moves the top along x; lateral bending (EI_z) moves it along local y = −y
    let dy = run(Dof::Uy);
    let exact_y = h.powi(3) / (3.0 * sec.lateral.ei) + a * a * h / sec.gj;
    let dz = run(Dof::Uz);
    let exact_z = h / sec.ea + a * a * h / sec.vertical.ei;
    assert!(
        (dy - exact_y).abs() < 1e-12 * exact_y,
        "{dy} against {exact_y}"
    );
    assert!(
        (dz - exact_z).abs() < 1e-12 * exact_z,
        "{dz} against {exact_z}"
    );
}

#[test]
fn a_skewed_support_holds_exactly_its_own_direction() {
    // the relation cos α u_x + sin α u_y = 0 (a support skewed by α = 30° in plan): the
    // constraint it gives satisfies it for any retained values
    let n = NodeId(0);
    let (c, s) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
    let rel = vec![vec![
        (NodeDof::new(n, Dof::Ux), c),
        (NodeDof::new(n, Dof::Uy), s),
    ]];
    let cs = from_relations(&rel, |_| true, 7).unwrap();
    assert_eq!(cs.len(), 1);
    let (ux, uy) = if cs[0].slave.dof == Dof::Ux {
        (cs[0].masters[0].1 * 0.37, 0.37)
    } else {
        (0.37, cs[0].masters[0].1 * 0.37)
    };
    assert!((c * ux + s * uy).abs() < 1e-15);
    assert_eq!(cs[0].origin, 7);
    // a relation naming only DOFs that may not be slaves has no constraint
    assert!(from_relations(&rel, |_| false, 0).is_none());
}

#[test]
fn contradictory_constraints_are_errors_naming_them() {
    let mut m = Model::default();
    let (a, b) = (m.add_node(0.0, 0.0), m.add_node(1.0, 0.0));
    beam(&mut m, a, b, 1.0);
    let mut twice = equal_dof(a, b, &[Dof::Uz], 1);
    twice.extend(equal_dof(a, b, &[Dof::Uz], 2));
    m.constraints = twice;
    assert_eq!(
        constraint::apply(&mut m),
        Err(ConstraintError::SlaveTwice(NodeDof::new(b, Dof::Uz), 1, 2))
    );
    let mut cycle = equal_dof(a, b, &[Dof::Uz], 3);
    cycle.extend(equal_dof(b, a, &[Dof::Uz], 4));
    m.constraints = cycle;
    assert!(matches!(
        constraint::apply(&mut m),
        Err(ConstraintError::Cycle(_, _))
    ));
    m.constraints = equal_dof(a, b, &[Dof::Ry], 5);
    m.fixed.push(NodeDof::new(b, Dof::Ry));
    assert_eq!(
        constraint::apply(&mut m),
        Err(ConstraintError::SlaveHeld(NodeDof::new(b, Dof::Ry), 5))
    );
}
