//! Beam lines as a track: the rails of a track are beams (one, or left and right) whose
//! elements answer where a contact at x acts ([`fe_core::coupling::Track`]).

use crate::LineShape;
use fe_core::coupling::{Site, Track};

/// The equations of a beam element's four bending DOFs in one plane (`None` where fixed)
/// with the element's interpolation of that plane.
pub type PlaneEqs = ([Option<usize>; 4], LineShape);

/// Rails on beam lines sharing their stations: per rail, per element, the equations and
/// interpolation of the vertical [uz, ry] and the lateral [uy, rz] plane (empty lists
/// where the beams have no lateral plane).
#[derive(Clone, Debug)]
pub struct BeamRails {
    /// The stations x₀ < x₁ < … (m) of the rail beams' nodes.
    pub stations: Vec<f64>,
    /// Per rail: the vertical and lateral planes of each element.
    pub rails: Vec<[Vec<PlaneEqs>; 2]>,
}

impl BeamRails {
    /// The element under x (m) and the local coordinate ξ ∈ [0, 1] there, or `None`
    /// beyond the rails.
    fn locate(&self, x: f64) -> Option<(usize, f64)> {
        let s = &self.stations;
        let (first, last) = (*s.first()?, *s.last()?);
        if !(first..=last).contains(&x) || s.len() < 2 {
            return None;
        }
        let e = s
            .partition_point(|&p| p <= x)
            .saturating_sub(1)
            .min(s.len() - 2);
        Some((e, (x - s[e]) / (s[e + 1] - s[e])))
    }
}

impl Track for BeamRails {
    fn rails(&self) -> usize {
        self.rails.len()
    }

    /// The element's deflection shape N_w(ξ) on its free DOFs.
    fn site(&self, rail: usize, plane: usize, x: f64) -> Site {
        let mut site = Site::default();
        if let Some((e, xi)) = self.locate(x) {
            let (eqs, shape) = &self.rails[rail][plane][e];
            for (eq, w) in eqs.iter().zip(shape.deflection(xi)) {
                if let Some(eq) = eq {
                    site.eqs[site.len] = *eq;
                    site.w[site.len] = w;
                    site.len += 1;
                }
            }
        }
        site
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_contact_at_a_node_acts_on_that_node_alone_and_off_the_rails_on_nothing() {
        // two 1 m Euler–Bernoulli elements: at x = 1 the shape is [0, 0, 1, 0] on the
        // first element (w of its end node), at x = 0.5 the Hermite midpoint values
        // [1/2, L/8, 1/2, −L/8]; beyond the stations the site is empty (rigid ground)
        let shape = LineShape {
            length: 1.0,
            ei: 1.0,
            phi: 0.0,
        };
        let eqs = |e: usize| {
            (
                [
                    Some(2 * e),
                    Some(2 * e + 1),
                    Some(2 * e + 2),
                    Some(2 * e + 3),
                ],
                shape,
            )
        };
        let track = BeamRails {
            stations: vec![0.0, 1.0, 2.0],
            rails: vec![[vec![eqs(0), eqs(1)], Vec::new()]],
        };
        let at = |x: f64| {
            let s = track.site(0, 0, x);
            s.entries().collect::<Vec<_>>()
        };
        let node: Vec<_> = at(1.0)
            .into_iter()
            .filter(|(_, w)| w.abs() > 1e-15)
            .collect();
        assert_eq!(node, vec![(2, 1.0)]);
        let mid = at(0.5);
        let expect = [0.5, 0.125, 0.5, -0.125];
        for ((_, w), e) in mid.iter().zip(expect) {
            assert!((w - e).abs() < 1e-15, "{mid:?}");
        }
        assert!(at(2.5).is_empty() && at(-0.1).is_empty());
    }
}
