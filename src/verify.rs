//! `vbi verify`: a double-beam deck solved both by FE and by the exact solution
//! ([`solvers::analytical::double_beam`]), compared mode by mode.

use crate::analysis::{run_one, Outcome};
use crate::deck::{Analysis, Deck, EndSpec};
use solvers::analytical::double_beam::{Beam, DoubleBeam, End};

/// One compared mode.
#[derive(Clone, Debug, PartialEq)]
pub struct ModeComparison {
    /// Mode number (1-based).
    pub mode: usize,
    /// FE ω (rad/s).
    pub fe: f64,
    /// Exact ω (rad/s).
    pub exact: f64,
    /// |FE − exact| / exact (absolute error for ω = 0).
    pub rel_error: f64,
}

/// The comparison of one modal analysis.
#[derive(Clone, Debug)]
pub struct Verification {
    /// Analysis name.
    pub analysis: String,
    /// Per mode.
    pub modes: Vec<ModeComparison>,
    /// Exact roots below the FE cut (between the last compared FE mode and the next),
    /// which must equal the number of compared modes: the root-count cross-check.
    pub exact_count_below_cut: usize,
    /// The cut (rad/s).
    pub cut: f64,
}

/// Builds the exact model of a deck's double beam with the analysis' layer overrides, or
/// says why the deck is outside what the exact solution covers.
pub fn exact_model(d: &Deck, a: &Analysis) -> Result<DoubleBeam, String> {
    if d.beam.len() != 2 || d.layer.len() != 1 {
        return Err(format!(
            "the exact solution covers two beams joined by one layer; the deck has {} beams and {} layers",
            d.beam.len(),
            d.layer.len()
        ));
    }
    if !d.spring.is_empty() || !d.mass.is_empty() {
        return Err("the exact solution does not cover discrete springs or point masses".into());
    }
    let layer = &d.layer[0];
    let o = a.layers().get(&layer.name).cloned().unwrap_or_default();
    let (k, c) = (o.k.unwrap_or(layer.k), o.c.unwrap_or(layer.c));
    if c != 0.0 {
        return Err("the exact solution covers elastic layers (c = 0) only so far".into());
    }
    let beam = |name: &str| -> Result<(Beam, f64), String> {
        let b = d
            .beam
            .iter()
            .find(|b| b.name == name)
            .expect("validated layer reference");
        let l = match (&b.length, &b.spans) {
            (Some(l), None) => *l,
            (None, Some(s)) if s.len() == 1 => s[0],
            _ => {
                return Err(format!(
                    "beam \"{name}\" has several spans: the exact solution covers single spans"
                ))
            }
        };
        let s = d
            .section
            .iter()
            .find(|s| s.name == b.section)
            .expect("validated section");
        let ei =
            s.ei.unwrap_or_else(|| s.e.unwrap_or(0.0) * s.i.unwrap_or(0.0));
        let m =
            s.m.unwrap_or_else(|| s.rho.unwrap_or(0.0) * s.a.unwrap_or(0.0));
        let end = |e: &EndSpec| -> Result<End, String> {
            Ok(match e {
                EndSpec::SimplySupported => End::SimplySupported,
                EndSpec::Clamped => End::Clamped,
                EndSpec::Free => End::Free,
                EndSpec::Elastic { kz, kr, cz, cr } if *cz == 0.0 && *cr == 0.0 => {
                    End::Elastic { kz: *kz, kr: *kr }
                }
                EndSpec::Elastic { .. } => {
                    return Err("end dashpots are not covered by the exact solution yet".into())
                }
                EndSpec::SeedSpring { .. } => End::Elastic { kz: k, kr: 0.0 },
            })
        };
        Ok((
            Beam {
                ei,
                m,
                start: end(&b.start)?,
                end: end(&b.end)?,
            },
            l,
        ))
    };
    let (upper, l) = beam(&layer.upper)?;
    let (lower, _) = beam(&layer.lower)?;
    let db = DoubleBeam {
        length: l,
        upper,
        lower,
        k,
    };
    db.validate().map_err(|e| e.to_string())?;
    Ok(db)
}

/// Runs the FE modal analysis (with one extra mode for the cut) and the exact solution.
pub fn verify_one(d: &Deck, a: &Analysis) -> Result<Verification, String> {
    let Analysis::Modal {
        name,
        modes,
        layers,
        method,
        shift,
        ..
    } = a
    else {
        return Err("only undamped modal analyses are verified so far".into());
    };
    let Some(n) = modes.map(|n| n as usize) else {
        return Err("verify needs `modes` (a count), not a band".into());
    };
    let db = exact_model(d, a)?;
    let extended = Analysis::Modal {
        name: name.clone(),
        modes: Some(n as i64 + 1),
        band_hz: None,
        method: *method,
        shift: *shift,
        damped: false,
        layers: layers.clone(),
    };
    let r = run_one(d, &extended, None).map_err(|e| e.to_string())?;
    let Outcome::Modal(m) = r.outcome else {
        unreachable!("modal analysis")
    };
    let fe = m.omega();
    // FE frequencies bound the exact ones from above (consistent mass) or lie close to
    // them (lumped): the cut halfway to the next FE mode leaves exactly n exact roots below
    let cut = 0.5 * (fe[n - 1] + fe[n]);
    let exact = db
        .natural_frequencies(cut, &fe)
        .map_err(|e| e.to_string())?;
    let modes = (0..n.min(exact.len()))
        .map(|i| ModeComparison {
            mode: i + 1,
            fe: fe[i],
            exact: exact[i],
            rel_error: if exact[i] > 0.0 {
                (fe[i] - exact[i]).abs() / exact[i]
            } else {
                fe[i].abs()
            },
        })
        .collect();
    Ok(Verification {
        analysis: name.clone(),
        modes,
        exact_count_below_cut: exact.len(),
        cut,
    })
}
