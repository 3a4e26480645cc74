//! Batches of bridges (`vbi batch`, issue 24, point 3): each row of a bridges' CSV is the
//! template deck with its span, supports, I, A, damping and midspan point set; its
//! results in one table. Checked against the hand-made deck of a row (bit for bit), the
//! first frequency of the FE model against the row's f₁ (Blevins 1979, Table 8-1:
//! λ₁ = π simply supported, 4.730 clamped), sharding, and bad tables.

mod common;
use common::*;

/// examples/batch/hslm_template.toml with its first two analyses (HSLM-A1, A2) over
/// 150–420 km/h in 30 km/h steps.
fn short_template() -> String {
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/batch/hslm_template.toml"),
    )
    .unwrap();
    let mut parts = text.split("[[analysis]]");
    let model = parts.next().unwrap();
    let two: Vec<&str> = parts.take(2).collect();
    format!("{model}[[analysis]]{}[[analysis]]{}", two[0], two[1])
        .replace("speeds_kmh = [150, 420, 5]", "speeds_kmh = [150, 420, 30]")
}

const BRIDGES: &str = "name,span_m,mass_kg_m,f1_hz,zeta,support
B20,20.0,18000,7.5,0.01,simply_supported
B32,32.0,30000,5.2,0.01,simply_supported
B20c,20.0,18000,11.0,0.015,clamped
";

/// Writes the template and the bridges into a scratch folder; returns their paths.
fn inputs(test: &str, bridges: &str) -> (std::path::PathBuf, std::path::PathBuf) {
    let dir = scratch(test);
    let (t, b) = (dir.join("template.toml"), dir.join("bridges.csv"));
    std::fs::write(&t, short_template()).unwrap();
    std::fs::write(&b, bridges).unwrap();
    (t, b)
}

