//! Checks of the layer controllers and of the analyses that use them.

use super::super::error::KeyPath;
use super::super::schema::*;
use super::Checker;

/// Checks every `[[controller]]`.
pub(super) fn check(c: &mut Checker, d: &Deck) {
    let root = KeyPath::default();
    c.unique("controller", d.controller.iter().map(|x| x.name.as_str()));
    for (i, s) in d.controller.iter().enumerate() {
        let k = root.key("controller").index(i);
        let Some(layer) = d.layer.iter().find(|l| l.name == s.layer) else {
            c.fail(
                k.key("layer"),
                format!("expected the name of a [[layer]], found \"{}\"", s.layer),
            );
            continue;
        };
        let lqr = s.kind != ControllerKind::OnOff;
        for (key, v) in [("alpha", s.alpha), ("beta", s.beta)] {
            match v {
                Some(v) => c.positive(k.key(key), v, "LQR weight"),
                None if lqr => c.fail(
                    k.key(key),
                    format!("the {:?} controller needs the LQR weight `{key}`", s.kind),
                ),
                None => {}
            }
        }
        if let (Some(a), Some(b)) = (s.alpha, s.beta) {
            if lqr && a > 0.0 && b > 0.0 && !(a / b).is_finite() {
                c.fail(k.key("beta"), format!("the LQR weights overflow: α/β = {a:e}/{b:e} is not a finite number, so no finite gains exist; expected weights whose ratio is finite"));
            }
        }
        if s.kind == ControllerKind::ActiveModalLqr {
            if s.modes.is_empty() || s.modes.len() > 8 {
                c.fail(
                    k.key("modes"),
                    format!(
                        "expected 1 to 8 controlled modes (1-based), found {}",
                        s.modes.len()
                    ),
                );
            }
            for (j, m) in s.modes.iter().enumerate() {
                if *m < 1 {
                    c.fail(
                        k.key("modes").index(j),
                        format!("expected a mode number ≥ 1, found {m}"),
                    );
                }
            }
        } else {
            match s.mode {
                Some(m) if m >= 1 => {}
                Some(m) => c.fail(
                    k.key("mode"),
                    format!("expected a mode number ≥ 1, found {m}"),
                ),
                None => c.fail(
                    k.key("mode"),
                    format!(
                        "the {:?} controller needs its main `mode` (1-based)",
                        s.kind
                    ),
                ),
            }
            let range = |c: &mut Checker,
                         lo: Option<f64>,
                         hi: Option<f64>,
                         nominal: f64,
                         what: &str,
                         unit: &str|
             -> Option<f64> {
                match (lo, hi) {
                    (None, None) => Some(f64::NAN),
                    (Some(a), Some(b))
                        if a.is_finite()
                            && b.is_finite()
                            && 0.0 <= a
                            && a <= nominal
                            && nominal <= b =>
                    {
                        (b > a).then(|| (nominal - a) / (b - a)).or(Some(f64::NAN))
                    }
                    (Some(a), Some(b)) => {
                        c.fail(k.key(&format!("{what}_min")), format!("expected 0 ≤ {what}_min ≤ the layer's {what} = {nominal} ≤ {what}_max ({unit}), found {a} and {b}"));
                        None
                    }
                    _ => {
                        c.fail(
                            k.clone(),
                            format!("give both `{what}_min` and `{what}_max` ({unit}) or neither"),
                        );
                        None
                    }
                }
            };
            let sk = range(c, s.k_min, s.k_max, layer.k, "k", "N/m²");
            let sc = range(c, s.c_min, s.c_max, layer.c, "c", "N·s/m²");
            if let (Some(a), Some(b)) = (sk, sc) {
                if a.is_nan() && b.is_nan() {
                    c.fail(
                        k.clone(),
                        "a semi-active layer needs a range of K (`k_min` < `k_max`) or of C".into(),
                    );
                } else if !a.is_nan() && !b.is_nan() && (a - b).abs() > 1e-9 {
                    c.fail(k.clone(), format!("the layer's K and C must sit at the same current (seed Eq. 5-23): (K − K_min)/(K_max − K_min) = {a:.6} but (C − C_min)/(C_max − C_min) = {b:.6}"));
                }
            }
        }
        if let Some(v) = s.current_max {
            c.positive(k.key("current_max"), v, "A");
        }
        if let Some(v) = s.period {
            c.positive(k.key("period"), v, "s");
        }
        if let Some(v) = s.delay {
            c.non_negative(k.key("delay"), v, "s");
        }
        if let Some(v) = s.response_time {
            c.non_negative(k.key("response_time"), v, "s");
            if s.kind == ControllerKind::ActiveModalLqr {
                c.fail(k.key("response_time"), "a response time applies to the current of a semi_active or on_off layer, not to an active actuator force".into());
            }
        }
        if let Some(v) = s.x_ref {
            c.finite(k.key("x_ref"), v, "m");
        }
    }
}

impl Checker<'_> {
    /// An analysis naming a controller, with the way its layer change enters a step.
    pub(super) fn controller_run(
        &mut self,
        d: &Deck,
        k: KeyPath,
        (name, change): (&Option<String>, LayerChange),
        integrator: IntegratorSpec,
    ) {
        let Some(name) = name else {
            if change == LayerChange::Matrix {
                self.fail(
                    k.key("layer_change"),
                    "`layer_change` applies to an analysis with a `controller`".into(),
                );
            }
            return;
        };
        match d.controller.iter().find(|c| &c.name == name) {
            None => self.fail(
                k.key("controller"),
                format!("expected the name of a [[controller]], found \"{name}\""),
            ),
            Some(c) if change == LayerChange::Matrix && c.kind == ControllerKind::ActiveModalLqr => {
                self.fail(
                    k.key("layer_change"),
                    "the active controller changes no layer: `layer_change = \"matrix\"` needs a semi_active or on_off controller".into(),
                )
            }
            Some(_) => {}
        }
        if integrator == IntegratorSpec::Modal {
            self.fail(
                k.key("integrator"),
                "a controller needs a direct integrator (newmark, hht or generalized_alpha)".into(),
            );
        }
    }
}
