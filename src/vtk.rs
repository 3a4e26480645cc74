//! VTK output for ParaView (and any VTK XML reader): the model as 2-node line cells in 3D
//! (beams along x at their elevation z; layers and springs as vertical connectors; masses
//! as vertices), with point and cell data, one .vtu per frame and a .pvd collection that
//! is valid after every frame.

use crate::deck::Built;
use elements::LayerHandle;
use fe_core::{Dof, DofMap, NodeDof};
use std::io::{Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use vtkio::model::*;

/// Cell type codes of the `element_type` cell array.
pub mod code {
    /// Beam element.
    pub const BEAM: i32 = 1;
    /// Layer connector (one per layer element, at its start station).
    pub const LAYER: i32 = 2;
    /// Spring–damper (node–node, or node to a ground point below it).
    pub const SPRING: i32 = 3;
    /// Point mass.
    pub const MASS: i32 = 4;
    /// Frame member (any direction).
    pub const FRAME: i32 = 5;
}

/// Ground points of springs to ground sit this far below their node (m).
const GROUND_OFFSET: f64 = 0.25;

enum Cell {
    Beam {
        dofs: [NodeDof; 4],
        moment: [f64; 4],
    },
    Layer {
        up: NodeDof,
        lo: NodeDof,
        values: LayerHandle,
    },
    Frame(Box<elements::Frame3d>),
    Other(i32),
}

/// The model's geometry and what each cell reports.
pub struct Geometry {
    points: Vec<f64>,
    /// The model node of each point (none for ground points).
    nodes: Vec<Option<fe_core::NodeId>>,
    /// The numbering the values are read through (slaves by their masters).
    dofs: DofMap,
    conn: Vec<u64>,
    offsets: Vec<u64>,
    types: Vec<CellType>,
    cells: Vec<Cell>,
}

impl Geometry {
    /// The geometry of a built model.
    pub fn new(built: &Built, dofs: &DofMap) -> Self {
        let model = &built.model;
        let mut g = Self {
            points: Vec::new(),
            nodes: Vec::new(),
            dofs: dofs.clone(),
            conn: Vec::new(),
            offsets: Vec::new(),
            types: Vec::new(),
            cells: Vec::new(),
        };
        for (i, n) in model.nodes.iter().enumerate() {
            g.points.extend_from_slice(&[n.x, n.y, n.z]);
            g.nodes.push(Some(fe_core::NodeId(i)));
        }
        let push = |g: &mut Self, verts: &[u64], t: CellType, cell: Cell| {
            g.conn.extend_from_slice(verts);
            g.offsets.push(g.conn.len() as u64);
            g.types.push(t);
            g.cells.push(cell);
        };
        for b in &built.beams {
            for (e, (beam_dofs, shape)) in b.vertical.iter().enumerate() {
                let cell = Cell::Beam {
                    dofs: *beam_dofs,
                    moment: shape.moment(0.5),
                };
                let verts = [b.nodes[e].0 as u64, b.nodes[e + 1].0 as u64];
                push(&mut g, &verts, CellType::Line, cell);
            }
        }
        for f in &built.frames {
            for (e, m) in f.members.iter().enumerate() {
                let verts = [f.nodes[e].0 as u64, f.nodes[e + 1].0 as u64];
                push(
                    &mut g,
                    &verts,
                    CellType::Line,
                    Cell::Frame(Box::new(m.clone())),
                );
            }
        }
        for l in &built.layer_cells {
            let uz = |n| NodeDof::new(n, Dof::Uz);
            let cell = Cell::Layer {
                up: uz(l.upper),
                lo: uz(l.lower),
                values: l.values.clone(),
            };
            push(
                &mut g,
                &[l.upper.0 as u64, l.lower.0 as u64],
                CellType::Line,
                cell,
            );
        }
        for e in &model.elements {
            let mut nodes: Vec<usize> = e.dofs().iter().map(|d| d.node.0).collect();
            nodes.dedup();
            match e.kind() {
                "spring" => {
                    if nodes.len() == 1 {
                        // to ground: a ground point below the node
                        let n = &model.nodes[nodes[0]];
                        g.points.extend_from_slice(&[n.x, n.y, n.z - GROUND_OFFSET]);
                        g.nodes.push(None);
                        nodes.push(g.nodes.len() - 1);
                    }
                    let v = [nodes[0] as u64, nodes[1] as u64];
                    push(&mut g, &v, CellType::Line, Cell::Other(code::SPRING));
                }
                "mass" => push(
                    &mut g,
                    &[nodes[0] as u64],
                    CellType::Vertex,
                    Cell::Other(code::MASS),
                ),
                _ => {}
            }
        }
        g
    }

    /// Number of points.
    pub fn n_points(&self) -> usize {
        self.nodes.len()
    }

    /// The value of DOF `d` of point `p` in the vector over equations `x` (0 at a ground
    /// point).
    fn at(&self, x: &[f64], p: usize, d: Dof) -> f64 {
        self.nodes[p].map_or(0.0, |n| self.dofs.value(x, NodeDof::new(n, d)))
    }

    /// Cell data of a frame member in state u: its section forces [N, V_y, V_z, T, M_y,
    /// M_z] at its middle (the mean of its two faces: exact for members without loads
    /// along them) and its local axes e₁, e₂, e₃.
    fn frame_data(&self, m: &elements::Frame3d, u: &[f64]) -> ([f64; 6], [[f64; 3]; 3]) {
        let ue: Vec<f64> = fe_core::Element::dofs(m)
            .iter()
            .map(|d| self.dofs.value(u, *d))
            .collect();
        let [a, b] = m.section_forces(&ue);
        (std::array::from_fn(|i| 0.5 * (a[i] + b[i])), m.axes.e)
    }

    /// Number of cells.
    pub fn n_cells(&self) -> usize {
        self.types.len()
    }

    /// A dataset of the model in state u and, for a motion, its velocity and
    /// acceleration `va` over the equations: point data `displacement`, `velocity`,
    /// `acceleration` (3-vectors: x, y, z; y is 0 in plane models; the last two only
    /// with `va`) and `rotation` (rx, ry, rz, rad; ry alone in plane models); cell data
    /// `element_type` ([`code`]), `layer_k` (N/m²), `layer_c` (N·s/m²), `layer_q` (N/m,
    /// k Δw + c Δẇ at the connector's station, upper minus lower) and `bending_moment`
    /// (N·m, the element's M at its middle).
    pub fn dataset(&self, u: &[f64], va: Option<(&[f64], &[f64])>) -> Vtk {
        let vec3 = |x: &[f64], d: [Dof; 3]| -> Vec<f64> {
            (0..self.n_points())
                .flat_map(|p| d.map(|d| self.at(x, p, d)))
                .collect()
        };
        let translation = [Dof::Ux, Dof::Uy, Dof::Uz];
        let rotation = vec3(u, [Dof::Rx, Dof::Ry, Dof::Rz]);
        // a mode shape has no velocity: the layer forces of its displacement alone
        let zeros;
        let v = match va {
            Some((v, _)) => v,
            None => {
                zeros = vec![0.0; u.len()];
                &zeros
            }
        };
        let value = |x: &[f64], d: NodeDof| self.dofs.value(x, d);
        let mut kind = Vec::with_capacity(self.cells.len());
        let (mut lk, mut lc, mut lq, mut mom) = (vec![], vec![], vec![], vec![]);
        let mut forces: [Vec<f64>; 6] = Default::default();
        let mut axes: [Vec<f64>; 3] = Default::default();
        for c in &self.cells {
            let (mut f, mut e) = ([0.0; 6], [[0.0; 3]; 3]);
            let (t, k, cc, q, m) = match c {
                Cell::Beam { dofs, moment } => {
                    let m: f64 = dofs.iter().zip(moment).map(|(d, b)| b * value(u, *d)).sum();
                    (code::BEAM, 0.0, 0.0, 0.0, m)
                }
                Cell::Layer { up, lo, values } => {
                    // the values in force at this step (a controller may change them)
                    let (k, c) = values.get();
                    let dw = value(u, *up) - value(u, *lo);
                    let q = values.force(dw, value(v, *up) - value(v, *lo));
                    (code::LAYER, k, c, q, 0.0)
                }
                Cell::Frame(member) => {
                    (f, e) = self.frame_data(member, u);
                    (code::FRAME, 0.0, 0.0, 0.0, f[4])
                }
                Cell::Other(t) => (*t, 0.0, 0.0, 0.0, 0.0),
            };
            kind.push(t);
            lk.push(k);
            lc.push(cc);
            lq.push(q);
            mom.push(m);
            for (list, v) in forces.iter_mut().zip(f) {
                list.push(v);
            }
            for (list, axis) in axes.iter_mut().zip(e) {
                list.extend(axis);
            }
        }
        let [n, vy, vz, tq, my, mz] = forces;
        let [ax, ay, az] = axes;
        let scalar = |name: &str, data: Vec<f64>| Attribute::scalars(name, 1).with_data(data);
        let cells = Cells {
            cell_verts: VertexNumbers::XML {
                connectivity: self.conn.clone(),
                offsets: self.offsets.clone(),
            },
            types: self.types.clone(),
        };
        let attributes = Attributes {
            point: std::iter::once(vector("displacement", vec3(u, translation)))
                .chain(va.into_iter().flat_map(|(v, a)| {
                    [
                        vector("velocity", vec3(v, translation)),
                        vector("acceleration", vec3(a, translation)),
                    ]
                }))
                .chain([vector("rotation", rotation)])
                .collect(),
            cell: vec![
                Attribute::scalars("element_type", 1).with_data(kind),
                scalar("layer_k", lk),
                scalar("layer_c", lc),
                scalar("layer_q", lq),
                scalar("bending_moment", mom),
                scalar("axial_force", n),
                scalar("shear_y", vy),
                scalar("shear_z", vz),
                scalar("torque", tq),
                scalar("moment_y", my),
                scalar("moment_z", mz),
                vector("axis_x", ax),
                vector("axis_y", ay),
                vector("axis_z", az),
            ],
        };
        grid(self.points.clone(), cells, attributes)
    }
}

/// A point-data vector array (3 components per point).
fn vector(name: &str, data: Vec<f64>) -> Attribute {
    Attribute::DataArray(DataArray {
        name: name.into(),
        elem: ElementType::Vectors,
        data: IOBuffer::F64(data),
    })
}

/// An unstructured grid of `points` (x, y, z each), `cells` and their data.
fn grid(points: Vec<f64>, cells: Cells, data: Attributes) -> Vtk {
    Vtk {
        version: Version::new_xml(1, 0),
        title: String::new(),
        byte_order: ByteOrder::LittleEndian,
        file_path: None,
        data: DataSet::inline(UnstructuredGridPiece {
            points: IOBuffer::F64(points),
            cells,
            data,
        }),
    }
}

/// The zlib level of the datasets' compressed binary arrays (6: zlib's default balance
/// of size and speed).
const ZLIB_LEVEL: u32 = 6;

/// Writes a dataset to `path` atomically (a temporary file renamed into place), its
/// arrays zlib-compressed binary (VTK XML `vtkZLibDataCompressor`, base64), adding field
/// data (name, value) to the dataset when given.
pub fn write_vtu(vtk: Vtk, path: &Path, field: &[(&str, f64)]) -> std::io::Result<()> {
    let tmp = path.with_extension("part.vtu");
    let err = |e: vtkio::Error| std::io::Error::other(format!("{e:?}"));
    let xml = vtk
        .try_into_xml_format(vtkio::xml::Compressor::ZLib, ZLIB_LEVEL)
        .map_err(|e| std::io::Error::other(format!("{e:?}")))?;
    let mut buf = Vec::new();
    xml.write(&mut buf).map_err(|e| err(e.into()))?;
    let mut text = String::from_utf8(buf).map_err(std::io::Error::other)?;
    if !field.is_empty() {
        // vtkio's XML model has no field data: insert a FieldData block after the
        // <UnstructuredGrid> tag (VTK XML format, "Dataset-level field data")
        let mut block = String::from("<FieldData>");
        for (name, v) in field {
            block += &format!(
                "<DataArray type=\"Float64\" Name=\"{name}\" NumberOfTuples=\"1\" format=\"ascii\">{v:e}</DataArray>"
            );
        }
        block += "</FieldData>";
        text = text.replacen(
            "<UnstructuredGrid>",
            &format!("<UnstructuredGrid>{block}"),
            1,
        );
    }
    crate::files::write_atomic_at(path, &tmp, text.as_bytes())
}

/// A .pvd collection kept valid on disk after every entry: each entry is written over
/// the closing tags, which are written again after it.
pub struct Pvd {
    file: std::fs::File,
    path: PathBuf,
}

const PVD_CLOSE: &str = "  </Collection>\n</VTKFile>\n";

/// The blocks of a frame, by part number: the structure, the vehicles' bodies and
/// their contacts (wheels) — ParaView's PVD reader shows a frame as a multiblock of
/// them.
pub const PARTS: [&str; 3] = ["structure", "vehicles", "contacts"];

impl Pvd {
    /// Creates an empty collection.
    pub fn create(path: &Path) -> std::io::Result<Self> {
        let mut file = crate::files::create(path)?;
        if let Err(e) = write!(
            file,
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n{PVD_CLOSE}"
        ) {
            // no empty or cut collection left behind (a full disk)
            drop(file);
            let _ = std::fs::remove_file(path);
            return Err(e);
        }
        Ok(Self {
            file,
            path: path.to_path_buf(),
        })
    }

    /// Adds a dataset file (relative to the .pvd) at time `t` (s) as part `part` (its
    /// block in ParaView's multiblock view of the collection, named by [`PARTS`]).
    pub fn add(&mut self, t: f64, part: usize, file: &str) -> std::io::Result<()> {
        let name = PARTS.get(part).copied().unwrap_or("part");
        let len = self.file.seek(SeekFrom::End(0))?;
        let at = len - PVD_CLOSE.len() as u64;
        self.file.seek(SeekFrom::Start(at))?;
        let entry = format!(
            "    <DataSet timestep=\"{t:e}\" group=\"\" part=\"{part}\" name=\"{name}\" file=\"{file}\"/>\n{PVD_CLOSE}"
        );
        if let Err(e) = self.file.write_all(entry.as_bytes()) {
            // back to the collection as it was: its closing tags in place of a cut entry
            // (the same bytes as before, so they fit on a full disk)
            let _ = self.file.seek(SeekFrom::Start(at));
            let _ = self.file.write_all(PVD_CLOSE.as_bytes());
            let _ = self.file.set_len(len);
            return Err(e);
        }
        self.file.flush()
    }
}

/// A time series: one .vtu of the structure every `every` steps in `<name>_vtk/`, and
/// `<name>.pvd` listing them with their times.
pub struct Series {
    geometry: Geometry,
    dir: PathBuf,
    name: String,
    every: usize,
    pvd: SharedPvd,
    /// Frames written.
    pub frames: usize,
}

impl Series {
    /// Creates `<out>/<name>_vtk/` and `<out>/<name>.pvd`.
    pub fn create(
        geometry: Geometry,
        out: &Path,
        name: &str,
        every: usize,
    ) -> std::io::Result<Self> {
        let dir = out.join(format!("{name}_vtk"));
        crate::files::create_dir(&dir, true)?;
        Ok(Self {
            pvd: std::rc::Rc::new(std::cell::RefCell::new(Pvd::create(
                &out.join(format!("{name}.pvd")),
            )?)),
            geometry,
            dir,
            name: name.to_string(),
            every: every.max(1),
            frames: 0,
        })
    }

    /// Writes a frame at step `step` when it is a multiple of `every`.
    pub fn frame(
        &mut self,
        step: usize,
        t: f64,
        u: &[f64],
        v: &[f64],
        a: &[f64],
    ) -> std::io::Result<()> {
        if !step.is_multiple_of(self.every) {
            return Ok(());
        }
        let file = format!("{}_{step:07}.vtu", self.name);
        write_vtu(
            self.geometry.dataset(u, Some((v, a))),
            &self.dir.join(&file),
            &[("time_s", t)],
        )?;
        self.pvd
            .borrow_mut()
            .add(t, 0, &format!("{}_vtk/{file}", self.name))?;
        self.frames += 1;
        Ok(())
    }

    /// The collection, for other parts of the same time frames (vehicles).
    pub fn pvd(&self) -> SharedPvd {
        self.pvd.clone()
    }

    /// The frame folder and the series name.
    pub fn folder(&self) -> (&Path, &str) {
        (&self.dir, &self.name)
    }

    /// Steps between frames.
    pub fn every(&self) -> usize {
        self.every
    }
}

/// A collection written by several parts of one run.
pub type SharedPvd = std::rc::Rc<std::cell::RefCell<Pvd>>;

/// Moving vehicles as their own datasets: part 1 of the series' frames a vertex per
/// body centre (at a schematic height above the rail: 0.5 m plus 1 m per suspension
/// level) with `pitch` (rad) and `acceleration` (0, ay, az), part 2 a vertex per contact
/// (at its lateral position: the rail of a spatial car's wheel) with `contact_force` (N,
/// on the wheel); both with point data `displacement` (0, uy, uz; from the unloaded
/// vehicle, so it holds the static sag of the suspensions) and `displacement_from_rest`
/// (the same from the static equilibrium at t = 0 less the part of it that follows the
/// rails' static deflection: what to warp by, so that a view scaled as the structure's
/// keeps the cars on their rails); uy, ay are 0 for plane vehicles.
pub struct VehicleFrames {
    pvd: SharedPvd,
    dir: PathBuf,
    name: String,
    every: usize,
    rail_z: f64,
    /// The datum of `displacement_from_rest`: `displacement` at t = 0 less the part of
    /// it that follows the rails' static deflection.
    rest: Vec<f64>,
    /// That part at t = 0, per vertex (bodies, then contacts), vertical (m).
    following: Vec<f64>,
}

/// One vehicle frame's data: body x, uz, pitch, az and level; contact x, uz and force.
pub struct VehicleState<'a> {
    /// Body centres along the track (m).
    pub body_x: &'a [f64],
    /// Body bounce (m).
    pub body_uz: &'a [f64],
    /// Body pitch (rad).
    pub body_pitch: &'a [f64],
    /// Body vertical acceleration (m/s²).
    pub body_az: &'a [f64],
    /// Body lateral displacement (m; 0 for plane vehicles).
    pub body_uy: &'a [f64],
    /// Body lateral acceleration (m/s²; 0 for plane vehicles).
    pub body_ay: &'a [f64],
    /// Suspension level of each body (0: carries a contact).
    pub body_level: &'a [usize],
    /// Contact positions (m).
    pub contact_x: &'a [f64],
    /// Lateral position of each contact (m; 0 for plane vehicles).
    pub contact_y: &'a [f64],
    /// Displacement of each contact's body point (m).
    pub contact_uz: &'a [f64],
    /// Contact forces (N).
    pub contact_p: &'a [f64],
}