/// Runs `vbi batch` into `out`; returns the exit code, stdout and stderr.
fn batch(
    t: &std::path::Path,
    b: &std::path::Path,
    out: &std::path::Path,
    more: &[&str],
) -> (i32, String, String) {
    let mut args = vec![
        "batch",
        t.to_str().unwrap(),
        b.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(more);
    vbi(&args)
}

#[test]
fn each_row_is_the_run_of_its_bridge_deck() {
    let (t, b) = inputs("batch_rows", BRIDGES);
    let out = t.parent().unwrap().join("out");
    let (code, stdout, err) = batch(&t, &b, &out, &[]);
    assert_eq!(code, 0, "{err}");
    assert!(
        stdout.contains("batch: 3 bridges, 6 rows (0 failed)"),
        "{stdout}"
    );
    let table = history_text(&out.join("batch.csv"));
    assert_eq!(table.len(), 6);
    // B32 by hand: EI = m (2π f1 L²/λ1²)², I = EI/E, A = m/ρ, Rayleigh ζ at f1 and
    // f3 = 9 f1, the midspan point at L/2 (the template's is at 16 m of 32 m)
    let (l, m, f1, zeta) = (32.0f64, 30000.0f64, 5.2f64, 0.01);
    let pi = std::f64::consts::PI;
    let ei = m * (std::f64::consts::TAU * f1 * l * l / (pi * pi)).powi(2);
    let scale = (ei / m).sqrt() / (std::f64::consts::TAU * l * l);
    let l3 = 3.0 * pi;
    let (f1_exact, f3_exact) = (pi * pi * scale, l3 * l3 * scale);
    let deck = short_template()
        .replace("I = 10.0 ", &format!("I = {:?} ", ei / 3.45e10))
        .replace("A = 12.0 ", &format!("A = {:?} ", m / 2500.0))
        .replace(
            "rayleigh = { f1_hz = 5.2, zeta1 = 0.01, f2_hz = 46.8, zeta2 = 0.01 }",
            &format!("rayleigh = {{ f1_hz = {f1_exact:?}, zeta1 = {zeta:?}, f2_hz = {f3_exact:?}, zeta2 = {zeta:?} }}"),
        );
    assert!(!deck.contains("f2_hz = 46.8,"), "{deck}");
    let (s, _) = run("batch_rows_b32", &deck);
    for (row, analysis) in table
        .iter()
        .filter(|r| r["bridge"] == "B32")
        .zip(["A1", "A2"])
    {
        assert_eq!(row["analysis"], analysis);
        let p = &s["analyses"][analysis]["points"]["midspan"];
        for (column, key) in [
            ("uz_abs_max_m", "uz_abs_max_m"),
            ("az_filtered_abs_max_m_s2", "az_filtered_abs_max_m_s2"),
            ("daf_max", "daf_max"),
            (
                "speed_at_az_filtered_max_kmh",
                "speed_at_az_filtered_max_kmh",
            ),
        ] {
            let v: f64 = row[column].parse().unwrap();
            assert_eq!(v, p[key].as_f64().unwrap(), "B32 {analysis} {column}");
        }
        let pass = p["checks"]["acceleration_pass"].as_bool().unwrap();
        assert_eq!(row["acceleration_pass"], pass.to_string());
    }
    // the FE model's f1 is the row's: the conversion f1 -> EI for both supports
    // (64 elements: the Hermite beam's first frequency is exact to about 1e-9)
    for r in &table {
        let given: f64 = match r["bridge"].as_str() {
            "B20" => 7.5,
            "B32" => 5.2,
            _ => 11.0,
        };
        let fe: f64 = r["f1_hz"].parse().unwrap();
        assert!(
            (fe - given).abs() < 1e-6 * given,
            "{}: {fe} vs {given}",
            r["bridge"]
        );
    }
}

/// The rows of a CSV file as column → text maps.
fn history_text(path: &std::path::Path) -> Vec<std::collections::HashMap<String, String>> {
    let mut rd = csv::Reader::from_path(path).unwrap();
    let header: Vec<String> = rd.headers().unwrap().iter().map(String::from).collect();
    rd.records()
        .map(|r| {
            let r = r.unwrap();
            header
                .iter()
                .cloned()
                .zip(r.iter().map(String::from))
                .collect()
        })
        .collect()
}

#[test]
fn sharded_batches_merge_into_the_unsharded_table_byte_for_byte() {
    let (t, b) = inputs("batch_shards", BRIDGES);
    let dir = t.parent().unwrap().to_path_buf();
    let whole = dir.join("whole");
    assert_eq!(batch(&t, &b, &whole, &[]).0, 0);
    let mut shards = Vec::new();
    for i in 1..=2 {
        let o = dir.join(format!("shard{i}"));
        let (code, _, err) = batch(&t, &b, &o, &["--shard", &format!("{i}/2")]);
        assert_eq!(code, 0, "{err}");
        shards.push(o);
    }
    let merged = dir.join("merged");
    let mut more = vec!["--merge"];
    more.extend(shards.iter().map(|s| s.to_str().unwrap()));
    let (code, stdout, err) = batch(&t, &b, &merged, &more);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("3 bridges from 2 shards"), "{stdout}");
    let read = |d: &std::path::Path| std::fs::read(d.join("batch.csv")).unwrap();
    assert_eq!(read(&merged), read(&whole));
    // a missing shard is refused by the bridge it lacks
    let (code, _, err) = batch(
        &t,
        &b,
        &dir.join("half"),
        &["--merge", shards[0].to_str().unwrap()],
    );
    assert_ne!(code, 0);
    assert!(err.contains("is in none of the shards' tables"), "{err}");
}

