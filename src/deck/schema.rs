//! The deck's data model: what a TOML model deck may contain, with units.
//!
//! Every struct rejects unknown keys. Quantities are SI: N, m, kg, s, Pa; frequencies in
//! Hz where the key says `_hz`. The reference with examples is `docs/deck.md`.

use schemars::JsonSchema;
use serde::de::{self, MapAccess, Visitor};
use serde::{Deserialize, Deserializer};
use std::collections::BTreeMap;

mod frames;
pub use frames::*;

/// A whole deck.
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Deck {
    /// Free text shown in the summary.
    #[serde(default)]
    pub title: String,
    /// "plane" (default: beams bend in the x–z plane) or "spatial" (beams with axial,
    /// torsion and both bending planes; springs on any of the six DOFs; layers also
    /// lateral and in rocking).
    #[serde(default)]
    pub space: Space,
    /// Cross-section properties, referenced by beams.
    #[serde(default)]
    pub section: Vec<Section>,
    /// Beams (Euler–Bernoulli), each on its own line of nodes.
    #[serde(default)]
    pub beam: Vec<Beam>,
    /// Named nodes anywhere in space (m), for frames, supports, bearings, constraints.
    #[serde(default)]
    pub node: Vec<NodeSpec>,
    /// A Gmsh mesh whose groups become named nodes and frame members.
    pub mesh: Option<MeshSpec>,
    /// Lines of frame members in any direction through named nodes.
    #[serde(default)]
    pub frame: Vec<Frame>,
    /// Supports at named nodes (held DOFs, springs to the ground, skewed axes).
    #[serde(default)]
    pub support: Vec<Support>,
    /// Bearings between two named nodes.
    #[serde(default)]
    pub bearing: Vec<Bearing>,
    /// Rigid links and equal-DOF constraints between named nodes (exact elimination).
    #[serde(default)]
    pub constraint: Vec<ConstraintSpec>,
    /// Distributed layers joining two beams.
    #[serde(default)]
    pub layer: Vec<Layer>,
    /// Discrete spring–dampers.
    #[serde(default)]
    pub spring: Vec<Spring>,
    /// Point masses.
    #[serde(default)]
    pub mass: Vec<Mass>,
    /// Loads (used by static analyses).
    #[serde(default)]
    pub load: Vec<Load>,
    /// Vehicle types (presets or bodies, suspensions and contacts).
    #[serde(default)]
    pub vehicle: Vec<VehicleSpec>,
    /// Trains of vehicles, used by transient analyses that name them.
    #[serde(default)]
    pub train: Vec<TrainSpec>,
    /// The track the trains run on.
    pub track: Option<TrackSpec>,
    /// Controllers of layers, used by transient analyses that name them.
    #[serde(default)]
    pub controller: Vec<ControllerSpec>,
    /// Analyses, run in order.
    #[serde(default)]
    pub analysis: Vec<Analysis>,
    /// Settings of `vbi verify`.
    pub verify: Option<VerifySpec>,
    /// What `vbi run` writes besides summary.json, report.md and the CSV files.
    pub output: Option<OutputSpec>,
    /// Findings over the analyses (comparisons, trends, convergence, consistency checks).
    pub study: Option<StudySpec>,
    /// Wheel and rail profiles and the track and wheelset geometry of spatial contact.
    pub wheel_rail: Option<WheelRailSpec>,
    /// Bogies for the hunting analysis (the CRH5 bogie of seed Table 6-4 by default).
    #[serde(default)]
    pub bogie: Vec<BogieSpec>,
    /// The limits of the plausibility diagnostics: results beyond them are warned of
    /// (errors under `vbi run --strict`).
    #[serde(default)]
    pub diagnostics: DiagnosticsSpec,
    /// The running-safety limits the trains' wheel unloading and derailment quotient
    /// are checked against (none: reported without a verdict).
    #[serde(default)]
    pub running_safety: RunningSafetySpec,
    /// The folder of the deck file (relative paths in the deck start here).
    #[serde(skip)]
    pub dir: std::path::PathBuf,
    /// The deck's parts resolved into models once it is valid ([`super::parts`]).
    #[serde(skip)]
    pub parts: super::parts::Parts,
}

/// The structure's space.
#[derive(Copy, Clone, Debug, Default, Deserialize, JsonSchema, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Space {
    /// Bending in the x–z plane (DOFs uz, ry).
    #[default]
    Plane,
    /// Spatial beams (DOFs ux, uy, uz, rx, ry, rz).
    Spatial,
}

/// Settings of `vbi verify` (FE against the exact solution).
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct VerifySpec {
    /// Largest accepted relative error |ω_FE − ω_exact|/ω_exact, default 1e-4.
    pub tolerance: f64,
}

/// A beam cross-section: either (E, I, rho, A) or (EI, m).
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Section {
    /// Name referenced by `beam.section`.
    pub name: String,
    /// Young's modulus (Pa).
    #[serde(rename = "E")]
    pub e: Option<f64>,
    /// Second moment of area about the bending axis (m⁴).
    #[serde(rename = "I")]
    pub i: Option<f64>,
    /// Density (kg/m³).
    pub rho: Option<f64>,
    /// Cross-section area (m²).
    #[serde(rename = "A")]
    pub a: Option<f64>,
    /// Flexural rigidity EI (N·m²), instead of E and I.
    #[serde(rename = "EI")]
    pub ei: Option<f64>,
    /// Mass per unit length (kg/m), instead of rho and A.
    pub m: Option<f64>,
    /// Spatial beams: second moment of area for lateral bending, about z (m⁴).
    #[serde(rename = "Iz")]
    pub iz: Option<f64>,
    /// Spatial beams: lateral flexural rigidity EI_z (N·m²), instead of E and Iz.
    #[serde(rename = "EIz")]
    pub eiz: Option<f64>,
    /// Spatial beams: shear modulus (Pa).
    #[serde(rename = "G")]
    pub g: Option<f64>,
    /// Spatial beams: Saint-Venant torsion constant (m⁴).
    #[serde(rename = "J")]
    pub j: Option<f64>,
    /// Spatial beams: torsional rigidity GJ (N·m²), instead of G and J.
    #[serde(rename = "GJ")]
    pub gj: Option<f64>,
    /// Spatial beams: axial rigidity EA (N), default E·A.
    #[serde(rename = "EA")]
    pub ea: Option<f64>,
    /// Spatial beams: polar moment of area for the rotary inertia (m⁴), default I + Iz.
    #[serde(rename = "Ip")]
    pub ip: Option<f64>,
    /// Spatial beams: rotary (polar) mass inertia per length ρI_p (kg·m), instead of
    /// rho and Ip.
    pub mr: Option<f64>,
    /// Timoshenko beams: shear coefficient κ (−, 5/6 for a rectangle), with `G` and `A`.
    pub kappa: Option<f64>,
    /// Timoshenko beams: shear rigidity κGA (N), instead of G, kappa and A.
    #[serde(rename = "GAs")]
    pub gas: Option<f64>,
}

/// The beam theory of a [[beam]].
#[derive(Copy, Clone, Debug, Default, Deserialize, JsonSchema, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Theory {
    /// Plane sections stay normal to the axis; no rotary inertia.
    #[default]
    EulerBernoulli,
    /// Shear deformation (κGA) and rotary inertia (ρI) included.
    Timoshenko,
}

/// Mass matrix formulation of a beam.
#[derive(Copy, Clone, Debug, Default, Deserialize, JsonSchema, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum MassSpec {
    /// Consistent (Hermite) mass.
    #[default]
    Consistent,
    /// HRZ lumped mass: the consistent diagonal scaled so the translations carry mL
    /// (rotary terms mL³/78); frequencies O(h²) from below.
    Lumped,
    /// Translational lumping: mL/2 on each node's translations, none on the bending
    /// rotations (ρIL/2 for Timoshenko); frequencies O(h²) from below.
    Translational,
}

/// A beam on one or several spans.
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Beam {
    /// Unique name.
    pub name: String,
    /// Section name.
    pub section: String,
    /// The section's index in the deck, resolved when the deck is valid (deck::parts).
    #[serde(skip)]
    pub section_id: usize,
    /// The named nodes the beam runs through, in increasing x along a line parallel to
    /// x (their y and z equal): the start, the supports between spans and the end, in
    /// place of `x0`, `y`, `z`, `length` or `spans` (the same model). Frames, supports,
    /// bearings and constraints then reach the beam at these nodes.
    pub nodes: Option<Vec<String>>,
    /// Length of a single-span beam (m); use `spans` for several spans.
    pub length: Option<f64>,
    /// Span lengths (m), for a continuous beam over intermediate supports.
    pub spans: Option<Vec<f64>>,
    /// x of the start (m), default 0.
    #[serde(default)]
    pub x0: f64,
    /// Elevation of the axis (m), default 0: output geometry, and in spatial decks the
    /// lever arm of springs to other beams.
    #[serde(default)]
    pub z: f64,
    /// Lateral position of the axis (m, to the left), spatial decks only; default 0.
    #[serde(default)]
    pub y: f64,
    /// Elements per span; or `element_size`.
    pub elements: Option<i64>,
    /// The largest element length (m) instead of `elements`: each span gets
    /// ⌈span / element_size⌉ equal elements, so unequal spans get elements of about the
    /// same length.
    pub element_size: Option<f64>,
    /// Mass formulation, default consistent.
    #[serde(default)]
    pub mass: MassSpec,
    /// Beam theory, default `"euler_bernoulli"`; `"timoshenko"` needs the section's
    /// shear rigidity (GAs, or G, kappa and A) and, for the rotary inertia ρI, E, I, rho
    /// and A (spatial decks also Iz).
    #[serde(default)]
    pub theory: Theory,
    /// Condition at x0.
    pub start: EndSpec,
    /// Condition at the far end.
    pub end: EndSpec,
    /// Condition at the supports between spans, default simply supported.
    #[serde(default = "EndSpec::simply_supported")]
    pub supports: EndSpec,
}

