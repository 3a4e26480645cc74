//! Wheel–rail normal contact laws P = φ(δ), with δ the compression (m) at the contact
//! point: rail top (displacement plus irregularity) minus wheel bottom, positive when
//! they overlap.

/// The Hertz constant of seed Eq. 6-18 for a wheel of radius `r` (m):
/// G = 3.86 R^−0.115 × 10⁻⁸ (m/N^{2/3}), so that δ = G P^{2/3} (the seed prints the
/// exponent inverted, see the digest §10 item 18).
pub fn hertz_constant(r: f64) -> f64 {
    3.86e-8 * r.powf(-0.115)
}

/// How a contact transmits force.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum ContactLaw {
    /// Hertz (seed Eq. 6-18): P = n (δ/G)^{3/2} for δ > 0 and P = 0 on separation, for
    /// `wheels` = n wheels sharing the contact point (2 for an axle on a planar track
    /// whose rail beam stands for both rails).
    Hertz {
        /// Hertz constant G (m/N^{2/3}).
        g: f64,
        /// Wheels acting at this point.
        wheels: f64,
    },
    /// A linear spring P = k (δ − δ₀) (bilateral: it also pulls). With δ₀ = 0 it is the
    /// spring of a moving oscillator; the linearised Hertz contact is the tangent of
    /// the Hertz law at the static compression.
    Linear {
        /// Stiffness k (N/m).
        k: f64,
        /// Compression δ₀ (m) at zero force.
        offset: f64,
    },
    /// A rigid bilateral contact δ = 0 (the moving-mass simplification): the force is
    /// whatever keeps the wheel on the rail.
    Rigid,
    /// A prescribed force P (N) whatever the compression: the wheel load of the
    /// moving-force model (Frýba 1999, ch. 1), carried by the coupled solution.
    Constant {
        /// The force P (N, pressing the wheel on the rail).
        force: f64,
    },
}

impl ContactLaw {
    /// The force φ(δ) (N) and its derivative dφ/dδ (N/m) of a force law; `None` for the
    /// rigid constraint.
    pub fn force(&self, delta: f64) -> Option<(f64, f64)> {
        match *self {
            ContactLaw::Hertz { g, wheels } => Some(if delta > 0.0 {
                let s = (delta / g).sqrt();
                (wheels * s * s * s, wheels * 1.5 * s / g)
            } else {
                (0.0, 0.0)
            }),
            ContactLaw::Linear { k, offset } => Some((k * (delta - offset), k)),
            ContactLaw::Rigid => None,
            ContactLaw::Constant { force } => Some((force, 0.0)),
        }
    }

    /// Whether the contact can only push (it separates instead of pulling).
    pub fn unilateral(&self) -> bool {
        matches!(self, ContactLaw::Hertz { .. })
    }

    /// The tangent of this law at compression δ as a linear law (the linearised contact);
    /// other laws are returned unchanged.
    pub fn linearised_at(&self, delta: f64) -> ContactLaw {
        match self.force(delta) {
            Some((p, k)) if self.unilateral() && k > 0.0 => ContactLaw::Linear {
                k,
                offset: delta - p / k,
            },
            _ => *self,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hertz_constant_and_static_compression_match_the_digest() {
        // digest §6.4: R = 0.445 m gives G = 4.2367e-8; 93.88 kN gives δ = 8.75e-5 m
        let g = hertz_constant(0.445);
        assert!((g - 4.2367e-8).abs() < 1e-12, "{g}");
        let delta = g * 93.88e3f64.powf(2.0 / 3.0);
        assert!((delta - 8.75e-5).abs() < 1e-7, "{delta}");
        let law = ContactLaw::Hertz { g, wheels: 1.0 };
        let (p, _) = law.force(delta).unwrap();
        assert!((p - 93.88e3).abs() < 1e-6 * 93.88e3);
        assert_eq!(law.force(-1e-6), Some((0.0, 0.0)));
    }

    #[test]
    fn hertz_tangent_is_the_derivative_and_the_linearised_law_touches_it() {
        let law = ContactLaw::Hertz {
            g: hertz_constant(0.445),
            wheels: 2.0,
        };
        let d = 8e-5;
        let h = 1e-9;
        let (p, k) = law.force(d).unwrap();
        let fd = (law.force(d + h).unwrap().0 - law.force(d - h).unwrap().0) / (2.0 * h);
        assert!((k - fd).abs() < 1e-6 * k, "{k} {fd}");
        let lin = law.linearised_at(d);
        let (pl, kl) = lin.force(d).unwrap();
        assert!((pl - p).abs() < 1e-9 * p && kl == k);
    }
}