#[test]
fn a_bad_bridge_table_is_refused_with_its_line_and_column() {
    for (table, expected) in [
        ("name,span_m,mass_kg_m\nB1,20,18000\n", "expected exactly one of the columns \"EI_Nm2\" and \"f1_hz\""),
        ("name,span_m,f1_hz\nB1,20,7.5\n", "bridges.csv:1: the column \"mass_kg_m\" is missing"),
        ("name,mass_kg_m,f1_hz\nB1,18000,7.5\n", "bridges.csv:1: expected exactly one of the columns \"span_m\" and \"spans_m\""),
        ("name,span_m,mass_kg_m,f1_hz,colour\nB1,20,18000,7.5,red\n", "bridges.csv:1: unknown column \"colour\""),
        ("name,span_m,mass_kg_m,f1_hz\nB1,20,18000,7.5\nB2,-3,18000,7.5\n", "bridges.csv:3: column \"span_m\": expected a positive number, found \"-3\""),
        ("name,span_m,mass_kg_m,f1_hz\nB1,20,18000,7.5\nB1,25,18000,7.5\n", "bridges.csv:3: bridge \"B1\" is listed twice"),
        ("name,span_m,mass_kg_m,f1_hz,support\nB1,20,18000,7.5,fixed\n", "bridges.csv:2: column \"support\": expected \"simply_supported\" or \"clamped\", found \"fixed\""),
        ("name,span_m,mass_kg_m,f1_hz,zeta\nB1,20,18000,7.5,1.5\n", "bridges.csv:2: column \"zeta\": expected a damping ratio in [0, 1), found \"1.5\""),
        ("name,span_m,mass_kg_m,f1_hz\n../up,20,18000,7.5\n", "bridges.csv:2: column \"name\": expected a plain name"),
    ] {
        let (t, b) = inputs("batch_bad", table);
        let (code, _, err) = batch(&t, &b, &t.parent().unwrap().join("out"), &[]);
        assert_ne!(code, 0, "{table}");
        assert!(err.contains(expected), "{table}: {err}");
    }
    // a row that the template cannot take fails that bridge, named, and the others run
    let (t, b) = inputs(
        "batch_bad_row",
        "name,span_m,mass_kg_m,f1_hz,zeta\nB1,20,18000,7.5,0.01\n",
    );
    let text = short_template().replace(
        "rayleigh = { f1_hz = 5.2, zeta1 = 0.01, f2_hz = 46.8, zeta2 = 0.01 }",
        "en_damping = { bridge = \"prestressed_concrete\" }",
    );
    std::fs::write(&t, text).unwrap();
    let (code, _, err) = batch(&t, &b, &t.parent().unwrap().join("out"), &[]);
    assert_ne!(code, 0);
    assert!(
        err.contains("bridge \"B1\"")
            && err.contains("take `en_damping`, and the row gives `zeta`"),
        "{err}"
    );
}

#[test]
fn a_continuous_bridge_of_two_equal_spans_has_the_single_span_frequency() {
    // two equal spans continuous over a simply supported pier: the lowest mode is each
    // span's simply supported one, antisymmetric about the pier (Blevins 1979, Table
    // 8-1 and §8.3): f1 = π/(2L²) √(EI/m), L = 25 m, EI = 2e11 N·m², m = 20 t/m
    let (t, b) = inputs(
        "batch_spans",
        "name,spans_m,mass_kg_m,EI_Nm2\nC2,25;25,20000,2e11\n",
    );
    let out = t.parent().unwrap().join("out");
    let (code, _, err) = batch(&t, &b, &out, &[]);
    assert_eq!(code, 0, "{err}");
    let table = history_text(&out.join("batch.csv"));
    let exact = std::f64::consts::PI / (2.0 * 25.0f64.powi(2)) * (2e11f64 / 20000.0).sqrt();
    for r in &table {
        let fe: f64 = r["f1_hz"].parse().unwrap();
        assert!((fe - exact).abs() < 1e-6 * exact, "{fe} vs {exact}");
        // the template's midspan point is now the first span's middle
        let uz: f64 = r["uz_abs_max_m"].parse().unwrap();
        assert!(uz > 0.0, "{r:?}");
    }
    // f1_hz or zeta with several spans is refused by the row
    let (t, b) = inputs(
        "batch_spans_bad",
        "name,spans_m,mass_kg_m,f1_hz\nC2,25;25,20000,5\n",
    );
    let (code, _, err) = batch(&t, &b, &t.parent().unwrap().join("out"), &[]);
    assert_ne!(code, 0);
    assert!(
        err.contains("bridges.csv:2: a continuous bridge (several spans) needs `EI_Nm2`"),
        "{err}"
    );
}
