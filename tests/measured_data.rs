//! Measured data read by column name (issue 21, point 4): an irregularity profile, an
//! axle list and a load time series in CSV files with named columns, delimiters, comment
//! lines and units give the results of the same data entered the existing way (the
//! two-column files, the deck's own table); and what is wrong in such a file is named.

mod common;
use common::*;

/// x (m) and r (m) of a smooth profile over the wheels' path of crh5_32m_v100.toml.
fn profile() -> Vec<(f64, f64)> {
    (0..=1800)
        .map(|i| {
            let x = -60.0 + 0.1 * i as f64;
            let r = 1e-3 * (std::f64::consts::TAU * x / 7.3).sin()
                + 5e-4 * (std::f64::consts::TAU * x / 23.1 + 0.4).sin();
            (x, r)
        })
        .collect()
}

/// crh5_32m_v100.toml with its FRA irregularity replaced by `irregularity` (a TOML
/// inline table) and a crossing of 0.3 s.
fn crh5_deck(irregularity: &str) -> String {
    let text = example("crh5_32m_v100.toml");
    let (head, rest) = text.split_once("[track.irregularity]").unwrap();
    let (_, analyses) = rest.split_once("[[analysis]]").unwrap();
    format!("{head}irregularity = {irregularity}\n\n[[analysis]]{analyses}")
        .replace("duration = 0.62", "duration = 0.3")
}

/// Runs `deck` (written into `dir`) into `dir/out`; the midspan history's bytes.
fn crossing(dir: &std::path::Path, deck: &str) -> Vec<u8> {
    std::fs::write(dir.join("deck.toml"), deck).unwrap();
    let out = dir.join("out");
    let (code, _, err) = vbi(&[
        "run",
        dir.join("deck.toml").to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "-q",
    ]);
    assert_eq!(code, 0, "{err}");
    std::fs::read(out.join("crossing_history.csv")).unwrap()
}

