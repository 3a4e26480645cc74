//! The spatial Euler–Bernoulli beam through the deck: exact frequencies of each action
//! of a fork-supported beam, and the offsets of springs between beams.

mod common;

use std::f64::consts::PI;

#[test]
fn a_fork_supported_spatial_girder_has_the_exact_frequencies_of_each_action() {
    // exact (Clough & Penzien 2003, ch. 18; Blevins 1979, Tables 8-1, 8-19): bending
    // ω = (nπ/L)² √(EI/m) in each plane, torsion with both ends held ω = (nπ/L) √(GJ/ρI_p),
    // axial fixed–free ω = ((2n−1)π/2L) √(EA/m). The 12 lowest FE frequencies, in order,
    // match the sorted exact ones: bending within 1e-6 (Hermite, O(h⁴)), axial and
    // torsion with the error (kh)²/24 of linear elements within 5 % of it (160 elements)
    let text = common::example("spatial_girder.toml");
    let omegas = &common::modal_omegas(&text)[0].1;
    let (e, g, rho, a, i, iz, j, ip, l): (f64, f64, f64, f64, f64, f64, f64, f64, f64) =
        (3.45e10, 1.44e10, 2500.0, 8.9, 10.2, 70.0, 28.0, 80.2, 32.0);
    let m = rho * a;
    let mut exact = vec![];
    for n in 1..=12 {
        let k = n as f64 * PI / l;
        exact.push(("vertical", k * k * (e * i / m).sqrt()));
        exact.push(("lateral", k * k * (e * iz / m).sqrt()));
        exact.push(("torsion", k * (g * j / (rho * ip)).sqrt()));
        exact.push((
            "axial",
            (2.0 * n as f64 - 1.0) * PI / (2.0 * l) * (e * a / m).sqrt(),
        ));
    }
    exact.sort_by(|x, y| x.1.total_cmp(&y.1));
    let mut kinds = std::collections::BTreeSet::new();
    let h = l / 160.0;
    for (w, (kind, ex)) in omegas.iter().zip(&exact) {
        let err = w / ex - 1.0;
        if matches!(*kind, "torsion" | "axial") {
            // linear elements with consistent mass: ω_h/ω − 1 = (kh)²/24 + O(h⁴)
            // (Hughes 1987, §9.2); k the wavenumber, from ω = k c
            let c = if *kind == "torsion" {
                (g * j / (rho * ip)).sqrt()
            } else {
                (e * a / m).sqrt()
            };
            let pred = (ex / c * h).powi(2) / 24.0;
            assert!(
                (err - pred).abs() < 0.05 * pred,
                "{kind} {w} rad/s: error {err:e}, (kh)²/24 = {pred:e}"
            );
        } else {
            assert!(
                err.abs() < 1e-6,
                "FE {w} rad/s vs exact {kind} {ex}: {err:e}"
            );
        }
        kinds.insert(*kind);
    }
    assert_eq!(
        kinds.len(),
        4,
        "the lowest 12 modes hold every action: {kinds:?}"
    );
}

#[test]
fn a_pad_off_the_slab_axis_twists_the_slab() {
    // a rail 0.75 m left of a fork-supported slab, on stiff pads (1e12 N/m) every
    // 0.5 m, loaded at midspan by P: the slab takes the torque P·e; the rail's pads
    // carry P to the slab. Midspan slab twist = (P e) L / (4 GJ) (a point torque at the
    // middle of a beam held in twist at both ends), and the slab's midspan deflection
    // = P L³ / (48 EI) (the slab carries the whole load); both within 1e-3. The rail's
    // bending stiffness is set 1e5 below the slab's so that it carries no share of the
    // moment (with a real rail's 6.4e6 N·m² it takes 1.9 % and the twist is 2.8 % less).
    let text = r#"
space = "spatial"
[[section]]
name = "slab"
E = 3.45e10
G = 1.44e10
rho = 2500.0
A = 1.0
I = 0.01
Iz = 0.6
J = 0.03
[[section]]
name = "rail"
EI = 6.4e3
EIz = 1.0e6
GJ = 2.0e5
EA = 1.6e9
m = 60.0
mr = 0.05
[[beam]]
name = "slab"
section = "slab"
length = 10.0
elements = 20
start = "simply_supported"
end = "simply_supported"
[[beam]]
name = "rail"
section = "rail"
length = 10.0
elements = 20
y = 0.75
z = 0.0
start = "free"
end = "free"
[[spring]]
beam = "rail"
to = "slab"
x = 0.0
x_end = 10.0
spacing = 0.5
k = 1e12
[[spring]]
beam = "rail"
to = "slab"
dof = "uy"
x = 0.0
x_end = 10.0
spacing = 0.5
k = 1e12
[[spring]]
beam = "rail"
to = "slab"
dof = "rx"
x = 0.0
x_end = 10.0
spacing = 0.5
k = 1e9
[[spring]]
beam = "rail"
to = "slab"
dof = "ux"
x = 0.0
x_end = 10.0
spacing = 0.5
k = 1e9
[[load]]
type = "point"
beam = "rail"
x = 5.0
fz = -1e5
[[analysis]]
name = "static"
type = "static"
"#;
    let d = vbi::deck::parse(text, "pad.toml").unwrap_or_else(|e| panic!("{e}"));
    let built = vbi::deck::build(&d, &Default::default());
    let dofs = fe_core::DofMap::build(&built.model).unwrap();
    let asm = fe_core::Assembler::new(&built.model, &dofs).unwrap();
    let k = asm.assemble(&built.model, fe_core::Coeffs::STIFFNESS);
    let f = asm.load_vector(&built.model, &dofs).unwrap();
    let u = solvers::statics::solve(&k, &f).unwrap();
    let slab = &built.beams[0];
    let mid = slab.nodes[10];
    let at = |dof| dofs.value(&u, fe_core::NodeDof::new(mid, dof));
    let (p, e, l, gj, ei): (f64, f64, f64, f64, f64) =
        (1e5, 0.75, 10.0, 1.44e10 * 0.03, 3.45e10 * 0.01);
    let twist = -p * e * l / (4.0 * gj);
    let w = -p * l.powi(3) / (48.0 * ei);
    assert!(
        (at(fe_core::Dof::Rx) / twist - 1.0).abs() < 1e-3,
        "twist {} vs {twist}",
        at(fe_core::Dof::Rx)
    );
    assert!(
        (at(fe_core::Dof::Uz) / w - 1.0).abs() < 1e-3,
        "deflection {} vs {w}",
        at(fe_core::Dof::Uz)
    );
}
