//! The track's irregularities over the wheels' path: sampled from a spectrum (FRA, the
//! German high-speed spectra) or read from a measured CSV, handed to the vehicles, and
//! written for the engineer: `<name>_irregularity.csv` (x and each component) and
//! `<name>_irregularity_psd.csv` (Welch's estimate of each component's PSD next to the
//! spectrum it was sampled from).

use crate::deck::{Deck, DisturbanceSpec, IrregularitySpec, TrackSpec};
use std::fmt::Write as _;
use std::path::Path;
use vehicle::irregularity::{
    welch_psd, Component, Disturbance, FraClass, GermanSpectrum, Profile, Psd, Sample, Spectrum,
};

/// The track's irregularity profile covering [from, to] (m), or why not.
pub fn profile(d: &Deck, from: f64, to: f64) -> Result<Option<Profile>, String> {
    let spec = d.track.as_ref().and_then(|t| t.irregularity.as_ref());
    Ok(irregularity(d, spec, Component::Vertical, (from, to))?.map(|i| i.profile))
}

/// One component of the track's irregularity: its profile and, when sampled, the
/// spectrum with its shortest wavelength (m).
struct Irregular {
    profile: Profile,
    target: Option<(Box<dyn Psd>, f64)>,
}

/// One irregularity of the track (a component of the FRA or the German spectrum, or a
/// CSV) over [from, to] (m).
fn irregularity(
    d: &Deck,
    spec: Option<&IrregularitySpec>,
    component: Component,
    (from, to): (f64, f64),
) -> Result<Option<Irregular>, String> {
    let (psd, lambda, terms, seed): (Box<dyn Psd>, _, _, _) = match spec {
        None => return Ok(None),
        Some(IrregularitySpec::Csv(m)) => {
            let p = m.read(&d.dir)?;
            let file = &m.file;
            let (a, b) = p.range();
            if a > from || b < to {
                return Err(format!(
                    "the irregularity profile {file} covers x = {a}..{b} m but the wheels run over {from:.3}..{to:.3} m"
                ));
            }
            return Ok(Some(Irregular {
                profile: p,
                target: None,
            }));
        }
        Some(IrregularitySpec::Fra {
            class,
            k,
            lambda_min,
            lambda_max,
            terms,
            seed,
        }) => {
            let class =
                FraClass::new(*class as u8).ok_or_else(|| format!("no FRA track class {class}"))?;
            let s = Spectrum {
                class,
                component,
                k: *k,
            };
            (Box::new(s), (*lambda_min, *lambda_max), *terms, *seed)
        }
        Some(IrregularitySpec::German {
            disturbance,
            lambda_min,
            lambda_max,
            terms,
            seed,
        }) => {
            let level = match disturbance {
                DisturbanceSpec::Low => Disturbance::Low,
                DisturbanceSpec::High => Disturbance::High,
            };
            let s = GermanSpectrum::new(level, component)
                .ok_or("the German spectra give the vertical profile and the alignment")?;
            (Box::new(s), (*lambda_min, *lambda_max), *terms, *seed)
        }
    };
    let sample = Sample::generate(psd.as_ref(), lambda.0, lambda.1, terms as usize, seed);
    let profile = Profile::tabulate(&sample, from - 1.0, to + 1.0);
    Ok(Some(Irregular {
        profile,
        target: Some((psd, lambda.0)),
    }))
}

/// The track's irregularities over the wheels' path [from, to] (m), by component
/// ("vertical", and for spatial cars "alignment", "cross_level").
pub struct TrackProfiles {
    parts: Vec<(&'static str, Irregular)>,
    span: (f64, f64),
}

/// What was written of the track's irregularity: the profile CSV, the PSD CSV and each
/// component's name and RMS (m) over the wheels' path.
#[derive(Clone, Debug, PartialEq)]
pub struct IrregularityFiles {
    /// `<name>_irregularity.csv`.
    pub csv: String,
    /// `<name>_irregularity_psd.csv`.
    pub psd_csv: String,
    /// Per component: name and RMS (m).
    pub rms: Vec<(String, f64)>,
}

/// Points per shortest wavelength of the written profile.
const POINTS_PER_WAVELENGTH: f64 = 16.0;

impl TrackProfiles {
    /// The irregularities of `track` over [from, to] (m); the lateral ones for spatial
    /// cars only.
    pub fn new(
        d: &Deck,
        track: &TrackSpec,
        spatial: bool,
        span: (f64, f64),
    ) -> Result<Self, String> {
        let mut parts = Vec::new();
        let lateral = [
            ("alignment", &track.alignment, Component::Alignment),
            ("cross_level", &track.cross_level, Component::CrossLevel),
        ];
        let vertical = [("vertical", &track.irregularity, Component::Vertical)];
        let all = vertical
            .into_iter()
            .chain(lateral.into_iter().filter(|_| spatial));
        for (name, spec, component) in all {
            if let Some(i) = irregularity(d, spec.as_ref(), component, span)? {
                parts.push((name, i));
            }
        }
        Ok(Self { parts, span })
    }

