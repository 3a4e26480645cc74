//! Frames in any direction through the deck: the NAFEMS FV2 double cross against its
//! closed forms with the observed convergence order, a skewed space frame against the
//! same frame along x and the plane deck, a cantilever in any direction, equal DOFs and
//! rigid links against their exact counterparts, bearings, and the constraint errors.

mod common;

use std::f64::consts::PI;

/// Frequencies (Hz) of a deck's first modal analysis.
fn freqs(text: &str) -> Vec<f64> {
    common::modal_omegas(text)[0]
        .1
        .iter()
        .map(|w| w / (2.0 * PI))
        .collect()
}

/// The NAFEMS FV2 closed forms (Hz) of an arm of 5 m, square 0.125 m, steel:
/// f = λ²/(2π L²) √(EI/m), λ = π and 2π (pinned–pinned), 3.926602 and 7.068583
/// (pinned–clamped, tan λ = tanh λ; Blevins 1979, Table 8-1).
fn fv2_closed_form(lambda: f64) -> f64 {
    let (e, i, m, l) = (200e9, 0.125f64.powi(4) / 12.0, 8000.0 * 0.015625, 5.0);
    lambda * lambda / (2.0 * PI * l * l) * (e * i / m).sqrt()
}

const PINNED_CLAMPED: [f64; 2] = [3.926_602_312_047_919, 7.068_582_745_628_732];

#[test]
fn the_nafems_double_cross_converges_to_its_closed_forms_at_fourth_order() {
    // NAFEMS FV2 (R0015, 1987): the modes that leave the joint in place — 1 and 9 (the
    // joint turns, each arm pinned–pinned) and 4–8, 12–16 (it stays, pinned–clamped) —
    // converge to the closed forms; with Hermite elements and consistent mass the error
    // falls as h⁴ (observed order 3.9–4.1 from 4 to 8 to 16 elements per arm), and at 16
    // elements it is below 3e-6 (λ/π)⁴ (the error of a wavenumber λ/L goes as (λh/L)⁴)
    let text = common::example("nafems_fv2_cross.toml");
    let runs: Vec<Vec<f64>> = [4, 8, 16]
        .iter()
        .map(|&n| freqs(&common::with_elements(&text, n)))
        .collect();
    let exact = [
        (0, PI),
        (3, PINNED_CLAMPED[0]),
        (7, PINNED_CLAMPED[0]),
        (8, 2.0 * PI),
        (11, PINNED_CLAMPED[1]),
        (15, PINNED_CLAMPED[1]),
    ];
    for (mode, lambda) in exact {
        let f = fv2_closed_form(lambda);
        let err: Vec<f64> = runs.iter().map(|r| (r[mode] - f) / f).collect();
        assert!(
            err.iter().all(|e| *e > 0.0),
            "mode {}: from above {err:?}",
            mode + 1
        );
        for w in err.windows(2) {
            let order = (w[0] / w[1]).log2();
            assert!(
                (3.9..4.1).contains(&order),
                "mode {}: order {order}",
                mode + 1
            );
        }
        assert!(
            err[2] < 3e-6 * (lambda / PI).powi(4),
            "mode {}: {}",
            mode + 1,
            err[2]
        );
    }
    // the closed forms are the published values (to their 5 digits)
    for (lambda, published) in [
        (PI, 11.336),
        (PINNED_CLAMPED[0], 17.709),
        (2.0 * PI, 45.345),
        (PINNED_CLAMPED[1], 57.390),
    ] {
        assert!(
            (fv2_closed_form(lambda) - published).abs() < 5e-4,
            "{published}"
        );
    }
}