impl VehicleFrames {
    /// Vehicle frames of `series`, above a rail at elevation `rail_z` (m).
    pub fn new(series: &Series, rail_z: f64) -> Self {
        let (dir, name) = series.folder();
        Self {
            pvd: series.pvd(),
            dir: dir.to_path_buf(),
            name: name.to_string(),
            every: series.every(),
            rail_z,
            rest: Vec::new(),
            following: Vec::new(),
        }
    }

    /// The vertical displacements (m) of the bodies and the contacts at t = 0 that follow
    /// the rails' static deflection (`vehicle::Fleet::rail_following`): the datum of
    /// `displacement_from_rest` leaves them in, so that the cars warped by it sit on the
    /// structure warped by its displacement at any scale.
    pub fn set_following(&mut self, bodies: &[f64], contacts: &[f64]) {
        self.following = bodies.iter().chain(contacts).copied().collect();
    }

    /// The datum of `displacement_from_rest` (the displacements at t = 0; empty before
    /// the first frame), for a checkpoint.
    pub fn rest(&self) -> &[f64] {
        &self.rest
    }

    /// Restores the datum of [`VehicleFrames::rest`].
    pub fn set_rest(&mut self, rest: Vec<f64>) {
        self.rest = rest;
    }

    /// Writes the vehicles at step `step` (time t) when it is a frame step: the bodies
    /// as part 1 and the contacts as part 2 of the frame.
    pub fn frame(&mut self, step: usize, t: f64, s: &VehicleState) -> std::io::Result<()> {
        if !step.is_multiple_of(self.every) {
            return Ok(());
        }
        let nb = s.body_x.len();
        let n = nb + s.contact_x.len();
        let mut points = Vec::with_capacity(3 * n);
        let (mut disp, mut acc) = (Vec::with_capacity(3 * nb), Vec::with_capacity(3 * nb));
        let mut pitch = Vec::with_capacity(nb);
        for i in 0..nb {
            let z = self.rail_z + 0.5 + s.body_level[i] as f64;
            points.extend_from_slice(&[s.body_x[i], 0.0, z]);
            disp.extend_from_slice(&[0.0, s.body_uy[i], s.body_uz[i]]);
            acc.extend_from_slice(&[0.0, s.body_ay[i], s.body_az[i]]);
            pitch.push(s.body_pitch[i]);
        }
        for j in 0..s.contact_x.len() {
            points.extend_from_slice(&[s.contact_x[j], s.contact_y[j], self.rail_z]);
            disp.extend_from_slice(&[0.0, 0.0, s.contact_uz[j]]);
        }
        if step == 0 || self.rest.len() != disp.len() {
            self.rest = disp.clone();
            for (r, f) in self.rest.chunks_mut(3).zip(&self.following) {
                r[2] -= f;
            }
        }
        let from_rest: Vec<f64> = disp.iter().zip(&self.rest).map(|(d, r)| d - r).collect();
        let vector = |name: &str, data: &[f64]| vector(name, data.to_vec());
        let cut = 3 * nb;
        let bodies = vertices(
            points[..cut].to_vec(),
            vec![
                vector("displacement", &disp[..cut]),
                vector("displacement_from_rest", &from_rest[..cut]),
                vector("acceleration", &acc),
                Attribute::scalars("pitch", 1).with_data(pitch),
            ],
        );
        let contacts = vertices(
            points[cut..].to_vec(),
            vec![
                vector("displacement", &disp[cut..]),
                vector("displacement_from_rest", &from_rest[cut..]),
                Attribute::scalars("contact_force", 1).with_data(s.contact_p.to_vec()),
            ],
        );
        for (part, vtk, what) in [(1, bodies, "vehicles"), (2, contacts, "contacts")] {
            let file = format!("{}_{what}_{step:07}.vtu", self.name);
            write_vtu(vtk, &self.dir.join(&file), &[("time_s", t)])?;
            self.pvd
                .borrow_mut()
                .add(t, part, &format!("{}_vtk/{file}", self.name))?;
        }
        Ok(())
    }
}

