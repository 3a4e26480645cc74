//! Fuzz target (issue 12): any bytes as a deck. `deck::parse` (TOML, schema, validation)
//! must answer Ok or an error, never panic; a deck it accepts must build and assemble.
//! Run: `cargo +nightly fuzz run deck -- -max_total_time=600` (from the repository root).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(d) = vbi::deck::parse(text, "fuzz.toml") else {
        return;
    };
    // keep each input fast: a valid deck may ask for millions of elements
    if d.beam.iter().flat_map(|b| b.element_counts()).sum::<f64>() > 2_000.0 {
        return;
    }
    for a in &d.analysis {
        let b = vbi::deck::build(&d, a.layers());
        if let Ok(dofs) = fe_core::DofMap::build(&b.model) {
            if let Ok(asm) = fe_core::Assembler::new(&b.model, &dofs) {
                let _ = asm.assemble(&b.model, fe_core::Coeffs::STIFFNESS);
                let _ = asm.assemble(&b.model, fe_core::Coeffs::MASS);
            }
        }
    }
});
