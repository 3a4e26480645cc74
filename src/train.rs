//! Trains in a transient analysis: the deck's vehicles and trains as a [`Fleet`], the
//! rail beam as the track under their contacts ([`PointCoupling`]), the vehicle history
//! CSV and its peaks.

use crate::deck::{
    element_dofs, read_profile, vehicle_length, Built, ContactOverride, Deck, IrregularitySpec,
    LawSpec, VehicleSpec,
};
use crate::stream::CsvStream;
use elements::hermite;
use faer::MatRef;
use fe_core::{AlphaParams, DofMap};
use fe_core::{StateReader, StateWriter};
use meshes::LineMesh;
use solvers::coupled::{PointCoupling, Site};
use std::fmt::Write as _;
use vehicle::irregularity::{Component, FraClass, Profile, Sample, Spectrum};
use vehicle::{
    hertz_constant, Body, Contact, ContactLaw, CouplingStats, Fleet, PlanarVehicle, Suspension,
    Train,
};

/// The multibody model of a validated vehicle spec.
pub fn planar_vehicle(v: &VehicleSpec) -> PlanarVehicle {
    if v.preset.as_deref() == Some("crh5") {
        return PlanarVehicle {
            name: v.name.clone(),
            ..vehicle::presets::crh5()
        };
    }
    let body = |name: &str| {
        v.body
            .iter()
            .position(|b| b.name == name)
            .expect("validated body")
    };
    PlanarVehicle {
        name: v.name.clone(),
        bodies: v
            .body
            .iter()
            .map(|b| Body {
                name: b.name.clone(),
                mass: b.mass,
                pitch_inertia: b.pitch_inertia,
                x: b.x,
            })
            .collect(),
        suspensions: v
            .suspension
            .iter()
            .map(|s| Suspension {
                name: s.name.clone(),
                upper: body(&s.upper),
                lower: body(&s.lower),
                x: s.x,
                k: s.k,
                c: s.c,
            })
            .collect(),
        contacts: v
            .contact
            .iter()
            .map(|c| Contact {
                name: c.name.clone(),
                body: body(&c.body),
                x: c.x,
                law: match c.law {
                    LawSpec::Hertz => ContactLaw::Hertz {
                        g: hertz_constant(c.radius.expect("validated radius")),
                        wheels: c.wheels.unwrap_or(2.0),
                    },
                    LawSpec::Linear => ContactLaw::Linear {
                        k: c.k.expect("validated k"),
                        offset: 0.0,
                    },
                    LawSpec::Rigid => ContactLaw::Rigid,
                },
            })
            .collect(),
    }
}

/// The named trains of a validated deck, at speed `speed` when given.
pub fn trains(d: &Deck, names: &[String], speed: Option<f64>) -> Vec<Train> {
    names
        .iter()
        .map(|n| {
            let t = d
                .train
                .iter()
                .find(|t| &t.name == n)
                .expect("validated train");
            let v = d
                .vehicle
                .iter()
                .find(|v| v.name == t.vehicle)
                .expect("validated vehicle");
            Train {
                name: t.name.clone(),
                cars: vec![planar_vehicle(v).into(); t.cars as usize],
                car_spacing: t.car_spacing.or(vehicle_length(v)).unwrap_or(0.0),
                speed: speed.unwrap_or(t.speed),
                start: t.start,
            }
        })
        .collect()
}

/// The track's irregularity profile covering [from, to] (m), or why not.
pub fn profile(d: &Deck, from: f64, to: f64) -> Result<Option<Profile>, String> {
    let Some(spec) = d.track.as_ref().and_then(|t| t.irregularity.as_ref()) else {
        return Ok(None);
    };
    match spec {
        IrregularitySpec::Fra {
            class,
            k,
            lambda_min,
            lambda_max,
            terms,
            seed,
        } => {
            let s = Spectrum {
                class: FraClass::new(*class as u8).expect("validated class"),
                component: Component::Vertical,
                k: *k,
            };
            let sample = Sample::generate(&s, *lambda_min, *lambda_max, *terms as usize, *seed);
            Ok(Some(Profile::tabulate(&sample, from - 1.0, to + 1.0)))
        }
        IrregularitySpec::Csv { file } => {
            let p = read_profile(&d.dir.join(file))?;
            let (a, b) = p.range();
            if a > from || b < to {
                return Err(format!(
                    "the irregularity profile {file} covers x = {a}..{b} m but the wheels run over {from:.3}..{to:.3} m"
                ));
            }
            Ok(Some(p))
        }
    }
}

/// Peaks of the vehicle outputs over a run.
#[derive(Clone, Debug, PartialEq)]
pub struct VehicleResult {
    /// The vehicle history CSV (file name in the output folder).
    pub csv: String,
    /// Per contact: name, static force, largest and smallest force (N, up on the wheel).
    pub contacts: Vec<(String, f64, f64, f64)>,
    /// Per body: name and largest |vertical acceleration| (m/s²).
    pub bodies: Vec<(String, f64)>,
    /// Per suspension: name and largest |force| (N).
    pub suspensions: Vec<(String, f64)>,
    /// The contact iterations.
    pub stats: CouplingStats,
    /// Vehicle DOFs.
    pub dofs: usize,
    /// Sperling ride index Wz (vertical) of every car body, from its acceleration
    /// history at the output rate.
    pub sperling: Vec<(String, f64)>,
}