impl Beam {
    /// The span lengths (m): `length` or `spans`.
    pub fn span_lengths(&self) -> Vec<f64> {
        match (&self.length, &self.spans) {
            (Some(l), None) => vec![*l],
            (None, Some(s)) => s.clone(),
            _ => vec![],
        }
    }

    /// The elements of each span: `elements` in every span, or ⌈span / element_size⌉.
    pub fn element_counts(&self) -> Vec<f64> {
        self.span_lengths()
            .iter()
            .map(|l| match (self.elements, self.element_size) {
                (Some(n), None) => n as f64,
                (None, Some(h)) => (l / h - 1e-9).ceil().max(1.0),
                _ => f64::NAN,
            })
            .collect()
    }

    /// The same beam with every element halved (the study's mesh refinement).
    pub fn refine(&mut self) {
        if let Some(n) = self.elements.as_mut() {
            *n *= 2;
        }
        if let Some(h) = self.element_size.as_mut() {
            *h /= 2.0;
        }
    }
}

/// A support condition at a beam node.
#[derive(Clone, Debug, PartialEq)]
pub enum EndSpec {
    /// w = 0 (moment free).
    SimplySupported,
    /// w = 0 and θ = 0.
    Clamped,
    /// No support.
    Free,
    /// Springs to ground: kz (N/m) on w, kr (N·m/rad) on θ, with optional dashpots
    /// cz (N·s/m) and cr (N·m·s/rad).
    Elastic {
        /// Translational stiffness (N/m).
        kz: f64,
        /// Rotational stiffness (N·m/rad).
        kr: f64,
        /// Translational damping (N·s/m).
        cz: f64,
        /// Rotational damping (N·m·s/rad).
        cr: f64,
    },
    /// The seed's "spring supported" end (seed Eq. 2-5d, 3-13): W'' = 0 and a point
    /// spring (N/m) and dashpot (N·s/m) numerically equal to the named layer's k and c.
    SeedSpring {
        /// The layer whose k and c the end spring takes.
        layer: String,
    },
}

impl EndSpec {
    fn simply_supported() -> Self {
        EndSpec::SimplySupported
    }
}

#[derive(Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, tag = "type", rename_all = "snake_case")]
enum EndTable {
    SimplySupported,
    Clamped,
    Free,
    Elastic {
        #[serde(default)]
        kz: f64,
        #[serde(default)]
        kr: f64,
        #[serde(default)]
        cz: f64,
        #[serde(default)]
        cr: f64,
    },
    SeedSpring {
        layer: String,
    },
}

/// A beam end in the deck's JSON Schema: one of the three plain names, or a table
/// tagged by `type` ([`EndTable`]), as [`EndSpec`]'s deserializer reads it.
impl JsonSchema for EndSpec {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "EndSpec".into()
    }

    fn json_schema(g: &mut schemars::SchemaGenerator) -> schemars::Schema {
        schemars::json_schema!({
            "description": "A beam end: \"simply_supported\", \"clamped\", \"free\", or a table { type = \"elastic\", kz, kr, cz, cr } or { type = \"seed_spring\", layer }.",
            "anyOf": [
                { "type": "string", "enum": ["simply_supported", "clamped", "free"] },
                g.subschema_for::<EndTable>(),
            ]
        })
    }
}

impl<'de> Deserialize<'de> for EndSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = EndSpec;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str(
                    "\"simply_supported\", \"clamped\", \"free\", { type = \"elastic\", kz, kr } or { type = \"seed_spring\", layer }",
                )
            }
            fn visit_str<E: de::Error>(self, s: &str) -> Result<EndSpec, E> {
                match s {
                    "simply_supported" => Ok(EndSpec::SimplySupported),
                    "clamped" => Ok(EndSpec::Clamped),
                    "free" => Ok(EndSpec::Free),
                    other => Err(E::invalid_value(de::Unexpected::Str(other), &self)),
                }
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<EndSpec, A::Error> {
                let t = EndTable::deserialize(de::value::MapAccessDeserializer::new(map))?;
                Ok(match t {
                    EndTable::SimplySupported => EndSpec::SimplySupported,
                    EndTable::Clamped => EndSpec::Clamped,
                    EndTable::Free => EndSpec::Free,
                    EndTable::Elastic { kz, kr, cz, cr } => EndSpec::Elastic { kz, kr, cz, cr },
                    EndTable::SeedSpring { layer } => EndSpec::SeedSpring { layer },
                })
            }
        }
        d.deserialize_any(V)
    }
}

/// A distributed layer between two beams of equal length and mesh.
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Layer {
    /// Unique name.
    pub name: String,
    /// Upper beam name.
    pub upper: String,
    /// Lower beam name, or `"ground"` ([`GROUND`]): a Winkler (viscoelastic)
    /// foundation of the upper beam on rigid ground.
    pub lower: String,
    /// The upper and lower beams' indices in the deck (no lower beam on the ground),
    /// resolved when the deck is valid (deck::parts).
    #[serde(skip)]
    pub beam_ids: (usize, Option<usize>),
    /// Stiffness per unit length (N/m²).
    pub k: f64,
    /// Viscous damping per unit length (N·s/m²), default 0.
    #[serde(default)]
    pub c: f64,
    /// Spatial decks: lateral (shear) stiffness per unit length (N/m²), default 0.
    #[serde(default)]
    pub ky: f64,
    /// Spatial decks: lateral damping per unit length (N·s/m²), default 0.
    #[serde(default)]
    pub cy: f64,
    /// Spatial decks: rocking stiffness per unit length (N·m/rad per m), default 0; a
    /// layer of width b has k b²/12.
    #[serde(default)]
    pub kr: f64,
    /// Spatial decks: rocking damping per unit length (N·m·s/rad per m), default 0.
    #[serde(default)]
    pub cr: f64,
}

/// Which nodal DOF a spring acts on.
#[derive(Copy, Clone, Debug, Default, Deserialize, JsonSchema, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum DofSpec {
    /// Vertical displacement (k in N/m).
    #[default]
    Uz,
    /// Rotation of the x–z plane, dw/dx (k in N·m/rad).
    Ry,
    /// Spatial decks: axial displacement (N/m).
    Ux,
    /// Spatial decks: lateral displacement (N/m).
    Uy,
    /// Spatial decks: twist (N·m/rad).
    Rx,
    /// Spatial decks: rotation of the x–y plane, dv/dx (N·m/rad).
    Rz,
}

impl DofSpec {
    /// The model DOF.
    pub fn dof(self) -> fe_core::Dof {
        use fe_core::Dof;
        match self {
            DofSpec::Uz => Dof::Uz,
            DofSpec::Ry => Dof::Ry,
            DofSpec::Ux => Dof::Ux,
            DofSpec::Uy => Dof::Uy,
            DofSpec::Rx => Dof::Rx,
            DofSpec::Rz => Dof::Rz,
        }
    }
}

/// A discrete spring–damper at a beam node, to ground or to the node of another beam.
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Spring {
    /// Beam name.
    pub beam: String,
    /// The beam's index in the deck and that of `to`, resolved when the deck is valid (deck::parts).
    #[serde(skip)]
    pub beam_ids: (usize, Option<usize>),
    /// Position along x (m): must be a node of the beam.
    pub x: f64,
    /// Other beam (node at the same x); omitted = ground.
    pub to: Option<String>,
    /// DOF, default uz.
    #[serde(default)]
    pub dof: DofSpec,
    /// Stiffness (N/m, or N·m/rad on ry).
    pub k: f64,
    /// Damping (N·s/m, or N·m·s/rad on ry), default 0.
    #[serde(default)]
    pub c: f64,
    /// Stiffness when stretched (N/m, or N·m/rad on ry): a bilinear spring, k in
    /// compression and this in tension; 0 = tensionless (a pad or support that lifts off).
    /// The stretch is δ = u(beam) − u(to), or u(beam) against the ground; compression is
    /// δ ≤ 0, the beam moving down onto what carries it. No dashpot (c = 0).
    pub k_tension: Option<f64>,
    /// A row of identical springs (rail pads, fasteners, bearings): one every `spacing`
    /// (m) from `x` to `x_end`, each at a node.
    pub spacing: Option<f64>,
    /// Position of the last spring of the row (m), with `spacing`.
    pub x_end: Option<f64>,
}