#[test]
fn the_double_cross_modes_that_move_the_joint_are_the_inextensional_ones_as_ea_grows() {
    // modes 2, 3, 10, 11 move the joint and stretch the arms: with the steel's EA they lie
    // 0.16 % and 0.55 % below the inextensional closed forms (OptiStruct's CBAR, NAFEMS
    // FV2: 0.9958 and 0.9944 of them); with EA × 10⁶ they join the modes that leave the
    // joint in place, of the same closed form, to 1e-6 (16 elements per arm)
    let text = common::with_elements(&common::example("nafems_fv2_cross.toml"), 16);
    let steel = freqs(&text);
    let rigid_axially = text.replace(
        "E = 200e9                       # Pa\nI = 2.0345052083333332e-5       # m^4, 0.125^4 / 12\nrho = 8000.0                    # kg/m^3\nA = 0.015625                    # m^2",
        "EI = 4069010.4166666665\nm = 125.0\nEA = 3.125e15",
    );
    assert_ne!(rigid_axially, text);
    let stiff = freqs(&rigid_axially);
    for (mode, lambda, below, group) in [
        (1, PINNED_CLAMPED[0], 0.0016, 7),
        (2, PINNED_CLAMPED[0], 0.0016, 7),
        (9, PINNED_CLAMPED[1], 0.0055, 15),
        (10, PINNED_CLAMPED[1], 0.0055, 15),
    ] {
        let f = fv2_closed_form(lambda);
        let shift = 1.0 - steel[mode] / f;
        assert!((shift - below).abs() < 0.0002, "mode {}: {shift}", mode + 1);
        let joined = stiff[mode] / stiff[group] - 1.0;
        assert!(joined.abs() < 1e-6, "mode {}: {joined}", mode + 1);
    }
}

/// The skewed portal turned back to x: the same frame along the global axes.
fn portal_along_x() -> String {
    common::example("skewed_portal.toml")
        .replace("x = 8.660254037844387           # 10 cos 30°", "x = 10.0")
        .replace("x = 8.660254037844387\n", "x = 10.0\n")
        .replace("y = 5.0                         # 10 sin 30°", "y = 0.0")
        .replace("y = 5.0\n", "y = 0.0\n")
        .replace(
            "orientation = [0.8660254037844387, 0.5, 0.0]   # local z along the portal's line",
            "orientation = [1.0, 0.0, 0.0]",
        )
        .replace(
            "orientation = [0.8660254037844387, 0.5, 0.0]",
            "orientation = [1.0, 0.0, 0.0]",
        )
        .replace("angle_deg = 30.0", "angle_deg = 0.0")
}

#[test]
fn a_skewed_portal_has_the_frequencies_of_the_same_portal_along_x() {
    // a rigid rotation of the whole frame, its supports with it, changes no frequency
    // (1e-9: the round-off of the rotated matrices)
    let skewed = freqs(&common::example("skewed_portal.toml"));
    let along = portal_along_x();
    assert!(!along.contains("8.66"));
    let straight = freqs(&along);
    for (a, b) in skewed.iter().zip(&straight) {
        assert!((a / b - 1.0).abs() < 1e-9, "{a} against {b}");
    }
}

#[test]
fn the_in_plane_modes_of_the_space_portal_are_the_plane_decks() {
    // the portal along x in a plane deck (u_x, u_z, r_y): every plane frequency is one
    // of the spatial portal's (1e-10), the out-of-plane ones lie between them
    let along = portal_along_x();
    let plane = along
        .replace("space = \"spatial\"\n", "")
        .lines()
        .filter(|l| {
            !["G =", "Iz =", "J =", "Ip =", "y = "]
                .iter()
                .any(|k| l.starts_with(k))
        })
        .collect::<Vec<_>>()
        .join("\n")
        .replace("orientation = [1.0, 0.0, 0.0]", "")
        .replace(
            "fixed = [\"ux\", \"uy\", \"uz\", \"rx\", \"rz\"]",
            "fixed = [\"ux\", \"uz\"]",
        )
        .replace("angle_deg = 0.0", "")
        .replace("modes = 10", "modes = 5");
    let p = freqs(&plane);
    let s = freqs(&along.replace("modes = 10", "modes = 24"));
    for f in &p {
        let nearest = s
            .iter()
            .map(|g| (g / f - 1.0).abs())
            .fold(f64::INFINITY, f64::min);
        assert!(nearest < 1e-10, "plane {f} Hz not among the spatial {s:?}");
    }
}