/// The trains on the rail beam: positions → sites, the fleet's steps, streamed output.
pub struct TrackCoupling {
    fleet: Fleet,
    mesh: LineMesh,
    eqs: Vec<[Option<usize>; 4]>,
    mode: Option<ContactOverride>,
    out: CsvStream,
    every: usize,
    dt: f64,
    frames: Option<crate::vtk::VehicleFrames>,
    /// Work rows: body z, vz, az, x, pitch, level; contact x, uz; suspension forces.
    z: Vec<f64>,
    bx: Vec<f64>,
    pitch: Vec<f64>,
    level: Vec<usize>,
    cx: Vec<f64>,
    cz: Vec<f64>,
    vz: Vec<f64>,
    az: Vec<f64>,
    fs: Vec<f64>,
    result: VehicleResult,
}

impl TrackCoupling {
    /// The coupling of the analysis' trains with the deck's track; the vehicle CSV is
    /// created at `csv` (name `file`), one row every `every` steps.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        d: &Deck,
        built: &Built,
        dofs: &DofMap,
        names: &[String],
        speed: Option<f64>,
        duration: f64,
        mode: Option<ContactOverride>,
        csv: &std::path::Path,
        file: String,
        every: usize,
        frames: Option<crate::vtk::VehicleFrames>,
    ) -> Result<Self, String> {
        let track = d.track.as_ref().expect("validated track");
        let b = built
            .beams
            .iter()
            .position(|b| b.name == track.rail)
            .expect("validated rail");
        let mesh = built.beams[b].mesh.clone();
        let eqs = (0..mesh.n_elements())
            .map(|e| element_dofs(&built.beams[b], e).map(|d| dofs.eq(d)))
            .collect();
        let mut fleet = Fleet::new(&trains(d, names, speed)).map_err(|e| e.to_string())?;
        let nc = fleet.contacts();
        let xs0: Vec<f64> = (0..nc).map(|j| fleet.contact_x(j, 0.0)).collect();
        let xs1: Vec<f64> = (0..nc).map(|j| fleet.contact_x(j, duration)).collect();
        let from = xs0.iter().copied().fold(f64::INFINITY, f64::min);
        let to = xs1.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        fleet.set_profile(profile(d, from, to)?);
        let io = |e: std::io::Error| format!("cannot write {}: {e}", csv.display());
        let mut header = String::from("t_s");
        for n in fleet.contact_names() {
            header += &format!(",{n}_P_N");
        }
        for n in fleet.body_names() {
            header += &format!(",{n}_uz_m,{n}_az_m_s2");
        }
        for n in fleet.suspension_names() {
            header += &format!(",{n}_F_N");
        }
        let out = CsvStream::create(csv, &header).map_err(io)?;
        let nb = fleet.body_names().count();
        let ns = fleet.suspension_names().count();
        let result = VehicleResult {
            csv: file,
            contacts: fleet
                .contact_names()
                .map(|n| (n.to_string(), 0.0, f64::NEG_INFINITY, f64::INFINITY))
                .collect(),
            bodies: fleet.body_names().map(|n| (n.to_string(), 0.0)).collect(),
            suspensions: fleet
                .suspension_names()
                .map(|n| (n.to_string(), 0.0))
                .collect(),
            stats: CouplingStats::default(),
            dofs: fleet.dofs(),
            sperling: Vec::new(),
        };
        Ok(Self {
            fleet,
            mesh,
            eqs,
            mode,
            out,
            every: every.max(1),
            dt: 0.0,
            frames,
            bx: vec![0.0; nb],
            pitch: vec![0.0; nb],
            level: vec![0; nb],
            cx: vec![0.0; nc],
            cz: vec![0.0; nc],
            z: vec![0.0; nb],
            vz: vec![0.0; nb],
            az: vec![0.0; nb],
            fs: vec![0.0; ns],
            result,
        })
    }

    /// Tracks peaks and writes a row of the vehicle history.
    fn record(&mut self, step: usize, t: f64) -> std::io::Result<()> {
        self.fleet
            .body_motion(&mut self.z, &mut self.vz, &mut self.az);
        self.fleet.suspension_forces(&mut self.fs);
        for (c, &p) in self.result.contacts.iter_mut().zip(self.fleet.forces()) {
            if step == 0 {
                c.1 = p;
            }
            c.2 = c.2.max(p);
            c.3 = c.3.min(p);
        }
        for (b, &a) in self.result.bodies.iter_mut().zip(&self.az) {
            b.1 = b.1.max(a.abs());
        }
        for (s, &f) in self.result.suspensions.iter_mut().zip(&self.fs) {
            s.1 = s.1.max(f.abs());
        }
        if let Some(frames) = self.frames.as_mut() {
            self.fleet
                .body_placement(t, &mut self.bx, &mut self.pitch, &mut self.level);
            self.fleet.contact_displacements(&mut self.cz);
            for (j, x) in self.cx.iter_mut().enumerate() {
                *x = self.fleet.contact_x(j, t);
            }
            frames.frame(
                step,
                t,
                &crate::vtk::VehicleState {
                    body_x: &self.bx,
                    body_uz: &self.z,
                    body_pitch: &self.pitch,
                    body_az: &self.az,
                    body_level: &self.level,
                    contact_x: &self.cx,
                    contact_uz: &self.cz,
                    contact_p: self.fleet.forces(),
                },
            )?;
        }
        if step % self.every != 0 {
            return Ok(());
        }
        let row = &mut self.out.row;
        let _ = write!(row, "{t:e}");
        for p in self.fleet.forces() {
            let _ = write!(row, ",{p:e}");
        }
        for (z, a) in self.z.iter().zip(&self.az) {
            let _ = write!(row, ",{z:e},{a:e}");
        }
        for f in &self.fs {
            let _ = write!(row, ",{f:e}");
        }
        self.out.end_row()
    }

    /// Flushes the CSV; the peaks, the contact statistics and the car bodies' Sperling
    /// index (read back from the CSV, sampled every `every` steps).
    pub fn finish(mut self) -> std::io::Result<VehicleResult> {
        self.out.flush()?;
        self.result.stats = self.fleet.stats().clone();
        let (h, c) = crate::plot::read_csv(self.out.path()).map_err(std::io::Error::other)?;
        for (name, col) in h.iter().zip(&c) {
            if let Some(body) = name
                .strip_suffix("_az_m_s2")
                .filter(|b| b.ends_with("car_body"))
            {
                let wz = vehicle::comfort::sperling(
                    col,
                    self.dt * self.every as f64,
                    vehicle::comfort::Direction::Vertical,
                );
                self.result.sperling.push((body.to_string(), wz));
            }
        }
        Ok(self.result)
    }
}