impl Spring {
    /// The number of intervals of a row (`spacing`, `x_end`) rounded to the nearest whole
    /// number, with the misfit |n·spacing − (x_end − x)| (m); (0, 0) for a single spring.
    pub fn row(&self) -> (usize, f64) {
        match (self.spacing, self.x_end) {
            (Some(s), Some(e)) if s > 0.0 && e >= self.x && (e - self.x) / s < 1e7 => {
                let n = ((e - self.x) / s).round();
                (n as usize, (n * s - (e - self.x)).abs())
            }
            _ => (0, 0.0),
        }
    }

    /// Positions of the springs (m): x, x + spacing, …, x_end (one position without a row).
    pub fn positions(&self) -> impl Iterator<Item = f64> + '_ {
        let s = self.spacing.unwrap_or(0.0);
        (0..=self.row().0).map(move |i| self.x + i as f64 * s)
    }
}

/// A point mass at a beam node.
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Mass {
    /// Beam name.
    pub beam: String,
    /// The beam's index in the deck, resolved when the deck is valid (deck::parts).
    #[serde(skip)]
    pub beam_id: usize,
    /// Position (m): must be a node of the beam.
    pub x: f64,
    /// Mass (kg).
    pub m: f64,
    /// Rotary inertia (kg·m²), default 0.
    #[serde(default, rename = "J")]
    pub j: f64,
}

/// A static load on a beam.
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, tag = "type", rename_all = "snake_case")]
pub enum Load {
    /// A concentrated force and moment at x.
    Point {
        /// Beam name.
        beam: String,
        /// The beam's index in the deck, resolved when the deck is valid (deck::parts).
        #[serde(skip)]
        beam_id: usize,
        /// Position (m), anywhere on the beam.
        x: f64,
        /// Vertical force (N), positive up.
        #[serde(default)]
        fz: f64,
        /// Moment about y (N·m).
        #[serde(default)]
        my: f64,
        /// Spatial decks: lateral force (N), positive along +y (to the left).
        #[serde(default)]
        fy: f64,
        /// Spatial decks: torque about the beam's axis +x (N·m, right-handed).
        #[serde(default)]
        mx: f64,
        /// Spatial decks: moment about +z (N·m, right-handed: turning +x towards +y).
        #[serde(default)]
        mz: f64,
        /// Time variation (transient analyses), default constant.
        #[serde(default)]
        time: TimeFunction,
    },
    /// A uniform load q over [from, to] (default the whole beam).
    Distributed {
        /// Beam name.
        beam: String,
        /// The beam's index in the deck, resolved when the deck is valid (deck::parts).
        #[serde(skip)]
        beam_id: usize,
        /// Intensity (N/m), positive up.
        q: f64,
        /// Start (m), default the beam start.
        from: Option<f64>,
        /// End (m), default the beam end.
        to: Option<f64>,
        /// Time variation (transient analyses), default constant.
        #[serde(default)]
        time: TimeFunction,
    },
    /// Forces and moments at a named node, along the global axes: fx, fy, fz (N), and
    /// mx, my, mz (N·m) conjugate to the rotations rx, ry, rz (my turns +x towards +z,
    /// as r_y = ∂w/∂x does; [`fe_core::Dof`]).
    Nodal {
        /// Node name.
        node: String,
        /// The node's index in the deck, resolved when the deck is valid (deck::parts).
        #[serde(skip)]
        node_id: usize,
        /// Force along x (N).
        #[serde(default)]
        fx: f64,
        /// Force along y (N), spatial decks.
        #[serde(default)]
        fy: f64,
        /// Force along z (N), positive up.
        #[serde(default)]
        fz: f64,
        /// Moment on rx (N·m), spatial decks.
        #[serde(default)]
        mx: f64,
        /// Moment on ry (N·m).
        #[serde(default)]
        my: f64,
        /// Moment on rz (N·m), spatial decks.
        #[serde(default)]
        mz: f64,
        /// Time variation (transient analyses), default constant.
        #[serde(default)]
        time: TimeFunction,
    },
    /// Point forces moving along a beam at constant speed (transient analyses only): the
    /// force j is at x = x0 + v·t − axles[j] while on the beam.
    Moving {
        /// Beam name.
        beam: String,
        /// The beam's index in the deck, resolved when the deck is valid (deck::parts).
        #[serde(skip)]
        beam_id: usize,
        /// Force of each axle (N), positive up (a train's weight is negative); or `train`.
        fz: Option<f64>,
        /// A standard train instead of `fz` and `axles`: "hslm_a1" … "hslm_a10" (EN
        /// 1991-2 Annex E, downward point forces P).
        train: Option<String>,
        /// A measured train instead of `fz` and `axles`: CSV (relative to the deck) with a
        /// header line and rows "x_m, load_N": each axle's distance behind the first
        /// (from 0, non-decreasing) and its load (N, downward positive); other columns,
        /// units and delimiters by `axles_columns`.
        axles_csv: Option<String>,
        /// How `axles_csv` is written (columns by name, units, delimiter, comments),
        /// default the first two columns in m and N, comma-separated.
        axles_columns: Option<AxleColumns>,
        /// The rows (x_m, load_N) of `axles_csv`, read when the deck is valid
        /// (deck::parts).
        #[serde(skip)]
        measured: Option<Vec<(f64, f64)>>,
        /// Speed v (m/s), > 0; a transient analysis may override it.
        speed: f64,
        /// Position of the first axle at t = 0 (m), default the beam start.
        x0: Option<f64>,
        /// Distances of the axles behind the first (m), default [0] (a single force).
        #[serde(default = "single_axle")]
        axles: Vec<f64>,
        /// Circular frequency Ω (rad/s) of a moving harmonic force fz·sin Ωt; default none.
        omega: Option<f64>,
        /// A smooth start (s): the forces grow as ½(1 − cos πt/T) over 0 ≤ t ≤ T, so that
        /// a load placed on the structure does not strike it; default none (full force
        /// from t = 0).
        ramp: Option<f64>,
        /// Uniform acceleration a (m/s², braking negative), default 0: the first axle at
        /// x0 + v t + ½ a t²; the speed v + a t must stay positive while on the beam.
        #[serde(default)]
        acceleration: f64,
    },
}

fn one_millimetre() -> f64 {
    0.001
}

fn three_millimetres() -> f64 {
    0.003
}

fn sixty() -> f64 {
    60.0
}

fn two_seconds() -> f64 {
    2.0
}

fn rk_step() -> f64 {
    2e-5
}

fn rk_fine_step() -> f64 {
    1e-5
}

fn single_axle() -> Vec<f64> {
    vec![0.0]
}

impl Load {
    /// A nodal load's node (deck index), its six values [fx, fy, fz, mx, my, mz] (N, N·m)
    /// and its time function; `None` for the other loads.
    pub fn nodal(&self) -> Option<(usize, [f64; 6], &TimeFunction)> {
        match self {
            Load::Nodal {
                node_id,
                fx,
                fy,
                fz,
                mx,
                my,
                mz,
                time,
                ..
            } => Some((*node_id, [*fx, *fy, *fz, *mx, *my, *mz], time)),
            _ => None,
        }
    }
}

/// Time variation g(t) of a load: F(t) = F·g(t).
#[derive(Clone, Debug, Default, Deserialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields, tag = "type", rename_all = "snake_case")]
pub enum TimeFunction {
    /// g = 1.
    #[default]
    Constant,
    /// g = sin(Ωt + φ).
    Harmonic {
        /// Ω (rad/s).
        omega: f64,
        /// φ (rad), default 0.
        #[serde(default)]
        phase: f64,
    },
    /// g piecewise linear through (t_i, g_i), held constant outside the table.
    Table {
        /// Times (s), increasing.
        t: Vec<f64>,
        /// Factors g_i.
        value: Vec<f64>,
    },
    /// g piecewise linear through the rows (t_i, g_i) of a CSV file, held constant
    /// outside them.
    Csv(MeasuredSeries),
}

impl TimeFunction {
    /// g(t).
    pub fn at(&self, t: f64) -> f64 {
        match self {
            TimeFunction::Constant => 1.0,
            TimeFunction::Harmonic { omega, phase } => (omega * t + phase).sin(),
            TimeFunction::Table { t: ts, value } => piecewise_linear(ts, value, t),
            TimeFunction::Csv(m) => piecewise_linear(&m.table.0, &m.table.1, t),
        }
    }
}

