//! Support reactions of the beams over a run: at every held DOF of every support (a
//! bearing's uz, a clamp's ry, a spatial fork's uy and rx, the fixed bearing's ux, an
//! elastic bearing's springs), the least and greatest force the support exerts on the
//! beam, r = (K u + C u̇ + M ü)_held − f_held ([`fe_core::reactions`]): upward (along the
//! DOF) positive, so a bearing in compression has r > 0. The loads' share f_held on the
//! held DOF (an axle or a wheel on an element next to the support) comes from the deck's
//! loads and, through [`SharedShares`], from the wheels. `<name>_reactions.csv` and the
//! extremes in summary.json.

use crate::deck::Built;
use crate::transient::DeckLoads;
use elements::LineShape;
use fe_core::reactions::{Holding, ReactionRows};
use fe_core::{DofMap, NodeDof, StateReader, StateWriter};
use meshes::LineMesh;
use solvers::transient::StepObserver;
use std::cell::RefCell;
use std::fmt::Write as _;
use std::rc::Rc;

/// A reaction's place: its beam, its x (m) and the DOF held.
#[derive(Clone, Debug, PartialEq)]
pub struct Place {
    /// The beam's name, or `support I` for the deck's `[[support]]` I at a named node.
    pub beam: String,
    /// The support's x (m).
    pub x: f64,
    /// The DOF held (`uz`, `ry`, …).
    pub dof: &'static str,
}

/// An element next to a support: the reaction of each of its four vertical DOFs (none
/// where not held) with the element's interpolation.
type HeldElement = ([Option<usize>; 4], LineShape);

/// The share on the held DOFs of point loads on the beams: per beam its stations and,
/// per element, the element's held DOFs when it is next to a support; the shares
/// accumulated in `f` (N, N·m).
#[derive(Clone, Debug)]
pub struct LoadShares {
    beams: Vec<(LineMesh, Vec<Option<HeldElement>>)>,
    /// The shares, one per reaction.
    pub f: Vec<f64>,
}

impl LoadShares {
    /// Adds the share Nᵀ(ξ)·F of a point force F (N, up) on element `e` of beam `b` at ξ.
    #[inline]
    pub fn add(&mut self, b: usize, e: usize, xi: f64, force: f64) {
        if let Some((held, shape)) = &self.beams[b].1[e] {
            for (r, n) in held.iter().zip(shape.deflection(xi)) {
                if let Some(r) = r {
                    self.f[*r] += n * force;
                }
            }
        }
    }

    /// Adds the share of a point force F (N, up) on beam `b` at x (m).
    pub fn add_at(&mut self, b: usize, x: f64, force: f64) {
        if let Some((e, xi)) = self.beams[b].0.locate(x) {
            self.add(b, e, xi, force);
        }
    }
}

/// A reaction's place with its least and greatest value (N or N·m), each with its
/// time (s).
pub type Extremes = (Place, ((f64, f64), (f64, f64)));

/// The shares of the wheels' forces, written by the vehicles' coupling at each step
/// and read by the reactions (one run, one thread).
pub type SharedShares = Rc<RefCell<LoadShares>>;

/// The least and greatest reaction at each held DOF of the beams' supports, each with
/// its time (s).
pub struct SupportReactions {
    places: Vec<Place>,
    rows: ReactionRows,
    /// Per load group of the deck: (reaction, nodal load on its DOF).
    patterns: Vec<Vec<(usize, f64)>>,
    /// The loads in time; none for statics (every load group at its amplitude, no
    /// moving loads).
    loads: Option<DeckLoads>,
    axles: LoadShares,
    wheels: SharedShares,
    /// The reactions of the last state evaluated (N, N·m).
    now: Vec<f64>,
    /// Per reaction: ((least, t), (greatest, t)).
    range: Vec<((f64, f64), (f64, f64))>,
}

/// The `[[support]]`s at named nodes with what holds them, each named `support I` (the
/// place's `beam`; I its index in the deck).
fn node_supports(built: &Built) -> impl Iterator<Item = (String, &Vec<Holding>)> {
    (built.node_supports.iter().enumerate()).map(|(i, h)| (format!("support {i}"), h))
}

/// A DOF's name in output.
fn dof_name(d: NodeDof) -> &'static str {
    use fe_core::Dof::*;
    match d.dof {
        Ux => "ux",
        Uy => "uy",
        Uz => "uz",
        Rx => "rx",
        Ry => "ry",
        Rz => "rz",
    }
}

impl SupportReactions {
    /// The reactions of every beam support of `built` under the deck's loads `loads`
    /// (with the wheels' shares, when trains run, through [`SupportReactions::wheels`]);
    /// with `None`, under the static loads at their amplitudes.
    pub fn new(built: &Built, dofs: &DofMap, loads: Option<DeckLoads>) -> Result<Self, String> {
        let mut places = Vec::new();
        let mut holdings: Vec<Holding> = Vec::new();
        for b in &built.beams {
            for (st, held) in &b.supports {
                for h in held {
                    let dof = dof_name(h.dof());
                    places.push(Place {
                        beam: b.name.clone(),
                        x: b.mesh.x[*st],
                        dof,
                    });
                    holdings.push(h.clone());
                }
            }
        }
        for (s, held) in node_supports(built) {
            for h in held {
                places.push(Place {
                    beam: s.clone(),
                    x: built.model.nodes[h.dof().node.0].x,
                    dof: dof_name(h.dof()),
                });
                holdings.push(h.clone());
            }
        }
        let rows = ReactionRows::new(&built.model, dofs, &holdings).map_err(|e| e.to_string())?;
        // the loads' share falls on fixed DOFs alone: a spring support's DOF is free
        let index = |d: NodeDof| holdings.iter().position(|h| *h == Holding::Fixed(d));
        let patterns = built
            .load_groups
            .iter()
            .map(|(nodal, _)| {
                let on = nodal
                    .iter()
                    .filter_map(|l| index(l.dof).map(|r| (r, l.value)));
                on.collect()
            })
            .collect();
        let beams = built
            .beams
            .iter()
            .map(|b| {
                let elements = b.vertical.iter().map(|(d, shape)| {
                    let held = d.map(index);
                    held.iter().any(Option::is_some).then_some((held, *shape))
                });
                (b.mesh.clone(), elements.collect())
            })
            .collect();
        let n = places.len();
        let axles = LoadShares {
            beams,
            f: vec![0.0; n],
        };
        Ok(SupportReactions {
            places,
            rows,
            patterns,
            loads,
            wheels: Rc::new(RefCell::new(axles.clone())),
            axles,
            now: vec![0.0; n],
            range: vec![((f64::INFINITY, f64::NAN), (f64::NEG_INFINITY, f64::NAN)); n],
        })
    }

