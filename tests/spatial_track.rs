//! Spatial CRH5 cars on the spatial floating-slab bridge (examples/decks/
//! ch7_v100_spatial.toml) and on the plane one (ch7_v100_spatial_cars.toml) against the
//! vertical-plane model of the same bridge (ch7_v100.toml).

mod common;

/// The passive analysis of a deck over its first `duration` seconds, without the others.
fn passive_only(text: &str, duration: &str) -> String {
    let model = common::model_part(text);
    let passive = text
        .split("[[analysis]]")
        .find(|a| a.contains("name = \"passive\""))
        .expect("passive analysis")
        .replace("duration = 0.76", &format!("duration = {duration}"));
    let passive = passive.split("[study]").next().unwrap();
    let passive = passive.split("[[study.compare]]").next().unwrap();
    format!("{model}[[analysis]]{passive}")
}

#[test]
fn spatial_cars_give_the_vertical_models_response_on_either_bridge() {
    // Consistency across models: the train's vertical loads are symmetric but for the
    // cross-level irregularity and the cars' roll, so slab and girder midspan peaks with
    // spatial cars (34 DOFs each, creep, vertical + alignment + cross-level irregularity)
    // lie within 2 % of the plane model's (10-DOF cars, vertical irregularity), both on
    // the spatial bridge (two rails, slab and girder with torsion; ch7_v100_spatial.toml)
    // and on the plane bridge with a laterally rigid track (both wheels of a wheelset on
    // the one two-rail beam; ch7_v100_spatial_cars.toml). Found (0.4 s): within 0.5 % on
    // either. The wheels' lateral forces and Y/Q reach summary.json, finite.
    let plane = passive_only(&common::example("ch7_v100.toml"), "0.4");
    let (c, e, s) = common::run_text("spatial_track_2d", &plane);
    assert_eq!(c, 0, "{e}");
    let s = s.unwrap();
    let b = &s["analyses"]["passive"];
    for (deck, out) in [
        ("ch7_v100_spatial.toml", "spatial_track_3d"),
        ("ch7_v100_spatial_cars.toml", "spatial_track_cars"),
    ] {
        let spatial = passive_only(&common::example(deck), "0.4");
        let (c, e, s) = common::run_text(out, &spatial);
        assert_eq!(c, 0, "{deck}: {e}");
        let s = s.unwrap();
        let a = &s["analyses"]["passive"];
        for point in ["slab_mid", "girder_mid"] {
            let (x, y) = (
                a["points"][point]["uz_abs_max_m"].as_f64().unwrap(),
                b["points"][point]["uz_abs_max_m"].as_f64().unwrap(),
            );
            assert!(
                (x / y - 1.0).abs() < 0.02,
                "{deck}, {point}: spatial cars {x} m vs plane {y} m"
            );
        }
        let v = &a["vehicle"];
        assert_eq!(v["dofs"].as_u64(), Some(3 * 34), "{deck}");
        assert_eq!(v["wheels_lateral"].as_object().unwrap().len(), 24, "{deck}");
        let q = v["Y_over_Q_max"].as_f64().unwrap();
        assert!(q.is_finite() && q > 0.0, "{deck}: Y/Q {q}");
        assert!(v["ay_abs_max_m_s2"].as_f64().unwrap() > 0.0, "{deck}");
    }
}

#[test]
fn spatial_wheels_are_drawn_on_their_rails_in_the_vtk_frames() {
    // the vehicle part of each VTK frame puts a spatial car's wheels at ±b (+ the
    // wheelset's lateral displacement, under 12 mm; b = 0.74638 m from the contact table)
    let text = passive_only(&common::example("ch7_v100_spatial.toml"), "0.02")
        + "\n[output]\nvtk = true\nvtk_every = 100\n";
    let (code, err, _) = common::run_text("spatial_track_vtk", &text);
    assert_eq!(code, 0, "{err}");
    let out = common::out_dir("spatial_track_vtk");
    let dir = out.join("passive_vtk");
    let mut checked = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let file = e.unwrap().path();
        if !file.to_string_lossy().contains("_vehicles_") {
            continue;
        }
        let v = vtkio::Vtk::import(&file).unwrap();
        let vtkio::model::DataSet::UnstructuredGrid { pieces, .. } = v.data else {
            panic!("unstructured grid")
        };
        let vtkio::model::Piece::Inline(piece) = &pieces[0] else {
            panic!("inline piece")
        };
        let pts: Vec<f64> = piece.points.cast_into().unwrap();
        // 3 cars × 7 bodies, then 3 × 8 wheels alternating left, right
        let wheels = &pts[3 * 21..];
        assert_eq!(wheels.len(), 3 * 24);
        for (w, p) in wheels.chunks(3).enumerate() {
            let side = if w % 2 == 0 { 1.0 } else { -1.0 };
            assert!(
                (p[1] - side * 0.74638).abs() < 0.012,
                "{}: wheel {w} at y = {}",
                file.display(),
                p[1]
            );
        }
        checked += 1;
    }
    assert!(checked >= 2, "vehicle frames found: {checked}");
}
