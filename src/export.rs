//! `vbi export`: the model's matrices for other tools — K, M and C of the assembled
//! structure on its free DOFs as MatrixMarket files (`K.mtx`, `M.mtx`, `C.mtx`:
//! `coordinate real general`, 1-based, both triangles, every value in Rust's shortest
//! round-trip notation) and the numbering `dofs.csv` (equation, node, DOF, beam, x, y,
//! z). scipy.io.mmread reads them; the generalized eigenvalues of (K, M) are the modal
//! analysis' ω². The writer is the format's twenty lines here rather than the `sprs`
//! crate, which vbi does not otherwise use (its own sparse type would be a conversion and
//! a dependency for one file format; docs/design deps.md).

use crate::deck::{Analysis, Deck};
use fe_core::Coeffs;
/// The sparse matrix type of the exported matrices (faer, CSC).
pub use fe_core::SpMat;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

/// What `vbi export` wrote: the files (in the output folder), the equations and the
/// stored entries of K.
pub struct Exported {
    /// The files written.
    pub files: Vec<String>,
    /// Free DOFs (equations).
    pub dofs: usize,
    /// Stored entries of K (both triangles).
    pub nnz: usize,
}

/// The model's matrices on its free DOFs and their numbering (dofs.csv's text).
pub struct Matrices {
    /// Stiffness K (N/m, N/rad, N·m/rad).
    pub k: SpMat,
    /// Mass M (kg, kg·m²).
    pub m: SpMat,
    /// Element damping C (N·s/m; without Rayleigh damping).
    pub c: SpMat,
    /// The numbering of the free DOFs as dofs.csv ([`dof_table`]).
    pub dofs: String,
}

/// The matrices of deck `d`: the model as analysis `analysis` sees it (its layer
/// overrides), or as defined.
pub fn matrices(d: &Deck, analysis: Option<&str>) -> Result<Matrices, String> {
    let none = BTreeMap::new();
    let layers = match analysis {
        Some(name) => d
            .analysis
            .iter()
            .find(|a| a.name() == name)
            .map(Analysis::layers)
            .ok_or_else(|| format!("the deck has no analysis \"{name}\""))?,
        None => &none,
    };
    let built = crate::deck::build(d, layers);
    let dofs = fe_core::DofMap::build(&built.model).map_err(|e| e.to_string())?;
    let asm = fe_core::Assembler::new(&built.model, &dofs).map_err(|e| e.to_string())?;
    Ok(Matrices {
        k: asm.assemble(&built.model, Coeffs::STIFFNESS),
        m: asm.assemble(&built.model, Coeffs::MASS),
        c: asm.assemble(&built.model, Coeffs::DAMPING),
        dofs: dof_table(&built, &dofs),
    })
}

/// Writes the matrices of deck `d` ([`matrices`]) into `out`.
pub fn export(d: &Deck, analysis: Option<&str>, out: &Path) -> Result<Exported, String> {
    let m = matrices(d, analysis).map_err(|e| match analysis {
        Some(_) => format!("--analysis: {e}"),
        None => e,
    })?;
    crate::files::create_dir(out, false)
        .map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let mut files = Vec::new();
    let mut write = |file: &str, text: String| {
        crate::output::write_atomic(&out.join(file), &text)
            .map_err(|e| format!("cannot write {}: {e}", out.join(file).display()))?;
        files.push(file.to_string());
        Ok::<(), String>(())
    };
    for (file, what, a) in [
        ("K.mtx", "stiffness K (N/m, N/rad, N·m/rad)", &m.k),
        ("M.mtx", "mass M (kg, kg·m²)", &m.m),
        (
            "C.mtx",
            "element damping C (N·s/m; without Rayleigh damping)",
            &m.c,
        ),
    ] {
        write(file, matrix_market(a, what))?;
    }
    write("dofs.csv", m.dofs.clone())?;
    Ok(Exported {
        files,
        dofs: m.k.nrows(),
        nnz: m.k.compute_nnz(),
    })
}

/// A sparse matrix as MatrixMarket `coordinate real general` (1-based rows and columns,
/// column by column), with a comment naming it.
pub fn matrix_market(a: &SpMat, what: &str) -> String {
    let (cols, rows, val) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
    let mut s = format!(
        "%%MatrixMarket matrix coordinate real general\n% vbi {}: {what}, on the free DOFs of dofs.csv\n{} {} {}\n",
        env!("CARGO_PKG_VERSION"),
        a.nrows(),
        a.ncols(),
        val.len()
    );
    for c in 0..a.ncols() {
        for p in cols[c]..cols[c + 1] {
            let _ = writeln!(s, "{} {} {:e}", rows[p] + 1, c + 1, val[p]);
        }
    }
    s
}

/// The numbering of the free DOFs: equation (1-based, the matrices' rows), node, DOF
/// name, and where a beam's node is, the beam and its coordinates (m).
pub fn dof_table(built: &crate::deck::Built, dofs: &fe_core::DofMap) -> String {
    let mut place = std::collections::HashMap::new();
    for b in &built.beams {
        for (s, &n) in b.nodes.iter().enumerate() {
            place
                .entry(n)
                .or_insert((b.name.as_str(), [b.mesh.x[s], b.y, b.z]));
        }
    }
    let mut s = String::from("eq,node,dof,beam,x_m,y_m,z_m\n");
    for (eq, d) in dofs.dofs().iter().enumerate() {
        let _ = match place.get(&d.node) {
            Some((beam, [x, y, z])) => writeln!(
                s,
                "{},{},{},{beam},{x},{y},{z}",
                eq + 1,
                d.node.0,
                d.dof.name()
            ),
            None => writeln!(s, "{},{},{},,,,", eq + 1, d.node.0, d.dof.name()),
        };
    }
    s
}