    /// The reactions, or none where the beams have no support.
    pub fn into_nonempty(self) -> Option<Self> {
        (!self.places.is_empty()).then_some(self)
    }

    /// What the reactions leave out: nonlinear elements at a support (taken by their
    /// initial stiffness) and, on two rail beams that are themselves held laterally, the
    /// wheels' lateral forces on the elements next to a support.
    pub fn warnings(&self, d: &crate::deck::Deck, built: &Built) -> Vec<String> {
        let mut w = Vec::new();
        if let Some(&e) = self.rows.nonlinear().first() {
            w.push(format!(
                "reactions: {} nonlinear element(s) at supports (the first a {}, model \
                 element {e}) enter the reactions by their initial stiffness; read the \
                 reactions there as those of the linear support",
                self.rows.nonlinear().len(),
                built.model.elements[e].kind()
            ));
        }
        let rails = d.track.as_ref().map_or(&[][..], |t| &t.rail_ids[..]);
        let lateral = |p: &&Place| matches!(p.dof, "uy" | "rz");
        for &r in rails.iter().filter(|_| rails.len() > 1) {
            let name = &built.beams[r].name;
            if let Some(p) = self.places.iter().filter(lateral).find(|p| &p.beam == name) {
                w.push(format!(
                    "reactions: rail beam '{name}' is held laterally (at x = {} m): its \
                     lateral reactions leave out the wheels' lateral forces on the \
                     elements next to its supports",
                    p.x
                ));
            }
        }
        w
    }

    /// The wheels' shares, for the vehicles' coupling to write at each step.
    pub fn wheels(&self) -> SharedShares {
        self.wheels.clone()
    }

    /// The model elements at supports that are nonlinear (their rows are those of the
    /// initial stiffness).
    pub fn nonlinear(&self) -> &[usize] {
        self.rows.nonlinear()
    }

    /// The reactions (N, N·m) at time t (s) of the state [u, u̇, ü], one per place.
    pub fn values(&mut self, t: f64, state: [&[f64]; 3]) -> &[f64] {
        let axles = &mut self.axles;
        axles.f.fill(0.0);
        if let Some(l) = &self.loads {
            l.axle_loads(t, |b, e, xi, f| axles.add(b, e, xi, f));
        }
        let wheels = self.wheels.borrow();
        for (r, o) in self.now.iter_mut().enumerate() {
            *o = self.rows.internal(r, state) - axles.f[r] - wheels.f[r];
        }
        for (i, p) in self.patterns.iter().enumerate() {
            let g = self.loads.as_ref().map_or(1.0, |l| l.pattern_factor(i, t));
            for &(r, value) in p {
                self.now[r] -= g * value;
            }
        }
        &self.now
    }

    /// The reactions as CSV: beam, x, DOF, least and greatest with their times.
    pub fn csv(&self) -> String {
        let mut s = String::from("beam,x_m,dof,min_N_or_Nm,t_at_min_s,max_N_or_Nm,t_at_max_s\n");
        for (p, (lo, hi)) in self.places.iter().zip(&self.range) {
            let _ = writeln!(
                s,
                "{},{},{},{:e},{},{:e},{}",
                p.beam, p.x, p.dof, lo.0, lo.1, hi.0, hi.1
            );
        }
        s
    }

    /// Each reaction's place, in the order of [`SupportReactions::values`].
    pub fn places(&self) -> &[Place] {
        &self.places
    }

    /// Each reaction's place and ((least, t), (greatest, t)).
    pub fn extremes(&self) -> Vec<Extremes> {
        self.places
            .iter()
            .cloned()
            .zip(self.range.iter().copied())
            .collect()
    }
}

impl StepObserver for SupportReactions {
    fn observe(&mut self, _: usize, t: f64, u: &[f64], v: &[f64], a: &[f64]) -> Result<(), String> {
        self.values(t, [u, v, a]);
        for ((lo, hi), &value) in self.range.iter_mut().zip(&self.now) {
            if value < lo.0 {
                *lo = (value, t);
            }
            if value > hi.0 {
                *hi = (value, t);
            }
        }
        Ok(())
    }

    fn save_state(&mut self, w: &mut StateWriter) -> Result<(), String> {
        for (lo, hi) in &self.range {
            w.f64s(&[lo.0, lo.1, hi.0, hi.1]);
        }
        Ok(())
    }

    fn restore_state(&mut self, r: &mut StateReader<'_>) -> Result<(), String> {
        for (lo, hi) in &mut self.range {
            let mut x = [0.0; 4];
            r.f64s_into(&mut x)?;
            (*lo, *hi) = ((x[0], x[1]), (x[2], x[3]));
        }
        Ok(())
    }
}