    /// The profile of a component, if the track has it.
    pub fn profile(&self, name: &str) -> Option<Profile> {
        self.parts
            .iter()
            .find(|p| p.0 == name)
            .map(|p| p.1.profile.clone())
    }

    /// Writes the profile and PSD CSVs next to the vehicle history `vehicle_csv` (its
    /// path and file name), named after it; none when the track is smooth.
    pub fn write(
        &self,
        vehicle_csv: &Path,
        file: &str,
    ) -> Result<Option<IrregularityFiles>, String> {
        if self.parts.is_empty() {
            return Ok(None);
        }
        let dir = vehicle_csv.parent().unwrap_or(Path::new("."));
        let stem = file.strip_suffix("_vehicle.csv").unwrap_or(file);
        let names = (
            format!("{stem}_irregularity.csv"),
            format!("{stem}_irregularity_psd.csv"),
        );
        let (x, columns) = self.sampled();
        let mut csv = String::from("x_m");
        for (n, _) in &self.parts {
            let _ = write!(csv, ",{n}_m");
        }
        csv.push('\n');
        for (i, xi) in x.iter().enumerate() {
            let _ = write!(csv, "{xi}");
            for c in &columns {
                let _ = write!(csv, ",{:e}", c[i]);
            }
            csv.push('\n');
        }
        let dx = x.get(1).map_or(1.0, |b| b - x[0]);
        let psd = self.psd_csv(&columns, dx);
        for (name, text) in [(&names.0, &csv), (&names.1, &psd)] {
            crate::output::write_atomic(&dir.join(name), text)
                .map_err(|e| format!("cannot write {name}: {e}"))?;
        }
        let rms = self.parts.iter().zip(&columns).map(|((n, _), c)| {
            let ms = c.iter().map(|v| v * v).sum::<f64>() / c.len().max(1) as f64;
            (n.to_string(), ms.sqrt())
        });
        Ok(Some(IrregularityFiles {
            csv: names.0,
            psd_csv: names.1,
            rms: rms.collect(),
        }))
    }

    /// The components at equal steps over the wheels' path: 16 points per shortest
    /// sampled wavelength (a measured profile: 5 cm), x and one column per component.
    fn sampled(&self) -> (Vec<f64>, Vec<Vec<f64>>) {
        let lambda = self
            .parts
            .iter()
            .filter_map(|p| p.1.target.as_ref().map(|t| t.1))
            .fold(f64::INFINITY, f64::min);
        let dx = if lambda.is_finite() {
            lambda / POINTS_PER_WAVELENGTH
        } else {
            0.05
        };
        let (from, to) = self.span;
        let n = ((to - from) / dx).floor().max(1.0) as usize + 1;
        let x: Vec<f64> = (0..n).map(|i| from + i as f64 * dx).collect();
        let columns = self
            .parts
            .iter()
            .map(|(_, p)| x.iter().map(|&xi| p.profile.at(xi)).collect())
            .collect();
        (x, columns)
    }

    /// Welch's PSD of each written component (segments of the largest power of two
    /// within a quarter of the path, at least 64 points) with its target spectrum where
    /// it was sampled from one: Ω (rad/m) up to the shortest wavelength sampled, then
    /// `<component>_psd_m2_rad_m` and `<component>_target_m2_rad_m` (empty for a
    /// measured profile).
    fn psd_csv(&self, columns: &[Vec<f64>], dx: f64) -> String {
        let n = columns.first().map_or(0, Vec::len);
        let quarter = (n / 4).max(64);
        let len = match quarter.is_power_of_two() {
            true => quarter,
            false => quarter.next_power_of_two() / 2,
        };
        let estimates: Vec<Vec<(f64, f64)>> =
            columns.iter().map(|c| welch_psd(c, dx, len)).collect();
        let mut s = String::from("omega_rad_m");
        for (name, _) in &self.parts {
            let _ = write!(s, ",{name}_psd_m2_rad_m,{name}_target_m2_rad_m");
        }
        s.push('\n');
        // sampled spectra: up to the shortest wavelength sampled (no content beyond)
        let top = self.parts.iter().map(|p| {
            p.1.target
                .as_ref()
                .map(|t| 2.0 * std::f64::consts::PI / t.1)
        });
        let top = top
            .collect::<Option<Vec<f64>>>()
            .map_or(f64::INFINITY, |w| w.into_iter().fold(0.0, f64::max));
        for k in 0..estimates.first().map_or(0, Vec::len) {
            let omega = estimates[0][k].0;
            if omega > top {
                break;
            }
            let _ = write!(s, "{omega:e}");
            for ((_, p), e) in self.parts.iter().zip(&estimates) {
                let target = p
                    .target
                    .as_ref()
                    .map_or(String::new(), |t| format!("{:e}", t.0.at(omega)));
                let _ = write!(s, ",{:e},{target}", e[k].1);
            }
            s.push('\n');
        }
        s
    }
}