/// A deck of one frame line from (0, 0, 0) to `end` clamped at its start: a steel tube
/// section given directly (EI = EIz, GJ, EA, m, mr).
fn cantilever(end: [f64; 3], orientation: &str, elements: usize) -> String {
    format!(
        "space = \"spatial\"\n[[section]]\nname = \"s\"\nEI = 2.0e7\nEIz = 5.0e6\nGJ = 3.0e6\nEA = 4.0e9\nm = 150.0\nmr = 2.5\n\
         [[node]]\nname = \"a\"\nx = 0.0\n[[node]]\nname = \"b\"\nx = {}\ny = {}\nz = {}\n\
         [[frame]]\nname = \"c\"\nsection = \"s\"\nnodes = [\"a\", \"b\"]\nelements = {elements}\n{orientation}\n\
         [[support]]\nnode = \"a\"\nfixed = [\"ux\", \"uy\", \"uz\", \"rx\", \"ry\", \"rz\"]\n\
         [[analysis]]\nname = \"m\"\ntype = \"modal\"\nmodes = 14\n",
        end[0], end[1], end[2]
    )
}

#[test]
fn a_cantilever_in_any_direction_has_the_cantilevers_closed_forms() {
    // a 6 m cantilever along x and the same one from the origin towards (2, 3, 6)/7 · 6 m
    // with its section turned by the orientation vector: the same frequencies (1e-9),
    // and the closed forms of each action (Blevins 1979, Tables 8-1, 8-19):
    // bending ω = (1.875104)² √(EI/m)/L² in each plane to 1e-6 (40 elements),
    // torsion (π/2L) √(GJ/ρI_p) and axial (π/2L) √(EA/m) with the (kh)²/24 of linear
    // elements (within 1 %: (kh)²/24 ≈ 6e-5)
    let l = 6.0;
    let dir = [2.0 / 7.0, 3.0 / 7.0, 6.0 / 7.0];
    let straight = freqs(&cantilever([l, 0.0, 0.0], "", 40));
    let skew_end = dir.map(|c| c * l);
    let skew = freqs(&cantilever(skew_end, "orientation = [-0.3, 0.2, 0.9]", 40));
    for (a, b) in skew.iter().zip(&straight) {
        assert!((a / b - 1.0).abs() < 1e-9, "{a} against {b}");
    }
    let w = |x: f64| x / (2.0 * PI);
    let beta = 1.875_104_068_711_961f64;
    for ei in [2.0e7, 5.0e6] {
        let exact = w(beta * beta / (l * l) * (ei / 150.0f64).sqrt());
        let near = straight
            .iter()
            .map(|f| (f / exact - 1.0).abs())
            .fold(f64::INFINITY, f64::min);
        assert!(near < 1e-6, "bending EI {ei}: {near}");
    }
    let h = l / 40.0;
    for c in [(3.0e6f64 / 2.5).sqrt(), (4.0e9f64 / 150.0).sqrt()] {
        let k = PI / (2.0 * l);
        let exact = w(k * c);
        let pred = (k * h).powi(2) / 24.0;
        let near = straight
            .iter()
            .map(|f| f / exact - 1.0)
            .fold(f64::INFINITY, |a, e| if e.abs() < a.abs() { e } else { a });
        assert!(
            (near - pred).abs() < 0.01 * pred,
            "axial/torsion: {near} against {pred}"
        );
    }
}

#[test]
fn two_lines_tied_by_equal_dofs_are_one_continuous_line() {
    // a 10 m frame on three supports as one line, and as two lines meeting at 4 m with
    // separate nodes tied in every DOF (the second line's first node the slave): the
    // same frequencies to 1e-12
    let head = "[[section]]\nname = \"s\"\nEI = 4e6\nm = 100.0\nEA = 1e9\n\
        [[node]]\nname = \"a\"\nx = 0.0\n[[node]]\nname = \"m\"\nx = 4.0\n[[node]]\nname = \"b\"\nx = 10.0\n\
        [[support]]\nnode = \"a\"\nfixed = [\"ux\", \"uz\"]\n[[support]]\nnode = \"m\"\nfixed = [\"uz\"]\n[[support]]\nnode = \"b\"\nfixed = [\"uz\"]\n";
    let tail = "[[analysis]]\nname = \"m\"\ntype = \"modal\"\nmodes = 6\n";
    let one = format!("{head}[[frame]]\nname = \"f\"\nsection = \"s\"\nnodes = [\"a\", \"m\", \"b\"]\nelement_size = 0.5\n{tail}");
    let two = format!(
        "{head}[[node]]\nname = \"m2\"\nx = 4.0\n\
         [[frame]]\nname = \"f1\"\nsection = \"s\"\nnodes = [\"a\", \"m\"]\nelement_size = 0.5\n\
         [[frame]]\nname = \"f2\"\nsection = \"s\"\nnodes = [\"m2\", \"b\"]\nelement_size = 0.5\n\
         [[constraint]]\ntype = \"equal_dof\"\nmaster = \"m\"\nslaves = [\"m2\"]\ndofs = [\"ux\", \"uz\", \"ry\"]\n{tail}"
    );
    for (a, b) in freqs(&one).iter().zip(&freqs(&two)) {
        assert!((a / b - 1.0).abs() < 1e-12, "{a} against {b}");
    }
}