/// g(t) linear between the points (ts_i, g_i), ts increasing, held constant outside them.
fn piecewise_linear(ts: &[f64], value: &[f64], t: f64) -> f64 {
    let i = ts.partition_point(|&x| x <= t);
    if i == 0 {
        value[0]
    } else if i == ts.len() {
        value[ts.len() - 1]
    } else {
        let r = (t - ts[i - 1]) / (ts[i] - ts[i - 1]);
        value[i - 1] + r * (value[i] - value[i - 1])
    }
}

/// Time integrator of a transient analysis.
#[derive(Copy, Clone, Debug, Default, Deserialize, JsonSchema, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum IntegratorSpec {
    /// Newmark-β (β, γ; default average acceleration ¼, ½).
    #[default]
    Newmark,
    /// HHT-α (α ∈ [−1/3, 0]).
    Hht,
    /// Generalized-α (ρ∞ ∈ [0, 1]).
    GeneralizedAlpha,
    /// Modal superposition with exact integration of each mode over a step
    /// (piecewise-linear load); needs `modes`.
    Modal,
}

impl IntegratorSpec {
    /// The deck's name of the integrator.
    pub fn name(self) -> &'static str {
        match self {
            IntegratorSpec::Newmark => "newmark",
            IntegratorSpec::Hht => "hht",
            IntegratorSpec::GeneralizedAlpha => "generalized_alpha",
            IntegratorSpec::Modal => "modal",
        }
    }
}

/// A speed sweep's damping by EN 1991-2 6.4.6.3.1: the lower limit ζ of Table 6.6 for
/// the bridge type and span, plus Δζ of Eq. (6.13) when asked for, as Rayleigh damping
/// with that ratio at f₁ and at the highest frequency the sweep reads (the acceleration
/// cut-off, or f₃).
#[derive(Copy, Clone, Debug, Deserialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct EnDampingSpec {
    /// The bridge type of Table 6.6.
    pub bridge: BridgeKind,
    /// The span L (m), default the longest span of the first moving load's beam.
    pub span_m: Option<f64>,
    /// Add Δζ of Eq. (6.13) (spans below 30 m; moving-load analyses), default false.
    #[serde(default)]
    pub additional: bool,
}

/// The bridge types of EN 1991-2 Table 6.6.
#[derive(Copy, Clone, Debug, Deserialize, JsonSchema, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum BridgeKind {
    /// Steel and composite.
    SteelComposite,
    /// Prestressed concrete.
    PrestressedConcrete,
    /// Filler beam and reinforced concrete.
    ReinforcedConcrete,
}

/// Rayleigh damping C += a₀M + a₁K, given directly or by two frequencies and ratios.
#[derive(Copy, Clone, Debug, Default, Deserialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RayleighSpec {
    /// a₀ (1/s).
    pub alpha: Option<f64>,
    /// a₁ (s).
    pub beta: Option<f64>,
    /// First frequency (Hz).
    pub f1_hz: Option<f64>,
    /// Damping ratio at f1.
    pub zeta1: Option<f64>,
    /// Second frequency (Hz).
    pub f2_hz: Option<f64>,
    /// Damping ratio at f2.
    pub zeta2: Option<f64>,
}

impl RayleighSpec {
    /// (a₀, a₁); from frequencies: a₀ = 2ω₁ω₂(ζ₁ω₂ − ζ₂ω₁)/(ω₂² − ω₁²),
    /// a₁ = 2(ζ₂ω₂ − ζ₁ω₁)/(ω₂² − ω₁²) (Chopra 2012, Eq. 11.4.9). Validated form assumed.
    pub fn coefficients(&self) -> (f64, f64) {
        match (self.f1_hz, self.zeta1, self.f2_hz, self.zeta2) {
            (Some(f1), Some(z1), Some(f2), Some(z2)) => {
                let (w1, w2) = (std::f64::consts::TAU * f1, std::f64::consts::TAU * f2);
                let d = w2 * w2 - w1 * w1;
                (
                    2.0 * w1 * w2 * (z1 * w2 - z2 * w1) / d,
                    2.0 * (z2 * w2 - z1 * w1) / d,
                )
            }
            _ => (self.alpha.unwrap_or(0.0), self.beta.unwrap_or(0.0)),
        }
    }
}

/// A layer output point of a transient analysis: the layer force per length
/// q = k(w₁ − w₂) + c(ẇ₁ − ẇ₂) (N/m) at x, positive when the layer is stretched (the
/// upper beam above its rest position relative to the lower); the upper beam feels −q.
#[derive(Clone, Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LayerPointSpec {
    /// Name used in the CSV header and summary.json.
    pub name: String,
    /// Layer name.
    pub layer: String,
    /// The layer's index in the deck, resolved when the deck is valid (deck::parts).
    #[serde(skip)]
    pub layer_id: usize,
    /// Position (m) along the layer.
    pub x: f64,
}

/// An output point of a transient analysis.
#[derive(Clone, Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PointSpec {
    /// Name used in the CSV header and summary.json.
    pub name: String,
    /// Beam name.
    pub beam: String,
    /// The beam's index in the deck, resolved when the deck is valid (deck::parts).
    #[serde(skip)]
    pub beam_id: usize,
    /// Position (m), anywhere on the beam (Hermite interpolation between nodes).
    pub x: f64,
}

/// Per-analysis change of a layer's properties.
#[derive(Clone, Debug, Default, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LayerOverride {
    /// Stiffness per unit length (N/m²).
    pub k: Option<f64>,
    /// Damping per unit length (N·s/m²).
    pub c: Option<f64>,
}

/// Eigen solver choice.
#[derive(Copy, Clone, Debug, Default, Deserialize, JsonSchema, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum MethodSpec {
    /// Dense for small models, Lanczos for large.
    #[default]
    Auto,
    /// Dense Cholesky reduction.
    Dense,
    /// Sparse shift-invert Lanczos.
    Lanczos,
}

fn one() -> i64 {
    1
}