/// A dataset of vertices at `points` (x, y, z each) with point data `point`.
fn vertices(points: Vec<f64>, point: Vec<Attribute>) -> Vtk {
    let n = points.len() / 3;
    let cells = Cells {
        cell_verts: VertexNumbers::XML {
            connectivity: (0..n as u64).collect(),
            offsets: (1..=n as u64).collect(),
        },
        types: vec![CellType::Vertex; n],
    };
    grid(
        points,
        cells,
        Attributes {
            point,
            cell: vec![],
        },
    )
}

/// Mode shapes: `<name>_modes/mode_NN.vtu` (displacement = the mode shape, mass-normalised;
/// field data `omega_rad_s`, `f_hz`) and `<name>_modes.pvd` with the mode number as time,
/// so ParaView steps through the modes.
pub fn write_modes(
    geometry: &Geometry,
    out: &Path,
    name: &str,
    modes: &[(f64, Vec<f64>)],
) -> std::io::Result<()> {
    let dir = out.join(format!("{name}_modes"));
    crate::files::create_dir(&dir, true)?;
    let mut pvd = Pvd::create(&out.join(format!("{name}_modes.pvd")))?;
    for (i, (omega, phi)) in modes.iter().enumerate() {
        let file = format!("mode_{:02}.vtu", i + 1);
        let f_hz = omega / (2.0 * std::f64::consts::PI);
        write_vtu(
            geometry.dataset(phi, None),
            &dir.join(&file),
            &[("omega_rad_s", *omega), ("f_hz", f_hz)],
        )?;
        pvd.add((i + 1) as f64, 0, &format!("{name}_modes/{file}"))?;
    }
    Ok(())
}