/// A spatial pier of height 8 m clamped at its base, nearly massless, with the deck
/// `rest` on its top.
fn pier(rest: &str) -> String {
    format!(
        "space = \"spatial\"\n[[section]]\nname = \"p\"\nEI = 8.0e9\nEIz = 5.0e9\nGJ = 4.0e9\nEA = 3.0e10\nm = 1e-6\nmr = 1e-9\n\
         [[node]]\nname = \"base\"\n[[node]]\nname = \"top\"\nz = 8.0\n\
         [[frame]]\nname = \"pier\"\nsection = \"p\"\nnodes = [\"base\", \"top\"]\nelements = 4\n\
         [[support]]\nnode = \"base\"\nfixed = [\"ux\", \"uy\", \"uz\", \"rx\", \"ry\", \"rz\"]\n{rest}\
         [[analysis]]\nname = \"m\"\ntype = \"modal\"\nmodes = 3\n"
    )
}

#[test]
fn a_mass_linked_rigidly_off_a_pier_has_the_offset_systems_frequencies() {
    // a mass M = 2e5 kg linked rigidly to the top of a massless pier (H = 8 m) at an
    // offset a = 2.5 m along x (Timoshenko and Gere; flexibilities at the mass):
    // along y, bending and twist: f_yy = H³/3EI_z + a²H/GJ; in the x–z plane
    // f_xx = H³/3EI, f_zz = H/EA + a²H/EI, f_xz = −a H²/2EI (the top's rotation lifts the
    // mass as it sways): ω² the eigenvalues of (M F)⁻¹; to 1e-6 (the pier's 1e-6 kg/m)
    let (h, a, mass) = (8.0f64, 2.5, 2.0e5);
    let (ei, eiz, gj, ea) = (8.0e9, 5.0e9, 4.0e9, 3.0e10);
    let text = pier(&format!(
        "[[node]]\nname = \"deck\"\nx = {a}\nz = 8.0\nmass = {mass}\n\
         [[constraint]]\ntype = \"rigid_link\"\nmaster = \"top\"\nslaves = [\"deck\"]\n"
    ));
    let fyy = h.powi(3) / (3.0 * eiz) + a * a * h / gj;
    let (fxx, fzz, fxz) = (
        h.powi(3) / (3.0 * ei),
        h / ea + a * a * h / ei,
        -a * h * h / (2.0 * ei),
    );
    // eigenvalues of F: ω² = 1 / (M λ_F)
    let (tr, det) = (fxx + fzz, fxx * fzz - fxz * fxz);
    let disc = (tr * tr / 4.0 - det).sqrt();
    let mut exact: Vec<f64> = [fyy, tr / 2.0 + disc, tr / 2.0 - disc]
        .iter()
        .map(|f| (1.0 / (mass * f)).sqrt() / (2.0 * PI))
        .collect();
    exact.sort_by(f64::total_cmp);
    let fe = freqs(&text);
    for (f, e) in fe.iter().zip(&exact) {
        assert!((f / e - 1.0).abs() < 1e-6, "{f} against {e}");
    }
}