/// An analysis.
// a deck holds a handful of analyses: boxing the large transient variant buys nothing
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, tag = "type", rename_all = "snake_case")]
pub enum Analysis {
    /// Natural frequencies and mode shapes.
    Modal {
        /// Unique name (key in summary.json).
        name: String,
        /// Number of lowest modes.
        modes: Option<i64>,
        /// Frequency band [f_lo, f_hi] (Hz), instead of `modes`.
        band_hz: Option<Vec<f64>>,
        /// Solver, default auto.
        #[serde(default)]
        method: MethodSpec,
        /// Lanczos shift σ (rad²/s²), default −1.
        shift: Option<f64>,
        /// Complex modes of the damped system (state space, dense) instead of K φ = ω²Mφ.
        #[serde(default)]
        damped: bool,
        /// Layer property overrides for this analysis, by layer name.
        #[serde(default)]
        layers: BTreeMap<String, LayerOverride>,
        /// The modes of this `[[vehicle]]` alone instead of the structure's: on rigid
        /// rails, each contact its tangent at the static wheel load.
        vehicle: Option<String>,
        /// Its index in the deck's vehicles, resolved when the deck is valid (deck::parts).
        #[serde(skip)]
        vehicle_id: Option<usize>,
        /// The modes of the structure with these trains (by name) standing at their
        /// `start` in static equilibrium, coupled through their contacts, each contact
        /// its tangent stiffness there (planar vehicles).
        #[serde(default)]
        trains: Vec<String>,
        /// The trains' indices in the deck, resolved when the deck is valid (deck::parts).
        #[serde(skip)]
        train_ids: Vec<usize>,
    },
    /// Direct time integration from rest.
    Transient {
        /// Unique name.
        name: String,
        /// Time step Δt (s).
        dt: f64,
        /// Duration (s).
        duration: f64,
        /// Integrator, default newmark (direct integration).
        #[serde(default)]
        integrator: IntegratorSpec,
        /// Modal superposition over this many lowest modes instead of direct integration.
        modes: Option<i64>,
        /// Modal damping ratio of every retained mode (modal superposition), default 0.
        modal_damping: Option<f64>,
        /// Add the static correction (mode-acceleration method) to modal superposition.
        #[serde(default)]
        static_correction: bool,
        /// Newmark β, default ¼.
        beta: Option<f64>,
        /// Newmark γ, default ½.
        gamma: Option<f64>,
        /// HHT α, default −0.05.
        alpha: Option<f64>,
        /// Generalized-α ρ∞, default 0.8.
        rho_inf: Option<f64>,
        /// Rayleigh damping (added to the elements' damping).
        rayleigh: Option<RayleighSpec>,
        /// Write every k-th step to the history CSV (peaks use every step), default 1.
        #[serde(default = "one")]
        output_every: i64,
        /// Output points.
        #[serde(default)]
        points: Vec<PointSpec>,
        /// Layer force output points.
        #[serde(default)]
        layer_points: Vec<LayerPointSpec>,
        /// Speed (m/s) of every moving load in this analysis.
        speed: Option<f64>,
        /// Also compute the quasi-static response and the dynamic amplification factor
        /// DAF = max|w_dyn| / max|w_static| at each point.
        #[serde(default)]
        daf: bool,
        /// Layer property overrides for this analysis, by layer name.
        #[serde(default)]
        layers: BTreeMap<String, LayerOverride>,
        /// Trains (by name) crossing in this analysis, coupled to the structure through
        /// their contacts.
        #[serde(default)]
        trains: Vec<String>,
        /// The trains' indices in the deck, resolved when the deck is valid (deck::parts).
        #[serde(skip)]
        train_ids: Vec<usize>,
        /// Contact law of every train contact in this analysis, default as defined.
        contact: Option<ContactOverride>,
        /// A `[[controller]]` (by name) acting in this analysis.
        controller: Option<String>,
        /// The controller's index in the deck, resolved when the deck is valid
        /// (deck::parts).
        #[serde(skip)]
        controller_id: Option<usize>,
        /// How the controller's change of its layer enters each step: "load" (default:
        /// the load −L(ΔK ũ + ΔC ṽ) at the Newmark predictors, the matrices keeping the
        /// nominal layer) or "matrix" (K + ΔK L and C + ΔC L: the effective matrix
        /// re-valued on its fixed pattern and refactored whenever the layer changes).
        #[serde(default)]
        layer_change: LayerChange,
        /// A speed sweep [from, to, step] (km/h): the analysis runs once per speed (in
        /// parallel), each run lasting the moving loads' crossing time plus `duration`.
        speeds_kmh: Option<[f64; 3]>,
        /// Replaces the `train` of every moving load that has one (one deck, several
        /// standard trains: "hslm_a1" … "hslm_a10").
        moving_train: Option<String>,
        /// Low-pass cut-off (Hz) of the reported deck accelerations (4th-order
        /// Butterworth); with `checks`, default max(30 Hz, 1.5 f₁, f₃) (EN 1990 A2.4.4.2.1).
        acceleration_cutoff_hz: Option<f64>,
        /// EN 1990 Annex A2 deck checks of a speed sweep: "ballasted" (3.5 m/s²) or
        /// "direct_fastened" (5 m/s²) track.
        checks: Option<TrackKind>,
        /// Determinant length L_Φ (m) of the DAF Φ₂, Φ₃ (EN 1991-2 6.4.5), default the
        /// span of the first beam.
        determinant_length: Option<f64>,
        /// With `checks`: the maximum line speed (km/h); the sweep must reach 1.2 times
        /// it (EN 1991-2 6.4.6.2(1)).
        line_speed_kmh: Option<f64>,
        /// With `checks`: the classification factor α of LM71 (EN 1991-2 6.3.2(3)),
        /// default 1.
        lm71_alpha: Option<f64>,
        /// A speed sweep's damping from EN 1991-2 6.4.6.3.1 (Table 6.6, Eq. (6.13)),
        /// instead of `rayleigh`.
        en_damping: Option<EnDampingSpec>,
        /// Also write the amplitude spectra of the points' uz and az (`<name>_spectra.csv`).
        #[serde(default)]
        spectra: bool,
    },
    /// Steady-state response (K − Ω²M + iΩC) U = F to the deck's point and distributed
    /// loads at their amplitudes, each varying as e^{iΩt}.
    FrequencyResponse {
        /// Unique name.
        name: String,
        /// Excitation frequencies Ω (rad/s).
        omega_rad_s: Option<Vec<f64>>,
        /// Or a linear range [from, to, count] of Ω (rad/s).
        omega_range_rad_s: Option<[f64; 3]>,
        /// Rayleigh damping (added to the elements' damping).
        rayleigh: Option<RayleighSpec>,
        /// Output points.
        points: Vec<PointSpec>,
        /// Layer property overrides for this analysis, by layer name.
        #[serde(default)]
        layers: BTreeMap<String, LayerOverride>,
    },
    /// Klingel's kinematic oscillation of a free wheelset on the `[wheel_rail]` geometry:
    /// released at lateral offset y0, run over `distance`; the simulated wavelength
    /// against Klingel's 2π √(r₀ b / γ_e).
    WheelsetOscillation {
        /// Unique name.
        name: String,
        /// Speed V (m/s).
        speed: f64,
        /// Initial lateral offset (m), default 0.001.
        #[serde(default = "one_millimetre")]
        y0: f64,
        /// Distance run (m), default 60.
        #[serde(default = "sixty")]
        distance: f64,
        /// Runge–Kutta step (s), default 2e-5.
        #[serde(default = "rk_step")]
        dt: f64,
        /// (no layer overrides: no structure)
        #[serde(skip)]
        layers: BTreeMap<String, LayerOverride>,
    },
    /// Hunting stability of the CRH5 bogie (seed Table 6-4) on the `[wheel_rail]`
    /// geometry: the linear critical speed, and nonlinear runs from an offset y0 at each
    /// speed of the sweep (decaying or not).
    Hunting {
        /// Unique name.
        name: String,
        /// Speeds [from, to, step] (m/s).
        speeds: [f64; 3],
        /// Initial lateral offset of wheelsets and frame (m), default 0.003.
        #[serde(default = "three_millimetres")]
        y0: f64,
        /// Duration of each run (s), default 2.
        #[serde(default = "two_seconds")]
        duration: f64,
        /// Runge–Kutta step (s), default 1e-5.
        #[serde(default = "rk_fine_step")]
        dt: f64,
        /// The `[[bogie]]` to run, by name; default the CRH5 bogie of seed Table 6-4.
        bogie: Option<String>,
        /// The bogie's index in the deck, resolved when the deck is valid (deck::parts).
        #[serde(skip)]
        bogie_id: Option<usize>,
        /// (no layer overrides: no structure)
        #[serde(skip)]
        layers: BTreeMap<String, LayerOverride>,
    },
    /// Linear statics K u = f under the deck's loads.
    Static {
        /// Unique name.
        name: String,
        /// Layer property overrides for this analysis, by layer name.
        #[serde(default)]
        layers: BTreeMap<String, LayerOverride>,
    },
}

impl Analysis {
    /// The analysis name.
    pub fn name(&self) -> &str {
        match self {
            Analysis::Modal { name, .. }
            | Analysis::Static { name, .. }
            | Analysis::Transient { name, .. }
            | Analysis::WheelsetOscillation { name, .. }
            | Analysis::Hunting { name, .. }
            | Analysis::FrequencyResponse { name, .. } => name,
        }
    }

    /// Its layer overrides.
    pub fn layers(&self) -> &BTreeMap<String, LayerOverride> {
        match self {
            Analysis::Modal { layers, .. }
            | Analysis::Static { layers, .. }
            | Analysis::Transient { layers, .. }
            | Analysis::WheelsetOscillation { layers, .. }
            | Analysis::Hunting { layers, .. }
            | Analysis::FrequencyResponse { layers, .. } => layers,
        }
    }
}

/// A vehicle type: a preset, or bodies, suspensions and contacts (positions x along the
/// vehicle, forward positive, from its reference point).
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct VehicleSpec {
    /// Name referenced by `train.vehicle`.
    pub name: String,
    /// A built-in vehicle: "crh5" (seed Table 6-4, vertical-plane, 10 DOFs) or
    /// "crh5_real" (the same car with a real CRH5's geometry).
    pub preset: Option<String>,
    /// Length (m): the default car spacing of trains of this vehicle.
    pub length: Option<f64>,
    /// A preset's distance between its bogie centres (m), default the preset's.
    pub bogie_spacing: Option<f64>,
    /// A preset's distance between the axles of a bogie (m), default the preset's.
    pub wheelbase: Option<f64>,
    /// Rigid bodies.
    #[serde(default)]
    pub body: Vec<BodySpec>,
    /// Vertical spring–dampers between bodies.
    #[serde(default)]
    pub suspension: Vec<SuspensionSpec>,
    /// Wheels (or axles) on the rail.
    #[serde(default)]
    pub contact: Vec<ContactSpec>,
    /// Bodies of a spatial car of one's own (instead of `body`, `suspension` and
    /// `contact`): spatial decks and `spatial_vehicles = true` run it.
    #[serde(default)]
    pub spatial_body: Vec<SpatialBodySpec>,
    /// Three-axis spring–dampers between the spatial bodies.
    #[serde(default)]
    pub spatial_spring: Vec<SpatialSpringSpec>,
    /// Radius of the spatial car's wheels (m): each wheelset carries two Hertz wheels,
    /// G = 3.86 R^−0.115 × 10⁻⁸ (seed Eq. 6-18).
    pub wheel_radius: Option<f64>,
}

impl VehicleSpec {
    /// The car geometry of a preset vehicle: the preset's, with the deck's bogie spacing
    /// and wheelbase where given.
    pub fn geometry(&self, p: &vehicle::presets::Preset) -> vehicle::presets::CarGeometry {
        vehicle::presets::CarGeometry {
            bogie_spacing: self.bogie_spacing.unwrap_or(p.geometry.bogie_spacing),
            wheelbase: self.wheelbase.unwrap_or(p.geometry.wheelbase),
        }
    }