#[test]
fn a_measured_irregularity_by_column_name_drives_a_train_as_the_two_column_file_does() {
    let p = profile();
    let plain = scratch("measured_plain");
    let mut two = String::from("x_m,r_m\n");
    for (x, r) in &p {
        two.push_str(&format!("{x},{r}\n"));
    }
    std::fs::write(plain.join("track.csv"), two).unwrap();
    let expected = crossing(
        &plain,
        &crh5_deck(r#"{ type = "csv", file = "track.csv" }"#),
    );

    // the same numbers among other columns, in another order, `;`-separated, commented
    let named = scratch("measured_named");
    let mut text =
        String::from("# survey of the up line\n# chainage in m\nlevel_m;lat_mm;chainage_m\n");
    for (x, r) in &p {
        text.push_str(&format!("{r};0.0;{x}\n# a remark\n"));
    }
    std::fs::write(named.join("survey.csv"), text).unwrap();
    let deck = crh5_deck(
        r##"{ type = "csv", file = "survey.csv", x = "chainage_m", value = "level_m", delimiter = ";", comment = "#" }"##,
    );
    assert_eq!(
        crossing(&named, &deck),
        expected,
        "the history differs from the two-column file's"
    );

    // in km and mm, tab-separated: the same decimals with the exponent moved, read to
    // the same doubles (vbi moves the exponent back rather than multiplying)
    let units = scratch("measured_units");
    let mut text = String::from("km\tmm\n");
    for (x, r) in &p {
        text.push_str(&format!("{}\t{}\n", shift(*x, -3), shift(*r, 3)));
    }
    std::fs::write(units.join("survey.tsv"), text).unwrap();
    let deck = crh5_deck(
        r#"{ type = "csv", file = "survey.tsv", x = "km", value = "mm", x_unit = "km", unit = "mm", delimiter = "\t" }"#,
    );
    assert_eq!(
        crossing(&units, &deck),
        expected,
        "the history differs from the m file's"
    );
}

/// `v` written in scientific notation with its decimal exponent moved by `by`: the same
/// decimal digits, 10^by times the value.
fn shift(v: f64, by: i32) -> String {
    let s = format!("{v:e}");
    let (m, e) = s.split_once('e').unwrap();
    format!("{m}e{}", e.parse::<i32>().unwrap() + by)
}

/// A 10 m beam under the moving axles of `load` (TOML keys of the load) at 20 m/s.
fn axle_deck(load: &str) -> String {
    format!(
        "{}[[load]]\ntype = \"moving\"\nbeam = \"b\"\nspeed = 20.0\n{load}\n[[analysis]]\ntype = \"transient\"\nname = \"run\"\ndt = 1e-3\nduration = 0.6\npoints = [{{ name = \"mid\", beam = \"b\", x = 5.0 }}]\n",
        span_10m(20)
    )
}

#[test]
fn a_named_axle_list_in_kn_equals_the_two_column_one() {
    let a = scratch("axles_plain");
    std::fs::write(
        a.join("axles.csv"),
        "x_m,load_N\n0,120000\n2.5,120000\n15,80000\n",
    )
    .unwrap();
    let b = scratch("axles_named");
    std::fs::write(
        b.join("axles.csv"),
        "% a two-car train\ncar;P_kN;offset_m\n1;120;0\n1;120;2.5\n2;80;15\n",
    )
    .unwrap();
    let expected = crossing_of(&a, &axle_deck("axles_csv = \"axles.csv\""));
    let got = crossing_of(
        &b,
        &axle_deck(
            "axles_csv = \"axles.csv\"\naxles_columns = { x = \"offset_m\", load = \"P_kN\", load_unit = \"kN\", delimiter = \";\", comment = \"%\" }",
        ),
    );
    assert_eq!(got, expected);
}

/// Runs `deck` in `dir`; the history of analysis "run".
fn crossing_of(dir: &std::path::Path, deck: &str) -> Vec<u8> {
    std::fs::write(dir.join("deck.toml"), deck).unwrap();
    let (code, _, err) = vbi(&[
        "run",
        dir.join("deck.toml").to_str().unwrap(),
        "--out",
        dir.join("out").to_str().unwrap(),
        "-q",
    ]);
    assert_eq!(code, 0, "{err}");
    std::fs::read(dir.join("out/run_history.csv")).unwrap()
}

/// A 10 m beam under a point force at midspan whose time function is `time`.
fn series_deck(time: &str) -> String {
    format!(
        "{}[[load]]\ntype = \"point\"\nbeam = \"b\"\nx = 5.0\nfz = 1.0\ntime = {time}\n[[analysis]]\ntype = \"transient\"\nname = \"run\"\ndt = 1e-3\nduration = 0.5\npoints = [{{ name = \"mid\", beam = \"b\", x = 5.0 }}]\n",
        span_10m(20)
    )
}

#[test]
fn a_load_time_series_from_csv_equals_the_deck_table() {
    let t: Vec<f64> = (0..=40).map(|i| 0.01 * i as f64).collect();
    let g: Vec<f64> = t.iter().map(|t| -1e4 * (30.0 * t).sin()).collect();
    let list = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let a = scratch("series_table");
    let expected = crossing_of(
        &a,
        &series_deck(&format!(
            "{{ type = \"table\", t = [{}], value = [{}] }}",
            list(&t),
            list(&g)
        )),
    );
    let b = scratch("series_csv");
    let mut text = String::from("time_ms,force_N\n");
    for (t, g) in t.iter().zip(&g) {
        text.push_str(&format!("{},{g}\n", shift(*t, 3)));
    }
    std::fs::write(b.join("force.csv"), text).unwrap();
    let got = crossing_of(
        &b,
        &series_deck(
            "{ type = \"csv\", file = \"force.csv\", t = \"time_ms\", value = \"force_N\", t_unit = \"ms\" }",
        ),
    );
    assert_eq!(got, expected);
}

/// `vbi check` of `deck` with `files` beside it: exit status and stderr.
fn check_with(test: &str, deck: &str, files: &[(&str, &str)]) -> (i32, String) {
    let dir = scratch(test);
    for (name, text) in files {
        std::fs::write(dir.join(name), text).unwrap();
    }
    std::fs::write(dir.join("deck.toml"), deck).unwrap();
    let (code, _, err) = vbi(&["check", dir.join("deck.toml").to_str().unwrap()]);
    (code, err)
}

#[test]
fn what_is_wrong_in_a_measured_file_is_named_with_its_line_and_column() {
    let series = |time: &str| series_deck(time);
    let cases: [(&str, &str, &str, &[&str]); 6] = [
        (
            "missing_column",
            "{ type = \"csv\", file = \"f.csv\", t = \"t_s\", value = \"F\" }",
            "time_s,F\n0,1\n",
            &[
                "key `load[0].time.file`",
                "no column \"t_s\"",
                "[\"time_s\", \"F\"]",
            ],
        ),
        (
            "not_increasing",
            "{ type = \"csv\", file = \"f.csv\", t = \"t\", value = \"F\", comment = \"#\" }",
            "t,F\n# first\n0,1\n0.2,1\n0.1,1\n",
            &["f.csv:5: t must increase strictly"],
        ),
        (
            "nan",
            "{ type = \"csv\", file = \"f.csv\", t = \"t\", value = \"F\" }",
            "t,F\n0,1\n0.1,NaN\n",
            &["f.csv:3: column \"F\" (g): expected a finite number"],
        ),
        (
            "unit",
            "{ type = \"csv\", file = \"f.csv\", t_unit = \"min\" }",
            "t,F\n0,1\n",
            &[
                "key `load[0].time.t_unit`",
                "expected one of [\"s\", \"ms\"], found \"min\"",
            ],
        ),
        (
            "delimiter",
            "{ type = \"csv\", file = \"f.csv\", delimiter = \";;\" }",
            "t,F\n0,1\n",
            &[
                "key `load[0].time.delimiter`",
                "expected one ASCII character",
            ],
        ),
        (
            "half_named",
            "{ type = \"csv\", file = \"f.csv\", t = \"t\" }",
            "t,F\n0,1\n",
            &[
                "key `load[0].time.value`",
                "name every column (`t` and `value`) or none",
            ],
        ),
    ];
    for (name, time, file, expected) in cases {
        let (code, err) = check_with(
            &format!("measured_{name}"),
            &series(time),
            &[("f.csv", file)],
        );
        assert_eq!(code, 2, "{name}: {err}");
        for e in expected {
            assert!(err.contains(e), "{name}: no {e:?} in {err}");
        }
    }
    // an axle list whose x goes back, by its line
    let (code, err) = check_with(
        "measured_axles_back",
        &axle_deck("axles_csv = \"a.csv\"\naxles_columns = { x = \"x\", load = \"P\" }"),
        &[("a.csv", "P,x\n1,0\n1,3\n1,2\n")],
    );
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("a.csv:4: x must not decrease"), "{err}");
}