#[test]
fn a_mass_on_a_bearing_sways_with_the_pier_and_the_bearing_in_series() {
    // the mass on a bearing at the pier top, fixed vertically (u_z tied exactly) and
    // elastic in plan (k_x = 4e7, k_y = 9e7 N/m): each horizontal mode is the pier's
    // sway stiffness 3EI/H³ in series with the bearing's, the vertical one the pier's
    // EA/H (massless pier; 1e-6)
    let (h, mass) = (8.0f64, 2.0e5);
    let text = pier(&format!(
        "[[node]]\nname = \"deck\"\nz = 8.0\nmass = {mass}\n\
         [[bearing]]\nname = \"b\"\nbelow = \"top\"\nabove = \"deck\"\ntype = \"free\"\nk = {{ ux = 4e7, uy = 9e7 }}\n"
    ));
    let series = |a: f64, b: f64| a * b / (a + b);
    let mut exact: Vec<f64> = [
        series(3.0 * 8.0e9 / h.powi(3), 4e7),
        series(3.0 * 5.0e9 / h.powi(3), 9e7),
        3.0e10 / h,
    ]
    .iter()
    .map(|k| (k / mass).sqrt() / (2.0 * PI))
    .collect();
    exact.sort_by(f64::total_cmp);
    for (f, e) in freqs(&text).iter().zip(&exact) {
        assert!((f / e - 1.0).abs() < 1e-6, "{f} against {e}");
    }
}

#[test]
fn contradictory_constraints_and_plane_misuse_are_deck_errors_with_their_keys() {
    let parse = |t: &str| vbi::deck::parse(t, "bad.toml").err().map(|e| e.to_string());
    // the pier top tied to two deck points in u_z by two constraints
    let twice = pier(
        "[[node]]\nname = \"deck\"\nz = 8.0\nmass = 1.0\n[[node]]\nname = \"deck2\"\nz = 8.0\nmass = 1.0\n\
         [[constraint]]\ntype = \"equal_dof\"\nmaster = \"deck\"\nslaves = [\"top\"]\ndofs = [\"uz\"]\n\
         [[constraint]]\ntype = \"equal_dof\"\nmaster = \"deck2\"\nslaves = [\"top\"]\ndofs = [\"uz\"]\n",
    );
    let e = parse(&twice).expect("an error");
    assert!(
        e.contains("constraint[1]") && e.contains("already tied by constraint[0]"),
        "{e}"
    );
    // a slave held by a support
    let held = pier(
        "[[node]]\nname = \"deck\"\nz = 8.0\nmass = 1.0\n\
         [[constraint]]\ntype = \"equal_dof\"\nmaster = \"deck\"\nslaves = [\"base\"]\ndofs = [\"uz\"]\n",
    );
    let e = parse(&held).expect("an error");
    assert!(
        e.contains("constraint[0]") && e.contains("held by support[0]"),
        "{e}"
    );
    // a plane deck's frame out of its plane, and a lateral DOF
    let plane = "[[section]]\nname = \"s\"\nEI = 1e6\nm = 10.0\nEA = 1e9\n[[node]]\nname = \"a\"\n[[node]]\nname = \"b\"\nx = 1.0\ny = 1.0\n\
        [[frame]]\nname = \"f\"\nsection = \"s\"\nnodes = [\"a\", \"b\"]\nelements = 2\n\
        [[support]]\nnode = \"a\"\nfixed = [\"uy\"]\n";
    let e = parse(plane).expect("an error");
    assert!(
        e.contains("frame[0].nodes[1]") && e.contains("x–z plane"),
        "{e}"
    );
    assert!(
        e.contains("support[0].fixed[0]") && e.contains("ux, uz and ry only"),
        "{e}"
    );
}