    /// Whether the deck defines it as a spatial car (`spatial_body`).
    pub fn is_spatial(&self) -> bool {
        !self.spatial_body.is_empty()
    }
}

/// A rigid body of a spatial car: [x, y, z, φ, θ, ψ], or [y, z, φ, ψ] for a wheelset (it
/// runs at the train's speed and carries a left and a right wheel at its x).
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SpatialBodySpec {
    /// Name.
    pub name: String,
    /// Mass (kg).
    pub mass: f64,
    /// Roll, pitch and yaw moments of inertia about the centre (kg·m²); a wheelset's
    /// pitch entry is unused (no pitch DOF).
    pub inertia: [f64; 3],
    /// Position of the centre along the car (m, forward).
    #[serde(default)]
    pub x: f64,
    /// Height of the centre above the rail top (m).
    pub z: f64,
    /// Whether it is a wheelset, default false.
    #[serde(default)]
    pub wheelset: bool,
    /// Whether it is a car body, whose ride comfort is reported; default: true when the
    /// name ends with `car_body`.
    pub car_body: Option<bool>,
}

/// A three-axis spring–damper between two spatial bodies at one point, acting on the
/// point's relative displacement along x, y, z.
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SpatialSpringSpec {
    /// Name.
    pub name: String,
    /// Upper body.
    pub upper: String,
    /// Lower body.
    pub lower: String,
    /// The point [x along the car, y to the left, z above the rail top] (m).
    pub at: [f64; 3],
    /// Stiffness along x, y, z (N/m).
    pub k: [f64; 3],
    /// Damping along x, y, z (N·s/m), default 0.
    #[serde(default)]
    pub c: [f64; 3],
}

/// A rigid body of a vehicle.
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    /// Name.
    pub name: String,
    /// Mass (kg).
    pub mass: f64,
    /// Pitch moment of inertia about the centre (kg·m²); without it the body only bounces.
    pub pitch_inertia: Option<f64>,
    /// Position of the centre (m).
    #[serde(default)]
    pub x: f64,
    /// Whether it is a car body, whose ride comfort (Sperling index) is reported;
    /// default: true when the name ends with `car_body`.
    pub car_body: Option<bool>,
}

impl BodySpec {
    /// Whether the body is a car body (given, or by its name).
    pub fn is_car_body(&self) -> bool {
        self.car_body
            .unwrap_or_else(|| self.name.ends_with("car_body"))
    }
}

/// A vertical suspension between two bodies.
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SuspensionSpec {
    /// Name.
    pub name: String,
    /// Upper body.
    pub upper: String,
    /// Lower body.
    pub lower: String,
    /// Position (m).
    #[serde(default)]
    pub x: f64,
    /// Stiffness (N/m).
    pub k: f64,
    /// Damping (N·s/m), default 0.
    #[serde(default)]
    pub c: f64,
}

/// Normal contact law of a wheel.
#[derive(Copy, Clone, Debug, Default, Deserialize, JsonSchema, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum LawSpec {
    /// Hertz, P = n (δ/G)^{3/2}, G = 3.86 R^−0.115 × 10⁻⁸ (seed Eq. 6-18).
    #[default]
    Hertz,
    /// Linear spring P = k δ (bilateral).
    Linear,
    /// Rigid (bilateral): the wheel follows the rail.
    Rigid,
}

/// A wheel or axle on the rail.
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ContactSpec {
    /// Name.
    pub name: String,
    /// The body carrying it.
    pub body: String,
    /// Position (m).
    #[serde(default)]
    pub x: f64,
    /// Law, default hertz.
    #[serde(default)]
    pub law: LawSpec,
    /// Wheel radius R (m), Hertz law.
    pub radius: Option<f64>,
    /// Wheels at this point (Hertz law), default 2 (an axle on a rail beam that stands
    /// for both rails).
    pub wheels: Option<f64>,
    /// Stiffness (N/m), linear law.
    pub k: Option<f64>,
}

/// A train of cars at constant speed.
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TrainSpec {
    /// Name (referenced by `analysis.trains`).
    pub name: String,
    /// Vehicle type of every car.
    pub vehicle: String,
    /// Number of cars, default 1.
    #[serde(default = "one")]
    pub cars: i64,
    /// Distance between consecutive car reference points (m), default the vehicle length.
    pub car_spacing: Option<f64>,
    /// Speed (m/s) at t = 0, > 0, in +x.
    pub speed: f64,
    /// Position of the leading wheel at t = 0 (m, along the rail).
    pub start: f64,
    /// Uniform acceleration (m/s², braking negative), default 0: the speed at t is
    /// speed + acceleration · t, positive over every run of the train.
    #[serde(default)]
    pub acceleration: f64,
}

/// The track: the rail beam the wheels roll on, rigid ground beyond it, irregularity.
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TrackSpec {
    /// The rail beam.
    pub rail: String,
    /// The rail beams' indices in the deck (`rail`, then `right_rail`), resolved when the deck is valid (deck::parts).
    #[serde(skip)]
    pub rail_ids: Vec<usize>,
    /// Rigid track before the rail beam's start (m), default 0.
    #[serde(default)]
    pub rigid_before: f64,
    /// Rigid track after the rail beam's end (m), default 0.
    #[serde(default)]
    pub rigid_after: f64,
    /// Vertical irregularity of the rail top, default none.
    pub irregularity: Option<IrregularitySpec>,
    /// Spatial decks: the right rail beam; `rail` is then the left one, and the trains'
    /// preset vehicles run as spatial cars with wheel–rail creep ([wheel_rail]).
    pub right_rail: Option<String>,
    /// Plane decks: `true` runs the trains' preset vehicles as spatial cars (lateral
    /// dynamics, wheel–rail creep, [wheel_rail]) on a laterally rigid track, both wheels
    /// of a wheelset bearing on the one rail beam; default `false`. Spatial decks with
    /// `right_rail` always run spatial cars.
    pub spatial_vehicles: Option<bool>,
    /// Spatial cars: lateral alignment irregularity (m, to the left), default none.
    pub alignment: Option<IrregularitySpec>,
    /// Spatial cars: cross-level irregularity (m; the left rail half of it up, the
    /// right one half down), default none.
    pub cross_level: Option<IrregularitySpec>,
}

impl TrackSpec {
    /// Whether the trains run as spatial cars: on two rails (`right_rail`), or on the one
    /// rail beam of a plane deck with `spatial_vehicles = true`.
    pub fn spatial_cars(&self) -> bool {
        self.right_rail.is_some() || self.spatial_vehicles == Some(true)
    }
}

/// A vertical track irregularity.
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, tag = "type", rename_all = "snake_case")]
pub enum IrregularitySpec {
    /// A sample of the US FRA spectrum (seed Eqs. 6-30, 6-31, Table 6-3).
    Fra {
        /// Track class 1…6.
        class: i64,
        /// Factor k of Eq. 6-30, default 0.25.
        #[serde(default = "fra_k")]
        k: f64,
        /// Shortest wavelength (m).
        lambda_min: f64,
        /// Longest wavelength (m).
        lambda_max: f64,
        /// Number of terms of the series, default 1000.
        #[serde(default = "fra_terms")]
        terms: i64,
        /// Seed of the random phases.
        seed: u64,
    },
    /// A sample of the German high-speed spectrum (vertical profile or alignment).
    German {
        /// `"low"` (high-speed lines) or `"high"` disturbance.
        disturbance: DisturbanceSpec,
        /// Shortest wavelength (m).
        lambda_min: f64,
        /// Longest wavelength (m).
        lambda_max: f64,
        /// Number of terms of the series, default 1000.
        #[serde(default = "fra_terms")]
        terms: i64,
        /// Seed of the random phases.
        seed: u64,
    },
    /// A measured profile in a CSV file: positions x along the track and the
    /// irregularity r (up; for alignment to the left, for cross-level the left rail's
    /// rise over the right's), by column name or the first two columns.
    Csv(MeasuredProfile),
}

/// A measured irregularity profile in a CSV file (read with the `csv` crate): a header
/// line, then one row per point, x strictly increasing; blank and comment lines skipped.
/// One file may hold several components, each taken by its column name.
#[derive(Clone, Debug, Deserialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MeasuredProfile {
    /// The file, relative to the deck.
    pub file: String,
    /// Header name of the column of positions x along the track; with `value`. Default
    /// (neither named): the first column.
    pub x: Option<String>,
    /// Header name of the column of the irregularity; with `x`. Default: the second
    /// column.
    pub value: Option<String>,
    /// Unit of x in the file: "m" (default), "mm" or "km".
    pub x_unit: Option<String>,
    /// Unit of the irregularity in the file: "m" (default), "mm" or "km".
    pub unit: Option<String>,
    /// Column delimiter: one ASCII character, default "," ("\t" for tabs).
    pub delimiter: Option<String>,
    /// Lines starting with this character are comments (skipped), default none.
    pub comment: Option<String>,
}