impl solvers::transient::StepObserver for Series {
    fn observe(
        &mut self,
        step: usize,
        t: f64,
        u: &[f64],
        v: &[f64],
        a: &[f64],
    ) -> Result<(), String> {
        self.frame(step, t, u, v, a)
            .map_err(|e| format!("cannot write a VTK frame in {}: {e}", self.dir.display()))
    }

    /// The frame count and the collection's length (frames already written stay).
    fn save_state(&mut self, w: &mut fe_core::StateWriter) -> Result<(), String> {
        use sha2::Digest;
        let pvd = self.pvd.borrow();
        // the collection is small (a line per frame): read back and digested whole
        let bytes = crate::files::read_output(&pvd.path)
            .map_err(|e| format!("cannot read {}: {e}", pvd.path.display()))?;
        w.usize(self.frames);
        // the closing tags are rewritten by the next frame: not part of the digest
        let stable = bytes.len().saturating_sub(PVD_CLOSE.len());
        crate::stream::save_prefix(
            w,
            bytes.len() as u64,
            sha2::Sha256::new_with_prefix(&bytes[..stable]),
        );
        Ok(())
    }

    fn restore_state(&mut self, r: &mut fe_core::StateReader<'_>) -> Result<(), String> {
        self.frames = r.usize()?;
        let mut pvd = self.pvd.borrow_mut();
        let path = pvd.path.clone();
        crate::stream::take_back(&mut pvd.file, &path, r, PVD_CLOSE.len())?;
        // the collection closed again where the checkpoint had it closed
        let len = pvd.file.seek(SeekFrom::End(0)).map_err(|e| e.to_string())?;
        pvd.file
            .seek(SeekFrom::Start(len - PVD_CLOSE.len() as u64))
            .and_then(|_| pvd.file.write_all(PVD_CLOSE.as_bytes()))
            .map_err(|e| format!("cannot write {}: {e}", path.display()))
    }
}