#[test]
fn the_reactions_of_a_loaded_portal_balance_its_loads_and_its_frames_report_section_forces() {
    // the portal along x with a horizontal and a vertical force at a column top: the
    // supports' reactions (`support I` places) sum to minus the loads (1e-9), and the
    // frames' CSV gives the columns' axial forces, which carry the vertical load
    let text = portal_along_x().replace("type = \"modal\"\nmodes = 10", "type = \"static\"")
        + "\n[[load]]\ntype = \"nodal\"\nnode = \"A_top\"\nfx = 1.0e5\nfz = -2.0e5\n";
    let (summary, out) = common::run("frames_portal_statics", &text);
    let a = &summary["analyses"]["modes"];
    let reactions = a["reactions"]["supports"].as_array().expect("reactions");
    let sum = |dof: &str| -> f64 {
        (reactions.iter())
            .filter(|r| r["dof"] == dof && r["beam"].as_str().unwrap().starts_with("support "))
            .map(|r| r["reaction"].as_f64().unwrap())
            .sum()
    };
    assert!((sum("ux") + 1.0e5).abs() < 1e-9 * 1.0e5, "{}", sum("ux"));
    assert!((sum("uz") - 2.0e5).abs() < 1e-9 * 2.0e5, "{}", sum("uz"));
    assert!(sum("uy").abs() < 1e-9 * 1.0e5);
    let csv = std::fs::read_to_string(out.join("modes_frames.csv")).unwrap();
    assert!(csv.starts_with("frame,member,end,s_m,x_m,y_m,z_m,N_N,Vy_N,Vz_N,T_Nm,My_Nm,Mz_Nm"));
    // the column bases' axial forces carry the vertical load: N_A + N_B = −2e5 N
    let base = |name: &str| -> f64 {
        let row = csv
            .lines()
            .find(|l| l.starts_with(&format!("{name},0,a,")))
            .unwrap();
        row.split(',').nth(7).unwrap().parse().unwrap()
    };
    let n = base("column_A") + base("column_B");
    assert!((n + 2.0e5).abs() < 1e-9 * 2.0e5, "{n}");
}

/// The isolated pier of the viaduct example on its foundation springs: the same frame
/// and support, nothing on its top.
fn lone_pier() -> String {
    "[[section]]\nname = \"pier\"\nE = 3.25e10\nI = 5.2083\nrho = 2500.0\nA = 10.0\n\
     [[node]]\nname = \"top\"\nx = 32.0\nz = -1.5\n[[node]]\nname = \"base\"\nx = 32.0\nz = -11.5\n\
     [[frame]]\nname = \"pier\"\nsection = \"pier\"\nnodes = [\"base\", \"top\"]\nelements = 10\n\
     [[support]]\nnode = \"base\"\nk = { ux = 2e9, uz = 8e9, ry = 1.5e11 }\n\
     [[analysis]]\nname = \"m\"\ntype = \"modal\"\nmodes = 1\n"
        .to_string()
}

