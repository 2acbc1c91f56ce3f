//! Tabulates the Sobol matrices of the first dimensions at compile time, for
//! `src/sequence/sobol.rs`: a `static` in the binary instead of a table built on first use
//! (global state, and no `std::sync::OnceLock` without std).
//!
//! Entry `[set][half][b]` is `sobol_burley::parts::sobol_int4_rev` of the reversed index
//! whose bits `24 − 8·half .. 32 − 8·half` are `b` and whose others are 0: the same call
//! the sampler makes, by the same `sobol_burley` (a build-dependency of the same version;
//! the unit test `sobol_tables_equal_the_matrices` checks every index against the crate's
//! `sobol_burley` at run time).

use std::fmt::Write as _;

/// `SOBOL_TABLE_SETS` of `src/sequence/sobol.rs`: the array type there holds the count,
/// so a table of another size does not compile.
const SETS: u32 = 16;

fn main() {
    let mut out = String::from("[\n");
    for set in 0..SETS {
        out.push('[');
        for half in 0..2 {
            out.push('[');
            for b in 0..256u32 {
                let [x, y, z, w]: [u32; 4] =
                    sobol_burley::parts::sobol_int4_rev(b << (24 - 8 * half), set).into();
                write!(out, "[{x:#x},{y:#x},{z:#x},{w:#x}],").unwrap();
            }
            out.push_str("],");
        }
        out.push_str("],\n");
    }
    out.push(']');
    let path = std::path::Path::new(&std::env::var("OUT_DIR").unwrap()).join("sobol_tables.rs");
    std::fs::write(path, out).unwrap();
    println!("cargo::rerun-if-changed=build.rs");
}