/// How the axle list of a moving load (`axles_csv`) is written: its columns by header
/// name, their units, the delimiter and the comment character.
#[derive(Clone, Debug, Default, Deserialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct AxleColumns {
    /// Header name of the column of each axle's distance behind the first; with `load`.
    /// Default (neither named): the first column.
    pub x: Option<String>,
    /// Header name of the column of the axle loads (downward positive); with `x`.
    /// Default: the second column.
    pub load: Option<String>,
    /// Unit of x in the file: "m" (default), "mm" or "km".
    pub x_unit: Option<String>,
    /// Unit of the loads in the file: "N" (default) or "kN".
    pub load_unit: Option<String>,
    /// Column delimiter: one ASCII character, default ",".
    pub delimiter: Option<String>,
    /// Lines starting with this character are comments (skipped), default none.
    pub comment: Option<String>,
}

/// A measured time series g(t) of a load in a CSV file: a header line, then one row per
/// time, t strictly increasing; linear between rows, held constant outside them.
#[derive(Clone, Debug, Deserialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MeasuredSeries {
    /// The file, relative to the deck.
    pub file: String,
    /// Header name of the column of times; with `value`. Default (neither named): the
    /// first column.
    pub t: Option<String>,
    /// Header name of the column of the factors g (F(t) = F·g(t): give the load's `fz`
    /// as 1 for a series of forces in N); with `t`. Default: the second column.
    pub value: Option<String>,
    /// Unit of t in the file: "s" (default) or "ms".
    pub t_unit: Option<String>,
    /// Column delimiter: one ASCII character, default ",".
    pub delimiter: Option<String>,
    /// Lines starting with this character are comments (skipped), default none.
    pub comment: Option<String>,
    /// The times (s) and factors read from the file when the deck is valid (deck::parts).
    #[serde(skip)]
    pub table: (Vec<f64>, Vec<f64>),
}

fn fra_k() -> f64 {
    0.25
}

/// The disturbance level of the German high-speed spectra.
#[derive(Copy, Clone, Debug, Deserialize, JsonSchema, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum DisturbanceSpec {
    /// Low disturbance.
    Low,
    /// High disturbance.
    High,
}

impl IrregularitySpec {
    /// The shortest wavelength (m) of a sampled spectrum (none for a measured profile).
    pub fn lambda_min(&self) -> Option<f64> {
        match self {
            IrregularitySpec::Fra { lambda_min, .. }
            | IrregularitySpec::German { lambda_min, .. } => Some(*lambda_min),
            IrregularitySpec::Csv { .. } => None,
        }
    }

    /// The seed of a sampled spectrum (none for a measured profile).
    pub fn seed(&self) -> Option<u64> {
        match self {
            IrregularitySpec::Fra { seed, .. } | IrregularitySpec::German { seed, .. } => {
                Some(*seed)
            }
            IrregularitySpec::Csv { .. } => None,
        }
    }
}

fn fra_terms() -> i64 {
    1000
}

/// Contact law of every contact of a transient analysis.
#[derive(Copy, Clone, Debug, Deserialize, JsonSchema, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ContactOverride {
    /// As defined by each vehicle.
    AsDefined,
    /// Hertz laws replaced by their tangent at the static compression.
    Linearised,
    /// Every contact rigid: the moving-mass / moving-oscillator simplification.
    Rigid,
    /// Every contact force held at its static value: moving constant axle loads through
    /// the coupled solution (the vehicles ride along without loading the structure
    /// dynamically).
    ConstantForce,
}

/// Optional outputs of `vbi run`.
#[derive(Debug, Default, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// VTK for ParaView: a .vtu series with a .pvd per transient, the mode shapes of each
    /// modal analysis.
    #[serde(default)]
    pub vtk: bool,
    /// Steps between VTK frames, default the analysis' `output_every`.
    pub vtk_every: Option<i64>,
    /// PNG and SVG plots in `plots/` at the end of the run (as `vbi plot`).
    #[serde(default)]
    pub plots: bool,
}

/// Control strategies of a layer.
#[derive(Copy, Clone, Debug, Deserialize, JsonSchema, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ControllerKind {
    /// Active independent modal space control with an LQR per mode (seed §§4.2–4.4, 5.3).
    ActiveModalLqr,
    /// Semi-active adjustable layer: K (and C) set through a current so that the layer
    /// force approaches the LQR force of the main mode (seed §§4.5, 5.3, 7.3).
    SemiActive,
    /// On–off switching: the largest K and C while the main mode moves away from rest
    /// (T Ṫ > 0), the smallest otherwise.
    OnOff,
}

/// A controller acting on one layer.
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ControllerSpec {
    /// Name referenced by `analysis.controller`.
    pub name: String,
    /// Strategy.
    #[serde(rename = "type")]
    pub kind: ControllerKind,
    /// The controlled layer (the actuator acts along it, or its K and C change).
    pub layer: String,
    /// The layer's index in the deck, resolved when the deck is valid (deck::parts).
    #[serde(skip)]
    pub layer_id: usize,
    /// The controlled modes (1-based): `modes` of the active law, `mode` of the others,
    /// resolved when the deck is valid (deck::parts).
    #[serde(skip)]
    pub controlled: Vec<usize>,
    /// Controlled modes, 1-based (active).
    #[serde(default)]
    pub modes: Vec<i64>,
    /// Main mode, 1-based (semi-active, on–off).
    pub mode: Option<i64>,
    /// LQR state weight α: Q = α diag(ω², 1).
    pub alpha: Option<f64>,
    /// LQR control weight β: R = β.
    pub beta: Option<f64>,
    /// Smallest layer stiffness (N/m²).
    pub k_min: Option<f64>,
    /// Largest layer stiffness (N/m²).
    pub k_max: Option<f64>,
    /// Smallest layer damping (N·s/m²), default the layer's c (no change).
    pub c_min: Option<f64>,
    /// Largest layer damping (N·s/m²), default the layer's c.
    pub c_max: Option<f64>,
    /// Saturation current I_m (A), default 1: K = K_min + (I/I_m)(K_max − K_min) (seed Eqs.
    /// 5-22, 7-2).
    pub current_max: Option<f64>,
    /// Control sampling period (s), default every step.
    pub period: Option<f64>,
    /// Delay between measuring and acting (s), default 0.
    pub delay: Option<f64>,
    /// Response time τ (s) of the layer's current (semi-active, on–off): the coil current
    /// follows the command as dI/dt = (I_cmd − I)/τ (an electromagnet's L/R, the MR
    /// material's own few ms); default 0 (instantaneous, as in the seed).
    pub response_time: Option<f64>,
    /// Position (m) along the layer where the actuator force per length is reported,
    /// default the layer's middle.
    pub x_ref: Option<f64>,
}

/// How a controller's layer change enters the time step.
#[derive(Copy, Clone, Debug, Default, Deserialize, JsonSchema, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum LayerChange {
    /// As a load at the predictors (predictor splitting).
    #[default]
    Load,
    /// Through the structure's matrices, the effective matrix re-valued.
    Matrix,
}

/// Track on the deck, for the EN 1990 A2 acceleration limit.
#[derive(Copy, Clone, Debug, Deserialize, JsonSchema, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum TrackKind {
    /// Ballasted track: 3.5 m/s².
    Ballasted,
    /// Direct-fastened track: 5 m/s².
    DirectFastened,
}

impl TrackKind {
    /// The peak deck acceleration limit of EN 1990 A2.4.4.2.1 (m/s²).
    pub fn acceleration_limit(self) -> f64 {
        match self {
            TrackKind::Ballasted => solvers::en1991::BALLASTED_ACCELERATION_LIMIT,
            TrackKind::DirectFastened => solvers::en1991::DIRECT_FASTENED_ACCELERATION_LIMIT,
        }
    }
}

/// Findings over a deck's analyses, written to report.md and to summary.json ("study").
#[derive(Debug, Default, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct StudySpec {
    /// Reductions of a case against a baseline.
    #[serde(default)]
    pub compare: Vec<CompareSpec>,
    /// Expected trends of peak responses over a sequence of analyses.
    #[serde(default)]
    pub trend: Vec<TrendSpec>,
    /// Mesh and time-step convergence of transient analyses.
    pub convergence: Option<ConvergenceSpec>,
    /// A train analysis rerun with its trains as moving constant axle loads.
    pub moving_load_check: Option<MovingLoadCheckSpec>,
    /// Resonance speeds of a mode under regularly spaced loads.
    pub resonance: Option<ResonanceSpec>,
    /// Text for the report (Markdown): modelling choices, how to read the findings.
    pub notes: Option<String>,
}