#[test]
fn the_viaduct_on_piers_runs_with_trains_and_its_modes_hold_the_piers_sway() {
    // the example: its modal analysis holds, twice (two equal piers), the sway mode of
    // the lone pier on its foundation (the sliding bearings tie u_z only: the sway is the
    // pier's own, to 1e-8); a short run of the three trains ends with every output, and
    // its VTK frames carry the frame members' section forces and axes
    let text = common::example("viaduct_on_piers.toml");
    let sway = freqs(&lone_pier())[0];
    let modes = freqs(
        &(common::model_part(&text) + "[[analysis]]\nname = \"m\"\ntype = \"modal\"\nmodes = 12\n"),
    );
    let near = modes
        .iter()
        .filter(|f| (*f / sway - 1.0).abs() < 1e-8)
        .count();
    assert_eq!(near, 2, "pier sway {sway} Hz among {modes:?}");
    let short = text
        .replace("duration = 1.4 ", "duration = 0.06 ")
        .replace("vtk_every = 200", "vtk_every = 300");
    assert_ne!(short, text);
    let (summary, out) = common::run("viaduct_on_piers", &short);
    assert!(
        !summary["analyses"]["passive"]["points"].is_null(),
        "{summary}"
    );
    let frame = std::fs::read_dir(out.join("passive_vtk"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.to_string_lossy().contains("passive_0"))
        .max()
        .expect("a VTK frame of the structure");
    let vtu = std::fs::read_to_string(&frame).unwrap();
    for array in ["axial_force", "moment_y", "axis_x"] {
        assert!(
            vtu.contains(&format!("Name=\"{array}\"")),
            "{array} in {}",
            frame.display()
        );
    }
}

#[test]
fn a_structure_left_free_to_move_is_a_mechanism_named_by_its_dof() {
    // the double cross with its arm ends held vertically only slides along x: the modal
    // analysis warns of the mechanism (a mode of 10⁻⁶ Hz) naming ux; a static one fails
    // naming the node and DOF
    let free = common::example("nafems_fv2_cross.toml")
        .replace("fixed = [\"ux\", \"uz\"]", "fixed = [\"uz\"]");
    let (code, err, summary) = common::run_text("frames_mechanism", &free);
    assert_eq!(code, 0, "{err}");
    let w = summary.unwrap()["analyses"]["modes"]["warnings"][0]
        .as_str()
        .unwrap()
        .to_string();
    assert!(
        w.contains("mode 1") && w.contains("is a mechanism") && w.contains("most in ux"),
        "{w}"
    );
    let statics = free.replace("type = \"modal\"\nmodes = 16", "type = \"static\"")
        + "\n[[load]]\ntype = \"nodal\"\nnode = \"joint\"\nfz = -1e3\n";
    let (code, err, _) = common::run_text("frames_mechanism_static", &statics);
    assert_ne!(code, 0);
    assert!(err.contains("mechanism") && err.contains("DOF ux"), "{err}");
}

#[test]
fn the_portal_from_a_gmsh_mesh_is_the_deck_defined_portal() {
    // meshes/gmsh/skewed_portal.msh (ASCII) and skewed_portal_bin.msh (binary), written
    // by Gmsh 4.15 from the .geo beside them, mapped by group names: the same model as
    // skewed_portal.toml — 260 DOFs, the same frequencies to 1e-9 (Gmsh places its
    // transfinite nodes within 4e-12 m of the deck's equal divisions)
    let deck = freqs(&common::example("skewed_portal.toml"));
    let ascii = common::example("skewed_portal_gmsh.toml");
    let binary = ascii.replace("skewed_portal.msh", "skewed_portal_bin.msh");
    assert_ne!(ascii, binary);
    for text in [ascii, binary] {
        let dir = format!("{}/examples/decks", env!("CARGO_MANIFEST_DIR"));
        let d = vbi::deck::parse(&text, &format!("{dir}/skewed_portal_gmsh.toml"))
            .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(d.frame.len(), 24 + 20, "one frame per mesh line element");
        let r = vbi::analysis::run_one(&d, &d.analysis[0], None).unwrap();
        let vbi::analysis::Outcome::Modal(m) = r.outcome else {
            panic!("modal")
        };
        assert_eq!(r.size.dofs, 260);
        for (w, f) in m.omega().iter().zip(&deck) {
            let g = w / (2.0 * PI);
            assert!((g / f - 1.0).abs() < 1e-9, "{g} against {f}");
        }
    }
}

#[test]
fn a_mesh_group_the_deck_names_wrongly_is_an_error_with_its_key() {
    let dir = format!("{}/examples/decks", env!("CARGO_MANIFEST_DIR"));
    let text = common::example("skewed_portal_gmsh.toml")
        .replace("group = \"beam\"", "group = \"girder\"");
    let e = vbi::deck::parse(&text, &format!("{dir}/x.toml"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("frame[1].group") && e.contains("line group of the mesh"),
        "{e}"
    );
    let missing =
        common::example("skewed_portal_gmsh.toml").replace("skewed_portal.msh", "nowhere.msh");
    let e = vbi::deck::parse(&missing, &format!("{dir}/x.toml"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("mesh.file") && e.contains("cannot read the mesh"),
        "{e}"
    );
}

#[test]
fn the_skewed_portal_converges_at_the_orders_of_its_elements() {
    // no closed form for the portal: the observed orders of its first six frequencies as
    // every line's members are halved (4, 8, 16 per line), printed and checked: fourth
    // order for the modes its members bend in (Hermite, consistent mass), second for
    // mode 1, the sway across the portal's plane, which twists the beam (Saint-Venant
    // torsion of linear interpolation, (kh)²/24); frequencies from above
    let text = common::example("skewed_portal.toml");
    let runs: Vec<Vec<f64>> = [4, 8, 16, 32]
        .iter()
        .map(|&n| freqs(&common::with_elements(&text, n)))
        .collect();
    for mode in 0..6 {
        let d: Vec<f64> = runs.windows(2).map(|w| w[0][mode] - w[1][mode]).collect();
        assert!(
            d.iter().all(|x| *x > 0.0),
            "mode {}: from above {d:?}",
            mode + 1
        );
        let order = (d[1] / d[2]).log2();
        eprintln!("skewed portal mode {}: observed order {order:.2}", mode + 1);
        let expected = if mode == 0 { 1.8..2.4 } else { 3.5..4.3 };
        assert!(
            expected.contains(&order),
            "mode {}: order {order}",
            mode + 1
        );
    }
}