impl PointCoupling for TrackCoupling {
    fn contacts(&self) -> usize {
        self.fleet.contacts()
    }

    fn site(&self, j: usize, t: f64) -> Site {
        let mut s = Site::default();
        if let Some((e, xi)) = self.mesh.locate(self.fleet.contact_x(j, t)) {
            let n = hermite::shape(xi, self.mesh.x[e + 1] - self.mesh.x[e]);
            for (eq, w) in self.eqs[e].iter().zip(n) {
                if let Some(eq) = eq {
                    s.eqs[s.len] = *eq;
                    s.w[s.len] = w;
                    s.len += 1;
                }
            }
        }
        s
    }

    fn equilibrate(&mut self, w0: &[f64], s: MatRef<'_, f64>, p: &mut [f64]) -> Result<(), String> {
        if self.mode == Some(ContactOverride::Rigid) {
            self.fleet.rigid_contacts();
        }
        self.fleet.equilibrate(w0, s).map_err(|e| e.to_string())?;
        match self.mode {
            Some(ContactOverride::Linearised) => self.fleet.linearise_contacts(),
            Some(ContactOverride::ConstantForce) => self.fleet.freeze_contact_forces(),
            _ => {}
        }
        p.copy_from_slice(self.fleet.forces());
        self.record(0, 0.0).map_err(|e| e.to_string())
    }

    fn prepare(&mut self, p: AlphaParams, dt: f64) -> Result<(), String> {
        self.dt = dt;
        self.fleet.prepare(p, dt).map_err(|e| e.to_string())
    }

    fn advance(
        &mut self,
        step: usize,
        t_f: f64,
        w0: &[f64],
        s: MatRef<'_, f64>,
        p: &mut [f64],
    ) -> Result<(), String> {
        p.copy_from_slice(
            self.fleet
                .advance(step, t_f, w0, s)
                .map_err(|e| e.to_string())?,
        );
        self.record(step, step as f64 * self.dt)
            .map_err(|e| format!("cannot write the vehicle history: {e}"))
    }

    fn save_state(&mut self, w: &mut StateWriter) -> Result<(), String> {
        self.out.save_state(w)?;
        self.fleet.save_state(w);
        for c in &self.result.contacts {
            w.f64s(&[c.1, c.2, c.3]);
        }
        for b in &self.result.bodies {
            w.f64(b.1);
        }
        for x in &self.result.suspensions {
            w.f64(x.1);
        }
        Ok(())
    }

    fn restore_state(&mut self, r: &mut StateReader<'_>) -> Result<(), String> {
        self.out.restore_state(r)?;
        self.fleet.restore_state(r)?;
        for c in &mut self.result.contacts {
            let mut x = [0.0; 3];
            r.f64s_into(&mut x)?;
            (c.1, c.2, c.3) = (x[0], x[1], x[2]);
        }
        for b in &mut self.result.bodies {
            b.1 = r.f64()?;
        }
        for x in &mut self.result.suspensions {
            x.1 = r.f64()?;
        }
        Ok(())
    }
}
