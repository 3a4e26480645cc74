//! # meshes: mesh generators for beam-type track and bridge structures
//!
//! Pure geometry (no FE types): stations along x for one or several spans, and layered
//! systems (rail, slab, girder ... stacked at different elevations) that share the same
//! stations, so that a layer element joins matching nodes. Nodes are numbered station by
//! station (all levels of station 0, then station 1, ...), which keeps the assembled
//! matrices banded along the track. Gmsh meshes (MSH 4.1) are read by [`read_gmsh`].

mod gmsh;
pub use gmsh::{read_gmsh, GmshMesh, PhysicalGroup};

/// Stations along x of a multi-span line, every span divided into equal elements.
#[derive(Clone, Debug, PartialEq)]
pub struct LineMesh {
    /// x of each station (m), increasing.
    pub x: Vec<f64>,
    /// Station index of each span boundary: 0, the end of span 1, ..., the last station.
    pub span_bounds: Vec<usize>,
}

impl LineMesh {
    /// Spans of lengths `spans` (m) starting at `x0` (m), `per_span` elements in each.
    ///
    /// Station coordinates are computed from the span start (x = x_span + i·L/n), not by
    /// accumulating increments, so long viaducts carry no drift.
    pub fn spans(x0: f64, spans: &[f64], per_span: usize) -> Self {
        Self::spans_counted(x0, spans, &vec![per_span; spans.len()])
    }

    /// Consecutive spans of lengths `spans` (m) from `x0`, span i cut into `counts[i]`
    /// equal elements.
    pub fn spans_counted(x0: f64, spans: &[f64], counts: &[usize]) -> Self {
        let mut x = vec![x0];
        let mut span_bounds = vec![0];
        let mut start = x0;
        for (&l, &n) in spans.iter().zip(counts) {
            for i in 1..=n {
                x.push(if i == n {
                    start + l
                } else {
                    start + l * i as f64 / n as f64
                });
            }
            start += l;
            span_bounds.push(x.len() - 1);
        }
        Self { x, span_bounds }
    }

    /// Number of elements.
    pub fn n_elements(&self) -> usize {
        self.x.len() - 1
    }

    /// The station nearest to `x` (m) and its distance from it (m).
    pub fn nearest_station(&self, x: f64) -> (usize, f64) {
        let i = self.x.partition_point(|&s| s < x);
        let cand = [i.saturating_sub(1), i.min(self.x.len() - 1)];
        cand.into_iter()
            .map(|j| (j, (self.x[j] - x).abs()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .expect("a line mesh has stations")
    }

    /// The element containing `x` and the local coordinate ξ ∈ [0, 1], or `None` outside.
    pub fn locate(&self, x: f64) -> Option<(usize, f64)> {
        let (first, last) = (self.x[0], *self.x.last()?);
        if !(first..=last).contains(&x) {
            return None;
        }
        let e = self
            .x
            .partition_point(|&s| s <= x)
            .saturating_sub(1)
            .min(self.n_elements() - 1);
        Some((e, (x - self.x[e]) / (self.x[e + 1] - self.x[e])))
    }
}

/// Several beams ("levels") on the same stations: a double beam, or rail–slab–girder.
#[derive(Clone, Debug, PartialEq)]
pub struct LayeredMesh {
    /// The shared stations.
    pub line: LineMesh,
    /// Elevation of each level (m), used for output geometry.
    pub z: Vec<f64>,
}

impl LayeredMesh {
    /// Levels at elevations `z` over the stations of `line`.
    pub fn new(line: LineMesh, z: Vec<f64>) -> Self {
        Self { line, z }
    }

    /// Number of nodes: stations × levels.
    pub fn n_nodes(&self) -> usize {
        self.line.x.len() * self.z.len()
    }

    /// Node index (station-major numbering) of `level` at `station`.
    pub fn node(&self, level: usize, station: usize) -> usize {
        station * self.z.len() + level
    }

    /// (x, z) of every node, in node order.
    pub fn coordinates(&self) -> Vec<(f64, f64)> {
        self.line
            .x
            .iter()
            .flat_map(|&x| self.z.iter().map(move |&z| (x, z)))
            .collect()
    }

    /// Element `e` of a level: its two nodes and its length (m).
    pub fn element(&self, level: usize, e: usize) -> (usize, usize, f64) {
        (
            self.node(level, e),
            self.node(level, e + 1),
            self.line.x[e + 1] - self.line.x[e],
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spans_place_stations_exactly_at_span_bounds() {
        let m = LineMesh::spans(0.0, &[32.0, 32.0, 24.0], 64);
        assert_eq!(m.x.len(), 3 * 64 + 1);
        assert_eq!(m.span_bounds, vec![0, 64, 128, 192]);
        assert_eq!(m.x[64], 32.0);
        assert_eq!(m.x[192], 88.0);
        assert!(
            (m.x[1] - 0.5).abs() < 1e-15 && (m.x[130] - (64.0 + 2.0 * 24.0 / 64.0)).abs() < 1e-12
        );
    }

    #[test]
    fn locate_and_nearest_station() {
        let m = LineMesh::spans(1.0, &[10.0], 10);
        assert_eq!(m.locate(6.5), Some((5, 0.5)));
        assert_eq!(m.locate(11.0), Some((9, 1.0)));
        assert_eq!(m.locate(0.5), None);
        assert_eq!(m.nearest_station(6.4).0, 5);
        assert!((m.nearest_station(6.4).1 - 0.4).abs() < 1e-12);
    }

    #[test]
    fn layered_numbering_is_station_major() {
        let m = LayeredMesh::new(LineMesh::spans(0.0, &[10.0], 4), vec![1.0, 0.0]);
        assert_eq!(m.n_nodes(), 10);
        assert_eq!(m.node(1, 2), 5);
        assert_eq!(m.element(0, 3), (6, 8, 2.5));
        assert_eq!(m.coordinates()[3], (2.5, 0.0));
    }
}
