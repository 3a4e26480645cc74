//! Beams written with named nodes (`nodes = [...]`) in place of `x0`, `y`, `z`,
//! `length`/`spans`: the same model, so the same results (issue 22, 1e-12).

mod common;

/// The deck with every beam given by nodes: each `[[beam]]`'s placement keys replaced
/// by `nodes` at its start, span bounds and end, the `[[node]]`s appended.
fn by_nodes(text: &str) -> String {
    let mut out = Vec::new();
    let mut nodes = String::new();
    let blocks: Vec<&str> = text.split("\n[[").collect();
    for (i, block) in blocks.iter().enumerate() {
        let block = if i == 0 {
            block.to_string()
        } else {
            format!("[[{block}")
        };
        if !block.starts_with("[[beam]]") {
            out.push(block);
            continue;
        }
        let value = |key: &str| {
            block.lines().find_map(|l| {
                let l = l.split('#').next().unwrap_or("").trim();
                let (k, v) = l.split_once('=')?;
                (k.trim() == key).then(|| v.trim().to_string())
            })
        };
        let name = value("name").unwrap().trim_matches('"').to_string();
        let num = |key: &str| value(key).map_or(0.0, |v| v.parse::<f64>().unwrap());
        let spans: Vec<f64> = match value("spans") {
            Some(s) => (s.trim_matches(['[', ']']).split(','))
                .map(|x| x.trim().parse().unwrap())
                .collect(),
            None => vec![num("length")],
        };
        let (mut x, y, z) = (num("x0"), num("y"), num("z"));
        let mut names = Vec::new();
        for j in 0..=spans.len() {
            if j > 0 {
                // the decimal a person writes: x0 + length rounded to 1e-9 m
                x = ((x + spans[j - 1]) * 1e9).round() / 1e9;
            }
            let n = format!("{name}_{j}");
            nodes.push_str(&format!(
                "\n[[node]]\nname = \"{n}\"\nx = {x:?}\ny = {y:?}\nz = {z:?}\n"
            ));
            names.push(format!("\"{n}\""));
        }
        let kept: Vec<&str> = (block.lines())
            .filter(|l| {
                let k = l.split('=').next().unwrap_or("").trim();
                !["x0", "y", "z", "length", "spans"].contains(&k)
            })
            .collect();
        out.push(format!(
            "{}\nnodes = [{}]\n",
            kept.join("\n"),
            names.join(", ")
        ));
    }
    format!("{}\n{nodes}", out.join("\n"))
}

/// Every number of two summaries equal to `tol` relative (timings left out), as paths.
fn differences(
    a: &serde_json::Value,
    b: &serde_json::Value,
    path: &str,
    tol: f64,
    out: &mut Vec<String>,
) {
    use serde_json::Value::*;
    match (a, b) {
        (Object(x), Object(y)) => {
            for (k, v) in x {
                if ["wall_s", "elapsed_s", "deck_sha256", "deck_hash", "deck"].contains(&k.as_str())
                {
                    continue;
                }
                match y.get(k) {
                    Some(w) => differences(v, w, &format!("{path}.{k}"), tol, out),
                    None => out.push(format!("{path}.{k} missing")),
                }
            }
        }
        (Array(x), Array(y)) if x.len() == y.len() => {
            for (i, (v, w)) in x.iter().zip(y).enumerate() {
                differences(v, w, &format!("{path}[{i}]"), tol, out);
            }
        }
        (Number(x), Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            if (x - y).abs() > tol * x.abs().max(y.abs()) {
                out.push(format!("{path}: {x} against {y}"));
            }
        }
        _ if a == b => {}
        _ => out.push(format!("{path}: {a} against {b}")),
    }
}

fn same_results(example: &str) {
    let text = common::example(example);
    let nodes = by_nodes(&text);
    assert!(
        nodes.contains("nodes = [") && !nodes.contains("\nlength ="),
        "{nodes}"
    );
    let (a, _) = common::run(&format!("by_nodes_{example}_a"), &text);
    let (b, _) = common::run(&format!("by_nodes_{example}_b"), &nodes);
    let mut diff = Vec::new();
    differences(&a["analyses"], &b["analyses"], "", 1e-12, &mut diff);
    assert!(diff.is_empty(), "{example}: {diff:#?}");
}

#[test]
fn a_double_beam_written_with_nodes_gives_the_same_results() {
    same_results("ch2_case1.toml");
}

#[test]
fn the_chapter_7_bridge_written_with_nodes_gives_the_same_results() {
    same_results("ch7_v100.toml");
}