/// Resonance speeds v_i = f_n d / i of mode n under loads repeating every d (EN 1991-2
/// 6.4.6.3.2 with d the regular coach length; Frýba 1999, ch. 5), and where the speeds of
/// the analyses' trains lie.
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ResonanceSpec {
    /// A modal analysis of the same structure.
    pub modal: String,
    /// The mode n (1-based).
    pub mode: i64,
    /// Regular load spacings d (m): car length, spacing of trains, bogie centres.
    pub spacings: Vec<f64>,
    /// Transient analyses with trains whose speeds are placed.
    pub analyses: Vec<String>,
    /// Relative band |v / v_i − 1| called resonance, default 0.05.
    #[serde(default = "five_percent")]
    pub band: f64,
}

fn five_percent() -> f64 {
    0.05
}

/// Which way a response is expected to change.
#[derive(Copy, Clone, Debug, Deserialize, JsonSchema, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Change {
    /// Smaller.
    Down,
    /// Larger.
    Up,
}

/// The limits of the plausibility diagnostics of a run (`[diagnostics]`). Beyond them a
/// result is physically implausible for a railway vehicle on a bridge: a warning names
/// the quantity, where and when, the limit and what to do (`vbi run --strict` makes it
/// an error). The defaults are generous, so that a sound model does not warn.
#[derive(Clone, Debug, Deserialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct DiagnosticsSpec {
    /// A wheel's contact force above this multiple of its static force (–), default 3
    /// (running-safety limits on the dynamic wheel force are of the order of twice the
    /// static force: three times is an impact).
    pub wheel_force_ratio: f64,
    /// A wheel without contact longer than this (s), default 0.02 s: at 100 m/s the
    /// wheel flies 2 m.
    pub contact_loss_s: f64,
    /// A car body's |vertical acceleration| above this (m/s²), default 9.81 m/s² (1 g:
    /// the body would leave its secondary suspension; ride limits are about 1 m/s²).
    pub car_body_az: f64,
    /// A bogie's or wheelset's |vertical acceleration| above this (m/s²), default
    /// 981 m/s² (100 g, beyond the axle-box accelerations measured at rail joints).
    pub running_gear_az: f64,
    /// The rail's static deflection under the static wheel load at a rail end where the
    /// rigid track begins (m), default 0.5 mm: above it the wheels meet a step in the
    /// support stiffness (the rigid track does not deflect).
    pub support_step: f64,
}

impl Default for DiagnosticsSpec {
    fn default() -> Self {
        DiagnosticsSpec {
            wheel_force_ratio: 3.0,
            contact_loss_s: 0.02,
            car_body_az: 9.81,
            running_gear_az: 981.0,
            support_step: 5e-4,
        }
    }
}

/// The running-safety limits of a train run (`[running_safety]`), as the design code of
/// the line states them; each check is made only when its limit is given.
#[derive(Copy, Clone, Debug, Default, Deserialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RunningSafetySpec {
    /// The largest wheel unloading ΔQ/Q = (Q₀ − Q_min)/Q₀ allowed (–).
    pub wheel_unloading: Option<f64>,
    /// The largest derailment quotient Y/Q allowed (–; spatial cars).
    pub derailment_quotient: Option<f64>,
}

/// The reserved name of the rigid ground as a layer's `lower` (no beam may take it).
pub const GROUND: &str = "ground";

/// A response quantity at an output point: its peak |·| over the run.
#[derive(Copy, Clone, Debug, Deserialize, JsonSchema, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    /// Displacement uz (m).
    Uz,
    /// Velocity vz (m/s).
    Vz,
    /// Acceleration az (m/s²).
    Az,
}

/// Peaks and RMS of a case against a baseline: reduction = 1 − case / baseline.
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CompareSpec {
    /// The reference analysis.
    pub baseline: String,
    /// The compared analysis.
    pub case: String,
    /// Expected change of every peak and RMS of the case, if any.
    pub expect: Option<Change>,
    /// Where the expectation comes from (shown in the report).
    pub source: Option<String>,
}

/// One expected change of a peak response along a trend.
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Expectation {
    /// Output point name.
    pub point: String,
    /// Quantity whose peak is followed.
    pub quantity: Quantity,
    /// Expected change from each analysis to the next.
    pub change: Change,
}

/// Peak responses over analyses listed in increasing order of a parameter.
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TrendSpec {
    /// The parameter that increases along `analyses`, with its unit (text).
    pub parameter: String,
    /// At least two transient analyses, in increasing parameter order.
    pub analyses: Vec<String>,
    /// Expected changes.
    pub expect: Vec<Expectation>,
    /// Where the expectations come from.
    pub source: Option<String>,
}

/// Reruns with Δt halved and every beam's elements doubled.
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ConvergenceSpec {
    /// Transient analyses to refine.
    pub analyses: Vec<String>,
    /// Output points whose peak |uz| and |az| are compared.
    pub points: Vec<String>,
    /// Largest acceptable relative change, default 0.02.
    #[serde(default = "two_percent")]
    pub limit: f64,
}

fn two_percent() -> f64 {
    0.02
}

fn one_percent() -> f64 {
    0.01
}

/// A train analysis run twice more: with every contact force held at its static value
/// (the coupled solution carrying moving constant loads) and with the trains replaced by
/// `moving` loads of those forces on the rail; the two must agree.
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MovingLoadCheckSpec {
    /// A transient analysis with trains.
    pub analysis: String,
    /// Output points whose peak |uz| and |az| are compared.
    pub points: Vec<String>,
    /// Largest acceptable relative difference, default 0.01.
    #[serde(default = "one_percent")]
    pub limit: f64,
}

/// A transverse profile: a built-in one by name, or measured points.
#[derive(Clone, Debug, Deserialize, JsonSchema, PartialEq)]
#[serde(untagged)]
pub enum ProfileSpec {
    /// "lm" (the LM wheel tread, seed Eq. 6-14) or "seed_rail" (seed Eq. 6-15).
    Named(String),
    /// A CSV (relative to the deck) with a header line and rows "s_m, z_m".
    Csv {
        /// The file.
        csv: String,
    },
}

fn lm() -> ProfileSpec {
    ProfileSpec::Named("lm".into())
}

fn seed_rail() -> ProfileSpec {
    ProfileSpec::Named("seed_rail".into())
}

/// Wheel–rail geometry (defaults: the seed's, vehicle::wheel_rail::TrackGeometry::seed).
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct WheelRailSpec {
    /// Wheel tread profile: s outward from the inner face (m), z the radius increment (m).
    #[serde(default = "lm")]
    pub wheel: ProfileSpec,
    /// Rail head profile: s across the head from the crown outward (m), z up (m).
    #[serde(default = "seed_rail")]
    pub rail: ProfileSpec,
    /// Nominal rolling radius r₀ (m), default 0.445 (seed Table 6-4).
    pub wheel_radius: Option<f64>,
    /// s of the nominal rolling circle on the wheel profile (m), default 0.070.
    pub nominal_s: Option<f64>,
    /// Wheelset back-to-back distance (m), default 1.353.
    pub back_to_back: Option<f64>,
    /// Track gauge (m) 16 mm below the crowns, default 1.435.
    pub gauge: Option<f64>,
    /// Rail cant toward the track centre as a slope, default 1/40.
    pub rail_inclination: Option<f64>,
    /// Friction coefficient μ, default 0.25 (seed Eq. 6-29).
    pub friction: Option<f64>,
    /// Range ±y of the contact table (m), default 0.012.
    pub table_range: Option<f64>,
    /// Step of the contact table (m), default 1e-4.
    pub table_step: Option<f64>,
}

/// A bogie for the hunting analysis: a frame carrying two wheelsets at ±`half_wheelbase`
/// through the primary suspension, under a straight-running car body through the
/// secondary one (`vehicle::lateral`: lateral y and yaw ψ of each wheelset and the frame).
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BogieSpec {
    /// Unique name.
    pub name: String,
    /// Frame mass (kg).
    pub frame_mass: f64,
    /// Frame yaw moment of inertia (kg·m²).
    pub frame_yaw_inertia: f64,
    /// Half the distance between the two wheelsets (m).
    pub half_wheelbase: f64,
    /// Mass of each wheelset (kg).
    pub wheelset_mass: f64,
    /// Yaw moment of inertia of each wheelset (kg·m²).
    pub wheelset_yaw_inertia: f64,
    /// Vertical load on each axle, the wheelset's own weight included (N).
    pub axle_load: f64,
    /// Wheelset–frame suspension.
    pub primary: SuspensionStageSpec,
    /// Frame–car-body suspension.
    pub secondary: SuspensionStageSpec,
}

/// One suspension stage of a bogie: per side (two sides at ±`d`), a longitudinal and a
/// lateral spring–dashpot; lateral stiffness 2k_y, yaw stiffness 2k_x d².
#[derive(Debug, Clone, Copy, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SuspensionStageSpec {
    /// Longitudinal stiffness per side (N/m).
    pub kx: f64,
    /// Longitudinal damping per side (N·s/m).
    pub cx: f64,
    /// Lateral stiffness per side (N/m).
    pub ky: f64,
    /// Lateral damping per side (N·s/m).
    pub cy: f64,
    /// Lateral half-spacing of the two sides (m).
    pub d: f64,
}
