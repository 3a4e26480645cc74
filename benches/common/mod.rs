//! The benchmark model shared by the benches: a double-beam viaduct.
//!
//! A floating slab (E = 34.5 GPa, I = 0.0093 m⁴, ρA = 2275 kg/m) on a layer k = 1e7 N/m²
//! (c = 2e4 N·s/m²) over a continuous box girder (I = 8 m⁴, ρA = 20 000 kg/m) on 32 m
//! spans, 64 elements (0.5 m) per span: about 255 DOFs per span.

/// The model part of the deck (no analyses) for `spans` spans.
pub fn viaduct_text(spans: usize) -> String {
    let list = vec!["32.0"; spans].join(", ");
    format!(
        r#"
[[section]]
name = "slab"
E = 3.45e10
I = 0.0093
rho = 2500
A = 0.91
[[section]]
name = "girder"
E = 3.45e10
I = 8.0
rho = 2500
A = 8.0
[[beam]]
name = "slab"
section = "slab"
spans = [{list}]
elements = 64
z = 1.0
start = "free"
end = "free"
supports = "free"
[[beam]]
name = "girder"
section = "girder"
spans = [{list}]
elements = 64
start = "simply_supported"
end = "simply_supported"
[[layer]]
name = "pad"
upper = "slab"
lower = "girder"
k = 1e7
c = 2e4
"#
    )
}

/// Prints nodes, DOFs and non-zeros of K of each benchmark model.
pub fn print_sizes(models: impl Iterator<Item = (usize, vbi::deck::Deck)>) {
    for (spans, d) in models {
        let b = vbi::deck::build(&d, &Default::default());
        let dofs = fe_core::DofMap::build(&b.model).unwrap();
        let asm = fe_core::Assembler::new(&b.model, &dofs).unwrap();
        eprintln!(
            "viaduct {spans} spans: {} nodes, {} DOFs, {} non-zeros of K",
            b.model.nodes.len(),
            dofs.n_eq(),
            asm.nnz()
        );
    }
}
